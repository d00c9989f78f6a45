"""Oscillatory shear: the moduli G', G'' from the first harmonic, the third-harmonic ratio, Lissajous data.

For an oscillation γ(t) = γ_c + γ0 sin φ or σ(t) = σ0 sin φ with φ = ω(t − t0) (protocol.py), the shear
stress σ_xy and the strain γ of the rows of rheology.csv are each fitted, by linear least squares over the
whole cycles after ``skip_cycles``, by

    x(t) = c + d·t + Σ_{k=1,3} [a_k sin kφ + b_k cos kφ]

(the drift d·t: a stress-controlled strain creeps; the third harmonic: the leading non-linearity, odd by
symmetry of σ_xy under γ → −γ; Hyun et al., Prog. Polym. Sci. 36, 1697 (2011), §3).  A row averages its
interval [t − span, t] (coarsen.py), so the fit of σ uses each basis function's exact mean over the row's
interval, and the strain (the row's last record, a point) its value at t: the moduli do not depend on the
rows per cycle.  With the complex first harmonics x̂ = b_1 − i a_1 (x = Re x̂ e^{iφ}),

    G* = σ̂/γ̂ = G' + i G'',   tan δ = G''/G',   η' = G''/ω,   η'' = G'/ω,

and I3/I1 = |σ̂_3|/|σ̂_1|.  The errors are the standard errors of the per-cycle values (the same fit on each
cycle alone; None with one cycle, as tan δ with G' = 0 and I3/I1 without stress).  Units: the moduli are dimensional (μ/time); ``eta_prime_r`` = G''/(μω) and
``eta_dprime_r`` = G'/(μω) are relative to the solvent, comparable with a steady η_r, and
``eta_prime_r_parts`` splits η'_r by contribution (hydrodynamic, contact, repulsion) as the steady
``eta_r_parts`` do.
"""

from __future__ import annotations

import math

import numpy as np

from .rheology import GROUPS

__all__ = ["moduli", "harmonic_fit", "lissajous"]

_GROUPS = {g: p for g, p in GROUPS.items() if g != "total"}  # the engine terms' split (rheology.py)


def _basis(ta, tb, omega, t0, point):
    """Design matrix (rows, 6): the means of 1, t, sin φ, cos φ, sin 3φ, cos 3φ over [ta, tb], or their
    values at tb where ``point`` (or where the interval is empty)."""
    pa, pb = omega * (ta - t0), omega * (tb - t0)
    w = pb - pa
    cols = [np.ones_like(tb)]
    inst = point | (w <= 1e-12)
    safe = np.where(inst, 1.0, w)
    cols.append(np.where(inst, tb, 0.5 * (ta + tb)))
    for k in (1, 3):
        s_mean = (np.cos(k * pa) - np.cos(k * pb)) / (k * safe)
        c_mean = (np.sin(k * pb) - np.sin(k * pa)) / (k * safe)
        cols.append(np.where(inst, np.sin(k * pb), s_mean))
        cols.append(np.where(inst, np.cos(k * pb), c_mean))
    return np.stack(cols, axis=1)


def harmonic_fit(t, span, x, omega, t0, point=False) -> np.ndarray:
    """Complex amplitudes (x̂_1, x̂_3) of the rows' values x (row interval [t − span, t]; ``point``: x is the
    value at t)."""
    t = np.asarray(t, dtype=float)
    ta = t - np.asarray(span, dtype=float)
    A = _basis(ta, t, omega, t0, np.full(t.shape, bool(point)))
    coef, *_ = np.linalg.lstsq(A, np.asarray(x, dtype=float), rcond=None)
    return np.array([coef[3] - 1j * coef[2], coef[5] - 1j * coef[4]])


def _table_columns(t: dict, viscosity: float):
    """(time, span, σ_xy dimensional, strain) of the rows."""
    sxy = np.asarray(t["sigma_xy"], dtype=float) * viscosity * np.asarray(t["rate_unit"], dtype=float)
    return (np.asarray(t["time"], dtype=float), np.asarray(t["span"], dtype=float), sxy,
            np.asarray(t["strain"], dtype=float))


