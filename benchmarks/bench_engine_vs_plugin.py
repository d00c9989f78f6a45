"""The embedded engine against the LAMMPS plugin on the same system, per unit strain.

The system is ../shared/bench/lammps/data.noov_N{500,4000}: bidisperse radii 1
and 1.4 (1:1 by number), phi = 0.40, Hookean contacts kn = 1e4, lubrication
with h_min = 0.002 and h_max = 1 (outer gap 0.5(a_i + a_j)), simplified form
at log order, one core.

  * LAMMPS + pair_style polylub (benchmarks/bench_lammps.py's input):
    explicit nve/sphere with fix deform xy erate 0.1, dt = 5e-4, so 1/(0.1 dt)
    = 20,000 steps per unit strain.  The particles carry inertia (density 1);
    the run is what LAMMPS users do today.
  * polylub's engine: inertialess force balance solved each step to 1e-10,
    adaptive dt with the largest non-affine displacement 1e-3 a_min per step
    (LF_DEM's criterion), Euler.  The configuration is read from the same data
    file with polylub.io.

The two do not integrate the same equations (inertial vs inertialess), so the
figure is the cost of one unit of strain of each as it is used, not a like-for-
like kernel comparison (that is bench_lammps.py).

    .venv/bin/python benchmarks/bench_engine_vs_plugin.py [--sizes 500,4000] [--engine-steps 200]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "lammps", "python"))

import bench_lammps as bl  # noqa: E402
import polylub_lammps as pl  # noqa: E402

import polylub  # noqa: E402
from polylub import io  # noqa: E402


def engine_case(data, steps, warmup=20):
    fr = io.read_lammps_data(data)
    susp = polylub.Suspension(fr.positions, fr.radii, fr.box)
    sim = polylub.Simulation(susp, shear_rate=0.1, kn=1e4, kt=5e3, h_min=0.002, h_max=1.0, threads=1,
                             contact_scheme="explicit", tol=1e-10)  # as the plugin: explicit Hookean springs
    sim.step_once(warmup)
    g0, k0 = sim.strain, sim.step
    t0 = time.perf_counter()
    sim.step_once(steps)
    wall = time.perf_counter() - t0
    per_step = wall / steps
    steps_per_strain = (sim.step - k0) / (sim.strain - g0)
    return dict(ms_per_step=1e3 * per_step, steps_per_strain=steps_per_strain,
                s_per_strain=per_step * steps_per_strain, n=susp.n)


def plugin_case(data, steps, tmp):
    res = bl.run_once("polylub", data, steps, 1, "thermo", tmp)
    per_step = res["loop"] / res["steps"]
    steps_per_strain = 1.0 / (0.1 * 5e-4)
    return dict(ms_per_step=1e3 * per_step, steps_per_strain=steps_per_strain,
                s_per_strain=per_step * steps_per_strain, n=res["natoms"])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", default="500,4000")
    ap.add_argument("--engine-steps", type=int, default=200)
    ap.add_argument("--plugin-steps", type=int, default=2000)
    a = ap.parse_args(argv)
    if pl.import_lammps() is None:
        sys.exit("LAMMPS unavailable: " + pl.why_unavailable())
    print(f"# load average {os.getloadavg()}")
    print("| N | code | ms/step | steps/strain | s/strain |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for n in (int(s) for s in a.sizes.split(",")):
            data = pl.bench_file(f"data.noov_N{n}")
            e = engine_case(data, a.engine_steps)
            p = plugin_case(data, a.plugin_steps if n <= 500 else a.plugin_steps // 4, tmp)
            for name, r in (("LAMMPS + pair polylub (inertial, dt 5e-4)", p),
                            ("polylub engine (inertialess)", e)):
                print(f"| {n} | {name} | {r['ms_per_step']:.3f} | {r['steps_per_strain']:.0f} | "
                      f"{r['s_per_strain']:.1f} |", flush=True)
            print(f"| {n} | ratio engine/plugin per strain | | | {e['s_per_strain'] / p['s_per_strain']:.2f} |")


if __name__ == "__main__":
    main()
