// polylub engine: a sheared suspension run, step by step.  Thin orchestration:
// the physics is in the term headers (drag, lubrication, contact_term), the
// balance in dynamics.hpp, the stepping rules in integrator.hpp.
//
// One step from the committed configuration n (positions x_n, velocities
// V_n solved there, contact histories H_n, pair kinematics K_n):
//   Euler:  x_{n+1} = x_n + dt v_n;   solve at x_{n+1} with H_n carried by K_n.
//   Heun:   x* = x_n + dt v_n;        solve at x* with H_n carried by K_n;
//           x_{n+1} = x_n + ½dt (v_n + v*); solve at x_{n+1} with H_n carried
//           by ½(K_n + K*).
// The solve at x_{n+1} gives V_{n+1}, H_{n+1}, K_{n+1} and the stress of the
// configuration n+1, recorded in the history.  Everything is serial or
// deterministic-parallel in a fixed pair order: a run is bit-identical for the
// same input, whatever the thread count.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/contact_term.hpp"
#include "engine/dynamics.hpp"
#include "engine/integrator.hpp"
#include "engine/neighbors.hpp"
#include "engine/options.hpp"
#include "engine/state.hpp"
#include "engine/stiffness.hpp"
#include "engine/stress.hpp"
#include "polylub/single.hpp"

namespace polylub::engine {

// One committed configuration.
struct StepRecord {
  std::int64_t step;
  double strain, time, rate, dt;  // dt: the step that led here (0 for the first record)
  StressParts stress;             // dimensional
  double residual;                // largest relative residual of the solves kept at this configuration
  int iterations;                 // solver iterations of the step (all its solves)
  std::size_t pairs;              // interacting pairs
  ContactStats contacts;
  double kn, kt;                  // contact stiffness in force at this configuration
  double unit;                    // γ̇_u: the stresses' unit is μγ̇_u (|rate|; an oscillation's fixed scale, flow.hpp)
  // The implicit contacts' cost and accuracy (docs/contact.md §5, "The step"): the repeated solves of the
  // configuration (its velocities called for a shorter step, or its set froze and halved the step; a landing
  // on the target strain adds one; under the predictor–corrector the repeats of the predictor that led here,
  // and this configuration's re-solves for a shorter step after the next predictor froze), whether a solve
  // that the step kept ended with a frozen set (the configuration's, or under the predictor–corrector the
  // predictor's), and the step factor the configuration's kept solve was made with.  `iterations` count all
  // these solves; the cold re-solve of a checkpoint (synchronize) is in no record.
  int resolves = 0;
  int frozen = 0;
  double step_factor = 1.0;
};
#define POLYLUB_RECORD_RESOLVES 1  // StepRecord has resolves, frozen, step_factor (benchmarks/ab/ab_step.cpp)
#define POLYLUB_PREDICTOR_REPEATS 1  // Simulation::predictor_repeats (benchmarks/ab/ab_step.cpp)

class Simulation {
 public:
  Simulation(State s, const SimulationParams& p)
      : p_(checked(p)),
        s_(std::move(s)),
        nl_(neighbor_params(p, s_)),
        fb_(p.dynamics, p.lubrication, p.contact, p.contact_solve),
        stiff_(p.stiffness, p.contact.kn, p.contact.kt, p.contact.kr),
        kn0_(p.contact.kn),
        gamma_n0_(p.contact.gamma_n) {
    if (p_.lubrication.form == Form::ball_melrose)
      for (double r : s_.a)
        if (r != s_.a[0]) throw std::invalid_argument("form: 'ball_melrose' is the equal-sphere form; the radii differ");
    a_min_ = *std::min_element(s_.a.begin(), s_.a.end());
    const double a_max = *std::max_element(s_.a.begin(), s_.a.end());
    const double c_max = nl_.cutoff(a_max, a_max);
    if (s_.box.min_length() < 2.0 * c_max)
      throw std::invalid_argument("box: the smallest edge " + std::to_string(s_.box.min_length()) +
                                  " is below 2 * 2 a_max (1 + h_max/2) = " + std::to_string(2.0 * c_max) +
                                  " (a sphere would interact with two images of another)");
    s_.shear_rate = p.dynamics.control == Control::rate ? p.dynamics.shear_rate : 0.0;
    fb_.set_bodies(s_.size());
  }

