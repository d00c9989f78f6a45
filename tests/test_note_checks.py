"""The note's own checks (Sec. IV), its scalar relations (Eqs. 46-58, 62 + physics.md §5
extras) and numerical demonstrations of the errata of physics.md §5, against polylub.

Every erratum demonstration computes the note-as-printed variant inside the test, shows that
it fails, and shows that the corrected variant passes on polylub's numbers.  The reference
kernel (tests/reference) is used only to evaluate the note-as-printed variants.
"""
from __future__ import annotations

import math
import pathlib
import sys

import numpy as np
import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from reference import ref_kernels as RK  # noqa: E402
from reference import ref_resistance as RR  # noqa: E402

import polylub  # noqa: E402

PI = math.pi
I3 = np.eye(3)
Z3 = np.zeros(3)
Z33 = np.zeros((3, 3))
GEOMS = [(1.0, 1.0, 1e-3), (1.0, 1.4, 1e-2), (0.7, 7.0, 1e-4), (2.0, 0.2, 0.05), (1.0, 0.1, 1e-3),
         (1.5, 4.0, 0.1), (1.0, 10.0, 3e-3)]


def res(a, b, xi, order="log", pair_only=False):
    return {k: float(v) for k, v in polylub.resistance(a, b, xi, order=order, pair_only=pair_only).items()}


def run(x1, x2, a, b, U1=Z3, U2=Z3, w1=Z3, w2=Z3, E=None, Omega=None, **kw):
    return RK.result_tuple(polylub.pair_lubrication(np.asarray(x1, float), np.asarray(x2, float), a, b,
                                                    np.asarray(U1, float), np.asarray(U2, float),
                                                    np.asarray(w1, float), np.asarray(w2, float),
                                                    E=E, Omega=Omega, **kw))


def close(p, q, rtol=1e-12, scale=None):
    p, q = np.asarray(p, float), np.asarray(q, float)
    s = scale if scale is not None else max(np.abs(p).max(), np.abs(q).max(), 1e-300)
    return float(np.abs(p - q).max()) <= rtol * s


def _cfg(rng, **kw):
    return RK.random_pair(rng, **kw)


# ============================================================================ §IV.A
@pytest.mark.parametrize("order", ["leading", "log"])
def test_equal_sphere_reduction_ball_melrose_equals_simplified(order):
    """§IV.A: at a = b, Eq. 25 + the §IV.A torques == Eqs. 12, 18, 22 (leading and log)."""
    rng = np.random.default_rng(101)
    for _ in range(10):
        c = _cfg(rng, equal=True, xi_range=(1e-4, 0.2))
        args = (c["x1"], c["x2"], c["a"], c["b"], c["U1"], c["U2"], c["w1"], c["w2"])
        bm = run(*args, E=c["E"], Omega=c["Omega"], form="ball_melrose", order=order)
        si = run(*args, E=c["E"], Omega=c["Omega"], form="simplified", order=order)
        for name, p, q in list(zip(RK.OUTPUT_NAMES, bm, si))[:4]:
            assert close(p, q), (name, order)


def test_ball_melrose_rejects_unequal_spheres():
    with pytest.raises(ValueError, match="b"):
        run([0, 0, 0], [0, 0, 2.5], 1.0, 1.4, form="ball_melrose")


@pytest.mark.parametrize("a,xi", [(1.0, 1e-3), (0.37, 0.05), (2.5, 1e-5)])
def test_three_halves_YC12_equal_spheres(a, xi):
    """§IV.A: 3 Y_C^12 / 2 = (3/5) pi a^3 ln(1/xi)."""
    assert 1.5 * res(a, a, xi)["YC12"] == pytest.approx(0.6 * PI * a ** 3 * math.log(1 / xi), rel=1e-12)


# ============================================================================ §IV.B, §IV.C
def _shear_geometry(a, b, xi, down):
    x1 = np.array([0.3, -0.2, 0.1])
    R = (a + b) * (1 + xi / 2)
    x2 = x1 + np.array([0.0, 0.0, -R if down else R])
    return x1, x2


