// polylub: the equal-sphere form of Ball & Melrose (1997) as derived in the
// note, §IV.A: the force of Eq. 25 and the torques below it,
//   F1 = −F2 = μ{[X_A nn + Y_A P]·ΔU − a Y_A (ω1 + ω2)×n}                  (Eq. 25)
//   T1 = μ{−a Y_A ΔU×n − a² Y_A P·(ω1+ω2) − (3/2) Y_C^12 P·(ω1−ω2)}        (§IV.A)
//   T2 = μ{−a Y_A ΔU×n − a² Y_A P·(ω1+ω2) + (3/2) Y_C^12 P·(ω1−ω2)}        (§IV.A)
// and the equal-sphere limit of the stresslets, Eqs. 71 and 73 at a = b:
//   S1 = μ{G^11·ΔU − H̄·(Y_H^11 ω1 + Y_H^12 ω2)},  S2 = μ{G^21·ΔU − H̄·(Y_H^21 ω1 + Y_H^22 ω2)}
// (at leading and log order G^21 = G^11, Y_H^11 = Y_H^22 = a²Y_A/5 and
// Y_H^12 = Y_H^21 = 4a²Y_A/5).  The caller guarantees a = b.  At order "full"
// the same expressions are evaluated with the full-order scalars.
#pragma once

#include "../pair.hpp"

namespace polylub::kernels {

template <class T>
POLYLUB_INLINE PairOutputT<T> ball_melrose(const PairInputT<T>& in, const PairOptions& opt) noexcept {
  const PairFrameT<T> f = make_frame(in, opt);
  const ResistanceT<T> r = resistance(in.a, in.a, f.xi, opt.order, opt.pair_only,
                                              opt.stresslet ? kGroupABC | kGroupGH : kGroupABC);
  const T a = in.a, XA = r.XA11, YA = r.YA11, YC12 = r.YC12, mu = in.mu;
  const Vec3T<T> n = f.n;
  const Vec3T<T> dU = in.U2 - in.U1;
  const T sq = squeeze_velocity(in, f, dU, opt.strain_correction);
  const Vec3T<T> dUt = tangential(n, dU);
  const Vec3T<T> wsum = in.w1 + in.w2, wdiff = in.w1 - in.w2;

  PairOutputT<T> out;
  out.F1 = mu * ((XA * sq) * n + YA * dUt - (a * YA) * cross(wsum, n));
  out.F2 = -out.F1;
  const Vec3T<T> common = -(a * YA) * cross(dU, n) - (a * a * YA) * tangential(n, wsum);
  const Vec3T<T> spin = (1.5 * YC12) * tangential(n, wdiff);
  out.T1 = mu * (common - spin);
  out.T2 = mu * (common + spin);
  if (opt.stresslet) {
    out.S1 = mu * (g_dot(r.XG11, r.YG11, n, sq, dUt) - h_dot(n, r.YH11 * in.w1 + r.YH12 * in.w2));
    out.S2 = mu * (g_dot(r.XG21, r.YG21, n, sq, dUt) - h_dot(n, r.YH21 * in.w1 + r.YH22 * in.w2));
  }
  return out;
}

}  // namespace polylub::kernels
