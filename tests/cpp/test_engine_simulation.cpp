// The engine end to end (src/engine/simulation.hpp): balance at every step,
// bit-identical reruns, run_to landing on the strain, stress control.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/packing.hpp"
#include "engine/simulation.hpp"

using namespace polylub;
using namespace polylub::engine;

namespace {
State packed(std::size_t n, double phi, std::uint64_t seed, double swell = 1.002) {
  PackingResult p = random_bidisperse_packing(n, phi, 1.4, 0.5, seed);
  for (double& a : p.radii) a *= swell;  // a few contacts from the start
  return make_state(p.positions, p.radii, Vec3{p.box[0], p.box[1], p.box[2]});
}
SimulationParams frictional() {
  SimulationParams p;
  p.contact.kn = 1e4;
  p.contact.kt = 5e3;
  p.contact.mu_s = 0.5;
  p.contact.gamma_n = 10.0;
  p.dynamics.threads = 1;
  p.dynamics.solver.tol = 1e-10;  // the balance is checked to 1e-8
  return p;
}
// Default contacts (implicit) with fixed springs kn, kt = kn/2 and mu_s = 1, one thread.
SimulationParams fixed_springs(double kn) {
  SimulationParams p;
  p.contact.kn = kn;
  p.contact.kt = kn / 2;
  p.contact.mu_s = 1.0;
  p.dynamics.threads = 1;
  return p;
}
}  // namespace

TEST(EngineSimulation, BalanceAtEveryStepAndRunToLandsOnTheStrain) {
  for (Scheme sc : {Scheme::euler, Scheme::predictor_corrector}) {
    SimulationParams p = frictional();
    p.integrator.scheme = sc;
    Simulation sim(packed(60, 0.5, 1), p);
    sim.run_to(0.01);
    EXPECT_DOUBLE_EQ(sim.state().strain(), 0.01);
    for (const StepRecord& r : sim.history()) EXPECT_LE(r.residual, 1e-10);
    EXPECT_GT(sim.history().back().contacts.contacts, 0u);
    EXPECT_LE(sim.balance_residual(), 1e-10);
    for (const Vec3& x : sim.state().x) {  // wrapped into the box
      EXPECT_GE(x.y, 0.0);
      EXPECT_LT(x.y, sim.state().box.lengths().y);
    }
  }
}

TEST(EngineSimulation, RerunsAreBitIdentical) {
  std::vector<std::vector<Vec3>> xs;
  for (int rep = 0; rep < 2; ++rep) {
    Simulation sim(packed(60, 0.5, 2), frictional());
    for (int k = 0; k < 10; ++k) sim.step();
    xs.push_back(sim.state().x);
  }
  for (std::size_t i = 0; i < xs[0].size(); ++i) {
    EXPECT_EQ(xs[0][i].x, xs[1][i].x);
    EXPECT_EQ(xs[0][i].y, xs[1][i].y);
    EXPECT_EQ(xs[0][i].z, xs[1][i].z);
  }
}

// Every parallel loop of a step (par_threshold() = 0: the neighbour filter's
// chunks, the kinematics, the sweeps' colours, the reductions) gives the
// trajectory and the stresses of one thread, bit for bit.
TEST(EngineSimulation, TwoThreadsWithEveryLoopParallelAreBitIdentical) {
  const std::size_t saved = par_threshold();
  std::vector<std::vector<Vec3>> xs;
  std::vector<double> sxy;
  for (int threads : {1, 2}) {
    par_threshold() = threads == 2 ? 0 : saved;
    SimulationParams p = fixed_springs(1e6);
    p.dynamics.threads = threads;
    Simulation sim(packed(150, 0.52, 3), p);
    for (int k = 0; k < 3; ++k) sim.step();
    xs.push_back(sim.state().x);
    sxy.push_back(sim.history().back().stress.total().xy);
    EXPECT_GT(sim.history().back().contacts.contacts, 0u);
  }
  par_threshold() = saved;
  EXPECT_EQ(sxy[0], sxy[1]);
  for (std::size_t i = 0; i < xs[0].size(); ++i) {
    EXPECT_EQ(xs[0][i].x, xs[1][i].x);
    EXPECT_EQ(xs[0][i].y, xs[1][i].y);
    EXPECT_EQ(xs[0][i].z, xs[1][i].z);
  }
}

