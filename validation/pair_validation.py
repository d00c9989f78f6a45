#!/usr/bin/env python3
"""Pair-level validation (issue 6, item 1): resistance scalars against exact
two-sphere values, and the error of LAMMPS lubricate/poly against the full form.

    LD_LIBRARY_PATH=$PWD/.venv/lib .venv/bin/python validation/pair_validation.py

writes docs/img/pair_*.png and prints the tables used in docs/validation_pair.md.
The numeric parts (`exact_*`, `published_errors`, `lammps_errors`) are imported by
tests/test_pair_validation.py.

Normalisation: f = scalar / norm with norm = 6 pi a (A), 4 pi a^2 (B, G),
8 pi a^3 (C, H), (20/3) pi a^3 (M), a = radius of sphere 1 (K&K section 11.3,
Townsend 2023).  The 'leading' and 'log' orders are lubrication-only; for the
comparison with exact values the isolated-sphere value 1 is added to the 11
functions that contain it (X_A, Y_A, X_C, Y_C, X_M, Y_M, Z_M), as an engine that
adds Stokes drag does.  The full order already contains it (pair_only=False).
"""
from __future__ import annotations

import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
IMG = os.path.join(ROOT, "docs", "img")
PI = math.pi
ORDERS = ("leading", "log", "full")
FAMILIES = ("XA", "YA", "YB", "XC", "YC", "XG", "YG", "YH", "XM", "YM", "ZM")
NAMES = tuple(f + blk for f in FAMILIES for blk in ("11", "12"))
SINGULAR = ("XA", "XG", "XM")          # families with a 1/xi term
ONE_BODY = ("XA11", "YA11", "XC11", "YC11", "XM11", "YM11", "ZM11")


def norm(name, a=1.0):
    return {"A": 6 * PI * a, "B": 4 * PI * a ** 2, "G": 4 * PI * a ** 2, "C": 8 * PI * a ** 3,
            "H": 8 * PI * a ** 3, "M": 20 / 3 * PI * a ** 3}[name[1]]


