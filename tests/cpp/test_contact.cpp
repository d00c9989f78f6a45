// Contact and repulsion laws (include/polylub/contact.hpp, docs/contact.md).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "polylub/contact.hpp"

using namespace polylub;
using namespace polylub::contact;

namespace {

double maxabs(const Vec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }
double dist(const Vec3& u, const Vec3& v) { return maxabs(u - v); }
Vec3 unit(const Vec3& v) { return (1.0 / norm(v)) * v; }

// Rotation by angle th about the unit axis e (Rodrigues).
Vec3 rotate(const Vec3& x, const Vec3& e, double th) {
  return std::cos(th) * x + std::sin(th) * cross(e, x) + ((1 - std::cos(th)) * dot(e, x)) * e;
}

Vec3 random_vec(std::mt19937_64& rng, double s = 1.0) {
  std::uniform_real_distribution<double> u(-s, s);
  return {u(rng), u(rng), u(rng)};
}

ContactParams frictional_params() {
  ContactParams p;
  p.kn = 1e4;
  p.kt = 5e3;
  p.mu_s = 0.5;
  p.mu_r = 0.1;
  p.kr = 2e3;
  p.gamma_n = 3.0;
  return p;
}

}  // namespace

TEST(Contact, NormalForceValueAndNoContact) {
  ContactParams p;
  p.kn = 2500.0;
  const double a1 = 1.0, a2 = 1.4, h = -0.004;
  const Vec3 n = unit({1.0, 2.0, -0.5});
  const PairGeometry g = pair_geometry(a1, a2, n, h);
  const ContactForces f = contact_force(p, g, ContactHistory{});
  EXPECT_TRUE(f.in_contact);
  EXPECT_DOUBLE_EQ(f.Fn, 2500.0 * 0.004);
  EXPECT_LT(dist(f.F1, (-10.0) * n), 1e-14);  // on 1: along −n (pushes apart)
  EXPECT_EQ(maxabs(f.T1) + maxabs(f.T2), 0.0);
  EXPECT_DOUBLE_EQ(g.l1, a1 - 0.002);
  EXPECT_DOUBLE_EQ(g.l2, a2 - 0.002);

  // From the centre vector: same geometry.
  const PairGeometry g2 = pair_geometry(a1, a2, (a1 + a2 + h) * n);
  EXPECT_NEAR(g2.h, h, 1e-15);
  EXPECT_LT(dist(g2.n, n), 1e-15);

  for (double hp : {0.0, 1e-9, 0.3}) {
    const ContactForces z = contact_force(frictional_params(), pair_geometry(a1, a2, n, hp), ContactHistory{}, -1.0);
    EXPECT_FALSE(z.in_contact);
    EXPECT_EQ(maxabs(z.F1) + maxabs(z.T1) + maxabs(z.T2) + z.Fn, 0.0);
  }
}

// Newton's third law is built in (F2 = −F1); the torques must close the
// angular momentum balance about any point: T1 + T2 + x1×F1 + x2×(−F1) = 0.
TEST(Contact, ThirdLawAndAngularMomentum) {
  std::mt19937_64 rng(7);
  const ContactParams p = frictional_params();
  for (int trial = 0; trial < 200; ++trial) {
    const double a1 = 0.5 + std::abs(random_vec(rng).x), a2 = 0.5 + std::abs(random_vec(rng).y);
    const Vec3 n = unit(random_vec(rng));
    const double h = -1e-3 * (1 + std::abs(random_vec(rng).z));
    const PairGeometry g = pair_geometry(a1, a2, n, h);
    ContactHistory hist;
    hist.xi_t = tangential(n, random_vec(rng, 1e-3));
    hist.xi_r = tangential(n, random_vec(rng, 1e-3));
    hist.n = n;
    const ContactForces f = contact_force(p, g, hist, 0.3);
    const Vec3 x1 = random_vec(rng, 3.0);
    const Vec3 x2 = x1 + (a1 + a2 + h) * n;
    const Vec3 L = f.T1 + f.T2 + cross(x1, f.F1) + cross(x2, -f.F1);
    EXPECT_LT(maxabs(L), 1e-12 * (1 + maxabs(f.F1)));
  }
}

