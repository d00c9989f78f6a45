// polylub engine: O(N) cell list + Verlet pair list under Lees–Edwards
// sliding images (conventions in box.hpp; criterion and proof in
// docs/engine_box_neighbors.md).
//
//  * Pair (i, j) interacts when its gap h = R − a_i − a_j < h_max·(a_i+a_j)/2,
//    i.e. R < c_ij = (a_i + a_j)(1 + h_max/2), R the minimum-image distance.
//  * The Verlet list holds every pair i < j (once) whose minimum-image distance
//    at the build was < c_ij + skin.  needs_rebuild() is conservative: while it
//    returns false no interacting pair can be missing (see the doc for proof).
//  * Any polydispersity: particles are ordered by (radius, index); the larger
//    one of a pair "owns" it and finds it by searching cells around itself out
//    to its own radius r_i = 2·a_i(1 + h_max/2) + skin ≥ c_ij + skin.  The cell
//    width is chosen from a cost model (it may be smaller than r_i: the search
//    spans the cells covering [x_i − r_i, x_i + r_i]), so a 1:10 mixture does
//    not pay for big cells full of small spheres.
//  * LE: the search window of the row of cells across the y boundary is
//    shifted by the image offset δ (and so spans one more column as needed).
//  * Any number of cells per direction (1 included): when a window would wrap
//    onto itself, the direction is searched in full with minimum-image
//    distances, so small boxes use the same code and never double count.
//    Required: min(Lx, Ly, Lz) ≥ 2·c_max (checked, std::invalid_argument
//    otherwise), which makes the interacting image of every pair unique, so a
//    pair is (i, j) and its separation is the minimum image.
//  * Storage is CSR (no fixed capacity, nothing can overflow).  Pairs are
//    sorted by (i, j): the list and everything derived from it are
//    bit-reproducible for given inputs, whatever the cell layout.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/box.hpp"
#include "engine/parallel.hpp"
#include "polylub/pair.hpp"
#include "polylub/vec.hpp"

namespace polylub::engine {

// The engine sets h_max and skin from the run's parameters (simulation.hpp,
// neighbor_params: the lubrication's h_max, the run's skin times the smallest
// radius); they have no defaults of their own.
struct NeighborParams {
  double h_max = 0.0;       // dimensionless interaction gap, h < h_max·(a_i+a_j)/2
  double skin = 0.0;        // Verlet skin, a length (units of the radii)
  double cell_width = 0.0;  // 0: automatic (cost model); > 0: target cell width
};

struct VerletPair {
  int i, j;  // i < j
};

// An interacting pair at the current positions: d = x_j − x_i + T(nx, ky, nz)
// (from i to j), r = |d|, h = r − a_i − a_j.  The image of j moves with
// u_j + ky·γ̇·Ly e_x.
struct NearPair {
  int i, j, ky;
  double r, h;
  Vec3 d;
};

struct NeighborStats {
  std::int64_t builds = 0;      // build() calls
  std::int64_t checks = 0;      // needs_rebuild() calls
  std::int64_t triggered = 0;   // needs_rebuild() calls that returned true
  std::int64_t candidates = 0;  // candidate partners examined in the last build
  std::size_t pairs = 0;        // Verlet pairs after the last build
  int cells[3] = {0, 0, 0};     // cells per direction in the last build
  double cell_width[3] = {0.0, 0.0, 0.0};
  double budget = 0.0;          // last (σ(Δγ) − 1)·c_max + d1 + d2 (rebuild when ≥ skin)
};

class NeighborList {
 public:
  explicit NeighborList(NeighborParams p = {}) : p_(p) {
    if (!(p.h_max >= 0.0) || !std::isfinite(p.h_max))
      throw std::invalid_argument("NeighborList: h_max must be finite and >= 0");
    if (!(p.skin >= 0.0) || !std::isfinite(p.skin))
      throw std::invalid_argument("NeighborList: skin must be finite and >= 0");
    if (!(p.cell_width >= 0.0) || !std::isfinite(p.cell_width))
      throw std::invalid_argument("NeighborList: cell_width must be finite and >= 0");
  }

  const NeighborParams& params() const noexcept { return p_; }
  // Interaction distance c_ij: the pair interacts when R < c_ij.
  double cutoff(double ai, double aj) const noexcept { return interaction_distance(ai, aj, p_.h_max); }  // pair.hpp
  const std::vector<VerletPair>& pairs() const noexcept { return pairs_; }
  const NeighborStats& stats() const noexcept { return stats_; }
  bool built() const noexcept { return built_; }