TEST(EngineSimulation, StressControlInvertsRateControl) {
  // Explicit springs: the stress of an implicit step depends on its dt and on
  // the active set's tolerance (the implicit case is in test_contact_implicit).
  SimulationParams p = frictional();
  p.contact_solve.scheme = ContactScheme::explicit_springs;
  p.dynamics.shear_rate = 1.7;
  Simulation rate(packed(60, 0.5, 3), p);
  const double sxy = rate.current().stress.total().xy;
  p.dynamics.control = Control::stress;
  p.dynamics.stress = sxy;
  Simulation stress(packed(60, 0.5, 3), p);
  EXPECT_NEAR(stress.current().rate, 1.7, 1e-8 * 1.7);
  EXPECT_NEAR(stress.current().stress.total().xy, sxy, 1e-9 * std::fabs(sxy));
}

TEST(EngineSimulation, SetFlowReversesAndSwitchesControlAndRunAccumulatedLands) {
  // protocols (python/polylub/protocol.py): a reversal lands exactly on the accumulated strain and the strain
  // comes back; a switch to stress control solves for the rate whose stress is the target
  SimulationParams p = frictional();
  p.contact_solve.scheme = ContactScheme::explicit_springs;
  Simulation sim(packed(60, 0.5, 5), p);
  EXPECT_DOUBLE_EQ(sim.run_accumulated(0.01), 0.01);
  const std::size_t records = sim.history().size();
  sim.set_flow(Control::rate, -1.0, 0.0);
  EXPECT_EQ(sim.history().size(), records + 1);  // the re-solve at the new flow is recorded
  EXPECT_EQ(sim.history().back().step, sim.history()[records - 1].step);
  EXPECT_DOUBLE_EQ(sim.current().rate, -1.0);
  EXPECT_NEAR(sim.run_accumulated(0.004), 0.004, 1e-15);
  EXPECT_NEAR(sim.state().strain(), 0.006, 1e-15);
  const double sxy = sim.current().stress.total().xy;  // < 0: the reversed flow
  EXPECT_LT(sxy, 0.0);
  sim.set_flow(Control::stress, 1.0, sxy);
  EXPECT_NEAR(sim.current().rate, -1.0, 1e-8);  // the same configuration, the stress of rate −1
  EXPECT_GE(sim.run_accumulated(0.002), 0.002);
  EXPECT_THROW(sim.set_flow(Control::rate, 0.0, 0.0), std::invalid_argument);
}

TEST(EngineSimulation, OscillationFollowsItsStrainAndLandsOnItsPeriods) {
  SimulationParams p = frictional();
  Simulation sim(packed(60, 0.5, 5), p);
  sim.current();
  const double g0 = sim.state().strain(), t0 = sim.state().time, w = 2.0, amp = 0.01;
  const double T = 2.0 * 3.14159265358979323846 / w;
  sim.set_oscillation(Control::rate, Oscillation{amp, w, t0, g0, T / 40}, true);
  EXPECT_DOUBLE_EQ(sim.current().rate, amp * w);  // cos 0
  const std::size_t first = sim.history().size();
  const double acc = sim.run_until(t0 + T);
  EXPECT_NEAR(sim.state().time, t0 + T, 1e-12);
  EXPECT_NEAR(acc, 4.0 * amp, 4.0 * amp * 0.01);
  const auto& h = sim.history();
  EXPECT_GE(h.size() - first, 40u);
  for (std::size_t k = first; k < h.size(); ++k) {
    EXPECT_NEAR(h[k].strain, g0 + amp * std::sin(w * (h[k].time - t0)), 1e-14);
    EXPECT_DOUBLE_EQ(h[k].unit, amp * w);
    EXPECT_LE(h[k].dt, T / 40 * (1.0 + 1e-12));
  }
  EXPECT_THROW(sim.set_oscillation(Control::rate, Oscillation{amp, 0.0, t0, g0, T / 40}, true), std::invalid_argument);
  EXPECT_THROW(sim.set_oscillation(Control::rate, Oscillation{amp, w, t0, g0, 0.0}, true), std::invalid_argument);
  sim.set_flow(Control::rate, 1.0, 0.0);  // a steady flow again: no oscillation
  EXPECT_FALSE(sim.oscillation().active());
  EXPECT_DOUBLE_EQ(sim.history().back().unit, 1.0);
}

