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
//
// This is the structure (P1) of the simplified form (simplified.hpp,
// `structured`) with the scalars
//   Y_B^11 = Y_B^21 = −a Y_A,
//   Y_C^11 = Y_C^22 = a² Y_A + (3/2) Y_C^12,   Y_C^12 = Y_C^21 = a² Y_A − (3/2) Y_C^12,
// (the right-hand sides with the two-sphere Y_A, Y_C^12 of radius a), so the
// engine assembles it in compact form, as it does the simplified form.
#pragma once

#include "../pair.hpp"
#include "simplified.hpp"

namespace polylub::kernels {

// The scalars of (P1) for the Ball–Melrose form (above); a = b.
template <class T>
POLYLUB_INLINE ResistanceT<T> ball_melrose_scalars(const T& a, const T& b, const T& xi, const PairOptions& opt) noexcept {
  (void)b;
  ResistanceT<T> r = resistance(a, a, xi, opt.order, opt.pair_only, opt.stresslet ? kGroupABC | kGroupGH : kGroupABC);
  const T YA = r.YA11, YC = r.YC12;
  r.YB11 = r.YB21 = -(a * YA);
  r.YC11 = r.YC22 = (a * a * YA) + 1.5 * YC;
  r.YC12 = r.YC21 = (a * a * YA) - 1.5 * YC;
  return r;
}

template <class T>
POLYLUB_INLINE PairOutputT<T> ball_melrose(const PairInputT<T>& in, const PairOptions& opt) noexcept {
  const PairFrameT<T> f = make_frame(in, opt);
  return structured(in, f, ball_melrose_scalars(in.a, in.a, f.xi, opt), opt);
}

}  // namespace polylub::kernels
