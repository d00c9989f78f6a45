"""Two unequal spheres in simple shear: the engine against an independent SciPy
integration (solve_ivp, DOP853) of the same physics, built only from the public
pair API (polylub.pair_lubrication probed for its resistance matrix) and the
Stokes drag.  Trajectory (separation, y-position) and relative rotation; Euler is
first order and the predictor-corrector second order in dt."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import polylub

L = 30.0
A, B = 1.0, 1.4
H_MIN, H_MAX = 1e-3, 0.9
X1 = np.array([L / 2 + 1.3, L / 2 - 0.45, L / 2 - 0.1])
X2 = X1 + np.array([-2.6, 0.9, 0.2])  # behind and above: sphere 2 overtakes sphere 1
E = [[0, 0.5, 0], [0.5, 0, 0], [0, 0, 0]]
OMEGA = np.array([0.0, 0.0, -0.5])
T_END = 4.0
TIMES = np.linspace(0.0, T_END, 21)


def pair_matrix(x1, x2):
    """(R, f0) with (F1, T1, F2, T2) = -R (U1, w1, U2, w2) + f0, by probing the kernel."""
    xi = 2 * (np.linalg.norm(x2 - x1) - A - B) / (A + B)
    if xi >= H_MAX:
        return np.zeros((12, 12)), np.zeros(12)
    V = np.vstack([np.zeros(12), np.eye(12)])
    p = polylub.pair_lubrication(np.tile(x1, (13, 1)), np.tile(x2, (13, 1)), A, B, V[:, 0:3], V[:, 6:9],
                                 V[:, 3:6], V[:, 9:12], E=E, Omega=OMEGA, h_min=H_MIN)
    out = np.hstack([p.F1, p.T1, p.F2, p.T2])
    return out[0][:, None] - out[1:].T, out[0]


def rhs(t, y):
    x1, x2 = y[0:3], y[3:6]
    R, f0 = pair_matrix(x1, x2)
    D = np.diag([6 * np.pi * A] * 3 + [8 * np.pi * A ** 3] * 3 + [6 * np.pi * B] * 3 + [8 * np.pi * B ** 3] * 3)
    v_inf = np.concatenate([[x1[1], 0, 0], OMEGA, [x2[1], 0, 0], OMEGA])  # v = gamma_dot y e_x, gamma_dot = 1
    V = np.linalg.solve(D + R, D @ v_inf + f0)  # drag + lubrication + 0 = 0
    return np.concatenate([V[0:3], V[6:9], V[3:6], V[9:12]])


@pytest.fixture(scope="module")
def reference():
    sol = solve_ivp(rhs, (0.0, T_END), np.concatenate([X1, X2, np.zeros(6)]), method="DOP853", rtol=1e-11,
                    atol=1e-12, dense_output=True)
    assert sol.success
    Y = sol.sol(TIMES)
    d = Y[3:6] - Y[0:3]
    xi = 2 * (np.linalg.norm(d, axis=0) - A - B) / (A + B)
    assert xi.min() < 0.02 and xi.max() < H_MAX  # a close encounter, always inside the cut-off
    return Y


def engine_errors(Y, integrator, dt):
    sim = polylub.Simulation(polylub.Suspension([X1, X2], [A, B], [L, L, L]), h_min=H_MIN, h_max=H_MAX,
                             integrator=integrator, dt=dt, threads=1, tol=1e-10)
    err = np.zeros(3)
    for k, t in enumerate(TIMES):
        if k:
            sim.step_once(int(round((TIMES[k] - TIMES[k - 1]) / dt)))
        assert sim.time == pytest.approx(t, abs=1e-9)
        st = sim.state()
        p = st["positions"]
        d = p[1] - p[0]
        d -= L * np.round(d / L)
        rot = st["angles"][0] - st["angles"][1]  # relative rotation (integrated omega1 - omega2)
        err = np.maximum(err, [np.abs(d - (Y[3:6, k] - Y[0:3, k])).max(),
                               np.abs(rot - (Y[6:9, k] - Y[9:12, k])).max(), abs(p[0, 1] - Y[1, k])])
    return err


def test_predictor_corrector_matches_ode_to_second_order(reference):
    e1 = engine_errors(reference, "predictor_corrector", 4e-3)
    e2 = engine_errors(reference, "predictor_corrector", 2e-3)
    assert e2[0] < 2e-6 and e2[1] < 1e-7 and e2[2] < 1e-6, e2
    ratio = e1 / e2
    assert np.all(ratio > 3.3) and np.all(ratio < 4.8), ratio  # O(dt^2)


def test_euler_matches_ode_to_first_order(reference):
    e1 = engine_errors(reference, "euler", 4e-3)
    e2 = engine_errors(reference, "euler", 2e-3)
    assert e2[0] < 1e-2 and e2[1] < 2e-4, e2
    ratio = e1 / e2
    assert np.all(ratio > 1.8) and np.all(ratio < 2.2), ratio  # O(dt)
