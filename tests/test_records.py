"""The per-step record has one schema (src/engine/records.hpp): the engine's history, StressHistory and the
rheology.csv columns all derive from it, and the table round-trips every field."""

import io

import numpy as np
import pytest

import polylub
from polylub import table
from polylub.rheology import FIELDS, PARTS, StressHistory


@pytest.fixture(scope="module")
def history():
    s = polylub.Suspension.random(40, 0.5, seed=4)
    sim = polylub.Simulation(s, friction=1.0, threads=1)
    sim.run(0.05)
    return sim._engine.history(), s


def test_engine_history_is_the_schema(history):
    h, _ = history
    names = [f[0] for f in FIELDS]
    assert len(names) == len(set(names)) and set(h) == set(names) | set(PARTS)
    assert [f[0] for f in FIELDS if f[2]] == ["step", "strain", "time", "shear_rate", "rate_unit", "dt"]
    # outside an oscillation the stresses are in units of mu|gamma_dot|
    assert np.array_equal(np.asarray(h["rate_unit"]), np.abs(np.asarray(h["shear_rate"])))
    for p in PARTS:
        assert np.asarray(h[p]).shape == (len(h["step"]), 6)


def test_table_columns_come_from_the_schema():
    cols = table.COLUMNS
    assert len(cols) == len(set(cols))
    for name, _, clock in FIELDS:
        assert cols.count(name) == 1
    clock = [f[0] for f in FIELDS if f[2]]
    # the table's own columns: span (coarsen.py) and stage (protocol.py)
    assert cols[:len(clock)] == clock and cols[len(clock):len(clock) + 2] == ["span", "stage"]
    assert cols[len(clock) + 2:len(clock) + 8] == [f"{PARTS[0]}_{c}" for c in ("xx", "yy", "zz", "xy", "xz", "yz")]


def test_stress_history_fields_and_round_trip(history, tmp_path):
    h, s = history
    sh = StressHistory.from_engine(h, len(s.radii), 1.0)
    for name, integer, _ in FIELDS:
        v = getattr(sh, name)
        assert v.dtype == (np.int64 if integer else np.float64) and len(v) == len(sh)
    with pytest.raises(AttributeError, match="no field 'bogus'"):
        sh.bogus
    path = tmp_path / "rheology.csv"
    path.write_text(table.header() + table.rows_text(sh))
    back = table.history_from_table(table.read_table(path), len(s.radii))
    for name, integer, _ in FIELDS:
        a, b = getattr(sh, name), getattr(back, name)
        if integer:
            assert np.array_equal(a, b), name
        else:
            assert np.allclose(a, b, rtol=1e-11, atol=0), name
    assert np.allclose(back.sigma, sh.sigma, rtol=1e-11, atol=1e-12)
    assert np.allclose(back.eta_r_parts["contact"], sh.eta_r_parts["contact"], rtol=1e-11, atol=1e-12)
    rows = table.rows_text(sh).splitlines()
    assert len(rows) == len(sh) and all(r.count(",") == len(table.COLUMNS) - 1 for r in rows)


def test_stress_parts_and_their_split_come_from_the_engine_terms(history):
    """The engine's term registry (src/engine/terms.hpp) names the stress parts, their groups and the force
    parts; PARTS, GROUPS, SPLIT, the table's eta_r_<group> columns, Simulation.forces() and
    particle_stress() follow it by name."""
    from polylub import _core
    from polylub.rheology import GROUPS, SPLIT
    terms = _core.engine_terms()
    assert [t[0] for t in terms] == ["solvent", "drag", "lubrication", "contact"]
    assert tuple(p for t in terms for p in t[1]) == PARTS
    groups = _core.stress_groups()
    assert set(groups) == set(PARTS)
    assert GROUPS["hydrodynamic"] == ("solvent", "einstein", "lubrication")
    assert SPLIT == ("hydrodynamic", "contact", "repulsion") and GROUPS["total"] == PARTS
    assert [c for c in table.COLUMNS if c.startswith("eta_r_")] == [f"eta_r_{g}" for g in SPLIT]
    s = polylub.Suspension.random(40, 0.5, seed=4)
    sim = polylub.Simulation(s, friction=1.0, threads=1, tol=1e-10)
    sim.step_once(3)
    forces = sim.forces()
    names = [f for t in terms for f in t[2]]
    assert set(forces) == {f"{x}_{p}" for p in names for x in "FT"}
    total = sum(forces[f"F_{p}"] for p in names)
    assert np.abs(total).max() < 1e-8 * max(np.abs(forces[f"F_{p}"]).max() for p in names)
    assert list(sim.particle_stress()) == [p for p in PARTS if p != "solvent"]
