"""LAMMPS data files for ``atom_style sphere``.

Written layout (``read_data`` reads it; LAMMPS's own ``write_data`` output is
read back as well)::

    polylub LAMMPS data file (atom_style sphere): strain = 0.37, step = 100, time = 1.0

    N atoms
    T atom types

    0 Lx xlo xhi
    0 Ly ylo yhi
    0 Lz zlo zhi
    xy 0 0 xy xz yz          (when strain != 0; xy = δ' ∈ [−Lx/2, Lx/2))

    Atoms # sphere

    id type diameter density x y z          (density 1: mass = 4/3 π a³)

    Velocities

    id vx vy vz wx wy wz                    (when velocities or omega are given)

The LAMMPS triclinic box with tilt ``xy = δ'`` has exactly the Lees–Edwards
image lattice.  Positions are written inside that tilted cell (origin 0,
``0 ≤ x − xy·y/Ly < Lx``) and read back into the orthorhombic primary box.
Types: one per distinct radius (by increasing radius), or a single type when
there are more than 26 distinct radii.  Floats are written with ``repr`` so a
round trip is exact up to the lattice translation of x.

Only ``δ' = xy`` survives in a data file, so :func:`read_lammps_data` returns
the *reduced* strain ``xy/Ly`` (same image lattice as the strain written; the
full strain appears in the title line for information only).  Image-flag
columns are accepted and ignored (positions are wrapped into the primary box).
If only one of velocities/omega was written, the other reads back as zeros.
"""

from __future__ import annotations

import math
import os
import re

import numpy as np

from .._atomic import atomic_write_text
from ._frame import Frame, radius_types, read_lines, to_tilted_cell, wrap_primary

#: Section keywords of the LAMMPS data format (``read_data`` documentation).
SECTIONS = frozenset("""Atoms Velocities Masses Ellipsoids Lines Triangles Bodies Bonds Angles
Dihedrals Impropers""".split()) | frozenset([
    "Pair Coeffs", "PairIJ Coeffs", "Bond Coeffs", "Angle Coeffs", "Dihedral Coeffs",
    "Improper Coeffs", "BondBond Coeffs", "BondAngle Coeffs", "MiddleBondTorsion Coeffs",
    "EndBondTorsion Coeffs", "AngleTorsion Coeffs", "AngleAngleTorsion Coeffs",
    "BondBond13 Coeffs", "AngleAngle Coeffs", "Atom Type Labels", "Bond Type Labels",
    "Angle Type Labels", "Dihedral Type Labels", "Improper Type Labels"])


def _r(x) -> str:
    """Shortest exact text form of a float."""
    return repr(float(x))


def write_lammps_data(path, frame: Frame) -> None:
    """Write ``frame`` as an ``atom_style sphere`` data file (atomic replace)."""
    if not isinstance(frame, Frame):
        raise TypeError(f"expected a polylub.io.Frame, got {type(frame).__name__}")
    L = frame.box
    tilt = frame.tilt
    p, _ = wrap_primary(frame.positions, L, frame.shift)
    t = to_tilted_cell(p, L, tilt)
    types, typeid = radius_types(frame.radii)
    out = [f"polylub LAMMPS data file (atom_style sphere): strain = {_r(frame.strain)}, "
           f"step = {frame.step}, time = {_r(frame.time)}", "",
           f"{frame.n} atoms", f"{len(types)} atom types", "",
           f"0 {_r(L[0])} xlo xhi", f"0 {_r(L[1])} ylo yhi", f"0 {_r(L[2])} zlo zhi"]
    if frame.strain != 0.0:
        out.append(f"{_r(tilt)} 0 0 xy xz yz")
    out += ["", "Atoms # sphere", ""]
    for i in range(frame.n):
        x, y, z = t[i]
        out.append(f"{i + 1} {typeid[i] + 1} {_r(2.0 * frame.radii[i])} 1 {_r(x)} {_r(y)} {_r(z)}")
    if frame.velocities is not None or frame.omega is not None:
        v = frame.velocities if frame.velocities is not None else np.zeros((frame.n, 3))
        w = frame.omega if frame.omega is not None else np.zeros((frame.n, 3))
        out += ["", "Velocities", ""]
        for i in range(frame.n):
            out.append(f"{i + 1} " + " ".join(_r(c) for c in (*v[i], *w[i])))
    atomic_write_text(path, "\n".join(out) + "\n")


