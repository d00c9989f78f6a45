"""Tests of the order="full" near-field terms (g1, g2, c, g3).

(a) published constants (Jeffrey & Onishi 1984 via physics.md section 4) and
    values derived from Townsend's published near-field data;
(b) the C++ table (include/polylub/near_field.hpp) against the series values
    in tests/data/near_field_reference.json, to 1e-8;
(c) g1, g2 against the closed forms of physics.md section 2;
plus independent checks: exchange symmetry of the 12 constants, the exact
X_C (rotlet images), and the far-field coefficients approaching the g's.
"""
import json
import math
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

from reference.exact_two_sphere import rotlet_images

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "series"))
import resistance_series as rs  # noqa: E402

REF_PATH = os.path.join(ROOT, "tests", "data", "near_field_reference.json")
NAMES = rs.NAMES
PI = math.pi


@pytest.fixture(scope="module")
def ref():
    with open(REF_PATH) as f:
        return json.load(f)


def ref_at(ref, name, lam):
    lams = ref["lambda"]
    i = min(range(len(lams)), key=lambda j: abs(math.log(lams[j] / lam)))
    assert abs(lams[i] / lam - 1) < 1e-12, f"lambda {lam} not in the reference file"
    return ref["terms"][name][i], ref["uncertainty"][name][i]


# ---------------------------------------------------------------- (a) published
# Jeffrey & Onishi 1984 tables (4 decimals), as quoted in physics.md section 4,
# in our normalisation (equal to J&O's at lambda = 1; for lambda = 2 only 11
# functions are quoted, whose normalisation is the same in both).
# The literature sums about 100 far-field terms; the converged series moves
# some values by up to 1.2e-4, so the tolerance is 0.5e-4 (rounding) + 1e-4.
PUBLISHED = [
    ("XA11", 1.0, 0.9954), ("XA12", 1.0, -0.3502), ("YA11", 1.0, 0.9983),
    ("YA12", 1.0, -0.2737), ("YC11", 1.0, 0.7028),
    ("XA11", 2.0, 0.8082), ("YB11", 2.0, 0.4015), ("YC11", 2.0, 0.4841),
]


@pytest.mark.parametrize("name,lam,value", PUBLISHED)
def test_published_constants(ref, name, lam, value):
    t, err = ref_at(ref, name, lam)
    assert abs(t[2] - value) <= 0.5e-4 + 1e-4 + err, (name, lam, t[2], value)


def test_published_XM11_lambda2_is_a_truncation_value(ref):
    """physics.md quotes X_M^11(lambda=2) = 0.7704.  The converged series gives
    0.7694-0.7695; the 100-term partial sum gives 0.7705.  We keep the
    converged value and check that the published one is the short sum."""
    t, err = ref_at(ref, "XM11", 2.0)
    assert abs(t[2] - 0.7695) < 3e-4
    c100, _ = rs.constant("XM11", 2.0, K=100, method="raw")
    assert abs(c100 - 0.7704) < 1.5e-4


# Townsend's published near-field data (Pecnut/stokesian-dynamics,
# find_resistance_scalars/scalars_general_resistance_nearfield.txt, 2023),
# lambda = 1, s' = 2.00001 (xi = 1e-5), printed to 9 significant digits, in the
# same normalisation as ours.  c = value - g1/xi - g2 L - g3 xi L; the values
# there are 100- to 200-term sums, hence the 3e-4 tolerance.
TOWNSEND_XI = 1e-5
TOWNSEND_L1 = {
    "XA11": 2.50035858e+04, "YA11": 2.91713802e+00, "YB11": -2.63932618e+00,
    "XC11": 1.05178540e+00, "YC11": 3.00544095e+00, "XG11": 3.75034164e+04,
    "YG11": 1.29796550e+00, "YH11": 2.13819451e-01, "XM11": 1.50022711e+04,
    "YM11": 2.26622491e+00, "ZM11": 1.02508837e+00,
    "XA12": -2.50029406e+04, "YA12": -2.19247292e+00, "YB12": 2.87662308e+00,
    "XC12": -1.50242722e-01, "YC12": 5.48189445e-01, "XG12": -3.75036901e+04,
    "YG12": -1.33662228e+00, "YH12": 1.12200876e+00, "XM12": 1.50014088e+04,
    "YM12": 1.37821769e-01, "ZM12": -7.23020227e-02,
}


# number of far-field terms behind Townsend's values (his script sums m <= 100,
# 130 for YM, 150/199 for ZM11/ZM12)
TOWNSEND_N = {"YM11": 130, "YM12": 130, "ZM11": 150, "ZM12": 199}


