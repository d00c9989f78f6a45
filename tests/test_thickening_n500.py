"""validation/thickening_n500.py: the N = 500 shear-thickening points collected seed by seed and seed-averaged
(docs/validation.md §2.7).  Synthetic summaries with hand-computed means, errors and rate changes."""

import json
import math
import os
import sys

import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "validation"))

import thickening_n500 as t5  # noqa: E402


def _summary(phi, stress, seed, eta, eta_err, rate, rate_err, strain=3.0, n=500, control="stress", cl=1.0,
             overlap=None):
    steady = dict(stationary=True, steady_from=1.0, frictional_fraction=0.5, contact_number=1.5)
    for q, v, e in (("eta_r", eta, eta_err), ("shear_rate", rate, rate_err), ("N1", 0.1, 1.0),
                    ("N2", -eta / 3, 1.0), ("pressure", eta, 2.0)):
        steady[q], steady[q + "_err"] = v, e
    return dict(completed=True, strain=strain, steps=int(1000 * strain), timing=dict(wall_s=600.0),
                config=dict(system=dict(n=n, phi=phi, seed=seed), flow=dict(control=control, stress=stress),
                            contact=dict(critical_load=cl, overlap=overlap)),
                steady=steady, contacts=dict(kn_mean=4e4, overlap_max=3e-4))


def _write(root, sub, s):
    d = root / sub
    d.mkdir(parents=True)
    (d / "summary.json").write_text(json.dumps(s))


@pytest.fixture
def runs(tmp_path):
    _write(tmp_path, "thickening_rigid_n500_phi056_seed1/s0.1", _summary(0.56, 0.1, 1, 80.0, 4.0, 0.00120, 6e-5))
    _write(tmp_path, "thickening_rigid_n500_phi056_seed2/s0.1", _summary(0.56, 0.1, 2, 78.0, 2.0, 0.00130, 3e-5))
    _write(tmp_path, "thickening_rigid_n500_phi056_seed1/s0.3", _summary(0.56, 0.3, 1, 250.0, 10.0, 0.00110, 5e-5))
    # the same point twice: the longer run (an extension) wins
    _write(tmp_path, "thickening_rigid_n500/s0.3", _summary(0.56, 0.3, 1, 999.0, 1.0, 0.00999, 1e-5, strain=2.0))
    # a run the detector does not call steady: listed, not averaged
    ns = _summary(0.56, 0.1, 7, 500.0, 1.0, 0.01, 1e-5)
    ns["steady"]["stationary"] = False
    _write(tmp_path, "thickening_rigid_n500_phi056_seed7/s0.1", ns)
    # not N = 500 thickening points: ignored
    _write(tmp_path, "thickening_rigid_n500_x/a", _summary(0.56, 0.3, 3, 1.0, 1.0, 1.0, 1.0, n=200))
    _write(tmp_path, "thickening_rigid_n500_x/b", _summary(0.56, 0.3, 4, 1.0, 1.0, 1.0, 1.0, control="rate"))
    _write(tmp_path, "thickening_rigid_n500_x/c", _summary(0.56, 0.3, 5, 1.0, 1.0, 1.0, 1.0, cl=0.0))
    _write(tmp_path, "other/s0.1", _summary(0.56, 0.1, 6, 1.0, 1.0, 1.0, 1.0))
    return t5.runs(str(tmp_path))


def test_runs_keeps_the_n500_stress_controlled_points_and_the_longer_run(runs):
    assert sorted(runs) == [(0.56, 0.1, 1), (0.56, 0.1, 2), (0.56, 0.1, 7), (0.56, 0.3, 1)]
    assert not runs[0.56, 0.1, 7]["steady"]
    assert runs[0.56, 0.3, 1]["eta_r"] == 250.0 and runs[0.56, 0.3, 1]["strain"] == 3.0


def test_seed_means_take_the_larger_of_the_block_and_the_seed_errors(runs):
    m = t5.means(runs)
    assert [(r["phi"], r["stress"], r["seeds"]) for r in m] == [(0.56, 0.1, [1, 2]), (0.56, 0.3, [1])]
    a = m[0]
    assert a["eta_r"] == pytest.approx(79.0)
    # eta_r: seed scatter std/sqrt(2) = |80 - 78| / 2 = 1.0 < propagated sqrt(4^2 + 2^2) / 2 = 2.236
    assert a["eta_r_err"] == pytest.approx(math.sqrt(20.0) / 2)
    # the rate: seed scatter |0.0012 - 0.0013| / 2 = 5e-5 > propagated sqrt(6e-5^2 + 3e-5^2) / 2 = 3.35e-5
    assert a["shear_rate"] == pytest.approx(0.00125)
    assert a["shear_rate_err"] == pytest.approx(5e-5)
    # one seed: its own block error
    assert m[1]["eta_r_err"] == pytest.approx(10.0) and m[1]["shear_rate_err"] == pytest.approx(5e-5)


