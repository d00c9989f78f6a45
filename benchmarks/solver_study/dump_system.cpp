// Dumps one assembled force balance of a sheared frictional run for the
// preconditioner study (study.py, docs/benchmarks.md "Preconditioners for the
// stiff contact network"; issues 11 and 13).  N spheres, 1:1.4 bidisperse at
// equal volumes, mu_s, kn fixed (kt = kn/2), the engine's defaults otherwise,
// one thread; runs to `strain`, then three steps.  The file holds the matrix
// of the third step's last pass (dense, from 6N products with unit vectors),
// its right-hand side, its solution and the warm start the engine extrapolates
// for it at equal steps (2 x_{k-1} − x_{k-2}; the engine scales the difference by the steps' ratio); `<out>.pos` the centres and radii before that
// step and the box (Lx, Ly, Lz, strain).
//
//   g++ -std=c++17 -O2 -march=native -Iinclude -Isrc benchmarks/solver_study/dump_system.cpp -o /tmp/dump_system
//   /tmp/dump_system 200 0.52 1 1e8 0.3 1 /tmp/system_1e8.bin     # N phi mu_s kn strain seed out
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "../driver.hpp"
using namespace polylub;
using namespace polylub::engine;

int main(int argc, char** argv) {
  if (argc != 8) {
    std::fprintf(stderr, "usage: dump_system N phi mu_s kn strain seed out\n");
    return 2;
  }
  const int n = std::atoi(argv[1]), seed = std::atoi(argv[6]);
  const double phi = std::atof(argv[2]), mu = std::atof(argv[3]), kn = std::atof(argv[4]), strain = std::atof(argv[5]);
  const std::string out = argv[7];
  Simulation sim(bench::driver_state(n, phi, seed), bench::driver_params(kn, mu));
  sim.run_to(strain);
  sim.step();
  const std::vector<double> x2 = sim.balance().solution();
  sim.step();
  const std::vector<double> x1 = sim.balance().solution();
  const State& s = sim.state();
  std::FILE* f = std::fopen((out + ".pos").c_str(), "wb");
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double t[4] = {s.x[i].x, s.x[i].y, s.x[i].z, s.a[i]};
    std::fwrite(t, 8, 4, f);
  }
  const double bx[4] = {s.box.lengths().x, s.box.lengths().y, s.box.lengths().z, s.box.strain()};
  std::fwrite(bx, 8, 4, f);
  std::fclose(f);
  sim.step();
  const ForceBalance& fb = sim.balance();
  const std::size_t m = fb.rhs().size();
  f = std::fopen(out.c_str(), "wb");
  const long long hdr[1] = {static_cast<long long>(m)};
  std::fwrite(hdr, sizeof hdr, 1, f);
  std::vector<double> e(m, 0.0), y(m), guess(m);
  for (std::size_t c = 0; c < m; ++c) {  // column c of A
    e[c] = 1.0;
    fb.matrix().multiply(e.data(), y.data(), 1);
    std::fwrite(y.data(), 8, m, f);
    e[c] = 0.0;
  }
  for (std::size_t k = 0; k < m; ++k) guess[k] = 2.0 * x1[k] - x2[k];
  std::fwrite(fb.rhs().data(), 8, m, f);
  std::fwrite(fb.solution().data(), 8, m, f);
  std::fwrite(guess.data(), 8, m, f);
  std::fclose(f);
  const StepRecord& r = sim.history().back();
  std::printf("step %lld: %d CG iterations, %d passes, %zu contacts (%zu sliding), kn %g\n",
              static_cast<long long>(r.step), r.iterations, r.contacts.passes, static_cast<std::size_t>(r.contacts.contacts),
              static_cast<std::size_t>(r.contacts.sliding), r.kn);
  return 0;
}
