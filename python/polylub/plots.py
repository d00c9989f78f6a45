"""Plots of runs and sweeps (matplotlib, Agg): rheology.png and flow_curve.png.

Each ``plot_*`` takes an optional ``ax`` (or axes) to draw into and returns
the figure; with ``path`` it also saves the PNG atomically.
"""

from __future__ import annotations

import json
import os

import numpy as np

from ._atomic import atomic_path
from .flowcurve import read_flow_curve

__all__ = ["plot_rheology", "plot_run", "plot_protocol", "plot_flow_curve", "plot_sweep"]


def _mpl():
    import matplotlib
    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path):
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120, format="png", bbox_inches="tight")


def plot_rheology(table: dict, steady: dict | None = None, axes=None, path=None, title=None):
    """eta_r, N1/(mu gamma_dot) and N2/(mu gamma_dot) against strain, with the steady means."""
    plt = _mpl()
    if axes is None:
        fig, axes = plt.subplots(3, 1, figsize=(7, 7.5), sharex=True)
    else:
        fig = axes[0].figure
    g = table["strain"]
    if np.any(np.diff(g) < 0) and np.any(np.diff(g) > 0):  # a reversal: against the accumulated strain
        from .protocol import accumulated
        g = g[0] + accumulated(g)
    for ax, key, label in zip(axes, ("eta_r", "N1", "N2"), (r"$\eta_r$", r"$N_1/\mu\dot\gamma$",
                                                             r"$N_2/\mu\dot\gamma$")):
        ax.plot(g, table[key], lw=0.6, color="C0")
        if steady:
            m, e = steady.get(key), steady.get(f"{key}_err")
            if m is not None and np.isfinite(m):
                lo = steady["strain_window"][0]
                ax.axhline(m, color="C3", lw=1.2, label=f"steady {m:.4g} ± {e:.2g}")
                ax.axvspan(min(g[0], lo), lo, color="0.9", zorder=0)
                ax.legend(loc="best", fontsize=8)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel(r"strain $\gamma$")
    if title:
        axes[0].set_title(title)
    if path:
        _save(fig, path)
    return fig


def plot_run(out):
    """Redraws DIR/rheology.png from DIR/rheology.csv and DIR/summary.json."""
    from .table import read_table
    t = read_table(os.path.join(out, "rheology.csv"))
    steady, title = None, None
    sp = os.path.join(out, "summary.json")
    if os.path.exists(sp):
        try:
            with open(sp, encoding="utf-8") as f:
                s = json.load(f)
        except (OSError, ValueError) as e:
            raise ValueError(f"{sp}: not readable ({e})") from None
        steady = s.get("steady") if not s.get("protocol") else None  # a protocol: protocol.png
        if s.get("protocol"):
            fig = plot_protocol(t, s["protocol"], path=os.path.join(out, "protocol.png"))
            _mpl().close(fig)
        c = s.get("config", {}).get("system", {})
        fr = s.get("config", {}).get("contact", {}).get("friction")
        title = f"N = {c.get('n')}, φ = {c.get('phi')}, μ_s = {fr}"
    fig = plot_rheology(t, steady, path=os.path.join(out, "rheology.png"), title=title)
    _mpl().close(fig)


def plot_protocol(table: dict, stages: list, path=None):
    """A protocol run (protocol.py): eta_r against the accumulated strain with the stages marked; the
    transient after each reversal against the strain since it, with the steady eta_r before it; the flow
    curve of the ramps (each level's average against its imposed rate or stress); the Lissajous curves of
    the oscillations (the last cycle of each, elastic σ_xy–γ and viscous σ_xy–γ̇, each normalised by its
    largest value) and, for an amplitude sweep, G' and G'' against the measured strain amplitude."""
    from .protocol import accumulated
    plt = _mpl()
    rev = [k for k, s in enumerate(stages) if s["kind"] == "reversal"]
    ramps = [s for s in stages if s["kind"] == "ramp" and s.get("steady")]
    osc = [k for k, s in enumerate(stages) if s["kind"] == "oscillation" and s.get("oscillation")]
    n = 1 + bool(rev) + bool(ramps) + 2 * bool(osc) + (len(osc) > 1)
    fig, axes = plt.subplots(1, n, figsize=(5.5 * n, 4), squeeze=False)
    axes = list(axes[0])
    acc = accumulated(table["strain"])
    ax = axes.pop(0)
    eta = np.where(np.isin(table["stage"], [k for k, s in enumerate(stages) if s["kind"] == "oscillation"]),
                   np.nan, table["eta_r"])  # an oscillation's eta_r column is no viscosity
    ax.plot(acc, eta, lw=0.6, color="C0")
    if acc.size > 1:
        ax.set_xlim(0.0, float(acc[-1]))
    for s in stages:
        if s["kind"] == "oscillation":
            ax.axvspan(s["start"], s["end"], color="0.92", zorder=0)
    for s in stages[1:]:
        ax.axvline(s["start"], color="0.5", lw=0.8, ls=":")
    for s in stages:
        ax.text(0.5 * (s["start"] + s["end"]), ax.get_ylim()[1], s["kind"], ha="center", va="top", fontsize=7)
    ax.set_xlabel(r"accumulated strain $\int|d\gamma|$")
    ax.set_ylabel(r"$\eta_r$")
    ax.grid(alpha=0.3)
    if rev:
        ax = axes.pop(0)
        for j, k in enumerate(rev):
            lo, hi = stages[k]["start"], stages[k]["end"]
            m = (acc > lo) & (acc <= hi)
            ax.plot(acc[m] - lo, table["eta_r"][m], lw=0.8, color=f"C{j}", label=f"reversal at {lo:.3g}")
            before = stages[k - 1].get("steady") if k > 0 else None
            if before:
                ax.axhline(before["eta_r"], color=f"C{j}", ls="--", lw=0.8,
                           label=f"steady before: {before['eta_r']:.4g}")
        ax.set_xlabel("strain since the reversal")
        ax.set_ylabel(r"$\eta_r$")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    if ramps:
        ax = axes.pop(0)
        stress = ramps[0]["control"] == "stress"
        x = [abs(s["steady"]["shear_rate"]) if stress else abs(s["value"]) for s in ramps]
        y = [s["steady"]["eta_r"] for s in ramps]
        e = [s["steady"]["eta_r_err"] for s in ramps]
        ax.errorbar(x, y, yerr=np.nan_to_num(e), fmt="o-", capsize=3)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"mean $|\dot\gamma|$ (stress ramp)" if stress else r"$|\dot\gamma|$ (rate ramp)")
        ax.set_ylabel(r"$\eta_r$")
        ax.set_title("ramp flow curve (each level's average)", fontsize=9)
        ax.grid(alpha=0.3, which="both")
    if osc:
        _oscillation_panels(table, stages, osc, axes)
    fig.tight_layout()
    if path:
        _save(fig, path)
    return fig


