"""The `Frame` record and the Lees–Edwards lattice arithmetic shared by the writers.

Conventions (as in ``src/engine/box.hpp``): simple shear ``v = γ̇ y e_x``; the
primary box is the orthorhombic ``[0,Lx) × [0,Ly) × [0,Lz)``; its images are
the translates by

    T(nx, ny, nz) = (nx·Lx + ny·δ,  ny·Ly,  nz·Lz),     δ = γ·Ly,

and only ``δ mod Lx`` matters.  The same lattice is spanned by the triclinic
cell vectors ``a1 = (Lx, 0, 0)``, ``a2 = (δ', Ly, 0)``, ``a3 = (0, 0, Lz)``
where ``δ'`` is ``δ mod Lx`` reduced to ``[−Lx/2, Lx/2)`` (the tilt that
HOOMD, LAMMPS, OVITO and extended XYZ can represent).  The file formats store
positions inside that tilted cell; the readers map them back to the primary
box with a lattice translation.
"""

from __future__ import annotations

import os

import math
from dataclasses import dataclass, field, replace
from typing import Any, Dict, List, Optional, Tuple

import numpy as np

#: Type names assigned to distinct radii (at most 26 distinct radii get
#: their own type; more than that share the single type ``SINGLE_TYPE``).
TYPE_LETTERS = "ABCDEFGHIJKLMNOPQRSTUVWXYZ"
SINGLE_TYPE = "S"


@dataclass(eq=False)
class Frame:
    """One configuration of spheres in a Lees–Edwards box.

    Attributes:
        positions: ``(n, 3)`` float64 centres, normally wrapped into the
            primary box ``[0, L)`` (writers wrap them with the sliding-image
            rule; lab-frame velocities are written unchanged, so pass wrapped
            positions when velocities matter, as the engine stores them).
        radii: ``(n,)`` sphere radii (finite, > 0).
        box: ``(3,)`` box lengths ``Lx, Ly, Lz``.
        strain: accumulated strain γ (image row one period up in y slides by
            ``γ·Ly`` in +x).
        velocities: optional ``(n, 3)`` lab-frame translational velocities.
        omega: optional ``(n, 3)`` angular velocities.
        step: integer time step (≥ 0).
        time: simulation time.
        log: extra data: scalars, small arrays, or per-particle arrays whose
            first dimension is ``n``.
    """

    positions: Any
    radii: Any
    box: Any
    strain: float = 0.0
    velocities: Any = None
    omega: Any = None
    step: int = 0
    time: float = 0.0
    log: Dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.positions = np.array(self.positions, dtype=np.float64, copy=True).reshape(-1, 3) \
            if np.size(self.positions) else np.zeros((0, 3))
        n = self.positions.shape[0]
        self.radii = np.array(self.radii, dtype=np.float64, copy=True).reshape(-1)
        self.box = np.array(self.box, dtype=np.float64, copy=True).reshape(-1)
        if self.box.shape != (3,) or not np.all(np.isfinite(self.box)) or not np.all(self.box > 0):
            raise ValueError(f"Frame: box must be three finite lengths > 0, got {self.box.tolist()}")
        if self.radii.shape != (n,):
            raise ValueError(f"Frame: radii has {self.radii.size} entries for {n} positions")
        if not np.all(np.isfinite(self.positions)):
            raise ValueError("Frame: positions must be finite")
        if n and not (np.all(np.isfinite(self.radii)) and np.all(self.radii > 0)):
            raise ValueError("Frame: radii must be finite and > 0")
        self.strain = float(self.strain)
        if not math.isfinite(self.strain):
            raise ValueError("Frame: strain must be finite")
        for name in ("velocities", "omega"):
            value = getattr(self, name)
            if value is not None:
                arr = np.array(value, dtype=np.float64, copy=True)
                if arr.shape != (n, 3):
                    raise ValueError(f"Frame: {name} must have shape ({n}, 3), got {arr.shape}")
                setattr(self, name, arr)
        step = int(self.step)
        if step != self.step or step < 0:
            raise ValueError(f"Frame: step must be an integer >= 0, got {self.step!r}")
        self.step = step
        self.time = float(self.time)
        self.log = dict(self.log) if self.log is not None else {}

    @property
    def n(self) -> int:
        """Number of particles."""
        return int(self.positions.shape[0])

    @property
    def shift(self) -> float:
        """``δ = γ·Ly mod Lx`` in ``[0, Lx)`` (exactly as the engine computes it)."""
        return reduced_shift(self.strain, self.box)

    @property
    def tilt(self) -> float:
        """``δ'``: the shift reduced to ``[−Lx/2, Lx/2)``, the triclinic tilt in length units."""
        return centred_shift(self.shift, self.box[0])

    @property
    def volume_fraction(self) -> float:
        """Solid volume fraction ``Σ 4/3 π a³ / (Lx Ly Lz)``."""
        return float(np.sum(4.0 / 3.0 * np.pi * self.radii ** 3) / np.prod(self.box))

    def wrapped(self) -> "Frame":
        """A copy with the positions wrapped into the primary box (velocities unchanged)."""
        pos, _ = wrap_primary(self.positions, self.box, self.shift)
        return replace(self, positions=pos)


