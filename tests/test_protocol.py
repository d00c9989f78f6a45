"""Rheometer protocols (protocol.py, issue 14): the [[protocol]] schema and its errors, the stages, a reversal
that shows the physics (the contact stress vanishes at the reversal, the viscosity then dips below its steady
value), per-stage summaries, the plot, and every example config, shortened, through `polylub run`.
Exact restarts mid-protocol are in test_cli_restart.py."""

import json
import os
import subprocess
import sys
import tomllib

import numpy as np
import pytest

from polylub import protocol
from polylub.config import ConfigError, load_config
from polylub.table import read_table

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BASE = "[system]\nn = 100\nphi = 0.45\nseed = 4\n[contact]\nfriction = 0.0\n[run]\nskip_strain = 0.2\n" \
       "[output]\ncheckpoint_every = 0.1\ntrajectory_every = 0.1\nplots = true\n"


def run(*args, timeout=600):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    return subprocess.run([sys.executable, "-m", "polylub", *args], capture_output=True, text=True, env=env,
                          timeout=timeout)


@pytest.mark.parametrize("seg,msg", [
    ('kind = "oscilate"\nstrain = 1', r"^protocol\[0\]\.kind: unknown kind 'oscilate'; expected one of"),
    ('kind = "steady"\nstrain = -1', r"^protocol\[0\]\.strain: must be > 0, got -1"),
    ('kind = "steady"', r"^protocol\[0\]\.strain: every segment needs its strain"),
    ('kind = "steady"\nstrain = 1\nshear_rate = 1\nstress = 2', r"^protocol\[0\]\.stress: give shear_rate or stress"),
    ('kind = "reversal"\nstrain = 1\nstress = 2', r"^protocol\[0\]\.stress: not a key of a 'reversal' segment"),
    ('kind = "ramp"\nstrain = 1', r"^protocol\[0\]\.stress: a ramp needs stress = \[from, to\]"),
    ('kind = "ramp"\nstrain = 1\nstress = [-1, 2]', r"^protocol\[0\]\.stress: a log ramp needs two values"),
    ('kind = "ramp"\nstrain = 1\nstress = [1, 2]\nlevels = 1', r"^protocol\[0\]\.levels: expected an integer >= 2"),
    ('kind = "ramp"\nstrain = 1\nshear_rate = [1, 0]\nspacing = "linear"', r"^protocol\[0\]\.shear_rate: must be non-zero"),
    ('kind = "steady"\nstrain = 1\nshear_rate = nan', r"^protocol\[0\]\.shear_rate: expected a finite number"),
])
def test_bad_segments_name_the_key(tmp_path, seg, msg):
    cfg = tmp_path / "c.toml"
    cfg.write_text(BASE + '[[protocol]]\nkind = "steady"\nstrain = 1\n[[protocol]]\n' + seg.replace("[0]", "") + "\n")
    with pytest.raises(ConfigError, match=msg.replace(r"\[0\]", r"\[1\]")):
        load_config(cfg)