TEST(EngineSimulation, BadParametersThrowNamingThem) {
  SimulationParams p = frictional();
  p.lubrication.h_min = 0.0;
  EXPECT_THROW({ Simulation s(packed(40, 0.3, 0), p); }, std::invalid_argument);
  p = frictional();
  p.contact.kn = -1.0;
  try {
    Simulation s(packed(40, 0.3, 0), p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("kn", 0), 0u) << e.what();
  }
}

TEST(EngineOptions, DefaultsLieWithinTheirBoundsAndBadValuesNameTheOption) {
  const SimulationParams d;
  EXPECT_NO_THROW(check_options(d));
  // one bad value per bounded option: just outside its bound, and NaN
  for (const EngineOption& o : engine_options()) {
    if (o.kind != EngineOption::Kind::number && o.kind != EngineOption::Kind::integer) continue;
    std::vector<double> bad{std::nan("")};
    if (std::isfinite(o.bound.lo)) bad.push_back(o.bound.lo_open ? o.bound.lo : o.bound.lo - 1.0);
    if (std::isfinite(o.bound.hi)) bad.push_back(o.bound.hi_open ? o.bound.hi : o.bound.hi + 1.0);
    for (double v : bad) {
      if (o.kind == EngineOption::Kind::integer && std::isnan(v)) continue;  // an int holds no NaN
      SimulationParams p;
      o.set(p, v);
      try {
        check_options(p);
        FAIL() << o.name << " = " << v;
      } catch (const std::invalid_argument& e) {
        EXPECT_EQ(std::string(e.what()).rfind(std::string(o.name) + ": must be", 0), 0u) << e.what();
      }
    }
  }
  SimulationParams p;
  p.dynamics.solver.tol = 1.0;
  try {
    check_options(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "tol: must be < 1, got 1");
  }
}

// The critical load's relay (contact_term.hpp, update_states): near shear thickening, closed contacts whose
// load straddles F_CL switch their friction on and off at every pass of the set.  Such a contact is held
// frictionless from its second switch, so the set holds without the freeze and the step factor stays whole;
// before, most configurations of this system ended frozen and the step shrank towards 1/64.
TEST(EngineSimulation, CriticalLoadRelayDoesNotFreezeTheSet) {
  SimulationParams p = fixed_springs(3e4);
  p.contact.F_CL = 1.0;
  p.contact.F_R = 0.5;
  p.contact.lambda_R = 0.05;
  p.dynamics.control = Control::stress;
  p.dynamics.stress = 0.1;
  Simulation sim(packed(100, 0.54, 4, 1.0), p);
  sim.run_to(0.1);
  const int frozen_at = p.contact_solve.frozen_from();
  std::size_t frozen = 0, frictional = 0;
  for (const StepRecord& r : sim.history()) {
    frozen += r.contacts.passes >= frozen_at;
    frictional += r.contacts.frictional;
  }
  const std::size_t steps = sim.history().size();
  EXPECT_GT(frictional, 0u);  // the critical load is crossed: some contacts carry friction
  EXPECT_LE(frozen, steps / 50) << frozen << " of " << steps << " configurations ended frozen";
  EXPECT_DOUBLE_EQ(sim.step_factor(), 1.0);
  EXPECT_LE(sim.balance_residual(), 1e-5);
}

