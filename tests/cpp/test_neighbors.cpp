// Lees–Edwards box and neighbour list (src/engine/box.hpp, neighbors.hpp)
// against brute force over explicit periodic images.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "engine/box.hpp"
#include "engine/neighbors.hpp"

using namespace polylub;
using polylub::engine::LeesEdwardsBox;
using polylub::engine::NearPair;
using polylub::engine::NeighborList;
using polylub::engine::NeighborParams;
using polylub::engine::VerletPair;

namespace {

constexpr double kPi = 3.14159265358979323846;
const double kStrains[] = {0.0, 0.37, -0.81, 0.5, 1.0, 7.3, -2.25, 1e3, -1e3, 1e3 + 0.123, -1e3 - 0.77};

// Brute force over the images −4..4 in every direction (|d| ≤ 1.6 L below).
struct Brute {
  Vec3 d;
  int ky;
  double r2, second2;  // nearest and second-nearest squared distance
};
Brute brute_image(const LeesEdwardsBox& box, Vec3 d) {
  Brute b{{}, 0, 1e300, 1e300};
  for (int ny = -4; ny <= 4; ++ny)
    for (int nx = -4; nx <= 4; ++nx)
      for (int nz = -4; nz <= 4; ++nz) {
        const Vec3 c = d + box.image_offset(nx, ny, nz);
        const double c2 = dot(c, c);
        if (c2 < b.r2) {
          b.second2 = b.r2;
          b = {c, ny, c2, b.second2};
        } else if (c2 < b.second2) {
          b.second2 = c2;
        }
      }
  return b;
}

std::string key(int i, int j) { return std::to_string(i) + "," + std::to_string(j); }

// All pairs i < j with an image closer than cut(a_i, a_j), with the nearest
// image (positions wrapped first; the images ny ∈ {−1,0,1}, nx ∈ −2..2,
// nz ∈ {−1,0,1} contain every image closer than min(L)).
struct BrutePair {
  int i, j, ky;
  Vec3 d;
};
template <class Cut>
std::vector<BrutePair> brute_pairs(const LeesEdwardsBox& box, std::vector<Vec3> x, const std::vector<double>& a,
                                   Cut cut) {
  for (Vec3& p : x) box.wrap(p);
  std::vector<BrutePair> out;
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double c = cut(a[i], a[j]);
      const Vec3 d0 = x[j] - x[i];
      BrutePair best{i, j, 0, {}};
      double best2 = c * c;
      for (int ny = -1; ny <= 1; ++ny) {
        if (std::fabs(d0.y + ny * box.lengths().y) >= c) continue;
        for (int nx = -2; nx <= 2; ++nx)
          for (int nz = -1; nz <= 1; ++nz) {
            const Vec3 d = d0 + box.image_offset(nx, ny, nz);
            if (dot(d, d) < best2) {
              best = {i, j, ny, d};
              best2 = dot(d, d);
            }
          }
      }
      if (best2 < c * c) out.push_back(best);
    }
  return out;
}

struct Config {
  LeesEdwardsBox box;
  std::vector<Vec3> x;
  std::vector<double> a;
};

// Uniform random centres (overlaps allowed: the list is pure geometry) in a
// box of aspect (1.3, 1, 0.8) at nominal volume fraction phi, big enough for
// the list (min L ≥ 2·c_max).
Config make_config(const std::vector<double>& a, double phi, double hmax, std::uint64_t seed) {
  double vs = 0.0, amax = 0.0;
  for (double r : a) {
    vs += 4.0 / 3.0 * kPi * r * r * r;
    amax = std::max(amax, r);
  }
  const double s = std::max(std::cbrt(vs / phi / (1.3 * 0.8)), 1.01 * 4.0 * amax * (1.0 + 0.5 * hmax) / 0.8);
  Config c{LeesEdwardsBox(1.3 * s, s, 0.8 * s), {}, a};
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    c.x.push_back({U(g) * c.box.lengths().x, U(g) * c.box.lengths().y, U(g) * c.box.lengths().z});
  return c;
}
std::vector<double> radii_bidisperse(int n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::vector<double> a(n);
  for (double& r : a) r = g() % 2 ? 1.4 : 1.0;
  return a;
}
std::vector<double> radii_lognormal(int n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::lognormal_distribution<double> L(0.0, 0.3);
  std::vector<double> a(n);
  for (double& r : a) r = L(g);
  return a;
}
std::vector<double> radii_one_to_ten(int nsmall, int nbig) {
  const int n = nsmall + nbig;
  std::vector<double> a(n, 1.0);
  for (int k = 0; k < nbig; ++k) a[k * (n / nbig)] = 10.0;
  return a;
}

