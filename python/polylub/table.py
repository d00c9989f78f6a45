"""The rheology table of a run (``rheology.csv``): one row per interval of
``output.rheology_every`` strain, the time average of the steps in it
(coarsen.py), or one row per committed step.

The columns derive from the engine's record schema (src/engine/records.hpp,
exported as rheology.FIELDS and PARTS), stresses in units of mu*|gamma_dot| of
the row (its mean shear rate; in an oscillation, whose rate passes through
zero, of the fixed ``rate_unit``): the record's clock ``step, strain, time,
shear_rate, rate_unit, dt``, then ``span`` (the time the row averages over; 0 for an
instantaneous sample) and ``stage`` (the protocol stage of the row, protocol.py; 0 without one); for each
contribution P of the engine's terms (src/engine/terms.hpp; today solvent, einstein, lubrication, contact,
repulsion) the six components ``P_xx P_yy P_zz P_xy P_xz P_yz``; the totals ``sigma_xx ... sigma_yz``;
``eta_r, N1, N2, pressure``; ``eta_r_G`` for each group G of the split (rheology.SPLIT: hydrodynamic,
contact, repulsion); then the record's
diagnostics (``contacts, frictional, sliding, bodies_in_contact,
max_overlap, iterations, residual, pairs, kn, kt, overlap_max, overlap_p99,
passes, resolves, frozen, step_factor``).  Numbers are written with 12 significant digits by one fixed
format, so a resumed run writes the same bytes.

A table of the schema before ``resolves, frozen, step_factor`` (LEGACY_COLUMNS) is read without them, and a
run resumed on it goes on writing that schema, so that a campaign started with an older polylub is not lost.
"""

from __future__ import annotations

import io

import numpy as np

from .rheology import FIELDS, PARTS, SPLIT, StressHistory, _tensor

__all__ = ["ADDED", "COLUMNS", "LEGACY_COLUMNS", "rows_text", "read_table", "history_from_table"]

_COMP = ("xx", "yy", "zz", "xy", "xz", "yz")
_DERIVED = ("eta_r", "N1", "N2", "pressure") + tuple(f"eta_r_{g}" for g in SPLIT)
_CLOCK = [name for name, _, clock in FIELDS if clock]
_DIAG = [name for name, _, clock in FIELDS if not clock]
COLUMNS = (_CLOCK + ["span", "stage"] + [f"{p}_{c}" for p in PARTS for c in _COMP] + [f"sigma_{c}" for c in _COMP] + list(_DERIVED)
           + _DIAG)
_INT = {name for name, integer, _ in FIELDS if integer} | {"stage"}
#: the diagnostics added since the previous schema of the table
ADDED = ("resolves", "frozen", "step_factor")
LEGACY_COLUMNS = [c for c in COLUMNS if c not in ADDED]


def header(columns=COLUMNS) -> str:
    return ",".join(columns) + "\n"


def _six(t):
    return np.stack([t[:, 0, 0], t[:, 1, 1], t[:, 2, 2], t[:, 0, 1], t[:, 0, 2], t[:, 1, 2]], axis=1)


def rows_text(h: StressHistory, start: int = 0, stage: int = 0, columns=COLUMNS) -> str:
    """Rows of the records ``h[start:]`` as CSV text (no header), all of protocol stage ``stage``, in the
    schema ``columns`` (COLUMNS, or LEGACY_COLUMNS for a run resumed on an older table)."""
    sl = slice(start, None)
    cols = [h.records[c][sl] for c in _CLOCK] + [h.span[sl], np.full(len(h.span[sl]), stage)]
    for p in PARTS:
        cols += list(_six(h.parts[p][sl]).T)
    cols += list(_six(h.sigma[sl]).T)
    cols += [h.eta_r[sl], h.N1[sl], h.N2[sl], h.pressure[sl]] + [h.eta_r_parts[g][sl] for g in SPLIT]
    cols += [h.records[c][sl] for c in _DIAG]
    if columns is not COLUMNS:
        by = dict(zip(COLUMNS, cols))
        cols = [by[c] for c in columns]
    out = io.StringIO()
    m = len(cols[0])
    for r in range(m):
        out.write(",".join(str(int(c[r])) if name in _INT and float(c[r]).is_integer() else format(float(c[r]), ".12g")
                           for name, c in zip(columns, cols)))
        out.write("\n")
    return out.getvalue()


def read_table(path) -> dict:
    """Columns of a rheology.csv as float arrays.  Raises ValueError naming the file.

    A last line without its newline (a run killed while it appended rows; the
    resume cuts it) is not read."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
        head, _, body = text.partition("\n")
        head = head.strip().split(",")
        if body and not body.endswith("\n"):
            body = body[:body.rfind("\n") + 1]
        data = np.loadtxt(io.StringIO(body), delimiter=",", ndmin=2)
    except OSError as e:
        raise ValueError(f"{path}: cannot read ({e.strerror})") from None
    except ValueError as e:
        raise ValueError(f"{path}: not a polylub rheology table ({e})") from None
    if head != COLUMNS and head != LEGACY_COLUMNS:
        raise ValueError(f"{path}: unexpected columns (not a rheology.csv of this polylub version)")
    if data.size == 0:
        data = np.zeros((0, len(head)))
    if data.shape[1] != len(head):
        raise ValueError(f"{path}: rows have {data.shape[1]} columns, expected {len(head)}")
    return {c: data[:, k] for k, c in enumerate(head)}


def history_from_table(t: dict, n: int, viscosity: float = 1.0) -> StressHistory:
    """A StressHistory of the table's rows (for Rheology.from_history)."""
    parts = {p: _tensor(np.stack([t[f"{p}_{c}"] for c in _COMP], axis=1)) for p in PARTS}
    sigma = _tensor(np.stack([t[f"sigma_{c}"] for c in _COMP], axis=1))
    return StressHistory(t, parts, n=n, viscosity=viscosity, sigma=sigma, span=t["span"])
