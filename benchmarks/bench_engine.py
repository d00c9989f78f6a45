"""Engine speed: time per step and per unit strain, and the scaling with N.

    python benchmarks/bench_engine.py            # N = 500, 1000, 4000 table + quick scaling (to 4000)
    python benchmarks/bench_engine.py --full     # scaling up to N = 50,000 (minutes)
    python benchmarks/bench_engine.py --sizes 500 1000 --steps 20

Setup (the issue's anchor): bidisperse 1:1.4, equal volumes, phi = 0.55, the
physics of the figures (simplified form, order "log", h_min = 1e-3, h_max = 0.5,
explicit springs kn = 1e4, kt = 5e3), tolerance 1e-10, adaptive dt with the largest
non-affine displacement step_length * a_min = 1e-3 per step (LF_DEM's criterion).
Each case starts from the same seeded packing, takes `--warmup` steps, then
times `--steps` steps (wall clock).  "per unit strain" = time per step x steps
per unit strain measured over the timed steps (from a fresh packing this is
the start-up transient, not the steady state: a long run's steps per strain
differ).  The LF_DEM anchor (the issue: N = 500, phi = 0.55, frictionless,
predictor-corrector, one core) is about 85 ms per step and 290 s per unit
strain; compare it with the "predictor_corrector" rows.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

import numpy as np

import polylub
from polylub import _core


def case(n, phi, mu, threads, integrator, warmup, steps, seed=0):
    susp = polylub.Suspension.random(n, phi, seed=seed)
    # the settings of docs/benchmarks.md's figures (the defaults since then are
    # implicit contacts at an overlap target and tol 1e-6; issue 13 re-measures)
    sim = polylub.Simulation(susp, friction=mu, threads=threads, integrator=integrator, kn=1e4, kt=5e3,
                             contact_scheme="explicit", tol=1e-10)
    t0 = time.perf_counter()
    sim.compute_stress()
    first = time.perf_counter() - t0
    if warmup:
        sim.step_once(warmup)
    g0, k0 = sim.strain, sim.step
    t0 = time.perf_counter()
    sim.step_once(steps)
    wall = time.perf_counter() - t0
    h = sim.stress_history()
    it = h.iterations[-steps:]
    dstrain = sim.strain - g0
    per_step = wall / steps
    steps_per_strain = (sim.step - k0) / dstrain
    return dict(n=n, phi=phi, mu_s=mu, threads=sim.threads, integrator=integrator, ms_per_step=1e3 * per_step,
                us_per_particle_step=1e6 * per_step / n, steps_per_strain=steps_per_strain,
                s_per_strain=per_step * steps_per_strain, iterations_per_step=float(np.mean(it)),
                first_solve_ms=1e3 * first, contacts_per_particle=float(2 * h.contacts[-1] / n),
                pairs_per_particle=float(h.pairs[-1] / n))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="*", default=[500, 1000, 4000])
    ap.add_argument("--phi", type=float, default=0.55)
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--warmup", type=int, default=5)
    ap.add_argument("--full", action="store_true", help="scaling plot up to N = 50,000")
    ap.add_argument("--scaling", type=int, nargs="*", default=None, help="sizes of the scaling plot")
    ap.add_argument("--no-table", action="store_true")
    ap.add_argument("--plot", default=os.path.join(os.path.dirname(__file__), "..", "docs", "img",
                                                   "engine_scaling.png"))
    ap.add_argument("--json", default=None, help="write all results here")
    args = ap.parse_args(argv)
    all_threads = _core.max_threads()
    results = {"table": [], "scaling": []}

    if not args.no_table:
        print(f"# engine benchmark: phi = {args.phi}, {args.steps} timed steps after {args.warmup} "
              f"({all_threads} threads available)")
        print("| N | mu_s | integrator | threads | ms/step | us/(particle step) | steps/strain | s/strain | "
              "CG its/step |")
        print("|---|---|---|---|---|---|---|---|---|")
        for n in args.sizes:
            for mu in (0.0, 1.0):
                for integ in ("euler", "predictor_corrector"):
                    for th in sorted({1, all_threads}):
                        if integ == "predictor_corrector" and n > 1000:
                            continue
                        r = case(n, args.phi, mu, th, integ, args.warmup, args.steps)
                        results["table"].append(r)
                        print(f"| {n} | {mu:g} | {integ} | {r['threads']} | {r['ms_per_step']:.2f} | "
                              f"{r['us_per_particle_step']:.2f} | {r['steps_per_strain']:.0f} | "
                              f"{r['s_per_strain']:.1f} | {r['iterations_per_step']:.0f} |", flush=True)

    sizes = args.scaling or ([500, 1000, 2000, 5000, 10000, 20000, 50000] if args.full else [500, 1000, 2000, 4000])
    print("\n# scaling (mu_s = 0, euler, one thread)")
    print("| N | ms/step | us/(particle step) | CG its/step | pairs/particle |")
    print("|---|---|---|---|---|")
    for n in sizes:
        steps = max(5, min(args.steps, int(3e5 / n)))
        r = case(n, args.phi, 0.0, 1, "euler", 2, steps)
        results["scaling"].append(r)
        print(f"| {n} | {r['ms_per_step']:.1f} | {r['us_per_particle_step']:.2f} | {r['iterations_per_step']:.0f} | "
              f"{r['pairs_per_particle']:.2f} |", flush=True)

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        N = np.array([r["n"] for r in results["scaling"]])
        us = np.array([r["us_per_particle_step"] for r in results["scaling"]])
        its = np.array([r["iterations_per_step"] for r in results["scaling"]])
        fig, ax = plt.subplots(1, 2, figsize=(9, 3.6))
        ax[0].semilogx(N, us, "o-", label="polylub engine, 1 thread")
        ax[0].set_xlabel("N")
        ax[0].set_ylabel("time per particle per step [us]")
        ax[0].set_title(f"phi = {args.phi}, frictionless, Euler")
        ax[0].grid(True, which="both", alpha=0.3)
        ax[0].legend()
        ax[0].set_ylim(0, 1.25 * us.max())
        ax[0].set_yscale("linear")
        ax[1].semilogx(N, its, "s-", color="C1")
        ax[1].set_ylim(0, 1.25 * its.max())
        ax[1].set_xlabel("N")
        ax[1].set_ylabel("CG iterations per step (tol 1e-10)")
        ax[1].grid(True, which="both", alpha=0.3)
        fig.tight_layout()
        os.makedirs(os.path.dirname(os.path.abspath(args.plot)), exist_ok=True)
        fig.savefig(args.plot, dpi=120)
        print(f"\nplot: {os.path.abspath(args.plot)}")
    except ImportError:
        print("matplotlib not installed: no plot", file=sys.stderr)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)


if __name__ == "__main__":
    main()
