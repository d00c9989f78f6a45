// Shared by the C++ tests: a vector of three standard normal components.
#pragma once

#include <random>

#include "polylub/vec.hpp"

namespace polylub::test {
inline Vec3 rnd(std::mt19937_64& g) {
  std::normal_distribution<double> N;
  return {N(g), N(g), N(g)};
}
}  // namespace polylub::test
