// polylub engine: iterative solution of the force–torque balance A·V = b,
// A the 6N×6N resistance matrix (resistance_matrix.hpp).
//
//  * Symmetric A (every form but "lammps_poly"): conjugate gradients with a
//    symmetric block Gauss–Seidel (SGS) preconditioner in Eisenstat's form
//    (one forward and one backward sweep per iteration, the cost of one
//    product with A), in a chunked multicolour order; `Preconditioner::jacobi` is
//    plain block-Jacobi PCG.  Non-symmetric A: BiCGSTAB (van der Vorst 1992)
//    with block Jacobi.  Measured iterations: docs/engine.md §5.
//  * The tolerance is on the TRUE relative residual ‖b − A V‖/‖b‖: the SGS
//    solve is an iterative refinement against it, the others are checked
//    against it at the end and resumed if they disagree.
//  * Internally the bodies are renumbered: in chunks of `SolverParams::chunk`
//    bodies consecutive in the caller's spatial order (a Morton key), each
//    chunk by colour, and within a colour in the spatial order (sweep_order.hpp), so that the
//    sweeps stream through the block storage and a chunk's sweep finds its
//    neighbours' entries still in the cache.  Every
//    reduction is deterministic (parallel.hpp, segment_blocks): bit-identical
//    results for any thread count.
//  * Compact rows (the simplified form) are stored as groups of four entries
//    evaluated in SIMD lanes (block_kernels.hpp, CompactGroup); the CG vector
//    updates ride along with the forward sweep, and the diagonal products of
//    the textbook Eisenstat iteration are eliminated (backward_step).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/block_kernels.hpp"
#include "engine/krylov.hpp"
#include "engine/parallel.hpp"
#include "engine/resistance_matrix.hpp"
#include "engine/sweep_order.hpp"

namespace polylub::engine {

enum class Preconditioner : int { sgs = 0, jacobi = 1 };

struct SolverParams {
  // relative residual ‖b − A V‖/‖b‖.  The default is the error budget's: on
  // every configuration measured (frictional and frictionless, soft and rigid
  // contacts, N = 200 and 500) a solve to it gives η_r, N1 and N2 within 1e-4
  // of η_r of a 1e-10 solve (2.5e-5 at most, 6e-6 in the median; docs/engine.md
  // §5, validation/tolerance_budget.py, test_engine_tolerance.py).
  double tol = 1e-5;
  int max_iter = 5000;  // iterations per solve
  Preconditioner preconditioner = Preconditioner::sgs;
  // Bodies per chunk of the sweeps' order (sweep_order.hpp): 4096 chosen on the 2-core hosts
  // (docs/benchmarks.md, "Twentieth session"); the tests set small chunks to exercise several.
  std::size_t chunk = 4096;
};

struct SolveReport {
  int iterations = 0;
  double residual = 0.0;  // true relative residual at the end
  bool converged = false;
  bool indefinite = false;     // CG met p·Ap <= 0: the matrix is not positive definite
  std::size_t worst_body = 0;  // body with the largest residual block
};

class Solver {
 public:
  explicit Solver(SolverParams p = {}) : p_(p) {}  // bounds: options.hpp (check_options)
  const SolverParams& params() const noexcept { return p_; }
  // Counts the matrices set (set_matrix, update_matrix): a solution is of the current matrix while it holds.
  std::uint64_t generation() const noexcept { return gen_; }
  // Rows of the true residual that the last start of an SGS CG computed (a resumed solve and a zero right-hand
  // side start none, and leave it as it was): all of them, or those that changed since the solve before when it
  // could start from that solve's residual (residual_start).
  std::size_t start_rows() const noexcept { return start_rows_; }

