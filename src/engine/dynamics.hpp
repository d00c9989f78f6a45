// polylub engine: the inertialess force and torque balance at one
// configuration, and the stress it produces.
//
// Every body is force- and torque-free: the sum over the registered terms
// (terms.hpp; today solvent, drag, lubrication, contact) vanishes.  In the
// fluctuation unknowns V = (U'_i, ω'_i) (state.hpp), each term contributes a
// resistance R_t, a source per unit rate b1_t and a rate-independent source
// b0_t (term.hpp), and
//
//     (Σ_t R_t)·V = γ̇ Σ_t b1_t + Σ_t b0_t.
//
// Today R = drag + lubrication + the implicit contact springs and dashpots,
// b1 = the lubrication and dashpot forces of the affine motion per unit rate
// (lubrication.hpp, contact_term.hpp), b0 = springs, friction and repulsion.
// The system is linear in γ̇, so
//  * rate control (γ̇ fixed): one solve of A V = γ̇ b1 + b0;
//  * stress control (σ_xy fixed): the stress is affine in γ̇, σ_xy(γ̇) =
//    σ(X; γ̂) + (γ̇ − γ̂) σ1, with A X = γ̂ b1 + b0 at a predicted rate γ̂ and
//    A V1 = b1 (σ1 from V1 at unit rate with the solvent and Einstein parts,
//    σ(X; γ̂) with the spring and repulsion virials), so γ̇ follows and
//    V = X + (γ̇ − γ̂) V1: one solve to the tolerance, and V1 as far as the
//    correction needs (solve_stress).
// A solve that does not reach the tolerance throws ConvergenceError with the
// step, the residual and the worst pair.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/dynamics_params.hpp"
#include "engine/morton.hpp"
#include "engine/neighbors.hpp"
#include "engine/resistance_matrix.hpp"
#include "engine/solver.hpp"
#include "engine/state.hpp"
#include "engine/stress.hpp"
#include "engine/terms.hpp"

namespace polylub::engine {

struct ConvergenceError : std::runtime_error {
  ConvergenceError(const std::string& what, std::int64_t s, double r, long long wi, long long wj)
      : std::runtime_error(what), step(s), residual(r), pair_i(wi), pair_j(wj) {}
  std::int64_t step;
  double residual;
  long long pair_i, pair_j;  // −1 when the worst body has no pair
};

// Everything solved at one configuration.
struct Evaluation {
  std::vector<NearPair> near;
  std::vector<Vec3> U, w;  // fluctuation velocities
  double rate = 0.0;
  StressParts stress;      // dimensional
  SolveReport reports[2];
  int solves = 0;
  double residual = 0.0;   // largest true relative residual of the solves
  int iterations = 0;      // CG iterations, all solves
  ContactStats contacts;
  KinematicsList kin;      // of every pair of `near`
};

class ForceBalance {
 public:
  ForceBalance(const DynamicsParams& d, const LubricationParams& l, const contact::ContactParams& c,
               const ContactSolveParams& cs)
      : p_(d), solver_(d.solver) {
    p_.validate();
    threads_ = resolve_threads(p_.threads);
    terms_ = make_terms(TermParams{p_, l, c, cs});
    for (const auto& t : terms_) {
      if (auto* q = dynamic_cast<LubricationTerm*>(t.get())) lub_ = q;
      if (auto* q = dynamic_cast<ContactTerm*>(t.get())) contact_ = q;
      per_pass_ += t->per_pass();
    }
    if (!lub_ || !contact_) throw std::logic_error("engine terms: the lubrication and contact terms are required");
  }
  ForceBalance(const ForceBalance&) = delete;
  ForceBalance& operator=(const ForceBalance&) = delete;
  const DynamicsParams& params() const noexcept { return p_; }
  DynamicsParams& params() noexcept { return p_; }
  // The registered terms (terms.hpp), in registry order.
  const std::vector<std::unique_ptr<Term>>& terms() const noexcept { return terms_; }
  const LubricationTerm& lubrication() const noexcept { return *lub_; }
  // The contact term: its active set is what the passes of `evaluate` iterate.
  const ContactTerm& contacts() const noexcept { return *contact_; }
  ContactTerm& contacts() noexcept { return *contact_; }
  int threads() const noexcept { return threads_; }
  // The last assembled system under rate control: the matrix, the right-hand
  // side γ̇ b1 + b0 and its solution (for studies of the solver,
  // benchmarks/solver_study/).
  const BlockMatrix& matrix() const noexcept { return A_; }
  const std::vector<double>& rhs() const noexcept { return rhs_; }
  const std::vector<double>& solution() const noexcept { return guess_; }
  void set_threads(int t) { p_.threads = t; threads_ = resolve_threads(t, bodies_); }
  // The problem size, for "auto" threads (evaluate sets it too).
  void set_bodies(std::size_t n) {
    bodies_ = n;
    threads_ = resolve_threads(p_.threads, n);
  }

