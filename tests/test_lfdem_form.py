"""form = "lfdem" (issue 15): LF_DEM's lubrication in the core, against the independent NumPy reference
written from ../shared/spec/lfdem.md (tests/reference/ref_lfdem.py), which reproduces LF_DEM's own strain-zero
stress of ../shared/bench/lfdem (η_r 28.1306, N1 −2.46287, N2 1.60687, Π −2.90441, 2,251 pairs) to LF_DEM's
six printed digits: test_reference_reproduces_lfdem.

Then: the pair API against the reference pair by pair (forces, torques, stresslets; both lubrication models;
random radii, gaps, velocities and flows), the invariants (Newton's third law, 1↔2 swap), the three quirks
that make it LF_DEM's (no ln term in X_A, Y_M in the rotational stresslet, the stresslet's trace), and the
engine: a contact-free configuration's stress with form "lfdem" against the reference's dense solve."""

import math
import os
import sys

import numpy as np
import pytest

import polylub
from polylub import Simulation, Suspension

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "reference"))
import ref_lfdem  # noqa: E402

BENCH = os.path.join(os.path.dirname(__file__), "..", "..", "shared", "bench", "lfdem",
                     "D3N500VF0.55Bidi1.4_0.5Cubic_1.dat")
DATA = os.path.join(os.path.dirname(__file__), "data", "lfdem", "D3N500VF0.55Bidi1.4_0.5Cubic_1.dat")
SIX_PI = 6 * math.pi


def _random_flow(rng):
    A = rng.normal(size=(3, 3))
    E = 0.5 * (A + A.T)
    E -= np.trace(E) / 3 * np.eye(3)
    return E, rng.normal(size=3)


def _pairs(rng, m):
    for _ in range(m):
        a, b = rng.uniform(0.5, 2.0, 2)
        xi = rng.uniform(1e-3, 0.49)
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        x1 = rng.normal(size=3)
        x2 = x1 + (a + b) * (1 + xi / 2) * n
        yield x1, x2, a, b, rng.normal(size=(4, 3))


@pytest.mark.parametrize("order,tangential", [("log", True), ("leading", False)])
def test_pair_api_against_the_reference(order, tangential):
    rng = np.random.default_rng(11)
    delta = 1e-3
    for x1, x2, a, b, V in _pairs(rng, 40):
        E, Om = _random_flow(rng)
        mu = rng.uniform(0.5, 2.0)
        r = polylub.pair_lubrication(x1, x2, a, b, V[0], V[1], V[2], V[3], E=E, Omega=Om, mu=mu, form="lfdem",
                                     order=order, h_min=delta, regularization="shift")
        ref = ref_lfdem.pair(x1, x2, a, b, V[0], V[1], V[2], V[3], E, Om, delta, tangential)
        got = (r.F1, r.F2, r.T1, r.T2, r.S1, r.S2)
        for name, g, e in zip(("F1", "F2", "T1", "T2", "S1", "S2"), got, ref):
            e = SIX_PI * mu * np.asarray(e)
            assert np.allclose(g, e, rtol=1e-12, atol=1e-12 * np.abs(e).max()), name


