// The A/B of two revisions of the solver (src/engine/solver.hpp) on one assembled force balance, the two
// solves interleaved, so that the drifts of a shared machine fall on both alike: a step's wall time
// scatters by 10-20 % on the 2-core hosts, more than the change of one stream in the sweeps
// (docs/benchmarks.md, "Twenty-second session").  The configuration is ab_step's (driver.hpp): N spheres
// at phi, friction mu_s, springs kn (kt = kn/2), `steps` steps from the packing; then the last system
// assembled (rate control) is solved `reps` times by each solver from zero, to the engine's tolerance.
// It prints the median and the lowest wall time per solve of each, their iterations and residuals, and
// the ratio B/A.  B is the tree's solver.hpp; A is the revision's, copied to DIR/engine/solver.hpp:
//
//   mkdir -p /tmp/old/engine && git show REV:src/engine/solver.hpp > /tmp/old/engine/solver.hpp
//   c++ -std=gnu++17 -O3 -march=native -fopenmp -Isrc -Iinclude \
//       -DAB_OLD_SOLVER='"/tmp/old/engine/solver.hpp"' benchmarks/ab/ab_solve.cpp -o /tmp/ab_solve
//   /tmp/ab_solve 100000 0.55 0 1e5 3 20 overlap=2e-4      # N phi mu_s kn steps reps [option=value ...]
//
// Without AB_OLD_SOLVER both sides are the tree's solver (an A/A run: the ratio shows the method's noise).
// The revision's header is compiled inside a namespace of its own (ab_old), beside the tree's; it must
// use only what the tree's headers still declare.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "../driver.hpp"
#include "engine/morton.hpp"
#include "engine/options.hpp"
#include "engine/solver.hpp"

#ifdef AB_OLD_SOLVER
namespace ab_old {
namespace polylub {
using namespace ::polylub;
namespace engine {
using namespace ::polylub::engine;
}
}  // namespace polylub
#include AB_OLD_SOLVER
}  // namespace ab_old
using SolverA = ab_old::polylub::engine::Solver;
using ParamsA = ab_old::polylub::engine::SolverParams;
#else
using SolverA = polylub::engine::Solver;
using ParamsA = polylub::engine::SolverParams;
#endif

using namespace polylub;
using namespace polylub::engine;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

template <class S>
double timed_solve(S& s, const std::vector<double>& b, std::vector<double>& x, int& it, double& res) {
  std::fill(x.begin(), x.end(), 0.0);
  const auto t0 = std::chrono::steady_clock::now();
  const auto rep = s.solve(b, x);
  const auto t1 = std::chrono::steady_clock::now();
  it = rep.iterations;
  res = rep.residual;
  return std::chrono::duration<double, std::milli>(t1 - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 7) {
    std::fprintf(stderr, "usage: ab_solve N phi mu_s kn steps reps [option=value ...]\n");
    return 2;
  }
  const int n = std::atoi(argv[1]), steps = std::atoi(argv[5]), reps = std::atoi(argv[6]);
  const double phi = std::atof(argv[2]), mu = std::atof(argv[3]), kn = std::atof(argv[4]);
  if (n < 2 || steps < 1 || reps < 1) {
    std::fprintf(stderr, "ab_solve: N >= 2, steps >= 1 and reps >= 1 expected\n");
    return 2;
  }
  SimulationParams sp = bench::driver_params(kn, mu);
  for (int a = 7; a < argc; ++a) {
    const std::string kv = argv[a];
    const auto eq = kv.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "ab_solve: %s: expected option=value\n", argv[a]);
      return 2;
    }
    try {
      const std::string v = kv.substr(eq + 1);
      const EngineOption& o = engine_option(kv.substr(0, eq));
      o.set(sp, o.kind == EngineOption::Kind::choice ? choice_index(o, v) : std::stod(v));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "ab_solve: %s\n", e.what());
      return 2;
    }
  }
  Simulation sim(bench::driver_state(static_cast<std::size_t>(n), phi, 1), sp);
  for (int k = 0; k < steps; ++k) sim.step();
  const BlockMatrix& A = sim.balance().matrix();
  const std::vector<double> b = sim.balance().rhs();
  std::vector<std::uint64_t> key;
  morton_keys(sim.state().box.lengths(), sim.state().x, key);

  const SolverParams& p = sp.dynamics.solver;
  ParamsA pa;
  pa.tol = p.tol;
  pa.max_iter = p.max_iter;
  SolverA sa(pa);
  Solver sb(p);
  if (sa.set_matrix(A, 1, &key) != A.bodies() || sb.set_matrix(A, 1, &key) != A.bodies()) {
    std::fprintf(stderr, "ab_solve: a singular diagonal block\n");
    return 1;
  }
  std::vector<double> xa(b.size()), xb(b.size());
  std::vector<double> ta, tb;
  int ia = 0, ib = 0;
  double ra = 0.0, rb = 0.0;
  for (int r = 0; r < reps; ++r) {  // A and B alternate, and so does which of them goes first
    if (r % 2 == 0) {
      ta.push_back(timed_solve(sa, b, xa, ia, ra));
      tb.push_back(timed_solve(sb, b, xb, ib, rb));
    } else {
      tb.push_back(timed_solve(sb, b, xb, ib, rb));
      ta.push_back(timed_solve(sa, b, xa, ia, ra));
    }
  }
  double dx = 0.0, nx = 0.0;
  for (std::size_t k = 0; k < xa.size(); ++k) {
    dx = std::max(dx, std::abs(xa[k] - xb[k]));
    nx = std::max(nx, std::abs(xa[k]));
  }
  std::printf("N %d pairs %zu: A %.3f ms (lowest %.3f) %d it residual %.2e | B %.3f ms (lowest %.3f) %d it "
              "residual %.2e | B/A median %.3f lowest %.3f | max|xA - xB|/max|xA| %.1e\n",
              n, A.pairs(), median(ta), *std::min_element(ta.begin(), ta.end()), ia, ra, median(tb),
              *std::min_element(tb.begin(), tb.end()), ib, rb, median(tb) / median(ta),
              *std::min_element(tb.begin(), tb.end()) / *std::min_element(ta.begin(), ta.end()), dx / nx);
  return 0;
}
