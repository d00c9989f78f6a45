// polylub: a bug-for-bug reproduction of LAMMPS `pair_style lubricate/poly`
// (physics.md §6), kept as the "legacy" form so that users can measure how
// far results obtained with it move.  Written from the documented behaviour,
// not from LAMMPS code.
//
// Each sphere i evaluates its own force from its own side, with n_i pointing
// from i to its partner j, h' = h/a_i and β = a_j/a_i:
//   V_i = U_i' + ω_i'×(a_i n_i) − E·(a_i n_i),  V_j = U_j' − ω_j'×(a_j n_i) + E·(a_j n_i)
//   F_i = −[a_sq n n + a_sh P]·(V_i − V_j)                    (note Eqs. 34-36)
//   T_i = a_i n_i×F_i − a_pu P·(ω_i − ω_j)
// with primes meaning relative to the flow (U' = U − v∞(x), ω' = ω − Ω) and
//   a_sq = 6πμ a_i [β²/((1+β)² h') + (1+7β+β²)/(5(1+β)³) ln(1/h')
//                   + (1+18β−29β²+18β³+β⁴)/(21(1+β)⁴) h' ln(1/h')]
//   a_sh = 6πμ a_i [4β(2+β+2β²)/(15(1+β)³) ln(1/h')
//                   + 4(16−45β+58β²−45β³+16β⁴)/(375(1+β)⁴) h' ln(1/h')]
//   a_pu = 8πμ a_i³ [2β/(5(1+β)) ln(1/h') + 2(8+6β+33β²)/(125(1+β)²) h' ln(1/h')]
// Order "leading" keeps only the 1/h' squeeze term (flaglog 0).
// lubricate/poly has no stresslet; its stress is the pair virial.  The
// stresslet slots carry each sphere's half share of it, in polylub's sign
// (the first moment of the fluid force, like S): S_i = ½ sym((x_j − x_i)⊗F_i).
// It is not traceless.
#pragma once

#include <cmath>

#include "../pair.hpp"
#include "matrix_blocks.hpp"