// interacting() equals brute force at c (pairs, separations, ky, gaps).
void expect_interacting_matches(const NeighborList& nl, const Config& c, const std::string& what) {
  const auto ref = brute_pairs(c.box, c.x, c.a, [&](double u, double v) { return nl.cutoff(u, v); });
  const auto got = nl.interacting(c.box, c.x, c.a);
  ASSERT_EQ(got.size(), ref.size()) << what;
  const double tol = 1e-11 * c.box.max_length();
  for (std::size_t k = 0; k < ref.size(); ++k) {
    ASSERT_EQ(key(got[k].i, got[k].j), key(ref[k].i, ref[k].j)) << what;
    // Positions here are primary-box ones, as in the brute force, so ky agrees.
    EXPECT_EQ(got[k].ky, ref[k].ky) << what;
    EXPECT_NEAR(got[k].d.x, ref[k].d.x, tol) << what;
    EXPECT_NEAR(got[k].d.y, ref[k].d.y, tol) << what;
    EXPECT_NEAR(got[k].d.z, ref[k].d.z, tol) << what;
    EXPECT_NEAR(got[k].h, norm(ref[k].d) - c.a[ref[k].i] - c.a[ref[k].j], tol) << what;
  }
}

// Just after a build: the Verlet list equals brute force at c + skin, in
// (i, j) order, and interacting() equals brute force at c.
void expect_matches_brute(const NeighborList& nl, const Config& c, const std::string& what) {
  const double skin = nl.params().skin;
  const auto verlet = brute_pairs(c.box, c.x, c.a, [&](double u, double v) { return nl.cutoff(u, v) + skin; });
  ASSERT_EQ(nl.pairs().size(), verlet.size()) << what;
  for (std::size_t k = 0; k < verlet.size(); ++k)
    ASSERT_EQ(key(nl.pairs()[k].i, nl.pairs()[k].j), key(verlet[k].i, verlet[k].j)) << what;
  expect_interacting_matches(nl, c, what);
}

}  // namespace

TEST(LeesEdwardsBox, Validation) {
  EXPECT_THROW(LeesEdwardsBox(0.0, 1.0, 1.0), std::invalid_argument);
  try {
    LeesEdwardsBox(1.0, -2.0, 1.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Ly"), std::string::npos);
  }
  try {
    LeesEdwardsBox(1.0, 1.0, NAN);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("Lz"), std::string::npos);
  }
  LeesEdwardsBox b(2.0, 3.0, 4.0);
  EXPECT_THROW(b.set_strain(INFINITY), std::invalid_argument);
  EXPECT_DOUBLE_EQ(b.volume(), 24.0);
}

TEST(LeesEdwardsBox, ShiftIsStrainTimesLyModLx) {
  LeesEdwardsBox b(3.0, 2.0, 1.0);
  for (double g : kStrains) {
    b.set_strain(g);
    EXPECT_EQ(b.strain(), g);
    EXPECT_GE(b.shift(), 0.0);
    EXPECT_LT(b.shift(), 3.0);
    const double m = std::remainder(b.shift() - g * 2.0, 3.0);  // δ ≡ γ·Ly (mod Lx)
    EXPECT_NEAR(m, 0.0, 1e-12 * std::max(1.0, std::fabs(g))) << g;
  }
  b.set_strain(1.5);  // γ·Ly = Lx exactly: same lattice as zero strain
  EXPECT_EQ(b.shift(), 0.0);
  b.set_strain(-1e-300);
  EXPECT_LT(b.shift(), 3.0);
}

