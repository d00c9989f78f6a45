// polylub engine: the contact and repulsion term, over the laws of
// include/polylub/contact.hpp and the linearised springs of
// include/polylub/contact_implicit.hpp.
//
//  * Implicit scheme (default; docs/contact.md §5): the springs are taken at
//    the end of the step dt, linearised in the velocities.  A contact adds
//    the resistance of contact_implicit.hpp (C5) to the matrix, its
//    start-of-step spring forces (or, sliding, its Coulomb force) to the
//    source b0, and the resistance's affine part to b1.  The state of every
//    contact (open / sticking / sliding, at which load and direction) is an
//    active set that dynamics.hpp iterates with the solve (`update_states`).
//  * Explicit scheme (the reference of the tests): the capped spring forces
//    at the start of the step go to b0; only the dashpots are in the matrix.
//  * The term keeps records only for the pairs its laws act on (`select`):
//    those in contact, those whose history the step carries (in `base`), and,
//    with repulsion, every pair of the list.  Record k is pair at_[k] of the
//    list, in the list's order; slot_ maps back.  A pair outside contributes
//    nothing, so the sums over the list are the same to the bit.
//  * Histories live per pair (i < j), keyed by (i, j), in lists sorted by key
//    (the order of the pair list), so that a rebuilt neighbour list finds
//    them again.  A history is carried from the configuration where it was
//    set to the next one with the kinematics of the solved velocities
//    (update_history: rotated with the pair, stretched by v_slip dt, capped at
//    the solve's end-of-step load under the implicit scheme).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/history.hpp"
#include "engine/neighbors.hpp"
#include "engine/parallel.hpp"
#include "engine/resistance_matrix.hpp"
#include "engine/state.hpp"
#include "engine/term.hpp"
#include "polylub/contact.hpp"
#include "polylub/contact_implicit.hpp"

namespace polylub::engine {

enum class ContactScheme : int { implicit = 0, explicit_springs = 1 };

// How the engine integrates the contacts (the laws are contact::ContactParams).
struct ContactSolveParams {
  ContactScheme scheme = ContactScheme::implicit;
  double set_tol = 1e-2;  // the set iteration ends when no sliding load or direction moves by more (relative)
  int max_passes = 24;    // solves per configuration for the set; from half of them on, the set is frozen

  // The solve from which the set is frozen: a configuration that took this many
  // solves ended with a frozen set.
  int frozen_from() const noexcept { return max_passes / 2; }

};

struct ContactStats {
  std::size_t contacts = 0;    // pairs with h < 0
  std::size_t frictional = 0;  // of which friction is active (F_n > F_CL)
  std::size_t sliding = 0;     // of which at the Coulomb cap
  std::size_t bodies_in_contact = 0;
  double max_overlap = 0.0;    // largest δ/(a_i + a_j)·2 (dimensionless, like ξ)
  double max_overlap_a = 0.0;  // largest δ/min(a_i, a_j): the overlap target's measure
  double p99_overlap_a = 0.0;  // its 99th percentile over the contacts
  int passes = 0;              // solves of the active-set iteration (1 with the explicit scheme)
};

// Per-pair contact state at one configuration (diagnostics).
struct ContactRecord {
  std::uint32_t i, j;
  double h, R, Fn;  // gap, centre distance, elastic normal load (implicit: at the end of the step)
  Vec3 n;
  Vec3 F1, T1, T2;     // source part: start-of-step springs (sliding: Coulomb force), without the resistance
  Vec3 Frep1;          // repulsion on i
  bool in_contact, frictional, sliding;
  contact::PairGeometry g;
  contact::ActiveState st;  // the state the last solve used
  double load_end = -1.0;   // implicit: friction load to carry into the history
};

class ContactTerm final : public Term {
 public:
  static constexpr const char* kName = "contact";
  static constexpr std::array<StressPartDecl, 2> kStressParts{{{"contact", "contact"}, {"repulsion", "repulsion"}}};
  static constexpr std::array<const char*, 2> kForceParts{{"contact", "repulsion"}};

