"""Stress results and steady-state rheology with error bars from the autocorrelation time (steady.py).

Units: every stress here is in units of mu*|gamma_dot| (mu the solvent
viscosity, gamma_dot the shear rate of the configuration; in an oscillation,
protocol.py, the fixed mu*gamma_u of the record's ``rate_unit``: gamma_0*omega or
sigma_0/mu), so that
``eta_r = sign(gamma_dot) sigma_xy`` is positive in either direction of shear
(a reversal, protocol.py), and N1, N2 and the pressure keep their signs.  Under stress control gamma_dot is the instantaneous
rate solved at that configuration; the steady viscosity is then
sigma_target / (mu <gamma_dot>) (``Rheology.eta_r``).

Contributions (docs/engine.md §6): ``solvent`` 2 mu E, ``einstein`` the
one-body stresslets, ``lubrication`` the pair stresslets, ``contact`` and
``repulsion`` the pair virials; ``hydrodynamic`` = solvent + einstein +
lubrication.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import _core

__all__ = ["Stress", "StressPart", "StressHistory", "Rheology", "PARTS", "FIELDS", "GROUPS", "SPLIT"]

PARTS = tuple(_core.stress_parts())  # the engine's record order (src/engine/records.hpp)
FIELDS = tuple(_core.record_fields())  # (name, integer, clock) of the record's scalar fields
_GROUP_OF = dict(_core.stress_groups())  # part -> its group, as each engine term declares it (term.hpp)
# the split of the stress: each group's parts in record order, and the total
GROUPS = {g: tuple(p for p in PARTS if _GROUP_OF[p] == g) for g in dict.fromkeys(_GROUP_OF[p] for p in PARTS)}
SPLIT = tuple(GROUPS)  # the groups, in record order: hydrodynamic, contact, repulsion today
GROUPS["total"] = PARTS


def _group_sums(parts: dict) -> dict:
    """The sum of each group of several parts or of a name that is not a part (hydrodynamic)."""
    return {g: sum(parts[k] for k in ps) for g, ps in GROUPS.items() if g != "total" and g not in parts}


def _functions(s: np.ndarray, sign=1.0):
    """eta_r, N1, N2, pressure of stress tensors (..., 3, 3) in units of mu*|gamma_dot|; ``sign`` that of
    gamma_dot, so that eta_r = sigma_xy/(mu gamma_dot) is positive in either direction of shear while the
    normal stress differences and the pressure, which do not turn with the flow, keep theirs."""
    return (sign * s[..., 0, 1], s[..., 0, 0] - s[..., 1, 1], s[..., 1, 1] - s[..., 2, 2],
            -(s[..., 0, 0] + s[..., 1, 1] + s[..., 2, 2]) / 3.0)


def _sign(rate):
    return np.where(np.asarray(rate, dtype=float) < 0, -1.0, 1.0)


@dataclass(frozen=True)
class StressPart:
    """One contribution: its tensor (units of mu*|gamma_dot|) and rheological functions."""

    sigma: np.ndarray
    eta_r: float
    N1: float
    N2: float
    pressure: float

    @classmethod
    def of(cls, sigma: np.ndarray, sign=1.0) -> "StressPart":
        e, n1, n2, p = _functions(sigma, sign)
        return cls(sigma, float(e), float(n1), float(n2), float(p))


@dataclass(frozen=True)
class Stress:
    """Instantaneous bulk stress of a configuration.

    ``sigma`` is the total (3, 3) in units of mu*|gamma_dot|; ``contributions``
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
    def from_parts(cls, parts: dict, shear_rate: float, viscosity: float, residual=0.0, contacts=0,
                   rate_unit=None) -> "Stress":
        """``rate_unit``: the rate whose mu*rate_unit is the unit (default |shear_rate|)."""
        unit = viscosity * (abs(shear_rate) if rate_unit is None else rate_unit)
        dim = {k: np.asarray(parts[k], dtype=float) for k in PARTS}
        total = sum(dim[k] for k in PARTS)
        scaled = {k: v / unit for k, v in dim.items()}
        scaled.update(_group_sums(scaled))
        sigma = total / unit
        e, n1, n2, p = _functions(sigma, float(_sign(shear_rate)))
        return cls(sigma, scaled, float(e), float(n1), float(n2), float(p), float(shear_rate), float(viscosity),
                   total, float(residual), int(contacts))

    def part(self, name: str) -> StressPart:
        """Rheological functions of one contribution (or "hydrodynamic", "total")."""
        sign = float(_sign(self.shear_rate))
        if name == "total":
            return StressPart.of(self.sigma, sign)
        if name not in self.contributions:
            raise ValueError(f"name: unknown contribution {name!r}; expected one of "
                             f"{', '.join(map(repr, list(self.contributions) + ['total']))}")
        return StressPart.of(self.contributions[name], sign)

    @property
    def hydrodynamic(self) -> np.ndarray:
        return self.contributions["hydrodynamic"]

    @property
    def contact(self) -> np.ndarray:
        return self.contributions["contact"]

    @property
    def repulsive(self) -> np.ndarray:
        return self.contributions["repulsion"]


