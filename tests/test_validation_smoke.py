"""Smoke version of the suspension validation (issue 6): N = 200, phi = 0.45 and 0.52, both frictions.

Loose physical bounds only (the full study is ``make validate``): the
viscosity rises with phi, friction does not lower it, the values lie within a
factor 3 of the Boyer-Guazzelli-Pouliquen (2011) law (frictional branch) and
above the dilute Einstein value, and the normal stress differences are
negative, the particle pressure positive (dense non-Brownian suspensions).
"""

import json
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(__file__)
VAL = os.path.join(HERE, "..", "validation")
sys.path.insert(0, VAL)

import literature  # noqa: E402


@pytest.fixture(scope="module")
def smoke(tmp_path_factory):
    out = tmp_path_factory.mktemp("smoke")
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run([sys.executable, os.path.join(VAL, "run_validation.py"), "smoke", "--out", str(out)],
                       capture_output=True, text=True, env=env, timeout=1200)
    assert p.returncode == 0, p.stdout + p.stderr
    res = {}
    for name, mu in (("frictionless", 0.0), ("frictional", 1.0)):
        for phi in (0.45, 0.52):
            with open(out / name / f"phi={phi:g}" / "summary.json") as f:
                res[mu, phi] = json.load(f)["steady"]
    return res


def test_viscosity_bounds(smoke):
    for mu in (0.0, 1.0):
        lo, hi = smoke[mu, 0.45]["eta_r"], smoke[mu, 0.52]["eta_r"]
        assert 1 + 2.5 * 0.45 < lo < hi, (mu, lo, hi)
    assert smoke[1.0, 0.52]["eta_r"] > 0.8 * smoke[0.0, 0.52]["eta_r"]
    for phi in (0.45, 0.52):
        ref = float(literature.boyer2011_eta_r(phi))
        assert ref / 3 < smoke[1.0, phi]["eta_r"] < 3 * ref, (phi, smoke[1.0, phi]["eta_r"], ref)


def test_normal_stresses_and_pressure(smoke):
    for key, s in smoke.items():
        assert s["pressure"] > 0, key
        assert s["N2"] < 0, key
        assert s["contact_number"] > 0, key


def test_stiffness_trajectories_smoke():
    """validation/stiffness_trajectories.py: the stiff runs follow the stiffest over a short strain."""
    import stiffness_trajectories as st

    rows = st.run(40, 0.5, 0.03, 1.0, 0, points=6)  # each against kn = 1e9, the last case
    assert [r["stiffness"] for r in rows] == [c[0] for c in st.CASES]
    by = {r["stiffness"]: r["median_dev"] for r in rows}
    # the stiff springs follow the stiffest (here 2e-4 and 2e-3 of eta_r), and the default target more
    # closely than the former one (2e-3 against 1e-2): the rigid limit's convergence, in miniature
    assert by["kn = 1e8"] < 0.005 and by["kn = 1e7"] < 0.005
    assert by["overlap 2e-4 (the default)"] < 0.006
    assert by["overlap 2e-4 (the default)"] < by["overlap 1e-3 (the former default)"]
    assert all(r["mean_eta_r"] > 1.0 for r in rows)
    # the step: the default and the halved one follow the quartered one (here 4e-4 and 2e-4), the halved
    # one more closely
    steps = st.run(40, 0.5, 0.02, 1.0, 0, points=4, cases=st.STEPS)
    assert [r["stiffness"] for r in steps] == [c[0] for c in st.STEPS]
    d1, d05 = steps[0]["median_dev"], steps[1]["median_dev"]
    assert d1 < 0.003 and d05 < 0.003 and d05 <= d1


