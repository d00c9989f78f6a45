// polylub engine: the order of the symmetric Gauss–Seidel sweeps (solver.hpp).
//
// The bodies in spatial order (by (key, index): a Morton key) are cut into
// chunks of `chunk` bodies; each chunk is coloured greedily in that order
// among its own couplings; the sweep order is (chunk, colour, spatial rank),
// and a segment (one colour of one chunk) holds rows that are not coupled, so
// a sweep is parallel within a segment.  Rows coupled across chunks meet in
// the sweep order like rows of different colours: symmetric Gauss–Seidel,
// and Eisenstat's form of it, hold for any order of the rows.
// The global multicolour order (one chunk) runs a colour's rows spread over
// the whole box one after the other, so that at N = 10⁵ a row's neighbours
// of other colours were last touched a whole sweep of ~100 MB earlier; a
// chunk's segments follow one another within a few MB (docs/engine.md §5,
// docs/benchmarks.md "Twentieth session").  Without colouring (`colour`
// false: the solvers without sweeps) one segment in the spatial order.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

#include "engine/resistance_matrix.hpp"

namespace polylub::engine {

class SweepOrder {
 public:
  std::vector<std::size_t> order;      // order[p]: the body of internal row p
  std::vector<std::size_t> pos;        // pos[body]: its internal row
  std::vector<std::size_t> seg_start;  // where each segment starts in `order`, then n
  int colours = 0;                     // of the most coloured chunk

  void build(const BlockMatrix& A, const std::vector<std::uint64_t>* key, std::size_t chunk, bool colour) {
    const std::size_t n = A.bodies();
    std::vector<std::size_t>& sp = sp_;
    sp.resize(n);
    std::iota(sp.begin(), sp.end(), std::size_t{0});
    if (key && key->size() == n) {  // by (key, index): the stable order by key
      kb_.resize(n);
      for (std::size_t b = 0; b < n; ++b) kb_[b] = {(*key)[b], b};
      std::sort(kb_.begin(), kb_.end());
      for (std::size_t b = 0; b < n; ++b) sp[b] = kb_[b].second;
    }
    chunk = colour ? std::max<std::size_t>(chunk, 1) : std::max<std::size_t>(n, 1);
    std::vector<std::size_t>& ch = chunk_of_;  // body → its chunk
    ch.resize(n);
    for (std::size_t k = 0; k < n; ++k) ch[sp[k]] = k / chunk;
    std::vector<int>& col = col_;
    col.assign(n, 0);
    int ncol = 1;
    if (colour) {
      std::fill(col.begin(), col.end(), -1);
      std::vector<std::size_t>& mark = mark_;
      mark.clear();
      for (std::size_t b : sp) {
        for (std::size_t e = A.entries_begin(b); e < A.entries_end(b); ++e) {
          std::size_t k, c;
          bool lower;
          A.entry_pair(e, k, lower, c);
          const int q = col[c];
          if (q >= 0 && ch[c] == ch[b]) {  // a coloured neighbour of the same chunk
            if (mark.size() <= static_cast<std::size_t>(q)) mark.resize(q + 1, n);
            mark[q] = b;
          }
        }
        int q = 0;
        while (static_cast<std::size_t>(q) < mark.size() && mark[q] == b) ++q;
        col[b] = q;
        ncol = std::max(ncol, q + 1);
      }
    }
    colours = ncol;
    // segments (chunk, colour), in that order; the empty ones dropped
    const std::size_t nseg = ((n + chunk - 1) / chunk) * static_cast<std::size_t>(ncol);
    auto seg = [&](std::size_t b) { return ch[b] * static_cast<std::size_t>(ncol) + static_cast<std::size_t>(col[b]); };
    std::vector<std::size_t>& fill = fill_;
    fill.assign(nseg + 1, 0);
    for (std::size_t b = 0; b < n; ++b) ++fill[seg(b) + 1];
    for (std::size_t g = 0; g < nseg; ++g) fill[g + 1] += fill[g];
    seg_start.assign(1, 0);
    for (std::size_t g = 0; g < nseg; ++g)
      if (fill[g + 1] > fill[g]) seg_start.push_back(fill[g + 1]);
    order.resize(n);
    pos.resize(n);
    for (std::size_t b : sp) order[fill[seg(b)]++] = b;
    for (std::size_t p = 0; p < n; ++p) pos[order[p]] = p;
  }

 private:
  // scratch, kept for the next build
  std::vector<std::size_t> sp_, chunk_of_, fill_, mark_;
  std::vector<std::pair<std::uint64_t, std::size_t>> kb_;
  std::vector<int> col_;
};

}  // namespace polylub::engine
