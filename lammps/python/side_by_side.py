"""Side by side: LAMMPS's pair_style lubricate/poly and polylub's pair_style
polylub, in the same LAMMPS binary, on the defects listed in
../shared/spec/physics.md §6.

    .venv/bin/python lammps/python/side_by_side.py      # prints the table of docs/lammps_plugin.md

tests/test_lammps_plugin_vs_lubricate_poly.py asserts the same numbers.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import polylub_lammps as pl  # noqa: E402


def _pair(a, b, gap, nvec=(1.0, 0.0, 0.0), x1=(0.0, 0.0, 0.0)):
    n = np.asarray(nvec, float); n /= np.linalg.norm(n)
    x1 = np.asarray(x1, float)
    return x1, x1 + (a + b + gap) * n


def momentum(a=1.0, b=1.4, gaps=(0.01, 0.2)):
    """|F1 + F2| / |F1| for sphere 1 moving along n (squeeze) and across n."""
    out = []
    z = np.zeros(3)
    for gap in gaps:
        x1, x2 = _pair(a, b, gap)
        for name, U1 in (("squeeze", [1.0, 0, 0]), ("shear", [0, 1.0, 0])):
            lp = pl.two_body(a, b, x1, x2, U1, z, z, z, pl.lubricate_poly_cmds(a, b, a + b + gap))
            pu = pl.two_body(a, b, x1, x2, U1, z, z, z, pl.polylub_cmds(h_min=1e-6))
            m = lambda r: float(np.linalg.norm(r["F1"] + r["F2"]) / np.linalg.norm(r["F1"]))  # noqa: E731
            out.append(dict(gap=gap, motion=name, lubricate_poly=m(lp), polylub=m(pu)))
    return out


def equal_sphere_torque(gap=0.02):
    """a = b = 1, n = x, sphere 1 rotating about y: T1_y and T2_y."""
    import polylub
    a = b = 1.0
    z = np.zeros(3); w1 = np.array([0.0, 1.0, 0.0])
    x1, x2 = _pair(a, b, gap)
    lp = pl.two_body(a, b, x1, x2, z, z, w1, z, pl.lubricate_poly_cmds(a, b, a + b + gap))
    pu = pl.two_body(a, b, x1, x2, z, z, w1, z, pl.polylub_cmds(h_min=1e-6))
    pf = pl.two_body(a, b, x1, x2, z, z, w1, z, pl.polylub_cmds(h_min=1e-6, order="full"))
    # the plugin's order "full" is pair-only (the isolated-sphere part is the
    # job of `drag yes`): compare with the same
    full = polylub.pair_lubrication(x1, x2, a, b, z, z, w1, z, form="full", order="full", pair_only=True)
    full_log = polylub.pair_lubrication(x1, x2, a, b, z, z, w1, z, form="full", order="log")
    return dict(gap=gap,
                lubricate_poly=(float(lp["T1"][1]), float(lp["T2"][1])),
                polylub_log=(float(pu["T1"][1]), float(pu["T2"][1])),
                polylub_full=(float(pf["T1"][1]), float(pf["T2"][1])),
                grand_resistance_log=(float(full_log.T1[1]), float(full_log.T2[1])),
                grand_resistance_full=(float(full.T1[1]), float(full.T2[1])))


def fluid_spin(half_widths=(6.0, 10.700518607932132, 20.0), gdot=0.1, a=1.0, b=1.4, gap=0.01):
    """An affine pair along the flow (n = x) under fix deform xy erate gdot
    remap v: both spheres move with the streaming velocity and spin with the
    fluid (omega = -gdot/2 e_z).  F1_y for several box heights Ly."""
    import polylub
    out = []
    for hw in half_widths:
        x1, x2 = _pair(a, b, gap, x1=(0.2, -0.3, 0.1))
        ylo = -hw
        U = lambda x: np.array([gdot * (x[1] - ylo), 0.0, 0.0])  # noqa: E731
        Om = np.array([0.0, 0.0, -0.5 * gdot])
        lp = pl.two_body(a, b, x1, x2, U(x1), U(x2), Om, Om, pl.lubricate_poly_cmds(a, b, a + b + gap),
                         shear_rate=gdot, box=hw)
        pu = pl.two_body(a, b, x1, x2, U(x1), U(x2), Om, Om, pl.polylub_cmds(h_min=1e-6), shear_rate=gdot,
                         box=hw, newton="on")
        E = np.zeros((3, 3)); E[0, 1] = E[1, 0] = 0.5 * gdot
        ref = polylub.pair_lubrication(pu["x1"], pu["x2"], a, b, U(x1), U(x2), Om, Om, E=E, Omega=Om,
                                       form="full", order="log")
        out.append(dict(Ly=2 * hw, lubricate_poly=float(lp["F1"][1]), polylub=float(pu["F1"][1]),
                        grand_resistance_log=float(ref.F1[1])))
    return out


def mixing(a=1.0, b=1.4, gap=-0.003):
    """An overlapping 1-2 pair; lubricate/poly given only its 1-1 and 2-2
    cutoffs (geometric mixing) versus polylub's single pair_coeff * *."""
    rng = np.random.default_rng(2)
    U1, U2, w1, w2 = rng.normal(size=(4, 3))
    x1, x2 = _pair(a, b, gap, nvec=(0.3, 0.5, -0.2))
    lp = pl.two_body(a, b, x1, x2, U1, U2, w1, w2,
                     pl.lubricate_poly_cmds(a, b, a + b, inner=1.001, mixed=True))
    pu = pl.two_body(a, b, x1, x2, U1, U2, w1, w2, pl.polylub_cmds(h_min=0.002))
    return dict(gap=gap, lubricate_poly_F1=lp["F1"].tolist(), polylub_F1=pu["F1"].tolist(),
                pair=dict(x1=x1.tolist(), x2=x2.tolist(), a=a, b=b, U1=U1.tolist(), U2=U2.tolist(),
                          w1=w1.tolist(), w2=w2.tolist(), h_min=0.002))


