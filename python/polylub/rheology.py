"""Stress results and steady-state rheology with block-averaged error bars.

Units: every stress here is in units of mu*gamma_dot (mu the solvent
viscosity, gamma_dot the shear rate of the configuration), so that
``eta_r = sigma_xy``.  Under stress control gamma_dot is the instantaneous
rate solved at that configuration; the steady viscosity is then
sigma_target / (mu <gamma_dot>) (``Rheology.eta_r``).

Contributions (docs/engine.md §6): ``solvent`` 2 mu E, ``einstein`` the
one-body stresslets, ``lubrication`` the pair stresslets, ``contact`` and
``repulsion`` the pair virials; ``hydrodynamic`` = solvent + einstein +
lubrication.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _core

__all__ = ["Stress", "StressPart", "StressHistory", "Rheology", "block_average", "PARTS", "FIELDS"]

PARTS = tuple(_core.stress_parts())  # the engine's record order (src/engine/records.hpp)
FIELDS = tuple(_core.record_fields())  # (name, integer, clock) of the record's scalar fields
GROUPS = {"hydrodynamic": ("solvent", "einstein", "lubrication"), "contact": ("contact",),
          "repulsion": ("repulsion",), "total": PARTS}


def _functions(s: np.ndarray):
    """eta_r, N1, N2, pressure of stress tensors (..., 3, 3) in units of mu*gamma_dot."""
    return (s[..., 0, 1], s[..., 0, 0] - s[..., 1, 1], s[..., 1, 1] - s[..., 2, 2],
            -(s[..., 0, 0] + s[..., 1, 1] + s[..., 2, 2]) / 3.0)


@dataclass(frozen=True)
class StressPart:
    """One contribution: its tensor (units of mu*gamma_dot) and rheological functions."""

    sigma: np.ndarray
    eta_r: float
    N1: float
    N2: float
    pressure: float

    @classmethod
    def of(cls, sigma: np.ndarray) -> "StressPart":
        e, n1, n2, p = _functions(sigma)
        return cls(sigma, float(e), float(n1), float(n2), float(p))


@dataclass(frozen=True)
class Stress:
    """Instantaneous bulk stress of a configuration.

    ``sigma`` is the total (3, 3) in units of mu*gamma_dot; ``contributions``
    maps "solvent", "einstein", "lubrication", "contact", "repulsion" and
    "hydrodynamic" to their (3, 3) tensors in the same units;
    ``sigma_dimensional`` is the total in the engine's units.
    """

    sigma: np.ndarray
    contributions: dict
    eta_r: float
    N1: float
    N2: float
    pressure: float
    shear_rate: float
    viscosity: float
    sigma_dimensional: np.ndarray
    residual: float = 0.0
    contacts: int = 0

    @classmethod
    def from_parts(cls, parts: dict, shear_rate: float, viscosity: float, residual=0.0, contacts=0) -> "Stress":
        unit = viscosity * shear_rate
        dim = {k: np.asarray(parts[k], dtype=float) for k in PARTS}
        total = sum(dim[k] for k in PARTS)
        scaled = {k: v / unit for k, v in dim.items()}
        scaled["hydrodynamic"] = sum(scaled[k] for k in GROUPS["hydrodynamic"])
        sigma = total / unit
        e, n1, n2, p = _functions(sigma)
        return cls(sigma, scaled, float(e), float(n1), float(n2), float(p), float(shear_rate), float(viscosity),
                   total, float(residual), int(contacts))

    def part(self, name: str) -> StressPart:
        """Rheological functions of one contribution (or "hydrodynamic", "total")."""
        if name == "total":
            return StressPart.of(self.sigma)
        if name not in self.contributions:
            raise ValueError(f"name: unknown contribution {name!r}; expected one of "
                             f"{', '.join(map(repr, list(self.contributions) + ['total']))}")
        return StressPart.of(self.contributions[name])

    @property
    def hydrodynamic(self) -> np.ndarray:
        return self.contributions["hydrodynamic"]

    @property
    def contact(self) -> np.ndarray:
        return self.contributions["contact"]

    @property
    def repulsive(self) -> np.ndarray:
        return self.contributions["repulsion"]


def _tensor(six: np.ndarray) -> np.ndarray:
    """(H, 6) in the order xx yy zz xy xz yz -> (H, 3, 3)."""
    t = np.empty(six.shape[:-1] + (3, 3))
    t[..., 0, 0], t[..., 1, 1], t[..., 2, 2] = six[..., 0], six[..., 1], six[..., 2]
    t[..., 0, 1] = t[..., 1, 0] = six[..., 3]
    t[..., 0, 2] = t[..., 2, 0] = six[..., 4]
    t[..., 1, 2] = t[..., 2, 1] = six[..., 5]
    return t


class StressHistory:
    """Per-configuration records of a run, as arrays over the records (one per
    committed step, the starting configuration first).

    ``sigma`` (H, 3, 3) and ``parts[name]`` (H, 3, 3) are in units of
    mu*gamma_dot; ``eta_r``, ``N1``, ``N2``, ``pressure`` are their
    functions; ``eta_r_parts[name]`` for "hydrodynamic", "contact",
    "repulsion" and the five elementary contributions.  Every scalar field of
    the engine's record (FIELDS: the clock ``step, strain, time, shear_rate,
    dt`` and the diagnostics ``contacts, frictional, sliding, ..., kn, kt,
    overlap_max, overlap_p99, passes``; src/engine/records.hpp is their one
    definition) is an attribute of the same name, and ``records`` holds them
    all.
    """

    def __init__(self, records: dict, parts: dict, n: int = 0, viscosity: float = 1.0, sigma=None):
        self.records = {name: np.asarray(records[name]).astype(np.int64) if integer
                        else np.asarray(records[name], dtype=float) for name, integer, _ in FIELDS}
        self.parts = {k: parts[k] for k in PARTS}
        self.parts["hydrodynamic"] = sum(self.parts[k] for k in GROUPS["hydrodynamic"])
        self.sigma = sum(self.parts[k] for k in PARTS) if sigma is None else sigma
        self.eta_r, self.N1, self.N2, self.pressure = _functions(self.sigma)
        self.eta_r_parts = {k: v[:, 0, 1] for k, v in self.parts.items()}
        self.n = int(n)
        self.viscosity = float(viscosity)

    def __getattr__(self, name):
        records = self.__dict__.get("records")
        if records is not None and name in records:
            return records[name]
        raise AttributeError(f"StressHistory has no field {name!r}")

    @classmethod
    def from_engine(cls, h: dict, n: int, viscosity: float) -> "StressHistory":
        rate = np.asarray(h["shear_rate"])
        unit = viscosity * np.where(rate != 0, rate, np.nan)
        parts = {k: _tensor(np.asarray(h[k])) / unit[:, None, None] for k in PARTS}
        return cls(h, parts, n=n, viscosity=viscosity)

    def __len__(self) -> int:
        return int(self.strain.shape[0])


def block_average(x: np.ndarray, t: np.ndarray, min_blocks: int = 8):
    """Mean of the series x(t) over [t0, t_end] (trapezoid weights in t) and the
    standard error of that mean by block averaging (Flyvbjerg & Petersen 1989).

    The series is first averaged into 2^k equal bins of t (so uneven steps
    weigh by their duration); then the bins are merged pairwise level by
    level, the standard error of the mean is estimated at each level from the
    block means, and the largest estimate over the levels with at least
    ``min_blocks`` blocks is returned (the plateau of the blocking curve, or
    its conservative upper end when it has none).  Returns (mean, error,
    blocks used).
    """
    x = np.asarray(x, dtype=float)
    t = np.asarray(t, dtype=float)
    if x.size == 0:
        raise ValueError("x: empty series")
    if x.size == 1 or t[-1] == t[0]:
        return float(x.mean()), float("nan"), 1
    w = np.empty_like(t)  # trapezoid weights
    w[1:-1] = 0.5 * (t[2:] - t[:-2])
    w[0] = 0.5 * (t[1] - t[0])
    w[-1] = 0.5 * (t[-1] - t[-2])
    mean = float(np.sum(w * x) / np.sum(w))
    k = int(np.floor(np.log2(max(2, x.size))))
    nb = 2 ** min(k, 12)
    edges = np.linspace(t[0], t[-1], nb + 1)
    idx = np.clip(np.searchsorted(edges, t, side="right") - 1, 0, nb - 1)
    sw = np.bincount(idx, weights=w, minlength=nb)
    sx = np.bincount(idx, weights=w * x, minlength=nb)
    keep = sw > 0
    b = sx[keep] / sw[keep]
    best, used = float("nan"), b.size
    while b.size >= min_blocks:
        err = float(np.std(b, ddof=1) / np.sqrt(b.size))
        if not (err <= best):  # NaN-safe max
            best, used = err, b.size
        m = b.size // 2
        b = 0.5 * (b[0:2 * m:2] + b[1:2 * m:2])
    if np.isnan(best) and b.size > 1:
        best = float(np.std(b, ddof=1) / np.sqrt(b.size))
        used = b.size
    return mean, best, int(used)


@dataclass(frozen=True)
class Rheology:
    """Steady-state averages over the strain window [start + skip_strain, end].

    ``eta_r``, ``N1``, ``N2``, ``pressure`` (units of mu*gamma_dot; under
    stress control eta_r = sigma/(mu <gamma_dot>)) with ``*_err`` the
    block-averaging standard errors; ``eta_r_parts`` / ``eta_r_parts_err``
    for "hydrodynamic", "contact", "repulsion"; ``contact_fraction`` is the
    mean fraction of spheres with at least one contact, ``contact_number``
    the mean number of contacts per sphere, ``frictional_fraction`` and
    ``sliding_fraction`` the mean fractions of contacts that are frictional
    and sliding; ``shear_rate`` and its error (the imposed value under rate
    control).
    """

    eta_r: float
    eta_r_err: float
    N1: float
    N1_err: float
    N2: float
    N2_err: float
    pressure: float
    pressure_err: float
    contact_fraction: float
    contact_number: float
    frictional_fraction: float
    sliding_fraction: float
    shear_rate: float
    shear_rate_err: float
    eta_r_parts: dict = field(default_factory=dict)
    eta_r_parts_err: dict = field(default_factory=dict)
    strain_window: tuple = (0.0, 0.0)
    samples: int = 0

    @classmethod
    def from_history(cls, h: StressHistory, skip_strain: float, control: str, stress_target=None) -> "Rheology":
        if not np.isfinite(skip_strain) or skip_strain < 0:
            raise ValueError(f"skip_strain: must be a finite number >= 0, got {skip_strain!r}")
        g = np.abs(h.strain - h.strain[0])
        sel = g >= skip_strain - 1e-12
        if sel.sum() < 2:
            raise ValueError(f"skip_strain: only {int(sel.sum())} record(s) after skipping {skip_strain} strain units "
                             f"of the {g[-1]:.4g} run; run longer or skip less")
        t = g[sel]

        def avg(x):
            m, e, _ = block_average(np.asarray(x)[sel], t)
            return m, e

        n = max(h.n, 1)
        contacts = h.contacts[sel].astype(float)
        safe = np.where(contacts > 0, contacts, np.nan)
        cf, _ = avg(h.bodies_in_contact / n)
        cn, _ = avg(2.0 * h.contacts / n)
        with np.errstate(invalid="ignore"):
            ff = float(np.nanmean(h.frictional[sel] / safe)) if np.any(contacts > 0) else 0.0
            sf = float(np.nanmean(h.sliding[sel] / safe)) if np.any(contacts > 0) else 0.0
        rate, rate_err = avg(h.shear_rate)
        if control == "stress":
            # dimensional stresses averaged over strain, then scaled by <gamma_dot>
            unit = h.viscosity * rate
            dim = h.sigma * (h.viscosity * h.shear_rate)[:, None, None]
            parts_dim = {k: v * (h.viscosity * h.shear_rate)[:, None, None] for k, v in h.parts.items()}
            e, n1, n2, p = _functions(dim)
            eta, eta_e = avg(e)
            eta_r = eta / unit
            # the target is fixed: the error is that of <gamma_dot>
            eta_err = abs(eta_r) * rate_err / abs(rate) if rate != 0 else float("nan")
            n1m, n1e = avg(n1)
            n2m, n2e = avg(n2)
            pm, pe = avg(p)
            parts = {k: avg(parts_dim[k][:, 0, 1]) for k in ("hydrodynamic", "contact", "repulsion")}
            parts = {k: (v[0] / unit, v[1] / abs(unit)) for k, v in parts.items()}
            return cls(eta_r, eta_err, n1m / unit, n1e / abs(unit), n2m / unit, n2e / abs(unit), pm / unit,
                       pe / abs(unit), cf, cn, ff, sf, rate, rate_err, {k: v[0] for k, v in parts.items()},
                       {k: v[1] for k, v in parts.items()}, (float(h.strain[sel][0]), float(h.strain[-1])),
                       int(sel.sum()))
        eta, eta_err = avg(h.eta_r)
        n1m, n1e = avg(h.N1)
        n2m, n2e = avg(h.N2)
        pm, pe = avg(h.pressure)
        parts = {k: avg(h.eta_r_parts[k]) for k in ("hydrodynamic", "contact", "repulsion")}
        return cls(eta, eta_err, n1m, n1e, n2m, n2e, pm, pe, cf, cn, ff, sf, rate, rate_err,
                   {k: v[0] for k, v in parts.items()}, {k: v[1] for k, v in parts.items()},
                   (float(h.strain[sel][0]), float(h.strain[-1])), int(sel.sum()))