  const State& state() const noexcept { return s_; }
  const SimulationParams& params() const noexcept { return p_; }
  const std::vector<StepRecord>& history() const noexcept { return hist_; }
  const NeighborList& neighbors() const noexcept { return nl_; }
  const ForceBalance& balance() const noexcept { return fb_; }
  ForceBalance& balance() noexcept { return fb_; }
  int threads() const noexcept { return fb_.threads(); }
  void set_threads(int t) { fb_.set_threads(t); }

  // The solve at the current configuration (done on first use).
  const Evaluation& current() {
    if (!ready_) {
      evaluate_at(s_.box, s_.x, committed_, nullptr, 0.0, s_.step, s_.time);
      adopt(ev_, 0.0);
    }
    return ev_;
  }

  // The step the current solve was made for (the implicit contact springs
  // are taken over it; 0 with the explicit scheme).
  double next_dt() const noexcept { return dt_next_; }
  // The contact set's share of the step (before the last solve: for checkpoints).
  double step_factor() const noexcept { return factor_in_; }
  // The predictor–corrector's predictors solved again at a shorter step after their set froze (step), over the
  // simulation's life: a diagnostic of the tests and benchmarks.
  std::uint64_t predictor_repeats() const noexcept { return predictor_repeats_; }
  const StiffnessControl& stiffness() const noexcept { return stiff_; }

  void step() {
    current();
    const IntegratorParams& ip = p_.integrator;
    const bool implicit = fb_.contacts().implicit();
    double dt = implicit ? dt_next_ : pick_dt(vmax(ev_), ev_.rate);
    double left = -1.0;  // land exactly on the target time, or on the target strain of a steady rate
    if (target_time_) left = *target_time_ - s_.time;
    else if (target_ && ev_.rate != 0.0 && p_.dynamics.control == Control::rate && !osc_.active())
      left = (*target_ - s_.strain()) / ev_.rate;
    if (left > 0.0 && left < dt * (1.0 + 1e-9)) {
      if (implicit && left < dt * (1.0 - 1e-9))  // the springs must be taken over the shorter step
        resolve_current(left);
      dt = left;
    }
    const double g0 = s_.strain();
    double r0 = ev_.rate, t1 = s_.time + dt;
    // the box's strain after the step at the mean rate r: the trapezoid rule, or the oscillation's exact γ(t)
    const bool exact = osc_.active() && p_.dynamics.control == Control::rate;
    auto strain_after = [&](double r) { return exact ? osc_.strain_at(t1) : g0 + r * dt; };
    apply_stiffness();
    const HistoryList base = committed_;
    const bool led_frozen = pred_frozen_;  // of the predictor that led to the current configuration
    pred_frozen_ = false;
    if (ip.scheme == Scheme::euler) {
      euler_move(s_.x, ev_.U, s_.box.flow(r0), dt, xn_);
      const KinematicsList kin = ev_.kin;
      const std::vector<Vec3> wn = ev_.w;
      LeesEdwardsBox box = s_.box;
      box.set_strain(strain_after(r0));
      evaluate_at(box, xn_, base, &kin, dt, s_.step + 1, t1);
      commit(box, xn_, r0, r0, wn, wn, dt);
    } else {
      std::vector<Vec3> Un, wn;
      KinematicsList kn;
      LeesEdwardsBox box = s_.box;
      int iters = 0, retries = 0;  // the predictor's solves, those thrown away included
      for (;; ++retries) {
        Un = ev_.U;
        wn = ev_.w;
        kn = ev_.kin;
        euler_move(s_.x, Un, s_.box.flow(r0), dt, xs_);
        box = s_.box;
        box.set_strain(strain_after(r0));
        apply_flow(t1);
        fb_.evaluate(box, xs_, s_.a, nl_, base, &kn, dt, s_.step + 1, ev_, implicit ? dt : 0.0);
        iters += ev_.iterations;
        pred_frozen_ = implicit && frozen(ev_);
        // A predictor whose set froze halves the step factor, as the configuration's own solve does
        // (evaluate_at), and the step is taken again, shorter by the factor's ratio: the current
        // configuration is solved again for it (its springs are taken over the step, at the stiffness in
        // force for the step: apply_stiffness above), then the predictor.
        if (!pred_frozen_ || ip.dt > 0.0 || retries == kPredictorRetries || set_factor_ <= kMinFactor) break;
        const double f = halved_factor();
        dt *= f / set_factor_;
        set_factor_ = factor_in_ = f;
        t1 = s_.time + dt;
        apply_flow(s_.time);
        pred_frozen_ = led_frozen;  // the current configuration's record keeps its own predictor's flag
        resolve_current(dt);
        ++predictor_repeats_;
        dt_guess_ = factor_dt(ev_);  // the corrector's first solve
        r0 = ev_.rate;
      }
      const double rs = ev_.rate;
      double res = ev_.residual;
      const KinematicsList kavg = ContactTerm::average(kn, ev_.kin);
      heun_move(s_.x, Un, s_.box.flow(r0), xs_, ev_.U, s_.box.flow(rs), dt, xn_);
      const std::vector<Vec3> ws = ev_.w;
      box.set_strain(strain_after(0.5 * (r0 + rs)));
      evaluate_at(box, xn_, base, &kavg, dt, s_.step + 1, t1);
      ev_.iterations += iters;
      resolves_ += retries;
      ev_.residual = std::max(ev_.residual, res);
      // angles with the mean lab-frame spin of the two stages
      commit(box, xn_, r0, rs, wn, ws, dt);
    }
  }