@pytest.mark.parametrize("name", NAMES)
def test_townsend_data_lambda1(ref, name):
    """Our partial sum with Townsend's number of terms reproduces his data to
    its printed digits (a check of the same equations, implemented
    independently); the converged value differs from it by the truncation."""
    t, err = ref_at(ref, name, 1.0)
    g1, g2, c, g3 = t
    xi = TOWNSEND_XI
    L = math.log(1 / xi)
    c_data = TOWNSEND_L1[name] - g1 / xi - g2 * L - g3 * xi * L
    digits = abs(TOWNSEND_L1[name]) * 5e-9
    c_short, _ = rs.constant(name, 1.0, K=TOWNSEND_N.get(name, 100), method="raw")
    assert abs(c_short - c_data) <= 3e-5 + digits, (name, c_short, c_data)
    assert abs(c - c_data) <= 1e-3, (name, c, c_data)


# ------------------------------------------------------- (c) closed forms g1, g2
def physics_md(name, a, b):
    """(coefficient of 1/h, coefficient of L) of the dimensional scalar, physics.md section 2."""
    s = a + b
    XA = (6 * PI * (a * b / s) ** 2, 6 * PI / 5 * a * b * (a * a + 7 * a * b + b * b) / s ** 3)
    YA = (0.0, 8 * PI / 5 * a * b * (2 * a * a + a * b + 2 * b * b) / s ** 3)
    YB = (0.0, -4 * PI / 5 * a * a * b * (4 * a + b) / s ** 2)
    XG = (6 * PI * a ** 3 * b ** 2 / s ** 2, 6 * PI / 5 * a * a * b * (a * a + 12 * a * b - 4 * b * b) / s ** 3)
    YG = (0.0, 2 * PI / 5 * a * a * b * (4 * a * a - a * b + 7 * b * b) / s ** 3)
    neg = lambda t: (-t[0], -t[1])
    table = {
        "XA11": XA, "XA12": neg(XA), "YA11": YA, "YA12": neg(YA),
        "YB11": YB, "YB12": neg(YB),
        "XC11": (0.0, 0.0), "XC12": (0.0, 0.0),
        "YC11": (0.0, 16 * PI / 5 * a ** 3 * b / s),
        "YC12": (0.0, 4 * PI / 5 * a * a * b * b / s),
        "XG11": XG, "XG12": neg(XG), "YG11": YG, "YG12": neg(YG),
        "YH11": (0.0, 4 * PI / 5 * a ** 3 * b * (2 * a - b) / s ** 2),
        "YH12": (0.0, 2 * PI / 5 * a * a * b * b * (a + 7 * b) / s ** 2),
        "XM11": (4 * PI * a ** 4 * b * b / s ** 2, 4 * PI / 5 * a ** 3 * b * (a * a + 17 * a * b - 9 * b * b) / s ** 3),
        "XM12": (4 * PI * a ** 3 * b ** 3 / s ** 2, 4 * PI / 5 * a * a * b * b * (-4 * a * a + 17 * a * b - 4 * b * b) / s ** 3),
        "YM11": (0.0, 8 * PI / 5 * a ** 3 * b * (a * a - a * b + 4 * b * b) / s ** 3),
        "YM12": (0.0, 2 * PI / 5 * a * a * b * b * (7 * a * a - 10 * a * b + 7 * b * b) / s ** 3),
        "ZM11": (0.0, 0.0), "ZM12": (0.0, 0.0),
    }
    return table[name]


def norm(name, a):
    return {"A": 6 * PI * a, "B": 4 * PI * a ** 2, "G": 4 * PI * a ** 2, "C": 8 * PI * a ** 3,
            "H": 8 * PI * a ** 3, "M": 20 / 3 * PI * a ** 3}[name[1]]


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("a,b", [(1.0, 1.0), (1.0, 2.0), (1.0, 0.25), (0.7, 4.9), (2.0, 0.02)])
def test_g1_g2_match_physics_md(name, a, b):
    lam = b / a
    g1, g2, g3 = rs.g_terms(name, lam)
    inv_h, logc = physics_md(name, a, b)
    # g1/xi = g1 (a+b)/(2h)  ->  coefficient of 1/h is norm * g1 * (a+b)/2
    assert norm(name, a) * g1 * (a + b) / 2 == pytest.approx(inv_h, rel=1e-13, abs=1e-13)
    assert norm(name, a) * g2 == pytest.approx(logc, rel=1e-13, abs=1e-13)


