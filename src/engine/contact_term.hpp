// polylub engine: the contact and repulsion term, over the laws of
// include/polylub/contact.hpp (Hookean normal spring + optional dashpot,
// Cundall–Strack tangential spring capped at μ_s F_load, rolling spring,
// critical load, repulsion F_R exp(−h/λ)).
//
//  * Springs, friction and repulsion depend on positions and the contact
//    histories only: they go to the rate-independent source b0.
//  * The normal dashpot γ_n is implicit, in the resistance matrix with the
//    X_A pattern (R11 = R22 += γ_n nn, R12 = R21 −= γ_n nn), plus its source
//    per unit rate for the pair moving affinely (γ_n (n·d_y e_x) n on 1).
//  * Histories live per pair (i < j), keyed by (i, j), in lists sorted by key
//    (the order of the pair list), so that a rebuilt neighbour list finds
//    them again.  A history is carried from the configuration where it was
//    set to the next one with the kinematics of the solved velocities
//    (update_history: rotated with the pair, stretched by v_slip dt, capped).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/neighbors.hpp"
#include "engine/parallel.hpp"
#include "engine/resistance_matrix.hpp"
#include "engine/state.hpp"
#include "polylub/contact.hpp"

namespace polylub::engine {

inline std::uint64_t pair_key(std::uint32_t i, std::uint32_t j) noexcept {
  return (static_cast<std::uint64_t>(i) << 32) | j;
}

struct HistoryEntry {
  std::uint64_t key;
  contact::ContactHistory hist;
};
struct KinematicsEntry {
  std::uint64_t key;
  contact::ContactKinematics kin;
};
using HistoryList = std::vector<HistoryEntry>;        // sorted by key
using KinematicsList = std::vector<KinematicsEntry>;  // sorted by key

struct ContactStats {
  std::size_t contacts = 0;    // pairs with h < 0
  std::size_t frictional = 0;  // of which friction is active (F_n > F_CL)
  std::size_t sliding = 0;     // of which at the Coulomb cap
  std::size_t bodies_in_contact = 0;
  double max_overlap = 0.0;    // largest δ/(a_i + a_j)·2 (dimensionless, like ξ)
};

// Per-pair contact state at one configuration (diagnostics).
struct ContactRecord {
  std::uint32_t i, j;
  double h, R, Fn;  // gap, centre distance, elastic normal load
  Vec3 n, F1, T1, T2, Frep1;  // F1: contact force on i without the dashpot
  bool in_contact, frictional, sliding;
};

class ContactTerm {
 public:
  explicit ContactTerm(contact::ContactParams p = {}) : p_(p) { p_.validate(); }
  const contact::ContactParams& params() const noexcept { return p_; }

  // Geometry, histories and forces of the pairs of `near` at the current
  // positions.  base: the histories at the configuration the step started
  // from; kin: the kinematics to carry them over dt (null: keep them, the
  // configuration is the one they were set at).
  void prepare(const std::vector<NearPair>& near, const double* a, const HistoryList& base,
               const KinematicsList* kin, double dt, int threads) {
    const std::size_t m = near.size();
    rec_.resize(m);
    hist_.resize(m);
    par_for(m, threads, [&](std::size_t k) {
      const NearPair& q = near[k];
      ContactRecord& r = rec_[k];
      r = ContactRecord{};
      r.i = static_cast<std::uint32_t>(q.i);
      r.j = static_cast<std::uint32_t>(q.j);
      r.h = q.h;
      r.R = q.r;
      r.n = (1.0 / q.r) * q.d;
      const contact::PairGeometry g = contact::pair_geometry(a[q.i], a[q.j], r.n, q.h);
      const std::uint64_t key = pair_key(r.i, r.j);
      contact::ContactHistory h{};
      if (q.h < 0.0) {
        auto it = std::lower_bound(base.begin(), base.end(), key,
                                   [](const HistoryEntry& e, std::uint64_t v) { return e.key < v; });
        const bool was_in_contact = it != base.end() && it->key == key;
        if (was_in_contact) h = it->hist;  // a pair that first touches starts afresh (docs/contact.md §3)
        if (kin && was_in_contact) {
          auto kt = std::lower_bound(kin->begin(), kin->end(), key,
                                     [](const KinematicsEntry& e, std::uint64_t v) { return e.key < v; });
          if (kt != kin->end() && kt->key == key) contact::update_history(p_, h, g, kt->kin, dt);
        }
      }
      hist_[k] = h;
      const contact::ContactForces cf = contact::contact_force(p_, g, h, 0.0);  // dashpot: implicit
      r.in_contact = cf.in_contact;
      r.frictional = cf.frictional;
      r.sliding = cf.sliding;
      r.Fn = cf.Fn;
      r.F1 = cf.F1;
      r.T1 = cf.T1;
      r.T2 = cf.T2;
      r.Frep1 = contact::repulsive_force(p_, g);
    });
  }

