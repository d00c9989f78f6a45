"""Implicit contact springs (docs/contact.md §5) against the explicit reference,
where both are resolved (kn = 300, fixed steps): the two schemes differ by
O(dt), so their difference halves with the step, and the stress histories
agree to 2e-4; and the overlap-target control (§6) brings the largest overlap
to its target and reports the stiffness it used."""

import numpy as np
import pytest

import polylub


@pytest.fixture(scope="module")
def susp():
    s = polylub.Suspension.random(60, 0.45, seed=4)
    return polylub.Suspension(s.positions, 1.003 * s.radii, s.box)  # contacts from the start


def histories(susp, dt):
    out = {}
    for scheme in ("explicit", "implicit"):
        sim = polylub.Simulation(susp, friction=0.5, kn=300.0, kt=150.0, dt=dt, threads=1, contact_scheme=scheme,
                                 set_tol=1e-8)
        sim.run_to(0.08)
        h = sim.stress_history()
        assert h.contacts.min() > 0 and h.frictional.max() > 0
        out[scheme] = h
    return out["explicit"], out["implicit"]


def test_implicit_converges_to_explicit_at_low_stiffness(susp):
    diffs = []
    for dt in (4e-4, 2e-4):
        e, i = histories(susp, dt)
        assert np.array_equal(e.strain, i.strain)
        assert np.max(np.abs(e.eta_r - i.eta_r)) < 4e-4 * np.mean(np.abs(e.eta_r))
        c_e, c_i = e.eta_r_parts["contact"], i.eta_r_parts["contact"]
        diffs.append(np.max(np.abs(c_e - c_i)) / np.max(np.abs(c_e)))
    assert diffs[0] / diffs[1] == pytest.approx(2.0, rel=0.1)  # first order in dt
    assert diffs[1] < 0.06


def test_overlap_target_sets_the_stiffness():
    s = polylub.Suspension.random(100, 0.5, seed=1)
    sim = polylub.Simulation(s, friction=1.0, overlap=0.01, threads=1)
    sim.run(1.0)
    h = sim.stress_history()
    late = h.strain > 0.5
    assert h.kn[0] != h.kn[-1]  # the control acted
    assert np.all(h.kt == pytest.approx(0.5 * h.kn, rel=1e-12))
    assert 0.4 * 0.01 < np.median(h.overlap_max[late]) < 2.5 * 0.01
    assert np.all(h.overlap_p99 <= h.overlap_max)
    with pytest.raises(ValueError, match="overlap: give either kn"):
        polylub.Simulation(s, kn=1e4, overlap=0.01)
    for bad in (0.0, 0.5, -1.0):
        with pytest.raises(ValueError, match="overlap"):
            polylub.Simulation(s, overlap=bad)
    with pytest.raises(ValueError, match="tangential_dashpot"):
        polylub.Simulation(s, tangential_dashpot=-1.0)


def test_overlap_target_starts_from_the_load_of_a_hundred_stokes_forces():
    """The starting kn (src/engine/stiffness.hpp, initial_kn): the load F of 100 Stokes forces 6 pi mu a^2
    gamma_dot on the smallest sphere (stress control: 10 of 6 pi a^2 sigma) at the target overlap, kn =
    F/(overlap a_min), kt = kt_ratio kn; written out here from the docstring's formula."""
    s = polylub.Suspension.random(40, 0.3, seed=2)
    s = polylub.Suspension(s.positions, 0.7 * s.radii, s.box)  # a_min = 0.7
    a = 0.7
    cases = [(dict(shear_rate=-0.5, viscosity=2.0), 100 * 6 * np.pi * 2.0 * a**2 * 0.5),
             (dict(control="stress", stress=3.0, critical_load=0.1), 10 * 6 * np.pi * a**2 * 3.0)]
    for kw, force in cases:
        sim = polylub.Simulation(s, friction=1.0, overlap=0.02, kt_ratio=0.25, threads=1, **kw)
        _, kn, kt = sim.checkpoint()["run_state"][:3]
        assert kn == pytest.approx(force / (0.02 * a), rel=1e-14)
        assert kt == pytest.approx(0.25 * kn, rel=1e-14)


def test_stiff_contacts_keep_their_set_converged_and_their_step():
    """At kn = 1e8 a set that does not hold within half of max_passes halves
    the step (the solve is repeated at it): almost every step ends with a
    converged set, and no step collapses (a set frozen towards sliding once
    drove slips of 1e3 and steps of 1e-9)."""
    s = polylub.Suspension.random(120, 0.54, size_ratio=1.4, large_fraction=0.5, seed=2)
    sim = polylub.Simulation(s, friction=1.0, kn=1e8, threads=1)
    sim.run(0.15)
    h = sim.stress_history()
    body = np.asarray(h.dt)[1:-1]  # not the first, nor the step that lands on the strain
    assert np.mean(np.asarray(h.passes) >= 12) < 0.01
    assert body.min() > 0.02 * np.median(body)
    assert np.asarray(h.frictional).max() > 0
