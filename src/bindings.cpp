// polylub._core: thin nanobind layer over the header-only core.
// Argument checking and broadcasting live in python/polylub/; here the arrays
// arrive contiguous, float64 and of consistent length M.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include <optional>
#include <string>

#include <algorithm>
#include <cmath>
#include <utility>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <stdexcept>

#include "polylub/lubrication.hpp"
#include "batch.hpp"

namespace nb = nanobind;
using namespace polylub;

void bind_engine(nb::module_& m);  // src/engine_bindings.cpp

namespace {

template <class T>
using In = nb::ndarray<const T, nb::c_contig, nb::device::cpu>;
using Out = nb::ndarray<nb::numpy, double>;

// A fresh numpy array of the given shape owning its buffer.
Out new_array(std::initializer_list<size_t> shape) {
  size_t n = 1;
  for (size_t s : shape) n *= s;
  double* data = new double[n == 0 ? 1 : n];
  nb::capsule owner(data, [](void* p) noexcept { delete[] static_cast<double*>(p); });
  return Out(data, shape.size(), shape.begin(), owner);
}

size_t rows(const In<double>& arr, size_t width, const char* name) {
  if (arr.ndim() != 2 || arr.shape(1) != width)
    throw std::invalid_argument(std::string(name) + ": expected shape (M, " + std::to_string(width) + ")");
  return arr.shape(0);
}

using OutArr = nb::ndarray<double, nb::c_contig, nb::device::cpu>;

// An enum of pair.hpp by name (its names table, index = value); invalid_argument naming `key`.
template <class Enum, std::size_t N>
Enum enum_of(const char* const (&names)[N], const std::string& name, const char* key) {
  std::string all;
  for (std::size_t i = 0; i < N; ++i) {
    if (name == names[i]) return static_cast<Enum>(i);
    all += (i ? ", " : "") + std::string(names[i]);
  }
  throw std::invalid_argument(std::string(key) + ": unknown value '" + name + "'; expected one of " + all);
}

struct BatchArgs {
  BatchInput in;
  PairOptions opt;
};

BatchArgs check_batch(int order, In<double>& x1, In<double>& x2, In<double>& a, In<double>& b,
                      In<double>& U1, In<double>& U2, In<double>& w1, In<double>& w2,
                      std::optional<In<double>>& E, std::optional<In<double>>& Omega, In<double>& mu,
                      bool strain_correction, double h_min, bool pair_only, bool stresslet,
                      const std::string& regularization, const std::string& in_contact) {
  const size_t M = rows(x1, 3, "x1");
  for (auto* p : {&x2, &U1, &U2, &w1, &w2})
    if (rows(*p, 3, "vector") != M) throw std::invalid_argument("vector inputs differ in length");
  if (a.size() != M || b.size() != M || mu.size() != M)
    throw std::invalid_argument("a, b, mu: expected shape (M,)");
  if (E && rows(*E, 9, "E") != M) throw std::invalid_argument("E: expected shape (M, 9)");
  if (Omega && rows(*Omega, 3, "Omega") != M) throw std::invalid_argument("Omega: expected (M, 3)");
  if (order < 0 || order >= kOrders) throw std::invalid_argument("order: expected 0.." + std::to_string(kOrders - 1));
  BatchArgs r{{M, x1.data(), x2.data(), a.data(), b.data(), U1.data(), U2.data(), w1.data(),
               w2.data(), E ? E->data() : nullptr, Omega ? Omega->data() : nullptr, mu.data()},
              PairOptions{}};
  r.opt.order = static_cast<Order>(order);
  r.opt.strain_correction = strain_correction;
  r.opt.h_min = h_min;
  r.opt.regularization = enum_of<Regularization>(kRegularizationNames, regularization, "regularization");
  r.opt.in_contact = enum_of<ContactLubrication>(kContactLubricationNames, in_contact, "in_contact");
  r.opt.pair_only = pair_only;
  r.opt.stresslet = stresslet;
  return r;
}

std::string g3(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

// The inputs, checked in place (python/polylub/_pair.py leaves this to us, so that a batch call makes no
// temporaries): every value finite; E symmetric and traceless to 1e-12 of its largest entry (the messages of
// _checks.strain_rate); coincident centres have no normal; without a gap floor touching or overlapping spheres
// are an error.  The messages name the argument (and the pair).
void check_inputs(const BatchInput& in, double h_min) {
  const std::pair<const double*, std::size_t> arrays[] = {
      {in.x1, 3}, {in.x2, 3}, {in.a, 1}, {in.b, 1}, {in.U1, 3}, {in.U2, 3}, {in.w1, 3}, {in.w2, 3},
      {in.E, 9}, {in.Omega, 3}, {in.mu, 1}};
  const char* names[] = {"x1", "x2", "a", "b", "U1", "U2", "w1", "w2", "E", "Omega", "mu"};
  for (std::size_t q = 0; q < std::size(arrays); ++q) {
    const double* p = arrays[q].first;
    if (!p) continue;
    const std::size_t n = arrays[q].second * in.M;
    for (std::size_t k = 0; k < n; ++k)
      if (!std::isfinite(p[k])) throw std::invalid_argument(std::string(names[q]) + ": contains NaN or inf");
  }
  if (in.E) {
    double asym = 0.0, trace = 0.0;
    bool bad_sym = false, bad_tr = false;
    for (std::size_t k = 0; k < in.M; ++k) {
      const double* e = in.E + 9 * k;
      double scale = 0.0;
      for (int c = 0; c < 9; ++c) scale = std::max(scale, std::fabs(e[c]));
      const double tol = 1e-12 * (scale > 0.0 ? scale : 1.0);
      const double s = std::max({std::fabs(e[1] - e[3]), std::fabs(e[2] - e[6]), std::fabs(e[5] - e[7])});
      const double t = std::fabs(e[0] + e[4] + e[8]);
      asym = std::max(asym, s);
      trace = std::max(trace, t);
      bad_sym = bad_sym || s > tol;
      bad_tr = bad_tr || t > tol;
    }
    if (bad_sym) throw std::invalid_argument("E: must be symmetric (max |E - E^T| = " + g3(asym) + ")");
    if (bad_tr) throw std::invalid_argument("E: must be traceless (max |tr E| = " + g3(trace) + ")");
  }
  std::size_t worst = in.M;
  double hmin = 0.0;
  for (std::size_t k = 0; k < in.M; ++k) {
    const double* p = in.x1 + 3 * k;
    const double* q = in.x2 + 3 * k;
    const double d0 = q[0] - p[0], d1 = q[1] - p[1], d2 = q[2] - p[2];
    const double R = std::sqrt(d0 * d0 + d1 * d1 + d2 * d2);
    if (R == 0.0)
      throw std::invalid_argument("x2: coincides with x1 for pair " + std::to_string(k) + "; the normal is undefined");
    const double h = R - in.a[k] - in.b[k];
    if (h_min == 0.0 && h <= 0.0 && (worst == in.M || h < hmin)) {
      worst = k;
      hmin = h;
    }
  }
  if (worst < in.M)
    throw std::invalid_argument("x2: spheres touch or overlap (gap h = " + g3(hmin) + " <= 0 for pair " +
                                std::to_string(worst) + "); pass h_min to floor the gap");
}

void run_checked(int form, const BatchArgs& args, const BatchOutput& out, int threads) {
  if (form < 0 || form >= kForms) throw std::invalid_argument("form: expected 0.." + std::to_string(kForms - 1));
  check_inputs(args.in, args.opt.h_min);
  nb::gil_scoped_release release;
  run_batch(static_cast<Form>(form), args.in, args.opt, out, threads);
}

nb::tuple pair_batch(int form, int order, In<double> x1, In<double> x2, In<double> a, In<double> b,
                     In<double> U1, In<double> U2, In<double> w1, In<double> w2,
                     std::optional<In<double>> E, std::optional<In<double>> Omega, In<double> mu,
                     bool strain_correction, double h_min, bool pair_only, bool stresslet,
                     int threads, const std::string& regularization, const std::string& in_contact) {
  const BatchArgs args = check_batch(order, x1, x2, a, b, U1, U2, w1, w2, E, Omega, mu,
                                     strain_correction, h_min, pair_only, stresslet, regularization, in_contact);
  const size_t M = args.in.M;
  Out F1 = new_array({M, 3}), F2 = new_array({M, 3}), T1 = new_array({M, 3}), T2 = new_array({M, 3});
  if (!stresslet) {
    run_checked(form, args, {F1.data(), F2.data(), T1.data(), T2.data(), nullptr, nullptr}, threads);
    return nb::make_tuple(F1, F2, T1, T2, nb::none(), nb::none());
  }
  Out S1 = new_array({M, 3, 3}), S2 = new_array({M, 3, 3});
  run_checked(form, args, {F1.data(), F2.data(), T1.data(), T2.data(), S1.data(), S2.data()}, threads);
  return nb::make_tuple(F1, F2, T1, T2, S1, S2);
}

// Same, into caller-owned outputs (benchmarks and engines reuse their buffers).
void pair_batch_into(int form, int order, In<double> x1, In<double> x2, In<double> a, In<double> b,
                     In<double> U1, In<double> U2, In<double> w1, In<double> w2,
                     std::optional<In<double>> E, std::optional<In<double>> Omega, In<double> mu,
                     bool strain_correction, double h_min, bool pair_only, OutArr F1, OutArr F2,
                     OutArr T1, OutArr T2, std::optional<OutArr> S1, std::optional<OutArr> S2,
                     int threads, const std::string& regularization, const std::string& in_contact) {
  const bool stresslet = S1.has_value() && S2.has_value();
  const BatchArgs args = check_batch(order, x1, x2, a, b, U1, U2, w1, w2, E, Omega, mu,
                                     strain_correction, h_min, pair_only, stresslet, regularization, in_contact);
  const size_t M = args.in.M;
  for (OutArr* o : {&F1, &F2, &T1, &T2})
    if (o->size() != 3 * M) throw std::invalid_argument("F1, F2, T1, T2: expected size 3M");
  if (stresslet && (S1->size() != 9 * M || S2->size() != 9 * M))
    throw std::invalid_argument("S1, S2: expected size 9M");
  run_checked(form, args, {F1.data(), F2.data(), T1.data(), T2.data(),
                           stresslet ? S1->data() : nullptr, stresslet ? S2->data() : nullptr},
              threads);
}

Out resistance_batch(int order, In<double> a, In<double> b, In<double> xi, bool pair_only, int threads) {
  const size_t M = a.size();
  if (b.size() != M || xi.size() != M) throw std::invalid_argument("a, b, xi differ in length");
  Out r = new_array({M, static_cast<size_t>(kResistanceCount)});
  {
    nb::gil_scoped_release release;
    run_resistance(static_cast<Order>(order), M, a.data(), b.data(), xi.data(), pair_only, r.data(), threads);
  }
  return r;
}

Out near_field_batch(In<double> lam) {
  const size_t M = lam.size();
  constexpr size_t K = static_cast<size_t>(near_field::Fn::Count);
  Out r = new_array({M, K, 4});
  double* o = r.data();
  near_field::Terms t[K];
  for (size_t i = 0; i < M; ++i) {
    near_field::all_terms(lam.data()[i], t);
    for (size_t k = 0; k < K; ++k) {
      o[(i * K + k) * 4 + 0] = t[k].g1;
      o[(i * K + k) * 4 + 1] = t[k].g2;
      o[(i * K + k) * 4 + 2] = t[k].c;
      o[(i * K + k) * 4 + 3] = t[k].g3;
    }
  }
  return r;
}

}  // namespace

NB_MODULE(_core, m) {
  m.doc() = "polylub C++ core: near-field lubrication between unequal spheres";
  m.def("pair_batch", &pair_batch, nb::arg("form"), nb::arg("order"), nb::arg("x1"), nb::arg("x2"),
        nb::arg("a"), nb::arg("b"), nb::arg("U1"), nb::arg("U2"), nb::arg("w1"), nb::arg("w2"),
        nb::arg("E").none(), nb::arg("Omega").none(), nb::arg("mu"), nb::arg("strain_correction"),
        nb::arg("h_min"), nb::arg("pair_only"), nb::arg("stresslet"), nb::arg("threads") = 0,
        nb::arg("regularization") = "floor", nb::arg("in_contact") = "frozen",
        "Batched pair kernel over M pairs; returns (F1, F2, T1, T2, S1, S2).");
  m.def("pair_batch_into", &pair_batch_into, nb::arg("form"), nb::arg("order"), nb::arg("x1"),
        nb::arg("x2"), nb::arg("a"), nb::arg("b"), nb::arg("U1"), nb::arg("U2"), nb::arg("w1"),
        nb::arg("w2"), nb::arg("E").none(), nb::arg("Omega").none(), nb::arg("mu"),
        nb::arg("strain_correction"), nb::arg("h_min"), nb::arg("pair_only"), nb::arg("F1"),
        nb::arg("F2"), nb::arg("T1"), nb::arg("T2"), nb::arg("S1").none(), nb::arg("S2").none(),
        nb::arg("threads") = 0, nb::arg("regularization") = "floor", nb::arg("in_contact") = "frozen",
        "pair_batch into preallocated outputs; S1 = S2 = None skips stresslets.");
  m.def("form_order_error", [](const std::string& form, const std::string& order) {
          int f = -1, o = -1;
          for (int i = 0; i < kForms; ++i) if (form == kFormNames[i]) f = i;
          for (int i = 0; i < kOrders; ++i) if (order == kOrderNames[i]) o = i;
          if (f < 0 || o < 0) throw std::invalid_argument("form, order: unknown name");
          return form_order_error(static_cast<Form>(f), static_cast<Order>(o));
        }, nb::arg("form"), nb::arg("order"),
        "The message naming 'order' when the form lacks that order (forms.hpp), or ''.");
  m.def("resistance_batch", &resistance_batch, nb::arg("order"), nb::arg("a"), nb::arg("b"),
        nb::arg("xi"), nb::arg("pair_only"), nb::arg("threads") = 0,
        "All 44 resistance scalars for M pairs, shape (M, 44), in resistance_keys() order.");
  m.def("near_field_terms", &near_field_batch, nb::arg("lam"),
        "(g1, g2, c, g3) of the 22 tabulated 11/12 functions at each λ, shape (M, 22, 4).");
  m.def("max_threads", &max_threads, "OpenMP threads available (1 without OpenMP).");
  nb::list keys;
  for (const char* k : kResistanceKeys) keys.append(k);
  m.attr("resistance_keys") = keys;
  nb::list fns;
  for (const char* k : kNearFieldNames) fns.append(k);
  m.attr("near_field_names") = fns;
  bind_engine(m);
}
