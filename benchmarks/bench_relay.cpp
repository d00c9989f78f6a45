// The critical load's relay in the contact set (docs/benchmarks.md, "The critical load's relay"; issue 11):
// N = 200, phi = 0.54, mu_s = 1, critical load F_CL = 1, repulsion 0.5 F_CL exp(-h/0.05 a), kn fixed, stress
// control at sigma (units of F_CL/a^2), from the packing; prints per 0.01 strain the steps, rate, largest
// overlap, contacts and the passes of the last configuration, then steps per strain and wall time.
//
//   g++ -std=c++17 -O3 -march=native -Iinclude -Isrc benchmarks/bench_relay.cpp -o /tmp/bench_relay
//   /tmp/bench_relay 0.1 3e4 0.14        # sigma, kn, strain
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <algorithm>
#include "engine/packing.hpp"
#include "engine/simulation.hpp"
using namespace polylub; using namespace polylub::engine;
int main(int argc, char** argv) {
  double sigma = atof(argv[1]); double kn = atof(argv[2]); double strain = atof(argv[3]);
  PackingResult p = random_bidisperse_packing(200, 0.54, 1.4, 0.5, 1);
  State st = make_state(p.positions, p.radii, Vec3{p.box[0], p.box[1], p.box[2]});
  SimulationParams sp; sp.contact.kn = kn; sp.contact.kt = kn / 2; sp.contact.mu_s = 1.0; sp.contact.F_CL = 1.0;
  sp.contact.F_R = 0.5; sp.contact.lambda_R = 0.05; sp.dynamics.threads = 1;
  sp.dynamics.control = Control::stress; sp.dynamics.stress = sigma;
  Simulation sim(st, sp);
  auto t0 = std::chrono::steady_clock::now();
  for (double g = 0.01; g <= strain + 1e-9; g += 0.01) { size_t h0 = sim.history().size(); sim.run_to(g);
    const auto& HH = sim.history(); double vm = 0; for (size_t k = h0; k < HH.size(); ++k) vm = std::max(vm, HH[k].contacts.max_overlap);
    std::printf("strain %.2f: %zu steps, rate %.3g, max overlap %.2e, contacts %zu, passes %d\n", g, HH.size() - h0, HH.back().rate, vm, HH.back().contacts.contacts, HH.back().contacts.passes); std::fflush(stdout); }
  double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& H = sim.history(); long it = 0, pa = 0; double rate = 0; 
  for (size_t k = H.size() / 2; k < H.size(); ++k) { it += H[k].iterations; pa += H[k].contacts.passes; rate += H[k].rate; }
  size_t m = H.size() - H.size() / 2;
  std::printf("sigma %g kn %g: %zu steps for %g strain (%.0f/strain), %.1f s, it/step %.1f passes %.2f rate %.4g contacts %zu\n", sigma, kn, H.size(), strain, H.size()/strain, w, double(it)/m, double(pa)/m, rate/m, H.back().contacts.contacts);
  // what limits dt: vmax*dt vs the rate limit
  double lim_v = 0; size_t nv = 0;
  for (size_t k = H.size() / 2; k + 1 < H.size(); ++k) { double dt = H[k+1].dt; double gdt = std::fabs(H[k].rate) * dt; if (gdt < 0.99 * sp.integrator.max_strain_step) ++nv; lim_v += gdt; }
  std::printf("mean rate*dt %.3g; steps not at the strain cap %zu of %zu\n", lim_v / (m - 1), nv, m - 1);
}
