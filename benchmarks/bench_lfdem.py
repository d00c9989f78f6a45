"""polylub against LF_DEM like for like (issue 13): LF_DEM's configuration and settings, one thread.

    .venv/bin/python benchmarks/bench_lfdem.py                      # both integrators, 1 strain unit each
    .venv/bin/python benchmarks/bench_lfdem.py --strain 2 --integrators predictor_corrector
    .venv/bin/python benchmarks/bench_lfdem.py --preset --integrators predictor_corrector   # LF_DEM's own model
    .venv/bin/python benchmarks/bench_lfdem.py --tols 1e-6 1e-5        # an A/B of two tolerances in one run

The system is LF_DEM's own configuration (tests/data/lfdem/D3N500VF0.55Bidi1.4_0.5Cubic_1.dat, a copy of
../shared/bench/lfdem/: N = 500, 1:1.4 bidisperse at equal volumes, phi = 0.55), frictionless, rate control,
with the settings the issue gave both codes: shift regularisation h_min = 1e-3, range xi < 0.5, kn = 1e4 in
units of 6 pi mu a gamma_dot (polylub kn = 6 pi 1e4, kt = kn/2, explicit springs), the largest non-affine
displacement 1e-3 a per step (step_length 1e-3, max_displacement 1) and gamma_dot dt <= 1e-3, no Einstein
stresslet.  The solver runs at the engine's default tolerance (its error budget: docs/engine.md §5); LF_DEM
solves directly.  Reported per integrator: ms per step, steps per strain, s per strain, CG iterations per step,
and eta_r, N1, N2 over the run's second half.  LF_DEM's figures on the development VM (the issue, predictor-
corrector, CHOLMOD): 85-90 ms per step, 3,170 steps per strain, 271-333 s per strain.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

import numpy as np

import polylub
from polylub import io

HERE = os.path.dirname(os.path.abspath(__file__))
CONF = os.path.join(HERE, "..", "tests", "data", "lfdem", "D3N500VF0.55Bidi1.4_0.5Cubic_1.dat")
LFDEM = dict(ms_per_step=(85.0, 90.0), steps_per_strain=3170.0, s_per_strain=(271.0, 333.0))


# the settings the issue gave both codes (the docstring), as Simulation keywords
SETTINGS = dict(friction=0.0, kn=6.0 * math.pi * 1e4, kt=3.0 * math.pi * 1e4, contact_scheme="explicit", h_min=1e-3,
                h_max=0.5, regularization="shift", einstein=False, step_length=1e-3, max_displacement=1.0,
                max_strain_step=1e-3)


def configuration() -> polylub.Suspension:
    """LF_DEM's configuration file, read with polylub.io."""
    f = io.load(CONF)
    return polylub.Suspension(f.positions, f.radii, f.box)


def run(integrator, strain, threads=1, preset=False, tol=None):
    """preset: LF_DEM's whole model (`[model] preset = "lfdem"`: form lfdem, its contacts and dashpots), as
    `polylub run p_mu0.txt conf.dat` runs it; otherwise polylub's form with LF_DEM's settings."""
    s = configuration()
    if preset:
        from polylub import presets
        kw = presets.simulation_kwargs("lfdem", friction=0.0, kn=SETTINGS["kn"], kt=SETTINGS["kt"],
                                       integrator=integrator, threads=threads)
    else:
        kw = dict(SETTINGS, integrator=integrator, threads=threads)
    if tol is not None:
        kw["tol"] = tol
    sim = polylub.Simulation(s, **kw)
    t0 = time.perf_counter()
    sim.run(strain)
    wall = time.perf_counter() - t0
    h = sim.stress_history()
    steps = sim.step
    r = sim.rheology(skip_strain=0.5 * strain)
    return dict(integrator=integrator, tol=sim.params["tol"], strain=strain, threads=sim.threads, steps=steps, wall_s=wall,
                ms_per_step=1e3 * wall / steps, steps_per_strain=steps / strain, s_per_strain=wall / strain,
                iterations_per_step=float(np.mean(h.iterations)), eta_r=r.eta_r, eta_r_err=r.eta_r_err, N1=r.N1,
                N2=r.N2, pressure=r.pressure)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--strain", type=float, default=1.0)
    ap.add_argument("--integrators", nargs="*", default=["euler", "predictor_corrector"],
                    choices=["euler", "predictor_corrector"])
    ap.add_argument("--tols", type=float, nargs="*", default=[],
                    help="run each integrator at these solver tolerances, interleaved (default: the engine's)")
    ap.add_argument("--json", default=None, help="write the results here")
    ap.add_argument("--preset", action="store_true", help="LF_DEM's whole model (the lfdem preset)")
    a = ap.parse_args(argv)
    if not a.strain > 0:
        print("bench_lfdem.py: error: --strain: must be > 0", file=sys.stderr)
        return 2
    if any(not 0 < t < 1 for t in a.tols):
        print("bench_lfdem.py: error: --tols: each must be in (0, 1)", file=sys.stderr)
        return 2
    rows = [run(i, a.strain, preset=a.preset, tol=t) for i in a.integrators for t in (a.tols or [None])]
    print("| integrator (tol) | ms/step | steps per strain | s per strain | CG it./step | ratio to LF_DEM (s per strain) "
          "| η_r | N1 | N2 |")
    print("|---|---|---|---|---|---|---|---|---|")
    lo, hi = LFDEM["s_per_strain"]
    for r in rows:
        print(f"| {r['integrator']} ({r['tol']:g}) | {r['ms_per_step']:.2f} | {r['steps_per_strain']:.0f} | {r['s_per_strain']:.1f} "
              f"| {r['iterations_per_step']:.0f} | {lo / r['s_per_strain']:.0f}–{hi / r['s_per_strain']:.0f}× "
              f"| {r['eta_r']:.2f} ± {r['eta_r_err']:.2f} | {r['N1']:.2f} | {r['N2']:.2f} |")
    print(f"| LF_DEM (the issue) | {LFDEM['ms_per_step'][0]:.0f}–{LFDEM['ms_per_step'][1]:.0f} | "
          f"{LFDEM['steps_per_strain']:.0f} | {lo:.0f}–{hi:.0f} | – | 1 | | | |")
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump(rows, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