@pytest.mark.parametrize("form", ["simplified", "full"])
@pytest.mark.parametrize("beta", [0.25, 1.0, 1.4, 3.0, 10.0])
def test_shearing_examples_eqs_26_33(form, beta):
    """Eqs. 26-33 with n = -z (sphere 2 below sphere 1, physics.md §5) at order log; and for
    n = +z Eqs. 28-31 (the coupling terms, odd in n) change sign while 26-27, 32-33 do not."""
    a, xi, U, om = 1.2, 1e-3, 0.7, 1.9
    b = a * beta
    L = math.log(1 / xi)
    s = res(a, b, xi)
    for down, sgn in ((True, 1.0), (False, -1.0)):
        x1, x2 = _shear_geometry(a, b, xi, down)
        F1, _, T1, _, _, _ = run(x1, x2, a, b, U1=[U, 0, 0], form=form, order="log")
        assert F1[0] == pytest.approx(-s["YA11"] * U, rel=1e-12)                          # Eq. 26
        assert F1[0] / (6 * PI * a * U) == pytest.approx(
            -4 * beta * (2 + beta + 2 * beta ** 2) / (15 * (1 + beta) ** 3) * L, rel=1e-12)  # Eq. 27
        assert T1[1] == pytest.approx(-sgn * s["YB11"] * U, rel=1e-12)                    # Eq. 28
        assert T1[1] / (8 * PI * a * a * U) == pytest.approx(
            sgn * beta * (4 + beta) / (10 * (1 + beta) ** 2) * L, rel=1e-12)              # Eq. 29
        assert np.abs(F1[1:]).max() <= 1e-12 * abs(F1[0])
        assert abs(T1[0]) + abs(T1[2]) <= 1e-12 * abs(T1[1])
        F1, _, T1, _, _, _ = run(x1, x2, a, b, w1=[0, om, 0], form=form, order="log")
        assert F1[0] == pytest.approx(-sgn * s["YB11"] * om, rel=1e-12)                   # Eq. 30
        assert F1[0] / (8 * PI * a * a * om) == pytest.approx(
            sgn * beta * (4 + beta) / (10 * (1 + beta) ** 2) * L, rel=1e-12)              # Eq. 31
        assert T1[1] == pytest.approx(-s["YC11"] * om, rel=1e-12)                         # Eq. 32
        assert T1[1] / (8 * PI * a ** 3 * om) == pytest.approx(-2 * beta / (5 * (1 + beta)) * L, rel=1e-12)  # 33


# ============================================================================ Eq. 39, §IV.D.1
@pytest.mark.parametrize("a,b,xi", GEOMS)
def test_eq39_closed_forms(a, b, xi):
    s = res(a, b, xi)
    L = math.log(1 / xi)
    k = 12 * PI * a * a * b * b / (5 * (a + b) ** 3) * L
    assert s["YB11"] + a * s["YA11"] == pytest.approx(k * (b - a), rel=1e-11, abs=1e-13 * a ** 2 * L)
    assert s["YB21"] + b * s["YA11"] == pytest.approx(k * (a - b), rel=1e-11, abs=1e-13 * a ** 2 * L)


