"""Oscillatory shear of a frictionless suspension (issue 14): an amplitude sweep after steady pre-shear.

    .venv/bin/python validation/oscillation.py run [--jobs 2]   # the runs not yet in validation/runs/oscillation
    .venv/bin/python validation/oscillation.py collect          # validation/oscillation.json, docs/img/validation_oscillation.png

Every run: N = 500, 1:1.4 bidisperse at equal volumes, frictionless, the default (rigid-limit) contacts; PRE
strain units of steady shear at rate 1, then an amplitude sweep γ0 = AMPLITUDES at ω = 1, CYCLES cycles each,
the first SKIP left out of the moduli ([[protocol]] steady + oscillation); seeds 0 and 1; φ = 0.45 and 0.50;
and at φ = 0.45, seed 0, the same run with twice the steps and rows per cycle (the cycle's resolution).

What is checked.  Stokes flow has no time scale: the stress follows the flow at once, and a non-Brownian
suspension's response depends on the strain amplitude, not on ω (here ω = 1).  At γ0 → 0 the microstructure
does not change over a cycle, so G''/(μω) must reach a plateau, the viscosity of the configuration the sweep
starts from, with G' ≪ G''; the issue asks that it equal the steady η_r at the same φ.  Reported per seed: the
steady η_r of the pre-shear (strain 1–3) with its parts, the instantaneous η_r of its last configuration, and per
amplitude η' = G''/(μω) with its hydrodynamic and contact parts, η'' = G'/(μω) and I3/I1; and the change of η'
when the steps and rows per cycle are doubled.
"""

from __future__ import annotations

import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from protocol_runs import HEAD, cli, launch, run_all  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
RUNS = os.path.join(HERE, "runs", "oscillation")
OUT = os.path.join(HERE, "oscillation.json")
PLOT = os.path.join(HERE, "..", "docs", "img", "validation_oscillation.png")
N, PRE, SEEDS, PHIS = 500, 3.0, (0, 1), (0.45, 0.50)
AMPLITUDES, CYCLES, SKIP, OMEGA = (0.001, 1.0), 5, 2, 1.0
LEVELS = 4  # 0.001, 0.01, 0.1, 1
RESOLUTION = {"base": (500, 100), "fine": (1000, 200)}  # steps_per_cycle, rows_per_cycle

CONFIG = HEAD + """[[protocol]]
kind = "steady"
strain = {pre}
[[protocol]]
kind = "oscillation"
strain_amplitude = [{a0}, {a1}]
levels = {levels}
omega = {omega}
cycles = {cycles}
skip_cycles = {skip}
steps_per_cycle = {spc}
rows_per_cycle = {rpc}
"""


def _dir(phi, seed, res):
    return os.path.join(RUNS, f"phi{phi:g}_seed{seed}" + ("" if res == "base" else f"_{res}"))


def _one(args):
    phi, seed, res = args
    spc, rpc = RESOLUTION[res]
    return launch(_dir(phi, seed, res), CONFIG.format(n=N, phi=phi, seed=seed, pre=PRE, a0=AMPLITUDES[0],
                                                      a1=AMPLITUDES[1], levels=LEVELS, omega=OMEGA, cycles=CYCLES,
                                                      skip=SKIP, spc=spc, rpc=rpc))


def run(jobs):
    todo = [(phi, s, "base") for phi in PHIS for s in SEEDS] + [(PHIS[0], SEEDS[0], "fine")]
    return run_all(_one, todo, jobs)


def _start_configuration(d):
    """eta_r and its hydrodynamic and contact parts at the end of the pre-shear: the last row of stage 0 (an
    average over its last 1e-3 strain; the oscillation's own first solve starts stage 1's rows and is not a
    row itself)."""
    from polylub.table import read_table
    t = read_table(os.path.join(d, "rheology.csv"))
    k = np.nonzero(t["stage"] == 0)[0][-1]
    return float(t["eta_r"][k]), float(t["eta_r_hydrodynamic"][k]), float(t["eta_r_contact"][k])


def _seed_result(d):
    with open(os.path.join(d, "summary.json"), encoding="utf-8") as f:
        s = json.load(f)
    pre = s["protocol"][0]["steady"]
    eta0, hyd0, con0 = _start_configuration(d)
    levels = []
    for st in s["protocol"][1:]:
        o = st["oscillation"]
        levels.append(dict(amplitude=st["value"], eta_prime=o["eta_prime_r"], eta_prime_err=o["eta_prime_r_err"],
                           eta_prime_hydrodynamic=o["eta_prime_r_parts"]["hydrodynamic"],
                           eta_prime_contact=o["eta_prime_r_parts"]["contact"], eta_dprime=o["eta_dprime_r"],
                           eta_dprime_err=o["eta_dprime_r_err"], I3_I1=o["I3_I1"],
                           measured_amplitude=o["strain_amplitude"]))
    return dict(steady=pre["eta_r"], steady_err=pre["eta_r_err"], steady_hydrodynamic=pre["eta_r_parts"]["hydrodynamic"],
                steady_contact=pre["eta_r_parts"]["contact"], steady_stationary=pre["stationary"],
                start_eta=eta0, start_hydrodynamic=hyd0, start_contact=con0, levels=levels,
                s_per_run=s["timing"]["wall_s"])


