"""Exact restart and crash safety of ``polylub run`` / ``polylub resume``.

A run interrupted by SIGINT, or killed with SIGKILL at random moments, and
then resumed, must write the same rheology.csv (byte for byte) and the same
trajectory frames (every chunk bit for bit) as the uninterrupted run; after a
kill every output must be readable.
"""

import json
import os
import signal
import subprocess
import sys
import time

import gsd.fl
import numpy as np
import pytest

from polylub.checkpoint import load_checkpoint
from polylub.table import read_table

from checkpoint_wait import wait_for_checkpoint

CONFIG = """
[system]
n = 100
phi = 0.45
seed = 2
[contact]
friction = 0.5
[run]
strain = {strain}
skip_strain = 0.2
[output]
checkpoint_every = 0.2
trajectory_every = 0.1
progress_every = 0.05
plots = false
"""


def _env():
    return dict(os.environ, OMP_NUM_THREADS="1")


def _cmd(*args):
    return [sys.executable, "-m", "polylub", *args]


# A protocol of every kind (issue 14), 1.2 strain in all: a steady start, a reversal, a stress step (stress
# control: the grid points are reached one step past them) and a two-level rate ramp
PROTOCOL = """
[[protocol]]
kind = "steady"
strain = 0.3
[[protocol]]
kind = "reversal"
strain = 0.3
[[protocol]]
kind = "steady"
stress = -8.0
strain = 0.3
[[protocol]]
kind = "ramp"
shear_rate = [-1.0, -2.0]
levels = 2
strain = 0.15
"""


def _config(tmp_path, strain, protocol=False):
    p = tmp_path / f"c{strain}{'p' if protocol else ''}.toml"
    p.write_text(CONFIG.format(strain=strain) + (PROTOCOL if protocol else ""))
    return p


def _accumulated(meta):
    return meta["acc"]  # the accumulated strain |dγ| of the run at the checkpoint


@pytest.fixture(scope="module", params=["steady", "protocol"])
def reference(tmp_path_factory, request):
    tmp = tmp_path_factory.mktemp("ref")
    cfg = _config(tmp, 1.2, protocol=request.param == "protocol")
    out = tmp / "A"
    p = subprocess.run(_cmd("run", str(cfg), "--out", str(out), "--quiet"), capture_output=True, text=True,
                       env=_env(), timeout=600)
    assert p.returncode == 0, p.stderr
    return cfg, out


def gsd_chunks(path):
    out = []
    with gsd.fl.open(str(path), "r") as f:
        names = f.find_matching_chunk_names("")
        for i in range(f.nframes):
            out.append({n: np.array(f.read_chunk(i, n)) for n in names if f.chunk_exists(i, n)})
    return out


def assert_same_outputs(a, b):
    assert (a / "rheology.csv").read_bytes() == (b / "rheology.csv").read_bytes()
    fa, fb = gsd_chunks(a / "trajectory.gsd"), gsd_chunks(b / "trajectory.gsd")
    assert len(fa) == len(fb) == 13  # strain 0, 0.1, ..., 1.2
    for i, (x, y) in enumerate(zip(fa, fb)):
        assert x.keys() == y.keys(), i
        for k in x:
            assert x[k].dtype == y[k].dtype and np.array_equal(x[k], y[k]), (i, k)
    sa, _ = load_checkpoint(a / "checkpoint" / "state.npz")
    sb, _ = load_checkpoint(b / "checkpoint" / "state.npz")
    for k in ("positions", "angles", "history_i", "history_data"):
        assert np.array_equal(sa[k], sb[k]), k
    ja = json.loads((a / "summary.json").read_text())
    jb = json.loads((b / "summary.json").read_text())
    assert ja["steady"] == jb["steady"] and ja["steps"] == jb["steps"]
    assert jb["timing"]["segments"] > 1