  ContactTerm(contact::ContactParams p, ContactSolveParams s) : p_(p), s_(s) {
    p_.validate();
  }
  const char* name() const noexcept override { return kName; }
  void prepare(const TermSetup& s) override {
    prepare(s.near, s.a, s.base, s.kin, s.dt, s.unit, s.threads, s.dt_next);
  }
  // The active set's states change the matrix and the sources (dynamics.hpp iterates them).
  bool per_pass() const noexcept override { return true; }
  // Contact: the end-of-step forces; repulsion: a source only.
  void stress(const TermSolution& s, Sym3* out) const override {
    out[0] = (1.0 / s.volume) * contact_virial(s.near, s.U, s.w, s.rate, s.sources, s.threads);
    out[1] = s.sources ? (1.0 / s.volume) * repulsion_virial(s.near, s.threads) : Sym3{};
  }
  void particle_stress(const TermSolution& s, std::vector<Sym3>* out) const override {
    const LinearFlow flow = unit_.at(s.rate);
    share_pairs(s.near, s.U.size(), out[0], [&](std::size_t pk) {
      return slot_[pk] == kNone ? Sym3{} : pair_contact_virial(slot_[pk], s.near, s.U, s.w, flow, s.sources);
    });
    share_pairs(s.near, s.U.size(), out[1], [&](std::size_t pk) {
      return s.sources && slot_[pk] != kNone ? pair_repulsion_virial(slot_[pk], s.near) : Sym3{};
    });
  }
  void forces(const TermSolution& s, std::vector<Vec3>* F, std::vector<Vec3>* T) const override {
    forces(s.near, s.U, s.w, s.rate, F[0], T[0], true, false);
    forces(s.near, s.U, s.w, s.rate, F[1], T[1], false, true);
  }
  const contact::ContactParams& params() const noexcept { return p_; }
  contact::ContactParams& params() noexcept { return p_; }
  const ContactSolveParams& solve_params() const noexcept { return s_; }
  bool implicit() const noexcept { return s_.scheme == ContactScheme::implicit; }
  // The step the implicit springs are taken over (0 with the explicit scheme;
  // set by prepare).
  double step() const noexcept { return dt_; }
  // The initial guess of a contact that slid in the last solve is the end of
  // the step at its last kinematics (contact::initial_state); false: the
  // stretch's load without the tangent, as before (the A/B of tests and benchmarks).
  bool warm_guess_ = true;

  // Geometry, histories and forces of the pairs of `near` at the current
  // positions.  base: the histories at the configuration the step started
  // from; kin: the kinematics to carry them over dt (null: keep them, the
  // configuration is the one they were set at).  flow: the imposed flow's
  // shape (flow.hpp, from the box), kept for the configuration.  step: the
  // step the implicit springs are taken over (the one that follows; the set's
  // initial guess is linearised over it).
  void prepare(const std::vector<NearPair>& near, const double* a, const HistoryList& base,
               const KinematicsList* kin, double dt, const LinearFlow& flow, int threads, double step = 0.0) {
    dt_ = implicit() ? step : 0.0;
    unit_ = flow.at(1.0);
    select(near, base, kin);
    const std::size_t m = at_.size();
    rec_.resize(m);
    hist_.resize(m);
    switches_.assign(m, 0);
    par_for(m, threads, [&](std::size_t k) {
      const NearPair& q = near[at_[k]];
      ContactRecord& r = rec_[k];
      r = ContactRecord{};
      r.i = static_cast<std::uint32_t>(q.i);
      r.j = static_cast<std::uint32_t>(q.j);
      r.h = q.h;
      r.R = q.r;
      r.n = (1.0 / q.r) * q.d;
      r.g = contact::pair_geometry(a[q.i], a[q.j], r.n, q.h);
      contact::ContactHistory h{};
      const contact::ContactKinematics* last = nullptr;  // of the last solve (initial_state)
      bool slid = false;
      if (q.h < 0.0 && in_base_[k] != kNone) {  // a pair that first touches starts afresh (docs/contact.md §3)
        h = base[in_base_[k]].hist;
        if (in_kin_[k] != kNone) {
          const KinematicsEntry& kt = (*kin)[in_kin_[k]];
          contact::update_history(p_, h, r.g, kt.kin, dt, kt.load, kt.slid);
          if (warm_guess_) { last = &kt.kin; slid = kt.slid == 1; }
        }
      }
      hist_[k] = h;
      r.in_contact = q.h < 0.0;
      r.Frep1 = contact::repulsive_force(p_, r.g);
      if (implicit()) r.st = contact::initial_state(p_, r.g, h, dt_, last, slid);
      source(k);
    });
  }

  // Histories of the current contacts, sorted by key.
  HistoryList histories() const {
    HistoryList out;
    for (std::size_t k = 0; k < rec_.size(); ++k)
      if (rec_[k].in_contact) out.push_back({pair_key(rec_[k].i, rec_[k].j), hist_[k]});
    return out;
  }

