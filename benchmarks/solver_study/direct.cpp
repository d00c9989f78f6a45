// A sparse direct solve (Eigen's supernodal-free SimplicialLLT, AMD ordering; Debian libeigen3-dev) of one
// assembled force balance against the engine's SGS-CG, the question of issues 11 and 13: does a
// factorisation, whose cost does not depend on the contact stiffness, beat the CG at kn = 1e8?
// N spheres, 1:1.4 bidisperse at equal volumes, mu_s, kn fixed (kt = kn/2), the engine's defaults otherwise,
// one thread; runs to `strain`, then two steps, and times the solvers on the second step's last pass:
// SGS-CG from the engine's warm start at equal steps (2 x_{k-1} - x_{k-2}) and from zero to the engine's tolerance, and
// the direct solve (the pattern's analysis once, the numeric factorisation and the solve per system).
// The matrix is read from the engine's BlockMatrix by products with unit vectors (a study, not a backend).
//
//   g++ -std=c++17 -O3 -march=native -fopenmp -Iinclude -Isrc -I/usr/include/eigen3 \
//       benchmarks/solver_study/direct.cpp -o /tmp/direct
// and with CHOLMOD's supernodal factorisation beside it (libsuitesparse-dev):
//   g++ ... -DPOLYLUB_CHOLMOD -I/usr/include/suitesparse benchmarks/solver_study/direct.cpp -o /tmp/direct -lcholmod
//   /tmp/direct 200 0.52 1 1e8 0.3 1        # N phi mu_s kn strain seed
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#ifdef POLYLUB_CHOLMOD
#include <Eigen/CholmodSupport>
#endif
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "../driver.hpp"
using namespace polylub;
using namespace polylub::engine;

template <class F>
double best_ms(int reps, F f) {
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

int main(int argc, char** argv) {
  if (argc != 7) {
    std::fprintf(stderr, "usage: direct N phi mu_s kn strain seed\n");
    return 2;
  }
  const int n = std::atoi(argv[1]), seed = std::atoi(argv[6]);
  const double phi = std::atof(argv[2]), mu = std::atof(argv[3]), kn = std::atof(argv[4]), strain = std::atof(argv[5]);
  const SimulationParams sp = bench::driver_params(kn, mu);
  Simulation sim(bench::driver_state(n, phi, seed), sp);
  sim.run_to(strain);
  sim.step();
  const std::vector<double> x2 = sim.balance().solution();
  sim.step();
  const std::vector<double> x1 = sim.balance().solution();
  sim.step();
  const ForceBalance& fb = sim.balance();
  const BlockMatrix& A = fb.matrix();
  const std::vector<double>& b = fb.rhs();
  const std::size_t m = b.size();
  const double tol = sp.dynamics.solver.tol;

  // the matrix, column by column
  std::vector<Eigen::Triplet<double>> trip;
  std::vector<double> e(m, 0.0), y(m);
  for (std::size_t c = 0; c < m; ++c) {
    e[c] = 1.0;
    A.multiply(e.data(), y.data(), 1);
    e[c] = 0.0;
    for (std::size_t r = c; r < m; ++r)  // the lower triangle
      if (y[r] != 0.0) trip.emplace_back(static_cast<int>(r), static_cast<int>(c), y[r]);
  }
  Eigen::SparseMatrix<double> S(static_cast<int>(m), static_cast<int>(m));
  S.setFromTriplets(trip.begin(), trip.end());
  Eigen::Map<const Eigen::VectorXd> bv(b.data(), static_cast<Eigen::Index>(m));

  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> llt;
  const double t_an = best_ms(3, [&] { llt.analyzePattern(S); });
  const double t_fac = best_ms(5, [&] { llt.factorize(S); });
  if (llt.info() != Eigen::Success) {
    std::fprintf(stderr, "the factorisation failed\n");
    return 1;
  }
  Eigen::VectorXd xd;
  const double t_sol = best_ms(5, [&] { xd = llt.solve(bv); });
  std::vector<double> xdv(xd.data(), xd.data() + m), r(m);
  A.multiply(xdv.data(), r.data(), 1);
  double rn = 0.0, bn = 0.0;
  for (std::size_t k = 0; k < m; ++k) { rn += (b[k] - r[k]) * (b[k] - r[k]); bn += b[k] * b[k]; }

#ifdef POLYLUB_CHOLMOD
  {  // CHOLMOD's supernodal factorisation (LF_DEM's solver; Debian libsuitesparse-dev)
    Eigen::SparseMatrix<double> F = S.selfadjointView<Eigen::Lower>();
    Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> ch;
    const double c_an = best_ms(3, [&] { ch.analyzePattern(F); });
    const double c_fac = best_ms(5, [&] { ch.factorize(F); });
    Eigen::VectorXd xc;
    const double c_sol = best_ms(5, [&] { xc = ch.solve(bv); });
    std::printf("  CHOLMOD supernodal: analyse %.3f ms, factorise %.3f ms, solve %.3f ms, |x - x_LLT|/|x| %.1e\n", c_an,
                c_fac, c_sol, (xc - xd).norm() / xd.norm());
  }
#endif
  Solver cg(sp.dynamics.solver);
  const double t_set = best_ms(5, [&] { cg.set_matrix(A, 1); });
  std::vector<double> xw(m), x0(m);
  SolveReport rw{}, r0{};
  const double t_warm = best_ms(5, [&] {
    for (std::size_t k = 0; k < m; ++k) xw[k] = 2.0 * x1[k] - x2[k];
    rw = cg.solve(b, xw, tol);
  });
  const double t_cold = best_ms(5, [&] {
    std::fill(x0.begin(), x0.end(), 0.0);
    r0 = cg.solve(b, x0, tol);
  });
  const auto& h = sim.history().back();
  std::printf("N %d kn %g: %zu nonzeros in the lower triangle, L %ld nonzeros; contacts %zu, passes %d\n", n, kn,
              trip.size(), static_cast<long>(llt.matrixL().nestedExpression().nonZeros()),
              static_cast<std::size_t>(h.contacts.contacts), h.contacts.passes);
  std::printf("  direct: analyse %.3f ms (once per pattern), factorise %.3f ms, solve %.3f ms, residual %.1e\n", t_an,
              t_fac, t_sol, std::sqrt(rn / bn));
  std::printf("  SGS-CG: set-up %.3f ms, warm start %d it %.3f ms, from zero %d it %.3f ms (tol %g)\n", t_set,
              rw.iterations, t_warm, r0.iterations, t_cold, tol);
  return 0;
}