def _wait_for_checkpoint(path, strain, proc, timeout=300):
    return wait_for_checkpoint(path, proc, lambda meta: _accumulated(meta) >= strain - 1e-9, timeout)


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_signal_writes_checkpoint_and_resume_is_bitwise(reference, tmp_path, sig):
    cfg, ref = reference
    out = tmp_path / "B"
    p = subprocess.Popen(_cmd("run", str(cfg), "--out", str(out)), stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, env=_env())
    assert _wait_for_checkpoint(out / "checkpoint" / "state.npz", 0.2, p)
    p.send_signal(sig)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 128 + int(sig), err
    assert "checkpoint written" in err and f"polylub resume {out}" in err and "Traceback" not in err
    _, meta = load_checkpoint(out / "checkpoint" / "state.npz")
    assert 0.2 <= _accumulated(meta) < 1.2  # stopped mid-run, between the regular checkpoints or on one
    t = read_table(out / "rheology.csv")
    assert len(t["step"]) == meta["rows"] and t["step"][-1] == meta["last_step"]
    r = subprocess.run(_cmd("resume", str(out), "--quiet"), capture_output=True, text=True, env=_env(), timeout=600)
    assert r.returncode == 0, r.stderr
    assert_same_outputs(ref, out)


def test_kill9_at_random_moments_loses_at_most_one_interval(reference, tmp_path):
    cfg, ref = reference
    out = tmp_path / "C"
    rng = np.random.default_rng(7)
    started = False
    kills = 0
    for attempt in range(8):
        args = ("resume", str(out), "--quiet") if started else ("run", str(cfg), "--out", str(out), "--quiet")
        p = subprocess.Popen(_cmd(*args), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=_env())
        ck = out / "checkpoint" / "state.npz"
        if not started:
            assert _wait_for_checkpoint(ck, 0.0, p)
            started = True
        time.sleep(float(rng.uniform(0.05, 0.6)))
        if p.poll() is not None:  # finished before the kill
            assert p.returncode == 0, p.stderr.read()
            break
        p.kill()
        p.wait()
        kills += 1
        # every output is readable after the kill, and consistent with the last checkpoint
        _, meta = load_checkpoint(ck)
        t = read_table(out / "rheology.csv")
        assert len(t["step"]) >= meta["rows"]
        with gsd.fl.open(str(out / "trajectory.gsd"), "r") as f:
            assert f.nframes >= meta["frames"]
        # the checkpoint is the state after its last counted row: what follows it (at most one
        # checkpoint interval, still in memory at the kill) is all that is lost
        assert t["strain"][meta["rows"] - 1] == pytest.approx(meta["strain"], abs=1e-10)
    else:
        r = subprocess.run(_cmd("resume", str(out), "--quiet"), capture_output=True, text=True, env=_env(),
                           timeout=600)
        assert r.returncode == 0, r.stderr
    if not (out / "summary.json").exists() or not json.loads((out / "summary.json").read_text())["completed"]:
        r = subprocess.run(_cmd("resume", str(out), "--quiet"), capture_output=True, text=True, env=_env(),
                           timeout=600)
        assert r.returncode == 0, r.stderr
    assert kills >= 1
    assert_same_outputs(ref, out)


def _short_and_long(tmp_path):
    """Runs to 0.4 and to 0.8 strain: their directories."""
    a, b = tmp_path / "short", tmp_path / "long"
    for strain, out in ((0.4, a), (0.8, b)):
        p = subprocess.run(_cmd("run", str(_config(tmp_path, strain)), "--out", str(out), "--quiet"),
                           capture_output=True, text=True, env=_env(), timeout=600)
        assert p.returncode == 0, p.stderr
    return a, b


def test_resume_extends_a_finished_run_exactly(tmp_path):
    """run to 0.4 then resume --strain 0.8 == run to 0.8 (the grid is the same)."""
    a, b = _short_and_long(tmp_path)
    p = subprocess.run(_cmd("resume", str(a), "--strain", "0.8", "--quiet"), capture_output=True, text=True,
                       env=_env(), timeout=600)
    assert p.returncode == 0, p.stderr
    assert (a / "rheology.csv").read_bytes() == (b / "rheology.csv").read_bytes()


#: what polylub's checkpoints lacked before the LF_DEM stiffness law and the [model] section (issue 15)
_NEW_CONTACT_KEYS = ("stiffness_law", "tangential_target", "stiffness_interval", "stiffness_start", "kn_min",
                     "kn_max", "kt_min", "kt_max")


