// The configuration the C++ benchmark drivers step (ab/ab_step.cpp, solver_study/direct.cpp,
// solver_study/dump_system.cpp), written once: a random 1:1.4 bidisperse packing at equal volumes and
// volume fraction phi, and the engine's defaults with fixed springs kn (kt = kn/2), friction mu_s and
// one thread.  ab_build.sh compiles ab_step.cpp against older revisions too, so this uses only the
// engine's long-standing API.
#pragma once

#include <cstddef>
#include <cstdint>

#include "engine/packing.hpp"
#include "engine/simulation.hpp"

namespace polylub::bench {

inline engine::State driver_state(std::size_t n, double phi, std::uint64_t seed) {
  const engine::PackingResult p = engine::random_bidisperse_packing(n, phi, 1.4, 0.5, seed);
  return engine::make_state(p.positions, p.radii, Vec3{p.box[0], p.box[1], p.box[2]});
}

inline engine::SimulationParams driver_params(double kn, double mu_s) {
  engine::SimulationParams sp;
  sp.contact.kn = kn;
  sp.contact.kt = kn / 2;
  sp.contact.mu_s = mu_s;
  sp.dynamics.threads = 1;
  return sp;
}

}  // namespace polylub::bench
