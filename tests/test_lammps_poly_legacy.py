"""Bug-for-bug LAMMPS ``lubricate/poly`` (polylub ``form="lammps_poly"``).

(a) the NumPy reference ``tests/reference/ref_lammps_poly.py`` against the
    LAMMPS data in ``tests/data/lammps_poly_twobody.json`` (always runs);
(b) live LAMMPS against the reference on fresh random configurations (skips if
    the ``lammps`` module or liblammps cannot be loaded);
(c) ``polylub.pair_lubrication(..., form="lammps_poly")`` against the data and
    the reference (skips if polylub or the form is not there yet);
(d) the documented defects of lubricate/poly, measured.
"""

from __future__ import annotations

import json
import os
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "reference"))

import lammps_driver  # noqa: E402
from ref_lammps_poly import (lammps_poly_pair, lammps_poly_scalars,  # noqa: E402
                             lammps_shear_flow)

DATA = os.path.join(HERE, "data", "lammps_poly_twobody.json")
KEYS = ("F1", "F2", "T1", "T2")

with open(DATA) as _fh:
    _DOC = json.load(_fh)
CASES = _DOC["cases"]
BYNAME = {c["name"]: c for c in CASES}
STATIC = [c for c in CASES if c["shear"] is None]
SHEARED = [c for c in CASES if c["shear"] is not None]


def _arr(c, k):
    return np.asarray(c[k], float)


def _errors(got, want, a, b):
    """Norm-wise relative error of each of F1 F2 T1 T2.  Exact zeros (all
    torques at flaglog 0) are compared on the pair's natural scale instead:
    1e-3 of max|F| for forces and of max|F|*max(a, b) for torques."""
    fs = max(np.linalg.norm(want[0]), np.linalg.norm(want[1]), 1e-300)
    scale = (fs, fs, fs * max(a, b), fs * max(a, b))
    out = []
    for g, w, s in zip(got, want, scale):
        g = np.asarray(g, float); w = np.asarray(w, float)
        out.append(np.linalg.norm(g - w) / max(np.linalg.norm(w), 1e-3 * s))
    return out


def _ref_for_case(c, spin="lammps"):
    sh = c["shear"]
    E = Om = OmL = None
    if sh is not None:
        E = np.asarray(sh["E"]); Om = np.asarray(sh["Omega"])
        OmL = np.asarray(sh["Omega_lammps"]) if spin == "lammps" else Om
    return lammps_poly_pair(_arr(c, "x1"), _arr(c, "x2"), c["a"], c["b"],
                            _arr(c, "U1"), _arr(c, "U2"), _arr(c, "w1"), _arr(c, "w2"),
                            E, Om, c["mu"], c["flaglog"], h_min_gap=c["h_min_gap"],
                            Omega_lammps=OmL)


# --------------------------------------------------------------------------
# (a) reference vs recorded LAMMPS data
# --------------------------------------------------------------------------

def test_dataset_metadata():
    assert "22 Jul 2025" in _DOC["lammps_version"]
    assert len(CASES) >= 30
    ratios = [c["b"] / c["a"] for c in CASES]
    assert min(ratios) < 0.4 and max(ratios) > 2.5


@pytest.mark.parametrize("case", STATIC, ids=[c["name"] for c in STATIC])
def test_reference_matches_lammps_static(case):
    ref = _ref_for_case(case)
    errs = _errors(ref, [_arr(case, k) for k in KEYS], case["a"], case["b"])
    assert max(errs) < 1e-12, dict(zip(KEYS, errs))


@pytest.mark.parametrize("case", SHEARED, ids=[c["name"] for c in SHEARED])
def test_reference_matches_lammps_shear(case):
    # LAMMPS evaluates v_inf at each particle from its box coordinates, so
    # the relative streaming velocity carries round-off ~eps*|x|*gamma_dot;
    # that limits agreement to ~1e-13 relative here.
    ref = _ref_for_case(case)
    errs = _errors(ref, [_arr(case, k) for k in KEYS], case["a"], case["b"])
    assert max(errs) < 1e-11, dict(zip(KEYS, errs))


