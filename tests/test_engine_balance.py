"""Force and torque balance at every step, checked by the engine's true residual
and, independently, by rebuilding every force from the public pair API; and
bit-identical runs for the same input (and any thread count)."""

import numpy as np
import pytest

import polylub
from polylub import _core


@pytest.fixture(scope="module")
def dense():
    s = polylub.Suspension.random(90, 0.5, seed=2)
    return polylub.Suspension(s.positions, 1.002 * s.radii, s.box)  # start with some contacts


def make(susp, **kw):
    args = dict(friction=0.5, dashpot=20.0, repulsion=2.0, debye_length=0.05, threads=1, tol=1e-10)
    args.update(kw)
    return polylub.Simulation(susp, **args)


@pytest.mark.parametrize("integrator", ["euler", "predictor_corrector"])
def test_balance_residual_below_tolerance_at_every_step(dense, integrator):
    sim = make(dense, integrator=integrator, tol=1e-10)
    sim.step_once(25)
    h = sim.stress_history()
    assert len(h) == 26
    assert h.residual.max() <= 1e-10
    assert h.contacts.min() > 0 and h.frictional.max() > 0
    assert sim.balance_residual() <= 1e-10


def test_forces_rebuilt_from_the_pair_api_balance(dense):
    sim = make(dense)
    sim.step_once(10)
    st, f, p = sim.state(), sim.forces(), sim.pairs()
    x, a, U, w = st["positions"], st["radii"], st["velocities"], st["omega"]
    rate, Ly, n = st["shear_rate"], st["box"][1], len(a)
    # Stokes drag against the local flow
    F_drag = -6 * np.pi * a[:, None] * (U - np.c_[rate * x[:, 1], np.zeros((n, 2))])
    T_drag = -8 * np.pi * (a ** 3)[:, None] * (w - np.array([0.0, 0.0, -0.5 * rate]))
    assert np.allclose(f["F_drag"], F_drag, rtol=1e-12, atol=1e-12 * np.abs(F_drag).max())
    # lubrication from the kernel, pair by pair, the image of j moving with U_j + ky rate Ly e_x
    on = p["xi_lubrication"] >= 0
    i, j, ky = p["i"][on].astype(int), p["j"][on].astype(int), p["ky"][on]
    U2 = U[j] + (ky * rate * Ly)[:, None] * np.array([1.0, 0.0, 0.0])
    r = polylub.pair_lubrication(x[i], x[i] + p["d"][on], a[i], a[j], U[i], U2, w[i], w[j], h_min=1e-3)
    F_lub, T_lub = np.zeros((n, 3)), np.zeros((n, 3))
    np.add.at(F_lub, i, r.F1)
    np.add.at(F_lub, j, r.F2)
    np.add.at(T_lub, i, r.T1)
    np.add.at(T_lub, j, r.T2)
    scale = np.abs(F_lub).max()
    assert np.allclose(f["F_lubrication"], F_lub, rtol=0, atol=1e-9 * scale)
    assert np.allclose(f["T_lubrication"], T_lub, rtol=0, atol=1e-9 * np.abs(T_lub).max())
    total_F = F_drag + F_lub + f["F_contact"] + f["F_repulsion"]
    total_T = T_drag + T_lub + f["T_contact"] + f["T_repulsion"]
    assert np.abs(total_F).max() <= 1e-8 * scale
    assert np.abs(total_T).max() <= 1e-8 * scale
    # Newton's third law for the pair terms
    for k in ("F_lubrication", "F_contact", "F_repulsion"):
        assert np.abs(f[k].sum(axis=0)).max() <= 1e-10 * (np.abs(f[k]).max() + 1e-300)


def test_same_input_gives_bit_identical_runs():
    s = polylub.Suspension.random(400, 0.5, seed=4)
    susp = polylub.Suspension(s.positions, 1.002 * s.radii, s.box)
    runs = []
    saved = _core._par_threshold()
    try:
        for threads, threshold in ((1, saved), (1, saved), (2, 0)):
            _core._set_par_threshold(threshold)  # 0: every loop and reduction runs parallel
            sim = make(susp, threads=threads, integrator="predictor_corrector")
            sim.step_once(2)
            runs.append((sim.state(), sim.stress_history()))
    finally:
        _core._set_par_threshold(saved)
    (s0, h0) = runs[0]
    for s, h in runs[1:]:
        for k in ("positions", "velocities", "omega", "angles"):
            assert np.array_equal(s[k], s0[k]), k
        assert np.array_equal(h.sigma, h0.sigma)
        assert np.array_equal(h.strain, h0.strain) and np.array_equal(h.dt, h0.dt)


def test_seed_perturbation_is_reproducible(dense):
    a = make(dense, seed=7, perturbation=0.5).suspension.positions
    b = make(dense, seed=7, perturbation=0.5).suspension.positions
    c = make(dense, seed=8, perturbation=0.5).suspension.positions
    assert np.array_equal(a, b) and not np.array_equal(a, c)
    assert np.array_equal(make(dense, seed=3).suspension.positions, make(dense, seed=4).suspension.positions)
