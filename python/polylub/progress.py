"""Progress of a run: a live bar on a terminal (rich), periodic log lines otherwise."""

from __future__ import annotations

import logging
import sys
import time

__all__ = ["Progress"]

logger = logging.getLogger("polylub")


def _fmt_eta(seconds):
    if seconds is None or seconds != seconds or seconds == float("inf"):
        return "?"
    seconds = int(seconds)
    h, rem = divmod(seconds, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    """``update(done, step, eta_r_mean)`` with ``done`` the strain run so far out of ``total``."""

    def __init__(self, total, quiet=False, log=None, every_s=10.0, stream=None):
        self.total = float(total)
        self.quiet = quiet
        self.every_s = float(every_s)
        self.stream = stream if stream is not None else sys.stderr
        self.t0 = time.perf_counter()
        self.t_last = -1e300
        self.start = None
        self.step0 = None
        self.bar = None
        self.task = None
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        if not quiet and self.tty:
            try:
                from rich.progress import BarColumn, Progress as RichProgress, TextColumn, TimeRemainingColumn
                from rich.console import Console
            except ImportError:  # rich is a dependency; fall back to log lines without it
                self.tty = False
            else:
                self.bar = RichProgress(TextColumn("strain {task.fields[strain]}"), BarColumn(),
                                        TextColumn("eta_r {task.fields[eta]}"),
                                        TextColumn("{task.fields[rate]} steps/s"), TextColumn("ETA"),
                                        TimeRemainingColumn(), console=Console(file=self.stream),
                                        transient=False)
                self.bar.start()
                self.task = self.bar.add_task("run", total=self.total, strain="0", eta="-", rate="-")

    def update(self, done, step, eta_r):
        now = time.perf_counter()
        if self.start is None:
            self.start, self.step0, self.t0 = done, step, now
        el = now - self.t0
        rate = (step - self.step0) / el if el > 0 else 0.0
        eta_s = el * (self.total - done) / (done - self.start) if done > self.start else None
        eta_txt = "-" if eta_r is None else f"{eta_r:.4g}"
        if self.bar is not None:
            self.bar.update(self.task, completed=done, strain=f"{done:.3f}/{self.total:g}", eta=eta_txt,
                            rate=f"{rate:.0f}")
        elif not self.quiet and (now - self.t_last >= self.every_s or done >= self.total):
            self.t_last = now
            logger.info("strain %.4f/%g  step %d  eta_r(mean) %s  %.0f steps/s  ETA %s", done, self.total, step,
                        eta_txt, rate, _fmt_eta(eta_s))

    def close(self):
        if self.bar is not None:
            self.bar.stop()
            self.bar = None
