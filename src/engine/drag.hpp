// polylub engine: one-body Stokes drag (the isolated-sphere resistance of
// include/polylub/single.hpp, (S1)), in the fluctuation unknowns:
//     F_i = −6πμ a_i U'_i,   T_i = −8πμ a_i³ ω'_i.
//
// In the fluctuation unknowns (state.hpp) it is a diagonal resistance with no
// source.  Its stresslet is the Einstein one, (20/3)πμ a_i³ E∞ (single.hpp,
// (S2)): the isolated sphere's G and H vanish, so it does not depend on U', ω'.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "engine/parallel.hpp"
#include "engine/term.hpp"
#include "polylub/single.hpp"
#include "polylub/vec.hpp"

namespace polylub::engine {

// (1/V) Σ_i S_i^E with S_i^E = (20/3)πμ a_i³ E (single.hpp, (S2)), linear in a_i³.
inline Sym3 einstein_stress(double mu, double sum_a3, double volume, const Sym3& E) noexcept {
  return (single::einstein_stresslet(mu, 1.0) * sum_a3 / volume) * E;
}

class DragTerm final : public Term {
 public:
  static constexpr const char* kName = "drag";
  static constexpr std::array<StressPartDecl, 1> kStressParts{{{"einstein", "hydrodynamic"}}};
  static constexpr std::array<const char*, 1> kForceParts{{"drag"}};

  // einstein: report the one-body stresslet (DynamicsParams::einstein).
  DragTerm(double mu, bool einstein) : mu_(mu), einstein_(einstein) {}
  double mu() const noexcept { return mu_; }
  double translational(double a) const noexcept { return single::translational_drag(mu_, a); }
  double rotational(double a) const noexcept { return single::rotational_drag(mu_, a); }

  const char* name() const noexcept override { return kName; }
  void prepare(const TermSetup& s) override {
    a_ = s.a;
    n_ = s.bodies;
    unit_ = s.unit;
    sum_a3_ = 0.0;
    for (std::size_t i = 0; i < n_; ++i) sum_a3_ += a_[i] * a_[i] * a_[i];
  }
  void add_to(BlockMatrix& A, double*, double*, int threads) const override { add_to(A, a_, threads); }
  // The diagonal resistance of radii a into A.
  void add_to(BlockMatrix& A, const double* a, int threads) const {
    par_for(A.bodies(), threads, [&](std::size_t b) {
      Block6& D = A.diag(b);
      const double t = translational(a[b]), r = rotational(a[b]);
      for (int k = 0; k < 3; ++k) {
        D[7 * k] += t;
        D[7 * (k + 3)] += r;
      }
    });
  }

  void stress(const TermSolution& s, Sym3* out) const override {
    out[0] = einstein_ ? einstein_stress(mu_, sum_a3_, s.volume, unit_.at(s.rate).strain_rate()) : Sym3{};
  }
  void particle_stress(const TermSolution& s, std::vector<Sym3>* out) const override {
    out[0].assign(n_, Sym3{});
    if (!einstein_) return;
    const Sym3 E = unit_.at(s.rate).strain_rate();
    for (std::size_t i = 0; i < n_; ++i) out[0][i] = single::einstein_stresslet(mu_, a_[i]) * E;
  }
  void forces(const TermSolution& s, std::vector<Vec3>* F, std::vector<Vec3>* T) const override {
    forces(s.a, s.U, s.w, F[0], T[0]);
  }
  void forces(const double* a, const std::vector<Vec3>& U, const std::vector<Vec3>& w, std::vector<Vec3>& F,
              std::vector<Vec3>& T) const {
    F.resize(U.size());
    T.resize(U.size());
    for (std::size_t i = 0; i < U.size(); ++i) {
      F[i] = (-translational(a[i])) * U[i];
      T[i] = (-rotational(a[i])) * w[i];
    }
  }

 private:
  double mu_;
  bool einstein_;
  const double* a_ = nullptr;
  std::size_t n_ = 0;
  double sum_a3_ = 0.0;
  LinearFlow unit_{};
};

}  // namespace polylub::engine