  // Factors the diagonal blocks, colours the pair graph and copies A into the
  // solver's row storage.  `key` (optional, one per body): a spatial order.
  // Returns the first body whose diagonal block is singular, or A.bodies().
  // same_pattern: A has the pairs of the last matrix set (a later pass of the
  // contact set); its numbering and colouring are kept.
  std::size_t set_matrix(const BlockMatrix& A, int threads, const std::vector<std::uint64_t>* key = nullptr,
                         bool same_pattern = false) {
    A_ = &A;
    threads_ = threads;
    ++gen_;
    const std::size_t n = A.bodies();
    fac_.resize(n);
    bad_.assign(n, 0);
    par_for(n, threads, [&](std::size_t b) { bad_[b] = fac_[b].factor(A.diag(b), A.symmetric()) ? 0 : 1; });
    for (std::size_t b = 0; b < n; ++b)
      if (bad_[b]) return b;
    const bool was_sgs = sgs_;
    sgs_ = A.symmetric() && p_.preconditioner == Preconditioner::sgs;
    for (const BlockFactor& f : fac_) sgs_ = sgs_ && !f.lu;
    if (!same_pattern || sgs_ != was_sgs || sweep_.order.size() != n) number(A, key);
    build_rows(A);
    build_extras(A);
    inv_.resize(n);
    par_for(n, threads, [&](std::size_t p) { fac_[sweep_.order[p]].inverse(inv_[p]); });  // column-major
    return n;
  }
  // A matrix that differs from the last one set only in the diagonal blocks
  // of `bodies` (sorted), the pair blocks among their entries and the rank-one
  // list (a later pass of the contact set): refactors and refills those rows
  // only; the result is the one set_matrix would give.  Returns the first
  // singular body, or n; false in `done` when the full set_matrix is needed.
  std::size_t update_matrix(const BlockMatrix& A, const std::vector<std::size_t>& bodies, bool& done) {
    const std::size_t n = A.bodies();
    done = false;
    ++gen_;
    if (A_ != &A || fac_.size() != n || !A.compact()) return n;
    for (std::size_t b : bodies) {
      const bool was_lu = fac_[b].lu;
      if (!fac_[b].factor(A.diag(b), A.symmetric())) { bad_[b] = 1; return b; }
      if (fac_[b].lu != was_lu) return n;  // the preconditioner's kind may change: set it afresh
    }
    for (std::size_t b : bodies) {
      const std::size_t p = sweep_.pos[b];
      fac_[b].inverse(inv_[p]);
      fill_row(A, p);
    }
    const bool keep = kept_.valid && kept_.gen + 1 == gen_;
    if (keep) { xrow_old_.swap(xrow_); xent_old_.swap(xent_); }
    build_extras(A);
    done = true;
    if (keep) {  // the kept residual stays, but for these rows and those whose rank-one couplings changed
      kept_.gen = gen_;
      for (std::size_t b : bodies) kept_.dirty.push_back(sweep_.pos[b]);
      for (std::size_t p = 0; p < n; ++p)
        if (!same_extras(p)) kept_.dirty.push_back(p);
    }
    return n;
  }
  // Colours of the most coloured chunk (0 without SGS), and the segments (chunk, colour) of a sweep.
  int colors() const noexcept { return sgs_ ? sweep_.colours : 0; }
  std::size_t segments() const noexcept { return sgs_ ? sweep_.seg_start.size() - 1 : 0; }
  // The sweep order (body of each internal row) and where each segment starts in it, [0, …, n] (tests).
  const std::vector<std::size_t>& sweep_order() const noexcept { return sweep_.order; }
  const std::vector<std::size_t>& segment_starts() const noexcept { return sweep_.seg_start; }

  // Solves A x = b; x holds the initial guess on entry.  tol > 0 replaces
  // the configured tolerance for this solve (the contact set's trial passes).
  // slot ≥ 0 (one of kSlots): the SGS-CG's state at the end is kept there; with
  // `resume` the solve continues the CG kept in the slot instead (and keeps nothing), for a
  // solve of the same system (the matrix last set, the same b) to a tighter
  // tolerance, from the x the kept solve returned: the contact set's refined
  // pass after a trial pass that held (dynamics.hpp).  The continued CG keeps
  // its Krylov space and skips a restart's products; the contract is the same
  // (the true residual ≤ tol, checked with a fresh product).  A slot whose
  // matrix or b has changed since is not continued: the solve restarts.
  static constexpr int kSlots = 2;
  SolveReport solve(const std::vector<double>& b, std::vector<double>& x, double tol = 0.0, int slot = -1,
                    bool resume = false) {
    tol_ = tol > 0.0 ? tol : p_.tol;
    const std::size_t m = b.size();
    x.resize(m, 0.0);
    SolveReport rep;
    bi_.resize(m);
    xi_.resize(m);
    to_internal(b, bi_);
    to_internal(x, xi_);
    const double bnorm = std::sqrt(dot(bi_, bi_));
    if (bnorm == 0.0) {
      std::fill(x.begin(), x.end(), 0.0);
      rep.converged = true;
      return rep;
    }
    for (int pass = 0; pass < 3; ++pass) {  // resume if the recurrence drifted from the true residual
      if (sgs_) {
        Paused* keep = slot >= 0 && slot < kSlots ? &paused_[slot] : nullptr;
        sgs_cg(bi_, xi_, bnorm, rep, keep, resume && pass == 0);  // ends with the true residual of its last iterate
      } else {
        if (A_->symmetric()) cg(bi_, xi_, bnorm, rep);
        else bicgstab(bi_, xi_, bnorm, rep);
        rep.residual = residual_internal(bi_, xi_, bnorm, rep.worst_body);
      }
      rep.converged = rep.residual <= tol_;
      if (rep.converged || rep.iterations >= p_.max_iter || rep.indefinite) break;
    }
    from_internal(xi_, x);
    if (kept_.pending) {  // the kept residual's b and x (solve's next call writes bi_, xi_ afresh)
      kept_.b.swap(bi_);
      kept_.x.swap(xi_);
      kept_.pending = false;
      kept_.valid = true;
    }
    return rep;
  }