def test_invariants_and_quirks():
    rng = np.random.default_rng(5)
    for x1, x2, a, b, V in _pairs(rng, 20):
        E, Om = _random_flow(rng)
        kw = dict(E=E, Omega=Om, form="lfdem", h_min=1e-3, regularization="shift")
        r = polylub.pair_lubrication(x1, x2, a, b, *V, **kw)
        assert np.allclose(r.F1, -r.F2, rtol=0, atol=1e-12 * np.abs(r.F1).max())  # Newton's third law
        s = polylub.pair_lubrication(x2, x1, b, a, V[1], V[0], V[3], V[2], **kw)  # 1 <-> 2
        for p, q in ((r.F1, s.F2), (r.T1, s.T2), (r.T2, s.T1), (r.S1, s.S2), (r.S2, s.S1)):
            assert np.allclose(p, q, rtol=1e-11, atol=1e-11 * max(np.abs(p).max(), 1.0))
        # a rigid rotation with the fluid (U = Ω×x, ω = Ω, no strain) is force- and torque-free
        z = np.zeros((3, 3))
        rr = polylub.pair_lubrication(x1, x2, a, b, np.cross(Om, x1), np.cross(Om, x2), Om, Om, E=z, Omega=Om,
                                      form="lfdem", h_min=1e-3, regularization="shift")
        for v in (rr.F1, rr.T1, rr.T2, rr.S1):
            assert np.abs(v).max() < 1e-10
    # the quirks: the squeeze has no ln term (X_A ∝ 1/ξ' exactly), the stresslet has a trace
    x1, x2 = np.zeros(3), np.array([2.0 + 0.01, 0.0, 0.0])
    z = np.zeros(3)
    f = [polylub.pair_lubrication(x1, x1 + np.array([2 + xi, 0, 0]), 1.0, 1.0, z, np.array([1.0, 0, 0]), z, z,
                                  form="lfdem", h_min=1e-3, regularization="shift").F1[0] for xi in (0.01, 0.1)]
    assert f[0] * (0.01 + 1e-3) == pytest.approx(f[1] * (0.1 + 1e-3), rel=1e-12)  # 6πμ X_A^11 (ξ+δ) is constant
    r = polylub.pair_lubrication(x1, x2, 1.0, 1.0, z, np.array([1.0, 0, 0]), z, z, form="lfdem", h_min=1e-3,
                                 regularization="shift")
    assert abs(np.trace(r.S1)) > 1e-3 * np.abs(r.S1).max()
    t = polylub.pair_lubrication(x1, x2, 1.0, 1.0, z, np.array([1.0, 0, 0]), z, z, form="simplified", h_min=1e-3,
                                 regularization="shift")
    assert abs(np.trace(t.S1)) < 1e-12 * np.abs(t.S1).max()


def _lfdem_axes(x):
    """polylub (x flow, y gradient, z vorticity) -> LF_DEM (x flow, y vorticity, z gradient)."""
    return np.asarray(x)[..., [0, 2, 1]]


def test_engine_contact_free_stress_against_the_reference():
    """phi = 0.40, N = 60, no sphere touches: the engine with form "lfdem", lubrication only (no Einstein
    stresslet), the reference's dense solve of the same configuration in LF_DEM's axes."""
    s = Suspension.random(60, 0.40, 1.4, 0.5, 3)
    sim = Simulation(s, friction=0.0, form="lfdem", h_min=1e-3, h_max=0.5, regularization="shift",
                     lubrication_in_contact="off", einstein=False, tol=1e-12)
    st = sim.compute_stress()
    c = sim.contacts()
    assert c["i"].size == 0
    ref = ref_lfdem.lfdem_stress(_lfdem_axes(s.positions), s.radii, _lfdem_axes(s.box),
                                 dict(lub_max_gap=0.5, lub_reduce_parameter=1e-3, kn=1e4, contact_relaxation_time=1e-3))
    assert ref["pairs"] == sim.pairs()["i"].size
    assert st.eta_r == pytest.approx(ref["eta"], rel=1e-9)
    assert st.N1 == pytest.approx(ref["N1"], rel=1e-8)
    assert st.N2 == pytest.approx(ref["N2"], rel=1e-8)
    assert st.pressure == pytest.approx(ref["pressure"], rel=1e-8)


def test_reference_reproduces_lfdem():
    """The reference's strain-zero stress of LF_DEM's benchmark configuration (p_mu0.txt: frictionless,
    kn = 1e4, contact_relaxation_time 1e-3, lub_max_gap 0.5, lub_reduce_parameter 1e-3) against LF_DEM's
    own first data_* row (issue 15), to its six printed digits."""
    path = BENCH if os.path.exists(BENCH) else DATA
    x, a, box = ref_lfdem.read_config(path)
    r = ref_lfdem.lfdem_stress(x, a, box, dict(lub_max_gap=0.5, lub_reduce_parameter=1e-3, kn=1e4,
                                               contact_relaxation_time=1e-3))
    assert r["pairs"] == 2251
    for key, value in (("eta", 28.1306), ("N1", -2.46287), ("N2", 1.60687), ("pressure", -2.90441)):
        assert r[key] == pytest.approx(value, rel=5e-6, abs=0), key


