// polylub engine: the registry of the engine terms (term.hpp), in the spirit
// of HOOMD's `forces=[...]`.
//
// One row per term: its type and the arguments it is built with from the run's
// parameters p (TermParams).  The order of the rows is the order in which the
// terms are prepared and assembled, and the order of their stress parts in the
// records, rheology.csv and Python's rheology.PARTS (records.hpp).  A term
// declares in its header its name (kName), its stress parts with their groups
// (kStressParts) and its force parts (kForceParts).
//
// Adding a term: its header with the pure evaluator, one row here (or, for a
// build that adds terms without touching this file, as the tests do, a header
// that defines POLYLUB_EXTRA_TERMS(X) and is included first: tests/cpp/
// tether_term.hpp), and its tests.  The records, the bindings (stress parts,
// per-body stresslets and forces by name), the CSV columns and the plots follow.
#pragma once

#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "engine/contact_term.hpp"
#include "engine/drag.hpp"
#include "engine/dynamics_params.hpp"
#include "engine/lubrication.hpp"
#include "engine/solvent.hpp"
#include "engine/stress.hpp"
#include "engine/term.hpp"

namespace polylub::engine {

// What the terms are built from: the run's parameters (simulation_params.hpp).
struct TermParams {
  const DynamicsParams& dynamics;
  const LubricationParams& lubrication;
  const contact::ContactParams& contact;
  const ContactSolveParams& contact_solve;
};

#define POLYLUB_ENGINE_TERMS(X)                        \
  X(SolventTerm, (p.lubrication.mu))                   \
  X(DragTerm, (p.lubrication.mu, p.dynamics.einstein)) \
  X(LubricationTerm, (p.lubrication))                  \
  X(ContactTerm, (p.contact, p.contact_solve))
#ifndef POLYLUB_EXTRA_TERMS
#define POLYLUB_EXTRA_TERMS(X)
#endif

struct TermInfo {
  const char* name;
  const StressPartDecl* stress;
  std::size_t stress_count;
  const char* const* force;
  std::size_t force_count;
  std::unique_ptr<Term> (*make)(const TermParams&);
};

inline const std::vector<TermInfo>& term_registry() {
  static const std::vector<TermInfo> t = {
#define POLYLUB_TERM_ROW(T, ARGS)                                                                       \
  TermInfo{T::kName, T::kStressParts.data(), T::kStressParts.size(), T::kForceParts.data(),             \
           T::kForceParts.size(), [](const TermParams& p) -> std::unique_ptr<Term> {                    \
             (void)p;                                                                                   \
             return std::make_unique<T> ARGS;                                                           \
           }},
      POLYLUB_ENGINE_TERMS(POLYLUB_TERM_ROW) POLYLUB_EXTRA_TERMS(POLYLUB_TERM_ROW)
#undef POLYLUB_TERM_ROW
  };
  return t;
}

// The stress parts of all terms, in registry order, and the first part of each term.
struct StressPartInfo {
  const char* name;
  const char* group;
  std::size_t term;  // its row in term_registry()
};
struct PartTable {
  std::vector<StressPartInfo> stress;
  std::vector<std::size_t> stress_offset;  // per term
  std::vector<const char*> force;          // the force parts, in registry order
  std::vector<std::size_t> force_offset;   // per term
};
inline const PartTable& part_table() {
  static const PartTable t = [] {
    PartTable o;
    const std::vector<TermInfo>& reg = term_registry();
    for (std::size_t k = 0; k < reg.size(); ++k) {
      o.stress_offset.push_back(o.stress.size());
      o.force_offset.push_back(o.force.size());
      for (std::size_t q = 0; q < reg[k].stress_count; ++q) {
        for (const StressPartInfo& s : o.stress)
          if (std::string_view(s.name) == reg[k].stress[q].name)
            throw std::logic_error(std::string("engine terms: the stress part '") + s.name + "' is declared twice");
        o.stress.push_back({reg[k].stress[q].name, reg[k].stress[q].group, k});
      }
      for (std::size_t q = 0; q < reg[k].force_count; ++q) {
        for (const char* f : o.force)
          if (std::string_view(f) == reg[k].force[q])
            throw std::logic_error(std::string("engine terms: the force part '") + f + "' is declared twice");
        o.force.push_back(reg[k].force[q]);
      }
    }
    if (o.stress.size() > kMaxStressParts)
      throw std::logic_error("engine terms: more stress parts than kMaxStressParts (stress.hpp)");
    return o;
  }();
  return t;
}

// The index of a stress part by name (std::out_of_range naming it when there is none).
inline std::size_t stress_part_index(std::string_view name) {
  const std::vector<StressPartInfo>& s = part_table().stress;
  for (std::size_t k = 0; k < s.size(); ++k)
    if (name == s[k].name) return k;
  throw std::out_of_range("stress part '" + std::string(name) + "': no registered term declares it");
}

// One instance of every registered term, in registry order.
inline std::vector<std::unique_ptr<Term>> make_terms(const TermParams& p) {
  std::vector<std::unique_ptr<Term>> out;
  for (const TermInfo& t : term_registry()) out.push_back(t.make(p));
  return out;
}

}  // namespace polylub::engine