  // ‖b − A x‖/‖b‖ (original numbering) and the body with the largest residual block.
  double true_residual(const std::vector<double>& b, const std::vector<double>& x, double bnorm,
                       std::size_t& worst) {
    bi_.resize(b.size());
    xi_.resize(b.size());
    to_internal(b, bi_);
    to_internal(x, xi_);
    return residual_internal(bi_, xi_, bnorm, worst);
  }

 private:
  // ---- numbering (sweep_order.hpp) ------------------------------------------
  // The sweep order, and the reduction blocks of its segments; no SGS: one segment in the key's order.
  void number(const BlockMatrix& A, const std::vector<std::uint64_t>* key) {
    sweep_.build(A, key, p_.chunk, sgs_);  // without SGS build() makes one segment
    const std::vector<std::size_t>& st = sweep_.seg_start;
    const std::size_t ns = st.size() - 1;
    bbase_.assign(ns + 1, 0);  // reduction blocks of the sweeps, segment by segment
    for (std::size_t q = 0; q < ns; ++q) bbase_[q + 1] = bbase_[q] + (st[q + 1] - st[q] + kBlock - 1) / kBlock;
    bsum_.resize(bbase_[ns]);
  }
  void to_internal(const std::vector<double>& v, std::vector<double>& w) const {
    par_for(sweep_.order.size(), threads_, [&](std::size_t p) {
      for (int t = 0; t < 6; ++t) w[6 * p + t] = v[6 * sweep_.order[p] + t];
    });
  }
  void from_internal(const std::vector<double>& w, std::vector<double>& v) const {
    par_for(sweep_.order.size(), threads_, [&](std::size_t p) {
      for (int t = 0; t < 6; ++t) v[6 * sweep_.order[p] + t] = w[6 * p + t];
    });
  }

  // Row storage in internal numbering: per row its blocks (column-major,
  // oriented for the row), the neighbours earlier in the sweep order first
  // (slots [row_, mid_)), then the later ones ([mid_, row_+1)).  Compact
  // rows store groups of four entries (CompactGroup; slot e is lane e % 4 of
  // group e / 4), each half padded with zero entries pointing at the row.
  void build_rows(const BlockMatrix& A) {
    const std::size_t n = A.bodies();
    compact_ = A.compact();
    const std::size_t w = compact_ ? 4 : 1;
    row_.assign(n + 1, 0);
    mid_.resize(n);
    par_for(n, threads_, [&](std::size_t p) {  // halves' lengths, padded
      const std::size_t b = sweep_.order[p];
      std::size_t lo = 0, all = A.entries_end(b) - A.entries_begin(b);
      for (std::size_t e = A.entries_begin(b); e < A.entries_end(b); ++e) {
        std::size_t kp, c;
        bool lower;
        A.entry_pair(e, kp, lower, c);
        lo += sweep_.pos[c] < p;
      }
      mid_[p] = (lo + w - 1) / w * w;
      row_[p + 1] = mid_[p] + (all - lo + w - 1) / w * w;
    });
    for (std::size_t p = 0; p < n; ++p) {
      mid_[p] += row_[p];
      row_[p + 1] += row_[p];
    }
    rcol_.resize(row_[n]);
    blk_.resize(compact_ ? 0 : row_[n]);
    cgrp_.resize(compact_ ? row_[n] / 4 : 0);
    dcm_.resize(n);
    par_for(n, threads_, [&](std::size_t p) { fill_row(A, p); });
  }
  // Row p's diagonal block and entries (build_rows' layout).
  void fill_row(const BlockMatrix& A, std::size_t p) {
    const std::size_t b = sweep_.order[p];
    const Block6& D = A.diag(b);
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) dcm_[p][6 * c + r] = D[6 * r + c];
    std::size_t k[2] = {row_[p], mid_[p]};  // next slot of the lower and the upper half
    for (std::size_t e = A.entries_begin(b); e < A.entries_end(b); ++e) {
      std::size_t kp, c;
      bool lower;
      A.entry_pair(e, kp, lower, c);
      const std::size_t q = sweep_.pos[c], slot = k[q < p ? 0 : 1]++;
      rcol_[slot] = static_cast<std::uint32_t>(q);
      if (compact_) {
        cgrp_[slot / 4].set(static_cast<int>(slot % 4), polylub::coupling_row(A.compact_pair(kp), lower));
      } else {
        const Block6* blk; bool tr;
        A.entry_block(e, blk, tr, c);
        Block6& o = blk_[slot];
        for (int r = 0; r < 6; ++r)
          for (int t = 0; t < 6; ++t) o[6 * t + r] = tr ? (*blk)[6 * t + r] : (*blk)[6 * r + t];
      }
    }
    if (!compact_) return;
    for (int h = 0; h < 2; ++h)  // padding: zero entries pointing at the row
      for (const std::size_t end = h == 0 ? mid_[p] : row_[p + 1]; k[h] < end; ++k[h]) {
        rcol_[k[h]] = static_cast<std::uint32_t>(p);
        cgrp_[k[h] / 4].set(static_cast<int>(k[h] % 4), RowCompact{0, 0, 0, 0, 0, 0, 0, 0});
      }
  }

