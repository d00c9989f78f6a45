// polylub engine: the options of a run by name, over SimulationParams.
//
// One row per option: its name, its kind, the names of its choices (an
// enum's values, in the order of the enum) and the field it sets.  The
// defaults are those of a default-constructed SimulationParams: the structs
// are the one home of the engine's defaults, and the bindings export this
// table (engine_bindings.cpp, `engine_options`) so that Python's parameter
// registry (python/polylub/params.py) takes them from here.  Enums travel by
// name.
#pragma once

#include <cstddef>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/simulation.hpp"

namespace polylub::engine {

struct EngineOption {
  enum class Kind { number, integer, flag, choice };
  const char* name;
  Kind kind;
  std::vector<const char*> choices;  // Kind::choice: the enum's names, index = value
  double (*get)(const SimulationParams&);
  void (*set)(SimulationParams&, double);  // choices: the index; flags: 0 or 1
};

namespace detail {
#define POLYLUB_OPT(NAME, KIND, FIELD, ...)                                                              \
  EngineOption {                                                                                         \
    NAME, EngineOption::Kind::KIND, {__VA_ARGS__},                                                       \
        [](const SimulationParams& p) { return static_cast<double>(p.FIELD); },                          \
        [](SimulationParams& p, double v) { p.FIELD = static_cast<decltype(p.FIELD)>(v); }               \
  }
#define POLYLUB_ENUM(NAME, FIELD, TYPE, ...)                                                             \
  EngineOption {                                                                                         \
    NAME, EngineOption::Kind::choice, {__VA_ARGS__},                                                     \
        [](const SimulationParams& p) { return static_cast<double>(static_cast<int>(p.FIELD)); },        \
        [](SimulationParams& p, double v) { p.FIELD = static_cast<TYPE>(static_cast<int>(v)); }          \
  }
inline std::vector<EngineOption> make_options() {
  return {
      POLYLUB_OPT("shear_rate", number, dynamics.shear_rate),
      POLYLUB_ENUM("control", dynamics.control, Control, "rate", "stress"),
      POLYLUB_OPT("stress", number, dynamics.stress),
      POLYLUB_OPT("einstein", flag, dynamics.einstein),
      POLYLUB_OPT("tol", number, dynamics.solver.tol),
      POLYLUB_OPT("max_iter", integer, dynamics.solver.max_iter),
      POLYLUB_OPT("threads", integer, dynamics.threads),
      POLYLUB_OPT("lubrication", flag, lubrication.enabled),
      POLYLUB_ENUM("form", lubrication.form, Form, std::begin(kFormNames), std::end(kFormNames)),
      POLYLUB_ENUM("order", lubrication.order, Order, std::begin(kOrderNames), std::end(kOrderNames)),
      POLYLUB_ENUM("regularization", lubrication.regularization, Regularization, std::begin(kRegularizationNames),
                   std::end(kRegularizationNames)),
      POLYLUB_ENUM("in_contact", lubrication.in_contact, ContactLubrication, "frozen", "off"),
      POLYLUB_OPT("h_min", number, lubrication.h_min),
      POLYLUB_OPT("h_max", number, lubrication.h_max),
      POLYLUB_OPT("strain_correction", flag, lubrication.strain_correction),
      POLYLUB_OPT("viscosity", number, lubrication.mu),
      POLYLUB_OPT("kn", number, contact.kn),
      POLYLUB_OPT("kt", number, contact.kt),
      POLYLUB_OPT("dashpot", number, contact.gamma_n),
      POLYLUB_OPT("tangential_dashpot", number, contact.gamma_t),
      POLYLUB_OPT("friction", number, contact.mu_s),
      POLYLUB_OPT("rolling", number, contact.mu_r),
      POLYLUB_OPT("kr", number, contact.kr),
      POLYLUB_OPT("critical_load", number, contact.F_CL),
      POLYLUB_OPT("critical_load_shifted", flag, contact.critical_load_shifted),
      POLYLUB_OPT("repulsion", number, contact.F_R),
      POLYLUB_OPT("debye_length", number, contact.lambda_R),
      POLYLUB_OPT("repulsion_derjaguin", flag, contact.repulsion_derjaguin),
      POLYLUB_ENUM("contact_scheme", contact_solve.scheme, ContactScheme, "implicit", "explicit"),
      POLYLUB_OPT("set_tol", number, contact_solve.set_tol),
      POLYLUB_OPT("max_passes", integer, contact_solve.max_passes),
      POLYLUB_OPT("overlap", number, stiffness.overlap),
      POLYLUB_OPT("overlap_memory", number, stiffness.memory),
      POLYLUB_OPT("overlap_relax", number, stiffness.relax),
      POLYLUB_ENUM("scheme", integrator.scheme, Scheme, "euler", "predictor_corrector"),
      POLYLUB_OPT("dt", number, integrator.dt),
      POLYLUB_OPT("max_displacement", number, integrator.max_displacement),
      POLYLUB_OPT("max_strain_step", number, integrator.max_strain_step),
      POLYLUB_OPT("step_length", number, integrator.step_length),
      POLYLUB_OPT("skin", number, skin),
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

}  // namespace polylub::engine