// Power of the contact on the spheres, Σ F·U + T·ω, equals minus the rate of
// the stored spring energies plus the dashpot loss: the lever arms of the
// torques and of the slip velocity are the same.
TEST(Contact, PowerMatchesSpringRatesAndDashpotDissipates) {
  std::mt19937_64 rng(11);
  ContactParams p = frictional_params();
  p.mu_s = 10.0;  // keep the springs stuck (below the caps)
  p.mu_r = 10.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Vec3 n = unit(random_vec(rng));
    const PairGeometry g = pair_geometry(1.0, 1.7, n, -2e-3);
    ContactHistory hist;
    hist.xi_t = tangential(n, random_vec(rng, 1e-4));
    hist.xi_r = tangential(n, random_vec(rng, 1e-4));
    hist.n = n;
    const Vec3 U1 = random_vec(rng), U2 = random_vec(rng), w1 = random_vec(rng), w2 = random_vec(rng);
    const ContactKinematics k = contact_kinematics(g, U1, w1, U2, w2);
    const ContactForces f = contact_force(p, g, hist, k.v_n);
    ASSERT_FALSE(f.sliding);
    const double P = dot(f.F1, U1) + dot(-f.F1, U2) + dot(f.T1, w1) + dot(f.T2, w2);
    const double spring_rate = p.kn * 2e-3 * k.v_n - p.kt * dot(hist.xi_t, k.v_slip) - p.kr * dot(hist.xi_r, k.v_roll);
    const double dashpot = -p.gamma_n * k.v_n * k.v_n;
    EXPECT_NEAR(P, spring_rate + dashpot, 1e-12 * (1 + std::abs(P)));
  }
  // Dashpot alone: it dissipates, P = −γ_n v_n² for approach and separation.
  ContactParams d;
  d.kn = 1.0;
  d.gamma_n = 4.0;
  const Vec3 n{0, 0, 1};
  const PairGeometry g = pair_geometry(1.0, 1.0, n, -1e-12);
  for (double vn : {-2.0, -0.1, 0.5, 3.0}) {
    const Vec3 U1{0.1, 0.2, 0.0}, U2 = U1 + vn * n;
    const ContactKinematics k = contact_kinematics(g, U1, {}, U2, {});
    EXPECT_DOUBLE_EQ(k.v_n, vn);
    const ContactForces f = contact_force(d, g, ContactHistory{}, k.v_n);
    EXPECT_DOUBLE_EQ(f.Fn_dashpot, -4.0 * vn);
    const double P_dash = dot(f.F1, U1) + dot(-f.F1, U2) - d.kn * 1e-12 * vn;  // remove the spring's share
    EXPECT_NEAR(P_dash, -4.0 * vn * vn, 1e-12);
    EXPECT_LT(P_dash, 0.0);
    EXPECT_DOUBLE_EQ(f.Fn, 1e-12);  // the friction load is the spring alone
  }
}

