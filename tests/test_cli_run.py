"""``polylub run`` outputs, the plot/info/convert commands, sweeps and the jamming fit."""

import csv
import io
import json
import os
import subprocess
import sys

import gsd.hoomd
import numpy as np
import pytest

from polylub.sweep import parse_range
from polylub.table import COLUMNS, read_table

CONFIG = """
[system]
n = 100
phi = {phi}
seed = 4
[contact]
friction = 0.5
[run]
strain = {strain}
skip_strain = 0.1
[output]
checkpoint_every = 0.1
trajectory_every = 0.1
"""


def run(*args, timeout=600):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    return subprocess.run([sys.executable, "-m", "polylub", *args], capture_output=True, text=True, env=env,
                          timeout=timeout)


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("run")
    cfg = tmp / "c.toml"
    cfg.write_text(CONFIG.format(phi=0.45, strain=0.3))
    out = tmp / "out"
    p = run("run", str(cfg), "--out", str(out))
    assert p.returncode == 0, p.stderr
    return cfg, out, p


def test_outputs(finished):
    cfg, out, p = finished
    for name in ("config.toml", "rheology.csv", "trajectory.gsd", "summary.json", "rheology.png",
                 "checkpoint/state.npz"):
        assert (out / name).stat().st_size > 0, name
    assert "eta_r = " in p.stdout and "±" in p.stdout
    assert "steps/s" in p.stderr and "ETA" in p.stderr  # periodic log lines off a terminal
    t = read_table(out / "rheology.csv")
    assert list(t) == COLUMNS
    assert t["strain"][0] == 0 and t["strain"][-1] == pytest.approx(0.3, abs=1e-12)
    # rows of output.rheology_every = 1e-3 strain (the default), the first the initial configuration
    assert t["span"][0] == 0 and np.all(t["span"][1:] > 0) and np.all(np.diff(t["step"]) >= 1)
    assert len(t["step"]) <= 1 + round(0.3 / 1e-3) + 1 and t["step"][-1] > len(t["step"])
    assert np.sum(t["span"]) == pytest.approx(t["time"][-1] - t["time"][0], rel=1e-12)
    assert np.all(np.diff(t["strain"]) <= 1e-3 + t["dt"][1:] * t["shear_rate"][1:] * (t["step"][1:] - t["step"][:-1]))
    comp = sum(t[f"{p}_xy"] for p in ("solvent", "einstein", "lubrication", "contact", "repulsion"))
    assert np.allclose(comp, t["sigma_xy"], rtol=1e-10) and np.allclose(t["eta_r"], t["sigma_xy"])
    assert np.allclose(t["N1"], t["sigma_xx"] - t["sigma_yy"], atol=1e-9)
    s = json.loads((out / "summary.json").read_text())
    st = s["steady"]
    assert s["completed"] and s["version"] and s["config"]["system"]["n"] == 100
    assert st["eta_r"] > 1 and np.isfinite(st["eta_r_err"]) and st["strain_window"][0] >= 0.1 - 1e-12
    assert s["timing"]["wall_s"] > 0 and s["timing"]["steps_per_s"] > 0
    # the window: from where the transient is detected to end (at least skip_strain), steady.py
    # (a window that is not steady is averaged from skip_strain, not from a late fragment)
    start = st["steady_from"] if st["stationary"] else 0.1
    assert st["steady_from"] >= 0.1 - 1e-12 and st["strain_window"][0] == pytest.approx(start, abs=2e-3)
    assert isinstance(st["stationary"], bool) and st["n_effective"] > 0 and st["steady_note"]
    # 0.2 strain after the transient is too short to be steady: flagged, with how to continue
    assert not st["stationary"] and st["suggest_strain"] > 0 and "NOT STEADY" in p.stdout
    assert f"polylub resume {out} --strain" in p.stdout
    sel = np.r_[0.0, t["strain"][:-1]] >= st["strain_window"][0] - 1e-12  # the rows that begin in the window
    w = t["span"][sel]
    assert st["eta_r"] == pytest.approx(np.sum(w * t["eta_r"][sel]) / np.sum(w), rel=1e-12)
    assert (out / "rheology.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_trajectory_schema(finished):
    _, out, _ = finished
    with gsd.hoomd.open(str(out / "trajectory.gsd"), "r") as traj:
        assert len(traj) == 4  # strain 0, 0.1, 0.2, 0.3
        f = traj[-1]
        n = f.particles.N
        L = f.configuration.box[:3]
        strain = float(f.log["strain"][0])
        shift = (strain * L[1]) % L[0]
        shift = shift - L[0] if shift >= L[0] / 2 else shift
        assert f.configuration.box[3] == pytest.approx(shift / L[1], abs=1e-6)
        assert n == 100 and np.allclose(sorted(set(np.round(f.particles.diameter.astype(float), 5))), [2.0, 2.8])
        assert f.particles.velocity.shape == (n, 3)
        assert f.log["particles/omega"].shape == (n, 3)
        assert f.log["particles/contacts"].sum() == 2 * int(f.log["contacts_total"][0])
        V = float(np.prod(f.log["box_lengths"]))  # configuration/box is float32
        ps = sum(f.log[f"particles/stresslet_{k}"] for k in ("einstein", "lubrication", "contact", "repulsion"))
        sigma = ps.sum(axis=0) / V
        sigma[3] += 1.0  # the solvent's 2 mu E_xy in units of mu gamma_dot
        assert np.allclose(sigma, f.log["sigma"], rtol=1e-9, atol=1e-9)
        assert float(f.log["eta_r"][0]) == pytest.approx(f.log["sigma"][3])


def test_plot_info_convert_and_restart_from_converted(finished, tmp_path):
    cfg, out, _ = finished
    (out / "rheology.png").unlink()
    p = run("plot", str(out))
    assert p.returncode == 0 and (out / "rheology.png").exists(), p.stderr
    p = run("info", str(out / "trajectory.gsd"))
    assert p.returncode == 0 and "frames:" in p.stdout and "4" in p.stdout, p.stderr
    for ext in ("data", "xyz"):
        dst = tmp_path / f"conf.{ext}"
        p = run("convert", str(out / "trajectory.gsd"), str(dst))
        assert p.returncode == 0, p.stderr
        back = tmp_path / f"back_{ext}.gsd"
        assert run("convert", str(dst), str(back)).returncode == 0
        with gsd.hoomd.open(str(back)) as a, gsd.hoomd.open(str(out / "trajectory.gsd")) as b:
            pa = np.asarray(a[-1].log["particles/position64"])
            pb = np.asarray(b[-1].log["particles/position64"])
            assert np.allclose(pa, pb, atol=1e-8)
    c2 = tmp_path / "file.toml"
    c2.write_text('[system]\ndistribution = "file"\nfile = "conf.data"\n[run]\nstrain = 0.02\n'
                  'skip_strain = 0.0\n[output]\nplots = false\n')
    p = run("run", str(c2), "--out", str(tmp_path / "from_file"), "--quiet")
    assert p.returncode == 0, p.stderr


def test_blow_up_is_a_clear_error(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text(CONFIG.format(phi=0.45, strain=0.3))
    p = run("run", str(cfg), "--set", "run.max_iter=2", "--out", str(tmp_path / "o"))
    assert p.returncode == 1, p.stderr
    line = p.stderr.strip().splitlines()[-1]
    assert "simulation failed" in line and "did not converge" in line and "step" in line and "strain" in line
    assert "Traceback" not in p.stderr


def test_active_set_that_does_not_converge_stops_with_exit_1(tmp_path):
    """Two passes cannot settle the contact set of a dense frictional run: exit 1,
    one line naming the step, the strain and the worst contact."""
    cfg = tmp_path / "c.toml"
    cfg.write_text(CONFIG.format(phi=0.52, strain=0.5).replace("friction = 0.5", "friction = 1.0"))
    out = tmp_path / "o"
    p = run("run", str(cfg), "--set", "contact.max_passes=2", "--out", str(out))
    assert p.returncode == 1, p.stderr
    line = p.stderr.strip().splitlines()[-1]
    assert "active set did not converge" in line and "worst contact" in line and "strain" in line
    assert "step" in line and "Traceback" not in p.stderr


def test_sweep_and_resume(tmp_path):
    cfg = tmp_path / "s.toml"
    cfg.write_text(CONFIG.format(phi=0.45, strain=0.2))
    short = tmp_path / "short"  # 0.1 strain after the transient: too short to be steady, so no fit
    p = run("sweep", str(cfg), "--set-range", "system.phi=0.40:0.50:0.05", "--jobs", "2", "--out", str(short),
            "--set", "output.plots=false")
    assert p.returncode == 0, p.stderr
    assert p.stdout.count("NOT STEADY") == 3 and "phi_J" not in p.stdout
    rows = list(csv.DictReader(io.StringIO((short / "flow_curve.csv").read_text())))
    assert [r["stationary"] for r in rows] == ["False"] * 3
    assert json.loads((short / "flow_curve.json").read_text())["fit"] is None
    cfg.write_text(CONFIG.format(phi=0.45, strain=4.5))  # N = 100: eta_r decorrelates over 0.15-0.25 strain
    out = tmp_path / "sw"
    p = run("sweep", str(cfg), "--set-range", "system.phi=0.40:0.50:0.05", "--jobs", "2", "--out", str(out),
            "--set", "output.plots=false", "--set", "run.skip_strain=0.5")
    assert p.returncode == 0, p.stderr
    lines = (out / "flow_curve.csv").read_text().splitlines()
    assert lines[0].startswith("system.phi,eta_r,eta_r_err") and len(lines) == 4
    eta = [float(l.split(",")[1]) for l in lines[1:]]
    assert eta[0] < eta[1] < eta[2]  # the viscosity rises with phi
    assert "NOT STEADY" not in p.stdout, p.stdout
    fit = json.loads((out / "flow_curve.json").read_text())["fit"]
    assert fit["phi_J"] > 0.5 and fit["excluded_not_steady"] == []
    assert (out / "flow_curve.png").exists() and "phi_J" in p.stdout
    p2 = run("sweep", str(cfg), "--set-range", "system.phi=0.40:0.50:0.05", "--out", str(out),
             "--set", "output.plots=false", "--set", "run.skip_strain=0.5")
    assert p2.returncode == 0 and p2.stdout.count("eta_r") >= 3, p2.stderr
    assert (out / "flow_curve.csv").read_text().splitlines() == lines  # resumed: nothing re-run


def test_parse_range():
    assert parse_range("system.phi=0.45:0.60:0.05")[1] == [0.45, 0.5, 0.55, 0.6]
    assert parse_range("contact.friction=0,0.5,1")[1] == [0, 0.5, 1]


def test_freud_reads_the_sheared_box(finished):
    """freud (an independent reader of the HOOMD schema) sees the same contacts in the tilted box."""
    freud = pytest.importorskip("freud")
    _, out, _ = finished
    with gsd.hoomd.open(str(out / "trajectory.gsd"), "r") as traj:
        f = traj[-1]
        box = freud.box.Box.from_box(f.configuration.box)
        assert box.xy != 0.0  # sheared: the Lees-Edwards shift is a tilt
        pos = np.asarray(f.particles.position)
        frac = box.make_fractional(pos)
        assert np.all((frac >= -1e-6) & (frac <= 1 + 1e-6))
        r = 0.5 * np.asarray(f.particles.diameter, float)
        q = freud.locality.AABBQuery(box, pos)
        nl = q.query(pos, dict(r_max=2 * r.max() + 0.01, exclude_ii=True)).toNeighborList()
        i, j = nl.query_point_indices, nl.point_indices
        keep = i < j
        gap = nl.distances[keep] - r[i[keep]] - r[j[keep]]
        contacts = int(f.log["contacts_total"][0])
        assert np.sum(gap < -1e-5) <= contacts <= np.sum(gap < 1e-5)
        assert contacts > 0


def test_terminal_progress_bar_and_log_level(tmp_path):
    import pty
    cfg = tmp_path / "c.toml"
    cfg.write_text(CONFIG.format(phi=0.40, strain=0.1) + "\n")
    master, slave = pty.openpty()
    env = dict(os.environ, OMP_NUM_THREADS="1", COLUMNS="120")
    p = subprocess.Popen([sys.executable, "-m", "polylub", "run", str(cfg), "--out", str(tmp_path / "tty")],
                         stdout=subprocess.PIPE, stderr=slave, env=env)
    os.close(slave)
    chunks = []
    while True:
        try:
            data = os.read(master, 4096)
        except OSError:
            break
        if not data:
            break
        chunks.append(data)
    p.wait(timeout=300)
    os.close(master)
    text = b"".join(chunks).decode("utf-8", "replace")
    assert p.returncode == 0
    assert "strain" in text and "steps/s" in text and "ETA" in text and "eta_r" in text
    q = run("run", str(cfg), "--out", str(tmp_path / "quiet"), "--log-level", "WARNING")
    assert q.returncode == 0 and "steps/s" not in q.stderr
    bad = run("run", str(cfg), "--out", str(tmp_path / "bad"), "--log-level", "LOUD")
    assert bad.returncode == 2 and "--log-level" in bad.stderr
    exe = os.path.join(os.path.dirname(sys.executable), "polylub")
    v = subprocess.run([exe, "--version"], capture_output=True, text=True)
    assert v.returncode == 0 and v.stdout.startswith("polylub ")


def test_sweep_interrupted_then_resumed(tmp_path):
    import signal
    import time
    cfg = tmp_path / "s.toml"
    cfg.write_text(CONFIG.format(phi=0.45, strain=0.6))
    out = tmp_path / "sw"
    args = [sys.executable, "-m", "polylub", "sweep", str(cfg), "--set-range", "system.phi=0.40,0.45,0.50",
            "--out", str(out), "--set", "output.plots=false", "--set", "output.checkpoint_every=0.1"]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    first = out / "phi=0.4" / "checkpoint" / "state.npz"
    t0 = time.time()
    while not first.exists() and time.time() - t0 < 120:
        time.sleep(0.05)
    time.sleep(0.3)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 130, err
    assert "sweep interrupted" in err and "Traceback" not in err
    assert not (out / "phi=0.5" / "rheology.csv").exists()  # not started
    r = run("sweep", str(cfg), "--set-range", "system.phi=0.40,0.45,0.50", "--out", str(out),
            "--set", "output.plots=false", "--set", "output.checkpoint_every=0.1")
    assert r.returncode == 0, r.stderr
    for phi in ("0.4", "0.45", "0.5"):
        s = json.loads((out / f"phi={phi}" / "summary.json").read_text())
        assert s["completed"] and s["strain"] == pytest.approx(0.6)


def test_summary_reports_frozen_contact_sets(finished, tmp_path):
    """summary.json says how many steps ended with a frozen contact set, and the
    CLI warns when more than 1 % did (here forced by max_passes = 4, so that a
    set that needs two solves counts as frozen)."""
    cfg, out, p = finished
    s = json.loads((out / "summary.json").read_text())
    assert 0.0 <= s["contacts"]["frozen_share"] < 0.01 and "frozen contact set" not in p.stdout
    q = run("run", str(cfg), "--out", str(tmp_path / "o"), "--set", "contact.max_passes=4", "--set", "run.strain=0.05",
            "--set", "run.skip_strain=0.0")
    assert q.returncode == 0, q.stderr
    s2 = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s2["contacts"]["frozen_share"] > 0.01
    assert "frozen contact set" in q.stdout
    # the freezes halve the step factor and solve the configuration again: the table's columns and the
    # summary's means say so (at the default max_passes the set holds and the step keeps its full length)
    c, c2 = s["contacts"], s2["contacts"]
    # (here every kept set is frozen and the factor sits at its floor, 1/64, after the first steps' halvings)
    assert c2["frozen_share"] > 0.9 and c2["step_factor_mean"] < 0.1
    assert 0.0 <= c["resolves_mean"] < c2["resolves_mean"] and 0.9 < c["step_factor_mean"] <= 1.0
    t2 = read_table(tmp_path / "o" / "rheology.csv")
    assert np.all((t2["step_factor"] >= 1 / 64) & (t2["step_factor"] <= 1)) and np.all(t2["frozen"] <= 1)
    assert "repeated solves per step" in p.stdout and "repeated solves per step" in q.stdout


def test_coarse_rows_keep_the_steady_averages(finished, tmp_path):
    """The default rows (1e-3 strain, time averages) give the summary of the per-step table within 0.5 %."""
    cfg, out, _ = finished
    fine = tmp_path / "fine"
    p = run("run", str(cfg), "--out", str(fine), "--quiet", "--set", "output.rheology_every=0",
            "--set", "output.plots=false")
    assert p.returncode == 0, p.stderr
    a = json.loads((out / "summary.json").read_text())["steady"]
    b = json.loads((fine / "summary.json").read_text())["steady"]
    tf, tc = read_table(fine / "rheology.csv"), read_table(out / "rheology.csv")
    assert np.all(tf["span"] == 0) and np.all(np.diff(tf["step"]) == 1) and tf["step"][-1] == tc["step"][-1]
    assert len(tc["step"]) < 0.6 * len(tf["step"])
    for k in ("eta_r", "N1", "N2", "pressure"):
        assert a[k] == pytest.approx(b[k], rel=5e-3, abs=5e-3 * abs(b["eta_r"])), k
