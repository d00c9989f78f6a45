// polylub engine: contact stiffness set by an overlap target.
//
// Law "overlap" (polylub's; docs/contact.md §6).  The user states the largest
// overlap they accept, δ_max/min(a_i, a_j) = `overlap`.  After every step the
// largest overlap of the configuration, o, enters an exponential average over
// strain,
//     ō ← ō + (o − ō)(1 − e^{−Δγ/memory}),
// and kn relaxes towards the stiffness that puts ō on the target (δ ∝ 1/kn at
// fixed forces):
//     ln kn ← ln kn + (1 − e^{−Δγ/relax}) ln(ō/overlap),
// clamped to [kn_min, kn_max]; kt and kr follow in their initial ratios to kn.
// With the implicit springs (contact_implicit.hpp) the stiffness does not
// limit the step, so the control only trades the overlap against the
// conditioning of the solve.
//
// Law "lfdem" (LF_DEM's auto_determine_knkt, ../shared/spec/lfdem.md §4.5):
// once every `interval` of strain, from a total strain above `start`, the
// samples o = −min ξ = max 2δ/(a_i + a_j) over the contacts, D = max|ξ_t|, kn
// and kt enter averages weighted by Δγ_i e^{−(γ − γ_i)/memory},
//     S_x ← S_x e^{−Δγ/memory} + Δγ x,   W ← W e^{−Δγ/memory} + Δγ,   ⟨x⟩ = S_x/W
// (the first average is the first sample), and
//     kn ← kn + (⟨kn⟩⟨o⟩/overlap − kn) Δγ'/relax,   clamped to [kn_min, kn_max],
//     kt ← kt + (⟨kt⟩⟨D⟩/tangential − kt) Δγ'/relax, clamped to [kt_min, kt_max]
// (tangential = 0: kt = kn, LF_DEM's disp_tan_target = −1), with Δγ' the
// strain since the previous adjustment, the total strain at the first one (as
// in LF_DEM, which can overshoot there); kr keeps its ratio to kt.  The normal
// dashpot keeps its ratio to kn (LF_DEM's fixed relaxation time t_n; LF_DEM
// freezes each pair's dashpot at the kn of the pair's creation, a legacy
// artifact of spec §9 not reproduced: in steady shear its pairs are created
// at the kn of the recent past).
#pragma once

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "polylub/resistance.hpp"  // kPi

namespace polylub::engine {

enum class StiffnessLaw : int { overlap = 0, lfdem = 1 };

struct StiffnessParams {
  StiffnessLaw law = StiffnessLaw::overlap;
  double overlap = 0.0;   // target: largest δ/min(a_i, a_j) (overlap), largest 2δ/(a_i+a_j) (lfdem); 0: kn fixed
  double memory = 0.02;   // strain memory of the overlap average
  double relax = 0.1;     // strain over which kn relaxes to its target (> 4 memory: no overshoot)
  double kn_min = 1e2, kn_max = 1e12;
  // law lfdem only:
  double tangential = 0.0;  // target of max|ξ_t| (a length); 0: kt = kn
  double interval = 0.01;   // strain between adjustments (LF_DEM's output interval)
  double start = 0.2;       // total strain before the first adjustment (start_adjust)
  double kt_min = 0.0, kt_max = 1e12;