def _count(x) -> np.ndarray:
    """A count field as int64, or as float where it holds averages (coarsened rows)."""
    x = np.asarray(x)
    if x.dtype.kind in "iu":
        return x.astype(np.int64)
    x = x.astype(float)
    return x.astype(np.int64) if np.all(x == np.round(x)) else x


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
    overlap_max, overlap_p99, passes, resolves, frozen, step_factor``; src/engine/records.hpp is their one
    definition) is an attribute of the same name, and ``records`` holds them
    all.  ``span`` (H,) is the time each record averages over: 0 for an
    instantaneous sample (the engine's records), the row's duration for the
    interval averages of a coarsened rheology.csv (coarsen.py), whose counts
    are then averages, not integers.
    """

    def __init__(self, records: dict, parts: dict, n: int = 0, viscosity: float = 1.0, sigma=None, span=None):
        # every field of FIELDS; a table of an older schema lacks the diagnostics added since (table.py)
        self.records = {name: _count(records[name]) if integer else np.asarray(records[name], dtype=float)
                        for name, integer, _ in FIELDS if name in records}
        self.parts = {k: parts[k] for k in PARTS}
        self.parts.update(_group_sums(self.parts))
        self.sigma = sum(self.parts[k] for k in PARTS) if sigma is None else sigma
        sign = _sign(self.records["shear_rate"])
        self.eta_r, self.N1, self.N2, self.pressure = _functions(self.sigma, sign)
        self.eta_r_parts = {k: sign * v[:, 0, 1] for k, v in self.parts.items()}
        self.n = int(n)
        self.viscosity = float(viscosity)
        self.span = np.zeros(len(self.sigma)) if span is None else np.asarray(span, dtype=float)

    def __getattr__(self, name):
        records = self.__dict__.get("records")
        if records is not None and name in records:
            return records[name]
        raise AttributeError(f"StressHistory has no field {name!r}")

    @classmethod
    def from_engine(cls, h: dict, n: int, viscosity: float) -> "StressHistory":
        rate = np.asarray(h["rate_unit"])
        unit = viscosity * np.where(rate != 0, rate, np.nan)
        parts = {k: _tensor(np.asarray(h[k])) / unit[:, None, None] for k in PARTS}
        return cls(h, parts, n=n, viscosity=viscosity)

    def __len__(self) -> int:
        return int(self.strain.shape[0])


@dataclass(frozen=True)
class Rheology:
    """Steady-state averages over the steady window: from the end of the
    transient (detected after ``skip_strain``, steady.py) to the end.

    ``eta_r``, ``N1``, ``N2``, ``pressure`` (units of mu*|gamma_dot|; under
    stress control eta_r = sigma/(mu <gamma_dot>); time averages) with
    ``*_err`` the standard errors from the integrated autocorrelation time
    (sqrt(var g/T), steady.py); ``eta_r_parts`` / ``eta_r_parts_err`` for
    "hydrodynamic", "contact", "repulsion"; ``contact_fraction`` is the mean
    fraction of spheres with at least one contact, ``contact_number`` the mean
    number of contacts per sphere, ``frictional_fraction`` and
    ``sliding_fraction`` the mean fractions of contacts that are frictional
    and sliding; ``shear_rate`` and its error (the imposed value under rate
    control).  ``stationary``, ``steady_from`` (strain), ``n_effective``
    (independent samples of the window), ``correlation_strain``, ``drift``
    (the linear trend's relative change over the window), ``suggest_strain`` (strain
    to add when not stationary) and ``steady_note`` (in words) judge the
    window, on eta_r under rate control and on the shear rate under stress
    control.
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
    stationary: bool = False
    steady_from: float = 0.0
    n_effective: float = 0.0
    correlation_strain: float = float("nan")
    drift: float = float("nan")
    suggest_strain: float = 0.0
    steady_note: str = ""

    @classmethod
    def from_history(cls, h: StressHistory, skip_strain: float, control: str, stress_target=None,
                     detect: bool = True) -> "Rheology":
        """detect: the window begins where the transient is detected to end (never before skip_strain);
        False: at skip_strain (the verdict is still given)."""
        from . import steady
        if not np.isfinite(skip_strain) or skip_strain < 0:
            raise ValueError(f"skip_strain: must be a finite number >= 0, got {skip_strain!r}")
        g = np.abs(h.strain - h.strain[0])
        time = np.asarray(h.time, dtype=float)
        # time averages (the mean shear rate of stress control is strain/time, as a rheometer's):
        # trapezoid weights in time over instantaneous records, the spans of interval averages
        binned = bool(np.any(h.span > 0))
        begin = np.r_[g[:1], g[:-1]] if binned else g  # where each record's interval begins

        def after(s):
            ok = begin >= s - 1e-9 * max(1.0, s)
            return ok & (h.span > 0) if binned else ok

        sel = after(skip_strain)
        if sel.sum() < 2:
            raise ValueError(f"skip_strain: only {int(sel.sum())} record(s) after skipping {skip_strain} strain units "
                             f"of the {g[-1]:.4g} run; run longer or skip less")
        if binned:
            weight = h.span
        else:
            weight = np.zeros_like(time)
            weight[1:] += 0.5 * np.diff(time)
            weight[:-1] += 0.5 * np.diff(time)
        end = float(g[-1])
        # the uniform grid of the verdict and the errors: at most steady.GRID bins, none narrower than a record
        width = max((end - skip_strain) / steady.GRID, float(np.median(np.diff(g[sel]))) if sel.sum() > 2 else 0.0,
                    1e-12)
        primary = h.shear_rate if control == "stress" else h.eta_r
        centres, y = steady.uniform(np.asarray(primary)[sel], g[sel], weight[sel], width)
        v = steady.verdict(centres, y, skip_strain, end, width, "shear rate" if control == "stress" else "eta_r")
        # the detected window when it is steady; otherwise the run after skip_strain (flagged), not a late
        # fragment whose error bar would not show its own correlation time
        sel = after(v.steady_from if detect and v.stationary else skip_strain)
        if sel.sum() < 2:
            sel = after(skip_strain)
        w_sel = weight[sel]
        first = int(np.argmax(sel))
        window = (float(h.strain[first - 1 if binned and first > 0 else first]), float(h.strain[-1]))

        def avg(x):
            x = np.asarray(x, dtype=float)
            m = float(np.sum(w_sel * x[sel]) / np.sum(w_sel))  # the time mean
            _, u = steady.uniform(x[sel], g[sel], w_sel, width)
            e = math.sqrt(float(np.var(u)) * steady.statistical_inefficiency(u) / u.size) if u.size > 1 else math.nan
            return m, e

        judged = dict(stationary=v.stationary, steady_from=float(v.steady_from), n_effective=float(v.n_effective),
                      correlation_strain=float(v.correlation_strain), drift=float(v.drift),
                      suggest_strain=float(v.suggest_strain), steady_note=v.note)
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
            # dimensional stresses averaged over time, then scaled by <gamma_dot>
            unit = h.viscosity * rate
            dim = h.sigma * (h.viscosity * h.rate_unit)[:, None, None]
            parts_dim = {k: v * (h.viscosity * h.rate_unit)[:, None, None] for k, v in h.parts.items()}
            e, n1, n2, p = _functions(dim)  # dimensional, sigma_xy signed
            eta, eta_e = avg(e)
            eta_r = eta / unit
            # the target is fixed: the error is that of <gamma_dot>
            eta_err = abs(eta_r) * rate_err / abs(rate) if rate != 0 else float("nan")
            n1m, n1e = avg(n1)
            n2m, n2e = avg(n2)
            pm, pe = avg(p)
            parts = {k: avg(parts_dim[k][:, 0, 1]) for k in SPLIT}
            parts = {k: (v[0] / unit, v[1] / abs(unit)) for k, v in parts.items()}
            return cls(eta_r, eta_err, n1m / abs(unit), n1e / abs(unit), n2m / abs(unit), n2e / abs(unit),
                       pm / abs(unit), pe / abs(unit), cf, cn, ff, sf, rate, rate_err, {k: v[0] for k, v in parts.items()},
                       {k: v[1] for k, v in parts.items()}, window, int(sel.sum()), **judged)
        eta, eta_err = avg(h.eta_r)
        n1m, n1e = avg(h.N1)
        n2m, n2e = avg(h.N2)
        pm, pe = avg(h.pressure)
        parts = {k: avg(h.eta_r_parts[k]) for k in SPLIT}
        return cls(eta, eta_err, n1m, n1e, n2m, n2e, pm, pe, cf, cn, ff, sf, rate, rate_err,
                   {k: v[0] for k, v in parts.items()}, {k: v[1] for k, v in parts.items()}, window,
                   int(sel.sum()), **judged)
