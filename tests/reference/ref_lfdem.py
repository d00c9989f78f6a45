"""Independent NumPy reference of LF_DEM's model (issue 15), written from ../shared/spec/lfdem.md only.

It uses no polylub code.  It works in LF_DEM's own axes and units (x flow, y vorticity, z gradient; forces in
F_h = 6πη0 L²γ̇, so η0 = 1/(6π) and every resistance is per 6πη0, spec §1), and computes the instantaneous
stress of a configuration at strain 0 (the `data_*` row at strain 0, spec §6.3) by a dense solve of the force
balance (§3.1):

    [R_drag + Σ_lub R_lub + Σ_contact R_dash]·(u, w) = F_E + F_spring + F_dash∞,

with the lubrication of §3.3–3.4 (X-scalars ∝ 1/(ξ+δ), Y-scalars ∝ ln(1/(ξ+δ)); Y_M in the H(w) stresslet
terms; untraced X_G, X_M nn terms; no Einstein term), lubrication off in overlap and the contact dashpots of
§3.5 (c_n = 4 kn t_n or 1/δ, c_t = ln(1/δ) with lubrication, F_dash∞ with the a_i n×f∞ torques), the normal
spring F_n = kn ā²(−ξ) (§4.2; frictionless, friction_model 0), and the stress groups of §7.

``lfdem_stress(x, a, box, params)`` returns η/η0, N1/(η0γ̇), N2/(η0γ̇), the particle pressure (as LF_DEM
prints them, §1.4), the pair count and the stress tensor.
"""
from __future__ import annotations

import math

import numpy as np

# λ-functions of spec §3.3 (g: the "11" entry at λ = a2/a1; g(1/λ) with a2: the "22" entry)
G = {
    "XA": lambda l: 2 * l**2 / (1 + l) ** 3,
    "YA": lambda l: (4 / 15) * l * (2 + l + 2 * l**2) / (1 + l) ** 3,
    "YB": lambda l: -(1 / 5) * l * (4 + l) / (1 + l) ** 2,
    "YC": lambda l: (2 / 5) * l / (1 + l),
    "XG": lambda l: 3 * l**2 / (1 + l) ** 3,
    "YG": lambda l: (1 / 10) * l * (4 - l + 7 * l**2) / (1 + l) ** 3,
    "YH": lambda l: (1 / 10) * l * (2 - l) / (1 + l) ** 2,
    "XM": lambda l: (6 / 5) * l**2 / (1 + l) ** 3,
    "YM": lambda l: (6 / 25) * l * (1 - l + 4 * l**2) / (1 + l) ** 3,
}
K = {
    "YC": lambda l: (4 / 5) * l**2 / (1 + l) ** 4,
    "YH": lambda l: (1 / 20) * l**2 * (1 + 7 * l) / (1 + l) ** 2,
    "XM": lambda l: (6 / 5) * l**3 / (1 + l) ** 3,
    "YM": lambda l: (3 / 50) * l**2 * (7 - 10 * l + 7 * l**2) / (1 + l) ** 3,
}


def geometric(a1, a2):
    """The scalars of spec §3.3 without their factor L1 or L2: {name: (11, 12, 21, 22)}."""
    l = a2 / a1
    il = 1 / l
    s = {}
    xa = a1 * G["XA"](l)
    s["XA"] = (xa, -xa, -xa, a2 * G["XA"](il))
    ya = a1 * G["YA"](l)
    s["YA"] = (ya, -ya, -ya, a2 * G["YA"](il))
    yb11, yb21 = (2 / 3) * a1**2 * G["YB"](l), (2 / 3) * a2**2 * G["YB"](il)
    s["YB"] = (yb11, -yb11, yb21, -yb21)
    yc12 = ((a1 + a2) ** 3 / 6) * K["YC"](l)
    s["YC"] = ((4 / 3) * a1**3 * G["YC"](l), yc12, yc12, (4 / 3) * a2**3 * G["YC"](il))
    xg11, xg21 = (2 / 3) * a1**2 * G["XG"](l), (2 / 3) * a2**2 * G["XG"](il)
    s["XG"] = (xg11, -xg11, xg21, -xg21)
    yg11, yg21 = (2 / 3) * a1**2 * G["YG"](l), (2 / 3) * a2**2 * G["YG"](il)
    s["YG"] = (yg11, -yg11, yg21, -yg21)
    s["YH"] = ((4 / 3) * a1**3 * G["YH"](l), (4 / 3) * a1**3 * K["YH"](l), (4 / 3) * a2**3 * K["YH"](il),
               (4 / 3) * a2**3 * G["YH"](il))
    for m in ("XM", "YM"):
        k12 = (10 / 9) * a1**3 * K[m](l)
        s[m] = ((10 / 9) * a1**3 * G[m](l), k12, k12, (10 / 9) * a2**3 * G[m](il))
    return s