  // The rank-one couplings (A.rank_ones(), sliding contacts) per internal row,
  // the earlier rows first ([xrow_, xmid_)), then the later ([xmid_, xrow_+1)),
  // in the order of the list: deterministic.
  struct Extra {
    std::uint32_t col;
    double c;
    double a[6], b[6];  // row part, column part: y_row −= c a (b·x_col)
  };
  void build_extras(const BlockMatrix& A) {
    const std::size_t n = A.bodies();
    const std::vector<PairRankOne>& r1 = A.rank_ones();
    xrow_.assign(n + 1, 0);
    xmid_.assign(n, 0);
    xent_.clear();
    if (r1.empty()) return;
    std::vector<std::size_t> lo(n, 0);
    for (const PairRankOne& e : r1) {
      const std::size_t p = sweep_.pos[A.pair_i(e.k)], q = sweep_.pos[A.pair_j(e.k)];
      ++xrow_[p + 1];
      ++xrow_[q + 1];
      ++lo[q < p ? p : q];  // the later row sees the earlier one in its lower half
    }
    for (std::size_t p = 0; p < n; ++p) xrow_[p + 1] += xrow_[p];
    std::vector<std::size_t> fl(n), fu(n);
    for (std::size_t p = 0; p < n; ++p) { xmid_[p] = xrow_[p] + lo[p]; fl[p] = xrow_[p]; fu[p] = xmid_[p]; }
    xent_.resize(xrow_[n]);
    for (const PairRankOne& e : r1) {
      const std::size_t p = sweep_.pos[A.pair_i(e.k)], q = sweep_.pos[A.pair_j(e.k)];
      Extra& u = xent_[q < p ? fl[p]++ : fu[p]++];  // row of i, column j
      Extra& v = xent_[p < q ? fl[q]++ : fu[q]++];  // row of j, column i
      u.col = static_cast<std::uint32_t>(q);
      v.col = static_cast<std::uint32_t>(p);
      u.c = v.c = e.c;
      for (int t = 0; t < 6; ++t) { u.a[t] = v.b[t] = e.wi[t]; u.b[t] = v.a[t] = e.wj[t]; }
    }
  }
  // Whether row p's rank-one couplings are those of the last list (xrow_old_, xent_old_), to the bit.
  bool same_extras(std::size_t p) const noexcept {
    if (xrow_old_.size() != xrow_.size()) return false;
    const std::size_t a0 = xrow_old_[p], a1 = xrow_old_[p + 1], b0 = xrow_[p];
    if (a1 - a0 != xrow_[p + 1] - b0) return false;
    for (std::size_t e = 0; e < a1 - a0; ++e) {
      const Extra &u = xent_old_[a0 + e], &v = xent_[b0 + e];
      if (u.col != v.col || std::memcmp(&u.c, &v.c, sizeof u.c) != 0 || std::memcmp(u.a, v.a, sizeof u.a) != 0 ||
          std::memcmp(u.b, v.b, sizeof u.b) != 0)
        return false;
    }
    return true;
  }
  R6 extra_madd(std::size_t x0, std::size_t x1, const double* x, R6 acc) const noexcept {
    for (std::size_t e = x0; e < x1; ++e) {
      const Extra& u = xent_[e];
      const double* xc = x + 6 * u.col;
      double s = 0.0;
      for (int t = 0; t < 6; ++t) s += u.b[t] * xc[t];
      acc = acc - (u.c * s) * load6(u.a);
    }
    return acc;
  }
  // acc + the earlier (lower) or later (upper) half of row p times x
  R6 lower_madd(std::size_t p, const double* x, R6 acc) const noexcept {
    return extra_madd(xrow_[p], xmid_[p], x, row_madd(row_[p], mid_[p], x, acc));
  }
  R6 upper_madd(std::size_t p, const double* x, R6 acc) const noexcept {
    return extra_madd(xmid_[p], xrow_[p + 1], x, row_madd(mid_[p], row_[p + 1], x, acc));
  }

  // acc + Σ_{e ∈ [e0, e1)} (block of e) x_col(e)
  R6 row_madd(std::size_t e0, std::size_t e1, const double* x, R6 acc) const noexcept {
    if (compact_) return compact_groups_madd(cgrp_.data(), e0 / 4, e1 / 4, rcol_.data(), x, acc);
    for (std::size_t e = e0; e < e1; ++e) acc = colmajor_madd(blk_[e], load6(x + 6 * rcol_[e]), acc);
    return acc;
  }
  R6 row_product(std::size_t p, const double* x) const noexcept {
    return upper_madd(p, x, lower_madd(p, x, colmajor_mul(dcm_[p], load6(x + 6 * p))));
  }

