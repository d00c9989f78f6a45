// polylub: LF_DEM's lubrication, term for term (../shared/spec/lfdem.md §3.3–3.4, LF_DEM commit 00fa7cc;
// issue 15), so that users can reproduce the LF_DEM literature before they move to polylub's forms.
// Written from the spec's equations, not from LF_DEM code.
//
// Scalars per 6πμ, λ = b/a (sphere 2 over sphere 1; the formulas are exchange-consistent), each X-scalar
// ∝ L1 = 1/ξ' and each Y-scalar ∝ L2 = ln L1 (0 when L1 ≤ 1), with ξ' the regularised gap (LF_DEM:
// regularization "shift", h_min = lub_reduce_parameter, ξ' = ξ + δ): only the 1/ξ terms of X_A, X_G, X_M,
// only the ln terms of the Y's, no X_C and no O(1) terms (spec §3.3 table):
//   X_A^11 = a g_XA(λ),  Y_A^11 = a g_YA(λ),  Y_B^11 = (2/3)a² g_YB(λ),  Y_B^21 = (2/3)b² g_YB(1/λ),
//   Y_C^11 = (4/3)a³ g_YC(λ),  Y_C^12 = Y_C^21 = ((a+b)³/6) k_YC(λ),  Y_C^22 = (4/3)b³ g_YC(1/λ),
//   X_G^11 = (2/3)a² g_XG(λ), X_G^21 = (2/3)b² g_XG(1/λ), and Y_G likewise;
//   Y_H^11 = (4/3)a³ g_YH(λ), Y_H^12 = (4/3)a³ k_YH(λ), Y_H^21 = (4/3)b³ k_YH(1/λ), Y_H^22 = (4/3)b³ g_YH(1/λ);
//   X_M^11 = (10/9)a³ g_XM(λ), X_M^12 = X_M^21 = (10/9)a³ k_XM(λ), X_M^22 = (10/9)b³ g_XM(1/λ), Y_M likewise.
// With the non-affine velocities Δu = U2 − U1 − (E·d + Ω×d) (d = x2 − x1), w_k' = ω_k − Ω, ê = n·E·n and
// Q(v) = n⊗v + v⊗n − 2(n·v)nn, H(w) = n⊗(w×n) + (w×n)⊗n (spec §3.4):
//   F1 = −F2 = 6πμ{[X_A^11 nn + Y_A^11 P]·Δu + (Y_B^11 w1' + Y_B^21 w2')×n
//                  + (X_G^11 + X_G^21) ê n + 2(Y_G^11 + Y_G^21)(E·n − ê n)}
//   T1 = 6πμ{Y_B^11 Δu×n − P·(Y_C^11 w1' + Y_C^12 w2') − 2(Y_H^11 + Y_H^21)(E·n)×n}
//   T2 = 6πμ{Y_B^21 Δu×n − P·(Y_C^21 w1' + Y_C^22 w2') − 2(Y_H^12 + Y_H^22)(E·n)×n}
//   S1 = 6πμ{X_G^11 (n·Δu) nn + Y_G^11 Q(Δu) − Y_M^11 H(w1') − Y_M^12 H(w2')
//            + (3/2)(X_M^11 + X_M^12) ê nn + (Y_M^11 + Y_M^12) Q(E·n)}
//   S2 = 6πμ{X_G^21 (n·Δu) nn + Y_G^21 Q(Δu) − Y_M^21 H(w1') − Y_M^22 H(w2')
//            + (3/2)(X_M^21 + X_M^22) ê nn + (Y_M^21 + Y_M^22) Q(E·n)}
// The three points where LF_DEM differs from the textbook (spec §3.4 (a)–(c), physics.md §7): Y_M where the
// rotational stresslet needs Y_H; the nn of the X_G and X_M terms without −I/3 (S has a trace); no ln terms
// in X_A, X_G, X_M.  Order "leading" is LF_DEM's lubrication_model "normal" (every Y-scalar 0), "log" its
// "tangential" (the default).  LF_DEM has no one-body stresslet: run it with einstein = false.
#pragma once

#include <cmath>

#include "../pair.hpp"

