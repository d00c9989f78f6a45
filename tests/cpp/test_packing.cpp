// Tests for src/engine/packing.hpp: exact phi, no overlaps (brute force over
// periodic images), composition, determinism, phi = 0.64 at N = 500, errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <string>

#include "engine/packing.hpp"
#include "polylub/single.hpp"

using namespace polylub::engine;
using polylub::Vec3;

namespace {

constexpr double kPi = 3.141592653589793238462643383279502884;

double volume_fraction(const PackingResult& r) {
  double v = 0;
  for (double a : r.radii) v += (4.0 * kPi / 3.0) * a * a * a;
  return v / (r.box[0] * r.box[1] * r.box[2]);
}

// Smallest h_ij / (a_i + a_j) over all pairs and all 27 periodic images,
// self-images included; also the smallest absolute gap.
std::pair<double, double> brute_force_min_gap(const PackingResult& r) {
  double hr = INFINITY, h = INFINITY;
  const std::size_t n = r.radii.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j)
      for (int sx = -1; sx <= 1; ++sx)
        for (int sy = -1; sy <= 1; ++sy)
          for (int sz = -1; sz <= 1; ++sz) {
            if (i == j && sx == 0 && sy == 0 && sz == 0) continue;
            const Vec3 d{r.positions[j].x - r.positions[i].x + sx * r.box[0], r.positions[j].y - r.positions[i].y + sy * r.box[1],
                         r.positions[j].z - r.positions[i].z + sz * r.box[2]};
            const double s = r.radii[i] + r.radii[j], g = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z) - s;
            h = std::min(h, g);
            hr = std::min(hr, g / s);
          }
  return {h, hr};
}

void expect_valid(const PackingResult& r, double phi, const PackingOptions& opt = {}) {
  EXPECT_NEAR(r.phi, phi, 1e-12);
  EXPECT_NEAR(volume_fraction(r), phi, 1e-12);
  for (const auto& p : r.positions) {
    EXPECT_TRUE(p.x >= 0 && p.x < r.box[0] && p.y >= 0 && p.y < r.box[1] && p.z >= 0 && p.z < r.box[2]);
  }
  const auto [h, hr] = brute_force_min_gap(r);
  EXPECT_GT(h, 0.0);
  EXPECT_GE(hr, opt.min_gap * (1 - 1e-6));
  EXPECT_NEAR(r.min_gap, h, 1e-12 * (1 + std::fabs(h)));
  EXPECT_NEAR(r.min_gap_rel, hr, 1e-12 * (1 + std::fabs(hr)));
}

template <class E>
void expect_throw_naming(const std::function<void()>& f, const std::string& name) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming '" << name << "'";
  } catch (const E& e) {
    const std::string m = e.what();
    EXPECT_TRUE(m.find(name + ":") != std::string::npos || m.find(name + ",") != std::string::npos) << m;
  }
}

double large_volume_fraction(const std::vector<double>& r, double large) {
  double vl = 0, v = 0;
  for (double a : r) {
    v += a * a * a;
    if (a == large) vl += a * a * a;
  }
  return vl / v;
}

}  // namespace

// (S3) against the tabulated volume of the unit sphere, 4.18879020478639098...
TEST(SphereVolume, UnitSphereAndSums) {
  EXPECT_NEAR(polylub::single::spheres_volume(1.0), 4.18879020478639098, 1e-14);
  EXPECT_NEAR(polylub::engine::packing_detail::sphere_volume({1.0, 2.0}), 9.0 * 4.18879020478639098, 1e-13);
}

// (S1), (S2), (S4) against Stokes's and Einstein's coefficients written out (6π = 18.8495559215387594,
// 8π = 25.1327412287183459, (20/3)π = 20.9439510239319549; the solvent 2μ), at μ = 0.7, a = 1.3.
TEST(SingleSphere, StokesEinsteinAndSolventCoefficients) {
  const double mu = 0.7, a = 1.3;
  EXPECT_NEAR(polylub::single::translational_drag(mu, a), 18.8495559215387594 * mu * a, 1e-13);
  EXPECT_NEAR(polylub::single::rotational_drag(mu, a), 25.1327412287183459 * mu * a * a * a, 1e-13);
  EXPECT_NEAR(polylub::single::einstein_stresslet(mu, a), 20.9439510239319549 * mu * a * a * a, 1e-13);
  EXPECT_EQ(polylub::single::solvent_stress_coefficient(mu), 1.4);
  // 2.5 φ: the Einstein viscosity, (20/3)π a³ / ((4/3)π a³) / 2 of the solvent's 2μ
  EXPECT_NEAR(polylub::single::einstein_stresslet(mu, a) / polylub::single::spheres_volume(a * a * a) /
                  polylub::single::solvent_stress_coefficient(mu), 2.5, 1e-14);
}

