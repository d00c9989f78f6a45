"""``polylub run`` / ``polylub resume``: a configured shear run with safe outputs.

The run advances in segments that end on a fixed grid of strains (multiples of
``output.progress_every``, ``trajectory_every`` and ``checkpoint_every`` from
the starting strain, and the final strain).  At every segment end the engine
is synchronised (Simulation.checkpoint: a cold re-solve with a fresh neighbour
list), so a run resumed from any checkpoint takes exactly the steps that the
uninterrupted run took: ``rheology.csv`` and the trajectory frames are bitwise
identical (docs/cli.md §4).

Outputs (DIR): ``config.toml`` (resolved), ``rheology.csv`` (table.py; one
row per ``output.rheology_every`` of strain, coarsen.py), ``trajectory.gsd``,
``summary.json``, ``rheology.png``, ``checkpoint/state.npz``.  At each
checkpoint the new rows and frames are appended in place and fsynced, then the
checkpoint is written atomically with the byte size of rheology.csv and the
frame count of trajectory.gsd; a resume first cuts the two files back to those
(a part-written last row or frame included), so a ``kill -9`` at any moment
loses at most one checkpoint interval, and the cost of a checkpoint does not
grow with the length of the run.
"""

from __future__ import annotations

import json
import math
import os
import signal
import time

import numpy as np

from . import __version__
from ._atomic import write_text
from .checkpoint import load_checkpoint, save_checkpoint
from . import protocol
from .coarsen import Coarsener
from .params import DEFAULT_OVERLAP, config_message
from .config import ConfigError, dump_toml, load_config, parse_override, resolve, simulation_kwargs, with_new_keys
from .progress import Progress
from .rheology import Rheology
from .simulation import ConvergenceError, Simulation
from .suspension import Suspension
from .table import COLUMNS, LEGACY_COLUMNS, header, history_from_table, read_table, rows_text

__all__ = ["RunError", "Interrupted", "start_run", "resume_run", "summarize", "OUTPUTS"]

OUTPUTS = ("config.toml", "rheology.csv", "trajectory.gsd", "summary.json", "rheology.png", "checkpoint")


class RunError(RuntimeError):
    """The simulation failed (no convergence, non-finite state): step, strain and diagnostic."""


class Interrupted(Exception):
    def __init__(self, signum, strain, out):
        super().__init__(f"interrupted by {signal.Signals(signum).name} at strain {strain:.6g}: checkpoint written; "
                         f"continue with: polylub resume {out}")
        self.signum = signum


def build_suspension(cfg) -> tuple:
    """(Suspension, starting strain) of the [system] section."""
    s = cfg["system"]
    try:
        if s["distribution"] == "bidisperse":
            return Suspension.random(s["n"], s["phi"], s["size_ratio"], s["large_fraction"], s["seed"],
                                     s["aspect"]), 0.0
        if s["distribution"] == "lognormal":
            return Suspension.lognormal(s["n"], s["phi"], s["polydispersity"], s["seed"], aspect=s["aspect"]), 0.0
    except (ValueError, TypeError) as e:  # TypeError: an argument the binding cannot take
        # the packing's argument names (packing.hpp, suspension.py) are the [system] keys; its box_aspect is aspect
        names = {k: f"system.{k}" for k in s} | {"box_aspect": "system.aspect"}
        raise ConfigError(config_message(e, names)) from None
    from .io import load
    fr = load(s["file"])
    return Suspension(fr.positions, fr.radii, fr.box), float(fr.strain)


