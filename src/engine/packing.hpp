// polylub engine: random non-overlapping periodic packings of unequal spheres.
//
// Radii generators (bidisperse, lognormal, explicit) and generate_packing(),
// which places spheres in an orthorhombic periodic box at an exact volume
// fraction phi.  Method (docs/packing.md): the box is sized for the target
// (so phi is exact), spheres start at random positions with radii shrunk to
// phi_start, and the radii are grown in stages s·a_i, s = (phi_stage/phi)^(1/3).
// After each growth step the harmonic overlap energy U = ½ Σ (d_ij − r_ij)²₊
// with d_ij = s (a_i + a_j)(1 + min_gap)(1 + margin) is minimised with FIRE 2.0
// on a Verlet list built from a periodic cell list.  A stage is accepted when
// no pair is closer than s (a_i + a_j)(1 + min_gap); a stage that jams or runs
// out of iterations is undone and retried with half the growth step, after a
// short thermal shake that lets the spheres rearrange.  The last stage has
// s = 1, so every surface gap of the result is h_ij >= min_gap·(a_i + a_j).
//
// Determinism: std::mt19937_64 with our own uniform/normal transforms, serial
// loops in a fixed order: the same inputs and seed give bit-identical output
// from the same build (floating-point contraction, e.g. -march with FMA, changes
// the last bits; -ffp-contract=off restores them).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "engine/morton.hpp"
#include "polylub/single.hpp"
#include "polylub/vec.hpp"

namespace polylub::engine {

struct PackingOptions {
  double min_gap = 1e-6;       // every h_ij >= min_gap·(a_i + a_j) in the result
  double phi_start = 0.3;      // density of the random start (min(phi, phi_start))
  double dphi = 0.02;          // initial growth step in phi; grows ×1.5 after easy stages
  double dphi_max = 0.05;      // largest growth step
  double dphi_min = 2e-4;      // below this step the packing counts as jammed
  std::size_t stage_iterations = 20000;   // FIRE steps allowed per stage
  std::size_t max_iterations = 2000000;   // FIRE + shaking steps allowed in all
  double skin = 0.3;           // Verlet skin, in units of the smallest radius
  double margin = 1e-3;        // relative inflation of contact distances while minimising
  std::size_t shake_steps = 1000;    // thermal MD steps before each retry of a rejected stage (0: none)
  double shake_temperature = 2e-3;   // its temperature, in units of k·a_min² (k: overlap stiffness)
};

struct PackingResult {
  std::vector<Vec3> positions;   // wrapped into [0, L)
  std::vector<double> radii;     // the input radii, same order (unless sort_spatially renumbered them)
  std::array<double, 3> box{};   // box lengths Lx, Ly, Lz
  double phi = 0;                // Σ (4/3)π a³ / (Lx Ly Lz)
  double min_gap = 0;            // smallest surface gap h_ij = r_ij − a_i − a_j (+inf if none found)
  double min_gap_rel = 0;        // smallest h_ij / (a_i + a_j)
  std::size_t iterations = 0;    // integration steps (FIRE and shaking), all stages
  std::size_t stages = 0;        // accepted stages
  std::size_t rejected_stages = 0;
};

// Thrown by generate_packing when phi cannot be reached; phi_reached is the densest
// overlap-free stage it got to (0 if none).
struct PackingError : std::runtime_error {
  PackingError(const std::string& what, double reached) : std::runtime_error(what), phi_reached(reached) {}
  double phi_reached;
};

namespace packing_detail {

inline double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

// Marsaglia's polar method; one deviate per call.
inline double normal01(std::mt19937_64& g) {
  for (;;) {
    const double u = 2 * uniform01(g) - 1, v = 2 * uniform01(g) - 1, s = u * u + v * v;
    if (s > 0 && s < 1) return u * std::sqrt(-2 * std::log(s) / s);
  }
}

inline std::string num(double x) {
  std::ostringstream o;
  o.precision(6);
  o << x;
  return o.str();
}

inline double sphere_volume(const std::vector<double>& a) {
  double v = 0;
  for (double r : a) v += r * r * r;
  return single::spheres_volume(v);
}

enum class Relax { clear, jammed, budget };

// Overlap relaxation of n spheres with contact distances c·(a_i + a_j).
class Packer {
 public:
  Packer(const std::vector<double>& a, const std::array<double, 3>& L, double skin)
      : a_(a), n_(a.size()), L_(L), skin_(skin), x_(n_), v_(n_), f_(n_), x0_(n_) {
    amax_ = *std::max_element(a.begin(), a.end());
  }
  std::vector<Vec3>& positions() { return x_; }
  // Minimise at contact distances c·(1 + margin)·(a_i + a_j); "clear" once no pair
  // is closer than c·(a_i + a_j).  (Minimising at c itself leaves overlaps that only
  // decay asymptotically and never reach exactly zero.)
  void set_contact_scale(double c, double margin) { c_ = c * (1 + margin); c_acc_ = c; rebuild(); }

