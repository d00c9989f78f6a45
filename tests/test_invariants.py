"""Invariants of polylub.pair_lubrication (hypothesis, bounded: the file runs in well under 60 s).

What each form must satisfy was derived from the note / physics.md (derivations in the
docstrings); F, T, S are exerted by the fluid on the particles, n points from 1 to 2.
"""
from __future__ import annotations

import math
import pathlib
import sys

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from reference import ref_kernels as RK  # noqa: E402

import polylub  # noqa: E402

I3 = np.eye(3)
Z3 = np.zeros(3)
SETTINGS = settings(max_examples=60, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])


# ---------------------------------------------------------------------------- strategies
@st.composite
def configs(draw, equal=False, log10_xi=(-4.0, -0.5), with_flow=True):
    seed = draw(st.integers(0, 2 ** 32 - 1))
    lb = 0.0 if equal else draw(st.floats(-1.0, 1.0))          # beta in [0.1, 10]
    lx = draw(st.floats(*log10_xi))
    rng = np.random.default_rng(seed)
    a = float(rng.uniform(0.5, 2.0))
    b = a if equal else a * 10.0 ** lb
    xi = 10.0 ** lx
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    x1 = rng.uniform(-1, 1, size=3)
    x2 = x1 + (a + b) * (1 + xi / 2) * n
    c = dict(x1=x1, x2=x2, a=a, b=b, U1=rng.normal(size=3), U2=rng.normal(size=3),
             w1=rng.normal(size=3), w2=rng.normal(size=3),
             E=RK.random_sym_traceless(rng) if with_flow else np.zeros((3, 3)),
             Omega=rng.normal(size=3) if with_flow else np.zeros(3), seed=seed)
    return c


def run(c, form, order, **kw):
    r = polylub.pair_lubrication(c["x1"], c["x2"], c["a"], c["b"], c["U1"], c["U2"], c["w1"], c["w2"],
                                 E=c["E"], Omega=c["Omega"], form=form, order=order, **kw)
    return RK.result_tuple(r)


def close(p, q, rtol=1e-11, scale=None):
    p, q = np.asarray(p, float), np.asarray(q, float)
    s = scale if scale is not None else max(np.abs(p).max(), np.abs(q).max(), 1e-300)
    return float(np.abs(p - q).max()) <= rtol * s


def geom(c):
    n, R = RK.unit_normal(c["x1"], c["x2"])
    return n, R, R - c["a"] - c["b"], RK.geometric_xi(c["x1"], c["x2"], c["a"], c["b"])


def scalars(c, order, pair_only=False):
    _, _, _, xi = geom(c)
    return {k: float(v) for k, v in polylub.resistance(c["a"], c["b"], xi, order=order, pair_only=pair_only).items()}


# ---------------------------------------------------------------------------- momentum balances
@SETTINGS
@given(c=configs(), order=st.sampled_from(["leading", "log"]), sc=st.booleans())
def test_F1_is_minus_F2_simplified(c, order, sc):
    F1, F2, *_ = run(c, "simplified", order, strain_correction=sc)
    assert close(F1, -F2, rtol=1e-14)


@SETTINGS
@given(c=configs(with_flow=False), order=st.sampled_from(["leading", "log"]))
def test_F1_is_minus_F2_full_without_flow(c, order):
    """A^21 = -A^11, A^22 = -A^12, Bt^2q = -Bt^1q at leading/log (Eqs. 46, 48) => F2 = -F1."""
    F1, F2, *_ = run(c, "full", order)
    assert close(F1, -F2, rtol=1e-12)


@SETTINGS
@given(c=configs(), order=st.sampled_from(["leading", "log"]), sc=st.booleans())
def test_simplified_torque_and_stresslet_sums(c, order, sc):
    """T1 + T2 = (a+b) n x F1 and S1 + S2 = (a+b)[sym(F1 n) - tr/3 I] (Eq. 75); with the strain
    correction too, since X_G^11 + X_G^21 = (a+b) X_A^11 carries it to S."""
    F1, F2, T1, T2, S1, S2 = run(c, "simplified", order, strain_correction=sc)
    n, *_ = geom(c)
    ab = c["a"] + c["b"]
    assert close(T1 + T2, ab * np.cross(n, F1), scale=ab * np.abs(F1).max() + np.abs(T1).max())
    assert close(S1 + S2, ab * RK.sym_traceless(np.outer(F1, n)), scale=ab * np.abs(F1).max())
    for S in (S1, S2):
        assert close(S, S.T, rtol=1e-14) and abs(np.trace(S)) <= 1e-12 * np.abs(S).max()


