// polylub engine: the bulk stress of the suspension (Batchelor 1970), by part.
//
//     σ = 2μE∞ + (1/V) [ Σ_i S_i^E + Σ_pairs (S1 + S2) − Σ_pairs sym(d ⊗ F2) ]
//
// Each engine term (term.hpp) contributes its named parts; the registry of the
// terms (terms.hpp) fixes the names and their order, which the records
// (records.hpp), the bindings, Python's rheology.PARTS, rheology.csv and the
// plots follow.  Today's parts:
//  * solvent, 2μE∞ (solvent.hpp);
//  * einstein, the one-body stresslets (1/V) Σ_i (20/3)πμ a_i³ E∞ (drag.hpp),
//    switchable (LF_DEM omits it); with it η_r → 1 + 5φ/2 as φ → 0;
//  * lubrication, the pair stresslets S1 + S2 of the core kernel at the solved
//    velocities (lubrication.hpp);
//  * contact and repulsion, −(1/V) Σ_pairs sym(d ⊗ F2) of the contact forces
//    (springs, friction and dashpots) and of the repulsion, with d = x2 − x1
//    the minimum-image separation across the Lees–Edwards boundary and F2 the
//    force on sphere 2 (contact_term.hpp).  The antisymmetric part is balanced
//    by the torques and not reported.
// All parts are dimensional (μ, lengths in units of the radii).
#pragma once

#include <array>
#include <cstddef>

#include "polylub/vec.hpp"

namespace polylub::engine {

// The most stress parts that the registered terms may declare (terms.hpp checks it).
inline constexpr std::size_t kMaxStressParts = 8;

// The stress parts by their index in the registry (terms.hpp, stress_part_table);
// names: stress_part_index.
struct StressParts {
  std::array<Sym3, kMaxStressParts> part{};

  Sym3& operator[](std::size_t k) noexcept { return part[k]; }
  const Sym3& operator[](std::size_t k) const noexcept { return part[k]; }
  // Σ over the parts, in registry order.
  Sym3 total() const noexcept {
    Sym3 s{};
    for (const Sym3& p : part) s += p;
    return s;
  }
};

}  // namespace polylub::engine