  // Kinematics of record k for the fluctuation velocities (U', ω') at rate γ̇ (lab frame).
  contact::ContactKinematics pair_kinematics(std::size_t k, const std::vector<NearPair>& near,
                                             const std::vector<Vec3>& U, const std::vector<Vec3>& w,
                                             const LinearFlow& flow) const noexcept {
    const NearPair& q = near[at_[k]];
    return contact::contact_kinematics(rec_[k].g, U[q.i], w[q.i] + flow.omega(),
                                       U[q.j] + flow.relative_velocity(q.d), w[q.j] + flow.omega());
  }

  // Kinematics of every record (the pairs of `near` the term acts on, which hold every pair whose
  // history a step carries) for the fluctuation velocities (U', ω') at rate γ̇, with the end-of-step
  // loads and verdicts of the implicit scheme.  Sorted by key.
  KinematicsList kinematics(const std::vector<NearPair>& near, const std::vector<Vec3>& U,
                            const std::vector<Vec3>& w, double rate, int threads = 1) const {
    KinematicsList out(rec_.size());
    const LinearFlow flow = unit_.at(rate);
    par_for(rec_.size(), threads, [&](std::size_t k) {
      out[k].key = pair_key(rec_[k].i, rec_[k].j);
      out[k].kin = pair_kinematics(k, near, U, w, flow);
      if (implicit() && rec_[k].in_contact) {
        out[k].load = rec_[k].load_end;
        out[k].slid = rec_[k].sliding ? 1 : 0;
      }
    });
    return out;
  }

  // ½(k1 + k2) by key; a key in only one list keeps its value.  Loads are
  // averaged, the verdict is the second stage's.
  static KinematicsList average(const KinematicsList& k1, const KinematicsList& k2) {
    KinematicsList out;
    out.reserve(std::max(k1.size(), k2.size()));
    std::size_t p = 0, q = 0;
    while (p < k1.size() || q < k2.size()) {
      if (q == k2.size() || (p < k1.size() && k1[p].key < k2[q].key)) { out.push_back(k1[p++]); continue; }
      if (p == k1.size() || k2[q].key < k1[p].key) { out.push_back(k2[q++]); continue; }
      KinematicsEntry e{k1[p].key, {}};
      const auto &u = k1[p].kin, &v = k2[q].kin;
      e.kin.v_slip = 0.5 * (u.v_slip + v.v_slip);
      e.kin.v_roll = 0.5 * (u.v_roll + v.v_roll);
      e.kin.v_n = 0.5 * (u.v_n + v.v_n);
      e.kin.spin = 0.5 * (u.spin + v.spin);
      e.load = k1[p].load >= 0.0 && k2[q].load >= 0.0 ? 0.5 * (k1[p].load + k2[q].load) : k2[q].load;
      e.slid = k2[q].slid;
      out.push_back(e);
      ++p;
      ++q;
    }
    return out;
  }

  // Contact k's resistance coefficients and affine forces (coef_, aff_),
  // added to its pair block of A (which holds drag and lubrication only).
  void pair_coefficients(BlockMatrix& A, std::size_t k) const {
    const ContactRecord& r = rec_[k];
    const std::size_t pk = at_[k];
    coef_[k] = r.in_contact ? contact::implicit_coefficients(p_, r.g, state(k), dt_) : contact::ContactCoefficients{};
    aff_[k] = Affine{};
    if (!r.in_contact) return;
    const contact::ContactCoefficients& c = coef_[k];
    if (A.compact()) {
      CompactPair& cp = A.compact_pair(pk);
      cp.XA += c.XA; cp.YA += c.YA; cp.YB11 += c.YB11; cp.YB21 += c.YB21; cp.YC12 += c.YC12; cp.YC21 += c.YC21;
    } else {
      add_block(A.upper(pk), BlockMatrix::expand(compact_of(r.n, c), false));
      if (!A.symmetric()) add_block(A.lower(pk), BlockMatrix::expand(compact_of(r.n, c), true));
    }
    // the forces of the pair moving affinely at unit rate: U1 = 0, U2 = d_y e_x, ω = Ω∞
    const LinearFlow unit = unit_;
    if (p_.lubrication_dashpot) {  // LF_DEM's: the exact force, its torques a_i n×f (spec §3.5)
      contact::lubrication_dashpot_affine_source(p_, r.g, unit.relative_velocity(r.R * r.n), unit.omega(),
                                                 aff_[k].F1, aff_[k].T1, aff_[k].T2);
      return;
    }
    const contact::ContactKinematics ka =
        contact::contact_kinematics(r.g, Vec3{}, unit.omega(), unit.relative_velocity(r.R * r.n), unit.omega());
    contact::implicit_linear_force(p_, r.g, state(k), dt_, ka, aff_[k].F1, aff_[k].T1, aff_[k].T2);
  }
  // The rank-one parts of contact k (C6; 0 unless it slides or rolls).
  int pair_rank_ones(std::size_t k, contact::RankOne ro[2]) const noexcept {
    const ContactRecord& r = rec_[k];
    if (!r.in_contact || (r.st.stick && r.st.roll_stick)) return 0;
    return contact::sliding_rank_one(p_, r.g, r.st, ro);
  }