def test_exchange_forms_physics_md():
    """The 21/22 rows of physics.md section 2 follow from our 11/12 at 1/lambda."""
    a, b = 1.0, 2.5
    s = a + b
    # Y_H^21(a,b) = + Y_H^12(b,a) = 8 pi b^3 g2_YH12(a/b)
    assert 8 * PI * b ** 3 * rs.g_terms("YH12", a / b)[1] == pytest.approx(
        2 * PI / 5 * a * a * b * b * (b + 7 * a) / s ** 2, rel=1e-13)
    # Y_H^22(a,b) = Y_H^11(b,a)
    assert 8 * PI * b ** 3 * rs.g_terms("YH11", a / b)[1] == pytest.approx(
        4 * PI / 5 * a * b ** 3 * (2 * b - a) / s ** 2, rel=1e-13)
    # Y_B^21(a,b) = -Y_B^12(b,a)
    assert -4 * PI * b ** 2 * rs.g_terms("YB12", a / b)[1] == pytest.approx(
        -4 * PI / 5 * a * b * b * (a + 4 * b) / s ** 2, rel=1e-13)
    # X_G^21(a,b) = -X_G^12(b,a)
    g1, g2, _ = rs.g_terms("XG12", a / b)
    assert -4 * PI * b ** 2 * g2 == pytest.approx(
        6 * PI / 5 * a * b * b * (b * b + 12 * a * b - 4 * a * a) / s ** 3, rel=1e-13)
    assert -4 * PI * b ** 2 * g1 * s / 2 == pytest.approx(6 * PI * a * a * b ** 3 / s ** 2, rel=1e-13)


# --------------------------------------------------- (b) the C++ table vs series
@pytest.fixture(scope="module")
def cpp_values(tmp_path_factory, ref):
    gxx = shutil.which("g++")
    if gxx is None:
        pytest.skip("g++ not available")
    d = tmp_path_factory.mktemp("nf")
    src = d / "drv.cpp"
    src.write_text(r"""
#include <polylub/near_field.hpp>
#include <cstdio>
int main() {
  double lam;
  while (std::scanf("%lf", &lam) == 1) {
    polylub::near_field::Terms all[22];
    polylub::near_field::all_terms(lam, all);
    for (int i = 0; i < 22; ++i) {
      polylub::near_field::Terms t = polylub::near_field::terms(
          static_cast<polylub::near_field::Fn>(i), lam);
      std::printf("%d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", i,
                  t.g1, t.g2, t.c, t.g3, all[i].g1, all[i].g2, all[i].c, all[i].g3);
    }
  }
  return 0;
}
""")
    exe = d / "drv"
    subprocess.run([gxx, "-std=c++17", "-O2", "-Wall", "-Wextra", "-Werror", "-I",
                    os.path.join(ROOT, "include"), str(src), "-o", str(exe)], check=True)
    extra = [0.3, 2.5, 7.0, 0.05]
    extra += [1 / x for x in extra]
    lams = list(ref["lambda"]) + extra
    out = subprocess.run([str(exe)], input="\n".join(f"{x!r}" for x in lams), capture_output=True,
                         text=True, check=True).stdout.split("\n")
    vals = {}
    rows = [r.split() for r in out if r.strip()]
    assert len(rows) == 22 * len(lams)
    for j, lam in enumerate(lams):
        for i in range(22):
            r = rows[22 * j + i]
            assert int(r[0]) == i
            single = [float(x) for x in r[1:5]]
            batch = [float(x) for x in r[5:9]]
            assert single == batch
            vals[(NAMES[i], lam)] = single
    return vals


def local_scale(ref, name, j):
    lams = ref["lambda"]
    cs = [abs(t[2]) for t in ref["terms"][name]]
    return max(cs[k] for k in range(len(lams)) if abs(math.log(lams[k] / lams[j])) <= 0.6)


@pytest.mark.parametrize("name", NAMES)
def test_cpp_table_vs_series(ref, cpp_values, name):
    worst = 0.0
    for j, lam in enumerate(ref["lambda"]):
        g1, g2, c, g3 = ref["terms"][name][j]
        t = cpp_values[(name, lam)]
        for x, y in ((t[0], g1), (t[1], g2), (t[3], g3)):
            assert x == pytest.approx(y, rel=1e-13, abs=1e-15)
        err = abs(t[2] - c) / max(abs(c), local_scale(ref, name, j))
        worst = max(worst, err)
    assert worst < 1e-8, (name, worst)


@pytest.mark.parametrize("name,power", [("XA12", 1), ("YA12", 1), ("XC12", 3), ("YC12", 3),
                                        ("XM12", 3), ("YM12", 3), ("ZM12", 3)])
