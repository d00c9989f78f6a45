"""Pair-level validation (docs/validation_pair.md, validation/pair_validation.py).

Independent references: Townsend (2023) / Wilson (2013) mid-field data (Lamb's
solution, github.com/Pecnut/stokesian-dynamics), the exact bispherical
solutions of Stimson & Jeffery (1926) / Maude (1961) for X_A at lambda = 1 and of
Jeffery (1915) for X_C, and an axial rotlet-image sum.  The published data and
formulas are transcribed in validation/pair_validation.py; nothing here is
compared with polylub itself except where a physical law (momentum balance)
is the reference.
"""
import math
import os
import sys

import numpy as np
import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "validation"))
import pair_validation as pv  # noqa: E402

TOWNS = pv.townsend_table()


def rel(x, y):
    return abs(x - y) / abs(y)


# ------------------------------------------------ the references agree with each other
@pytest.mark.parametrize("i", range(6))
def test_stimson_jeffery_maude_reproduce_townsend_data(i):
    xs, y11 = TOWNS[1.0]["XA11"]
    _, y12 = TOWNS[1.0]["XA12"]
    x11, x12 = pv.exact_XA_equal(xs[i])
    tol = 1e-5 if xs[i] < 0.03 else 2e-6      # Wilson's method degrades towards s' = 2.014
    assert rel(x11, y11[i]) < tol and rel(x12, y12[i]) < tol


@pytest.mark.parametrize("lam", [0.1, 1.0, 10.0])
def test_jeffery_1915_reproduces_townsend_data(lam):
    xs, y11 = TOWNS[lam]["XC11"]
    _, y12 = TOWNS[lam]["XC12"]
    for x, a, b in zip(xs, y11, y12):
        c11, c12 = pv.exact_XC(lam, x)
        assert rel(c11, a) < 1e-6 and rel(c12, b) < 1e-5


@pytest.mark.parametrize("lam", [0.25, 1.0, 4.0])
@pytest.mark.parametrize("xi", [1e-3, 1e-1])
def test_jeffery_1915_equals_rotlet_images(lam, xi):
    assert pv.exact_XC(lam, xi) == pytest.approx(pv.rotlet_images_XC(lam, xi), rel=1e-12, abs=1e-14)


# ------------------------------------------- full order -> exact as xi -> 0
def full(lam, xi, name):
    return float(pv.scalars(lam, xi, "full")[name])


@pytest.mark.parametrize("name", ["XA11", "XA12"])
def test_full_order_XA_converges_to_exact(name):
    k = 0 if name == "XA11" else 1
    err = [rel(full(1.0, x, name), pv.exact_XA_equal(x)[k]) for x in (1e-1, 1e-2, 1e-3)]
    assert err[0] > err[1] > err[2]
    assert err[2] < 2e-6 and err[1] < 1e-4
    # the neglected O(xi) term is O(xi^2) relative to the 1/xi singularity
    assert err[1] / err[2] > 30


@pytest.mark.parametrize("lam", [0.25, 0.5, 1.0, 2.0, 4.0])
@pytest.mark.parametrize("k,name", [(0, "XC11"), (1, "XC12")])
def test_full_order_XC_converges_to_exact(lam, k, name):
    err = [rel(full(lam, x, name), pv.exact_XC(lam, x)[k]) for x in (1e-1, 1e-2, 1e-3)]
    assert err[0] > err[1] > err[2], err
    assert err[2] < 2e-3
    assert err[1] / err[2] > 5          # O(xi) error (X_C has no singular term)


def test_near_field_needs_xi_small_against_the_size_ratio():
    """For lambda = 10 the expansion parameter is effectively xi*lambda (gap over
    the small radius): X_C^11 is off by > 5 % at xi = 0.025 but < 1 % at 1e-3."""
    e = lambda x: rel(full(10.0, x, "XC11"), pv.exact_XC(10.0, x)[0])
    assert e(0.025) > 0.05 and e(1e-3) < 0.01


# ------------------------------------ full order vs the Townsend/Wilson data, lambda = 1
@pytest.mark.parametrize("name", pv.NAMES)
def test_full_order_vs_townsend_lambda1(name):
    xs, ys = TOWNS[1.0][name]
    f = pv.scalars(1.0, xs, "full")[name]
    e = np.abs(f - ys) / np.abs(ys)
    i025, i1 = 0, int(np.argmin(abs(xs - 0.1)))
    if name == "YH11":       # exact value crosses zero near s' = 2.15
        assert abs(f[i025] - ys[i025]) < 2e-3
        return
    assert e[i025] < 0.02, (name, e[i025])
    assert e[i025] < e[i1], (name, e)


