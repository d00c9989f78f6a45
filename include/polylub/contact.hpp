// polylub: frictional contact and short-range repulsion between two spheres.
//
// Header-only, pure functions of the pair geometry, the pair velocities and a
// per-contact history that the caller (the engine) stores, one per pair i < j.
// Nothing here keeps state.  Laws, conventions and sources: docs/contact.md.
//
// Conventions (those of docs/physics.md §1 where they overlap):
//  - sphere 1 (radius a1, centre x1), sphere 2 (radius a2, centre x2);
//    n = (x2 − x1)/R is the unit normal from 1 to 2, R = |x2 − x1|,
//    h = R − a1 − a2 the surface gap (lengths in units of a), δ = −h the
//    overlap; the pair is in contact when h < 0;
//  - forces and torques are those exerted ON the spheres by the contact;
//    F2 = −F1 always (Newton's third law), torques about each own centre;
//  - velocities are lab-frame (the engine adds the Lees–Edwards image
//    velocity to the image sphere before calling);
//  - contact point: midway between the two surface points x1 + a1 n and
//    x2 − a2 n, i.e. at the lever arms l1 = a1 − δ/2 from x1 (along +n) and
//    l2 = a2 − δ/2 from x2 (along −n).  l1 + l2 = R exactly, which makes the
//    contact conserve angular momentum: T1 + T2 + x1×F1 + x2×F2 = 0.
//
// Sources:
//  - Cundall & Strack, Géotechnique 29, 47 (1979): tangential spring with a
//    Coulomb cap on the stored displacement;
//  - Luding, Granular Matter 10, 235 (2008): the displacement turned with
//    the pair into the new tangent plane at fixed magnitude; rolling spring;
//  - Mari, Seto, Morris & Denn, J. Rheol. 58, 1693 (2014): the critical load
//    model and the exponential repulsion F_R exp(−h/λ), constant in contact.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "vec.hpp"

namespace polylub::contact {

// --------------------------------------------------------------------------
// Parameters
// --------------------------------------------------------------------------
struct ContactParams {
  double kn = 1.0;        // normal spring, F_n = kn δ                           [F0/a]
  double kt = 0.0;        // tangential (Cundall–Strack) spring                   [F0/a]
  double gamma_n = 0.0;   // normal dashpot: force per unit normal approach speed [F0/(a·γ̇)]
  double gamma_t = 0.0;   // tangential dashpot of a sticking contact (implicit scheme, contact_implicit.hpp)
  double mu_s = 0.0;      // sliding (Coulomb) friction coefficient
  double mu_r = 0.0;      // rolling friction coefficient (0: no rolling friction)
  double kr = 0.0;        // rolling spring                                        [F0/a]
  double F_CL = 0.0;      // critical load: friction only while F_n > F_CL         [F0]
  double F_R = 0.0;       // repulsion amplitude, F = F_R exp(−h/λ_R)              [F0]
  double lambda_R = 0.02; // repulsion (Debye) length                              [a]
  // Coulomb cap above the critical load: μ F_n (false, the default) or
  // μ (F_n − F_CL) (true), the variant LF_DEM's `frictionlaw_criticalload` codes.
  bool critical_load_shifted = false;
  // Multiply the repulsion amplitude by the Derjaguin factor a1 a2/(a1 + a2),
  // as LF_DEM does for unequal spheres (then F_R is LF_DEM's amplitude).
  bool repulsion_derjaguin = false;
  // LF_DEM's contact model (../shared/spec/lfdem.md §1.3, §3.5, §4.2; explicit springs only):
  //  - mean_radius_springs: F_n = kn ā δ, F_t = kt ā ξ_t, F_r = kr ā ξ_r with ā = (a1 + a2)/2;
  //  - lubrication_dashpot: the dashpots are the lubrication blocks of form "lfdem" without their 1/ξ and
  //    ln(1/ξ) factors (contact_implicit.hpp, lubrication_dashpot), times γ_n (X_A) and γ_t (Y_A, Y_B, Y_C),
  //    on the lab velocities, with LF_DEM's torques a_i n×f of the affine motion (contact_term.hpp).
  bool mean_radius_springs = false;
  bool lubrication_dashpot = false;

