"""The ``polylub`` command (also ``python -m polylub``).

    polylub run CONFIG.toml [--set key=value ...] [--out DIR] [--quiet] [--log-level LEVEL]
    polylub run LFDEM_PARAMS LFDEM_CONF.dat [--set ...]   (an LF_DEM run: lfdem.py, docs/lfdem.md)
    polylub resume DIR [--strain TOTAL]
    polylub sweep CONFIG.toml --set-range system.phi=0.45:0.60:0.01 [--jobs N] [--out DIR]
    polylub plot DIR
    polylub info FILE
    polylub convert SRC DST [--frame K]
    polylub convert LFDEM_PARAMS RUN.toml [--conf LFDEM_CONF.dat]   (an LF_DEM parameter file as TOML)
    polylub config [CONFIG.toml] [--set ...]      (print the resolved config with every default)

Exit codes: 0 success; 2 bad input (config, file, checkpoint: one line, no
traceback); 1 a simulation that failed (the step, strain and diagnostic);
130 / 143 interrupted by SIGINT / SIGTERM after writing a checkpoint.
"""

from __future__ import annotations

import argparse
import logging
import os
import signal
import sys

__all__ = ["main"]

logger = logging.getLogger("polylub")


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2
        sys.stderr.write(f"polylub: error: {message}\n")
        raise SystemExit(2)


def _parser():
    p = _Parser(prog="polylub", description="Lubrication-dominated shear simulations of polydisperse suspensions.")
    p.add_argument("--version", action="store_true", help="print the version and exit")
    sub = p.add_subparsers(dest="command", parser_class=_Parser)

    def common(sp):
        sp.add_argument("--quiet", action="store_true", help="no progress output")
        sp.add_argument("--log-level", default="INFO", help="DEBUG, INFO, WARNING or ERROR (default INFO)")

    r = sub.add_parser("run", help="run the simulation a TOML config (or an LF_DEM parameter file) describes")
    r.add_argument("config", help="a TOML config, or an LF_DEM parameter file (any other extension)")
    r.add_argument("configuration", nargs="?", help="with an LF_DEM parameter file: the LF_DEM configuration")
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a config key")
    r.add_argument("--out", help="output directory (default: <config name>_run)")
    common(r)
    s = sub.add_parser("resume", help="continue an interrupted run from its checkpoint")
    s.add_argument("dir")
    s.add_argument("--strain", type=float, help="run to this total strain instead of run.strain")
    common(s)
    w = sub.add_parser("sweep", help="run state points in parallel and fit the flow curve")
    w.add_argument("config")
    w.add_argument("--set-range", action="append", default=[], metavar="KEY=A:B:STEP",
                   help="swept key: start:stop:step (stop included) or v1,v2,...")
    w.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    w.add_argument("--jobs", type=int, default=1, help="state points run at once")
    w.add_argument("--out", help="sweep directory (default: <config name>_sweep)")
    common(w)
    pl = sub.add_parser("plot", help="redraw the plots of a run or sweep directory")
    pl.add_argument("dir")
    common(pl)
    i = sub.add_parser("info", help="summarise a trajectory or configuration file")
    i.add_argument("file")
    common(i)
    c = sub.add_parser("convert", help="convert configurations between GSD, LAMMPS data, extended XYZ and LF_DEM text (.dat)")
    c.add_argument("src")
    c.add_argument("dst")
    c.add_argument("--frame", type=int, default=-1, help="frame of a trajectory (default: the last)")
    c.add_argument("--conf", help="SRC an LF_DEM parameter file, DST a .toml: the LF_DEM configuration to start from")
    common(c)
    g = sub.add_parser("config", help="print a resolved config (every key with its default)")
    g.add_argument("config", nargs="?")
    g.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    common(g)
    return p


def _pm(err):
    """' ± err', or ' (one cycle: no error)' where there is none."""
    return f" ± {err:.2g}" if err is not None else " (one cycle: no error)"


def _g(x):
    return "-" if x is None else f"{x:.2g}"


