// polylub engine: pair lubrication assembled into the resistance matrix, from
// the core kernels (include/polylub/), and its stresslets.
//
// In the fluctuation unknowns of state.hpp, the pair forces of any form are
//
//     (F1, T1, F2, T2) = −R·(U'_i, ω'_i, U'_j, ω'_j) + γ̇·s,
//     s = f0 − R·(0, Ω1, v1(d), Ω1)               (per unit shear rate)
//
// with R, f0 the pair matrix of kernels/pair_matrix.hpp evaluated in the
// pair's local frame (x1 = 0, x2 = d, the minimum-image separation), and
// v1(d) = d_y e_x, Ω1 = −e_z/2 the unit-rate imposed flow: s is the force of
// the pair moving affinely.  Lees–Edwards images need nothing more (state.hpp).
//
// Gap regularisation (ξ = 2h/(a_i+a_j), h_min and h_max dimensionless):
//   floor:  ξ → max(ξ, h_min);
//   shift:  ξ → ξ + h_min in every scalar, the 1/ξ and the ln(1/ξ) terms
//           alike (LF_DEM's "lub_reduce_parameter"): the scalars are evaluated
//           at ξ + h_min, the geometry (n, R, d) stays the true one;
//   cut-off: no lubrication for ξ ≥ h_max (form lfdem: LF_DEM's range rule, lubrication.hpp range_gap);
//   in contact (ξ ≤ 0): `frozen` evaluates the scalars at ξ = h_min (for the
//           shift, the value at contact, which keeps it continuous), `off`
//           drops the pair's lubrication, as LF_DEM can.
// The forms with the structure (P1) (forms.hpp) are stored compactly from
// their scalars at the regularised gap; the others take their kernel's pair
// matrix (kernels::pair_matrix, one evaluation of the resistance and one of
// the kernel at rest) at the true geometry, the kernel regularising the gap
// itself (pair.hpp, regularized_gap: the one rule of floor and shift, which
// the pair API and the plugin share).  No form is probed.
// Order "full" always uses pair_only=True: the engine adds the Stokes drag.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/neighbors.hpp"
#include "engine/parallel.hpp"
#include "engine/resistance_matrix.hpp"
#include "engine/state.hpp"
#include "engine/term.hpp"
#include "polylub/kernels/pair_matrix.hpp"
#include "polylub/lubrication.hpp"

namespace polylub::engine {

using polylub::Regularization;  // pair.hpp: floor or shift (regularized_gap)

struct LubricationParams {
  bool enabled = true;
  Form form = Form::simplified;
  Order order = PairOptions{}.order;  // the core's defaults (pair.hpp)
  Regularization regularization = PairOptions{}.regularization;
  ContactLubrication in_contact = PairOptions{}.in_contact;
  double h_min = 1e-3;  // dimensionless gap ξ (the pair API's default is none: the engine's spheres touch)
  double h_max = 0.5;   // cut-off, dimensionless gap ξ
  bool strain_correction = PairOptions{}.strain_correction;  // simplified form: physics.md §3 caveat
  double mu = 1.0;

  // Throws std::invalid_argument whose message starts with the field name.
  void validate() const {
    if (!(h_max > h_min) || !std::isfinite(h_max))
      throw std::invalid_argument("h_max: must be finite and > h_min = " + std::to_string(h_min) + ", got " +
                                  std::to_string(h_max));
    if (order != Order::leading && h_max > 1.0)
      throw std::invalid_argument("h_max: must be <= 1 with order 'log' or 'full' (ln(1/xi) changes sign at "
                                  "xi = 1 and the resistance would lose definiteness), got " +
                                  std::to_string(h_max));
    if (const std::string e = form_order_error(form, order); !e.empty()) throw std::invalid_argument(e);
  }
};

// The ξ at which the scalars are evaluated, or −1 when the pair carries no
// lubrication (cut off, switched off, or off in contact).
inline double effective_gap(double xi, double a, double b, const LubricationParams& p) noexcept {
  if (!p.enabled || !(xi < range_gap(p.form, a, b, p.h_max)) || !carries_lubrication(xi <= 0.0, p.in_contact))
    return -1.0;  // lubrication.hpp, pair.hpp
  PairOptions o;
  o.h_min = p.h_min;
  o.regularization = p.regularization;
  return regularized_gap(xi, o);  // the core's rule (pair.hpp)
}

namespace lub_detail {
inline void add_block(Block6& to, const double R[12][12], int r0, int c0) noexcept {
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) to[6 * r + c] += R[r0 + r][c0 + c];
}
}  // namespace lub_detail