  void validate() const {
    if (!(kn_min > 0.0 && kn_max >= kn_min) || !std::isfinite(kn_max))
      throw std::invalid_argument("kn_max: need 0 < kn_min <= kn_max < inf");
    if (!(kt_min >= 0.0 && kt_max >= kt_min) || !std::isfinite(kt_max))
      throw std::invalid_argument("kt_max: need 0 <= kt_min <= kt_max < inf");
  }
};

// The stiffness an overlap-controlled run (law overlap) starts from: the kn
// that takes a load of 100 Stokes forces F = 100·6πμ a_min² |γ̇| (S1), or under
// stress control 10 σ·6π a_min² (|σ| the target), to the target overlap
// δ = overlap·a_min (Hooke, F = kn δ).  The control then adapts kn within a
// few tenths of a strain (docs/contact.md §6).  Not finite or ≤ 0 when the
// scales are out of range; the caller reports that.
inline double initial_kn(double overlap, double a_min, double viscosity, double shear_rate, bool stress_control,
                         double stress) noexcept {
  // 100 (10) times the Stokes force 6π a²(μ|γ̇| or |σ|) of (S1, polylub/single.hpp) on a_min at the
  // flow's speed a_min|γ̇|
  const double force = stress_control ? 10.0 * 6.0 * polylub::kPi * (a_min * a_min) * std::fabs(stress)
                                      : 100.0 * 6.0 * polylub::kPi * viscosity * (a_min * a_min) * std::fabs(shear_rate);
  return force / (overlap * a_min);
}

// The controller's state (a checkpoint stores it).
struct StiffnessState {
  double kn = 0.0, kt = 0.0, kr = 0.0;  // in force now
  double mean = 0.0;                    // ō (law overlap)
  bool started = false;                 // ō holds a sample; law lfdem: an adjustment was made
  // law lfdem: the weighted sums of o, D, kn, kt, their weight, the strain since the last adjustment, the total
  double s_o = 0.0, s_d = 0.0, s_kn = 0.0, s_kt = 0.0, w = 0.0, since = 0.0, total = 0.0;
  static constexpr int kFields = 12;  // the numbers of to_array / from_array
  void to_array(double* v) const noexcept {
    const double a[kFields] = {kn, kt, kr, mean, started ? 1.0 : 0.0, s_o, s_d, s_kn, s_kt, w, since, total};
    for (int k = 0; k < kFields; ++k) v[k] = a[k];
  }
  static StiffnessState from_array(const double* v) noexcept {
    StiffnessState s;
    s.kn = v[0], s.kt = v[1], s.kr = v[2], s.mean = v[3], s.started = v[4] != 0.0;
    s.s_o = v[5], s.s_d = v[6], s.s_kn = v[7], s.s_kt = v[8], s.w = v[9], s.since = v[10], s.total = v[11];
    return s;
  }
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
    double v[StiffnessState::kFields];
    s.to_array(v);
    bool finite = true;
    for (double x : v) finite = finite && std::isfinite(x);
    if (!(s.kn > 0.0) || !finite || !(s.kt >= 0.0) || !(s.kr >= 0.0) || !(s.w >= 0.0) || !(s.since >= 0.0))
      throw std::invalid_argument("stiffness: invalid controller state");
    s_ = s;
  }

  // Law lfdem: whether a step of strain dgamma ends in an adjustment (its samples are then needed).
  bool due(double dgamma) const noexcept {
    return p_.law == StiffnessLaw::lfdem && active() && s_.total + dgamma > p_.start &&
           s_.since + dgamma >= p_.interval * (1.0 - 1e-9);
  }
  // One step of strain dgamma ended at a configuration whose largest overlap
  // is o (law overlap: δ/min(a_i, a_j); law lfdem: 2δ/(a_i+a_j)) and largest
  // tangential stretch d.  Returns the factor by which kn changed.
  double observe(double dgamma, double o, double d = 0.0) noexcept {
    if (!active() || !(dgamma > 0.0)) return 1.0;
    if (p_.law == StiffnessLaw::lfdem) return observe_lfdem(dgamma, o, d);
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
  double observe_lfdem(double dgamma, double o, double d) noexcept {
    const bool now = due(dgamma);
    s_.total += dgamma;
    s_.since += dgamma;
    if (!now) return 1.0;
    const double dg = s_.since, decay = std::exp(-dg / p_.memory);
    s_.s_o = s_.s_o * decay + dg * o;
    s_.s_d = s_.s_d * decay + dg * d;
    s_.s_kn = s_.s_kn * decay + dg * s_.kn;
    s_.s_kt = s_.s_kt * decay + dg * s_.kt;
    s_.w = s_.w * decay + dg;
    const double step = (s_.started ? dg : s_.total) / p_.relax;  // Δγ', the total at the first adjustment
    const double kn0 = s_.kn, kt0 = s_.kt;
    const double kn_target = (s_.s_kn / s_.w) * (s_.s_o / s_.w) / p_.overlap;
    s_.kn = std::min(p_.kn_max, std::max(p_.kn_min, s_.kn + (kn_target - s_.kn) * step));
    if (p_.tangential > 0.0) {
      const double kt_target = (s_.s_kt / s_.w) * (s_.s_d / s_.w) / p_.tangential;
      s_.kt = std::min(p_.kt_max, std::max(p_.kt_min, s_.kt + (kt_target - s_.kt) * step));
    } else {
      s_.kt = s_.kn;
    }
    if (kt0 > 0.0) s_.kr *= s_.kt / kt0;
    s_.since = 0.0;
    s_.started = true;
    return s_.kn / kn0;
  }

  StiffnessParams p_;
  StiffnessState s_;
};

}  // namespace polylub::engine
