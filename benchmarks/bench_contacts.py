"""Cost and rheology of the contact schemes side by side (docs/benchmarks.md,
"Contacts in the rigid limit"; issue 11).

One frictional system (N spheres, 1:1.4 bidisperse at equal volumes, phi,
mu_s = 1), run in this one process with:
  * the former soft default: explicit springs, kn = 1e4, kt = 5e3, tol = 1e-10;
  * implicit springs at fixed kn = 1e6, 1e7, 1e8 (kt = kn/2);
  * implicit springs with the default overlap target (the registry's, 2e-4) and the
    --overlap targets (default: the former 1e-3).
Prints, per run: wall seconds per strain, steps per strain, CG iterations per
step, active-set passes per step, eta_r (block error), N1, N2, Pi, the sliding
fraction of the frictional contacts and the largest overlap, averaged after
--skip strain.  One thread.

    .venv/bin/python benchmarks/bench_contacts.py --n 200 --phi 0.52 --strain 3 --seeds 0 1
    .venv/bin/python benchmarks/bench_contacts.py --seeds 1 --kn 1e6 1e8 --overlap --tols 1e-6 1e-5
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

import polylub
from polylub.params import DEFAULT_OVERLAP


def run(susp, strain, skip, **kw):
    sim = polylub.Simulation(susp, friction=1.0, threads=1, **kw)
    t0 = time.perf_counter()
    sim.run(strain)
    wall = time.perf_counter() - t0
    h = sim.stress_history()
    r = sim.rheology(skip_strain=skip)
    late = h.strain >= skip
    return dict(wall_per_strain=wall / strain, steps_per_strain=len(h) / strain,
                it_per_step=float(np.mean(h.iterations)), passes=float(np.mean(h.passes)),
                eta_r=r.eta_r, eta_r_err=r.eta_r_err, N1=r.N1, N2=r.N2, Pi=r.pressure,
                sliding=float(h.sliding[late].sum() / max(1, h.frictional[late].sum())),
                overlap_max=float(h.overlap_max[late].max()), kn_mean=float(h.kn[late].mean()))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--phi", type=float, default=0.52)
    ap.add_argument("--strain", type=float, default=3.0)
    ap.add_argument("--skip", type=float, default=1.0)
    ap.add_argument("--seeds", type=int, nargs="+", default=[0])
    ap.add_argument("--kn", type=float, nargs="*", default=[1e6, 1e7, 1e8])
    ap.add_argument("--overlap", type=float, nargs="*", default=[1e-3], help="overlap targets besides the default")
    ap.add_argument("--tols", type=float, nargs="*", default=[],
                    help="run each implicit case at these solver tolerances (default: the engine's default only)")
    ap.add_argument("--json", help="write the results here")
    a = ap.parse_args()
    if any(not 0 < t < 1 for t in a.tols):
        print("bench_contacts.py: error: --tols: each must be in (0, 1)", file=sys.stderr)
        return 2
    # the former default: soft explicit springs, solved to 1e-10
    cases = [("explicit kn=1e4 tol=1e-10 (former default)", dict(kn=1e4, kt=5e3, contact_scheme="explicit", tol=1e-10))]
    cases += [(f"implicit kn={kn:g}", dict(kn=kn)) for kn in a.kn]
    cases += [(f"implicit overlap={o:g}", dict(overlap=o)) for o in a.overlap]
    cases += [(f"implicit default (overlap={DEFAULT_OVERLAP:g})", {})]
    if a.tols:  # the implicit cases at each tolerance, interleaved (an A/B in one run)
        cases = cases[:1] + [(f"{name} tol={t:g}", dict(kw, tol=t)) for name, kw in cases[1:] for t in a.tols]
    out = []
    for seed in a.seeds:
        susp = polylub.Suspension.random(a.n, a.phi, size_ratio=1.4, large_fraction=0.5, seed=seed)
        for name, kw in cases:
            r = run(susp, a.strain, a.skip, **kw)
            r.update(case=name, seed=seed)
            out.append(r)
            print(f"seed {seed} {name:52s} {r['wall_per_strain']:7.1f} s/strain {r['steps_per_strain']:6.0f} "
                  f"steps/strain {r['it_per_step']:5.0f} it/step {r['passes']:4.2f} passes  "
                  f"eta_r {r['eta_r']:7.2f} ± {r['eta_r_err']:5.2f}  N1 {r['N1']:7.2f} N2 {r['N2']:7.2f} "
                  f"Pi {r['Pi']:7.2f}  sliding {r['sliding']:.3f}  overlap {r['overlap_max']:.2e}  "
                  f"kn {r['kn_mean']:.3g}", flush=True)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    sys.exit(main())
