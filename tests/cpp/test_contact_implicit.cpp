// The implicit (linearised) contact springs of include/polylub/contact_implicit.hpp
// and their use in the engine (src/engine/contact_term.hpp, simulation.hpp):
//  * the compact blocks (C5) times the velocities equal the forces written from
//    the contact-point kinematics (an independent route), with F2 = −F1;
//  * a rigid-body motion gives no force; the contact resistance is symmetric
//    and dissipates (V·R V ≥ 0);
//  * the active set: a trial force inside the cone sticks, outside it slides
//    at μ_s F_load along the trial, and the load is the end-of-step kn(δ − dt v_n);
//  * two spheres in head-on contact with Stokes drag relax exactly as
//    δ_{n+1} = δ_n/(1 + kn dt/ζ) (contacts.md §2), converge to first order to
//    δ0 e^{−kn t/ζ}, and stay stable at kn dt/ζ = 10⁴ where the explicit
//    springs blow up;
//  * the overlap-target control relaxes kn to the target without overshoot.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "engine/resistance_matrix.hpp"
#include "engine/simulation.hpp"
#include "polylub/contact_implicit.hpp"

#include "random_vec.hpp"

using namespace polylub;
using polylub::test::rnd;
using namespace polylub::contact;

namespace {
ContactParams frictional() {
  ContactParams p;
  p.kn = 1e5;
  p.kt = 4e4;
  p.gamma_n = 3.0;
  p.gamma_t = 2.0;
  p.mu_s = 0.7;
  p.mu_r = 0.1;
  p.kr = 2e4;
  return p;
}
// The 12×12 pair matrix R of the coefficients (rows F1, T1, F2, T2).
void pair_matrix(const ContactCoefficients& c, const Vec3& n, double R[12][12]) {
  engine::CompactPair cp;
  cp.n = n;
  cp.XA = c.XA; cp.YA = c.YA; cp.YB11 = c.YB11; cp.YB21 = c.YB21; cp.YC12 = c.YC12; cp.YC21 = c.YC21;
  engine::Block6 dii{}, djj{};
  add_diagonal_block(dii, cp, c.YC11, c.YC22, true);
  add_diagonal_block(djj, cp, c.YC11, c.YC22, false);
  const engine::Block6 up = engine::BlockMatrix::expand(cp, false), lo = engine::BlockMatrix::expand(cp, true);
  for (int r = 0; r < 6; ++r)
    for (int q = 0; q < 6; ++q) {
      R[r][q] = dii[6 * r + q];
      R[r][q + 6] = up[6 * r + q];
      R[r + 6][q] = lo[6 * r + q];
      R[r + 6][q + 6] = djj[6 * r + q];
    }
}
}  // namespace