# ----------------------------------------------------------------------------
# Published exact values.
# Townsend (2023) / Wilson (2013) mid-field resistance scalars, computed with
# Wilson's Lamb's-solution code (exact up to its truncation), file
# find_resistance_scalars/scalars_general_resistance_midfield.txt of
# github.com/Pecnut/stokesian-dynamics (generated 05/09/2023; normalisation on
# sphere 1, identical to ours).  Columns: s' = 2r/(a+b), then
# XA YA YB XC YC XG YG YH XM YM ZM for the '11' row (gamma = 0) and the '12'
# row (gamma = 1).  xi = s' - 2.  Subset transcribed: s' = 2.025 ... 3.
# ----------------------------------------------------------------------------
_COLS = ("XA", "YA", "YB", "XC", "YC", "XG", "YG", "YH", "XM", "YM", "ZM")
_TOWNSEND_TXT = {
    0.1: """
2.025  1.73970049e+00  1.14860650e+00 -2.18160813e-01  1.00059504e+00  1.10793696e+00  1.13897752e+00  9.01623605e-02  4.39851147e-02  1.46781468e+00  1.04520661e+00  1.00042113e+00
2.025 -7.43612511e-01 -1.66388579e-01  2.42947166e-01 -7.94036649e-04  1.13687911e-03 -1.14515213e+00 -9.96482781e-02  1.51738689e-03  3.04896846e-02  3.27732514e-03 -6.62959236e-04
2.05  1.42430903e+00  1.12239727e+00 -1.76786235e-01  1.00053219e+00  1.08606169e+00  6.60161486e-01  7.11039018e-02  3.41108815e-02  1.27395977e+00  1.03427135e+00  1.00035708e+00
2.05 -4.28621034e-01 -1.40881972e-01  2.02389604e-01 -7.40711116e-04  7.93737896e-04 -6.66953746e-01 -8.07139456e-02  1.21462273e-03  1.38129020e-02  2.04990334e-03 -6.02829862e-04
2.1  1.26015449e+00  1.09766921e+00 -1.37825566e-01  1.00044499e+00  1.06556863e+00  4.08386586e-01  5.27657163e-02  2.46931813e-02  1.17097440e+00  1.02380402e+00  1.00026762e+00
2.1 -2.65292976e-01 -1.17416949e-01  1.64830989e-01 -6.68880707e-04  5.47683693e-04 -4.16442509e-01 -6.25092749e-02  9.70435110e-04  6.05163721e-03  1.09159393e-03 -5.14517550e-04
2.2  1.17186492e+00  1.07449559e+00 -1.01370691e-01  1.00032893e+00  1.04652829e+00  2.69867514e-01  3.53943457e-02  1.59127608e-02  1.11303214e+00  1.01421059e+00  1.00016190e+00
2.2 -1.78704967e-01 -9.62713062e-02  1.30384677e-01 -5.70577735e-04  3.80872194e-04 -2.80466302e-01 -4.50529038e-02  7.64340771e-04  2.67172152e-03  4.11846777e-04 -3.96068790e-04
2.5  1.10764334e+00  1.04612516e+00 -5.72436458e-02  1.00015057e+00  1.02397668e+00  1.61957700e-01  1.55379522e-02  6.29399911e-03  1.06508574e+00  1.00461959e+00  1.00004406e+00
2.5 -1.19479240e-01 -7.12004483e-02  8.80826948e-02 -3.85237308e-04  2.19547040e-04 -1.79429556e-01 -2.36263861e-02  4.91078201e-04  1.14978881e-03 -1.05064810e-04 -2.05915596e-04
3.0  1.07325260e+00  1.02744646e+00 -2.96606489e-02  1.00005012e+00  1.01080668e+00  9.86304755e-02  5.61692442e-03  1.94652095e-03  1.03550900e+00  1.00112556e+00  1.00000713e+00
3.0 -9.16117465e-02 -5.34778451e-02  5.77117738e-02 -2.22656128e-04  1.18910793e-04 -1.23013716e-01 -1.07680662e-02  2.79990097e-04  7.20532088e-04 -2.22506264e-04 -8.26018231e-05
""",
    1.0: """
2.025  1.18308730e+01  1.61590039e+00 -7.02024331e-01  1.04199643e+00  1.46432992e+00  1.58037971e+01  3.29727734e-01  2.54866110e-02  7.23050573e+00  1.33312338e+00  1.01928914e+00
2.025 -1.11842820e+01 -8.89093248e-01  9.35578689e-01 -1.37879292e-01  1.62461604e-01 -1.60759364e+01 -3.67331831e-01  3.45628585e-01  6.36992242e+00 -8.38299159e-02 -6.42243096e-02
2.05  6.67965088e+00  1.50311680e+00 -5.43189570e-01  1.03622840e+00  1.34305909e+00  8.09106562e+00  2.50597799e-01  1.31997134e-02  4.14805921e+00  1.25504071e+00  1.01626618e+00
2.05 -6.03161686e+00 -7.74182446e-01  7.73049775e-01 -1.29597536e-01  1.31261868e-01 -8.36148633e+00 -2.87183659e-01  2.80553957e-01  3.28852423e+00 -9.56318980e-02 -5.91351914e-02
2.1  4.03209762e+00  1.39300628e+00 -3.94506440e-01  1.02830747e+00  1.23302792e+00  4.14245353e+00  1.76820707e-01  3.76787258e-03  2.57280069e+00  1.18112811e+00  1.01215611e+00
2.1 -3.38119748e+00 -6.59875260e-01  6.17143953e-01 -1.16829552e-01  1.01739905e-01 -4.40942406e+00 -2.11438886e-01  2.18019484e-01  1.71378851e+00 -1.02260669e-01 -5.10548596e-02
2.2  2.64104859e+00  1.28803765e+00 -2.61871657e-01  1.01876447e+00  1.13980694e+00  2.09086839e+00  1.11592065e-01 -1.90434870e-03  1.75869504e+00  1.11444484e+00  1.00747943e+00
2.2 -1.98449420e+00 -5.46750955e-01  4.70734368e-01 -9.83002797e-02  7.42610043e-02 -2.35089415e+00 -1.42550244e-01  1.59204689e-01  8.97851528e-01 -1.01652310e-01 -3.94784054e-02
2.5  1.72266708e+00  1.16486469e+00 -1.24149048e-01  1.00701563e+00  1.05273781e+00  7.84088068e-01  4.57144728e-02 -3.25291049e-03  1.25058564e+00  1.04540970e+00  1.00236341e+00
2.5 -1.04975157e+00 -4.01078913e-01  2.97030705e-01 -6.48467947e-02  4.17153952e-02 -1.02307749e+00 -6.77859677e-02  9.01032647e-02  3.76042609e-01 -8.59622478e-02 -2.05042076e-02
3.0  1.36847960e+00  1.09210175e+00 -5.67464848e-02  1.00195915e+00  1.01798571e+00  3.25938286e-01  1.62044262e-02 -1.56235633e-03  1.08534939e+00  1.01453981e+00  1.00052004e+00
3.0 -6.70175041e-01 -2.97175858e-01  1.85388140e-01 -3.71453527e-02  2.16646652e-02 -5.30278172e-01 -2.89982523e-02  4.81558479e-02  1.82264970e-01 -6.11896566e-02 -8.22854979e-03
""",
    10.0: """
2.025  7.47673098e+00  1.88010083e+00 -2.21663994e-01  1.08498339e+00  1.33260683e+00  7.46573585e+00  6.16958120e-01 -9.97939294e-02  3.66634144e+00  1.68946891e+00  1.10850012e+00
2.025 -7.43607754e+00 -1.66388579e+00  3.30167848e-01 -7.94033163e-01  1.13687911e+00 -7.51327461e+00 -6.61750291e-01  4.05629319e+00  3.04896910e+01  3.27732505e+00 -6.62959236e-01
2.05  4.33118215e+00  1.63680766e+00 -1.32224220e-01  1.05502155e+00  1.18733223e+00  3.32300457e+00  3.86880774e-01 -6.18737760e-02  2.12864437e+00  1.40564694e+00  1.07583150e+00
2.05 -4.28619942e+00 -1.40881972e+00  2.39217341e-01 -7.40710076e-01  7.93737896e-01 -3.37389024e+00 -4.31158963e-01  2.76358851e+00  1.38129041e+01  2.04990328e+00 -6.02829862e-01
2.1  2.70696170e+00  1.42478206e+00 -6.97168462e-02  1.02793247e+00  1.08632204e+00  1.39033314e+00  2.11714533e-01 -3.18276002e-02  1.43387361e+00  1.19944406e+00  1.04131116e+00
2.1 -2.65292847e+00 -1.17416949e+00  1.73243079e-01 -6.68880183e-01  5.47683693e-01 -1.44732530e+00 -2.54614158e-01  1.77030712e+00  6.05163705e+00  1.09159390e+00 -5.14517550e-01
2.2  1.86021607e+00  1.25510290e+00 -3.28470160e-02  1.01012885e+00  1.03024189e+00  5.32234914e-01  9.59561186e-02 -1.24170700e-02  1.14050706e+00  1.07490938e+00  1.01560966e+00
2.2 -1.78704944e+00 -9.62713062e-01  1.28801321e-01 -5.70577731e-01  3.80872194e-01 -5.99287535e-01 -1.35213748e-01  1.08602109e+00  2.67172142e+00  4.11846773e-01 -3.96068790e-01
2.5  1.32905765e+00  1.10656740e+00 -1.08590281e-02  1.00141767e+00  1.00455238e+00  1.24161607e-01  2.26225018e-02 -2.00793940e-03  1.02076307e+00  1.01150293e+00  1.00196784e+00
2.5 -1.19479238e+00 -7.12004483e-01  8.65075957e-02 -3.85237308e-01  2.19547040e-01 -2.06079850e-01 -4.99731474e-02  5.46001335e-01  1.14978881e+00 -1.05064808e-01 -2.05915596e-01
3.0  1.14889527e+00  1.04674362e+00 -4.20930957e-03  1.00019571e+00  1.00074840e+00  3.53779681e-02  5.20602921e-03 -3.07945371e-04  1.00343381e+00  1.00170159e+00  1.00020341e+00
3.0 -9.16117459e-01 -5.34778451e-01  5.72751630e-02 -2.22656128e-01  1.18910793e-01 -1.15329388e-01 -1.96368396e-02  2.88273269e-01  7.20532088e-01 -2.22506264e-01 -8.26018231e-02
""",
}