X_NAMES = ("XA", "XG", "XM")  # ∝ L1 = 1/(ξ+δ); the others ∝ L2 = ln L1

# The ln(1/ξ) coefficients of X_A, X_G, X_M that LF_DEM drops (Jeffrey & Onishi 1984, Jeffrey 1992; λ = a2/a1;
# the textbook walk of docs/validation.md §2.12 adds them back): per 6πμ, with the geometric prefactors of
# geometric() (a1, (2/3)a1², (10/9)a1³).
G_LN = {
    "XA": lambda l: (1 / 5) * l * (1 + 7 * l + l**2) / (1 + l) ** 3,
    "XG": lambda l: (3 / 10) * l * (1 + 12 * l - 4 * l**2) / (1 + l) ** 3,
    "XM": lambda l: (3 / 25) * l * (1 + 17 * l - 9 * l**2) / (1 + l) ** 3,
}
K_LN = {"XM": lambda l: (3 / 25) * l**2 * (-4 + 17 * l - 4 * l**2) / (1 + l) ** 3}


def ln_scalars(a1, a2):
    """The ln(1/ξ) parts of X_A, X_G, X_M: {name: (11, 12, 21, 22)}, the structure of geometric()."""
    l, il = a2 / a1, a1 / a2
    xa = a1 * G_LN["XA"](l)
    xg11, xg21 = (2 / 3) * a1**2 * G_LN["XG"](l), (2 / 3) * a2**2 * G_LN["XG"](il)
    k12 = (10 / 9) * a1**3 * K_LN["XM"](l)
    return {"XA": (xa, -xa, -xa, a2 * G_LN["XA"](il)), "XG": (xg11, -xg11, xg21, -xg21),
            "XM": ((10 / 9) * a1**3 * G_LN["XM"](l), k12, k12, (10 / 9) * a2**3 * G_LN["XM"](il))}


def lubrication_scalars(a1, a2, xi, delta, ln_terms=False):
    """LF_DEM's scalars at ξ (spec §3.3); ln_terms: with the ln(1/(ξ+δ)) terms of X_A, X_G, X_M added."""
    L1 = 1.0 / (xi + delta)
    L2 = math.log(L1) if L1 > 1 else 0.0
    s = {k: tuple((L1 if k in X_NAMES else L2) * v for v in vals) for k, vals in geometric(a1, a2).items()}
    if ln_terms:
        for k, vals in ln_scalars(a1, a2).items():
            s[k] = tuple(x + L2 * v for x, v in zip(s[k], vals))
    return s


def cross(n):
    """[n]×: cross(n) @ v = n × v."""
    return np.array([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])


def Q(n, v):
    return np.outer(n, v) + np.outer(v, n) - 2 * np.dot(n, v) * np.outer(n, n)


def H(n, w):
    t = np.cross(w, n)
    return np.outer(n, t) + np.outer(t, n)