  // Steps until the strain reaches `strain` (rate control: exactly), or
  // max_steps steps (< 0: no limit).  Returns the steps taken.
  std::int64_t run_to(double strain, std::int64_t max_steps = -1) {
    if (osc_.active())  // the strain stays within γ_c ± γ0: a target outside would never come
      throw std::invalid_argument("run_to: the flow oscillates; advance it with run_until(time)");
    current();
    std::int64_t k = 0;
    target_ = &strain;
    const double sign = ev_.rate >= 0.0 ? 1.0 : -1.0;
    try {
      while ((max_steps < 0 || k < max_steps) && sign * (strain - s_.strain()) > 1e-12 * std::max(1.0, std::fabs(strain))) {
        step();
        ++k;
      }
    } catch (...) {
      target_ = nullptr;
      throw;
    }
    target_ = nullptr;
    return k;
  }

  // Steps until the accumulated strain ∫|dγ| since the call reaches `amount`, or max_steps steps (< 0: no
  // limit); returns the accumulated strain.  Rate control: exactly (the rate keeps its sign; run_to lands on
  // the strain).  Stress control: the first step at or past it; the strain may go back on the way, as after
  // a step down in stress, when the contacts' stored elastic stress recoils against the flow.
  double run_accumulated(double amount, std::int64_t max_steps = -1) {
    current();
    const double g0 = s_.strain();
    if (p_.dynamics.control == Control::rate && !osc_.active()) {
      run_to(g0 + (ev_.rate >= 0.0 ? amount : -amount), max_steps);
      return std::fabs(s_.strain() - g0);
    }
    double acc = 0.0;
    for (std::int64_t k = 0; acc < amount * (1.0 - 1e-12) && (max_steps < 0 || k < max_steps); ++k) {
      const double g = s_.strain();
      step();
      acc += std::fabs(s_.strain() - g);
    }
    return acc;
  }

  // Steps until the time reaches `time` exactly (the last step shortened to land on it), or max_steps steps
  // (< 0: no limit); returns the accumulated strain ∫|dγ| of the steps (oscillations: whole cycles).
  double run_until(double time, std::int64_t max_steps = -1) {
    current();
    double acc = 0.0;
    target_time_ = &time;
    try {
      for (std::int64_t k = 0; (max_steps < 0 || k < max_steps) &&
                               time - s_.time > 1e-12 * std::max(1.0, std::fabs(time)); ++k) {
        const double g = s_.strain();
        step();
        acc += std::fabs(s_.strain() - g);
      }
    } catch (...) {
      target_time_ = nullptr;
      throw;
    }
    target_time_ = nullptr;
    return acc;
  }

