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
//   c++ -std=gnu++17 -O3 -march=native -fopenmp -Isrc -Iinclude -DAB_OLD_SOLVER='"/tmp/old/engine/solver.hpp"'
//       benchmarks/ab/ab_solve.cpp -o /tmp/ab_solve          (one command line)
//   /tmp/ab_solve 100000 0.55 0 1e5 3 20 overlap=2e-4      # N phi mu_s kn steps reps [option=value ...]
//
// Without AB_OLD_SOLVER both sides are the tree's solver (an A/A run: the ratio shows the method's noise).
// The revision's header is compiled inside a namespace of its own (ab_old), beside the tree's; it must
// use only what the tree's headers still declare, and it runs on the tree's block_kernels.hpp,
// sweep_order.hpp and parallel.hpp: this compares revisions of solver.hpp alone.  The solves run on the
// run's threads (one by driver.hpp, or the option threads=N).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "../driver.hpp"
#include "engine/morton.hpp"
#include "option_arg.hpp"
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

// The whole of s as a number (strtod), or false.
bool parse_number(const char* s, double& v) {
  char* end = nullptr;
  v = std::strtod(s, &end);
  return *s != '\0' && *end == '\0' && std::isfinite(v);
}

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
  const char* names[] = {"N", "phi", "mu_s", "kn", "steps", "reps"};
  double arg[6];
  for (int k = 0; k < 6; ++k)
    if (!parse_number(argv[k + 1], arg[k])) {
      std::fprintf(stderr, "ab_solve: %s: expected a number, got '%s'\n", names[k], argv[k + 1]);
      return 2;
    }
  const double phi = arg[1], mu = arg[2], kn = arg[3];
  if (arg[0] < 2 || arg[4] < 1 || arg[5] < 1 || arg[0] != std::floor(arg[0]) || arg[4] != std::floor(arg[4]) ||
      arg[5] != std::floor(arg[5])) {
    std::fprintf(stderr, "ab_solve: N >= 2, steps >= 1 and reps >= 1 must be whole numbers\n");
    return 2;
  }
  const int n = static_cast<int>(arg[0]), steps = static_cast<int>(arg[4]), reps = static_cast<int>(arg[5]);
  SimulationParams sp = bench::driver_params(kn, mu);
  for (int a = 7; a < argc; ++a) {
    std::string name, v;
    if (!bench::split_option(argv[a], name, v)) {
      std::fprintf(stderr, "ab_solve: %s: expected option=value\n", argv[a]);
      return 2;
    }
    if (const std::string e = bench::set_option_arg(sp, name, v); !e.empty()) {
      std::fprintf(stderr, "ab_solve: %s\n", e.c_str());
      return 2;
    }
  }
  std::unique_ptr<Simulation> simp;
  try {  // the engine's checks of the configuration and its options (one line each), as exit 2
    simp = std::make_unique<Simulation>(bench::driver_state(static_cast<std::size_t>(n), phi, 1), sp);
    for (int k = 0; k < steps; ++k) simp->step();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ab_solve: %s\n", e.what());
    return 2;
  }
  Simulation& sim = *simp;
  const int threads = sim.balance().threads();  // the run's threads (option threads=, or "auto")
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
  if (sa.set_matrix(A, threads, &key) != A.bodies() || sb.set_matrix(A, threads, &key) != A.bodies()) {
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
  if (!(nx > 0.0)) nx = 1.0;  // b = 0: both solutions are zero
  std::printf("N %d pairs %zu threads %d: A %.3f ms (lowest %.3f) %d it residual %.2e | B %.3f ms (lowest %.3f) %d it "
              "residual %.2e | B/A median %.3f lowest %.3f | max|xA - xB|/max|xA| %.1e\n",
              n, A.pairs(), threads, median(ta), *std::min_element(ta.begin(), ta.end()), ia, ra, median(tb),
              *std::min_element(tb.begin(), tb.end()), ib, rb, median(tb) / median(ta),
              *std::min_element(tb.begin(), tb.end()) / *std::min_element(ta.begin(), ta.end()), dx / nx);
  return 0;
}