// Issue 3, item 8: a single frictional contact driven tangentially at a
// constant relative velocity.  |F_t| = kt v t until it reaches μ_s F_n, then
// stays exactly there and the contact slides; reversing the drive unloads it
// elastically (it sticks again).
TEST(Contact, SingleContactSlidesAtCoulombLimit) {
  ContactParams p;
  p.kn = 1e4;
  p.kt = 2e3;
  p.mu_s = 0.4;
  const Vec3 n = unit({0.3, -1.0, 0.2});
  const Vec3 t = unit(tangential(n, {1.0, 0.0, 0.0}));
  const PairGeometry g = pair_geometry(1.0, 1.4, n, -1e-3);  // F_n = 10
  const double Fn = 10.0, Fmax = p.mu_s * Fn;
  const double v = 0.05, dt = 1e-3;
  // Sphere 2 slides past sphere 1 (which is at rest), spinning so that only
  // its contact point moves at v: U2 = v t/2, ω2 with ω2×(−l2 n) = v t/2.
  const Vec3 U2 = (0.5 * v) * t;
  const Vec3 w2 = (0.5 * v / g.l2) * cross(t, n);
  const ContactKinematics k = contact_kinematics(g, {}, {}, U2, w2);
  ASSERT_LT(dist(k.v_slip, v * t), 1e-15);

  ContactHistory hist;
  bool slid = false;
  int first_slide = -1;
  for (int step = 1; step <= 1000; ++step) {
    ASSERT_TRUE(update_history(p, hist, g, k, dt));
    const ContactForces f = contact_force(p, g, hist);
    const Vec3 Ft2 = -f.F1 - ((-dot(f.F1, n)) * n);  // tangential part of the force on 2
    const double elastic = p.kt * v * step * dt;
    if (elastic < Fmax * (1 - 1e-9)) {
      EXPECT_NEAR(norm(Ft2), elastic, 1e-12);
      EXPECT_FALSE(f.sliding);
      EXPECT_FALSE(hist.sliding);
    } else if (elastic > Fmax * (1 + 1e-9)) {
      EXPECT_DOUBLE_EQ(norm(Ft2), Fmax);  // exactly μ_s F_n
      EXPECT_TRUE(f.sliding);
      EXPECT_TRUE(hist.sliding);
      EXPECT_NEAR(norm(hist.xi_t), Fmax / p.kt, 1e-15);
      if (!slid) first_slide = step;
      slid = true;
    }
    EXPECT_LT(dist(unit(Ft2), -1.0 * t), 1e-12);  // opposes the slip of 2
    EXPECT_NEAR(dot(f.F1, n), -Fn, 1e-12);        // normal force unchanged
    EXPECT_TRUE(f.frictional);
  }
  EXPECT_TRUE(slid);
  EXPECT_EQ(first_slide, 41);  // kt v t = μ_s F_n at t = 0.04 (step 40); step 41 is the first over
  // Reverse: the force unloads by kt v dt per step from the cap.
  const ContactKinematics back = contact_kinematics(g, {}, {}, -1.0 * U2, -1.0 * w2);
  for (int step = 1; step <= 20; ++step) {
    ASSERT_TRUE(update_history(p, hist, g, back, dt));
    const ContactForces f = contact_force(p, g, hist);
    EXPECT_NEAR(norm(tangential(n, f.F1)), Fmax - p.kt * v * dt * step, 1e-12);
    EXPECT_FALSE(f.sliding);
  }
}

// Same law when the load changes: a history carried to a smaller overlap is
// capped at the new μ_s F_n, both by update_history and by contact_force.
TEST(Contact, CapFollowsTheLoad) {
  ContactParams p;
  p.kn = 1e3;
  p.kt = 1e3;
  p.mu_s = 1.0;
  const Vec3 n{0, 1, 0};
  ContactHistory hist;
  hist.xi_t = {2e-3, 0, 0};  // k_t ξ = 2
  hist.n = n;
  const PairGeometry g = pair_geometry(1, 1, n, -1e-3);  // F_n = 1 → cap 1
  const ContactForces f = contact_force(p, g, hist);
  EXPECT_TRUE(f.sliding);
  EXPECT_NEAR(norm(tangential(n, f.F1)), 1.0, 1e-15);
  ASSERT_TRUE(update_history(p, hist, g, ContactKinematics{}, 1e-3));
  EXPECT_NEAR(norm(hist.xi_t), 1e-3, 1e-18);
  EXPECT_TRUE(hist.sliding);
  EXPECT_LT(dist(unit(hist.xi_t), {1, 0, 0}), 1e-15);
}