# ---------------------------------------------------------------------------- covariance / symmetry
def _floor(c, out):
    """Absolute floor for outputs that are pure round-off (e.g. torques at leading order, where
    F is parallel to n and T = a n x F ~ 1e-16 |F|): 1e-6 (a+b) max|F| * rtol 1e-9."""
    return 1e-6 * (c["a"] + c["b"]) * max(np.abs(out[0]).max(), np.abs(out[1]).max())


ALL_FORM_ORDERS = [("full", o) for o in ("leading", "log", "full")] + \
                  [("simplified", o) for o in ("leading", "log", "full")] + \
                  [("ball_melrose", o) for o in ("leading", "log", "full")] + \
                  [("lammps_poly", o) for o in ("leading", "log")] + \
                  [("lfdem", o) for o in ("leading", "log")]


@pytest.mark.parametrize("form,order", ALL_FORM_ORDERS)
@settings(max_examples=25, deadline=None, derandomize=True)
@given(data=st.data())
def test_rotation_covariance(form, order, data):
    """Rotate every input by a proper rotation Q: F, T -> Q F, Q T; S -> Q S Q^T."""
    c = data.draw(configs(equal=(form == "ball_melrose")))
    sc = data.draw(st.booleans()) if form in ("simplified", "ball_melrose") else False
    Q = RK.random_rotation(np.random.default_rng(c["seed"] + 1))
    cr = dict(c)
    for k in ("x1", "x2", "U1", "U2", "w1", "w2", "Omega"):
        cr[k] = Q @ c[k]
    cr["E"] = Q @ c["E"] @ Q.T
    out = run(c, form, order, strain_correction=sc)
    rot = run(cr, form, order, strain_correction=sc)
    expect = [Q @ v for v in out[:4]] + [Q @ S @ Q.T for S in out[4:]]
    floor = _floor(c, out)
    for name, p, q in zip(RK.OUTPUT_NAMES, rot, expect):
        assert close(p, q, rtol=1e-9, scale=max(np.abs(q).max(), floor)), (name, form, order)


SWAP_FORM_ORDERS = [("full", o) for o in ("leading", "log", "full")] + \
                   [("simplified", o) for o in ("leading", "log")] + \
                   [("ball_melrose", o) for o in ("leading", "log")] + \
                   [("lammps_poly", o) for o in ("leading", "log")] + \
                   [("lfdem", o) for o in ("leading", "log")]


@pytest.mark.parametrize("form,order", SWAP_FORM_ORDERS)
@settings(max_examples=25, deadline=None, derandomize=True)
@given(data=st.data())
def test_swap_symmetry(form, order, data):
    """Exchange spheres 1 <-> 2 (centres, radii, velocities): outputs exchange.
    Exact for "full" at every order (21/22 blocks are built by exchange).  "simplified" and
    "ball_melrose" use the relations Y_B^12 = -Y_B^11, Y_C^21 = Y_C^12, ... which hold only at
    leading/log, so at order "full" they are NOT swap-symmetric (not tested there)."""
    c = data.draw(configs(equal=(form == "ball_melrose")))
    sc = data.draw(st.booleans()) if form in ("simplified", "ball_melrose") else False
    cs = dict(c, x1=c["x2"], x2=c["x1"], a=c["b"], b=c["a"], U1=c["U2"], U2=c["U1"], w1=c["w2"], w2=c["w1"])
    out = run(c, form, order, strain_correction=sc)
    sw = run(cs, form, order, strain_correction=sc)
    floor = _floor(c, out)
    for name, p, q in zip(RK.OUTPUT_NAMES, sw, (out[1], out[0], out[3], out[2], out[5], out[4])):
        assert close(p, q, rtol=1e-9, scale=max(np.abs(q).max(), floor)), (name, form, order)


# ---------------------------------------------------------------------------- dissipation
def _dissipation(c, out):
    F1, F2, T1, T2, *_ = out
    return -(F1 @ c["U1"] + F2 @ c["U2"] + T1 @ c["w1"] + T2 @ c["w2"])


def _diss_scale(c, out):
    return sum(np.abs(v).max() for v in out[:4]) * max(np.abs(c[k]).max() for k in ("U1", "U2", "w1", "w2"))