class LubricationTerm final : public Term {
 public:
  static constexpr const char* kName = "lubrication";
  static constexpr std::array<StressPartDecl, 1> kStressParts{{{"lubrication", "hydrodynamic"}}};
  static constexpr std::array<const char*, 1> kForceParts{{"lubrication"}};

  explicit LubricationTerm(LubricationParams p = {}) : p_(p) { p_.validate(); }
  const char* name() const noexcept override { return kName; }
  void prepare(const TermSetup& s) override { prepare(s.near, s.a, s.unit, s.threads); }
  bool symmetric() const noexcept override { return symmetric_; }
  bool compact() const noexcept override { return structured_matrix(); }
  void add_to(BlockMatrix& A, double*, double* b1, int threads) const override { add_to(A, b1, threads); }
  void stress(const TermSolution& s, Sym3* out) const override {
    out[0] = (1.0 / s.volume) * stresslet_sum(s.near, s.a, s.U, s.w, s.rate, s.threads);
  }
  void particle_stress(const TermSolution& s, std::vector<Sym3>* out) const override {
    share_pairs(s.near, s.U.size(), out[0], [&](std::size_t k) { return pair_stresslet(k, s.near, s.a, s.U, s.w, s.rate); });
  }
  void forces(const TermSolution& s, std::vector<Vec3>* F, std::vector<Vec3>* T) const override {
    forces(s.near, s.U, s.w, s.rate, F[0], T[0]);
  }

  const LubricationParams& params() const noexcept { return p_; }
  // The form exports the scalars of the structure (P1) (forms.hpp): compact
  // assembly; otherwise the kernel's pair matrix in blocks (kernels/pair_matrix.hpp).
  bool closed_form() const noexcept { return kFormHasScalars[static_cast<int>(p_.form)]; }
  // The form's pair matrix has the structure (P1) (closed forms and the "matrix" ones of forms.hpp): compact
  // blocks from its scalars; a "matrix" form's source and stresslets are its kernel's.
  bool structured_matrix() const noexcept { return kFormMatrixScalars[static_cast<int>(p_.form)]; }

  // Evaluates every pair of `near` (the interacting pairs, in list order) in
  // the imposed flow of shape `flow` (flow.hpp, from the box).
  void prepare(const std::vector<NearPair>& near, const double* a, const LinearFlow& flow, int threads) {
    unit_ = flow.at(1.0);
    const std::size_t m = near.size();
    rec_.resize(m);
    if (!structured_matrix()) gen_.resize(m);
    symmetric_ = true;
    // a pair matrix may be non-symmetric only for the kernel forms and at order "full"
    std::vector<unsigned char> asym(!structured_matrix() || p_.order == Order::full ? m : 0, 0);
    par_for(m, threads, [&](std::size_t k) {
      const NearPair& q = near[k];
      Rec& r = rec_[k];
      // A structured form writes every field below (a pair out of range, ξ < 0, is read by no one); the kernel
      // forms' pairs start from zeros.
      if (!structured_matrix()) r = Rec{};
      r.n = (1.0 / q.r) * q.d;
      r.d = q.d;
      r.h = q.h;
      const double ai = a[q.i], aj = a[q.j];
      r.xi = effective_gap(2.0 * q.h / (ai + aj), ai, aj, p_);
      if (r.xi < 0.0) return;
      if (structured_matrix()) {
        closed(r, ai, aj);
        if (closed_form()) closed_source(r);
        else kernel_source(r, ai, aj);
        if (p_.order == Order::full && std::fabs(r.YC12 - r.YC21) > 1e-12 * (std::fabs(r.YC12) + std::fabs(r.YC21)))
          asym[k] = 1;
      } else {
        asym[k] = general(r, gen_[k], ai, aj) ? 0 : 1;
      }
    });
    for (unsigned char v : asym) symmetric_ = symmetric_ && v == 0;
  }

  // symmetric(): false when some pair matrix is not symmetric (lammps_poly;
  // the simplified form at order "full" where the truncated series break
  // Y_C^12 = Y_C^21).