// A rigid rotation of the pair (velocities U = Ω×x, ω = Ω) gives no slip, and
// the history turns with the pair: |ξ| and ξ·n = 0 are kept, and the forces
// and torques rotate with the pair (rotation covariance).
TEST(Contact, HistoryRotatesWithRigidPair) {
  const ContactParams p = frictional_params();
  struct Case {
    Vec3 axis;
    double tilt;  // n0·axis ≠ 0: the pair also spins about n
    double tol;
  };
  // Axis ⟂ n: the minimal rotation is exact.  Tilted axis: O(dt³) per step.
  for (const Case& c : {Case{{0, 0, 1}, 0.0, 1e-11}, Case{unit({0.3, -0.4, 1.0}), 0.3, 1e-7}}) {
    const double a1 = 1.0, a2 = 1.4, h = -2e-3, R = a1 + a2 + h;
    const double rate = 0.7, dt = 1e-3;
    const int steps = 2000;  // 1.4 rad
    const Vec3 Om = rate * c.axis;
    const Vec3 x1{0.2, 0.1, -0.3};
    const Vec3 n0 = unit(unit(tangential(c.axis, {1.0, 0.5, 0.0})) + c.tilt * c.axis);
    Vec3 x2 = x1 + R * n0;
    ContactHistory hist;
    hist.n = n0;
    hist.xi_t = (1e-4) * unit(cross(n0, {0.2, 1.0, 0.3})) + (5e-5) * unit(cross(n0, cross(n0, {1, 2, 3})));
    hist.xi_t = tangential(n0, hist.xi_t);
    hist.xi_r = (3e-5) * unit(cross(n0, {1.0, -0.2, 0.4}));
    const ContactHistory h0 = hist;
    const PairGeometry g0 = pair_geometry(a1, a2, x2 - x1);
    const ContactForces f0 = contact_force(p, g0, h0);
    ASSERT_FALSE(f0.sliding);
    for (int s = 0; s < steps; ++s) {
      const PairGeometry g = pair_geometry(a1, a2, x2 - x1);
      const ContactKinematics k = contact_kinematics(g, cross(Om, x1), Om, cross(Om, x2), Om);
      ASSERT_LT(maxabs(k.v_slip) + maxabs(k.v_roll), 1e-14);
      // exact rigid motion of sphere 2 about x1 (one rotation from the start: no drift of R)
      x2 = x1 + R * rotate(n0, c.axis, rate * dt * (s + 1));
      ASSERT_TRUE(update_history(p, hist, pair_geometry(a1, a2, x2 - x1), k, dt));
    }
    const double th = rate * dt * steps;
    SCOPED_TRACE(c.tilt);
    const PairGeometry g1 = pair_geometry(a1, a2, x2 - x1);
    EXPECT_NEAR(norm(hist.xi_t), norm(h0.xi_t), 1e-15);
    EXPECT_NEAR(norm(hist.xi_r), norm(h0.xi_r), 1e-15);
    EXPECT_LT(std::abs(dot(hist.xi_t, g1.n)), 1e-18);
    EXPECT_LT(std::abs(dot(hist.xi_r, g1.n)), 1e-18);
    EXPECT_LT(dist(hist.xi_t, rotate(h0.xi_t, c.axis, th)), c.tol * norm(h0.xi_t));
    EXPECT_LT(dist(hist.xi_r, rotate(h0.xi_r, c.axis, th)), c.tol * norm(h0.xi_r));
    const ContactForces f1 = contact_force(p, g1, hist);
    const double F = norm(f0.F1), T = norm(f0.T1);
    EXPECT_LT(dist(f1.F1, rotate(f0.F1, c.axis, th)), c.tol * F + 1e-13);
    EXPECT_LT(dist(f1.T1, rotate(f0.T1, c.axis, th)), c.tol * T + 1e-13);
    EXPECT_LT(dist(f1.T2, rotate(f0.T2, c.axis, th)), c.tol * T + 1e-13);
  }
}

