// polylub engine: the state of a sheared suspension and the imposed flow.
//
// Velocities are stored as FLUCTUATIONS about the imposed simple shear
// (docs/engine.md §2):
//
//     U'_i = U_i − v∞(x_i),   ω'_i = ω_i − Ω∞,   v∞(x) = γ̇ y e_x,  Ω∞ = −γ̇/2 e_z.
//
// Under Lees–Edwards sliding images (box.hpp) the image of j shifted by ky
// periods in y moves with U_j + ky γ̇ Ly e_x and sits at y_j + ky Ly, so its
// fluctuation velocity is U'_j: fluctuations are periodic, and a pair needs
// only its minimum-image separation d (the affine relative velocity of the
// image is γ̇ d_y e_x).  The lab-frame velocity is recovered with
// `lab_velocity`.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/box.hpp"
#include "polylub/single.hpp"
#include "polylub/vec.hpp"

namespace polylub::engine {


struct State {
  LeesEdwardsBox box{1.0, 1.0, 1.0};
  std::vector<Vec3> x;       // centres, wrapped into the primary box after every step
  std::vector<double> a;     // radii (fixed)
  std::vector<Vec3> U, w;    // fluctuation velocities U − v∞(x), ω − Ω∞ of the last solve
  std::vector<Vec3> angle;   // ∫ ω dt (lab-frame angular displacement; exact for a fixed axis)
  double shear_rate = 0.0;   // γ̇ of the last solve (rate control: the imposed one)
  double time = 0.0;
  std::int64_t step = 0;

  std::size_t size() const noexcept { return x.size(); }
  double strain() const noexcept { return box.strain(); }
  double volume_fraction() const noexcept {
    double v = 0.0;
    for (double r : a) v += r * r * r;
    return single::spheres_volume(v) / box.volume();
  }
  Vec3 lab_velocity(std::size_t i) const noexcept { return U[i] + box.flow(shear_rate).velocity(x[i]); }
  Vec3 lab_omega(std::size_t i) const noexcept { return w[i] + box.flow(shear_rate).omega(); }
};

// Builds a state from positions (wrapped into the box here) and radii.
// Throws std::invalid_argument naming the offending argument.
inline State make_state(const std::vector<Vec3>& positions, const std::vector<double>& radii, const Vec3& box_lengths,
                        double strain = 0.0) {
  if (positions.size() != radii.size())
    throw std::invalid_argument("positions: " + std::to_string(positions.size()) + " centres for " +
                                std::to_string(radii.size()) + " radii");
  if (positions.empty()) throw std::invalid_argument("radii: need at least one sphere");
  for (std::size_t i = 0; i < radii.size(); ++i)
    if (!(radii[i] > 0.0) || !std::isfinite(radii[i]))
      throw std::invalid_argument("radii: radius " + std::to_string(i) + " must be finite and > 0, got " +
                                  std::to_string(radii[i]));
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!std::isfinite(positions[i].x) || !std::isfinite(positions[i].y) || !std::isfinite(positions[i].z))
      throw std::invalid_argument("positions: centre " + std::to_string(i) + " is not finite");
  if (!(box_lengths.x > 0 && box_lengths.y > 0 && box_lengths.z > 0) || !std::isfinite(box_lengths.x) ||
      !std::isfinite(box_lengths.y) || !std::isfinite(box_lengths.z))
    throw std::invalid_argument("box: lengths must be finite and > 0");
  State s;
  s.box = LeesEdwardsBox(box_lengths, strain);
  s.x = positions;
  for (Vec3& p : s.x) s.box.wrap(p);
  s.a = radii;
  s.U.assign(s.x.size(), Vec3{});
  s.w.assign(s.x.size(), Vec3{});
  s.angle.assign(s.x.size(), Vec3{});
  return s;
}

}  // namespace polylub::engine