TEST(ContactImplicit, BlocksEqualTheKinematicForces) {
  std::mt19937_64 g(3);
  const ContactParams p = frictional();
  for (int trial = 0; trial < 40; ++trial) {
    const double a1 = 0.6 + (trial % 5) * 0.3, a2 = 1.0 + (trial % 3) * 0.7;
    Vec3 n = rnd(g);
    n = (1.0 / norm(n)) * n;
    const contact::PairGeometry geo = pair_geometry(a1, a2, n, -0.01 * (1 + trial % 4));
    ActiveState s;
    s.frictional = true;
    s.stick = trial % 2 == 0;
    s.roll_stick = trial % 3 != 0;
    s.cs = 5.0;  // the sliding linearisation (C6)
    s.cr = 1.5;
    const double dt = 1e-3 * (1 + trial % 7);
    const ContactCoefficients c = implicit_coefficients(p, geo, s, dt);
    double R[12][12];
    pair_matrix(c, n, R);
    s.s = tangential(n, rnd(g));
    s.s = (1.0 / norm(s.s)) * s.s;
    s.r = tangential(n, rnd(g));
    s.r = (1.0 / norm(s.r)) * s.r;
    RankOne ro[2];
    const int m = sliding_rank_one(p, geo, s, ro);  // the anisotropic part of (C6)
    EXPECT_EQ(m, (s.stick ? 0 : 1) + (s.roll_stick ? 0 : 1));
    for (int t = 0; t < m; ++t)
      for (int r = 0; r < 12; ++r)
        for (int q = 0; q < 12; ++q) R[r][q] -= ro[t].c * ro[t].w[r] * ro[t].w[q];
    const Vec3 U1 = rnd(g), w1 = rnd(g), U2 = rnd(g), w2 = rnd(g);
    const double V[12] = {U1.x, U1.y, U1.z, w1.x, w1.y, w1.z, U2.x, U2.y, U2.z, w2.x, w2.y, w2.z};
    Vec3 F1, T1, T2;
    implicit_linear_force(p, geo, s, dt, contact_kinematics(geo, U1, w1, U2, w2), F1, T1, T2);
    const Vec3 F2 = -F1;
    const double want[12] = {F1.x, F1.y, F1.z, T1.x, T1.y, T1.z, F2.x, F2.y, F2.z, T2.x, T2.y, T2.z};
    double scale = 0.0;
    for (int r = 0; r < 12; ++r)
      for (int q = 0; q < 12; ++q) scale = std::max(scale, std::fabs(R[r][q]));
    for (int r = 0; r < 12; ++r) {
      double f = 0.0;
      for (int q = 0; q < 12; ++q) f -= R[r][q] * V[q];  // forces = −R·V
      EXPECT_NEAR(f, want[r], 1e-12 * scale * 10) << "row " << r << " trial " << trial;
    }
    // symmetric, dissipative, and blind to rigid-body motion
    double diss = 0.0;
    for (int r = 0; r < 12; ++r)
      for (int q = 0; q < 12; ++q) {
        EXPECT_NEAR(R[r][q], R[q][r], 1e-12 * scale);
        diss += V[r] * R[r][q] * V[q];
      }
    EXPECT_GE(diss, -1e-12 * scale);
    const Vec3 Vr = rnd(g), Wr = rnd(g), d = (a1 + a2 + geo.h) * n;  // x1 = 0, x2 = d
    implicit_linear_force(p, geo, s, dt, contact_kinematics(geo, Vr, Wr, Vr + cross(Wr, d), Wr), F1, T1, T2);
    EXPECT_LT(norm(F1) + norm(T1) + norm(T2), 1e-11 * scale);
  }
}

TEST(ContactImplicit, ActiveSetSticksInsideTheConeAndSlidesAtTheCap) {
  ContactParams p = frictional();
  p.mu_r = 0.0;
  const Vec3 n{0, 0, 1};
  const contact::PairGeometry geo = pair_geometry(1.0, 1.4, n, -1e-3);
  ContactHistory h;
  const double dt = 1e-3;
  const ActiveState used = initial_state(p, geo, h);
  ASSERT_TRUE(used.stick);
  // approach at v_n = −0.5: the end-of-step load kn (δ − dt v_n)
  ContactKinematics k;
  k.v_n = -0.5;
  k.v_slip = {0.1, 0.0, 0.0};
  EndOfStep e = end_of_step(p, geo, h, used, dt, k);
  const double load = p.kn * (1e-3 + 0.5 * dt);
  EXPECT_NEAR(e.Fn_end, load, 1e-12 * load);
  EXPECT_TRUE(e.next.normal);
  // kt dt |v| = 4 < μ load = 105: sticks
  EXPECT_TRUE(e.next.stick);
  // a large slip: slides along the trial force, at μ_s load
  k.v_slip = {0.0, 3e3, 0.0};
  e = end_of_step(p, geo, h, used, dt, k);
  ASSERT_FALSE(e.next.stick);
  EXPECT_NEAR(e.next.s.y, 1.0, 1e-12);
  const ContactForces src = implicit_source(p, geo, h, e.next);
  Vec3 F1, T1, T2;
  implicit_linear_force(p, geo, e.next, dt, k, F1, T1, T2);
  const Vec3 Ft = tangential(n, src.F1 + F1);
  EXPECT_NEAR(norm(Ft), p.mu_s * load, 1e-9 * p.mu_s * load);  // at v = v0 the linearisation is exact
  EXPECT_TRUE(src.sliding);
  // opening faster than δ/dt: the contact opens within the step and carries nothing
  k.v_n = 2.0;
  e = end_of_step(p, geo, h, used, dt, k);
  EXPECT_FALSE(e.next.normal);
  const ContactCoefficients c = implicit_coefficients(p, geo, e.next, dt);
  EXPECT_EQ(c.XA, 0.0);
  EXPECT_EQ(implicit_source(p, geo, h, e.next).F1.z, 0.0);
  // below the critical load: frictionless
  p.F_CL = 1e9;
  k.v_n = -0.5;
  e = end_of_step(p, geo, h, initial_state(p, geo, h), dt, k);
  EXPECT_FALSE(e.next.frictional);
  EXPECT_EQ(implicit_coefficients(p, geo, e.next, dt).YA, 0.0);
}