@SETTINGS
@given(c=configs(log10_xi=(-4.0, -1.0), with_flow=False))
def test_dissipation_full_order_full_form(c):
    """order full, pair_only False, xi <= 0.1, E = Omega = 0: the rate of work done on the fluid
    -(F.U + T.w) summed over both spheres is >= 0 (the grand resistance matrix incl. the
    isolated-sphere drag is positive definite)."""
    out = run(c, "full", "full", pair_only=False)
    assert _dissipation(c, out) >= -1e-12 * _diss_scale(c, out)


@SETTINGS
@given(c=configs(log10_xi=(-4.0, -0.5)), sc=st.booleans())
def test_dissipation_log_simplified(c, sc):
    """order log, simplified: the quadratic form is the log-order lubrication dissipation,
    X_A (n.dU)^2 + a positive semi-definite tangential form (its null vector at R = a+b is the
    rigid rotation of the pair); E, Omega are ignored without the strain correction, so use
    sc=False with E, Omega arbitrary and sc=True with E = 0."""
    if sc:
        c = dict(c, E=np.zeros((3, 3)))
    out = run(c, "simplified", "log", strain_correction=sc)
    assert _dissipation(c, out) >= -1e-12 * _diss_scale(c, out)


# ---------------------------------------------------------------------------- rigid rotation / affine flow
def _rigid(c):
    Om = c["Omega"]
    return dict(c, E=np.zeros((3, 3)), U1=np.cross(Om, c["x1"]), U2=np.cross(Om, c["x2"]), w1=Om.copy(), w2=Om.copy())


@SETTINGS
@given(c=configs(), order=st.sampled_from(["leading", "log", "full"]), po=st.booleans())
def test_rigid_rotation_full_form_is_force_free(c, order, po):
    """Everything rigidly rotating with the fluid (U_i = Omega x x_i, w_i = Omega, E = 0): every
    driving term v_inf(x_q) - U_q, Omega - w_q and E of Eqs. 3, 4, 14, 20, 59, 72 vanishes, so
    F = T = S = 0 for the full form at every order and for pair_only either way."""
    r = _rigid(c)
    out = run(r, "full", order, pair_only=po)
    s = scalars(c, order, po)
    scale = max(abs(v) for v in s.values()) * (1 + np.abs(r["x1"]).max() + np.abs(r["x2"]).max()) \
        * np.abs(r["Omega"]).max()
    for name, v in zip(RK.OUTPUT_NAMES, out):
        assert np.abs(v).max() <= 1e-13 * scale, name


@SETTINGS
@given(c=configs(), order=st.sampled_from(["leading", "log"]), sc=st.booleans())
def test_rigid_rotation_simplified_form(c, order, sc):
    """Simplified form in rigid rotation (lab-frame velocities, dU = R Omega x n, w1 = w2 = Omega):
    with Eqs. 54, 62 the result is NOT zero but exactly the O(xi) residual
    F1 = h Y_A^11 Omega x n, T_p = -h Y_B^p1 P.Omega, S_p = h Y_G^p1 (s n + n s), s = Omega x n."""
    r = _rigid(c)
    n, R, h, _ = geom(c)
    s = scalars(c, order)
    P = I3 - np.outer(n, n)
    sv = np.cross(r["Omega"], n)
    F1, F2, T1, T2, S1, S2 = run(r, "simplified", order, strain_correction=sc)
    ref_scale = max(abs(s["YA11"]), abs(s["XA11"]) * h) * R * np.abs(r["Omega"]).max() + 1e-300
    assert close(F1, h * s["YA11"] * sv, rtol=1e-10, scale=ref_scale)
    assert close(F2, -F1, rtol=1e-14)
    tsc = (h * abs(s["XA11"]) * (c["a"] + c["b"]) + abs(s["YB11"]) + abs(s["YB21"]) + abs(s["YC11"]) + abs(s["YC22"])) * R * np.abs(r["Omega"]).max() + 1e-300
    assert close(T1, -h * s["YB11"] * (P @ r["Omega"]), rtol=1e-10, scale=tsc)
    assert close(T2, -h * s["YB21"] * (P @ r["Omega"]), rtol=1e-10, scale=tsc)
    ssc = (abs(s["YG11"]) + abs(s["YG21"]) + abs(s["YH11"]) + abs(s["YH22"])
           + h * (abs(s["XG11"]) + abs(s["XG21"]))) * R * np.abs(r["Omega"]).max() + 1e-300
    sym = np.outer(sv, n) + np.outer(n, sv)
    assert close(S1, h * s["YG11"] * sym, rtol=1e-10, scale=ssc)
    assert close(S2, h * s["YG21"] * sym, rtol=1e-10, scale=ssc)


