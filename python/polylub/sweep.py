"""``polylub sweep``: state points in parallel processes, a flow curve and its jamming fit.

Each state point is an ordinary run directory ``DIR/<key>=<value>[,...]``
(run with ``polylub run``, continued with ``polylub resume``), so a sweep that
is interrupted resumes point by point: finished points are kept, checkpointed
ones are resumed, the others start.  The flow curve is ``flow_curve.csv``; for
a sweep of ``system.phi`` the divergence eta_r = C (1 - phi/phi_J)^-2 is
fitted (flowcurve.py) into ``flow_curve.json`` and drawn in ``flow_curve.png``.
"""

from __future__ import annotations

import concurrent.futures as cf
import itertools
import json
import os
import signal
import subprocess
import sys
import threading

import numpy as np

from ._atomic import write_text
from .config import ConfigError, load_config, parse_override
from .flowcurve import CURVE_COLUMNS, fit_divergence, write_flow_curve
from .plots import plot_sweep

__all__ = ["parse_range", "run_sweep", "collect", "SweepInterrupted"]


class SweepInterrupted(Exception):
    """SIGINT/SIGTERM during a sweep: the running points were checkpointed, the others not started."""

    def __init__(self, signum, out):
        super().__init__(f"sweep interrupted by {signal.Signals(signum).name}: the running state points wrote "
                         f"checkpoints; run the same command again to resume ({out})")
        self.signum = signum


class _Children:
    """The state points' processes, so that an interrupted sweep can stop them cleanly."""

    def __init__(self):
        self.lock = threading.Lock()
        self.live = set()
        self.stop = threading.Event()

    def run(self, cmd, env):
        with self.lock:
            if self.stop.is_set():
                return None, "not started"
            # own session: a terminal's ^C reaches the sweep only, which forwards one SIGINT
            p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env,
                                 start_new_session=True)
            self.live.add(p)
        try:
            _, err = p.communicate()
        finally:
            with self.lock:
                self.live.discard(p)
        return p.returncode, (err.strip().splitlines() or [""])[-1]

    def interrupt(self):
        with self.lock:
            self.stop.set()
            procs = list(self.live)
        for p in procs:
            p.send_signal(signal.SIGINT)
        for p in procs:
            p.wait()


def parse_range(text):
    """'section.key=start:stop:step' (stop included) or 'section.key=v1,v2,...' -> (key, values)."""
    if "=" not in text:
        raise ConfigError(f"--set-range {text}: expected section.key=start:stop:step or section.key=v1,v2,...")
    key, spec = text.split("=", 1)
    try:
        if ":" in spec:
            a, b, s = (float(x) for x in spec.split(":"))
            if not s > 0 or b < a:
                raise ValueError
            k = int(np.floor((b - a) / s + 1e-9))
            values = [round(a + i * s, 12) for i in range(k + 1)]
        else:
            values = [parse_override(f"{key}={v}")[2] for v in spec.split(",") if v.strip()]
    except ValueError:
        raise ConfigError(f"--set-range {text}: the range must be start:stop:step with step > 0 and stop >= start, "
                          f"or a comma-separated list") from None
    if not values:
        raise ConfigError(f"--set-range {text}: no values")
    return key.strip(), values


def _points(ranges):
    keys = [k for k, _ in ranges]
    return keys, [dict(zip(keys, combo)) for combo in itertools.product(*[v for _, v in ranges])]


def _name(point):
    return ",".join(f"{k.split('.')[-1]}={v:g}" if isinstance(v, float) else f"{k.split('.')[-1]}={v}"
                    for k, v in point.items())


def _run_point(children, config, overrides, point, out, quiet, threads=1):
    """One state point in a child process; returns (name, returncode, last stderr line)."""
    sets = list(overrides) + [f"{k}={json.dumps(v)}" for k, v in point.items()]
    if os.path.exists(os.path.join(out, "summary.json")) and _completed(out):
        return out, 0, "done before"
    if os.path.exists(os.path.join(out, "checkpoint", "state.npz")):
        cmd = [sys.executable, "-m", "polylub", "resume", out, "--quiet"]
    else:
        cmd = [sys.executable, "-m", "polylub", "run", config, "--out", out, "--quiet"]
        for s in sets:
            cmd += ["--set", s]
    env = dict(os.environ)
    env.setdefault("OMP_NUM_THREADS", str(threads))
    rc, last = children.run(cmd, env)
    return out, rc, last


