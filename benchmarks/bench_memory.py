"""Peak memory and time of the engine at large N (issue 13: N = 10^6 must run a step in under 16 GiB).

    .venv/bin/python benchmarks/bench_memory.py                  # N = 10^6, phi = 0.55, frictionless, 1 step
    .venv/bin/python benchmarks/bench_memory.py --n 100000 --steps 3 --friction 1

The system: the seeded 1:1.4 bidisperse packing at equal volumes (polylub.Suspension.random), the engine's
defaults (simplified form, implicit contacts at the default overlap target, the default solver tolerance),
rate control.  Prints the packing's time, the first solve (a cold start from zero velocities), the time of each
of the --steps steps with its CG iterations, the pairs per sphere and the process's peak resident memory
(getrusage's ru_maxrss: the packing, the Python objects and the engine together), in GiB and in bytes per sphere.
Run it alone: the peak is the process's, not the machine's.
"""

from __future__ import annotations

import argparse
import json
import resource
import sys
import time

import numpy as np

import polylub


def peak_gib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 / 2**30  # ru_maxrss is in KiB on Linux


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--phi", type=float, default=0.55)
    ap.add_argument("--friction", type=float, default=0.0)
    ap.add_argument("--steps", type=int, default=1)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", default=None, help="also write the figures here")
    a = ap.parse_args(argv)
    for bad, msg in ((a.n < 2, "--n: must be >= 2"), (a.steps < 1, "--steps: must be >= 1"),
                     (not 0 < a.phi < 0.74, "--phi: must be in (0, 0.74)")):
        if bad:
            print(f"bench_memory.py: error: {msg}", file=sys.stderr)
            return 2
    out = dict(n=a.n, phi=a.phi, friction=a.friction, threads=a.threads)
    t0 = time.perf_counter()
    susp = polylub.Suspension.random(a.n, a.phi, size_ratio=1.4, large_fraction=0.5, seed=a.seed)
    out["packing_s"] = time.perf_counter() - t0
    out["peak_gib_after_packing"] = peak_gib()
    print(f"N = {a.n:,}, phi = {a.phi}: packing {out['packing_s']:.1f} s, peak {out['peak_gib_after_packing']:.2f} GiB",
          flush=True)
    sim = polylub.Simulation(susp, friction=a.friction, threads=a.threads)
    t0 = time.perf_counter()
    sim.compute_stress()
    out["first_solve_s"] = time.perf_counter() - t0
    print(f"first solve (cold): {out['first_solve_s']:.1f} s, peak {peak_gib():.2f} GiB", flush=True)
    steps = []
    for _ in range(a.steps):
        t0 = time.perf_counter()
        sim.step_once(1)
        steps.append(time.perf_counter() - t0)
        print(f"step {sim.step}: {steps[-1]:.1f} s, peak {peak_gib():.2f} GiB", flush=True)
    h = sim.stress_history()
    out["step_s"] = steps
    out["iterations"] = [int(v) for v in np.asarray(h.iterations)[-a.steps:]]
    out["pairs_per_sphere"] = float(np.asarray(h.pairs)[-1] / a.n)
    out["peak_gib"] = peak_gib()
    out["bytes_per_sphere"] = out["peak_gib"] * 2**30 / a.n
    out["threads_used"] = sim.threads
    print(f"| N | threads | packing, s | first solve, s | s per step (CG it.) | pairs per sphere | peak memory, GiB "
          f"| bytes per sphere |\n|---|---|---|---|---|---|---|---|\n"
          f"| {a.n:,} | {sim.threads} | {out['packing_s']:.0f} | {out['first_solve_s']:.0f} | "
          + ", ".join(f"{s:.1f} ({i})" for s, i in zip(steps, out["iterations"]))
          + f" | {out['pairs_per_sphere']:.1f} | {out['peak_gib']:.2f} | {out['bytes_per_sphere']:,.0f} |")
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