@pytest.mark.parametrize("lam", [0.3, 2.5, 7.0, 0.05])
def test_exchange_symmetry_of_12_constants(cpp_values, name, power, lam):
    """A, C, M are even in n and symmetric: f^12(a,b) = f^21(a,b) = f^12(b,a), so in
    our normalisation c12(lambda) = lambda^p c12(1/lambda), p = 1 (A), 3 (C, M)."""
    inv = 1 / lam
    assert (name, inv) in cpp_values, "the driver evaluates every lambda's reciprocal"
    c, cinv = cpp_values[(name, lam)][2], cpp_values[(name, inv)][2]
    assert c == pytest.approx(lam ** power * cinv, rel=1e-7)


# ------------------------------------------------------- independent X_C check


@pytest.mark.parametrize("lam", [0.25, 1.0, 2.0, 10.0])
def test_xc_against_rotlet_images(lam):
    c11, c12 = rs.constant("XC11", lam)[0], rs.constant("XC12", lam)[0]
    xis = (1e-5, 1e-6)
    vals = [rotlet_images(lam, xi) for xi in xis]
    g3 = rs.g_terms("XC11", lam)[2]
    # f(xi) - c = g3 xi L + c1 xi: two gaps give g3 and c
    for k, g3k in ((0, g3), (1, -g3)):
        f1, f2 = vals[0][k], vals[1][k]
        (x1, x2), (L1, L2) = xis, (math.log(1 / xis[0]), math.log(1 / xis[1]))
        # solve f = c + g3 x L + c1 x for (c, g3, c1) with a third point
        f3 = rotlet_images(lam, 1e-4)[k]
        A = np.array([[1, x1 * L1, x1], [1, x2 * L2, x2], [1, 1e-4 * math.log(1e4), 1e-4]])
        c_est, g3_est, _ = np.linalg.solve(A, [f1, f2, f3])
        assert c_est == pytest.approx(c11 if k == 0 else c12, abs=2e-7 * (1 + lam))
        assert g3_est == pytest.approx(g3k, rel=2e-2)


# ----------------------------------------- far-field coefficients vs g1, g2, g3
@pytest.mark.parametrize("name", [n for n in NAMES if not n.startswith("XC")])
@pytest.mark.parametrize("lam", [0.5, 1.0, 3.0])
def test_partial_sums_are_stable(name, lam):
    """A direct test that the recurrences and the closed forms belong together:
    an error d in g1, g2 or g3 would make the partial sums of the constant
    drift by about d (N2 - N1), d ln(N2/N1) or 4 d (1/N1 - 1/N2)/2 between
    N1 = 100 and N2 = 160."""
    K = 160
    A, base, m, r = rs._residuals(name, lam, K)
    S = A * (base + np.cumsum(r.astype(float)))
    s100 = S[m <= 100][-1]
    s160 = S[-1]
    assert abs(s160 - s100) < 2e-3 * max(1.0, abs(s160)), (name, lam, s100, s160)


@pytest.mark.parametrize("lam", [0.3, 1.0, 1.4, 4.0])
def test_g3_matches_lammps_xi_log_terms(lam):
    """physics.md section 6 quotes the h' ln(1/h') terms of LAMMPS lubricate/poly
    (h' = h/a, so xi = 2h'/(1+lam)): they are 2 g3/(1+lam) of XA11, YA11 (6 pi a)
    and YC11 (8 pi a^3)."""
    b = lam
    sq = (1 + 18 * b - 29 * b ** 2 + 18 * b ** 3 + b ** 4) / (21 * (1 + b) ** 4)
    sh = 4 * (16 - 45 * b + 58 * b ** 2 - 45 * b ** 3 + 16 * b ** 4) / (375 * (1 + b) ** 4)
    pu = 2 * (8 + 6 * b + 33 * b ** 2) / (125 * (1 + b) ** 2)
    for name, v in (("XA11", sq), ("YA11", sh), ("YC11", pu)):
        assert 2 * rs.g_terms(name, lam)[2] / (1 + lam) == pytest.approx(v, rel=1e-13)


def test_series_module_terms_small_K(ref):
    """The module's public terms() works and agrees with the reference values
    within the truncation of a short sum."""
    g1, g2, c, g3 = rs.terms("YC11", 1.0, K=120)
    t, _ = ref_at(ref, "YC11", 1.0)
    assert (g1, g2, g3) == pytest.approx((t[0], t[1], t[3]), rel=1e-14)
    assert c == pytest.approx(t[2], abs=2e-4)


def test_isolated_sphere_limit(ref):
    """The 11 constants contain the one-sphere value: c -> 1 as lambda -> 0."""
    for name in ("XA11", "YA11", "YC11", "XC11", "XM11", "YM11", "ZM11"):
        t, err = ref_at(ref, name, ref["lambda"][0])
        assert abs(t[2] - 1) < 0.05, (name, t[2])