  // Solves the configuration (box at its strain, positions x in any
  // representation, radii a) with the contact histories `base` carried by
  // `kin` over dt (kin null: kept as they are).  dt_next: the step the
  // implicit contact springs are taken over (the step that follows).  Under
  // the implicit scheme the contacts' active set is iterated with the solve
  // (contact_term.hpp, update_states) until it is consistent with it.
  // same_config: a repeated solve of the configuration last solved (its
  // solution is the warm start, not an extrapolation).
  void evaluate(const LeesEdwardsBox& box, const std::vector<Vec3>& x, const std::vector<double>& a,
                NeighborList& nl, const HistoryList& base, const KinematicsList* kin, double dt, std::int64_t step,
                Evaluation& ev, double dt_next = 0.0, bool same_config = false) {
    const std::size_t n = x.size();
    if (n != bodies_) set_bodies(n);  // "auto" threads follow the problem size
    carry_ = dt;
    nl.update(box, x.data(), a.data(), n);
    nl.interacting(box, x.data(), a.data(), n, ev.near, threads_);
    const std::vector<NearPair>& near = ev.near;
    unit_ = box.flow(1.0);
    const double V = box.volume();
    const TermSetup setup{near, a.data(), n, V, unit_, base, kin, dt, dt_next, threads_};
    for (const auto& t : terms_) t->prepare(setup);
    morton_keys(box.lengths(), x, keys_);  // the solver's spatial numbering (morton.hpp)

    ev.solves = 0;
    ev.iterations = 0;
    ev.residual = 0.0;
    // Under the implicit scheme the trial passes of the set are solved to
    // kTrialTol; once the set holds, the solution is refined to tol and the
    // set checked once more.
    const bool implicit = contact_->implicit();
    const int passes = implicit ? contact_->solve_params().max_passes : 1;
    const double trial = implicit ? std::max(p_.solver.tol, kTrialTol) : 0.0;
    int pass = 0;
    bool refined = !implicit || trial <= p_.solver.tol, assembled = false, resume = false;
    for (;; ++pass) {
      if (!assembled) assemble(near, a, step, pass == 0, implicit && passes > 1);
      assembled = true;
      const bool frozen = pass + 1 >= contact_->solve_params().frozen_from();
      solve_all(near, a, V, step, ev, pass == 0 && !same_config, refined ? 0.0 : trial, resume, frozen);
      resume = false;
      std::size_t worst = 0;
      const std::size_t changed = contact_->update_states(
          near, ev.U, ev.w, ev.rate, frozen ? ContactTerm::SetMode::freeze : ContactTerm::SetMode::free, worst);
      if (changed == 0 && refined) break;
      if (changed == 0) {
        refined = true;  // the set holds at the trial tolerance: refine on the same matrix,
        resume = resume_;  // continuing the trial pass's CG (solver.hpp, solve)
        continue;
      }
      assembled = false;
      // a refined pass that moved the set: back to the trial tolerance
      refined = !implicit || trial <= p_.solver.tol;
      if (pass + 1 >= passes) {
        const ContactRecord& r = contact_->records()[worst];
        std::ostringstream m;
        m.precision(4);
        m << "step " << step << ": the contact active set did not converge in " << passes << " solves ("
          << changed << " contacts still changing; worst contact (" << r.i << ", " << r.j << ") with overlap "
          << -r.h << ", normal load " << r.Fn << ", " << (r.st.stick ? "sticking" : "sliding") << ")";
        throw ConvergenceError(m.str(), step, ev.residual, r.i, r.j);
      }
    }
    ev.stress = StressParts{};
    const TermSolution sol{near, a.data(), ev.U, ev.w, ev.rate, true, V, threads_};
    const std::vector<std::size_t>& off = part_table().stress_offset;
    for (std::size_t k = 0; k < terms_.size(); ++k) terms_[k]->stress(sol, &ev.stress[off[k]]);
    ev.contacts = contact_->stats(n);
    ev.contacts.passes = pass + 1;
    ev.kin = contact_->kinematics(near, ev.U, ev.w, ev.rate, threads_);
  }