def test_erratum_sec_IVD1_percentages():
    """§IV.D.1 (physics.md §5): at beta = 1.4 the rotational tangential force of lubricate/poly
    (-a Y_A w1 x n, -b Y_A w2 x n) errs by 11.5 % (w1) and 8.2 % (w2) relative to the LAMMPS
    values; the note's 11.2 % is wrong; the ratio is exactly beta; LAMMPS OVER-estimates the
    w1 term and UNDER-estimates the w2 term (the note says the opposite)."""
    a, b, xi = 1.0, 1.4, 1e-3
    s = res(a, b, xi)
    lam1, lam2 = -a * s["YA11"], -b * s["YA11"]          # LAMMPS coefficients of (w x n)
    cor1, cor2 = s["YB11"], s["YB21"]                     # correct coefficients (Eq. 12)
    e1 = abs(cor1 - lam1) / abs(lam1)
    e2 = abs(cor2 - lam2) / abs(lam2)
    assert round(100 * e1, 1) == 11.5 and round(100 * e1, 1) != 11.2
    assert round(100 * e2, 1) == 8.2
    assert e1 / e2 == pytest.approx(b / a, rel=1e-12)
    assert abs(lam1) > abs(cor1)   # over-estimate of the w1 term
    assert abs(lam2) < abs(cor2)   # under-estimate of the w2 term
    # the same through polylub's pair kernels: only w1 (then only w2) nonzero
    x1, x2 = np.zeros(3), np.array([0, 0, (a + b) * (1 + xi / 2)])
    for w, k_cor in (({"w1": [0, 1.0, 0]}, cor1), ({"w2": [0, 1.0, 0]}, cor2)):
        F1 = run(x1, x2, a, b, form="simplified", order="log", **w)[0]
        ez = np.array([0, 0, 1.0])
        assert F1 == pytest.approx(k_cor * np.cross([0, 1.0, 0], ez), rel=1e-12, abs=1e-12 * abs(k_cor))


# ============================================================================ relations
def _relations(s, a, b):
    """(label, lhs, rhs) for note Eqs. 46, 48, 49 (Y_C^12 = Y_C^21), 52, 54 (corrected labels),
    55-58 (corrected: with the omega factors), 62 and the three extra relations of
    physics.md §5."""
    r = []
    for f in ("XA", "YA"):
        r += [(f"{f}11=={f}22 (46)", s[f + "11"], s[f + "22"]), (f"{f}11==-{f}12 (46)", s[f + "11"], -s[f + "12"]),
              (f"{f}11==-{f}21 (46)", s[f + "11"], -s[f + "21"])]
    r += [("YB11==-YB12 (48)", s["YB11"], -s["YB12"]), ("YB21==-YB22 (48)", s["YB21"], -s["YB22"])]
    for f in ("XG", "YG"):
        r += [(f"{f}11==-{f}12 (52)", s[f + "11"], -s[f + "12"]), (f"{f}22==-{f}21 (52)", s[f + "22"], -s[f + "21"])]
    r += [
        ("YC11==4a/b YC12 (54)", s["YC11"], 4 * a / b * s["YC12"]),
        ("YC22==4b/a YC21 (54)", s["YC22"], 4 * b / a * s["YC21"]),
        ("YC11==a2/b2 YC22 (54)", s["YC11"], a * a / (b * b) * s["YC22"]),
        ("YC12==YC21 (54)", s["YC12"], s["YC21"]),
        ("XG11+XG21==(a+b)XA11 (54)", s["XG11"] + s["XG21"], (a + b) * s["XA11"]),
        ("YG11+YG21==(a+b)YA11/2 (54)", s["YG11"] + s["YG21"], (a + b) * s["YA11"] / 2),
        ("YB11+YB21==-(a+b)YA11 (54)", s["YB11"] + s["YB21"], -(a + b) * s["YA11"]),
        ("YC11+YC12==-(a+b)YB11 (54)", s["YC11"] + s["YC12"], -(a + b) * s["YB11"]),
        ("YC21+YC22==-(a+b)YB21 (54)", s["YC21"] + s["YC22"], -(a + b) * s["YB21"]),
        ("YC11+YC12==2(YH11+YH21) (54)", s["YC11"] + s["YC12"], 2 * (s["YH11"] + s["YH21"])),
        ("YC21+YC22==2(YH12+YH22) (54)", s["YC21"] + s["YC22"], 2 * (s["YH12"] + s["YH22"])),
        # Eq. 56: Y_B^11 - Y_B^21 = (1 - b(a+4b)/(a(4a+b))) Y_B^11
        ("YB11-YB21 (56)", s["YB11"] - s["YB21"], (1 - b * (a + 4 * b) / (a * (4 * a + b))) * s["YB11"]),
        # Eq. 57/58 (corrected): Y_C^11 - Y_C^12 = (4a/b - 1) Y_C^12, Y_C^21 - Y_C^22 = (1 - 4b/a) Y_C^21
        ("YC11-YC12 (57)", s["YC11"] - s["YC12"], (4 * a / b - 1) * s["YC12"]),
        ("YC21-YC22 (58)", s["YC21"] - s["YC22"], (1 - 4 * b / a) * s["YC21"]),
        ("XM11+XM12==2(a+b)XG11/3 (62)", s["XM11"] + s["XM12"], 2 * (a + b) * s["XG11"] / 3),
        ("YM11+YM12==(a+b)YG11 (62)", s["YM11"] + s["YM12"], (a + b) * s["YG11"]),
        ("YH11+YH12==(a+b)YG11 (62)", s["YH11"] + s["YH12"], (a + b) * s["YG11"]),
        ("XM21+XM22==2(a+b)XG21/3 (extra)", s["XM21"] + s["XM22"], 2 * (a + b) * s["XG21"] / 3),
        ("YM21+YM22==(a+b)YG21 (extra)", s["YM21"] + s["YM22"], (a + b) * s["YG21"]),
        ("YH21+YH22==(a+b)YG21 (extra)", s["YH21"] + s["YH22"], (a + b) * s["YG21"]),
    ]
    return r


