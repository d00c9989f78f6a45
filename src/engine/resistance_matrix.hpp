// polylub engine: the 6N×6N resistance matrix of 6×6 blocks (unknowns per
// body: U', ω'), with a deterministic, thread-parallel product.
//
// Diagonal blocks per body; off-diagonal blocks per pair k = (i, j): the
// upper block Up_k (rows of i, columns of j) and, for a non-symmetric matrix
// (form "lammps_poly"), the lower block Lo_k (rows of j, columns of i); a
// symmetric matrix uses Lo_k = Up_kᵀ.  `finalize()` builds, for every body,
// the list of its blocks in pair order, so that y_b = Σ (blocks of row b)·x is
// summed by one thread in a fixed order: the product is bit-identical for any
// thread count.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/parallel.hpp"
#include "polylub/pair_operator.hpp"
#include "polylub/vec.hpp"

namespace polylub::engine {

// Blocks and the compact pair: the core's (include/polylub/pair_operator.hpp, (P1)).
using polylub::Block6;
using polylub::CompactPair;
using polylub::add_diagonal_block;
using polylub::DiagonalSum;
using polylub::coupling_block;

// B += s a bᵀ (6-vectors a, b).
inline void add_outer(Block6& B, double s, const double* a, const double* b) noexcept {
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) B[6 * r + c] += s * a[r] * b[c];
}

// A rank-one coupling −c wi wjᵀ of pair k (rows of i, columns of j; its
// transpose for the rows of j): the anisotropic part of a sliding contact
// (contact_implicit.hpp, C6), kept beside the compact pairs.
struct PairRankOne {
  std::uint32_t k;
  double c;
  double wi[6], wj[6];
};

// v sized n, or a copy of o, growing its capacity with a margin of 1/8: the pair count creeps up by a few pairs
// per step, and storage sized exactly would be reallocated, its pages faulted afresh, at almost every step
// (at N = 10⁵, 32 MB of fresh pages per step; docs/benchmarks.md, "Twenty-second session").
template <class T>
void reserve_margin(std::vector<T>& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(std::min(n + n / 8, v.max_size()));
}
template <class T>
void assign_with_margin(std::vector<T>& v, std::size_t n, const T& value) {
  reserve_margin(v, n);
  v.assign(n, value);
}
template <class T>
void copy_with_margin(std::vector<T>& v, const std::vector<T>& o) {
  reserve_margin(v, o.size());
  v.assign(o.begin(), o.end());
}