// Large turns of n in one step: up to 120° the spring is rotated (|ξ| kept);
// beyond, it is projected (Luding 2008); it always ends tangent.
TEST(Contact, HistoryCarryLargeTurn) {
  const ContactParams p = frictional_params();
  ContactHistory hist;
  hist.n = {0, 0, 1};
  hist.xi_t = {1e-4, 2e-4, 0};
  for (const Vec3& nn : {Vec3{1, 0, 0}, unit({1, 1, -0.2}), unit({0.1, 0.2, -1.0})}) {
    ContactHistory h = hist;
    ASSERT_TRUE(update_history(p, h, pair_geometry(1, 1, nn, -0.01), ContactKinematics{}, 1e-3));
    EXPECT_LT(std::abs(dot(h.xi_t, nn)), 1e-18);
    if (dot(nn, hist.n) > -0.5) {
      EXPECT_NEAR(norm(h.xi_t), norm(hist.xi_t), 1e-18);
    }
  }
}

TEST(Contact, OpeningRemovesHistory) {
  const ContactParams p = frictional_params();
  ContactHistory hist;
  hist.n = {0, 0, 1};
  hist.xi_t = {1e-5, 0, 0};
  hist.xi_r = {0, 1e-5, 0};
  hist.sliding = true;
  EXPECT_FALSE(update_history(p, hist, pair_geometry(1, 1, Vec3{0, 0, 1}, 1e-6), ContactKinematics{}, 1e-3));
  EXPECT_EQ(maxabs(hist.xi_t) + maxabs(hist.xi_r) + maxabs(hist.n), 0.0);
  EXPECT_FALSE(hist.sliding);
}