def _content(line: str) -> str:
    """A line without its ``#`` comment, whitespace collapsed."""
    return " ".join(line.split("#", 1)[0].split())


def _is_number(tok: str) -> bool:
    try:
        float(tok)
    except ValueError:
        return False
    return True


class _Parser:
    """Line-oriented parser with ``path:line`` error messages."""

    def __init__(self, path, lines):
        self.path = os.fspath(path)
        self.lines = lines
        self.i = 1  # line 0 is the title

    def error(self, msg: str, line=None) -> ValueError:
        where = f"{self.path}:{line + 1}" if line is not None else self.path
        return ValueError(f"{where}: {msg}")

    def floats(self, tokens, line, what):
        try:
            return [float(t) for t in tokens]
        except ValueError:
            raise self.error(f"cannot parse {what} from {self.lines[line].strip()!r}", line) from None

    def header(self) -> dict:
        head = {}
        while self.i < len(self.lines):
            c = _content(self.lines[self.i])
            if not c:
                self.i += 1
                continue
            if c in SECTIONS:
                break
            tokens = c.split()
            k = 0
            while k < len(tokens) and _is_number(tokens[k]):
                k += 1
            words, nums = tuple(tokens[k:]), tokens[:k]
            line = self.i
            if not words or not nums:
                raise self.error(f"unrecognised header line {self.lines[line].strip()!r}", line)
            if words in (("atoms",), ("atom", "types")):
                if len(nums) != 1 or not re.fullmatch(r"\d+", nums[0]):
                    raise self.error(f"bad count in {self.lines[line].strip()!r}", line)
                head[" ".join(words)] = int(nums[0])
            elif words in (("xlo", "xhi"), ("ylo", "yhi"), ("zlo", "zhi"), ("xy", "xz", "yz")):
                if len(nums) != len(words):
                    raise self.error(f"expected {len(words)} numbers in {self.lines[line].strip()!r}", line)
                head[words] = self.floats(nums, line, " ".join(words))
            elif words[0] in ("avec", "bvec", "cvec") or words == ("abc", "origin"):
                raise self.error("general triclinic boxes (avec/bvec/cvec) are not supported", line)
            self.i += 1
        return head

    def section_rows(self, name, count, header_line):
        """The next ``count`` non-blank lines as token lists, with their line indices."""
        rows = []
        while len(rows) < count:
            if self.i >= len(self.lines):
                raise self.error(f"{name} section (line {header_line + 1}) has {len(rows)} of {count} lines")
            c = _content(self.lines[self.i])
            if c in SECTIONS:
                raise self.error(f"{name} section has {len(rows)} of {count} lines before {c!r}", self.i)
            if c:
                rows.append((self.i, c.split()))
            self.i += 1
        return rows

    def skip_section(self):
        while self.i < len(self.lines) and _content(self.lines[self.i]) not in SECTIONS:
            self.i += 1