def test_engine_reproduces_lfdem_strain_zero():
    """LF_DEM's model in the engine on its benchmark configuration: form "lfdem" (shift 1e-3, range 0.5,
    lubrication off in overlap, no Einstein stresslet) and LF_DEM's contacts (springs kn ā δ, the dashpots of
    the lubrication blocks with c_n = 4 kn t_n and c_t = ln(1/δ), spec §3.5), in polylub's units (forces of
    LF_DEM's 6πη0a²γ̇: kn = 6π·1e4).  Its strain-zero stress is the reference's to 1e-9 and LF_DEM's own
    (issue 15: η_r 28.1306, N1 −2.46287, N2 1.60687, Π −2.90441) to its six printed digits."""
    from polylub.io import load
    path = BENCH if os.path.exists(BENCH) else DATA
    fr = load(path)
    s = Suspension(fr.positions, fr.radii, fr.box)
    kn, tn, delta = 1e4, 1e-3, 1e-3
    sim = Simulation(s, friction=0.0, form="lfdem", h_min=delta, h_max=0.5, regularization="shift",
                     lubrication_in_contact="off", einstein=False, contact_scheme="explicit", kn=SIX_PI * kn,
                     kt=SIX_PI * 5e3, dashpot=SIX_PI * 4 * kn * tn, tangential_dashpot=SIX_PI * math.log(1 / delta),
                     mean_radius_springs=True, lubrication_dashpot=True, tol=1e-12, strain=fr.strain)
    st = sim.compute_stress()
    assert sim.contacts()["i"].size == 0  # (its closest pair is 4.3e-5 apart: the contact model does not act)
    x, a, box = ref_lfdem.read_config(path)
    ref = ref_lfdem.lfdem_stress(x, a, box, dict(lub_max_gap=0.5, lub_reduce_parameter=delta, kn=kn,
                                                 contact_relaxation_time=tn))
    assert sim.pairs()["i"].size == ref["pairs"] == 2251
    for got, key in ((st.eta_r, "eta"), (st.N1, "N1"), (st.N2, "N2"), (st.pressure, "pressure")):
        assert got == pytest.approx(ref[key], rel=1e-9), key
    for got, value in ((st.eta_r, 28.1306), (st.N1, -2.46287), (st.N2, 1.60687), (st.pressure, -2.90441)):
        assert got == pytest.approx(value, rel=5e-6)
    with pytest.raises(ValueError, match="lubrication_dashpot: LF_DEM's contact model needs contact_scheme"):
        Simulation(s, form="lfdem", lubrication_dashpot=True)