  // Body b's contact parts: its diagonal block, its sources s0 (springs,
  // friction, repulsion) and s1 (affine part), over its entries in pair order.
  void accumulate_body(BlockMatrix& A, std::size_t b, double* s0, double* s1) const {
    DiagonalSum sum;
    bool any = false;
    for (std::size_t e = A.entries_begin(b); e < A.entries_end(b); ++e) {
      const std::uint32_t code = A.entry(e);
      const std::size_t k = slot_[code >> 1];
      if (k == kNone) continue;  // a pair the term does not act on adds nothing
      const ContactRecord& r = rec_[k];
      const bool first = (code & 1u) == 0u;
      const double sgn = first ? 1.0 : -1.0;
      const Vec3 F = sgn * (r.F1 + r.Frep1);
      const Vec3 T = first ? r.T1 : r.T2;
      s0[0] += F.x; s0[1] += F.y; s0[2] += F.z;
      s0[3] += T.x; s0[4] += T.y; s0[5] += T.z;
      if (!r.in_contact) continue;
      sum.add(compact_of(r.n, coef_[k]), coef_[k].YC11, coef_[k].YC22, first);
      any = true;
      const Vec3 Fa = sgn * aff_[k].F1, Ta = first ? aff_[k].T1 : aff_[k].T2;
      s1[0] += Fa.x; s1[1] += Fa.y; s1[2] += Fa.z;
      s1[3] += Ta.x; s1[4] += Ta.y; s1[5] += Ta.z;
    }
    if (any) sum.add_to(A.diag(b));
  }

  // Resistance blocks into A (pairs = near, finalized), the sources into b0
  // (springs, friction, repulsion) and the resistance's affine part per unit
  // rate into b1.
  void add_to(BlockMatrix& A, double* b0, double* b1, int threads) const override {
    coef_.resize(rec_.size());
    aff_.resize(rec_.size());
    par_for(rec_.size(), threads, [&](std::size_t k) { pair_coefficients(A, k); });
    touched_.assign(A.bodies(), 0);  // the bodies of the term's pairs: the others have nothing to add
    for (const ContactRecord& r : rec_) touched_[r.i] = touched_[r.j] = 1;
    par_for(A.bodies(), threads, [&](std::size_t b) {
      if (touched_[b]) accumulate_body(A, b, b0 + 6 * b, b1 + 6 * b);
    });
    // the anisotropic (rank-one) parts of the sliding contacts (C6), in pair order
    if (!implicit()) return;
    for (std::size_t k = 0; k < rec_.size(); ++k) {
      contact::RankOne ro[2];
      const int m = pair_rank_ones(k, ro);
      for (int t = 0; t < m; ++t) A.add_rank_one(at_[k], ro[t].c, ro[t].w, ro[t].w + 6);
    }
  }