  // Relative residual ‖(γ̇ b1 + b0) − A V‖/‖γ̇ b1 + b0‖ of the last evaluation's
  // matrix for the velocities in ev (the balance check of the tests).
  double balance_residual(const Evaluation& ev) {
    const std::size_t n = ev.U.size();
    std::vector<double> v(6 * n), b(6 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const double t[6] = {ev.U[i].x, ev.U[i].y, ev.U[i].z, ev.w[i].x, ev.w[i].y, ev.w[i].z};
      for (int c = 0; c < 6; ++c) v[6 * i + c] = t[c];
    }
    for (std::size_t k = 0; k < 6 * n; ++k) b[k] = ev.rate * b1_[k] + b0_[k];
    double bn = 0.0;
    for (double t : b) bn += t * t;
    bn = std::sqrt(bn);
    if (bn == 0.0) return 0.0;
    std::size_t worst = 0;
    return solver_.true_residual(b, v, bn, worst);
  }

  // Forget the warm starts (a new configuration unrelated to the last one).
  void reset_guess() {
    guess_.clear(); guess1_.clear();
    s1_ = rate_hat_ = rate_solved_ = std::numeric_limits<double>::quiet_NaN();
    v1_gen_ = ~std::uint64_t{0};
    for (auto& w : warm_) w = Warm{};
  }
  // The CG iterations of every solve since construction (the records' accounting is checked against it).
  std::uint64_t iterations_total() const noexcept { return iterations_total_; }
  static constexpr double kTrialTol = 1e-4;  // solver tolerance of the contact set's trial passes
  bool resume_ = true;  // the refined pass continues the trial pass's CG (false: restarts it; the A/B)
  bool incremental_ = true;  // a later pass of the contact set rebuilds only what the set changed (same result)