@pytest.mark.parametrize("name", ["YA12", "YB11", "YB12", "YC11", "YC12", "YG11", "YG12", "YM12"])
def test_O1_constants_matter_for_transverse_functions(name):
    """At xi = 0.025, lambda = 1, the log order (+ isolated-sphere value) is several
    times further from the exact value than the full order (physics.md section 4)."""
    xs, ys = TOWNS[1.0][name]
    e_full = rel(float(pv.scalars(1.0, xs[0], "full")[name]), ys[0])
    e_log = rel(float(pv.scalars(1.0, xs[0], "log")[name]), ys[0])
    assert e_log > 3 * e_full and e_log > 0.01


# --------------------------------------------------------- LAMMPS lubricate/poly
@pytest.mark.parametrize("xi", [1e-2, 1e-3])
def test_lammps_poly_momentum_defect(xi):
    betas = np.array([0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 10.0])
    d = pv.lammps_errors(betas, xi, "squeeze")["defect"]
    assert d[3] < 1e-14                          # equal spheres: F1 = -F2
    assert np.all(np.delete(d, 3) > 5e-3)        # Newton's third law broken otherwise
    assert np.all(np.diff(d[:4]) < 0) and np.all(np.diff(d[3:]) > 0)   # grows with |ln beta|
    # the correct form conserves momentum exactly
    import polylub
    p = polylub.pair_lubrication([0, 0, 0], [0, 0, 3 + xi * 1.5], 1.0, 2.0, [0, 0, 1.0], [0, 0, 0],
                                 [0, 0, 0], [0, 0, 0], form="full", order="log")
    assert np.linalg.norm(np.asarray(p.F1) + np.asarray(p.F2)) <= 1e-14 * np.linalg.norm(p.F1)


def test_lammps_poly_squeeze_equal_spheres_matches_exact():
    """beta = 1: lubricate/poly's squeeze force is the exact lubrication force
    (Stimson-Jeffery/Maude, minus the one-body drag) up to the missing O(1)
    constant, i.e. to O(xi) relative accuracy."""
    import polylub
    for xi in (1e-3, 1e-2):
        p = polylub.pair_lubrication([0, 0, 0], [0, 0, 2 + xi], 1.0, 1.0, [0, 0, 1.0], [0, 0, 0],
                                     [0, 0, 0], [0, 0, 0], form="lammps_poly", order="log")
        x11, _ = pv.exact_XA_equal(xi)
        assert rel(-p.F1[2] / (6 * math.pi), x11 - 1) < 0.05 * xi


def test_lammps_poly_squeeze_unequal_spheres_is_off_against_exact():
    """lambda = 0.1 and 10 at xi = 0.025: against the Townsend/Wilson X_A^11 (minus
    the one-body drag), lubricate/poly's force on sphere 1 is much further off
    than the full order of polylub."""
    import polylub
    for lam in (0.1, 10.0):
        xs, ys = TOWNS[lam]["XA11"]
        x = xs[0]
        p = polylub.pair_lubrication([0, 0, 0], [0, 0, (1 + lam) * (1 + x / 2)], 1.0, lam,
                                     [0, 0, 1.0], [0, 0, 0], [0, 0, 0], [0, 0, 0],
                                     form="lammps_poly", order="log")
        e_lp = rel(-p.F1[2] / (6 * math.pi), ys[0] - 1)
        e_full = rel(full(lam, x, "XA11"), ys[0])
        assert e_lp > 0.05 and e_lp > 20 * e_full, (lam, e_lp, e_full)


def test_lammps_poly_torque_on_sphere2_has_wrong_direction():
    """Sphere 1 spinning next to an equal sphere: the exact Y_C^12 > 0 (Townsend
    data) means the fluid turns sphere 2 the opposite way (T2 . w1 < 0, like a
    gear); lubricate/poly gives T2 parallel to w1."""
    xs, ys = TOWNS[1.0]["YC12"]
    assert np.all(ys > 0)
    for xi in (1e-2, 1e-3):
        e = pv.lammps_errors(np.array([1.0]), xi, "rotation 1")
        assert e["sT2"][0] < -1.0          # opposite direction and larger
        assert e["eT1"][0] > 0.5


@pytest.mark.parametrize("mode", ["shear", "rotation 1", "rotation 2"])
def test_lammps_poly_errors_large_for_unequal_spheres(mode):
    e = pv.lammps_errors(np.array([0.25, 4.0]), 1e-3, mode)
    assert np.nanmax(np.vstack([e["eF1"], e["eF2"], e["eT1"], e["eT2"]])) > 0.1