  // y = A x (internal numbering).
  void multiply(const double* x, double* y) const {
    par_for(sweep_.order.size(), threads_, [&](std::size_t p) { store6(y + 6 * p, row_product(p, x)); });
  }
  // r_ = b − A x; returns ‖r_‖/bnorm and the body with the largest residual block.
  double residual_internal(const std::vector<double>& b, const std::vector<double>& x, double bnorm,
                           std::size_t& worst) {
    const std::size_t n = sweep_.order.size();
    r_.resize(b.size());
    row_sum_.resize(n);
    par_for(n, threads_, [&](std::size_t p) { residual_row(p, b.data(), x.data()); });
    return residual_norm(bnorm, worst);
  }
  // Row p of r_ = b − A x, and its square in row_sum_.
  void residual_row(std::size_t p, const double* b, const double* x) {
    const R6 r = load6(b + 6 * p) - row_product(p, x);
    store6(r_.data() + 6 * p, r);
    row_sum_[p] = dot6(r, r);
  }
  // The true residual a solve returned with (r_, row_sum_ of its b and x), kept for the next solve's start
  // (residual_start), and the rows update_matrix has changed since.
  struct KeptResidual {
    bool valid = false, pending = false;  // pending: of the solve in progress, whose b and x are bi_, xi_
    std::uint64_t gen = 0;  // the matrix it is of (gen_), rows `dirty` aside
    std::vector<double> r, sq, b, x;
    std::vector<std::size_t> dirty;
  };
  // (b and x are the solve's bi_ and xi_, which solve() hands over when it returns: kept_.pending.)
  void keep_residual() {
    kept_.r.swap(r_);  // r_ and row_sum_ are written before they are read again
    kept_.sq.swap(row_sum_);
    kept_.dirty.clear();
    kept_.gen = gen_;
    kept_.pending = true;
  }
  // r_ = b − A x at a solve's start: from the residual kept by the last solve when x is that solve's to the bit
  // and only a few rows of A (update_matrix) and of b have changed since (the later passes of the contact set),
  // recomputing those rows only; else the full product.  The rows are the ones the full product gives, so the
  // result is the same to the bit.
  double residual_start(const std::vector<double>& b, const std::vector<double>& x, double bnorm,
                        std::size_t& worst) {
    const std::size_t n = sweep_.order.size();
    const bool usable = kept_.valid && kept_.gen == gen_ && kept_.x.size() == x.size() && kept_.b.size() == b.size() &&
                        kept_.sq.size() == n && std::memcmp(kept_.x.data(), x.data(), x.size() * sizeof(double)) == 0;
    kept_.valid = false;
    start_rows_ = n;
    if (!usable) return residual_internal(b, x, bnorm, worst);
    std::vector<unsigned char>& f = dirty_flag_;
    f.assign(n, 0);
    for (std::size_t p : kept_.dirty) f[p] = 1;
    par_for(n, threads_, [&](std::size_t p) {
      if (std::memcmp(kept_.b.data() + 6 * p, b.data() + 6 * p, 6 * sizeof(double)) != 0) f[p] = 1;
    });
    std::vector<std::size_t>& d = kept_.dirty;
    d.clear();
    for (std::size_t p = 0; p < n; ++p)
      if (f[p]) d.push_back(p);
    if (4 * d.size() > n) return residual_internal(b, x, bnorm, worst);
    start_rows_ = d.size();
    r_.swap(kept_.r);
    row_sum_.swap(kept_.sq);
    par_for(d.size(), threads_, [&](std::size_t k) { residual_row(d[k], b.data(), x.data()); });
    return residual_norm(bnorm, worst);
  }
  // ‖r_‖/bnorm from row_sum_, and the body with the largest residual block.
  double residual_norm(double bnorm, std::size_t& worst) const {
    const std::size_t n = sweep_.order.size();
    double best = -1.0;
    worst = 0;
    for (std::size_t p = 0; p < n; ++p)
      if (row_sum_[p] > best) { best = row_sum_[p]; worst = sweep_.order[p]; }
    return std::sqrt(det_dot(row_sum_.data(), nullptr, n, threads_)) / bnorm;
  }
  double dot(const std::vector<double>& u, const std::vector<double>& v) const {
    return det_dot(u.data(), v.data(), u.size(), threads_);
  }
  double row_total() const { return det_dot(row_sum_.data(), nullptr, sweep_.order.size(), threads_); }
  void precondition(const std::vector<double>& r, std::vector<double>& z) const {
    par_for(inv_.size(), threads_,
            [&](std::size_t p) { store6(z.data() + 6 * p, colmajor_mul(inv_[p], load6(r.data() + 6 * p))); });
  }

