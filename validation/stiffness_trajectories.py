"""Stiffness and step convergence of the dynamics itself (docs/validation.md §2.8).

Runs one configuration at several contact stiffnesses (or, with --vary step, at the
default stiffness with several steps) for a short strain and compares eta_r(gamma)
with the stiffest (the finest): while the trajectories stay together (before the
chaotic divergence of the suspension), equal curves mean that the dynamics no longer
depends on kn (on the step), which a comparison of long-run means cannot show below
its scatter.

    .venv/bin/python validation/stiffness_trajectories.py --n 200 --phi 0.52 --strain 0.4
    .venv/bin/python validation/stiffness_trajectories.py --n 200 --phi 0.52 --strain 0.4 --vary step
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

import polylub

CASES = (("kn = 1e7", dict(kn=1e7)), ("overlap 1e-3 (the former default)", dict(overlap=1e-3)),
         ("overlap 2e-4 (the default)", {}), ("kn = 1e8", dict(kn=1e8)), ("kn = 1e9", dict(kn=1e9)))
STEPS = (("max_displacement = 1 (the default)", {}), ("max_displacement = 0.5", dict(max_displacement=0.5)),
         ("max_displacement = 0.25", dict(max_displacement=0.25)))


def run(n, phi, strain, friction, seed, points=40, cases=CASES):
    curves = {}
    for label, kw in cases:
        s = polylub.Suspension.random(n, phi, size_ratio=1.4, large_fraction=0.5, seed=seed)
        sim = polylub.Simulation(s, friction=friction, threads=1, **kw)
        sim.run(strain)
        h = sim.stress_history()
        curves[label] = (h.strain, h.eta_r)
    grid = np.linspace(strain / points, strain, points)
    ref = np.interp(grid, *curves[cases[-1][0]])
    rows = []
    for label, (g, e) in curves.items():
        v = np.interp(grid, g, e)
        rows.append(dict(stiffness=label, median_dev=float(np.median(np.abs(v - ref) / ref)),
                         mean_eta_r=float(v.mean())))
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--phi", type=float, default=0.52)
    ap.add_argument("--strain", type=float, default=0.4)
    ap.add_argument("--friction", type=float, default=1.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--vary", choices=("stiffness", "step"), default="stiffness")
    ap.add_argument("--json", default=None, help="also write the rows here")
    a = ap.parse_args(argv)
    cases = CASES if a.vary == "stiffness" else STEPS
    rows = run(a.n, a.phi, a.strain, a.friction, a.seed, cases=cases)
    print(f"| {a.vary} | median relative deviation from {cases[-1][0]} | mean eta_r |")
    print("|---|---|---|")
    for r in rows:
        print(f"| {r['stiffness']} | {100 * r['median_dev']:.1f} % | {r['mean_eta_r']:.1f} |")
    if a.json:
        with open(a.json, "w", encoding="utf-8") as f:
            json.dump(rows, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