  // Builds the list at the box's current strain.  x: any representation
  // (wrapped or not); a: radii, fixed until the next build.
  void build(const LeesEdwardsBox& box, const Vec3* x, const double* a, std::size_t n) {
    double amax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!(a[i] > 0.0) || !std::isfinite(a[i]))
        throw std::invalid_argument("NeighborList::build: radii[" + std::to_string(i) + "] must be finite and > 0");
      if (!std::isfinite(x[i].x) || !std::isfinite(x[i].y) || !std::isfinite(x[i].z))
        throw std::invalid_argument("NeighborList::build: positions[" + std::to_string(i) + "] must be finite");
      amax = std::max(amax, a[i]);
    }
    if (n > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw std::invalid_argument("NeighborList::build: too many particles");
    cmax_ = cutoff(amax, amax);
    if (box.min_length() < 2.0 * cmax_)
      throw std::invalid_argument("NeighborList::build: box too small: min(Lx,Ly,Lz) = " +
                                  std::to_string(box.min_length()) + " < 2*(2*a_max*(1+h_max/2)) = " +
                                  std::to_string(2.0 * cmax_) + " (periodic images would not be unique)");
    box0_ = box;
    x0_.assign(x, x + n);
    n_ = n;
    built_ = true;
    ++stats_.builds;
    stats_.candidates = 0;
    pairs_.clear();
    if (n >= 2) bin_and_search(box, x, a);
    stats_.pairs = pairs_.size();
    stats_.budget = 0.0;
  }

  // Conservative: true unless every pair that interacts now (at `strain`,
  // same box lengths) is certainly in the list.  x in any representation
  // related to the build's by box.wrap() at the current strain.  Must be
  // called at least every step (a particle's non-affine displacement between
  // calls must stay below min(L)/2 − skin, trivially true in practice).
  bool needs_rebuild(const Vec3* x, std::size_t n, double strain) {
    ++stats_.checks;
    bool r = true;
    if (built_ && n == n_ && std::isfinite(strain)) {
      const double G = strain - box0_.strain();
      double d1 = 0.0, d2 = 0.0;  // the two largest |Δs_i|
      for (std::size_t i = 0; i < n; ++i) {
        // Δs: displacement in the frame convected by the strain increment G,
        // reduced on the lattice of the build (exact for |Δs| < min(L)/2).
        const Vec3 s{x[i].x - G * x[i].y, x[i].y, x[i].z};
        const double ds = norm(near_image(box0_, s - x0_[i]).d);
        if (!(ds <= d1)) {  // NaN lands here and forces a rebuild
          d2 = d1;
          d1 = ds;
        } else if (ds > d2) {
          d2 = ds;
        }
      }
      const double sigma = 0.5 * (std::fabs(G) + std::sqrt(G * G + 4.0));  // ‖I + G e_x e_y‖₂
      stats_.budget = (sigma - 1.0) * cmax_ + d1 + d2;
      const double tol = 1e-12 * box0_.max_length();
      r = !(stats_.budget < p_.skin - tol);
    }
    if (r) ++stats_.triggered;
    return r;
  }

  // Rebuilds if needed (or if the box lengths changed); true when it did.
  bool update(const LeesEdwardsBox& box, const Vec3* x, const double* a, std::size_t n) {
    const bool same = built_ && box.lengths().x == box0_.lengths().x && box.lengths().y == box0_.lengths().y &&
                      box.lengths().z == box0_.lengths().z;
    if (same && !needs_rebuild(x, n, box.strain())) return false;
    build(box, x, a, n);
    return true;
  }

