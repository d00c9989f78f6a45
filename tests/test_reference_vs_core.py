"""polylub (C++ core) against the independent NumPy reference in tests/reference/.

Part 1 (no core needed): self-tests of the reference itself.
Part 2 (needs ``import polylub``):
  * ``polylub.resistance`` vs ``ref_resistance.resistance`` at orders leading/log
    (1e-12 relative), scalar and broadcast array input;
  * order "full": the O(1) and xi ln(1/xi) constants are NOT re-derived here.  If the
    independent series module ``tools/series/resistance_series.py`` (``terms(name,
    lam)``) exists, it is fed to the reference and compared at 1e-8 with the core
    (this checks the core's constants, its exchange to the 21/22 blocks and pair_only);
    otherwise these tests skip with that reason;
  * ``polylub.pair_lubrication`` vs ``ref_kernels.pair`` for forms full / simplified /
    ball_melrose and orders leading / log / full.  To isolate the contraction logic the
    scalars of ``polylub.resistance`` (at the geometric xi) are fed into the reference
    kernel -- this is the one place where the core's own full-order constants are fed
    back.  Tolerance 1e-12 relative to the max abs of each output.
"""
from __future__ import annotations

import importlib.util
import json
import math
import pathlib
import sys

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from reference import ref_kernels as RK  # noqa: E402
from reference import ref_resistance as RR  # noqa: E402

import polylub  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
SERIES_PATH = ROOT / "tools" / "series" / "resistance_series.py"


def _load_series():
    spec = importlib.util.spec_from_file_location("resistance_series_under_test", SERIES_PATH)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


SERIES = _load_series()


NF_REFERENCE = json.loads((ROOT / "tests" / "data" / "near_field_reference.json").read_text())


def series_terms(name, lam):
    """(g1, g2, c, g3) from the series, as tabulated by tools/series/gen_table.py at K = 600
    in tests/data/near_field_reference.json (the live series at that K takes minutes per
    lambda).  Only the lambda values stored there are available."""
    lams = np.asarray(NF_REFERENCE["lambda"])
    k = np.flatnonzero(np.abs(lams - lam) <= 1e-12 * lam)
    if k.size == 0:
        raise LookupError(f"lambda = {lam} is not in near_field_reference.json")
    return tuple(float(t) for t in NF_REFERENCE["terms"][name][int(k[0])])


def _max_rel(p, q):
    scale = max(np.abs(p).max(), np.abs(q).max())
    if scale == 0.0:
        return 0.0
    return float(np.abs(p - q).max() / scale)


def _scalar_tol(key, ref, a, b, rtol):
    # relative to the value, with a floor tied to the normalisation (for entries that are 0)
    return rtol * abs(ref) + 1e-15 * RR.norm(key[:2], max(a, b))


# ============================================================================ Part 1
def test_ref_exchange_reproduces_table_21_22():
    """21/22 blocks built by exchange == the 21/22 rows of physics.md §2 written out."""
    rng = np.random.default_rng(11)
    for _ in range(50):
        a = rng.uniform(0.2, 3)
        b = a * 10 ** rng.uniform(-1, 1)
        xi = 10 ** rng.uniform(-5, -0.5)
        r = RR.resistance(a, b, xi, "log")
        h = 0.5 * xi * (a + b)
        L = math.log(1 / xi)
        for k, (ch, cl) in RR.closed_form_table_21_22(a, b).items():
            assert r[k] == pytest.approx(ch / h + cl * L, rel=1e-13, abs=1e-300), k


def test_ref_note_sec6_beta_forms_match_symmetric_forms():
    """Note Sec. VI (beta-forms, Eq. 53 corrected) == physics.md §2 symmetric forms."""
    rng = np.random.default_rng(12)
    for _ in range(50):
        a = rng.uniform(0.2, 3)
        b = a * 10 ** rng.uniform(-1, 1)
        xi = 10 ** rng.uniform(-5, -0.5)
        r = RR.resistance(a, b, xi, "log")
        for k, v in RR.note_sec6(a, b, xi).items():
            assert v == pytest.approx(r[k], rel=1e-12), k


