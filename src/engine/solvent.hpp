// polylub engine: the solvent's stress, 2μE∞ (include/polylub/single.hpp, (S4); stress.hpp).
// A term with no resistance and no source: the fluctuation unknowns
// (state.hpp) do not load the solvent's mean stress.
#pragma once

#include <array>
#include <vector>

#include "engine/term.hpp"
#include "polylub/single.hpp"

namespace polylub::engine {

inline Sym3 solvent_stress(double mu, const Sym3& E) noexcept { return single::solvent_stress_coefficient(mu) * E; }

class SolventTerm final : public Term {
 public:
  static constexpr const char* kName = "solvent";
  static constexpr std::array<StressPartDecl, 1> kStressParts{{{"solvent", "hydrodynamic"}}};
  static constexpr std::array<const char*, 0> kForceParts{};

  explicit SolventTerm(double mu) : mu_(mu) {}

  const char* name() const noexcept override { return kName; }
  void prepare(const TermSetup& s) override { unit_ = s.unit; }
  void add_to(BlockMatrix&, double*, double*, int) const override {}
  void stress(const TermSolution& s, Sym3* out) const override {
    out[0] = solvent_stress(mu_, unit_.at(s.rate).strain_rate());
  }
  void particle_stress(const TermSolution&, std::vector<Sym3>* out) const override { out[0].clear(); }
  void forces(const TermSolution&, std::vector<Vec3>*, std::vector<Vec3>*) const override {}

 private:
  double mu_;
  LinearFlow unit_{};
};

}  // namespace polylub::engine
