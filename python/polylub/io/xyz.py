"""Extended XYZ (the ASE / OVITO / QUIP dialect).

Each frame is::

    n
    Lattice="Lx 0 0 δ' Ly 0 0 0 Lz" Properties=species:S:1:pos:R:3:radius:R:1[:velo:R:3][:omega:R:3][...] strain=γ step=s time=t pbc="T T T" [log scalars]
    A x y z a [vx vy vz] [wx wy wz] [...]

The lattice rows are ``a1 = (Lx, 0, 0)``, ``a2 = (δ', Ly, 0)``,
``a3 = (0, 0, Lz)`` with ``δ'`` the Lees–Edwards shift reduced to
``[−Lx/2, Lx/2)``; positions are Cartesian, inside that cell with origin 0
(``0 ≤ x − δ'·y/Ly < Lx``).  ``strain`` holds the full accumulated strain
(when absent, the reduced strain ``δ'/Ly`` is used).  Species name the radius
types (``"A"``, ``"B"``, ... by increasing radius; ``"S"`` for > 26 radii).
Per-particle ``Frame.log`` arrays become extra columns, numeric scalars extra
``key=value`` pairs and other small arrays ``key="v1 v2 ..."`` (flattened;
they read back as 1-d arrays).  Floats are written with ``repr`` (exact round trips).
"""

from __future__ import annotations

import os
import re
from typing import Iterable, Iterator, List, Tuple, Union

import numpy as np

from .._atomic import atomic_write_text
from ._frame import (Frame, centred_shift, radius_types, read_lines, reduced_shift, split_log, to_tilted_cell,
                     wrap_primary)

#: ``key=value`` names written by this module (not allowed in ``Frame.log``).
RESERVED = ("lattice", "properties", "strain", "step", "time", "pbc", "origin",
            "species", "pos", "radius", "velo", "omega")

_NAME = re.compile(r"[A-Za-z_][\w\-./]*")
_TOKEN = re.compile(r'([A-Za-z_][\w\-./]*)\s*=\s*(?:"([^"]*)"|(\S+))|"[^"]*"|\S+')


def _r(x) -> str:
    return repr(float(x))


def _frame_text(frame: Frame) -> str:
    if not isinstance(frame, Frame):
        raise TypeError(f"expected a polylub.io.Frame, got {type(frame).__name__}")
    scalars, per_particle = split_log(frame)
    for name in list(scalars) + list(per_particle):
        if not _NAME.fullmatch(name):
            raise ValueError(f"log name {name!r}: extended XYZ needs names matching {_NAME.pattern}")
        if name.lower() in RESERVED:
            raise ValueError(f"log name {name!r} is reserved by the extended XYZ writer")
    L, tilt = frame.box, frame.tilt
    p, _ = wrap_primary(frame.positions, L, frame.shift)
    t = to_tilted_cell(p, L, tilt)
    types, typeid = radius_types(frame.radii)
    props = ["species:S:1", "pos:R:3", "radius:R:1"]
    cols: List[np.ndarray] = [t, frame.radii[:, None]]
    kinds = ["R", "R"]
    if frame.velocities is not None:
        props.append("velo:R:3")
        cols.append(frame.velocities)
        kinds.append("R")
    if frame.omega is not None:
        props.append("omega:R:3")
        cols.append(frame.omega)
        kinds.append("R")
    for name, arr in per_particle.items():
        if arr.ndim > 2 or ":" in name:
            raise ValueError(f"log entry {name!r}: extended XYZ columns need a 1- or 2-d array and no ':'")
        a2 = arr.reshape(frame.n, -1)
        kind = "R" if arr.dtype.kind == "f" else "I"
        props.append(f"{name}:{kind}:{a2.shape[1]}")
        cols.append(a2)
        kinds.append(kind)
    lattice = " ".join(_r(v) for v in (L[0], 0, 0, tilt, L[1], 0, 0, 0, L[2]))
    comment = [f'Lattice="{lattice}"', "Properties=" + ":".join(props), f"strain={_r(frame.strain)}",
               f"step={frame.step}", f"time={_r(frame.time)}", 'pbc="T T T"']
    for name, arr in scalars.items():
        text = [_r(v) if arr.dtype.kind == "f" else str(int(v)) for v in arr.reshape(-1)]
        comment.append(f"{name}={text[0]}" if arr.ndim == 0 else f'{name}="{" ".join(text)}"')
    out = [str(frame.n), " ".join(comment)]
    fmt = [(lambda v: _r(v)) if k == "R" else (lambda v: str(int(v))) for k in kinds]
    for i in range(frame.n):
        fields = [types[typeid[i]]]
        for c, f in zip(cols, fmt):
            fields.extend(f(v) for v in c[i])
        out.append(" ".join(fields))
    return "\n".join(out) + "\n"


def write_xyz(path, frames: Union[Frame, Iterable[Frame]]) -> None:
    """Write one frame (or a sequence of frames) as extended XYZ (atomic replace)."""
    frames = [frames] if isinstance(frames, Frame) else list(frames)
    atomic_write_text(path, "".join(_frame_text(f) for f in frames))


def _parse_comment(line: str) -> dict:
    """``key=value`` pairs of a comment line: ``{lower key: (key, value, quoted)}``; bare words skipped."""
    out = {}
    for m in _TOKEN.finditer(line):
        if m.group(1):
            quoted = m.group(2) is not None
            out[m.group(1).lower()] = (m.group(1), m.group(2) if quoted else m.group(3), quoted)
    return out