  // The entries that update_to restores before it re-adds a changed contact:
  // the compact pairs of the term's records and the diagonal blocks and
  // sources of their bodies, as A, b0 and b1 hold them before the term's
  // first add_to at a configuration (the terms assembled once per
  // configuration: drag and lubrication).  update_to reads nothing else, so
  // these replace a copy of the whole matrix per configuration (at N = 10^5
  // about 32 MB of compact pairs and 29 MB of diagonal blocks, copied serially).
  void keep_base(const BlockMatrix& A, const double* b0, const double* b1) {
    base_pair_.resize(rec_.size());
    for (std::size_t k = 0; k < rec_.size(); ++k) base_pair_[k] = A.compact_pair(at_[k]);
    base_slot_.resize(A.bodies());
    base_body_.clear();
    for (const ContactRecord& r : rec_)
      for (const std::size_t b : {r.i, r.j}) {
        const std::size_t q = base_slot_[b];  // a stale slot of an earlier configuration fails the check
        if (q < base_body_.size() && base_body_[q] == b) continue;
        base_slot_[b] = base_body_.size();
        base_body_.push_back(b);
      }
    base_diag_.resize(base_body_.size());
    base_src_.resize(12 * base_body_.size());
    for (std::size_t q = 0; q < base_body_.size(); ++q) {
      const std::size_t b = base_body_[q];
      base_diag_[q] = A.diag(b);
      for (int t = 0; t < 6; ++t) {
        base_src_[12 * q + t] = b0[6 * b + t];
        base_src_[12 * q + 6 + t] = b1[6 * b + t];
      }
    }
  }

  // A later pass of the set on a compact matrix: A, b0 and b1 hold the last
  // pass's assembly, keep_base the entries of the drag and lubrication alone.
  // Re-adds the contacts that update_states changed (changed()) and rebuilds
  // the diagonal blocks and sources of their bodies, in the order add_to adds
  // them, so the matrix is the one add_to would give, bit for bit.  Returns
  // the rebuilt bodies, sorted.
  std::vector<std::size_t> update_to(BlockMatrix& A, double* b0, double* b1) const {
    std::vector<std::size_t> bodies;
    for (std::size_t k : changed_) {
      A.compact_pair(at_[k]) = base_pair_[k];
      pair_coefficients(A, k);
      bodies.push_back(rec_[k].i);
      bodies.push_back(rec_[k].j);
    }
    std::sort(bodies.begin(), bodies.end());
    bodies.erase(std::unique(bodies.begin(), bodies.end()), bodies.end());
    for (std::size_t b : bodies) {
      const std::size_t q = base_slot_[b];
      A.diag(b) = base_diag_[q];
      double* s0 = b0 + 6 * b;
      double* s1 = b1 + 6 * b;
      for (int t = 0; t < 6; ++t) { s0[t] = base_src_[12 * q + t]; s1[t] = base_src_[12 * q + 6 + t]; }
      accumulate_body(A, b, s0, s1);
    }
    A.clear_rank_ones();
    for (std::size_t k = 0; k < rec_.size(); ++k) {  // the list in pair order, as add_to builds it
      contact::RankOne ro[2];
      const int m = pair_rank_ones(k, ro);
      for (int t = 0; t < m; ++t) A.push_rank_one(at_[k], ro[t].c, ro[t].w, ro[t].w + 6);
    }
    for (std::size_t b : bodies)  // their diagonal parts, in pair order (add_rank_one's order for one body)
      for (std::size_t e = A.entries_begin(b); e < A.entries_end(b); ++e) {
        const std::size_t k = slot_[A.entry(e) >> 1];
        if (k == kNone) continue;
        contact::RankOne ro[2];
        const int m = pair_rank_ones(k, ro);
        const int half = (A.entry(e) & 1u) == 0u ? 0 : 6;  // this body's half of w
        for (int t = 0; t < m; ++t) add_outer(A.diag(b), -ro[t].c, ro[t].w + half, ro[t].w + half);
      }
    return bodies;
  }

