"""Bad parameters raise ValueError naming them."""

import numpy as np
import pytest

import polylub


@pytest.fixture(scope="module")
def susp():
    return polylub.Suspension.random(40, 0.3, seed=0)


def test_suspension_arguments():
    with pytest.raises(ValueError, match="phi"):
        polylub.Suspension.random(60, 0.8)  # cannot be reached
    with pytest.raises(ValueError, match="phi"):
        polylub.Suspension.random(60, 1.2)
    with pytest.raises(ValueError, match="phi"):
        polylub.Suspension.random(60, 0.0)
    with pytest.raises(ValueError, match="n"):
        polylub.Suspension.random(0, 0.3)
    with pytest.raises(ValueError, match="size_ratio"):
        polylub.Suspension.random(50, 0.3, size_ratio=0.5)
    with pytest.raises(ValueError, match="large_fraction"):
        polylub.Suspension.random(50, 0.3, large_fraction=1.5)
    with pytest.raises(ValueError, match="radii"):
        polylub.Suspension([[0, 0, 0], [3, 0, 0]], [1.0, -1.0], [20, 20, 20])
    with pytest.raises(ValueError, match="radii"):
        polylub.Suspension([[0, 0, 0], [3, 0, 0]], [1.0], [20, 20, 20])
    with pytest.raises(ValueError, match="positions"):
        polylub.Suspension([[0, 0, np.nan]], [1.0], [20, 20, 20])
    with pytest.raises(ValueError, match="box"):
        polylub.Suspension([[0, 0, 0]], [1.0], [20, -1, 20])
    with pytest.raises(ValueError, match="radii"):
        polylub.Suspension.from_radii([1.0, 0.0, 1.0], 0.3)
    with pytest.raises(ValueError, match="sigma"):
        polylub.Suspension.lognormal(50, 0.3, sigma=-0.1)


@pytest.mark.parametrize("kw,name", [
    (dict(h_min=0.0), "h_min"), (dict(h_min=-1e-3), "h_min"), (dict(h_min=0.6, h_max=0.5), "h_min"),
    (dict(h_min=0.5, h_max=0.5), "h_min"), (dict(h_max=2.0), "h_max"),
    (dict(kn=-1.0), "kn"), (dict(kn=0.0), "kn"), (dict(kt=-5.0), "kt"), (dict(friction=-0.1), "friction"),
    (dict(friction=0.5, kt=0.0), "kt"), (dict(dashpot=-1.0), "dashpot"), (dict(rolling=-1.0), "rolling"),
    (dict(critical_load=-1.0), "critical_load"), (dict(repulsion=-1.0), "repulsion"),
    (dict(debye_length=0.0), "debye_length"),
    (dict(form="stokesian"), "form"), (dict(order="second"), "order"), (dict(regularization="clip"), "regularization"),
    (dict(control="strain"), "control"), (dict(integrator="rk4"), "integrator"),
    (dict(lubrication_in_contact="maybe"), "lubrication_in_contact"),
    (dict(control="stress"), "stress"), (dict(control="stress", stress=0.0), "stress"),
    (dict(shear_rate=0.0), "shear_rate"), (dict(shear_rate=np.inf), "shear_rate"),
    (dict(form="lammps_poly", order="full"), "order"), (dict(tol=0.0), "tol"), (dict(tol=2.0), "tol"),
    (dict(dt=-1.0), "dt"), (dict(threads=-1), "threads"), (dict(seed=-1), "seed"),
    (dict(max_displacement=0.0), "max_displacement"), (dict(viscosity=0.0), "viscosity"),
    (dict(einstein="yes"), "einstein"),
])
def test_simulation_arguments(susp, kw, name):
    with pytest.raises(ValueError, match=name):
        polylub.Simulation(susp, **kw)


def test_engine_side_checks(susp):
    with pytest.raises(ValueError, match="suspension"):
        polylub.Simulation(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="form"):
        polylub.Simulation(susp, form="ball_melrose")  # unequal radii
    small = polylub.Suspension([[1, 1, 1], [3.5, 1, 1]], [1.0, 1.0], [4.5, 4.5, 4.5])
    with pytest.raises(ValueError, match="box"):
        polylub.Simulation(small)
    sim = polylub.Simulation(susp, threads=1)
    with pytest.raises(ValueError, match="strain"):
        sim.run(strain=-1.0)
    with pytest.raises(ValueError, match="skip_strain"):
        sim.rheology(skip_strain=1.0)  # nothing after the skip
    with pytest.raises(ValueError, match="callback"):
        sim.run(0.01, callback=3)


def test_auto_threads_follow_the_problem_size():
    """threads = 0: one thread per 2,000 spheres, up to all cores (src/engine/parallel.hpp, resolve_threads);
    a given count is kept."""
    small = polylub.Suspension.random(200, 0.3, seed=0)
    assert polylub.Simulation(small).threads == 1
    assert polylub.Simulation(small, threads=3).threads == 3
    big = polylub.Simulation(polylub.Suspension.random(4000, 0.3, seed=0))
    assert 1 <= big.threads <= 2


def _morton_key(x, box):
    """The Morton key of docs/packing.md written bit by bit: 1024 cells per axis, bits interleaved x y z."""
    k = 0
    for d in range(3):
        f = x[d] / box[d]
        cell = min(1023, int((f - np.floor(f)) * 1024.0))
        for b in range(10):
            k |= ((cell >> b) & 1) << (3 * b + d)
    return k


def test_drawn_packings_are_numbered_in_morton_order_and_given_radii_keep_theirs():
    radii = polylub._core.bidisperse_radii(120, 1.4, 0.5)
    given = polylub.Suspension.from_radii(radii, 0.4, seed=5)
    np.testing.assert_array_equal(given.radii, radii)  # sphere k has radii[k]: small first, then large
    drawn = polylub.Suspension.random(120, 0.4, seed=5)
    keys = [_morton_key(x, drawn.box) for x in drawn.positions]
    assert keys == sorted(keys)
    # the same packing as from_radii with that seed, renumbered: each sphere of one is a sphere of the other
    order = sorted(range(120), key=lambda i: (_morton_key(given.positions[i], given.box), i))
    np.testing.assert_array_equal(drawn.positions, given.positions[order])
    np.testing.assert_array_equal(drawn.radii, given.radii[order])
    np.testing.assert_array_equal(drawn.box, given.box)
    logn = polylub.Suspension.lognormal(120, 0.4, sigma=0.2, seed=3)
    keys = [_morton_key(x, logn.box) for x in logn.positions]
    assert keys == sorted(keys)