  // Thermal shaking: velocity Verlet at kinetic temperature T (velocities rescaled
  // every step), letting the spheres rearrange before the quench.
  void shake(std::size_t steps, double T, std::mt19937_64& g) {
    constexpr double dt = 0.1;
    Vec3 mean{};
    for (auto& v : v_) { v = {normal01(g), normal01(g), normal01(g)}; mean += v; }
    mean = (1.0 / static_cast<double>(n_)) * mean;
    for (auto& v : v_) v -= mean;
    std::size_t n_over = 0;
    double max_over = 0;
    forces(n_over, max_over);
    for (std::size_t k = 0; k < steps; ++k) {
      double kin = 0;
      for (const auto& v : v_) kin += dot(v, v);
      const double lam = kin > 0 ? std::sqrt(3.0 * T * static_cast<double>(n_) / kin) : 0.0;
      double disp2 = 0;
      for (std::size_t i = 0; i < n_; ++i) {
        v_[i] = lam * v_[i] + (0.5 * dt) * f_[i];
        x_[i] += dt * v_[i];
        const Vec3 d = x_[i] - x0_[i];
        disp2 = std::max(disp2, dot(d, d));
      }
      if (4 * disp2 > skin_ * skin_) rebuild();
      forces(n_over, max_over);
      for (std::size_t i = 0; i < n_; ++i) v_[i] += (0.5 * dt) * f_[i];
    }
  }

  // FIRE 2.0 (Guénolé et al. 2020, semi-implicit Euler), unit masses and stiffness.
  Relax relax(std::size_t max_steps, std::size_t& steps) {
    constexpr double dt0 = 0.1, dt_max = 0.5, dt_min = 1e-3, f_inc = 1.1, f_dec = 0.5,
                     alpha0 = 0.1, f_alpha = 0.99, jam_tol = 1e-9;
    constexpr std::size_t n_delay = 5;
    std::fill(v_.begin(), v_.end(), Vec3{});
    double dt = dt0, alpha = alpha0;
    std::size_t n_pos = 0;
    for (std::size_t k = 0; k < max_steps; ++k, ++steps) {
      std::size_t n_over = 0;
      double max_over = 0;
      forces(n_over, max_over);
      if (n_over == 0) return Relax::clear;
      double P = 0, vv = 0, ff = 0, fmax2 = 0;
      for (std::size_t i = 0; i < n_; ++i) {
        P += dot(f_[i], v_[i]);
        const double fi = dot(f_[i], f_[i]);
        ff += fi;
        fmax2 = std::max(fmax2, fi);
      }
      // A force-balanced state with overlaps left is a jammed local minimum.
      if (fmax2 < jam_tol * jam_tol * max_over * max_over) return Relax::jammed;
      if (P > 0) {
        if (++n_pos > n_delay) { dt = std::min(dt * f_inc, dt_max); alpha *= f_alpha; }
      } else {
        n_pos = 0;
        dt = std::max(dt * f_dec, dt_min);
        alpha = alpha0;
        for (std::size_t i = 0; i < n_; ++i) { x_[i] -= (0.5 * dt) * v_[i]; v_[i] = Vec3{}; }
      }
      for (std::size_t i = 0; i < n_; ++i) { v_[i] += dt * f_[i]; vv += dot(v_[i], v_[i]); }
      const double mix = ff > 0 ? alpha * std::sqrt(vv / ff) : 0.0;
      double disp2 = 0;
      for (std::size_t i = 0; i < n_; ++i) {
        v_[i] = (1 - alpha) * v_[i] + mix * f_[i];
        x_[i] += dt * v_[i];
        const Vec3 d = x_[i] - x0_[i];
        disp2 = std::max(disp2, dot(d, d));
      }
      if (4 * disp2 > skin_ * skin_) rebuild();
    }
    return Relax::budget;
  }