def _completed(out):
    try:
        with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
            return bool(json.load(f).get("completed"))
    except (OSError, ValueError):
        return False


def run_sweep(config, ranges, overrides=(), out=None, jobs=1, quiet=False, log=print):
    """Runs every state point (``jobs`` at a time), then writes the flow curve; returns its rows and fit."""
    load_config(config, overrides)  # the fixed part must be valid
    keys, points = _points(ranges)
    for p in points:  # every point must be valid before anything runs
        load_config(config, list(overrides) + [f"{k}={json.dumps(v)}" for k, v in p.items()])
    if out is None:
        out = os.path.splitext(os.path.basename(str(config)))[0] + "_sweep"
    os.makedirs(out, exist_ok=True)
    write_text(os.path.join(out, "sweep.json"), json.dumps(dict(config=os.path.abspath(config), keys=keys,
                                                                points=points, overrides=list(overrides)),
                                                           indent=2) + "\n")
    failures = []
    threads = max(1, (os.cpu_count() or 1) // max(1, int(jobs)))
    children = _Children()
    caught = []

    def on_signal(signum, _frame):
        caught.append(signum)
        raise KeyboardInterrupt

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    ex = cf.ThreadPoolExecutor(max_workers=max(1, int(jobs)))
    try:
        futs = [ex.submit(_run_point, children, config, overrides, p, os.path.join(out, _name(p)), quiet, threads)
                for p in points]
        for f in cf.as_completed(futs):
            path, rc, last = f.result()
            if rc is None:
                continue
            if rc != 0:
                failures.append(f"{path}: {last}")
            if not quiet:
                log(f"{os.path.basename(path)}: {'ok' if rc == 0 else 'failed: ' + last}")
    except KeyboardInterrupt:
        children.interrupt()
        ex.shutdown(wait=True, cancel_futures=True)
        raise SweepInterrupted(caught[0] if caught else signal.SIGINT, out) from None
    finally:
        for s, h in old.items():
            signal.signal(s, h)
    ex.shutdown(wait=True)
    rows, fit = collect(out)
    if failures:
        raise ConfigError(f"{len(failures)} of {len(points)} state points failed; first: {failures[0]}")
    return rows, fit


def collect(out):
    """Reads every point's summary.json into flow_curve.csv (+ fit, + plot)."""
    with open(os.path.join(out, "sweep.json"), encoding="utf-8") as f:
        sw = json.load(f)
    keys, rows = sw["keys"], []
    for p in sw["points"]:
        sp = os.path.join(out, _name(p), "summary.json")
        try:
            with open(sp, encoding="utf-8") as f:
                s = json.load(f)
        except (OSError, ValueError):
            continue
        st = s.get("steady") or {}
        row = dict(p)
        for c in CURVE_COLUMNS:
            row[c] = st.get(c, float("nan"))
        row["n_particles"] = s["config"]["system"]["n"]
        row["strain"] = s.get("strain")
        row["completed"] = bool(s.get("completed"))
        row["stationary"] = bool(st.get("stationary"))
        rows.append(row)
    fit = None
    if keys[0] == "system.phi" and len(keys) == 1:
        # points whose window is not steady (steady.py) are left out of the fit, and named in it
        ok = [r for r in rows if np.isfinite(r["eta_r"]) and r["eta_r"] > 0 and r["stationary"]]
        fit = fit_divergence([r["system.phi"] for r in ok], [r["eta_r"] for r in ok], [r["eta_r_err"] for r in ok])
        if fit is not None:
            fit["excluded_not_steady"] = [r["system.phi"] for r in rows if not r["stationary"]]
    write_flow_curve(out, keys, rows, fit)
    if rows:
        plot_sweep(out)
    return rows, fit
