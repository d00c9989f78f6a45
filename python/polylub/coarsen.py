"""Bounded rheology tables: the per-step records averaged over intervals of strain.

``output.rheology_every = s`` (strain; 0: one row per step) makes each row of
rheology.csv the time average of the per-step records over one interval of
accumulated strain |dγ| (default 1e-3, about 10³ rows per strain).  The
average is the trapezoid rule in time over the records of the interval,

    <x>_row = Σ_k ½(x_{k−1} + x_k) Δt_k / Σ_k Δt_k,   Δt_k = t_k − t_{k−1},

over the steps k whose end lies in the interval (record k−1 is the last
record of the row before).  The row's ``span`` is Σ Δt_k, so that the rows'
span-weighted mean is the trapezoid mean of the records themselves: the
steady averages of the summary (Rheology.from_history) do not depend on the
interval, except for where the skipped transient ends (tests/test_coarsen.py).

What a row holds: the clock of its last record (``step, strain, time``),
``shear_rate`` and ``dt`` the averages over the row (dt = span / steps),
``span``; the stresses averaged *dimensionally* and divided by
μ|<γ̇>_row| (``rate_unit`` = |<γ̇>_row|; in an oscillation, whose rate passes
through zero, by its fixed μγ̇_u, ``rate_unit`` = γ0ω or σ0/μ; so σ·μ·``rate_unit``
of a row is the row's mean dimensional stress), so that σ·μ|γ̇| of the row is the row's mean dimensional stress
(under stress control the steady viscosity is σ/μ<γ̇>, time-weighted); the
counts (contacts, iterations, passes, ...) and the stiffness averaged; the
largest overlaps and the residual the largest over the row.

Rows end at every segment end of the run (runner.py: the grid of progress,
trajectory and checkpoint strains), which does not depend on interruptions,
and the last record is carried in the checkpoint (exact floats in its JSON),
so a resumed run writes the same bytes.
"""

from __future__ import annotations

import math

import numpy as np

from .rheology import FIELDS, PARTS, StressHistory
from .table import ADDED

__all__ = ["Coarsener", "MAX_FIELDS"]

#: record fields whose row value is the largest over the row's records
MAX_FIELDS = ("max_overlap", "overlap_max", "residual")
_CLOCK_END = ("step", "strain", "time")  # the row's last record
_NAMES = [name for name, _, _ in FIELDS]


def _vectors(h: StressHistory, start: int) -> np.ndarray:
    """Records h[start:] as rows: the fields (FIELDS order), then the dimensional parts (3×3 each)."""
    sl = slice(start, None)
    unit = (h.viscosity * h.rate_unit[sl])[:, None, None]
    cols = [np.asarray(h.records[n][sl], dtype=float)[:, None] for n in _NAMES]
    cols += [(h.parts[p][sl] * unit).reshape(-1, 9) for p in PARTS]
    return np.concatenate(cols, axis=1)


#: the values that an anchor of a checkpoint written before the fields table.ADDED takes for them (a run resumed
#: from it writes the table's older schema, without them, so they reach no row)
_ADDED = dict(zip(ADDED, (0.0, 0.0, 1.0)))


def _upgraded(anchor: np.ndarray) -> np.ndarray:
    """An anchor of a checkpoint written before the fields of _ADDED, with them put in (else as it is)."""
    width = len(_NAMES) + 9 * len(PARTS)
    if anchor.shape != (width - len(_ADDED),):
        return anchor
    out = list(anchor)
    for k, n in enumerate(_NAMES):
        if n in _ADDED:
            out.insert(k, _ADDED[n])
    return np.asarray(out, dtype=float)