def test_ref_leading_is_log_without_L_terms():
    r0 = RR.resistance(1.0, 2.0, 1e-3, "leading")
    assert set(r0) == set(RR.KEYS) and len(r0) == 44
    for k in RR.KEYS:
        if k[:2] not in ("XA", "XG", "XM"):
            assert r0[k] == 0.0, k
    assert r0["XA11"] == pytest.approx(6 * math.pi * (2 / 3) ** 2 / (0.5 * 1e-3 * 3), rel=1e-14)


def test_ref_d_tensors_resolve_identity_on_symmetric_traceless():
    rng = np.random.default_rng(13)
    for _ in range(10):
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        d0, d1, d2 = RK.d_tensors(n)
        X = RK.random_sym_traceless(rng)
        np.testing.assert_allclose(np.einsum("ijkl,kl->ij", d0 + d1 + d2, X), X, atol=1e-14)
        # each is an orthogonal projector of rank 1, 2, 2 that kills the isotropic part
        for d, rank in ((d0, 1), (d1, 2), (d2, 2)):
            D = d.reshape(9, 9)
            np.testing.assert_allclose(D @ D, D, atol=1e-14)
            np.testing.assert_allclose(D, D.T, atol=1e-14)
            assert np.trace(D) == pytest.approx(rank)
            np.testing.assert_allclose(np.einsum("ijkl,kl->ij", d, np.eye(3)), 0, atol=1e-14)


def test_ref_full_contraction_equals_simplified_when_E_Omega_zero():
    """physics.md §3: at each order (leading, log) full == simplified to round-off (E=Omega=0)."""
    rng = np.random.default_rng(14)
    for _ in range(30):
        c = RK.random_pair(rng, xi_range=(1e-4, 0.3))
        xi = RK.geometric_xi(c["x1"], c["x2"], c["a"], c["b"])
        for order in ("leading", "log"):
            s = RR.resistance(c["a"], c["b"], xi, order)
            args = (c["x1"], c["x2"], c["a"], c["b"], c["U1"], c["U2"], c["w1"], c["w2"], None, None, 1.7, s)
            full = RK.pair("full", *args)
            simp = RK.pair("simplified", *args)
            for p, q in zip(full, simp):
                assert _max_rel(p, q) < 1e-13
            assert _max_rel(full[0], -full[1]) < 1e-13  # F2 = -F1 of the full contraction


def test_ref_full_minus_simplified_is_the_derived_O_xi_residual():
    """With E, Omega != 0 and strain_correction=True, at log order, full - simplified is exactly
    F1: -h Y_A^11 t,  T_p: h Y_B^p1 (P.Omega - (E.n) x n),  S_p: -h Y_G^p1 (n t + t n),
    t = P.E.n + Omega x n (derived from note Eqs. 9-11, 17 corrected, 65-70); 0 at leading."""
    rng = np.random.default_rng(15)
    for _ in range(30):
        c = RK.random_pair(rng, xi_range=(1e-4, 0.3))
        a, b = c["a"], c["b"]
        n, R = RK.unit_normal(c["x1"], c["x2"])
        h = R - a - b
        xi = 2 * h / (a + b)
        E, Om = c["E"], c["Omega"]
        P = np.eye(3) - np.outer(n, n)
        t = P @ E @ n + np.cross(Om, n)
        e = np.cross(E @ n, n)
        for order in ("leading", "log"):
            s = RR.resistance(a, b, xi, order)
            args = (c["x1"], c["x2"], a, b, c["U1"], c["U2"], c["w1"], c["w2"], E, Om, 1.0, s)
            full = RK.pair("full", *args)
            simp = RK.pair("simplified", *args, strain_correction=True)
            pred = (-h * s["YA11"] * t, h * s["YA11"] * t,
                    h * s["YB11"] * (P @ Om - e), h * s["YB21"] * (P @ Om - e),
                    -h * s["YG11"] * (np.outer(n, t) + np.outer(t, n)),
                    -h * s["YG21"] * (np.outer(n, t) + np.outer(t, n)))
            for p, q, r in zip(full, simp, pred):
                scale = max(np.abs(p).max(), 1e-300)
                assert np.abs(p - q - r).max() / scale < 1e-12