def townsend_table():
    """{lam: {name: (xi array, value array)}} of the transcribed mid-field data."""
    out = {}
    for lam, txt in _TOWNSEND_TXT.items():
        rows = [list(map(float, ln.split())) for ln in txt.strip().splitlines()]
        d = {}
        for k, row in enumerate(rows):
            blk = "11" if k % 2 == 0 else "12"
            for c, v in zip(_COLS, row[1:]):
                d.setdefault(c + blk, ([], []))
                d[c + blk][0].append(row[0] - 2.0)
                d[c + blk][1].append(v)
        out[lam] = {k: (np.array(x), np.array(y)) for k, (x, y) in d.items()}
    return out


# ----------------------------------------------------------------------------
# Exact closed-form (bispherical-coordinate) solutions, implemented here from
# the published formulas (as written in aababaei/Two-Sphere-Interaction,
# forces.f90: functions lambda1, lambda2, subroutine J1915).
# ----------------------------------------------------------------------------
def _bispherical(lam, xi):
    """(alpha, |beta|) of spheres of radii 1 and lam at gap xi (1+lam)/2."""
    d = (1 + lam) * (1 + xi / 2)
    ca = (d * d + 1 - lam * lam) / (2 * d)
    cb = (d * d + lam * lam - 1) / (2 * d * lam)
    return math.acosh(ca), math.acosh(cb)