def test_rigid_branches_collector(tmp_path, monkeypatch):
    """validation/rigid_branches.py: seed means and standard errors, bounds left out of the fits, and the fit
    recovers phi_J from runs that follow eta_r = C (1 - phi/phi_J)^-2 exactly."""
    import rigid_branches as rb
    monkeypatch.setattr(rb, "BRANCHES", {1.0: (0.48, 0.50, 0.52, 0.54, 0.56)})
    monkeypatch.setattr(rb, "BOUNDS", {(1.0, 0.56)})
    monkeypatch.setattr(rb, "FIT_FROM", {1.0: 0.48})
    phi_j, c = 0.578, 1.3
    for phi in (0.48, 0.50, 0.52, 0.54, 0.56):
        eta = c * (1 - phi / phi_j) ** -2
        for seed, f in ((0, 0.97), (1, 1.03)):  # two seeds 3 % either side: mean eta, standard error 3 % eta
            run = dict(eta=f * eta, eta_err=0.01 * eta, N1=-1.0 * f, N2=-2.0, Pi=3.0, sliding=0.1, ov_max=1e-4,
                       kn_end=1e7, steps_per_strain=5000.0, wall=30.0)
            (tmp_path / rb.name(1.0, phi, seed)).write_text(json.dumps(run))
    rows = rb.table(str(tmp_path))
    assert [r["phi"] for r in rows] == [0.48, 0.50, 0.52, 0.54, 0.56]
    for r in rows:
        eta = c * (1 - r["phi"] / phi_j) ** -2
        assert r["eta_r"] == pytest.approx(eta, rel=1e-12)
        assert r["eta_r_err"] == pytest.approx(0.03 * eta, rel=1e-9)  # std (ddof 1) 0.06/sqrt(2), over sqrt(2)
        assert r["seeds"] == 2
    assert [r["bound"] for r in rows] == [False] * 4 + [True]
    fit = rb.fits(rows)["1"]
    assert fit["phi_J"] == pytest.approx(phi_j, abs=2e-4)
    assert fit["phi_range"] == [0.48, 0.54]  # the bound is not fitted


def test_rigid_branches_refit(tmp_path, monkeypatch):
    """validation/rigid_branches.py refit: the committed table's bound flags follow BOUNDS and the fit is redone
    from its rows: a point taken out of BOUNDS enters the fit, which recovers phi_J from values that follow
    eta_r = C (1 - phi/phi_J)^-2 exactly; the other columns are kept."""
    import rigid_branches as rb
    phi_j, c = 0.645, 1.1
    rows = []
    for phi in (0.58, 0.60, 0.62, 0.63):
        eta = c * (1 - phi / phi_j) ** -2
        rows.append({col: 0.0 for col in rb.COLUMNS} | dict(friction=0.0, phi=phi, eta_r=eta, eta_r_err=0.02 * eta,
                                                            N2=-0.1 * eta, seeds=2, bound=True))
    path = tmp_path / "table.csv"
    with open(path, "w", encoding="utf-8") as f:
        w = rb.csv.writer(f, lineterminator="\n")
        w.writerow(rb.COLUMNS)
        for r in rows:
            w.writerow([f"{r[k]:.6g}" if isinstance(r[k], float) else r[k] for k in rb.COLUMNS])
    monkeypatch.setattr(rb, "BRANCHES", {0.0: (0.58, 0.60, 0.62, 0.63)})
    monkeypatch.setattr(rb, "BOUNDS", {(0.0, 0.63)})
    monkeypatch.setattr(rb, "FIT_FROM", {0.0: 0.58})
    out, fit = rb.cmd_refit(str(path), str(tmp_path / "fits.json"), None)
    assert [r["bound"] for r in out] == [False, False, False, True]
    again = rb.read_csv(str(path))
    assert [r["bound"] for r in again] == [False, False, False, True]
    assert again[1]["N2"] == pytest.approx(rows[1]["N2"], rel=1e-5)
    assert fit["0"]["phi_range"] == [0.58, 0.62]
    assert fit["0"]["phi_J"] == pytest.approx(phi_j, abs=5e-4)
    assert json.loads((tmp_path / "fits.json").read_text())["0"]["phi_J"] == pytest.approx(fit["0"]["phi_J"])


def test_tolerance_budget_smoke():
    """validation/tolerance_budget.py: the error of a solve falls with its tolerance, and the default's is
    within the budget (the figures at N = 200 and 500: docs/engine.md §5)."""
    import tolerance_budget as tb
    from polylub.simulation import DEFAULT_TOL

    rows, eta = tb.measure("phi052", n=40, warm=0.05, configurations=2, spacing=0.01, tols=(DEFAULT_TOL, 1e-2))
    assert eta > 1.0 and [r["tol"] for r in rows] == [DEFAULT_TOL, 1e-2]
    tight, loose = rows
    assert max(tight["max"]) < tb.BUDGET
    assert max(loose["max"]) > max(tight["max"])
    assert tb.main(["--n", "1"]) == 2