def _rel_ok(lhs, rhs, s, a, b, rtol=1e-11):
    scale = max(abs(lhs), abs(rhs), 1e-14 * max(abs(v) for v in s.values()))
    return abs(lhs - rhs) <= rtol * scale


@pytest.mark.parametrize("order", ["leading", "log"])
@pytest.mark.parametrize("a,b,xi", GEOMS)
def test_relations_order_by_order(order, a, b, xi):
    """Eqs. 46-58 and 62 (+ the 3 extra relations) hold separately at order leading and log."""
    s = res(a, b, xi, order)
    bad = [(lab, lhs, rhs) for lab, lhs, rhs in _relations(s, a, b) if not _rel_ok(lhs, rhs, s, a, b)]
    assert not bad, bad


@pytest.mark.parametrize("a,b,xi", GEOMS)
def test_note_sec6_beta_forms_vs_core(a, b, xi):
    """Note Eqs. 45, 47, 49, 51 and 53 (labels corrected) == polylub at order log."""
    s = res(a, b, xi)
    for k, v in RR.note_sec6(a, b, xi, eq53="corrected").items():
        assert s[k] == pytest.approx(v, rel=1e-12), k


@pytest.mark.parametrize("a,b,xi", GEOMS)
def test_reciprocity_of_full_scalars_and_eq4_C_tilde(a, b, xi):
    """Eq. 4 erratum (C-tilde = C): reciprocity makes A^12 = (A^21)^T, C^12 = (C^21)^T and
    M^12_ijkl = M^21_klij, i.e. X_A^12 = X_A^21, ..., Z_M^12 = Z_M^21 at EVERY order (incl. the
    full-order constants).  Then C-tilde^pq = C^qp_ji = C^pq, so the tilde on C in Eq. 4 changes
    nothing numerically; the erratum is notational and cannot be demonstrated to fail."""
    for order in ("log", "full"):
        s = res(a, b, xi, order)
        for f in ("XA", "YA", "XC", "YC", "XM", "YM", "ZM"):
            assert s[f + "12"] == pytest.approx(s[f + "21"], rel=1e-10, abs=1e-14 * RR.norm(f, max(a, b))), (order, f)