  // Implicit scheme: the end of the step for the solved velocities, and the
  // states it calls for.  Returns the number of contacts whose state changed
  // (0: the set is consistent with the solve).  Modes:
  //  * free: every state follows the solve;
  //  * freeze (the fallback of the iteration, so that it ends): a sticking
  //    contact stays stuck, an open one stays open, a frictionless one stays
  //    frictionless, and only flags count, not loads or directions.
  // `worst` is the contact whose state moved most (for the error message).
  enum class SetMode { free, freeze };
  std::size_t update_states(const std::vector<NearPair>& near, const std::vector<Vec3>& U, const std::vector<Vec3>& w,
                            double rate, SetMode mode, std::size_t& worst) {
    const bool freeze = mode == SetMode::freeze;
    if (!implicit()) return 0;
    const LinearFlow flow = unit_.at(rate);
    const std::size_t m = rec_.size();
    next_.resize(m);
    double scale_sum = 0.0;
    std::size_t scale_n = 0;
    for (std::size_t k = 0; k < m; ++k) {
      ContactRecord& r = rec_[k];
      if (!r.in_contact) continue;
      const contact::EndOfStep e =
          contact::end_of_step(p_, r.g, hist_[k], r.st, dt_, pair_kinematics(k, near, U, w, flow));
      next_[k] = e.next;
      r.Fn = std::max(0.0, e.Fn_end);
      r.load_end = r.st.stick ? e.load : r.st.load;
      if (e.load > 0.0) { scale_sum += e.load; ++scale_n; }
    }
    const double scale = scale_n ? scale_sum / static_cast<double>(scale_n) : 0.0;
    std::size_t count = 0;
    double worst_move = -1.0;
    worst = 0;
    changed_.clear();
    for (std::size_t k = 0; k < m; ++k) {
      ContactRecord& r = rec_[k];
      if (!r.in_contact) continue;
      contact::ActiveState nx = next_[k];
      // The critical load's switch (friction on while F_n > F_CL) is a relay: a closed contact whose load
      // straddles F_CL turns friction on, which lowers its load below F_CL, turns it off, and so on, and the
      // set has no fixed point.  A contact whose friction has switched twice at this configuration is
      // held frictionless, as the freeze would hold it (docs/contact.md §5).
      if (r.st.normal && nx.normal && r.st.frictional != nx.frictional && ++switches_[k] >= 2) {
        nx.frictional = false;
      }
      if (freeze) {
        if (!r.st.normal && nx.normal) {
          nx = r.st;  // once open, it stays open
        } else {
          if (!r.st.frictional && nx.frictional) nx.frictional = false;  // once frictionless, it stays so
          if (r.st.frictional && nx.frictional && r.st.stick && !nx.stick) nx.stick = true;  // sticking stays stuck
          if (r.st.frictional && nx.frictional && r.st.roll_stick && !nx.roll_stick) nx.roll_stick = true;
        }
      }
      // frozen: only a flag counts, and flags move one way only (towards
      // opening, frictionless, sticking), so the iteration ends.  Loads and
      // directions are kept: a sliding contact's friction stays within 90° of
      // its slip (one whose slip reversed sticks), so it dissipates, and a
      // sticking one's spring is capped on the cone when the history is
      // carried (update_history).
      // (the sticking flags count only where friction is on: a frictionless contact has no tangential spring)
      const bool moved = freeze ? (nx.normal != r.st.normal || nx.frictional != r.st.frictional ||
                                   (nx.frictional && (nx.stick != r.st.stick || nx.roll_stick != r.st.roll_stick)))
                                : contact::state_changed(r.st, nx, p_, s_.set_tol, scale);
      if (moved) {
        ++count;
        changed_.push_back(k);
        const double move = std::fabs(nx.load - r.st.load) + (nx.normal != r.st.normal || nx.stick != r.st.stick) * (scale + 1.0);
        if (move > worst_move) { worst_move = move; worst = k; }
        r.st = nx;
        source(k);
      }
    }
    return count;
  }

  // Contact forces of record k at the fluctuation velocities (U', ω') and rate γ̇:
  // source (if `springs`) plus the resistance part; force on i, torques on i, j.
  void pair_force(std::size_t k, const std::vector<NearPair>& near, const std::vector<Vec3>& U,
                  const std::vector<Vec3>& w, const LinearFlow& flow, bool springs, Vec3& F1, Vec3& T1,
                  Vec3& T2) const {
    const ContactRecord& r = rec_[k];
    F1 = T1 = T2 = Vec3{};
    if (!r.in_contact) return;
    if (p_.lubrication_dashpot) {  // on the lab velocities
      const NearPair& q = near[at_[k]];
      contact::lubrication_dashpot_force(p_, r.g, U[q.j] + flow.relative_velocity(q.d) - U[q.i],
                                         w[q.i] + flow.omega(), w[q.j] + flow.omega(), F1, T1, T2);
    } else {
      contact::implicit_linear_force(p_, r.g, state(k), dt_, pair_kinematics(k, near, U, w, flow), F1, T1, T2);
    }
    if (springs) { F1 += r.F1; T1 += r.T1; T2 += r.T2; }
  }