  // Adds the pair blocks to A (whose pairs are `near`, finalized) and the
  // per-unit-rate sources to b1 (length 6N).
  void add_to(BlockMatrix& A, double* b1, int threads) const {
    const std::size_t m = rec_.size();
    par_for(m, threads, [&](std::size_t k) {
      const Rec& r = rec_[k];
      if (r.xi < 0.0) return;
      if (A.compact()) {
        CompactPair& c = A.compact_pair(k);
        c.XA += r.XA; c.YA += r.YA; c.YB11 += r.YB11; c.YB21 += r.YB21; c.YC12 += r.YC12; c.YC21 += r.YC21;
      } else if (structured_matrix()) {
        upper_closed(r, A.upper(k));
        if (!A.symmetric()) lower_closed(r, A.lower(k));
      } else {
        for (int t = 0; t < 36; ++t) A.upper(k)[t] += gen_[k].up[t];
        if (!A.symmetric()) for (int t = 0; t < 36; ++t) A.lower(k)[t] += gen_[k].lo[t];
      }
    });
    par_for(A.bodies(), threads, [&](std::size_t b) {
      Block6& D = A.diag(b);
      double* bb = b1 + 6 * b;
      DiagonalSum sum;  // the structured forms' diagonal parts, written once
      for (std::size_t e = A.entries_begin(b); e < A.entries_end(b); ++e) {
        const std::uint32_t code = A.entry(e);
        const std::size_t k = code >> 1;
        const bool first = (code & 1u) == 0u;  // body b is i of pair k
        const Rec& r = rec_[k];
        if (r.xi < 0.0) continue;
        if (structured_matrix()) {
          sum.add(compact(r), r.YC11, r.YC22, first);
        } else {
          const Block6& G = first ? gen_[k].dii : gen_[k].djj;
          for (int t = 0; t < 36; ++t) D[t] += G[t];
        }
        const double* s = r.src + (first ? 0 : 6);
        for (int t = 0; t < 6; ++t) bb[t] += s[t];
      }
      if (structured_matrix()) sum.add_to(D);
    });
  }

  // Σ over pairs of S1 + S2 at the solved fluctuation velocities and rate γ̇.
  Sym3 stresslet_sum(const std::vector<NearPair>& near, const double* a, const std::vector<Vec3>& U,
                     const std::vector<Vec3>& w, double rate, int threads) const {
    return det_sum<Sym3>(rec_.size(), threads,
                         [&](std::size_t k) -> Sym3 { return pair_stresslet(k, near, a, U, w, rate); });
  }

  // S1 + S2 of pair k of `near` (zero outside the lubrication range).
  Sym3 pair_stresslet(std::size_t k, const std::vector<NearPair>& near, const double* a, const std::vector<Vec3>& U,
                      const std::vector<Vec3>& w, double rate) const {
    const Rec& r = rec_[k];
    if (r.xi < 0.0) return Sym3{};
    const NearPair& q = near[k];
    const LinearFlow flow = unit_.at(rate);
    if (!closed_form()) {
      PairInput in = pair_input(r, a[q.i], a[q.j], flow);
      in.U1 = U[q.i];
      in.U2 = U[q.j] + flow.relative_velocity(in.x2);
      in.w1 = w[q.i] + flow.omega();
      in.w2 = w[q.j] + flow.omega();
      const PairOutput o = pair_lubrication(p_.form, in, options(true, a[q.i], a[q.j]));
      return o.S1 + o.S2;
    }
    const Vec3& n = r.n;
    const Vec3 dU = U[q.j] + flow.relative_velocity(r.d) - U[q.i];
    double sq = dot(n, dU);
    if (p_.strain_correction) sq -= r.h * dot(n, flow.strain_rate() * n);
    const Vec3 dUt = tangential(n, dU);
    const Vec3 w1 = w[q.i] + flow.omega(), w2 = w[q.j] + flow.omega();
    // S1 + S2 = μ{G^11·ΔU + G^21·ΔU − H̄·((Y_H^11 + Y_H^21) ω1 + (Y_H^12 + Y_H^22) ω2)}
    // (note Eqs. 71, 73; the kernel's G· and H̄· of pair.hpp, with the summed scalars)
    return p_.mu * (g_dot(r.XGs, r.YGs, n, sq, dUt) - h_dot(n, r.YH1s * w1 + r.YH2s * w2));
  }