# ============================================================================ note equivalences
@pytest.mark.parametrize("order", ["leading", "log"])
def test_equivalent_boxed_forms_13_19_23_24_75_80(order):
    """Eq. 13 == Eq. 12, Eq. 19 == Eq. 18, Eqs. 23, 24 == Eq. 22, Eq. 75 == Eq. 74 and the
    antisymmetric stress of Eqs. 78-80 (with the corrected sign of Eq. 80, line 2)."""
    rng = np.random.default_rng(102)
    for _ in range(8):
        c = _cfg(rng, xi_range=(1e-4, 0.2))
        a, b = c["a"], c["b"]
        n, R = RK.unit_normal(c["x1"], c["x2"])
        xi = RK.geometric_xi(c["x1"], c["x2"], a, b)
        s = res(a, b, xi, order)
        P = I3 - np.outer(n, n)
        F1, F2, T1, T2, S1, S2 = run(c["x1"], c["x2"], a, b, c["U1"], c["U2"], c["w1"], c["w2"],
                                     form="simplified", order=order)
        dU, w1, w2 = c["U2"] - c["U1"], c["w1"], c["w2"]
        A11 = s["XA11"] * np.outer(n, n) + s["YA11"] * P
        eq13 = A11 @ dU - (a + b) / 2 * s["YA11"] * np.cross(w1 + w2, n) \
            + (1 - b * (a + 4 * b) / (a * (4 * a + b))) * s["YB11"] * np.cross(w1 - w2, n) / 2
        eq19 = s["YB11"] * np.cross(dU, n) + (a + b) * s["YB11"] * P @ (w1 + w2) / 2 \
            + (1 - 4 * a / b) * s["YC12"] * P @ (w1 - w2) / 2
        eq23 = s["YB21"] * np.cross(dU, n) + (a + b) * s["YB21"] * P @ (w1 + w2) / 2 \
            - (1 - 4 * b / a) * s["YC21"] * P @ (w1 - w2) / 2
        k = b * (a + 4 * b) / (a * (4 * a + b))
        eq24 = k * s["YB11"] * np.cross(dU, n) + b * (a + b) * (a + 4 * b) / (2 * a * (b + 4 * a)) * s["YB11"] \
            * P @ (w1 + w2) - (1 - 4 * b / a) * s["YC12"] * P @ (w1 - w2) / 2
        scale = max(np.abs(F1).max(), 1e-300)
        assert close(F1, eq13, scale=scale) and close(F2, -eq13, scale=scale)
        if order == "log":
            assert close(T1, eq19) and close(T2, eq23) and close(T2, eq24)
        # Eq. 75: (S1 + S2)/(a+b) from X_A, Y_A, Y_B
        wB = s["YB11"] * w1 + s["YB21"] * w2
        eq75 = (a + b) * (s["XA11"] * (np.outer(n, n) - I3 / 3) * (n @ dU)
                          + s["YA11"] / 2 * (np.outer(n, P @ dU) + np.outer(P @ dU, n))
                          + (np.outer(np.cross(wB, n), n) + np.outer(n, np.cross(wB, n))) / 2)
        assert close(S1 + S2, eq75)
        # Eqs. 78-80: antisymmetric part of F1 n == -eps (T1+T2)/(2(a+b)) == Eq. 80 line 2 (P-term with -)
        anti = (np.outer(F1, n) - np.outer(n, F1)) / 2
        from_T = -np.einsum("ijk,k->ij", RK.EPS, T1 + T2) / (2 * (a + b))
        line2_cor = np.einsum("ijk,k->ij", RK.EPS, s["YA11"] * np.cross(dU, n) - P @ wB) / 2
        line2_printed = np.einsum("ijk,k->ij", RK.EPS, s["YA11"] * np.cross(dU, n) + P @ wB) / 2
        if order == "log":
            assert close(anti, from_T) and close(anti, line2_cor)
            assert not close(anti, line2_printed, rtol=1e-3)   # Eq. 80 line 2 as printed fails


