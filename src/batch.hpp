// polylub engine side: batched loops over M independent pairs (OpenMP).
// Layout: vectors (M,3), E (M,9) row-major, stresslets (M,9), all C order.
#pragma once

#include <cstddef>

#include "polylub/lubrication.hpp"
#include "polylub/simd.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace polylub {

inline int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

inline constexpr const char* kResistanceKeys[kResistanceCount] = {
    "XA11", "XA12", "XA21", "XA22", "YA11", "YA12", "YA21", "YA22", "YB11", "YB12", "YB21",
    "YB22", "XC11", "XC12", "XC21", "XC22", "YC11", "YC12", "YC21", "YC22", "XG11", "XG12",
    "XG21", "XG22", "YG11", "YG12", "YG21", "YG22", "YH11", "YH12", "YH21", "YH22", "XM11",
    "XM12", "XM21", "XM22", "YM11", "YM12", "YM21", "YM22", "ZM11", "ZM12", "ZM21", "ZM22"};

// Names of near_field::Fn, in enum order.
inline constexpr const char* kNearFieldNames[static_cast<int>(near_field::Fn::Count)] = {
    "XA11", "XA12", "YA11", "YA12", "YB11", "YB12", "XC11", "XC12", "YC11", "YC12", "XG11",
    "XG12", "YG11", "YG12", "YH11", "YH12", "XM11", "XM12", "YM11", "YM12", "ZM11", "ZM12"};

struct BatchInput {
  size_t M;
  const double *x1, *x2, *a, *b, *U1, *U2, *w1, *w2;
  const double* E;      // may be null: E = 0
  const double* Omega;  // may be null: Ω = 0
  const double* mu;
};

struct BatchOutput {
  double *F1, *F2, *T1, *T2;
  double *S1, *S2;  // null when stresslets are not wanted
};

