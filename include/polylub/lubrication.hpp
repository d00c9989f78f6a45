// polylub: umbrella header.  One pair, one call: pick a form, get F, T, S.
#pragma once

#include "kernels/ball_melrose.hpp"
#include "kernels/full.hpp"
#include "kernels/lammps_poly.hpp"
#include "kernels/simplified.hpp"
#include "pair.hpp"
#include "resistance.hpp"

namespace polylub {

enum class Form : int { full = 0, simplified = 1, ball_melrose = 2, lammps_poly = 3 };
// The forms' names, index = the enum's value: the one list the engine's options,
// the pair API and Python's FORMS take them from.
inline constexpr const char* kFormNames[] = {"full", "simplified", "ball_melrose", "lammps_poly"};
inline constexpr int kForms = static_cast<int>(sizeof(kFormNames) / sizeof(kFormNames[0]));

POLYLUB_INLINE PairOutput pair_lubrication(Form form, const PairInput& in, const PairOptions& opt) noexcept {
  switch (form) {
    case Form::full: return kernels::full(in, opt);
    case Form::ball_melrose: return kernels::ball_melrose(in, opt);
    case Form::lammps_poly: return kernels::lammps_poly(in, opt);
    case Form::simplified: break;
  }
  return kernels::simplified(in, opt);
}

}  // namespace polylub
