"""Figures of the suspension validation (docs/validation.md), from run_validation.collect()."""

from __future__ import annotations

import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
IMG = os.path.join(HERE, "..", "docs", "img")


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _branch(ax, rows, color, fmt, label, **kw):
    rows = sorted(rows, key=lambda r: r["phi"])
    if rows:
        ax.errorbar([r["phi"] for r in rows], [r["eta_r"] for r in rows], yerr=[r["eta_r_err"] for r in rows],
                    fmt=fmt, color=color, capsize=3, label=label, **kw)


def _fit_line(ax, fit, color, ls, label):
    if fit:
        xs = np.linspace(fit["phi_range"][0] - 0.01, min(fit["phi_J"] - 2e-3, 0.66), 300)
        ax.plot(xs, fit["C"] * (1 - xs / fit["phi_J"]) ** -2, ls, color=color, lw=1,
                label=rf"{label}: $\phi_J$ = {fit['phi_J']:.3f} ± {fit['phi_J_err']:.3f}")


def plot_flow_curves(table, fits, path, extra):
    """eta_r(phi): frictionless (kn = 1e7), frictional (kn = 1e6; kn = 1e5 open for both), fits, Boyer et al. 2011."""
    import literature as lit
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.8, 5.0))
    _branch(ax, [r for r in table if r["friction"] == 0.0], "C0", "o", r"polylub $\mu_s$ = 0, $k_n$ = 1e7")
    _branch(ax, extra.get("frictionless_kn1e5", []), "C0", "o", r"polylub $\mu_s$ = 0, $k_n$ = 1e5", mfc="none",
            alpha=0.6)
    _branch(ax, [r for r in table if r["friction"] == 1.0], "C3", "s", r"polylub $\mu_s$ = 1, $k_n$ = 1e6")
    _branch(ax, extra.get("frictional_kn1e5", []), "C3", "s", r"polylub $\mu_s$ = 1, $k_n$ = 1e5", mfc="none",
            alpha=0.6)
    _fit_line(ax, fits.get("0"), "C0", "-", r"fit $C(1-\phi/\phi_J)^{-2}$, $\mu_s$ = 0, $k_n$ = 1e7")
    _fit_line(ax, fits.get("1"), "C3", "-", r"fit, $\mu_s$ = 1, $k_n$ = 1e6")
    _fit_line(ax, fits.get("0_kn1e5"), "C0", ":", r"fit, $\mu_s$ = 0, $k_n$ = 1e5")
    xs = np.linspace(0.38, 0.578, 300)
    ax.plot(xs, lit.boyer2011_eta_r(xs), "k--", lw=1,
            label=r"experiments: Boyer, Guazzelli & Pouliquen, PRL 107, 188301 (2011), $\mu(J)$ law")
    jf = lit.MARI2014["jamming_fractions"]
    for k, ls, color in (("phi_J_mu0", ":", "C0"), ("phi_J_mu1", ":", "C3")):
        ax.axvline(jf[k]["value"], color=color, ls=ls, lw=0.8, alpha=0.7,
                   label=rf"Mari et al. 2014, $\phi_J$ = {jf[k]['value']:g} as commonly quoted (not read in the paper)")
    allrows = table + extra.get("frictional_kn1e5", []) + extra.get("frictionless_kn1e5", [])
    ax.set_yscale("log")
    ax.set_ylim(3, 3 * max(r["eta_r"] for r in allrows))
    ax.set_xlabel(r"$\phi$")
    ax.set_ylabel(r"$\eta_r$")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.set_title("polylub: bidisperse 1:1.4, N = 500, h_min = 1e-3, rate control", fontsize=9)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def plot_normal_stresses(table, path):
    plt = _plt()
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    for mu, color in ((0.0, "C0"), (1.0, "C3")):
        rows = sorted((r for r in table if r["friction"] == mu), key=lambda r: r["phi"])
        if not rows:
            continue
        x = np.array([r["phi"] for r in rows])
        for ax, q, lab in zip(axes, ("N1", "N2", "pressure"), (r"$N_1/\mu\dot\gamma$", r"$N_2/\mu\dot\gamma$",
                                                               r"$\Pi/\mu\dot\gamma$")):
            y = np.array([r[q] for r in rows])
            e = np.array([r[q + "_err"] for r in rows])
            ax.errorbar(x, y, yerr=e, fmt="o-", color=color, capsize=3, lw=0.8, label=rf"$\mu_s$ = {mu:g}")
            ax.set_xlabel(r"$\phi$")
            ax.set_ylabel(lab)
            ax.grid(alpha=0.3)
    for ax in axes:
        ax.set_yscale("symlog", linthresh=1.0)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def plot_stiffness(extra, path):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.5, 4.6))
    markers = {0.50: "o", 0.56: "s", 0.60: "^", 0.62: "v", 0.64: "D"}
    for name, mu, cmap in (("frictionless", 0.0, "Blues"), ("frictional", 1.0, "Reds")):
        rows = extra.get(f"stiffness_{name}", [])
        phis = sorted({round(x["phi"], 4) for x in rows})
        for k, phi in enumerate(phis):
            r = sorted((x for x in rows if abs(x["phi"] - phi) < 1e-9), key=lambda x: x["kn"])
            color = plt.get_cmap(cmap)(0.45 + 0.55 * k / max(len(phis) - 1, 1))
            ax.errorbar([x["kn"] for x in r], [x["eta_r"] for x in r], yerr=[x["eta_r_err"] for x in r],
                        fmt=markers.get(phi, "o") + "-", color=color, capsize=3,
                        label=rf"$\mu_s$ = {mu:g}, $\phi$ = {phi:.2f}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(r"$k_n$ (units of $\mu a \dot\gamma$)")
    ax.set_ylabel(r"$\eta_r$")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, ncol=2)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def plot_thickening(rows, path, refs=None, phis=(0.50, 0.54), ref_names=(r"$\mu_s$ = 0", r"$\mu_s$ = 1, $k_n$ = 1e5"),
                    title=None):
    """eta_r and the frictional fraction against stress; refs: {phi: (eta_frictionless, eta_frictional)}.
    Every phi of `phis` with rows is drawn (each in a colour of its own); returns those drawn."""
    plt = _plt()
    fig, (ax, cx, bx) = plt.subplots(1, 3, figsize=(15, 4))
    palette = ("C0", "C3", "C2", "C1", "C4", "C5", "C6", "C8", "C9")  # the first three as the figures had them
    if len(phis) > len(palette):
        raise ValueError(f"plot_thickening: {len(phis)} volume fractions, at most {len(palette)} colours")
    drawn = []
    for phi, color in zip(phis, palette):
        r = [x for x in rows if abs(x["phi"] - phi) < 1e-9]
        if not r:
            continue
        drawn.append(phi)
        s = np.array([x["stress"] for x in r])
        ax.errorbar(s, [x["eta_r"] for x in r], yerr=[x["eta_r_err"] for x in r], fmt="o-", color=color,
                    capsize=3, label=rf"$\phi$ = {phi:.2f}")
        xerr = [x.get("shear_rate_err") or 0.0 for x in r]  # the seed means of N = 500 carry the rate's error
        cx.errorbar([x["shear_rate"] for x in r], s, xerr=xerr if any(xerr) else None, fmt="o-", color=color,
                    capsize=3, label=rf"$\phi$ = {phi:.2f}")
        bx.plot(s, [x["frictional_fraction"] for x in r], "o-", color=color, label=rf"$\phi$ = {phi:.2f}")
        for k, ls in enumerate((":", "--")):
            ref = (refs or {}).get(round(phi, 4))
            if ref and ref[k]:
                name = ref_names[k]
                ax.axhline(ref[k], color=color, ls=ls, lw=0.8, label=rf"rate control, {name}, $\phi$ = {phi:.2f}")
    for a, lab in ((ax, r"$\eta_r$"), (bx, "fraction of contacts that are frictional")):
        a.set_xscale("log")
        a.set_xlabel(r"$\sigma a^2 / F_{CL}$")
        a.set_ylabel(lab)
        a.grid(alpha=0.3, which="both")
    # the reference lines' legend outside the axes: it covered the data
    fig.legend(*ax.get_legend_handles_labels(), fontsize=7, loc="upper left", bbox_to_anchor=(0.04, 0.0), ncol=3)
    bx.legend(fontsize=8)
    ax.set_yscale("log")
    cx.set_xscale("log")
    cx.set_yscale("log")
    lo, hi = cx.get_xlim()
    if hi < 10 * lo:  # under a decade the log axis labels its minor ticks, over each other: four plain ticks
        from matplotlib.ticker import FixedLocator, FormatStrFormatter, NullFormatter
        cx.xaxis.set_major_locator(FixedLocator([float(f"{t:.2g}") for t in np.geomspace(lo, hi, 6)[1:-1]]))
        cx.xaxis.set_major_formatter(FormatStrFormatter("%.2g"))
        cx.xaxis.set_minor_formatter(NullFormatter())
    cx.set_xlabel(r"$\dot\gamma\,\mu a^2 / F_{CL}$ (steady mean)")
    cx.set_ylabel(r"$\sigma a^2 / F_{CL}$ (imposed)")
    cx.set_title("flow curve: a negative slope is discontinuous thickening", fontsize=8)
    cx.grid(alpha=0.3, which="both")
    cx.legend(fontsize=8)
    fig.suptitle(title or r"critical load $F_{CL}$ + repulsion $0.5F_{CL}e^{-h/0.05a}$, $\mu_s$ = 1, stress control",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return drawn


def plot_jamming(table, extra, path):
    """Left: eta_r^(-1/2) against phi (a straight line to zero at phi_J if the exponent is 2), with the fits and
    the jamming fractions of the literature. Right: contacts per sphere that carries contacts against phi."""
    import literature as lit
    plt = _plt()
    jam = extra.get("jamming") or {}
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    for mu, color, key in ((0.0, "C0", "0"), (1.0, "C3", "1")):
        rows = sorted((r for r in table if r["friction"] == mu), key=lambda r: r["phi"])
        x = np.array([r["phi"] for r in rows])
        y = np.array([r["eta_r"] for r in rows])
        e = np.array([r["eta_r_err"] for r in rows])
        ax.errorbar(x, y ** -0.5, yerr=0.5 * e * y ** -1.5, fmt="o" if mu == 0 else "s", color=color, capsize=3,
                    label=rf"polylub $\mu_s$ = {mu:g}")
        f = extra.get("fits", {}).get(key)
        if f:
            xs = np.linspace(f["phi_range"][0] - 0.01, f["phi_J"], 50)
            ax.plot(xs, f["C"] ** -0.5 * (1 - xs / f["phi_J"]), "-", color=color, lw=0.8,
                    label=rf"fit, exponent 2: $\phi_J$ = {f['phi_J']:.3f}")
    fb = jam.get("free_beta")
    if fb:
        xs = np.linspace(fb["phi_range"][0] - 0.01, fb["phi_J"] - 1e-4, 80)
        ax.plot(xs, (fb["C"] * (1 - xs / fb["phi_J"]) ** -fb["beta"]) ** -0.5, "--", color="C0", lw=0.8,
                label=rf"fit, free exponent {fb['beta']:.2f}: $\phi_J$ = {fb['phi_J']:.3f}")
    jf = lit.MARI2014["jamming_fractions"]
    for k, ls in (("phi_J_mu0", ":"), ("phi_J_mu1", "-.")):
        ax.axvline(jf[k]["value"], color="0.4", ls=ls, lw=0.9,
                   label=rf"Mari et al. 2014 $\phi_J$ = {jf[k]['value']:g} as commonly quoted (not read in the paper)")
    ax.axvline(lit.BOYER2011["constants"]["phi_m"]["value"], color="k", ls="--", lw=0.8,
               label=r"Boyer et al. 2011 $\phi_m$ = 0.585 (experiments)")
    ax.set_xlabel(r"$\phi$")
    ax.set_ylabel(r"$\eta_r^{-1/2}$")
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6.2, loc="upper right")
    for rows, color, lab in ((jam.get("z_frictionless", []), "C0", r"$\mu_s$ = 0, $k_n$ = 1e7"),
                             (jam.get("z_frictional", []), "C3", r"$\mu_s$ = 1, $k_n$ = 1e6")):
        bx.plot([r["phi"] for r in rows], [r["z"] for r in rows], "o-", color=color, lw=0.8, label=lab)
    iso = jam.get("isostatic")
    if iso:
        xs = np.array([iso["points"][0], iso["phi_iso"]])
        bx.plot(xs, iso["z_iso"] + iso["slope"] * (xs - iso["phi_iso"]), ":", color="C0", lw=0.9,
                label=rf"linear extrapolation: Z = 6 at $\phi$ = {iso['phi_iso']:.3f}")
    bx.axhline(6, color="0.4", lw=0.8, ls="--", label="isostatic, frictionless (6)")
    bx.axhline(4, color="0.4", lw=0.8, ls="-.", label=r"isostatic, $\mu	o\infty$ (4)")
    bx.set_xlabel(r"$\phi$")
    bx.set_ylabel("contacts per sphere in contact")
    bx.grid(alpha=0.3)
    bx.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)


def plot_all(table, extra):
    os.makedirs(IMG, exist_ok=True)
    fits = extra.get("fits", {})
    if table:
        plot_flow_curves(table, fits, os.path.join(IMG, "validation_flow_curves.png"), extra)
        plot_normal_stresses(table, os.path.join(IMG, "validation_normal_stresses.png"))
        if extra.get("jamming"):
            plot_jamming(table, extra, os.path.join(IMG, "validation_jamming.png"))
    if extra.get("thickening"):
        refs = {}
        for phi in (0.50, 0.54):
            f0 = [r["eta_r"] for r in extra.get("frictionless_kn1e5", []) if abs(r["phi"] - phi) < 1e-9]
            f1 = [r["eta_r"] for r in extra.get("frictional_kn1e5", []) if abs(r["phi"] - phi) < 1e-9]
            refs[round(phi, 4)] = (f0[0] if f0 else None, f1[0] if f1 else None)
        plot_thickening(extra["thickening"], os.path.join(IMG, "validation_thickening.png"), refs)
    if any(extra.get(f"stiffness_{n}") for n in ("frictionless", "frictional")):
        plot_stiffness(extra, os.path.join(IMG, "validation_stiffness.png"))