def collect():
    res = {}
    for phi in PHIS:
        per = [dict(seed=seed, **_seed_result(_dir(phi, seed, "base"))) for seed in SEEDS
               if os.path.exists(os.path.join(_dir(phi, seed, "base"), "summary.json"))]
        if per:
            res[f"{phi:g}"] = per
    fine = _dir(PHIS[0], SEEDS[0], "fine")
    conv = None
    if os.path.exists(os.path.join(fine, "summary.json")) and res.get(f"{PHIS[0]:g}"):
        a = res[f"{PHIS[0]:g}"][0]["levels"]
        b = _seed_result(fine)["levels"]
        conv = [dict(amplitude=x["amplitude"], eta_prime_base=x["eta_prime"], eta_prime_fine=y["eta_prime"],
                     relative_change=(y["eta_prime"] - x["eta_prime"]) / x["eta_prime"],
                     eta_dprime_base=x["eta_dprime"], eta_dprime_fine=y["eta_dprime"]) for x, y in zip(a, b)]
    with open(OUT, "w", encoding="utf-8") as f:
        json.dump(dict(N=N, pre=PRE, omega=OMEGA, cycles=CYCLES, skip=SKIP, results=res, resolution=conv), f,
                  indent=2)
    for phi, per in res.items():
        for p in per:
            print(f"phi {phi} seed {p['seed']}: steady {p['steady']:.4g} ± {p['steady_err']:.2g} (hydrodynamic "
                  f"{p['steady_hydrodynamic']:.4g}, contact {p['steady_contact']:.4g}); start configuration "
                  f"{p['start_eta']:.4g} (hydrodynamic {p['start_hydrodynamic']:.4g})")
            for lv in p["levels"]:
                print(f"   gamma0 {lv['amplitude']:<6g} eta' {lv['eta_prime']:.4g} ± {lv['eta_prime_err']:.2g} "
                      f"(hydrodynamic {lv['eta_prime_hydrodynamic']:.4g}, contact {lv['eta_prime_contact']:.4g}), "
                      f"eta'' {lv['eta_dprime']:.3g} ± {lv['eta_dprime_err']:.2g}, I3/I1 {lv['I3_I1']:.2g}")
    for c in conv or []:
        print(f"resolution x2 at gamma0 {c['amplitude']:g}: eta' {c['eta_prime_base']:.5g} -> {c['eta_prime_fine']:.5g} "
              f"({100 * c['relative_change']:+.2f} %), eta'' {c['eta_dprime_base']:.3g} -> {c['eta_dprime_fine']:.3g}")
    _plot(res)
    return 0


def _plot(res):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for j, (phi, per) in enumerate(sorted(res.items())):
        amp = np.array([lv["amplitude"] for lv in per[0]["levels"]])
        eta = np.array([[lv["eta_prime"] for lv in p["levels"]] for p in per])
        i3 = np.array([[lv["I3_I1"] for lv in p["levels"]] for p in per])
        err = eta.std(axis=0, ddof=1) / np.sqrt(len(per)) if len(per) > 1 else np.zeros(amp.size)
        steady = np.mean([p["steady"] for p in per])
        start = np.mean([p["start_eta"] for p in per])
        ax = axes[0]
        ax.errorbar(amp, eta.mean(axis=0), yerr=err, fmt="o-", color=f"C{j}", capsize=3, label=f"φ = {phi}: η'")
        ax.axhline(steady, color=f"C{j}", ls="--", lw=1, label=f"φ = {phi}: steady η_r {steady:.3g}")
        ax.axhline(start, color=f"C{j}", ls=":", lw=1, label=f"φ = {phi}: the starting configuration {start:.3g}")
        axes[1].plot(amp, i3.mean(axis=0), "o-", color=f"C{j}", label=f"φ = {phi}")
    axes[0].set_xscale("log")
    axes[0].set_xlabel(r"strain amplitude $\gamma_0$")
    axes[0].set_ylabel(r"$\eta' = G''/\mu\omega$")
    axes[0].set_title(f"frictionless, N = {N}, after {PRE:g} strain of steady shear", fontsize=9)
    axes[0].legend(fontsize=7)
    axes[0].grid(alpha=0.3, which="both")
    axes[1].set_xscale("log")
    axes[1].set_yscale("log")
    axes[1].set_xlabel(r"strain amplitude $\gamma_0$")
    axes[1].set_ylabel(r"$I_3/I_1$ of $\sigma_{xy}$")
    axes[1].set_title("non-linearity: the third harmonic", fontsize=9)
    axes[1].legend(fontsize=7)
    axes[1].grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(PLOT, dpi=120)


if __name__ == "__main__":
    sys.exit(cli(__doc__, run, collect))
