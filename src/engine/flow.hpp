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

#include <cmath>
#include <stdexcept>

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

namespace polylub::engine {

// An oscillatory flow of a rheometer protocol (python/polylub/protocol.py), from the phase origin t0:
//   strain oscillation (rate control):    γ(t) = γ_c + γ0 sin ω(t − t0),  γ̇(t) = γ0 ω cos ω(t − t0);
//   stress oscillation (stress control):  σ_xy(t) = σ0 sin ω(t − t0).
// The box follows γ(t) exactly under rate control; the step is at most max_dt (the caller's share of the
// period, python/polylub/simulation.py: T/steps_per_cycle), so that a cycle is resolved however small the
// amplitude (the displacement rule alone takes ~2πγ0/ℓ steps).
// The stresses of an oscillating run are recorded in units of μγ̇_u with the fixed γ̇_u = γ0ω (strain) or
// σ0/μ (stress), as the rate passes through zero twice a cycle.
struct Oscillation {
  double amplitude = 0.0;   // γ0 (rate control) or σ0 (stress control, dimensional)
  double omega = 0.0;       // ω > 0; 0: no oscillation
  double t0 = 0.0;          // the phase origin
  double strain0 = 0.0;     // γ_c, the strain at t0 (rate control)
  double max_dt = 0.0;      // the longest step

  bool active() const noexcept { return omega > 0.0; }
  double phase(double t) const noexcept { return omega * (t - t0); }
  double rate_at(double t) const noexcept { return amplitude * omega * std::cos(phase(t)); }
  double strain_at(double t) const noexcept { return strain0 + amplitude * std::sin(phase(t)); }
  double stress_at(double t) const noexcept { return amplitude * std::sin(phase(t)); }
  void validate() const {
    if (!(amplitude > 0.0) || !std::isfinite(amplitude))
      throw std::invalid_argument("amplitude: the oscillation amplitude must be finite and > 0");
    if (!(omega > 0.0) || !std::isfinite(omega)) throw std::invalid_argument("omega: must be finite and > 0");
    if (!std::isfinite(t0) || !std::isfinite(strain0)) throw std::invalid_argument("t0, strain0: must be finite");
    if (!(max_dt > 0.0) || !std::isfinite(max_dt)) throw std::invalid_argument("max_dt: must be finite and > 0");
  }
};

}  // namespace polylub::engine