def test_flaglog0_has_no_torque_and_no_tangential_force():
    c = BYNAME["momentum_squeeze_gap0.01_flaglog0"]
    for k in ("T1", "T2"):
        assert np.all(_arr(c, k) == 0.0)
    for c in [c for c in STATIC if c["flaglog"] == 0]:
        n = _arr(c, "x2") - _arr(c, "x1"); n /= np.linalg.norm(n)
        for k in ("F1", "F2"):
            F = _arr(c, k)
            assert np.linalg.norm(F - (F @ n) * n) <= 1e-13 * np.linalg.norm(F)
        assert np.all(_arr(c, "T1") == 0.0) and np.all(_arr(c, "T2") == 0.0)


def test_inner_cutoff_floors_centre_distance():
    """cut_inner floors the centre distance (= the gap at cut_inner - a - b);
    the direction n is still the true one; an overlap gives the floored value."""
    c1 = BYNAME["inner_cutoff_floored_gap"]
    c2 = BYNAME["inner_cutoff_floored_overlap"]
    n1 = _arr(c1, "x2") - _arr(c1, "x1"); n2 = _arr(c2, "x2") - _arr(c2, "x1")
    assert np.allclose(n1 / np.linalg.norm(n1), n2 / np.linalg.norm(n2), atol=1e-14)
    for k in KEYS:
        assert np.allclose(_arr(c1, k), _arr(c2, k), rtol=1e-12, atol=0)
    assert c2["gap"] < 0 < c1["gap"] < c1["h_min_gap"]
    # without the floor the reference is far off
    r = lammps_poly_pair(_arr(c1, "x1"), _arr(c1, "x2"), c1["a"], c1["b"],
                         _arr(c1, "U1"), _arr(c1, "U2"), _arr(c1, "w1"), _arr(c1, "w2"))
    assert np.linalg.norm(r[0] - _arr(c1, "F1")) > 0.1 * np.linalg.norm(_arr(c1, "F1"))


# --------------------------------------------------------------------------
# (b) live LAMMPS vs reference
# --------------------------------------------------------------------------

needs_lammps = pytest.mark.skipif(
    not lammps_driver.available(),
    reason="LAMMPS unavailable: " + lammps_driver.why_unavailable())




@needs_lammps
@pytest.mark.parametrize("seed", [11, 12, 13, 14, 15, 16])
def test_live_lammps_static(seed):
    rng = np.random.default_rng(seed)
    a, b, x1, x2, U1, U2, w1, w2 = lammps_driver.random_two_body(rng)
    mu = float(rng.uniform(0.2, 3.0))
    flaglog = seed % 3 != 0
    floor = seed % 2 == 0
    cut_inner = (a + b + 0.7 * np.linalg.norm(x2 - x1) - 0.7 * (a + b)) if floor else None
    got = lammps_driver.lammps_two_body(a, b, x1, x2, U1, U2, w1, w2, mu=mu,
                                        flaglog=int(flaglog), cut_inner=cut_inner)
    hmin = None if cut_inner is None else cut_inner - a - b
    ref = lammps_poly_pair(x1, x2, a, b, U1, U2, w1, w2, None, None, mu,
                           int(flaglog), h_min_gap=hmin)
    errs = _errors(ref, [got[k] for k in KEYS], a, b)
    assert max(errs) < 1e-12, dict(zip(KEYS, errs))


@needs_lammps
@pytest.mark.parametrize("seed", [21, 22])
def test_live_lammps_shear(seed):
    rng = np.random.default_rng(seed)
    a, b, x1, x2, U1, U2, w1, w2 = lammps_driver.random_two_body(rng)
    g = float(rng.uniform(-1, 1))
    pad = 3.0 * (a + b) + 6.0
    box = [(-float(rng.uniform(pad, pad + 8)), float(rng.uniform(pad, pad + 8)))
           for _ in range(3)]
    got = lammps_driver.lammps_two_body(a, b, x1, x2, U1, U2, w1, w2, shear_rate=g,
                                        box=box, return_lmp_info=True)
    E, Om, OmL = lammps_shear_flow(g, box[1][1] - box[1][0])
    ref = lammps_poly_pair(got["x1_lammps"], got["x2_lammps"], a, b, U1, U2, w1, w2,
                           E, Om, 1.0, 1, Omega_lammps=OmL)
    errs = _errors(ref, [got[k] for k in KEYS], a, b)
    assert max(errs) < 1e-11, dict(zip(KEYS, errs))