def test_rigid_branches_series(tmp_path, capsys):
    """validation/rigid_branches.py series: one row per stiffness (fixed kn ascending, the default last), seed
    means and standard errors, and the eta_r change paired by seed against the next softer kn (for the default,
    the stiffest kn), on runs with known values; other points and other changed parameters are not mixed in."""
    import rigid_branches as rb

    def run(eta, kn_end, n2=-5.0):
        return dict(eta=eta, eta_err=1.0, N1=0.5, N2=n2, Pi=10.0, sliding=0.1, ov_max=2e-4, kn_end=kn_end,
                    steps_per_strain=4000.0, wall=9.0)
    vals = {1e8: (100.0, 110.0, 90.0), 1e9: (105.0, 121.0), None: (100.0, 99.0, 108.0)}  # seeds 0, 1, (2)
    for kn, etas in vals.items():
        for seed, eta in enumerate(etas):
            extra = {"kn": kn} if kn else None
            (tmp_path / rb.name(0.0, 0.62, seed, extra)).write_text(json.dumps(run(eta, kn or 1.2e8)))
    (tmp_path / rb.name(0.0, 0.60, 0, {"kn": 1e9})).write_text(json.dumps(run(7.0, 1e9)))  # another point
    (tmp_path / rb.name(0.0, 0.62, 0, {"tol": 1e-7})).write_text(json.dumps(run(7.0, 1e8)))  # another parameter
    rows = rb.stiffness_series(0.0, 0.62, str(tmp_path))
    assert [r["kn"] for r in rows] == [1e8, 1e9, None]
    assert rows[0]["seeds"] == [0, 1, 2] and rows[0]["eta_r"] == pytest.approx(100.0)
    assert rows[0]["eta_r_err"] == pytest.approx(10.0 / 3 ** 0.5)  # std (ddof 1) 10 over sqrt(3)
    assert rows[0]["paired_seeds"] == [] and rows[0]["against"] is None
    assert rows[1]["against"] == 1e8 and rows[1]["paired_seeds"] == [0, 1]
    assert rows[1]["change"] == pytest.approx(0.075)  # (+5 %, +10 %) paired by seed
    assert rows[1]["change_err"] == pytest.approx(0.025)
    assert rows[2]["against"] == 1e9 and rows[2]["paired_seeds"] == [0, 1]  # the default against the stiffest kn
    assert rows[2]["change"] == pytest.approx(0.5 * (100 / 105 + 99 / 121) - 1.0)
    assert rows[2]["kn_end"] == pytest.approx(1.2e8)
    rb.print_series(0.0, 0.62, rows)
    out = capsys.readouterr().out
    assert "| kn = 1e8 | 3 | 100, 110, 90 | 100 ± 5.8 |" in out
    assert "+7.5 ± 2.5 % from kn = 1e8 (2 seeds)" in out
    assert rb.main(["series", "0", "0.5", "--runs", str(tmp_path)]) == 2  # no runs of that point