TEST(LeesEdwardsBox, MinImageMatchesBruteForce) {
  std::mt19937_64 g(7);
  std::uniform_real_distribution<double> U(-1.6, 1.6);
  const Vec3 shapes[] = {{1.0, 1.0, 1.0}, {3.0, 2.0, 1.5}, {1.2, 2.5, 2.0}, {2.0, 1.0, 3.0}};
  int n = 0;
  for (const Vec3& L : shapes)
    for (double s : kStrains) {
      LeesEdwardsBox box(L, s);
      for (int t = 0; t < 1000; ++t, ++n) {
        // Mostly generic separations, some near pairs, some exactly on half-box planes.
        Vec3 d{U(g) * L.x, U(g) * L.y, U(g) * L.z};
        if (t % 4 == 1) d = 0.2 * d;
        if (t % 8 == 3) d.x = (t % 16 == 3 ? 0.5 : -0.5) * L.x;
        if (t % 8 == 5) d.y = (t % 16 == 5 ? 0.5 : -0.5) * L.y;
        if (t % 8 == 7) d.z = 0.5 * L.z;
        const auto im = box.min_image(d);
        const Brute b = brute_image(box, d);
        ASSERT_NEAR(dot(im.d, im.d), b.r2, 1e-12 * dot(L, L)) << s;
        // Returned d is d + T(nx, ky, nz) for integers nx, nz.
        const Vec3 t3 = im.d - d;
        EXPECT_NEAR(t3.y, im.ky * L.y, 1e-12 * L.y);
        EXPECT_NEAR(std::remainder(t3.x - im.ky * box.shift(), L.x), 0.0, 1e-11 * L.x);
        EXPECT_NEAR(std::remainder(t3.z, L.z), 0.0, 1e-12 * L.z);
        EXPECT_LE(std::fabs(im.d.x), 0.5 * L.x * (1 + 1e-15));
        EXPECT_LE(std::fabs(im.d.z), 0.5 * L.z * (1 + 1e-15));
        if (b.second2 - b.r2 > 1e-9 * dot(L, L)) {  // unique nearest image
          EXPECT_EQ(im.ky, b.ky);
          EXPECT_NEAR(im.d.x, b.d.x, 1e-11 * L.x);
        }
        // Antisymmetry, also for exact half-box components.
        const auto mi = box.min_image(-d);
        if (b.second2 - b.r2 > 1e-9 * dot(L, L) || t % 8 == 3 || t % 8 == 7) {
          EXPECT_EQ(mi.d.x, -im.d.x);
          EXPECT_EQ(mi.d.y, -im.d.y);
          EXPECT_EQ(mi.d.z, -im.d.z);
          EXPECT_EQ(mi.ky, -im.ky);
        }
      }
    }
  EXPECT_EQ(n, 4 * 11 * 1000);
}

TEST(LeesEdwardsBox, WrapRoundTripAndVelocityRule) {
  std::mt19937_64 g(11);
  std::uniform_real_distribution<double> U(-5.0, 6.0);
  const double gd = 0.7;  // shear rate for the velocity check
  for (double s : kStrains) {
    LeesEdwardsBox box(2.5, 1.5, 1.75, s);
    const Vec3& L = box.lengths();
    for (int t = 0; t < 500; ++t) {
      const Vec3 x0{U(g) * L.x, U(g) * L.y, U(g) * L.z};
      Vec3 x = x0;
      const int k = box.wrap(x);
      EXPECT_GE(x.x, 0.0);
      EXPECT_LT(x.x, L.x);
      EXPECT_GE(x.y, 0.0);
      EXPECT_LT(x.y, L.y);
      EXPECT_GE(x.z, 0.0);
      EXPECT_LT(x.z, L.z);
      // x = x0 − T(mx, k, mz): the same point of the sheared lattice.
      EXPECT_NEAR(x0.y - x.y, k * L.y, 1e-12 * 8 * L.y);
      EXPECT_NEAR(std::remainder(x0.x - x.x - k * box.shift(), L.x), 0.0, 1e-11 * L.x);
      EXPECT_NEAR(std::remainder(x0.z - x.z, L.z), 0.0, 1e-12 * L.z);
      EXPECT_NEAR(norm(box.min_image(x - x0).d), 0.0, 1e-11 * L.x);
      // An affine velocity γ̇ y, corrected by −k γ̇ Ly, is the flow at the new position.
      EXPECT_NEAR(gd * x0.y - box.image_velocity_shift(k, gd), gd * x.y, 1e-11);
      Vec3 again = x;
      EXPECT_EQ(box.wrap(again), 0);
      EXPECT_EQ(again.x, x.x);
      EXPECT_EQ(again.y, x.y);
    }
    // Rounding edge: a tiny negative coordinate never lands on L.
    Vec3 e{-1e-18, -1e-18, -1e-18};
    box.wrap(e);
    EXPECT_LT(e.x, L.x);
    EXPECT_LT(e.y, L.y);
    EXPECT_LT(e.z, L.z);
    EXPECT_GE(e.y, 0.0);
  }
}

