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
                     in_contact: str = "frozen") -> PairResult:
    """Lubrication forces, torques and stresslets on two spheres.

    Inputs are single pairs or arrays broadcast over M pairs: positions and
    velocities (3,) or (M, 3); radii and ``mu`` scalars or (M,); ``E`` (3, 3)
    or (M, 3, 3), symmetric and traceless; ``Omega`` (3,) or (M, 3).  All
    velocities are lab-frame.  ``form`` is one of "simplified" (physics.md §3,
    default), "full" (grand-resistance contraction), "ball_melrose" (equal
    spheres) or "lammps_poly" (bug-for-bug LAMMPS lubricate/poly).  With
    ``h_min`` None, touching or overlapping spheres are an error; otherwise
    the dimensionless gap xi = 2h/(a+b) is regularised at ``h_min``:
    ``regularization`` "floor" evaluates the scalars at max(xi, h_min),
    "shift" at max(xi, 0) + h_min (LF_DEM's), the geometry staying the true
    one (include/polylub/pair.hpp, regularized_gap; the engine's rule too).
    ``in_contact`` (with ``h_min``): "frozen" gives touching and overlapping
    pairs the lubrication of the regularised gap at contact, "off" gives them
    none (LF_DEM's treatment; pair.hpp, carries_lubrication; the engine's
    ``lubrication_in_contact`` and the plugin's ``in_contact``).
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
    vecs = {name: vector(val, name) for name, val in
            (("x1", x1), ("x2", x2), ("U1", U1), ("U2", U2), ("w1", w1), ("w2", w2))}
    scal = {"a": positive(per_pair_scalar(a, "a"), "a"), "b": positive(per_pair_scalar(b, "b"), "b"),
            "mu": positive(per_pair_scalar(mu, "mu"), "mu")}
    Earr = None if E is None else strain_rate(E, "E")
    Oarr = None if Omega is None else vector(Omega, "Omega")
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

    R = np.linalg.norm(V["x2"] - V["x1"], axis=1)
    gap = R - S["a"] - S["b"]
    if np.any(R == 0):
        raise ValueError(f"x2: coincides with x1 for pair {int(np.argmax(R == 0))}; the normal is undefined")
    if h_min is None and np.any(gap <= 0):
        k = int(np.argmin(gap))
        raise ValueError(f"x2: spheres touch or overlap (gap h = {gap[k]:.3g} <= 0 for pair {k}); "
                         "pass h_min to floor the gap")
    if form == "ball_melrose" and np.any(np.abs(S["a"] - S["b"]) > 1e-12 * S["a"]):
        raise ValueError("b: form='ball_melrose' is the equal-sphere form and needs b == a")

    F1, F2, T1, T2, S1, S2 = _core.pair_batch(
        _FORM_CODE[form], _ORDER_CODE[order], V["x1"], V["x2"], S["a"], S["b"], V["U1"], V["U2"],
        V["w1"], V["w2"], Eb, Ob, S["mu"], bool(strain_correction),
        0.0 if h_min is None else h_min, bool(pair_only), True, regularization=regularization,
        in_contact=in_contact)
    if single:
        return PairResult(F1[0], F2[0], T1[0], T2[0], S1[0], S2[0])
    return PairResult(F1, F2, T1, T2, S1, S2)


def _raise_len(name, arr, M):
    raise ValueError(f"{name}: shape {arr.shape} does not match the {M} pairs")
