// polylub engine: 6×6 block kernels of the solver (solver.hpp): block
// factorisations and inverses, a body's six numbers in SIMD registers (R6)
// with products by column-major blocks, and the compact pair coupling of the
// simplified form (resistance_matrix.hpp, CompactPair), one entry at a time
// (compact_madd) or four at a time in SIMD lanes (CompactGroup,
// compact_groups_madd: AVX2/FMA intrinsics where available, GCC/Clang vector
// extensions or plain loops otherwise; the same arithmetic up to rounding).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>

#if (defined(__GNUC__) || defined(__clang__)) && defined(__AVX__) && defined(__FMA__)
#define POLYLUB_ENGINE_AVX 1
#include <immintrin.h>
#endif

#include "engine/resistance_matrix.hpp"

namespace polylub::engine {

// The triangular loops of the 6×6 factors unrolled in full: their bounds are then constants, and the
// compiler emits straight-line code, 5× fewer instructions (docs/benchmarks.md, fourteenth session).  The
// operations and their order are the same; with FMA the compiler may contract other pairs of them into
// fused multiply-adds than in the rolled loops, which moves results at the rounding level.
#if defined(__GNUC__) && !defined(__clang__)
#define POLYLUB_UNROLL6 _Pragma("GCC unroll 6")
#elif defined(__clang__)
#define POLYLUB_UNROLL6 _Pragma("unroll")
#else
#define POLYLUB_UNROLL6
#endif

// 6×6 block factor: Cholesky for SPD blocks, partial-pivot LU otherwise.
struct BlockFactor {
  double L[36] = {};
  double rdiag[6] = {};  // Cholesky: 1 / C_jj
  int piv[6] = {0, 1, 2, 3, 4, 5};
  bool lu = false;

  bool factor(const Block6& A, bool symmetric) noexcept {
    if (symmetric && cholesky(A)) return true;
    return lu_factor(A);
  }
  void solve(const double* b, double* x) const noexcept {
    if (!lu) {
      double y[6];
      for (int i = 0; i < 6; ++i) {
        double s = b[i];
        for (int k = 0; k < i; ++k) s -= L[6 * i + k] * y[k];
        y[i] = s / L[6 * i + i];
      }
      for (int i = 5; i >= 0; --i) {
        double s = y[i];
        for (int k = i + 1; k < 6; ++k) s -= L[6 * k + i] * x[k];
        x[i] = s / L[6 * i + i];
      }
      return;
    }
    double y[6];
    for (int i = 0; i < 6; ++i) y[i] = b[piv[i]];
    for (int i = 0; i < 6; ++i)
      for (int k = 0; k < i; ++k) y[i] -= L[6 * i + k] * y[k];
    for (int i = 5; i >= 0; --i) {
      double s = y[i];
      for (int k = i + 1; k < 6; ++k) s -= L[6 * i + k] * x[k];
      x[i] = s / L[6 * i + i];
    }
  }

  // The explicit inverse, column-major.  Cholesky: D⁻¹ = C⁻ᵀ C⁻¹ with C⁻¹
  // by forward substitution (six divisions), symmetric bit for bit; LU: six
  // solves with the unit vectors.
  void inverse(Block6& out) const noexcept {
    if (!lu) {
      double M[36] = {};  // C⁻¹, lower triangular, row-major
      POLYLUB_UNROLL6
      for (int j = 0; j < 6; ++j) {
        M[6 * j + j] = rdiag[j];
        POLYLUB_UNROLL6
        for (int i = j + 1; i < 6; ++i) {
          double s = 0.0;
          POLYLUB_UNROLL6
          for (int k = j; k < i; ++k) s += L[6 * i + k] * M[6 * k + j];
          M[6 * i + j] = -s * rdiag[i];
        }
      }
      POLYLUB_UNROLL6
      for (int r = 0; r < 6; ++r)
        POLYLUB_UNROLL6
        for (int c = 0; c <= r; ++c) {  // (C⁻ᵀ C⁻¹)_rc = Σ_{k ≥ r} M_kr M_kc
          double s = 0.0;
          POLYLUB_UNROLL6
          for (int k = r; k < 6; ++k) s += M[6 * k + r] * M[6 * k + c];
          out[6 * c + r] = s;
          out[6 * r + c] = s;
        }
      return;
    }
    for (int c = 0; c < 6; ++c) {
      double e[6] = {0, 0, 0, 0, 0, 0}, col[6];
      e[c] = 1.0;
      solve(e, col);
      for (int r = 0; r < 6; ++r) out[6 * c + r] = col[r];
    }
  }

