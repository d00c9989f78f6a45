"""The solver tolerance's error budget (issue 13; docs/validation.md §2.8, docs/engine.md §5).

Samples configurations along a sheared trajectory and solves each one afresh (a
cold solve after a checkpoint, the worst case: a running simulation starts every
solve from an extrapolated guess) at several tolerances of the relative residual
||b - A V|| / ||b||.  Against a 1e-10 solve of the same configuration it reports
the error of eta_r, N1 and N2, each relative to eta_r (N1 is small and changes
sign, so its own value is no scale): the median and the largest over the
configurations.  The default tolerance is the loosest whose largest error stays
below 1e-4 in every system.

    .venv/bin/python validation/tolerance_budget.py                       # the four systems, N = 200
    .venv/bin/python validation/tolerance_budget.py --systems phi054 --n 500
"""

from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np

import polylub

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "benchmarks"))
import bench_lfdem  # noqa: E402  (LF_DEM's configuration and settings, written once there)

TOLS = (1e-6, 1e-5, 3e-5, 1e-4, 3e-4)
REFERENCE = 1e-10
BUDGET = 1e-4
# name: (phi, friction, keywords); the lfdem system is LF_DEM's configuration and settings (bench_lfdem.py)
SYSTEMS = {
    "phi052": (0.52, 1.0, {}),
    "phi052_kn1e8": (0.52, 1.0, dict(kn=1e8)),
    "phi054": (0.54, 1.0, {}),
    "phi062_frictionless": (0.62, 0.0, {}),
    "lfdem": (0.55, 0.0, {k: v for k, v in bench_lfdem.SETTINGS.items() if k != "friction"}),
}


def _start(name, n, seed):
    phi, friction, kw = SYSTEMS[name]
    if name == "lfdem":
        susp = bench_lfdem.configuration()
    else:
        susp = polylub.Suspension.random(n, phi, size_ratio=1.4, large_fraction=0.5, seed=seed)
    return polylub.Simulation(susp, friction=friction, threads=1, **kw)


def measure(name, n=200, seed=1, warm=1.0, configurations=16, spacing=0.05, tols=TOLS):
    """Errors of eta_r, N1, N2 (relative to eta_r) against the reference solve, per tolerance."""
    sim = _start(name, n, seed)
    sim.run(warm if name != "lfdem" else min(warm, 0.3))
    values = {t: [] for t in (REFERENCE,) + tuple(tols)}
    for _ in range(configurations):
        sim.run(spacing)
        cp = sim.checkpoint()
        for tol in values:
            c = dict(cp, params=dict(cp["params"], tol=tol))
            st = polylub.Simulation.from_checkpoint(c).compute_stress()
            values[tol].append((st.eta_r, st.N1, st.N2))
    ref = np.asarray(values[REFERENCE])
    rows = []
    for tol in tols:
        d = np.abs(np.asarray(values[tol]) - ref) / np.abs(ref[:, :1])
        rows.append(dict(system=name, tol=tol, median=[float(v) for v in np.median(d, axis=0)],
                         max=[float(v) for v in d.max(axis=0)]))
    return rows, float(ref[:, 0].mean())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--systems", nargs="*", default=["phi052", "phi052_kn1e8", "phi062_frictionless", "lfdem"],
                    choices=sorted(SYSTEMS))
    ap.add_argument("--n", type=int, default=200, help="spheres (not for lfdem, whose configuration has 500)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--configurations", type=int, default=16)
    ap.add_argument("--json", default=None, help="also write the rows here")
    a = ap.parse_args(argv)
    if a.n < 2 or a.configurations < 1:
        print("tolerance_budget.py: error: --n must be >= 2 and --configurations >= 1", file=sys.stderr)
        return 2
    out = []
    print("| system | tol | median error of η_r, N1, N2 (relative to η_r) | largest | within 1e-4 |")
    print("|---|---|---|---|---|")
    for name in a.systems:
        rows, eta = measure(name, a.n, a.seed, configurations=a.configurations)
        for r in rows:
            ok = "yes" if max(r["max"]) < BUDGET else "no"
            print(f"| {name} (η_r ≈ {eta:.0f}) | {r['tol']:.0e} | " + ", ".join(f"{v:.1e}" for v in r["median"])
                  + " | " + ", ".join(f"{v:.1e}" for v in r["max"]) + f" | {ok} |", flush=True)
        out += rows
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
