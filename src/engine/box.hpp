// polylub engine: orthorhombic periodic box with Lees–Edwards sliding images.
//
// Convention (cited by docs/engine_box_neighbors.md and the engine docs)
// ----------------------------------------------------------------------
// Simple shear v∞ = γ̇ y e_x: x is the flow direction, y the gradient, z the
// vorticity.  The primary box is [0,Lx) × [0,Ly) × [0,Lz), always
// orthorhombic.  Its periodic images are the translates by the lattice vectors
//
//     T(nx, ny, nz) = (nx·Lx + ny·δ,  ny·Ly,  nz·Lz),      nx, ny, nz ∈ ℤ,
//
// i.e. the row of boxes one period up in y (ny = +1) slides in +x by
// δ = γ·Ly, γ the accumulated strain.  Only δ mod Lx matters, so `shift()`
// returns δ mod Lx in [0, Lx) and every operation here uses that reduced
// value: results are equally accurate at strain 1e-3 and 1e3.  ("Sliding
// images", as in Lees & Edwards 1972; the lattice is the same as that of a
// deformed box with tilt δ, but positions are stored in the orthorhombic box.)
//
// Velocities.  The image with index ny moves, relative to the original, with
// ny·γ̇·Ly e_x (the flow difference across ny periods).  Hence
//  * `wrap(x)` returns k, the number of y-periods crossed (x_new = x_old −
//    T(mx, k, mz)); a stored lab-frame velocity of that particle must become
//    u − k·γ̇·Ly e_x (use `image_velocity_shift(k, γ̇)`), which keeps the
//    velocity relative to the local flow γ̇ y e_x unchanged;
//  * `min_image(x_j − x_i)` returns d = x_j − x_i + T(nx, ky, nz) and ky: the
//    image of j that is nearest to i moves with u_j + ky·γ̇·Ly e_x.
#pragma once

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "engine/flow.hpp"
#include "polylub/vec.hpp"

namespace polylub::engine {

class LeesEdwardsBox {
 public:
  // Minimum-image separation and the y-image index of the partner.
  struct Image {
    Vec3 d;
    int ky;
  };

  LeesEdwardsBox(double Lx, double Ly, double Lz, double strain = 0.0) : L_{Lx, Ly, Lz} {
    check_length(Lx, "Lx");
    check_length(Ly, "Ly");
    check_length(Lz, "Lz");
    set_strain(strain);
  }
  explicit LeesEdwardsBox(const Vec3& L, double strain = 0.0) : LeesEdwardsBox(L.x, L.y, L.z, strain) {}

  const Vec3& lengths() const noexcept { return L_; }
  double volume() const noexcept { return L_.x * L_.y * L_.z; }
  double min_length() const noexcept { return std::fmin(L_.x, std::fmin(L_.y, L_.z)); }
  double max_length() const noexcept { return std::fmax(L_.x, std::fmax(L_.y, L_.z)); }

  // Accumulated strain γ (any finite value, either sign); δ = γ·Ly mod Lx.
  void set_strain(double strain) {
    if (!std::isfinite(strain)) throw std::invalid_argument("LeesEdwardsBox: strain must be finite");
    strain_ = strain;
    double s = std::fmod(strain * L_.y, L_.x);  // exact given its inputs, |s| < Lx
    if (s < 0.0) s += L_.x;
    if (s >= L_.x) s = 0.0;  // s = −tiny rounds to Lx: the same lattice as s = 0
    shift_ = s;
  }
  double strain() const noexcept { return strain_; }
  // The flow whose images these are: simple shear v∞ = γ̇ y e_x at rate γ̇ (flow.hpp).
  static LinearFlow flow(double rate) noexcept { return {Sym3{0.0, 0.0, 0.0, 0.5, 0.0, 0.0}, Vec3{0.0, 0.0, -0.5}, rate}; }
  double shift() const noexcept { return shift_; }

