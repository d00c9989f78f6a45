"""The flow curves in the rigid limit (issue 11, item 4): frictional branches at mu_s = 1, 0.5 and 0.1 and the
frictionless branch, at the default contacts (implicit springs, kn set by the overlap target of params.py), with
their jamming fits.

    .venv/bin/python validation/rigid_branches.py run [--jobs 2]    # the points not yet in validation/runs/rigid
    .venv/bin/python validation/rigid_branches.py collect           # flow_curves_rigid.csv/.json and the tables
    .venv/bin/python validation/rigid_branches.py refit             # the committed CSV's bound flags (BOUNDS) and
                                                                     # the fits redone, without the per-run files
    .venv/bin/python validation/rigid_branches.py check MU PHI SEED [--kn 1e8] [--max-displacement 0.5] [--tol 1e-7]
                                                                     # one point with one numerical parameter changed
    .venv/bin/python validation/rigid_branches.py series MU PHI     # the stiffness series of one point, from the
                                                                     # runs found: seed by seed, and paired changes

Every point: N = 500, 1:1.4 bidisperse at equal volumes, seeds 0 and 1, rate control, 3 strain units, the averages
over strain 1-3 (Simulation.rheology), one thread.  A point's value is the mean of its seeds, its error the
standard error of the seeds (single runs scatter by more than their block errors, docs/validation.md §2.8) or,
with one seed, that run's block error.  Points at or above the branch's fitted phi_J, or whose stiffness is not
shown to be converged there (docs/validation.md §2.8), are flagged as bounds in the CSV and left out of the fits.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
RUNS = os.path.join(HERE, "runs", "rigid")
CSV = os.path.join(HERE, "flow_curves_rigid.csv")
FITS = os.path.join(HERE, "flow_curves_rigid.json")
PLOT = os.path.join(HERE, "..", "docs", "img", "validation_rigid_flow_curves.png")
N, STRAIN, SKIP, SEEDS = 500, 3.0, 1.0, (0, 1)

# friction -> volume fractions
BRANCHES = {
    1.0: (0.40, 0.45, 0.48, 0.50, 0.52, 0.54, 0.56),
    0.5: (0.45, 0.50, 0.54, 0.56),
    0.1: (0.50, 0.54, 0.56, 0.58),
    0.0: (0.58, 0.60, 0.62, 0.63),
}
# points that are bounds, not converged values (docs/validation.md §2.8: eta_r still moves with the stiffness there)
BOUNDS = {(1.0, 0.56), (0.5, 0.56), (0.0, 0.63)}
# the points each fit uses: the densest ones below jamming that are not bounds
FIT_FROM = {1.0: 0.48, 0.5: 0.45, 0.1: 0.50, 0.0: 0.58}


# the Simulation keywords a check may change (the options of `check`)
CHECK_KEYS = ("kn", "max_displacement", "tol", "overlap_relax", "overlap_memory")


def name(mu, phi, seed, extra=None):
    tag = "".join(f"{k}{v:g}_" for k, v in sorted((extra or {}).items()))
    return f"{tag}mu{mu:g}_phi{phi:.2f}_s{seed}.json"


def run_point(args):
    """One run (the Simulation API; the same calls as the campaign that produced the committed table).
    extra: Simulation keywords that change one numerical parameter (CHECK_KEYS)."""
    mu, phi, seed = args[:3]
    extra = args[3] if len(args) > 3 else {}
    import polylub
    from polylub.rheology import StressHistory
    s = polylub.Suspension.random(N, phi, size_ratio=1.4, large_fraction=0.5, seed=seed)
    sim = polylub.Simulation(s, friction=mu, threads=1, **extra)
    t = time.time()
    tag = name(mu, phi, seed, extra)

    def progress(sm):  # a line per half strain on stderr, so that a background run shows where it is
        print(f"{tag}: strain {sm.strain:.2f}, step {sm.step}, {time.time() - t:.0f} s", file=sys.stderr, flush=True)

    sim.run(STRAIN, callback=progress, every=0.5)
    wall = time.time() - t
    h = sim._engine.history()
    st = np.asarray(h["strain"])
    m = st > SKIP
    r = sim.rheology(skip_strain=SKIP)
    frictional = np.asarray(h["frictional"])[m]
    res = dict(mu=mu, phi=phi, seed=seed, N=N, strain=STRAIN, wall=wall, steps=int(st.size),
               steps_per_strain=st.size / STRAIN, it_per_step=float(np.mean(h["iterations"])),
               passes=float(np.mean(h["passes"])), eta=r.eta_r, eta_err=r.eta_r_err, N1=r.N1, N2=r.N2,
               Pi=r.pressure, sliding=float(np.sum(np.asarray(h["sliding"])[m]) / max(1, np.sum(frictional))),
               ov_max=float(np.max(np.asarray(h["overlap_max"])[m])),
               ov_med=float(np.median(np.asarray(h["overlap_max"])[m])), kn_end=float(np.asarray(h["kn"])[-1]))
    sh = StressHistory.from_engine(h, N, sim._viscosity)  # eta_r per record, in the units of rheology's
    res.update(trace(sh.strain, sh.dt, sh.kn, sh.eta_r))
    os.makedirs(RUNS, exist_ok=True)
    res.update(extra)
    tmp = os.path.join(RUNS, name(mu, phi, seed, extra) + ".tmp")
    with open(tmp, "w", encoding="utf-8") as f:
        json.dump(res, f)
    os.replace(tmp, os.path.join(RUNS, name(mu, phi, seed, extra)))
    return name(mu, phi, seed, extra), wall


def trace(strain, dt, kn, eta, width=0.1):
    """Diagnostics of the stiffness control over a run, from its records: per bin of `width` strain, the bin's end,
    the median kn in force and eta_r averaged over the steps' durations; and the kn percentiles 0/10/50/90/100
    over the averaging window (strain > SKIP)."""
    strain, dt, kn, eta = (np.asarray(x, dtype=float) for x in (strain, dt, kn, eta))
    k = np.ceil(strain / width - 1e-9).astype(int)  # bin k holds the strains in ((k - 1) width, k width]
    rows = []
    for j in np.unique(k[k > 0]):
        b = k == j
        rows.append([round(j * width, 6), float(np.median(kn[b])), float(np.sum(eta[b] * dt[b]) / np.sum(dt[b]))])
    return dict(kn_q=[float(q) for q in np.percentile(kn[strain > SKIP], (0, 10, 50, 90, 100))], trace=rows)


def todo(runs=None):
    """The default runs of the campaign (BRANCHES x SEEDS) that `runs` (default RUNS) lacks."""
    runs = runs or RUNS
    return [(mu, phi, s) for mu, phis in BRANCHES.items() for phi in phis for s in SEEDS
            if not os.path.exists(os.path.join(runs, name(mu, phi, s)))]


def cmd_run(jobs):
    points = todo()
    print(f"{len(points)} runs to do")
    with ProcessPoolExecutor(max_workers=jobs) as ex:
        for nm, wall in ex.map(run_point, points):
            print(f"{nm}: {wall:.0f} s", flush=True)


def table(runs=RUNS):
    """One row per (mu, phi): the mean over the seeds found."""
    rows = []
    for mu, phis in BRANCHES.items():
        for phi in phis:
            got = []
            for s in range(8):  # seeds 0 and 1, and any more that were run
                p = os.path.join(runs, name(mu, phi, s))
                if os.path.exists(p):
                    with open(p, encoding="utf-8") as f:
                        got.append(json.load(f))
            if not got:
                continue
            def mean(k):
                return float(np.mean([g[k] for g in got]))

            def err(k, block=None):
                v = np.array([g[k] for g in got])
                if len(got) > 1:
                    return float(np.std(v, ddof=1) / np.sqrt(len(got)))
                return float(got[0][block]) if block else float("nan")
            rows.append(dict(friction=mu, phi=phi, eta_r=mean("eta"), eta_r_err=err("eta", "eta_err"),
                             N1=mean("N1"), N1_err=err("N1"), N2=mean("N2"), N2_err=err("N2"),
                             pressure=mean("Pi"), pressure_err=err("Pi"), sliding_fraction=mean("sliding"),
                             overlap_max=max(g["ov_max"] for g in got), kn_end=mean("kn_end"),
                             seeds=len(got), steps_per_strain=mean("steps_per_strain"),
                             s_per_strain=mean("wall") / STRAIN, bound=is_bound(mu, phi)))
    return rows


def fits(rows):
    from polylub.flowcurve import fit_divergence
    out = {}
    for mu in BRANCHES:
        pts = [r for r in rows if r["friction"] == mu and not r["bound"] and r["phi"] >= FIT_FROM[mu]]
        f = fit_divergence([r["phi"] for r in pts], [r["eta_r"] for r in pts], [r["eta_r_err"] for r in pts],
                           beta=2.0)
        if f is not None:
            out[f"{mu:g}"] = f
    return out


COLUMNS = ("friction", "phi", "eta_r", "eta_r_err", "N1", "N1_err", "N2", "N2_err", "pressure", "pressure_err",
           "sliding_fraction", "overlap_max", "kn_end", "seeds", "steps_per_strain", "s_per_strain", "bound")


def pm(v, e, digits=3):
    """v ± e, or v alone where there is no error (nan)."""
    return f"{v:.{digits}g} ± {e:.2g}" if np.isfinite(e) else f"{v:.{digits}g}"


def is_bound(mu, phi):
    return (mu, round(phi, 2)) in BOUNDS


def write_outputs(rows, csv_path, fits_path, plot_path):
    """The table, its fits and (with plot_path) the plot; returns the fits."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(COLUMNS)
    for r in rows:
        w.writerow([f"{r[c]:.6g}" if isinstance(r[c], float) else r[c] for c in COLUMNS])
    fit = fits(rows)
    for path, text in ((csv_path, buf.getvalue()), (fits_path, json.dumps(fit, indent=2) + "\n")):
        with open(path + ".tmp", "w", encoding="utf-8") as f:  # atomically: a failed write leaves the old file
            f.write(text)
        os.replace(path + ".tmp", path)
    if plot_path:
        plot(rows, fit, plot_path)
    return fit