def test_ref_shearing_examples_eqs_26_33():
    """Eqs. 26-33 straight from the reference (n = -z: sphere 2 below sphere 1)."""
    for beta in (0.3, 1.0, 1.4, 4.0):
        a, b, xi = 1.3, 1.3 * beta, 1e-3
        L = math.log(1 / xi)
        s = RR.resistance(a, b, xi, "log")
        x1 = np.zeros(3)
        x2 = np.array([0, 0, -(a + b) * (1 + xi / 2)])
        z = np.zeros(3)
        for form in ("simplified", "full"):
            F1, _, T1, _, _, _ = RK.pair(form, x1, x2, a, b, [2.0, 0, 0], z, z, z, None, None, 1.0, s)
            assert F1[0] / (6 * math.pi * a * 2.0) == pytest.approx(
                -4 * beta * (2 + beta + 2 * beta ** 2) / (15 * (1 + beta) ** 3) * L, rel=1e-12)
            assert T1[1] / (8 * math.pi * a * a * 2.0) == pytest.approx(
                beta * (4 + beta) / (10 * (1 + beta) ** 2) * L, rel=1e-12)
            F1, _, T1, _, _, _ = RK.pair(form, x1, x2, a, b, z, z, [0, 3.0, 0], z, None, None, 1.0, s)
            assert F1[0] / (8 * math.pi * a * a * 3.0) == pytest.approx(
                beta * (4 + beta) / (10 * (1 + beta) ** 2) * L, rel=1e-12)
            assert T1[1] / (8 * math.pi * a ** 3 * 3.0) == pytest.approx(
                -2 * beta / (5 * (1 + beta)) * L, rel=1e-12)


def _table_near_field(with_constants):
    """A table-like near_field built from the closed forms (+ optional arbitrary c, g3)."""
    def nf(name, lam):
        a, b = 1.0, lam
        ch, cl = RR.closed_form_coefficients(a, b)[name]
        g1 = ch * 2.0 / (a + b) / RR.norm(name[:2], a)
        g2 = cl / RR.norm(name[:2], a)
        if not with_constants:
            return g1, g2, 0.0, 0.0
        # arbitrary smooth "constants" to exercise the plumbing (not physics)
        k = RR.KEYS.index(name)
        return g1, g2, 1.0 + 0.1 * k + 0.05 * lam, 0.01 * (k + 1) * lam / (1 + lam)
    return nf


def test_ref_full_order_plumbing():
    """order full with a table: normalisation, exchange and pair_only logic."""
    rng = np.random.default_rng(16)
    for _ in range(20):
        a = rng.uniform(0.3, 2)
        b = a * 10 ** rng.uniform(-1, 1)
        xi = 10 ** rng.uniform(-4, -1)
        # closed-form g1, g2 only -> must reproduce order log exactly
        full = RR.resistance(a, b, xi, "full", near_field=_table_near_field(False))
        log = RR.resistance(a, b, xi, "log")
        for k in RR.KEYS:
            assert full[k] == pytest.approx(log[k], rel=1e-12, abs=1e-12 * RR.norm(k[:2], a)), k
        nf = _table_near_field(True)
        full = RR.resistance(a, b, xi, "full", near_field=nf)
        po = RR.resistance(a, b, xi, "full", near_field=nf, pair_only=True)
        L = math.log(1 / xi)
        for f in RR.FUNCTIONS:
            sg = RR.EXCHANGE_SIGN[f[1]]
            for blk, r, lam, sign, src in (("11", a, b / a, 1, "11"), ("12", a, b / a, 1, "12"),
                                           ("22", b, a / b, sg, "11"), ("21", b, a / b, sg, "12")):
                g1, g2, cc, g3 = nf(f + src, lam)
                expect = sign * RR.norm(f, r) * (g1 / xi + g2 * L + cc + g3 * xi * L)
                assert full[f + blk] == pytest.approx(expect, rel=1e-13)
                iso = RR.norm(f, r) if (f in RR.ISOLATED and blk in ("11", "22")) else 0.0
                assert po[f + blk] == pytest.approx(expect - iso, rel=1e-12, abs=1e-13 * RR.norm(f, r))


# ============================================================================ Part 2: resistance
def _core_res(a, b, xi, order, pair_only=False):
    r = polylub.resistance(a, b, xi, order=order, pair_only=pair_only)
    assert set(r) == set(RR.KEYS), sorted(set(r) ^ set(RR.KEYS))
    return r


RES_CASES = [(1.0, 1.0, 1e-2), (1.0, 1.4, 1e-3), (0.7, 7.0, 0.05), (2.0, 0.2, 1e-4),
             (1.0, 10.0, 0.1), (1.0, 0.1, 0.3), (3.3, 3.3 * 2.5, 1e-5)]