  // Lubrication force and torque on every body for fluctuation velocities
  // (U', ω') at rate γ̇: −R·V + γ̇ s (diagnostics and tests).
  void forces(const std::vector<NearPair>& near, const std::vector<Vec3>& U, const std::vector<Vec3>& w, double rate,
              std::vector<Vec3>& F, std::vector<Vec3>& T) const {
    const std::size_t n = U.size();
    F.assign(n, Vec3{});
    T.assign(n, Vec3{});
    for (std::size_t k = 0; k < rec_.size(); ++k) {
      const Rec& r = rec_[k];
      if (r.xi < 0.0) continue;
      const NearPair& q = near[k];
      Block6 dii{}, djj{}, up{}, lo{};
      if (structured_matrix()) {
        diag_closed(r, true, dii);
        diag_closed(r, false, djj);
        upper_closed(r, up);
        lower_closed(r, lo);
      } else {
        dii = gen_[k].dii; djj = gen_[k].djj; up = gen_[k].up; lo = gen_[k].lo;
      }
      const double vi[6] = {U[q.i].x, U[q.i].y, U[q.i].z, w[q.i].x, w[q.i].y, w[q.i].z};
      const double vj[6] = {U[q.j].x, U[q.j].y, U[q.j].z, w[q.j].x, w[q.j].y, w[q.j].z};
      double fi[6], fj[6];
      BlockMatrix::mul(dii, vi, fi, false, true);
      BlockMatrix::mul(up, vj, fi, false, false);
      BlockMatrix::mul(djj, vj, fj, false, true);
      BlockMatrix::mul(lo, vi, fj, false, false);
      F[q.i] += Vec3{rate * r.src[0] - fi[0], rate * r.src[1] - fi[1], rate * r.src[2] - fi[2]};
      T[q.i] += Vec3{rate * r.src[3] - fi[3], rate * r.src[4] - fi[4], rate * r.src[5] - fi[5]};
      F[q.j] += Vec3{rate * r.src[6] - fj[0], rate * r.src[7] - fj[1], rate * r.src[8] - fj[2]};
      T[q.j] += Vec3{rate * r.src[9] - fj[3], rate * r.src[10] - fj[4], rate * r.src[11] - fj[5]};
    }
  }

  // Regularised gap of pair k (−1: no lubrication).
  double pair_gap(std::size_t k) const noexcept { return rec_[k].xi; }
  std::size_t active_pairs() const noexcept {
    std::size_t c = 0;
    for (const Rec& r : rec_) c += r.xi >= 0.0;
    return c;
  }

 private:
  struct Rec {
    Vec3 n, d;
    double h = 0.0, xi = -1.0;
    // closed form (×μ): force/torque scalars and the stresslet sums
    double XA = 0, YA = 0, YB11 = 0, YB21 = 0, YC11 = 0, YC12 = 0, YC21 = 0, YC22 = 0;
    double XGs = 0, YGs = 0, YH1s = 0, YH2s = 0;
    double src[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};  // per unit rate: (F1, T1, F2, T2)
  };
  struct General {
    Block6 dii{}, djj{}, up{}, lo{};
  };

  PairOptions options(bool stresslet, double, double) const noexcept {
    PairOptions o;
    o.order = p_.order;
    o.strain_correction = p_.strain_correction;
    o.pair_only = true;
    o.stresslet = stresslet;
    o.h_min = p_.h_min;  // the kernel regularises the true geometry (pair.hpp, regularized_gap)
    o.regularization = p_.regularization;
    return o;
  }