def _oscillation_panels(table, stages, osc, axes):
    """The last cycle's elastic and viscous Lissajous curves of the oscillation stages osc (normalised), and
    for an amplitude sweep |G'| and G'' against the measured amplitude, into the next axes."""
    from .oscillation import lissajous
    ax_e, ax_v = axes.pop(0), axes.pop(0)
    for j, k in enumerate(osc):
        s = stages[k]
        sub = {c: v[table["stage"] == k] for c, v in table.items()}
        d = lissajous(sub, s["omega"], s["oscillation"]["t0"], s["cycles"] - 1)
        smax = np.max(np.abs(d["sigma_xy"])) or 1.0
        lab = (r"$\gamma_0$" if s["control"] == "rate" else r"$\sigma_0$") + f" = {s['value']:.3g}"
        ax_e.plot(d["strain"] / (np.max(np.abs(d["strain"])) or 1.0), d["sigma_xy"] / smax, lw=0.9,
                  color=f"C{j}", label=lab)
        ax_v.plot(d["shear_rate"] / (np.max(np.abs(d["shear_rate"])) or 1.0), d["sigma_xy"] / smax, lw=0.9,
                  color=f"C{j}", label=lab)
    ax_e.set_xlabel(r"$\gamma/\gamma_{max}$ (elastic Lissajous)")
    ax_v.set_xlabel(r"$\dot\gamma/\dot\gamma_{max}$ (viscous Lissajous)")
    for ax in (ax_e, ax_v):
        ax.set_ylabel(r"$\sigma_{xy}/\sigma_{max}$")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    if len(osc) > 1:
        ax = axes.pop(0)
        o = [stages[k]["oscillation"] for k in osc]
        x = [m["strain_amplitude"] for m in o]
        for key, lab, c in (("G_storage", "G'", "C0"), ("G_loss", "G''", "C3")):
            ax.errorbar(x, [abs(m[key]) for m in o], yerr=[m[f"{key}_err"] or 0.0 for m in o],
                        fmt="o-", color=c, capsize=3, label=lab)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(r"strain amplitude $\gamma_0$ (measured)")
        ax.set_ylabel(r"$|G'|, G''$ ($\mu$/time)")
        ax.set_title("amplitude sweep (|G'| where negative)", fontsize=9)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)


def plot_flow_curve(rows: list, fit: dict | None = None, key="system.phi", ax=None, path=None):
    """eta_r against the swept key on a log scale, with the fitted divergence."""
    plt = _mpl()
    if ax is None:
        fig, ax = plt.subplots(figsize=(6, 4.5))
    else:
        fig = ax.figure
    x = np.array([r[key] for r in rows], float)
    y = np.array([r["eta_r"] for r in rows], float)
    e = np.array([r["eta_r_err"] for r in rows], float)
    ax.errorbar(x, y, yerr=np.nan_to_num(e), fmt="o", capsize=3, label="polylub")
    if fit and fit.get("phi_J") is not None:
        xs = np.linspace(x.min(), min(x.max(), fit["phi_J"] - 1e-3), 200)
        ax.plot(xs, fit["C"] * (1.0 - xs / fit["phi_J"]) ** -2, "-", color="C3",
                label=rf"$C(1-\phi/\phi_J)^{{-2}}$, $\phi_J$ = {fit['phi_J']:.4f} ± {fit['phi_J_err']:.4f}")
    ax.set_yscale("log")
    ax.set_xlabel(key.split(".")[-1])
    ax.set_ylabel(r"$\eta_r$")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    if path:
        _save(fig, path)
    return fig


def plot_sweep(out):
    """Redraws DIR/flow_curve.png from DIR/flow_curve.csv (and the fit in DIR/flow_curve.json)."""
    rows, fit, key = read_flow_curve(out)
    fig = plot_flow_curve(rows, fit, key, path=os.path.join(out, "flow_curve.png"))
    _mpl().close(fig)
