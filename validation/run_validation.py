"""Suspension-rheology validation (issue 6): flow curves, LF_DEM-like runs, stiffness check.

    python validation/run_validation.py flow [--jobs 2]        # both frictions, 2 seeds (hours)
    python validation/run_validation.py stiff [--jobs 2]       # frictional at kn = 1e6, frictionless at 1e7 (2 seeds)
    python validation/run_validation.py stiff0 [--seed S]      # the frictionless branch at kn = 1e7 only
    python validation/run_validation.py lfdem [--jobs 2]       # phi = 0.50, 0.55 with LF_DEM's settings
    python validation/run_validation.py stiffness [--jobs 2]   # kn = 1e4, 1e6, 1e7 (1e5: flow) at phi = 0.50, 0.56 (+ dense)
    python validation/run_validation.py dtcheck [--jobs 2]     # stiffness-check runs repeated with 4x shorter steps
    python validation/run_validation.py thickening [--jobs 2]  # critical load + repulsion, stress control
    python validation/run_validation.py thickening_rigid [--jobs 2] [--phi 0.50 0.54 0.56]  # the rigid limit (N = 200, bounds)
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
PHI = {0.0: [0.40, 0.45, 0.50, 0.52, 0.54, 0.56, 0.58, 0.60, 0.62, 0.63, 0.64],
       1.0: [0.40, 0.45, 0.50, 0.52, 0.54, 0.56, 0.58, 0.60]}
SEEDS = [1, 2]
FIT_MIN = 0.50  # the divergence C (1 - phi/phi_J)^-2 is fitted to phi >= FIT_MIN (the dense branch) ...
FRICTIONAL_FIT_MAX = 0.56  # above, rate control of the frictional branch meets soft jammed states (eta ~ kn)
# ... except the stiff frictionless branch, whose divergence is fitted near jamming: below 0.58 it is not yet
# asymptotic (chi^2/dof = 7-21 for windows from 0.50), and at 0.64 eta_r ~ kn^0.45 (a soft jammed state)
FRICTIONLESS_FIT = (0.58, 0.63)
FIT_WINDOWS = [(lo, hi) for lo in (0.50, 0.54, 0.56, 0.58) for hi in (0.60, 0.62, 0.63)]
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


STIFF_SETS = ["contact.kn=1e6", "contact.kt=5e5", "run.strain=3.0"]
STIFF_SEED2_MAX = 0.60  # the second seed over the whole frictional range


def run_stiff_branch(jobs):
    """The frictional branch at kn = 1e6: the frictional stiffness check shows that kn = 1e5 is not yet the
    hard-sphere limit.  Seed 1 over the whole range, seed 2 up to STIFF_SEED2_MAX."""
    rc = sweep("frictional.toml", [f"system.phi={_csv(PHI[1.0])}"], os.path.join(RUNS, "frictional_kn1e6"), jobs,
               sets=STIFF_SETS)
    phis = [p for p in PHI[1.0] if p <= STIFF_SEED2_MAX + 1e-9]
    rc |= sweep("frictional.toml", [f"system.phi={_csv(phis)}"], os.path.join(RUNS, "frictional_kn1e6_seed2"),
                jobs, sets=STIFF_SETS + ["system.seed=2"])
    return rc | run_frictionless_stiff(jobs)


def run_frictionless_stiff(jobs, seeds=SEEDS):
    """The frictionless branch at kn = 1e7, 4 strain units, both seeds: the dense stiffness check (phi = 0.60-0.64)
    shows that kn = 1e5 is the hard-sphere limit only up to phi = 0.56-0.58, and kn = 1e6 not above 0.60."""
    rc = 0
    for seed in seeds:
        rc |= sweep("frictionless.toml", [f"system.phi={_csv(PHI[0.0])}"],
                    os.path.join(RUNS, f"frictionless_kn1e7_seed{seed}"), jobs,
                    sets=["contact.kn=1e7", "contact.kt=5e6", f"system.seed={seed}"])
    return rc


# (name, kn, phi, strain): runs repeated with steps 4 times shorter (run.max_displacement = 0.25)
DTCHECK = (("frictional", 1e6, 0.50, 3.0), ("frictional", 1e7, 0.50, 2.0), ("frictionless", 1e7, 0.62, 3.0))


def _kn(kn):
    return f"{kn:.0e}".replace("+0", "")


def _dtcheck_dir(name, kn):
    return os.path.join(RUNS, f"dtcheck_{name}_kn{_kn(kn)}")


def run_dtcheck(jobs):
    """The stiffness checks repeated with steps 4 times shorter (run.max_displacement = 0.25)."""
    rc = 0
    for name, kn, phi, strain in DTCHECK:
        rc |= sweep(f"{name}.toml", [f"system.phi={phi:g}"], _dtcheck_dir(name, kn), jobs,
                    sets=[f"contact.kn={_kn(kn)}", f"contact.kt={_kn(kn / 2)}", f"run.strain={strain}",
                          "run.max_displacement=0.25"])
    return rc


def dtcheck_table():
    rows = []
    for name, kn, _, _ in DTCHECK:
        for p, s in _points_of(_dtcheck_dir(name, kn)):
            st = s["steady"]
            rows.append(dict(friction=s["config"]["contact"]["friction"], kn=kn, phi=p["system.phi"],
                             eta_r=st["eta_r"], eta_r_err=st["eta_r_err"], sliding_fraction=st["sliding_fraction"],
                             steps=s["steps"], strain=s["strain"]))
    return rows


def run_lfdem(jobs):
    rc = sweep("lfdem_like.toml", ["system.phi=0.50,0.55", f"system.seed={_csv(SEEDS)}"],
               os.path.join(RUNS, "lfdem_like"), jobs)
    # polylub's defaults at phi = 0.55 (0.50 is on the flow curve), the other side of the comparison
    return rc | sweep("frictionless.toml", ["system.phi=0.55", f"system.seed={_csv(SEEDS)}"],
                      os.path.join(RUNS, "frictionless_phi0.55"), jobs)


STIFFNESS = (1e4, 1e6, 1e7)  # kn = 1e5 is the main flow-curve runs (seed 1)
# the frictionless branch is also checked near its jamming point, where soft contacts matter most
STIFFNESS_PHI = {"frictionless": (0.50, 0.56, 0.60, 0.62, 0.64), "frictional": (0.50, 0.52, 0.54, 0.56)}
STIFFNESS_EXTRA = {"frictionless": {1e8: (0.60, 0.62)}, "frictional": {}}  # one decade beyond, dense points only


def _stiffness_runs(name):
    runs = [(kn, STIFFNESS_PHI[name]) for kn in STIFFNESS]
    return runs + sorted(STIFFNESS_EXTRA[name].items())


def run_stiffness(jobs, names=("frictionless", "frictional")):
    rc = 0
    for name in names:
        for kn, phis in _stiffness_runs(name):
            rc |= sweep(f"{name}.toml", [f"system.phi={_csv(phis)}"], os.path.join(RUNS, f"stiffness_{name}_kn{kn:g}"),
                        jobs, sets=[f"contact.kn={kn:g}", f"contact.kt={kn / 2:g}", "run.strain=3.0"])
    return rc


def stiffness_table(name):
    """eta_r by (phi, kn): the stiffness runs plus the kn = 1e5 flow-curve runs of seed 1."""
    rows = []
    for kn, _ in _stiffness_runs(name):
        d = os.path.join(RUNS, f"stiffness_{name}_kn{kn:g}")
        if os.path.exists(os.path.join(d, "sweep.json")):
            rows += [dict(r, kn=kn) for r in combine(load_points(d))]
    d = os.path.join(RUNS, name)
    if os.path.exists(os.path.join(d, "sweep.json")):
        pts = [(p, s) for p, s in load_points(d) if p.get("system.seed") == 1 and
               any(abs(p["system.phi"] - x) < 1e-9 for x in STIFFNESS_PHI[name])]
        rows += [dict(r, kn=1e5) for r in combine(pts)]
    return sorted(rows, key=lambda r: (r["phi"], r["kn"]))


STRESSES = [0.03, 0.1, 0.3, 1.0, 3.0, 10.0]


def run_thickening(jobs, phis=(0.50, 0.54), tag="thickening", stresses=STRESSES):
    """tag "thickening": kn = 1e5 explicit springs (thickening.toml); "thickening_rigid": the default contacts
    in the rigid limit at N = 200 (thickening_rigid.toml; bounds)."""
    rc = 0
    for phi in phis:
        rc |= sweep(f"{tag}.toml", [f"flow.stress={_csv(stresses)}"], os.path.join(RUNS, f"{tag}_phi{phi:g}"),
                    jobs, sets=[f"system.phi={phi:g}"])
    return rc


#: the rigid-limit sweep: its stresses (from the repulsive plateau to the frictional one; the low end was the
#: costliest until the critical load's relay was held, docs/contact.md §5)
RIGID_STRESSES = [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0]


def thickening_table(tag="thickening"):
    out = []
    for phi in (0.50, 0.54, 0.56):
        d = os.path.join(RUNS, f"{tag}_phi{phi:g}")
        if not os.path.exists(os.path.join(d, "sweep.json")):
            continue
        for p, s in load_points(d):
            st = s["steady"]
            out.append(dict(phi=phi, stress=p["flow.stress"], eta_r=st["eta_r"], eta_r_err=st["eta_r_err"],
                            frictional_fraction=st["frictional_fraction"], shear_rate=st["shear_rate"],
                            contact_number=st["contact_number"]))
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
        for q in ("eta_r", "N1", "N2", "pressure", "contact_number", "contact_fraction", "sliding_fraction"):
            row[q], row[q + "_err"] = seed_mean([s["steady"][q] for s in ss],
                                                [s["steady"].get(q + "_err", np.nan) for s in ss])
        out.append(row)
    return out


def seed_mean(values, errors):
    """(mean, error) over seeds: the error is the larger of the propagated block errors sqrt(sum e^2)/k and the
    standard error of the seeds' scatter std/sqrt(k) (for two seeds, half their difference)."""
    v = np.asarray(values, float)
    e = np.asarray(errors, float)
    prop = np.sqrt(np.nansum(e ** 2)) / len(v)
    scat = np.std(v, ddof=1) / np.sqrt(len(v)) if len(v) > 1 else 0.0
    return float(v.mean()), float(max(prop, scat))


