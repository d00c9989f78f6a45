"""Shear thickening in the rigid limit at N = 500 (or another N), seed by seed and seed-averaged
(docs/validation.md §2.7).

Each point is one ``polylub run`` of validation/configs/thickening_rigid.toml at N = 500, 3 strain units (some
extended with ``polylub resume DIR --strain T``), kept anywhere under validation/runs/thickening_rigid_n500*/:

    .venv/bin/polylub run validation/configs/thickening_rigid.toml --set system.n=500 --set system.phi=0.56 \\
        --set system.seed=2 --set flow.stress=0.3 --set run.strain=3 --out validation/runs/thickening_rigid_n500_phi056_seed2/s0.3

This collects them:

    .venv/bin/python validation/thickening_n500.py [--runs DIR] [--fresh] [--n N] [--overlap X]

writes validation/thickening_rigid_n500.json (the runs and the seed means) and
docs/img/validation_thickening_rigid_n500.png, and prints both tables in markdown.  With --n N (the second
system size of the S-shape: N = 1000) it collects thickening_rigid_nN*/ instead, into thickening_rigid_nN.json and
validation_thickening_rigid_nN.png.  With --overlap X (the S-shape at a stiffer target, contact.overlap = X set
on each run, directories thickening_rigid_ovX_nN*/ with X written as 1e-4 or 1.5e-4) it collects that series into
thickening_rigid_ovX_nN.json and validation_thickening_rigid_ovX_nN.png.  The seed mean's error is
that of the flow curves (run_validation.seed_mean): the larger of the propagated block errors and the seeds'
standard error.  The rate's error decides whether the flow curve has a branch of negative slope (S-shape).

The run directories are not kept in git; the JSON is the record.  So the points already in it are kept
(``merge``) unless a run of the same point under --runs is at least as long, and seeds added in a later
session (on another machine) join those of the earlier ones; --fresh collects the run directories only.
"""

from __future__ import annotations

import argparse
import glob
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from run_validation import RUNS, _pm, seed_mean  # noqa: E402

from polylub._atomic import atomic_write_text  # noqa: E402

QUANTITIES = ("eta_r", "shear_rate", "N1", "N2", "pressure", "frictional_fraction", "contact_number")


def short(x):
    """x in the shortest mantissa-exponent form to 7 digits: 1e-4, 1.5e-4, 2.5e-3."""
    m, e = format(x, ".6e").split("e")
    return f"{m.rstrip('0').rstrip('.')}e{int(e)}"


def tag(overlap=None):
    """The name of a series: "" for the default overlap target, "ov1e-4_" for contact.overlap = 1e-4 (lossless
    to 7 digits: 1.5e-4 is "ov1.5e-4_")."""
    return "" if overlap is None else f"ov{short(overlap)}_"


def is_thickening_point(s, n=500, overlap=None):
    """A completed, steady-analysed stress-controlled critical-load run of N spheres, at the overlap target
    given (None: the default target, contact.overlap not set)."""
    c = s.get("config", {})
    ov = c.get("contact", {}).get("overlap")
    same = ov is None if overlap is None else ov is not None and abs(ov - overlap) <= 1e-9 * overlap
    return (s.get("completed") and s.get("steady") and c.get("system", {}).get("n") == n and same
            and c.get("flow", {}).get("control") == "stress" and c.get("contact", {}).get("critical_load"))