OMP_IN = """
package omp ${nt}
units           lj
atom_style      sphere
boundary        p p p
newton          off
comm_modify     mode single vel yes
read_data       ${data}
plugin load     ${plugin}
${pair}
neighbor        0.3 bin
variable        vtop equal 0.1*ly
velocity        all ramp vx 0.0 ${vtop} y $(ylo) $(yhi) sum no units box
set             group all omega 0 0 -0.05
set             group all vy 0.01
timestep        5e-4
fix             2 all deform 1 xy erate 0.1 remap v flip yes
dump            d all custom 1 ${dump} id fx fy fz tqx tqy tqz
dump_modify     d sort id format float %.17g
run             1
"""


def omp_threads(repeats=3):
    """Largest relative difference of the forces and torques of one step of
    the N = 500 benchmark system between 1 and 2 OpenMP threads, for
    lubricate/poly/omp and polylub/omp (several 2-thread runs)."""
    styles = {
        "lubricate/poly/omp": "pair_style lubricate/poly/omp 1.0 1 1 2.002 3.0 1 1\n"
                              "pair_coeff 1 1 2.002 3.0\npair_coeff 2 2 2.8028 4.2\npair_coeff 1 2 2.4024 3.6",
        "polylub/omp": "pair_style polylub/omp 1.0 0.002 1.0 drag yes\npair_coeff * *",
    }
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, pair in styles.items():
            inp = os.path.join(tmp, "in.omp")
            with open(inp, "w") as fh:
                fh.write(OMP_IN.replace("${pair}", pair))
            runs = []
            for k, nt in enumerate([1] + [2] * repeats):
                dump = os.path.join(tmp, f"dump.{k}")
                args = [pl.lmp_executable(), "-in", inp, "-log", "none", "-screen", "none", "-nocite",
                        "-var", "nt", str(nt), "-var", "data", pl.bench_file("data.noov_N500"),
                        "-var", "plugin", pl.ensure_plugin(), "-var", "dump", dump]
                subprocess.run(args, env=pl.subprocess_env(omp_threads=nt), check=True, timeout=120)
                d = pl.read_dump(dump)
                runs.append(np.stack([d[c] for c in ("fx", "fy", "fz", "tqx", "tqy", "tqz")], axis=1))
            ref = runs[0]
            out[name] = max(float(np.abs(r - ref).max() / np.abs(ref).max()) for r in runs[1:])
    return out


def table():
    lines = ["| defect (physics.md §6) | configuration | lubricate/poly | polylub |", "|---|---|---|---|"]
    for m in momentum():
        lines.append(f"| momentum: \\|F1+F2\\|/\\|F1\\| | a=1, b=1.4, gap {m['gap']}, {m['motion']} "
                     f"| {m['lubricate_poly']:.4f} | {m['polylub']:.1e} |")
    t = equal_sphere_torque()
    lines.append(f"| torques, equal spheres: T2_y | a=b=1, gap 0.02, ω1 = e_y "
                 f"| {t['lubricate_poly'][1]:+.3f} | {t['polylub_log'][1]:+.3f} (log), "
                 f"{t['polylub_full'][1]:+.3f} (full); grand resistance {t['grand_resistance_full'][1]:+.3f} |")
    lines.append(f"| torques, equal spheres: T1_y | same | {t['lubricate_poly'][0]:+.3f} "
                 f"| {t['polylub_log'][0]:+.3f} (log), {t['polylub_full'][0]:+.3f} (full); "
                 f"grand resistance {t['grand_resistance_full'][0]:+.3f} |")
    for s in fluid_spin():
        lines.append(f"| fluid spin under fix deform: F1_y of an affine pair along the flow "
                     f"| Ly = {s['Ly']:.2f}, γ̇ = 0.1 | {s['lubricate_poly']:+.4f} | {s['polylub']:+.4f} "
                     f"(grand resistance {s['grand_resistance_log']:+.4f}) |")
    mx = mixing()
    lines.append(f"| default mixing of cutoffs: F1_x, overlapping 1-2 pair | gap −0.003 "
                 f"| {mx['lubricate_poly_F1'][0]} | {mx['polylub_F1'][0]:.4f} |")
    om = omp_threads()
    lines.append(f"| /omp: max relative change, 2 threads vs 1 | N = 500, one step "
                 f"| {om['lubricate/poly/omp']:.1e} | {om['polylub/omp']:.1e} |")
    return "\n".join(lines)


if __name__ == "__main__":
    print(table())