// A contact that slid in the last solve starts the next configuration's set at
// the end of the step of its last kinematics (contact::initial_state: the load
// at the last normal velocity, C1, and the tangent about the last slip, C6), not
// at its stretch's load without a tangent: rigid frictional contacts (kn = 1e8,
// N = 100, phi = 0.54, mu_s = 1) need fewer passes per configuration (3.0
// against 5.1 over strain 0.12-0.16; docs/benchmarks.md), and the stress is that
// of the same iteration from the former guess, within the set's tolerance.
TEST(EngineSimulation, SlidingGuessFromTheLastSolveSavesPasses) {
  const SimulationParams p = fixed_springs(1e8);
  double passes[2], sxy[2], residual = 0.0;
  std::size_t sliding = 0;
  for (int warm = 0; warm < 2; ++warm) {
    Simulation sim(packed(100, 0.54, 1, 1.0), p);
    sim.balance().contacts().warm_guess_ = warm == 1;
    sim.run_to(0.12);
    const std::size_t h0 = sim.history().size();
    sim.run_to(0.16);
    const std::vector<StepRecord>& H = sim.history();
    double np = 0.0, s = 0.0, t = 0.0;
    for (std::size_t k = h0; k < H.size(); ++k) {
      np += H[k].contacts.passes;
      s += H[k].stress.total().xy * H[k].dt;
      t += H[k].dt;
      if (warm) sliding += H[k].contacts.sliding;
    }
    passes[warm] = np / static_cast<double>(H.size() - h0);
    sxy[warm] = s / t;
    if (warm) residual = sim.balance_residual();
  }
  EXPECT_GT(sliding, 0u);  // the guess is used: contacts slide
  EXPECT_LE(passes[1], 0.85 * passes[0]) << "warm " << passes[1] << ", cold " << passes[0];
  EXPECT_NEAR(sxy[1], sxy[0], 0.01 * std::fabs(sxy[0]));
  EXPECT_LE(residual, 1e-5);
}

// The warm starts (dynamics.hpp, ForceBalance::solve): the predictor–corrector's corrected configuration is
// O(dt²) from its predicted one, so its solve starts from the predicted solution, and the predicted one from
// the extrapolation of the last two steps.  Both solves of a step together then cost 1.1–1.4 Euler solves
// (here 18.6 against 13.5 CG iterations per step; LF_DEM's settings at N = 500: 14.9 against 13.3); with the
// extrapolation 2x − prev across the stages (the warm start before) they took 2.6–3.2× (here 42.7).  Every
// solve still meets the tolerance.
TEST(EngineSimulation, PredictorCorrectorStagesStartFromEachOther) {
  double it[2];
  for (int pc = 0; pc < 2; ++pc) {
    SimulationParams p;
    p.contact.kn = 1e4;
    p.contact.kt = 5e3;
    p.contact_solve.scheme = ContactScheme::explicit_springs;
    p.stiffness.overlap = 0.0;
    p.dynamics.threads = 1;
    p.integrator.scheme = pc ? Scheme::predictor_corrector : Scheme::euler;
    Simulation sim(packed(150, 0.55, 3), p);
    for (int k = 0; k < 40; ++k) sim.step();
    const std::size_t h0 = sim.history().size();
    for (int k = 0; k < 120; ++k) sim.step();
    const std::vector<StepRecord>& H = sim.history();
    double s = 0.0;
    for (std::size_t k = h0; k < H.size(); ++k) {
      s += H[k].iterations;
      EXPECT_LE(H[k].residual, p.dynamics.solver.tol) << "step " << H[k].step;
    }
    it[pc] = s / static_cast<double>(H.size() - h0);
    EXPECT_LE(sim.balance_residual(), p.dynamics.solver.tol);
  }
  EXPECT_GT(it[0], 3.0);  // the Euler solves iterate: the comparison means something
  EXPECT_LE(it[1], 2.0 * it[0]) << "predictor-corrector " << it[1] << ", Euler " << it[0] << " CG iterations per step";
}