def runs(root, n=500, overlap=None):
    """{(phi, stress, seed): run row} of every point of N = n spheres under root/thickening_rigid_[ovX_]n{n}*/
    (the series of the overlap target given); of two runs of the same point the longer one is kept."""
    out = {}
    pattern = os.path.join(root, f"thickening_rigid_{tag(overlap)}n{n}*", "**", "summary.json")
    for path in sorted(glob.glob(pattern, recursive=True)):
        with open(path, encoding="utf-8") as f:
            s = json.load(f)
        if not is_thickening_point(s, n, overlap):
            continue
        c, st, con = s["config"], s["steady"], s.get("contacts", {})
        key = (round(c["system"]["phi"], 6), round(c["flow"]["stress"], 9), int(c["system"]["seed"]))
        row = dict(phi=key[0], stress=key[1], seed=key[2], strain=s["strain"], steps=s["steps"],
                   wall_s=s.get("timing", {}).get("wall_s"), steady=bool(st.get("stationary")),
                   steady_from=st.get("steady_from"), kn_mean=con.get("kn_mean"),
                   overlap_max=con.get("overlap_max"), path=os.path.relpath(os.path.dirname(path), root))
        for q in QUANTITIES:
            row[q] = st[q]
            row[q + "_err"] = st.get(q + "_err")
        if key not in out or row["strain"] > out[key]["strain"]:
            out[key] = row
    return out


def stored(path):
    """{(phi, stress, seed): run row} of the record at path (the ``runs`` of an earlier collection); {} if
    there is none."""
    if not os.path.exists(path):
        return {}
    with open(path, encoding="utf-8") as f:
        rows = json.load(f)["runs"]
    return {(r["phi"], r["stress"], r["seed"]): r for r in rows}


def merge(record, found):
    """The record's points with the runs found: of two rows of the same point the longer run is kept, and a
    found run of the same length (to 1e-3 strain: a run stops at the first step past its end) replaces the
    record's row (the run collected again, or a rerun of the same point)."""
    out = dict(record)
    for k, r in found.items():
        if k not in out or r["strain"] >= out[k]["strain"] - 1e-3:
            out[k] = r
    return out


def means(points):
    """Seed means by (phi, stress), sorted, over the runs the detector calls steady (the others are listed by
    ``markdown`` but not averaged: their averages are not to be published)."""
    by = {}
    for (phi, stress, _), r in points.items():
        if r["steady"]:
            by.setdefault((phi, stress), []).append(r)
    out = []
    for (phi, stress), rs in sorted(by.items()):
        m = dict(phi=phi, stress=stress, seeds=sorted(r["seed"] for r in rs), steady=all(r["steady"] for r in rs))
        for q in QUANTITIES:
            m[q], m[q + "_err"] = seed_mean([r[q] for r in rs],
                                            [r[q + "_err"] if r[q + "_err"] is not None else float("nan") for r in rs])
        out.append(m)
    return out


def rate_change(a, b):
    """Relative change of the mean rate from point a to point b and its error (the two errors in quadrature)."""
    g = b["shear_rate"] / a["shear_rate"]
    e = g * ((a["shear_rate_err"] / a["shear_rate"]) ** 2 + (b["shear_rate_err"] / b["shear_rate"]) ** 2) ** 0.5
    return g - 1.0, e


def slopes(rows):
    """The rate's change between neighbouring stresses of each phi, and from its lowest stress to each of the
    others: [(phi, stress_lo, stress_hi, change, error)]."""
    out = []
    for phi in sorted({m["phi"] for m in rows}):
        r = [m for m in rows if m["phi"] == phi]
        pairs = list(zip(r, r[1:])) + [(r[0], b) for b in r[2:]]  # neighbours, and from the lowest stress
        out += [(phi, a["stress"], b["stress"], *rate_change(a, b)) for a, b in pairs]
    return out


