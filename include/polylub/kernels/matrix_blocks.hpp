// polylub: the 12×12 pair resistance matrix that the kernels without the
// structure (P1) of pair_operator.hpp export (kernels::<kernel>_matrix), and
// the 3×3 pieces they write it with.  Every form is affine in the four
// velocities V = (U1, ω1, U2, ω2):
//
//     (F1, T1, F2, T2) = −R·V + f0,
//
// R the pair resistance, f0 the velocity-independent part (the imposed flow's
// strain and rotation, the strain correction, one-body terms at order "full").
#pragma once

#include "../pair.hpp"
#include "../pair_operator.hpp"

namespace polylub::kernels {

struct PairMatrix {
  double R[12][12];  // rows (F1, T1, F2, T2), columns (U1, ω1, U2, ω2)
  double f0[12];
};

namespace matrix_blocks {
struct M3 {
  double m[3][3];
};
// X nn + Y (I − nn)
inline M3 axial(double X, double Y, const Vec3& n) noexcept {
  const double v[3] = {n.x, n.y, n.z};
  M3 a{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a.m[r][c] = (X - Y) * v[r] * v[c] + (r == c ? Y : 0.0);
  return a;
}
// y [n]×, the matrix of v ↦ y n×v
inline M3 skew(double y, const Vec3& n) noexcept {
  M3 s{};
  s.m[0][1] = -y * n.z; s.m[0][2] = y * n.y;
  s.m[1][0] = y * n.z;  s.m[1][2] = -y * n.x;
  s.m[2][0] = -y * n.y; s.m[2][1] = y * n.x;
  return s;
}
inline M3 mul(const M3& a, const M3& b) noexcept {
  M3 p{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 3; ++k) p.m[r][c] += a.m[r][k] * b.m[k][c];
  return p;
}
inline M3 scaled(double s, const M3& a) noexcept {
  M3 p = a;
  for (auto& row : p.m)
    for (double& v : row) v *= s;
  return p;
}
// R[3 row .. +3][3 col .. +3] = s·a; row, col count 3-blocks (F1 0, T1 1, F2 2, T2 3; U1 0, ω1 1, U2 2, ω2 3)
inline void put(PairMatrix& pm, int row, int col, const M3& a, double s = 1.0) noexcept {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) pm.R[3 * row + r][3 * col + c] = s * a.m[r][c];
}
// f0 from a kernel's forces and torques at zero velocities
inline void put_f0(PairMatrix& pm, const Vec3& F1, const Vec3& T1, const Vec3& F2, const Vec3& T2) noexcept {
  const Vec3 v[4] = {F1, T1, F2, T2};
  for (int k = 0; k < 4; ++k) { pm.f0[3 * k] = v[k].x; pm.f0[3 * k + 1] = v[k].y; pm.f0[3 * k + 2] = v[k].z; }
}
}  // namespace matrix_blocks

// R of a pair with the structure (P1) of pair_operator.hpp: its blocks for the scalars r × s along n
// (s: μ, or any scale a form applies).  f0 is left zero.
inline PairMatrix pair_operator_matrix(const Vec3& n, const Resistance& r, double s) noexcept {
  CompactPair c;
  c.n = n;
  c.XA = s * r.XA11; c.YA = s * r.YA11; c.YB11 = s * r.YB11; c.YB21 = s * r.YB21;
  c.YC12 = s * r.YC12; c.YC21 = s * r.YC21;
  Block6 D1{}, D2{};
  add_diagonal_block(D1, c, s * r.YC11, s * r.YC22, true);
  add_diagonal_block(D2, c, s * r.YC11, s * r.YC22, false);
  const Block6 blocks[2][2] = {{D1, coupling_block(c, false)}, {coupling_block(c, true), D2}};
  PairMatrix m{};
  for (int al = 0; al < 2; ++al)
    for (int be = 0; be < 2; ++be)
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) m.R[6 * al + i][6 * be + j] = blocks[al][be][6 * i + j];
  return m;
}

// The input with its four velocities zeroed: the kernel there is f0.
inline PairInput at_rest(PairInput in) noexcept {
  in.U1 = in.U2 = in.w1 = in.w2 = Vec3{};
  return in;
}

}  // namespace polylub::kernels
