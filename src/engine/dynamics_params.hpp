// polylub engine: the parameters of the force balance (dynamics.hpp): the
// control, the solver and the thread count.  The member defaults are the
// engine's (options.hpp names them with their bounds).
#pragma once

#include <stdexcept>

#include "engine/solver.hpp"

namespace polylub::engine {

enum class Control : int { rate = 0, stress = 1 };

struct DynamicsParams {
  Control control = Control::rate;
  double shear_rate = 1.0;  // γ̇ (rate control)
  double stress = 0.0;      // target σ_xy, dimensional (stress control)
  bool einstein = true;     // include the one-body stresslet (20/3)πμa³E∞
  SolverParams solver;
  int threads = 0;          // ≤ 0: by problem size (parallel.hpp, resolve_threads; results do not depend on it)

  void validate() const {
    if (control == Control::rate && shear_rate == 0.0)
      throw std::invalid_argument("shear_rate: must be non-zero under rate control");
    if (control == Control::stress && stress == 0.0)
      throw std::invalid_argument("stress: the target shear stress must be non-zero under stress control");
  }
};

}  // namespace polylub::engine