def exact_XA_equal(xi):
    """X_A^11, X_A^12 of two equal spheres (lambda = 1), exact.
    Same-direction motion: Stimson & Jeffery (1926), Proc. R. Soc. A 111, 110,
    Eq. (37): F = 6 pi a U (X11 + X12).  Opposing motion: Maude (1961), Br. J.
    Appl. Phys. 12, 293 (= Brenner 1961): F = 6 pi a U (X11 - X12)."""
    al = math.acosh(1 + xi / 2)
    nmax = int(min(60.0 / al + 20, 340.0 / al))
    n = np.arange(1, nmax + 1, dtype=float)
    k = n * (n + 1) / ((2 * n - 1) * (2 * n + 3))
    m = 2 * n + 1
    same = 1 - (4 * np.sinh(al * (n + 0.5)) ** 2 - (m * np.sinh(al)) ** 2) / (
        2 * np.sinh(al * m) + m * np.sinh(2 * al))
    opp = (4 * np.cosh(al * (n + 0.5)) ** 2 + (m * np.sinh(al)) ** 2) / (
        2 * np.sinh(al * m) - m * np.sinh(2 * al)) - 1
    s = 4 / 3 * np.sinh(al) * np.sum(k * same)
    o = 4 / 3 * np.sinh(al) * np.sum(k * opp)
    return 0.5 * (s + o), 0.5 * (s - o)


def exact_XC(lam, xi, tol=1e-17):
    """X_C^11, X_C^12 (normalised on 8 pi a^3, a = radius of sphere 1), exact:
    Jeffery (1915), Proc. London Math. Soc. (2) 14, 327, Eq. (12): torque on
    sphere 1 for spheres rotating about the line of centres with Omega_2 = +-Omega_1."""
    al, be = _bispherical(lam, xi)
    same = opp = 0.0
    m = 0
    while True:
        t1 = math.sinh((m + 1) * al + m * be) ** -3
        t2 = math.sinh((m + 1) * (al + be)) ** -3
        same += t1 - t2
        opp += t1 + t2
        m += 1
        if t1 < tol * abs(same) and t2 < tol * abs(same):
            break
    g_same, g_opp = math.sinh(al) ** 3 * same, math.sinh(al) ** 3 * opp
    return 0.5 * (g_same + g_opp), 0.5 * (g_same - g_opp)