 private:
  std::uint64_t iterations_total_ = 0;  // iterations_total()
  // The matrix and the sources at the prepared terms.  fresh: a new
  // configuration (drag and lubrication are assembled; with `keep` they are
  // kept, so that a later pass of the contact set only re-adds the contacts
  // to them and keeps the solver's numbering; on a compact matrix it re-adds
  // only the contacts whose state changed and refills the rows of their
  // bodies, with the same result).
  void assemble(const std::vector<NearPair>& near, const std::vector<double>& a, std::int64_t step, bool fresh,
                bool keep) {
    const std::size_t n = a.size();
    if (fresh) {
      bool symmetric = true, compact = true;
      for (const auto& t : terms_) {
        symmetric = symmetric && t->symmetric();
        compact = compact && t->compact();
      }
      A_.reset(n, near.size(), symmetric, compact);
      for (std::size_t k = 0; k < near.size(); ++k) {
        A_.set_pair(k, static_cast<std::uint32_t>(near[k].i), static_cast<std::uint32_t>(near[k].j));
        if (A_.compact()) A_.compact_pair(k).n = (1.0 / near[k].r) * near[k].d;
      }
      A_.finalize();
      b0_.assign(6 * n, 0.0);
      b1_.assign(6 * n, 0.0);
      for (const auto& t : terms_)
        if (!t->per_pass()) t->add_to(A_, b0_.data(), b1_.data(), threads_);
      if (keep && incremental()) {
        contact_->keep_base(A_, b0_.data(), b1_.data());  // the entries its passes restore
      } else if (keep) {
        base_ = A_;
        b0_base_ = b0_;
        b1_base_ = b1_;
      }
    } else if (incremental()) {
      // only the contacts the set changed, and the rows of their bodies (the
      // contact term is then the only term that changes over the passes)
      const std::vector<std::size_t> bodies = contact_->update_to(A_, b0_.data(), b1_.data());
      bool done = false;
      std::size_t bad = solver_.update_matrix(A_, bodies, done);
      if (bad == n && !done) bad = solver_.set_matrix(A_, threads_, &keys_, true);
      if (bad < n) fail(step, "the diagonal block of body " + std::to_string(bad) + " is singular", 0.0, bad, near);
      return;
    } else {
      A_ = base_;
      b0_ = b0_base_;
      b1_ = b1_base_;
    }
    for (const auto& t : terms_)
      if (t->per_pass()) t->add_to(A_, b0_.data(), b1_.data(), threads_);
    const std::size_t bad = solver_.set_matrix(A_, threads_, &keys_, !fresh);
    if (bad < n) fail(step, "the diagonal block of body " + std::to_string(bad) + " is singular", 0.0, bad, near);
  }

  // The velocities for the assembled system, under rate or stress control.
  // first: the first solve at this configuration (its warm start follows the
  // steps, `solve`; later passes of the contact set start from the last pass).
  // tol > 0: a trial pass of the contact set, whose solves keep their CG for the refined pass; resume: that
  // pass, on the matrix and sources of the last one, continuing them (solver.hpp, solve).
  void solve_all(const std::vector<NearPair>& near, const std::vector<double>& a, double V, std::int64_t step,
                 Evaluation& ev, bool first, double tol, bool resume = false, bool frozen = false) {
    const std::size_t n = a.size();
    ev.residual = 0.0;  // of this pass's solves
    if (p_.control == Control::rate) {
      ev.rate = p_.shear_rate;
      rhs_.resize(6 * n);
      for (std::size_t k = 0; k < 6 * n; ++k) rhs_[k] = ev.rate * b1_[k] + b0_[k];
      solve(rhs_, guess_, step, near, ev, first, tol, resume);
      unpack(guess_, ev.U, ev.w);
      return;
    }
    solve_stress(near, a, V, step, ev, first, tol, resume, frozen);
  }