  // Per-particle stresslets (dimensional, not divided by V) at the current
  // solved velocities: each pair's lubrication stresslet S1 + S2 and its
  // contact and repulsion virials −sym(d ⊗ F2) shared equally between its two
  // spheres, and the one-body Einstein stresslet (20/3)πμa³E∞ when included:
  // the stress parts of the registered terms by body (term.hpp), by name and
  // in registry order.  A part without a per-body form (the solvent's) is
  // empty.  Σ over the parts and bodies / V + 2μE∞ is the bulk stress σ of
  // stress.hpp.
  struct BodyStressPart {
    const char* name;
    std::vector<Sym3> per_body;
  };
  using ParticleStress = std::vector<BodyStressPart>;
  ParticleStress particle_stress() {
    current();
    const PartTable& pt = part_table();
    ParticleStress ps(pt.stress.size());
    const TermSolution sol = solution();
    const auto& terms = fb_.terms();
    for (std::size_t k = 0; k < terms.size(); ++k) {
      std::vector<std::vector<Sym3>> out(term_registry()[k].stress_count);
      terms[k]->particle_stress(sol, out.data());
      for (std::size_t q = 0; q < out.size(); ++q) {
        const std::size_t o = pt.stress_offset[k] + q;
        ps[o] = {pt.stress[o].name, std::move(out[q])};
      }
    }
    return ps;
  }

  // Checkpoint support (docs/engine.md §9).  synchronize() makes the run's
  // future depend only on what a checkpoint stores (positions, angles, box
  // strain, time, step and the committed contact histories): it forgets the
  // solver's warm starts, rebuilds the neighbour list and re-solves the
  // current configuration from a cold start, without adding a history record.
  // A run restored from the checkpoint (restore() on a fresh Simulation built
  // from the stored positions and strain) then takes bit-identical steps.
  void synchronize() {
    current();
    fb_.reset_guess();
    nl_ = NeighborList(nl_.params());
    dt_guess_ = dt_next_;
    evaluate_at(s_.box, s_.x, committed_, nullptr, 0.0, s_.step, s_.time);
    s_.U = ev_.U;
    s_.w = ev_.w;
    s_.shear_rate = ev_.rate;
    committed_ = fb_.contacts().histories();
  }
  const HistoryList& committed_histories() const noexcept { return committed_; }

