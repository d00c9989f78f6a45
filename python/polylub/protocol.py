"""Rheometer protocols: a run as a sequence of segments, each a flow held over a strain.

In the TOML, one ``[[protocol]]`` table per segment, in order (docs/cli.md §5)::

    [[protocol]]
    kind = "steady"          # the flow of [flow], or a new one: shear_rate = ... or stress = ... (a step)
    strain = 3.0
    [[protocol]]
    kind = "reversal"        # the flow in force, reversed (rate or stress), Gadala-Maria & Acrivos 1980
    strain = 3.0
    [[protocol]]
    kind = "ramp"            # a staircase of `levels` steady levels from the first value to the second
    stress = [0.1, 10.0]     # (or shear_rate = [...]); spacing "log" (default) or "linear"
    levels = 5
    strain = 1.0             # per level

``stages`` flattens the segments into stages of one flow each: (kind, segment index, control, value, length
in accumulated strain |dγ|).  The runner (runner.py) lands on every stage end and changes the flow there
(Simulation.set_flow), so that a protocol restarts exactly, mid-segment included.  ``segment_summaries``
averages each stage from rheology.csv, and ``reversal_curves`` / ``ramp_curve`` give the data of the plots.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["KINDS", "parse", "stages", "accumulated", "stage_windows", "ProtocolError"]

KINDS = ("steady", "reversal", "ramp")
_KEYS = {"steady": {"kind", "strain", "shear_rate", "stress"}, "reversal": {"kind", "strain"},
         "ramp": {"kind", "strain", "shear_rate", "stress", "levels", "spacing"}}
SPACINGS = ("log", "linear")


class ProtocolError(ValueError):
    """A bad [[protocol]] segment: the message names protocol[i].key."""


def _num(seg, i, key, positive=False):
    v = seg[key]
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ProtocolError(f"protocol[{i}].{key}: expected a finite number, got {v!r}")
    if positive and not v > 0:
        raise ProtocolError(f"protocol[{i}].{key}: must be > 0, got {v!r}")
    if v == 0:
        raise ProtocolError(f"protocol[{i}].{key}: must be non-zero")
    return float(v)


def parse(raw) -> list:
    """The checked segments of a ``[[protocol]]`` array (a list of dicts), each with its keys resolved."""
    if not isinstance(raw, list) or not all(isinstance(s, dict) for s in raw):
        raise ProtocolError("protocol: expected [[protocol]] tables, one per segment")
    if not raw:
        raise ProtocolError("protocol: needs at least one segment")
    out = []
    for i, seg in enumerate(raw):
        kind = seg.get("kind")
        if kind not in KINDS:
            raise ProtocolError(f"protocol[{i}].kind: unknown kind {kind!r}; expected one of "
                                f"{', '.join(map(repr, KINDS))}")
        extra = sorted(set(seg) - _KEYS[kind])
        if extra:
            raise ProtocolError(f"protocol[{i}].{extra[0]}: not a key of a '{kind}' segment (keys: "
                                f"{', '.join(sorted(_KEYS[kind]))})")
        if "strain" not in seg:
            raise ProtocolError(f"protocol[{i}].strain: every segment needs its strain (> 0)")
        s = {"kind": kind, "strain": _num(seg, i, "strain", positive=True)}
        if "shear_rate" in seg and "stress" in seg:
            raise ProtocolError(f"protocol[{i}].stress: give shear_rate or stress, not both")
        if kind == "steady":
            for key in ("shear_rate", "stress"):
                if key in seg:
                    s[key] = _num(seg, i, key)
        elif kind == "ramp":
            key = "shear_rate" if "shear_rate" in seg else "stress" if "stress" in seg else None
            if key is None:
                raise ProtocolError(f"protocol[{i}].stress: a ramp needs stress = [from, to] or shear_rate = "
                                    "[from, to]")
            pair = seg[key]
            if not isinstance(pair, list) or len(pair) != 2:
                raise ProtocolError(f"protocol[{i}].{key}: expected [from, to], got {pair!r}")
            vals = [_num({key: v}, i, key) for v in pair]
            spacing = seg.get("spacing", "log")
            if spacing not in SPACINGS:
                raise ProtocolError(f"protocol[{i}].spacing: unknown value {spacing!r}; expected 'log' or 'linear'")
            if spacing == "log" and vals[0] * vals[1] <= 0:
                raise ProtocolError(f"protocol[{i}].{key}: a log ramp needs two values of the same sign")
            levels = seg.get("levels", 5)
            if isinstance(levels, bool) or not isinstance(levels, int) or levels < 2:
                raise ProtocolError(f"protocol[{i}].levels: expected an integer >= 2, got {levels!r}")
            s.update({key: vals, "levels": levels, "spacing": spacing})
        out.append(s)
    return out


def stages(segments: list, control: str, value: float) -> list:
    """One dict per stage (kind, segment, level, control, value, length), from the flow of [flow]
    (``control`` and its ``value``: the rate, or the dimensional target stress)."""
    out = []
    for i, s in enumerate(segments):
        if s["kind"] == "reversal":
            value = -value
        elif s["kind"] == "steady":
            if "shear_rate" in s:
                control, value = "rate", s["shear_rate"]
            elif "stress" in s:
                control, value = "stress", s["stress"]
        if s["kind"] != "ramp":
            out.append(dict(kind=s["kind"], segment=i, level=0, control=control, value=value, length=s["strain"]))
            continue
        key = "shear_rate" if "shear_rate" in s else "stress"
        control = "rate" if key == "shear_rate" else "stress"
        a, b = s[key]
        n = s["levels"]
        vals = (np.geomspace(a, b, n) if s["spacing"] == "log" else np.linspace(a, b, n)).tolist()
        for k, v in enumerate(vals):
            out.append(dict(kind="ramp", segment=i, level=k, control=control, value=float(v), length=s["strain"]))
        value = vals[-1]
    return out


def stage_windows(st: list):
    """(start, end) of each stage in accumulated strain."""
    ends = np.cumsum([s["length"] for s in st])
    return list(zip(np.r_[0.0, ends[:-1]].tolist(), ends.tolist()))


def accumulated(strain: np.ndarray) -> np.ndarray:
    """Accumulated strain ∫|dγ| of a table's (signed) strain column, from its first row."""
    strain = np.asarray(strain, dtype=float)
    return np.r_[0.0, np.cumsum(np.abs(np.diff(strain)))] if strain.size else strain
