// polylub engine: the state that the pair terms carry from one
// configuration to the next (the contact springs' histories) and the pair
// kinematics that carry it, each keyed by the pair (i, j), i < j, in lists
// sorted by key (the pair list's order), so that a rebuilt neighbour list
// finds them again (docs/engine.md §11).
#pragma once

#include <cstdint>
#include <vector>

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
  double load = -1.0;  // implicit scheme: the friction load the solve balanced (< 0: explicit, from the geometry)
  int slid = -1;       // implicit scheme: 1 the contact slid, 0 it stuck (< 0: explicit)
};
using HistoryList = std::vector<HistoryEntry>;        // sorted by key
using KinematicsList = std::vector<KinematicsEntry>;  // sorted by key

}  // namespace polylub::engine
