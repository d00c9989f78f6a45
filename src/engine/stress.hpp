// polylub engine: the bulk stress of the suspension (Batchelor 1970).
//
//     σ = 2μE∞ + (1/V) [ Σ_i S_i^E + Σ_pairs (S1 + S2) − Σ_pairs sym(d ⊗ F2) ]
//
//  * 2μE∞: the solvent;
//  * S_i^E = (20/3)πμ a_i³ E∞: the one-body (Einstein) stresslet, switchable
//    (LF_DEM omits it); with it η_r → 1 + 5φ/2 as φ → 0;
//  * S1 + S2: the pair lubrication stresslets of the core kernel at the solved
//    velocities (lubrication.hpp);
//  * −sym(d ⊗ F2): the virial of the contact forces (springs, friction and
//    dashpot) and, separately, of the repulsion, with d = x2 − x1 the
//    minimum-image separation across the Lees–Edwards boundary and F2 the
//    force on sphere 2 (contact.hpp, pair_virial_sym).  Its antisymmetric part
//    is balanced by the torques and not reported.
// All parts are dimensional (μ, lengths in units of the radii); `in_units`
// divides by μγ̇.
#pragma once

#include <cmath>

#include "polylub/resistance.hpp"
#include "polylub/single.hpp"
#include "polylub/vec.hpp"

namespace polylub::engine {

struct StressParts {
  Sym3 solvent, einstein, lubrication, contact, repulsion;

  Sym3 hydrodynamic() const noexcept { return solvent + einstein + lubrication; }
  Sym3 total() const noexcept { return hydrodynamic() + contact + repulsion; }
  StressParts scaled(double c) const noexcept {
    return {c * solvent, c * einstein, c * lubrication, c * contact, c * repulsion};
  }
};

// The parts by name, in the order of the outputs: the one list that the
// records (records.hpp), the bindings and Python's rheology.PARTS follow.
struct StressPartName {
  const char* name;
  Sym3 StressParts::*part;
};
inline constexpr StressPartName kStressParts[] = {
    {"solvent", &StressParts::solvent},         {"einstein", &StressParts::einstein},
    {"lubrication", &StressParts::lubrication}, {"contact", &StressParts::contact},
    {"repulsion", &StressParts::repulsion},
};

inline Sym3 solvent_stress(double mu, const Sym3& E) noexcept { return (2.0 * mu) * E; }
// (1/V) Σ_i S_i, S_i the Einstein stresslet of single.hpp (S2), linear in a_i³.
inline Sym3 einstein_stress(double mu, double sum_a3, double volume, const Sym3& E) noexcept {
  return (single::einstein_stresslet(mu, 1.0) * sum_a3 / volume) * E;
}

}  // namespace polylub::engine