def test_rate_change_and_its_error(runs):
    (phi, lo, hi, g, e), = t5.slopes(t5.means(runs))
    assert (phi, lo, hi) == (0.56, 0.1, 0.3)
    assert g == pytest.approx(0.00110 / 0.00125 - 1.0)
    assert e == pytest.approx(0.00110 / 0.00125 * math.hypot(5e-5 / 0.00125, 5e-5 / 0.00110))


def test_markdown_lists_every_run_and_mean(runs):
    text = t5.markdown(runs, t5.means(runs))
    assert text.count("| 0.56 | 0.1 |") == 4 and text.count("| 0.56 | 0.3 |") == 2
    assert "(not steady)" in text
    assert "| 0.56 | 0.1 → 0.3 | -12 ± 5 % |" in text


def test_the_record_keeps_its_points_and_a_run_at_least_as_long_replaces_them(runs, tmp_path):
    # the record of an earlier collection: seed 1 at 0.1 ran 3 strain units then (the same run as on disk),
    # seed 3 at 0.3 has no directory any more, seed 2 at 0.1 ran longer than the run found now
    old = {k: dict(v) for k, v in runs.items()}
    old[0.56, 0.1, 1]["eta_r"], old[0.56, 0.1, 1]["strain"] = -1.0, 3.0002  # a run overshoots its end
    old[0.56, 0.1, 2]["strain"], old[0.56, 0.1, 2]["eta_r"] = 5.0, 77.0
    gone = dict(old[0.56, 0.3, 1], seed=3, eta_r=240.0)
    old[0.56, 0.3, 3] = gone
    path = tmp_path / "record.json"
    path.write_text(json.dumps(dict(runs=list(old.values()), means=[])))
    rec = t5.stored(str(path))
    assert sorted(rec) == sorted(old) and rec[0.56, 0.3, 3]["eta_r"] == 240.0
    m = t5.merge(rec, runs)
    assert sorted(m) == sorted(set(runs) | {(0.56, 0.3, 3)})
    assert m[0.56, 0.1, 1]["eta_r"] == 80.0  # the same length: the run collected again
    assert m[0.56, 0.1, 2]["eta_r"] == 77.0 and m[0.56, 0.1, 2]["strain"] == 5.0  # the record's longer run
    assert m[0.56, 0.3, 3]["eta_r"] == 240.0  # kept without its directory
    assert [r["seeds"] for r in t5.means(m)] == [[1, 2], [1, 3]]
    assert t5.stored(str(tmp_path / "none.json")) == {}


def test_main_merges_the_record_and_writes_it_atomically(runs, tmp_path, monkeypatch):
    here = tmp_path / "here"
    here.mkdir()
    rec = dict(runs=[dict(runs[0.56, 0.1, 1], seed=9)], means=[])
    (here / "thickening_rigid_n500.json").write_text(json.dumps(rec))
    monkeypatch.setattr(t5, "HERE", str(here))
    assert t5.main(["--runs", str(tmp_path), "--no-plot"]) == 0
    out = json.loads((here / "thickening_rigid_n500.json").read_text())
    assert {(r["phi"], r["stress"], r["seed"]) for r in out["runs"]} == set(runs) | {(0.56, 0.1, 9)}
    assert sorted(p.name for p in here.iterdir()) == ["thickening_rigid_n500.json"]  # no temporary left
    assert t5.main(["--runs", str(tmp_path), "--no-plot", "--fresh"]) == 0
    out = json.loads((here / "thickening_rigid_n500.json").read_text())
    assert {(r["phi"], r["stress"], r["seed"]) for r in out["runs"]} == set(runs)


def test_a_second_system_size_is_collected_on_its_own(runs, tmp_path, monkeypatch, capsys):
    # N = 1000 runs beside the N = 500 ones: --n 1000 collects only them, into their own record
    _write(tmp_path, "thickening_rigid_n1000_phi056_seed1/s0.1", _summary(0.56, 0.1, 1, 70.0, 2.0, 0.00140, 3e-5, n=1000))
    _write(tmp_path, "thickening_rigid_n1000_phi056_seed1/s0.3", _summary(0.56, 0.3, 1, 240.0, 9.0, 0.00125, 4e-5, n=1000))
    # a directory of the N = 1000 pattern whose run is not N = 1000: ignored
    _write(tmp_path, "thickening_rigid_n1000_x/a", _summary(0.56, 0.3, 2, 1.0, 1.0, 1.0, 1.0, n=500))
    assert sorted(t5.runs(str(tmp_path), n=1000)) == [(0.56, 0.1, 1), (0.56, 0.3, 1)]
    assert sorted(t5.runs(str(tmp_path))) == sorted(runs)  # N = 500 unchanged by them
    here = tmp_path / "here"
    here.mkdir()
    monkeypatch.setattr(t5, "HERE", str(here))
    assert t5.main(["--runs", str(tmp_path), "--no-plot", "--n", "1000"]) == 0
    out = json.loads((here / "thickening_rigid_n1000.json").read_text())
    assert [(r["phi"], r["stress"], r["seed"], r["eta_r"]) for r in out["runs"]] == [(0.56, 0.1, 1, 70.0),
                                                                                    (0.56, 0.3, 1, 240.0)]
    assert "| 0.56 | 0.1 → 0.3 | -11 ± 3 % |" in capsys.readouterr().out
    assert t5.main(["--runs", str(tmp_path / "none"), "--no-plot", "--n", "1000", "--fresh"]) == 1
    assert "no thickening_rigid_n1000 runs" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        t5.main(["--n", "0", "--no-plot"])
    assert e.value.code == 2 and "--n: must be a positive number of spheres" in capsys.readouterr().err