# ============================================================================ errata demonstrations
@pytest.mark.parametrize("a,b,xi", [g for g in GEOMS if g[0] != g[1]])
def test_erratum_eq53_labels(a, b, xi):
    """Eq. 53 with its labels as printed (Y_H^21 <-> Y_H^22 swapped): the last two relations of
    Eq. 54 fail, Eq. 73 gives a wrong S2 (vs the full contraction), and the full torque picks up
    a spurious strain-driven part.  With the corrected labels (polylub) all pass."""
    s = res(a, b, xi)
    printed = dict(s)
    printed.update(RR.note_eq53_as_printed(a, b, xi))
    # the as-printed values are the corrected ones, swapped
    assert printed["YH21"] == pytest.approx(s["YH22"], rel=1e-12)
    assert printed["YH22"] == pytest.approx(s["YH21"], rel=1e-12)
    lhs1, lhs2 = s["YC11"] + s["YC12"], s["YC21"] + s["YC22"]
    assert lhs1 == pytest.approx(2 * (s["YH11"] + s["YH21"]), rel=1e-12)
    assert lhs2 == pytest.approx(2 * (s["YH12"] + s["YH22"]), rel=1e-12)
    assert abs(lhs1 - 2 * (printed["YH11"] + printed["YH21"])) > 1e-2 * abs(lhs1)
    assert abs(lhs2 - 2 * (printed["YH12"] + printed["YH22"])) > 1e-2 * abs(lhs2)

    rng = np.random.default_rng(103)
    n = rng.normal(size=3)
    n /= np.linalg.norm(n)
    x1 = np.zeros(3)
    x2 = (a + b) * (1 + xi / 2) * n
    w1, w2 = rng.normal(size=3), rng.normal(size=3)
    # S2 from Eq. 73 (rotation driven, E = Omega = 0) vs the full grand-resistance S2 (polylub)
    full = run(x1, x2, a, b, w1=w1, w2=w2, form="full", order="log")
    simp = run(x1, x2, a, b, w1=w1, w2=w2, form="simplified", order="log")
    assert close(simp[5], full[5])
    eq73_printed = RK.pair("simplified", x1, x2, a, b, Z3, Z3, w1, w2, None, None, 1.0, printed)[5]
    assert not close(eq73_printed, full[5], rtol=1e-2)
    # spurious strain-driven torque: full contraction with E only, at xi and xi/10.  The correct
    # one is Eq. 17's O(xi L) residual; the as-printed spurious part is O(L) (does not scale with xi).
    E = RK.random_sym_traceless(rng)
    e = np.cross(E @ n, n)
    sizes = {}
    for x in (xi, xi / 10):
        sx = res(a, b, x)
        px = dict(sx)
        px.update(RR.note_eq53_as_printed(a, b, x))
        y2 = (a + b) * (1 + x / 2) * n
        T_core = run(x1, y2, a, b, E=E, form="full", order="log")[2]
        T_printed = RK.pair("full", x1, y2, a, b, Z3, Z3, Z3, Z3, E, None, 1.0, px)[2]
        assert close(T_core, -0.5 * x * (a + b) * sx["YB11"] * e, rtol=1e-9)   # Eq. 17 (corrected)
        spurious = T_printed - T_core
        # the spurious part is -2 (YH21_printed - YH21) e, i.e. exactly the label swap
        assert close(spurious, -2 * (px["YH21"] - sx["YH21"]) * e)
        sizes[x] = (np.abs(T_core).max(), np.abs(spurious).max())
    Lr = math.log(10 / xi) / math.log(1 / xi)
    assert sizes[xi / 10][0] / sizes[xi][0] == pytest.approx(Lr / 10, rel=1e-6)   # O(xi L)
    assert sizes[xi / 10][1] / sizes[xi][1] == pytest.approx(Lr, rel=1e-6)        # O(L)
    assert sizes[xi / 10][1] > sizes[xi / 10][0]


def _eq7_eq15(s, n, dU, w1, w2, Om, E, v1, v2, sign_G):
    """F1 (Eq. 7) and F2 (Eq. 15) in component form; sign_G = -1 as printed, +1 corrected."""
    P = I3 - np.outer(n, n)
    A11 = s["XA11"] * np.outer(n, n) + s["YA11"] * P
    xg = (n @ E @ n) * n                                  # (n_j n_k - delta_jk/3) n_i E_jk
    yg = 2 * (E @ n) - 2 * (n @ E @ n) * n                # (n_j d_ki + n_k d_ji - 2 n_i n_j n_k) E_jk
    rot = np.cross(s["YB11"] * (Om - w1) + s["YB21"] * (Om - w2), n)  # eps_ijk (..)_j n_k
    F1 = A11 @ dU - rot + A11 @ (v1 - v2) + (s["XG11"] + s["XG21"]) * xg + (s["YG11"] + s["YG21"]) * yg
    F2 = -A11 @ dU + rot - A11 @ (v1 - v2) + sign_G * ((s["XG22"] + s["XG12"]) * xg + (s["YG22"] + s["YG12"]) * yg)
    return F1, F2