  // Lattice vector T(nx, ny, nz) at the current strain.
  Vec3 image_offset(int nx, int ny, int nz) const noexcept {
    return {nx * L_.x + ny * shift_, ny * L_.y, nz * L_.z};
  }
  // x-velocity of the ny image relative to the original: ny·γ̇·Ly.
  double image_velocity_shift(int ny, double gamma_dot) const noexcept { return ny * gamma_dot * L_.y; }

  // Puts x into the primary box and returns k, the y-periods crossed
  // (x_new = x_old − T(mx, k, mz)).  The caller changes a stored lab-frame
  // x-velocity by −k·γ̇·Ly.  x must be finite (a non-finite component is
  // left as it is).
  int wrap(Vec3& x) const noexcept {
    const int k = wrap_coordinate(x.y, L_.y);
    x.x -= k * shift_;
    wrap_coordinate(x.x, L_.x);
    wrap_coordinate(x.z, L_.z);
    return k;
  }

  // True minimum image of d = x_j − x_i over all lattice vectors.  The
  // y-image is chosen first (ky0 = −round(d.y/Ly)); neighbouring y-images are
  // tried only while they could still be nearer, which happens only for
  // |d| ≳ Ly/2 (so it costs nothing for near pairs).  Components |d.x| ≤ Lx/2,
  // |d.z| ≤ Lz/2; |d.y| ≤ Ly/2 whenever |d| < min(L)/2, and then the image is
  // unique.  Rounding: std::round (half away from zero) is odd, so an exact
  // half-box component maps consistently and min_image(−d) = −min_image(d),
  // except for exact distance ties between two non-first y-images.  A
  // non-finite d gives a NaN d and ky = 0.
  Image min_image(const Vec3& d) const noexcept {
    const double dz = reduce(d.z, L_.z), fy = std::round(d.y / L_.y);
    if (!(std::fabs(fy) < 2e9) || !std::isfinite(d.x) || !std::isfinite(dz)) {  // non-finite or absurd input
      const double nan = std::numeric_limits<double>::quiet_NaN();
      return {{nan, nan, nan}, 0};
    }
    const int ky0 = -static_cast<int>(fy);
    Image best{candidate(d, ky0, dz), ky0};
    double best2 = dot(best.d, best.d);
    const double dy0 = best.d.y, ady0 = std::fabs(dy0);
    const double slack = 1e-12 * L_.y * L_.y;
    for (int s = 1;; ++s) {
      const double lb = s * L_.y - ady0;  // |d.y| of the images ky0 ± s is ≥ lb
      if (lb > 0.0 && lb * lb + dz * dz > best2 + slack) break;
      const int first = dy0 >= 0.0 ? -s : s;  // the nearer of the two in y first
      for (int ky : {ky0 + first, ky0 - first}) {
        const Vec3 c = candidate(d, ky, dz);
        const double c2 = dot(c, c);
        if (c2 < best2) {
          best = {c, ky};
          best2 = c2;
        }
      }
    }
    return best;
  }

  // Reduces v into [−L/2, L/2] (half away from zero at the boundary).
  static double reduce(double v, double L) noexcept { return v - L * std::round(v / L); }

 private:
  Vec3 candidate(const Vec3& d, int ky, double dz) const noexcept {
    return {reduce(d.x + ky * shift_, L_.x), d.y + ky * L_.y, dz};
  }

  // v → r ∈ [0, L) with v = k·L + r; returns k.  The result is never L
  // (a tiny negative v that rounds to L becomes 0 with k incremented).
  static int wrap_coordinate(double& v, double L) noexcept {
    if (v >= 0.0 && v < L) return 0;
    if (!(std::fabs(v / L) < 2e9)) return 0;  // non-finite or absurd: left as is
    int k = static_cast<int>(std::floor(v / L));
    double r = v - k * L;
    if (r < 0.0) {
      r += L;
      --k;
    }
    if (r >= L) {
      r -= L;
      ++k;
    }
    if (r < 0.0 || r >= L) r = 0.0;  // only for |r| at rounding level
    v = r;
    return k;
  }

  static void check_length(double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("LeesEdwardsBox: ") + name + " must be finite and > 0");
  }

  Vec3 L_;
  double strain_ = 0.0;
  double shift_ = 0.0;
};

}  // namespace polylub::engine
