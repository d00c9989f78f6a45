"""Honest steady states: where the transient ends, how many independent samples the window holds, and whether
the window is stationary at all.

The series is first put on a uniform grid of accumulated strain (time-weighted bin means, ``uniform``), so
that the adaptive step does not weigh the samples.  Then:

* **Statistical inefficiency** g = 1 + 2 Σ_{t≥1} (1 − t/T) C(t) of a series of T samples, C the normalised
  autocorrelation, the sum truncated where C first falls to ≤ 0 after ``mintime`` lags (Chodera, Swope,
  Pitera, Seok & Dill, JCTC 3, 26 (2007), eq. 16–18); g ≥ 1.  The standard error of the mean is
  sqrt(var·g/T), so a window of T samples holds N_eff = T/g independent ones.  C is computed by FFT.
* **Automated equilibration detection** (Chodera, JCTC 12, 1799 (2016), eq. 6–8): the start t0 that
  maximises N_eff(t0) = (T − t0 + 1)/g(t0) of the series x[t0:], over a grid of at most ``starts`` candidates.
* **Stationarity**: the window is called steady when it spans at least ``MIN_WINDOW`` strain (a shorter
  window underestimates its own correlation time), holds at least ``MIN_NEFF`` independent samples,
  its linear trend is within ``DRIFT_Z`` standard errors (g of the detrended residuals),
  and the detected transient is over: if it ends in the second half (``LATE``) of the run after
  ``skip_strain``, the whole run after ``skip_strain`` must show no drift (a slow drift makes the detection
  move the start towards the end, where too little is left to show it).
  Otherwise the verdict says so in words, with the strain to add to the run.

tests/test_steady.py checks g and t0 against pymbar.timeseries (installed by ``make test``) and the verdict
on stationary and drifting synthetic series.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["statistical_inefficiency", "detect_equilibration", "uniform", "Verdict", "verdict", "MIN_NEFF",
           "DRIFT_Z", "LATE", "MIN_WINDOW", "GRID"]

MIN_NEFF = 10.0  # independent samples a steady window must hold (the error bar then known to about 20 %)
DRIFT_Z = 3.0    # largest linear trend over the window, in standard errors
MIN_WINDOW = 1.0  # strain: a shorter window cannot show its own correlation time (the shear microstructure
#                  decorrelates over strains of order 1), so it is not called steady
LATE = 0.5       # the steady window must hold at least this share of the run after skip_strain
GRID = 2000      # samples of the uniform grid over the run (at most)


def _autocorrelation(x: np.ndarray) -> np.ndarray:
    """C(t) = Σ_k dx_k dx_{k+t} / ((T − t) var), t = 0..T−1 (dx = x − mean, var = mean dx²), by FFT."""
    T = x.size
    dx = x - x.mean()
    var = float(np.mean(dx * dx))
    if var == 0.0:
        return np.r_[1.0, np.zeros(T - 1)]
    n = 1 << (2 * T - 1).bit_length()
    f = np.fft.rfft(dx, n)
    s = np.fft.irfft(f * np.conj(f), n)[:T]
    return s / ((T - np.arange(T)) * var)


def statistical_inefficiency(x, mintime: int = 3) -> float:
    """g of the series x (uniformly sampled), Chodera et al. 2007 eq. 16–18; 1 for a constant series."""
    x = np.asarray(x, dtype=float)
    T = x.size
    if T < 2:
        return 1.0
    C = _autocorrelation(x)
    t = np.arange(1, T - 1)
    stop = np.nonzero((C[1:T - 1] <= 0.0) & (t > mintime))[0]
    m = stop[0] if stop.size else t.size  # lags 1..m are summed
    g = 1.0 + 2.0 * float(np.sum(C[1:m + 1] * (1.0 - t[:m] / T)))
    return max(1.0, g)


def detect_equilibration(x, starts: int = 100, mintime: int = 3):
    """(t0, g, N_eff): the start that maximises the independent samples of x[t0:] (Chodera 2016)."""
    x = np.asarray(x, dtype=float)
    T = x.size
    if T < 3:
        return 0, 1.0, float(T)
    best = (0, 1.0, -1.0)
    for t0 in np.unique(np.linspace(0, T - 2, min(starts, T - 1)).astype(int)):
        g = statistical_inefficiency(x[t0:], mintime)
        neff = (T - t0 + 1) / g
        if neff > best[2]:
            best = (int(t0), g, neff)
    return best


def uniform(x, strain, weight, width: float):
    """Time-weighted means of the records x (weights ``weight``) in bins of ``width`` of accumulated strain
    (from the first record).  Returns (bin centres in strain, means); empty bins are left out."""
    x, strain, weight = (np.asarray(a, dtype=float) for a in (x, strain, weight))
    g = strain - strain[0]
    k = np.floor(g / width * (1.0 - 1e-12)).astype(np.int64)
    k -= k.min()
    sw = np.bincount(k, weights=weight)
    sx = np.bincount(k, weights=weight * x)
    keep = sw > 0
    centre = strain[0] + (np.arange(sw.size) + 0.5) * width
    return centre[keep], sx[keep] / sw[keep]


@dataclass(frozen=True)
class Verdict:
    """Whether a window is steady: its start (strain), independent samples, drift and what to do."""

    stationary: bool
    steady_from: float           # strain where the detected steady window begins (Rheology averages from it only
    #                              when stationary, otherwise from skip_strain)
    n_effective: float           # independent samples in the window (T/g)
    correlation_strain: float    # g × the grid's bin width: strain between independent samples
    drift: float                 # the linear trend's change over the window / |mean|
    drift_z: float               # the same in combined standard errors
    suggest_strain: float        # strain to add to the run (0 when steady)
    note: str                    # in words


def _trend_z(w):
    """(|linear trend| in standard errors, the change over the window): the least-squares slope of w against
    its index, its error sqrt(var_r g_r / Σ(k − k̄)²) from the variance and the statistical inefficiency of
    the residuals (the trend removed, so that it does not inflate g)."""
    k = np.arange(w.size, dtype=float)
    kc = k - k.mean()
    sxx = float(np.sum(kc * kc))
    if w.size < 3 or sxx == 0.0:
        return 0.0, 0.0
    b = float(np.sum(kc * (w - w.mean())) / sxx)
    r = w - w.mean() - b * kc
    var = float(np.sum(r * r) / (w.size - 2))
    err = math.sqrt(var * statistical_inefficiency(r) / sxx)
    change = b * (w.size - 1)
    return (abs(b) / err if err > 0 else (0.0 if b == 0 else math.inf)), change


def verdict(centres, y, skip: float, end: float, width: float, name: str = "eta_r") -> Verdict:
    """The verdict on the series y (uniform grid, bin centres ``centres`` in strain) after ``skip``."""
    sel = centres >= skip
    ys, cs = y[sel], centres[sel]
    if ys.size < 8:
        return Verdict(False, float(skip), float(ys.size), math.nan, math.nan, math.nan, max(end - skip, 1.0),
                       f"not steady: only {ys.size} samples of {name} after strain {skip:g}; run longer")
    t0, g, _ = detect_equilibration(ys)
    start0 = float(cs[0] - 0.5 * width)

    def at(t):
        return float(cs[t] - 0.5 * width) if t > 0 else start0

    # a detected transient that fills most of the run, or leaves less than MIN_WINDOW: not over yet, unless the
    # whole run after skip shows no drift (with few independent samples the maximum of N_eff(t0) may fall late
    # by chance); then the window is the whole run after skip
    late = at(t0) > skip + LATE * (end - skip) or end - at(t0) < MIN_WINDOW
    if late and _trend_z(ys)[0] <= DRIFT_Z:
        t0, g, late = 0, statistical_inefficiency(ys), False
    start = at(t0)
    w = ys[t0:]
    neff = w.size / g
    z, drift = _trend_z(w)
    mean = float(np.mean(w))
    rel = drift / abs(mean) if mean != 0 else math.nan
    length = end - start
    short = length < MIN_WINDOW * (1.0 - 1e-9)
    steady = neff >= MIN_NEFF and z <= DRIFT_Z and not late and not short
    if steady:
        note = (f"steady from strain {start:.3g}: {neff:.0f} independent samples, one per {g * width:.2g} strain; "
                f"no trend beyond {z:.1f} standard errors")
        return Verdict(True, start, neff, g * width, rel, z, 0.0, note)
    reasons = []
    if z > DRIFT_Z:
        reasons.append(f"{name} drifts by {100 * rel:+.1f} % over the window ({z:.1f} standard errors)")
    if late:
        reasons.append(f"the transient lasts until strain {start:.3g}, late in the run after strain {skip:g}, and "
                       "the run drifts: it may not be over")
    if short:
        reasons.append(f"the window from strain {start:.3g} spans {length:.2g} strain, less than the {MIN_WINDOW:g} "
                       "that shows the correlation time of the microstructure")
    if neff < MIN_NEFF:
        shown = math.floor(neff * 100.0) / 100.0  # rounded down: 9.996 must not read as the 10 it falls short of
        reasons.append(f"the window from strain {start:.3g} holds only {shown:.2f} independent samples "
                       f"(at least {MIN_NEFF:.0f} needed)")
    # what to add: enough for MIN_NEFF samples at this correlation strain, and at least the run again if drifting
    more = max(MIN_NEFF * g * width - length, MIN_WINDOW - length, 0.0)
    if z > DRIFT_Z or late:
        more = max(more, end - skip)
    more = float(max(more, 0.5))
    note = "not steady: " + "; ".join(reasons) + f"; run about {more:.2g} more strain units"
    return Verdict(False, start, neff, g * width, rel, z, more, note)