def rotlet_images_XC(lam, xi, tol=1e-18):
    """Independent check of exact_XC: the axial rotlet-image sum (tests/reference/exact_two_sphere.py).
    Sphere 1 (radius 1) rotates, sphere 2 (radius lam) is fixed."""
    sys.path.insert(0, os.path.join(ROOT, "tests"))
    from reference.exact_two_sphere import rotlet_images
    return rotlet_images(lam, xi, tol=tol, itmax=10 ** 7)


# ----------------------------------------------------------------------------
# polylub values, normalised
# ----------------------------------------------------------------------------
def scalars(lam, xi, order):
    """{name: f} normalised on sphere 1 (a = 1), isolated-sphere value added to
    the 11 functions at the leading and log orders (see module doc)."""
    import polylub
    xi = np.asarray(xi, float)
    r = polylub.resistance(1.0, float(lam), xi, order=order)
    out = {}
    for nm in NAMES:
        f = np.asarray(r[nm], float) / norm(nm)
        if order != "full" and nm in ONE_BODY:
            f = f + 1.0
        out[nm] = f
    return out


def g1_of(lam):
    """Coefficient of 1/xi of each scalar (from the leading order at xi = 1)."""
    import polylub
    r = polylub.resistance(1.0, float(lam), 1.0, order="leading")
    return {nm: float(r[nm]) / norm(nm) for nm in NAMES}


def published_errors(orders=ORDERS):
    """Relative errors |f_order - f_exact| / |f_exact| at every published point.
    Returns a list of dicts (source, lam, name, xi, exact, order -> rel. error)."""
    rows = []
    for lam, tab in townsend_table().items():
        for nm in NAMES:
            xs, ys = tab[nm]
            vals = {o: scalars(lam, xs, o)[nm] for o in orders}
            for i, (x, y) in enumerate(zip(xs, ys)):
                rows.append(dict(source="T23/W13", lam=lam, name=nm, xi=float(x), exact=float(y),
                                 **{o: abs(vals[o][i] - y) / abs(y) for o in orders}))
    for x in (1e-3, 1e-2, 2.5e-2, 1e-1):
        ex = dict(zip(("XA11", "XA12"), exact_XA_equal(x)))
        v = {o: scalars(1.0, x, o) for o in orders}
        for nm, y in ex.items():
            rows.append(dict(source="SJ26/M61", lam=1.0, name=nm, xi=x, exact=y,
                             **{o: abs(float(v[o][nm]) - y) / abs(y) for o in orders}))
        for lam in (0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 10.0):
            ex = dict(zip(("XC11", "XC12"), exact_XC(lam, x)))
            v = {o: scalars(lam, x, o) for o in orders}
            for nm, y in ex.items():
                rows.append(dict(source="J15", lam=lam, name=nm, xi=x, exact=y,
                                 **{o: abs(float(v[o][nm]) - y) / abs(y) for o in orders}))
    return rows


# ----------------------------------------------------------------------------
# lubricate/poly against the correct form
# ----------------------------------------------------------------------------
MODES = {  # name: (U1, U2, w1, w2), n = +z
    "squeeze": ([0, 0, 1.0], [0, 0, 0], [0, 0, 0], [0, 0, 0]),
    "shear": ([1.0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 0, 0]),
    "rotation 1": ([0, 0, 0], [0, 0, 0], [0, 1.0, 0], [0, 0, 0]),
    "rotation 2": ([0, 0, 0], [0, 0, 0], [0, 0, 0], [0, 1.0, 0]),
}


