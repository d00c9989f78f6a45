// polylub engine: what an engine term is (HOOMD's force computes, in the
// inertialess form of dynamics.hpp).
//
// A term is a pure evaluator of one piece of physics at one configuration.
// The force balance (dynamics.hpp) knows terms only through this interface:
//
//   prepare   its per-configuration data, from the pairs and the radii;
//   add_to    its implicit part, the resistance R into the matrix, and its
//             explicit part, the sources: b1 per unit rate (the forces of the
//             affine motion) and b0 independent of the rate (springs,
//             repulsion), so that Σ_terms (−R·V + γ̇ b1 + b0) = 0;
//   stress    its parts of the bulk stress at a solution, dimensional and per
//             unit volume (Batchelor 1970; stress.hpp);
//   particle_stress, forces   the same by body (diagnostics, GSD frames);
//   name      and the names of its stress and force parts (terms.hpp).
//
// A term whose matrix or sources change over the contact set's passes says so
// (per_pass); the others are assembled once per configuration.  Each term
// states the matrix layout that it can be stored in: symmetric pair blocks,
// and the compact form of pair_operator.hpp (n and the (P1) scalars per pair).
// The registry of the terms, their parts and their order: terms.hpp.
#pragma once

#include <cstddef>
#include <vector>

#include "engine/flow.hpp"
#include "engine/history.hpp"
#include "engine/neighbors.hpp"
#include "engine/resistance_matrix.hpp"
#include "polylub/vec.hpp"

namespace polylub::engine {

// One configuration, as the terms are prepared at it.
struct TermSetup {
  const std::vector<NearPair>& near;  // the interacting pairs, in list order
  const double* a;                    // radii
  std::size_t bodies;
  double volume;                      // of the box
  const LinearFlow& unit;             // the imposed flow per unit rate (flow.hpp, from the box)
  const HistoryList& base;            // the pair histories the step started from
  const KinematicsList* kin;          // to carry them over dt (null: keep them as they are)
  double dt;
  double dt_next;                     // the step the implicit springs are taken over
  int threads;
};

// A solution of the balance at the prepared configuration.
struct TermSolution {
  const std::vector<NearPair>& near;
  const double* a;
  const std::vector<Vec3>& U;  // fluctuation velocities (state.hpp)
  const std::vector<Vec3>& w;
  double rate;                 // γ̇ of the imposed flow
  bool sources;                // with the rate-independent forces (b0: springs, repulsion); false under
                               // stress control's σ per unit rate (dynamics.hpp)
  double volume;
  int threads;
};

// A stress part that a term declares: its name and the group of the
// rheology's split (python/polylub/rheology.py GROUPS: hydrodynamic, contact,
// repulsion).
struct StressPartDecl {
  const char* name;
  const char* group;
};

class Term {
 public:
  virtual ~Term() = default;
  virtual const char* name() const noexcept = 0;

  virtual void prepare(const TermSetup& s) = 0;
  // The matrix or the sources change over the contact set's passes.
  virtual bool per_pass() const noexcept { return false; }
  // The layouts that its resistance can be stored in (resistance_matrix.hpp).
  virtual bool symmetric() const noexcept { return true; }
  virtual bool compact() const noexcept { return true; }
  // Its resistance into A (whose pairs are the prepared `near`, finalized) and
  // its sources into b0 and b1 (length 6N each).
  virtual void add_to(BlockMatrix& A, double* b0, double* b1, int threads) const = 0;

  // Sets each of its stress parts (terms.hpp) at the solution: out[0..parts).
  virtual void stress(const TermSolution& s, Sym3* out) const = 0;
  // Sets each of its parts' per-body stresslets (pair parts shared equally
  // between the two bodies); the sum over bodies, divided by the volume, is
  // `stress` at rate s.rate with the sources.  A part without a per-body form
  // (the solvent's) is left empty.
  virtual void particle_stress(const TermSolution& s, std::vector<Sym3>* out) const = 0;
  // Sets the force and torque on every body of each of its force parts.
  virtual void forces(const TermSolution& s, std::vector<Vec3>* F, std::vector<Vec3>* T) const = 0;
};

// Half of a pair's stresslet to each of its bodies (particle_stress).
template <class PairPart>
void share_pairs(const std::vector<NearPair>& near, std::size_t bodies, std::vector<Sym3>& out, PairPart part) {
  out.assign(bodies, Sym3{});
  for (std::size_t k = 0; k < near.size(); ++k) {
    const Sym3 s = 0.5 * part(k);
    out[near[k].i] += s;
    out[near[k].j] += s;
  }
}

}  // namespace polylub::engine