def test_bad_protocol_is_exit_2_one_line(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text(BASE + '[[protocol]]\nkind = "shake"\nstrain = 1\n')
    p = run("run", str(cfg), "--out", str(tmp_path / "o"))
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "protocol[0].kind" in p.stderr, p.stderr
    cfg.write_text(BASE + '[[protocol]]\nkind = "steady"\nstrain = 1\n')
    p = run("run", str(cfg), "--set", "protocol.strain=2", "--out", str(tmp_path / "o"))
    assert p.returncode == 2 and "protocol.strain: protocol segments are set as [[protocol]]" in p.stderr


def test_stages_flatten_the_segments():
    segs = protocol.parse([{"kind": "steady", "strain": 1.0}, {"kind": "reversal", "strain": 2.0},
                           {"kind": "steady", "stress": 5.0, "strain": 1.0},
                           {"kind": "ramp", "shear_rate": [1.0, 100.0], "levels": 3, "strain": 0.5},
                           {"kind": "reversal", "strain": 1.0}])
    st = protocol.stages(segs, "rate", 2.0)
    assert [(s["kind"], s["control"], s["value"], s["length"]) for s in st] == [
        ("steady", "rate", 2.0, 1.0), ("reversal", "rate", -2.0, 2.0), ("steady", "stress", 5.0, 1.0),
        ("ramp", "rate", 1.0, 0.5), ("ramp", "rate", pytest.approx(10.0), 0.5), ("ramp", "rate", 100.0, 0.5),
        ("reversal", "rate", -100.0, 1.0)]
    assert protocol.stage_windows(st)[3] == (4.0, 4.5) and protocol.stage_windows(st)[-1][1] == 6.5
    assert np.allclose(protocol.accumulated([0.0, 0.5, 1.0, 0.7, 0.2]), [0, 0.5, 1.0, 1.3, 1.8])
    from polylub.config import dump_toml, resolve
    cfg = resolve({"protocol": segs})
    assert protocol.parse(tomllib.loads(dump_toml(cfg))["protocol"]) == segs  # config.toml round trip


@pytest.fixture(scope="module")
def reversal(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("rev")
    cfg = tmp / "r.toml"
    cfg.write_text(BASE + '[[protocol]]\nkind = "steady"\nstrain = 0.6\n[[protocol]]\nkind = "reversal"\nstrain = 0.6\n')
    p = run("run", str(cfg), "--out", str(tmp / "out"))
    assert p.returncode == 0, p.stderr
    return tmp / "out", p


def test_reversal_physics_and_summary(reversal):
    out, p = reversal
    t = read_table(out / "rheology.csv")
    acc = protocol.accumulated(t["strain"])
    assert acc[-1] == pytest.approx(1.2, abs=1e-9) and t["strain"][-1] == pytest.approx(0.0, abs=1e-9)
    before = (acc > 0.3) & (acc <= 0.6)
    just = (acc > 0.605) & (acc <= 0.62)  # the contacts open within a few 1e-3 strain of the reversal
    dip = (acc > 0.7) & (acc <= 0.9)
    assert np.all(t["shear_rate"][before] == 1.0) and np.all(t["shear_rate"][acc > 0.6 + 1e-9] == -1.0)
    # the eta_r of the table is sigma_xy/(mu gamma_dot): positive in both directions
    assert np.all(t["eta_r"] > 1)
    # frictionless contacts carry stress in steady shear and none just after the reversal (they open at once;
    # while they open, their stress still has the sign of the old flow: eta_r_contact < 0)
    assert t["eta_r_contact"][np.argmax(acc > 0.6)] < 0
    c_before = np.mean(t["eta_r_contact"][before])
    assert c_before > 0.1 * np.mean(t["eta_r"][before]) and abs(np.mean(t["eta_r_contact"][just])) < 0.02 * c_before
    # the viscosity dips below the steady value after the reversal
    assert np.mean(t["eta_r"][dip]) < 0.9 * np.mean(t["eta_r"][before])
    s = json.loads((out / "summary.json").read_text())
    st = s["protocol"]
    assert [x["kind"] for x in st] == ["steady", "reversal"] and [x["value"] for x in st] == [1.0, -1.0]
    assert st[1]["start"] == 0.6 and s["steady"] == st[1]["steady"] and st[0]["steady"]["eta_r"] > 1
    assert "stage 0 (steady, shear_rate 1" in p.stdout and "stage 1 (reversal, shear_rate -1" in p.stdout
    assert (out / "protocol.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "[[protocol]]" in (out / "config.toml").read_text()


@pytest.mark.parametrize("name", ["reversal.toml", "stress_ramp.toml", "stress_steps.toml", "oscillation.toml"])
def test_examples_run_shortened(tmp_path, name):
    """Each example protocol, with n = 100, phi = 0.45, every segment at 5 % of its strain and every
    oscillation at two small amplitudes of two cycles."""
    with open(os.path.join(ROOT, "examples", name), "rb") as f:
        raw = tomllib.load(f)
    from polylub.config import dump_toml, resolve
    for seg in raw["protocol"]:
        if seg["kind"] == "oscillation":
            seg.update(strain_amplitude=[0.001, 0.05], levels=2, cycles=2, skip_cycles=1, steps_per_cycle=100,
                       rows_per_cycle=20)
        else:
            seg["strain"] *= 0.05
    raw["system"].update(n=100, phi=0.45)  # the protocol machinery, not the physics (phi 0.54 thickens slowly)
    raw.setdefault("output", {}).update(checkpoint_every=0.05, trajectory_every=0.05)
    raw["run"]["skip_strain"] = 0.02
    cfg = tmp_path / name
    cfg.write_text(dump_toml(resolve(raw)))
    p = run("run", str(cfg), "--out", str(tmp_path / "o"))
    assert p.returncode == 0, p.stderr
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    n = sum(seg.get("levels", 1) if seg["kind"] in ("ramp", "oscillation") else 1 for seg in raw["protocol"])
    assert len(s["protocol"]) == n
    assert all(x["oscillation"]["G_loss"] > 0 if x["kind"] == "oscillation" else x["steady"] for x in s["protocol"])
    assert (tmp_path / "o" / "protocol.png").exists()