  // Stress control (σ_xy = σ_t).  At a given set the balance is linear in γ̇ and the stress affine in it:
  // with A X̂ = γ̂ b1 + b0 at a predicted rate γ̂ and A V1 = b1, V = X̂ + Δ V1 is the solution at γ̂ + Δ, and
  // σ(V) = σ(X̂; γ̂) + Δ σ1 (σ1 of V1 at unit rate without the springs), so Δ = (σ_t − σ(X̂; γ̂))/σ1.  The
  // residual of V is r̂ + Δ r1: V1 only corrects the rate, and its error enters times Δ, which the prediction
  // keeps small.  So the pass's tolerance is carried by the one solve at γ̂, and
  //  * a trial pass of the contact set solves X̂ only and corrects with the V1 last solved (of an earlier
  //    pass or step), as the next pass's prediction; the set's iteration converges the rate with the states
  //    (once the set is frozen, `frozen`, a trial pass is solved as the final one is, at the trial tolerance:
  //    the one-way flips of the freeze then see the solution of their own matrix);
  //  * the final pass (the refined one, or the only one) solves V1 on its matrix as far as
  //    |Δ| ‖r1‖ ≤ θ tol ‖b‖ needs, X̂ to (1 − θ) tol, and if the rate had to move too far for that, solves
  //    again at γ̂ + Δ from V (then Δ is at rounding level).
  // The predicted rate is the last pass's (a new configuration: the last step's), and X̂'s warm start is
  // the last V, extrapolated over the steps as rate control's is.  Until the eighteenth session V1 and
  // V0 = A⁻¹b0 were each solved to the pass's tolerance at every pass: twice the solves, from warm starts that
  // the set's changes spoil for V0 and V1 separately while they hardly move V (docs/engine.md §4).
  void solve_stress(const std::vector<NearPair>& near, const std::vector<double>& a, double V, std::int64_t step,
                    Evaluation& ev, bool first, double tol, bool resume, bool frozen) {
    const std::size_t n = a.size();
    const bool trial = tol > 0.0, exact = !trial || frozen;  // exact: V1 of this matrix
    const double tol_pass = trial ? tol : p_.solver.tol;
    std::vector<Vec3>& U = stress_U_;
    std::vector<Vec3>& w = stress_w_;
    auto stress_of = [&](const std::vector<double>& x, double rate, bool springs) {
      unpack(x, U, w);
      return conjugate_stress(TermSolution{near, a.data(), U, w, rate, springs, V, threads_});
    };
    auto solve_v1 = [&](double t) {  // its first solve at a step carries its warm start over the steps (solve)
      const SolveReport rep = solve(b1_, guess1_, step, near, ev, true, t);
      v1_gen_ = solver_.generation();
      v1_residual_ = rep.residual;
      s1_ = stress_of(guess1_, 1.0, false);
      if (!(s1_ > 0.0)) fail(step, "stress control: the stress per unit shear rate is not positive", 0.0, 0, near);
    };
    if (!(s1_ > 0.0) || guess1_.size() != 6 * n) solve_v1(tol_pass);  // no σ1 yet: the run's first solve
    if (!std::isfinite(rate_hat_)) rate_hat_ = 0.0;
    // the rate X̂ is solved at: a refined pass continues the trial pass's CG, on its right-hand side
    double g = resume ? rate_solved_ : rate_hat_;
    auto dot = [](const std::vector<double>& x, const std::vector<double>& y) {
      return std::inner_product(x.begin(), x.end(), y.begin(), 0.0);
    };
    const double b11 = dot(b1_, b1_), b10 = dot(b1_, b0_), b00 = dot(b0_, b0_);
    auto bnorm = [&](double r) { return std::sqrt(std::max(0.0, r * r * b11 + 2.0 * r * b10 + b00)); };
    double d = 0.0, bound = 0.0;
    for (int round = 0;; ++round) {
      rhs_.resize(6 * n);
      for (std::size_t k = 0; k < 6 * n; ++k) rhs_[k] = g * b1_[k] + b0_[k];
      const SolveReport rep = solve(rhs_, guess_, step, near, ev, first && round == 0,
                                    exact ? (1.0 - kRateShare) * tol_pass : tol_pass, resume && round == 0);
      rate_solved_ = g;
      const double sh = stress_of(guess_, g, true);
      d = (p_.stress - sh) / s1_;
      if (exact && v1_gen_ != solver_.generation()) {
        // V1 on this matrix, as far as the expected correction needs (its warm start: the last V1)
        const double need = kRateShare * tol_pass * bnorm(g + d) / (std::fabs(d) * std::sqrt(b11));
        solve_v1(std::max(tol_pass, std::min(kRateTolMax, kRateAim * need)));
        d = (p_.stress - sh) / s1_;
      }
      const double r1 = std::fabs(d) * v1_residual_ * std::sqrt(b11);
      bound = (rep.residual * bnorm(g) + (exact ? r1 : 0.0)) / bnorm(g + d);
      if (!exact || r1 <= kRateShare * tol_pass * bnorm(g + d) || !(bound > 0.0)) break;
      if (round >= 3)
        fail(step, "stress control: the rate did not settle (the correction " + std::to_string(d) +
                       " at rate " + std::to_string(g) + ")", bound, 0, near);
      for (std::size_t k = 0; k < 6 * n; ++k) guess_[k] += d * guess1_[k];  // V: the start at the new rate
      g += d;
    }
    ev.rate = g + d;
    ev.residual = bound;  // of V (the solves' own residuals are relative to their right-hand sides)
    for (std::size_t k = 0; k < 6 * n; ++k) guess_[k] += d * guess1_[k];  // V, the next pass's or step's start
    rate_hat_ = ev.rate;
    unpack(guess_, ev.U, ev.w);
  }