  // −Σ sym(d ⊗ F2) of the contact forces at (U', ω', rate): the end-of-step
  // forces (springs=false keeps the velocity-dependent part only).
  Sym3 contact_virial(const std::vector<NearPair>& near, const std::vector<Vec3>& U, const std::vector<Vec3>& w,
                      double rate, bool springs, int threads) const {
    const LinearFlow flow = unit_.at(rate);
    return det_sum<Sym3>(near.size(), threads, [&](std::size_t pk) -> Sym3 {
      return slot_[pk] == kNone ? Sym3{} : pair_contact_virial(slot_[pk], near, U, w, flow, springs);
    });
  }
  Sym3 repulsion_virial(const std::vector<NearPair>& near, int threads) const {
    if (p_.F_R == 0.0) return Sym3{};
    return det_sum<Sym3>(near.size(), threads, [&](std::size_t pk) -> Sym3 {
      return slot_[pk] == kNone ? Sym3{} : pair_repulsion_virial(slot_[pk], near);
    });
  }
  Sym3 pair_contact_virial(std::size_t k, const std::vector<NearPair>& near, const std::vector<Vec3>& U,
                           const std::vector<Vec3>& w, const LinearFlow& flow, bool springs = true) const {
    if (!rec_[k].in_contact) return Sym3{};
    Vec3 F1, T1, T2;
    pair_force(k, near, U, w, flow, springs, F1, T1, T2);
    return contact::pair_virial_sym(near[at_[k]].d, -F1);
  }
  Sym3 pair_repulsion_virial(std::size_t k, const std::vector<NearPair>& near) const {
    if (p_.F_R == 0.0) return Sym3{};
    return contact::pair_virial_sym(near[at_[k]].d, -rec_[k].Frep1);
  }

  // Contact and repulsion force and torque on every body at the solved velocities.
  void forces(const std::vector<NearPair>& near, const std::vector<Vec3>& U, const std::vector<Vec3>& w, double rate,
              std::vector<Vec3>& F, std::vector<Vec3>& T, bool contact_part, bool repulsion_part) const {
    const LinearFlow flow = unit_.at(rate);
    F.assign(U.size(), Vec3{});
    T.assign(U.size(), Vec3{});
    for (std::size_t k = 0; k < rec_.size(); ++k) {
      const ContactRecord& r = rec_[k];
      const NearPair& q = near[at_[k]];
      Vec3 F1{}, T1{}, T2{};
      if (contact_part) pair_force(k, near, U, w, flow, true, F1, T1, T2);
      if (repulsion_part) F1 += r.Frep1;
      F[q.i] += F1;
      F[q.j] -= F1;
      T[q.i] += T1;
      T[q.j] += T2;
    }
  }

  // Largest sliding speed |v_slip| over the contacts where friction acts
  // (only there can the stored stretch, and so the force, move with it).
  double max_slip(const KinematicsList& kin) const {
    double v = 0.0;
    std::size_t p = 0;
    for (std::size_t k = 0; k < rec_.size(); ++k) {
      if (!rec_[k].in_contact || !rec_[k].frictional || !p_.sliding_friction()) continue;
      const std::uint64_t key = pair_key(rec_[k].i, rec_[k].j);
      while (p < kin.size() && kin[p].key < key) ++p;
      if (p < kin.size() && kin[p].key == key) v = std::max(v, norm(kin[p].kin.v_slip));
    }
    return v;
  }

  ContactStats stats(std::size_t bodies) const {
    ContactStats s;
    std::vector<unsigned char>& touched = stats_touched_;  // buffers kept between evaluations
    std::vector<double>& ov = stats_ov_;
    touched.assign(bodies, 0);
    ov.clear();
    for (const ContactRecord& r : rec_) {
      if (!r.in_contact) continue;
      ++s.contacts;
      s.frictional += r.frictional;
      s.sliding += r.sliding;
      touched[r.i] = touched[r.j] = 1;
      s.max_overlap = std::max(s.max_overlap, -2.0 * r.h / (r.g.a1 + r.g.a2));
      ov.push_back(-r.h / std::min(r.g.a1, r.g.a2));
    }
    for (unsigned char t : touched) s.bodies_in_contact += t;
    if (!ov.empty()) {  // the largest and the 99th percentile (the element of rank ⌊0.99 (n − 1)⌋)
      const auto p99 = ov.begin() + static_cast<std::ptrdiff_t>(std::floor(0.99 * static_cast<double>(ov.size() - 1)));
      std::nth_element(ov.begin(), p99, ov.end());
      s.p99_overlap_a = *p99;
      s.max_overlap_a = *std::max_element(p99, ov.end());
    }
    return s;
  }

  // The records: the pairs of the list the term acts on (prepare), in the list's order.
  const std::vector<ContactRecord>& records() const noexcept { return rec_; }

