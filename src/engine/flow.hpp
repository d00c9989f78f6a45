// polylub engine: the imposed linear flow.
//
//     v∞(x) = γ̇ (E·x + Ω×x),   Ω∞ = γ̇ Ω,   E∞ = γ̇ E,
//
// with E (symmetric, traceless) and Ω (the fluid's angular velocity, half the
// vorticity) the flow's shape at unit rate, and γ̇ its rate.  The box decides
// the shape (box.hpp, `LeesEdwardsBox::flow`: simple shear, E_xy = 1/2,
// Ω = −e_z/2, so v∞ = γ̇ y e_x); the terms, the integrator and the stress
// take the flow as given and assume no shape of it.  Relative velocities are
// affine: v∞(x + d) − v∞(x) = v∞(d).
#pragma once

#include "polylub/vec.hpp"

namespace polylub::engine {

struct LinearFlow {
  Sym3 E{};       // strain rate at unit rate
  Vec3 W{};       // angular velocity at unit rate
  double rate = 0.0;

  Vec3 velocity(const Vec3& x) const noexcept { return rate * (E * x + cross(W, x)); }
  // Velocity of the point x2 = x1 + d relative to x1.
  Vec3 relative_velocity(const Vec3& d) const noexcept { return velocity(d); }
  Vec3 omega() const noexcept { return rate * W; }
  Sym3 strain_rate() const noexcept { return rate * E; }
  // The same shape at another rate.
  LinearFlow at(double r) const noexcept { return {E, W, r}; }
  // σ : E, the stress conjugate to the flow's shape (simple shear: σ_xy), the
  // target of stress control.
  double conjugate(const Sym3& s) const noexcept {
    return s.xx * E.xx + s.yy * E.yy + s.zz * E.zz + 2.0 * (s.xy * E.xy + s.xz * E.xz + s.yz * E.yz);
  }
};

}  // namespace polylub::engine