namespace {
// Two spheres overlapping by δ0 along z (vorticity: no affine approach), Stokes
// drag only; returns δ after `steps` steps of dt.
std::vector<double> head_on(double kn, double dt, int steps, engine::ContactScheme scheme) {
  const double a1 = 1.0, a2 = 1.4, d0 = 1e-3;
  engine::State s = engine::make_state({Vec3{5, 5, 5}, Vec3{5, 5, 5 + a1 + a2 - d0}}, {a1, a2}, Vec3{12, 12, 12});
  engine::SimulationParams p;
  p.lubrication.enabled = false;
  p.contact.kn = kn;
  p.contact_solve.scheme = scheme;
  p.integrator.dt = dt;
  p.dynamics.threads = 1;
  engine::Simulation sim(std::move(s), p);
  std::vector<double> out{d0};
  for (int k = 0; k < steps; ++k) {
    sim.step();
    const auto& x = sim.state().x;
    out.push_back(a1 + a2 - (x[1].z - x[0].z));
  }
  return out;
}
}  // namespace

TEST(ContactImplicit, HeadOnRelaxationIsBackwardEuler) {
  const double a1 = 1.0, a2 = 1.4, z1 = 6 * kPi * a1, z2 = 6 * kPi * a2, zeta = z1 * z2 / (z1 + z2);
  const double kn = 100.0, t_end = 0.4 * zeta / kn;
  double prev_err = 0.0;
  for (int steps : {10, 20, 40, 80}) {
    const double dt = t_end / steps;
    const std::vector<double> d = head_on(kn, dt, steps, engine::ContactScheme::implicit);
    for (int k = 1; k <= steps; ++k) {
      ASSERT_NEAR(d[k], d[k - 1] / (1.0 + kn * dt / zeta), 1e-12);
    }
    const double err = std::fabs(d[steps] - 1e-3 * std::exp(-kn * t_end / zeta));
    if (prev_err > 0.0) {
      EXPECT_NEAR(prev_err / err, 2.0, 0.15);  // first order
    }
    prev_err = err;
  }
  // kn dt/ζ = 1e4: the implicit springs close the overlap monotonically, the explicit ones blow up
  const double dt = 1e4 * zeta / 1e6;
  const std::vector<double> d = head_on(1e6, dt, 5, engine::ContactScheme::implicit);
  for (int k = 1; k <= 5; ++k) {
    EXPECT_GE(d[k], -1e-14);  // round-off of the positions
    EXPECT_NEAR(d[k], d[k - 1] / (1.0 + 1e4), 1e-12);
  }
  // explicit: δ1 = δ0 (1 − kn dt/ζ), already an overshoot by 2δ0 at kn dt/ζ = 3 (unstable beyond 2)
  const std::vector<double> e = head_on(1e6, 3.0 * zeta / 1e6, 1, engine::ContactScheme::explicit_springs);
  EXPECT_NEAR(e[1], -2e-3, 1e-12);
}