def test_erratum_eq15_G_signs():
    """Eq. 15 with the printed '-' on the two G lines gives F2 != -F1; with '+' F2 = -F1, and
    both Eq. 7 and the corrected Eq. 15 equal polylub's full contraction at order log."""
    rng = np.random.default_rng(104)
    for _ in range(5):
        c = _cfg(rng, xi_range=(1e-3, 0.1))
        a, b = c["a"], c["b"]
        n, _ = RK.unit_normal(c["x1"], c["x2"])
        xi = RK.geometric_xi(c["x1"], c["x2"], a, b)
        s = res(a, b, xi)
        E, Om = c["E"], c["Omega"]
        v1, v2 = RK.v_inf(c["x1"], E, Om), RK.v_inf(c["x2"], E, Om)
        dU = c["U2"] - c["U1"]
        F1, F2_cor = _eq7_eq15(s, n, dU, c["w1"], c["w2"], Om, E, v1, v2, +1)
        _, F2_pr = _eq7_eq15(s, n, dU, c["w1"], c["w2"], Om, E, v1, v2, -1)
        core = run(c["x1"], c["x2"], a, b, c["U1"], c["U2"], c["w1"], c["w2"], E=E, Omega=Om,
                   form="full", order="log")
        assert close(core[0], F1) and close(core[1], F2_cor) and close(F2_cor, -F1)
        assert not close(F2_pr, -F1, rtol=1e-3)


def test_erratum_eq17_strain_sign():
    """Eq. 17: with U = w = 0 the full torque at order log is exactly the left side of Eq. 17,
    = xi (a+b) Y_B^11 (P.Omega - eps_ijl n_k n_l E_jk)/2 (corrected); the printed '+' fails."""
    rng = np.random.default_rng(105)
    for _ in range(5):
        c = _cfg(rng, xi_range=(1e-3, 0.1))
        a, b = c["a"], c["b"]
        n, _ = RK.unit_normal(c["x1"], c["x2"])
        xi = RK.geometric_xi(c["x1"], c["x2"], a, b)
        s = res(a, b, xi)
        E, Om = c["E"], c["Omega"]
        P = I3 - np.outer(n, n)
        e = np.einsum("ijl,k,l,jk->i", RK.EPS, n, n, E)
        T1 = run(c["x1"], c["x2"], a, b, E=E, Omega=Om, form="full", order="log")[2]
        cor = xi * (a + b) * s["YB11"] * (P @ Om - e) / 2
        printed = xi * (a + b) * s["YB11"] * (e + P @ Om) / 2
        assert close(T1, cor, rtol=1e-10)
        assert not close(T1, printed, rtol=1e-3)


def test_erratum_eq11_index():
    """Eq. 11: the Omega terms of F1 combine to -Y_A^11 eps_ijk Omega_j n_k (a+b) xi/2 (index k on
    n; the printed 'Omega_j n_j' is not a well-formed vector and cannot be evaluated)."""
    rng = np.random.default_rng(106)
    for _ in range(5):
        c = _cfg(rng, xi_range=(1e-3, 0.1))
        a, b = c["a"], c["b"]
        n, _ = RK.unit_normal(c["x1"], c["x2"])
        xi = RK.geometric_xi(c["x1"], c["x2"], a, b)
        s = res(a, b, xi)
        F1 = run(c["x1"], c["x2"], a, b, Omega=c["Omega"], form="full", order="log")[0]
        assert close(F1, -s["YA11"] * np.cross(c["Omega"], n) * (a + b) * xi / 2, rtol=1e-10)