@pytest.mark.parametrize("order", ["leading", "log"])
@pytest.mark.parametrize("a,b,xi", RES_CASES)
def test_resistance_vs_reference(order, a, b, xi):
    core = _core_res(a, b, xi, order)
    ref = RR.resistance(a, b, xi, order)
    bad = {k: (core[k], ref[k]) for k in RR.KEYS
           if not abs(float(core[k]) - ref[k]) <= _scalar_tol(k, ref[k], a, b, 1e-12)}
    assert not bad, f"order={order} a={a} b={b} xi={xi}: (core, ref) = {bad}"
    # pair_only has nothing to subtract below order full
    po = _core_res(a, b, xi, order, pair_only=True)
    for k in RR.KEYS:
        assert float(po[k]) == pytest.approx(ref[k], rel=1e-12, abs=1e-15 * RR.norm(k[:2], max(a, b))), k


@pytest.mark.parametrize("order", ["leading", "log"])
def test_resistance_random_vs_reference(order):
    rng = np.random.default_rng(21)
    for _ in range(200):
        a = rng.uniform(0.1, 5)
        b = a * 10 ** rng.uniform(-1, 1)
        xi = 10 ** rng.uniform(-6, -0.3)
        core = _core_res(a, b, xi, order)
        ref = RR.resistance(a, b, xi, order)
        for k in RR.KEYS:
            assert abs(float(core[k]) - ref[k]) <= _scalar_tol(k, ref[k], a, b, 1e-12), (k, a, b, xi)


@pytest.mark.parametrize("order", ["leading", "log"])
def test_resistance_broadcast(order):
    rng = np.random.default_rng(22)
    M = 7
    a = rng.uniform(0.3, 3, size=M)
    b = a * 10 ** rng.uniform(-1, 1, size=M)
    xi = 10 ** rng.uniform(-4, -1, size=M)
    core = polylub.resistance(a, b, xi, order=order)
    for k in RR.KEYS:
        v = np.asarray(core[k])
        assert v.shape == (M,), (k, v.shape)
        for m in range(M):
            ref = RR.resistance(a[m], b[m], xi[m], order)[k]
            assert abs(v[m] - ref) <= _scalar_tol(k, ref, a[m], b[m], 1e-12), (k, m)
    # scalar a, b with array xi broadcasts too
    core = polylub.resistance(1.0, 2.0, xi, order=order)
    for k in ("XA11", "YB21", "XM22"):
        np.testing.assert_allclose(np.asarray(core[k]),
                                   [RR.resistance(1.0, 2.0, x, order)[k] for x in xi], rtol=1e-12)


@pytest.mark.parametrize("pair_only", [False, True])
def test_resistance_full_vs_series_reference(pair_only):
    """Core full-order scalars vs reference fed with the independent series (1e-8)."""
    # lambda and 1/lambda must both be stored reference values (the 22 blocks use 1/lambda)
    rng = np.random.default_rng(23)
    cases = [(a, a * lam, xi) for lam in (0.01, 0.5, 1.0, 2.0, 100.0)
             for a, xi in zip(rng.uniform(0.3, 3.0, 3), 10 ** rng.uniform(-4, -1, 3))]
    bad = []
    for a, b, xi in cases:
        core = _core_res(a, b, xi, "full", pair_only=pair_only)
        ref = RR.resistance(a, b, xi, "full", near_field=series_terms, pair_only=pair_only)
        for k in RR.KEYS:
            tol = 1e-8 * abs(ref[k]) + 1e-10 * RR.norm(k[:2], max(a, b))
            if not abs(float(core[k]) - ref[k]) <= tol:
                bad.append((k, a, b, xi, float(core[k]), ref[k]))
    assert not bad, bad[:20]


def test_series_leading_and_log_coefficients_match_closed_forms():
    """g1, g2 of the series module == physics.md §2 (a-normalised)."""
    for lam in (0.1, 0.25, 0.5, 1.0, 1.4, 2.0, 4.0, 10.0):
        a, b = 1.0, lam
        cf = RR.closed_form_coefficients(a, b)
        for name in cf:
            g1, g2, _ = SERIES.g_terms(name, lam)
            ch, cl = cf[name]
            nrm = RR.norm(name[:2], a)
            assert g1 == pytest.approx(ch * 2 / (a + b) / nrm, rel=1e-10, abs=1e-12), (name, lam)
            assert g2 == pytest.approx(cl / nrm, rel=1e-10, abs=1e-12), (name, lam)