  // Changes the imposed flow between steps (rheometer protocols: reversal, rate and stress steps, ramps;
  // python/polylub/protocol.py): the control, the rate (rate control) or the target shear stress (stress
  // control, dimensional).  The configuration is re-solved at once from a cold start with a fresh neighbour
  // list, as synchronize() does, and recorded: a second record of this step, at the new flow.
  void set_flow(Control control, double rate, double stress) {
    osc_ = Oscillation{};
    DynamicsParams d = p_.dynamics;
    d.control = control;
    d.shear_rate = rate;
    d.stress = stress;
    d.validate();
    p_.dynamics = d;
    fb_.params().control = control;
    fb_.params().shear_rate = rate;
    fb_.params().stress = stress;
    resolve_cold();
  }
  // An oscillatory flow from now on (flow.hpp): strain (rate control) or stress; with `resolve`, re-solved
  // and recorded as set_flow does; without, only set (a run restored from a checkpoint, before restore()).
  void set_oscillation(Control control, const Oscillation& o, bool resolve) {
    o.validate();
    osc_ = o;
    p_.dynamics.control = control;
    fb_.params().control = control;
    if (resolve) resolve_cold();
    else apply_flow(s_.time);
  }
  const Oscillation& oscillation() const noexcept { return osc_; }
  // γ̇_u of a configuration solved at `rate`: μγ̇_u is the unit of its recorded stresses (StepRecord::unit).
  double rate_unit(double rate) const noexcept {
    if (!osc_.active()) return std::fabs(rate);
    return p_.dynamics.control == Control::rate ? osc_.amplitude * osc_.omega : osc_.amplitude / p_.lubrication.mu;
  }
  // Sets the clock, the angles and the contact histories of a configuration
  // read from a checkpoint; the solve and its history record follow on first use.
  // dt_next, the stiffness in force (kn, kt, kr) and the controller's state:
  // those of the checkpointed run (dt_next <= 0, null: none stored).
  void restore(double time, std::int64_t step, const std::vector<Vec3>& angles, HistoryList histories,
               double dt_next = 0.0, const StiffnessState* stiffness = nullptr, const double* in_force = nullptr,
               double step_factor = 1.0) {
    if (!(step_factor >= kMinFactor && step_factor <= 1.0))
      throw std::invalid_argument("step_factor: must be in [1/64, 1]");
    if (angles.size() != s_.size()) throw std::invalid_argument("angles: expected one per sphere");
    if (!std::isfinite(time)) throw std::invalid_argument("time: must be finite");
    for (std::size_t k = 0; k < histories.size(); ++k) {
      const std::uint64_t i = histories[k].key >> 32, j = histories[k].key & 0xffffffffu;
      if (i >= s_.size() || j >= s_.size() || (k > 0 && histories[k].key <= histories[k - 1].key))
        throw std::invalid_argument("histories: pair keys must be valid and strictly increasing");
    }
    if (stiffness) stiff_.set_state(*stiffness);
    if (in_force) {
      if (!(in_force[0] > 0.0) || !(in_force[1] >= 0.0) || !(in_force[2] >= 0.0))
        throw std::invalid_argument("stiffness: kn must be > 0, kt and kr >= 0");
      set_stiffness(in_force[0], in_force[1], in_force[2]);
    }
    dt_guess_ = dt_next > 0.0 ? dt_next : 0.0;
    set_factor_ = factor_in_ = step_factor;
    s_.time = time;
    s_.step = step;
    s_.angle = angles;
    committed_ = std::move(histories);
    fb_.reset_guess();
    nl_ = NeighborList(nl_.params());
    ready_ = false;
    hist_.clear();
  }
  // Drops the recorded history (a long run's driver writes it out as it goes).
  void clear_history() noexcept { hist_.clear(); }

  // Relative force/torque balance residual of the current configuration.
  double balance_residual() {
    current();
    return fb_.balance_residual(ev_);
  }

  // Forces and torques on every body at the current solved velocities, by
  // force part of the registered terms (terms.hpp; today drag, lubrication,
  // contact with its dashpots, repulsion).  Their sum vanishes to the solver
  // tolerance.
  struct ForcePart {
    const char* name;
    std::vector<Vec3> F, T;
  };
  std::vector<ForcePart> forces() {
    current();
    const PartTable& pt = part_table();
    std::vector<ForcePart> out(pt.force.size());
    const TermSolution sol = solution();
    const auto& terms = fb_.terms();
    for (std::size_t k = 0; k < terms.size(); ++k) {
      const std::size_t m = term_registry()[k].force_count, o = pt.force_offset[k];
      std::vector<std::vector<Vec3>> F(m), T(m);
      terms[k]->forces(sol, F.data(), T.data());
      for (std::size_t q = 0; q < m; ++q) out[o + q] = {pt.force[o + q], std::move(F[q]), std::move(T[q])};
    }
    return out;
  }

  // Lubrication forces for prescribed fluctuation velocities at rate γ̇ at the
  // current configuration (the rigid-body and Lees–Edwards checks).
  void lubrication_forces(const std::vector<Vec3>& U, const std::vector<Vec3>& w, double rate, std::vector<Vec3>& F,
                          std::vector<Vec3>& T) {
    current();
    if (U.size() != s_.size() || w.size() != s_.size())
      throw std::invalid_argument("velocities: expected one per sphere");
    fb_.lubrication().forces(ev_.near, U, w, rate, F, T);
  }

