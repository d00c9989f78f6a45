"""Suspensions of unequal spheres in a periodic box (the initial configuration of a run).

Lengths are in the units of the radii (for the bidisperse generator the small
radius is 1; for the lognormal one the number-mean radius is 1).  The box is
orthorhombic, ``[0, Lx) x [0, Ly) x [0, Lz)``; under shear it becomes a
Lees-Edwards box with sliding images (docs/engine.md).
"""

from __future__ import annotations

import numpy as np

from . import _core
from ._checks import as_float_array
from .params import check as _check
from .params import default as _default
from .params import row as _row

_D = _default  # the packing's defaults and bounds are the registry's [system] rows (params.py)

__all__ = ["Suspension"]


def _count(n, name="n") -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
        raise ValueError(f"{name}: expected an integer number of spheres, got {n!r}")
    if n < 1:
        raise ValueError(f"{name}: need at least one sphere, got {n}")
    return int(n)


def _phi(phi) -> float:
    p = as_float_array(phi, "phi")
    if p.ndim != 0 or not (0.0 < float(p) < 1.0):
        raise ValueError(f"phi: the volume fraction must be a number in (0, 1), got {phi!r}")
    return float(p)


def _aspect(aspect) -> list:
    a = as_float_array(aspect, "aspect")
    if a.shape != (3,) or np.any(a <= 0):
        raise ValueError(f"aspect: expected three positive edge ratios, got {aspect!r}")
    return [float(v) for v in a]


def _pack(radii, phi, aspect, seed, spatial) -> "Suspension":
    """The packing of these radii; spatial: the spheres numbered along a Morton curve of their centres (for
    radii that are drawn: memory locality at large N), otherwise in the order of the radii given."""
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed: expected a non-negative integer, got {seed!r}")
    try:
        pos, rad, box, _ = _core.random_packing(list(map(float, radii)), phi, aspect, int(seed), bool(spatial))
    except _core.PackingError as e:  # phi cannot be reached
        raise ValueError(f"phi: {e}") from None
    return Suspension(pos, rad, box)


class Suspension:
    """N spheres with their own radii in a periodic orthorhombic box.

    ``positions`` (n, 3), ``radii`` (n,) and ``box`` (3,) (a scalar means a
    cube) are copied; positions are kept as given (the engine wraps them).
    """

    def __init__(self, positions, radii, box):
        pos = as_float_array(positions, "positions")
        if pos.ndim != 2 or pos.shape[1] != 3:
            raise ValueError(f"positions: expected shape (n, 3), got {pos.shape}")
        rad = as_float_array(radii, "radii")
        if rad.ndim != 1 or rad.shape[0] != pos.shape[0]:
            raise ValueError(f"radii: expected shape ({pos.shape[0]},) to match positions, got {rad.shape}")
        if rad.size == 0:
            raise ValueError("radii: need at least one sphere")
        if np.any(rad <= 0):
            k = int(np.argmin(rad))
            raise ValueError(f"radii: every radius must be > 0 (radius {k} is {rad[k]:g})")
        L = as_float_array(box, "box")
        if L.ndim == 0:
            L = np.full(3, float(L))
        if L.shape != (3,) or np.any(L <= 0):
            raise ValueError(f"box: expected three positive edge lengths, got {box!r}")
        self.positions = np.array(pos, dtype=np.float64)
        self.radii = np.array(rad, dtype=np.float64)
        self.box = np.array(L, dtype=np.float64)

    # -- generators ---------------------------------------------------------
    @classmethod
    def random(cls, n, phi, size_ratio=_D("system.size_ratio"), large_fraction=_D("system.large_fraction"),
               seed=_D("system.seed"), aspect=tuple(_D("system.aspect"))) -> "Suspension":
        """Random non-overlapping bidisperse packing at volume fraction ``phi``.

        Radii 1 and ``size_ratio``; ``large_fraction`` is the volume fraction of
        the large spheres among all spheres.  Seeded and reproducible
        (docs/packing.md); densities up to about 0.65 are reachable.  The
        spheres are numbered along a Morton curve of their centres (small and
        large mixed), so that neighbours in space are neighbours in memory.
        """
        n = _count(n)
        phi = _phi(phi)
        sr = _check(_row("system.size_ratio"), size_ratio, "size_ratio")
        lf = _check(_row("system.large_fraction"), large_fraction, "large_fraction")
        radii = _core.bidisperse_radii(n, sr, lf)
        return _pack(radii, phi, _aspect(aspect), seed, spatial=True)

    @classmethod
    def lognormal(cls, n, phi, sigma=_D("system.polydispersity"), seed=_D("system.seed"), truncate=3.0,
                  aspect=tuple(_D("system.aspect"))) -> "Suspension":
        """Random packing of lognormal radii (ln a ~ N(0, sigma^2) cut at
        +-truncate*sigma, rescaled to mean 1), numbered along a Morton curve
        of their centres (as ``random``)."""
        n = _count(n)
        phi = _phi(phi)
        s = _check(_row("system.polydispersity"), sigma, "sigma")
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError(f"seed: expected a non-negative integer, got {seed!r}")
        radii = _core.lognormal_radii(n, float(s), int(seed), float(truncate))
        return _pack(radii, phi, _aspect(aspect), seed, spatial=True)

    @classmethod
    def from_radii(cls, radii, phi, seed=_D("system.seed"), aspect=tuple(_D("system.aspect"))) -> "Suspension":
        """Random packing of the given radii at volume fraction ``phi``; sphere k
        has radius ``radii[k]``."""
        rad = as_float_array(radii, "radii")
        if rad.ndim != 1 or rad.size == 0:
            raise ValueError(f"radii: expected a non-empty 1-d array, got shape {rad.shape}")
        if np.any(rad <= 0):
            raise ValueError(f"radii: every radius must be > 0 (min {rad.min():g})")
        return _pack(rad, _phi(phi), _aspect(aspect), seed, spatial=False)

    # -- properties ---------------------------------------------------------
    @property
    def n(self) -> int:
        return int(self.radii.shape[0])

    @property
    def volume(self) -> float:
        return float(np.prod(self.box))

    @property
    def phi(self) -> float:
        """Solid volume fraction sum (4/3) pi a^3 / V."""
        return float(4.0 * np.pi / 3.0 * np.sum(self.radii ** 3) / self.volume)

    def copy(self) -> "Suspension":
        return Suspension(self.positions, self.radii, self.box)

    def __len__(self) -> int:
        return self.n

    def __repr__(self) -> str:
        return (f"Suspension(n={self.n}, phi={self.phi:.4f}, box={self.box.tolist()}, "
                f"radii in [{self.radii.min():.4g}, {self.radii.max():.4g}])")