TEST(PackingRadii, BidisperseCountsMatchVolumeFraction) {
  for (std::size_t n : {10u, 101u, 500u, 4000u})
    for (double f : {0.0, 0.1, 0.5, 0.8, 1.0}) {
      const auto r = bidisperse_radii(n, 1.4, f);
      ASSERT_EQ(r.size(), n);
      std::size_t nl = 0;
      for (double a : r) {
        EXPECT_TRUE(a == 1.0 || a == 1.4);
        nl += a == 1.4;
      }
      const double got = large_volume_fraction(r, 1.4);
      // No other integer count of large spheres is closer to f.
      auto vf = [&](double k) { return k * 2.744 / (k * 2.744 + (static_cast<double>(n) - k)); };
      const double err = std::fabs(vf(static_cast<double>(nl)) - f);
      if (nl > 0) {
        EXPECT_LE(err, std::fabs(vf(static_cast<double>(nl) - 1) - f) + 1e-15);
      }
      if (nl < n) {
        EXPECT_LE(err, std::fabs(vf(static_cast<double>(nl) + 1) - f) + 1e-15);
      }
      if (n == 4000) {
        EXPECT_NEAR(got, f, 1e-3);
      }
    }
  EXPECT_EQ(bidisperse_radii(7, 1.0, 0.5), std::vector<double>(7, 1.0));
  const auto r = bidisperse_radii(500, 1.4, 0.5);
  EXPECT_EQ(r.front(), 1.0);  // small first, then large
  EXPECT_EQ(r.back(), 1.4);
}

TEST(PackingRadii, LognormalMeanTruncationDeterminism) {
  const auto r = lognormal_radii(20000, 0.3, 7);
  double mean = 0, lo = INFINITY, hi = 0;
  for (double a : r) {
    mean += a;
    lo = std::min(lo, a);
    hi = std::max(hi, a);
  }
  mean /= static_cast<double>(r.size());
  EXPECT_NEAR(mean, 1.0, 1e-12);
  EXPECT_LE(hi / lo, std::exp(2 * 3 * 0.3) * (1 + 1e-12));  // |ln a - median| <= 3 sigma
  double lm = 0;
  for (double a : r) lm += std::log(a);
  lm /= static_cast<double>(r.size());
  double var = 0;
  for (double a : r) var += (std::log(a) - lm) * (std::log(a) - lm);
  EXPECT_NEAR(std::sqrt(var / static_cast<double>(r.size())), 0.3 * 0.986, 0.01);  // 3-sigma truncated normal
  EXPECT_EQ(r, lognormal_radii(20000, 0.3, 7));
  EXPECT_NE(r, lognormal_radii(20000, 0.3, 8));
  EXPECT_EQ(lognormal_radii(5, 0.0, 1), std::vector<double>(5, 1.0));
  const auto wide = lognormal_radii(20000, 0.3, 7, 0.0);  // untruncated: the full normal in ln a
  ASSERT_EQ(wide.size(), 20000u);
  double wm = 0, wl = 0, wv = 0, beyond = 0;
  for (double a : wide) { wm += a; wl += std::log(a); }
  wm /= 20000.0;
  wl /= 20000.0;
  for (double a : wide) {
    wv += (std::log(a) - wl) * (std::log(a) - wl);
    beyond += std::fabs(std::log(a) - wl) > 3 * 0.3;
  }
  EXPECT_NEAR(wm, 1.0, 1e-12);
  EXPECT_NEAR(std::sqrt(wv / 20000.0), 0.3, 0.006);
  EXPECT_GT(beyond, 20.0);  // 0.27 % of a normal lies beyond 3 sigma: 54 expected, none when truncated
  EXPECT_LT(beyond, 100.0);
}

TEST(Packing, PhiExactAndNoOverlapsBidisperse) {
  const auto res = random_bidisperse_packing(400, 0.5, 1.4, 0.5, 3);
  ASSERT_EQ(res.positions.size(), 400u);
  std::vector<double> sorted = res.radii;  // the radii, renumbered (sort_spatially)
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(sorted, bidisperse_radii(400, 1.4, 0.5));
  EXPECT_DOUBLE_EQ(res.box[0], res.box[1]);
  EXPECT_DOUBLE_EQ(res.box[0], res.box[2]);
  EXPECT_NEAR(large_volume_fraction(res.radii, 1.4), 0.5, 5e-3);
  expect_valid(res, 0.5);
}

