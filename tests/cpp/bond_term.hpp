// An engine term added for the tests only, in the way a new term is added: its
// header (this one, a pure evaluator of term.hpp) and one registration row
// (POLYLUB_EXTRA_TERMS, instead of a row in src/engine/terms.hpp), and its
// tests (test_term_registry.cpp).
//
// A harmonic bond between the two spheres of every interacting pair, with its
// rest length at contact: the force on sphere 2 is
//     F2 = −k (r − a1 − a2) n,   n = d/r,   F1 = −F2,
// a rate-independent source (b0) with no resistance, and its stress part
// "bond" is the pair virial −(1/V) Σ_pairs sym(d ⊗ F2) (Batchelor 1970).
#pragma once

#include <array>
#include <vector>

#include "engine/term.hpp"
#include "polylub/contact.hpp"

namespace polylub::engine {

// The bond stiffness of the tests (a test term has no option row).
inline double& bond_stiffness() {
  static double k = 0.0;
  return k;
}

class BondTerm final : public Term {
 public:
  static constexpr const char* kName = "bond";
  static constexpr std::array<StressPartDecl, 1> kStressParts{{{"bond", "bond"}}};
  static constexpr std::array<const char*, 1> kForceParts{{"bond"}};

  explicit BondTerm(double k) : k_(k) {}
  const char* name() const noexcept override { return kName; }
  void prepare(const TermSetup& s) override {
    bonds_.resize(s.near.size());
    for (std::size_t k = 0; k < s.near.size(); ++k) {
      const NearPair& q = s.near[k];
      bonds_[k] = {static_cast<std::size_t>(q.i), static_cast<std::size_t>(q.j), (-k_ * (q.r - s.a[q.i] - s.a[q.j]) / q.r) * q.d};
    }
  }
  void add_to(BlockMatrix&, double* b0, double*, int) const override {
    for (const Bond& b : bonds_) {
      const double f[3] = {b.F2.x, b.F2.y, b.F2.z};
      for (int c = 0; c < 3; ++c) {
        b0[6 * b.i + c] -= f[c];
        b0[6 * b.j + c] += f[c];
      }
    }
  }
  void stress(const TermSolution& s, Sym3* out) const override {
    out[0] = Sym3{};
    if (!s.sources) return;
    for (std::size_t k = 0; k < bonds_.size(); ++k) out[0] += contact::pair_virial_sym(s.near[k].d, bonds_[k].F2);
    out[0] = (1.0 / s.volume) * out[0];
  }
  void particle_stress(const TermSolution& s, std::vector<Sym3>* out) const override {
    share_pairs(s.near, s.U.size(), out[0],
                [&](std::size_t k) { return s.sources ? contact::pair_virial_sym(s.near[k].d, bonds_[k].F2) : Sym3{}; });
  }
  void forces(const TermSolution& s, std::vector<Vec3>* F, std::vector<Vec3>* T) const override {
    F[0].assign(s.U.size(), Vec3{});
    T[0].assign(s.U.size(), Vec3{});
    for (const Bond& b : bonds_) {
      F[0][b.i] -= b.F2;
      F[0][b.j] += b.F2;
    }
  }

 private:
  struct Bond {
    std::size_t i, j;
    Vec3 F2;  // on j
  };
  double k_;
  std::vector<Bond> bonds_;
};

}  // namespace polylub::engine

// Its registration: built with the stiffness of the tests.
#define POLYLUB_EXTRA_TERMS(X) X(BondTerm, (bond_stiffness()))
