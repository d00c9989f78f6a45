// polylub engine: the per-step record (StepRecord, simulation.hpp) by name.
//
// The one definition of the record's schema: its scalar fields (name, whether
// an integer count, which group, the getter) and its stress parts (name,
// getter).  The bindings export the arrays by these names (`history`) and the
// schema itself (`record_fields`, `stress_parts`); python/polylub/rheology.py
// and table.py (rheology.csv) build their columns from the export, so a new
// field is one row here.
#pragma once

#include <vector>

#include "engine/simulation.hpp"
#include "engine/terms.hpp"

namespace polylub::engine {

struct RecordField {
  const char* name;
  bool integer;  // a count (written as an integer)
  bool clock;    // the clock of the record (the table's first columns); otherwise a diagnostic
  double (*get)(const StepRecord&);
};

struct StressPartField {
  const char* name;
  const char* group;  // of the rheology's split (term.hpp, StressPartDecl)
  std::size_t index;  // in StressParts
  const Sym3& get(const StepRecord& r) const noexcept { return r.stress[index]; }
};

#define POLYLUB_FIELD(NAME, INT, CLOCK, EXPR) \
  RecordField { NAME, INT, CLOCK, [](const StepRecord& r) { return static_cast<double>(EXPR); } }
// In rheology.csv order: the clock first; the diagnostics after the stresses.
inline const std::vector<RecordField>& record_fields() {
  static const std::vector<RecordField> t = {
      POLYLUB_FIELD("step", true, true, r.step),
      POLYLUB_FIELD("strain", false, true, r.strain),
      POLYLUB_FIELD("time", false, true, r.time),
      POLYLUB_FIELD("shear_rate", false, true, r.rate),
      POLYLUB_FIELD("rate_unit", false, true, r.unit),
      POLYLUB_FIELD("dt", false, true, r.dt),
      POLYLUB_FIELD("contacts", true, false, r.contacts.contacts),
      POLYLUB_FIELD("frictional", true, false, r.contacts.frictional),
      POLYLUB_FIELD("sliding", true, false, r.contacts.sliding),
      POLYLUB_FIELD("bodies_in_contact", true, false, r.contacts.bodies_in_contact),
      POLYLUB_FIELD("max_overlap", false, false, r.contacts.max_overlap),
      POLYLUB_FIELD("iterations", true, false, r.iterations),
      POLYLUB_FIELD("residual", false, false, r.residual),
      POLYLUB_FIELD("pairs", true, false, r.pairs),
      POLYLUB_FIELD("kn", false, false, r.kn),
      POLYLUB_FIELD("kt", false, false, r.kt),
      POLYLUB_FIELD("overlap_max", false, false, r.contacts.max_overlap_a),
      POLYLUB_FIELD("overlap_p99", false, false, r.contacts.p99_overlap_a),
      POLYLUB_FIELD("passes", true, false, r.contacts.passes),
      POLYLUB_FIELD("resolves", true, false, r.resolves),
      POLYLUB_FIELD("frozen", true, false, r.frozen),
      POLYLUB_FIELD("step_factor", false, false, r.step_factor),
  };
  return t;
}
#undef POLYLUB_FIELD

// The stress contributions, dimensional, in the order of the registered
// terms' parts (terms.hpp).
inline const std::vector<StressPartField>& stress_parts() {
  static const std::vector<StressPartField> t = [] {
    std::vector<StressPartField> v;
    const std::vector<StressPartInfo>& s = part_table().stress;
    for (std::size_t k = 0; k < s.size(); ++k) v.push_back({s[k].name, s[k].group, k});
    return v;
  }();
  return t;
}

}  // namespace polylub::engine