class Coarsener:
    """Turns the per-step records of one run segment into rows of rheology.csv.

    ``every``: the interval of accumulated strain per row (0: every record is
    its own row, an instantaneous sample with span 0).  ``state``: from
    :meth:`state` of the run so far (None: a new run; its first record is
    written as a sample row).
    """

    def __init__(self, every: float, state: dict | None = None):
        self.every = float(every)
        state = state or {}
        anchor = state.get("anchor")
        self.anchor = None if anchor is None else _upgraded(np.asarray(anchor, dtype=float))
        self.acc = float(state.get("acc", 0.0))  # accumulated |strain| at the anchor
        clock = state.get("clock")
        self.clock = None if clock is None else (float(clock[0]), float(clock[1]))

    def state(self) -> dict:
        """JSON-serialisable state (floats round-trip exactly through json)."""
        return {"anchor": None if self.anchor is None else [float(v) for v in self.anchor], "acc": self.acc,
                "clock": None if self.clock is None else list(self.clock)}

    def by_time(self, every: float | None, origin: float = 0.0) -> None:
        """Rows of ``every`` time units from ``origin`` on (an oscillation: a fixed number of rows per cycle,
        protocol.py), or None: of ``every`` accumulated strain again.  Rows end at every record whose time
        lies on that grid."""
        self.clock = None if every is None else (float(every), float(origin))

    def anchor_at(self, h: StressHistory, k: int) -> None:
        """Record k of h starts the next row (a re-solve of the last configuration at a new flow,
        Simulation.set_flow); it writes no row."""
        self.anchor = _vectors(h, k)[0].copy()

    def rows(self, h: StressHistory, start: int = 0) -> StressHistory:
        """The rows of the records h[start:], the last row ending at the last record."""
        X = _vectors(h, start)
        if self.every <= 0.0:
            self.anchor = X[-1].copy() if len(X) else self.anchor
            return self._history(X, np.zeros(len(X)), h)
        out, spans = [], []
        if self.anchor is None:  # the run's first record: a sample
            if not len(X):
                return self._history(np.zeros((0, X.shape[1])), np.zeros(0), h)
            out.append(X[0])
            spans.append(0.0)
            self.anchor, X = X[0].copy(), X[1:]
        if len(X):
            Y = np.vstack([self.anchor[None, :], X])
            it, ist = _NAMES.index("time"), _NAMES.index("strain")
            dt = np.diff(Y[:, it])
            acc = self.acc + np.cumsum(np.abs(np.diff(Y[:, ist])))
            if self.clock is None:
                coord, every = acc, self.every
            else:
                every, origin = self.clock
                coord = Y[1:, it] - origin
            tol = 1e-9 * every
            binno = np.floor((coord - tol) / every).astype(np.int64)
            cut = np.nonzero(np.diff(binno))[0] + 1
            for lo, hi in zip(np.r_[0, cut], np.r_[cut, len(X)]):
                out.append(self._average(Y, lo, hi, dt[lo:hi]))
                spans.append(float(np.sum(dt[lo:hi])))
            self.anchor = Y[-1].copy()
            self.acc = float(acc[-1])
        return self._history(np.array(out).reshape(len(out), -1), np.array(spans), h)

    @staticmethod
    def _average(Y: np.ndarray, lo: int, hi: int, w: np.ndarray) -> np.ndarray:
        """The row of the steps lo..hi−1 (records lo+1..hi of Y, Y[lo] the record before)."""
        mid = 0.5 * (Y[lo:hi] + Y[lo + 1:hi + 1])
        tw = float(np.sum(w))
        row = (w @ mid) / tw if tw > 0.0 else mid.mean(axis=0)
        end = Y[hi]
        for n in _CLOCK_END:
            k = _NAMES.index(n)
            row[k] = end[k]
        for n in MAX_FIELDS:
            k = _NAMES.index(n)
            row[k] = float(np.max(Y[lo + 1:hi + 1, k]))
        row[_NAMES.index("dt")] = tw / (hi - lo)
        # the row's unit: mu|<gamma_dot>| where the records are scaled by their own |gamma_dot| (steady flows,
        # the time-weighted viscosity of stress control), else their fixed scale (an oscillation's)
        ir, iu = _NAMES.index("shear_rate"), _NAMES.index("rate_unit")
        if np.all(Y[lo:hi + 1, iu] == np.abs(Y[lo:hi + 1, ir])):
            row[iu] = abs(row[ir])
        return row

    @staticmethod
    def _history(R: np.ndarray, span: np.ndarray, h: StressHistory) -> StressHistory:
        nf = len(_NAMES)
        records = {n: R[:, k] for k, n in enumerate(_NAMES)}
        rate = R[:, _NAMES.index("rate_unit")]
        with np.errstate(divide="ignore", invalid="ignore"):
            unit = h.viscosity * np.where(rate != 0.0, rate, math.nan)
            parts = {p: R[:, nf + 9 * q:nf + 9 * (q + 1)].reshape(-1, 3, 3) / unit[:, None, None]
                     for q, p in enumerate(PARTS)}
        return StressHistory(records, parts, n=h.n, viscosity=h.viscosity, span=span)