def test_engine_lfdem_contacts_against_the_reference():
    """LF_DEM's contact model (mean-radius springs, the lubrication-shaped dashpots with their affine torques
    a_i n×f) on a configuration with overlapping pairs: the engine's stress against the reference's dense
    solve, which follows the spec's §3.5 and §4.2."""
    s0 = Suspension.random(80, 0.45, 1.4, 0.5, 2)
    x = np.array(s0.positions)
    L = np.array(s0.box)
    a = np.array(s0.radii)
    moved = set()
    for i in range(len(a)):  # bring the nearest partner of a few spheres into overlap by 2e-3 a
        if len(moved) >= 8 or i in moved:
            continue
        d = x - x[i]
        d -= L * np.round(d / L)
        h = np.linalg.norm(d, axis=1) - a - a[i]
        h[i] = np.inf
        j = int(np.argmin(h))
        if j in moved or h[j] > 0.2:
            continue
        n = d[j] / np.linalg.norm(d[j])
        x[j] = x[j] - (h[j] + 2e-3) * n
        moved.update((i, j))
    s = Suspension(x % L, a, L)
    kn, tn, delta = 1e4, 1e-3, 1e-3
    sim = Simulation(s, friction=0.0, form="lfdem", h_min=delta, h_max=0.5, regularization="shift",
                     lubrication_in_contact="off", einstein=False, contact_scheme="explicit", kn=SIX_PI * kn,
                     kt=SIX_PI * 5e3, dashpot=SIX_PI * 4 * kn * tn, tangential_dashpot=SIX_PI * math.log(1 / delta),
                     mean_radius_springs=True, lubrication_dashpot=True, tol=1e-12)
    st = sim.compute_stress()
    assert sim.contacts()["i"].size >= 4
    ref = ref_lfdem.lfdem_stress(_lfdem_axes(s.positions), s.radii, _lfdem_axes(s.box),
                                 dict(lub_max_gap=0.5, lub_reduce_parameter=delta, kn=kn, contact_relaxation_time=tn))
    for got, key in ((st.eta_r, "eta"), (st.N1, "N1"), (st.N2, "N2"), (st.pressure, "pressure")):
        assert got == pytest.approx(ref[key], rel=1e-8), key
    # and the contacts matter here: polylub's own point dashpot gives another stress
    other = Simulation(s, friction=0.0, form="lfdem", h_min=delta, h_max=0.5, regularization="shift",
                       lubrication_in_contact="off", einstein=False, contact_scheme="explicit", kn=SIX_PI * kn,
                       kt=SIX_PI * 5e3, dashpot=SIX_PI * 4 * kn * tn, tol=1e-12).compute_stress()
    assert abs(other.pressure - st.pressure) > 1e-3 * abs(st.pressure)


def test_textbook_corrections_turn_lfdem_into_the_full_form():
    """physics.md §7's three differences, applied to the reference (written from the spec and the textbook
    ln coefficients, tests/reference/ref_lfdem.py): with the ln terms of X_A, X_G, X_M, Y_H in the H(ω − Ω)
    terms and traceless X_G, X_M terms, LF_DEM's model is polylub's form "full" at order "log" (the rest of the
    preset kept), on the benchmark configuration at strain 0; the reference's ln coefficients are polylub's."""
    lam, xi = 1.4, 0.01
    r, lead = polylub.resistance(1.0, lam, xi, order="log"), polylub.resistance(1.0, lam, xi, order="leading")
    ln = ref_lfdem.ln_scalars(1.0, lam)
    for name in ("XA", "XG", "XM"):
        for k, idx in enumerate(("11", "12", "21", "22")):
            got = (r[name + idx] - lead[name + idx]) / math.log(1 / xi) / SIX_PI
            assert got == pytest.approx(ln[name][k], rel=1e-12), name + idx
    from polylub import presets
    from polylub.io import load
    path = BENCH if os.path.exists(BENCH) else DATA
    fr = load(path)
    s = Suspension(fr.positions, fr.radii, fr.box)
    kw = presets.simulation_kwargs("lfdem", friction=0.0, kn=SIX_PI * 1e4, kt=SIX_PI * 5e3, tol=1e-12, form="full")
    st = Simulation(s, **kw, strain=fr.strain).compute_stress()
    x, a, box = ref_lfdem.read_config(path)
    ref = ref_lfdem.lfdem_stress(x, a, box, dict(lub_max_gap=0.5, lub_reduce_parameter=1e-3, kn=1e4,
                                                 contact_relaxation_time=1e-3, textbook={"ln", "yh", "traceless"}))
    for got, key in ((st.eta_r, "eta"), (st.N1, "N1"), (st.N2, "N2")):
        assert got == pytest.approx(ref[key], rel=1e-9), key
    assert abs(st.pressure) < 1e-9 and abs(ref["pressure"]) < 1e-9  # traceless: no lubrication pressure
    assert st.eta_r == pytest.approx(29.9648, rel=1e-5)
