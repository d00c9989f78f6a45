"""The default solver tolerance meets its error budget: over a stretch of strain
short enough that the trajectories stay together, a run at the default
tolerance reproduces eta_r, N1 and N2 of a run at 1e-10 within 1e-4 of eta_r
(the budget, measured configuration by configuration at N = 200 and 500:
docs/engine.md §5, validation/tolerance_budget.py)."""

import numpy as np
import pytest

import polylub
from polylub.simulation import DEFAULT_TOL


@pytest.mark.parametrize("phi,mu", [(0.52, 1.0), (0.60, 0.0)])
def test_default_tolerance_reproduces_the_tight_solve(phi, mu):
    susp = polylub.Suspension.random(60, phi, size_ratio=1.4, large_fraction=0.5, seed=3)
    runs = {}
    for tol in (1e-10, DEFAULT_TOL):
        sim = polylub.Simulation(susp, friction=mu, threads=1, tol=tol)
        sim.run(0.01)
        h = sim.stress_history()
        runs[tol] = (np.asarray(h.strain), np.stack([h.eta_r, h.N1, h.N2]), np.asarray(h.iterations))
    s0, e0, it0 = runs[1e-10]
    s1, e1, it1 = runs[DEFAULT_TOL]
    assert len(s0) > 20
    assert np.all(np.isfinite(e1))
    for k in range(3):  # eta_r, N1, N2, each relative to eta_r
        d = np.abs(np.interp(s0, s1, e1[k]) - e0[k]) / np.abs(e0[0])
        assert d.max() < 1e-4, k  # the budget
    assert it1.sum() < it0.sum()  # and it is what makes the default cheaper
