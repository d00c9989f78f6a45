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
    [[protocol]]
    kind = "oscillation"     # γ(t) = γ_c + γ0 sin ωt (strain_amplitude = γ0) or σ(t) = σ0 sin ωt
    strain_amplitude = 0.05  # (stress_amplitude = σ0); [from, to] with levels = n: an amplitude sweep
    omega = 1.0              # angular frequency (default 1)
    cycles = 10              # per level; skip_cycles (default 1) are left out of G', G''
    # steps_per_cycle = 500, rows_per_cycle = 100: the least steps and the rows of rheology.csv per cycle

``stages`` flattens the segments into stages of one flow each: (kind, segment index, control, value, length
in accumulated strain |dγ|; an oscillation's length is its nominal 4γ0·cycles, under stress 4σ0·cycles/ω (the
strain of a fluid of unit viscosity), for the progress bar only).  The runner (runner.py) lands on every stage end (an oscillation: on every
cycle's end, in time) and changes the flow there (Simulation.set_flow, set_oscillation), so that a protocol
restarts exactly, mid-segment included.  An oscillation does not change the flow that the segments after it
take up (a reversal after it reverses the flow before it).  ``segment_summaries``
averages each stage from rheology.csv, and ``reversal_curves`` / ``ramp_curve`` give the data of the plots.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["KINDS", "parse", "stages", "accumulated", "stage_windows", "ProtocolError"]

KINDS = ("steady", "reversal", "ramp", "oscillation")
_KEYS = {"steady": {"kind", "strain", "shear_rate", "stress"}, "reversal": {"kind", "strain"},
         "ramp": {"kind", "strain", "shear_rate", "stress", "levels", "spacing"},
         "oscillation": {"kind", "strain_amplitude", "stress_amplitude", "omega", "cycles", "levels", "spacing",
                         "steps_per_cycle", "rows_per_cycle", "skip_cycles"}}
#: an oscillation's defaults: ω, the least steps per cycle (flow.hpp), the rows of rheology.csv per cycle,
#: the cycles left out of the moduli (oscillation.py), the levels of an amplitude sweep
OSCILLATION = {"omega": 1.0, "steps_per_cycle": 500, "rows_per_cycle": 100, "skip_cycles": 1, "levels": 5}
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
        if kind == "oscillation":
            out.append(_oscillation(seg, i))
            continue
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


def _int(seg, i, key, lo):
    v = seg[key] if key in seg else OSCILLATION[key]
    if isinstance(v, bool) or not isinstance(v, int) or v < lo:
        raise ProtocolError(f"protocol[{i}].{key}: expected an integer >= {lo}, got {v!r}")
    return v


def _oscillation(seg, i) -> dict:
    have = [k for k in ("strain_amplitude", "stress_amplitude") if k in seg]
    if len(have) != 1:
        raise ProtocolError(f"protocol[{i}].strain_amplitude: an oscillation needs strain_amplitude or "
                            "stress_amplitude" + (", not both" if have else ""))
    key = have[0]
    if "cycles" not in seg:
        raise ProtocolError(f"protocol[{i}].cycles: an oscillation needs its number of cycles (an integer >= 1)")
    s = {"kind": "oscillation", "cycles": _int(seg, i, "cycles", 1)}
    s["omega"] = _num(seg, i, "omega", positive=True) if "omega" in seg else OSCILLATION["omega"]
    s["steps_per_cycle"] = _int(seg, i, "steps_per_cycle", 20)
    s["rows_per_cycle"] = _int(seg, i, "rows_per_cycle", 8)
    s["skip_cycles"] = _int(seg, i, "skip_cycles", 0)
    if s["skip_cycles"] >= s["cycles"]:
        raise ProtocolError(f"protocol[{i}].skip_cycles: must be below cycles ({s['cycles']}), got "
                            f"{s['skip_cycles']}")
    if s["steps_per_cycle"] < s["rows_per_cycle"]:
        raise ProtocolError(f"protocol[{i}].rows_per_cycle: must not exceed steps_per_cycle "
                            f"({s['steps_per_cycle']}), got {s['rows_per_cycle']}")
    amp = seg[key]
    if isinstance(amp, list):
        if len(amp) != 2:
            raise ProtocolError(f"protocol[{i}].{key}: expected a number or [from, to], got {amp!r}")
        vals = [_num({key: v}, i, key, positive=True) for v in amp]
        spacing = seg.get("spacing", "log")
        if spacing not in SPACINGS:
            raise ProtocolError(f"protocol[{i}].spacing: unknown value {spacing!r}; expected 'log' or 'linear'")
        s.update(levels=_int(seg, i, "levels", 2), spacing=spacing)
    else:
        for k in ("levels", "spacing"):
            if k in seg:
                raise ProtocolError(f"protocol[{i}].{k}: only with {key} = [from, to] (an amplitude sweep)")
        vals = [_num(seg, i, key, positive=True)]
    s[key] = vals if isinstance(amp, list) else vals[0]
    return s


def _amplitudes(s) -> tuple:
    """(control, [amplitude of each level]) of an oscillation segment."""
    key = "strain_amplitude" if "strain_amplitude" in s else "stress_amplitude"
    v = s[key]
    if not isinstance(v, list):
        vals = [v]
    else:
        vals = (np.geomspace(*v, s["levels"]) if s["spacing"] == "log" else np.linspace(*v, s["levels"])).tolist()
    return ("rate" if key == "strain_amplitude" else "stress"), [float(a) for a in vals]


def stages(segments: list, control: str, value: float) -> list:
    """One dict per stage (kind, segment, level, control, value, length), from the flow of [flow]
    (``control`` and its ``value``: the rate, or the dimensional target stress)."""
    out = []
    for i, s in enumerate(segments):
        if s["kind"] == "oscillation":
            ctl, amps = _amplitudes(s)
            T = 2.0 * math.pi / s["omega"]
            for k, a in enumerate(amps):
                nominal = 4.0 * a * s["cycles"] * (1.0 if ctl == "rate" else 1.0 / s["omega"])
                out.append(dict(kind="oscillation", segment=i, level=k, control=ctl, value=a, length=nominal,
                                omega=s["omega"], period=T, cycles=s["cycles"], steps_per_cycle=s["steps_per_cycle"],
                                rows_per_cycle=s["rows_per_cycle"], skip_cycles=s["skip_cycles"]))
            continue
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
    """(start, end) of each stage on the nominal scale: the sums of the stage lengths (accumulated strain, an
    oscillation's nominal one)."""
    ends = np.cumsum([s["length"] for s in st])
    return list(zip(np.r_[0.0, ends[:-1]].tolist(), ends.tolist()))


def accumulated(strain: np.ndarray) -> np.ndarray:
    """Accumulated strain ∫|dγ| of a table's (signed) strain column, from its first row."""
    strain = np.asarray(strain, dtype=float)
    return np.r_[0.0, np.cumsum(np.abs(np.diff(strain)))] if strain.size else strain