  // σ : E of the flow's shape, summed over the terms' stress parts at s.
  double conjugate_stress(const TermSolution& s) const {
    StressParts parts;
    const std::vector<std::size_t>& off = part_table().stress_offset;
    for (std::size_t k = 0; k < terms_.size(); ++k) terms_[k]->stress(s, &parts[off[k]]);
    double c = 0.0;
    for (std::size_t q = 0; q < part_table().stress.size(); ++q) c += unit_.conjugate(parts[q]);
    return c;
  }

  SolveReport solve(const std::vector<double>& b, std::vector<double>& x, std::int64_t step,
                    const std::vector<NearPair>& near, Evaluation& ev, bool first, double tol = 0.0,
                    bool resume = false) {
    const int slot = &x == &guess_ ? 0 : 1;
    Warm& wm = warm_[slot];
    if (x.size() != b.size()) {
      x.assign(b.size(), 0.0);
      wm = Warm{};
    }
    // The warm start of a first solve (later passes of the contact set start from the last pass):
    //  * a configuration of the step last solved (the predictor–corrector's corrected configuration, O(dt²)
    //    from its predicted one): that solution;
    //  * the next step's: the linear extrapolation in time from the solutions of the last two steps,
    //    x + (dt/dt_last)(x − prev), dt the step that led here and dt_last the one before.
    if (first && step != wm.step) {
      const bool extrapolate = wm.prev_step >= 0 && step == wm.step + 1 && wm.prev_step == wm.step - 1 &&
                               wm.prev.size() == x.size() && wm.dt > 0.0 && carry_ > 0.0;
      const double r = extrapolate ? carry_ / wm.dt : 0.0;
      wm.prev.resize(x.size());
      for (std::size_t k = 0; k < x.size(); ++k) {  // x ← x + r(x − prev), prev ← x
        const double xk = x[k];
        if (extrapolate) x[k] = xk + r * (xk - wm.prev[k]);
        wm.prev[k] = xk;
      }
      wm.prev_step = wm.step;
      wm.step = step;
      wm.dt = carry_;
    }
    const SolveReport rep = solver_.solve(b, x, tol, tol > 0.0 || resume ? slot : -1, resume);
    ev.reports[ev.solves < 2 ? ev.solves : 1] = rep;
    ++ev.solves;
    ev.iterations += rep.iterations;
    iterations_total_ += rep.iterations;
    ev.residual = std::max(ev.residual, rep.residual);
    if (!rep.converged) {
      std::ostringstream m;
      m.precision(3);
      m << "force balance did not converge: relative residual " << rep.residual << " > tol " << (tol > 0.0 ? tol : p_.solver.tol)
        << " after " << rep.iterations << " iterations";
      if (rep.indefinite) {
        m << " (the resistance matrix is not positive definite";
        if (lub_->params().order == Order::full)
          m << ": with order 'full' the pairwise sum of two-sphere corrections (pair_only) lowers the drag of "
               "spheres moving together, X_A^11 + X_A^12 < 0, and with several close neighbours the sum exceeds "
               "the Stokes drag; use order 'log' or a dilute suspension";
        m << ")";
      }
      x.clear();  // do not warm-start from a failed solve
      fail(step, m.str(), rep.residual, rep.worst_body, near);
    }
    return rep;
  }