def markdown(points, rows):
    L = ["| φ | σa²/F_CL | seed | strain | η_r | γ̇μa²/F_CL | frictional fraction | N2 | Π | kn (F_CL/a), mean "
         "| largest overlap / a | steady from | steps per strain | minutes |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for k in sorted(points):
        r = points[k]
        L.append(f"| {r['phi']:.2f} | {r['stress']:g} | {r['seed']} | {r['strain']:.1f} | {_pm(r['eta_r'], r['eta_r_err'])} "
                 f"| {_pm(r['shear_rate'], r['shear_rate_err'])} | {r['frictional_fraction']:.2f} | {r['N2']:.3g} "
                 f"| {r['pressure']:.3g} | {r['kn_mean']:.2g} | {r['overlap_max']:.1e} | "
                 f"{'–' if r['steady_from'] is None else format(r['steady_from'], '.2g')}"
                 f"{'' if r['steady'] else ' (not steady)'} | {r['steps'] / r['strain']:,.0f} "
                 f"| {'–' if r['wall_s'] is None else format(r['wall_s'] / 60, '.0f')} |")
    L += ["", "| φ | σa²/F_CL | seeds | η_r | γ̇μa²/F_CL | frictional fraction | N2 | Π | every seed steady |",
          "|---|---|---|---|---|---|---|---|---|"]
    for m in rows:
        L.append(f"| {m['phi']:.2f} | {m['stress']:g} | {', '.join(map(str, m['seeds']))} | {_pm(m['eta_r'], m['eta_r_err'])} "
                 f"| {_pm(m['shear_rate'], m['shear_rate_err'])} | {m['frictional_fraction']:.2f} "
                 f"| {_pm(m['N2'], m['N2_err'])} | {_pm(m['pressure'], m['pressure_err'])} "
                 f"| {'yes' if m['steady'] else 'no'} |")
    L += ["", "| φ | σa²/F_CL from → to | rate change |", "|---|---|---|"]
    for phi, lo, hi, g, e in slopes(rows):
        L.append(f"| {phi:.2f} | {lo:g} → {hi:g} | {100 * g:+.0f} ± {100 * e:.0f} % |")
    return "\n".join(L)


def plot(rows, path, n=500, overlap=None):
    from plot_validation import plot_thickening
    from thickening_rigid import refs  # the rate-controlled branches: frictionless and mu_s = 1, rigid limit
    phis = sorted({m["phi"] for m in rows})
    at = "" if n == 500 else ", N = 500"  # the rate-controlled branches are those of N = 500 (flow_curves*.csv)
    return plot_thickening(rows, path, refs(), phis=phis, ref_names=(r"$\mu_s$ = 0" + at, r"$\mu_s$ = 1 (rigid limit)" + at),
                    title=rf"rigid limit (overlap target {'2e-4' if overlap is None else short(overlap)}): critical load "
                          r"$F_{CL}$, $\mu_s$ = 1, repulsion "
                          rf"$0.5F_{{CL}}e^{{-h/0.05a}}$, stress control, N = {n}, seed means")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", default=RUNS, help="the directory that holds thickening_rigid_nN*/ (and thickening_rigid_ovX_nN*/)")
    ap.add_argument("--n", type=int, default=500, help="the system size collected (default 500)")
    ap.add_argument("--overlap", type=float, default=None,
                    help="collect the series run with contact.overlap = X (thickening_rigid_ovX_nN*/) instead of "
                         "the default target's")
    ap.add_argument("--no-plot", action="store_true")
    ap.add_argument("--fresh", action="store_true", help="ignore the points of the record (the JSON)")
    a = ap.parse_args(argv)
    if a.n < 1:
        ap.error("--n: must be a positive number of spheres")
    if a.overlap is not None and not 0.0 < a.overlap < 0.5:
        ap.error("--overlap: must be > 0 and < 0.5 (a fraction of the smaller radius)")
    name = f"thickening_rigid_{tag(a.overlap)}n{a.n}"
    record = os.path.join(HERE, name + ".json")
    pts = merge({} if a.fresh else stored(record), runs(a.runs, a.n, a.overlap))
    if not pts:
        print(f"no {name} runs under {a.runs}", file=sys.stderr)
        return 1
    rows = means(pts)
    atomic_write_text(record, json.dumps(dict(runs=[pts[k] for k in sorted(pts)], means=rows), indent=1))
    if not a.no_plot:
        from plot_validation import IMG
        plot(rows, os.path.join(IMG, f"validation_{name}.png"), a.n, a.overlap)
    print(markdown(pts, rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