def read_lammps_data(path) -> Frame:
    """Read an ``atom_style sphere`` data file (ours or LAMMPS ``write_data`` output).

    Returns the reduced strain ``xy/Ly`` and positions in the primary box,
    ordered by atom ID.  Malformed files raise ValueError naming file and line.
    """
    spath = os.fspath(path)
    lines = read_lines(path)
    if not lines:
        raise ValueError(f"{spath}: empty file")
    P = _Parser(path, lines)
    head = P.header()
    if "atoms" not in head:
        raise P.error("header has no 'N atoms' line (not a LAMMPS data file?)")
    for key in (("xlo", "xhi"), ("ylo", "yhi"), ("zlo", "zhi")):
        if key not in head:
            raise P.error(f"header has no '{' '.join(key)}' line")
    n = head["atoms"]
    lo = np.array([head[("xlo", "xhi")][0], head[("ylo", "yhi")][0], head[("zlo", "zhi")][0]])
    L = np.array([head[("xlo", "xhi")][1], head[("ylo", "yhi")][1], head[("zlo", "zhi")][1]]) - lo
    xy, xz, yz = head.get(("xy", "xz", "yz"), [0.0, 0.0, 0.0])
    if xz != 0.0 or yz != 0.0:
        raise P.error(f"tilts xz = {xz!r}, yz = {yz!r} are not a Lees-Edwards box (only xy may be nonzero)")
    if not (np.all(L > 0) and np.all(np.isfinite(L))):
        raise P.error(f"box lengths {L.tolist()} must be finite and > 0")
    atoms = vels = None
    while P.i < len(lines):
        c = _content(lines[P.i])
        if not c:
            P.i += 1
            continue
        if c not in SECTIONS:
            raise P.error(f"expected a section keyword, found {lines[P.i].strip()!r}", P.i)
        kw_line = P.i
        comment = lines[P.i].split("#", 1)[1].strip() if "#" in lines[P.i] else ""
        P.i += 1
        if c == "Atoms":
            style = comment.split()[0] if comment else "sphere"
            if style != "sphere":
                raise P.error(f"Atoms section is atom_style {style!r}; only 'sphere' is supported", kw_line)
            atoms = P.section_rows("Atoms", n, kw_line)
        elif c == "Velocities":
            vels = P.section_rows("Velocities", n, kw_line)
        else:
            P.skip_section()
    if atoms is None:
        if n:
            raise P.error(f"no Atoms section for {n} atoms")
        atoms = []
    ids = np.empty(n, dtype=np.int64)
    data = np.empty((n, 5))
    for k, (line, tok) in enumerate(atoms):
        if len(tok) not in (7, 10):
            raise P.error(f"Atoms line has {len(tok)} columns; atom_style sphere needs "
                          "'id type diameter density x y z' (+ 3 image flags)", line)
        if not re.fullmatch(r"\d+", tok[0]):
            raise P.error(f"bad atom ID {tok[0]!r}", line)
        ids[k] = int(tok[0])
        data[k] = P.floats([tok[2], tok[3], tok[4], tok[5], tok[6]], line, "diameter density x y z")
        if len(tok) == 10 and not all(re.fullmatch(r"[-+]?\d+", t) for t in tok[7:]):
            raise P.error("image flags must be integers", line)
    order = np.argsort(ids, kind="stable")
    if n and np.any(np.diff(ids[order]) == 0):
        raise P.error(f"duplicate atom ID {int(ids[order][np.flatnonzero(np.diff(ids[order]) == 0)[0]])}")
    velocities = omega = None
    if vels is not None:
        index = {int(i): k for k, i in enumerate(ids)}
        vw = np.zeros((n, 6))
        seen = np.zeros(n, dtype=bool)
        for line, tok in vels:
            if len(tok) not in (4, 7):
                raise P.error(f"Velocities line has {len(tok)} columns; expected 'id vx vy vz [wx wy wz]'", line)
            k = index.get(int(tok[0])) if re.fullmatch(r"\d+", tok[0]) else None
            if k is None or seen[k]:
                raise P.error(f"Velocities line for unknown or repeated atom ID {tok[0]!r}", line)
            seen[k] = True
            vw[k, :len(tok) - 1] = P.floats(tok[1:], line, "velocities")
        velocities, omega = vw[order, :3], vw[order, 3:]
    data = data[order]
    shift = math.fmod(xy, L[0])
    shift = shift + L[0] if shift < 0 else shift
    pos, _ = wrap_primary(data[:, 2:5] - lo, L, shift if shift < L[0] else 0.0)
    title = lines[0]
    m = re.search(r"\b(?:timestep|step)\s*=\s*(\d+)", title)
    tm = re.search(r"\btime\s*=\s*([-+]?(?:\d+\.?\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|inf|nan))", title)
    try:
        return Frame(pos, 0.5 * data[:, 0], L, strain=xy / L[1], velocities=velocities, omega=omega,
                     step=int(m.group(1)) if m else 0, time=float(tm.group(1)) if tm else 0.0)
    except ValueError as exc:
        raise ValueError(f"{spath}: {exc}") from None