def lammps_errors(betas, xi, mode):
    """Relative errors of form='lammps_poly' vs form='full' (both order='log'):
    dict of arrays eF1, eF2, eT1, eT2 (|dX|/|X_full|; NaN where X_full = 0) and
    defect = |F1 + F2|/|F1| of lammps_poly; and the projection
    sT2 = T2_lp.T2_full / |T2_full|^2 (1 = right, < 0 = wrong direction)."""
    import polylub
    U1, U2, w1, w2 = (np.asarray(v, float) for v in MODES[mode])
    betas = np.asarray(betas, float)
    M = len(betas)
    h = xi * (1 + betas) / 2
    x2 = np.zeros((M, 3)); x2[:, 2] = 1 + betas + h
    x1 = np.zeros((M, 3))
    tile = lambda v: np.tile(v, (M, 1))
    args = (x1, x2, np.ones(M), betas, tile(U1), tile(U2), tile(w1), tile(w2))
    lp = polylub.pair_lubrication(*args, form="lammps_poly", order="log")
    ok = polylub.pair_lubrication(*args, form="full", order="log")
    out = {}
    for k in ("F1", "F2", "T1", "T2"):
        A, B = np.asarray(getattr(lp, k)), np.asarray(getattr(ok, k))
        nb = np.linalg.norm(B, axis=1)
        scale = np.maximum(np.linalg.norm(np.asarray(ok.F1), axis=1), 1e-300)
        zero = nb < 1e-12 * scale * (1 + betas)
        out["e" + k] = np.where(zero, np.nan, np.linalg.norm(A - B, axis=1) / np.where(zero, 1, nb))
    F1, F2 = np.asarray(lp.F1), np.asarray(lp.F2)
    out["defect"] = np.linalg.norm(F1 + F2, axis=1) / np.linalg.norm(F1, axis=1)
    T2l, T2f = np.asarray(lp.T2), np.asarray(ok.T2)
    out["sT2"] = np.sum(T2l * T2f, axis=1) / np.maximum(np.sum(T2f * T2f, axis=1), 1e-300)
    return out


# ----------------------------------------------------------------------------
# plots and tables
# ----------------------------------------------------------------------------
LAMS = (0.25, 0.5, 1.0, 2.0, 4.0)
XI = np.logspace(-4, 0, 161)