// The bidisperse generator is generate_packing renumbered along a Morton curve: the same spheres, numbered by
// the key of their centres in a grid of 1024 cells per axis, its bits interleaved x y z from the lowest (the key
// here built bit by bit, not by the masks of morton.hpp), ties by the original index.  Spheres close in number
// are then close in space: the mean distance between consecutive spheres is a few radii, against about a third
// of the box edge (about 0.48 L for uniform random points in the periodic box) in the generator's own order.
TEST(PackingOrder, RandomBidisperseIsTheGeneratedPackingInMortonOrder) {
  const auto res = random_bidisperse_packing(400, 0.5, 1.4, 0.5, 3);
  const auto raw = generate_packing(bidisperse_radii(400, 1.4, 0.5), 0.5, {1, 1, 1}, 3);
  auto key = [&](const Vec3& x) {
    const double c[3] = {x.x, x.y, x.z};
    std::uint64_t k = 0;
    for (int d = 0; d < 3; ++d) {
      double f = c[d] / raw.box[d];
      f -= std::floor(f);
      const auto cell = static_cast<std::uint64_t>(std::min(1023.0, f * 1024.0));
      for (int b = 0; b < 10; ++b) k |= ((cell >> b) & 1u) << (3 * b + d);
    }
    return k;
  };
  std::vector<std::size_t> o(raw.positions.size());
  for (std::size_t i = 0; i < o.size(); ++i) o[i] = i;
  std::stable_sort(o.begin(), o.end(), [&](std::size_t a, std::size_t b) { return key(raw.positions[a]) < key(raw.positions[b]); });
  ASSERT_EQ(res.positions.size(), o.size());
  double near = 0, far = 0;
  auto dist = [&](const Vec3& p, const Vec3& q) {
    double s = 0;
    const double d[3] = {p.x - q.x, p.y - q.y, p.z - q.z};
    for (int k = 0; k < 3; ++k) {
      const double t = d[k] - raw.box[k] * std::round(d[k] / raw.box[k]);
      s += t * t;
    }
    return std::sqrt(s);
  };
  for (std::size_t k = 0; k < o.size(); ++k) {
    EXPECT_EQ(res.positions[k].x, raw.positions[o[k]].x);
    EXPECT_EQ(res.positions[k].y, raw.positions[o[k]].y);
    EXPECT_EQ(res.positions[k].z, raw.positions[o[k]].z);
    EXPECT_EQ(res.radii[k], raw.radii[o[k]]);
    if (k > 0) {
      near += dist(res.positions[k], res.positions[k - 1]);
      far += dist(raw.positions[k], raw.positions[k - 1]);
    }
  }
  near /= static_cast<double>(o.size() - 1);
  far /= static_cast<double>(o.size() - 1);
  EXPECT_LT(near, 4.0);                // a few radii (the box edge is 11.5 here)
  EXPECT_GT(far, 0.4 * raw.box[0]);    // the generator's own order: random in space
}

TEST(Packing, LognormalOrthorhombicAndExplicitRadii) {
  const auto res = generate_packing(lognormal_radii(300, 0.3, 2), 0.6, {2.0, 1.0, 1.5}, 11);
  EXPECT_NEAR(res.box[0] / res.box[1], 2.0, 1e-14);
  EXPECT_NEAR(res.box[2] / res.box[1], 1.5, 1e-14);
  expect_valid(res, 0.6);
  // Explicit radii in other units (scale-free algorithm), with a larger min gap.
  PackingOptions opt;
  opt.min_gap = 1e-3;
  std::vector<double> r;
  for (int i = 0; i < 200; ++i) r.push_back(1e-3 * (1 + (i % 5) * 0.25));
  const auto ex = generate_packing(r, 0.55, {1, 1, 1}, 5, opt);
  EXPECT_EQ(ex.radii, r);
  expect_valid(ex, 0.55, opt);
}