def test_erratum_sec_V_v_inf_convention():
    """Sec. V: v_j = E_jk x_k + eps_jlk Omega_l x_k (= E.x + Omega x x).  Simple shear
    v = gdot y e_x has E_xy = gdot/2 and Omega = (0, 0, -gdot/2) only with this convention; the
    printed eps_jkl Omega_l x_l (read as eps_jkl Omega_l x_k = x x Omega) gives the wrong sign.
    Through polylub: spheres moving with the affine flow at their centres (correct convention)
    feel a force independent of Omega; with the printed convention they do not."""
    gd = 0.8
    E = np.array([[0, gd / 2, 0], [gd / 2, 0, 0], [0, 0, 0]])
    Om = np.array([0, 0, -gd / 2])
    x = np.array([0.3, -1.1, 0.4])
    assert np.allclose(RK.v_inf(x, E, Om), [gd * x[1], 0, 0])
    assert not np.allclose(E @ x + np.cross(x, Om), [gd * x[1], 0, 0])
    a, b, xi = 1.0, 2.0, 1e-2
    x1 = np.array([0.1, 0.2, 0.3])
    n = np.array([1.0, 2.0, 2.0]) / 3
    x2 = x1 + (a + b) * (1 + xi / 2) * n
    E2 = RK.random_sym_traceless(np.random.default_rng(107))
    outs = {}
    for conv in ("correct", "printed"):
        for Om2 in (np.zeros(3), np.array([0.3, -0.7, 0.5])):
            vx = (lambda y: E2 @ y + np.cross(Om2, y)) if conv == "correct" else (lambda y: E2 @ y + np.cross(y, Om2))
            outs[conv, Om2.any()] = run(x1, x2, a, b, U1=vx(x1), U2=vx(x2), w1=Om2, w2=Om2, E=E2, Omega=Om2,
                                        form="full", order="log")[0]
    assert close(outs["correct", True], outs["correct", False], rtol=1e-10)
    assert not close(outs["printed", True], outs["printed", False], rtol=1e-3)


def test_erratum_eqs57_58_missing_omega_factors():
    """Eqs. 57-58: the second lines lack (w1 + w2) and (w1 - w2); as printed they are scalars
    independent of omega and cannot equal Y_C^11 w1 + Y_C^12 w2; with the factors they do."""
    rng = np.random.default_rng(108)
    for a, b, xi in GEOMS:
        s = res(a, b, xi)
        w1, w2 = rng.normal(size=3), rng.normal(size=3)
        lhs57 = s["YC11"] * w1 + s["YC12"] * w2
        lhs58 = s["YC21"] * w1 + s["YC22"] * w2
        cor57 = -(a + b) * s["YB11"] / 2 * (w1 + w2) + (4 * a / b - 1) * s["YC12"] / 2 * (w1 - w2)
        cor58 = -(a + b) * s["YB21"] / 2 * (w1 + w2) + (1 - 4 * b / a) * s["YC21"] / 2 * (w1 - w2)
        pr57 = -(a + b) * s["YB11"] / 2 + (4 * a / b - 1) * s["YC12"] / 2
        pr58 = -(a + b) * s["YB21"] / 2 + (1 - 4 * b / a) * s["YC21"] / 2
        assert close(lhs57, cor57) and close(lhs58, cor58)
        assert not close(lhs57, pr57 * np.ones(3), rtol=1e-3)
        assert not close(lhs58, pr58 * np.ones(3), rtol=1e-3)


def test_eq44_last_line():
    """Eq. 44 (last line; the middle line's indices are garbled): eps_ijk (v(x2)-v(x1))_j n_k =
    R (eps_ijk E_jm n_m n_k - P_ij Omega_j)."""
    rng = np.random.default_rng(109)
    for _ in range(5):
        E, Om = RK.random_sym_traceless(rng), rng.normal(size=3)
        x1 = rng.normal(size=3)
        n = rng.normal(size=3)
        n /= np.linalg.norm(n)
        R = 2.7
        x2 = x1 + R * n
        lhs = np.cross(RK.v_inf(x2, E, Om) - RK.v_inf(x1, E, Om), n)
        rhs = R * (np.cross(E @ n, n) - (I3 - np.outer(n, n)) @ Om)
        assert np.allclose(lhs, rhs, atol=1e-13)