namespace polylub::kernels {

namespace detail_lammps {
struct SideScalars { double sq, sh, pu; };

POLYLUB_INLINE SideScalars side_scalars(double ai, double aj, double h, bool with_log, double mu) noexcept {
  const double beta = aj / ai, hp = h / ai, opb = 1.0 + beta;
  const double lg = with_log ? std::log(1.0 / hp) : 0.0;
  const double b2 = beta * beta, b3 = b2 * beta, b4 = b3 * beta;
  const double opb2 = opb * opb, opb3 = opb2 * opb, opb4 = opb3 * opb;
  SideScalars s;
  s.sq = 6 * kPi * mu * ai *
         (b2 / (opb2 * hp) + (1 + 7 * beta + b2) / (5 * opb3) * lg +
          (1 + 18 * beta - 29 * b2 + 18 * b3 + b4) / (21 * opb4) * hp * lg);
  s.sh = 6 * kPi * mu * ai *
         (4 * beta * (2 + beta + 2 * b2) / (15 * opb3) * lg +
          4 * (16 - 45 * beta + 58 * b2 - 45 * b3 + 16 * b4) / (375 * opb4) * hp * lg);
  s.pu = 8 * kPi * mu * ai * ai * ai *
         (2 * beta / (5 * opb) * lg + 2 * (8 + 6 * beta + 33 * b2) / (125 * opb2) * hp * lg);
  return s;
}

struct Side { Vec3 F, T; };

// Force and torque on sphere i from its own side.
POLYLUB_INLINE Side side(Vec3 xi, Vec3 xj, double ai, double aj, Vec3 Ui, Vec3 Uj, Vec3 wi, Vec3 wj,
                 const PairInput& in, Vec3 ni, double h, bool with_log) noexcept {
  auto flow = [&](Vec3 x) { return in.E * x + cross(in.Omega, x); };
  const Vec3 Upi = Ui - flow(xi), Upj = Uj - flow(xj);
  const Vec3 wpi = wi - in.Omega, wpj = wj - in.Omega;
  const Vec3 Vi = Upi + cross(wpi, ai * ni) - ai * (in.E * ni);
  const Vec3 Vj = Upj - cross(wpj, aj * ni) + aj * (in.E * ni);
  const SideScalars s = side_scalars(ai, aj, h, with_log, in.mu);
  const Vec3 dV = Vi - Vj;
  const double dVn = dot(ni, dV);
  Side out;
  out.F = -(s.sq * dVn * ni + s.sh * (dV - dVn * ni));
  out.T = ai * cross(ni, out.F) - s.pu * tangential(ni, wi - wj);
  return out;
}
}  // namespace detail_lammps

POLYLUB_INLINE PairOutput lammps_poly(const PairInput& in, const PairOptions& opt) noexcept {
  using namespace detail_lammps;
  const PairFrameT<double> f = make_frame(in, opt);
  const double h = 0.5 * f.xi * (in.a + in.b);  // floored gap
  const bool with_log = opt.order != Order::leading;
  const Side s1 = side(in.x1, in.x2, in.a, in.b, in.U1, in.U2, in.w1, in.w2, in, f.n, h, with_log);
  const Side s2 = side(in.x2, in.x1, in.b, in.a, in.U2, in.U1, in.w2, in.w1, in, -f.n, h, with_log);
  PairOutput out;
  out.F1 = s1.F; out.T1 = s1.T;
  out.F2 = s2.F; out.T2 = s2.T;
  if (opt.stresslet) {
    const Vec3 r12 = in.x2 - in.x1;
    out.S1 = 0.25 * sym_dyad2(r12, s1.F);
    out.S2 = 0.25 * sym_dyad2(-r12, s2.F);
  }
  return out;
}

// The pair matrix of lammps_poly (matrix_blocks.hpp), side by side.  Side i (partner j, n_i, K = a_sq nn
// + a_sh P): V_i − V_j = U_i − U_j − a_i [n_i]× ω_i − a_j [n_i]× ω_j + (flow terms), so
//   R_FiUi = K, R_FiUj = −K, R_Fiωi = −a_i K [n_i]×, R_Fiωj = −a_j K [n_i]×,
//   R_Ti· = a_i [n_i]× R_Fi· + a_pu P (ω_i), − a_pu P (ω_j).
// Not symmetric (each side has its own scalars).  f0 is the kernel at rest (one evaluation).
inline PairMatrix lammps_poly_matrix(const PairInput& in, const PairOptions& opt) noexcept {
  using namespace matrix_blocks;
  using namespace detail_lammps;
  const PairFrameT<double> f = make_frame(in, opt);
  const double h = 0.5 * f.xi * (in.a + in.b);  // floored gap, as the kernel
  const bool with_log = opt.order != Order::leading;
  PairMatrix m{};
  // side: rows (2 si, 2 si + 1), its own columns (U 2 si, ω 2 si + 1), the partner's (2 sj, 2 sj + 1)
  auto side_blocks = [&](int si, double ai, double aj, const Vec3& ni) {
    const int sj = 1 - si;
    const SideScalars s = side_scalars(ai, aj, h, with_log, in.mu);
    const M3 K = axial(s.sq, s.sh, ni), X = skew(1.0, ni), P = axial(0.0, 1.0, ni);
    const M3 Fw_i = scaled(-ai, mul(K, X)), Fw_j = scaled(-aj, mul(K, X));
    put(m, 2 * si, 2 * si, K);
    put(m, 2 * si, 2 * sj, K, -1.0);
    put(m, 2 * si, 2 * si + 1, Fw_i);
    put(m, 2 * si, 2 * sj + 1, Fw_j);
    const M3 Tw_i = mul(X, Fw_i), Tw_j = mul(X, Fw_j), TK = mul(X, K);
    put(m, 2 * si + 1, 2 * si, TK, ai);
    put(m, 2 * si + 1, 2 * sj, TK, -ai);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        m.R[6 * si + 3 + r][6 * si + 3 + c] = ai * Tw_i.m[r][c] + s.pu * P.m[r][c];
        m.R[6 * si + 3 + r][6 * sj + 3 + c] = ai * Tw_j.m[r][c] - s.pu * P.m[r][c];
      }
  };
  side_blocks(0, in.a, in.b, f.n);
  side_blocks(1, in.b, in.a, -1.0 * f.n);
  PairOptions o = opt;
  o.stresslet = false;
  const PairOutput z = lammps_poly(at_rest(in), o);
  put_f0(m, z.F1, z.T1, z.F2, z.T2);
  return m;
}

}  // namespace polylub::kernels