def pair_blocks(s, n):
    """The 12×12 resistance R of a pair (F = −R·(u1, w1, u2, w2) + ...) from scalars s (spec §3.4)."""
    P = np.eye(3) - np.outer(n, n)
    nn = np.outer(n, n)
    C = cross(n)
    R = np.zeros((12, 12))
    XA, YA, YB, YC = s["XA"], s["YA"], s["YB"], s.get("YC", (0, 0, 0, 0))
    idx = {"11": 0, "12": 1, "21": 2, "22": 3}
    for (bi, bj), key in (((0, 0), "11"), ((0, 1), "12"), ((1, 0), "21"), ((1, 1), "22")):
        k = idx[key]
        R[6 * bi:6 * bi + 3, 6 * bj:6 * bj + 3] = XA[k] * nn + YA[k] * P
        R[6 * bi + 3:6 * bi + 6, 6 * bj + 3:6 * bj + 6] = YC[k] * P
    # F1 ← −Y_B^11 n×w1 − Y_B^21 n×w2;  F2 ← −Y_B^12 n×w1 − Y_B^22 n×w2
    R[0:3, 3:6] = YB[0] * C
    R[0:3, 9:12] = YB[2] * C
    R[6:9, 3:6] = YB[1] * C
    R[6:9, 9:12] = YB[3] * C
    # T1 ← −Y_B^11 u1×n − Y_B^12 u2×n;  T2 ← −Y_B^21 u1×n − Y_B^22 u2×n  (u×n = −n×u)
    R[3:6, 0:3] = -YB[0] * C
    R[3:6, 6:9] = -YB[1] * C
    R[9:12, 0:3] = -YB[2] * C
    R[9:12, 6:9] = -YB[3] * C
    return R


def pair(x1, x2, a1, a2, U1, U2, w1, w2, E, Om, delta, tangential=True):
    """Forces, torques and stresslets (F1, F2, T1, T2, S1, S2) of one lubricated pair (0 < ξ, spec §3.4) with
    lab velocities in the flow v∞ = E·x + Ω×x, per 6πη0 (multiply by 6πμ for polylub's units); tangential:
    lubrication_model "tangential" (False: "normal", every Y-scalar 0)."""
    x1, x2 = np.asarray(x1, float), np.asarray(x2, float)
    d = x2 - x1
    R_ = np.linalg.norm(d)
    n = d / R_
    xi = 2 * R_ / (a1 + a2) - 2
    s = lubrication_scalars(a1, a2, xi, delta)
    if not tangential:
        s = {k: (v if k in X_NAMES else (0.0, 0.0, 0.0, 0.0)) for k, v in s.items()}
    u1 = np.asarray(U1, float) - (E @ x1 + np.cross(Om, x1))
    u2 = np.asarray(U2, float) - (E @ x2 + np.cross(Om, x2))
    v1, v2 = np.asarray(w1, float) - Om, np.asarray(w2, float) - Om
    FT = -pair_blocks(s, n) @ np.r_[u1, v1, u2, v2]
    en = E @ n
    e = n @ en
    XG, YG, YH, XM, YM = s["XG"], s["YG"], s["YH"], s["XM"], s["YM"]
    FT[0:3] += (XG[0] + XG[2]) * e * n + 2 * (YG[0] + YG[2]) * (en - e * n)
    FT[6:9] += (XG[1] + XG[3]) * e * n + 2 * (YG[1] + YG[3]) * (en - e * n)
    FT[3:6] += -2 * (YH[0] + YH[2]) * np.cross(en, n)
    FT[9:12] += -2 * (YH[1] + YH[3]) * np.cross(en, n)
    nn = np.outer(n, n)
    S1 = (-(XG[0] * (n @ u1) + XG[1] * (n @ u2)) * nn - YG[0] * Q(n, u1) - YG[1] * Q(n, u2)
          - YM[0] * H(n, v1) - YM[1] * H(n, v2) + 1.5 * (XM[0] + XM[1]) * e * nn + (YM[0] + YM[1]) * Q(n, en))
    S2 = (-(XG[2] * (n @ u1) + XG[3] * (n @ u2)) * nn - YG[2] * Q(n, u1) - YG[3] * Q(n, u2)
          - YM[2] * H(n, v1) - YM[3] * H(n, v2) + 1.5 * (XM[2] + XM[3]) * e * nn + (YM[2] + YM[3]) * Q(n, en))
    return FT[0:3], FT[6:9], FT[3:6], FT[9:12], S1, S2


