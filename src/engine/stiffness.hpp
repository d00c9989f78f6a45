// polylub engine: contact stiffness set by an overlap target.
//
// The user states the largest overlap they accept, δ_max/min(a_i, a_j) =
// `overlap` (docs/contact.md §6).  After every step the largest overlap of the
// configuration, o, enters an exponential average over strain,
//     ō ← ō + (o − ō)(1 − e^{−Δγ/memory}),
// and kn relaxes towards the stiffness that puts ō on the target (δ ∝ 1/kn at
// fixed forces):
//     ln kn ← ln kn + (1 − e^{−Δγ/relax}) ln(ō/overlap),
// clamped to [kn_min, kn_max]; kt and kr follow in their initial ratios to kn.
// With the implicit springs (contact_implicit.hpp) the stiffness does not
// limit the step, so the control only trades the overlap against the
// conditioning of the solve.  LF_DEM adjusts kn to an overlap target in the
// same spirit (lfdem spec §4.5), with explicit springs.
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace polylub::engine {

struct StiffnessParams {
  double overlap = 0.0;   // target largest overlap δ/min(a_i, a_j); 0: kn fixed
  double memory = 0.02;   // strain memory of the overlap average
  double relax = 0.1;     // strain over which kn relaxes to its target (> 4 memory: no overshoot)
  double kn_min = 1e2, kn_max = 1e12;

  void validate() const {
    if (!(kn_min > 0.0 && kn_max >= kn_min) || !std::isfinite(kn_max))
      throw std::invalid_argument("kn_max: need 0 < kn_min <= kn_max < inf");
  }
};

// The controller's state (a checkpoint stores it).
struct StiffnessState {
  double kn = 0.0, kt = 0.0, kr = 0.0;  // in force now
  double mean = 0.0;                    // ō
  bool started = false;                 // ō holds a sample
};

class StiffnessControl {
 public:
  StiffnessControl(const StiffnessParams& p, double kn, double kt, double kr) : p_(p) {
    p_.validate();
    s_.kn = kn;
    s_.kt = kt;
    s_.kr = kr;
  }
  bool active() const noexcept { return p_.overlap > 0.0; }
  const StiffnessParams& params() const noexcept { return p_; }
  const StiffnessState& state() const noexcept { return s_; }
  void set_state(const StiffnessState& s) {
    if (!(s.kn > 0.0) || !std::isfinite(s.kn) || !(s.kt >= 0.0) || !(s.kr >= 0.0) || !std::isfinite(s.mean))
      throw std::invalid_argument("stiffness: invalid controller state");
    s_ = s;
  }

  // One step of strain dgamma ended at a configuration whose largest overlap
  // is o.  Returns the factor by which kn (and kt, kr) changed.
  double observe(double dgamma, double o) noexcept {
    if (!active() || !(dgamma > 0.0)) return 1.0;
    if (!s_.started) {
      s_.mean = o;
      s_.started = true;
    } else {
      s_.mean += (o - s_.mean) * (1.0 - std::exp(-dgamma / p_.memory));
    }
    if (!(s_.mean > 0.0)) return 1.0;  // no contacts yet
    const double g = (1.0 - std::exp(-dgamma / p_.relax)) * std::log(s_.mean / p_.overlap);
    const double kn = std::min(p_.kn_max, std::max(p_.kn_min, s_.kn * std::exp(g)));
    const double f = kn / s_.kn;
    s_.kn = kn;
    s_.kt *= f;
    s_.kr *= f;
    return f;
  }

 private:
  StiffnessParams p_;
  StiffnessState s_;
};

}  // namespace polylub::engine