 private:
  bool cholesky(const Block6& A) noexcept {
    lu = false;
    POLYLUB_UNROLL6
    for (int j = 0; j < 6; ++j) {
      double d = A[6 * j + j];
      POLYLUB_UNROLL6
      for (int k = 0; k < j; ++k) d -= L[6 * j + k] * L[6 * j + k];
      if (!(d > 0.0)) return false;
      L[6 * j + j] = std::sqrt(d);
      rdiag[j] = 1.0 / L[6 * j + j];
      POLYLUB_UNROLL6
      for (int i = j + 1; i < 6; ++i) {
        double s = A[6 * i + j];
        POLYLUB_UNROLL6
        for (int k = 0; k < j; ++k) s -= L[6 * i + k] * L[6 * j + k];
        L[6 * i + j] = s * rdiag[j];
      }
    }
    return true;
  }
  bool lu_factor(const Block6& A) noexcept {
    lu = true;
    for (int t = 0; t < 36; ++t) L[t] = A[t];
    for (int i = 0; i < 6; ++i) piv[i] = i;
    for (int c = 0; c < 6; ++c) {
      int p = c;
      for (int r = c + 1; r < 6; ++r)
        if (std::fabs(L[6 * r + c]) > std::fabs(L[6 * p + c])) p = r;
      if (!(std::fabs(L[6 * p + c]) > 0.0)) return false;
      if (p != c) {
        for (int t = 0; t < 6; ++t) std::swap(L[6 * p + t], L[6 * c + t]);
        std::swap(piv[p], piv[c]);
      }
      for (int r = c + 1; r < 6; ++r) {
        const double f = L[6 * r + c] / L[6 * c + c];
        L[6 * r + c] = f;
        for (int t = c + 1; t < 6; ++t) L[6 * r + t] -= f * L[6 * c + t];
      }
    }
    return true;
  }
};

// Six numbers of a body (U, ω or F, T) in SIMD registers: rows 0–3 and 4–5
// are two lanes (GCC/Clang vector extensions, a plain array otherwise).
#if defined(__GNUC__) || defined(__clang__)
typedef double v4d __attribute__((vector_size(32)));
typedef double v2d __attribute__((vector_size(16)));
struct R6 {
  v4d a;
  v2d b;
  double operator[](int i) const noexcept { return i < 4 ? a[i] : b[i - 4]; }
};
inline R6 zero6() noexcept { return {v4d{0, 0, 0, 0}, v2d{0, 0}}; }
inline R6 load6(const double* p) noexcept {
  R6 r;
  std::memcpy(&r.a, p, sizeof r.a);
  std::memcpy(&r.b, p + 4, sizeof r.b);
  return r;
}
inline void store6(double* p, const R6& r) noexcept {
  std::memcpy(p, &r.a, sizeof r.a);
  std::memcpy(p + 4, &r.b, sizeof r.b);
}
inline R6 operator+(const R6& x, const R6& y) noexcept { return {x.a + y.a, x.b + y.b}; }
inline R6 operator-(const R6& x, const R6& y) noexcept { return {x.a - y.a, x.b - y.b}; }
inline R6 operator*(double s, const R6& x) noexcept { return {s * x.a, s * x.b}; }
inline R6 mul6(const R6& x, const R6& y) noexcept { return {x.a * y.a, x.b * y.b}; }
inline double hsum6(const R6& x) noexcept { return ((x.a[0] + x.a[1]) + (x.a[2] + x.a[3])) + (x.b[0] + x.b[1]); }
// acc + B x, B stored column-major.
inline R6 colmajor_madd(const Block6& B, const R6& x, R6 acc) noexcept {
  for (int c = 0; c < 6; ++c) {
    v4d bl;
    v2d bh;
    std::memcpy(&bl, B.data() + 6 * c, sizeof bl);
    std::memcpy(&bh, B.data() + 6 * c + 4, sizeof bh);
    const double xc = x[c];
    acc.a += bl * xc;
    acc.b += bh * xc;
  }
  return acc;
}
#else
struct R6 {
  double v[6];
  double operator[](int i) const noexcept { return v[i]; }
};
inline R6 zero6() noexcept { return {{0, 0, 0, 0, 0, 0}}; }
inline R6 load6(const double* p) noexcept { R6 r; for (int i = 0; i < 6; ++i) r.v[i] = p[i]; return r; }
inline void store6(double* p, const R6& r) noexcept { for (int i = 0; i < 6; ++i) p[i] = r.v[i]; }
inline R6 operator+(const R6& x, const R6& y) noexcept { R6 r; for (int i = 0; i < 6; ++i) r.v[i] = x.v[i] + y.v[i]; return r; }
inline R6 operator-(const R6& x, const R6& y) noexcept { R6 r; for (int i = 0; i < 6; ++i) r.v[i] = x.v[i] - y.v[i]; return r; }
inline R6 operator*(double s, const R6& x) noexcept { R6 r; for (int i = 0; i < 6; ++i) r.v[i] = s * x.v[i]; return r; }
inline R6 mul6(const R6& x, const R6& y) noexcept { R6 r; for (int i = 0; i < 6; ++i) r.v[i] = x.v[i] * y.v[i]; return r; }
inline double hsum6(const R6& x) noexcept { return ((x.v[0] + x.v[1]) + (x.v[2] + x.v[3])) + (x.v[4] + x.v[5]); }
inline R6 colmajor_madd(const Block6& B, const R6& x, R6 acc) noexcept {
  for (int c = 0; c < 6; ++c)
    for (int r = 0; r < 6; ++r) acc.v[r] += B[6 * c + r] * x.v[c];
  return acc;
}
#endif
inline R6 colmajor_mul(const Block6& B, const R6& x) noexcept { return colmajor_madd(B, x, zero6()); }
inline double dot6(const R6& x, const R6& y) noexcept { return hsum6(mul6(x, y)); }

// A compact pair entry of a row: the core's row form of (P1) (n, X_A − Y_A,
// Y_A and the coefficients b1, b2, c of the row's orientation;
// include/polylub/pair_operator.hpp, coupling_row), and its product.
using RowCompact = polylub::CouplingRow;
// acc += [[−A, b1 [n]×], [b2 [n]×, c P]] x
inline void compact_madd(const RowCompact& q, const double* x, double* acc) noexcept {
  polylub::coupling_row_madd(q, x, acc);
}

// Four compact entries of a row, lane-interleaved (structure of arrays):
// f[k][l] is field k (nx, ny, nz, X_A − Y_A, Y_A, b1, b2, c; RowCompact) of
// entry l, so that four entries are evaluated together in SIMD lanes.  A row
// pads each of its halves to whole groups with zero entries.
struct alignas(32) CompactGroup {
  double f[8][4];
  void set(int l, const RowCompact& q) noexcept {
    const double v[8] = {q.nx, q.ny, q.nz, q.xa, q.ya, q.b1, q.b2, q.c};
    for (int k = 0; k < 8; ++k) f[k][l] = v[k];
  }
};

// acc + Σ_{q ∈ [g0, g1)} Σ_l (entry l of group q) x_{col[4q + l]}: compact_madd
// in four lanes, the lanes summed at the end in a fixed order (deterministic).
inline R6 compact_groups_madd(const CompactGroup* g, std::size_t g0, std::size_t g1, const std::uint32_t* col,
                              const double* x, R6 acc) noexcept {
  if (g0 == g1) return acc;
#if defined(POLYLUB_ENGINE_AVX)
  v4d a[6] = {};
  for (std::size_t q = g0; q < g1; ++q) {
    const std::uint32_t* c = col + 4 * q;
    const double *x0 = x + 6 * std::size_t{c[0]}, *x1 = x + 6 * std::size_t{c[1]}, *x2 = x + 6 * std::size_t{c[2]},
                 *x3 = x + 6 * std::size_t{c[3]};
    // 4×6 transpose of the four columns: (ux, uy, uz, wx) from a 4×4, (wy, wz) from a 4×2
    const __m256d r0 = _mm256_loadu_pd(x0), r1 = _mm256_loadu_pd(x1), r2 = _mm256_loadu_pd(x2),
                  r3 = _mm256_loadu_pd(x3);
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1), t2 = _mm256_unpacklo_pd(r2, r3),
                  t3 = _mm256_unpackhi_pd(r2, r3);
    const __m256d ux = _mm256_permute2f128_pd(t0, t2, 0x20), uz = _mm256_permute2f128_pd(t0, t2, 0x31),
                  uy = _mm256_permute2f128_pd(t1, t3, 0x20), wx = _mm256_permute2f128_pd(t1, t3, 0x31);
    const __m256d e0 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(x0 + 4)), _mm_loadu_pd(x2 + 4), 1),
                  e1 = _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(x1 + 4)), _mm_loadu_pd(x3 + 4), 1);
    const __m256d wy = _mm256_unpacklo_pd(e0, e1), wz = _mm256_unpackhi_pd(e0, e1);
    const double* f = &g[q].f[0][0];
    const polylub::CouplingRowT<v4d> e{_mm256_load_pd(f),      _mm256_load_pd(f + 4),  _mm256_load_pd(f + 8),
                                       _mm256_load_pd(f + 12), _mm256_load_pd(f + 16), _mm256_load_pd(f + 20),
                                       _mm256_load_pd(f + 24), _mm256_load_pd(f + 28)};
    const v4d xs[6] = {ux, uy, uz, wx, wy, wz};
    polylub::coupling_row_madd(e, xs, a);  // (P1), the four entries in the lanes
  }
  const __m256d a0 = a[0], a1 = a[1], a2 = a[2], a3 = a[3], a4 = a[4], a5 = a[5];
  // lanes summed as (l0 + l1) + (l2 + l3)
  const __m256d h01 = _mm256_hadd_pd(a0, a1), h23 = _mm256_hadd_pd(a2, a3), h45 = _mm256_hadd_pd(a4, a5);
  const __m128d s01 = _mm_add_pd(_mm256_castpd256_pd128(h01), _mm256_extractf128_pd(h01, 1));
  const __m128d s23 = _mm_add_pd(_mm256_castpd256_pd128(h23), _mm256_extractf128_pd(h23, 1));
  const __m128d s45 = _mm_add_pd(_mm256_castpd256_pd128(h45), _mm256_extractf128_pd(h45, 1));
  acc.a += static_cast<v4d>(_mm256_set_m128d(s23, s01));
  acc.b += static_cast<v2d>(s45);
  return acc;
