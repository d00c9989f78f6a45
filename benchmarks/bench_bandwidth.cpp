// The host's memory bandwidth, one thread and two (issue 13: the roofline of the SGS-CG at large N).
//
// At N = 10^5 the solver's rows, inverses and vectors (~200 MB) stream from memory on every CG iteration, so
// the time per particle-iteration there cannot fall below (bytes per row-iteration)/(bandwidth of one core),
// and two threads cannot gain more than the bandwidth of two cores over that of one.  This measures both, with
// STREAM's kernels (McCalpin 1995) over arrays of 3 x `mib` MiB, far beyond the last-level cache:
//
//   c++ -std=gnu++17 -O3 -march=native -fopenmp benchmarks/bench_bandwidth.cpp -o /tmp/bw
//   /tmp/bw [mib=128] [reps=10]
//
// It prints GB/s (10^9 bytes per second, the bytes the kernel must move: read 1, copy and scale 2, add and
// triad 3 arrays of 8-byte words, no write-allocate counted) as the best of `reps` for 1 and 2 threads, and
// the ratio.  Run it with the machine otherwise idle.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const long mib = argc > 1 ? std::strtol(argv[1], nullptr, 10) : 128;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 10;
  if (mib < 1 || mib > (1L << 20) || reps < 1) {
    std::fprintf(stderr, "usage: bench_bandwidth [mib >= 1] [reps >= 1]\n");
    return 2;
  }
  const long n = mib * 1024 * 1024 / static_cast<long>(sizeof(double));
  // uninitialised, so that the first touch is the threads' (below)
  std::unique_ptr<double[]> pa(new double[n]), pb(new double[n]), pc(new double[n]);
  double *a = pa.get(), *b = pb.get(), *c = pc.get();
  const char* names[5] = {"read", "copy", "scale", "add", "triad"};
  const double words[5] = {1, 2, 2, 3, 3};
  double best[2][5] = {};
  volatile double sink = 0.0;
  for (int t = 1; t <= 2; ++t) {
    omp_set_num_threads(t);
#pragma omp parallel for schedule(static)  // first touch by the threads that use the pages
    for (long i = 0; i < n; ++i) { a[i] = 1.0; b[i] = 2.0; c[i] = 0.5; }
    for (int r = 0; r < reps; ++r)
      for (int k = 0; k < 5; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        double s = 0.0;
        switch (k) {
          case 0:
#pragma omp parallel for simd schedule(static) reduction(+ : s)
            for (long i = 0; i < n; ++i) s += a[i];
            break;
          case 1:
#pragma omp parallel for schedule(static)
            for (long i = 0; i < n; ++i) c[i] = a[i];
            break;
          case 2:
#pragma omp parallel for schedule(static)
            for (long i = 0; i < n; ++i) b[i] = 3.0 * c[i];
            break;
          case 3:
#pragma omp parallel for schedule(static)
            for (long i = 0; i < n; ++i) c[i] = a[i] + b[i];
            break;
          default:
#pragma omp parallel for schedule(static)
            for (long i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
        }
        const double w = seconds_since(t0);
        sink = sink + s;
        best[t - 1][k] = std::max(best[t - 1][k], words[k] * 8.0 * static_cast<double>(n) / w / 1e9);
      }
  }
  std::printf("arrays of %ld MiB, best of %d\n%-6s %14s %14s %8s\n", mib, reps, "kernel", "1 thread", "2 threads",
              "ratio");
  for (int k = 0; k < 5; ++k)
    std::printf("%-6s %9.2f GB/s %9.2f GB/s %8.2f\n", names[k], best[0][k], best[1][k], best[1][k] / best[0][k]);
  return sink == 12345.678 ? 1 : 0;
}