def test_a_stiffer_overlap_target_is_a_series_of_its_own(runs, tmp_path, monkeypatch, capsys):
    # runs at contact.overlap = 1e-4 beside the default target's: --overlap 1e-4 collects only them
    _write(tmp_path, "thickening_rigid_ov1e-4_n500_phi056_seed1/s0.1",
           _summary(0.56, 0.1, 1, 72.0, 2.0, 0.00140, 3e-5, overlap=1e-4))
    _write(tmp_path, "thickening_rigid_ov1e-4_n500_phi056_seed1/s0.3",
           _summary(0.56, 0.3, 1, 260.0, 9.0, 0.00126, 4e-5, overlap=1e-4))
    # in the series' directory but at another target, or the default: ignored
    _write(tmp_path, "thickening_rigid_ov1e-4_n500_x/a", _summary(0.56, 0.3, 2, 1.0, 1.0, 1.0, 1.0, overlap=2e-4))
    _write(tmp_path, "thickening_rigid_ov1e-4_n500_x/b", _summary(0.56, 0.3, 3, 1.0, 1.0, 1.0, 1.0))
    # a default-series directory holding a run at the stiffer target: not a default point
    _write(tmp_path, "thickening_rigid_n500_y/a", _summary(0.56, 0.3, 9, 1.0, 1.0, 1.0, 1.0, overlap=1e-4))
    assert t5.tag(1e-4) == "ov1e-4_" and t5.tag(0.0001) == "ov1e-4_" and t5.tag(None) == ""
    assert t5.tag(1.5e-4) == "ov1.5e-4_" and t5.tag(2.5e-4) == "ov2.5e-4_"  # distinct targets, distinct series
    assert sorted(t5.runs(str(tmp_path), overlap=1.5e-4)) == []  # not the 1e-4 series
    assert sorted(t5.runs(str(tmp_path), overlap=1e-4)) == [(0.56, 0.1, 1), (0.56, 0.3, 1)]
    assert sorted(t5.runs(str(tmp_path))) == sorted(runs)  # the default series unchanged by them
    here = tmp_path / "here"
    here.mkdir()
    monkeypatch.setattr(t5, "HERE", str(here))
    assert t5.main(["--runs", str(tmp_path), "--no-plot", "--overlap", "1e-4"]) == 0
    out = json.loads((here / "thickening_rigid_ov1e-4_n500.json").read_text())
    assert [(r["seed"], r["stress"], r["eta_r"]) for r in out["runs"]] == [(1, 0.1, 72.0), (1, 0.3, 260.0)]
    assert "| 0.56 | 0.1 → 0.3 | -10 ± 3 % |" in capsys.readouterr().out
    for bad in ("0", "0.5", "-1e-4"):
        with pytest.raises(SystemExit) as e:
            t5.main(["--overlap=" + bad, "--no-plot"])
        assert e.value.code == 2 and "--overlap: must be > 0 and < 0.5" in capsys.readouterr().err


def test_the_figure_draws_every_volume_fraction(tmp_path):
    # four volume fractions (the figure once had colours for three and dropped the fourth without a word)
    for k, phi in enumerate((0.50, 0.54, 0.56, 0.57)):
        for stress, rate in ((0.1, 0.002), (0.3, 0.0018)):
            _write(tmp_path, f"thickening_rigid_n500_phi{k}_seed1/s{stress}",
                   _summary(phi, stress, 1, stress / rate, 1.0, rate, 1e-5))
    rows = t5.means(t5.runs(str(tmp_path)))
    assert t5.plot(rows, str(tmp_path / "four.png")) == [0.50, 0.54, 0.56, 0.57]
    assert (tmp_path / "four.png").stat().st_size > 10_000


def test_the_figure_of_a_series_is_drawn(runs, tmp_path):
    # the figure's title names the series' overlap target; a narrow rate axis gets plain tick labels
    rows = t5.means(runs)
    for overlap in (None, 1e-4):
        path = tmp_path / f"thickening_{overlap}.png"
        t5.plot(rows, str(path), 500, overlap)
        assert path.stat().st_size > 10_000
