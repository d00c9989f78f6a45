"""The frictional rigid-limit system of issue 13's last item, for an A/B of two installs in one run
(docs/benchmarks.md, "Like for like with LF_DEM", fourteenth session): N = 500, 1:1.4 bidisperse at equal
volumes, phi = 0.54, mu_s = 1, implicit springs at kn = 1e8 (kt = kn/2), rate control, seed 0, 0.3 strain from
the packing, one thread.  Prints one JSON line: wall, s per strain, steps, ms per step, CG iterations and set
passes per step.  TOL: the solver tolerance, or "default" for the install's own.

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/ab/frictional_ab.py default
    PYTHONPATH=/tmp/pkg4 OMP_NUM_THREADS=1 .venv/bin/python benchmarks/ab/frictional_ab.py default   # an older build
"""
import json
import sys
import time

import numpy as np

import polylub

tol = float(sys.argv[1]) if len(sys.argv) > 1 and sys.argv[1] != "default" else None
susp = polylub.Suspension.random(500, 0.54, size_ratio=1.4, large_fraction=0.5, seed=0)
kw = dict(friction=1.0, threads=1, kn=1e8)
if tol:
    kw["tol"] = tol
sim = polylub.Simulation(susp, **kw)
t0 = time.perf_counter()
sim.run(0.3)
w = time.perf_counter() - t0
h = sim.stress_history()
print(json.dumps(dict(file=polylub.__file__, tol=tol, wall=w, s_per_strain=w / 0.3, steps=len(h),
                      ms_per_step=1e3 * w / len(h), it=float(np.mean(h.iterations)), passes=float(np.mean(h.passes)))))