@needs_lammps
def test_live_lammps_setup_step_applies_no_flow():
    """Under fix deform, the forces of the setup evaluation ("run 0") contain
    no flow terms at all (they equal the no-flow result); only those of a
    real step do, which is why the driver takes one step under shear."""
    rng = np.random.default_rng(31)
    a, b, x1, x2, U1, U2, w1, w2 = lammps_driver.random_two_body(rng)
    r0 = lammps_driver.lammps_two_body(a, b, x1, x2, U1, U2, w1, w2, shear_rate=0.3,
                                       box=(-12, 12), steps=0, return_lmp_info=True)
    ref = lammps_poly_pair(r0["x1_lammps"], r0["x2_lammps"], a, b, U1, U2, w1, w2)
    errs = _errors(ref, [r0[k] for k in KEYS], a, b)
    assert max(errs) < 1e-12, dict(zip(KEYS, errs))
    r1 = lammps_driver.lammps_two_body(a, b, x1, x2, U1, U2, w1, w2, shear_rate=0.3,
                                       box=(-12, 12), steps=1)
    assert np.linalg.norm(r1["F1"] - r0["F1"]) > 1e-3 * np.linalg.norm(r0["F1"])


@needs_lammps
def test_live_lammps_shear_across_periodic_boundary():
    """A pair straddling the y boundary under remap v: LAMMPS's ghost image
    carries velocity U - gamma_dot*Ly e_x, so the minimum-image picture with
    unwrapped lab-frame velocities reproduces it."""
    rng = np.random.default_rng(41)
    a, b = 1.0, 1.4
    U1, U2, w1, w2 = rng.normal(size=(4, 3))
    g, lo, hi = 0.3, -10.5, 9.5
    Ly = hi - lo
    x1 = np.array([0.5, -9.5, 0.3])
    n = np.array([0.3, -0.9, 0.2]); n /= np.linalg.norm(n)
    x2 = x1 + (a + b + 0.02) * n                 # below ylo: wrap it to the top
    x2w = x2 + [0.0, Ly, 0.0]
    r = lammps_driver.lammps_two_body(a, b, x1, x2w, U1, U2, w1, w2, shear_rate=g,
                                      box=(lo, hi), cut=a + b + 0.5, check_box=False,
                                      return_lmp_info=True)
    E, Om, OmL = lammps_shear_flow(g, Ly)
    ref = lammps_poly_pair(r["x1_lammps"], r["x2_lammps"] - [0.0, Ly, 0.0], a, b,
                           U1, U2 - [g * Ly, 0.0, 0.0], w1, w2, E, Om, 1.0, 1,
                           Omega_lammps=OmL)
    errs = _errors(ref, [r[k] for k in KEYS], a, b)
    assert max(errs) < 1e-11, dict(zip(KEYS, errs))


# --------------------------------------------------------------------------
# (c) polylub's form="lammps_poly"
# --------------------------------------------------------------------------

def _polylub_pair():
    import polylub
    return polylub.pair_lubrication


def _polylub_case(f, c, x1=None, x2=None, U2=None, E=None, Omega=None, order=None):
    a, b = c["a"], c["b"]
    # polylub's h_min floors xi = 2h/(a+b); LAMMPS floors the gap at cut_inner-a-b
    h_min = 2.0 * c["h_min_gap"] / (a + b)
    r = f(_arr(c, "x1") if x1 is None else x1, _arr(c, "x2") if x2 is None else x2,
          a, b, _arr(c, "U1"), _arr(c, "U2") if U2 is None else U2,
          _arr(c, "w1"), _arr(c, "w2"), E=E, Omega=Omega, mu=c["mu"],
          form="lammps_poly", order=order or ("log" if c["flaglog"] else "leading"),
          h_min=h_min)
    return [np.asarray(getattr(r, k)) for k in KEYS]


