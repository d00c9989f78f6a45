"""What the protocol validations (reversal.py, oscillation.py) share: the config of their runs, up to the
[[protocol]] segments, and running each run in its own directory (resumed from its checkpoint if it has one,
skipped if it is done), one core per run."""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from concurrent.futures import ProcessPoolExecutor

#: N = {n}, 1:1.4 bidisperse at equal volumes (the default), frictionless, the default (rigid-limit) contacts
HEAD = """[system]
n = {n}
phi = {phi}
seed = {seed}
[contact]
friction = 0.0
[run]
skip_strain = 1.0
threads = 1
[output]
checkpoint_every = 0.5
trajectory_every = 1.0
plots = false
"""


def launch(d: str, config: str):
    """Runs the config text into directory d, or resumes it there; (d, exit code)."""
    if os.path.exists(os.path.join(d, "summary.json")):
        return d, 0
    os.makedirs(os.path.dirname(d), exist_ok=True)
    cfg = d + ".toml"
    with open(cfg, "w", encoding="utf-8") as f:
        f.write(config)
    if os.path.exists(os.path.join(d, "checkpoint", "state.npz")):
        cmd = [sys.executable, "-m", "polylub", "resume", d, "--quiet"]
    else:
        cmd = [sys.executable, "-m", "polylub", "run", cfg, "--out", d, "--quiet"]
    return d, subprocess.call(cmd, env=dict(os.environ, OMP_NUM_THREADS="1"), stdout=subprocess.DEVNULL)


def run_all(one, todo, jobs: int) -> int:
    """one(item) -> (directory, exit code) for every item of todo, `jobs` at a time; the exit codes or'ed."""
    rc = 0
    with ProcessPoolExecutor(jobs) as ex:
        for d, code in ex.map(one, todo):
            print(f"{d}: {'ok' if code == 0 else f'exit {code}'}", flush=True)
            rc |= code
    return rc


def cli(doc: str, run, collect, argv=None) -> int:
    """``SCRIPT run [--jobs J]`` or ``SCRIPT collect``."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=("run", "collect"))
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args(argv)
    return run(a.jobs) if a.what == "run" else collect()