  // Throws std::invalid_argument whose message starts with the field name.
  void validate() const {
    auto bad = [](const char* name, const char* rule, double v) {
      throw std::invalid_argument(std::string(name) + ": " + rule + ", got " + std::to_string(v));
    };
    auto nonneg = [&](const char* name, double v) {
      if (!(std::isfinite(v) && v >= 0)) bad(name, "must be finite and >= 0", v);
    };
    if (!(std::isfinite(kn) && kn > 0)) bad("kn", "normal contact stiffness must be finite and > 0", kn);
    nonneg("kt", kt);
    nonneg("gamma_n", gamma_n);
    nonneg("gamma_t", gamma_t);
    nonneg("mu_s", mu_s);
    nonneg("mu_r", mu_r);
    nonneg("kr", kr);
    nonneg("F_CL", F_CL);
    nonneg("F_R", F_R);
    if (!(std::isfinite(lambda_R) && lambda_R > 0)) bad("lambda_R", "repulsion length must be finite and > 0", lambda_R);
    if (mu_s > 0 && kt == 0) bad("kt", "must be > 0 when mu_s > 0 (a frictional contact needs a tangential spring)", kt);
    if (mu_r > 0 && kr == 0) bad("kr", "must be > 0 when mu_r > 0 (rolling friction needs a rolling spring)", kr);
  }
  bool sliding_friction() const noexcept { return mu_s > 0 && kt > 0; }
  // The factor of the springs of a pair: ā = (a1 + a2)/2 with mean_radius_springs, 1 otherwise.
  double spring_scale(double a1, double a2) const noexcept { return mean_radius_springs ? 0.5 * (a1 + a2) : 1.0; }
  bool rolling_friction() const noexcept { return mu_r > 0 && kr > 0; }
};

// Per-contact history, stored by the engine for each pair (i < j) in contact.
// A default-constructed history is a fresh contact.  Erase it when the
// contact opens (update_history returns false and resets it).
struct ContactHistory {
  Vec3 xi_t{};           // tangential spring stretch: displacement of 2's contact point relative to 1's
  Vec3 xi_r{};           // rolling spring stretch (Luding 2008)
  bool sliding = false;  // the last update hit the Coulomb cap
  Vec3 n{};              // normal at which xi_t, xi_r were last updated (zero: fresh)
};

struct ContactForces {
  Vec3 F1{}, T1{}, T2{};  // on sphere 1, torques on 1 and 2; force on sphere 2 is −F1
  double Fn = 0.0;        // elastic normal load kn δ ≥ 0 (the load of the friction law)
  double Fn_dashpot = 0.0;  // dashpot part of the normal force on 2 along n: −γ_n v_n
  bool in_contact = false;  // h < 0
  bool frictional = false;  // friction active: F_n > F_CL and μ_s or μ_r > 0
  bool sliding = false;     // |F_t| at the Coulomb cap μ_s F_load
};

// Geometry of a pair, computed once and shared by the force and history calls.
struct PairGeometry {
  double a1 = 0, a2 = 0;  // radii
  Vec3 n{};               // unit normal from 1 to 2
  double h = 0;           // gap R − a1 − a2
  double l1 = 0, l2 = 0;  // lever arms of the contact point, a_i − δ/2 (a_i when h ≥ 0)
  double q = 0;           // reduced radius a1 a2/(a1 + a2), the rolling lever arm
  double delta() const noexcept { return h < 0 ? -h : 0.0; }
};

inline PairGeometry pair_geometry(double a1, double a2, const Vec3& n, double h) noexcept {
  PairGeometry g;
  g.a1 = a1;
  g.a2 = a2;
  g.n = n;
  g.h = h;
  const double half = 0.5 * g.delta();
  g.l1 = a1 - half;
  g.l2 = a2 - half;
  g.q = a1 * a2 / (a1 + a2);
  return g;
}
// r = x2 − x1 (minimum image across the Lees–Edwards boundary); |r| > 0.
inline PairGeometry pair_geometry(double a1, double a2, const Vec3& r) noexcept {
  const double R = norm(r);
  return pair_geometry(a1, a2, (1.0 / R) * r, R - a1 - a2);
}

// Relative kinematics at the contact, from the solved (lab-frame) velocities.
struct ContactKinematics {
  Vec3 v_slip{};      // tangential velocity of 2's contact point relative to 1's
  Vec3 v_roll{};      // rolling velocity q (ω1 − ω2)×n (Luding 2008)
  double v_n = 0.0;   // normal separation speed n·(U2 − U1) (> 0 opening)
  double spin = 0.0;  // mean spin about n, ½(ω1 + ω2)·n: rotates the spring frame
};

inline ContactKinematics contact_kinematics(const PairGeometry& g, const Vec3& U1, const Vec3& w1, const Vec3& U2,
                                            const Vec3& w2) noexcept {
  ContactKinematics k;
  // v_c2 − v_c1 = U2 + ω2×(−l2 n) − U1 − ω1×(l1 n), projected on the tangent plane.
  const Vec3 dv = (U2 + cross(w2, (-g.l2) * g.n)) - (U1 + cross(w1, g.l1 * g.n));
  k.v_slip = tangential(g.n, dv);
  k.v_roll = g.q * cross(w1 - w2, g.n);
  k.v_n = dot(g.n, U2 - U1);
  k.spin = 0.5 * dot(w1 + w2, g.n);
  return k;
}

// --------------------------------------------------------------------------
// Friction law
// --------------------------------------------------------------------------
// The load that sets the Coulomb caps, or 0 when friction is off.  Critical
// load model (Mari, Seto, Morris & Denn, J. Rheol. 58, 1693 (2014)): friction
// acts only while the normal contact force exceeds F_CL; below, the contact is
// frictionless.  Above: μ F_n, or μ (F_n − F_CL) with critical_load_shifted.
inline double friction_load(const ContactParams& p, double Fn) noexcept {
  if (!(Fn > p.F_CL)) return 0.0;
  return p.critical_load_shifted ? Fn - p.F_CL : Fn;
}

namespace detail {
constexpr double kSlideTol = 1e-12;  // |F_t| ≥ (1 − tol) cap counts as sliding

// Coulomb cap of a spring force k ξ at `cap`: returns the capped force.
inline Vec3 capped(const Vec3& f, double cap, bool& at_cap) noexcept {
  const double m = norm(f);
  at_cap = cap > 0 && m >= (1.0 - kSlideTol) * cap;
  return m > cap ? (cap / m) * f : f;
}

// Rotation of the tangent vector x from the plane ⟂ a to the plane ⟂ b
// (a, b unit) by the minimal rotation taking a to b (Rodrigues), then about b
// by the angle psi.  |x| is kept and the result is exactly tangent to b.
inline Vec3 carry(const Vec3& x, const Vec3& a, const Vec3& b, double psi) noexcept {
  const double mag = norm(x);
  if (mag == 0.0) return x;
  const Vec3 v = cross(a, b);
  const double c = dot(a, b);
  Vec3 y;
  if (c > -0.5) {
    y = c * x + cross(v, x) + (dot(v, x) / (1.0 + c)) * v;  // R(a→b) x
  } else {
    y = x;  // flip by more than 120° in one step: fall back to projection (Luding 2008)
  }
  if (psi != 0.0) y = std::cos(psi) * y + std::sin(psi) * cross(b, y);
  y = tangential(b, y);  // remove round-off
  const double m = norm(y);
  return m > 0 ? (mag / m) * y : Vec3{};
}
}  // namespace detail

// --------------------------------------------------------------------------
// Contact force
// --------------------------------------------------------------------------
// Forces and torques of the contact for the stored history (pure: the
// history is not changed; update_history keeps it capped, and the same cap is
// applied here so that a history carried to a new geometry is never over the
// limit).  v_n = n·(U2 − U1) feeds the normal dashpot; an engine that puts γ_n
// into its implicit resistance matrix (R11 = R22 += γ_n nn, R12 = R21 −= γ_n nn
// on the translational block) passes v_n = 0 instead.  The dashpot never
// enters the friction law, so both choices give the same friction.
//
//   normal     F2_n = (kn δ − γ_n v_n) n              (Hookean, repulsive)
//   tangential F1_t = +kt ξ_t, F2_t = −kt ξ_t,  |F_t| ≤ μ_s F_load
//                                                      (Cundall & Strack 1979)
//   torques    T1 = (l1 n)×F1_t + T_r,  T2 = (−l2 n)×F2_t − T_r
//   rolling    F_r = −kr ξ_r, |F_r| ≤ μ_r F_load, T_r = q n×F_r   (Luding 2008)
inline ContactForces contact_force(const ContactParams& p, const PairGeometry& g, const ContactHistory& hist,
                                   double v_n = 0.0) noexcept {
  ContactForces out;
  if (!(g.h < 0)) return out;
  out.in_contact = true;
  const double delta = -g.h;
  const double sc = p.spring_scale(g.a1, g.a2);
  out.Fn = sc * p.kn * delta;
  out.Fn_dashpot = -p.gamma_n * v_n;
  Vec3 F1 = (-(out.Fn + out.Fn_dashpot)) * g.n;
  const double load = friction_load(p, out.Fn);
  out.frictional = load > 0 && (p.sliding_friction() || p.rolling_friction());
  if (load > 0 && p.sliding_friction()) {
    bool at_cap = false;
    const Vec3 Ft1 = detail::capped((sc * p.kt) * tangential(g.n, hist.xi_t), p.mu_s * load, at_cap);
    out.sliding = at_cap;
    F1 += Ft1;
    out.T1 = cross(g.l1 * g.n, Ft1);
    out.T2 = cross((-g.l2) * g.n, -Ft1);
  }
  if (load > 0 && p.rolling_friction()) {
    bool at_cap = false;
    const Vec3 Fr = detail::capped((-sc * p.kr) * tangential(g.n, hist.xi_r), p.mu_r * load, at_cap);
    const Vec3 Tr = g.q * cross(g.n, Fr);
    out.T1 += Tr;
    out.T2 -= Tr;
  }
  out.F1 = F1;
  return out;
}

// --------------------------------------------------------------------------
// Repulsion (electrostatic double layer; Mari, Seto, Morris & Denn 2014)
// --------------------------------------------------------------------------
// Magnitude f = F_R exp(−h/λ_R) for h > 0 and F_R for h ≤ 0 (continuous at
// h = 0), times a1 a2/(a1 + a2) with repulsion_derjaguin.  It pushes the
// spheres apart: force on 1 is −f n, on 2 is +f n; no torque.  The cut-off is
// the engine's (the pair list's h_max).
inline double repulsion_magnitude(const ContactParams& p, const PairGeometry& g) noexcept {
  if (p.F_R == 0.0) return 0.0;
  const double f = g.h > 0 ? p.F_R * std::exp(-g.h / p.lambda_R) : p.F_R;
  return p.repulsion_derjaguin ? g.q * f : f;
}
inline Vec3 repulsive_force(const ContactParams& p, const PairGeometry& g) noexcept {
  return (-repulsion_magnitude(p, g)) * g.n;  // on sphere 1
}

// --------------------------------------------------------------------------
// History update (after the velocities of the step are solved)
// --------------------------------------------------------------------------
// g_new: the geometry after the move; kin: the kinematics of the solved
// velocities (contact_kinematics at the geometry where they were solved).
//  1. h_new ≥ 0: the contact opened; the history is reset and false returned
//     (the engine erases it; a later contact starts afresh from ξ = 0).
//  2. carry ξ_t, ξ_r from the old tangent plane (hist.n) into the new one
//     (⟂ g_new.n), keeping their magnitude (Luding 2008: the spring is
//     turned with the pair).  We turn it by the minimal rotation hist.n →
//     g_new.n, plus the mean spin ½(ω1+ω2)·n dt about n; this equals Luding's
//     projection-and-rescale to O(dt²) and is exact for a rigid rotation
//     about an axis ⟂ n (for a general rigid rotation, to O(dt³) per step).
//  3. add the tangential displacements v_slip dt, v_roll dt (projected ⟂ n).
//  4. friction law at the new load F_n = kn δ_new (or `load` ≥ 0 when given:
//     the implicit scheme's end-of-step load kn (δ − dt v_n), which is what
//     the solve balanced, contact_implicit.hpp; then `slid` ≥ 0 is the
//     solve's verdict: 1, the contact slid and its stretch is put on the cap,
//     ξ_t = μ_s F_load ŝ/kt (Cundall & Strack 1979); 0, it stuck, and the cap
//     only removes round-off): below the critical load
//     (friction_load = 0) both springs are reset to zero (frictionless
//     contact, Mari et al. 2014); above, each is capped at sliding,
//     |ξ_t| ≤ μ_s F_load/kt and |ξ_r| ≤ μ_r F_load/kr (Cundall & Strack 1979):
//     the stretch is rescaled, keeping its direction.
inline bool update_history(const ContactParams& p, ContactHistory& hist, const PairGeometry& g_new,
                           const ContactKinematics& kin, double dt, double load_end = -1.0,
                           int slid = -1) noexcept {
  if (!(g_new.h < 0)) {
    hist = ContactHistory{};
    return false;
  }
  const Vec3 n = g_new.n;
  const bool fresh = dot(hist.n, hist.n) == 0.0;
  const double psi = kin.spin * dt;
  Vec3 xt = fresh ? tangential(n, hist.xi_t) : detail::carry(hist.xi_t, hist.n, n, psi);
  Vec3 xr = fresh ? tangential(n, hist.xi_r) : detail::carry(hist.xi_r, hist.n, n, psi);
  xt += dt * tangential(n, kin.v_slip);
  xr += dt * tangential(n, kin.v_roll);

  const double sc = p.spring_scale(g_new.a1, g_new.a2);
  const double load = friction_load(p, load_end >= 0.0 ? load_end : sc * p.kn * g_new.delta());
  hist.sliding = false;
  if (load > 0 && p.sliding_friction()) {
    const double cap = p.mu_s * load / (sc * p.kt);
    const double m = norm(xt);
    if (m > cap || (slid == 1 && m > 0.0)) {
      xt = (cap / m) * xt;
      hist.sliding = slid < 0 || slid == 1;
    }
  } else {
    xt = Vec3{};
  }
  if (load > 0 && p.rolling_friction()) {
    const double cap = p.mu_r * load / (sc * p.kr);
    const double m = norm(xr);
    if (m > cap) xr = (cap / m) * xr;
  } else {
    xr = Vec3{};
  }
  hist.xi_t = xt;
  hist.xi_r = xr;
  hist.n = n;
  return true;
}

// --------------------------------------------------------------------------
// Stress: pair virial
// --------------------------------------------------------------------------
// Virial of one pair, W = −r ⊗ F2, with r = x2 − x1 (the centre-to-centre
// vector across the Lees–Edwards images, as for n) and F2 = −F1 the force on
// sphere 2 (contact or repulsion).  Equivalently −(x1⊗F1 + x2⊗F2).  The
// engine sums W over pairs and divides by the box volume V: σ += ΣW / V.
// A compressed contact (F2 = +kn δ n) gives tr W = −R kn δ < 0, so its
// pressure Π = −tr σ/3 is positive.  With tangential forces W is not
// symmetric; its symmetric part is returned (the antisymmetric part is
// balanced by the torques in the inertialess balance and is not reported).
inline Sym3 pair_virial_sym(const Vec3& r, const Vec3& F2) noexcept {
  return -0.5 * sym_dyad2(r, F2);
}

}  // namespace polylub::contact
