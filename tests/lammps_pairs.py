"""The isolated-pair harness of the plugin tests: many pairs, each alone in a slab of a periodic box, run
through `pair_style polylub` and compared with the pair API (tests/test_lammps_plugin.py,
tests/test_lammps_plugin_forms.py)."""

from __future__ import annotations

import os
import sys

import numpy as np

import polylub

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "lammps", "python"))
import polylub_lammps as pl  # noqa: E402


def _f(x):
    return repr(float(x))


def _random_pairs(rng, n, gaps=None):
    out = []
    for k in range(n):
        a = float(rng.uniform(0.5, 2.0))
        b = float(a * np.exp(rng.uniform(np.log(0.25), np.log(4.0))))
        nv = rng.normal(size=3); nv /= np.linalg.norm(nv)
        xi = float(np.exp(rng.uniform(np.log(1e-4), np.log(0.95)))) if gaps is None else gaps[k]
        h = 0.5 * xi * (a + b)
        x1 = rng.uniform(-0.5, 0.5, 3)
        x2 = x1 + (a + b + h) * nv
        U1, U2, w1, w2 = rng.normal(size=(4, 3))
        out.append(dict(a=a, b=b, x1=x1, x2=x2, U1=U1, U2=U2, w1=w1, w2=w2))
    return out


SPACING = 25.0


def _run_pairs(pairs, style, newton="on", steps=0, extra=()):
    """Place each pair k at offset (k*SPACING, 0, 0) in a periodic box, run,
    and return per-atom F, T, S (stress/atom, virial only) in atom-ID order
    (pair k = atoms 2k+1, 2k+2) and the global virial pressure tensor."""
    n = len(pairs)
    L = SPACING * max(n, 2)
    lmp = pl.new_lammps()
    try:
        for c in ["units lj", "atom_style sphere", "atom_modify map array", f"newton {newton}",
                  "comm_modify vel yes", "boundary p p p",
                  f"region box block {-SPACING / 2} {L - SPACING / 2} -12 12 -12 12 units box",
                  "create_box 1 box"]:
            lmp.command(c)
        X = np.zeros((2 * n, 3)); V = np.zeros((2 * n, 3)); W = np.zeros((2 * n, 3))
        for k, p in enumerate(pairs):
            off = np.array([k * SPACING, 0.0, 0.0])
            X[2 * k] = p["x1"] + off; X[2 * k + 1] = p["x2"] + off
            V[2 * k], V[2 * k + 1], W[2 * k], W[2 * k + 1] = p["U1"], p["U2"], p["w1"], p["w2"]
            for q, r in ((0, p["a"]), (1, p["b"])):
                x = X[2 * k + q]
                lmp.command(f"create_atoms 1 single {_f(x[0])} {_f(x[1])} {_f(x[2])} units box")
                lmp.command(f"set atom {2 * k + q + 1} diameter {_f(2 * r)}")
        lmp.command("set type 1 density 1.0")
        lmp.command(style)
        lmp.command("pair_coeff * *")
        lmp.command("neighbor 0.3 bin")
        for c in extra:
            lmp.command(c)
        lmp.command("compute s all stress/atom NULL virial")
        lmp.command("compute p all pressure NULL virial")
        lmp.command("thermo_style custom step c_p[1] c_p[2] c_p[3] c_p[4] c_p[5] c_p[6]")
        pl.set_state(lmp, x=X, v=V, omega=W)
        lmp.command(f"run {steps} post no")
        F = pl.gather(lmp, "f"); T = pl.gather(lmp, "torque"); Xu = pl.gather(lmp, "x")
        nloc = lmp.extract_global("nlocal")
        ids = np.array(lmp.numpy.extract_atom("id")[:nloc])
        S = np.array(lmp.numpy.extract_compute("s", 1, 2)[:nloc])[np.argsort(ids)]
        P = np.array([lmp.extract_compute("p", 0, 1)[c] for c in range(6)])
        vol = lmp.get_thermo("vol")
        # the reference must see the same x2 - x1 (the offsets round)
        used = [dict(p, x1=Xu[2 * k], x2=Xu[2 * k + 1]) for k, p in enumerate(pairs)]
        return dict(F=F, T=T, S=S, P=P, vol=vol, pairs=used)
    finally:
        lmp.close()


def _sym6(M):
    """(…, 3, 3) → (…, 6) in LAMMPS order xx yy zz xy xz yz."""
    M = np.asarray(M)
    return np.stack([M[..., 0, 0], M[..., 1, 1], M[..., 2, 2],
                     M[..., 0, 1], M[..., 0, 2], M[..., 1, 2]], axis=-1)


def _rel(got, want, floor=1e-300):
    got = np.asarray(got, float); want = np.asarray(want, float)
    return float(np.linalg.norm(got - want) / max(np.linalg.norm(want), floor))


def _set_gaps(pairs, xis):
    """Move x2 of the first pairs along their normals to the dimensionless gaps xis."""
    for p, xi in zip(pairs, xis):
        nv = (p["x2"] - p["x1"]) / np.linalg.norm(p["x2"] - p["x1"])
        p["x2"] = p["x1"] + (p["a"] + p["b"]) * (1 + 0.5 * xi) * nv


def _reference(pairs, order, h_min, mu=1.0, strain_correction=False, E=None, Omega=None, regularization="floor",
               form="simplified", in_contact="frozen"):
    key = lambda k: np.array([p[k] for p in pairs])  # noqa: E731
    return polylub.pair_lubrication(key("x1"), key("x2"), key("a"), key("b"), key("U1"), key("U2"),
                                    key("w1"), key("w2"), E=E, Omega=Omega, mu=mu, form=form,
                                    order=order, strain_correction=strain_correction, h_min=h_min,
                                    pair_only=True, regularization=regularization, in_contact=in_contact)