def print_fits(fit):
    for mu, f in fit.items():
        print(f"fit mu_s = {mu}: phi_J = {f['phi_J']:.4f} +- {f['phi_J_err']:.4f}, C = {f['C']:.3g}, "
              f"chi2/dof = {f['chi2'] / max(f['dof'], 1):.2g}, phi {f['phi_range'][0]:.2f}-{f['phi_range'][1]:.2f}")


def cmd_collect(runs):
    """The committed table, fits and plot from the per-run files.  Refuses (exit 2) when runs of the campaign are
    missing: a partial directory (one machine's checks, say) would overwrite the committed table with fewer
    points and seeds."""
    lack = todo(runs)
    if lack:
        mu, phi, s = lack[0]
        print(f"rigid_branches.py: error: collect: {len(lack)} runs of the campaign are missing from {runs} "
              f"(first: {name(mu, phi, s)}); run `rigid_branches.py run` first, or `refit` to redo the fits "
              "from the committed table", file=sys.stderr)
        return 2
    rows = table(runs)
    fit = write_outputs(rows, CSV, FITS, PLOT)
    print("| μ_s | φ | η_r | N1 | N2 | Π | sliding fraction | largest overlap / a | kn at the end | seeds |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        mark = " (bound)" if r["bound"] else ""
        print(f"| {r['friction']:g} | {r['phi']:.2f} | {pm(r['eta_r'], r['eta_r_err'])}{mark} | "
              f"{pm(r['N1'], r['N1_err'])} | {pm(r['N2'], r['N2_err'])} | {pm(r['pressure'], r['pressure_err'])} | "
              f"{r['sliding_fraction']:.3f} | {r['overlap_max']:.1e} | {r['kn_end']:.1e} | {r['seeds']} |")
    checks(runs)
    print_fits(fit)
    return 0


def read_csv(path):
    """The rows of a flow_curves_rigid.csv, typed as table() makes them."""
    rows = []
    with open(path, encoding="utf-8") as f:
        for r in csv.DictReader(f):
            row = {c: float(r[c]) for c in COLUMNS if c not in ("seeds", "bound")}
            row["seeds"] = int(r["seeds"])
            row["bound"] = r["bound"] == "True"
            rows.append(row)
    return rows


def cmd_refit(csv_path=CSV, fits_path=FITS, plot_path=PLOT):
    """The committed table's bound flags set from BOUNDS and its fits and plot redone: for a change of BOUNDS
    (a point shown converged by ``check`` runs) when the per-run files of the table are not at hand."""
    rows = read_csv(csv_path)
    for r in rows:
        r["bound"] = is_bound(r["friction"], r["phi"])
    fit = write_outputs(rows, csv_path, fits_path, plot_path)
    print_fits(fit)
    return rows, fit


def plot(rows, fit, path):
    """η_r(φ) of each branch with its fit (left) and η_r^(-1/2), straight to zero at φ_J for β = 2 (right)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    colours = {1.0: "C3", 0.5: "C1", 0.1: "C2", 0.0: "C0"}
    for mu, c in colours.items():
        pts = [r for r in rows if r["friction"] == mu]
        if not pts:
            continue
        for bound in (False, True):
            sel = [r for r in pts if r["bound"] == bound]
            if not sel:
                continue
            x = np.array([r["phi"] for r in sel])
            y = np.array([r["eta_r"] for r in sel])
            e = np.array([r["eta_r_err"] for r in sel])
            kw = dict(color=c, fmt="o" if not bound else "s", mfc=c if not bound else "none", capsize=2)
            lab = (f"μ_s = {mu:g}" if mu else "frictionless") + (" (bounds)" if bound else "")
            ax[0].errorbar(x, y, yerr=e, label=lab, **kw)
            ax[1].errorbar(x, y ** -0.5, yerr=0.5 * e * y ** -1.5, **kw)
        f = fit.get(f"{mu:g}")
        if f:
            xs = np.linspace(0.38, f["phi_J"] - 1e-3, 200)
            ax[0].plot(xs, f["C"] * (1 - xs / f["phi_J"]) ** -2, color=c, lw=1)
            ax[1].plot(xs, (f["C"] * (1 - xs / f["phi_J"]) ** -2) ** -0.5, color=c, lw=1)
            ax[1].axvline(f["phi_J"], color=c, ls=":", lw=1)
    ax[0].set_yscale("log")
    ax[0].set_xlabel("φ"); ax[0].set_ylabel("η_r"); ax[0].legend(fontsize=8)
    ax[1].set_xlabel("φ"); ax[1].set_ylabel("η_r^(-1/2)"); ax[1].set_ylim(bottom=0)
    fig.suptitle("rigid limit (overlap target 2e-4), N = 500; lines: η_r = C(1 − φ/φ_J)^−2")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def checks(runs):
    """The runs with one numerical parameter changed (``check``) against the default runs of the same seeds."""
    import re
    groups = {}
    for fn in sorted(os.listdir(runs)):
        m = re.fullmatch(r"(.+?)_(mu[\d.]+_phi[\d.]+)_s(\d+)\.json", fn)
        if not m or fn.startswith("mu"):
            continue
        groups.setdefault((m[1], m[2]), []).append((fn, int(m[3])))
    if not groups:
        return
    print()
    print("| change | point | seeds | η_r changed | η_r default | N2 changed | N2 default | steps per strain |")
    print("|---|---|---|---|---|---|---|---|")
    for (tag, point), files in sorted(groups.items()):
        ch, de = [], []
        for fn, seed in files:
            ref = os.path.join(runs, f"{point}_s{seed}.json")
            if not os.path.exists(ref):
                continue
            with open(os.path.join(runs, fn), encoding="utf-8") as f:
                ch.append(json.load(f))
            with open(ref, encoding="utf-8") as f:
                de.append(json.load(f))
        if not ch:
            continue

        def ms(rs, k):
            v = np.array([r[k] for r in rs])
            if v.size > 1:
                return f"{v.mean():.4g} ± {np.std(v, ddof=1) / np.sqrt(v.size):.2g}"
            return f"{v.mean():.4g} ± {rs[0]['eta_err']:.2g}" if k == "eta" else f"{v.mean():.4g}"
        steps = np.mean([r["steps_per_strain"] for r in ch]) / np.mean([r["steps_per_strain"] for r in de])
        print(f"| {tag} | {point} | {len(ch)} | {ms(ch, 'eta')} | {ms(de, 'eta')} | {ms(ch, 'N2')} | {ms(de, 'N2')} "
              f"| {steps:.2f}× |")


def stiffness_series(mu, phi, runs=RUNS):
    """The runs of one point at fixed kn (``check --kn``) and at the default, by stiffness: one row per stiffness
    (fixed kn ascending, the default last) with the values by seed, their means and standard errors, and the
    change paired by seed: from the next softer kn, and for the default from the stiffest kn."""
    import re
    tail = f"mu{mu:g}_phi{phi:.2f}_s"
    found = {}
    for fn in sorted(os.listdir(runs)):
        m = re.fullmatch(r"(kn([0-9.e+-]+)_)?" + re.escape(tail) + r"(\d+)\.json", fn)
        if not m:
            continue
        with open(os.path.join(runs, fn), encoding="utf-8") as f:
            found.setdefault(float(m[2]) if m[2] else None, {})[int(m[3])] = json.load(f)
    order = sorted(k for k in found if k is not None) + ([None] if None in found else [])

    def stat(v):
        v = np.asarray(v, dtype=float)
        return float(v.mean()), (float(np.std(v, ddof=1) / np.sqrt(v.size)) if v.size > 1 else float("nan"))

    rows = []
    fixed = [k for k in order if k is not None]
    for i, kn in enumerate(order):
        got = found[kn]
        seeds = sorted(got)
        ref = (fixed[i - 1] if i > 0 else None) if kn is not None else (fixed[-1] if fixed else None)
        row = dict(kn=kn, seeds=seeds, eta_by_seed=[got[s]["eta"] for s in seeds])
        for key, col in (("eta", "eta_r"), ("N1", "N1"), ("N2", "N2"), ("Pi", "pressure"), ("sliding", "sliding"),
                         ("steps_per_strain", "steps_per_strain"), ("kn_end", "kn_end")):
            row[col], row[col + "_err"] = stat([got[s][key] for s in seeds])
        if len(seeds) == 1:  # one seed: its block error
            row["eta_r_err"] = float(got[seeds[0]]["eta_err"])
        row["overlap_max"] = max(got[s]["ov_max"] for s in seeds)
        row["against"], row["change"], row["change_err"], row["paired_seeds"] = ref, float("nan"), float("nan"), []
        if ref is not None:
            common = sorted(set(seeds) & set(found[ref]))
            if common:
                row["paired_seeds"] = common
                row["change"], row["change_err"] = stat([got[s]["eta"] / found[ref][s]["eta"] - 1.0 for s in common])
        rows.append(row)
    return rows


def kn_label(kn):
    return "kn = " + f"{kn:.0e}".replace("e+0", "e").replace("e+", "e")


def print_series(mu, phi, rows):
    print(f"mu_s = {mu:g}, phi = {phi:.2f}: N = {N}, averages over strain {SKIP:g}-{STRAIN:g}, errors the standard "
          "errors of the seeds (one seed: its block error)")
    print("| stiffness | seeds | η_r by seed | η_r | N2 | Π | sliding fraction | largest overlap / a | steps/strain "
          "| η_r change, paired by seed |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        label = kn_label(r["kn"]) if r["kn"] is not None else f"default (kn ends at {r['kn_end']:.1e})"
        change = "–"
        if r["paired_seeds"]:
            k = len(r["paired_seeds"])
            err = "" if k < 2 else f" ± {100 * r['change_err']:.1f}"
            change = f"{100 * r['change']:+.1f}{err} % from {kn_label(r['against'])} ({k} seed{'s' if k > 1 else ''})"
        print(f"| {label} | {len(r['seeds'])} | {', '.join(f'{v:.4g}' for v in r['eta_by_seed'])} "
              f"| {pm(r['eta_r'], r['eta_r_err'], 4)} | {pm(r['N2'], r['N2_err'], 4)} "
              f"| {pm(r['pressure'], r['pressure_err'], 4)} | {r['sliding']:.3f} | {r['overlap_max']:.1e} "
              f"| {r['steps_per_strain']:,.0f} | {change} |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("what", choices=("run", "collect", "check", "refit", "series"))
    ap.add_argument("point", nargs="*", type=float, help="check: MU PHI SEED; series: MU PHI")
    ap.add_argument("--kn", type=float, default=None)
    ap.add_argument("--max-displacement", type=float, default=None)
    ap.add_argument("--tol", type=float, default=None)
    ap.add_argument("--overlap-relax", type=float, default=None, help="check: the stiffness control's relax strain")
    ap.add_argument("--overlap-memory", type=float, default=None, help="check: the stiffness control's memory")
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--runs", default=None, help="directory of the per-run JSON files (default validation/runs/rigid)")
    a = ap.parse_args(argv)
    if a.jobs < 1:
        print("rigid_branches.py: error: --jobs: must be >= 1", file=sys.stderr)
        return 2
    global RUNS
    RUNS = a.runs or RUNS
    if a.what == "run":
        cmd_run(a.jobs)
    elif a.what == "check":
        if len(a.point) != 3:
            print("rigid_branches.py: error: check: expected MU PHI SEED", file=sys.stderr)
            return 2
        extra = {k: getattr(a, k) for k in CHECK_KEYS if getattr(a, k) is not None}
        nm, wall = run_point((a.point[0], a.point[1], int(a.point[2]), extra))
        print(f"{nm}: {wall:.0f} s")
    elif a.what == "series":
        if len(a.point) != 2:
            print("rigid_branches.py: error: series: expected MU PHI", file=sys.stderr)
            return 2
        rows = stiffness_series(a.point[0], a.point[1], RUNS) if os.path.isdir(RUNS) else []
        if not rows:
            print(f"rigid_branches.py: error: series: no runs of mu {a.point[0]:g}, phi {a.point[1]:.2f} in {RUNS}",
                  file=sys.stderr)
            return 2
        print_series(a.point[0], a.point[1], rows)
    elif a.what == "refit":
        cmd_refit()
    else:
        return cmd_collect(RUNS)
    return 0


if __name__ == "__main__":
    sys.exit(main())
