"""Two threads against one, by problem size (issue 13): the numbers behind the "auto" thread count
(src/engine/parallel.hpp, resolve_threads: one thread per kBodiesPerThread = 2,000 spheres, up to all cores).

    .venv/bin/python benchmarks/bench_threads.py                  # N = 1,000, 4,000, 16,000, 32,000
    .venv/bin/python benchmarks/bench_threads.py --sizes 1000 64000

Frictionless, phi = 0.55, the default contacts.  For each N one packing, two simulations of it (1 and 2 threads:
the same steps, the results are bit-identical), a few warm-up steps, then the median over three alternating
rounds of the wall time per step.  Run it with the second core free.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

import polylub


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="*", default=[1000, 4000, 16000, 32000])
    ap.add_argument("--phi", type=float, default=0.55)
    a = ap.parse_args(argv)
    print("| N | 1 thread, ms/step | 2 threads, ms/step | speed-up | auto threads |")
    print("|---|---|---|---|---|")
    for n in a.sizes:
        s = polylub.Suspension.random(n, a.phi, seed=1)
        sims = {t: polylub.Simulation(s, friction=0.0, threads=t) for t in (1, 2)}
        auto = polylub.Simulation(s, friction=0.0).threads
        for sim in sims.values():
            sim.step_once(2)
        steps = 6 if n <= 4000 else 3
        times = {1: [], 2: []}
        for _ in range(3):
            for t, sim in sims.items():
                t0 = time.perf_counter()
                sim.step_once(steps)
                times[t].append((time.perf_counter() - t0) / steps)
        m = {t: 1e3 * float(np.median(v)) for t, v in times.items()}
        print(f"| {n:,} | {m[1]:.2f} | {m[2]:.2f} | {m[1] / m[2]:.2f} | {auto} |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