def plot_scalars(lam, path, towns=None):
    import matplotlib.pyplot as plt
    vals = {o: scalars(lam, XI, o) for o in ORDERS}
    g1 = g1_of(lam)
    exc = np.array([exact_XC(lam, x) for x in XI])
    exa = np.array([exact_XA_equal(x) for x in XI]) if lam == 1.0 else None
    fig, axs = plt.subplots(3, 4, figsize=(16, 11))
    ls = {"leading": ":", "log": "--", "full": "-"}
    for ax, fam in zip(axs.flat, FAMILIES):
        for blk, col, mk in (("11", "C0", "o"), ("12", "C3", "s")):
            nm = fam + blk
            scale = XI / g1[nm] if fam in SINGULAR else 1.0
            for o in ORDERS:
                if fam in ("XC", "ZM") and o != "full":
                    continue
                ax.plot(XI, vals[o][nm] * scale, ls[o], color=col, lw=1.4,
                        label=f"{nm} {o}" if blk == "11" or fam in ("XC", "ZM") or o == "full" else None)
            ex = None
            if fam == "XC":
                ex = exc[:, 0 if blk == "11" else 1]
            elif fam == "XA" and exa is not None:
                ex = exa[:, 0 if blk == "11" else 1]
            if ex is not None:
                ax.plot(XI, ex * scale, "-", color="k", lw=0.8, alpha=0.8,
                        label="exact (J15)" if fam == "XC" and blk == "11" else
                        ("exact (SJ26/M61)" if blk == "11" else None))
            if towns is not None:
                xs, ys = towns[nm]
                sc = xs / g1[nm] if fam in SINGULAR else 1.0
                ax.plot(xs, ys * sc, mk, mfc="none", mec="k", ms=6,
                        label=f"T23/W13 {nm}")
        ax.set_xscale("log")
        ax.set_xlim(1e-4, 1)
        sub = {"XA": "X_A", "YA": "Y_A", "YB": "Y_B", "XC": "X_C", "YC": "Y_C", "XG": "X_G",
               "YG": "Y_G", "YH": "Y_H", "XM": "X_M", "YM": "Y_M", "ZM": "Z_M"}[fam]
        ylab = rf"$\xi\,{sub[0]}_{{{sub[2]}}}/g_1$" if fam in SINGULAR else rf"${sub[0]}_{{{sub[2]}}}$"
        ax.set_title(rf"${sub[0]}_{{{sub[2]}}}^{{11}}$ (blue), ${sub[0]}_{{{sub[2]}}}^{{12}}$ (red)", fontsize=11)
        ax.set_ylabel(ylab)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6.5, loc="best")
    ax = axs.flat[-1]
    ax.axis("off")
    ax.text(0.02, 0.95, "\n".join([
        rf"$\lambda = b/a = {lam:g}$, normalised on sphere 1:",
        r"A: $6\pi a$, B, G: $4\pi a^2$, C, H: $8\pi a^3$, M: $\frac{20}{3}\pi a^3$",
        r"X_A, X_G, X_M shown as $\xi f/g_1$ ($\to 1$ at contact)",
        "dotted: leading, dashed: log, solid: full",
        "leading/log + 1 for the 11 functions",
        "(isolated sphere); X_C, Z_M: full only",
        "black line: exact (X_C: Jeffery 1915;",
        r"   X_A at $\lambda=1$: Stimson-Jeffery/Maude)",
        "markers: Townsend 2023 / Wilson 2013 data",
        r"$\xi = s' - 2 = 2h/(a+b)$"]), va="top", fontsize=10, transform=ax.transAxes)
    fig.suptitle(rf"Two-sphere resistance scalars, $\lambda = {lam:g}$: polylub orders vs exact values", fontsize=13)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


BETAS = np.logspace(-1, 1, 81)
LXIS = (1e-2, 1e-3)


def plot_lammps(path):
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(len(LXIS), len(MODES), figsize=(17, 8), sharex=True)
    for i, xi in enumerate(LXIS):
        for j, mode in enumerate(MODES):
            ax = axs[i, j]
            e = lammps_errors(BETAS, xi, mode)
            for k, st in (("eF1", "C0-"), ("eF2", "C1--"), ("eT1", "C2-"), ("eT2", "C3--"),
                          ("defect", "k:")):
                lab = {"defect": r"$|F_1+F_2|/|F_1|$"}.get(k, rf"$|\Delta {k[1]}_{k[2]}|/|{k[1]}_{k[2]}|$")
                y = e[k]
                if np.all(np.isnan(y)):
                    continue
                ax.plot(BETAS, np.maximum(y, 1e-17), st, lw=1.5, label=lab)
            ax.set_xscale("log"); ax.set_yscale("log")
            ax.set_ylim(1e-6, 1e2)
            ax.grid(alpha=0.3, which="both")
            ax.set_title(rf"{mode}, $\xi = {xi:g}$", fontsize=11)
            if i == len(LXIS) - 1:
                ax.set_xlabel(r"$\beta = b/a$")
            if j == 0:
                ax.set_ylabel("relative error of lubricate/poly")
            ax.legend(fontsize=7.5, loc="lower left" if mode != "squeeze" else "upper center")
    fig.suptitle("LAMMPS lubricate/poly (form='lammps_poly') vs correct form ('full'), both order='log'",
                 fontsize=13)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _fmt(x):
    return "–" if x is None or not np.isfinite(x) else (f"{x:.1e}" if x < 0.01 else f"{100 * x:.2f} %")