TEST(NeighborList, MatchesBruteForcePolydisperse) {
  NeighborParams p;
  p.h_max = 0.5;  // the engine's default (LubricationParams)
  p.skin = 0.3;
  struct Case {
    const char* name;
    std::vector<double> a;
    double phi;
  };
  const Case cases[] = {{"bidisperse 1:1.4", radii_bidisperse(900, 1), 0.5},
                        {"lognormal 0.3", radii_lognormal(900, 2), 0.4},
                        {"1:10", radii_one_to_ten(3000, 8), 0.3}};
  for (const Case& cs : cases) {
    Config c = make_config(cs.a, cs.phi, p.h_max, 3);
    for (double s : {0.0, 0.37, -0.81, 1e3 + 0.123}) {
      c.box.set_strain(s);
      NeighborList nl(p);
      nl.build(c.box, c.x, c.a);
      expect_matches_brute(nl, c, std::string(cs.name) + " strain " + std::to_string(s));
      EXPECT_GT(nl.stats().pairs, 0u);
    }
  }
}

TEST(NeighborList, SameListForAnyCellWidthAndDeterministic) {
  Config c = make_config(radii_lognormal(700, 5), 0.45, 0.5, 9);
  c.box.set_strain(0.61);
  std::vector<VerletPair> ref;
  std::vector<NearPair> ref_near;
  for (double w : {0.0, 0.4, 1.1, 2.9, 6.0, 1e3}) {  // 1e3: one cell in every direction
    NeighborParams p;
    p.h_max = 0.5;  // the engine's default (LubricationParams)
    p.skin = 0.25;
    p.cell_width = w;
    NeighborList nl(p);
    nl.build(c.box, c.x, c.a);
    if (w == 1e3) {
      EXPECT_EQ(nl.stats().cells[0] * nl.stats().cells[1] * nl.stats().cells[2], 1);
    }
    const auto near = nl.interacting(c.box, c.x, c.a);
    if (w == 0.0) {
      expect_matches_brute(nl, c, "auto width");
      ref = nl.pairs();
      ref_near = near;
      for (std::size_t k = 0; k < ref.size(); ++k) {
        EXPECT_LT(ref[k].i, ref[k].j);
        if (k) {
          EXPECT_TRUE(ref[k - 1].i < ref[k].i || (ref[k - 1].i == ref[k].i && ref[k - 1].j < ref[k].j));
        }
      }
      continue;
    }
    ASSERT_EQ(nl.pairs().size(), ref.size()) << w;
    for (std::size_t k = 0; k < ref.size(); ++k) ASSERT_EQ(key(nl.pairs()[k].i, nl.pairs()[k].j), key(ref[k].i, ref[k].j));
    ASSERT_EQ(near.size(), ref_near.size());
    for (std::size_t k = 0; k < near.size(); ++k) {  // bitwise
      EXPECT_EQ(near[k].d.x, ref_near[k].d.x);
      EXPECT_EQ(near[k].d.y, ref_near[k].d.y);
      EXPECT_EQ(near[k].d.z, ref_near[k].d.z);
      EXPECT_EQ(near[k].ky, ref_near[k].ky);
    }
  }
}

// Sheared sequence: affine advection + jitter, positions wrapped every step
// (or never), the list reused until needs_rebuild() says so; every
// interacting pair must be found at every step.
void sheared_sequence(double rate, double strain0, bool wrap, double jitter, int steps, int* rebuilds) {
  NeighborParams p;
  p.h_max = 0.5;  // the engine's default (LubricationParams)
  p.skin = 0.3;
  Config c = make_config(radii_bidisperse(420, 21), 0.45, p.h_max, 22);
  c.box.set_strain(strain0);
  std::mt19937_64 g(23);
  std::normal_distribution<double> N(0.0, jitter);
  NeighborList nl(p);
  nl.build(c.box, c.x, c.a);
  *rebuilds = 0;
  const double dg = rate;
  for (int step = 0; step < steps; ++step) {
    for (Vec3& x : c.x) {
      x.x += dg * x.y + N(g);  // x_new = x + Δγ·y e_x + noise
      x.y += N(g);
      x.z += N(g);
    }
    c.box.set_strain(c.box.strain() + dg);
    if (wrap)
      for (Vec3& x : c.x) c.box.wrap(x);
    if (nl.update(c.box, c.x, c.a)) ++*rebuilds;
    // Reference: all pairs by minimum image (min_image is checked above).
    const auto got = nl.interacting(c.box, c.x, c.a);
    std::size_t k = 0, found = 0;
    for (int i = 0; i < static_cast<int>(c.x.size()); ++i)
      for (int j = i + 1; j < static_cast<int>(c.x.size()); ++j) {
        const auto im = c.box.min_image(c.x[j] - c.x[i]);
        const double cut = nl.cutoff(c.a[i], c.a[j]);
        if (dot(im.d, im.d) >= cut * cut) continue;
        while (k < got.size() && (got[k].i < i || (got[k].i == i && got[k].j < j))) ++k;
        ASSERT_TRUE(k < got.size() && got[k].i == i && got[k].j == j)
            << "missed pair " << i << "," << j << " at step " << step << " strain " << c.box.strain();
        EXPECT_EQ(got[k].ky, im.ky);
        ++found;
      }
    ASSERT_EQ(found, got.size()) << step;
  }
}