def _affine(c, Omega=None):
    Om = c["Omega"] if Omega is None else Omega
    E = c["E"]
    return dict(c, Omega=Om, U1=E @ c["x1"] + np.cross(Om, c["x1"]), U2=E @ c["x2"] + np.cross(Om, c["x2"]),
                w1=Om.copy(), w2=Om.copy())


@SETTINGS
@given(c=configs(), order=st.sampled_from(["leading", "log", "full"]))
def test_affine_flow_full_form(c, order):
    """U_i = v_inf(x_i), w_i = Omega: the driving velocities vanish but E does not, so the full
    form gives F_p = (Gt^p1 + Gt^p2):E, T_p = (Ht^p1 + Ht^p2):E, S_p = (M^p1 + M^p2):E.
    These do NOT vanish (the contact points still approach/separate at ~ (a+b) E.n); they
    are independent of Omega and of a translation of the pair at any order.  At log order,
    with Eqs. 54, 62 and the extras, exactly
      F1 = -F2 = (a+b) A^11.E.n,  T_p = (a+b) Y_B^p1 (E.n) x n,
      S_p = (a+b)[X_G^p1 (nn - I/3)(n.E.n) + Y_G^p1 (n P.E.n + P.E.n n)]
    (the simplified formulas with dU = (a+b) E.n and w = 0)."""
    out = run(_affine(c), "full", order)
    out0 = run(_affine(c, Omega=np.zeros(3)), "full", order)
    d = np.random.default_rng(c["seed"] + 2).normal(size=3)
    shifted = _affine(dict(c, x1=c["x1"] + d, x2=c["x2"] + d))
    out_shift = run(shifted, "full", order)
    for name, p, q, r in zip(RK.OUTPUT_NAMES, out, out0, out_shift):
        assert close(p, q, rtol=1e-9), name
        assert close(p, r, rtol=1e-9), name
    if order == "full":
        return
    n, R, h, xi = geom(c)
    s = scalars(c, order)
    ab = c["a"] + c["b"]
    E = c["E"]
    En = E @ n
    P = I3 - np.outer(n, n)
    nEn = n @ En
    F1 = ab * (s["XA11"] * nEn * n + s["YA11"] * (P @ En))
    T1 = ab * s["YB11"] * np.cross(En, n)
    T2 = ab * s["YB21"] * np.cross(En, n)
    g = lambda X, Y: ab * (X * (np.outer(n, n) - I3 / 3) * nEn + Y * (np.outer(n, P @ En) + np.outer(P @ En, n)))
    expect = (F1, -F1, T1, T2, g(s["XG11"], s["YG11"]), g(s["XG21"], s["YG21"]))
    for name, p, q in zip(RK.OUTPUT_NAMES, out, expect):
        assert close(p, q, rtol=1e-9, scale=np.abs(q).max() + 1e-12 * np.abs(out[0]).max()), name
    # and it does not vanish: the squeeze part is (a+b) X_A^11 n.E.n ~ 1/xi
    assert abs(out[0] @ n) == pytest.approx(ab * s["XA11"] * abs(nEn), rel=1e-9)


@SETTINGS
@given(c=configs(), order=st.sampled_from(["leading", "log", "full"]), sc=st.booleans())
def test_simplified_zero_relative_motion(c, order, sc):
    """Simplified form with dU = 0 and w1 = w2 = 0: without the strain correction F = T = S = 0
    for any E, Omega; with it, only the squeeze terms survive:
    F1 = -F2 = -h X_A^11 (n.E.n) n, S_p = -h X_G^p1 (n.E.n)(nn - I/3), T = 0."""
    U = c["U1"]
    c0 = dict(c, U2=U.copy(), w1=np.zeros(3), w2=np.zeros(3))
    F1, F2, T1, T2, S1, S2 = run(c0, "simplified", order, strain_correction=sc)
    n, R, h, xi = geom(c)
    s = scalars(c, order)
    nEn = n @ c["E"] @ n
    f = -h * s["XA11"] * nEn * n if sc else np.zeros(3)
    sc1 = -h * s["XG11"] * nEn * (np.outer(n, n) - I3 / 3) if sc else np.zeros((3, 3))
    sc2 = -h * s["XG21"] * nEn * (np.outer(n, n) - I3 / 3) if sc else np.zeros((3, 3))
    scale = h * (abs(s["XA11"]) + abs(s["XG11"]) + abs(s["XG21"])) * np.abs(c["E"]).max() + 1e-300
    for p, q in ((F1, f), (F2, -f), (T1, np.zeros(3)), (T2, np.zeros(3)), (S1, sc1), (S2, sc2)):
        assert close(p, q, rtol=1e-11, scale=scale)