 private:
  // The current solution, as the terms read it (term.hpp).
  TermSolution solution() const {
    return {ev_.near, s_.a.data(), ev_.U, ev_.w, ev_.rate, true, s_.box.volume(), fb_.threads()};
  }

  // The options within their bounds (options.hpp, the bounds' one home).
  static const SimulationParams& checked(const SimulationParams& p) {
    check_options(p);
    if ((p.contact.mean_radius_springs || p.contact.lubrication_dashpot) &&
        p.contact_solve.scheme != ContactScheme::explicit_springs)
      throw std::invalid_argument(std::string(p.contact.lubrication_dashpot ? "lubrication_dashpot" : "mean_radius_springs") +
                                  ": LF_DEM's contact model needs contact_scheme = 'explicit'");
    return p;
  }
  static NeighborParams neighbor_params(const SimulationParams& p, const State& s) {
    if (s.a.empty()) throw std::invalid_argument("radii: need at least one sphere");
    p.lubrication.validate();
    const double amin = *std::min_element(s.a.begin(), s.a.end());
    NeighborParams n;
    n.h_max = p.lubrication.h_max;
    n.skin = p.skin * amin;
    return n;
  }

  StepRecord record(const Evaluation& ev, double dt) const {
    const contact::ContactParams& c = fb_.contacts().params();
    return {s_.step, s_.strain(), s_.time, ev.rate, dt, ev.stress, ev.residual, ev.iterations,
            ev.near.size(), ev.contacts, c.kn, c.kt, rate_unit(ev.rate), resolves_, frozen_ || pred_frozen_,
            factor_in_};
  }
  // The re-solve of set_flow / set_oscillation: cold, with a fresh neighbour list, recorded.
  void resolve_cold() {
    fb_.reset_guess();
    nl_ = NeighborList(nl_.params());
    dt_guess_ = dt_next_;
    evaluate_at(s_.box, s_.x, committed_, nullptr, 0.0, s_.step, s_.time);
    adopt(ev_, 0.0);
  }
  // The oscillation's rate or target stress at time t into the balance (no oscillation: nothing).
  void apply_flow(double t) {
    if (!osc_.active()) return;
    if (p_.dynamics.control == Control::rate) fb_.params().shear_rate = p_.dynamics.shear_rate = osc_.rate_at(t);
    else fb_.params().stress = p_.dynamics.stress = osc_.stress_at(t);
  }
  // The adaptive step (integrator.hpp), within an oscillation's cap.
  double pick_dt(double vmax, double rate) const {
    const double dt = choose_dt(p_.integrator, vmax, rate, length());
    return osc_.active() ? std::min(dt, osc_.max_dt) : dt;
  }
  void adopt(const Evaluation& ev, double dt) {
    ready_ = true;
    s_.U = ev.U;
    s_.w = ev.w;
    s_.shear_rate = ev.rate;
    committed_ = fb_.contacts().histories();
    hist_.push_back(record(ev, dt));
    hist_.back().iterations += carried_iterations_;
    hist_.back().resolves += carried_resolves_;
    carried_iterations_ = carried_resolves_ = 0;
  }

  // Solves the current configuration again for a shorter step dt (a landing on the target strain, or a
  // predictor whose set froze): its springs are taken over the step.  Its record (if still held) becomes this
  // solve's, with the iterations and repeats of the solves before added; a record already handed out
  // (clear_history) leaves them to the step's own record, so that every solve is counted once.
  void resolve_current(double dt) {
    fb_.evaluate(s_.box, s_.x, s_.a, nl_, committed_, nullptr, 0.0, s_.step, ev_, dt, true);
    frozen_ = frozen(ev_);
    dt_next_ = dt;
    if (!hist_.empty() && hist_.back().step == s_.step) {
      StepRecord& h = hist_.back();
      const int iterations = h.iterations + ev_.iterations, resolves = h.resolves + 1;
      h = record(ev_, h.dt);
      h.iterations = iterations;
      h.resolves = resolves;
    } else {
      carried_iterations_ += ev_.iterations;
      ++carried_resolves_;
    }
  }