TEST(NeighborList, ShearedSequenceNeverMissesAPair) {
  int rb = 0;
  sheared_sequence(0.006, 0.0, true, 0.004, 150, &rb);
  EXPECT_GT(rb, 1);
  EXPECT_LT(rb, 40);
  sheared_sequence(-0.006, 1e3 + 0.3, true, 0.004, 100, &rb);  // reversed shear at large strain
  EXPECT_GT(rb, 1);
  sheared_sequence(0.006, 0.0, false, 0.004, 60, &rb);  // positions never wrapped
  EXPECT_GT(rb, 0);
}

TEST(NeighborList, PureAffineFlowDoesNotTriggerEarly) {
  // The image shift moves by Δγ·Ly per step (here ≫ skin), but affine
  // motion only deforms each pair by Δγ·R: no rebuild for several steps.
  NeighborParams p;
  p.h_max = 0.5;  // the engine's default (LubricationParams)
  p.skin = 0.3;
  Config c = make_config(radii_bidisperse(400, 31), 0.45, p.h_max, 32);
  NeighborList nl(p);
  nl.build(c.box, c.x, c.a);
  const double dg = 0.01;  // Δδ = 0.01·Ly ≈ 0.15 per step
  int first = -1;
  for (int step = 0; step < 30 && first < 0; ++step) {
    for (Vec3& x : c.x) x.x += dg * x.y;
    c.box.set_strain(c.box.strain() + dg);
    for (Vec3& x : c.x) c.box.wrap(x);
    if (nl.needs_rebuild(c.x, c.box.strain())) {
      first = step;
    } else {
      expect_interacting_matches(nl, c, "affine step");
    }
  }
  // (σ(Γ) − 1)·c_max < skin ⇔ Γ < skin·(2c_max + skin)/(c_max·(c_max + skin)) = 0.1647
  // for c_max = 3.5, skin = 0.3: the 17th step (Γ = 0.17) is the first to trigger.
  EXPECT_EQ(first, 16);
}

