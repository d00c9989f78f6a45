// polylub engine: the parameters of a run, one struct per part.  The
// defaults of the members are the engine's defaults (their one home); the
// options table (options.hpp) names every member, with its bounds.
#pragma once

#include "engine/contact_term.hpp"
#include "engine/dynamics.hpp"
#include "engine/integrator.hpp"
#include "engine/stiffness.hpp"
#include "polylub/contact.hpp"

namespace polylub::engine {

struct SimulationParams {
  DynamicsParams dynamics;
  LubricationParams lubrication;
  contact::ContactParams contact;
  ContactSolveParams contact_solve;
  StiffnessParams stiffness;
  IntegratorParams integrator;
  double skin = 0.2;  // Verlet skin in units of the smallest radius
};

}  // namespace polylub::engine
