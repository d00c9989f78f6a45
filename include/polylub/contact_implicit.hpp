// polylub: implicit (linearised, backward-Euler) contact springs over a step dt,
// and the active set that keeps the Coulomb cone, the critical load and the
// unilateral normal contact consistent within the step.
//
// Design basis: shared spec contacts.md; laws and conventions as in
// contact.hpp (n from 1 to 2, δ = −h the overlap, lever arms l1 + l2 = R,
// forces ON the spheres, F2 = −F1).  docs/contact.md §5 documents this file.
//
// Springs at the end of the step (contacts.md §2), for the relative
// kinematics v_n = n·ΔU (opening > 0), v_t = P(ΔU − (l1 ω1 + l2 ω2)×n),
// v_roll = q (ω1 − ω2)×n of the solved (lab-frame) velocities:
//
//   F_n(t+dt) = kn (δ − dt v_n)                     elastic normal load  (C1)
//   F1_t*     = kt (ξ_t + dt v_t) + γ_t v_t         tangential trial     (C2)
//   F_r*      = −kr (ξ_r + dt v_roll)               rolling trial        (C3)
//   F1        = −F_n(t+dt) n + γ_n v_n n + F1_t,    T1 = l1 n×F1_t + T_r,
//   T2        = l2 n×F1_t − T_r,   T_r = q n×F_r   (contact.hpp)          (C4)
//
// Each is affine in the velocities: a start-of-step part (kn δ, kt ξ_t,
// kr ξ_r: the source) plus a resistance with exactly the block structure of a
// lubrication pair in the simplified form (kernels/pair_matrix.hpp), with
//   c_n = kn dt + γ_n  in X_A,      c_t = kt dt + γ_t  in Y_A,
//   Y_B^11 = −c_t l1,  Y_B^21 = −c_t l2,
//   Y_C^11 = c_t l1² + c_r q²,  Y_C^22 = c_t l2² + c_r q²,
//   Y_C^12 = Y_C^21 = c_t l1 l2 − c_r q²,   c_r = kr dt               (C5)
// (derivation: docs/contact.md §5).  A contact in the active set is
//  * normal-active while F_n(t+dt) > 0; otherwise it opens within the step
//    and carries nothing (unilateral contact);
//  * frictional while friction_load(F_n(t+dt)) > 0 (critical load);
//  * sticking while |F1_t*| ≤ μ_s F_load: it keeps c_t in the matrix;
//    otherwise sliding at F1_t = μ_s F_load ŝ, ŝ = F1_t*/|F1_t*| (Cundall &
//    Strack 1979, return mapping);
//  * rolling likewise with μ_r and kr.
// A sliding contact is linearised about the slip v0 of the previous pass of
// the set iteration (Newton on the direction; the consistent tangent of the
// return mapping): dF1_t/dv_t = c⊥ (P − ŝ0ŝ0), c⊥ = μ_s F_load (kt dt + γ_t)/|F1_t*|,
//   F1_t ≈ μ_s F_load ŝ0 + c⊥ (P − ŝ0ŝ0)(v_t − v0).                     (C6)
// Its isotropic part c⊥ P keeps the compact block structure (C5); the
// rank-one remainder −c⊥ ŝ0ŝ0 enters the matrix as R += −c⊥ w wᵀ with
// w·V = ŝ0·v_t, w = (−ŝ0, l1 t, ŝ0, l2 t), t = ŝ0×n (sliding_rank_one).
// Without the tangent the fixed point on the direction diverges for slow
// slip; with an isotropic one it converges only as c⊥/(κ + c⊥) per pass.
// The load of a sliding contact is that of the previous pass (a fixed
// point), so the matrix stays symmetric.
#pragma once

#include <algorithm>
#include <cmath>

#include "contact.hpp"
#include "kernels/lfdem.hpp"
#include "vec.hpp"

