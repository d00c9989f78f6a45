// polylub engine: the Morton (Z-order) key of a point in a periodic box, 10
// bits per axis, and the spatial order of a set of points by it.  Memory
// locality only: no result depends on it.  Used by the solver's numbering
// (dynamics.hpp) and by the packing generator's output order (packing.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "polylub/vec.hpp"

namespace polylub::engine {

// The key of x in the box [0, L) (x wrapped into it first), 10 bits per axis
// interleaved as z y x.
inline std::uint64_t morton_key(const Vec3& x, const Vec3& L) noexcept {
  auto spread = [](std::uint64_t v) {
    v &= 0x3ff;
    v = (v | (v << 16)) & 0x30000ffULL;
    v = (v | (v << 8)) & 0x300f00fULL;
    v = (v | (v << 4)) & 0x30c30c3ULL;
    v = (v | (v << 2)) & 0x9249249ULL;
    return v;
  };
  auto cell = [](double v, double len) {
    double f = v / len;
    f -= std::floor(f);
    return static_cast<std::uint64_t>(std::min(1023.0, std::max(0.0, f * 1024.0)));
  };
  return spread(cell(x.x, L.x)) | (spread(cell(x.y, L.y)) << 1) | (spread(cell(x.z, L.z)) << 2);
}

inline void morton_keys(const Vec3& L, const std::vector<Vec3>& x, std::vector<std::uint64_t>& key) {
  key.resize(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) key[i] = morton_key(x[i], L);
}

// The points' indices in the order of their keys (ties by index: a stable,
// deterministic order).
inline std::vector<std::size_t> morton_order(const Vec3& L, const std::vector<Vec3>& x) {
  std::vector<std::pair<std::uint64_t, std::size_t>> kb(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) kb[i] = {morton_key(x[i], L), i};
  std::sort(kb.begin(), kb.end());
  std::vector<std::size_t> order(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) order[k] = kb[k].second;
  return order;
}

}  // namespace polylub::engine
