"""A single frictional contact inside the engine: two spheres pressed together
along the compressional axis of the shear, sticking while the Cundall-Strack
spring is below the Coulomb cap and sliding with |F_t| = mu_s F_n once it
reaches it; the contact opens when the pair has turned into the extensional
quadrant."""

import numpy as np
import pytest

import polylub

L = 30.0
A, B = 1.0, 1.4


def pair(lubrication, mu=0.2, scheme="explicit"):
    n = np.array([1.0, -1.0, 0.3])
    n /= np.linalg.norm(n)
    x1 = np.full(3, L / 2)
    x2 = x1 + (A + B - 0.004) * n  # overlap 0.004
    return polylub.Simulation(polylub.Suspension([x1, x2], [A, B], [L] * 3), friction=mu, kn=1e3, kt=5e2,
                              lubrication=lubrication, dt=1e-3, threads=1, contact_scheme=scheme, set_tol=1e-9,
                              tol=1e-10)


def walk(sim, mu, rel, torque_tol, normal):
    """Steps the pair until its contact opens; at every step checks the cap
    (|F_t| <= mu F_n, equality within `rel` while sliding), the torques of the
    tangential force with the lever arms a - delta/2, and normal(c, F1, n, Fn).
    Returns the sliding flags."""
    states = []
    for k in range(4000):
        c = sim.contacts()
        if len(c["i"]) == 0:
            return np.array(states)
        F1, n, Fn = c["F1"][0], c["n"][0], c["Fn"][0]
        Ft_vec = F1 - (F1 @ n) * n
        Ft = np.linalg.norm(Ft_vec)
        normal(c, F1, n, Fn)
        assert Ft <= mu * Fn * (1 + rel)  # never beyond the cap
        if c["sliding"][0]:
            assert Ft == pytest.approx(mu * Fn, rel=rel)  # sliding: at the cap
        states.append(bool(c["sliding"][0]))
        delta = -c["h"][0]
        assert np.allclose(c["T1"][0], np.cross((A - delta / 2) * n, Ft_vec), atol=torque_tol * (1 + Fn))
        assert np.allclose(c["T2"][0], np.cross(-(B - delta / 2) * n, -Ft_vec), atol=torque_tol * (1 + Fn))
        sim.step_once()
    pytest.fail("the contact never opened")


@pytest.mark.parametrize("lubrication", [False, True])
def test_sticks_then_slides_at_the_coulomb_cap(lubrication):
    mu = 0.2
    sim = pair(lubrication, mu)

    def hookean(c, F1, n, Fn):  # explicit springs: the normal load is kn * overlap
        assert Fn == pytest.approx(1e3 * -c["h"][0], rel=1e-12)

    states = walk(sim, mu, 1e-12, 1e-12, hookean)
    assert not states[0] and states.any()  # a fresh contact sticks first, then slides
    first_slide = int(np.argmax(states))
    assert not states[:first_slide].any()
    assert states.sum() > 0.5 * len(states)
    assert sim.balance_residual() < 1e-10


@pytest.mark.parametrize("lubrication", [False, True])
def test_implicit_contact_slides_at_mu_times_the_end_of_step_load(lubrication):
    """Implicit springs: the forces are those at the end of the step, the load
    kn (delta - dt v_n); a sticking contact stays inside the cone and a sliding
    one is on it, |F_t| = mu_s F_n, to the active-set tolerance (1e-9 here)."""
    mu = 0.2
    sim = pair(lubrication, mu, "implicit")

    def end_of_step(c, F1, n, Fn):  # no dashpot: the spring at the end of the step (0 when it opens within it)
        assert Fn >= 0 and (F1 @ n) == pytest.approx(-Fn, rel=1e-9, abs=1e-12)

    states = walk(sim, mu, 1e-6, 1e-10, end_of_step)
    assert not states[0] and states.any()
    assert sim.balance_residual() < 1e-10


def test_frictionless_contact_has_no_tangential_force():
    sim = pair(False, mu=0.0)
    for _ in range(200):
        c = sim.contacts()
        if len(c["i"]):
            F1, n = c["F1"][0], c["n"][0]
            assert np.linalg.norm(F1 - (F1 @ n) * n) <= 1e-14 * np.linalg.norm(F1)
            assert not c["sliding"][0] and not c["frictional"][0]
        sim.step_once()
