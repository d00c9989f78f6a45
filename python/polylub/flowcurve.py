"""Flow curves: the table of a sweep, its weights and the jamming-divergence fit.

This module is the one home of the flow-curve columns, the reader and writer
of ``flow_curve.csv``/``flow_curve.json``, the least-squares weights and the
fit of

    eta_r = C (1 - phi/phi_J)^-beta,

weighted least squares on ln eta_r, with beta fixed (2 by default, the form of
Boyer, Guazzelli & Pouliquen 2011 and Mari et al. 2014) or free.  For fixed
(beta, phi_J) the best ln C is the weighted mean of ln eta_r + beta ln(1 -
phi/phi_J), so only phi_J (and beta) are scanned.  ``polylub sweep``, the plots
and the validation import it.
"""

from __future__ import annotations

import csv
import io
import json
import os

import numpy as np

from ._atomic import write_text

__all__ = ["CURVE_COLUMNS", "log_weights", "fit_divergence", "profile_beta", "write_flow_curve",
           "read_flow_curve"]

CURVE_COLUMNS = ("eta_r", "eta_r_err", "N1", "N1_err", "N2", "N2_err", "pressure", "pressure_err",
                 "contact_number", "n_particles", "strain", "completed", "stationary")
_BOOL = ("completed", "stationary")


def log_weights(eta, err=None):
    """Weights of a least-squares fit on ln eta: 1/(relative error)^2, the relative error at
    least 1 % (systematics), and 5 % where no usable error is given."""
    eta = np.asarray(eta, float)
    if err is None:
        return np.full(eta.shape, 1.0 / 0.05 ** 2)
    e = np.asarray(err, float)
    s = np.where(np.isfinite(e) & (e > 0), e / eta, np.nan)
    s = np.where(np.isfinite(s), np.maximum(s, 0.01), 0.05)
    return 1.0 / s ** 2


def _chi2_grid(x, y, w, betas, pjs):
    """chi^2[b, p] and the best ln C[b, p] on a (beta, phi_J) grid."""
    z = -np.asarray(betas, float)[:, None, None] * np.log1p(-x[None, None, :] / np.asarray(pjs, float)[None, :, None])
    lnC = np.sum(w * (y - z), axis=-1) / np.sum(w)
    return np.sum(w * (y - z - lnC[..., None]) ** 2, axis=-1), lnC


def _half_width(v):
    return 0.5 * float(v.max() - v.min()) if v.size > 1 else float("nan")


def fit_divergence(phi, eta, err=None, beta=2.0, span=None):
    """Fit eta = C (1 - phi/phi_J)^-beta.

    beta: a number (the exponent is fixed) or None (free, on [0.5, 5]).  The
    error of each parameter is the half-width of the region where chi^2 rises
    by at most max(1, chi^2_min/dof) (Delta chi^2 = 1 scaled by the goodness of
    fit), projected on its axis.  Returns dict(phi_J, phi_J_err, C, chi2, dof,
    beta, beta_err, phi_range), or None with fewer points than parameters + 1
    or a non-positive or non-finite eta."""
    x = np.asarray(phi, float)
    eta = np.asarray(eta, float)
    free = beta is None
    if x.size < (4 if free else 3) or np.any(~np.isfinite(eta)) or np.any(eta <= 0):
        return None
    y = np.log(eta)
    w = log_weights(eta, err)
    lo = x.max() * (1 + 1e-6)
    span = (0.25 if free else 1.0) if span is None else float(span)
    betas = np.linspace(0.5, 5.0, 226) if free else np.array([float(beta)])
    pjs = lo + np.geomspace(1e-5, span, 1201)
    grid, _ = _chi2_grid(x, y, w, betas, pjs)
    i, j = np.unravel_index(int(np.argmin(grid)), grid.shape)
    # refine around the minimum, then read the errors off the refined region
    b_f = np.linspace(betas[max(i - 2, 0)], betas[min(i + 2, betas.size - 1)], 81) if free else betas
    p_f = np.linspace(pjs[max(j - 2, 0)], pjs[min(j + 2, pjs.size - 1)], 401)
    fine, lnCs = _chi2_grid(x, y, w, b_f, p_f)
    k, m = np.unravel_index(int(np.argmin(fine)), fine.shape)
    bb, pj, c2, lnC = float(b_f[k]), float(p_f[m]), float(fine[k, m]), float(lnCs[k, m])
    dof = max(x.size - (3 if free else 2), 1)
    rise = c2 + max(1.0, c2 / dof)
    if free:
        inside = grid <= rise
        beta_err, pj_err = _half_width(betas[np.any(inside, axis=1)]), _half_width(pjs[np.any(inside, axis=0)])
    else:
        around = np.linspace(max(lo, pj - 0.2), pj + 0.2, 4001)
        prof, _ = _chi2_grid(x, y, w, betas, around)
        beta_err, pj_err = 0.0, _half_width(around[prof[0] <= rise])
    return dict(phi_J=pj, phi_J_err=pj_err, C=float(np.exp(lnC)), chi2=c2, dof=int(dof), beta=bb,
                beta_err=beta_err, phi_range=[float(x.min()), float(x.max())])


def profile_beta(phi, eta, err=None, betas=(1.0, 1.5, 2.0, 2.5, 3.0), span=0.4):
    """For each fixed exponent, the best phi_J and chi^2: how strongly the data pin beta."""
    x = np.asarray(phi, float)
    eta = np.asarray(eta, float)
    pjs = x.max() * (1 + 1e-6) + np.geomspace(1e-4, span, 4001)
    grid, lnC = _chi2_grid(x, np.log(eta), log_weights(eta, err), betas, pjs)
    best = np.argmin(grid, axis=1)
    return [dict(beta=float(b), phi_J=float(pjs[k]), chi2=float(grid[i, k]), C=float(np.exp(lnC[i, k])))
            for i, (b, k) in enumerate(zip(betas, best))]


def write_flow_curve(out, keys, rows, fit):
    """DIR/flow_curve.csv (the swept keys, then CURVE_COLUMNS) and DIR/flow_curve.json (the first
    key and the fit), each written atomically."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(list(keys) + list(CURVE_COLUMNS))
    for r in rows:
        w.writerow([r[k] for k in keys] + [r[c] for c in CURVE_COLUMNS])
    write_text(os.path.join(out, "flow_curve.csv"), buf.getvalue())
    write_text(os.path.join(out, "flow_curve.json"), json.dumps(dict(key=keys[0], fit=fit), indent=2) + "\n")


def read_flow_curve(out):
    """(rows, fit, key) of a sweep directory."""
    path = os.path.join(out, "flow_curve.csv")
    try:
        with open(path, encoding="utf-8") as f:
            rd = list(csv.DictReader(f))
        with open(os.path.join(out, "flow_curve.json"), encoding="utf-8") as f:
            meta = json.load(f)
    except (OSError, ValueError) as e:
        raise ValueError(f"{path}: not a readable flow curve ({e})") from None
    rows = [{k: (float(v) if k not in _BOOL else v == "True") for k, v in r.items()} for r in rd]
    return rows, meta.get("fit"), meta.get("key", "system.phi")
