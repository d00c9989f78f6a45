"""LF_DEM's text configuration (`../shared/spec/lfdem.md` §8.1), read and written.

The file::

    # key1 key2 ...          (lx ly lz vf required; dispx, dispy optional; np1 np2 vf1 vf2 disp ignored)
    # val1 val2 ...
    x y z radius             (one sphere per line, box coordinates in [0, l))

LF_DEM's axes are x flow, y vorticity, z gradient (U∞ = γ̇ z e_x, images one period up in z slide by ``dispx``
in +x; spec §2); polylub's are x flow, y gradient, z vorticity (src/engine/box.hpp).  So a sphere at LF_DEM's
(x, y, z) is at polylub's (x, z, y), the box (lx, ly, lz) becomes (lx, lz, ly), and the shift ``dispx`` is
polylub's δ = γ·Ly, so the strain read back is ``dispx / lz`` (δ reduced into [0, lx), the same image
lattice).  A text file carries no velocities and no contact history; the writer drops them.

Not supported, with an error naming the key: 2D configurations (ly = 0), a y shift (dispy ≠ 0), fixed-velocity
particles (format 6) and the circular-Couette format (radius_in).
"""

from __future__ import annotations

import os

import numpy as np

from .._atomic import atomic_write_text
from ._frame import Frame, read_lines, reduced_shift, wrap_primary

__all__ = ["read_lfdem", "write_lfdem"]

_IGNORED = ("np1", "np2", "vf1", "vf2", "disp")


def _fail(path, msg):
    return ValueError(f"{os.fspath(path)}: {msg}")


def read_lfdem(path) -> Frame:
    """The configuration of an LF_DEM text file, in polylub's axes."""
    lines = read_lines(path)
    if len(lines) < 2 or not lines[0].lstrip().startswith("#") or not lines[1].lstrip().startswith("#"):
        raise _fail(path, "not an LF_DEM text configuration (two header lines '# keys' and '# values' expected)")
    keys = lines[0].lstrip()[1:].split()
    vals = lines[1].lstrip()[1:].split()
    if len(keys) != len(vals):
        raise _fail(path, f"header: {len(keys)} keys but {len(vals)} values")
    try:
        head = {k: float(v) for k, v in zip(keys, vals)}
    except ValueError:
        raise _fail(path, "header: the values must be numbers") from None
    for k in ("lx", "ly", "lz"):
        if k not in head:
            raise _fail(path, f"header: the key {k} is missing")
    if "radius_in" in head:
        raise _fail(path, "radius_in: the circular-Couette format is not supported")
    if head.get("format", 5) != 5:
        raise _fail(path, f"format: {head['format']:g} (fixed-velocity particles) is not supported; only format 5")
    lx, ly, lz = head["lx"], head["ly"], head["lz"]
    if ly == 0:
        raise _fail(path, "ly: a 2D configuration (ly = 0) is not supported")
    if not (lx > 0 and ly > 0 and lz > 0):
        raise _fail(path, f"lx, ly, lz: must be > 0, got {lx:g}, {ly:g}, {lz:g}")
    if head.get("dispy", 0.0) != 0.0:
        raise _fail(path, "dispy: a Lees-Edwards shift along the vorticity axis is not supported")
    rows = []
    for no, line in enumerate(lines[2:], start=3):
        s = line.split()
        if not s or s[0].startswith("#"):
            continue
        if len(s) != 4:
            raise _fail(path, f"line {no}: expected 4 columns 'x y z radius', got {len(s)}: {line.strip()!r}")
        try:
            rows.append([float(v) for v in s[:4]])
        except ValueError:
            raise _fail(path, f"line {no}: expected numbers, got {line.strip()!r}") from None
    if not rows:
        raise _fail(path, "no spheres")
    a = np.asarray(rows, dtype=np.float64)
    if not np.all(np.isfinite(a)):
        raise _fail(path, "contains NaN or inf")
    if np.any(a[:, 3] <= 0):
        raise _fail(path, "radius: every radius must be > 0")
    box = np.array([lx, lz, ly])
    strain = head.get("dispx", 0.0) / lz
    pos = np.column_stack([a[:, 0], a[:, 2], a[:, 1]])  # LF_DEM (x, y, z) -> polylub (x, z, y)
    pos, _ = wrap_primary(pos, box, reduced_shift(strain, box))
    return Frame(pos, a[:, 3].copy(), box, strain=strain)


def write_lfdem(path, frame: Frame) -> None:
    """``frame`` as an LF_DEM text configuration (positions wrapped into the box, LF_DEM's axes)."""
    if not isinstance(frame, Frame):
        raise TypeError(f"expected a polylub.io.Frame, got {type(frame).__name__}")
    L = frame.box
    shift = reduced_shift(frame.strain, L)  # δ mod Lx in [0, Lx)
    p, _ = wrap_primary(frame.positions, L, shift)
    lx, ly, lz = float(L[0]), float(L[2]), float(L[1])
    vf = float(np.sum(4.0 / 3.0 * np.pi * frame.radii ** 3) / (lx * ly * lz))
    out = ["# lx ly lz vf dispx", f"# {lx!r} {ly!r} {lz!r} {vf!r} {float(shift)!r}"]
    for (x, y, z), r in zip(p, frame.radii):
        out.append(f"{float(x)!r} {float(z)!r} {float(y)!r} {float(r)!r}")  # polylub (x, y, z) -> LF_DEM (x, z, y)
    atomic_write_text(path, "\n".join(out) + "\n")