// Critical load model: friction only while kn δ > F_CL; below, no tangential
// force and the history is reset.
TEST(Contact, CriticalLoad) {
  ContactParams p;
  p.kn = 1e3;
  p.kt = 1e3;
  p.mu_s = 1.0;
  p.F_CL = 2.0;
  const Vec3 n{1, 0, 0};
  const ContactKinematics k{Vec3{0, 1e-2, 0}, Vec3{}, 0.0, 0.0};
  // δ = 1e-3 → F_n = 1 < F_CL: frictionless, history stays zero.
  ContactHistory hist;
  const PairGeometry below = pair_geometry(1, 1, n, -1e-3);
  for (int s = 0; s < 5; ++s) ASSERT_TRUE(update_history(p, hist, below, k, 1e-2));
  EXPECT_EQ(maxabs(hist.xi_t), 0.0);
  ContactForces f = contact_force(p, below, hist);
  EXPECT_FALSE(f.frictional);
  EXPECT_EQ(std::abs(f.F1.y) + std::abs(f.F1.z), 0.0);
  // A stored stretch is ignored by the force and wiped by the update below F_CL.
  hist.xi_t = {0, 1e-4, 0};
  hist.n = n;
  f = contact_force(p, below, hist);
  EXPECT_EQ(std::abs(f.F1.y) + std::abs(f.F1.z), 0.0);
  ASSERT_TRUE(update_history(p, hist, below, ContactKinematics{}, 1e-2));
  EXPECT_EQ(maxabs(hist.xi_t), 0.0);
  // Exactly at F_CL: still frictionless (friction needs F_n > F_CL).
  EXPECT_EQ(friction_load(p, 2.0), 0.0);
  // δ = 4e-3 → F_n = 4 > F_CL: friction with cap μ F_n = 4.
  const PairGeometry above = pair_geometry(1, 1, n, -4e-3);
  for (int s = 0; s < 100; ++s) ASSERT_TRUE(update_history(p, hist, above, k, 1e-2));
  f = contact_force(p, above, hist);
  EXPECT_TRUE(f.frictional);
  EXPECT_TRUE(f.sliding);
  EXPECT_NEAR(std::hypot(f.F1.y, f.F1.z), 4.0, 1e-12);
  // LF_DEM's variant: cap μ (F_n − F_CL) = 2.
  p.critical_load_shifted = true;
  f = contact_force(p, above, hist);
  EXPECT_NEAR(std::hypot(f.F1.y, f.F1.z), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(friction_load(p, 4.0), 2.0);
  // Drop below F_CL again: the history goes.
  ASSERT_TRUE(update_history(p, hist, below, k, 1e-2));
  EXPECT_EQ(maxabs(hist.xi_t), 0.0);
}

TEST(Contact, RepulsionValueAndContinuity) {
  ContactParams p;
  p.F_R = 3.0;
  p.lambda_R = 0.02;
  const Vec3 n = unit({1, 1, 0});
  auto f_at = [&](double h) { return repulsion_magnitude(p, pair_geometry(1.0, 1.4, n, h)); };
  EXPECT_DOUBLE_EQ(f_at(0.05), 3.0 * std::exp(-2.5));
  EXPECT_DOUBLE_EQ(f_at(0.0), 3.0);
  EXPECT_DOUBLE_EQ(f_at(-0.01), 3.0);
  EXPECT_NEAR(f_at(1e-12), 3.0, 1e-9);  // continuous at h = 0
  EXPECT_NEAR(f_at(-1e-12), f_at(1e-12), 1e-9);
  // Pushes apart: on 1 along −n.
  const Vec3 F1 = repulsive_force(p, pair_geometry(1.0, 1.4, n, 0.05));
  EXPECT_LT(dist(F1, (-3.0 * std::exp(-2.5)) * n), 1e-15);
  // Derjaguin factor a1 a2/(a1 + a2), as LF_DEM.
  p.repulsion_derjaguin = true;
  EXPECT_DOUBLE_EQ(f_at(0.05), (1.4 / 2.4) * 3.0 * std::exp(-2.5));
  p.F_R = 0.0;
  EXPECT_EQ(f_at(-0.1), 0.0);
}

// Rolling friction: a constant relative rotation ω1 − ω2 (⟂ n) loads the
// rolling spring; the torques are equal and opposite, oppose the relative
// rotation, add no force, and saturate at q μ_r F_n.
TEST(Contact, RollingFrictionCap) {
  ContactParams p;
  p.kn = 1e4;
  p.kt = 1e3;
  p.mu_s = 0.0;  // sliding friction off: rolling friction still acts above F_CL
  p.mu_r = 0.05;
  p.kr = 1e3;
  const Vec3 n{0, 0, 1};
  const double a1 = 1.0, a2 = 2.0, q = 2.0 / 3.0;
  const PairGeometry g = pair_geometry(a1, a2, n, -1e-3);  // F_n = 10, cap 0.5 → |T| ≤ q/2
  const Vec3 w1{0.3, 0.0, 0.0}, w2{-0.1, 0.0, 0.7};      // relative rotation 0.4 e_x (+ twist)
  const ContactKinematics k = contact_kinematics(g, {}, w1, {}, w2);
  EXPECT_LT(dist(k.v_roll, q * cross(w1 - w2, n)), 1e-15);
  ContactHistory hist;
  const double dt = 1e-3, vr = q * 0.4;
  for (int s = 1; s <= 3000; ++s) {
    ASSERT_TRUE(update_history(p, hist, g, k, dt));
    const ContactForces f = contact_force(p, g, hist);
    EXPECT_LT(dist(f.F1, (-10.0) * n), 1e-14);  // no tangential force
    EXPECT_LT(dist(f.T1, -1.0 * f.T2), 1e-16);
    EXPECT_LT(dot(f.T1, w1 - w2), 0.0);  // opposes the relative rotation
    const double expect = std::min(p.kr * vr * dt * s, p.mu_r * 10.0) * q;
    EXPECT_NEAR(norm(f.T1), expect, 1e-12);
  }
  EXPECT_NEAR(norm(hist.xi_r), p.mu_r * 10.0 / p.kr, 1e-15);
}

TEST(Contact, ValidateNamesTheField) {
  auto expect_bad = [](ContactParams p, const std::string& field) {
    try {
      p.validate();
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(field + ":", 0), 0u) << e.what();
    }
  };
  EXPECT_NO_THROW(frictional_params().validate());
  EXPECT_NO_THROW(ContactParams{}.validate());
  const double nan = std::nan("");
  ContactParams p;
  p = {}; p.kn = 0; expect_bad(p, "kn");
  p = {}; p.kn = -1; expect_bad(p, "kn");
  p = {}; p.kn = nan; expect_bad(p, "kn");
  p = {}; p.kt = -1; expect_bad(p, "kt");
  p = {}; p.gamma_n = -0.1; expect_bad(p, "gamma_n");
  p = {}; p.mu_s = -0.5; expect_bad(p, "mu_s");
  p = {}; p.mu_r = -0.5; expect_bad(p, "mu_r");
  p = {}; p.kr = -2; expect_bad(p, "kr");
  p = {}; p.F_CL = -1; expect_bad(p, "F_CL");
  p = {}; p.F_R = -1; expect_bad(p, "F_R");
  p = {}; p.lambda_R = 0; expect_bad(p, "lambda_R");
  p = {}; p.lambda_R = INFINITY; expect_bad(p, "lambda_R");
  p = {}; p.mu_s = 0.5; p.kt = 0; expect_bad(p, "kt");
  p = {}; p.mu_r = 0.5; p.kr = 0; expect_bad(p, "kr");
}