def _number(text: str):
    try:
        return int(text)
    except ValueError:
        return float(text)


def _parse_frame(path: str, lines: List[str], start: int) -> Tuple[Frame, int]:
    def err(msg, line=None):
        return ValueError(f"{path}:{(line if line is not None else start) + 1}: {msg}")

    head = lines[start].strip()
    if not re.fullmatch(r"\d+", head):
        raise err(f"expected the particle count, found {head!r}")
    n = int(head)
    if start + 1 >= len(lines):
        raise err("missing comment line")
    raw = _parse_comment(lines[start + 1])
    info = {k: v for k, (_, v, _) in raw.items()}
    if "lattice" not in info:
        raise err("no Lattice=\"...\" on the comment line", start + 1)
    try:
        cell = np.array([float(v) for v in info["lattice"].split()])
    except ValueError:
        raise err(f"bad Lattice {info['lattice']!r}", start + 1) from None
    if cell.shape != (9,):
        raise err("Lattice must have 9 numbers", start + 1)
    a1, a2, a3 = cell.reshape(3, 3)
    L = np.array([a1[0], a2[1], a3[2]])
    scale = np.max(np.abs(cell))
    off = [a1[1], a1[2], a2[2], a3[0], a3[1]]
    if not np.all(L > 0) or max(abs(v) for v in off) > 1e-12 * scale:
        raise err("Lattice is not a Lees-Edwards cell (a1 along x, a2 in the xy plane, a3 along z)", start + 1)
    tilt = float(a2[0])
    props = info.get("properties", "species:S:1:pos:R:3").split(":")
    if len(props) % 3:
        raise err(f"bad Properties {info.get('properties')!r}", start + 1)
    columns, ncol = {}, 0
    for k in range(0, len(props), 3):
        name, kind, count = props[k], props[k + 1].upper(), props[k + 2]
        if kind not in "SRIL" or not count.isdigit():
            raise err(f"bad Properties entry {name}:{kind}:{count}", start + 1)
        columns[name.lower()] = (name, kind, ncol, int(count))
        ncol += int(count)
    for need in ("pos", "radius"):
        if need not in columns:
            raise err(f"Properties has no '{need}' column", start + 1)
    if start + 2 + n > len(lines):
        raise err(f"file ends after {len(lines) - start - 2} of {n} particle lines")
    rows = []
    for k in range(n):
        tok = lines[start + 2 + k].split()
        if len(tok) != ncol:
            raise err(f"expected {ncol} columns, found {len(tok)}", start + 2 + k)
        rows.append(tok)
    table = np.array(rows, dtype=str).reshape(n, ncol)

    def block(key, dtype=np.float64):
        _, kind, c0, cnt = columns[key]
        arr = table[:, c0:c0 + cnt]
        try:
            if kind == "L":
                return np.isin(np.char.upper(arr), ["T", "TRUE", "1"])
            return arr.astype(dtype if kind == "R" else np.int64)
        except ValueError:
            raise err(f"cannot parse column {key!r}") from None

    strain = float(info["strain"]) if "strain" in info else tilt / L[1]
    d = centred_shift(reduced_shift(strain, L), L[0]) - tilt
    if abs(d - L[0] * round(d / L[0])) > 1e-9 * L[0]:
        raise err(f"strain={info['strain']} disagrees with the Lattice tilt {tilt!r}", start + 1)
    pos = block("pos")
    if "origin" in info:
        pos = pos - np.array([float(v) for v in info["origin"].split()])
    pos, _ = wrap_primary(pos, L, reduced_shift(strain, L))
    vel = block("velo") if "velo" in columns else None
    omega = block("omega") if "omega" in columns else None
    log = {}
    for key, (name, kind, _, cnt) in columns.items():
        if key not in ("species", "pos", "radius", "velo", "omega") and kind != "S":
            arr = block(key)
            log[name] = arr[:, 0] if cnt == 1 else arr
    for key, (name, value, quoted) in raw.items():
        if key not in RESERVED:
            try:
                parts = [_number(v) for v in value.split()]
            except ValueError:
                continue
            if len(parts) == 1 and not quoted:
                log[name] = parts[0]
            elif parts:
                log[name] = np.array(parts)
    try:
        frame = Frame(pos, block("radius")[:, 0], L, strain=strain, velocities=vel, omega=omega,
                      step=int(info.get("step", 0)), time=float(info.get("time", 0.0)), log=log)
    except ValueError as exc:
        raise err(str(exc)) from None
    return frame, start + 2 + n


def _lines(path) -> List[str]:
    return read_lines(path)


def iter_xyz(path) -> Iterator[Frame]:
    """Iterate over the frames of an extended XYZ file."""
    lines, spath = _lines(path), os.fspath(path)
    i = 0
    while i < len(lines):
        if not lines[i].strip():
            i += 1
            continue
        frame, i = _parse_frame(spath, lines, i)
        yield frame


def xyz_frame_count(path) -> int:
    """Number of frames (each frame is parsed, so errors are reported)."""
    return sum(1 for _ in iter_xyz(path))


def read_xyz(path, index: int = -1) -> Frame:
    """Read frame ``index`` (negative counts from the end) into the primary box."""
    frames = list(iter_xyz(path))
    if not frames:
        raise ValueError(f"{os.fspath(path)}: no frames")
    if not -len(frames) <= index < len(frames):
        raise ValueError(f"{os.fspath(path)}: frame index {index} out of range ({len(frames)} frames)")
    return frames[index]