 private:
  LinearFlow unit_{};
  struct Affine {
    Vec3 F1, T1, T2;
  };
  // The state pair k is solved with (explicit scheme: every contact sticks on its stored spring).
  contact::ActiveState state(std::size_t k) const noexcept {
    if (implicit()) return rec_[k].st;
    contact::ActiveState s;
    s.frictional = rec_[k].frictional;
    return s;
  }
  // Source forces of pair k for its state.
  void source(std::size_t k) {
    ContactRecord& r = rec_[k];
    const contact::ContactForces cf = implicit() ? contact::implicit_source(p_, r.g, hist_[k], r.st)
                                                 : contact::contact_force(p_, r.g, hist_[k], 0.0);  // dashpot: implicit
    r.frictional = cf.frictional;
    r.sliding = cf.sliding;
    if (!implicit() || !(r.Fn > 0.0)) r.Fn = cf.Fn;
    r.F1 = cf.F1;
    r.T1 = cf.T1;
    r.T2 = cf.T2;
  }
  // The pairs of `near` the term acts on (at_, in the list's order) and the map back (slot_): those in
  // contact, those whose history `base` holds (the step carries it with their kinematics, so the
  // corrector's must be there too), and with repulsion every pair; and where each record finds its pair in
  // `base` and `kin` (in_base_, in_kin_; kNone: absent).  The list, base and kin are all sorted by key, so one
  // merge finds them.
  void select(const std::vector<NearPair>& near, const HistoryList& base, const KinematicsList* kin) {
    const std::size_t m = near.size();
    at_.clear();
    in_base_.clear();
    in_kin_.clear();
    slot_.assign(m, kNone);
    const bool all = p_.F_R != 0.0;
    std::size_t p = 0, t = 0;
    for (std::size_t k = 0; k < m; ++k) {
      const NearPair& q = near[k];
      const std::uint64_t key = pair_key(static_cast<std::uint32_t>(q.i), static_cast<std::uint32_t>(q.j));
      while (p < base.size() && base[p].key < key) ++p;
      const bool carried = p < base.size() && base[p].key == key;
      if (!(all || q.h < 0.0 || carried)) continue;
      std::size_t found = kNone;
      if (kin && carried) {
        while (t < kin->size() && (*kin)[t].key < key) ++t;
        if (t < kin->size() && (*kin)[t].key == key) found = t;
      }
      slot_[k] = at_.size();
      at_.push_back(static_cast<std::uint32_t>(k));
      in_base_.push_back(carried ? p : kNone);
      in_kin_.push_back(found);
    }
  }
  static CompactPair compact_of(const Vec3& n, const contact::ContactCoefficients& c) noexcept {
    CompactPair p;
    p.n = n;
    p.XA = c.XA; p.YA = c.YA; p.YB11 = c.YB11; p.YB21 = c.YB21; p.YC12 = c.YC12; p.YC21 = c.YC21;
    return p;
  }
  static void add_block(Block6& to, const Block6& B) noexcept {
    for (int t = 0; t < 36; ++t) to[t] += B[t];
  }

  contact::ContactParams p_;
  ContactSolveParams s_;
  double dt_ = 0.0;
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::vector<std::uint32_t> at_;  // record k is pair at_[k] of the list
  std::vector<std::size_t> slot_;  // list index -> record, or kNone
  std::vector<std::size_t> in_base_, in_kin_;  // record -> its entry of the carried histories, kinematics (select)
  mutable std::vector<unsigned char> touched_;  // add_to: whether a body has a record
  mutable std::vector<unsigned char> stats_touched_;  // stats: the bodies in contact
  mutable std::vector<double> stats_ov_;              // stats: the overlaps
  std::vector<ContactRecord> rec_;
  std::vector<contact::ContactHistory> hist_;
  std::vector<contact::ActiveState> next_;
  mutable std::vector<contact::ContactCoefficients> coef_;
  mutable std::vector<Affine> aff_;
  std::vector<std::size_t> changed_;  // contacts the last update_states changed
  // keep_base: the records' pairs, and their bodies (base_body_, slot base_slot_[b]) with their
  // diagonal blocks and sources (b0 then b1, 12 per body) before the term's add_to
  std::vector<CompactPair> base_pair_;
  std::vector<std::size_t> base_slot_, base_body_;
  std::vector<Block6> base_diag_;
  std::vector<double> base_src_;
  std::vector<unsigned char> switches_;  // per pair: critical-load switches of its friction at this configuration
};

}  // namespace polylub::engine