// Stress control (dynamics.hpp, solve_stress) solves once per pass, at the rate predicted by the last pass,
// and corrects the rate with the response per unit rate V1, solved once per configuration only as far as the
// correction needs.  Rigid frictional contacts (kn = 1e8): every step's stress is the target and its balance
// meets the tolerance (the engine's bound, and the true residual of the last step with a fresh product), the
// rate-controlled solve of the final configuration at the rate found gives the target stress back, and a step
// costs about what rate control's does (45 against 37 CG iterations per step here; solving V1 and
// V0 = A^-1 b0 to tol at every pass, the scheme before, took 101).
TEST(EngineSimulation, StressControlSolvesOnceAtThePredictedRate) {
  SimulationParams p = fixed_springs(1e8);
  double it[2] = {0.0, 0.0}, once[2] = {0.0, 0.0}, res[2] = {0.0, 0.0}, target = 0.0;
  for (int stress = 0; stress < 2; ++stress) {
    if (stress) {
      p.dynamics.control = Control::stress;
      p.dynamics.stress = target;
    }
    Simulation sim(packed(100, 0.54, 1, 1.0), p);
    sim.run_to(0.02);
    const std::size_t h0 = sim.history().size();
    sim.run_to(0.05);
    const std::vector<StepRecord>& H = sim.history();
    double s = 0.0, t = 0.0;
    for (std::size_t k = h0; k < H.size(); ++k) {
      // over the configurations solved once: a configuration is solved again when its velocities call for a
      // shorter step, or when its set froze (StepRecord::resolves; at kn = 1e8 here 5 of 84 steps under stress
      // control against 1 of 77 under rate control, each about 22 set passes in all), a cost of the set, not
      // of the stress control's solve
      if (H[k].resolves == 0) {
        it[stress] += H[k].iterations;
        ++once[stress];
      }
      res[stress] += H[k].resolves;
      s += H[k].stress.total().xy * H[k].dt;
      t += H[k].dt;
      if (stress) {
        EXPECT_NEAR(H[k].stress.total().xy, target, 1e-9 * target) << "step " << H[k].step;
        EXPECT_LE(H[k].residual, p.dynamics.solver.tol) << "step " << H[k].step;
      }
    }
    ASSERT_GT(once[stress], 0.5 * static_cast<double>(H.size() - h0));
    EXPECT_LE(res[stress], 0.1 * static_cast<double>(H.size() - h0));  // the repeats stay rare (5 of 84 here)
    it[stress] /= once[stress];
    if (!stress) {
      target = s / t;
      continue;
    }
    EXPECT_LE(sim.balance_residual(), p.dynamics.solver.tol);
    const double rate = sim.current().rate;
    EXPECT_GT(rate, 0.0);
    sim.set_flow(Control::rate, rate, 0.0);  // the same configuration at the rate found
    EXPECT_NEAR(sim.current().stress.total().xy, target, 1e-3 * target);
  }
  EXPECT_LE(it[1], 1.6 * it[0]) << "stress control " << it[1] << ", rate control " << it[0]
                                 << " CG it. per step solved once; repeated solves " << res[1] << ", " << res[0];
}

// The records account for every solve: a configuration solved again (its velocities called for a shorter
// step, or its contact set froze and halved the step factor) counts all its CG iterations (the predictor's
// too) and its repeated solves, against the solver's own count, on both integrators; a repeat after a freeze
// shows as a step factor below the record before (docs/contact.md §5, "The step").
TEST(EngineSimulation, RecordsCountEverySolveOfAConfiguration) {
  for (Scheme scheme : {Scheme::euler, Scheme::predictor_corrector})
    for (Control control : {Control::rate, Control::stress}) {
      SimulationParams p = fixed_springs(1e8);
      p.integrator.scheme = scheme;
      p.dynamics.control = control;
      p.dynamics.stress = 20.0;
      Simulation sim(packed(100, 0.54, 1, 1.0), p);
      sim.run_to(0.01);
      const std::size_t h0 = sim.history().size();
      const std::uint64_t it0 = sim.balance().iterations_total();
      // a re-solve of the last configuration before the window (a frozen predictor of the window's first step)
      // adds to its record
      const int last0 = sim.history().back().iterations;
      sim.run_to(0.05);
      const std::vector<StepRecord>& H = sim.history();
      std::uint64_t its = static_cast<std::uint64_t>(H[h0 - 1].iterations - last0);
      int resolves = 0, halved = 0;
      for (std::size_t k = h0; k < H.size(); ++k) {
        its += static_cast<std::uint64_t>(H[k].iterations);
        resolves += H[k].resolves;
        EXPECT_GE(H[k].resolves, 0);
        // four for the configuration, one for the landing on the strain; under the predictor–corrector up to
        // four more for the predictors of the step that led to it, and four for its own re-solves before the
        // predictors of the step that follows
        EXPECT_LE(H[k].resolves, scheme == Scheme::euler ? 5 : 13);
        EXPECT_GE(H[k].step_factor, 1.0 / 64);
        EXPECT_LE(H[k].step_factor, 1.0);
        if (H[k].resolves > 0 && H[k].step_factor < H[k - 1].step_factor) ++halved;
      }
      EXPECT_EQ(its, sim.balance().iterations_total() - it0) << "the records miss solves";
      if (control == Control::stress) {  // at kn = 1e8 a few of these configurations freeze (the test above)
        EXPECT_GT(resolves, 0);
        EXPECT_GT(halved, 0);
      }
    }
}