def _points_of(*dirs):
    pts = []
    for d in dirs:
        if os.path.exists(os.path.join(d, "sweep.json")):
            pts += load_points(d)
    return pts


def _write_curve(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(COLUMNS + ["N1_err", "N2_err", "pressure_err", "contact_number", "seeds", "kn"])
        for r in rows:
            w.writerow([r["friction"], r["phi"], f"{r['eta_r']:.6g}", f"{r['eta_r_err']:.3g}", f"{r['N1']:.6g}",
                        f"{r['N2']:.6g}", f"{r['pressure']:.6g}", r["n_particles"], r["strain"],
                        f"{r['N1_err']:.3g}", f"{r['N2_err']:.3g}", f"{r['pressure_err']:.3g}",
                        f"{r['contact_number']:.4g}", r["seeds"], f"{r['kn']:g}"])


def _fit(rows, hi=1.0, lo=FIT_MIN):
    from polylub.flowcurve import fit_divergence
    ok = [r for r in rows if np.isfinite(r["eta_r"]) and lo - 1e-9 <= r["phi"] <= hi + 1e-9]
    return fit_divergence([r["phi"] for r in ok], [r["eta_r"] for r in ok], [r["eta_r_err"] for r in ok])


def collect():
    """validation/flow_curves.csv: frictional at kn = 1e6, frictionless at kn = 1e7, the stiffest that the explicit
    springs resolve at the default step (the stiffness check: docs/validation.md §2.3); the kn = 1e5 branches go to
    flow_curves_frictional_kn1e5.csv and flow_curves_frictionless_kn1e5.csv."""
    soft0 = [dict(r, friction=0.0, kn=1e5) for r in combine(_points_of(os.path.join(RUNS, "frictionless")))]
    frictionless = [dict(r, friction=0.0, kn=1e7) for r in combine(_points_of(
        *(os.path.join(RUNS, f"frictionless_kn1e7_seed{s}") for s in SEEDS)))]
    soft = [dict(r, friction=1.0, kn=1e5) for r in combine(_points_of(os.path.join(RUNS, "frictional")))]
    stiff = [dict(r, friction=1.0, kn=1e6) for r in combine(_points_of(os.path.join(RUNS, "frictional_kn1e6"),
                                                                        os.path.join(RUNS, "frictional_kn1e6_seed2")))]
    table = frictionless + stiff
    path = os.path.join(HERE, "flow_curves.csv")
    _write_curve(path, table)
    _write_curve(os.path.join(HERE, "flow_curves_frictional_kn1e5.csv"), soft)
    _write_curve(os.path.join(HERE, "flow_curves_frictionless_kn1e5.csv"), soft0)
    fits = {"0": _fit(frictionless, FRICTIONLESS_FIT[1], FRICTIONLESS_FIT[0]), "0_kn1e5": _fit(soft0, 0.62), "1": _fit(stiff, FRICTIONAL_FIT_MAX),
            "1_kn1e5": _fit(soft)}
    extra = {"fits": {k: v for k, v in fits.items() if v}, "frictional_kn1e5": soft, "frictionless_kn1e5": soft0}
    d = os.path.join(RUNS, "lfdem_like")
    if os.path.exists(os.path.join(d, "sweep.json")):
        extra["lfdem_like"] = combine(load_points(d))
    d = os.path.join(RUNS, "frictionless_phi0.55")
    if os.path.exists(os.path.join(d, "sweep.json")):
        extra["frictionless_phi0.55"] = combine(load_points(d))
    for name in ("frictionless", "frictional"):
        extra[f"stiffness_{name}"] = stiffness_table(name)
    extra["thickening"] = thickening_table()
    extra["thickening_rigid"] = thickening_table("thickening_rigid")
    extra["dtcheck"] = dtcheck_table()
    extra["jamming"] = jamming_diagnostics(frictionless, stiff)
    with open(os.path.join(HERE, "validation_results.json"), "w") as f:
        json.dump(extra, f, indent=2)
    from plot_validation import plot_all
    plot_all(table, extra)
    with open(os.path.join(HERE, "..", "docs", "validation_results.md"), "w") as f:
        f.write("# Suspension validation: the measured tables\n\nGenerated by `python validation/run_validation.py "
                "collect` from the runs under validation/runs/ (docs/validation.md explains them).\n\n")
        f.write(results_markdown(table, extra))
    print(f"wrote {path} ({len(table)} state points)")
    for k, fit in extra["fits"].items():
        print(f"{k}: phi_J = {fit['phi_J']:.4f} ± {fit['phi_J_err']:.4f} (phi {fit['phi_range']})")
    return 0


def jamming_diagnostics(frictionless, stiff):
    """phi_J without assuming the exponent (free-beta fit, fixed-beta profile) and the contact numbers of the
    spheres that carry contacts against the isostatic Z = 6 (polylub.flowcurve, validation/jamming.py)."""
    import jamming as jm
    from polylub.flowcurve import fit_divergence, profile_beta
    dense = [r for r in frictionless if FIT_MIN - 1e-9 <= r["phi"] <= FRICTIONLESS_FIT[1] + 1e-9]
    args = ([r["phi"] for r in dense], [r["eta_r"] for r in dense], [r["eta_r_err"] for r in dense])
    windows = [dict(f, lo=lo, hi=hi) for lo, hi in FIT_WINDOWS if (f := _fit(frictionless, hi, lo))]
    z = lambda rows: [dict(phi=r["phi"], z=r["contact_number"] / max(r["contact_fraction"], 1e-12))  # noqa: E731
                      for r in rows]
    zf = z(frictionless)
    return dict(free_beta=fit_divergence(*args, beta=None), profile=profile_beta(*args), windows=windows,
                isostatic=jm.isostatic_crossing([r["phi"] for r in zf], [r["z"] for r in zf]),
                z_frictionless=zf, z_frictional=z(stiff))


def _pm(v, e, fmt=".3g"):
    return f"{v:{fmt}} ± {e:.2g}"


def _curve_rows(L, rows):
    L += ["| μ_s | kn | φ | η_r | N1/μγ̇ | N2/μγ̇ | Π/μγ̇ | contacts/sphere | seeds |",
          "|---|---|---|---|---|---|---|---|---|"]
    for r in sorted(rows, key=lambda r: (r["friction"], r["kn"], r["phi"])):
        L.append(f"| {r['friction']:g} | {r['kn']:g} | {r['phi']:.2f} | {_pm(r['eta_r'], r['eta_r_err'])} | "
                 f"{_pm(r['N1'], r['N1_err'])} | {_pm(r['N2'], r['N2_err'])} | {_pm(r['pressure'], r['pressure_err'])} "
                 f"| {r['contact_number']:.3g} | {r['seeds']} |")


def _jamming_rows(L, jam):
    if not jam:
        return
    f = jam.get("free_beta")
    if f:
        L += ["", "## Frictionless divergence with a free exponent, η_r = C (1 − φ/φ_J)^−β "
              f"(φ = {f['phi_range'][0]:.2f}–{f['phi_range'][1]:.2f})", "",
              f"β = {f['beta']:.2f} ± {f['beta_err']:.2f}, φ_J = {f['phi_J']:.4f} ± {f['phi_J_err']:.4f}, "
              f"C = {f['C']:.3g}, χ²/dof = {f['chi2'] / f['dof']:.2g}", "",
              "| β fixed | best φ_J | C | χ² |", "|---|---|---|---|"]
        L += [f"| {p['beta']:g} | {p['phi_J']:.4f} | {p['C']:.3g} | {p['chi2']:.3g} |" for p in jam["profile"]]
    if jam.get("windows"):
        L += ["", "## Frictionless φ_J (exponent 2) against the fitted window", "",
              "| φ window | φ_J | χ²/dof |", "|---|---|---|"]
        L += [f"| {w['lo']:.2f}–{w['hi']:.2f} | {w['phi_J']:.4f} ± {w['phi_J_err']:.4f} | {w['chi2'] / w['dof']:.2g} |"
              for w in jam["windows"]]
    iso = jam.get("isostatic")
    L += ["", "## Contacts per sphere that carries contacts (Z / contact fraction)", "",
          "| φ | μ_s = 0 (kn = 1e7) | μ_s = 1 (kn = 1e6) |", "|---|---|---|"]
    zf = {round(r["phi"], 4): r["z"] for r in jam["z_frictionless"]}
    zm = {round(r["phi"], 4): r["z"] for r in jam["z_frictional"]}
    for phi in sorted(set(zf) | set(zm)):
        L.append(f"| {phi:.2f} | {zf.get(phi, float('nan')):.3g} | {zm.get(phi, float('nan')):.3g} |")
    if iso:
        L += ["", f"Frictionless Z extrapolated linearly through φ = {', '.join(f'{v:.2f}' for v in iso['points'])} "
              f"reaches the isostatic Z = {iso['z_iso']:g} at φ = {iso['phi_iso']:.3f}."]


def _md_table(L, title, columns, rows, cells):
    """Append a '## title' section with one markdown table row per row (nothing when rows is empty)."""
    if not rows:
        return
    L += ["", f"## {title}", "", "| " + " | ".join(columns) + " |", "|---" * len(columns) + "|"]
    L += ["| " + " | ".join(cells(r)) + " |" for r in rows]


def results_markdown(table, extra):
    """Tables of docs/validation_results.md."""
    L = ["## Flow curves (validation/flow_curves.csv; N = 500; seed means)", ""]
    _curve_rows(L, table)
    L += ["", "## The frictional branch at kn = 1e5 (not the hard-sphere limit; flow_curves_frictional_kn1e5.csv)", ""]
    _curve_rows(L, extra.get("frictional_kn1e5", []))
    L += ["", "## The frictionless branch at kn = 1e5 (converged to φ ≈ 0.56, too soft above; "
          "flow_curves_frictionless_kn1e5.csv)", ""]
    _curve_rows(L, extra.get("frictionless_kn1e5", []))
    L += ["", "## Fits η_r = C (1 − φ/φ_J)^−2", "", "| branch | φ range | φ_J | C | χ²/dof |", "|---|---|---|---|---|"]
    names = {"0": "μ_s = 0, kn = 1e7", "0_kn1e5": "μ_s = 0, kn = 1e5", "1": "μ_s = 1, kn = 1e6",
             "1_kn1e5": "μ_s = 1, kn = 1e5"}
    for k, f in extra.get("fits", {}).items():
        L.append(f"| {names[k]} | {f['phi_range'][0]:.2f}–{f['phi_range'][1]:.2f} | {f['phi_J']:.4f} ± "
                 f"{f['phi_J_err']:.4f} | {f['C']:.3g} | {f['chi2'] / f['dof']:.2g} |")
    _jamming_rows(L, extra.get("jamming"))
    if extra.get("lfdem_like"):
        L += ["", "## LF_DEM-like settings against polylub's defaults (frictionless, kn = 1e5)", "",
              "| φ | η_r, shift + no Einstein | η_r, floor + Einstein | ratio |", "|---|---|---|---|"]
        ref = {round(r["phi"], 4): r for r in extra.get("frictionless_kn1e5", [])}  # the same kn as LF_DEM-like
        ref.update({round(r["phi"], 4): r for r in extra.get("frictionless_phi0.55", [])})
        for r in extra["lfdem_like"]:
            d = ref.get(round(r["phi"], 4))
            ratio = f"{r['eta_r'] / d['eta_r']:.3f}" if d else "–"
            dd = _pm(d["eta_r"], d["eta_r_err"]) if d else "(not run)"
            L.append(f"| {r['phi']:.2f} | {_pm(r['eta_r'], r['eta_r_err'])} | {dd} | {ratio} |")
    for name in ("frictionless", "frictional"):
        _md_table(L, f"Stiffness check, {name} (seed 1)", ["φ", "kn", "η_r", "contacts/sphere",
                  "sliding fraction of contacts"], extra.get(f"stiffness_{name}"),
                  lambda r: [f"{r['phi']:.2f}", f"{r['kn']:g}", _pm(r["eta_r"], r["eta_r_err"]),
                             f"{r['contact_number']:.3g}", f"{r['sliding_fraction']:.3f}"])
    _md_table(L, "Time-step check, seed 1 (run.max_displacement = 0.25 instead of 1)",
              ["μ_s", "φ", "kn", "η_r", "sliding fraction of contacts", "steps", "strain"], extra.get("dtcheck"),
              lambda r: [f"{r['friction']:g}", f"{r['phi']:.2f}", f"{r['kn']:g}", _pm(r["eta_r"], r["eta_r_err"]),
                         f"{r['sliding_fraction']:.3f}", str(r["steps"]), f"{r['strain']:g}"])
    _md_table(L, "Shear thickening (critical load + repulsion, stress control)",
              ["φ", "σa²/F_CL", "η_r", "frictional fraction of contacts", "contacts/sphere"], extra.get("thickening"),
              lambda r: [f"{r['phi']:.2f}", f"{r['stress']:g}", _pm(r["eta_r"], r["eta_r_err"]),
                         f"{r['frictional_fraction']:.3f}", f"{r['contact_number']:.3g}"])
    _md_table(L, "Shear thickening in the rigid limit (the default contacts, N = 200, one seed: bounds)",
              ["φ", "σa²/F_CL", "η_r", "mean shear rate", "frictional fraction of contacts", "contacts/sphere"],
              extra.get("thickening_rigid"),
              lambda r: [f"{r['phi']:.2f}", f"{r['stress']:g}", _pm(r["eta_r"], r["eta_r_err"]),
                         f"{r['shear_rate']:.4g}", f"{r['frictional_fraction']:.3f}", f"{r['contact_number']:.3g}"])
    return "\n".join(L) + "\n"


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
    ap.add_argument("what", choices=("flow", "stiff", "stiff0", "lfdem", "stiffness", "dtcheck", "thickening",
                                     "thickening_rigid", "collect", "smoke", "all"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default=None, help="smoke: output directory")
    ap.add_argument("--only", choices=("frictionless", "frictional"), help="flow/stiffness: one friction only")
    ap.add_argument("--phi", type=float, nargs="*", help="thickening: these phi only (default 0.50 0.54)")
    ap.add_argument("--seed", type=int, help="stiff0: this seed only")
    a = ap.parse_args(argv)
    sys.path.insert(0, HERE)
    if a.what == "smoke":
        return smoke(a.out or os.path.join(RUNS, "smoke"))
    rc = 0
    if a.what in ("flow", "all"):
        rc |= run_flow(a.jobs)
    if a.what in ("stiff", "all"):
        rc |= run_stiff_branch(a.jobs)
    if a.what == "stiff0":
        rc |= run_frictionless_stiff(a.jobs, [a.seed] if a.seed else SEEDS)
    if a.what in ("lfdem", "all"):
        rc |= run_lfdem(a.jobs)
    if a.what in ("stiffness", "all"):
        rc |= run_stiffness(a.jobs, (a.only,) if a.only else ("frictionless", "frictional"))
    if a.what in ("dtcheck", "all"):
        rc |= run_dtcheck(a.jobs)
    if a.what in ("thickening", "all"):
        rc |= run_thickening(a.jobs, tuple(a.phi) if a.phi else (0.50, 0.54))
    if a.what == "thickening_rigid":
        rc |= run_thickening(a.jobs, tuple(a.phi) if a.phi else (0.50, 0.54), "thickening_rigid", RIGID_STRESSES)
    if a.what in ("collect", "all"):
        rc |= collect()
    return rc


if __name__ == "__main__":
    sys.exit(main())
