"""Bad input to the polylub command: one line naming the key or file, exit code 2, no traceback."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import polylub
from polylub.checkpoint import load_checkpoint
from polylub.config import ConfigError, load_config, resolve

GOOD = """
[system]
n = 100
phi = 0.40
seed = 3
[run]
strain = 0.05
[output]
plots = false
"""


def polylub_cmd(*args, cwd=None, timeout=300):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    return subprocess.run([sys.executable, "-m", "polylub", *args], capture_output=True, text=True, cwd=cwd,
                          env=env, timeout=timeout)


def assert_one_line_error(p, *needles):
    assert p.returncode == 2, (p.returncode, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    assert "Traceback" not in p.stderr
    for n in needles:
        assert n in lines[0], (n, lines[0])


@pytest.fixture
def cfg(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text(GOOD)
    return path


@pytest.mark.parametrize("override, needles", [
    ("system.ph=0.5", ["system.ph", "unknown key", "did you mean 'phi'"]),
    ("lubrication.hmin=0.001", ["lubrication.hmin", "did you mean 'h_min'"]),
    ("contact.frction=0.5", ["contact.frction", "did you mean 'friction'"]),
    ("sytem.n=10", ["sytem", "did you mean 'system'"]),
    ("system.n=ten", ["system.n", "expected an integer"]),
    ("system.n=10.5", ["system.n", "expected an integer"]),
    ("contact.friction=\"high\"", ["contact.friction", "expected a number"]),
    ("lubrication.einstein=1", ["lubrication.einstein", "true or false"]),
    ("lubrication.form=simplfied", ["lubrication.form", "did you mean 'simplified'"]),
    ("system.phi=0", ["system.phi", "> 0"]),
    ("system.phi=-0.1", ["system.phi", "> 0"]),
    ("system.phi=0.7", ["system.phi", "<= 0.64"]),
    ("system.size_ratio=0.5", ["system.size_ratio", ">= 1"]),
    ("lubrication.h_min=0", ["lubrication.h_min", "> 0"]),
    ("lubrication.h_min=-1e-3", ["lubrication.h_min", "> 0"]),
    ("lubrication.h_min=0.5", ["lubrication.h_min", "smaller than lubrication.h_max"]),
    ("lubrication.h_min=0.7", ["lubrication.h_min", "smaller than lubrication.h_max"]),
    ("contact.kn=-1", ["contact.kn", "> 0"]),
    ("contact.kt=-5", ["contact.kt", ">= 0"]),
    ("run.strain=0", ["run.strain", "> 0"]),
    ("output.checkpoint_every=-1", ["output.checkpoint_every", "> 0"]),
    ("system.phi=nan", ["system.phi", "finite"]),
    # values beyond what the engine's integers hold: named, not wrapped or a binding's TypeError
    ("system.seed=18446744073709551616", ["system.seed", "<="]),
    ("system.n=18446744073709551616", ["system.n", "<="]),
    ("run.max_iter=1099511627776", ["run.max_iter", "<="]),
    ("run.threads=1099511627776", ["run.threads", "<="]),
    ("contact.max_passes=1099511627776", ["contact.max_passes", "<="]),
    # the engine's and the packing's own checks, named by the config's keys
    ("contact.kn_min=1e13", ["contact.kn_min", "contact.kn_max"]),
    ("lubrication.form=ball_melrose", ["lubrication.form", "equal-sphere"]),
    ("system.n=2", ["system.n, system.aspect:"]),
    ("flow.viscosity=1e308", ["contact.overlap", "starting stiffness"]),
])
def test_bad_key_or_value(cfg, tmp_path, override, needles):
    p = polylub_cmd("run", str(cfg), "--set", override, "--out", str(tmp_path / "out"))
    assert_one_line_error(p, *needles)
    assert not (tmp_path / "out" / "rheology.csv").exists()  # nothing was started


def test_bad_toml_and_missing_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[system\nn = 3\n")
    assert_one_line_error(polylub_cmd("run", str(bad)), str(bad), "not valid TOML")
    assert_one_line_error(polylub_cmd("run", str(tmp_path / "none.toml")), "none.toml", "no such config file")
    sec = tmp_path / "sec.toml"
    sec.write_text("[sytem]\nn = 100\n")
    assert_one_line_error(polylub_cmd("run", str(sec)), "[sytem]", "did you mean 'system'")
    wrong = tmp_path / "wrong.toml"
    wrong.write_text("[system]\nphi = \"dense\"\n")
    assert_one_line_error(polylub_cmd("run", str(wrong)), "system.phi", "expected a number")


def test_phi_beyond_the_generator(cfg, tmp_path):
    p = polylub_cmd("run", str(cfg), "--set", "system.phi=0.64", "--set", "system.size_ratio=1.0",
                    "--out", str(tmp_path / "o"), timeout=600)
    # either reached (a valid run) or refused with the generator's message naming system.phi
    if p.returncode != 0:
        assert_one_line_error(p, "system.phi")


def test_unreadable_and_corrupt_files(tmp_path):
    garbage = tmp_path / "junk.gsd"
    garbage.write_bytes(b"\x00\x01not a gsd file" * 10)
    assert_one_line_error(polylub_cmd("info", str(garbage)), "junk.gsd")
    assert_one_line_error(polylub_cmd("info", str(tmp_path / "missing.gsd")), "missing.gsd")
    assert_one_line_error(polylub_cmd("convert", str(garbage), str(tmp_path / "x.xyz")), "junk.gsd")
    assert_one_line_error(polylub_cmd("convert", str(garbage), str(tmp_path / "x.pdb")), "x.pdb")
    bad_data = tmp_path / "neg.data"
    bad_data.write_text("LAMMPS data\n\n2 atoms\n1 atom types\n0 10 xlo xhi\n0 10 ylo yhi\n0 10 zlo zhi\n\n"
                        "Atoms # sphere\n\n1 1 2.0 1.0 1 1 1\n2 1 -2.0 1.0 5 5 5\n")
    c = tmp_path / "f.toml"
    c.write_text(f'[system]\ndistribution = "file"\nfile = "{bad_data}"\n[run]\nstrain = 0.01\n')
    p = polylub_cmd("run", str(c), "--out", str(tmp_path / "o"))
    assert_one_line_error(p, "neg.data")
    assert_one_line_error(polylub_cmd("resume", str(tmp_path / "nowhere")), "nowhere", "no such run directory")
    assert_one_line_error(polylub_cmd("plot", str(tmp_path)), str(tmp_path))


def test_incompatible_and_corrupt_checkpoint(cfg, tmp_path):
    out = tmp_path / "run"
    assert polylub_cmd("run", str(cfg), "--out", str(out), "--quiet").returncode == 0
    ck = out / "checkpoint" / "state.npz"
    state, meta = load_checkpoint(ck)
    assert state["step"] > 0 and meta["rows"] > 0
    # a checkpoint written by a future version with another format
    with np.load(ck) as z:
        m = json.loads(str(z["meta"]))
        arrays = {k: z[k] for k in z.files if k != "meta"}
    m["checkpoint_format"] = 999
    m["version"] = "9.9.9"
    with open(ck, "wb") as f:
        np.savez(f, meta=np.array(json.dumps(m)), **arrays)
    assert_one_line_error(polylub_cmd("resume", str(out)), "state.npz", "not compatible", "9.9.9")
    ck.write_bytes(b"PK\x03\x04 truncated")
    assert_one_line_error(polylub_cmd("resume", str(out)), "state.npz", "not a readable polylub checkpoint")


def test_run_refuses_to_overwrite(cfg, tmp_path):
    out = tmp_path / "run"
    assert polylub_cmd("run", str(cfg), "--out", str(out), "--quiet").returncode == 0
    assert_one_line_error(polylub_cmd("run", str(cfg), "--out", str(out)), "already holds a run", "resume")


def test_config_api_errors_name_the_key():
    with pytest.raises(ConfigError, match=r"run\.integrator: unknown value 'rk4'"):
        resolve({"run": {"integrator": "rk4"}})
    with pytest.raises(ConfigError, match=r"flow\.stress: control = 'stress' needs a non-zero"):
        resolve({"flow": {"control": "stress"}})
    with pytest.raises(ConfigError, match=r"contact\.kt: must be > 0 when contact\.friction > 0"):
        resolve({"contact": {"kn": 1e4, "kt": 0.0, "friction": 0.5}})
    with pytest.raises(ConfigError, match=r"contact\.overlap: give either contact\.kn .* not both"):
        resolve({"contact": {"kn": 1e4, "overlap": 0.01}})
    for bad in (0.0, -0.1, 0.5, 0.7):
        with pytest.raises(ConfigError, match=r"contact\.overlap"):
            resolve({"contact": {"overlap": bad}})
    with pytest.raises(ConfigError, match=r"contact\.tangential_dashpot"):
        resolve({"contact": {"tangential_dashpot": -1.0}})
    with pytest.raises(ConfigError, match=r"contact\.scheme"):
        resolve({"contact": {"scheme": "semi"}})
    cfg = resolve({"system": {"phi": 0.3}}, [("contact", "friction", 1)])
    assert cfg["system"]["phi"] == 0.3 and cfg["contact"]["friction"] == 1.0
    assert cfg["lubrication"]["h_min"] == 1e-3  # defaults filled


def test_examples_resolve():
    root = os.path.join(os.path.dirname(__file__), "..", "examples")
    names = [f for f in os.listdir(root) if f.endswith(".toml")]
    assert "bidisperse_shear.toml" in names
    for f in names:
        cfg = load_config(os.path.join(root, f))
        assert cfg["system"]["n"] >= 2
    main = load_config(os.path.join(root, "bidisperse_shear.toml"))
    assert (main["system"]["n"], main["system"]["phi"], main["system"]["size_ratio"],
            main["contact"]["friction"]) == (500, 0.52, 1.4, 0.5)
    assert polylub.__version__


def test_every_key_is_documented():
    from polylub.config import SCHEMA
    doc = open(os.path.join(os.path.dirname(__file__), "..", "docs", "cli.md"), encoding="utf-8").read()
    missing = [f"{s}.{k}" for s in SCHEMA for k in SCHEMA[s] if f"`{s}.{k}`" not in doc]
    assert not missing


def test_resume_refuses_a_table_of_another_version(cfg, tmp_path):
    """A rheology.csv whose columns differ (an older polylub, before the span column) is not appended to."""
    out = tmp_path / "run"
    assert polylub_cmd("run", str(cfg), "--out", str(out), "--quiet").returncode == 0
    table = out / "rheology.csv"
    lines = table.read_text().split("\n", 1)
    table.write_text(lines[0].replace(",span", "") + "\n" + lines[1])
    assert_one_line_error(polylub_cmd("resume", str(out), "--strain", "1.0"), "rheology.csv",
                          "not those of polylub", "start a new run")