@pytest.mark.parametrize("case", STATIC, ids=[c["name"] for c in STATIC])
def test_polylub_lammps_poly_vs_data(case):
    f = _polylub_pair()
    got = _polylub_case(f, case)
    want = [_arr(case, k) for k in KEYS]
    errs = _errors(got, want, case["a"], case["b"])
    assert max(errs) < 1e-12, dict(zip(KEYS, errs))
    errs = _errors(got, _ref_for_case(case), case["a"], case["b"])
    assert max(errs) < 1e-12, dict(zip(KEYS, errs))


@pytest.mark.parametrize("case", SHEARED, ids=[c["name"] for c in SHEARED])
def test_polylub_lammps_poly_vs_shear_data(case):
    """polylub has no knob for LAMMPS's wrong spin, but the model is exactly
    reproduced by passing Omega := Omega_lammps and shifting U2 by
    (Omega_lammps - Omega) x (x2 - x1), which restores the true relative
    streaming velocity (see ref_lammps_poly.py)."""
    f = _polylub_pair()
    sh = case["shear"]
    E = np.asarray(sh["E"]); Om = np.asarray(sh["Omega"]); OmL = np.asarray(sh["Omega_lammps"])
    x1, x2 = _arr(case, "x1"), _arr(case, "x2")
    U2 = _arr(case, "U2") + np.cross(OmL - Om, x2 - x1)
    got = _polylub_case(f, case, U2=U2, E=E, Omega=OmL)
    errs = _errors(got, [_arr(case, k) for k in KEYS], case["a"], case["b"])
    assert max(errs) < 1e-10, dict(zip(KEYS, errs))


@pytest.mark.parametrize("seed", range(8))
def test_polylub_lammps_poly_vs_reference_random_flow(seed):
    f = _polylub_pair()
    rng = np.random.default_rng(100 + seed)
    a, b, x1, x2, U1, U2, w1, w2 = lammps_driver.random_two_body(rng)
    A = rng.normal(size=(3, 3)); E = 0.5 * (A + A.T); E -= np.trace(E) / 3 * np.eye(3)
    Om = rng.normal(size=3)
    flaglog = seed % 2
    mu = float(rng.uniform(0.5, 2))
    r = f(x1, x2, a, b, U1, U2, w1, w2, E=E, Omega=Om, mu=mu, form="lammps_poly",
          order="log" if flaglog else "leading")
    got = [np.asarray(getattr(r, k)) for k in KEYS]
    ref = lammps_poly_pair(x1, x2, a, b, U1, U2, w1, w2, E, Om, mu, flaglog)
    errs = _errors(got, ref, a, b)
    assert max(errs) < 1e-11, dict(zip(KEYS, errs))


def test_polylub_lammps_poly_rejects_full_order():
    f = _polylub_pair()
    c = STATIC[0]
    with pytest.raises(ValueError):
        f(_arr(c, "x1"), _arr(c, "x2"), c["a"], c["b"], _arr(c, "U1"), _arr(c, "U2"),
          _arr(c, "w1"), _arr(c, "w2"), form="lammps_poly", order="full")


# --------------------------------------------------------------------------
# (d) documented defects, measured on the recorded LAMMPS data
# --------------------------------------------------------------------------

def _mom(c):
    F1, F2 = _arr(c, "F1"), _arr(c, "F2")
    return np.linalg.norm(F1 + F2) / np.linalg.norm(F1)


