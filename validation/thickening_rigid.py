"""Shear thickening in the rigid limit (docs/validation.md §2.7; issue 11, item 4).

The sweep is `run_validation.py thickening_rigid --phi 0.50 0.54 0.56` (validation/configs/thickening_rigid.toml:
the default contacts, implicit springs with kn following the overlap target, critical-load friction mu_s = 1 and
the repulsion 0.5 F_CL exp(-h/0.05 a), stress control, N = 200, one seed, 5 strain units).  This collects it:

    .venv/bin/python validation/thickening_rigid.py

writes validation/thickening_rigid.json and docs/img/validation_thickening_rigid.png (beside each phi, the
rate-controlled rigid-limit branches: frictionless, validation/flow_curves.csv at kn = 1e7, and mu_s = 1,
validation/flow_curves_rigid.csv) and prints the table.  N = 200 and one seed: every value is a bound.
"""

from __future__ import annotations

import csv
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from plot_validation import IMG, plot_thickening  # noqa: E402
from run_validation import RUNS, load_points  # noqa: E402

PHIS = (0.50, 0.54, 0.56)


def rows():
    out = []
    for phi in PHIS:
        d = os.path.join(RUNS, f"thickening_rigid_phi{phi:g}")
        if not os.path.exists(os.path.join(d, "sweep.json")):
            continue
        for p, s in load_points(d):
            st, c = s["steady"], s.get("contacts", {})
            out.append(dict(phi=phi, stress=p["flow.stress"], eta_r=st["eta_r"], eta_r_err=st["eta_r_err"],
                            N1=st["N1"], N2=st["N2"], pressure=st["pressure"],
                            frictional_fraction=st["frictional_fraction"], shear_rate=st["shear_rate"],
                            shear_rate_err=st.get("shear_rate_err"), contact_number=st["contact_number"],
                            steady=bool(st.get("stationary")), strain=s["strain"], steps=s["steps"],
                            kn_mean=c.get("kn_mean"), overlap_max=c.get("overlap_max"),
                            wall_s=s["timing"]["wall_s"]))
    return sorted(out, key=lambda r: (r["phi"], r["stress"]))


def refs():
    """{phi: (frictionless eta_r, mu_s = 1 eta_r)} of the rate-controlled branches."""
    out = {}
    def read(name):
        with open(os.path.join(HERE, name)) as f:
            return list(csv.DictReader(f))
    f0 = read("flow_curves.csv")
    f1 = read("flow_curves_rigid.csv")
    for phi in PHIS:
        a = [float(r["eta_r"]) for r in f0 if float(r["friction"]) == 0.0 and abs(float(r["phi"]) - phi) < 1e-9]
        b = [float(r["eta_r"]) for r in f1 if float(r["friction"]) == 1.0 and abs(float(r["phi"]) - phi) < 1e-9]
        out[round(phi, 4)] = (a[0] if a else None, b[0] if b else None)
    return out


def main():
    r = rows()
    if not r:
        print("no runs under", RUNS, file=sys.stderr)
        return 1
    with open(os.path.join(HERE, "thickening_rigid.json"), "w") as f:
        json.dump(r, f, indent=1)
    plot_thickening(r, os.path.join(IMG, "validation_thickening_rigid.png"), refs(), phis=PHIS,
                    ref_names=(r"$\mu_s$ = 0", r"$\mu_s$ = 1 (rigid limit)"),
                    title=r"rigid limit (overlap target): critical load $F_{CL}$ + repulsion $0.5F_{CL}e^{-h/0.05a}$, "
                          r"$\mu_s$ = 1, stress control, N = 200")
    print("| φ | σa²/F_CL | η_r | γ̇μa²/F_CL | frictional fraction | N2 | Π | kn (F_CL/a) | largest overlap / a | steady |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for x in r:
        print(f"| {x['phi']:.2f} | {x['stress']:g} | {x['eta_r']:.3g} ± {x['eta_r_err']:.2g} | {x['shear_rate']:.3g} | "
              f"{x['frictional_fraction']:.2f} | {x['N2']:.3g} | {x['pressure']:.3g} | {x['kn_mean']:.2g} | "
              f"{x['overlap_max']:.1e} | {'yes' if x['steady'] else 'no'} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
