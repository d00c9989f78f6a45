// polylub: the pair resistance matrix of a kernel, for implicit (force-balance)
// solvers.  Every form is affine in the four velocities V = (U1, ω1, U2, ω2):
//
//     (F1, T1, F2, T2) = −R·V + f0,
//
// R is the 12×12 pair resistance and f0 the velocity-independent part (strain
// and rotation of the imposed flow, the strain correction, one-body terms at
// order "full").  `simplified_matrix` writes R of the simplified form from
// the core's pair operator (pair_operator.hpp) and the scalars of physics.md §3
// (f0 = strain correction only);
// `probe_matrix` builds R and f0 of any form from 13 kernel evaluations, and is
// what the tests compare the closed form against.
#pragma once

#include "../lubrication.hpp"
#include "../pair_operator.hpp"

namespace polylub::kernels {

struct PairMatrix {
  double R[12][12];  // rows (F1, T1, F2, T2), columns (U1, ω1, U2, ω2)
  double f0[12];
};


// Closed-form R of the simplified kernel (physics.md §3 / note Eqs. 12, 18, 22):
// the blocks of the core's pair operator (pair_operator.hpp, P1) with the
// form's scalars ×μ.  The matrix is symmetric (reciprocity).
inline PairMatrix simplified_matrix(const PairInput& in, const PairOptions& opt) noexcept {
  const PairFrameT<double> f = make_frame(in, opt);
  const Resistance r = resistance(in.a, in.b, f.xi, opt.order, opt.pair_only, kGroupABC);
  const double mu = in.mu;
  CompactPair c;
  c.n = f.n;
  c.XA = mu * r.XA11; c.YA = mu * r.YA11; c.YB11 = mu * r.YB11; c.YB21 = mu * r.YB21;
  c.YC12 = mu * r.YC12; c.YC21 = mu * r.YC21;
  Block6 D1{}, D2{};
  add_diagonal_block(D1, c, mu * r.YC11, mu * r.YC22, true);
  add_diagonal_block(D2, c, mu * r.YC11, mu * r.YC22, false);
  const Block6 blocks[2][2] = {{D1, coupling_block(c, false)}, {coupling_block(c, true), D2}};
  PairMatrix m{};
  for (int al = 0; al < 2; ++al)
    for (int be = 0; be < 2; ++be)
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) m.R[6 * al + i][6 * be + j] = blocks[al][be][6 * i + j];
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