TEST(Packing, SmallAndElongatedBoxesUseFewCells) {
  // 1 or 2 cells along an axis (N = 30), and an elongated box.
  expect_valid(random_bidisperse_packing(30, 0.45, 1.4, 0.5, 1), 0.45);
  expect_valid(generate_packing(bidisperse_radii(300, 1.4, 0.5), 0.58, {1.0, 1.0, 5.0}, 2), 0.58);
  const auto one = generate_packing({1.0}, 0.01);
  EXPECT_TRUE(std::isinf(one.min_gap));
  EXPECT_NEAR(one.phi, 0.01, 1e-15);
}

TEST(Packing, Reaches064AtN500) {
  const auto res = random_bidisperse_packing(500, 0.64, 1.4, 0.5, 0);
  expect_valid(res, 0.64);
  EXPECT_GT(res.iterations, 0u);
  EXPECT_GE(res.stages, 2u);
}

TEST(Packing, SameSeedBitIdenticalOtherSeedDifferent) {
  const auto a = random_bidisperse_packing(300, 0.6, 1.4, 0.5, 42);
  const auto b = random_bidisperse_packing(300, 0.6, 1.4, 0.5, 42);
  const auto c = random_bidisperse_packing(300, 0.6, 1.4, 0.5, 43);
  ASSERT_EQ(a.positions.size(), b.positions.size());
  EXPECT_EQ(0, std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(Vec3)));
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_NE(0, std::memcmp(a.positions.data(), c.positions.data(), a.positions.size() * sizeof(Vec3)));
}

TEST(Packing, UnreachablePhiThrowsNamingPhi) {
  try {
    random_bidisperse_packing(100, 0.80, 1.4, 0.5, 0);
    ADD_FAILURE() << "phi = 0.80 should not be reachable";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("phi = 0.8 cannot be reached"), std::string::npos) << m;
    EXPECT_NE(m.find("densest overlap-free state reached was phi = 0.6"), std::string::npos) << m;
    EXPECT_NE(m.find("Use phi <="), std::string::npos) << m;
  }
}

TEST(Packing, BadArgumentsNameTheArgument) {
  using IA = std::invalid_argument;
  expect_throw_naming<IA>([] { bidisperse_radii(0, 1.4, 0.5); }, "n");
  expect_throw_naming<IA>([] { bidisperse_radii(10, 0.5, 0.5); }, "size_ratio");
  expect_throw_naming<IA>([] { bidisperse_radii(10, NAN, 0.5); }, "size_ratio");
  expect_throw_naming<IA>([] { bidisperse_radii(10, INFINITY, 0.5); }, "size_ratio");
  expect_throw_naming<IA>([] { bidisperse_radii(10, 1.4, -0.1); }, "large_fraction");
  expect_throw_naming<IA>([] { bidisperse_radii(10, 1.4, 1.1); }, "large_fraction");
  expect_throw_naming<IA>([] { bidisperse_radii(10, 1.4, NAN); }, "large_fraction");
  expect_throw_naming<IA>([] { lognormal_radii(0, 0.3, 0); }, "n");
  expect_throw_naming<IA>([] { lognormal_radii(10, -0.1, 0); }, "sigma");
  expect_throw_naming<IA>([] { lognormal_radii(10, NAN, 0); }, "sigma");
  expect_throw_naming<IA>([] { explicit_radii({}); }, "radii");
  expect_throw_naming<IA>([] { explicit_radii({1.0, 0.0}); }, "radii");
  expect_throw_naming<IA>([] { explicit_radii({1.0, -2.0}); }, "radii");
  expect_throw_naming<IA>([] { explicit_radii({1.0, INFINITY}); }, "radii");
  expect_throw_naming<IA>([] { explicit_radii({NAN}); }, "radii");
  const auto r = bidisperse_radii(100, 1.4, 0.5);
  for (double phi : {0.0, 1.0, -0.2, 1.5, double(NAN)})
    expect_throw_naming<IA>([&] { generate_packing(r, phi); }, "phi");
  expect_throw_naming<IA>([&] { generate_packing(r, 0.5, {1.0, 0.0, 1.0}); }, "box_aspect");
  expect_throw_naming<IA>([&] { generate_packing(r, 0.5, {1.0, -1.0, 1.0}); }, "box_aspect");
  expect_throw_naming<IA>([&] { generate_packing({1.0, 1.0}, 0.5); }, "n");  // box smaller than 2 contacts
  expect_throw_naming<IA>([&] { generate_packing(r, 0.5, {1.0, 1.0, 100.0}); }, "box_aspect");
  PackingOptions bad;
  bad.min_gap = -1;
  expect_throw_naming<IA>([&] { generate_packing(r, 0.5, {1, 1, 1}, 0, bad); }, "min_gap");
}
