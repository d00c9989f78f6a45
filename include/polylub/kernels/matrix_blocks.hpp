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

// The input with its four velocities zeroed: the kernel there is f0.
inline PairInput at_rest(PairInput in) noexcept {
  in.U1 = in.U2 = in.w1 = in.w2 = Vec3{};
  return in;
}

}  // namespace polylub::kernels