namespace polylub::contact {

// The state of one contact in the active set, as used by one solve.
struct ActiveState {
  bool normal = true;   // the normal spring carries load at the end of the step
  bool frictional = false;  // friction load > 0 (F_n(t+dt) > F_CL)
  bool stick = true;    // tangential spring implicit (else sliding at μ_s load ŝ)
  bool roll_stick = true;
  double load = 0.0;    // friction load F_load of a sliding contact (previous pass)
  Vec3 s{};             // unit sliding direction: the friction force on 1 is +μ_s load s
  Vec3 r{};             // unit rolling direction: the rolling force is +μ_r load r
  double cs = 0.0, cr = 0.0;  // sliding, rolling: the resistances c⊥ of (C6) about v0, w0
  Vec3 v0{}, w0{};            // the slip and rolling velocities of the previous pass
};

// The pair resistance of the linearised contact, in the compact scalars of
// the simplified form (C5); X_A, Y_A on the translational blocks.
struct ContactCoefficients {
  double XA = 0, YA = 0, YB11 = 0, YB21 = 0, YC11 = 0, YC12 = 0, YC21 = 0, YC22 = 0;
};

// LF_DEM's contact dashpot (../shared/spec/lfdem.md §3.5; ContactParams::lubrication_dashpot): the blocks of
// form "lfdem" (kernels/lfdem.hpp, the scalars of spec §3.3 without their 1/ξ and ln(1/ξ) factors) times
// γ_n for X_A and γ_t for Y_A, Y_B, Y_C, in the compact scalars of the simplified form: the force on 1 of
// lab velocities (ΔU = U2 − U1, ω1, ω2) is F1 = X_A (n·ΔU) n + Y_A P·ΔU + (Y_B^11 ω1 + Y_B^21 ω2)×n, the
// torques T1 = Y_B^11 ΔU×n − P·(Y_C^11 ω1 + Y_C^12 ω2), T2 = Y_B^21 ΔU×n − P·(Y_C^21 ω1 + Y_C^22 ω2).
inline ContactCoefficients lubrication_dashpot(const ContactParams& p, const PairGeometry& g) noexcept {
  const kernels::detail_lfdem::Geometric s = kernels::detail_lfdem::geometric(g.a1, g.a2);
  ContactCoefficients c;
  c.XA = p.gamma_n * s.XA11;
  c.YA = p.gamma_t * s.YA11;
  c.YB11 = p.gamma_t * s.YB11;
  c.YB21 = p.gamma_t * s.YB21;
  c.YC11 = p.gamma_t * s.YC11;
  c.YC12 = c.YC21 = p.gamma_t * s.YC12;
  c.YC22 = p.gamma_t * s.YC22;
  return c;
}
inline void lubrication_dashpot_force(const ContactParams& p, const PairGeometry& g, const Vec3& dU, const Vec3& w1,
                                      const Vec3& w2, Vec3& F1, Vec3& T1, Vec3& T2) noexcept {
  const ContactCoefficients c = lubrication_dashpot(p, g);
  const Vec3 n = g.n;
  F1 = (c.XA * dot(n, dU)) * n + c.YA * tangential(n, dU) + cross(c.YB11 * w1 + c.YB21 * w2, n);
  const Vec3 dUxn = cross(dU, n);
  T1 = c.YB11 * dUxn - tangential(n, c.YC11 * w1 + c.YC12 * w2);
  T2 = c.YB21 * dUxn - tangential(n, c.YC21 * w1 + c.YC22 * w2);
}

// LF_DEM's source of its contact dashpot for the affine motion (../shared/spec/lfdem.md §3.5): the exact
// force f∞ of lubrication_dashpot_force for the affine relative velocity dU∞ and spin Ω∞ of both spheres, with
// LF_DEM's torques T1 = a1 n×f∞ and T2 = a2 n×f∞ in place of the exact torque rows.
inline void lubrication_dashpot_affine_source(const ContactParams& p, const PairGeometry& g, const Vec3& dU,
                                              const Vec3& omega, Vec3& F1, Vec3& T1, Vec3& T2) noexcept {
  lubrication_dashpot_force(p, g, dU, omega, omega, F1, T1, T2);
  T1 = g.a1 * cross(g.n, F1);
  T2 = g.a2 * cross(g.n, F1);
}

inline ContactCoefficients implicit_coefficients(const ContactParams& p, const PairGeometry& g,
                                                 const ActiveState& s, double dt) noexcept {
  ContactCoefficients c;
  if (!(g.h < 0) || !s.normal) return c;
  if (p.lubrication_dashpot) return lubrication_dashpot(p, g);  // explicit springs only (dt = 0)
  c.XA = p.kn * dt + p.gamma_n;  // (C1)
  const bool fr = s.frictional && p.sliding_friction(), ro = s.frictional && p.rolling_friction();
  const double ct = fr ? (s.stick ? p.kt * dt + p.gamma_t : s.cs) : 0.0;  // (C2), (C6)
  const double cr = ro ? (s.roll_stick ? p.kr * dt : s.cr) : 0.0;        // (C3), (C6)
  c.YA = ct;
  c.YB11 = -ct * g.l1;
  c.YB21 = -ct * g.l2;
  const double r2 = cr * g.q * g.q;
  c.YC11 = ct * g.l1 * g.l1 + r2;
  c.YC22 = ct * g.l2 * g.l2 + r2;
  c.YC12 = c.YC21 = ct * g.l1 * g.l2 - r2;
  return c;
}

// The start-of-step part of (C4) for the state s: the contact's source (force
// on 1 and the torques), with the stored stretches of `hist` (already carried
// into the tangent plane of g).  Sliding contacts carry their full force here.
inline ContactForces implicit_source(const ContactParams& p, const PairGeometry& g, const ContactHistory& hist,
                                     const ActiveState& s) noexcept {
  ContactForces out;
  if (!(g.h < 0)) return out;
  out.in_contact = true;
  if (!s.normal) return out;
  out.Fn = p.kn * g.delta();
  Vec3 F1 = (-out.Fn) * g.n;
  out.frictional = s.frictional && (p.sliding_friction() || p.rolling_friction());
  if (s.frictional && p.sliding_friction()) {
    const Vec3 Ft = s.stick ? p.kt * tangential(g.n, hist.xi_t)
                            : (p.mu_s * s.load) * s.s - s.cs * (s.v0 - dot(s.s, s.v0) * s.s);  // (C6)
    out.sliding = !s.stick;
    F1 += Ft;
    out.T1 = cross(g.l1 * g.n, Ft);
    out.T2 = cross(g.l2 * g.n, Ft);
  }
  if (s.frictional && p.rolling_friction()) {
    const Vec3 Fr = s.roll_stick ? (-p.kr) * tangential(g.n, hist.xi_r)
                                 : (p.mu_r * s.load) * s.r + s.cr * (s.w0 - dot(s.r, s.w0) * s.r);
    const Vec3 Tr = g.q * cross(g.n, Fr);
    out.T1 += Tr;
    out.T2 -= Tr;
  }
  out.F1 = F1;
  return out;
}

// The velocity-dependent part of (C4), −R_c·V, for the kinematics k of the
// pair (lab frame): force on 1 and the torques.  Equal to the product of the
// blocks of implicit_coefficients with the velocities (tested).
inline void implicit_linear_force(const ContactParams& p, const PairGeometry& g, const ActiveState& s, double dt,
                                  const ContactKinematics& k, Vec3& F1, Vec3& T1, Vec3& T2) noexcept {
  F1 = T1 = T2 = Vec3{};
  if (!(g.h < 0) || !s.normal) return;
  const ContactCoefficients c = implicit_coefficients(p, g, s, dt);
  Vec3 Ft = c.YA * k.v_slip;
  if (s.frictional && p.sliding_friction() && !s.stick) Ft -= (s.cs * dot(s.s, k.v_slip)) * s.s;  // (C6)
  F1 = (c.XA * k.v_n) * g.n + Ft;
  T1 = cross(g.l1 * g.n, Ft);
  T2 = cross(g.l2 * g.n, Ft);
  const double cr = s.frictional && p.rolling_friction() ? (s.roll_stick ? p.kr * dt : s.cr) : 0.0;
  if (cr > 0.0) {
    Vec3 Fr = (-cr) * k.v_roll;
    if (!s.roll_stick) Fr += (cr * dot(s.r, k.v_roll)) * s.r;
    const Vec3 Tr = g.q * cross(g.n, Fr);
    T1 += Tr;
    T2 -= Tr;
  }
}

// The rank-one parts of (C6) of a sliding contact: R += −c w wᵀ on the
// pair's 12 unknowns (U1, ω1, U2, ω2), one for sliding and one for rolling.
// Returns how many of out[0..1] it filled.
struct RankOne {
  double c = 0.0;
  double w[12] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
};
inline int sliding_rank_one(const ContactParams& p, const PairGeometry& g, const ActiveState& s,
                            RankOne out[2]) noexcept {
  int m = 0;
  if (!(g.h < 0) || !s.normal || !s.frictional) return 0;
  auto put = [](double* w, const Vec3& v) { w[0] = v.x; w[1] = v.y; w[2] = v.z; };
  if (p.sliding_friction() && !s.stick && s.cs > 0.0) {  // ŝ·v_t = −ŝ·U1 + l1 t·ω1 + ŝ·U2 + l2 t·ω2
    const Vec3 t = cross(s.s, g.n);
    RankOne& r = out[m++];
    r.c = s.cs;
    put(r.w, -s.s); put(r.w + 3, g.l1 * t); put(r.w + 6, s.s); put(r.w + 9, g.l2 * t);
  }
  if (p.rolling_friction() && !s.roll_stick && s.cr > 0.0) {  // r̂·v_roll = q u·(ω1 − ω2), u = n×r̂
    const Vec3 u = cross(g.n, s.r);
    RankOne& r = out[m++];
    r.c = s.cr;
    put(r.w, Vec3{}); put(r.w + 3, g.q * u); put(r.w + 6, Vec3{}); put(r.w + 9, (-g.q) * u);
  }
  return m;
}

// The end of the step for the solved kinematics k: the elastic normal load
// (C1), the trial forces (C2, C3), and the state they call for.  `used` is the
// state the solve was made with.  Returns the proposed state; Fn_end is the
// elastic load, friction the friction load (0 when below the critical load or
// open).
struct EndOfStep {
  ActiveState next;
  double Fn_end = 0.0;  // kn (δ − dt v_n)
  double load = 0.0;    // friction_load(Fn_end), 0 when open
  Vec3 Ft_trial{}, Fr_trial{};
};

inline EndOfStep end_of_step(const ContactParams& p, const PairGeometry& g, const ContactHistory& hist,
                             const ActiveState& used, double dt, const ContactKinematics& k) noexcept {
  EndOfStep e;
  if (!(g.h < 0)) return e;
  e.Fn_end = p.kn * (g.delta() - dt * k.v_n);  // (C1)
  ActiveState& s = e.next;
  s.normal = e.Fn_end > 0.0;
  e.load = s.normal ? friction_load(p, e.Fn_end) : 0.0;
  s.frictional = e.load > 0.0 && (p.sliding_friction() || p.rolling_friction());
  s.load = e.load;
  if (s.frictional && p.sliding_friction()) {
    e.Ft_trial = p.kt * (tangential(g.n, hist.xi_t) + dt * k.v_slip) + p.gamma_t * k.v_slip;  // (C2)
    const double m = norm(e.Ft_trial), cap = p.mu_s * e.load;
    // A contact that slid in this solve keeps sliding while its trial force
    // is beyond the cap; one that stuck slides once its force exceeds it.
    s.stick = !(m > cap);
    s.s = m > 0.0 ? (1.0 / m) * e.Ft_trial : (used.stick ? Vec3{} : used.s);
    // slip reversed against the friction it slid with: the friction overshot,
    // the contact sticks (its sticking solve decides the direction if it slides)
    if (!used.stick && used.frictional && dot(s.s, used.s) < 0.0) s.stick = true;
    s.cs = m > 0.0 ? cap * (p.kt * dt + p.gamma_t) / m : 0.0;  // (C6)
    s.v0 = k.v_slip;
  }
  if (s.frictional && p.rolling_friction()) {
    e.Fr_trial = (-p.kr) * (tangential(g.n, hist.xi_r) + dt * k.v_roll);  // (C3)
    const double m = norm(e.Fr_trial), cap = p.mu_r * e.load;
    s.roll_stick = !(m > cap);
    s.r = m > 0.0 ? (1.0 / m) * e.Fr_trial : (used.roll_stick ? Vec3{} : used.r);
    if (!used.roll_stick && used.frictional && dot(s.r, used.r) < 0.0) s.roll_stick = true;
    s.cr = m > 0.0 ? cap * p.kr * dt / m : 0.0;
    s.w0 = k.v_roll;
  }
  return e;
}

// Whether two states differ, for the set iteration: a flag changed, or a
// sliding contact's Coulomb force μ F_load ŝ moved by more than `tol` of
// μ max(F_load, load_scale) (load_scale: a typical contact load), through its
// load or its direction, or the slip moved across ŝ from the linearisation
// point v0 by more than that over c⊥.  So the friction of every contact is
// converged to `tol` of its own load, and no contact far lighter than the
// typical one holds the iteration up over forces that do not matter.
inline bool state_changed(const ActiveState& a, const ActiveState& b, const ContactParams& p, double tol,
                          double load_scale) noexcept {
  if (a.normal != b.normal || a.frictional != b.frictional) return true;
  if (!a.frictional) return false;
  const bool slides = p.sliding_friction() && (!a.stick || !b.stick);
  const bool rolls = p.rolling_friction() && (!a.roll_stick || !b.roll_stick);
  if (p.sliding_friction() && a.stick != b.stick) return true;
  if (p.rolling_friction() && a.roll_stick != b.roll_stick) return true;
  if (!slides && !rolls) return false;
  const double cap = std::max(a.load, b.load);  // the larger friction load
  const double ref = tol * std::max(cap, load_scale);
  if (std::fabs(a.load - b.load) > ref) return true;
  if (slides && cap * norm(a.s - b.s) > ref) return true;
  if (rolls && cap * norm(a.r - b.r) > ref) return true;
  // the linearisation (C6) about v0 must be at its point: c⊥|(P − ŝŝ)(v − v0)| small against the cap
  auto off = [](const Vec3& d, const Vec3& u) { return norm(d - dot(u, d) * u); };
  if (slides && a.cs * off(b.v0 - a.v0, a.s) > p.mu_s * ref) return true;
  if (rolls && a.cr * off(b.w0 - a.w0, a.r) > p.mu_r * ref) return true;
  return false;
}

// The initial guess of the set at a configuration, from the carried history:
// a contact that slid at the last update slides along its stored stretch with
// the load that stretch encodes (ξ = μ_s F_load ŝ/kt, Cundall–Strack), and the
// rolling starts sticking; a fresh contact sticks.  `last`: the kinematics that
// the last solve gave the contact (null: none), `slid`: whether it slid there.
// A contact that slid is then guessed at the end of the step that those
// kinematics give over dt, as a later pass is guessed from the pass before:
// its load is the end-of-step load (C1) at the last normal velocity (where that
// carries friction), and it is linearised (C6) about the last slip.  Without
// them (the stretch's load, c⊥ = 0) the first solve let every sliding contact
// slip freely across its friction with the load of the step before, and the
// passes that followed had to correct both, which in a rigid cluster moves its
// neighbours' loads and flags (docs/contact.md §5, "The first pass").  The guess
// depends only on the stored history and the last solve, so a restored run,
// whose first solve is the cold one that synchronize() made (no kinematics),
// iterates exactly as the original.
inline ActiveState initial_state(const ContactParams& p, const PairGeometry& g, const ContactHistory& hist,
                                 double dt = 0.0, const ContactKinematics* last = nullptr,
                                 bool slid = false) noexcept {
  ActiveState s;
  if (!(g.h < 0)) return s;
  s.normal = true;
  const double Fn = p.kn * g.delta();
  s.load = friction_load(p, Fn);
  s.frictional = s.load > 0.0 && (p.sliding_friction() || p.rolling_friction());
  if (p.sliding_friction() && hist.sliding) {
    const Vec3 xt = tangential(g.n, hist.xi_t);
    const double m = norm(xt);
    if (m > 0.0) {
      s.stick = false;
      s.s = (1.0 / m) * xt;
      s.load = p.kt * m / p.mu_s;
      s.frictional = true;
      if (last && slid) {
        const double load = friction_load(p, p.kn * (g.delta() - dt * last->v_n));  // (C1)
        if (load > 0.0) s.load = load;
        const Vec3 v0 = tangential(g.n, last->v_slip);  // the last slip, in the tangent plane
        const double mt = norm(p.kt * (xt + dt * v0) + p.gamma_t * v0);  // its trial force (C2)
        if (mt > 0.0) {
          s.v0 = v0;
          s.cs = p.mu_s * s.load * (p.kt * dt + p.gamma_t) / mt;  // (C6)
        }
      }
    }
  }
  return s;
}

}  // namespace polylub::contact