  // Smallest h_ij and h_ij/(a_i + a_j) over all pairs (true radii, c ignored).
  std::pair<double, double> min_gaps() {
    const double inf = std::numeric_limits<double>::infinity();
    const double lmin = std::min({L_[0], L_[1], L_[2]});
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    for (double rc = 2 * amax_ + skin_; pairs.empty(); rc *= 2) {
      if (rc >= 0.5 * lmin) {  // very dilute: every pair, minimum image
        for (std::uint32_t i = 0; i < n_; ++i)
          for (std::uint32_t j = i + 1; j < n_; ++j) pairs.emplace_back(i, j);
        break;
      }
      build_pairs(rc, 0.0, rc, pairs);
    }
    double h = inf, hr = inf;
    for (const auto& [i, j] : pairs) {
      const double s = a_[i] + a_[j], g = norm(image(x_[j] - x_[i])) - s;
      h = std::min(h, g);
      hr = std::min(hr, g / s);
    }
    return {h, hr};
  }

  void wrap() {
    for (auto& p : x_)
      for (int k = 0; k < 3; ++k) {
        double& q = k == 0 ? p.x : k == 1 ? p.y : p.z;
        q -= L_[k] * std::floor(q / L_[k]);
        if (!(q < L_[k])) q = 0;  // q == L after rounding
      }
  }

 private:
  Vec3 image(Vec3 d) const {
    d.x -= L_[0] * std::nearbyint(d.x / L_[0]);
    d.y -= L_[1] * std::nearbyint(d.y / L_[1]);
    d.z -= L_[2] * std::nearbyint(d.z / L_[2]);
    return d;
  }

  void forces(std::size_t& n_over, double& max_over) {
    std::fill(f_.begin(), f_.end(), Vec3{});
    for (const auto& [i, j] : pairs_) {
      const Vec3 d = image(x_[j] - x_[i]);
      const double dc = c_ * (a_[i] + a_[j]), r2 = dot(d, d);
      if (r2 >= dc * dc) continue;
      const double r = std::sqrt(r2), over = dc - r;
      const Vec3 e = r > 0 ? (1.0 / r) * d : Vec3{1, 0, 0};
      f_[i] -= over * e;
      f_[j] += over * e;
      max_over = std::max(max_over, over);
      const double da = c_acc_ * (a_[i] + a_[j]);
      if (r2 < da * da) ++n_over;
    }
  }

  void rebuild() {
    wrap();
    x0_ = x_;
    build_pairs(2 * c_ * amax_ + skin_, c_, skin_, pairs_);
  }