# ---------------------------------------------------------------------------- O(xi) convergence
CONV_BETAS = (0.1, 0.25, 0.6, 1.0, 1.7, 4.0, 10.0)
CONV_XIS = np.logspace(-1, -4, 13)


def _conv_runs(beta, seed):
    """log-order full & simplified(strain_correction) along a sequence of gaps, same n, U, w, E, Omega."""
    rng = np.random.default_rng(seed)
    a = 1.0
    b = beta
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    base = dict(a=a, b=b, U1=rng.normal(size=3), U2=rng.normal(size=3), w1=rng.normal(size=3),
                w2=rng.normal(size=3), E=RK.random_sym_traceless(rng), Omega=rng.normal(size=3))
    x1 = rng.uniform(-1, 1, size=3)
    rows = []
    for xi in CONV_XIS:
        c = dict(base, x1=x1, x2=x1 + (a + b) * (1 + xi / 2) * n)
        full = run(c, "full", "log")
        simp = run(c, "simplified", "log", strain_correction=True)
        full_lead = run(c, "full", "leading")
        c0 = dict(c, E=np.zeros((3, 3)), Omega=np.zeros(3))
        vel_log = [p - q for p, q in zip(run(c0, "full", "log"), run(c0, "full", "leading"))]
        rows.append((xi, full, simp, full_lead, vel_log))
    return rows


def _slope(xs, ys):
    return float(np.polyfit(np.log(xs), np.log(ys), 1)[0])


@pytest.mark.parametrize("beta", CONV_BETAS)
def test_simplified_converges_to_full_like_xi(beta):
    """simplified (strain_correction=True) vs full at order log, E, Omega != 0, xi = 1e-1 .. 1e-4.

    Design of the measure.  At leading order the two agree exactly (the strain correction keeps
    the O(1) squeeze term of Eqs. 9, 70).  At log order full - simplified is h times the
    log-order Y scalars times (E, Omega): e.g. -h Y_A^11 (P.E.n + Omega x n) for F1 (Eqs. 10-11)
    and h Y_B^11 (P.Omega - (E.n) x n) for T1 (Eq. 17 corrected): O(xi ln(1/xi)).
    Dividing by |full| would mix in the 1/xi squeeze force (slope ~2 for F, S but ~1 for T),
    so each output's residual is divided by what it multiplies: the ln(1/xi) part of the
    full result driven by the same velocities, |full_log - full_leading| with E = Omega = 0,
    which is exactly L * (xi-independent).  The ratio is then exactly proportional to xi, and the
    fitted slope must be 1 (an O(1) slip, e.g. a missing strain term, would give slope ~0.1-0.3;
    a wrong O(L) term slope 0).

    A secondary measure, |full - simplified| / |full_log - full_leading| with the flow on (the
    log part of the full result itself, which also contains the h-terms), is reported and must
    be within 0.15 of 1: on these configurations its slopes range 0.93-1.03."""
    rows = _conv_runs(beta, seed=int(beta * 1000) + 7)
    xis = np.array([r[0] for r in rows])
    primary, secondary = [], []
    for xi, full, simp, lead, vel in rows:
        primary.append([np.abs(p - q).max() / np.abs(v).max() for p, q, v in zip(full, simp, vel)])
        secondary.append([np.linalg.norm(p - q) / np.linalg.norm(p - l) for p, q, l in zip(full, simp, lead)])
    primary, secondary = np.array(primary), np.array(secondary)
    # F2 = -F1 in both forms, so its residual is F1's; all six outputs have a nonzero residual
    for k, name in enumerate(RK.OUTPUT_NAMES):
        s1 = _slope(xis, primary[:, k])
        s2 = _slope(xis, secondary[:, k])
        assert abs(s1 - 1) < 0.1, f"{name} beta={beta}: primary slope {s1:.4f}, ratios {primary[:, k]}"
        assert abs(s2 - 1) < 0.15, f"{name} beta={beta}: secondary slope {s2:.4f}"
    # and the residual is small in absolute terms at xi = 1e-4
    assert primary[-1].max() < 1e-2


