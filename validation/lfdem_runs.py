"""LF_DEM's benchmark in polylub (docs/validation.md §2.12, issue 15): the preset's steady runs and the walk
from the preset to polylub's defaults, one model change per step.

    python validation/lfdem_runs.py run [--jobs 2] [--only mu0,form]   # resumable: done runs are skipped
    python validation/lfdem_runs.py collect            # validation/lfdem.json and the table of §2.12

Configuration ``../shared/bench/lfdem/D3N500VF0.55Bidi1.4_0.5Cubic_1.dat`` (N = 500, phi = 0.55, 1:1.4),
5 strains at shear rate 1.  ``mu0`` is LF_DEM's own parameter file ``p_mu0.txt`` (frictionless), ``mu1`` the
same with friction_model = 1, mu_static = 1 (validation/configs/lfdem_p_mu1.txt); both are the config of
``polylub run PARAMS CONF`` (lfdem.py); mu1 is then continued to 8 strains (5 are not steady there), its first
5 kept as a copy.  The walk starts from mu0 and changes, cumulatively:
``full`` (lfdem -> full at order log: the ln terms of X_A, X_G, X_M, Y_H in the rotational stresslet, traceless
stresslets; at strain 0 each of the three on its own, with the reference, tests/reference/ref_lfdem.py),
``form`` (full -> simplified, polylub's default: the lab-frame pair operator, G·ΔU in place of the M terms),
``contacts`` (lubrication frozen across contacts, polylub's springs on kn delta and no dashpot),
``floor`` (the regularisation max(xi, delta) instead of xi + delta), ``einstein`` (the one-body stresslet),
and ``defaults`` (everything polylub's: implicit contacts at the overlap target, Euler, its step).
"""

from __future__ import annotations

import copy
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from protocol_runs import launch, run_all  # noqa: E402

SHARED = os.path.join(os.path.dirname(os.path.dirname(HERE)), "shared", "bench", "lfdem")
CONF = os.path.join(SHARED, "D3N500VF0.55Bidi1.4_0.5Cubic_1.dat")
PARAMS = {"mu0": os.path.join(SHARED, "p_mu0.txt"), "mu1": os.path.join(HERE, "configs", "lfdem_p_mu1.txt")}
RUNS = os.path.join(HERE, "runs", "lfdem")
OUT = os.path.join(HERE, "lfdem.json")
#: runs kept at an earlier length: name -> (directory, the run they are a part of).  mu1 at 5 strains was not
#: steady (6.5 independent samples) and was continued to 8: `polylub resume mu1 --strain 8` after copying it.
EXTRA = {"mu1 (its first 5 strains)": ("mu1_5strain_backup", "mu1")}

#: the walk: (name, section.key changes), cumulative, from mu0
WALK = [
    ("full", {"lubrication.form": "full"}),
    ("form", {"lubrication.form": "simplified"}),
    ("contacts", {"lubrication.in_contact": "frozen", "contact.mean_radius_springs": False,
                  "contact.lubrication_dashpot": False, "contact.dashpot": 0.0, "contact.tangential_dashpot": 0.0}),
    ("floor", {"lubrication.regularization": "floor"}),
    ("einstein", {"lubrication.einstein": True}),
]


def raw_configs() -> dict:
    """name -> TOML dict of every run."""
    from polylub.lfdem import lfdem_config
    out = {k: lfdem_config(p, CONF) for k, p in PARAMS.items()}
    cur = copy.deepcopy(out["mu0"])
    for name, changes in WALK:
        for k, v in changes.items():
            s, key = k.split(".")
            cur.setdefault(s, {})[key] = v
        out[name] = copy.deepcopy(cur)
    out["defaults"] = {"system": dict(out["mu0"]["system"]), "contact": {"friction": 0.0},
                       "run": {"strain": 5.0}, "output": {"rheology_every": 0.02}}
    for c in out.values():
        c.setdefault("run", {})["threads"] = 1
        c.setdefault("output", {})["plots"] = False
    return out


def _text(raw) -> str:
    from polylub.config import dump_toml, resolve
    return dump_toml(resolve(raw), comments=False)


def _one(item):
    name, raw = item
    return launch(os.path.join(RUNS, name), _text(raw))


def run(jobs: int, only=None) -> int:
    todo = [(k, v) for k, v in raw_configs().items() if not only or k in only]
    rc = run_all(_one, todo, jobs)
    mu1, copy = os.path.join(RUNS, "mu1"), os.path.join(RUNS, EXTRA["mu1 (its first 5 strains)"][0])
    if rc == 0 and (not only or "mu1" in only) and not os.path.exists(copy):  # keep the 5 strains, go on to 8
        import shutil
        import subprocess
        shutil.copytree(mu1, copy)
        rc = subprocess.call([sys.executable, "-m", "polylub", "resume", mu1, "--strain", "8", "--quiet"],
                             env=dict(os.environ, OMP_NUM_THREADS="1"))
    return rc


def strain_zero(raw) -> dict:
    """The stress of the configuration as read (strain 0), with the run's model."""
    from polylub import Simulation
    from polylub.config import resolve, simulation_kwargs
    from polylub.runner import build_suspension
    cfg = resolve(raw)
    susp, strain0 = build_suspension(cfg)
    kw = simulation_kwargs(cfg)
    kw.update(tol=1e-10, threads=0)
    st = Simulation(susp, **kw, strain=strain0).compute_stress()
    return dict(eta_r=st.eta_r, N1=st.N1, N2=st.N2, pressure=st.pressure)