// LF_DEM's law (spec §4.5), against the spec's averages written as explicit sums over the samples:
// <x> = Σ_i Δγ_i e^{−(γ−γ_i)/τ} x_i / Σ_i Δγ_i e^{−(γ−γ_i)/τ}, kn += (<kn><o>/target − kn) Δγ'/τ_k.
TEST(StiffnessControl, LfdemLawFollowsTheSpec) {
  engine::StiffnessParams p;
  p.law = engine::StiffnessLaw::lfdem;
  p.overlap = 0.05;
  p.tangential = 0.04;
  p.memory = 0.01;
  p.relax = 0.5;
  p.interval = 0.02;
  p.start = 0.1025;  // off the grid of step ends
  p.kn_min = p.kt_min = 1.0;
  p.kn_max = p.kt_max = 1e9;
  engine::StiffnessControl c(p, 1e4, 5e3, 2.5e3);
  std::vector<double> g, dg, o, d, kn, kt;  // the samples: strain, interval, overlap, stretch, kn, kt
  double gamma = 0.0, kn_ref = 1e4, kt_ref = 5e3, kr_ref = 2.5e3, last = 0.0;
  bool first = true;
  for (int k = 1; k <= 400; ++k) {  // steps of 0.005: an adjustment every 4 steps from strain 0.1
    gamma += 0.005;
    const double ok = 0.03 + 0.02 * std::sin(0.1 * k), dk = 0.02 + 0.01 * std::cos(0.07 * k);
    const double f = c.observe(0.005, ok, dk);
    const bool due = gamma > p.start && (gamma - last) >= p.interval - 1e-12;
    if (!due) {
      EXPECT_EQ(f, 1.0) << k;
      continue;
    }
    g.push_back(gamma), dg.push_back(gamma - last), o.push_back(ok), d.push_back(dk), kn.push_back(kn_ref),
        kt.push_back(kt_ref);
    double w = 0, so = 0, sd = 0, skn = 0, skt = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double wi = dg[i] * std::exp(-(gamma - g[i]) / p.memory);
      w += wi, so += wi * o[i], sd += wi * d[i], skn += wi * kn[i], skt += wi * kt[i];
    }
    const double step = (first ? gamma : gamma - last) / p.relax;
    const double kt0 = kt_ref;
    kn_ref = std::clamp(kn_ref + ((skn / w) * (so / w) / p.overlap - kn_ref) * step, p.kn_min, p.kn_max);
    kt_ref = std::clamp(kt_ref + ((skt / w) * (sd / w) / p.tangential - kt_ref) * step, p.kt_min, p.kt_max);
    kr_ref *= kt_ref / kt0;
    EXPECT_NEAR(c.state().kn, kn_ref, 1e-9 * kn_ref) << k;
    EXPECT_NEAR(c.state().kt, kt_ref, 1e-9 * kt_ref) << k;
    EXPECT_NEAR(c.state().kr, kr_ref, 1e-9 * kr_ref) << k;
    first = false;
    last = gamma;
  }
  EXPECT_EQ(g.size(), 95u);  // from strain 0.105 every 0.02
  // the state survives its array form (checkpoints)
  double v[engine::StiffnessState::kFields];
  c.state().to_array(v);
  const engine::StiffnessState back = engine::StiffnessState::from_array(v);
  double u[engine::StiffnessState::kFields];
  back.to_array(u);
  for (int k = 0; k < engine::StiffnessState::kFields; ++k) EXPECT_EQ(u[k], v[k]);
  // without a tangential target kt = kn
  p.tangential = 0.0;
  engine::StiffnessControl same(p, 1e4, 5e3, 0.0);
  for (int k = 0; k < 100; ++k) same.observe(0.005, 0.03, 0.02);
  EXPECT_EQ(same.state().kt, same.state().kn);
}

