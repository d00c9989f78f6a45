// polylub core: the isolated sphere in Stokes flow, the one-body part of the
// resistance and of the stress (Kim & Karrila 1991, §2.2 and §2.4; Batchelor &
// Green 1972 for the stresslet).  A sphere of radius a in a linear ambient
// flow v∞ = Ω∞×x + E∞·x, moving with U and ω:
//
//   F = −6πμa (U − v∞(x)),     T = −8πμa³ (ω − Ω∞),                    (S1)
//   S = (20/3)πμa³ E∞   (its stresslet: the Einstein term; independent of U, ω)   (S2)
//   V = (4/3)πa³        (its volume: the volume fraction)                        (S3)
//
// and the fluid around the spheres carries the solvent's stress (Batchelor 1970,
// eq. 4.11, the term without particles):
//
//   σ^f = 2μ E∞                                                                   (S4)
//
// The coefficients below are the ones the engine, the plugin and the tests
// use; nothing else writes them.
#pragma once

#include "resistance.hpp"

namespace polylub::single {

// 6πμa: F = −translational_drag (U − v∞)                                  (S1)
inline constexpr double translational_drag(double mu, double a) noexcept { return 6.0 * kPi * mu * a; }
// 8πμa³: T = −rotational_drag (ω − Ω∞)                                    (S1)
inline constexpr double rotational_drag(double mu, double a) noexcept { return 8.0 * kPi * mu * a * a * a; }
// (20/3)πμa³: S = einstein_stresslet E∞                                    (S2)
inline constexpr double einstein_stresslet(double mu, double a) noexcept {
  return (20.0 / 3.0) * kPi * mu * a * a * a;
}
// (4/3)π Σa³: the volume of spheres whose cubed radii sum to sum_a3       (S3)
inline constexpr double spheres_volume(double sum_a3) noexcept { return (4.0 * kPi / 3.0) * sum_a3; }
// 2μ: σ^f = solvent_stress_coefficient E∞                                  (S4)
inline constexpr double solvent_stress_coefficient(double mu) noexcept { return 2.0 * mu; }

}  // namespace polylub::single