#elif defined(__GNUC__)
  typedef double v4 __attribute__((vector_size(32)));
  v4 a[6] = {};
  for (std::size_t q = g0; q < g1; ++q) {
    const std::uint32_t* c = col + 4 * q;
    const double *x0 = x + 6 * std::size_t{c[0]}, *x1 = x + 6 * std::size_t{c[1]}, *x2 = x + 6 * std::size_t{c[2]},
                 *x3 = x + 6 * std::size_t{c[3]};
    v4 xs[6];
    for (int t = 0; t < 6; ++t) xs[t] = v4{x0[t], x1[t], x2[t], x3[t]};
    v4 f[8];
    std::memcpy(f, g[q].f, sizeof f);
    const polylub::CouplingRowT<v4> e{f[0], f[1], f[2], f[3], f[4], f[5], f[6], f[7]};
    polylub::coupling_row_madd(e, xs, a);  // (P1), the four entries in the lanes
  }
  const v4 a0 = a[0], a1 = a[1], a2 = a[2], a3 = a[3], a4 = a[4], a5 = a[5];
  acc.a += v4d{(a0[0] + a0[1]) + (a0[2] + a0[3]), (a1[0] + a1[1]) + (a1[2] + a1[3]),
               (a2[0] + a2[1]) + (a2[2] + a2[3]), (a3[0] + a3[1]) + (a3[2] + a3[3])};
  acc.b += v2d{(a4[0] + a4[1]) + (a4[2] + a4[3]), (a5[0] + a5[1]) + (a5[2] + a5[3])};
  return acc;
#else
  double a[6][4] = {};
  for (std::size_t q = g0; q < g1; ++q)
    for (int l = 0; l < 4; ++l) {
      const RowCompact e{g[q].f[0][l], g[q].f[1][l], g[q].f[2][l], g[q].f[3][l],
                         g[q].f[4][l], g[q].f[5][l], g[q].f[6][l], g[q].f[7][l]};
      double o[6] = {0, 0, 0, 0, 0, 0};
      compact_madd(e, x + 6 * std::size_t{col[4 * q + l]}, o);
      for (int t = 0; t < 6; ++t) a[t][l] += o[t];
    }
  for (int t = 0; t < 6; ++t) acc.v[t] += (a[t][0] + a[t][1]) + (a[t][2] + a[t][3]);
  return acc;
#endif
}

}  // namespace polylub::engine