TEST(StiffnessControl, RelaxesKnToTheOverlapTargetWithoutOvershoot) {
  // a plant whose overlap is F/kn (fixed forces): kn must reach F/target
  engine::StiffnessParams p;
  p.overlap = 1e-3;
  engine::StiffnessControl c(p, 1e5, 5e4, 5e4);
  const double F = 1e4;  // kn = 1e7 puts the overlap on target
  double last = 0.0;
  for (int k = 0; k < 4000; ++k) {
    c.observe(1e-3, F / c.state().kn);
    EXPECT_LE(c.state().kn, 1e7 * (1 + 1e-9)) << "overshoot at step " << k;
    EXPECT_GE(c.state().kn, last);
    last = c.state().kn;
  }
  EXPECT_NEAR(c.state().kn, 1e7, 1e-3 * 1e7);
  EXPECT_NEAR(c.state().kt / c.state().kn, 0.5, 1e-12);  // kt and kr follow in their ratios
  EXPECT_NEAR(c.state().kr / c.state().kn, 0.5, 1e-12);
  // no contacts: nothing to adapt; clamped to kn_max
  engine::StiffnessControl idle(p, 1e5, 5e4, 0.0);
  EXPECT_EQ(idle.observe(1e-3, 0.0), 1.0);
  p.kn_max = 2e6;
  engine::StiffnessControl capped(p, 1e5, 5e4, 0.0);
  for (int k = 0; k < 4000; ++k) capped.observe(1e-3, F / capped.state().kn);
  EXPECT_EQ(capped.state().kn, 2e6);
  // bad targets name the key (the bounds of options.hpp)
  for (double bad : {-1e-3, 0.5, 0.7}) {
    engine::SimulationParams q;
    q.stiffness.overlap = bad;
    try {
      engine::check_options(q);
      FAIL() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("overlap", 0), 0u) << e.what();
    }
  }
}

namespace {
// One contact between spheres 1 and 1.4 overlapping by 1e-3 along z, implicit
// springs over dt = 1e-3, fresh (sticking) history.
engine::ContactTerm one_contact(std::vector<engine::NearPair>& near) {
  ContactParams p = frictional();
  p.mu_r = 0.0;
  engine::ContactTerm ct(p, {engine::ContactScheme::implicit});
  const double a[2] = {1.0, 1.4};
  const Vec3 d{0, 0, 2.4 - 1e-3};
  near = {engine::NearPair{0, 1, 0, norm(d), norm(d) - 2.4, d}};
  ct.prepare(near, a, engine::HistoryList{}, nullptr, 0.0, engine::LeesEdwardsBox::flow(1.0), 1, 1e-3);
  return ct;
}
// Sphere 2 slides along x at speed v relative to sphere 1 (no rate, no spin).
void slide(double v, std::vector<Vec3>& U, std::vector<Vec3>& w) {
  U = {Vec3{}, Vec3{v, 0, 0}};
  w = {Vec3{}, Vec3{}};
}
}  // namespace

