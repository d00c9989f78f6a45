"""The forms without the structure (P1) in the engine: wall time and stress history of forms full and
lammps_poly (docs/benchmarks.md, "Forms full and lammps_poly in the engine"; issue 12).  N = 200,
1:1.4 bidisperse at equal volumes, frictionless, one thread; full/log and lammps_poly/log at phi = 0.45 for
0.5 strain, full/full at phi = 0.1 for 0.1 strain (order full loses definiteness at larger phi or strain).
Writes the eta_r samples to the JSON file given, for an A/B against another build
(PYTHONPATH=<copy of its installed package>).

    .venv/bin/python benchmarks/bench_forms.py /tmp/new.json
"""
import sys, time, json, numpy as np, polylub
out = {}
for form, order, phi in (("full", "log", 0.45), ("full", "full", 0.1), ("lammps_poly", "log", 0.45)):
    susp = polylub.Suspension.random(200, phi, size_ratio=1.4, large_fraction=0.5, seed=3)
    kw = dict(form=form, order=order, threads=1)
    sim = polylub.Simulation(susp, **kw)
    t0 = time.perf_counter(); sim.run(0.1 if order == "full" else 0.5); w = time.perf_counter() - t0
    h = sim.stress_history()
    out[f"{form}/{order}"] = dict(wall=w, steps=len(h), eta=[float(v) for v in h.eta_r[::max(1, len(h)//50)]], last=float(h.eta_r[-1]))
    print(form, order, f"{w:.2f} s", len(h), "steps", f"eta_last {h.eta_r[-1]:.12g}", flush=True)
json.dump(out, open(sys.argv[1], "w"))