def _one(time, span, sxy, strain, omega, t0):
    s1, s3 = harmonic_fit(time, span, sxy, omega, t0)
    g1, _ = harmonic_fit(time, span, strain, omega, t0, point=True)
    G = s1 / g1
    return G, s1, s3, g1


def moduli(t: dict, omega: float, t0: float, cycles: int, skip_cycles: int, viscosity: float = 1.0) -> dict:
    """G', G'' (dimensional), their errors, tan δ, η'_r, η''_r, the measured amplitudes γ0 and σ0, I3/I1,
    and the mean N1, N2, pressure (units of μγ̇_u of the rows) over the cycles ``skip_cycles``..``cycles``−1
    of an oscillation from t0.  ``t``: the rheology.csv columns of the oscillation's rows.  Raises
    ValueError when those cycles hold too few rows."""
    period = 2.0 * math.pi / omega
    time, span, sxy, strain = _table_columns(t, viscosity)
    tol = 1e-9 * period
    begin = time - span
    used = (begin >= t0 + skip_cycles * period - tol) & (time <= t0 + cycles * period + tol)
    if used.sum() < 12:
        raise ValueError(f"oscillation: only {int(used.sum())} rows in cycles {skip_cycles} to {cycles}; "
                         "raise rows_per_cycle or cycles")
    G, s1, s3, g1 = _one(time[used], span[used], sxy[used], strain[used], omega, t0)
    per = []
    for c in range(skip_cycles, cycles):
        k = (begin >= t0 + c * period - tol) & (time <= t0 + (c + 1) * period + tol)
        if k.sum() >= 8:
            per.append(_one(time[k], span[k], sxy[k], strain[k], omega, t0)[0])
    per = np.array(per)
    n = per.size

    def err(x, scale=1.0):  # None with a single cycle (no spread to measure)
        return float(np.std(x, ddof=1) / math.sqrt(n)) / scale if n > 1 else None

    w = np.where(span[used] > 0, span[used], 1.0)

    def mean(col):
        return float(np.sum(w * np.asarray(t[col], dtype=float)[used]) / np.sum(w))

    mu_w = viscosity * omega
    # the loss modulus by contribution (the hydrodynamic one: solvent, Einstein and lubrication stresses)
    unit = viscosity * np.asarray(t["rate_unit"], dtype=float)[used]
    parts = {}
    for name, cols in _GROUPS.items():
        if all(f"{c}_xy" in t for c in cols):
            x = sum(np.asarray(t[f"{c}_xy"], dtype=float)[used] for c in cols) * unit
            parts[name] = float((harmonic_fit(time[used], span[used], x, omega, t0)[0] / g1).imag / mu_w)
    return dict(eta_prime_r_parts=parts,G_storage=float(G.real), G_storage_err=err(per.real), G_loss=float(G.imag),
                G_loss_err=err(per.imag), tan_delta=float(G.imag / G.real) if G.real != 0 else None,
                delta=float(math.atan2(G.imag, G.real)), eta_prime_r=float(G.imag / mu_w),
                eta_prime_r_err=err(per.imag, mu_w), eta_dprime_r=float(G.real / mu_w),
                eta_dprime_r_err=err(per.real, mu_w), strain_amplitude=float(abs(g1)),
                stress_amplitude=float(abs(s1)), I3_I1=float(abs(s3) / abs(s1)) if abs(s1) > 0 else None,
                N1=mean("N1"), N2=mean("N2"), pressure=mean("pressure"), omega=float(omega),
                cycles_used=int(cycles - skip_cycles), rows_used=int(used.sum()))


def lissajous(t: dict, omega: float, t0: float, cycle: int, viscosity: float = 1.0) -> dict:
    """One cycle's Lissajous data: strain − its mean, shear rate and σ_xy (dimensional) of the rows."""
    period = 2.0 * math.pi / omega
    time, span, sxy, strain = _table_columns(t, viscosity)
    tol = 1e-9 * period
    # the rows that end within the cycle, and the one that ends at its start: a closed curve
    k = (time >= t0 + cycle * period - tol) & (time <= t0 + (cycle + 1) * period + tol)
    g = strain[k]
    return dict(strain=g - (g.mean() if g.size else 0.0), shear_rate=np.asarray(t["shear_rate"], float)[k],
                sigma_xy=sxy[k])
