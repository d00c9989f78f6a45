"""Public pair API: resistance scalars and pair lubrication (numpy in, numpy out).

The loops run in C++ (``polylub._core``, OpenMP); this module only checks the
arguments, broadcasts them to M pairs and shapes the results.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _core
from ._checks import as_float_array, choice, per_pair_scalar, positive, strain_rate, vector
from .params import choices

FORMS = choices("form")  # the core's names, in the order of its enums (src/engine/options.hpp)
ORDERS = choices("order")
REGULARIZATIONS = choices("regularization")
IN_CONTACT = choices("lubrication_in_contact")
_FORM_CODE = {name: i for i, name in enumerate(FORMS)}
_ORDER_CODE = {name: i for i, name in enumerate(ORDERS)}

RESISTANCE_KEYS = tuple(_core.resistance_keys)


def resistance(a, b, xi, order: str = "log", pair_only: bool = False) -> dict:
    """All 44 two-sphere resistance scalars (dimensional, mu = 1).

    Keys ``"XA11" ... "ZM22"`` for X_A, Y_A, Y_B, X_C, Y_C, X_G, Y_G, Y_H, X_M,
    Y_M, Z_M and the blocks 11, 12, 21, 22.  ``a``, ``b`` and ``xi`` broadcast;
    values are floats for scalar input, arrays of the broadcast shape otherwise.
    ``order`` is "leading" (1/xi terms), "log" (physics.md §2, the default) or
    "full" (adds the O(1) constants and xi*ln(1/xi) terms); ``pair_only=True``
    removes the isolated-sphere part of the "full" 11 and 22 constants.
    """
    choice(order, "order", ORDERS)
    a = positive(as_float_array(a, "a"), "a")
    b = positive(as_float_array(b, "b"), "b")
    xi = positive(as_float_array(xi, "xi"), "xi")
    try:
        a, b, xi = np.broadcast_arrays(a, b, xi)
    except ValueError:
        raise ValueError(f"a, b, xi: shapes {a.shape}, {b.shape}, {xi.shape} do not broadcast") from None
    shape = a.shape
    table = _core.resistance_batch(
        _ORDER_CODE[order], np.ascontiguousarray(a.ravel()), np.ascontiguousarray(b.ravel()),
        np.ascontiguousarray(xi.ravel()), bool(pair_only))
    if shape == ():
        return {k: float(table[0, j]) for j, k in enumerate(RESISTANCE_KEYS)}
    return {k: table[:, j].reshape(shape) for j, k in enumerate(RESISTANCE_KEYS)}


@dataclass(frozen=True)
class PairResult:
    """Forces F1, F2 and torques T1, T2 ((3,) or (M, 3)) and stresslets S1, S2
    ((3, 3) or (M, 3, 3)) exerted by the fluid on spheres 1 and 2."""

    F1: np.ndarray
    F2: np.ndarray
    T1: np.ndarray
    T2: np.ndarray
    S1: np.ndarray
    S2: np.ndarray


def _batch(arrays: dict, M: int, tail: tuple) -> dict:
    out = {}
    for name, arr in arrays.items():
        lead = arr.shape[: arr.ndim - len(tail)]
        if lead not in ((), (M,)):
            raise ValueError(f"{name}: leading dimension {lead} does not match the {M} pairs")
        out[name] = np.ascontiguousarray(np.broadcast_to(arr, (M,) + tail)).reshape(M, -1)
    return out


def pair_lubrication(x1, x2, a, b, U1, U2, w1, w2, E=None, Omega=None, mu=1.0,
                     form: str = "simplified", order: str = "log", strain_correction: bool = False,
                     h_min=None, pair_only: bool = False, regularization: str = "floor",
                     in_contact: str = "frozen", out=None) -> PairResult:
    """Lubrication forces, torques and stresslets on two spheres.

    Inputs are single pairs or arrays broadcast over M pairs: positions and
    velocities (3,) or (M, 3); radii and ``mu`` scalars or (M,); ``E`` (3, 3)
    or (M, 3, 3), symmetric and traceless; ``Omega`` (3,) or (M, 3).  All
    velocities are lab-frame.  ``form`` is one of "simplified" (physics.md §3,
    default), "full" (grand-resistance contraction), "ball_melrose" (equal
    spheres), "lammps_poly" (bug-for-bug LAMMPS lubricate/poly) or "lfdem" (LF_DEM's
    lubrication, docs/physics.md §3; with regularization "shift").  With
    ``h_min`` None, touching or overlapping spheres are an error; otherwise
    the dimensionless gap xi = 2h/(a+b) is regularised at ``h_min``:
    ``regularization`` "floor" evaluates the scalars at max(xi, h_min),
    "shift" at max(xi, 0) + h_min (LF_DEM's), the geometry staying the true
    one (include/polylub/pair.hpp, regularized_gap; the engine's rule too).
    ``in_contact`` (with ``h_min``): "frozen" gives touching and overlapping
    pairs the lubrication of the regularised gap at contact, "off" gives them
    none (LF_DEM's treatment; pair.hpp, carries_lubrication; the engine's
    ``lubrication_in_contact`` and the plugin's ``in_contact``).

    ``out``: a PairResult (or six arrays F1, F2, T1, T2, S1, S2) of float64
    C-contiguous arrays of the result's shapes, written in place and returned,
    so that repeated batch calls allocate no outputs (the numpy ``out=``
    convention); S1 = S2 = None skips the stresslets.
    """
    choice(form, "form", FORMS)
    choice(order, "order", ORDERS)
    choice(regularization, "regularization", REGULARIZATIONS)
    choice(in_contact, "in_contact", IN_CONTACT)
    if in_contact != "frozen" and h_min is None:
        raise ValueError(f"in_contact: {in_contact!r} acts on touching pairs, which need h_min")
    if regularization != "floor" and h_min is None:
        raise ValueError(f"regularization: {regularization!r} needs h_min, the gap it shifts by")
    if err := _core.form_order_error(form, order):  # the registry's orders (forms.hpp)
        raise ValueError(err)
    # shapes here; finiteness, E's symmetry and trace and the geometry in C++, in place (no temporaries)
    vecs = {name: vector(val, name, finite=False) for name, val in
            (("x1", x1), ("x2", x2), ("U1", U1), ("U2", U2), ("w1", w1), ("w2", w2))}
    scal = {k: positive(per_pair_scalar(v, k, finite=False), k) for k, v in (("a", a), ("b", b), ("mu", mu))}
    Earr = None if E is None else strain_rate(E, "E", values=False)
    Oarr = None if Omega is None else vector(Omega, "Omega", finite=False)
    if h_min is not None:
        h_arr = positive(as_float_array(h_min, "h_min"), "h_min")
        if h_arr.ndim != 0:
            raise ValueError(f"h_min: expected a scalar dimensionless gap, got shape {h_arr.shape}")
        h_min = float(h_arr)

    lead = [v.shape[0] for v in vecs.values() if v.ndim == 2] + [s.shape[0] for s in scal.values() if s.ndim == 1]
    if Earr is not None and Earr.ndim == 3:
        lead.append(Earr.shape[0])
    if Oarr is not None and Oarr.ndim == 2:
        lead.append(Oarr.shape[0])
    single = not lead
    M = 1 if single else lead[0]

    V = _batch(vecs, M, (3,))
    S = {k: np.ascontiguousarray(np.broadcast_to(v, (M,))) if v.ndim == 0 or v.shape == (M,)
         else _raise_len(k, v, M) for k, v in scal.items()}
    Eb = None if Earr is None else _batch({"E": Earr}, M, (3, 3))["E"]
    Ob = None if Oarr is None else _batch({"Omega": Oarr}, M, (3,))["Omega"]

    if form == "ball_melrose" and np.any(np.abs(S["a"] - S["b"]) > 1e-12 * S["a"]):
        raise ValueError("b: form='ball_melrose' is the equal-sphere form and needs b == a")

    args = (_FORM_CODE[form], _ORDER_CODE[order], V["x1"], V["x2"], S["a"], S["b"], V["U1"], V["U2"],
            V["w1"], V["w2"], Eb, Ob, S["mu"], bool(strain_correction), 0.0 if h_min is None else h_min,
            bool(pair_only))
    if out is not None:
        arrays = _outputs(out, M, single)
        _core.pair_batch_into(*args, *arrays, regularization=regularization, in_contact=in_contact)
        return out if isinstance(out, PairResult) else PairResult(*arrays)
    F1, F2, T1, T2, S1, S2 = _core.pair_batch(*args, True, regularization=regularization, in_contact=in_contact)
    if single:
        return PairResult(F1[0], F2[0], T1[0], T2[0], S1[0], S2[0])
    return PairResult(F1, F2, T1, T2, S1, S2)


_OUT_NAMES = ("F1", "F2", "T1", "T2", "S1", "S2")


def _outputs(out, M: int, single: bool) -> tuple:
    """The arrays of ``out`` (a PairResult or a sequence of six), checked: float64, C-contiguous, writeable,
    of the result's shapes; S1 and S2 both None skip the stresslets."""
    arrays = tuple(getattr(out, n) for n in _OUT_NAMES) if isinstance(out, PairResult) else tuple(out)
    if len(arrays) != 6:
        raise ValueError(f"out: expected a PairResult or six arrays (F1, F2, T1, T2, S1, S2), got {len(arrays)}")
    if (arrays[4] is None) != (arrays[5] is None):
        raise ValueError("out: S1 and S2 are both arrays or both None (no stresslets)")
    for name, arr, tail in zip(_OUT_NAMES, arrays, ((3,),) * 4 + ((3, 3),) * 2):
        if arr is None and name in ("S1", "S2"):
            continue
        shape = tail if single else (M,) + tail
        if not isinstance(arr, np.ndarray) or arr.dtype != np.float64:
            raise ValueError(f"out.{name}: expected a float64 numpy array of shape {shape}")
        if arr.shape != shape:
            raise ValueError(f"out.{name}: expected shape {shape}, got {arr.shape}")
        if not arr.flags.c_contiguous or not arr.flags.writeable:
            raise ValueError(f"out.{name}: must be C-contiguous and writeable")
    return arrays


def _raise_len(name, arr, M):
    raise ValueError(f"{name}: shape {arr.shape} does not match the {M} pairs")