class _Run:
    def __init__(self, cfg, out, sim, meta, quiet, log):
        self.cfg, self.out, self.sim, self.meta = cfg, out, sim, meta
        self.quiet, self.log = quiet, log
        self.o = cfg["output"]
        self.rows_pending, self.frames_pending = "", []
        self.last_step = meta["last_step"]
        self.signal = None
        self.rows = Coarsener(self.o.get("rheology_every", 0.0), meta.get("coarsen"))
        self.columns = COLUMNS  # rheology.csv's schema (resume_run: the file's)

    # -- paths
    def path(self, name):
        return os.path.join(self.out, name)

    # -- stages (protocol.py; a run without [[protocol]] is one stage) and the accumulated strain |dγ|
    def stage(self):
        return self.meta["stages"][self.meta["stage"]]

    def done(self):
        """Accumulated strain ∫|dγ| since the start of the run."""
        return self.meta["acc"]

    def total(self):
        """The nominal length of the run (protocol.stage_windows; the progress bar's scale)."""
        return protocol.stage_windows(self.meta["stages"])[-1][1]

    def stage_end(self):
        """Where the current (steady, reversal or ramp) stage ends, in accumulated strain."""
        return self.meta["stage_acc0"] + self.stage()["length"]

    def stage_complete(self):
        st = self.stage()
        if st["kind"] == "oscillation":
            return self.meta["cycle"] >= st["cycles"]
        return self.done() >= self.stage_end() - 1e-9 * max(1.0, self.stage_end())

    def finished(self):
        return self.meta["stage"] == len(self.meta["stages"]) - 1 and self.stage_complete()

    def position(self):
        """Progress on the nominal scale of total(): the stages before, and the share of this one run."""
        st = self.stage()
        lo = protocol.stage_windows(self.meta["stages"])[self.meta["stage"]][0]
        if st["kind"] == "oscillation":
            return lo + st["length"] * self.meta["cycle"] / st["cycles"]
        return lo + min(max(self.done() - self.meta["stage_acc0"], 0.0), st["length"])

    # -- grid of segment ends
    def _next(self, every, s):
        k = math.floor(s / every + 1e-9) + 1
        return k * every

    def next_target(self):
        """The accumulated strain of the next point of the output grid, or the end of the stage."""
        done = self.done()
        nxt = min(self._next(self.o[k], done) for k in ("progress_every", "trajectory_every", "checkpoint_every"))
        return min(nxt, self.stage_end())

    def next_stage(self):
        """At the end of a stage: the flow of the next one (begin_stage), and that record as the start of
        the next row."""
        # the next stage starts where this one ends on the nominal scale (the grid points of a stress-controlled
        # stage are reached a step past them), or after an oscillation, whose strain is what it is, where it is
        start = self.done() if self.stage()["kind"] == "oscillation" else self.stage_end()
        self.meta["stage"] += 1
        self.begin_stage(start)
        h = self.sim.stress_history()
        self.rows.anchor_at(h, len(h) - 1)
        self.sim.clear_history()

    def begin_stage(self, start=0.0):
        """The flow of the current stage into force (Simulation.set_flow or set_oscillation: re-solved and
        recorded), its clock in the meta, and the rows' interval (an oscillation: rows_per_cycle per cycle)."""
        st = self.stage()
        self.meta["stage_acc0"] = start
        try:
            if st["kind"] == "oscillation":
                _set_oscillation(self.sim, st)
                self.start_clock()
            else:
                if st["control"] == "rate":
                    self.sim.set_flow(shear_rate=st["value"])
                else:
                    self.sim.set_flow(stress=st["value"])
                self.rows.by_time(None)
        except ConvergenceError as e:
            raise RunError(f"{e} (start of protocol stage {self.meta['stage']}, strain {self.sim.strain:.6g})") from None
        except ValueError as e:
            raise ConfigError(f"protocol[{st['segment']}]: {e}") from None

    def start_clock(self):
        """An oscillation's clock from now (its phase origin): cycles done, t0, and rows_per_cycle rows per cycle."""
        st = self.stage()
        self.meta["cycle"], self.meta["osc_t0"] = 0, self.sim.time
        self.rows.by_time(st["period"] / st["rows_per_cycle"], self.sim.time)

    def _hit(self, key, done):
        every = self.o[key]
        return abs(done / every - round(done / every)) < 1e-6

    # -- data
    def collect(self):
        h = self.sim.stress_history()
        new = np.nonzero(h.step > self.last_step)[0]
        if new.size:
            bad = ~np.isfinite(h.sigma[new]).all(axis=(1, 2))
            if bad.any():
                k = new[np.argmax(bad)]
                raise RunError(f"the stress became non-finite at step {h.step[k]}, strain {h.strain[k]:.6g} "
                               f"(largest overlap {h.max_overlap[k]:.3g}, residual {h.residual[k]:.3g}); "
                               f"reduce run.max_displacement or stiffen contact.kn")
            self.rows_pending += rows_text(self.rows.rows(h, int(new[0])), stage=self.meta["stage"],
                                           columns=self.columns)
            # the progress line's mean (not of an oscillation, whose eta_r column is no viscosity: docs/cli.md §5)
            steady = self.stage()["kind"] != "oscillation" and self.done() >= self.cfg["run"]["skip_strain"]
            sel = new if steady else new[:0]
            acc = self.meta.setdefault("eta_acc", [0.0, 0])
            acc[0] += float(np.sum(h.eta_r[sel]))
            acc[1] += int(sel.size)
            self.last_step = int(h.step[-1])
        self.sim.clear_history()

    def frame(self):
        from .io import Frame
        st = self.sim.state()
        if not (np.isfinite(st["positions"]).all() and np.isfinite(st["velocities"]).all()):
            raise RunError(f"non-finite positions or velocities at step {st['step']}, strain {st['strain']:.6g}")
        c = self.sim.contacts()
        n = st["radii"].size
        counts = np.bincount(c["i"].astype(np.int64), minlength=n) + np.bincount(c["j"].astype(np.int64),
                                                                                   minlength=n)
        s = self.sim.compute_stress()
        ps = self.sim.particle_stress()
        log = {"eta_r": s.eta_r, "N1": s.N1, "N2": s.N2, "pressure": s.pressure, "shear_rate": st["shear_rate"],
               "sigma": s.sigma[[0, 1, 2, 0, 0, 1], [0, 1, 2, 1, 2, 2]], "contacts_total": int(c["i"].size),
               "particles/contacts": counts.astype(np.int32), "particles/angle": st["angles"]}
        for k, v in ps.items():
            log[f"particles/stresslet_{k}"] = v
        self.frames_pending.append(Frame(positions=st["positions"], radii=st["radii"], box=st["box"],
                                         strain=st["strain"], velocities=st["velocities"], omega=st["omega"],
                                         step=int(st["step"]), time=float(st["time"]), log=log))

    def flush(self, elapsed):
        from .io import write_gsd
        t0 = time.perf_counter()
        if self.rows_pending:
            path = self.path("rheology.csv")
            with open(path, "a", encoding="utf-8", newline="\n") as f:  # in place: O(rows added)
                f.write(self.rows_pending)
                f.flush()
                os.fsync(f.fileno())
            self.meta["rows"] += self.rows_pending.count("\n")
            self.rows_pending = ""
        self.meta["rheology_bytes"] = os.path.getsize(self.path("rheology.csv"))
        if self.frames_pending:
            write_gsd(self.path("trajectory.gsd"), self.frames_pending,
                      mode="a" if os.path.exists(self.path("trajectory.gsd")) else "w")  # appends in place
            self.meta["frames"] += len(self.frames_pending)
            self.frames_pending = []
        self.meta["last_step"] = self.last_step
        self.meta["wall_s"] = elapsed
        self.meta["coarsen"] = self.rows.state()
        t1 = time.perf_counter()
        state = self.sim.checkpoint()
        t2 = time.perf_counter()
        self.meta["output_s"] = self.meta.get("output_s", 0.0) + (t1 - t0)
        self.meta["checkpoint_solve_s"] = self.meta.get("checkpoint_solve_s", 0.0) + (t2 - t1)
        save_checkpoint(self.path(os.path.join("checkpoint", "state.npz")), state, self.meta)
        self.meta["output_s"] += time.perf_counter() - t2

    # -- loop
    def loop(self):
        t_start = time.perf_counter()
        wall0 = self.meta["wall_s"]
        prog = Progress(self.total(), quiet=self.quiet, log=self.log, every_s=self.o["log_every"])
        prog.update(self.position(), self.sim.step, self._running_mean())
        handlers = {s: signal.signal(s, self._on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
        try:
            while not self.finished():
                st = self.stage()
                try:
                    if st["kind"] == "oscillation":
                        # one cycle, landing on its end in time: a stroboscopic frame and a checkpoint at each
                        t_end = self.meta["osc_t0"] + (self.meta["cycle"] + 1) * st["period"]
                        self.meta["acc"] += self.sim.run_until(t_end)
                        self.meta["cycle"] += 1
                        frame = checkpoint = True
                    else:
                        planned = self.next_target()
                        tol = 1e-9 * max(1.0, planned)
                        self.meta["acc"] += self.sim.run_accumulated(planned - self.done())
                        # the grid point reached: under rate control exactly, under stress control the first
                        # step at or past it (run_to), which counts as the point itself for frames and checkpoints
                        done = planned if self.done() >= planned - tol else self.done()
                        frame, checkpoint = self._hit("trajectory_every", done), self._hit("checkpoint_every", done)
                except ConvergenceError as e:
                    raise RunError(f"{e} (strain {self.sim.strain:.6g})") from None
                last = self.finished()
                self.collect()
                if not last and self.stage_complete():
                    self.next_stage()  # before the frame and the checkpoint: they hold the new flow
                if frame or last:
                    t0 = time.perf_counter()
                    self.frame()
                    self.meta["frames_s"] = self.meta.get("frames_s", 0.0) + time.perf_counter() - t0
                elapsed = wall0 + time.perf_counter() - t_start
                if checkpoint or last or self.signal is not None:
                    self.flush(elapsed)
                else:
                    self.sim.synchronize()  # an exact-restart point (a SIGINT checkpoint may come here)
                prog.update(self.position(), self.sim.step, self._running_mean())
                if self.signal is not None:
                    raise Interrupted(self.signal, self.sim.strain, self.out)
        finally:
            prog.close()
            for s, h in handlers.items():
                signal.signal(s, h)
        return wall0 + time.perf_counter() - t_start

    def _on_signal(self, signum, _frame):
        if self.signal is not None:  # a second signal: stop now, the last checkpoint stands
            raise KeyboardInterrupt
        self.signal = signum

    def _running_mean(self):
        acc = self.meta.get("eta_acc", [0.0, 0])
        return acc[0] / acc[1] if acc[1] else None


def _set_oscillation(sim, st):
    """The oscillation of stage st into force (Simulation.set_oscillation: re-solved and recorded)."""
    key = "strain_amplitude" if st["control"] == "rate" else "stress_amplitude"
    sim.set_oscillation(**{key: st["value"]}, omega=st["omega"], steps_per_cycle=st["steps_per_cycle"])


def _prepare_dir(out):
    if os.path.exists(os.path.join(out, "checkpoint", "state.npz")) or os.path.exists(os.path.join(out, "rheology.csv")):
        raise ConfigError(f"{out}: already holds a run; continue it with 'polylub resume {out}' or choose another --out")
    os.makedirs(os.path.join(out, "checkpoint"), exist_ok=True)


def start_run(config_path, overrides=(), out=None, quiet=False, log=None):
    """Runs a config from scratch into ``out`` (default: the config's name beside it). Returns the summary.
    ``config_path`` may be a TOML dict instead (lfdem.py's), with ``out`` given."""
    if isinstance(config_path, dict):
        cfg = resolve(config_path, [parse_override(o) for o in overrides], source="LF_DEM parameters")
    else:
        cfg = load_config(config_path, overrides)
    if out is None:
        out = os.path.splitext(os.path.basename(str(config_path)))[0] + "_run"
    susp, strain0 = build_suspension(cfg)
    st = run_stages(cfg)
    kw = simulation_kwargs(cfg)
    kw.update(control=st[0]["control"])  # the flow of the first stage (a protocol may start with a step)
    if st[0]["control"] == "rate":  # an oscillation starts at its largest rate, gamma_0 omega
        kw.update(shear_rate=st[0]["value"] * st[0].get("omega", 1.0), stress=None)
    else:
        kw.update(stress=st[0]["value"])
    try:  # the first solve (an oscillation's, when the run starts with one) before anything is written
        sim = Simulation(susp, **kw, strain=strain0)
        if st[0]["kind"] == "oscillation":
            _set_oscillation(sim, st[0])
        sim.compute_stress()
    except ConvergenceError as e:
        raise RunError(f"{e} (initial configuration, strain {strain0:g})") from None
    except ValueError as e:  # the engine's and the API's checks name keywords: say the config's keys
        raise ConfigError(config_message(e)) from None
    _prepare_dir(out)
    write_text(os.path.join(out, "config.toml"), dump_toml(cfg))
    write_text(os.path.join(out, "rheology.csv"), header())
    meta = dict(config=cfg, strain0=strain0, stages=st, stage=0, acc=0.0, stage_acc0=0.0,
                rows=0, frames=0, last_step=-1, wall_s=0.0, n=susp.n, segments=1)
    r = _Run(cfg, out, sim, meta, quiet, log)
    if st[0]["kind"] == "oscillation":
        r.start_clock()
    r.collect()
    r.frame()
    r.flush(0.0)
    return _finish(r, r.loop())


def run_stages(cfg) -> list:
    """The stages of a run (protocol.py): the [[protocol]] segments, or one steady stage of run.strain."""
    fl = cfg["flow"]
    control = fl["control"]
    value = fl["stress"] if control == "stress" else fl["shear_rate"]
    if cfg.get("protocol"):
        return protocol.stages(cfg["protocol"], control, value)
    return [dict(kind="steady", segment=0, level=0, control=control, value=value, length=cfg["run"]["strain"])]


def resume_run(out, quiet=False, log=None, strain=None):
    """Continues the run in ``out`` from its checkpoint (to ``strain`` in total if given)."""
    if not os.path.isdir(out):
        raise ConfigError(f"{out}: no such run directory")
    state, meta = load_checkpoint(os.path.join(out, "checkpoint", "state.npz"))
    path = os.path.join(out, "rheology.csv")
    try:
        with open(path, encoding="utf-8") as f:
            head = f.readline()
    except OSError as e:
        raise ConfigError(f"{path}: cannot read ({e.strerror})") from None
    if head not in (header(), header(LEGACY_COLUMNS)):
        raise ConfigError(f"{path}: its columns are not those of polylub {__version__} (written by another "
                          "version); start a new run")
    columns = COLUMNS if head == header() else LEGACY_COLUMNS  # an older table goes on in its own schema
    _trim(out, meta)
    cfg = meta["config"] = with_new_keys(meta["config"])  # a checkpoint of an older polylub: the keys added since
    if strain is not None:
        if not (strain > 0 and math.isfinite(strain)):
            raise ConfigError(f"--strain: must be > 0, got {strain!r}")
        if meta["stages"][-1]["kind"] == "oscillation":
            raise ConfigError("--strain: the run ends in an oscillation, whose length is its cycles; add a "
                              "[[protocol]] segment in a new run instead")
        cfg["run"]["strain"] = float(strain)
        # the last stage runs on to the new total (a protocol's last segment is extended): in accumulated strain
        # from where it started when it has (the total that summary.json and the NOT STEADY hint give, after an
        # oscillation too), on the nominal scale otherwise
        st = meta["stages"]
        if meta["stage"] == len(st) - 1:
            st[-1]["length"] = max(float(strain) - meta["stage_acc0"], 0.0)
        else:
            st[-1]["length"] = max(st[-1]["length"] + float(strain) - protocol.stage_windows(st)[-1][1], 0.0)
        write_text(os.path.join(out, "config.toml"), dump_toml(cfg))
    try:
        sim = Simulation.from_checkpoint(state)
    except ValueError as e:
        raise ConfigError(f"{out}/checkpoint/state.npz: {e}") from None
    meta["segments"] = meta.get("segments", 1) + 1
    r = _Run(cfg, out, sim, meta, quiet, log)
    r.columns = columns
    return _finish(r, r.loop())


def _trim(out, meta):
    """Cuts rheology.csv and trajectory.gsd back to what the checkpoint counted."""
    from .io import gsd_frame_count, truncate_gsd
    path = os.path.join(out, "rheology.csv")
    try:
        size = os.path.getsize(path)
    except OSError as e:
        raise ConfigError(f"{path}: cannot read ({e.strerror})") from None
    keep = meta.get("rheology_bytes")
    if keep is None:  # a checkpoint of an older polylub: by rows
        with open(path, encoding="utf-8") as f:
            lines = f.readlines()
        if len(lines) < 1 + meta["rows"]:
            raise ConfigError(f"{path}: has {len(lines) - 1} rows, the checkpoint expects {meta['rows']}")
        keep = sum(len(x.encode("utf-8")) for x in lines[:1 + meta["rows"]])
    if size < keep:
        raise ConfigError(f"{path}: has {size} bytes, the checkpoint expects {keep} ({meta['rows']} rows)")
    if size > keep:
        with open(path, "r+b") as f:  # in place: the rows after the checkpoint, a part-written one included
            f.truncate(keep)
            f.flush()
            os.fsync(f.fileno())
    traj = os.path.join(out, "trajectory.gsd")
    have = gsd_frame_count(traj) if os.path.exists(traj) else 0
    if have < meta["frames"]:
        raise ConfigError(f"{traj}: has {have} frames, the checkpoint expects {meta['frames']}")
    if have > meta["frames"]:
        truncate_gsd(traj, meta["frames"])


def _plain(rh) -> dict:
    return {k: (v if not isinstance(v, tuple) else list(v)) for k, v in rh.__dict__.items()}


def stage_summaries(t: dict, cfg: dict, n: int) -> list:
    """Per protocol stage (the rows of its ``stage`` column): its flow, its window of accumulated strain, and
    the averages over the rows after min(run.skip_strain, half the stage) (Rheology.from_history), or for an
    oscillation its moduli (oscillation.moduli)."""
    from .oscillation import moduli
    st = run_stages(cfg)
    acc = protocol.accumulated(t["strain"])
    stage = np.asarray(t["stage"], dtype=np.int64)
    mu = cfg["flow"]["viscosity"]
    out = []
    for k, s in enumerate(st):
        keep = stage == k
        idx = np.nonzero(keep)[0]
        lo = float(acc[max(idx[0] - 1, 0)]) if idx.size else (out[-1]["end"] if out else 0.0)
        hi = float(acc[idx[-1]]) if idx.size else lo
        row = dict(s, start=lo, end=hi)
        sub = {c: v[keep] for c, v in t.items()}
        if s["kind"] == "oscillation":
            row["steady"] = None
            try:
                first = int(idx[0])
                t0 = float(t["time"][first] - (t["span"][first] if t["span"][first] > 0 else t["dt"][first]))
                row["oscillation"] = moduli(sub, s["omega"], t0, s["cycles"], s["skip_cycles"], mu)
                row["oscillation"]["t0"] = t0
            except (ValueError, IndexError) as e:
                row["oscillation"], row["steady_note"] = None, str(e) or "no rows"
            out.append(row)
            continue
        try:
            h = history_from_table(sub, n, mu)
            rh = Rheology.from_history(h, min(cfg["run"]["skip_strain"], 0.5 * s["length"]), s["control"],
                                       s["value"])
        except (ValueError, IndexError) as e:
            row["steady"], row["steady_note"] = None, str(e) or "no rows"
        else:
            row["steady"] = _plain(rh)
        out.append(row)
    return out


def summarize(out, cfg=None, wall=None, completed=None, n=None) -> dict:
    """Steady-state averages of DIR/rheology.csv (skipping run.skip_strain), as in summary.json.  ``n``: the
    number of spheres (default: the checkpoint's, which a run from a file needs; system.n otherwise)."""
    if cfg is None or (n is None and cfg["system"]["distribution"] == "file"):
        meta = load_checkpoint(os.path.join(out, "checkpoint", "state.npz"))[1]
        cfg = cfg or with_new_keys(meta["config"])
        n = n or meta.get("n")
    t = read_table(os.path.join(out, "rheology.csv"))
    n = n or (cfg["system"]["n"] if cfg["system"]["distribution"] != "file" else None)
    h = history_from_table(t, n or 1, cfg["flow"]["viscosity"])
    summary = dict(version=__version__, completed=completed, strain=float(h.strain[-1]) if len(h) else 0.0,
                   steps=int(h.step[-1]) if len(h) else 0, config=cfg)
    skip = cfg["run"]["skip_strain"]
    if cfg.get("protocol"):
        # each stage on its own (protocol.py); "steady" is the last stage's
        summary["protocol"] = stage_summaries(t, cfg, n or 1)
        last = summary["protocol"][-1] if summary["protocol"] else {}
        summary["steady"] = last.get("steady")
        if summary["steady"] is None:
            summary["steady_note"] = ("the run ends in an oscillation: its moduli are protocol[-1].oscillation"
                                      if last.get("kind") == "oscillation" and last.get("oscillation")
                                      else last.get("steady_note", "no rows"))
    else:
        try:
            rh = Rheology.from_history(h, skip, cfg["flow"]["control"], cfg["flow"]["stress"])
        except ValueError as e:
            summary["steady"] = None
            summary["steady_note"] = str(e)
        else:
            summary["steady"] = _plain(rh)
    if len(h):
        w = h.strain >= h.strain[0] + skip if len(h) > 1 else np.ones(len(h), bool)
        w = w if w.any() else np.ones(len(h), bool)
        c = cfg["contact"]
        summary["contacts"] = dict(
            scheme=c["scheme"], overlap_target=(c["overlap"] if c["overlap"] is not None
                                                      else DEFAULT_OVERLAP if c["kn"] is None else None),
            kn_mean=float(np.mean(h.kn[w])), kn_min=float(np.min(h.kn[w])), kn_max=float(np.max(h.kn[w])),
            kt_mean=float(np.mean(h.kt[w])), overlap_max=float(np.max(h.overlap_max[w])),
            overlap_max_median=float(np.median(h.overlap_max[w])), overlap_p99_mean=float(np.mean(h.overlap_p99[w])),
            passes_mean=float(np.mean(h.passes[w])))
        summary["contacts"].update(_set_cost(h, w, c))
    if wall is not None:
        steps = summary["steps"]
        run_strain = float(protocol.accumulated(h.strain)[-1]) if len(h) > 1 else 0.0  # |dγ|, reversals too
        summary["timing"] = dict(wall_s=wall, steps_per_s=steps / wall if wall > 0 else None,
                                 s_per_strain=wall / run_strain if run_strain > 0 else None)
    return summary


def _set_cost(h, w, c) -> dict:
    """The implicit contact set's share of the step and its freezes (docs/contact.md §5, "The step"), over the
    rows w: ``frozen_share``, the share of the steps whose kept solve ended with a frozen set (an accuracy
    warning); ``resolves_mean``, the repeated solves per step (a set that froze halves the step and solves the
    configuration again; so does a step its velocities shortened); ``step_factor_mean``, the mean share of the
    displacement-limited step that the set allowed.  A table of the schema before these columns (table.py)
    gives the share of its rows whose mean passes reach the freeze, and no means."""
    if c["scheme"] != "implicit":
        return dict(frozen_share=0.0, resolves_mean=0.0, step_factor_mean=1.0)
    if "frozen" not in h.records:
        return dict(frozen_share=float(np.mean(h.passes[w] >= c["max_passes"] // 2)), resolves_mean=None,
                    step_factor_mean=None)
    return dict(frozen_share=float(np.mean(h.records["frozen"][w])),
                resolves_mean=float(np.mean(h.records["resolves"][w])),
                step_factor_mean=float(np.mean(h.records["step_factor"][w])))


def _finish(r, wall):
    summary = summarize(r.out, r.cfg, wall, completed=True, n=r.meta["n"])
    summary["timing"]["segments"] = r.meta.get("segments", 1)
    # the wall time of the outputs: writing (appending rows and frames, the checkpoint file), the checkpoints'
    # cold re-solve (Simulation.checkpoint) and building the trajectory frames (particle stresslets)
    t = summary["timing"]
    for k in ("output_s", "checkpoint_solve_s", "frames_s"):
        t[k] = r.meta.get(k, 0.0)
    t["output_share"] = (t["output_s"] + t["checkpoint_solve_s"] + t["frames_s"]) / wall if wall > 0 else None
    write_text(r.path("summary.json"), json.dumps(summary, indent=2, default=float) + "\n")
    if r.o["plots"]:
        from .plots import plot_run
        plot_run(r.out)
    return summary