  // Histories of the current contacts, sorted by key.
  HistoryList histories() const {
    HistoryList out;
    for (std::size_t k = 0; k < rec_.size(); ++k)
      if (rec_[k].in_contact) out.push_back({pair_key(rec_[k].i, rec_[k].j), hist_[k]});
    return out;
  }

  // Kinematics of every pair of `near` for the fluctuation velocities (U', ω') at rate γ̇.
  KinematicsList kinematics(const std::vector<NearPair>& near, const double* a, const std::vector<Vec3>& U,
                            const std::vector<Vec3>& w, double rate) const {
    KinematicsList out(near.size());
    const SimpleShear flow{rate};
    for (std::size_t k = 0; k < near.size(); ++k) {
      const NearPair& q = near[k];
      const contact::PairGeometry g = contact::pair_geometry(a[q.i], a[q.j], (1.0 / q.r) * q.d, q.h);
      out[k].key = pair_key(static_cast<std::uint32_t>(q.i), static_cast<std::uint32_t>(q.j));
      out[k].kin = contact::contact_kinematics(g, U[q.i], w[q.i] + flow.omega(),
                                               U[q.j] + flow.relative_velocity(q.d), w[q.j] + flow.omega());
    }
    return out;
  }

  // ½(k1 + k2) by key; a key in only one list keeps its value.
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
      out.push_back(e);
      ++p;
      ++q;
    }
    return out;
  }

  // Dashpot blocks into A (pairs = near, finalized), springs/friction/repulsion
  // into b0, the dashpot's affine source per unit rate into b1.
  void add_to(BlockMatrix& A, double* b0, double* b1, int threads) const {
    const double gn = p_.gamma_n;
    if (gn > 0.0) {
      par_for(rec_.size(), threads, [&](std::size_t k) {
        const ContactRecord& r = rec_[k];
        if (!r.in_contact) return;
        if (A.compact()) {
          A.compact_pair(k).XA += gn;  // −γ_n nn in both off-diagonal blocks
          return;
        }
        add_nn(A.upper(k), -gn, r.n);
        if (!A.symmetric()) add_nn(A.lower(k), -gn, r.n);
      });
    }
    par_for(A.bodies(), threads, [&](std::size_t b) {
      double* s0 = b0 + 6 * b;
      double* s1 = b1 + 6 * b;
      for (std::size_t e = A.entries_begin(b); e < A.entries_end(b); ++e) {
        const std::uint32_t code = A.entry(e);
        const ContactRecord& r = rec_[code >> 1];
        const bool first = (code & 1u) == 0u;
        const double sgn = first ? 1.0 : -1.0;
        const Vec3 F = sgn * (r.F1 + r.Frep1);
        const Vec3 T = first ? r.T1 : r.T2;
        s0[0] += F.x; s0[1] += F.y; s0[2] += F.z;
        s0[3] += T.x; s0[4] += T.y; s0[5] += T.z;
        if (gn > 0.0 && r.in_contact) {
          add_nn(A.diag(b), gn, r.n);
          // affine squeeze: F1 = γ_n (n·u2) n with u2 = d_y e_x, d = (R) n
          const double vn = dot(r.n, Vec3{near_d_y(r), 0.0, 0.0});
          const Vec3 f = (sgn * gn * vn) * r.n;
          s1[0] += f.x; s1[1] += f.y; s1[2] += f.z;
        }
      }
    });
  }

  // −Σ sym(d ⊗ F2) of the contact forces, the dashpot at (U', rate) included;
  // springs=false keeps the dashpot part only.
  Sym3 contact_virial(const std::vector<NearPair>& near, const std::vector<Vec3>& U, double rate, bool springs,
                      int threads) const {
    const SimpleShear flow{rate};
    return det_sum<Sym3>(rec_.size(), threads,
                         [&](std::size_t k) -> Sym3 { return pair_contact_virial(k, near, U, flow, springs); });
  }
  Sym3 repulsion_virial(const std::vector<NearPair>& near, int threads) const {
    if (p_.F_R == 0.0) return Sym3{};
    return det_sum<Sym3>(rec_.size(), threads, [&](std::size_t k) -> Sym3 { return pair_repulsion_virial(k, near); });
  }
  // −sym(d ⊗ F2) of pair k: contact (springs and friction if `springs`, and the dashpot) and repulsion.
  Sym3 pair_contact_virial(std::size_t k, const std::vector<NearPair>& near, const std::vector<Vec3>& U,
                           const SimpleShear& flow, bool springs = true) const {
    const ContactRecord& r = rec_[k];
    if (!r.in_contact) return Sym3{};
    const NearPair& q = near[k];
    Vec3 F1 = springs ? r.F1 : Vec3{};
    if (p_.gamma_n > 0.0) F1 += (p_.gamma_n * dot(r.n, U[q.j] + flow.relative_velocity(q.d) - U[q.i])) * r.n;
    return contact::pair_virial_sym(q.d, -F1);
  }
  Sym3 pair_repulsion_virial(std::size_t k, const std::vector<NearPair>& near) const {
    if (p_.F_R == 0.0) return Sym3{};
    return contact::pair_virial_sym(near[k].d, -rec_[k].Frep1);
  }

  // Contact (with dashpot) and repulsion force and torque on every body.
  void forces(const std::vector<NearPair>& near, const std::vector<Vec3>& U, double rate, std::vector<Vec3>& F,
              std::vector<Vec3>& T, bool contact_part, bool repulsion_part) const {
    const SimpleShear flow{rate};
    F.assign(U.size(), Vec3{});
    T.assign(U.size(), Vec3{});
    for (std::size_t k = 0; k < rec_.size(); ++k) {
      const ContactRecord& r = rec_[k];
      const NearPair& q = near[k];
      Vec3 F1{};
      if (contact_part && r.in_contact) {
        F1 = r.F1;
        if (p_.gamma_n > 0.0) F1 += (p_.gamma_n * dot(r.n, U[q.j] + flow.relative_velocity(q.d) - U[q.i])) * r.n;
        T[q.i] += r.T1;
        T[q.j] += r.T2;
      }
      if (repulsion_part) F1 += r.Frep1;
      F[q.i] += F1;
      F[q.j] -= F1;
    }
  }

  // Largest sliding speed |v_slip| over the current contacts.
  double max_slip(const KinematicsList& kin) const {
    double v = 0.0;
    std::size_t p = 0;
    for (std::size_t k = 0; k < rec_.size(); ++k) {
      if (!rec_[k].in_contact) continue;
      const std::uint64_t key = pair_key(rec_[k].i, rec_[k].j);
      while (p < kin.size() && kin[p].key < key) ++p;
      if (p < kin.size() && kin[p].key == key) v = std::max(v, norm(kin[p].kin.v_slip));
    }
    return v;
  }

  ContactStats stats(std::size_t bodies, const double* a) const {
    ContactStats s;
    std::vector<unsigned char> touched(bodies, 0);
    for (const ContactRecord& r : rec_) {
      if (!r.in_contact) continue;
      ++s.contacts;
      s.frictional += r.frictional;
      s.sliding += r.sliding;
      touched[r.i] = touched[r.j] = 1;
      s.max_overlap = std::max(s.max_overlap, -2.0 * r.h / (a[r.i] + a[r.j]));
    }
    for (unsigned char t : touched) s.bodies_in_contact += t;
    return s;
  }

  const std::vector<ContactRecord>& records() const noexcept { return rec_; }

 private:
  static void add_nn(Block6& B, double s, const Vec3& n) noexcept {
    const double v[3] = {n.x, n.y, n.z};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) B[6 * r + c] += s * (v[r] * v[c]);
  }
  // d_y of the pair's separation d = R n.
  static double near_d_y(const ContactRecord& r) noexcept { return r.n.y * r.R; }

  contact::ContactParams p_;
  std::vector<ContactRecord> rec_;
  std::vector<contact::ContactHistory> hist_;
};

}  // namespace polylub::engine
