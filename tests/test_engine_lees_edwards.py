"""Lees-Edwards consistency: shifting a configuration across the sheared
boundary (with the sliding-image rule) changes nothing physical, and the
engine's pair forces across the boundary are the kernel's with the image
velocity U_j + ky gamma_dot Ly e_x (docs/engine_box_neighbors.md §1)."""

import numpy as np
import pytest

import polylub

STRAIN = 0.37  # the image row one period up slides by 0.37 Ly


def le_wrap(pos, box, strain):
    """Put positions into [0, L) with the sliding-image rule: crossing y = Ly moves x by -strain*Ly."""
    p = np.array(pos, dtype=float)
    k = np.floor(p[:, 1] / box[1])
    p[:, 1] -= k * box[1]
    p[:, 0] -= k * strain * box[1]
    p[:, 0] %= box[0]
    p[:, 2] %= box[2]
    return p


@pytest.fixture(scope="module")
def config():
    s = polylub.Suspension.random(80, 0.45, seed=3)
    return polylub.Suspension(s.positions, 1.003 * s.radii, s.box)  # some overlaps: contact forces


def solve(susp, shift, **kw):
    pos = le_wrap(susp.positions + np.asarray(shift), susp.box, STRAIN)
    sim = polylub.Simulation(polylub.Suspension(pos, susp.radii, susp.box), strain=STRAIN, friction=0.5, kn=1e4, contact_scheme="explicit",
                             repulsion=5.0, threads=1, tol=1e-10, **kw)
    return sim, sim.compute_stress(), sim.state(), sim.forces()


@pytest.mark.parametrize("shift", [(0.0, 0.5, 0.0), (1.3, -2.9, 0.7), (0.0, 4.1, 0.0)])
def test_shift_across_the_boundary_changes_nothing(config, shift):
    sim0, s0, st0, f0 = solve(config, (0.0, 0.0, 0.0))
    sim1, s1, st1, f1 = solve(config, shift)
    assert sim1.pairs()["ky"].any()  # some pairs interact across the sheared boundary
    assert len(sim0.contacts()["i"]) > 5
    scale = np.abs(s0.sigma).max()
    assert np.allclose(s1.sigma, s0.sigma, rtol=0, atol=1e-9 * scale)
    for k in s0.contributions:
        assert np.allclose(s1.contributions[k], s0.contributions[k], rtol=0, atol=1e-9 * scale), k
    # the fluctuation velocities (lab velocity minus the local flow) are the same sphere by sphere
    vs = np.abs(st0["velocity_fluctuations"]).max()
    assert np.allclose(st1["velocity_fluctuations"], st0["velocity_fluctuations"], rtol=0, atol=1e-8 * vs)
    assert np.allclose(st1["omega_fluctuations"], st0["omega_fluctuations"], rtol=0, atol=1e-8 * vs)
    # lab velocities differ by the uniform flow shift gamma_dot * dy e_x ... modulo the images crossed
    for name in ("F_lubrication", "F_contact", "F_repulsion", "T_lubrication", "T_contact"):
        fs = np.abs(f0[name]).max() + 1e-300
        assert np.allclose(f1[name], f0[name], rtol=0, atol=1e-8 * fs), name


def test_image_pairs_use_the_sliding_image_velocity(config):
    sim, _, st, _ = solve(config, (0.0, 0.0, 0.0))
    p = sim.pairs()
    i, j, ky = p["i"].astype(int), p["j"].astype(int), p["ky"]
    assert np.any(ky != 0)
    rng = np.random.default_rng(1)
    n = len(config.radii)
    U = rng.normal(size=(n, 3))
    w = rng.normal(size=(n, 3))
    rate = 1.0
    F, T = sim.lubrication_forces(U, w, rate)
    x, a, Ly = st["positions"], st["radii"], config.box[1]
    on = p["xi_lubrication"] >= 0
    U2 = U[j] + (ky * rate * Ly)[:, None] * np.array([1.0, 0.0, 0.0])
    ref = polylub.pair_lubrication(x[i[on]], x[i[on]] + p["d"][on], a[i[on]], a[j[on]], U[i[on]], U2[on], w[i[on]],
                                   w[j[on]], h_min=1e-3)
    Fr = np.zeros((n, 3))
    Tr = np.zeros((n, 3))
    np.add.at(Fr, i[on], ref.F1)
    np.add.at(Fr, j[on], ref.F2)
    np.add.at(Tr, i[on], ref.T1)
    np.add.at(Tr, j[on], ref.T2)
    assert np.allclose(F, Fr, rtol=0, atol=1e-9 * np.abs(Fr).max())
    assert np.allclose(T, Tr, rtol=0, atol=1e-9 * np.abs(Tr).max())
