"""Stress control: the system is linear in the shear rate, so at a given
configuration the stress-controlled solve reproduces the rate-controlled one
whose shear stress it is given, and a stress-controlled run holds sigma_xy at
the target at every step."""

import numpy as np
import pytest

import polylub

# The inversion is exact for a fixed stiffness and explicit springs; an implicit
# step depends on its dt and on the active set tolerance as well.
EXPLICIT = dict(kn=1e4, contact_scheme="explicit", tol=1e-10)  # the comparisons are at 1e-8


@pytest.fixture(scope="module")
def susp():
    s = polylub.Suspension.random(80, 0.5, seed=6)
    return polylub.Suspension(s.positions, 1.002 * s.radii, s.box)


def test_stress_control_inverts_rate_control(susp):
    for rate in (1.0, 2.5):
        r = polylub.Simulation(susp, shear_rate=rate, friction=0.4, repulsion=3.0, threads=1, **EXPLICIT)
        sr = r.compute_stress()
        target = sr.sigma_dimensional[0, 1]
        s = polylub.Simulation(susp, control="stress", stress=target, friction=0.4, repulsion=3.0, threads=1, **EXPLICIT)
        ss = s.compute_stress()
        assert s.shear_rate == pytest.approx(rate, rel=1e-8)
        assert np.allclose(ss.sigma_dimensional, sr.sigma_dimensional, rtol=0,
                           atol=1e-8 * np.abs(sr.sigma_dimensional).max())
        vr, vs = r.state()["velocities"], s.state()["velocities"]
        assert np.allclose(vs, vr, rtol=0, atol=1e-8 * np.abs(vr).max())


def test_stress_controlled_run_holds_the_target(susp):
    target = 40.0
    sim = polylub.Simulation(susp, control="stress", stress=target, friction=0.4, repulsion=3.0, threads=1, **EXPLICIT)
    sim.step_once(20)
    h = sim.stress_history()
    sxy = h.sigma[:, 0, 1] * h.shear_rate  # back to dimensional (viscosity 1)
    assert np.allclose(sxy, target, rtol=1e-8)
    assert np.all(h.shear_rate > 0)
    assert sim.strain == pytest.approx(np.sum(h.dt[1:] * h.shear_rate[:-1]), rel=1e-10)  # Euler: strain = sum rate dt
    r = sim.rheology(skip_strain=0.0)
    assert r.eta_r == pytest.approx(target / r.shear_rate, rel=1e-12)