def test_defect_momentum_non_conservation():
    # a = 1, b = 1.4, n = x, flaglog 1.  physics.md 6 quotes 3 % and 21 %.
    assert _mom(BYNAME["momentum_squeeze_gap0.01"]) == pytest.approx(0.02690, abs=5e-5)
    assert _mom(BYNAME["momentum_squeeze_gap0.2"]) == pytest.approx(0.20370, abs=5e-5)
    assert _mom(BYNAME["momentum_tangential_gap0.01"]) == pytest.approx(0.07307, abs=5e-5)
    assert _mom(BYNAME["momentum_tangential_gap0.2"]) == pytest.approx(0.20909, abs=5e-5)
    # the leading 1/h' squeeze term alone is symmetric: a_i^2 a_j^2/((a_i+a_j)^2 h)
    assert _mom(BYNAME["momentum_squeeze_gap0.01_flaglog0"]) < 1e-14


def test_defect_equal_sphere_torque():
    c = BYNAME["equal_spheres_w1_gap0.02"]
    a, b = c["a"], c["b"]
    h = c["gap"]
    L = np.log((a + b) / (2.0 * h))              # ln(1/xi)
    YC21 = 4 * np.pi / 5 * a * a * b * b / (a + b) * L   # physics.md 2
    YC11 = 16 * np.pi / 5 * a ** 3 * b / (a + b) * L
    T2_correct = -YC21                           # physics.md 3, omega1 = y
    T1_correct = -YC11
    assert T2_correct == pytest.approx(-4.916, abs=1e-3)
    T1, T2 = _arr(c, "T1"), _arr(c, "T2")
    assert T2[1] == pytest.approx(7.7437, abs=1e-3)
    assert T1[1] == pytest.approx(-32.3236, abs=1e-3)
    assert T1_correct == pytest.approx(-19.663, abs=1e-3)
    assert np.linalg.norm(T2[[0, 2]]) == 0.0 and np.linalg.norm(T1[[0, 2]]) == 0.0
    # the forces are right at a = b: F1 = Y_B^11 w1 x n = +pi L z
    assert _arr(c, "F1") == pytest.approx([0, 0, np.pi * L], rel=1e-3)


def test_defect_fluid_spin_under_shear():
    """LAMMPS takes the fluid spin at the contact points as gamma_dot*Ly/2
    instead of gamma_dot/2 (Ly = box height).  For two spheres aligned with
    the flow (n = x) that translate and spin with it, the tangential contact
    velocity becomes (a+b) gamma_dot (Ly-2)/2 instead of -(a+b) gamma_dot/2:
    -(Ly-2) = -19.4 times the right value in the N500 benchmark box."""
    c = BYNAME["shear_affine_N500box_nx"]
    Ly = c["shear"]["Ly"]; g = c["shear"]["gamma_dot"]
    a, b = c["a"], c["b"]
    F1 = _arr(c, "F1")
    right = _ref_for_case(c, spin="true")[0]
    assert abs(right[1]) > 0 and abs(F1[0]) < 1e-12 * abs(F1[1])
    assert F1[1] / right[1] == pytest.approx(-(Ly - 2.0), rel=1e-10)
    _, ash, _ = lammps_poly_scalars(a, b, c["gap"], c["mu"], 1)
    assert F1[1] == pytest.approx(-ash * (a + b) * g * (Ly - 2.0) / 2.0, rel=1e-9)
    # n along the extension axis: the right tangential force is zero,
    # LAMMPS's is all spurious, of size a_sh (a+b) gamma_dot (Ly-1)/2.
    c = BYNAME["shear_affine_N500box_ndiag"]
    F1 = _arr(c, "F1")
    n = _arr(c, "x2") - _arr(c, "x1"); n /= np.linalg.norm(n)
    Ft = F1 - (F1 @ n) * n
    right = _ref_for_case(c, spin="true")[0]
    Ft_right = right - (right @ n) * n
    _, ash, _ = lammps_poly_scalars(a, b, c["gap"], c["mu"], 1)
    assert np.linalg.norm(Ft_right) < 1e-9 * np.linalg.norm(Ft)
    assert np.linalg.norm(Ft) == pytest.approx(ash * (a + b) * g * (Ly - 1.0) / 2.0, rel=1e-9)