def _report(summary, out=None):
    stages = summary.get("protocol") or []
    for k, stg in enumerate(stages):
        if stg["kind"] == "oscillation":
            o = stg.get("oscillation")
            flow = (f"strain amplitude {stg['value']:.4g}" if stg["control"] == "rate"
                    else f"stress amplitude {stg['value']:.4g}") + f", omega {stg['omega']:.4g}"
            res = (f"G' = {o['G_storage']:.4g}{_pm(o['G_storage_err'])}, G'' = {o['G_loss']:.4g}"
                   f"{_pm(o['G_loss_err'])} (mu/time), eta'_r = G''/(mu omega) = {o['eta_prime_r']:.4g}, "
                   f"measured strain amplitude {o['strain_amplitude']:.4g}, I3/I1 = {_g(o['I3_I1'])} "
                   f"(cycles {stg['skip_cycles']} to {stg['cycles']})"
                   if o else f"no moduli ({stg.get('steady_note', '')})")
            print(f"stage {k} (oscillation, {flow}): {res}")
            continue
        s = stg.get("steady")
        flow = (f"shear_rate {stg['value']:.4g}" if stg["control"] == "rate" else f"stress {stg['value']:.4g}")
        res = (f"eta_r = {s['eta_r']:.5g} ± {s['eta_r_err']:.2g}" + ("" if s["stationary"] else " (not steady)")
               if s else f"no average ({stg.get('steady_note', '')})")
        print(f"stage {k} ({stg['kind']}, {flow}, strain {stg['start']:.4g} to {stg['end']:.4g}): {res}")
    st = summary.get("steady")
    if not st:
        if not (stages and stages[-1]["kind"] == "oscillation"):
            print(f"polylub: strain {summary['strain']:.4g} run; no steady average ({summary.get('steady_note', '')})")
    else:
        _report_steady(summary, st, out)
    _report_contacts(summary)


def _report_steady(summary, st, out):
    print(f"eta_r = {st['eta_r']:.5g} ± {st['eta_r_err']:.2g}   N1 = {st['N1']:.4g} ± {st['N1_err']:.2g}   "
          f"N2 = {st['N2']:.4g} ± {st['N2_err']:.2g}   Pi = {st['pressure']:.4g} ± {st['pressure_err']:.2g}   "
          f"(units of mu*gamma_dot; strain {st['strain_window'][0]:.3g} to {st['strain_window'][1]:.3g}, "
          f"contacts/sphere {st['contact_number']:.3g})")
    if st.get("stationary"):
        print(f"steady: {st['steady_note']}")
    else:
        stages = summary.get("protocol")
        total = (stages[-1]["end"] if stages else summary["config"]["run"]["strain"]) + st.get("suggest_strain", 0.0)
        hint = f"; continue with: polylub resume {out} --strain {total:.3g}" if out else ""
        why = st["steady_note"].removeprefix("not steady: ")
        print(f"warning: NOT STEADY (do not publish these averages as steady values): {why}{hint}")


def _report_contacts(summary):
    c = summary.get("contacts")
    if c:
        target = (f"overlap target {c['overlap_target']:.3g}, " if c["overlap_target"] is not None
                  else "fixed stiffness, ")
        print(f"contacts: {c['scheme']} springs, {target}kn = {c['kn_mean']:.3g} (range {c['kn_min']:.3g} to "
              f"{c['kn_max']:.3g}), largest overlap {c['overlap_max']:.3g} (median of the per-row maxima "
              f"{c['overlap_max_median']:.3g}, mean 99th percentile {c['overlap_p99_mean']:.3g}) of the smaller radius")
        if c.get("step_factor_mean") is not None and c["scheme"] == "implicit":
            print(f"contact set: steps at {100 * c['step_factor_mean']:.0f} % of the adaptive step on average (the "
                  f"step factor), {c['resolves_mean']:.2g} repeated solves per step (docs/contact.md §5, \"The step\")")
        if c.get("frozen_share", 0.0) > 0.01:
            print(f"warning: {100 * c['frozen_share']:.1f} % of the steps kept a frozen contact set (it did not "
                  f"hold within contact.max_passes/2 solves; docs/contact.md §5): check the result against a smaller "
                  f"run.max_displacement")


