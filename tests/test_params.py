"""The parameter registry (python/polylub/params.py): one home per default, and everything derives from it.

The engine's options and their defaults come from the engine (src/engine/options.hpp); the registry maps every
one of them to a TOML key and a Simulation keyword, the TOML schema and the docs/cli.md tables are generated
from it, and choices travel to the engine by name."""

import inspect
import os
import sys

import numpy as np
import pytest

import polylub
from polylub import _core, config, params
from polylub.simulation import Simulation

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tools"))
import params_doc  # noqa: E402


def test_every_engine_option_has_one_row():
    rows = [p.engine for p in params.PARAMS if p.engine]
    assert sorted(rows) == sorted(set(rows)), "an engine option mapped twice"
    # the engine options a row does not map are the ones Simulation sets itself
    assert set(params.ENGINE) - set(rows) == set()


def test_engine_defaults_are_the_engines():
    for p in params.PARAMS:
        if p.engine and not p.optional:
            assert p.default == params.ENGINE[p.engine]["default"], p.name
        if p.kind == "str" and p.engine:
            assert p.choices == tuple(params.ENGINE[p.engine]["choices"]), p.name
    # the defaults the docs promise
    assert params.default("run.tol") == 1e-5 and params.default("contact.debye_length") == 0.02
    assert params.default("run.threads") == 0 and params.default("run.skin") == 0.2


def test_simulation_keywords_default_to_the_registry():
    sig = inspect.signature(Simulation.__init__).parameters
    sentinel = {"kn", "kt", "kr", "overlap", "stress", "dt"}  # None: not given (derived or required)
    kws = {p.kw for p in params.PARAMS if p.kw}
    for kw in kws:
        assert kw in sig, kw
        want = None if kw in sentinel else params.kw_default(kw)
        assert sig[kw].default == want, kw
    # every keyword but the suspension and the start strain is a registry row
    assert set(sig) - kws == {"self", "suspension", "strain"}


def test_config_schema_is_the_registry():
    assert config.SCHEMA == params.schema()
    assert list(config.SCHEMA) == list(params.SECTIONS)
    cfg = config.resolve({})
    kw = config.simulation_kwargs(cfg)
    assert kw["stress"] is None and kw["dt"] is None and kw["tol"] == params.kw_default("tol")


def test_cli_doc_tables_are_generated():
    with open(params_doc.DOC, encoding="utf-8") as f:
        text = f.read()
    assert params_doc.rewrite(text) == text, "run: .venv/bin/python tools/params_doc.py"
    for sec in params.SECTIONS:
        assert f"### [{sec}]" in text


def _engine(options):
    s = polylub.Suspension.random(20, 0.2, seed=0)
    return _core.Engine(np.ascontiguousarray(s.positions), np.ascontiguousarray(s.radii),
                        [float(v) for v in s.box], 0.0, options)


def test_choices_travel_by_name():
    e = _engine({"form": "full", "order": "full", "control": "rate", "scheme": "predictor_corrector"})
    e.evaluate()
    with pytest.raises(ValueError, match=r"^form: unknown value 'simple'; expected one of full, simplified, "
                                         r"ball_melrose, lammps_poly, lfdem$"):
        _engine({"form": "simple"})
    with pytest.raises(ValueError, match=r"^order: expected a name$"):
        _engine({"order": 1})
    with pytest.raises(ValueError, match=r"^bogus: unknown engine option$"):
        _engine({"bogus": 1.0})


def test_pair_api_names_are_the_engines():
    assert polylub.FORMS == tuple(params.ENGINE["form"]["choices"])
    assert polylub.ORDERS == tuple(params.ENGINE["order"]["choices"])


def test_step_length_is_its_own_scale():
    """The adaptive step scales with run.step_length, not with the lubrication's h_min (issue 12)."""
    s = polylub.Suspension.random(40, 0.3, seed=2)

    def first_dt(**kw):
        sim = Simulation(s, kn=1e4, max_strain_step=1.0, threads=1, **kw)
        sim.step_once(1)
        return float(sim._engine.history()["dt"][1])

    base = first_dt()
    assert first_dt(step_length=2e-3) == pytest.approx(2.0 * base, rel=1e-12)
    assert first_dt(step_length=2e-3, max_displacement=0.5) == pytest.approx(base, rel=1e-12)
    with pytest.raises(ValueError, match=r"^step_length: must be > 0"):
        Simulation(s, step_length=0.0)
    with pytest.raises(config.ConfigError, match=r"^run.step_length: must be > 0"):
        config.resolve({"run": {"step_length": 0.0}})