  double length() const noexcept { return p_.integrator.step_length * a_min_; }
  double vmax(const Evaluation& ev) const { return std::max(max_speed(ev.U), fb_.contacts().max_slip(ev.kin)); }

  // Solves the configuration; under the implicit scheme with a step dt_next_
  // consistent with the solved velocities: starting from dt_guess_, the solve
  // is repeated with the step they call for while that is shorter than the
  // one solved for by more than kSlack (a step then moves a sphere by at most
  // kSlack·max_displacement·step_length·a_min).
  void evaluate_at(const LeesEdwardsBox& box, const std::vector<Vec3>& x, const HistoryList& base,
                   const KinematicsList* kin, double dt_carry, std::int64_t stepno, double time) {
    apply_flow(time);
    resolves_ = 0;
    frozen_ = false;
    if (!fb_.contacts().implicit()) {
      fb_.evaluate(box, x, s_.a, nl_, base, kin, dt_carry, stepno, ev_);
      dt_next_ = 0.0;
      return;
    }
    const IntegratorParams& ip = p_.integrator;
    const double rate = p_.dynamics.control == Control::rate ? p_.dynamics.shear_rate : s_.shear_rate;
    double dt = dt_guess_ > 0.0 ? dt_guess_ : set_factor_ * pick_dt(0.0, rate);
    const int frozen_at = fb_.contacts().solve_params().frozen_from();
    int iters = 0;  // the CG iterations of all the configuration's solves
    for (int t = 0;; ++t) {
      factor_in_ = set_factor_;
      fb_.evaluate(box, x, s_.a, nl_, base, kin, dt_carry, stepno, ev_, dt, t > 0);
      iters += ev_.iterations;
      // a set that had to be frozen halves the step (and the solve is repeated
      // at it), one that held within a quarter of max_passes lets it grow back
      if (ip.dt <= 0.0) {
        if (frozen(ev_)) set_factor_ = halved_factor();
        else if (ev_.contacts.passes <= frozen_at / 2) set_factor_ = std::min(1.0, kGrow * set_factor_);
      }
      const double want = factor_dt(ev_);
      if (ip.dt > 0.0 || want * kSlack >= dt || t == 4) break;
      dt = want;
      ++resolves_;
    }
    ev_.iterations = iters;
    frozen_ = frozen(ev_);
    dt_next_ = dt;
    dt_guess_ = factor_dt(ev_);  // for the next configuration
  }
  // The step factor after a frozen set, and the step that the factor and a solve's velocities allow.
  double halved_factor() const noexcept { return std::max(kMinFactor, 0.5 * set_factor_); }
  double factor_dt(const Evaluation& ev) const { return set_factor_ * pick_dt(vmax(ev), ev.rate); }
  // The solve ended with a frozen contact set (it took frozen_from() solves or more).
  bool frozen(const Evaluation& ev) const noexcept {
    return ev.contacts.passes >= fb_.contacts().solve_params().frozen_from();
  }
  static constexpr double kSlack = 1.5;
  static constexpr double kMinFactor = 1.0 / 64, kGrow = 1.2;
  static constexpr int kPredictorRetries = 4;  // as many as a configuration's own repeats (evaluate_at)