TEST(NeighborList, SmallBoxesAndErrors) {
  NeighborParams p;
  p.h_max = 0.5;  // the engine's default (LubricationParams)
  p.skin = 0.5;
  NeighborList nl(p);
  // c_max = 2·1.4·1.25 = 3.5: min L must be ≥ 7.
  std::vector<double> a = radii_bidisperse(40, 41);
  a[0] = 1.4;
  std::mt19937_64 g(42);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (double Lmin : {7.0, 7.5, 9.0, 11.0}) {
    LeesEdwardsBox box(Lmin, Lmin * 1.05, Lmin * 1.1, 0.29);
    Config c{box, {}, a};
    for (std::size_t i = 0; i < a.size(); ++i) c.x.push_back({U(g) * Lmin, U(g) * Lmin, U(g) * Lmin});
    for (double w : {0.0, 3.0, 1.5})
      for (double s : {0.29, -3.7, 1e3}) {
        NeighborParams pw = p;
        pw.cell_width = w;
        NeighborList nw(pw);
        c.box.set_strain(s);
        nw.build(c.box, c.x, c.a);
        if (w == 3.0) {
          EXPECT_LE(nw.stats().cells[1], 3);
        }
        expect_matches_brute(nw, c, "small box L=" + std::to_string(Lmin) + " w=" + std::to_string(w));
      }
  }
  LeesEdwardsBox tiny(6.9, 8.0, 8.0);
  try {
    nl.build(tiny, std::vector<Vec3>(3), std::vector<double>(3, 1.4));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("box too small"), std::string::npos);
  }
  std::vector<double> bad(3, 1.0);
  bad[2] = 0.0;
  try {
    nl.build(LeesEdwardsBox(20, 20, 20), std::vector<Vec3>(3), bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radii[2]"), std::string::npos);
  }
  NeighborParams q;
  q.h_max = 0.5;  // the engine's default (LubricationParams)
  q.skin = -1.0;
  EXPECT_THROW(NeighborList{q}, std::invalid_argument);
  q.skin = 0.1;
  q.h_max = NAN;
  EXPECT_THROW(NeighborList{q}, std::invalid_argument);
  // 0 and 1 particle; a NaN position forces a rebuild, which then throws.
  LeesEdwardsBox big(20, 20, 20);
  nl.build(big, std::vector<Vec3>{}, std::vector<double>{});
  EXPECT_TRUE(nl.pairs().empty());
  nl.build(big, std::vector<Vec3>{{1, 2, 3}}, std::vector<double>{1.0});
  EXPECT_TRUE(nl.interacting(big, std::vector<Vec3>{{1, 2, 3}}, std::vector<double>{1.0}).empty());
  EXPECT_TRUE(nl.needs_rebuild(std::vector<Vec3>{{NAN, 2, 3}}, 0.0));
  EXPECT_TRUE(nl.needs_rebuild(std::vector<Vec3>{{1, 2, 3}, {4, 5, 6}}, 0.0));  // N changed
  EXPECT_FALSE(nl.needs_rebuild(std::vector<Vec3>{{1, 2, 3}}, 0.0));
}

TEST(NeighborList, TwoApproachingParticlesAcrossTheShearedBoundary) {
  // i near the bottom, j near the top; j's image one period down (ky = −1,
  // shifted by −δ in x) is just outside the list (R = c + skin + 0.01).  Both
  // move 0.22 towards each other: each alone is less than the skin, together
  // they are more, and the pair ends inside c.
  NeighborParams p;
  p.h_max = 0.5;  // the engine's default (LubricationParams)
  p.skin = 0.4;
  NeighborList nl(p);
  LeesEdwardsBox box(20.0, 20.0, 20.0, 0.3);
  const double c = nl.cutoff(1.0, 1.0), R0 = c + p.skin + 0.01;
  std::vector<Vec3> x{{5.0, 0.1, 5.0}, {5.0 + box.shift(), 0.1 - R0 + 20.0, 5.0}};
  const std::vector<double> a{1.0, 1.0};
  for (Vec3& q : x) box.wrap(q);
  nl.build(box, x, a);
  EXPECT_TRUE(nl.pairs().empty());
  x[0].y -= 0.22;
  x[1].y += 0.22;
  for (Vec3& q : x) box.wrap(q);  // x[0] crosses the bottom: wrap moves it up and shifts it by +δ
  ASSERT_TRUE(nl.update(box, x, a));
  const auto near = nl.interacting(box, x, a);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_NEAR(near[0].r, R0 - 0.44, 1e-12);
  EXPECT_NEAR(near[0].d.x, 0.0, 1e-12);
  EXPECT_EQ(near[0].ky, 0);  // both are now near the top
}

TEST(NeighborList, ThinBoxesInEachDirection) {
  // One direction barely above 2·c_max (its search window spans every cell),
  // the others large: the x-, y- (generic) and z-full search paths.
  NeighborParams p;
  p.h_max = 0.5;  // the engine's default (LubricationParams)
  p.skin = 0.5;
  const std::vector<double> a = radii_bidisperse(500, 51);
  std::mt19937_64 g(52);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const Vec3 shapes[] = {{7.2, 24.0, 20.0}, {24.0, 7.2, 20.0}, {20.0, 24.0, 7.2}};
  for (const Vec3& L : shapes)
    for (double w : {0.0, 1.0, 2.5}) {
      Config c{LeesEdwardsBox(L, 0.77), {}, a};
      for (std::size_t i = 0; i < a.size(); ++i) c.x.push_back({U(g) * L.x, U(g) * L.y, U(g) * L.z});
      NeighborParams pw = p;
      pw.cell_width = w;
      NeighborList nl(pw);
      nl.build(c.box, c.x, c.a);
      expect_matches_brute(nl, c, "thin box w=" + std::to_string(w));
    }
}
