"""Suspension-rheology validation (issue 6): flow curves, LF_DEM-like runs, stiffness check.

    python validation/run_validation.py flow [--jobs 2]        # both frictions, 2 seeds (hours)
    python validation/run_validation.py lfdem [--jobs 2]       # phi = 0.50, 0.55 with LF_DEM's settings
    python validation/run_validation.py stiffness [--jobs 2]   # kn = 1e4, 1e5, 1e6 at phi = 0.50, 0.56
    python validation/run_validation.py thickening [--jobs 2]  # critical load + repulsion, stress control
    python validation/run_validation.py collect                # -> validation/flow_curves.csv, docs/img/*.png
    python validation/run_validation.py smoke --out DIR        # N = 200, 2 phi, both frictions (make test)

Every run is an ordinary ``polylub sweep`` state point under validation/runs/
(resumable: run the same command again).  ``make validate`` = flow + lfdem +
stiffness + thickening + collect (``all``).
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
RUNS = os.path.join(HERE, "runs")
PHI = {0.0: [0.40, 0.45, 0.50, 0.52, 0.54, 0.56, 0.58, 0.60, 0.62],
       1.0: [0.40, 0.45, 0.50, 0.52, 0.54, 0.56, 0.58, 0.60]}
SEEDS = [1, 2]
COLUMNS = ["friction", "phi", "eta_r", "eta_r_err", "N1", "N2", "pressure", "n_particles", "strain"]


def sweep(config, ranges, out, jobs, sets=()):
    cmd = [sys.executable, "-m", "polylub", "sweep", os.path.join(HERE, "configs", config), "--out", out,
           "--jobs", str(jobs), "--quiet"]
    for r in ranges:
        cmd += ["--set-range", r]
    for s in sets:
        cmd += ["--set", s]
    print(" ".join(cmd[2:]), flush=True)
    return subprocess.call(cmd)


def _csv(values):
    return ",".join(f"{v:g}" for v in values)


def run_flow(jobs):
    rc = 0
    for mu, name in ((0.0, "frictionless"), (1.0, "frictional")):
        rc |= sweep(f"{name}.toml", [f"system.phi={_csv(PHI[mu])}", f"system.seed={_csv(SEEDS)}"],
                    os.path.join(RUNS, name), jobs)
    return rc


def run_lfdem(jobs):
    return sweep("lfdem_like.toml", ["system.phi=0.50,0.55", f"system.seed={_csv(SEEDS)}"],
                 os.path.join(RUNS, "lfdem_like"), jobs)


def run_stiffness(jobs):
    rc = 0
    for mu, name in ((0.0, "frictionless"), (1.0, "frictional")):
        for kn in (1e4, 1e5, 1e6):
            rc |= sweep(f"{name}.toml", ["system.phi=0.50,0.56"], os.path.join(RUNS, f"stiffness_{name}_kn{kn:g}"),
                        jobs, sets=[f"contact.kn={kn:g}", f"contact.kt={kn / 2:g}", "run.strain=3.0"])
    return rc


STRESSES = [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0]


def run_thickening(jobs):
    return sweep("thickening.toml", ["system.phi=0.50,0.54", f"flow.stress={_csv(STRESSES)}"],
                 os.path.join(RUNS, "thickening"), jobs)


def thickening_table():
    d = os.path.join(RUNS, "thickening")
    if not os.path.exists(os.path.join(d, "sweep.json")):
        return []
    out = []
    for p, s in load_points(d):
        st = s["steady"]
        out.append(dict(phi=p["system.phi"], stress=p["flow.stress"], eta_r=st["eta_r"], eta_r_err=st["eta_r_err"],
                        frictional_fraction=st["frictional_fraction"], shear_rate=st["shear_rate"]))
    return sorted(out, key=lambda r: (r["phi"], r["stress"]))


def load_points(out):
    """Summaries of a sweep directory: list of (point dict, summary)."""
    with open(os.path.join(out, "sweep.json"), encoding="utf-8") as f:
        sw = json.load(f)
    from polylub.sweep import _name
    rows = []
    for p in sw["points"]:
        path = os.path.join(out, _name(p), "summary.json")
        if os.path.exists(path):
            with open(path, encoding="utf-8") as f:
                s = json.load(f)
            if s.get("completed") and s.get("steady"):
                rows.append((p, s))
    return rows


def combine(points, key="system.phi"):
    """Seed-averaged steady values by phi: mean over seeds; error = max(propagated block errors,
    standard error of the seed scatter)."""
    by = {}
    for p, s in points:
        by.setdefault(round(p[key], 6), []).append(s)
    out = []
    for phi in sorted(by):
        ss = by[phi]
        row = dict(phi=phi, seeds=len(ss), n_particles=ss[0]["config"]["system"]["n"],
                   strain=min(s["strain"] for s in ss))
        for q in ("eta_r", "N1", "N2", "pressure", "contact_number"):
            v = np.array([s["steady"][q] for s in ss])
            e = np.array([s["steady"].get(q + "_err", np.nan) for s in ss], float)
            prop = np.sqrt(np.nansum(e ** 2)) / len(v)
            scat = np.std(v, ddof=1) / np.sqrt(len(v)) if len(v) > 1 else 0.0
            row[q] = float(v.mean())
            row[q + "_err"] = float(max(prop, scat))
        out.append(row)
    return out


def collect():
    import polylub.sweep as sw
    table, fits = [], {}
    for mu, name in ((0.0, "frictionless"), (1.0, "frictional")):
        d = os.path.join(RUNS, name)
        if not os.path.exists(os.path.join(d, "sweep.json")):
            continue
        rows = combine(load_points(d))
        for r in rows:
            table.append(dict(r, friction=mu))
        ok = [r for r in rows if np.isfinite(r["eta_r"])]
        if len(ok) >= 3:
            fits[mu] = sw.fit_divergence([r["phi"] for r in ok], [r["eta_r"] for r in ok],
                                         [r["eta_r_err"] for r in ok])
    path = os.path.join(HERE, "flow_curves.csv")
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(COLUMNS + ["eta_r_seed_err", "N1_err", "N2_err", "pressure_err", "contact_number", "seeds"])
        for r in table:
            w.writerow([r["friction"], r["phi"], f"{r['eta_r']:.6g}", f"{r['eta_r_err']:.3g}", f"{r['N1']:.6g}",
                        f"{r['N2']:.6g}", f"{r['pressure']:.6g}", r["n_particles"], r["strain"],
                        f"{r['eta_r_err']:.3g}", f"{r['N1_err']:.3g}", f"{r['N2_err']:.3g}",
                        f"{r['pressure_err']:.3g}", f"{r['contact_number']:.4g}", r["seeds"]])
    extra = {"fits": {str(k): v for k, v in fits.items()}}
    for tag in ("lfdem_like",) + tuple(f"stiffness_{n}_kn{kn:g}" for n in ("frictionless", "frictional")
                                       for kn in (1e4, 1e5, 1e6)):
        d = os.path.join(RUNS, tag)
        if os.path.exists(os.path.join(d, "sweep.json")):
            extra[tag] = combine(load_points(d))
    extra["thickening"] = thickening_table()
    with open(os.path.join(HERE, "validation_results.json"), "w") as f:
        json.dump(extra, f, indent=2)
    from plot_validation import plot_all
    plot_all(table, extra)
    print(f"wrote {path} ({len(table)} state points)")
    for mu, fit in fits.items():
        print(f"mu_s = {mu:g}: phi_J = {fit['phi_J']:.4f} ± {fit['phi_J_err']:.4f}")
    return 0


def smoke(out):
    """N = 200, phi = 0.45 and 0.52, both frictions, 1 strain (make test's smoke version)."""
    rc = 0
    for mu, name in ((0.0, "frictionless"), (1.0, "frictional")):
        rc |= sweep(f"{name}.toml", ["system.phi=0.45,0.52"], os.path.join(out, name), 2,
                    sets=["system.n=200", "run.strain=1.0", "run.skip_strain=0.4", "output.plots=false",
                          "output.trajectory_every=1.0"])
    return rc


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=("flow", "lfdem", "stiffness", "thickening", "collect", "smoke", "all"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=None, help="smoke: output directory")
    a = ap.parse_args(argv)
    sys.path.insert(0, HERE)
    if a.what == "smoke":
        return smoke(a.out or os.path.join(RUNS, "smoke"))
    rc = 0
    if a.what in ("flow", "all"):
        rc |= run_flow(a.jobs)
    if a.what in ("lfdem", "all"):
        rc |= run_lfdem(a.jobs)
    if a.what in ("stiffness", "all"):
        rc |= run_stiffness(a.jobs)
    if a.what in ("thickening", "all"):
        rc |= run_thickening(a.jobs)
    if a.what in ("collect", "all"):
        rc |= collect()
    return rc


if __name__ == "__main__":
    sys.exit(main())