  // The pairs of the list that interact now (R < c_ij), in list order, with
  // their minimum-image separations at the box's current strain.  With
  // threads > 1 the list is filtered in fixed chunks (kChunk pairs) that are
  // joined in order: the same output for any thread count.
  void interacting(const LeesEdwardsBox& box, const Vec3* x, const double* a, std::size_t n,
                   std::vector<NearPair>& out, int threads = 1) const {
    if (!built_ || n != n_) throw std::logic_error("NeighborList::interacting: list not built for these particles");
    if (box.lengths().x != box0_.lengths().x || box.lengths().y != box0_.lengths().y ||
        box.lengths().z != box0_.lengths().z)
      throw std::logic_error("NeighborList::interacting: box lengths changed since the build");
    auto filter = [&](std::size_t k0, std::size_t k1, std::vector<NearPair>& o) {
      for (std::size_t k = k0; k < k1; ++k) {
        const VerletPair& p = pairs_[k];
        const LeesEdwardsBox::Image im = near_image(box, x[p.j] - x[p.i]);
        const double r2 = dot(im.d, im.d), c = cutoff(a[p.i], a[p.j]);
        if (r2 < c * c) {
          const double r = std::sqrt(r2);
          o.push_back({p.i, p.j, im.ky, r, r - a[p.i] - a[p.j], im.d});
        }
      }
    };
    out.clear();
    const std::size_t m = pairs_.size(), nc = (m + kChunk - 1) / kChunk;
    if (threads <= 1 || nc <= 1 || m <= par_threshold()) {
      filter(0, m, out);
      return;
    }
    part_.resize(nc);
    par_for_work(nc, m, threads, [&](std::size_t c) {
      part_[c].clear();
      filter(c * kChunk, std::min(m, (c + 1) * kChunk), part_[c]);
    });
    std::vector<std::size_t> at(nc + 1, 0);
    for (std::size_t c = 0; c < nc; ++c) at[c + 1] = at[c] + part_[c].size();
    out.resize(at[nc]);
    par_for_work(nc, m, threads, [&](std::size_t c) { std::copy(part_[c].begin(), part_[c].end(), out.begin() + at[c]); });
  }

  // std::vector conveniences.
  void build(const LeesEdwardsBox& box, const std::vector<Vec3>& x, const std::vector<double>& a) {
    check_sizes(x, a);
    build(box, x.data(), a.data(), x.size());
  }
  bool needs_rebuild(const std::vector<Vec3>& x, double strain) { return needs_rebuild(x.data(), x.size(), strain); }
  bool update(const LeesEdwardsBox& box, const std::vector<Vec3>& x, const std::vector<double>& a) {
    check_sizes(x, a);
    return update(box, x.data(), a.data(), x.size());
  }
  std::vector<NearPair> interacting(const LeesEdwardsBox& box, const std::vector<Vec3>& x,
                                    const std::vector<double>& a) const {
    check_sizes(x, a);
    std::vector<NearPair> out;
    interacting(box, x.data(), a.data(), x.size(), out);
    return out;
  }

 private:
  // box.min_image(d), bit for bit, with a fast path for the common case:
  // every component well inside half a box (its rounding to the nearest image
  // is then 0 and reduce() exact) and the ky = ±1 images farther
  // (min_image's own stopping test, same expression).
  static LeesEdwardsBox::Image near_image(const LeesEdwardsBox& box, const Vec3& d) noexcept {
    const Vec3 L = box.lengths();
    const double ady = std::fabs(d.y), lb = L.y - ady;
    if (std::fabs(d.x) < 0.49 * L.x && std::fabs(d.z) < 0.49 * L.z && ady < 0.49 * L.y &&
        lb * lb + d.z * d.z > dot(d, d) + 1e-12 * L.y * L.y)
      return {d, 0};
    return box.min_image(d);
  }
  static void check_sizes(const std::vector<Vec3>& x, const std::vector<double>& a) {
    if (x.size() != a.size()) throw std::invalid_argument("NeighborList: positions and radii differ in length");
  }
  static int floor_int(double v) { return static_cast<int>(std::floor(v)); }
  static int floor_div(int q, int n) { return q >= 0 ? q / n : -((-q + n - 1) / n); }

  // Cell width from a cost model: Σ_i (cells searched) × (1 + particles per cell).
  double choose_width(const LeesEdwardsBox& box, const std::vector<double>& r, double max_cells) const {
    const Vec3& L = box.lengths();
    const double rmax = *std::max_element(r.begin(), r.end()), rmin = *std::min_element(r.begin(), r.end());
    const double rho = static_cast<double>(r.size()) / box.volume();
    const std::size_t stride = std::max<std::size_t>(1, r.size() / 4096);
    double best_w = box.max_length(), best_cost = std::numeric_limits<double>::infinity();
    for (double w = rmax; w >= 0.5 * rmin; w *= 0.85) {
      const double nx = std::max(1.0, std::floor(L.x / w)), ny = std::max(1.0, std::floor(L.y / w)),
                   nz = std::max(1.0, std::floor(L.z / w));
      if (nx * ny * nz > max_cells) break;
      const double wx = L.x / nx, wy = L.y / ny, wz = L.z / nz;
      double cost = 0.0;
      for (std::size_t i = 0; i < r.size(); i += stride)
        cost += std::min(2.0 * r[i] / wx + 1.0, nx) * std::min(2.0 * r[i] / wy + 1.0, ny) *
                std::min(2.0 * r[i] / wz + 1.0, nz);
      cost *= 1.0 + rho * wx * wy * wz;
      if (cost < best_cost) {
        best_cost = cost;
        best_w = w;
      }
    }
    return best_w;
  }

