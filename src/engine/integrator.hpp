// polylub engine: time integration of the positions, with an adaptive step.
//
// dx_i/dt = v∞(x_i) + U'_i = γ̇ y_i e_x + U'_i,  dγ/dt = γ̇,  dθ_i/dt = ω_i.
//
//  * Explicit Euler: x_{n+1} = x_n + dt·v(x_n).  One solve per step.
//  * Predictor–corrector (Heun, 2nd order; LF_DEM's scheme):
//      x* = x_n + dt·v(x_n),  x_{n+1} = x_n + ½dt·(v(x_n) + v(x*)),
//    two solves per step (the contact springs are carried the same way,
//    simulation.hpp).
//  * Adaptive step: the largest non-affine displacement of a step is limited,
//      dt·max(max_i |U'_i|, max_contacts |v_slip|) ≤ c·ℓ·a_min,
//    (LF_DEM's disp_max criterion, c = `max_displacement`, ℓ = `step_length`), and the strain of
//    a step by |γ̇| dt ≤ `max_strain_step`.  A fixed dt > 0 overrides both.
// The predictor is not wrapped into the box: v∞(x*) is then the flow along
// the continuous trajectory; the final positions are wrapped (the
// fluctuation velocities are periodic and need no shift, state.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/state.hpp"

namespace polylub::engine {

enum class Scheme : int { euler = 0, predictor_corrector = 1 };

struct IntegratorParams {
  Scheme scheme = Scheme::euler;
  double dt = 0.0;                // > 0: fixed time step
  double max_displacement = 1.0;  // c: largest non-affine displacement c·ℓ·a_min per step
  double step_length = 1e-3;      // ℓ: the displacement scale of the adaptive step, units of a_min
  double max_strain_step = 1e-2;  // largest |γ̇| dt per step

};

// Largest |U'_i|.
inline double max_speed(const std::vector<Vec3>& U) noexcept {
  double v = 0.0;
  for (const Vec3& u : U) v = std::max(v, dot(u, u));
  return std::sqrt(v);
}

// The step for velocities with largest non-affine speed vmax (translation or
// sliding) at shear rate γ̇, displacement scale `length` = ℓ·a_min.
inline double choose_dt(const IntegratorParams& p, double vmax, double rate, double length) noexcept {
  if (p.dt > 0.0) return p.dt;
  double dt = std::numeric_limits<double>::infinity();
  if (vmax > 0.0) dt = p.max_displacement * length / vmax;
  if (rate != 0.0) dt = std::min(dt, p.max_strain_step / std::fabs(rate));
  if (!std::isfinite(dt)) dt = p.max_strain_step;  // nothing moves and no shear: any step
  return dt;
}

// y = x + dt·(v∞(x) + U') in the imposed flow (positions left unwrapped).
inline void euler_move(const std::vector<Vec3>& x, const std::vector<Vec3>& U, const LinearFlow& flow, double dt,
                       std::vector<Vec3>& y) {
  y.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) y[i] = x[i] + dt * (flow.velocity(x[i]) + U[i]);
}

// y = x + ½dt·(v(x) + v(xs)), v(x) = v∞(x) + U' in flow f, v(xs) = v∞(xs) + U's in flow fs.
inline void heun_move(const std::vector<Vec3>& x, const std::vector<Vec3>& U, const LinearFlow& f,
                      const std::vector<Vec3>& xs, const std::vector<Vec3>& Us, const LinearFlow& fs, double dt,
                      std::vector<Vec3>& y) {
  y.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    y[i] = x[i] + (0.5 * dt) * (f.velocity(x[i]) + U[i] + fs.velocity(xs[i]) + Us[i]);
}

}  // namespace polylub::engine