# physics.md §4 published O(1) constants.  They are 4-digit roundings of sums of about
# 100 far-field terms, so they carry a truncation error of up to ~1e-4 besides the
# rounding (docs/near_field_series.md): tolerance 1.5e-4.  X_M^11 at lambda = 2 is left
# out: 0.7704 is the 100-term partial sum (0.77039), the converged constant is 0.76947;
# tests/test_near_field_series.py::test_published_XM11_lambda2_is_a_truncation_value
# checks exactly that.
PUBLISHED = {1.0: {"XA11": 0.9954, "XA12": -0.3502, "YA11": 0.9983, "YA12": -0.2737, "YC11": 0.7028},
             2.0: {"XA11": 0.8082, "YB11": 0.4015, "YC11": 0.4841}}
PUBLISHED_TOL = 1.5e-4


def test_series_published_constants():
    """physics.md §4 published O(1) constants (4 digits)."""
    pub = PUBLISHED
    for lam, vals in pub.items():
        for name, v in vals.items():
            c = series_terms(name, lam)[2]
            assert c == pytest.approx(v, abs=PUBLISHED_TOL), (name, lam, c)


# ============================================================================ Part 2: kernels
def _core_pair(c, form, order, strain_correction=False, pair_only=False, mu=1.0, h_min=None):
    res = polylub.pair_lubrication(c["x1"], c["x2"], c["a"], c["b"], c["U1"], c["U2"], c["w1"], c["w2"],
                                   E=c["E"], Omega=c["Omega"], mu=mu, form=form, order=order,
                                   strain_correction=strain_correction, h_min=h_min, pair_only=pair_only)
    return RK.result_tuple(res)


def _ref_pair_fed_by_core(c, form, order, strain_correction=False, pair_only=False, mu=1.0, xi=None):
    if xi is None:
        xi = RK.geometric_xi(c["x1"], c["x2"], c["a"], c["b"])
    s = {k: float(v) for k, v in polylub.resistance(c["a"], c["b"], xi, order=order, pair_only=pair_only).items()}
    return RK.pair(form, c["x1"], c["x2"], c["a"], c["b"], c["U1"], c["U2"], c["w1"], c["w2"],
                   c["E"], c["Omega"], mu, s, strain_correction=strain_correction)


def _compare(core, ref, rtol, label):
    msgs = []
    for name, p, q in zip(RK.OUTPUT_NAMES, core, ref):
        assert p.shape == q.shape, (label, name, p.shape, q.shape)
        d = _max_rel(p, q)
        if not d <= rtol:
            msgs.append(f"{name}: max|core-ref|/max|ref| = {d:.3e}")
    assert not msgs, f"{label}: " + "; ".join(msgs)


KERNEL_CASES = [(form, order, sc, po)
                for form in ("full", "simplified", "ball_melrose")
                for order in ("leading", "log", "full")
                for sc in ((False, True) if form != "full" else (False,))
                for po in ((False, True) if order == "full" else (False,))]


@pytest.mark.parametrize("form,order,strain_correction,pair_only", KERNEL_CASES)
def test_pair_single_vs_reference(form, order, strain_correction, pair_only):
    rng = np.random.default_rng(31)
    for i in range(12):
        c = RK.random_pair(rng, equal=(form == "ball_melrose"))
        mu = 1.0 if i % 2 == 0 else 2.5
        core = _core_pair(c, form, order, strain_correction, pair_only, mu)
        ref = _ref_pair_fed_by_core(c, form, order, strain_correction, pair_only, mu)
        _compare(core, ref, 1e-12, f"{form}/{order}/sc={strain_correction}/po={pair_only} case {i} "
                                   f"a={c['a']:.4g} b={c['b']:.4g}")