  // ---- symmetric block Gauss–Seidel, Eisenstat's form ----------------------
  // A = L + D + Lᵀ in the sweep order (the rows of one segment are not
  // coupled, so a sweep is parallel within a segment, and deterministic).
  void backward(const double* u, double* t) const {  // t = (D + Lᵀ)⁻¹ u
    for (std::size_t q = sweep_.seg_start.size() - 1; q-- > 0;)
      segment_rows(q, true, [&](std::size_t p) { sweep_row(p, u, t, false); });
  }
  void sweep_row(std::size_t p, const double* r, double* y, bool lower) const {
    const R6 acc = lower ? lower_madd(p, y, zero6()) : upper_madd(p, y, zero6());
    store6(y + 6 * p, colmajor_mul(inv_[p], load6(r + 6 * p) - acc));
  }
  // One CG iteration around one Eisenstat product (Eisenstat 1981).  Â =
  // F Ã Fᵀ with F = (D̃ + L)⁻¹, where D̃ = (inv_)⁻¹ is the (symmetric)
  // diagonal the sweeps actually invert, D up to rounding, and Ã = L + D̃ + Lᵀ.
  // With t = Fᵀ p (backward sweep), p − D̃ t = u, the sum of the upper blocks
  // times t that the sweep has just formed, so
  //     Â p = t + F u,   p·Â p = p·t + t·u   (as pᵀ F = tᵀ),
  //     D̃ Â p = p − Σ_lower L F u            (D̃ F u = u − Σ_lower L F u).
  // p·Âp is thus known after the backward sweep, and the forward sweep that
  // forms F u also applies the CG update of its row: y += α p, r −= α Â p,
  // z −= α D̃ Â p (z = D̃ r, the preconditioned residual).  Symmetric for Ã
  // without a product with D; the refinement in sgs_cg corrects for Ã ≠ A.
  // The dot products are summed in fixed blocks of rows (segment_blocks):
  // deterministic.
  //
  // backward_step: p ← z + β p, t = Fᵀ p, y_ ← u; returns p·Â p.
  double backward_step(double beta) {
    double *pv = p_vec_.data(), *t = t_.data(), *y = y_.data();
    const double* z = z_.data();
    for (std::size_t c = sweep_.seg_start.size() - 1; c-- > 0;)
      segment_blocks(c, true, [&](std::size_t p) {
        const R6 u = upper_madd(p, t, zero6());
        const R6 v = load6(z + 6 * p) + beta * load6(pv + 6 * p), tp = colmajor_mul(inv_[p], v - u);
        store6(pv + 6 * p, v);
        store6(t + 6 * p, tp);
        store6(y + 6 * p, u);
        return mul6(v + u, tp);
      });
    return blocks_total();
  }
  // forward_step: y_ ← F u, the update with α; returns r·z.
  double forward_step(double alpha) {
    const double *pv = p_vec_.data(), *t = t_.data();
    double *y = y_.data(), *yt = yt_.data(), *r = r_.data(), *z = z_.data();
    for (std::size_t c = 0; c + 1 < sweep_.seg_start.size(); ++c)
      segment_blocks(c, false, [&](std::size_t p) {
        const std::size_t o = 6 * p;
        const R6 l = lower_madd(p, y, zero6());
        const R6 fu = colmajor_mul(inv_[p], load6(y + o) - l), v = load6(pv + o);
        store6(y + o, fu);
        store6(yt + o, load6(yt + o) + alpha * v);
        const R6 rn = load6(r + o) - alpha * (load6(t + o) + fu), zn = load6(z + o) - alpha * (v - l);
        store6(r + o, rn);
        store6(z + o, zn);
        return mul6(rn, zn);
      });
    return blocks_total();
  }
  // The rows of segment c (in reverse when `reverse`) in fixed blocks of
  // kBlock rows, parallel over the blocks; f(p) returns a row's six products,
  // summed per block in row order into bsum_.  The blocks do not depend on
  // the thread count, nor does blocks_total(): deterministic.
  static constexpr std::size_t kBlock = 32;
  // A sweep's row (its compact entries, an inverse, the CG update) counts as
  // this many rows of the engine's simple loops (par_for_work): a segment of
  // a sweep goes parallel beyond par_threshold()/64 = 64 rows (two blocks).
  // Beyond 512 rows (8, until the twenty-fourth session) the small colours of
  // each chunk, 17 % of the rows at N = 10^5, ran on one thread; beyond 64 a
  // two-thread solve takes about 2-4 % less time at N = 4,000-10^5 (ab_solve,
  // docs/benchmarks.md "Threads by problem size", twenty-fourth session).
  static constexpr std::size_t kSweepWork = 64;
  // f(p) for each row p of segment c (in reverse when `reverse`), parallel as a sweep's rows weigh.
  template <class F>
  void segment_rows(std::size_t c, bool reverse, F&& f) const {
    const std::size_t c0 = sweep_.seg_start[c], len = sweep_.seg_start[c + 1] - c0;
    par_for_work(len, kSweepWork * len, threads_, [&](std::size_t k) { f(reverse ? c0 + len - 1 - k : c0 + k); });
  }
  template <class F>
  void segment_blocks(std::size_t c, bool reverse, F&& f) {
    const std::size_t c0 = sweep_.seg_start[c], len = sweep_.seg_start[c + 1] - c0, nb = (len + kBlock - 1) / kBlock;
    R6* out = bsum_.data() + bbase_[c];
    par_for_work(nb, kSweepWork * len, threads_, [&](std::size_t j) {
      R6 s = zero6();
      for (std::size_t k = j * kBlock, k1 = std::min(len, k + kBlock); k < k1; ++k)
        s = s + f(reverse ? c0 + len - 1 - k : c0 + k);
      out[j] = s;
    });
  }
  double blocks_total() const {
    double s = 0.0;
    for (const R6& b : bsum_) s += hsum6(b);
    return s;
  }