def reduced_shift(strain: float, box) -> float:
    """``δ = strain·Ly mod Lx`` in ``[0, Lx)``, as ``LeesEdwardsBox::set_strain``."""
    Lx, Ly = float(box[0]), float(box[1])
    s = math.fmod(float(strain) * Ly, Lx)
    if s < 0.0:
        s += Lx
    if s >= Lx:
        s = 0.0
    return s


def centred_shift(shift: float, Lx: float) -> float:
    """Reduce a shift in ``[0, Lx)`` to ``[−Lx/2, Lx/2)`` (exact: Sterbenz)."""
    return shift - Lx if shift >= 0.5 * Lx else shift


def _wrap_coordinate(v: np.ndarray, L: float) -> Tuple[np.ndarray, np.ndarray]:
    """``v → r ∈ [0, L)`` with ``v = k·L + r``; returns ``(r, k)`` (vectorised box.hpp rule)."""
    v = np.array(v, dtype=np.float64)
    k = np.floor(v / L)
    inside = (v >= 0.0) & (v < L)
    k[inside] = 0.0
    r = v - k * L
    low = r < 0.0
    r[low] += L
    k[low] -= 1
    high = r >= L
    r[high] -= L
    k[high] += 1
    r[(r < 0.0) | (r >= L)] = 0.0
    r[inside] = v[inside]
    return r, k.astype(np.int64)


def wrap_primary(positions, box, shift: float) -> Tuple[np.ndarray, np.ndarray]:
    """Map positions into the primary box by LE lattice translations.

    Returns ``(wrapped, k)`` with ``wrapped = positions − T(mx, k, mz)``; ``k``
    counts the y-periods crossed (a lab-frame x-velocity would change by
    ``−k·γ̇·Ly``).
    """
    p = np.array(positions, dtype=np.float64).reshape(-1, 3).copy()
    Lx, Ly, Lz = (float(v) for v in box)
    p[:, 1], k = _wrap_coordinate(p[:, 1], Ly)
    p[:, 0] = p[:, 0] - k * shift
    p[:, 0], _ = _wrap_coordinate(p[:, 0], Lx)
    p[:, 2], _ = _wrap_coordinate(p[:, 2], Lz)
    return p, k


def to_tilted_cell(positions, box, tilt: float) -> np.ndarray:
    """Primary-box positions → the triclinic cell with origin 0 and tilt ``δ'``.

    y and z are unchanged; x moves by a multiple of Lx so that
    ``0 ≤ x − δ'·y/Ly < Lx`` (the LAMMPS / extended-XYZ cell).
    """
    p = np.array(positions, dtype=np.float64).reshape(-1, 3).copy()
    Lx, Ly = float(box[0]), float(box[1])
    s = p[:, 0] - tilt * (p[:, 1] / Ly)
    p[:, 0] -= Lx * np.floor(s / Lx)
    return p