namespace detail_batch {
inline Vec3 load3(const double* p, size_t i) noexcept { return {p[3 * i], p[3 * i + 1], p[3 * i + 2]}; }
inline void store3(double* p, size_t i, Vec3 v) noexcept {
  p[3 * i] = v.x; p[3 * i + 1] = v.y; p[3 * i + 2] = v.z;
}
inline Sym3 load_sym(const double* p, size_t i) noexcept {
  const double* e = p + 9 * i;  // symmetry is checked on the Python side
  return {e[0], e[4], e[8], e[1], e[2], e[5]};
}
inline void store_sym(double* p, size_t i, const Sym3& s) noexcept {
  double* o = p + 9 * i;
  o[0] = s.xx; o[1] = s.xy; o[2] = s.xz;
  o[3] = s.xy; o[4] = s.yy; o[5] = s.yz;
  o[6] = s.xz; o[7] = s.yz; o[8] = s.zz;
}

// Lanes per SIMD pack: 4 doubles fill an AVX2 register; wider packs spill.
inline constexpr int kLanes = 4;
using PackD = simd::Pack<kLanes>;

// Gather W consecutive pairs into pack lanes, and scatter the results back.
POLYLUB_INLINE void load3(Vec3T<PackD>& v, const double* p, size_t i) noexcept {
  for (int j = 0; j < kLanes; ++j) {
    v.x.v[j] = p[3 * (i + j)]; v.y.v[j] = p[3 * (i + j) + 1]; v.z.v[j] = p[3 * (i + j) + 2];
  }
}
POLYLUB_INLINE void load1(PackD& v, const double* p, size_t i) noexcept {
  for (int j = 0; j < kLanes; ++j) v.v[j] = p[i + j];
}
POLYLUB_INLINE void load_sym(Sym3T<PackD>& s, const double* p, size_t i) noexcept {
  for (int j = 0; j < kLanes; ++j) {
    const double* e = p + 9 * (i + j);
    s.xx.v[j] = e[0]; s.yy.v[j] = e[4]; s.zz.v[j] = e[8];
    s.xy.v[j] = e[1]; s.xz.v[j] = e[2]; s.yz.v[j] = e[5];
  }
}
POLYLUB_INLINE void store3(double* p, size_t i, const Vec3T<PackD>& v) noexcept {
  for (int j = 0; j < kLanes; ++j) {
    p[3 * (i + j)] = v.x.v[j]; p[3 * (i + j) + 1] = v.y.v[j]; p[3 * (i + j) + 2] = v.z.v[j];
  }
}
POLYLUB_INLINE void store_sym(double* p, size_t i, const Sym3T<PackD>& s) noexcept {
  for (int j = 0; j < kLanes; ++j) {
    double* o = p + 9 * (i + j);
    o[0] = s.xx.v[j]; o[1] = s.xy.v[j]; o[2] = s.xz.v[j];
    o[3] = s.xy.v[j]; o[4] = s.yy.v[j]; o[5] = s.yz.v[j];
    o[6] = s.xz.v[j]; o[7] = s.yz.v[j]; o[8] = s.zz.v[j];
  }
}

// The SIMD path covers the forms whose scalars are closed forms (leading and
// log order); the full-order table and the legacy form run pair by pair.
template <Form F, Order O>
inline constexpr bool kVectorised = O != Order::full && FormTraits<F>::simd;  // forms.hpp

template <Form F, class T>
POLYLUB_INLINE PairOutputT<T> kernel(const PairInputT<T>& p, const PairOptions& opt) noexcept {
  return FormTraits<F>::eval(p, opt);
}

// One thread's contiguous share of the pairs.  Kept out of the OpenMP region
// so that the compiler sees plain local pointers (no shared-variable reloads).
// Order and stresslet are template parameters so that each instantiation is
// one branch-free body.
// The in-contact rule of pair.hpp (carries_lubrication): the pairs with
// ξ ≤ 0 carry nothing when it is "off".
template <bool Stresslet>
void zero_in_contact(size_t begin, size_t end, const BatchInput& in, const PairOptions& opt, const BatchOutput& out) {
  for (size_t i = begin; i < end; ++i) {
    const double R = norm(load3(in.x2, i) - load3(in.x1, i));
    if (carries_lubrication(R <= in.a[i] + in.b[i], opt.in_contact)) continue;
    for (double* o : {out.F1, out.F2, out.T1, out.T2})
      for (int c = 0; c < 3; ++c) o[3 * i + c] = 0.0;
    if constexpr (Stresslet)
      for (double* o : {out.S1, out.S2})
        for (int c = 0; c < 9; ++c) o[9 * i + c] = 0.0;
  }
}

template <Form F, Order O, bool Stresslet>
void range(size_t begin, size_t end, const BatchInput in, const PairOptions options, const BatchOutput out) {
  PairOptions opt = options;
  opt.order = O;
  opt.stresslet = Stresslet;
  // Forms that read E only for the strain correction and never read Ω
  // (forms.hpp, flow = false): skip those loads (memory traffic dominates).
  const double* E = (FormTraits<F>::flow || opt.strain_correction) ? in.E : nullptr;
  const double* Om = FormTraits<F>::flow ? in.Omega : nullptr;
  size_t i = begin;
  if constexpr (kVectorised<F, O>) {
    for (; i + kLanes <= end; i += kLanes) {
      PairInputT<PackD> p;
      load3(p.x1, in.x1, i); load3(p.x2, in.x2, i);
      load1(p.a, in.a, i); load1(p.b, in.b, i);
      load3(p.U1, in.U1, i); load3(p.U2, in.U2, i);
      load3(p.w1, in.w1, i); load3(p.w2, in.w2, i);
      if (E) load_sym(p.E, E, i);
      if (Om) load3(p.Omega, Om, i);
      load1(p.mu, in.mu, i);
      const PairOutputT<PackD> r = kernel<F>(p, opt);
      store3(out.F1, i, r.F1); store3(out.F2, i, r.F2);
      store3(out.T1, i, r.T1); store3(out.T2, i, r.T2);
      if constexpr (Stresslet) { store_sym(out.S1, i, r.S1); store_sym(out.S2, i, r.S2); }
    }
  }
  for (; i < end; ++i) {
    PairInput p;
    p.x1 = load3(in.x1, i); p.x2 = load3(in.x2, i);
    p.a = in.a[i]; p.b = in.b[i];
    p.U1 = load3(in.U1, i); p.U2 = load3(in.U2, i);
    p.w1 = load3(in.w1, i); p.w2 = load3(in.w2, i);
    p.E = E ? load_sym(E, i) : Sym3{};
    p.Omega = Om ? load3(Om, i) : Vec3{};
    p.mu = in.mu[i];
    const PairOutput r = kernel<F>(p, opt);
    store3(out.F1, i, r.F1); store3(out.F2, i, r.F2);
    store3(out.T1, i, r.T1); store3(out.T2, i, r.T2);
    if constexpr (Stresslet) { store_sym(out.S1, i, r.S1); store_sym(out.S2, i, r.S2); }
  }
  if (opt.in_contact != ContactLubrication::frozen) zero_in_contact<Stresslet>(begin, end, in, opt, out);
}

template <Form F, Order O, bool Stresslet>
void loop(const BatchInput& in, const PairOptions& opt, const BatchOutput& out, int threads) {
#ifdef _OPENMP
  const int nt = threads > 0 ? threads : omp_get_max_threads();
  if (nt > 1 && in.M >= 1024) {
#pragma omp parallel num_threads(nt)
    {
      const size_t t = static_cast<size_t>(omp_get_thread_num()), T = static_cast<size_t>(omp_get_num_threads());
      range<F, O, Stresslet>(in.M * t / T, in.M * (t + 1) / T, in, opt, out);
    }
    return;
  }
#endif
  (void)threads;
  range<F, O, Stresslet>(0, in.M, in, opt, out);
}

template <Form F, Order O>
void run_order(const BatchInput& in, const PairOptions& opt, const BatchOutput& out, int threads) {
  if (out.S1 && out.S2) loop<F, O, true>(in, opt, out, threads);
  else loop<F, O, false>(in, opt, out, threads);
}

template <Form F>
void run_form(const BatchInput& in, const PairOptions& opt, const BatchOutput& out, int threads) {
  switch (opt.order) {
    case Order::leading: run_order<F, Order::leading>(in, opt, out, threads); break;
    case Order::log: run_order<F, Order::log>(in, opt, out, threads); break;
    case Order::full: run_order<F, Order::full>(in, opt, out, threads); break;
  }
}
}  // namespace detail_batch

inline void run_batch(Form form, const BatchInput& in, const PairOptions& opt, const BatchOutput& out,
                      int threads) {
  using namespace detail_batch;
  switch (form) {  // one case per row of forms.hpp
#define POLYLUB_FORM_RUN(name, kernel, simd, flow, full, scalars) \
  case Form::name: run_form<Form::name>(in, opt, out, threads); break;
    POLYLUB_FORMS(POLYLUB_FORM_RUN)
#undef POLYLUB_FORM_RUN
  }
}

inline void run_resistance(Order order, size_t M, const double* a, const double* b, const double* xi,
                           bool pair_only, double* out, int threads) {
  const long long n = static_cast<long long>(M);
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads > 0 ? threads : omp_get_max_threads())
#endif
  for (long long k = 0; k < n; ++k) {
    const Resistance r = resistance(a[k], b[k], xi[k], order, pair_only);
    const double* v = reinterpret_cast<const double*>(&r);
    for (int j = 0; j < kResistanceCount; ++j) out[k * kResistanceCount + j] = v[j];
  }
  (void)threads;
}

}  // namespace polylub
