"""LF_DEM text configurations (python/polylub/io/lfdem.py; ../shared/spec/lfdem.md §8.1): the shared benchmark
configuration, the axis map (LF_DEM x flow, y vorticity, z gradient -> polylub x flow, y gradient, z vorticity),
round trips with a Lees-Edwards shift, and one-line errors naming the key."""

import os
import subprocess
import sys

import numpy as np
import pytest

from polylub import io

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
# a copy of ../shared/bench/lfdem/D3N500VF0.55Bidi1.4_0.5Cubic_1.dat (LF_DEM's generator wrote it)
BENCH = os.path.join(ROOT, "tests", "data", "lfdem", "D3N500VF0.55Bidi1.4_0.5Cubic_1.dat")


def test_reads_the_shared_benchmark_configuration():
    f = io.load(BENCH)
    with open(BENCH, encoding="utf-8") as fh:
        lines = fh.read().splitlines()
    keys, vals = lines[0][1:].split(), lines[1][1:].split()
    head = dict(zip(keys, map(float, vals)))
    assert f.n == int(head["np1"] + head["np2"]) == 500
    assert np.sum(f.radii == 1.0) == head["np1"] and np.sum(f.radii == 1.4) == head["np2"]
    assert f.volume_fraction == pytest.approx(head["vf"], rel=1e-12)
    assert list(f.box) == [head["lx"], head["lz"], head["ly"]]
    x, y, z, a = map(float, lines[2].split())
    assert list(f.positions[0]) == [x, z, y] and f.radii[0] == a  # LF_DEM (x, y, z) -> polylub (x, z, y)


def test_round_trip_with_shift(tmp_path):
    rng = np.random.default_rng(1)
    box = np.array([6.0, 7.0, 8.0])
    pos = rng.uniform(0, 1, (20, 3)) * box
    frame = io.Frame(pos, rng.uniform(0.5, 1.0, 20), box, strain=0.37)
    p = tmp_path / "conf.dat"
    io.save(p, frame)
    head = p.read_text().splitlines()[:2]
    h = dict(zip(head[0][1:].split(), map(float, head[1][1:].split())))
    assert (h["lx"], h["ly"], h["lz"]) == (6.0, 8.0, 7.0)
    assert h["dispx"] == pytest.approx((0.37 * 7.0) % 6.0, abs=1e-12)  # δ = γ Ly mod Lx, LF_DEM's s_LE
    back = io.load(p)
    assert back.strain == pytest.approx(h["dispx"] / 7.0, rel=1e-15)  # the reduced strain: the same lattice
    off = io.lattice_offsets(frame.positions, back.positions, box, h["dispx"])
    assert off is not None  # every sphere at a lattice image of itself
    assert np.array_equal(back.radii, frame.radii)


@pytest.mark.parametrize("header,body,key", [
    ("# lx ly lz vf\n# 10 0 10 0.3\n", "1 0 1 1\n", "ly"),
    ("# lx ly lz vf format\n# 10 10 10 0.3 6\n", "1 1 1 1\n", "format"),
    ("# lx ly lz vf radius_in\n# 10 10 10 0.3 2\n", "1 1 1 1\n", "radius_in"),
    ("# lx ly lz vf dispy\n# 10 10 10 0.3 1\n", "1 1 1 1\n", "dispy"),
    ("# lx ly vf\n# 10 10 0.3\n", "1 1 1 1\n", "lz"),
    ("# lx ly lz vf\n# 10 10 10 0.3\n", "1 1 1\n", "line 3"),
    ("# lx ly lz vf\n# 10 10 10 0.3\n", "1 1 1 -1\n", "radius"),
    ("# lx ly lz\n# 10 10\n", "1 1 1 1\n", "header"),
])
def test_bad_files_name_the_key(tmp_path, header, body, key):
    p = tmp_path / "bad.dat"
    p.write_text(header + body)
    with pytest.raises(ValueError, match=f"^{p}: .*{key}|^{p}: {key}"):
        io.load(p)


def test_cli_converts_to_and_from_lfdem(tmp_path):
    rng = np.random.default_rng(2)
    box = np.array([9.0, 9.0, 9.0])
    frame = io.Frame(rng.uniform(0, 9, (10, 3)), np.full(10, 0.7), box, strain=0.1)
    io.save(tmp_path / "a.gsd", frame)
    env = dict(os.environ)
    for src, dst in (("a.gsd", "b.dat"), ("b.dat", "c.xyz")):
        p = subprocess.run([sys.executable, "-m", "polylub", "convert", str(tmp_path / src), str(tmp_path / dst)],
                           capture_output=True, text=True, env=env)
        assert p.returncode == 0, p.stderr
    c = io.load(tmp_path / "c.xyz")
    assert c.n == 10 and np.allclose(c.radii, 0.7)