@pytest.mark.parametrize("form", ["simplified", "full", "ball_melrose"])
def test_pair_api_shift_regularization(form):
    """regularization='shift' evaluates every scalar at max(xi, 0) + h_min with the true geometry: without an
    ambient flow it equals the unregularised kernel with x2 moved to that gap, and in contact the value at
    contact (include/polylub/pair.hpp, regularized_gap; the engine's and the plugin's rule)."""
    rng = np.random.default_rng(5)
    a, b = (1.0, 1.0) if form == "ball_melrose" else (1.0, 1.4)
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    U1, U2, w1, w2 = (rng.normal(size=3) for _ in range(4))
    h_min = 0.02

    def at(xi, **kw):
        x2 = (a + b) * (1 + 0.5 * xi) * n
        return polylub.pair_lubrication(np.zeros(3), x2, a, b, U1, U2, w1, w2, form=form, **kw)

    for xi in (0.05, 0.003):
        s = at(xi, h_min=h_min, regularization="shift")
        m = at(xi + h_min)
        for g, w in ((s.F1, m.F1), (s.T1, m.T1), (s.T2, m.T2), (s.S1, m.S1)):
            assert np.allclose(g, w, rtol=1e-12, atol=1e-12 * np.abs(w).max())
    c = at(0.0, h_min=h_min, regularization="shift")
    o = at(-0.01, h_min=h_min, regularization="shift")
    assert np.allclose(c.F1, at(h_min).F1, rtol=1e-12) and np.allclose(o.F1, c.F1, rtol=1e-12)
    with pytest.raises(ValueError, match=r"^regularization: 'shift' needs h_min"):
        at(0.1, regularization="shift")
    with pytest.raises(ValueError, match="regularization"):
        at(0.1, h_min=h_min, regularization="clip")


def test_engine_rows_take_the_engines_bounds():
    for p in params.PARAMS:
        if not p.engine or p.name == "contact.overlap":  # overlap: None, not the engine's 0, means "no target"
            continue
        o = params.ENGINE[p.engine]
        assert (p.lo, p.hi, p.lo_open, p.hi_open) == (o["lo"], o["hi"], o["lo_open"], o["hi_open"]), p.name
    o = params.row("contact.overlap")
    assert (o.lo, o.hi, o.lo_open, o.hi_open) == (0.0, 0.5, True, True)


def _outside(p):
    """Values just outside row p's bounds (each side it has)."""
    out = []
    if p.lo is not None:
        out.append(p.lo if p.lo_open else p.lo - 1)
    if p.hi is not None:
        out.append(p.hi if p.hi_open else p.hi + 1)
    return out


BOUNDED = [(p, v) for p in params.PARAMS if p.kind in ("int", "float") and p.kw for v in _outside(p)]


@pytest.mark.parametrize("p,bad", BOUNDED, ids=[f"{p.name}={v:g}" for p, v in BOUNDED])
def test_one_rule_for_toml_keyword_and_engine(p, bad):
    """A value outside its bound: the TOML, the Simulation keyword and (for engine options) the engine itself
    reject it with the same rule, each naming the key in its own terms."""
    bad = int(bad) if p.kind == "int" else float(bad)
    with pytest.raises(config.ConfigError) as toml:
        config.resolve({p.section: {p.key: bad}})
    rule = str(toml.value).split(": ", 1)[1]
    assert str(toml.value).startswith(f"{p.name}: must be"), toml.value
    s = polylub.Suspension.random(20, 0.2, seed=0)
    with pytest.raises(ValueError) as kw:
        Simulation(s, **{p.kw: bad})
    assert str(kw.value) == f"{p.kw}: {rule}"
    if p.engine and p.name != "contact.overlap":
        with pytest.raises(ValueError) as eng:
            _engine({p.engine: bad})
        assert str(eng.value).split(": ", 1)[1].split(", got")[0] == rule.split(", got")[0], eng.value


def test_relations_are_checked_once_for_toml_and_keywords():
    s = polylub.Suspension.random(20, 0.2, seed=0)
    cases = [dict(h_min=0.5, h_max=0.4), dict(kn=1e5, overlap=1e-3), dict(friction=0.5, kn=1e5, kt=0.0),
             dict(control="stress"), dict(shear_rate=0.0), dict(form="lammps_poly", order="full"),
             dict(kt=1.0), dict(rolling=0.1, kn=1e5, kr=0.0)]
    for case in cases:
        with pytest.raises(ValueError) as kw:
            Simulation(s, **case)
        raw = {}
        for k, v in case.items():
            row = next(p for p in params.PARAMS if p.kw == k)
            raw.setdefault(row.section, {})[row.key] = v
        with pytest.raises(config.ConfigError) as toml:
            config.resolve(raw)
        # the same sentence, section.key in place of the keyword
        named = str(toml.value)
        for p in sorted((p for p in params.PARAMS if p.kw), key=lambda p: -len(p.name)):
            named = named.replace(p.name, p.kw)
        assert named == str(kw.value), (case, str(toml.value), str(kw.value))


def test_api_defaults_are_the_registrys():
    """The packing generators, Simulation.run and Simulation.rheology default to the [system] and [run] rows."""
    sig = inspect.signature(polylub.Suspension.random).parameters
    assert sig["size_ratio"].default == params.default("system.size_ratio")
    assert sig["large_fraction"].default == params.default("system.large_fraction")
    assert sig["seed"].default == params.default("system.seed")
    assert list(sig["aspect"].default) == params.default("system.aspect")
    sig = inspect.signature(polylub.Suspension.lognormal).parameters
    assert sig["sigma"].default == params.default("system.polydispersity")
    assert inspect.signature(Simulation.run).parameters["strain"].default == params.default("run.strain")
    assert inspect.signature(Simulation.rheology).parameters["skip_strain"].default == params.default("run.skip_strain")


def test_every_number_has_a_unit():
    for p in params.PARAMS:
        if p.kind in ("float", "list3"):
            assert p.unit, f"{p.name}: no unit in params.UNITS"
    assert set(params.UNITS) <= {p.name for p in params.PARAMS}