namespace polylub::kernels {

namespace detail_lfdem {

// The scalars of spec §3.3 without their factor L1 or L2, per 6πμ.
struct Geometric {
  double XA11, YA11, YB11, YB21, YC11, YC12, YC22, XG11, XG21, YG11, YG21, YH11, YH12, YH21, YH22;
  double XM11, XM12, XM22, YM11, YM12, YM22;
};

POLYLUB_INLINE Geometric geometric(double a, double b) noexcept {
  const double l = b / a, il = a / b;
  auto p3 = [](double x) { return x * x * x; };
  auto gXA = [&](double x) { return 2 * x * x / p3(1 + x); };
  auto gYA = [&](double x) { return (4.0 / 15) * x * (2 + x + 2 * x * x) / p3(1 + x); };
  auto gYB = [&](double x) { return -(1.0 / 5) * x * (4 + x) / ((1 + x) * (1 + x)); };
  auto gYC = [&](double x) { return (2.0 / 5) * x / (1 + x); };
  auto kYC = [&](double x) { return (4.0 / 5) * x * x / (p3(1 + x) * (1 + x)); };
  auto gXG = [&](double x) { return 3 * x * x / p3(1 + x); };
  auto gYG = [&](double x) { return (1.0 / 10) * x * (4 - x + 7 * x * x) / p3(1 + x); };
  auto gYH = [&](double x) { return (1.0 / 10) * x * (2 - x) / ((1 + x) * (1 + x)); };
  auto kYH = [&](double x) { return (1.0 / 20) * x * x * (1 + 7 * x) / ((1 + x) * (1 + x)); };
  auto gXM = [&](double x) { return (6.0 / 5) * x * x / p3(1 + x); };
  auto kXM = [&](double x) { return (6.0 / 5) * p3(x) / p3(1 + x); };
  auto gYM = [&](double x) { return (6.0 / 25) * x * (1 - x + 4 * x * x) / p3(1 + x); };
  auto kYM = [&](double x) { return (3.0 / 50) * x * x * (7 - 10 * x + 7 * x * x) / p3(1 + x); };
  const double a2 = a * a, b2 = b * b, a3 = a2 * a, b3 = b2 * b;
  Geometric g;
  g.XA11 = a * gXA(l);
  g.YA11 = a * gYA(l);
  g.YB11 = (2.0 / 3) * a2 * gYB(l);
  g.YB21 = (2.0 / 3) * b2 * gYB(il);
  g.YC11 = (4.0 / 3) * a3 * gYC(l);
  g.YC12 = (p3(a + b) / 6) * kYC(l);
  g.YC22 = (4.0 / 3) * b3 * gYC(il);
  g.XG11 = (2.0 / 3) * a2 * gXG(l);
  g.XG21 = (2.0 / 3) * b2 * gXG(il);
  g.YG11 = (2.0 / 3) * a2 * gYG(l);
  g.YG21 = (2.0 / 3) * b2 * gYG(il);
  g.YH11 = (4.0 / 3) * a3 * gYH(l);
  g.YH12 = (4.0 / 3) * a3 * kYH(l);
  g.YH21 = (4.0 / 3) * b3 * kYH(il);
  g.YH22 = (4.0 / 3) * b3 * gYH(il);
  g.XM11 = (10.0 / 9) * a3 * gXM(l);
  g.XM12 = (10.0 / 9) * a3 * kXM(l);
  g.XM22 = (10.0 / 9) * b3 * gXM(il);
  g.YM11 = (10.0 / 9) * a3 * gYM(l);
  g.YM12 = (10.0 / 9) * a3 * kYM(l);
  g.YM22 = (10.0 / 9) * b3 * gYM(il);
  return g;
}

}  // namespace detail_lfdem

// LF_DEM's range rule (spec §3.2): with ρ = a/b, a pair carries lubrication while ξ = 2h/(a+b) < h_max when
// 1/2 < ρ < 2 (both strict), and while h < h_max·min(a, b), i.e. ξ < 2 h_max min(a, b)/(a + b), when the
// ratio is 2 or more.  Returns the largest ξ of the range.
POLYLUB_INLINE double lfdem_range_gap(double a, double b, double h_max) noexcept {
  if (2.0 * a > b && 2.0 * b > a) return h_max;
  return 2.0 * h_max * (a < b ? a : b) / (a + b);
}

// The scalars of the velocity blocks (the structure (P1) of pair_operator.hpp, per μ, with 1 = a, 2 = b)
// at the regularised gap ξ' = xi: X_A = 6π L1 X_A^11, Y_A, Y_B^11, Y_B^21, Y_C^{11,12,21,22} = 6π L2 (...),
// Y_C^21 = Y_C^12; the other fields 0 (the source and the stresslets are lfdem()'s: forms.hpp, "matrix").
POLYLUB_INLINE Resistance lfdem_scalars(double a, double b, double xi, const PairOptions& opt) noexcept {
  const detail_lfdem::Geometric g = detail_lfdem::geometric(a, b);
  const double L1 = 1.0 / xi;
  const double L2 = (opt.order != Order::leading && L1 > 1.0) ? std::log(L1) : 0.0;
  const double c = 6.0 * kPi;
  Resistance r{};
  r.XA11 = c * L1 * g.XA11;
  r.YA11 = c * L2 * g.YA11;
  r.YB11 = c * L2 * g.YB11;
  r.YB21 = c * L2 * g.YB21;
  r.YC11 = c * L2 * g.YC11;
  r.YC12 = r.YC21 = c * L2 * g.YC12;
  r.YC22 = c * L2 * g.YC22;
  return r;
}

POLYLUB_INLINE PairOutput lfdem(const PairInput& in, const PairOptions& opt) noexcept {
  using namespace detail_lfdem;
  const PairFrame f = make_frame(in, opt);
  const Vec3 n = f.n;
  const double L1 = 1.0 / f.xi;
  const double L2 = (opt.order != Order::leading && L1 > 1.0) ? std::log(L1) : 0.0;
  const Geometric g = geometric(in.a, in.b);
  const double c = 6.0 * kPi * in.mu;
  const double XA = L1 * g.XA11, YA = L2 * g.YA11, YB11 = L2 * g.YB11, YB21 = L2 * g.YB21;
  const double XG11 = L1 * g.XG11, XG21 = L1 * g.XG21, YG11 = L2 * g.YG11, YG21 = L2 * g.YG21;

  const Vec3 d = in.x2 - in.x1;
  const Vec3 du = in.U2 - in.U1 - (in.E * d + cross(in.Omega, d));
  const Vec3 w1 = in.w1 - in.Omega, w2 = in.w2 - in.Omega;
  const Vec3 En = in.E * n;
  const double e = dot(n, En);
  const double dun = dot(n, du);
  const Vec3 dut = tangential(n, du);
  const Vec3 Ent = En - e * n;

  PairOutput out;
  out.F1 = c * (XA * dun * n + YA * dut + cross(YB11 * w1 + YB21 * w2, n) + (XG11 + XG21) * e * n +
                (2.0 * (YG11 + YG21)) * Ent);
  out.F2 = -out.F1;
  const Vec3 dux = cross(du, n), Exn = cross(En, n);
  out.T1 = c * (YB11 * dux - tangential(n, L2 * (g.YC11 * w1 + g.YC12 * w2)) - (2.0 * L2 * (g.YH11 + g.YH21)) * Exn);
  out.T2 = c * (YB21 * dux - tangential(n, L2 * (g.YC12 * w1 + g.YC22 * w2)) - (2.0 * L2 * (g.YH12 + g.YH22)) * Exn);
  if (opt.stresslet) {
    const Sym3 nn = 0.5 * sym_dyad2(n, n);  // untraced: LF_DEM's quirk (b)
    const Sym3 qdu = sym_dyad2(n, dut), qE = sym_dyad2(n, Ent);  // Q(Δu), Q(E·n)
    const double XM1 = L1 * (g.XM11 + g.XM12), XM2 = L1 * (g.XM12 + g.XM22);
    const double YM1 = L2 * (g.YM11 + g.YM12), YM2 = L2 * (g.YM12 + g.YM22);
    out.S1 = c * ((XG11 * dun + 1.5 * XM1 * e) * nn + YG11 * qdu - L2 * g.YM11 * h_dot(n, w1) -
                  L2 * g.YM12 * h_dot(n, w2) + YM1 * qE);
    out.S2 = c * ((XG21 * dun + 1.5 * XM2 * e) * nn + YG21 * qdu - L2 * g.YM12 * h_dot(n, w1) -
                  L2 * g.YM22 * h_dot(n, w2) + YM2 * qE);
  }
  return out;
}

}  // namespace polylub::kernels
