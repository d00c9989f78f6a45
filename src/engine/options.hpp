// polylub engine: the options of a run by name, over SimulationParams.
//
// One row per option: its name, its kind, its bounds, the names of its
// choices (an enum's values, in the order of the enum) and the field it
// sets.  The defaults are those of a default-constructed SimulationParams:
// the structs are the one home of the engine's defaults, this table the one
// home of the options' bounds (`check_options`, called by Simulation; the
// structs' own checks are the relations between options), and the bindings
// export both (engine_bindings.cpp, `engine_options`) so that Python's
// parameter registry (python/polylub/params.py) takes them from here.  Enums
// travel by name.
#pragma once

#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/simulation_params.hpp"

namespace polylub::engine {

// The admissible values of a number: lo < v (lo_open) or lo <= v, and the
// same at hi; every number must be finite.
struct Bound {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool admits(double v) const noexcept {
    return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  // The side that v violates: "must be > 0", "must be < 1", "must be finite".
  std::string rule(double v) const {
    std::ostringstream m;
    if (!std::isfinite(v))
      m << "must be finite";
    else if (lo_open ? !(v > lo) : !(v >= lo))
      m << "must be " << (lo_open ? "> " : ">= ") << lo;
    else
      m << "must be " << (hi_open ? "< " : "<= ") << hi;
    return m.str();
  }
};
namespace bound {
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr Bound any{};
inline constexpr Bound positive{0.0, kInf, true, false};
inline constexpr Bound nonneg{0.0, kInf, false, false};
inline constexpr Bound at_least(double v) { return {v, kInf, false, false}; }
// an int field (the value is cast to int: larger ones would wrap)
inline constexpr Bound int_at_least(double v) { return {v, 2147483647.0, false, false}; }
inline constexpr Bound unit_open{0.0, 1.0, true, true};
inline constexpr Bound overlap{0.0, 0.5, false, true};  // a fraction of the smaller radius; 0: kn fixed
}  // namespace bound

struct EngineOption {
  enum class Kind { number, integer, flag, choice };
  const char* name;
  Kind kind;
  Bound bound;                       // numbers and integers
  std::vector<const char*> choices;  // Kind::choice: the enum's names, index = value
  double (*get)(const SimulationParams&);
  void (*set)(SimulationParams&, double);  // choices: the index; flags: 0 or 1
};

namespace detail {
#define POLYLUB_OPT(NAME, KIND, FIELD, BOUND)                                                            \
  EngineOption {                                                                                         \
    NAME, EngineOption::Kind::KIND, BOUND, {},                                                           \
        [](const SimulationParams& p) { return static_cast<double>(p.FIELD); },                          \
        [](SimulationParams& p, double v) { p.FIELD = static_cast<decltype(p.FIELD)>(v); }               \
  }
#define POLYLUB_ENUM(NAME, FIELD, TYPE, ...)                                                             \
  EngineOption {                                                                                         \
    NAME, EngineOption::Kind::choice, Bound{}, {__VA_ARGS__},                                            \
        [](const SimulationParams& p) { return static_cast<double>(static_cast<int>(p.FIELD)); },        \
        [](SimulationParams& p, double v) { p.FIELD = static_cast<TYPE>(static_cast<int>(v)); }          \
  }
inline std::vector<EngineOption> make_options() {
  return {
      POLYLUB_OPT("shear_rate", number, dynamics.shear_rate, bound::any),
      POLYLUB_ENUM("control", dynamics.control, Control, "rate", "stress"),
      POLYLUB_OPT("stress", number, dynamics.stress, bound::any),
      POLYLUB_OPT("einstein", flag, dynamics.einstein, bound::any),
      POLYLUB_OPT("tol", number, dynamics.solver.tol, bound::unit_open),
      POLYLUB_OPT("max_iter", integer, dynamics.solver.max_iter, bound::int_at_least(1)),
      POLYLUB_OPT("threads", integer, dynamics.threads, bound::int_at_least(0)),
      POLYLUB_OPT("lubrication", flag, lubrication.enabled, bound::any),
      POLYLUB_ENUM("form", lubrication.form, Form, std::begin(kFormNames), std::end(kFormNames)),
      POLYLUB_ENUM("order", lubrication.order, Order, std::begin(kOrderNames), std::end(kOrderNames)),
      POLYLUB_ENUM("regularization", lubrication.regularization, Regularization, std::begin(kRegularizationNames),
                   std::end(kRegularizationNames)),
      POLYLUB_ENUM("in_contact", lubrication.in_contact, ContactLubrication, std::begin(kContactLubricationNames),
                   std::end(kContactLubricationNames)),
      POLYLUB_OPT("h_min", number, lubrication.h_min, bound::positive),
      POLYLUB_OPT("h_max", number, lubrication.h_max, bound::positive),
      POLYLUB_OPT("strain_correction", flag, lubrication.strain_correction, bound::any),
      POLYLUB_OPT("viscosity", number, lubrication.mu, bound::positive),
      POLYLUB_OPT("kn", number, contact.kn, bound::positive),
      POLYLUB_OPT("kt", number, contact.kt, bound::nonneg),
      POLYLUB_OPT("dashpot", number, contact.gamma_n, bound::nonneg),
      POLYLUB_OPT("tangential_dashpot", number, contact.gamma_t, bound::nonneg),
      POLYLUB_OPT("friction", number, contact.mu_s, bound::nonneg),
      POLYLUB_OPT("rolling", number, contact.mu_r, bound::nonneg),
      POLYLUB_OPT("kr", number, contact.kr, bound::nonneg),
      POLYLUB_OPT("critical_load", number, contact.F_CL, bound::nonneg),
      POLYLUB_OPT("critical_load_shifted", flag, contact.critical_load_shifted, bound::any),
      POLYLUB_OPT("repulsion", number, contact.F_R, bound::nonneg),
      POLYLUB_OPT("debye_length", number, contact.lambda_R, bound::positive),
      POLYLUB_OPT("repulsion_derjaguin", flag, contact.repulsion_derjaguin, bound::any),
      POLYLUB_OPT("mean_radius_springs", flag, contact.mean_radius_springs, bound::any),
      POLYLUB_OPT("lubrication_dashpot", flag, contact.lubrication_dashpot, bound::any),
      POLYLUB_ENUM("contact_scheme", contact_solve.scheme, ContactScheme, "implicit", "explicit"),
      POLYLUB_OPT("set_tol", number, contact_solve.set_tol, bound::unit_open),
      POLYLUB_OPT("max_passes", integer, contact_solve.max_passes, bound::int_at_least(2)),
      POLYLUB_OPT("overlap", number, stiffness.overlap, bound::overlap),
      POLYLUB_OPT("overlap_memory", number, stiffness.memory, bound::positive),
      POLYLUB_OPT("overlap_relax", number, stiffness.relax, bound::positive),
      POLYLUB_ENUM("stiffness_law", stiffness.law, StiffnessLaw, "overlap", "lfdem"),
      POLYLUB_OPT("tangential_target", number, stiffness.tangential, bound::nonneg),
      POLYLUB_OPT("stiffness_interval", number, stiffness.interval, bound::positive),
      POLYLUB_OPT("stiffness_start", number, stiffness.start, bound::nonneg),
      POLYLUB_OPT("kn_min", number, stiffness.kn_min, bound::positive),
      POLYLUB_OPT("kn_max", number, stiffness.kn_max, bound::positive),
      POLYLUB_OPT("kt_min", number, stiffness.kt_min, bound::nonneg),
      POLYLUB_OPT("kt_max", number, stiffness.kt_max, bound::positive),
      POLYLUB_ENUM("scheme", integrator.scheme, Scheme, "euler", "predictor_corrector"),
      POLYLUB_OPT("dt", number, integrator.dt, bound::nonneg),
      POLYLUB_OPT("max_displacement", number, integrator.max_displacement, bound::positive),
      POLYLUB_OPT("max_strain_step", number, integrator.max_strain_step, bound::positive),
      POLYLUB_OPT("step_length", number, integrator.step_length, bound::positive),
      POLYLUB_OPT("skin", number, skin, bound::positive),
  };
}
#undef POLYLUB_OPT
#undef POLYLUB_ENUM
}  // namespace detail

inline const std::vector<EngineOption>& engine_options() {
  static const std::vector<EngineOption> t = detail::make_options();
  return t;
}

inline const EngineOption& engine_option(const std::string& name) {
  for (const EngineOption& o : engine_options())
    if (name == o.name) return o;
  throw std::invalid_argument(name + ": unknown engine option");
}

// The index of `value` among the option's choices (invalid_argument naming both).
inline int choice_index(const EngineOption& o, const std::string& value) {
  for (std::size_t i = 0; i < o.choices.size(); ++i)
    if (value == o.choices[i]) return static_cast<int>(i);
  std::string all;
  for (const char* c : o.choices) all += (all.empty() ? "" : ", ") + std::string(c);
  throw std::invalid_argument(std::string(o.name) + ": unknown value '" + value + "'; expected one of " + all);
}

// Every number and integer option within its bound (std::invalid_argument
// "name: must be > 0, got -1").  The relations between options (h_min <
// h_max, a non-zero rate under rate control, ...) are checked by the structs.
inline void check_value(const EngineOption& o, double v) {
  if (o.bound.admits(v)) return;
  std::ostringstream m;
  m << o.name << ": " << o.bound.rule(v) << ", got " << v;
  throw std::invalid_argument(m.str());
}
inline void check_options(const SimulationParams& p) {
  for (const EngineOption& o : engine_options())
    if (o.kind == EngineOption::Kind::number || o.kind == EngineOption::Kind::integer) check_value(o, o.get(p));
}

}  // namespace polylub::engine