  // The scalars of the structure (P1), ×μ, and the sums of the closed-form stresslet.
  void closed(Rec& r, double ai, double aj) const noexcept {
    const Resistance s = form_scalars(p_.form, ai, aj, r.xi, options(true, ai, aj));  // the form's scalars of (P1)
    const double mu = p_.mu;
    r.XA = mu * s.XA11; r.YA = mu * s.YA11; r.YB11 = mu * s.YB11; r.YB21 = mu * s.YB21;
    r.YC11 = mu * s.YC11; r.YC12 = mu * s.YC12; r.YC21 = mu * s.YC21; r.YC22 = mu * s.YC22;
    r.XGs = s.XG11 + s.XG21; r.YGs = s.YG11 + s.YG21;
    r.YH1s = s.YH11 + s.YH21; r.YH2s = s.YH12 + s.YH22;
  }
  // The closed form's source per unit rate, s = f0 − R·(0, Ω1, u2, Ω1), u2 = d_y e_x, Ω1 = −e_z/2: the core's
  // pair operator (pair_operator.hpp, P1) and the strain correction.
  void closed_source(Rec& r) const noexcept {
    const Vec3 n = r.n, u2 = unit_.relative_velocity(r.d), Om = unit_.omega();
    const PairForces f = apply(compact(r), r.YC11, r.YC22, Vec3{}, Om, u2, Om);
    Vec3 F1 = f.F1;
    if (p_.strain_correction) F1 -= (r.XA * r.h * dot(n, unit_.strain_rate() * n)) * n;
    set_source(r, F1, f.T1, -F1, f.T2);
  }
  // A "matrix" form's source per unit rate: its kernel's forces and torques at the affine motion (zero
  // fluctuation velocities: U1 = 0 at x1 = 0, U2 = v∞(d), ω = Ω), the strain-driven terms of its own.
  void kernel_source(Rec& r, double ai, double aj) const noexcept {
    PairInput in = pair_input(r, ai, aj, unit_);
    in.U2 = unit_.relative_velocity(r.d);
    in.w1 = in.w2 = unit_.omega();
    const PairOutput o = pair_lubrication(p_.form, in, options(false, ai, aj));
    set_source(r, o.F1, o.T1, o.F2, o.T2);
  }
  static void set_source(Rec& r, const Vec3& F1, const Vec3& T1, const Vec3& F2, const Vec3& T2) noexcept {
    const Vec3 out[4] = {F1, T1, F2, T2};
    for (int t = 0; t < 4; ++t) { r.src[3 * t] = out[t].x; r.src[3 * t + 1] = out[t].y; r.src[3 * t + 2] = out[t].z; }
  }
  // The kernel's input for pair r (sphere 1 at the origin) in `flow`, velocities zero.
  PairInput pair_input(const Rec& r, double ai, double aj, const LinearFlow& flow) const noexcept {
    PairInput in;
    in.x1 = Vec3{};
    in.x2 = r.d;
    in.a = ai;
    in.b = aj;
    in.E = flow.strain_rate();
    in.Omega = flow.omega();
    in.mu = p_.mu;
    return in;
  }

  // The pair in the compact form of the core's pair operator (pair_operator.hpp, P1).
  static CompactPair compact(const Rec& r) noexcept {
    CompactPair c;
    c.n = r.n;
    c.XA = r.XA; c.YA = r.YA; c.YB11 = r.YB11; c.YB21 = r.YB21; c.YC12 = r.YC12; c.YC21 = r.YC21;
    return c;
  }
  static void diag_closed(const Rec& r, bool first, Block6& D) noexcept {
    add_diagonal_block(D, compact(r), r.YC11, r.YC22, first);
  }
  static void upper_closed(const Rec& r, Block6& B) noexcept {
    const Block6 E = BlockMatrix::expand(compact(r), false);
    for (int t = 0; t < 36; ++t) B[t] += E[t];
  }
  static void lower_closed(const Rec& r, Block6& B) noexcept {
    const Block6 E = BlockMatrix::expand(compact(r), true);
    for (int t = 0; t < 36; ++t) B[t] += E[t];
  }

  // The kernel's pair matrix (a form without the structure (P1)); returns whether it is symmetric.
  bool general(Rec& r, General& g, double ai, double aj) const noexcept {
    const LinearFlow unit = unit_;
    const PairInput in = pair_input(r, ai, aj, unit);
    const kernels::PairMatrix pm = kernels::pair_matrix(p_.form, in, options(false, ai, aj));
    g = General{};
    lub_detail::add_block(g.dii, pm.R, 0, 0);
    lub_detail::add_block(g.djj, pm.R, 6, 6);
    lub_detail::add_block(g.up, pm.R, 0, 6);
    lub_detail::add_block(g.lo, pm.R, 6, 0);
    const Vec3 u2 = unit.relative_velocity(in.x2), Om = unit.omega();
    const double V[12] = {0, 0, 0, Om.x, Om.y, Om.z, u2.x, u2.y, u2.z, Om.x, Om.y, Om.z};
    double scale = 0.0, asym = 0.0;
    for (int i = 0; i < 12; ++i) {
      double s = pm.f0[i];
      for (int j = 0; j < 12; ++j) {
        s -= pm.R[i][j] * V[j];
        scale = std::max(scale, std::fabs(pm.R[i][j]));
        asym = std::max(asym, std::fabs(pm.R[i][j] - pm.R[j][i]));
      }
      r.src[i] = s;
    }
    return asym <= 1e-12 * scale;
  }

  LubricationParams p_;
  LinearFlow unit_{};
  std::vector<Rec> rec_;
  std::vector<General> gen_;
  bool symmetric_ = true;
};

}  // namespace polylub::engine
