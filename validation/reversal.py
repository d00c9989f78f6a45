"""Shear reversal of a frictionless suspension (issue 14): the viscosity drops just after the flow is reversed
and recovers over a strain of order 1 to its steady value (Gadala-Maria & Acrivos, J. Rheol. 24, 799 (1980);
Blanc, Peters & Lemaire, J. Rheol. 55, 835 (2011); in simulations the contact stress vanishes at once and the
minimum comes a few tenths of a strain later, Peters et al., J. Rheol. 60, 715 (2016)).

    .venv/bin/python validation/reversal.py run [--jobs 2]   # the runs not yet in validation/runs/reversal
    .venv/bin/python validation/reversal.py collect          # validation/reversal.json, docs/img/validation_reversal.png

Every run: N = 500, 1:1.4 bidisperse at equal volumes, frictionless, the default (rigid-limit) contacts, rate
control; PRE strain units of steady shear, then POST reversed ([[protocol]] steady + reversal); seeds 0 and 1;
phi = 0.45 and 0.50.  Reported per phi (mean and standard error over the seeds): the steady eta_r before the
reversal (strain 1 to PRE), eta_r and its contact part in the first 0.02 strain after it, the minimum of the
transient (its value and the strain after reversal where it falls, from 0.02-strain bins), and the steady
eta_r of the last POST/2 strain.
"""

from __future__ import annotations

import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from protocol_runs import HEAD, cli, launch, run_all  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
RUNS = os.path.join(HERE, "runs", "reversal")
OUT = os.path.join(HERE, "reversal.json")
PLOT = os.path.join(HERE, "..", "docs", "img", "validation_reversal.png")
N, PRE, POST, SEEDS, PHIS, BIN = 500, 3.0, 3.0, (0, 1), (0.45, 0.50), 0.02

CONFIG = HEAD + """[[protocol]]
kind = "steady"
strain = {pre}
[[protocol]]
kind = "reversal"
strain = {post}
"""


def _dir(phi, seed):
    return os.path.join(RUNS, f"phi{phi:g}_seed{seed}")


def _one(args):
    phi, seed = args
    return launch(_dir(phi, seed), CONFIG.format(n=N, phi=phi, seed=seed, pre=PRE, post=POST))


def run(jobs):
    return run_all(_one, [(phi, s) for phi in PHIS for s in SEEDS], jobs)


def transient(d):
    """(strain after reversal at the bin centres, eta_r, eta_r_contact) in BIN-wide bins, and the summary."""
    from polylub.protocol import accumulated
    from polylub.table import read_table
    t = read_table(os.path.join(d, "rheology.csv"))
    acc = accumulated(t["strain"])
    w = t["span"]
    after = acc - PRE
    edges = np.arange(0.0, POST + 1e-9, BIN)
    k = np.digitize(after, edges) - 1
    ok = (after > 1e-12) & (k >= 0) & (k < edges.size - 1) & (w > 0)
    sw = np.bincount(k[ok], weights=w[ok], minlength=edges.size - 1)
    eta = np.bincount(k[ok], weights=(w * t["eta_r"])[ok], minlength=edges.size - 1) / sw
    con = np.bincount(k[ok], weights=(w * t["eta_r_contact"])[ok], minlength=edges.size - 1) / sw
    with open(os.path.join(d, "summary.json"), encoding="utf-8") as f:
        s = json.load(f)
    return 0.5 * (edges[1:] + edges[:-1]), eta, con, s


def collect():
    res, curves = {}, {}
    for phi in PHIS:
        per = []
        for seed in SEEDS:
            d = _dir(phi, seed)
            if not os.path.exists(os.path.join(d, "summary.json")):
                continue
            x, eta, con, s = transient(d)
            before, after = s["protocol"][0]["steady"], s["protocol"][1]["steady"]
            late = x >= POST / 2
            i = int(np.argmin(eta[x < 1.5]))
            per.append(dict(seed=seed, before=before["eta_r"], before_contact=before["eta_r_parts"]["contact"],
                            first=float(eta[0]), first_contact=float(con[0]), minimum=float(eta[i]),
                            minimum_at=float(x[i]), recovered=float(np.mean(eta[late])),
                            before_stationary=before["stationary"]))
            curves.setdefault(phi, []).append((x, eta, con))
        if per:
            keys = [k for k in per[0] if k not in ("seed", "before_stationary")]
            res[f"{phi:g}"] = {k: [float(np.mean([p[k] for p in per])),
                                   float(np.std([p[k] for p in per], ddof=1) / np.sqrt(len(per)))
                                   if len(per) > 1 else float("nan")] for k in keys}
            res[f"{phi:g}"]["seeds"] = per
    with open(OUT, "w", encoding="utf-8") as f:
        json.dump(dict(N=N, pre=PRE, post=POST, bin=BIN, results=res), f, indent=2)
    _plot(curves, res)
    for phi, r in res.items():
        print(f"phi {phi}: before {r['before'][0]:.3g} ± {r['before'][1]:.2g} (contact {r['before_contact'][0]:.3g}); "
              f"first {BIN:g} after {r['first'][0]:.3g} ± {r['first'][1]:.2g} (contact {r['first_contact'][0]:.3g}); "
              f"minimum {r['minimum'][0]:.3g} ± {r['minimum'][1]:.2g} at {r['minimum_at'][0]:.2g}; "
              f"recovered {r['recovered'][0]:.3g} ± {r['recovered'][1]:.2g}")
    return 0


def _plot(curves, res):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(curves), figsize=(5.5 * max(1, len(curves)), 4), squeeze=False)
    for ax, (phi, cs) in zip(axes[0], sorted(curves.items())):
        for k, (x, eta, con) in enumerate(cs):
            ax.plot(x, eta, "-", color=f"C{k}", lw=1, label=f"seed {SEEDS[k]}: total")
            ax.plot(x, con, ":", color=f"C{k}", lw=1, label=f"seed {SEEDS[k]}: contact")
        r = res[f"{phi:g}"]
        ax.axhline(r["before"][0], color="0.4", ls="--", lw=1, label=f"steady before: {r['before'][0]:.3g}")
        ax.set_xlabel("strain after reversal")
        ax.set_ylabel(r"$\eta_r$")
        ax.set_title(f"reversal, frictionless, N = {N}, φ = {phi:g}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(PLOT, dpi=120)


if __name__ == "__main__":
    sys.exit(cli(__doc__, run, collect))