class BlockMatrix {
 public:
  BlockMatrix() = default;
  BlockMatrix(const BlockMatrix&) = default;
  BlockMatrix(BlockMatrix&&) = default;
  BlockMatrix& operator=(BlockMatrix&&) = default;
  // The copy of a configuration (Dynamics' base_, when the contact set's passes are not incremental), into the
  // storage it has: every member below.
  BlockMatrix& operator=(const BlockMatrix& o) {
    if (this == &o) return *this;
    symmetric_ = o.symmetric_;
    finalized_ = o.finalized_;
    compact_ = o.compact_;
    copy_with_margin(cp_, o.cp_);
    copy_with_margin(r1_, o.r1_);
    copy_with_margin(diag_, o.diag_);
    copy_with_margin(pi_, o.pi_);
    copy_with_margin(pj_, o.pj_);
    copy_with_margin(up_, o.up_);
    copy_with_margin(lo_, o.lo_);
    copy_with_margin(start_, o.start_);
    copy_with_margin(entry_, o.entry_);
    return *this;
  }
  // compact: the pair couplings are CompactPair records (the simplified form),
  // otherwise dense blocks.
  void reset(std::size_t bodies, std::size_t pairs, bool symmetric, bool compact = false) {
    symmetric_ = symmetric;
    compact_ = compact;
    assign_with_margin(diag_, bodies, Block6{});
    reserve_margin(pi_, pairs);
    reserve_margin(pj_, pairs);
    pi_.resize(pairs);
    pj_.resize(pairs);
    assign_with_margin(up_, compact ? 0 : pairs, Block6{});
    assign_with_margin(lo_, symmetric || compact ? 0 : pairs, Block6{});
    assign_with_margin(cp_, compact ? pairs : 0, CompactPair{});
    r1_.clear();
    finalized_ = false;
  }
  // Adds −c w wᵀ on the 12 unknowns of pair k, w = (wi, wj): into the diagonal
  // blocks here, and the coupling into the dense blocks or, for compact
  // storage, into the rank-one list.  Not thread-safe (call serially).
  void add_rank_one(std::size_t k, double c, const double* wi, const double* wj) {
    add_outer(diag_[pi_[k]], -c, wi, wi);
    add_outer(diag_[pj_[k]], -c, wj, wj);
    if (compact_) {
      PairRankOne e{static_cast<std::uint32_t>(k), c, {}, {}};
      for (int t = 0; t < 6; ++t) { e.wi[t] = wi[t]; e.wj[t] = wj[t]; }
      r1_.push_back(e);
      return;
    }
    add_outer(up_[k], -c, wi, wj);
    if (!symmetric_) add_outer(lo_[k], -c, wj, wi);
  }
  // The rank-one list alone (the diagonal parts are added by the caller):
  // for a pass that rebuilds only some diagonal blocks (ContactTerm::update_to).
  void clear_rank_ones() noexcept { r1_.clear(); }
  void push_rank_one(std::size_t k, double c, const double* wi, const double* wj) {
    PairRankOne e{static_cast<std::uint32_t>(k), c, {}, {}};
    for (int t = 0; t < 6; ++t) { e.wi[t] = wi[t]; e.wj[t] = wj[t]; }
    r1_.push_back(e);
  }
  const std::vector<PairRankOne>& rank_ones() const noexcept { return r1_; }
  bool compact() const noexcept { return compact_; }
  CompactPair& compact_pair(std::size_t k) noexcept { return cp_[k]; }
  const CompactPair& compact_pair(std::size_t k) const noexcept { return cp_[k]; }
  // The dense block of an entry (compact matrices expand it; for tests and the general path).
  static Block6 expand(const CompactPair& c, bool lower) noexcept { return coupling_block(c, lower); }
  std::size_t bodies() const noexcept { return diag_.size(); }
  std::size_t pairs() const noexcept { return pi_.size(); }
  bool symmetric() const noexcept { return symmetric_; }

  Block6& diag(std::size_t b) noexcept { return diag_[b]; }
  const Block6& diag(std::size_t b) const noexcept { return diag_[b]; }
  void set_pair(std::size_t k, std::uint32_t i, std::uint32_t j) noexcept { pi_[k] = i; pj_[k] = j; }
  std::uint32_t pair_i(std::size_t k) const noexcept { return pi_[k]; }
  std::uint32_t pair_j(std::size_t k) const noexcept { return pj_[k]; }
  Block6& upper(std::size_t k) noexcept { return up_[k]; }
  const Block6& upper(std::size_t k) const noexcept { return up_[k]; }
  Block6& lower(std::size_t k) noexcept { return lo_[k]; }  // non-symmetric only

