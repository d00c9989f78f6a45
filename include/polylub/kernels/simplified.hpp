// polylub: the simplified pair kernel (physics.md §3; note Eqs. 12, 18, 22,
// 71 and 73 with the errata of physics.md §5).
//
// F1 = −F2 = μ{[X_A^11 nn + Y_A^11 P]·ΔU + (Y_B^11 ω1 + Y_B^21 ω2)×n}     (Eq. 12)
// T1 = μ{Y_B^11 ΔU×n − P·(Y_C^11 ω1 + Y_C^12 ω2)}                          (Eq. 18)
// T2 = μ{Y_B^21 ΔU×n − P·(Y_C^21 ω1 + Y_C^22 ω2)}                          (Eq. 22)
// S1 = μ{G^11·ΔU − H̄·(Y_H^11 ω1 + Y_H^12 ω2)}                             (Eq. 71)
// S2 = μ{G^21·ΔU − H̄·(Y_H^21 ω1 + Y_H^22 ω2)}                             (Eq. 73)
// with ΔU = U2 − U1, lab-frame velocities; E and Ω enter only through the
// optional strain correction of the squeeze terms.
#pragma once

#include "../pair.hpp"

namespace polylub::kernels {

// The scalars of the simplified form: the two-sphere resistance functions
// (physics.md §3), as a ResistanceT whose fields X_A^11, Y_A^11, Y_B^11,
// Y_B^21, Y_C^{11,12,21,22}, X_G^{11,21}, Y_G^{11,21} and Y_H^{11,12,21,22}
// the structured evaluator below reads.
template <class T>
POLYLUB_INLINE ResistanceT<T> simplified_scalars(const T& a, const T& b, const T& xi, const PairOptions& opt) noexcept {
  return resistance(a, b, xi, opt.order, opt.pair_only, opt.stresslet ? kGroupABC | kGroupGH : kGroupABC);
}

// The pair operator of the structure (P1) (pair_operator.hpp) for the scalars
// r of any form that has it: Eqs. 12, 18, 22, 71 and 73 above.
template <class T>
POLYLUB_INLINE PairOutputT<T> structured(const PairInputT<T>& in, const PairFrameT<T>& f, const ResistanceT<T>& r,
                                         const PairOptions& opt) noexcept {
  const Vec3T<T> n = f.n;
  const Vec3T<T> dU = in.U2 - in.U1;
  const T sq = squeeze_velocity(in, f, dU, opt.strain_correction);
  const Vec3T<T> dUt = tangential(n, dU);
  const T mu = in.mu;

  PairOutputT<T> out;
  out.F1 = mu * ((r.XA11 * sq) * n + r.YA11 * dUt + cross(r.YB11 * in.w1 + r.YB21 * in.w2, n));
  out.F2 = -out.F1;
  const Vec3T<T> dUxn = cross(dU, n);
  out.T1 = mu * (r.YB11 * dUxn - tangential(n, r.YC11 * in.w1 + r.YC12 * in.w2));
  out.T2 = mu * (r.YB21 * dUxn - tangential(n, r.YC21 * in.w1 + r.YC22 * in.w2));
  if (opt.stresslet) {
    out.S1 = mu * (g_dot(r.XG11, r.YG11, n, sq, dUt) - h_dot(n, r.YH11 * in.w1 + r.YH12 * in.w2));
    out.S2 = mu * (g_dot(r.XG21, r.YG21, n, sq, dUt) - h_dot(n, r.YH21 * in.w1 + r.YH22 * in.w2));
  }
  return out;
}

template <class T>
POLYLUB_INLINE PairOutputT<T> simplified(const PairInputT<T>& in, const PairOptions& opt) noexcept {
  const PairFrameT<T> f = make_frame(in, opt);
  return structured(in, f, simplified_scalars(in.a, in.b, f.xi, opt), opt);
}

}  // namespace polylub::kernels
