// The tests' reference for a form's pair matrix: R and f0 from 13 evaluations
// of its kernel, f0 = kernel(V = 0), column k = f0 − kernel(e_k).  Independent
// of the closed forms of include/polylub/kernels/pair_matrix.hpp.
#pragma once

#include "polylub/kernels/pair_matrix.hpp"

namespace polylub::reference {

inline kernels::PairMatrix probe_matrix(Form form, const PairInput& in, const PairOptions& options) {
  PairOptions opt = options;
  opt.stresslet = false;
  auto flat = [&](const PairInput& p, double out[12]) {
    const PairOutput o = pair_lubrication(form, p, opt);
    const Vec3 v[4] = {o.F1, o.T1, o.F2, o.T2};
    for (int k = 0; k < 4; ++k) { out[3 * k] = v[k].x; out[3 * k + 1] = v[k].y; out[3 * k + 2] = v[k].z; }
  };
  PairInput base = in;
  base.U1 = base.U2 = base.w1 = base.w2 = Vec3{};
  kernels::PairMatrix m{};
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

}  // namespace polylub::reference
