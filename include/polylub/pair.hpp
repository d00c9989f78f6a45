// polylub: pair-kernel inputs, outputs and options shared by every form.
// Templated on the component type T (double, or simd::Pack<N> for N pairs).
#pragma once

#include "resistance.hpp"
#include "vec.hpp"

namespace polylub {

// Lab-frame state of one pair plus the imposed linear flow v∞(x) = E·x + Ω×x.
template <class T>
struct PairInputT {
  Vec3T<T> x1, x2;     // centres
  T a{}, b{};          // radii of sphere 1 and sphere 2
  Vec3T<T> U1, U2;     // translational velocities
  Vec3T<T> w1, w2;     // angular velocities
  Sym3T<T> E;          // rate of strain, symmetric and traceless
  Vec3T<T> Omega;      // fluid angular velocity (half the vorticity)
  T mu = T(1.0);       // viscosity
};
using PairInput = PairInputT<double>;

// Forces, torques and stresslets exerted by the fluid on each sphere.
template <class T>
struct PairOutputT {
  Vec3T<T> F1, F2, T1, T2;
  Sym3T<T> S1, S2;
};
using PairOutput = PairOutputT<double>;

// Gap regularisation (regularized_gap below).
enum class Regularization : int { floor = 0, shift = 1 };
inline constexpr const char* kRegularizationNames[] = {"floor", "shift"};  // index = the enum's value

// Lubrication of a pair in contact (true gap ξ ≤ 0): "frozen" at the
// regularised gap of contact (regularized_gap below: the scalars at h_min,
// floor or shift alike), or "off" (none, as LF_DEM in contact).
enum class ContactLubrication : int { frozen = 0, off = 1 };
inline constexpr const char* kContactLubricationNames[] = {"frozen", "off"};  // index = the enum's value

struct PairOptions {
  Order order = Order::log;
  bool strain_correction = false;  // physics.md §3 caveat: ΔU·n → (ΔU − hE·n)·n
  double h_min = 0.0;              // regularisation gap; ≤ 0 means none
  Regularization regularization = Regularization::floor;
  bool pair_only = false;          // drop the one-body part of "full" constants
  bool stresslet = true;           // compute S1, S2 (kernels may skip them)
  ContactLubrication in_contact = ContactLubrication::frozen;  // pairs with ξ ≤ 0
};

// The in-contact rule: whether a pair carries lubrication, given whether it
// touches or overlaps (true gap ξ ≤ 0, i.e. R ≤ a + b; the range rule is
// interaction_distance below).
inline constexpr bool carries_lubrication(bool touching, ContactLubrication c) noexcept {
  return !touching || c == ContactLubrication::frozen;
}

// Geometry of a pair: unit normal from 1 to 2, centre distance, gap.
template <class T>
struct PairFrameT {
  Vec3T<T> n;
  T R;   // centre-to-centre distance
  T h;   // geometric gap R − a − b (may be ≤ 0)
  T xi;  // dimensionless gap 2h/(a+b) as the scalars see it: regularized_gap of the true one
};
using PairFrame = PairFrameT<double>;

// The ξ at which the resistance scalars are evaluated, for the true ξ = 2h/(a+b)
// and h_min > 0 (h_min ≤ 0: ξ itself):
//   floor:  max(ξ, h_min);
//   shift:  max(ξ, 0) + h_min, every scalar (the 1/ξ and the ln(1/ξ) terms alike)
//           at the shifted gap, the geometry n, R, h the true one (LF_DEM's
//           lub_reduce_parameter; at and beyond contact the value at contact).
// The range of lubrication (the cut-off rule): a pair interacts while
// ξ = 2h/(a+b) < h_max, that is R < (a + b)(1 + h_max/2).
inline constexpr double range_factor(double h_max) noexcept { return 1.0 + 0.5 * h_max; }
inline constexpr double interaction_distance(double a, double b, double h_max) noexcept {
  return (a + b) * range_factor(h_max);
}

template <class T>
POLYLUB_INLINE T regularized_gap(T xi, const PairOptions& o) noexcept {
  if (!(o.h_min > 0.0)) return xi;
  if (o.regularization == Regularization::shift) return vmax(xi, T(0.0)) + T(o.h_min);
  return vmax(xi, T(o.h_min));
}

template <class T>
POLYLUB_INLINE PairFrameT<T> make_frame(const PairInputT<T>& in, const PairOptions& o) noexcept {
  const Vec3T<T> d = in.x2 - in.x1;
  const T R = norm(d);
  const T h = R - in.a - in.b;
  const T xi = regularized_gap(2.0 * h / (in.a + in.b), o);  // note Eq. 1
  return {(1.0 / R) * d, R, h, xi};  // note Eq. 2
}

// Squeeze velocity n·ΔU, optionally with the strain correction of physics.md
// §3: (ΔU − h E·n)·n keeps the O(1) strain terms that note Eq. 9 and ② drop.
template <class T>
POLYLUB_INLINE T squeeze_velocity(const PairInputT<T>& in, const PairFrameT<T>& f, const Vec3T<T>& dU,
                                  bool strain_correction) noexcept {
  T v = dot(f.n, dU);
  if (strain_correction) v = v - f.h * dot(f.n, in.E * f.n);
  return v;
}

// G·v for the stresslet (note Eq. 5): X_G (nn − I/3)(n·v) + Y_G (n⊗v_t + v_t⊗n).
template <class T>
POLYLUB_INLINE Sym3T<T> g_dot(const T& XG, const T& YG, const Vec3T<T>& n, const T& vn,
                              const Vec3T<T>& vt) noexcept {
  return (XG * vn) * dev_dyad(n) + YG * sym_dyad2(n, vt);
}
// H̄·w for the stresslet (note Eq. 5 without the scalar): (w×n)⊗n + n⊗(w×n).
template <class T>
POLYLUB_INLINE Sym3T<T> h_dot(const Vec3T<T>& n, const Vec3T<T>& w) noexcept {
  return sym_dyad2(cross(w, n), n);
}

}  // namespace polylub