@pytest.mark.parametrize("form,order,strain_correction,pair_only", KERNEL_CASES)
def test_pair_batched_vs_reference(form, order, strain_correction, pair_only):
    rng = np.random.default_rng(32)
    M = 6
    cs = [RK.random_pair(rng, equal=(form == "ball_melrose")) for _ in range(M)]
    batch = {k: np.array([c[k] for c in cs]) for k in cs[0]}
    res = polylub.pair_lubrication(batch["x1"], batch["x2"], batch["a"], batch["b"], batch["U1"], batch["U2"],
                                   batch["w1"], batch["w2"], E=batch["E"], Omega=batch["Omega"], mu=1.3,
                                   form=form, order=order, strain_correction=strain_correction,
                                   pair_only=pair_only)
    core = RK.result_tuple(res)
    for name, arr, shape in zip(RK.OUTPUT_NAMES, core, [(M, 3)] * 4 + [(M, 3, 3)] * 2):
        assert arr.shape == shape, (name, arr.shape)
    for m, c in enumerate(cs):
        ref = _ref_pair_fed_by_core(c, form, order, strain_correction, pair_only, 1.3)
        _compare(tuple(x[m] for x in core), ref, 1e-12, f"{form}/{order}/sc={strain_correction} batch row {m}")


@pytest.mark.parametrize("form", ["full", "simplified"])
def test_pair_batched_with_shared_scalars_and_single_E(form):
    """(M,3) positions with scalar a, b, a single (3,3) E and (3,) Omega broadcast over M."""
    rng = np.random.default_rng(33)
    M = 5
    a, b = 0.8, 2.1
    E = RK.random_sym_traceless(rng)
    Om = rng.normal(size=3)
    cs = []
    for _ in range(M):
        c = RK.random_pair(rng)
        n = (c["x2"] - c["x1"]) / np.linalg.norm(c["x2"] - c["x1"])
        c.update(a=a, b=b, E=E, Omega=Om, x2=c["x1"] + (a + b) * (1 + 0.02) * n)
        cs.append(c)
    stack = lambda k: np.array([c[k] for c in cs])
    res = polylub.pair_lubrication(stack("x1"), stack("x2"), a, b, stack("U1"), stack("U2"), stack("w1"),
                                   stack("w2"), E=E, Omega=Om, form=form, order="log", strain_correction=True)
    core = RK.result_tuple(res)
    for m, c in enumerate(cs):
        ref = _ref_pair_fed_by_core(c, form, "log", True)
        _compare(tuple(x[m] for x in core), ref, 1e-12, f"{form} broadcast row {m}")


@pytest.mark.parametrize("form", ["full", "simplified", "ball_melrose"])
@pytest.mark.parametrize("order", ["log", "full"])
def test_pair_tiny_gaps_vs_reference(form, order):
    """xi down to 1e-5: the core and the reference compute xi from the centres separately; one
    rounding of R is amplified by R/h in 1/h, so the tolerance here is 1e-9 instead of 1e-12."""
    rng = np.random.default_rng(34)
    for i in range(8):
        c = RK.random_pair(rng, xi_range=(1e-5, 1e-3), equal=(form == "ball_melrose"))
        core = _core_pair(c, form, order, strain_correction=(form != "full"))
        ref = _ref_pair_fed_by_core(c, form, order, strain_correction=(form != "full"))
        _compare(core, ref, 1e-9, f"{form}/{order} tiny gap case {i}")


@pytest.mark.parametrize("form", ["full", "simplified"])
def test_pair_h_min_floor(form):
    """h_min floors the dimensionless gap used in the scalars: xi -> max(xi, h_min); the strain
    correction keeps the geometric h (contract)."""
    rng = np.random.default_rng(35)
    for _ in range(4):
        c = RK.random_pair(rng, xi_range=(1e-4, 1e-3))
        xi = RK.geometric_xi(c["x1"], c["x2"], c["a"], c["b"])
        h_min = 0.01
        core = _core_pair(c, form, "log", strain_correction=(form == "simplified"), h_min=h_min)
        ref = _ref_pair_fed_by_core(c, form, "log", strain_correction=(form == "simplified"), xi=max(xi, h_min))
        _compare(core, ref, 1e-12, f"{form} h_min floor")
        # a floor below the gap changes nothing
        core2 = _core_pair(c, form, "log", strain_correction=(form == "simplified"), h_min=1e-6)
        ref2 = _ref_pair_fed_by_core(c, form, "log", strain_correction=(form == "simplified"))
        _compare(core2, ref2, 1e-9, f"{form} h_min inactive")