  // All pairs i < j with minimum-image distance r < scale·(a_i + a_j) + extra, found with a
  // cell list whose cells are >= rc >= the largest such cutoff.
  void build_pairs(double rc, double scale, double extra, std::vector<std::pair<std::uint32_t, std::uint32_t>>& out) {
    out.clear();
    std::array<int, 3> nc{};
    for (int k = 0; k < 3; ++k) nc[k] = static_cast<int>(std::clamp(std::floor(L_[k] / rc), 1.0, 512.0));
    const std::size_t ncell = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
    auto &cell = cell_, &start = start_, &order = order_, &fill = fill_;
    cell.resize(n_);
    order.resize(n_);
    start.assign(ncell + 1, 0);
    for (std::size_t i = 0; i < n_; ++i) {
      const double q[3] = {x_[i].x, x_[i].y, x_[i].z};
      std::size_t id = 0;
      for (int k = 0; k < 3; ++k) {
        const int ck = std::min(nc[k] - 1, std::max(0, static_cast<int>(q[k] / L_[k] * nc[k])));
        id = id * nc[k] + ck;
      }
      cell[i] = static_cast<std::uint32_t>(id);
      ++start[id + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
    fill.assign(start.begin(), start.end() - 1);
    for (std::uint32_t i = 0; i < n_; ++i) order[fill[cell[i]]++] = i;
    // Distinct neighbour offsets per axis: {-1,0,1}, or {0,1} / {0} for 2 / 1 cells.
    std::array<std::vector<int>, 3> off;
    for (int k = 0; k < 3; ++k) off[k] = nc[k] >= 3 ? std::vector<int>{-1, 0, 1} : nc[k] == 2 ? std::vector<int>{0, 1} : std::vector<int>{0};
    for (std::uint32_t i = 0; i < n_; ++i) {
      const int cz = static_cast<int>(cell[i] % nc[2]), cy = static_cast<int>((cell[i] / nc[2]) % nc[1]),
                cx = static_cast<int>(cell[i] / nc[2] / nc[1]);
      for (int ox : off[0])
        for (int oy : off[1])
          for (int oz : off[2]) {
            const std::size_t cj = (static_cast<std::size_t>((cx + ox + nc[0]) % nc[0]) * nc[1] + (cy + oy + nc[1]) % nc[1]) * nc[2] +
                                  (cz + oz + nc[2]) % nc[2];
            for (std::uint32_t q = start[cj]; q < start[cj + 1]; ++q) {
              const std::uint32_t j = order[q];
              if (j <= i) continue;
              const Vec3 d = image(x_[j] - x_[i]);
              const double cut = scale * (a_[i] + a_[j]) + extra;
              if (dot(d, d) < cut * cut) out.emplace_back(i, j);
            }
          }
    }
  }

  const std::vector<double>& a_;
  std::size_t n_;
  std::array<double, 3> L_;
  double skin_, amax_ = 0, c_ = 1, c_acc_ = 1;
  std::vector<Vec3> x_, v_, f_, x0_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_;
  std::vector<std::uint32_t> cell_, start_, order_, fill_;  // cell-list scratch
};

}  // namespace packing_detail

// Explicit radii: returned unchanged once every radius is finite and > 0.
inline std::vector<double> explicit_radii(std::vector<double> radii) {
  if (radii.empty()) throw std::invalid_argument("radii: need at least one sphere (n >= 1)");
  if (radii.size() > 0x7fffffffu) throw std::invalid_argument("radii: at most 2^31 - 1 spheres");
  for (std::size_t i = 0; i < radii.size(); ++i)
    if (!(radii[i] > 0) || !std::isfinite(radii[i]))
      throw std::invalid_argument("radii: radius " + std::to_string(i) + " is " + packing_detail::num(radii[i]) +
                                  "; every radius must be finite and > 0");
  return radii;
}

// Bidisperse: small radius 1, large radius size_ratio (>= 1); large_fraction is the
// VOLUME fraction of large spheres.  The number of large spheres is the integer
// n_L (floor or ceiling of the exact f·n / (f + (1 − f) r³)) whose volume fraction
// is closest to large_fraction (ties: the smaller n_L).  Order: small first, then large.
inline std::vector<double> bidisperse_radii(std::size_t n, double size_ratio, double large_fraction) {
  using packing_detail::num;
  if (n < 1) throw std::invalid_argument("n: need at least one sphere (n >= 1)");
  if (!(size_ratio >= 1) || !std::isfinite(size_ratio))
    throw std::invalid_argument("size_ratio: must be finite and >= 1 (large/small radius), got " + num(size_ratio));
  if (!(large_fraction >= 0 && large_fraction <= 1))
    throw std::invalid_argument("large_fraction: volume fraction of large spheres must be in [0, 1], got " + num(large_fraction));
  const double r3 = size_ratio * size_ratio * size_ratio, f = large_fraction;
  const double exact = f * static_cast<double>(n) / (f + (1 - f) * r3);
  auto vf = [&](double nl) { return nl * r3 / (nl * r3 + (static_cast<double>(n) - nl)); };
  const double lo = std::floor(exact), hi = std::min(std::ceil(exact), static_cast<double>(n));
  const double nl = std::fabs(vf(hi) - f) < std::fabs(vf(lo) - f) ? hi : lo;
  const std::size_t n_large = static_cast<std::size_t>(nl);
  std::vector<double> r(n, 1.0);
  std::fill(r.end() - static_cast<std::ptrdiff_t>(n_large), r.end(), size_ratio);
  return r;
}

// Lognormal: ln a ~ N(0, sigma²), truncated to |ln a| <= truncate·sigma (truncate <= 0
// or inf: no truncation), then rescaled so that the number-mean radius is exactly 1.
inline std::vector<double> lognormal_radii(std::size_t n, double sigma, std::uint64_t seed, double truncate = 3.0) {
  using packing_detail::num;
  if (n < 1) throw std::invalid_argument("n: need at least one sphere (n >= 1)");
  if (!(sigma >= 0) || !std::isfinite(sigma)) throw std::invalid_argument("sigma: must be finite and >= 0, got " + num(sigma));
  if (std::isnan(truncate)) throw std::invalid_argument("truncate: must not be NaN");
  const double cut = truncate > 0 ? truncate : std::numeric_limits<double>::infinity();
  std::mt19937_64 g(seed);
  std::vector<double> r(n);
  double mean = 0;
  for (auto& a : r) {
    double z;
    do z = packing_detail::normal01(g); while (std::fabs(z) > cut);
    a = std::exp(sigma * z);
    mean += a;
  }
  mean /= static_cast<double>(n);
  for (auto& a : r) a /= mean;
  return r;
}

// Random non-overlapping packing in a periodic box with edge ratios box_aspect,
// scaled so that the volume fraction is exactly phi.  Throws std::invalid_argument
// for bad arguments and PackingError (a std::runtime_error) when phi cannot be reached.
inline PackingResult generate_packing(std::vector<double> radii, double phi, std::array<double, 3> box_aspect = {1, 1, 1},
                                      std::uint64_t seed = 0, const PackingOptions& opt = {}) {
  using packing_detail::num;
  radii = explicit_radii(std::move(radii));
  if (!(phi > 0 && phi < 1)) throw std::invalid_argument("phi: volume fraction must be in (0, 1), got " + num(phi));
  for (double b : box_aspect)
    if (!(b > 0) || !std::isfinite(b)) throw std::invalid_argument("box_aspect: edge ratios must be finite and > 0");
  if (!(opt.min_gap >= 0 && opt.min_gap < 0.1)) throw std::invalid_argument("options.min_gap: must be in [0, 0.1)");
  if (!(opt.phi_start > 0 && opt.phi_start < 1)) throw std::invalid_argument("options.phi_start: must be in (0, 1)");
  if (!(opt.dphi_min > 0 && opt.dphi >= opt.dphi_min && opt.dphi_max >= opt.dphi))
    throw std::invalid_argument("options.dphi: need 0 < dphi_min <= dphi <= dphi_max");
  if (!(opt.skin > 0) || opt.stage_iterations < 1) throw std::invalid_argument("options.skin / stage_iterations: must be > 0");
  if (!(opt.margin > 0 && opt.margin < 0.1)) throw std::invalid_argument("options.margin: must be in (0, 0.1)");
  if (!(opt.shake_temperature >= 0 && opt.shake_temperature < 1))
    throw std::invalid_argument("options.shake_temperature: must be in [0, 1)");

  const double amin = *std::min_element(radii.begin(), radii.end());
  const double amax = *std::max_element(radii.begin(), radii.end());
  const double vol = packing_detail::sphere_volume(radii);
  const double scale = std::cbrt(vol / phi / (box_aspect[0] * box_aspect[1] * box_aspect[2]));
  PackingResult res;
  for (int k = 0; k < 3; ++k) res.box[k] = box_aspect[k] * scale;
  const double lmin = std::min({res.box[0], res.box[1], res.box[2]});
  if (!(lmin > 4 * amax * (1 + opt.min_gap)))
    throw std::invalid_argument("n, box_aspect: the box edge " + num(lmin) + " at phi = " + num(phi) + " is not larger than twice the largest contact distance " +
                                num(4 * amax) + "; use more spheres (n) or a less elongated box_aspect");

  packing_detail::Packer pk(radii, res.box, opt.skin * amin);
  std::mt19937_64 g(seed);
  for (auto& p : pk.positions())
    p = {res.box[0] * packing_detail::uniform01(g), res.box[1] * packing_detail::uniform01(g), res.box[2] * packing_detail::uniform01(g)};

  const double c1 = 1 + opt.min_gap;
  double good = 0, next = std::min(phi, opt.phi_start), dphi = opt.dphi;
  std::vector<Vec3> saved = pk.positions();
  packing_detail::Relax last = packing_detail::Relax::clear;
  while (good < phi) {
    // Radii scale s = (phi_stage/phi)^(1/3); the last stage uses s = 1 exactly.
    pk.set_contact_scale(next == phi ? c1 : c1 * std::cbrt(next / phi), opt.margin);
    std::size_t steps = 0;
    const std::size_t left = opt.max_iterations - std::min(opt.max_iterations, res.iterations);
    if (res.rejected_stages > 0 && opt.shake_steps > 0) {  // retry after a jam: shake first
      const std::size_t k = std::min(opt.shake_steps, left);
      pk.shake(k, opt.shake_temperature * amin * amin, g);
      steps += k;
    }
    last = pk.relax(std::min(opt.stage_iterations, left - std::min(left, steps)), steps);
    res.iterations += steps;
    if (last == packing_detail::Relax::clear) {
      good = next;
      saved = pk.positions();
      ++res.stages;
      if (res.rejected_stages == 0 && 4 * steps < opt.stage_iterations) dphi = std::min(1.5 * dphi, opt.dphi_max);
    } else {  // undo, and from now on approach the jamming density by halving
      pk.positions() = saved;
      ++res.rejected_stages;
      dphi = 0.5 * (next - good);
    }
    const bool out_of_steps = res.iterations >= opt.max_iterations;
    if (good < phi && (dphi < opt.dphi_min || good == 0 || out_of_steps)) {
      const std::string why = last == packing_detail::Relax::jammed ? "the packing jammed" : "overlaps could not be removed within the iteration budget";
      if (good == 0)
        throw PackingError("generate_packing: phi = " + num(phi) + " cannot be reached: " + why + " already at the starting density phi = " +
                               num(next) + "; lower PackingOptions::phi_start or raise stage_iterations.",
                           0.0);
      throw PackingError(
          "generate_packing: phi = " + num(phi) + " cannot be reached: " + why + "; the densest overlap-free state reached was phi = " +
          num(good) + " after " + std::to_string(res.iterations) + " integration steps. Use phi <= " + num(good) +
          ", a wider size distribution, or raise PackingOptions::stage_iterations / max_iterations (densities near and above "
          "random close packing, ~0.64-0.66, need slow growth and may be unreachable).",
          good);
    }
    next = std::min(phi, good + dphi);
  }
  pk.wrap();
  res.positions = pk.positions();
  const auto [h, hr] = pk.min_gaps();
  res.min_gap = h;
  res.min_gap_rel = hr;
  res.radii = std::move(radii);
  res.phi = vol / (res.box[0] * res.box[1] * res.box[2]);
  return res;
}

// The spheres renumbered along a Morton curve of their centres (morton.hpp),
// positions and radii together: spheres that are close in space are close in
// memory, so that the engine's pair loops and the solver's rows stream through
// the caches at large N (docs/benchmarks.md, "Nineteenth session").  For the
// generators whose radii are drawn, not given (their order carries nothing).
inline void sort_spatially(PackingResult& r) {
  const std::vector<std::size_t> o = morton_order(Vec3{r.box[0], r.box[1], r.box[2]}, r.positions);
  std::vector<Vec3> x(o.size());
  std::vector<double> a(o.size());
  for (std::size_t k = 0; k < o.size(); ++k) {
    x[k] = r.positions[o[k]];
    a[k] = r.radii[o[k]];
  }
  r.positions = std::move(x);
  r.radii = std::move(a);
}

// Convenience for the Python Suspension.random(n, phi, size_ratio, large_fraction, seed), in spatial order.
inline PackingResult random_bidisperse_packing(std::size_t n, double phi, double size_ratio = 1.4, double large_fraction = 0.5,
                                               std::uint64_t seed = 0, const PackingOptions& opt = {}) {
  PackingResult r = generate_packing(bidisperse_radii(n, size_ratio, large_fraction), phi, {1, 1, 1}, seed, opt);
  sort_spatially(r);
  return r;
}

}  // namespace polylub::engine
