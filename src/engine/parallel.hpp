// polylub engine: thread control and reductions whose result does not depend
// on the number of threads (bit-identical runs for any thread count).
//
// Every parallel loop of the engine writes disjoint outputs (per body or per
// pair); sums over many terms go through `det_sum`, which adds fixed-size
// chunks in parallel and then the chunk sums serially in chunk order.
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace polylub::engine {

// Bodies per thread below which a thread does not pay: on the 2-core
// development VM two threads gave 0.97× one at N = 1,000 and 1.04× at 4,000
// (1.24× at 16,000, 1.39× at 32,000); on the 2-core AMD host, with the chunked
// sweeps, 1.06× at 1,000 and 1.1–1.2× at 4,000 (docs/benchmarks.md, "Threads by
// problem size").  A second thread on a busy core costs more than it gains at
// small N, so N = 1,000 stays on one.
inline constexpr std::size_t kBodiesPerThread = 2000;

// Number of threads for `threads`: itself when > 0; otherwise (0: "auto")
// all available, but no more than one per kBodiesPerThread bodies of the
// problem (bodies = 0: unknown, all available).
inline int resolve_threads(int threads, std::size_t bodies = 0) noexcept {
#ifdef _OPENMP
  if (threads > 0) return threads;
  const int all = omp_get_max_threads();
  if (bodies == 0) return all;
  const std::size_t want = std::max<std::size_t>(1, bodies / kBodiesPerThread);
  return static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(all), want));
#else
  (void)threads;
  (void)bodies;
  return 1;
#endif
}

inline constexpr std::size_t kChunk = 2048;

// Loops of at most this many iterations (reductions: 16 times as many terms)
// run serially: a parallel region's start-up and barriers cost microseconds,
// and milliseconds on an oversubscribed machine.  The tests lower it to
// exercise the parallel paths on small systems.
inline std::size_t& par_threshold() noexcept {
  static std::size_t t = 4096;
  return t;
}

// Σ_k f(k) for k in [0, n), deterministic for any thread count (T: double,
// Sym3, ... anything with + and a value-initialised zero).
template <class T = double, class F>
T det_sum(std::size_t n, int threads, F&& f) {
  const std::size_t nchunks = (n + kChunk - 1) / kChunk;
  if (nchunks <= 1 || threads <= 1 || n <= 16 * par_threshold()) {  // the same chunked order as in parallel
    if (nchunks > 1) {
      T s{};
      for (std::size_t c = 0; c < nchunks; ++c) {
        const std::size_t k0 = c * kChunk, k1 = std::min(n, k0 + kChunk);
        T t{};
        for (std::size_t k = k0; k < k1; ++k) t = t + f(k);
        s = s + t;
      }
      return s;
    }
    T s{};
    for (std::size_t k = 0; k < n; ++k) s = s + f(k);
    return s;
  }
  std::vector<T> part(nchunks, T{});
  const long long nc = static_cast<long long>(nchunks);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long long c = 0; c < nc; ++c) {
    const std::size_t k0 = static_cast<std::size_t>(c) * kChunk, k1 = std::min(n, k0 + kChunk);
    T s{};
    for (std::size_t k = k0; k < k1; ++k) s = s + f(k);
    part[static_cast<std::size_t>(c)] = s;
  }
  T s{};
  for (const T& p : part) s = s + p;
  return s;
}

// Σ_k u[k] v[k] (v null: Σ_k u[k]) over the chunks of det_sum, each chunk
// summed in four interleaved partial sums (k mod 4) combined as
// (s0 + s1) + (s2 + s3): a shorter dependency chain than det_sum's, the same
// result for any thread count.
inline double det_dot(const double* u, const double* v, std::size_t n, int threads) {
  auto chunk = [&](std::size_t c) {
    const std::size_t k0 = c * kChunk, k1 = std::min(n, k0 + kChunk);
    double s[4] = {0.0, 0.0, 0.0, 0.0};
    std::size_t k = k0;
    for (; k + 4 <= k1; k += 4)
      for (int l = 0; l < 4; ++l) s[l] += v ? u[k + l] * v[k + l] : u[k + l];
    for (int l = 0; k < k1; ++k, ++l) s[l] += v ? u[k] * v[k] : u[k];
    return (s[0] + s[1]) + (s[2] + s[3]);
  };
  const std::size_t nchunks = (n + kChunk - 1) / kChunk;
  if (nchunks <= 1 || threads <= 1 || n <= 16 * par_threshold()) {
    double s = 0.0;
    for (std::size_t c = 0; c < nchunks; ++c) s = s + chunk(c);
    return s;
  }
  std::vector<double> part(nchunks, 0.0);
  const long long nc = static_cast<long long>(nchunks);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long long c = 0; c < nc; ++c) part[static_cast<std::size_t>(c)] = chunk(static_cast<std::size_t>(c));
  double s = 0.0;
  for (double t : part) s = s + t;
  return s;
}

// for k in [0, n): f(k), with disjoint writes; parallel when the loop's
// total work (in rows) exceeds par_threshold().
template <class F>
void par_for_work(std::size_t n, std::size_t work, int threads, F&& f) {
  if (threads <= 1 || work <= par_threshold()) {
    for (std::size_t k = 0; k < n; ++k) f(k);
    return;
  }
  const long long nn = static_cast<long long>(n);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long long k = 0; k < nn; ++k) f(static_cast<std::size_t>(k));
}

// for k in [0, n): f(k), with disjoint writes.
template <class F>
void par_for(std::size_t n, int threads, F&& f) {
  par_for_work(n, n, threads, std::forward<F>(f));
}

}  // namespace polylub::engine