// The fallback of the set iteration moves flags one way only, so that it
// ends, and never leaves a contact sliding against its slip: a sticking
// contact stays stuck, a sliding one whose slip reversed sticks, an open one
// stays open.  The free iteration follows the solve.
TEST(ContactImplicit, FrozenSetSticksAndEnds) {
  using Mode = engine::ContactTerm::SetMode;
  std::vector<engine::NearPair> near;
  std::vector<Vec3> U, w;
  std::size_t worst = 0;
  {  // a sticking contact whose trial force leaves the cone
    engine::ContactTerm ct = one_contact(near);
    ASSERT_TRUE(ct.records()[0].st.stick);
    slide(3e3, U, w);
    EXPECT_EQ(ct.update_states(near, U, w, 0.0, Mode::freeze, worst), 0u);
    EXPECT_TRUE(ct.records()[0].st.stick);
    EXPECT_EQ(ct.update_states(near, U, w, 0.0, Mode::free, worst), 1u);
    EXPECT_FALSE(ct.records()[0].st.stick);
    EXPECT_NEAR(ct.records()[0].st.s.x, 1.0, 1e-12);
    // now sliding along +x: the slip reverses; frozen, it sticks (and that counts)
    slide(-3e3, U, w);
    EXPECT_EQ(ct.update_states(near, U, w, 0.0, Mode::freeze, worst), 1u);
    EXPECT_TRUE(ct.records()[0].st.stick);
    // and stays stuck however it is pushed
    slide(3e3, U, w);
    EXPECT_EQ(ct.update_states(near, U, w, 0.0, Mode::freeze, worst), 0u);
    EXPECT_TRUE(ct.records()[0].st.stick);
  }
  {  // a contact that opens within the step stays open once frozen
    engine::ContactTerm ct = one_contact(near);
    U = {Vec3{}, Vec3{0, 0, 5.0}};  // separating faster than δ/dt
    w = {Vec3{}, Vec3{}};
    EXPECT_EQ(ct.update_states(near, U, w, 0.0, Mode::free, worst), 1u);
    ASSERT_FALSE(ct.records()[0].st.normal);
    U = {Vec3{}, Vec3{0, 0, -5.0}};
    EXPECT_EQ(ct.update_states(near, U, w, 0.0, Mode::freeze, worst), 0u);
    EXPECT_FALSE(ct.records()[0].st.normal);
    EXPECT_EQ(ct.update_states(near, U, w, 0.0, Mode::free, worst), 1u);
    EXPECT_TRUE(ct.records()[0].st.normal);
  }
}

// A later pass of the contact set re-adds only the contacts it changed and
// refills the rows of their bodies: the run is bit-identical to one that
// assembles every pass afresh (dense frictional suspension, stiff contacts,
// sliding and rolling friction).
TEST(ContactImplicit, IncrementalPassesEqualFreshAssembly) {
  auto run = [](bool incremental) {
    std::mt19937_64 g(4);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double L = 9.0;
    std::vector<Vec3> x;
    std::vector<double> a;
    for (int i = 0; i < 4; ++i)  // a loose lattice of 64, compressed below into contact
      for (int j = 0; j < 4; ++j)
        for (int k = 0; k < 4; ++k) {
          x.push_back(Vec3{(i + 0.5 + 0.1 * u(g)) * L / 4, (j + 0.5 + 0.1 * u(g)) * L / 4, (k + 0.5 + 0.1 * u(g)) * L / 4});
          a.push_back(((i + j + k) % 2) ? 1.2 : 1.0);
        }
    engine::State s = engine::make_state(x, a, Vec3{L, L, L});
    engine::SimulationParams p;
    p.contact.kn = 1e7;
    p.contact.kt = 5e6;
    p.contact.kr = 5e6;
    p.contact.mu_s = 1.0;
    p.contact.mu_r = 0.1;
    p.contact_solve.scheme = engine::ContactScheme::implicit;
    p.dynamics.threads = 1;
    engine::Simulation sim(std::move(s), p);
    sim.balance().incremental_ = incremental;
    int passes = 0;
    for (int k = 0; k < 150; ++k) {
      sim.step();
      passes = std::max(passes, sim.history().back().contacts.passes);
    }
    return std::make_pair(sim.state().x, passes);
  };
  const auto a = run(true), b = run(false);
  EXPECT_GT(a.second, 2);  // passes after the first were taken
  ASSERT_EQ(a.first.size(), b.first.size());
  for (std::size_t i = 0; i < a.first.size(); ++i) {
    EXPECT_EQ(a.first[i].x, b.first[i].x);
    EXPECT_EQ(a.first[i].y, b.first[i].y);
    EXPECT_EQ(a.first[i].z, b.first[i].z);
  }
}