  // The overlap control (stiffness.hpp) observes a committed step of strain
  // dgamma; its stiffness takes force at the next step (apply_stiffness), so
  // that the current solve stays the one made with the stiffness in force.
  void adjust_stiffness(double dgamma) {
    if (!stiff_.active()) return;
    if (p_.stiffness.law == StiffnessLaw::overlap) {
      stiff_.observe(dgamma, ev_.contacts.max_overlap_a);
      return;
    }
    double d2 = 0.0;  // LF_DEM's D, the largest tangential stretch, when an adjustment is due
    if (stiff_.due(dgamma))
      for (const HistoryEntry& e : committed_) d2 = std::max(d2, dot(e.hist.xi_t, e.hist.xi_t));
    stiff_.observe(dgamma, ev_.contacts.max_overlap, std::sqrt(d2));
  }
  // The controller's stiffness into force.  Law overlap: the committed
  // stretches are rescaled with kt, kr so that the spring forces stay
  // continuous; law lfdem: they are kept (LF_DEM's springs jump with kn, kt).
  void apply_stiffness() {
    if (!stiff_.active()) return;
    const StiffnessState& st = stiff_.state();
    const contact::ContactParams& c = fb_.contacts().params();
    if (st.kn == c.kn && st.kt == c.kt && st.kr == c.kr) return;
    const double f = st.kn / c.kn;
    set_stiffness(st.kn, st.kt, st.kr);
    if (p_.stiffness.law == StiffnessLaw::lfdem) return;
    for (HistoryEntry& e : committed_) {
      e.hist.xi_t = (1.0 / f) * e.hist.xi_t;
      e.hist.xi_r = (1.0 / f) * e.hist.xi_r;
    }
  }
  // Law lfdem: the normal dashpot keeps its ratio to kn (a fixed relaxation
  // time, stiffness.hpp), from the values the run started with.
  void set_stiffness(double kn, double kt, double kr) {
    contact::ContactParams& c = fb_.contacts().params();
    c.kn = kn;
    c.kt = kt;
    c.kr = kr;
    if (p_.stiffness.law == StiffnessLaw::lfdem && stiff_.active()) c.gamma_n = gamma_n0_ * (kn / kn0_);
    p_.contact.kn = kn;
    p_.contact.kt = kt;
    p_.contact.kr = kr;
    p_.contact.gamma_n = c.gamma_n;
  }

  // Commits positions y (unwrapped) at the box's strain after a step dt.
  void commit(const LeesEdwardsBox& box, std::vector<Vec3>& y, double r0, double r1, const std::vector<Vec3>& w0,
              const std::vector<Vec3>& w1, double dt) {
    const LinearFlow f0 = s_.box.flow(r0), f1 = s_.box.flow(r1);
    const double dgamma = osc_.active() ? std::fabs(box.strain() - s_.box.strain()) : 0.5 * std::fabs(r0 + r1) * dt;
    for (std::size_t i = 0; i < s_.size(); ++i)
      s_.angle[i] += (0.5 * dt) * (w0[i] + f0.omega() + w1[i] + f1.omega());
    s_.box = box;
    for (Vec3& p : y) s_.box.wrap(p);
    s_.x.swap(y);
    s_.time += dt;
    ++s_.step;
    adopt(ev_, dt);
    adjust_stiffness(dgamma);
  }

  SimulationParams p_;
  State s_;
  NeighborList nl_;
  ForceBalance fb_;
  double a_min_ = 1.0;
  bool ready_ = false;
  Evaluation ev_;
  HistoryList committed_;
  std::vector<StepRecord> hist_;
  StiffnessControl stiff_;
  double kn0_, gamma_n0_;  // the stiffness and normal dashpot the run started with
  double dt_next_ = 0.0, dt_guess_ = 0.0;
  // The share of the displacement-limited step that the contact set's
  // convergence allows (implicit scheme), and its value before the last solve
  // (what a checkpoint stores, so that the restored first solve updates it alike).
  double set_factor_ = 1.0, factor_in_ = 1.0;
  // Of the last configuration solved (StepRecord): its repeated solves, whether its kept solve ended frozen, and
  // whether the predictor of the step that led to it did (predictor–corrector; kept by the re-solves of the
  // same configuration: synchronize, set_flow, a landing).
  int resolves_ = 0;
  bool frozen_ = false, pred_frozen_ = false;
  // A re-solve of a configuration whose record was handed out (resolve_current): counted in the next record.
  int carried_iterations_ = 0, carried_resolves_ = 0;
  std::uint64_t predictor_repeats_ = 0;  // the predictors solved again after a freeze (predictor_repeats)
  std::vector<Vec3> xs_, xn_;
  const double* target_ = nullptr;
  const double* target_time_ = nullptr;
  Oscillation osc_;  // none unless set_oscillation
};

}  // namespace polylub::engine