def test_rigid_branches_collect_refuses_a_partial_campaign(tmp_path, monkeypatch, capsys):
    """validation/rigid_branches.py collect: with a default run of the campaign missing it exits 2 naming it and
    leaves the committed table alone; with every run present it writes the table and the fits."""
    import rigid_branches as rb
    monkeypatch.setattr(rb, "BRANCHES", {1.0: (0.50, 0.52, 0.54)})
    monkeypatch.setattr(rb, "BOUNDS", set())
    monkeypatch.setattr(rb, "FIT_FROM", {1.0: 0.50})
    csv_path, fits_path = tmp_path / "table.csv", tmp_path / "fits.json"
    csv_path.write_text("the committed table\n")
    monkeypatch.setattr(rb, "CSV", str(csv_path))
    monkeypatch.setattr(rb, "FITS", str(fits_path))
    monkeypatch.setattr(rb, "PLOT", None)
    runs = tmp_path / "runs"
    runs.mkdir()
    run = dict(eta=50.0, eta_err=1.0, N1=-1.0, N2=-2.0, Pi=3.0, sliding=0.1, ov_max=1e-4, kn_end=1e7,
               steps_per_strain=5000.0, wall=30.0)
    for phi, seed in ((0.50, 0), (0.50, 1), (0.52, 0), (0.54, 0), (0.54, 1)):
        (runs / rb.name(1.0, phi, seed)).write_text(json.dumps(dict(run, eta=run["eta"] * (1 + 20 * (phi - 0.5)))))
    (runs / rb.name(1.0, 0.52, 1, {"kn": 1e8})).write_text(json.dumps(run))  # a check is not the default run
    assert rb.main(["collect", "--runs", str(runs)]) == 2
    err = capsys.readouterr().err
    assert "1 runs of the campaign are missing" in err and rb.name(1.0, 0.52, 1) in err
    assert csv_path.read_text() == "the committed table\n" and not fits_path.exists()
    (runs / rb.name(1.0, 0.52, 1)).write_text(json.dumps(dict(run, eta=60.0)))
    assert rb.main(["collect", "--runs", str(runs)]) == 0
    rows = rb.read_csv(str(csv_path))
    assert [r["phi"] for r in rows] == [0.50, 0.52, 0.54] and rows[1]["eta_r"] == pytest.approx(0.5 * (70.0 + 60.0))
    assert json.loads(fits_path.read_text())["1"]["phi_range"] == [0.50, 0.54]


def test_rigid_branches_trace():
    """validation/rigid_branches.py trace: per 0.1 strain bin the median kn and eta_r averaged over the steps'
    durations, and the kn percentiles over the averaging window (strain > 1), on records of known values: steps
    of 0.025 strain ending off the bins' edges, kn 10^k in bin k, eta_r alternating 4 + k and 6 + k over steps
    of durations 1 and 3, so that a plain mean (5 + k) differs from the time average (5.5 + k)."""
    import numpy as np
    import rigid_branches as rb

    n = 60  # 1.5 strain
    strain = 0.025 * np.arange(1, n + 1) - 0.0125
    k = np.arange(n) // 4
    dt = np.tile([1.0, 3.0], n // 2)
    eta = np.where(np.arange(n) % 2 == 0, 4.0 + k, 6.0 + k)
    t = rb.trace(np.r_[0.0, strain], np.r_[0.0, dt], np.r_[1.0, 10.0 ** k], np.r_[0.0, eta])  # the start record
    assert len(t["trace"]) == 15
    for j, (end, kn, e) in enumerate(t["trace"]):
        assert end == pytest.approx(0.1 * (j + 1))
        assert kn == pytest.approx(10.0 ** j)
        assert e == pytest.approx(5.5 + j)
    assert t["kn_q"][0] == pytest.approx(1e10) and t["kn_q"][-1] == pytest.approx(1e14)  # bins 10-14
    assert t["kn_q"][2] == pytest.approx(1e12)


def test_rigid_branches_check_passes_its_options(monkeypatch, capsys):
    """validation/rigid_branches.py check: each given option reaches the run as its Simulation keyword (and names
    the run's file), the others are left at the defaults."""
    import rigid_branches as rb
    got = []
    monkeypatch.setattr(rb, "run_point", lambda args: (got.append(args), (rb.name(*args), 1.0))[1])
    assert rb.main(["check", "0.5", "0.56", "2", "--overlap-relax", "0.03", "--overlap-memory", "0.006"]) == 0
    assert got == [(0.5, 0.56, 2, {"overlap_relax": 0.03, "overlap_memory": 0.006})]
    assert "overlap_memory0.006_overlap_relax0.03_mu0.5_phi0.56_s2.json" in capsys.readouterr().out
    assert rb.main(["check", "1", "0.52", "0", "--kn", "1e8", "--max-displacement", "0.5"]) == 0
    assert got[1] == (1.0, 0.52, 0, {"kn": 1e8, "max_displacement": 0.5})
