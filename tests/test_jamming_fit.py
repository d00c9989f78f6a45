"""validation/jamming.py: the isostatic extrapolation and run_validation's jamming diagnostics, on synthetic data
whose answer is known (the divergence fits themselves: test_flowcurve.py)."""

import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "validation"))

import jamming as jm  # noqa: E402

PHI = np.array([0.50, 0.52, 0.54, 0.56, 0.58, 0.60, 0.62])


def test_isostatic_crossing_linear():
    z = 2.0 + 40.0 * (PHI - 0.50)  # reaches 6 at phi = 0.60
    r = jm.isostatic_crossing(PHI, z)
    assert r["phi_iso"] == pytest.approx(0.60, abs=1e-12)
    assert r["slope"] == pytest.approx(40.0)
    assert r["points"] == pytest.approx([0.58, 0.60, 0.62])
    assert jm.isostatic_crossing(PHI, 7.0 - 10 * PHI) is None  # Z falling: no crossing


def test_collect_diagnostics_on_synthetic_branches():
    """run_validation's jamming diagnostics and its markdown, on branches whose phi_J is known."""
    import run_validation as rv

    phis = [0.40, 0.45, 0.50, 0.52, 0.54, 0.56, 0.58, 0.60, 0.62, 0.63, 0.64]

    def row(phi, phi_j, mu):
        eta = 1.0 * (1 - phi / phi_j) ** -2
        return dict(phi=phi, friction=mu, kn=1e7, eta_r=eta, eta_r_err=0.02 * eta, N1=-1.0, N1_err=0.1, N2=-2.0,
                    N2_err=0.1, pressure=3.0, pressure_err=0.1, n_particles=500, strain=4.0, seeds=2,
                    contact_number=2.0 + 40.0 * (phi - 0.50), contact_fraction=1.0, sliding_fraction=0.0)

    frictionless = [row(p, 0.66, 0.0) for p in phis]
    frictional = [row(p, 0.60, 1.0) for p in phis if p < 0.60]
    jam = rv.jamming_diagnostics(frictionless, frictional)
    assert jam["free_beta"]["beta"] == pytest.approx(2.0, abs=0.05)
    assert jam["free_beta"]["phi_J"] == pytest.approx(0.66, abs=2e-3)
    for w in jam["windows"]:  # every window recovers the exact phi_J
        assert w["phi_J"] == pytest.approx(0.66, abs=1e-3)
    assert jam["isostatic"]["phi_iso"] == pytest.approx(0.60, abs=1e-9)
    assert [r["z"] for r in jam["z_frictional"]] == pytest.approx([r["contact_number"] for r in frictional])
    fit = rv._fit(frictionless, rv.FRICTIONLESS_FIT[1], rv.FRICTIONLESS_FIT[0])
    assert fit["phi_range"] == pytest.approx(list(rv.FRICTIONLESS_FIT))
    md = rv.results_markdown(frictionless + frictional, {"fits": {"0": fit}, "jamming": jam})
    assert "free exponent" in md and "isostatic Z = 6 at φ = 0.600" in md
    assert "| 0.58–0.63 | 0.6600" in md