  // Builds the per-body block lists; call once after the pairs are set.
  void finalize() {
    const std::size_t n = bodies(), m = pairs();
    start_.assign(n + 1, 0);
    for (std::size_t k = 0; k < m; ++k) { ++start_[pi_[k] + 1]; ++start_[pj_[k] + 1]; }
    for (std::size_t b = 0; b < n; ++b) start_[b + 1] += start_[b];
    entry_.resize(2 * m);
    std::vector<std::size_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t k = 0; k < m; ++k) {  // pair order within each body
      entry_[fill[pi_[k]]++] = static_cast<std::uint32_t>(2 * k);      // row i: Up_k · x_j
      entry_[fill[pj_[k]]++] = static_cast<std::uint32_t>(2 * k + 1);  // row j: Lo_k · x_i
    }
    finalized_ = true;
  }
  bool finalized() const noexcept { return finalized_; }
  // Block entries of row b: [entries_begin(b), entries_end(b)); entry e = 2k (+1 for the lower block).
  std::size_t entries_begin(std::size_t b) const noexcept { return start_[b]; }
  std::size_t entries_end(std::size_t b) const noexcept { return start_[b + 1]; }
  std::uint32_t entry(std::size_t e) const noexcept { return entry_[e]; }

  // y = A x (length 6N).  `threads` already resolved (≥ 1).
  void multiply(const double* x, double* y, int threads) const noexcept {
    par_for(bodies(), threads, [&](std::size_t b) { row_product(b, x, y + 6 * b); });
    for (const PairRankOne& e : r1_) {  // the couplings of the rank-one list, in list order
      const std::size_t i = pi_[e.k], j = pj_[e.k];
      double si = 0.0, sj = 0.0;
      for (int t = 0; t < 6; ++t) { sj += e.wj[t] * x[6 * j + t]; si += e.wi[t] * x[6 * i + t]; }
      for (int t = 0; t < 6; ++t) { y[6 * i + t] -= e.c * sj * e.wi[t]; y[6 * j + t] -= e.c * si * e.wj[t]; }
    }
  }

  // y_b = (row b of A)·x, for one body, without the rank-one list (multiply adds it).
  void row_product(std::size_t b, const double* x, double* yb) const noexcept {
    mul(diag_[b], x + 6 * b, yb, false, true);
    for (std::size_t e = start_[b]; e < start_[b + 1]; ++e) {
      const std::uint32_t code = entry_[e];
      const std::size_t k = code >> 1;
      if (compact_) {
        const bool lower = (code & 1u) != 0u;
        const Block6 B = expand(cp_[k], lower);
        mul(B, x + 6 * (lower ? pi_[k] : pj_[k]), yb, false, false);
      } else if ((code & 1u) == 0u) {
        mul(up_[k], x + 6 * pj_[k], yb, false, false);
      } else if (symmetric_) {
        mul(up_[k], x + 6 * pi_[k], yb, true, false);
      } else {
        mul(lo_[k], x + 6 * pi_[k], yb, false, false);
      }
    }
  }

  // Entry e of a row: its pair, whether the row is the pair's j (lower), the column body.
  void entry_pair(std::size_t e, std::size_t& k, bool& lower, std::size_t& col) const noexcept {
    const std::uint32_t code = entry_[e];
    k = code >> 1;
    lower = (code & 1u) != 0u;
    col = lower ? pi_[k] : pj_[k];
  }
  // The block multiplying x_c in the row of b, for the entry e of row b (dense matrices).
  void entry_block(std::size_t e, const Block6*& blk, bool& transpose, std::size_t& col) const noexcept {
    const std::uint32_t code = entry_[e];
    const std::size_t k = code >> 1;
    if ((code & 1u) == 0u) { blk = &up_[k]; transpose = false; col = pj_[k]; }
    else if (symmetric_) { blk = &up_[k]; transpose = true; col = pi_[k]; }
    else { blk = &lo_[k]; transpose = false; col = pi_[k]; }
  }

  static void mul(const Block6& m, const double* x, double* y, bool transpose, bool assign) noexcept {
    for (int r = 0; r < 6; ++r) {
      double s = assign ? 0.0 : y[r];
      if (transpose) {
        for (int c = 0; c < 6; ++c) s += m[6 * c + r] * x[c];
      } else {
        for (int c = 0; c < 6; ++c) s += m[6 * r + c] * x[c];
      }
      y[r] = s;
    }
  }

 private:
  bool symmetric_ = true, finalized_ = false, compact_ = false;
  std::vector<CompactPair> cp_;
  std::vector<PairRankOne> r1_;
  std::vector<Block6> diag_;
  std::vector<std::uint32_t> pi_, pj_;
  std::vector<Block6> up_, lo_;
  std::vector<std::size_t> start_;
  std::vector<std::uint32_t> entry_;
};

}  // namespace polylub::engine
