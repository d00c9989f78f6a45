"""Output cost of a long run (issue 14): the wall time of every checkpoint over a 20-strain run with a checkpoint
every 0.05 strain, and the share of the run's wall time spent on outputs.

    .venv/bin/python benchmarks/bench_output.py [--n 200] [--strain 20] [--every 0.05] [--copy]

Each checkpoint (runner._Run.flush: append the new rheology rows and trajectory frames, the cold re-solve of
Simulation.checkpoint, write checkpoint/state.npz) is timed in process.  --copy adds, at each checkpoint, what
the runner did before issue 14 (a full copy of rheology.csv and trajectory.gsd, extended and renamed over the
original), to show the cost that grew with the run.  Prints the mean checkpoint time over the first and the
last fifth of the run and summary.json's output share.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import tempfile
import time

import numpy as np

from polylub import runner

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=200)
    ap.add_argument("--strain", type=float, default=20.0)
    ap.add_argument("--every", type=float, default=0.05)
    ap.add_argument("--copy", action="store_true", help="also copy both data files at every checkpoint (pre-14)")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    times, copies = [], []
    flush = runner._Run.flush

    def timed(self, elapsed):
        t0 = time.perf_counter()
        if a.copy:
            for name in ("rheology.csv", "trajectory.gsd"):
                p = self.path(name)
                if os.path.exists(p):
                    shutil.copyfile(p, p + ".copy")
                    os.replace(p + ".copy", p)
            copies.append(time.perf_counter() - t0)
        flush(self, elapsed)
        times.append(time.perf_counter() - t0)

    runner._Run.flush = timed
    out = a.out or tempfile.mkdtemp(prefix="bench_output_")
    shutil.rmtree(out, ignore_errors=True)
    s = runner.start_run(os.path.join(ROOT, "examples", "bidisperse_shear.toml"),
                         [f"system.n={a.n}", f"run.strain={a.strain}", f"output.checkpoint_every={a.every}",
                          "output.plots=false"], out, quiet=True)
    t = np.array(times) * 1e3
    k = max(1, t.size // 5)
    tm = s["timing"]
    size = {n: os.path.getsize(os.path.join(out, n)) / 1e6 for n in ("rheology.csv", "trajectory.gsd")}
    print(f"N = {a.n}, {a.strain:g} strain, a checkpoint every {a.every:g} strain: {t.size} checkpoints"
          + (" (with the pre-14 full copies)" if a.copy else ""))
    print(f"  checkpoint ms, first fifth {t[:k].mean():.1f}, last fifth {t[-k:].mean():.1f}"
          + (f"; of which copies {1e3 * np.mean(copies[:k]):.1f} and {1e3 * np.mean(copies[-k:]):.1f}" if a.copy else ""))
    print(f"  run {tm['wall_s']:.1f} s: writing {tm['output_s']:.2f} s, checkpoint re-solves "
          f"{tm['checkpoint_solve_s']:.2f} s, frames {tm['frames_s']:.2f} s: output share "
          f"{100 * tm['output_share']:.2f} %" + (f" (+ copies {sum(copies):.2f} s)" if a.copy else ""))
    print(f"  files: rheology.csv {size['rheology.csv']:.2f} MB, trajectory.gsd {size['trajectory.gsd']:.2f} MB")
    print(json.dumps(dict(checkpoint_ms=t.round(2).tolist()[:: max(1, t.size // 40)])))


if __name__ == "__main__":
    main()