def print_tables(rows):
    print("\n### Full order vs Townsend/Wilson mid-field data (relative error)\n")
    xis = (0.025, 0.05, 0.1, 0.2, 0.5, 1.0)
    for lam in (1.0, 0.1, 10.0):
        print(f"\nlambda = {lam:g}\n")
        print("| scalar | " + " | ".join(f"ξ={x:g}" for x in xis) + " | log order, ξ=0.025 | exact at ξ=0.1 |")
        print("|---" * (len(xis) + 3) + "|")
        for nm in NAMES:
            rr = {round(r["xi"], 6): r for r in rows if r["source"] == "T23/W13" and r["lam"] == lam
                  and r["name"] == nm}
            print(f"| {nm} | " + " | ".join(_fmt(rr[x]["full"]) for x in xis)
                  + f" | {_fmt(rr[0.025]['log'])} | {rr[0.1]['exact']:.6g} |")
    print("\n### Exact formulas at xi = 1e-3, 1e-2, 0.025, 0.1 (relative error, full / log order)\n")
    print("| source | λ | scalar | exact ξ=1e-3 | full 1e-3 | full 1e-2 | full 0.025 | full 0.1 | log 1e-3 | log 1e-2 | log 0.1 |")
    print("|---" * 11 + "|")
    keys = sorted({(r["source"], r["lam"], r["name"]) for r in rows if r["source"] != "T23/W13"})
    for src, lam, nm in keys:
        rr = {r["xi"]: r for r in rows if (r["source"], r["lam"], r["name"]) == (src, lam, nm)}
        print(f"| {src} | {lam:g} | {nm} | {rr[1e-3]['exact']:.7g} | " +
              " | ".join(_fmt(rr[x]["full"]) for x in (1e-3, 1e-2, 2.5e-2, 1e-1)) + " | " +
              " | ".join(_fmt(rr[x]["log"]) for x in (1e-3, 1e-2, 1e-1)) + " |")


def print_lammps_tables():
    print("\n### lubricate/poly vs full (order='log')\n")
    pick = (0.1, 0.5, 1.0, 2.0, 10.0)
    idx = [int(np.argmin(abs(BETAS - b))) for b in pick]
    print("| mode | ξ | quantity | " + " | ".join(f"β={b:g}" for b in pick) + " | worst (β) |")
    print("|---" * (len(pick) + 4) + "|")
    for mode in MODES:
        for xi in LXIS:
            e = lammps_errors(BETAS, xi, mode)
            for k in ("eF1", "eF2", "eT1", "eT2", "defect"):
                y = e[k]
                if np.all(np.isnan(y)):
                    continue
                w = int(np.nanargmax(y))
                lab = {"defect": "abs(F1+F2)/abs(F1)"}.get(k, "err " + k[1:])
                print(f"| {mode} | {xi:g} | {lab} | " + " | ".join(_fmt(y[i]) for i in idx)
                      + f" | {_fmt(y[w])} ({BETAS[w]:.3g}) |")
    for xi in LXIS:
        e = lammps_errors(np.array([1.0]), xi, "rotation 1")
        print(f"rotation 1, beta = 1, xi = {xi:g}: T2_lp . T2_full / |T2_full|^2 = {e['sT2'][0]:.3f}")


def main():
    os.makedirs(IMG, exist_ok=True)
    towns = townsend_table()
    for lam in LAMS:
        p = os.path.join(IMG, f"pair_scalars_lam{lam:g}.png")
        plot_scalars(lam, p, towns.get(lam))
        print("wrote", os.path.relpath(p, ROOT))
    for lam in (0.1, 10.0):
        p = os.path.join(IMG, f"pair_scalars_lam{lam:g}.png")
        plot_scalars(lam, p, towns[lam])
        print("wrote", os.path.relpath(p, ROOT))
    p = os.path.join(IMG, "pair_lammps_poly_error.png")
    plot_lammps(p)
    print("wrote", os.path.relpath(p, ROOT))
    print_tables(published_errors())
    print_lammps_tables()


if __name__ == "__main__":
    import matplotlib
    matplotlib.use("Agg")
    sys.exit(main())
