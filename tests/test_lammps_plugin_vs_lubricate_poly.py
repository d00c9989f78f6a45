"""Side by side with LAMMPS's pair_style lubricate/poly, in the same binary:
the defects of ../shared/spec/physics.md §6 that pair_style polylub fixes.
The numbers are those of the table in docs/lammps_plugin.md
(lammps/python/side_by_side.py prints it)."""

from __future__ import annotations

import os
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "lammps", "python"))

import polylub  # noqa: E402
import polylub_lammps as pl  # noqa: E402

pytestmark = pytest.mark.skipif(pl.import_lammps() is None,
                                reason="LAMMPS unavailable: " + pl.why_unavailable())

import side_by_side as sbs  # noqa: E402


def test_momentum_conserved():
    rows = sbs.momentum()
    want = {(0.01, "squeeze"): 0.0269, (0.01, "shear"): 0.0731, (0.2, "squeeze"): 0.2037, (0.2, "shear"): 0.2091}
    for r in rows:
        assert r["lubricate_poly"] == pytest.approx(want[(r["gap"], r["motion"])], abs=1e-4)
        assert r["polylub"] == 0.0          # F2 = -F1 exactly


def test_torques_of_equal_spheres():
    t = sbs.equal_sphere_torque()
    assert t["lubricate_poly"][1] == pytest.approx(7.744, abs=1e-3)      # wrong sign
    assert t["polylub_log"][1] == pytest.approx(-4.916, abs=1e-3)        # -Y_C^21 (log order)
    # log order: the same as the grand-resistance contraction at log order
    assert t["polylub_log"] == pytest.approx(t["grand_resistance_log"], rel=1e-12)
    # order full: the O(1) constants move the torques towards the full form
    assert t["polylub_full"] == pytest.approx(t["grand_resistance_full"], rel=2e-2)


def test_fluid_spin_under_fix_deform():
    rows = sbs.fluid_spin()
    ly = np.array([r["Ly"] for r in rows])
    lp = np.array([r["lubricate_poly"] for r in rows])
    pu = np.array([r["polylub"] for r in rows])
    ref = np.array([r["grand_resistance_log"] for r in rows])
    # lubricate/poly takes the fluid spin as gdot*Ly/2: its force grows like (Ly - 2)
    assert np.allclose(lp / (ly - 2.0), lp[0] / (ly[0] - 2.0), rtol=1e-9)
    assert np.all(np.sign(lp) != np.sign(ref))
    # polylub: independent of the box, and equal to the full contraction with
    # the true E and Omega = -gdot/2 e_z
    assert np.allclose(pu, pu[0], rtol=1e-12)
    assert np.allclose(pu, ref, rtol=1e-10)


def test_default_mixing():
    m = sbs.mixing()
    assert np.all(np.isnan(m["lubricate_poly_F1"]))
    # polylub's one pair_coeff * * covers the 1-2 pair: the overlapping pair floored at h_min, as the pair API
    # gives it for the same pair (the near-field pair alone, no Stokes drag)
    q = m["pair"]
    ref = polylub.pair_lubrication(*(np.array(q[k]) for k in ("x1", "x2")), q["a"], q["b"],
                                   *(np.array(q[k]) for k in ("U1", "U2", "w1", "w2")), h_min=q["h_min"],
                                   pair_only=True)
    np.testing.assert_allclose(m["polylub_F1"], ref.F1, rtol=1e-9)
    assert np.linalg.norm(ref.F1) > 10.0  # the floored near-contact resistance


def test_omp_threads(record_property):
    d = sbs.omp_threads(repeats=2)
    assert d["polylub/omp"] == 0.0
    # lubricate/poly/omp usually changes by 70-370 % between runs with 2
    # threads (a race, so not asserted: on a loaded machine the two threads
    # may happen to run one after the other)
    record_property("lubricate_poly_omp_change", d["lubricate/poly/omp"])
