// One engine configuration stepped for the A/B of two builds (benchmarks/ab/ab_build.sh): a random
// bidisperse packing (1:1.4, equal volumes) at phi, the engine's defaults (implicit contacts) with fixed
// springs kn (kt = kn/2) and friction mu_s, rate or stress control, one thread.  It prints the wall time
// per step after a warm-up, the CG iterations per step and the mean sigma_xy, which must agree between
// builds that are meant to compute the same thing.
//   ab_step N phi mu_s kn control(rate|stress) warmup steps [option=value ...]
// The trailing options are the engine's (options.hpp, by name: overlap=0 scheme=predictor_corrector ...), set
// after the fixed arguments, so that any configuration of the bindings can be stepped without Python.
// One option is the driver's own: shuffle=S numbers the packing's spheres in a random order (seed S) instead of
// the generator's Morton order, the order of a run whose strain has scattered its neighbours in memory;
// aged=G numbers them by the Morton key of x - G y e_x, the order that a numbering made at strain 0 has after a
// strain G of affine shear (diffusion not counted).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <random>
#include <string>
#include <vector>

#include "../driver.hpp"
#include "option_arg.hpp"
#if __has_include("engine/morton.hpp")  // ab_build.sh builds revisions older than the Morton key too
#include "engine/morton.hpp"
#define AB_STEP_MORTON 1
#endif

using namespace polylub;
using namespace polylub::engine;

int main(int argc, char** argv) {
  if (argc < 8) {
    std::fprintf(stderr, "usage: ab_step N phi mu_s kn rate|stress warmup steps [option=value ...]\n");
    return 2;
  }
  const int n = std::atoi(argv[1]), warm = std::atoi(argv[6]), steps = std::atoi(argv[7]);
  const double phi = std::atof(argv[2]), mu = std::atof(argv[3]), kn = std::atof(argv[4]);
  const bool stress = std::strcmp(argv[5], "stress") == 0;
  State st = bench::driver_state(static_cast<std::size_t>(n), phi, 1);
  SimulationParams sp = bench::driver_params(kn, mu);
  if (stress) {
    sp.dynamics.control = Control::stress;
    sp.dynamics.stress = 50.0;
  }
  for (int a = 8; a < argc; ++a) {
    std::string key, v;
    if (!bench::split_option(argv[a], key, v)) {
      std::fprintf(stderr, "ab_step: %s: expected option=value\n", argv[a]);
      return 2;
    }
    if (key == "shuffle" || key == "aged") {
      std::vector<std::size_t> o(st.size());
      char* end = nullptr;
      if (key == "shuffle") {
        const unsigned long long seed = std::strtoull(v.c_str(), &end, 10);
        if (v.empty() || v[0] == '-' || *end != '\0') {
          std::fprintf(stderr, "ab_step: shuffle: expected a non-negative integer seed, got '%s'\n", v.c_str());
          return 2;
        }
        for (std::size_t i = 0; i < o.size(); ++i) o[i] = i;
        std::mt19937_64 g(seed);  // std::shuffle's algorithm is the standard library's: one library, one order
        std::shuffle(o.begin(), o.end(), g);
      } else {
#ifdef AB_STEP_MORTON
        const double G = std::strtod(v.c_str(), &end);
        if (v.empty() || *end != '\0' || !std::isfinite(G)) {
          std::fprintf(stderr, "ab_step: aged: expected a finite strain, got '%s'\n", v.c_str());
          return 2;
        }
        std::vector<Vec3> back(st.size());
        for (std::size_t i = 0; i < o.size(); ++i) back[i] = st.x[i] - Vec3{G * st.x[i].y, 0.0, 0.0};
        o = morton_order(st.box.lengths(), back);
#else
        std::fprintf(stderr, "ab_step: aged: this revision has no engine/morton.hpp\n");
        return 2;
#endif
      }
      std::vector<Vec3> x(o.size());
      std::vector<double> r(o.size());
      for (std::size_t i = 0; i < o.size(); ++i) x[i] = st.x[o[i]], r[i] = st.a[o[i]];
      st = make_state(x, r, st.box.lengths());
      continue;
    }
    if (const std::string e = bench::set_option_arg(sp, key, v); !e.empty()) {
      std::fprintf(stderr, "ab_step: %s\n", e.c_str());
      return 2;
    }
  }
  Simulation sim(st, sp);
  for (int k = 0; k < warm; ++k) sim.step();
  const std::size_t h0 = sim.history().size();
#ifdef POLYLUB_PREDICTOR_REPEATS
  const std::uint64_t rep0 = sim.predictor_repeats();
#endif
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < steps; ++k) sim.step();
  const double w = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& H = sim.history();
  long it = 0, passes = 0, resolves = 0, frozen = 0;
  const StepRecord& start = H[h0 > 0 ? h0 - 1 : 0];  // the configuration the timed steps start from
  double sxy = 0.0, strain0 = start.strain;
  for (std::size_t k = h0; k < H.size(); ++k) {
    it += H[k].iterations;
    passes += H[k].contacts.passes;
    sxy += H[k].stress.total().xy;
#ifdef POLYLUB_RECORD_RESOLVES  // a revision with StepRecord::resolves (ab_build.sh builds older ones)
    resolves += H[k].resolves;
    frozen += H[k].frozen != 0;
#endif
  }
  // it/step: every solve of the configurations (before the twenty-fifth session's engine, the records held the
  // kept solve only: at kn = 1e8 about 3/4 of the iterations); passes/step: of the kept solves; frozen/step: the
  // records whose kept solve (or predictor) ended with a frozen set; steps/strain over the timed steps
  std::printf("%.4f ms/step %.2f it/step <sxy> %.17g %.2f passes/step %.3f resolves/step %.4f frozen/step %.0f "
              "steps/strain %.6g mean rate\n", 1e3 * w / steps, double(it) / steps, sxy / steps, double(passes) / steps,
              double(resolves) / steps, double(frozen) / steps, steps / std::fabs(H.back().strain - strain0),
              (H.back().strain - strain0) / (H.back().time - start.time));
#ifdef POLYLUB_PREDICTOR_REPEATS  // the predictor–corrector's predictors solved again after a freeze
  std::printf("%.4f predictor repeats/step\n", double(sim.predictor_repeats() - rep0) / steps);
#endif
  return 0;
}