def test_resume_a_checkpoint_of_an_older_version(tmp_path):
    """A checkpoint written before keys were added (no [model] section, no contact.stiffness_law and its keys,
    a run_state of 10 numbers) resumes with those keys at their defaults and continues exactly as a run of
    today would: run to 0.4 (rewritten as the older checkpoint) then resume --strain 0.8 == run to 0.8."""
    a, b = _short_and_long(tmp_path)
    path = a / "checkpoint" / "state.npz"
    with np.load(path, allow_pickle=False) as z:
        arrays = {k: np.array(z[k]) for k in z.files}
    meta = json.loads(str(arrays.pop("meta")))
    del meta["config"]["model"]
    for k in _NEW_CONTACT_KEYS:
        del meta["config"]["contact"][k]
        del meta["params"][k]
    rs = arrays["run_state"]
    assert rs.shape == (17,) and not np.any(rs[9:16])  # the overlap law leaves the lfdem law's numbers at 0
    arrays["run_state"] = np.r_[rs[:9], rs[16:]]
    with open(path, "wb") as f:
        np.savez(f, meta=np.array(json.dumps(meta)), **arrays)
    p = subprocess.run(_cmd("resume", str(a), "--strain", "0.8", "--quiet"), capture_output=True, text=True,
                       env=_env(), timeout=600)
    assert p.returncode == 0, p.stderr
    assert (a / "rheology.csv").read_bytes() == (b / "rheology.csv").read_bytes()


def _legacy(text):
    """rheology.csv text in the schema before the columns resolves, frozen, step_factor (table.py)."""
    from polylub.table import COLUMNS, LEGACY_COLUMNS
    keep = [COLUMNS.index(c) for c in LEGACY_COLUMNS]
    lines = text.splitlines()
    assert lines[0].split(",") == list(COLUMNS)
    return "".join(",".join(line.split(",")[k] for k in keep) + "\n" for line in lines)


def test_resume_a_table_of_the_older_schema(tmp_path):
    """A run whose rheology.csv has the schema before the columns resolves, frozen and step_factor (a campaign
    started with an older polylub) resumes in that schema: run to 0.4 (its table rewritten in the older schema)
    then resume --strain 0.8 gives the 0.8 run's table in the older schema, byte for byte, and its summary has
    the freezes' share from the solves per row and no step-factor means."""
    a, b = _short_and_long(tmp_path)
    table = a / "rheology.csv"
    table.write_text(_legacy(table.read_text()))
    path = a / "checkpoint" / "state.npz"
    with np.load(path, allow_pickle=False) as z:
        arrays = {k: np.array(z[k]) for k in z.files}
    meta = json.loads(str(arrays.pop("meta")))
    assert meta["rheology_bytes"] > table.stat().st_size  # the checkpoint counted the table of today's schema
    meta["rheology_bytes"] = table.stat().st_size
    # and the rows' anchor (the last record, coarsen.py) as the older polylub stored it, without the new fields
    from polylub.rheology import FIELDS
    from polylub.table import ADDED
    names = [name for name, _, _ in FIELDS]
    anchor = meta["coarsen"]["anchor"]
    meta["coarsen"]["anchor"] = [v for k, v in enumerate(anchor) if k >= len(names) or names[k] not in ADDED]
    assert len(meta["coarsen"]["anchor"]) == len(anchor) - len(ADDED)
    with open(path, "wb") as f:
        np.savez(f, meta=np.array(json.dumps(meta)), **arrays)
    p = subprocess.run(_cmd("resume", str(a), "--strain", "0.8", "--quiet"), capture_output=True, text=True,
                       env=_env(), timeout=600)
    assert p.returncode == 0, p.stderr
    assert table.read_text() == _legacy((b / "rheology.csv").read_text())
    c = json.loads((a / "summary.json").read_text())["contacts"]
    assert c["resolves_mean"] is None and c["step_factor_mean"] is None and 0.0 <= c["frozen_share"] < 0.01
    t = read_table(table)
    assert "step_factor" not in t and len(t["step"]) == len(read_table(b / "rheology.csv")["step"])