def lfdem_stress(x, a, box, params):
    """x (N, 3) positions and a (N,) radii in LF_DEM's axes and box [lx, ly, lz] (strain 0: no Lees–Edwards
    shift); params: lub_max_gap, lub_reduce_parameter, kn, contact_relaxation_time (t_n > 0),
    lubrication_model "tangential" (friction_model 0); and optionally "textbook", a set of the corrections of
    physics.md §7 to apply: "ln" (the ln terms of X_A, X_G, X_M), "yh" (Y_H in place of Y_M in the H(ω − Ω)
    stresslet terms, the transpose of the torques' Y_H), "traceless" (nn − I/3 in the X_G and X_M terms)."""
    x = np.asarray(x, float)
    a = np.asarray(a, float)
    L = np.asarray(box, float)
    N = len(a)
    delta = params["lub_reduce_parameter"]
    gap = params["lub_max_gap"]
    kn, tn = params["kn"], params["contact_relaxation_time"]
    textbook = set(params.get("textbook", ()))
    E = np.zeros((3, 3))
    E[0, 2] = E[2, 0] = 0.5
    Om = np.array([0.0, 0.5, 0.0])

    def Uinf(p):
        return np.array([p[2], 0.0, 0.0])

    R = np.zeros((6 * N, 6 * N))
    for i in range(N):  # Stokes drag, sd_coeff = 1: a_i and (4/3) a_i³ (§1.2)
        R[6 * i:6 * i + 3, 6 * i:6 * i + 3] = a[i] * np.eye(3)
        R[6 * i + 3:6 * i + 6, 6 * i + 3:6 * i + 6] = (4 / 3) * a[i] ** 3 * np.eye(3)
    b = np.zeros(6 * N)
    S_pairs = []  # (i, j, n, scalars) of the lubricated pairs, for the stresslets
    virial = np.zeros((3, 3))
    pairs = 0
    c_n = 4 * kn * tn
    c_t = math.log(1 / delta) if delta < 1 else 0.0
    for i in range(N):
        d = x[i + 1:] - x[i]
        d -= L * np.round(d / L)  # minimum image (strain 0)
        r = np.linalg.norm(d, axis=1)
        for k in np.nonzero(r > 0)[0]:
            j = i + 1 + k
            a1, a2 = a[i], a[j]
            rho = a1 / a2
            abar = 0.5 * (a1 + a2)
            Rmax = (2 + gap) * abar if 0.5 < rho < 2 else a1 + a2 + gap * min(a1, a2)
            R_ = r[k]
            if R_ > Rmax:
                continue
            pairs += 1
            n = d[k] / R_
            xi = 2 * R_ / (a1 + a2) - 2
            ii = np.r_[6 * i:6 * i + 6, 6 * j:6 * j + 6]
            if R_ > a1 + a2:  # lubrication (strictly outside contact and inside the range)
                s = lubrication_scalars(a1, a2, xi, delta, ln_terms="ln" in textbook)
                R[np.ix_(ii, ii)] += pair_blocks(s, n)
                en = E @ n
                e = n @ en
                XG, YG, YH = s["XG"], s["YG"], s["YH"]
                F1 = (XG[0] + XG[2]) * e * n + 2 * (YG[0] + YG[2]) * (en - e * n)
                F2 = (XG[1] + XG[3]) * e * n + 2 * (YG[1] + YG[3]) * (en - e * n)
                T1 = -2 * (YH[0] + YH[2]) * np.cross(en, n)
                T2 = -2 * (YH[1] + YH[3]) * np.cross(en, n)
                b[ii] += np.r_[F1, T1, F2, T2]
                S_pairs.append((i, j, n, s))
            else:  # contact (ξ ≤ 0): the spring and the dashpot (§3.5, §4.2)
                g = geometric(a1, a2)
                sd = {"XA": tuple(c_n * v for v in g["XA"]), "YA": tuple(c_t * v for v in g["YA"]),
                      "YB": tuple(c_t * v for v in g["YB"]), "YC": tuple(c_t * v for v in g["YC"])}
                Rd = pair_blocks(sd, n)
                R[np.ix_(ii, ii)] += Rd
                Fn = kn * abar**2 * (-xi)
                b[ii] += np.r_[-Fn * n, np.zeros(3), Fn * n, np.zeros(3)]
                # F_dash∞: the dashpot force on 1 of the affine motion, +f on 1, −f on 2, torques a_i n×f
                aff = np.r_[Uinf(x[i]), Om, Uinf(x[i] + d[k]), Om]
                f = -(Rd[0:3] @ aff)
                tq = np.cross(n, f) if c_t > 0 else np.zeros(3)
                b[ii] += np.r_[f, a1 * tq, -f, a2 * tq]
                virial_pairs = (i, j, n, d[k], Fn, Rd, aff)
                S_pairs.append(("contact",) + virial_pairs)
    U = np.linalg.solve(R, b)
    sigma = np.zeros((3, 3))
    for item in S_pairs:
        if item[0] == "contact":
            _, i, j, n, d, Fn, Rd, aff = item
            lab = np.r_[U[6 * i:6 * i + 6], U[6 * j:6 * j + 6]] + aff
            F1 = -Fn * n - Rd[0:3] @ lab  # spring + dashpot on the lab velocities (§3.5)
            sigma += 0.5 * (np.outer(d, F1) + np.outer(F1, d))
            continue
        i, j, n, s = item
        u1, w1 = U[6 * i:6 * i + 3], U[6 * i + 3:6 * i + 6]
        u2, w2 = U[6 * j:6 * j + 3], U[6 * j + 3:6 * j + 6]
        nn = np.outer(n, n) - (np.eye(3) / 3 if "traceless" in textbook else 0.0)
        en = E @ n
        e = n @ en
        XG, YG, YM, XM = s["XG"], s["YG"], s["YM"], s["XM"]
        YW = s["YH"] if "yh" in textbook else YM  # the scalars of the H(ω − Ω) terms
        S1 = (-(XG[0] * (n @ u1) + XG[1] * (n @ u2)) * nn - YG[0] * Q(n, u1) - YG[1] * Q(n, u2)
              - YW[0] * H(n, w1) - YW[1] * H(n, w2) + 1.5 * (XM[0] + XM[1]) * e * nn + (YM[0] + YM[1]) * Q(n, en))
        S2 = (-(XG[2] * (n @ u1) + XG[3] * (n @ u2)) * nn - YG[2] * Q(n, u1) - YG[3] * Q(n, u2)
              - YW[2] * H(n, w1) - YW[3] * H(n, w2) + 1.5 * (XM[2] + XM[3]) * e * nn + (YM[2] + YM[3]) * Q(n, en))
        sigma += S1 + S2
    V = float(np.prod(L))
    sigma = sigma / V + 2 * E / (6 * math.pi)  # the solvent 2η0E∞
    six = 6 * math.pi
    return dict(eta=six * sigma[0, 2], N1=six * (sigma[0, 0] - sigma[2, 2]), N2=six * (sigma[2, 2] - sigma[1, 1]),
                pressure=-six * np.trace(sigma) / 3, pairs=pairs, sigma=sigma)


def read_config(path):
    """(positions, radii, box) of an LF_DEM text configuration, in its own axes (spec §8.1)."""
    with open(path, encoding="utf-8") as f:
        keys = f.readline().lstrip("#").split()
        vals = [float(v) for v in f.readline().lstrip("#").split()]
        hd = dict(zip(keys, vals))
        rows = np.loadtxt(f, ndmin=2)
    return rows[:, :3], rows[:, 3], [hd["lx"], hd["ly"], hd["lz"]]


if __name__ == "__main__":
    import sys
    x, a, box = read_config(sys.argv[1])
    out = lfdem_stress(x, a, box, dict(lub_max_gap=0.5, lub_reduce_parameter=1e-3, kn=1e4,
                                       contact_relaxation_time=1e-3))
    print({k: v for k, v in out.items() if k != "sigma"})