  void bin_and_search(const LeesEdwardsBox& box, const Vec3* x, const double* a) {
    const int n = static_cast<int>(n_);
    const Vec3& L = box.lengths();
    const double dlt = box.shift();
    std::vector<double> r(n_);
    for (int i = 0; i < n; ++i) r[i] = cutoff(a[i], a[i]) + p_.skin;
    const double max_cells = 8.0 * n + 64.0;
    double w = p_.cell_width > 0.0 ? p_.cell_width : choose_width(box, r, max_cells);
    int nc[3];
    for (;; w *= 1.25) {
      nc[0] = static_cast<int>(std::max(1.0, std::min(std::floor(L.x / w), max_cells)));
      nc[1] = static_cast<int>(std::max(1.0, std::min(std::floor(L.y / w), max_cells)));
      nc[2] = static_cast<int>(std::max(1.0, std::min(std::floor(L.z / w), max_cells)));
      if (static_cast<double>(nc[0]) * nc[1] * nc[2] <= max_cells) break;
    }
    const double wc[3] = {L.x / nc[0], L.y / nc[1], L.z / nc[2]};
    for (int d = 0; d < 3; ++d) {
      stats_.cells[d] = nc[d];
      stats_.cell_width[d] = wc[d];
    }
    const std::size_t ncell = static_cast<std::size_t>(nc[0]) * nc[1] * nc[2];
    const double wmax = std::max(wc[0], std::max(wc[1], wc[2]));

    // Counting sort into cells (stable: increasing index within a cell).
    std::vector<Vec3> xw(x, x + n_);
    std::vector<std::size_t> cell_of(n_), start(ncell + 1, 0);
    for (int i = 0; i < n; ++i) {
      box.wrap(xw[i]);
      const int cx = std::min(floor_int(xw[i].x / wc[0]), nc[0] - 1);
      const int cy = std::min(floor_int(xw[i].y / wc[1]), nc[1] - 1);
      const int cz = std::min(floor_int(xw[i].z / wc[2]), nc[2] - 1);
      cell_of[i] = (static_cast<std::size_t>(cz) * nc[1] + cy) * nc[0] + cx;
      ++start[cell_of[i] + 1];
    }
    for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    std::vector<int> idx(n_);
    std::vector<Vec3> xs(n_);
    std::vector<double> as(n_);
    for (int i = 0; i < n; ++i) {
      const std::size_t k = fill[cell_of[i]]++;
      idx[k] = i;
      xs[k] = xw[i];
      as[k] = a[i];
    }

    std::vector<int> stamp;  // generic path only
    std::vector<VerletPair> found;
    std::int64_t tests = 0;
    for (int kk = 0; kk < n; ++kk) {  // owners in cell order: neighbouring cells stay in cache
      const int i = idx[kk];
      const Vec3 xi = xs[kk];
      const double ai = as[kk], ri = r[i] + 1e-9 * wmax;  // margin for binning rounding
      // i owns (i, j) if (a_j, −j) < (a_i, −i); keeps it if d is inside the list cutoff.
      auto keep = [&](std::size_t k, double dx, double dy, double dz) {
        const double aj = as[k], c = cutoff(ai, aj) + p_.skin;
        const int j = idx[k];
        const bool own = (aj < ai) | ((aj == ai) & (j > i));  // branch-free: rarely taken together
        if (own & (dx * dx + dy * dy + dz * dz < c * c)) found.push_back({std::min(i, j), std::max(i, j)});
      };
      // Slots [k0, k1) (contiguous cells of one row), images at x_j + (ox, oy, oz);
      // xred/zred: the window covers the whole direction, reduce to the nearest image.
      auto scan = [&](std::size_t k0, std::size_t k1, double ox, double oy, double oz, bool xred, bool zred) {
        tests += static_cast<std::int64_t>(k1 - k0);
        for (std::size_t k = k0; k < k1; ++k) {
          const double dx = xred ? LeesEdwardsBox::reduce(xs[k].x + ox - xi.x, L.x) : xs[k].x + ox - xi.x;
          const double dz = zred ? LeesEdwardsBox::reduce(xs[k].z - xi.z, L.z) : xs[k].z + oz - xi.z;
          keep(k, dx, xs[k].y + oy - xi.y, dz);
        }
      };
      const int qlo = floor_int((xi.y - ri) / wc[1]), qhi = floor_int((xi.y + ri) / wc[1]);
      const bool generic = qhi - qlo + 1 >= nc[1];  // rows would repeat: per-cell, stamped, min image
      if (generic && stamp.empty()) stamp.assign(ncell, -1);
      const int zlo = floor_int((xi.z - ri) / wc[2]), zhi = floor_int((xi.z + ri) / wc[2]);
      const bool zfull = zhi - zlo + 1 >= nc[2];
      const int s0 = zfull ? 0 : zlo, s1 = zfull ? nc[2] - 1 : zhi;
      for (int q = qlo; q <= qhi; ++q) {
        const int ky = floor_div(q, nc[1]), cy = q - ky * nc[1];
        const double offx = ky * dlt, offy = ky * L.y;  // image of a row-q particle: x_j + (offx, offy, ·)
        const int plo = floor_int((xi.x - ri - offx) / wc[0]), phi = floor_int((xi.x + ri - offx) / wc[0]);
        const bool xfull = phi - plo + 1 >= nc[0];
        for (int sz = s0; sz <= s1; ++sz) {
          const int kz = floor_div(sz, nc[2]), cz = sz - kz * nc[2];
          const std::size_t base = (static_cast<std::size_t>(cz) * nc[1] + cy) * nc[0];
          if (generic) {
            for (int p = xfull ? 0 : plo; p <= (xfull ? nc[0] - 1 : phi); ++p) {
              const std::size_t c = base + static_cast<std::size_t>(p - floor_div(p, nc[0]) * nc[0]);
              if (stamp[c] == i) continue;
              stamp[c] = i;
              tests += static_cast<std::int64_t>(start[c + 1] - start[c]);
              for (std::size_t k = start[c]; k < start[c + 1]; ++k) {
                const Vec3 d = box.min_image(xs[k] - xi).d;
                keep(k, d.x, d.y, d.z);
              }
            }
          } else if (xfull) {
            scan(start[base], start[base + nc[0]], offx, offy, kz * L.z, true, zfull);
          } else {
            for (int p = plo; p <= phi;) {  // at most two runs of contiguous cells
              const int kx = floor_div(p, nc[0]), c0 = p - kx * nc[0], c1 = std::min(nc[0] - 1, phi - kx * nc[0]);
              scan(start[base + c0], start[base + c1 + 1], offx + kx * L.x, offy, kz * L.z, false, zfull);
              p += c1 - c0 + 1;
            }
          }
        }
      }
    }
    stats_.candidates = tests;

    // Sort by (i, j): bucket by i, then sort each bucket by j.
    std::vector<std::size_t> row(n_ + 1, 0);
    for (const VerletPair& pr : found) ++row[pr.i + 1];
    for (int i = 0; i < n; ++i) row[i + 1] += row[i];
    pairs_.resize(found.size());
    std::vector<std::size_t> pos(row.begin(), row.end() - 1);
    for (const VerletPair& pr : found) pairs_[pos[pr.i]++] = pr;
    for (int i = 0; i < n; ++i)
      std::sort(pairs_.begin() + row[i], pairs_.begin() + row[i + 1],
                [](const VerletPair& u, const VerletPair& v) { return u.j < v.j; });
  }

  NeighborParams p_;
  LeesEdwardsBox box0_{1.0, 1.0, 1.0};
  std::vector<Vec3> x0_;
  std::size_t n_ = 0;
  double cmax_ = 0.0;
  bool built_ = false;
  std::vector<VerletPair> pairs_;
  mutable std::vector<std::vector<NearPair>> part_;  // interacting(): the chunks' pairs
  NeighborStats stats_;
};

}  // namespace polylub::engine