  // ‖(D̃ + L) r̂‖ = ‖z + L r̂‖: the residual b − A x of the current iterate as
  // the CG recurrence has it (r_ = r̂, z_ = D̃ r̂).
  double recurrence_residual() {
    par_for(sweep_.order.size(), threads_, [&](std::size_t p) {
      const R6 v = lower_madd(p, r_.data(), load6(z_.data() + 6 * p));
      row_sum_[p] = dot6(v, v);
    });
    return std::sqrt(row_total());
  }
  // The inner target, a fraction of tol; the true residual is checked after, and a solve that misses tol is
  // refined.  0.8 (0.4 until the fifteenth session): 17-20 % fewer CG iterations, 2-3 % more set passes, and
  // the error budget of docs/engine.md §5 re-measured with it.
  static constexpr double kAim = 0.8;

  // SGS-preconditioned CG in Eisenstat's form: with x = Fᵀ y, CG on
  // Â y = F b preconditioned by D̃ (z = D̃ r̂) has the spectrum of SGS-PCG on
  // Ã (D̃ F Ã Fᵀ is similar to Fᵀ D̃ F Ã = M_SGS⁻¹ Ã), and each iteration
  // costs one forward and one backward sweep.  Wrapped in iterative refinement:
  // each pass solves A δ = b − A x for the correction from δ = 0 (Ã differs
  // from A at the level of rounding × cond(D_b), the explicit inverses of the
  // 6×6 diagonal blocks; refining against the true residual removes that).
  // Ends with rep.residual, rep.worst_body of the returned x.
  // A solve's SGS-CG as its last refinement pass left it (solve, `slot`).
  struct Paused {
    bool valid = false;
    std::uint64_t gen = 0;  // the matrix it ran on (gen_)
    double bnorm = 0.0, rz = 0.0, rz0 = 0.0, rn = 0.0, beta = 0.0;
    std::vector<double> x0, yt, p, r, z;  // the pass's start, its iterate y, direction, r̂ and z = D̃ r̂
  };
  void sgs_cg(const std::vector<double>& b, std::vector<double>& x, double bnorm, SolveReport& rep, Paused* keep,
              bool resume) {
    const std::size_t m = b.size();
    t_.resize(m); y_.resize(m); z_.resize(m); p_vec_.resize(m); yt_.resize(m); row_sum_.resize(m / 6);
    // from: the kept CG to continue (resume); save: where this solve keeps its own (not when it continues one)
    Paused* from = resume && keep && keep->valid && keep->gen == gen_ && keep->bnorm == bnorm && keep->x0.size() == m
                       ? keep : nullptr;
    Paused* save = resume ? nullptr : keep;
    if (keep) keep->valid = false;
    for (int pass = 0;; ++pass) {
      double rz = 0.0, rz0 = 0.0, rn = 0.0, beta = 0.0;
      if (from) {  // the kept CG: its start x0, iterate yt, direction, recurrence and scalars
        x.swap(from->x0);
        yt_.swap(from->yt);
        p_vec_.swap(from->p);
        r_.swap(from->r);
        z_.swap(from->z);
        rz = from->rz; rz0 = from->rz0; rn = from->rn; beta = from->beta;
        from = nullptr;
      } else {
        // r_ = b − A x (at the start, from the residual the last solve kept where it can)
        rep.residual = pass == 0 ? residual_start(b, x, bnorm, rep.worst_body) : residual_internal(b, x, bnorm, rep.worst_body);
        if (rep.residual <= tol_ || pass == 10 || rep.iterations >= p_.max_iter || rep.indefinite) {
          keep_residual();
          return;
        }
        rn = rep.residual * bnorm;
        // r̂ = F (b − A x) in place (a row reads only its own entry of r), z = D̃ r̂
        for (std::size_t c = 0; c + 1 < sweep_.seg_start.size(); ++c)
          segment_rows(c, false, [&](std::size_t p) {
            const R6 v = load6(r_.data() + 6 * p) - lower_madd(p, r_.data(), zero6()),
                     rh = colmajor_mul(inv_[p], v);
            store6(r_.data() + 6 * p, rh);
            store6(z_.data() + 6 * p, v);
            row_sum_[p] = dot6(rh, v);
          });
        std::fill(yt_.begin(), yt_.end(), 0.0);
        std::fill(p_vec_.begin(), p_vec_.end(), 0.0);
        rz = rz0 = row_total();
      }
      // Stop when the recurrence's D̃-norm has fallen by the factor the true
      // residual needs; there, measure the true residual the recurrence
      // stands for, (D̃ + L) r̂ = z + L r̂ (half a sweep), and go on to the
      // D̃-norm that puts it at kAim·tol.
      double target = std::sqrt(rz0) * std::min(0.5, tol_ * bnorm / rn);
      bool measured = false;
      while (rep.iterations < p_.max_iter) {
        if (!(std::sqrt(rz) > target)) {
          if (measured) break;
          measured = true;
          const double est = recurrence_residual(), aim = kAim * tol_ * bnorm;
          if (!(est > aim)) break;
          target = std::sqrt(rz) * aim / est;
          continue;
        }
        const double pq = backward_step(beta);  // p = z + β p, p·Â p
        if (!(pq > 0.0)) {
          rep.indefinite = pq <= 0.0 || !std::isfinite(pq);
          break;
        }
        ++rep.iterations;
        const double rz_new = forward_step(rz / pq);
        beta = rz_new / rz;
        rz = rz_new;
      }
      if (save) {  // keep this pass's CG (its buffers swapped out, O(1)), to be continued by a resume
        save->z.resize(m);
        z_.swap(save->z);
        save->x0 = x;
      }
      backward(yt_.data(), z_.data());  // δ = Fᵀ y
      for (std::size_t k = 0; k < m; ++k) x[k] += z_[k];
      if (save) {
        yt_.swap(save->yt);
        p_vec_.swap(save->p);
        r_.swap(save->r);
        yt_.resize(m); p_vec_.resize(m); r_.resize(m);
        save->rz = rz; save->rz0 = rz0; save->rn = rn; save->beta = beta;
        save->gen = gen_; save->bnorm = bnorm; save->valid = !rep.indefinite;
      }
    }
  }

