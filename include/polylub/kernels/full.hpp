// polylub: the full grand-resistance contraction (note Eqs. 3, 4, 14, 20, 59
// and 72, with C̃ = C per physics.md §5), at any order.
//
// Velocities relative to the flow: d_p = v∞(x_p) − U_p, o_p = Ω∞ − ω_p.
// Tensor actions (note Eqs. 5, 6, 60, 61; Kim & Karrila §7.2 for d⁽²⁾):
//   A^pq·v = X_A (n·v) n + Y_A P·v          B^pq·v = Y_B v×n
//   B̃^pq·v = B^qp_ji v_j = −Y_B^qp v×n      C^pq·v = X_C (n·v) n + Y_C P·v
//   G̃^pq:E = G^qp_jki E_jk = X_G^qp (n·E·n) n + 2 Y_G^qp P·E·n
//   H̃^pq:E = H^qp_jki E_jk = 2 Y_H^qp n×(E·n)
//   M^pq:E = X_M d⁽⁰⁾:E + Y_M d⁽¹⁾:E + Z_M d⁽²⁾:E
#pragma once

#include "../pair.hpp"
#include "matrix_blocks.hpp"

namespace polylub::kernels {

namespace detail_full {
template <class T>
POLYLUB_INLINE Vec3T<T> a_dot(const T& X, const T& Y, const Vec3T<T>& n, const Vec3T<T>& v) noexcept {
  const T vn = dot(n, v);
  return (X * vn) * n + Y * (v - vn * n);
}
// M^pq:E for symmetric traceless E, with En = E·n and nEn = n·E·n.
template <class T>
POLYLUB_INLINE Sym3T<T> m_dot(const T& XM, const T& YM, const T& ZM, const Vec3T<T>& n, const Sym3T<T>& E,
                              const Vec3T<T>& En, const T& nEn) noexcept {
  const Sym3T<T> nn = sym_dyad2(n, n);    // 2 n⊗n
  const Sym3T<T> nEt = sym_dyad2(n, En);  // n⊗En + En⊗n
  const Sym3T<T> d0 = (1.5 * nEn) * dev_dyad(n);                                        // d⁽⁰⁾:E
  const Sym3T<T> d1 = nEt - nEn * nn;                                                   // d⁽¹⁾:E
  const Sym3T<T> d2 = E + (0.5 * nEn) * identity3<T>() - nEt + (0.25 * nEn) * nn;       // d⁽²⁾:E
  return XM * d0 + YM * d1 + ZM * d2;
}
template <class T>
POLYLUB_INLINE Vec3T<T> flow(const PairInputT<T>& in, const Vec3T<T>& x) noexcept {
  return in.E * x + cross(in.Omega, x);
}
}  // namespace detail_full

template <class T>
POLYLUB_INLINE PairOutputT<T> full(const PairInputT<T>& in, const PairOptions& opt) noexcept {
  using namespace detail_full;
  const PairFrameT<T> f = make_frame(in, opt);
  const ResistanceT<T> r = resistance(in.a, in.b, f.xi, opt.order, opt.pair_only,
                                              opt.stresslet ? kGroupAll : kGroupABC | kGroupGH);
  const Vec3T<T> n = f.n;
  const Vec3T<T> d1 = flow(in, in.x1) - in.U1, d2 = flow(in, in.x2) - in.U2;
  const Vec3T<T> o1 = in.Omega - in.w1, o2 = in.Omega - in.w2;
  const Vec3T<T> En = in.E * n;
  const T nEn = dot(n, En);
  const Vec3T<T> PEn = En - nEn * n;
  const Vec3T<T> nxEn = cross(n, En);
  const T mu = in.mu;

  PairOutputT<T> out;
  // Eq. 3 and Eq. 14.
  out.F1 = mu * (a_dot(r.XA11, r.YA11, n, d1) + a_dot(r.XA12, r.YA12, n, d2)
                 - cross(r.YB11 * o1 + r.YB21 * o2, n)
                 + ((r.XG11 + r.XG21) * nEn) * n + (2.0 * (r.YG11 + r.YG21)) * PEn);
  out.F2 = mu * (a_dot(r.XA21, r.YA21, n, d1) + a_dot(r.XA22, r.YA22, n, d2)
                 - cross(r.YB12 * o1 + r.YB22 * o2, n)
                 + ((r.XG12 + r.XG22) * nEn) * n + (2.0 * (r.YG12 + r.YG22)) * PEn);
  // Eq. 4 and Eq. 20.
  out.T1 = mu * (cross(r.YB11 * d1 + r.YB12 * d2, n) + a_dot(r.XC11, r.YC11, n, o1)
                 + a_dot(r.XC12, r.YC12, n, o2) + (2.0 * (r.YH11 + r.YH21)) * nxEn);
  out.T2 = mu * (cross(r.YB21 * d1 + r.YB22 * d2, n) + a_dot(r.XC21, r.YC21, n, o1)
                 + a_dot(r.XC22, r.YC22, n, o2) + (2.0 * (r.YH12 + r.YH22)) * nxEn);
  if (opt.stresslet) {
    // Eq. 59 and Eq. 72.
    const T d1n = dot(n, d1), d2n = dot(n, d2);
    const Vec3T<T> d1t = d1 - d1n * n, d2t = d2 - d2n * n;
    out.S1 = mu * (g_dot(r.XG11, r.YG11, n, d1n, d1t) + g_dot(r.XG12, r.YG12, n, d2n, d2t)
                   + h_dot(n, r.YH11 * o1 + r.YH12 * o2)
                   + m_dot(r.XM11 + r.XM12, r.YM11 + r.YM12, r.ZM11 + r.ZM12, n, in.E, En, nEn));
    out.S2 = mu * (g_dot(r.XG21, r.YG21, n, d1n, d1t) + g_dot(r.XG22, r.YG22, n, d2n, d2t)
                   + h_dot(n, r.YH21 * o1 + r.YH22 * o2)
                   + m_dot(r.XM21 + r.XM22, r.YM21 + r.YM22, r.ZM21 + r.ZM22, n, in.E, En, nEn));
  }
  return out;
}

// The pair matrix of the full form (matrix_blocks.hpp): with d_p = v∞(x_p) − U_p and o_p = Ω∞ − ω_p in
// note Eqs. 3, 4 above, the velocity blocks are, ×μ,
//   R_F1U1 = A^11, R_F1U2 = A^12, R_F1ω1 = Y_B^11 [n]×, R_F1ω2 = Y_B^21 [n]×,
//   R_T1U1 = −Y_B^11 [n]×, R_T1U2 = −Y_B^12 [n]×, R_T1ω1 = C^11, R_T1ω2 = C^12,
// and for sphere 2 the same with the indices 2·; A^pq = X_A nn + Y_A P, C^pq = X_C nn + Y_C P.
// f0 is the kernel at rest in the imposed flow (one evaluation).
inline PairMatrix full_matrix(const PairInput& in, const PairOptions& opt) noexcept {
  using namespace matrix_blocks;
  const PairFrameT<double> f = make_frame(in, opt);
  const Resistance r = resistance(in.a, in.b, f.xi, opt.order, opt.pair_only, kGroupABC);
  const Vec3 n = f.n;
  const double mu = in.mu;
  PairMatrix m{};
  put(m, 0, 0, axial(r.XA11, r.YA11, n), mu);  put(m, 0, 2, axial(r.XA12, r.YA12, n), mu);
  put(m, 0, 1, skew(r.YB11, n), mu);           put(m, 0, 3, skew(r.YB21, n), mu);
  put(m, 1, 0, skew(r.YB11, n), -mu);          put(m, 1, 2, skew(r.YB12, n), -mu);
  put(m, 1, 1, axial(r.XC11, r.YC11, n), mu);  put(m, 1, 3, axial(r.XC12, r.YC12, n), mu);
  put(m, 2, 0, axial(r.XA21, r.YA21, n), mu);  put(m, 2, 2, axial(r.XA22, r.YA22, n), mu);
  put(m, 2, 1, skew(r.YB12, n), mu);           put(m, 2, 3, skew(r.YB22, n), mu);
  put(m, 3, 0, skew(r.YB21, n), -mu);          put(m, 3, 2, skew(r.YB22, n), -mu);
  put(m, 3, 1, axial(r.XC21, r.YC21, n), mu);  put(m, 3, 3, axial(r.XC22, r.YC22, n), mu);
  PairOptions o = opt;
  o.stresslet = false;
  const PairOutput z = full(at_rest(in), o);
  put_f0(m, z.F1, z.T1, z.F2, z.T2);
  return m;
}

}  // namespace polylub::kernels
