// polylub: near-field two-sphere resistance scalars for unequal spheres.
//
// Conventions (../shared/spec/physics.md §1): sphere 1 has radius a, sphere 2
// radius b, λ = b/a, n points from 1 to 2, ξ = 2h/(a+b), L = ln(1/ξ).  All
// scalars are dimensional with μ = 1.  The 21 and 22 blocks follow from the
// exchange a ↔ b, n → −n: + for A, C, H, M (even in n), − for B, G (odd).
#pragma once

#include <cmath>
#include <type_traits>

#include "fastmath.hpp"
#include "near_field.hpp"
#include "vec.hpp"

namespace polylub {

enum class Order : int { leading = 0, log = 1, full = 2 };
inline constexpr const char* kOrderNames[] = {"leading", "log", "full"};  // index = the enum's value
inline constexpr int kOrders = static_cast<int>(sizeof(kOrderNames) / sizeof(kOrderNames[0]));

inline constexpr double kPi = 3.14159265358979323846;

// All 44 scalars.  The member order is the key order exported to Python.
template <class T>
struct ResistanceT {
  T XA11, XA12, XA21, XA22;
  T YA11, YA12, YA21, YA22;
  T YB11, YB12, YB21, YB22;
  T XC11, XC12, XC21, XC22;
  T YC11, YC12, YC21, YC22;
  T XG11, XG12, XG21, XG22;
  T YG11, YG12, YG21, YG22;
  T YH11, YH12, YH21, YH22;
  T XM11, XM12, XM21, XM22;
  T YM11, YM12, YM21, YM22;
  T ZM11, ZM12, ZM21, ZM22;
};
using Resistance = ResistanceT<double>;
inline constexpr int kResistanceCount = 44;
static_assert(sizeof(Resistance) == kResistanceCount * sizeof(double));

// Geometry shared by every scalar of one pair.
template <class T>
struct PairGeometryT {
  T a, b;    // radii
  T xi;      // dimensionless gap 2h/(a+b), already floored by the caller
  T inv_h;   // 1/h with h = ξ(a+b)/2
  T L;       // ln(1/ξ)
};
using PairGeometry = PairGeometryT<double>;

template <class T>
POLYLUB_INLINE PairGeometryT<T> make_geometry(const T& a, const T& b, const T& xi) noexcept {
  return {a, b, xi, 2.0 / (xi * (a + b)), -fast_log(xi)};
}

// ---------------------------------------------------------------------------
// Leading (1/h) and logarithmic (ln 1/ξ) terms: closed forms of physics.md §2,
// written symmetrically in a and b.  Sources per line.  s = a+b, p = ab.
// ---------------------------------------------------------------------------
// Groups of scalars, so that a kernel computes only what it contracts.
enum Groups : unsigned {
  kGroupABC = 1u,  // X_A, Y_A, Y_B, X_C, Y_C: forces and torques
  kGroupGH = 2u,   // X_G, Y_G, Y_H: velocity-driven stresslets
  kGroupM = 4u,    // X_M, Y_M, Z_M: strain-driven stresslets
  kGroupAll = 7u,
};

template <class T>
POLYLUB_INLINE void singular_terms(const PairGeometryT<T>& g, Order order, ResistanceT<T>& r,
                                   unsigned groups = kGroupAll) noexcept {
  const T a = g.a, b = g.b, s = a + b, p = a * b;
  const T is = 1.0 / s, is2 = is * is, is3 = is2 * is;
  const T ih = g.inv_h;
  const T p2s2 = p * p * is2;
  const T L = order != Order::leading ? g.L : T(0.0);
  if (groups & kGroupABC) {

  // X_A: Jeffrey & Onishi 1984 (3.17); note Eq. 45.
  const T xa = 6 * kPi * p2s2 * ih + (6 * kPi / 5) * p * (a * a + 7 * p + b * b) * is3 * L;
  r.XA11 = xa; r.XA22 = xa; r.XA12 = -xa; r.XA21 = -xa;
  // Y_A: J&O (4.15-16); note Eq. 45.
  const T ya = (8 * kPi / 5) * p * (2 * a * a + p + 2 * b * b) * is3 * L;
  r.YA11 = ya; r.YA22 = ya; r.YA12 = -ya; r.YA21 = -ya;
  // Y_B: J&O (5.6); note Eqs. 47-48.  Y_B^21 by exchange.
  r.YB11 = -(4 * kPi / 5) * a * p * (4 * a + b) * is2 * L;
  r.YB12 = -r.YB11;
  r.YB21 = -(4 * kPi / 5) * b * p * (a + 4 * b) * is2 * L;
  r.YB22 = -r.YB21;
  // X_C: O(1) only (note Eq. 50).
  r.XC11 = r.XC12 = r.XC21 = r.XC22 = 0.0;
  // Y_C: J&O (7.10); note Eq. 49.
  r.YC11 = (16 * kPi / 5) * a * a * p * is * L;
  r.YC22 = (16 * kPi / 5) * b * b * p * is * L;
  r.YC12 = r.YC21 = (4 * kPi / 5) * p * p * is * L;
  }
  if (groups & kGroupGH) {
  // X_G: Jeffrey 1992 (19b); note Eqs. 51-52.  X_G^21 by exchange.
  r.XG11 = 6 * kPi * a * p2s2 * ih + (6 * kPi / 5) * a * p * (a * a + 12 * p - 4 * b * b) * is3 * L;
  r.XG21 = 6 * kPi * b * p2s2 * ih + (6 * kPi / 5) * b * p * (b * b + 12 * p - 4 * a * a) * is3 * L;
  r.XG12 = -r.XG11; r.XG22 = -r.XG21;
  // Y_G: Jeffrey 1992 (27b); note Eq. 51.
  r.YG11 = (2 * kPi / 5) * a * p * (4 * a * a - p + 7 * b * b) * is3 * L;
  r.YG21 = (2 * kPi / 5) * b * p * (4 * b * b - p + 7 * a * a) * is3 * L;
  r.YG12 = -r.YG11; r.YG22 = -r.YG21;
  // Y_H: Jeffrey 1992 (35b).  Y_H^21 and Y_H^22 by exchange: the note's
  // Eq. 53 swaps these two labels (physics.md §5).
  r.YH11 = (4 * kPi / 5) * a * a * p * (2 * a - b) * is2 * L;
  r.YH12 = (2 * kPi / 5) * p * p * (a + 7 * b) * is2 * L;
  r.YH21 = (2 * kPi / 5) * p * p * (b + 7 * a) * is2 * L;
  r.YH22 = (4 * kPi / 5) * b * b * p * (2 * b - a) * is2 * L;
  }
  if (groups & kGroupM) {
  // X_M: Jeffrey 1992 (48b).
  r.XM11 = 4 * kPi * a * a * p2s2 * ih + (4 * kPi / 5) * a * a * p * (a * a + 17 * p - 9 * b * b) * is3 * L;
  r.XM22 = 4 * kPi * b * b * p2s2 * ih + (4 * kPi / 5) * b * b * p * (b * b + 17 * p - 9 * a * a) * is3 * L;
  r.XM12 = r.XM21 = 4 * kPi * p * p2s2 * ih + (4 * kPi / 5) * p * p * (-4 * a * a + 17 * p - 4 * b * b) * is3 * L;
  // Y_M: Jeffrey 1992 (64b).
  r.YM11 = (8 * kPi / 5) * a * a * p * (a * a - p + 4 * b * b) * is3 * L;
  r.YM22 = (8 * kPi / 5) * b * b * p * (b * b - p + 4 * a * a) * is3 * L;
  r.YM12 = r.YM21 = (2 * kPi / 5) * p * p * (7 * a * a - 10 * p + 7 * b * b) * is3 * L;
  // Z_M: O(1) only (Jeffrey 1992 (79b)).
  r.ZM11 = r.ZM12 = r.ZM21 = r.ZM22 = 0.0;
  }
}

// ---------------------------------------------------------------------------
// O(1) constants and ξ ln(1/ξ) terms (order "full"): the series of Jeffrey &
// Onishi 1984 and Jeffrey 1992 as corrected by Townsend 2023, tabulated in
// near_field.hpp for the 11 and 12 blocks on radius a.  21/22 by exchange.
// ---------------------------------------------------------------------------
namespace detail {
using near_field::Fn;
// Normalisations of K&K §11.3: 6πr (A), 4πr² (B, G), 8πr³ (C, H), (20/3)πr³ (M).
struct Norms { double A, BG, CH, M; };
inline Norms norms(double r) noexcept {
  return {6 * kPi * r, 4 * kPi * r * r, 8 * kPi * r * r * r, (20.0 / 3.0) * kPi * r * r * r};
}
// Regular part c + g3 ξ L of one tabulated function.
inline double regular(const near_field::Terms* t, Fn f, double xiL) noexcept {
  const auto& v = t[static_cast<int>(f)];
  return v.c + v.g3 * xiL;
}
}  // namespace detail

inline void regular_terms(const PairGeometry& g, Resistance& r) noexcept {
  using detail::Fn;
  near_field::Terms t1[static_cast<int>(Fn::Count)], t2[static_cast<int>(Fn::Count)];
  near_field::all_terms(g.b / g.a, t1);  // blocks 11, 12 on radius a
  near_field::all_terms(g.a / g.b, t2);  // blocks 22, 21 on radius b
  const double xiL = g.xi * g.L;
  const detail::Norms na = detail::norms(g.a), nb = detail::norms(g.b);
  // Blocks 11/12 come from the table at λ on radius a; 22/21 are the 11/12
  // functions of the exchanged pair (λ → 1/λ, radius b), with sign −1 for B, G.
  auto add = [&](double& v11, double& v12, double& v21, double& v22, Fn f11, Fn f12,
                 double norm_a, double norm_b, double exchange_sign) {
    v11 += norm_a * detail::regular(t1, f11, xiL);
    v12 += norm_a * detail::regular(t1, f12, xiL);
    v22 += exchange_sign * norm_b * detail::regular(t2, f11, xiL);
    v21 += exchange_sign * norm_b * detail::regular(t2, f12, xiL);
  };
  add(r.XA11, r.XA12, r.XA21, r.XA22, Fn::XA11, Fn::XA12, na.A, nb.A, +1);
  add(r.YA11, r.YA12, r.YA21, r.YA22, Fn::YA11, Fn::YA12, na.A, nb.A, +1);
  add(r.YB11, r.YB12, r.YB21, r.YB22, Fn::YB11, Fn::YB12, na.BG, nb.BG, -1);
  add(r.XC11, r.XC12, r.XC21, r.XC22, Fn::XC11, Fn::XC12, na.CH, nb.CH, +1);
  add(r.YC11, r.YC12, r.YC21, r.YC22, Fn::YC11, Fn::YC12, na.CH, nb.CH, +1);
  add(r.XG11, r.XG12, r.XG21, r.XG22, Fn::XG11, Fn::XG12, na.BG, nb.BG, -1);
  add(r.YG11, r.YG12, r.YG21, r.YG22, Fn::YG11, Fn::YG12, na.BG, nb.BG, -1);
  add(r.YH11, r.YH12, r.YH21, r.YH22, Fn::YH11, Fn::YH12, na.CH, nb.CH, +1);
  add(r.XM11, r.XM12, r.XM21, r.XM22, Fn::XM11, Fn::XM12, na.M, nb.M, +1);
  add(r.YM11, r.YM12, r.YM21, r.YM22, Fn::YM11, Fn::YM12, na.M, nb.M, +1);
  add(r.ZM11, r.ZM12, r.ZM21, r.ZM22, Fn::ZM11, Fn::ZM12, na.M, nb.M, +1);
}

// Removes the isolated-sphere (one-body) part that the full-order 11 and 22
// constants contain, so that an engine adding Stokes drag does not count it
// twice: 6πr for X_A, Y_A; 8πr³ for X_C, Y_C; (20/3)πr³ for X_M, Y_M, Z_M.
inline void remove_one_body(const PairGeometry& g, Resistance& r) noexcept {
  const detail::Norms na = detail::norms(g.a), nb = detail::norms(g.b);
  r.XA11 -= na.A; r.YA11 -= na.A; r.XA22 -= nb.A; r.YA22 -= nb.A;
  r.XC11 -= na.CH; r.YC11 -= na.CH; r.XC22 -= nb.CH; r.YC22 -= nb.CH;
  r.XM11 -= na.M; r.YM11 -= na.M; r.ZM11 -= na.M;
  r.XM22 -= nb.M; r.YM22 -= nb.M; r.ZM22 -= nb.M;
}

// All 44 scalars at the given order.  `pair_only` matters only for "full",
// which is tabulated per pair and so exists for T = double only; batched SIMD
// loops (T = simd::Pack) take the leading and log orders.
// `groups` selects which scalars are computed (for T = Pack the others are
// left unset; for double they are zero).
template <class T>
POLYLUB_INLINE ResistanceT<T> resistance(const T& a, const T& b, const T& xi, Order order,
                                         bool pair_only, unsigned groups = kGroupAll) noexcept {
  const PairGeometryT<T> g = make_geometry(a, b, xi);
  ResistanceT<T> r;
  if constexpr (std::is_same_v<T, double>) r = ResistanceT<T>{};
  singular_terms(g, order, r, groups);
  if constexpr (std::is_same_v<T, double>) {
    if (order == Order::full) {
      regular_terms(g, r);
      if (pair_only) remove_one_body(g, r);
    }
  }
  return r;
}

}  // namespace polylub