def lattice_offsets(a, b, box, shift: float, atol: float = 1e-9) -> Optional[np.ndarray]:
    """Integer ``(nx, ny, nz)`` with ``a − b = T(nx, ny, nz)`` per row, or None.

    Used by the tests and by consumers that want to check that two position
    sets describe the same periodic configuration (tolerance ``atol·max(L)``).
    """
    d = np.asarray(a, dtype=np.float64) - np.asarray(b, dtype=np.float64)
    Lx, Ly, Lz = (float(v) for v in box)
    ny = np.round(d[:, 1] / Ly)
    nz = np.round(d[:, 2] / Lz)
    nx = np.round((d[:, 0] - ny * shift) / Lx)
    res = d - np.stack([nx * Lx + ny * shift, ny * Ly, nz * Lz], axis=1)
    if np.max(np.abs(res), initial=0.0) > atol * max(Lx, Ly, Lz):
        return None
    return np.stack([nx, ny, nz], axis=1).astype(np.int64)


def radius_types(radii) -> Tuple[List[str], np.ndarray]:
    """Type names and 0-based type ids by distinct radius (sorted ascending).

    Up to 26 distinct radii get ``"A"``, ``"B"``, ...; more than that (a
    continuous polydispersity) all share the single type ``"S"``.
    """
    r = np.asarray(radii, dtype=np.float64)
    if r.size == 0:
        return [TYPE_LETTERS[0]], np.zeros(0, dtype=np.int64)
    values, inverse = np.unique(r, return_inverse=True)
    if values.size > len(TYPE_LETTERS):
        return [SINGLE_TYPE], np.zeros(r.size, dtype=np.int64)
    return [TYPE_LETTERS[i] for i in range(values.size)], inverse.astype(np.int64).reshape(-1)


def split_log(frame: Frame, reserved=()) -> Tuple[Dict[str, Any], Dict[str, np.ndarray]]:
    """Split ``frame.log`` into ``(scalars_and_small_arrays, per_particle_arrays)``.

    A numpy array (or list) whose first dimension equals ``n`` is per-particle;
    a name given as ``"particles/<name>"`` is per-particle by declaration.
    Names in ``reserved`` raise ValueError.  Values must be numeric or bool.
    """
    scalars: Dict[str, Any] = {}
    per_particle: Dict[str, np.ndarray] = {}
    for name, value in frame.log.items():
        if not isinstance(name, str) or not name or any(c.isspace() for c in name) or '"' in name:
            raise ValueError(f"log name {name!r} must be a non-empty string without spaces or quotes")
        explicit = name.startswith("particles/")
        key = name[len("particles/"):] if explicit else name
        if name in reserved or key in reserved:
            raise ValueError(f"log name {name!r} is reserved by the file writer")
        arr = np.asarray(value)
        if arr.dtype == object or arr.dtype.kind not in "biuf":
            raise ValueError(f"log entry {name!r}: only numeric or bool values are supported")
        if arr.dtype.kind == "b":
            arr = arr.astype(np.uint8)
        if explicit or (arr.ndim >= 1 and arr.shape[0] == frame.n):
            if arr.ndim < 1 or arr.shape[0] != frame.n:
                raise ValueError(f"log entry {name!r}: per-particle arrays need first dimension {frame.n}")
            per_particle[key] = arr
        else:
            scalars[name] = arr
    return scalars, per_particle


def read_lines(path):
    """The lines of a text file; ValueError "<path>: ..." when it cannot be read."""
    spath = os.fspath(path)
    try:
        with open(spath, encoding="utf-8") as fh:
            return fh.read().splitlines()
    except FileNotFoundError:
        raise ValueError(f"{spath}: no such file") from None
    except UnicodeDecodeError:
        raise ValueError(f"{spath}: not a text file") from None
    except OSError as exc:
        raise ValueError(f"{spath}: {exc.strerror or exc}") from None