def _dispatch(a):
    from . import runner
    if a.command == "run":
        out = a.out or os.path.splitext(os.path.basename(a.config))[0] + "_run"
        config = a.config
        if not a.config.endswith(".toml"):  # an LF_DEM parameter file and its configuration (lfdem.py)
            from .lfdem import lfdem_config
            if not a.configuration:
                raise _config_error(f"{a.config}: an LF_DEM parameter file runs with its configuration: "
                                    f"polylub run {a.config} CONF.dat (a polylub config ends in .toml)")
            config = lfdem_config(a.config, a.configuration)
        elif a.configuration:
            raise _config_error(f"{a.configuration}: a configuration argument goes with an LF_DEM parameter file; "
                                "in a TOML config set system.distribution = 'file' and system.file")
        s = runner.start_run(config, a.set, out, quiet=a.quiet)
        _report(s, out)
        if not a.quiet:
            print(f"outputs in {out}")
    elif a.command == "resume":
        _report(runner.resume_run(a.dir, quiet=a.quiet, strain=a.strain), a.dir)
    elif a.command == "sweep":
        from .sweep import parse_range, run_sweep
        if not a.set_range:
            raise _config_error("--set-range: give at least one swept key, e.g. system.phi=0.45:0.60:0.01")
        if a.jobs < 1:
            raise _config_error(f"--jobs: must be >= 1, got {a.jobs}")
        rows, fit = run_sweep(a.config, [parse_range(r) for r in a.set_range], a.set, a.out, a.jobs, a.quiet)
        for r in rows:
            key = next(iter(r))
            flag = "" if r.get("stationary") else "   NOT STEADY (left out of the fit; see its summary.json)"
            print(f"{key} = {r[key]}: eta_r = {r['eta_r']:.5g} ± {r['eta_r_err']:.2g}{flag}")
        if fit:
            print(f"phi_J = {fit['phi_J']:.4f} ± {fit['phi_J_err']:.4f} (eta_r = C (1 - phi/phi_J)^-2, "
                  f"C = {fit['C']:.3g})")
    elif a.command == "plot":
        from .plots import plot_run, plot_sweep
        if os.path.exists(os.path.join(a.dir, "flow_curve.csv")):
            plot_sweep(a.dir)
            print(os.path.join(a.dir, "flow_curve.png"))
        elif os.path.exists(os.path.join(a.dir, "rheology.csv")):
            plot_run(a.dir)
            print(os.path.join(a.dir, "rheology.png"))
        else:
            raise _config_error(f"{a.dir}: neither a run directory (rheology.csv) nor a sweep (flow_curve.csv)")
    elif a.command == "info":
        from .io import format_info, info
        print(format_info(info(a.file)))
    elif a.command == "convert":
        if a.dst.endswith(".toml"):  # an LF_DEM parameter file as a polylub config (lfdem.py)
            from ._atomic import atomic_write_text
            from .config import dump_toml, resolve
            from .lfdem import lfdem_config
            atomic_write_text(a.dst, dump_toml(resolve(lfdem_config(a.src, a.conf), source=a.src)))
        elif a.conf:
            raise _config_error("--conf: only when converting an LF_DEM parameter file to a .toml config")
        else:
            from .io import convert
            convert(a.src, a.dst, index=a.frame)
        print(f"{a.src} -> {a.dst}")
    elif a.command == "config":
        from .config import dump_toml, load_config, parse_override, resolve
        cfg = load_config(a.config, a.set) if a.config else resolve({}, [parse_override(s) for s in a.set])
        print(dump_toml(cfg))


def _config_error(msg):
    from .config import ConfigError
    return ConfigError(msg)


def main(argv=None) -> int:
    a = _parser().parse_args(argv)
    if a.version:
        from . import __version__
        print(f"polylub {__version__}")
        return 0
    if a.command is None:
        _parser().print_help()
        return 2
    level = getattr(logging, str(a.log_level).upper(), None)
    if not isinstance(level, int):
        sys.stderr.write(f"polylub: error: --log-level: unknown level {a.log_level!r} "
                         f"(DEBUG, INFO, WARNING, ERROR)\n")
        return 2
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("polylub: %(message)s"))
    logger.handlers[:] = [handler]
    logger.setLevel(logging.WARNING if a.quiet else level)
    logger.propagate = False
    from .config import ConfigError
    from .runner import Interrupted, RunError
    from .sweep import SweepInterrupted
    try:
        _dispatch(a)
    except (Interrupted, SweepInterrupted) as e:
        sys.stderr.write(f"polylub: {e}\n")
        return 128 + int(e.signum)
    except KeyboardInterrupt:
        sys.stderr.write("polylub: stopped; the last checkpoint stands\n")
        return 128 + signal.SIGINT
    except RunError as e:
        sys.stderr.write(f"polylub: simulation failed: {e}\n")
        return 1
    except (ConfigError, ValueError, OSError) as e:
        msg = str(e) if not isinstance(e, OSError) or not e.filename else f"{e.filename}: {e.strerror}"
        sys.stderr.write(f"polylub: error: {msg}\n")
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