def reference_steps() -> dict:
    """The strain-0 stress of LF_DEM's model with physics.md §7's corrections one at a time (the reference)."""
    sys.path.insert(0, os.path.join(os.path.dirname(HERE), "tests", "reference"))
    import ref_lfdem
    x, a, box = ref_lfdem.read_config(CONF)
    out = {}
    for name, tb in (("ref", ()), ("ref+ln", ("ln",)), ("ref+ln+yh", ("ln", "yh")),
                     ("ref+ln+yh+traceless", ("ln", "yh", "traceless"))):
        r = ref_lfdem.lfdem_stress(x, a, box, dict(lub_max_gap=0.5, lub_reduce_parameter=1e-3, kn=1e4,
                                                   contact_relaxation_time=1e-3, textbook=tb))
        out[name] = {"strain_zero": dict(eta_r=r["eta"], N1=r["N1"], N2=r["N2"], pressure=r["pressure"])}
    return out


def fixed_window(d, skip=1.0) -> dict:
    """The averages over strain [skip, end] of run d, the same window for every run (no transient detection)."""
    from polylub.checkpoint import load_checkpoint
    from polylub.rheology import Rheology
    from polylub.table import history_from_table, read_table
    meta = load_checkpoint(os.path.join(d, "checkpoint", "state.npz"))[1]
    h = history_from_table(read_table(os.path.join(d, "rheology.csv")), meta["n"])
    r = Rheology.from_history(h, skip, "rate", detect=False)
    return {k: float(getattr(r, k)) for k in ("eta_r", "eta_r_err", "N1", "N1_err", "N2", "N2_err", "pressure",
                                               "pressure_err")}


def blocks(d, skip=1.0, length=1.0) -> dict:
    """Block averages of run d: the span-weighted means of its rows over consecutive blocks of `length` strain
    from `skip`, and the mean of the blocks ± their standard error."""
    import numpy as np
    from polylub.table import read_table
    t = read_table(os.path.join(d, "rheology.csv"))
    g, span = t["strain"], t["span"]
    edges = np.arange(skip, g[-1] + 1e-9, length)
    masks = [(g > a + 1e-12) & (g <= b + 1e-12) & (span > 0) for a, b in zip(edges[:-1], edges[1:])]
    out = {"blocks": len(masks)}
    for k in ("eta_r", "N1", "N2", "pressure"):
        m = np.array([np.sum(t[k][sel] * span[sel]) / np.sum(span[sel]) for sel in masks])
        out[k], out[k + "_err"] = float(m.mean()), float(m.std(ddof=1) / np.sqrt(m.size))
    return out


def collect() -> int:
    rows = reference_steps()
    for name, raw in raw_configs().items():
        row = {"strain_zero": strain_zero(raw)}
        p = os.path.join(RUNS, name, "summary.json")
        if os.path.exists(p):
            from polylub.runner import summarize
            with open(p, encoding="utf-8") as f:
                s = json.load(f)
            st = summarize(os.path.join(RUNS, name))["steady"] or {}  # recomputed: the sphere count of the file
            row["window_1_5"] = fixed_window(os.path.join(RUNS, name))
            row["blocks"] = blocks(os.path.join(RUNS, name))
            s["wall_s"] = (s.get("timing") or {}).get("wall_s")
            row["steady"] = {k: st.get(k) for k in ("eta_r", "eta_r_err", "N1", "N1_err", "N2", "N2_err",
                                                    "pressure", "pressure_err", "stationary", "steady_from",
                                                    "contact_number", "eta_r_parts")}
            row["wall_s"], row["steps"] = s.get("wall_s"), s.get("steps")
        rows[name] = row
    for name, (d, like) in EXTRA.items():  # a run kept at an earlier length (a copy before a resume)
        if os.path.exists(os.path.join(RUNS, d, "summary.json")):
            from polylub.runner import summarize
            st = summarize(os.path.join(RUNS, d))["steady"] or {}
            rows[name] = {"strain_zero": rows[like]["strain_zero"], "window_1_5": fixed_window(os.path.join(RUNS, d)),
                          "blocks": blocks(os.path.join(RUNS, d)),
                          "steady": {k: st.get(k) for k in rows[like].get("steady", st)}}
    with open(OUT, "w", encoding="utf-8") as f:
        json.dump(rows, f, indent=1)
    print("| run | eta_r(0) | N1(0) | N2(0) | Pi(0) | steady from | eta_r | N1 | N2 | Pi | eta_r, strain 1-5 |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, r in rows.items():
        z, s, w = r["strain_zero"], r.get("steady"), r.get("window_1_5")
        steady = (f"{s['steady_from']:.2f} | " + " | ".join(f"{s[k]:.4g} ± {s[k + '_err']:.2g}"
                                                          for k in ("eta_r", "N1", "N2", "pressure"))
                  if s and s["eta_r"] is not None else "– | – | – | – | –")
        fixed = f"{w['eta_r']:.4g} ± {w['eta_r_err']:.2g}" if w else "–"
        print(f"| {name} | {z['eta_r']:.6g} | {z['N1']:.6g} | {z['N2']:.6g} | {z['pressure']:.3g} | {steady} | "
              f"{fixed} |")
    return 0


if __name__ == "__main__":
    import argparse
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=("run", "collect"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", help="comma-separated run names (default: all)")
    a = ap.parse_args()
    sys.exit(run(a.jobs, a.only.split(",") if a.only else None) if a.what == "run" else collect())
