// The engine options of the A/B drivers' command lines (ab_step.cpp, ab_solve.cpp): `name=value`, set by
// name through the engine's option table (src/engine/options.hpp), numbers parsed whole.
#pragma once

#include <cmath>
#include <cstdlib>
#include <exception>
#include <string>

#include "engine/options.hpp"

namespace polylub::bench {

// Splits "name=value"; false without '='.
inline bool split_option(const std::string& kv, std::string& name, std::string& value) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) return false;
  name = kv.substr(0, eq);
  value = kv.substr(eq + 1);
  return true;
}

// Sets engine option `name` from its text; returns "" or a one-line error naming the option.
inline std::string set_option_arg(engine::SimulationParams& sp, const std::string& name, const std::string& value) {
  try {
    const engine::EngineOption& o = engine::engine_option(name);
    if (o.kind == engine::EngineOption::Kind::choice) {
      o.set(sp, engine::choice_index(o, value));
      return "";
    }
    char* end = nullptr;
    const double x = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(x)) return name + ": expected a number, got '" + value + "'";
    o.set(sp, x);
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

}  // namespace polylub::bench
