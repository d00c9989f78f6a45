// polylub: the pair resistance matrix of a kernel, for implicit (force-balance)
// solvers.  Every form is affine in the four velocities V = (U1, ω1, U2, ω2):
//
//     (F1, T1, F2, T2) = −R·V + f0,
//
// R is the 12×12 pair resistance and f0 the velocity-independent part (strain
// and rotation of the imposed flow, the strain correction, one-body terms at
// order "full").  `simplified_matrix` writes R of the simplified form in
// closed form from the scalars of physics.md §3 (f0 = strain correction only);
// `probe_matrix` builds R and f0 of any form from 13 kernel evaluations, and is
// what the tests compare the closed form against.
#pragma once

#include "../lubrication.hpp"

namespace polylub::kernels {

struct PairMatrix {
  double R[12][12];  // rows (F1, T1, F2, T2), columns (U1, ω1, U2, ω2)
  double f0[12];
};

namespace detail_matrix {
inline void put(PairMatrix& m, int row, int col, const double b[3][3], double s) noexcept {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m.R[row + i][col + j] = s * b[i][j];
}
// X nn + Y (I − nn)
inline void axial(double X, double Y, Vec3 n, double out[3][3]) noexcept {
  const double v[3] = {n.x, n.y, n.z};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out[i][j] = (X - Y) * v[i] * v[j] + (i == j ? Y : 0.0);
}
// s [n]×, the matrix of v ↦ s n×v
inline void skew(double s, Vec3 n, double out[3][3]) noexcept {
  out[0][0] = 0;        out[0][1] = -s * n.z; out[0][2] = s * n.y;
  out[1][0] = s * n.z;  out[1][1] = 0;        out[1][2] = -s * n.x;
  out[2][0] = -s * n.y; out[2][1] = s * n.x;  out[2][2] = 0;
}
}  // namespace detail_matrix

// Closed-form R of the simplified kernel (physics.md §3 / note Eqs. 12, 18, 22):
//   R_F1U1 = −R_F1U2 = X_A^11 nn + Y_A^11 P,  R_F1ω1 = Y_B^11 [n]×,  R_F1ω2 = Y_B^21 [n]×,
//   R_F2· = −R_F1·,  R_T1U1 = −R_T1U2 = −Y_B^11 [n]×,  R_T1ω1 = Y_C^11 P,  R_T1ω2 = Y_C^12 P,
//   R_T2U1 = −R_T2U2 = −Y_B^21 [n]×,  R_T2ω1 = Y_C^21 P,  R_T2ω2 = Y_C^22 P   (all ×μ).
// The matrix is symmetric (reciprocity).
inline PairMatrix simplified_matrix(const PairInput& in, const PairOptions& opt) noexcept {
  using namespace detail_matrix;
  const PairFrameT<double> f = make_frame(in, opt);
  const Resistance r = resistance(in.a, in.b, f.xi, opt.order, opt.pair_only, kGroupABC);
  const double mu = in.mu;
  PairMatrix m{};
  double A[3][3], B11[3][3], B21[3][3], C11[3][3], C12[3][3], C21[3][3], C22[3][3];
  axial(r.XA11, r.YA11, f.n, A);
  skew(r.YB11, f.n, B11);
  skew(r.YB21, f.n, B21);
  axial(0.0, r.YC11, f.n, C11);
  axial(0.0, r.YC12, f.n, C12);
  axial(0.0, r.YC21, f.n, C21);
  axial(0.0, r.YC22, f.n, C22);
  put(m, 0, 0, A, mu);    put(m, 0, 3, B11, mu);  put(m, 0, 6, A, -mu);   put(m, 0, 9, B21, mu);
  put(m, 3, 0, B11, -mu); put(m, 3, 3, C11, mu);  put(m, 3, 6, B11, mu);  put(m, 3, 9, C12, mu);
  put(m, 6, 0, A, -mu);   put(m, 6, 3, B11, -mu); put(m, 6, 6, A, mu);    put(m, 6, 9, B21, -mu);
  put(m, 9, 0, B21, -mu); put(m, 9, 3, C21, mu);  put(m, 9, 6, B21, mu);  put(m, 9, 9, C22, mu);
  if (opt.strain_correction) {
    // F1 = X_A^11 n (n·ΔU − h n·E·n) + ...: the −h n·E·n part is velocity-free.
    const double s = -mu * r.XA11 * f.h * dot(f.n, in.E * f.n);
    const Vec3 F = s * f.n;
    m.f0[0] = F.x; m.f0[1] = F.y; m.f0[2] = F.z;
    m.f0[6] = -F.x; m.f0[7] = -F.y; m.f0[8] = -F.z;
  }
  return m;
}

// R and f0 of any form by probing: f0 = kernel(V = 0), column k = f0 − kernel(e_k).
inline PairMatrix probe_matrix(Form form, const PairInput& in, const PairOptions& options) noexcept {
  PairOptions opt = options;
  opt.stresslet = false;
  auto flat = [&](const PairInput& p, double out[12]) {
    const PairOutput o = pair_lubrication(form, p, opt);
    const Vec3 v[4] = {o.F1, o.T1, o.F2, o.T2};
    for (int k = 0; k < 4; ++k) { out[3 * k] = v[k].x; out[3 * k + 1] = v[k].y; out[3 * k + 2] = v[k].z; }
  };
  PairInput base = in;
  base.U1 = base.U2 = base.w1 = base.w2 = Vec3{};
  PairMatrix m{};
  flat(base, m.f0);
  for (int k = 0; k < 12; ++k) {
    PairInput p = base;
    Vec3* slots[4] = {&p.U1, &p.w1, &p.U2, &p.w2};
    Vec3& s = *slots[k / 3];
    (k % 3 == 0 ? s.x : (k % 3 == 1 ? s.y : s.z)) = 1.0;
    double col[12];
    flat(p, col);
    for (int i = 0; i < 12; ++i) m.R[i][k] = m.f0[i] - col[i];
  }
  return m;
}

}  // namespace polylub::kernels