// Under the predictor–corrector a predictor whose contact set froze is not kept: the step factor halves, the
// current configuration is solved again for the shorter step (its springs are taken over the step) and the
// predictor follows (simulation.hpp, step).  Rigid frictional contacts under stress control, where 13 of the
// 110 steps here kept a frozen predictor before (0.081 per step at N = 200, φ = 0.52, docs/benchmarks.md):
// the steps whose kept solves ended frozen are as rare as under Euler (whose configurations keep a frozen
// solve when the halved factor does not shorten the step by 1.5×, evaluate_at).
TEST(EngineSimulation, FrozenPredictorIsSolvedAgainAtAShorterStep) {
  int frozen[2] = {0, 0}, steps[2] = {0, 0};
  std::uint64_t repeats[2] = {0, 0};
  for (int pc = 0; pc < 2; ++pc) {
    SimulationParams p = fixed_springs(1e8);
    p.integrator.scheme = pc ? Scheme::predictor_corrector : Scheme::euler;
    p.dynamics.control = Control::stress;
    p.dynamics.stress = 20.0;
    Simulation sim(packed(100, 0.54, 1, 1.0), p);
    sim.run_to(0.01);
    const std::size_t h0 = sim.history().size();
    sim.run_to(0.05);
    const std::vector<StepRecord>& H = sim.history();
    for (std::size_t k = h0; k < H.size(); ++k) {
      frozen[pc] += H[k].frozen != 0;
    }
    steps[pc] = static_cast<int>(H.size() - h0);
    repeats[pc] = sim.predictor_repeats();
  }
  std::printf("frozen steps: predictor-corrector %d of %d (predictors repeated %llu), Euler %d of %d\n", frozen[1],
              steps[1], static_cast<unsigned long long>(repeats[1]), frozen[0], steps[0]);
  EXPECT_EQ(repeats[0], 0u);  // Euler has no predictor
  EXPECT_GT(repeats[1], 5u);  // the predictors froze and were solved again: the test means something
  EXPECT_LE(frozen[1], 2 * frozen[0] + steps[1] / 50)  // at most 2 % of the steps more than Euler (13 % before)
      << "frozen steps: predictor-corrector " << frozen[1] << " of " << steps[1] << ", Euler " << frozen[0] << " of "
      << steps[0];
}

// A driver that hands the records out as it goes (clear_history: polylub's runner after every segment) still
// gets every solve counted once: a frozen predictor's re-solve of a configuration whose record was handed out
// is counted in the next record (simulation.hpp, resolve_current).
TEST(EngineSimulation, RecordsHandedOutStepByStepCountEverySolve) {
  SimulationParams p = fixed_springs(1e8);
  p.integrator.scheme = Scheme::predictor_corrector;
  p.dynamics.control = Control::stress;
  p.dynamics.stress = 20.0;
  Simulation sim(packed(100, 0.54, 1, 1.0), p);
  sim.run_to(0.01);
  sim.clear_history();
  const std::uint64_t it0 = sim.balance().iterations_total(), rep0 = sim.predictor_repeats();
  std::uint64_t its = 0;
  for (int k = 0; k < 120; ++k) {
    sim.step();
    for (const StepRecord& r : sim.history()) its += static_cast<std::uint64_t>(r.iterations);
    sim.clear_history();
  }
  EXPECT_GT(sim.predictor_repeats(), rep0 + 3);  // re-solves of handed-out configurations happened
  EXPECT_EQ(its, sim.balance().iterations_total() - it0) << "the records miss solves";
}