def test_pair_defaults_E_Omega_none():
    """E=None, Omega=None mean zero; default form simplified, order log."""
    rng = np.random.default_rng(36)
    c = RK.random_pair(rng)
    res = polylub.pair_lubrication(c["x1"], c["x2"], c["a"], c["b"], c["U1"], c["U2"], c["w1"], c["w2"])
    c0 = dict(c, E=np.zeros((3, 3)), Omega=np.zeros(3))
    ref = _ref_pair_fed_by_core(c0, "simplified", "log")
    _compare(RK.result_tuple(res), ref, 1e-12, "defaults")
    for form in ("full", "simplified"):
        res = polylub.pair_lubrication(c["x1"], c["x2"], c["a"], c["b"], c["U1"], c["U2"], c["w1"], c["w2"],
                                       form=form, order="log")
        _compare(RK.result_tuple(res), _ref_pair_fed_by_core(c0, form, "log"), 1e-12, f"{form} E=None")


# ============================================================================ Part 2: core's own table
def _core_near_field():
    names = list(polylub._core.near_field_names)
    cache = {}

    def nf(name, lam):
        if lam not in cache:
            cache[lam] = np.asarray(polylub._core.near_field_terms(np.array([float(lam)])))[0]
        return tuple(cache[lam][names.index(name)])
    return nf


@pytest.mark.parametrize("pair_only", [False, True])
def test_resistance_full_vs_reference_fed_with_core_table(pair_only):
    """Core-constant feed-back (stated): the reference is given the core's OWN table
    ``polylub._core.near_field_terms`` (g1, g2, c, g3 of the 11/12 functions, a-normalised) and
    builds the dimensional 11/12 blocks, the 21/22 blocks by exchange and pair_only itself.  This
    does not check the constants, only that ``polylub.resistance(order='full')`` is consistent
    with the core's table and with the contract's normalisation / exchange / pair_only rules."""
    nf = _core_near_field()
    bad = []
    for a, b, xi in RES_CASES:
        core = _core_res(a, b, xi, "full", pair_only=pair_only)
        ref = RR.resistance(a, b, xi, "full", near_field=nf, pair_only=pair_only)
        for k in RR.KEYS:
            if not abs(float(core[k]) - ref[k]) <= _scalar_tol(k, ref[k], a, b, 1e-12):
                bad.append(f"{k}(a={a},b={b},xi={xi}): core {float(core[k]):.6g} ref {ref[k]:.6g}")
    assert not bad, f"{len(bad)} mismatches, e.g. " + "; ".join(bad[:8])


def test_core_table_leading_log_coefficients_match_closed_forms():
    """g1, g2 of the core's table == physics.md §2 (a-normalised)."""
    nf = _core_near_field()
    bad = []
    for lam in (0.1, 0.5, 1.0, 1.4, 2.0, 10.0):
        cf = RR.closed_form_coefficients(1.0, lam)
        for name, (ch, cl) in cf.items():
            g1, g2, _, _ = nf(name, lam)
            nrm = RR.norm(name[:2], 1.0)
            e1, e2 = ch * 2 / (1 + lam) / nrm, cl / nrm
            if not (abs(g1 - e1) <= 1e-10 * abs(e1) + 1e-14 and abs(g2 - e2) <= 1e-10 * abs(e2) + 1e-14):
                bad.append(f"{name}(lam={lam}): (g1,g2)=({g1:.6g},{g2:.6g}) expected ({e1:.6g},{e2:.6g})")
    assert not bad, f"{len(bad)} mismatches, e.g. " + "; ".join(bad[:6])


def test_core_published_constants():
    """physics.md §4 published O(1) constants, read off polylub.resistance(order='full') as
    (full - log - g3 xi L)/norm at a tiny gap: the xi L term is < 1e-7 there, so this
    uses no core table."""
    pub = PUBLISHED
    xi = 1e-9
    bad = []
    for lam, vals in pub.items():
        full = _core_res(1.0, lam, xi, "full")
        log = RR.resistance(1.0, lam, xi, "log")
        for name, v in vals.items():
            c = (float(full[name]) - log[name]) / RR.norm(name[:2], 1.0)
            if not abs(c - v) <= PUBLISHED_TOL:
                bad.append(f"{name}(lam={lam}) constant {c:.5f}, published {v}")
    assert not bad, "; ".join(bad)