  [[noreturn]] void fail(std::int64_t step, const std::string& what, double residual, std::size_t body,
                         const std::vector<NearPair>& near) const {
    // Worst pair: among the pairs of the worst body, the one with the smallest gap.
    long long wi = -1, wj = -1;
    double hmin = std::numeric_limits<double>::infinity();
    for (const NearPair& q : near) {
      if ((static_cast<std::size_t>(q.i) == body || static_cast<std::size_t>(q.j) == body) && q.h < hmin) {
        hmin = q.h;
        wi = q.i;
        wj = q.j;
      }
    }
    std::ostringstream m;
    m.precision(4);
    m << "step " << step << ": " << what << "; worst body " << body;
    if (wi >= 0) m << ", worst pair (" << wi << ", " << wj << ") with gap h = " << hmin;
    else m << " (no pairs)";
    throw ConvergenceError(m.str(), step, residual, wi, wj);
  }

  static void unpack(const std::vector<double>& v, std::vector<Vec3>& U, std::vector<Vec3>& w) {
    const std::size_t n = v.size() / 6;
    U.resize(n);
    w.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      U[i] = {v[6 * i], v[6 * i + 1], v[6 * i + 2]};
      w[i] = {v[6 * i + 3], v[6 * i + 4], v[6 * i + 5]};
    }
  }

  DynamicsParams p_;
  int threads_ = 1;
  std::vector<std::unique_ptr<Term>> terms_;  // terms.hpp, in registry order
  LubricationTerm* lub_ = nullptr;            // among terms_
  ContactTerm* contact_ = nullptr;            // among terms_: the active set of the passes
  int per_pass_ = 0;                          // terms that change over the passes
  Solver solver_;
  // A later pass of the contact set rebuilds only what the set changed: on a compact matrix, with the contact
  // term the only term that changes over the passes.
  bool incremental() const noexcept { return incremental_ && A_.compact() && per_pass_ == 1; }
  BlockMatrix A_, base_;  // base_: the terms assembled once per configuration, when the passes are not incremental()
  std::vector<double> b0_base_, b1_base_;  // the sources of the terms assembled once per configuration
  std::vector<double> b0_, b1_, rhs_, guess_, guess1_;
  // Stress control (solve_stress): σ1 of the last V1 = guess1_, the matrix it was solved on and its residual,
  // the predicted rate and the rate X̂ = guess_ was last solved at.  kRateShare: the share of the tolerance left to the rate's correction; kRateTolMax: V1's
  // loosest tolerance; kRateAim: V1's aim below what the correction needs.
  double s1_ = std::numeric_limits<double>::quiet_NaN(), rate_hat_ = std::numeric_limits<double>::quiet_NaN(),
         rate_solved_ = std::numeric_limits<double>::quiet_NaN(), v1_residual_ = 0.0;
  std::uint64_t v1_gen_ = ~std::uint64_t{0};
  std::vector<Vec3> stress_U_, stress_w_;
  static constexpr double kRateShare = 0.2, kRateTolMax = 1e-3, kRateAim = 0.8;
  // The warm starts' memory, per solution vector (guess_, guess1_): the solution of the step
  // before `step` (prev, at prev_step), and the step dt that led to `step`.
  struct Warm {
    std::vector<double> prev;
    std::int64_t step = -1, prev_step = -1;
    double dt = 0.0;
  };
  Warm warm_[2];
  double carry_ = 0.0;  // the step that led to the configuration being solved (evaluate's dt)
  LinearFlow unit_{};  // the imposed flow's shape, from the box (flow.hpp)
  std::vector<std::uint64_t> keys_;
  std::size_t bodies_ = 0;  // of the last evaluation (resolve_threads)
};

}  // namespace polylub::engine