@pytest.mark.parametrize("beta", (0.3, 2.0))
def test_simplified_equals_full_at_leading_order_with_flow(beta):
    """At order leading, with E, Omega != 0, simplified(strain_correction) == full exactly
    (Eq. 9 and Eq. 70 keep their O(1) squeeze terms through the correction)."""
    rng = np.random.default_rng(5)
    c = RK.random_pair(rng, beta_range=(beta, beta))
    full = run(c, "full", "leading")
    simp = run(c, "simplified", "leading", strain_correction=True)
    for name, p, q in zip(RK.OUTPUT_NAMES, full, simp):
        assert close(p, q, rtol=1e-12, scale=np.abs(full[0]).max() * (c["a"] + c["b"])), name


# ---------------------------------------------------------------------------- bad input
def _good():
    return dict(x1=np.zeros(3), x2=np.array([0, 0, 2.5]), a=1.0, b=1.4, U1=np.ones(3), U2=np.zeros(3),
                w1=np.zeros(3), w2=np.zeros(3))


def _call(**over):
    kw = dict(_good())
    kw.update(over)
    pos = [kw.pop(k) for k in ("x1", "x2", "a", "b", "U1", "U2", "w1", "w2")]
    return polylub.pair_lubrication(*pos, **kw)


@pytest.mark.parametrize("over,pattern", [
    (dict(a=0.0), r"\ba\b"),
    (dict(a=-1.0), r"\ba\b"),
    (dict(b=float("nan")), r"\bb\b"),
    (dict(b=-0.5), r"\bb\b"),
    (dict(E=np.array([[0, 1.0, 0], [0, 0, 0], [0, 0, 0]])), r"\bE\b"),
    (dict(E=np.diag([1.0, 1.0, 1.0])), r"\bE\b"),
    (dict(E=np.diag([1.0, -0.5, -0.5 + 1e-6])), r"\bE\b"),
    (dict(form="stokesian"), r"form"),
    (dict(order="cubic"), r"order"),
    (dict(x2=np.array([0, 0, 2.3])), r"x2|gap"),
    (dict(x2=np.array([0, 0, 2.4])), r"x2|gap"),
    (dict(form="lammps_poly", order="full"), r"order|lammps"),
    (dict(form="ball_melrose"), r"\bb\b"),
    (dict(U1=np.array([np.nan, 0, 0])), r"U1"),
    (dict(Omega=np.array([np.inf, 0, 0])), r"Omega"),
])
def test_bad_input_raises_value_error_naming_argument(over, pattern):
    with pytest.raises(ValueError, match=pattern):
        _call(**over)


def test_overlap_allowed_with_h_min():
    """An overlapping pair with the floor regularisation is the pair at the floored gap xi = h_min (the scalars
    see max(xi, h_min), the geometry is the true one, and this motion has no affine part)."""
    h_min = 1e-3
    over = RK.result_tuple(_call(x2=np.array([0, 0, 2.3]), h_min=h_min))
    at = RK.result_tuple(_call(x2=np.array([0, 0, 2.4 * (1.0 + 0.5 * h_min)]), h_min=h_min))
    assert all(np.all(np.isfinite(v)) for v in over)
    for u, v in zip(over, at):
        np.testing.assert_allclose(u, v, rtol=1e-12, atol=1e-12 * np.max(np.abs(at[0])))
    assert np.linalg.norm(over[0]) > 100.0  # the near-contact X_A ~ 1/xi resistance of U1 = (1, 1, 1)


@pytest.mark.parametrize("over,pattern", [
    (dict(a=0.0), r"\ba\b"), (dict(b=float("nan")), r"\bb\b"), (dict(xi=-1e-3), r"xi"),
    (dict(order="cubic"), r"order")])
def test_resistance_bad_input(over, pattern):
    kw = dict(a=1.0, b=2.0, xi=1e-2, order="log")
    kw.update(over)
    with pytest.raises(ValueError, match=pattern):
        polylub.resistance(kw.pop("a"), kw.pop("b"), kw.pop("xi"), **kw)