  // The preconditioner-agnostic Krylov methods (krylov.hpp) on this matrix with block Jacobi.
  void cg(const std::vector<double>& b, std::vector<double>& x, double bnorm, SolveReport& rep) {
    krylov_cg(b, x, bnorm, tol_, p_.max_iter, threads_, kry_ops(), r_, z_, p_vec_, q_, rep.iterations, rep.indefinite);
  }
  void bicgstab(const std::vector<double>& b, std::vector<double>& x, double bnorm, SolveReport& rep) {
    krylov_bicgstab(b, x, bnorm, tol_, p_.max_iter, kry_ops(), r_, p_vec_, q_, rep.iterations);
  }
  KrylovOps kry_ops() const {
    return {[this](const double* x, double* y) { multiply(x, y); },
            [this](const std::vector<double>& r, std::vector<double>& z) { precondition(r, z); },
            [this](const std::vector<double>& u, const std::vector<double>& v) { return dot(u, v); }};
  }

  Paused paused_[kSlots];
  std::uint64_t gen_ = 0;  // counts the matrices set (set_matrix, update_matrix)

  SolverParams p_;
  double tol_ = 1e-10;  // of the solve in progress
  const BlockMatrix* A_ = nullptr;
  int threads_ = 1;
  bool sgs_ = false;
  std::vector<BlockFactor> fac_;                 // caller's numbering
  std::vector<unsigned char> bad_;
  SweepOrder sweep_;  // sweep_.order[p] = body, sweep_.pos[body] = p, the segments
  std::vector<std::size_t> row_, mid_, bbase_;
  std::vector<R6> bsum_;
  std::vector<std::uint32_t> rcol_;
  std::vector<Block6> blk_, dcm_, inv_;
  bool compact_ = false;
  std::vector<CompactGroup> cgrp_;
  std::vector<Extra> xent_;
  std::vector<std::size_t> xrow_, xmid_;
  std::vector<std::size_t> xrow_old_;  // update_matrix: the couplings before, for the kept residual
  std::vector<Extra> xent_old_;
  std::vector<double> bi_, xi_, r_, z_, p_vec_, q_, t_, y_, yt_, row_sum_;
  KeptResidual kept_;
  std::vector<unsigned char> dirty_flag_;  // residual_start: the rows to recompute
  std::size_t start_rows_ = 0;  // rows the last start of an SGS CG computed (residual_start)
};

}  // namespace polylub::engine