// σ += ΣW/V with W = −r⊗F2: a compressed contact and the repulsion give a
// positive pressure Π = −tr σ/3; W = −(x1⊗F1 + x2⊗F2).
TEST(Contact, VirialSignGivesPositivePressure) {
  ContactParams p = frictional_params();
  p.F_R = 1.0;
  const double a1 = 1.0, a2 = 1.3, h = -3e-3, V = 1000.0;
  const Vec3 n = unit({0.4, 1.0, -0.3});
  const Vec3 x1{1, 2, 3}, x2 = x1 + (a1 + a2 + h) * n, r = x2 - x1;
  const PairGeometry g = pair_geometry(a1, a2, r);
  ContactHistory hist;
  hist.xi_t = tangential(n, {1e-5, 0, 2e-5});
  hist.n = g.n;
  const ContactForces f = contact_force(p, g, hist);
  // W = −(x1⊗F1 + x2⊗F2), F2 = −F1, written from the definition
  const double X1[3] = {x1.x, x1.y, x1.z}, X2[3] = {x2.x, x2.y, x2.z};
  const double F1[3] = {f.F1.x, f.F1.y, f.F1.z};
  double W[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) W[i][j] = -(X1[i] * F1[j] - X2[i] * F1[j]);
  const double trW = W[0][0] + W[1][1] + W[2][2];
  const double Pi = -trW / (3 * V);
  EXPECT_GT(Pi, 0.0);
  EXPECT_NEAR(Pi, norm(r) * f.Fn / (3 * V), 1e-15);  // the tangential part is traceless
  const Sym3 S = pair_virial_sym(r, -1.0 * f.F1);
  EXPECT_NEAR(S.xx, W[0][0], 1e-12);
  EXPECT_NEAR(S.xy, 0.5 * (W[0][1] + W[1][0]), 1e-12);
  EXPECT_NEAR(S.xz, 0.5 * (W[0][2] + W[2][0]), 1e-12);
  EXPECT_NEAR(S.yz, 0.5 * (W[1][2] + W[2][1]), 1e-12);
  EXPECT_NEAR(S.trace(), trW, 1e-12);
  const Vec3 Fr2 = -1.0 * repulsive_force(p, g);
  EXPECT_GT(-pair_virial_sym(r, Fr2).trace(), 0.0);
  // Under shear (x flow, y gradient), a contact aligned with the compressional
  // axis (−1, 1, 0)/√2 carries positive shear stress σ_xy > 0.
  const Vec3 nc = unit({-1, 1, 0});
  const ContactForces fc = contact_force(p, pair_geometry(1, 1, nc, -1e-3), ContactHistory{});
  EXPECT_GT(pair_virial_sym((2 - 1e-3) * nc, -1.0 * fc.F1).xy, 0.0);
}

TEST(Contact, GeometryLeverArmsSumToDistance) {
  for (double h : {-1e-2, -1e-5}) {
    const PairGeometry g = pair_geometry(0.7, 1.9, Vec3{0, 1, 0}, h);
    EXPECT_NEAR(g.l1 + g.l2, 0.7 + 1.9 + h, 1e-15);
    EXPECT_NEAR(g.q, 0.7 * 1.9 / 2.6, 1e-15);
  }
}
