"""polylub.io: GSD / LAMMPS data / extended XYZ configurations in the Lees–Edwards box.

Round trips are exact (to 1e-12 of the box) for positions in the orthorhombic
primary box, radii, box lengths, strain (GSD, XYZ; LAMMPS keeps only the
reduced strain δ'/Ly, i.e. the same image lattice), velocities and angular
velocities; the positions stored in each file's tilted cell differ from the
primary-box ones by Lees–Edwards lattice vectors T(nx, ny, nz); GSD files are
valid HOOMD files; corrupt or malformed files raise ValueError naming the file.
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

gsd_hoomd = pytest.importorskip("gsd.hoomd")

from polylub import io  # noqa: E402
from polylub.io._frame import reduced_shift, to_tilted_cell  # noqa: E402
from polylub.io.gsd_io import hoomd_positions  # noqa: E402

BOX = np.array([10.0, 8.0, 6.0])
STRAINS = [0.0, 0.37, -0.8, 3.37, 1.25, 0.625, 10.0 / 8.0 * 7, 1e3 + 0.123, -517.3]  # 0.625: δ = Lx/2


def make_frame(seed=0, n=40, box=BOX, strain=0.37, vel=True, omega=True, radii=(0.5, 0.7), log=None,
               step=None, time=None):
    rng = np.random.default_rng(seed)
    box = np.asarray(box, dtype=float)
    return io.Frame(rng.random((n, 3)) * box, rng.choice(radii, n), box, strain=strain,
                    velocities=rng.normal(size=(n, 3)) if vel else None,
                    omega=rng.normal(size=(n, 3)) if omega else None,
                    step=int(rng.integers(0, 10**6)) if step is None else step,
                    time=float(rng.random() * 100) if time is None else time, log=log or {})


def assert_same_positions(a, b, box, shift, tol=1e-12):
    """a == b to tol·L, except rows at a box face, which may differ by a lattice vector."""
    off = io.lattice_offsets(a, b, box, shift, atol=tol)
    assert off is not None, "not the same periodic configuration"
    moved = np.any(off != 0, axis=1)
    d = np.abs(np.asarray(a) - np.asarray(b))
    assert np.all(d[~moved] <= tol * np.max(box))
    edge = np.minimum(np.asarray(b), np.asarray(box) - np.asarray(b)).min(axis=1)
    assert np.all(edge[moved] <= tol * np.max(box)), "a lattice jump away from the box faces"


def check_round_trip(f, g, exact_strain=True):
    np.testing.assert_array_equal(g.box, f.box)
    np.testing.assert_array_equal(g.radii, f.radii)
    assert_same_positions(g.positions, f.wrapped().positions, f.box, f.shift)
    assert np.all(g.positions >= 0) and np.all(g.positions < f.box)
    if exact_strain:
        assert g.strain == f.strain
    assert g.step == f.step and g.time == f.time
    for name in ("velocities", "omega"):
        if getattr(f, name) is not None:
            np.testing.assert_array_equal(getattr(g, name), getattr(f, name))


# --------------------------------------------------------------------------- round trips

@pytest.mark.parametrize("strain", STRAINS)
@pytest.mark.parametrize("ext", ["gsd", "xyz", "data"])
def test_round_trip(tmp_path, ext, strain):
    f = make_frame(strain=strain)
    p = tmp_path / f"c.{ext}"
    io.save(p, f)
    g = io.load(p)
    check_round_trip(f, g, exact_strain=ext != "data")
    if ext == "data":  # only δ' survives: reduced strain, same LE lattice
        assert -f.box[0] / 2 <= g.strain * f.box[1] < f.box[0] / 2 + 1e-12
        assert abs(g.strain * f.box[1] - f.tilt) <= 1e-12 * f.box[0]
        d = g.shift - f.shift
        assert abs(d - f.box[0] * round(d / f.box[0])) <= 1e-12 * f.box[0]


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(L=st.tuples(*[st.floats(0.5, 50.0)] * 3), strain=st.floats(-1e4, 1e4),
       seed=st.integers(0, 2**31), spread=st.floats(1.0, 5.0))
def test_round_trip_property(tmp_path, L, strain, seed, spread):
    """Any box, any strain, positions also outside the primary box: all formats agree."""
    rng = np.random.default_rng(seed)
    box = np.array(L)
    n = 12
    pos = (rng.random((n, 3)) * spread - (spread - 1) / 2) * box
    f = io.Frame(pos, rng.uniform(0.1, 0.3, n), box, strain=strain, omega=rng.normal(size=(n, 3)))
    for ext in ("gsd", "xyz", "data"):
        p = tmp_path / f"h.{ext}"
        io.save(p, f)
        g = io.load(p)
        check_round_trip(f, g, exact_strain=ext != "data")


@pytest.mark.parametrize("strain", [0.0, 0.625, 0.3])
def test_positions_on_box_faces(tmp_path, strain):
    e = np.nextafter(BOX, 0)
    pos = np.array([[0, 0, 0], e, [0, e[1], 0], [e[0], 0, e[2]], [5.0, 4.0, 3.0], [1e-300, 1e-17, 0]])
    f = io.Frame(pos, np.full(len(pos), 0.5), BOX, strain=strain)
    for ext in ("gsd", "xyz", "data"):
        io.save(tmp_path / f"e.{ext}", f)
        check_round_trip(f, io.load(tmp_path / f"e.{ext}"), exact_strain=ext != "data")


def test_velocities_without_omega_lammps(tmp_path):
    f = make_frame(omega=False)
    io.write_lammps_data(tmp_path / "v.data", f)
    g = io.read_lammps_data(tmp_path / "v.data")
    np.testing.assert_array_equal(g.velocities, f.velocities)
    np.testing.assert_array_equal(g.omega, np.zeros((f.n, 3)))
    h = make_frame(vel=False, omega=False)
    io.write_lammps_data(tmp_path / "n.data", h)
    g = io.read_lammps_data(tmp_path / "n.data")
    assert g.velocities is None and g.omega is None
    assert "Velocities" not in (tmp_path / "n.data").read_text()


def test_log_round_trip(tmp_path):
    n = 30
    log = {"energy": 1.5, "nsteps": 7, "stress": np.arange(9.0).reshape(3, 3),
           "contacts": np.arange(n), "force": np.ones((n, 3)) * 0.25}
    f = make_frame(n=n, log=log)
    io.write_gsd(tmp_path / "l.gsd", f)
    g = io.read_gsd(tmp_path / "l.gsd")
    assert g.log["energy"] == 1.5 and g.log["nsteps"] == 7
    np.testing.assert_array_equal(g.log["stress"], log["stress"])
    np.testing.assert_array_equal(g.log["contacts"], log["contacts"])
    np.testing.assert_array_equal(g.log["force"], log["force"])
    io.write_xyz(tmp_path / "l.xyz", f)
    x = io.read_xyz(tmp_path / "l.xyz")
    assert x.log["energy"] == 1.5 and x.log["nsteps"] == 7
    np.testing.assert_array_equal(x.log["stress"], log["stress"].reshape(-1))
    np.testing.assert_array_equal(x.log["contacts"], log["contacts"])
    np.testing.assert_array_equal(x.log["force"], log["force"])
    with pytest.raises(ValueError, match="reserved"):
        io.write_gsd(tmp_path / "bad.gsd", make_frame(log={"strain": 1.0}))


# --------------------------------------------------------------------------- GSD specifics

@pytest.mark.parametrize("strain", STRAINS)
def test_gsd_is_valid_hoomd(tmp_path, strain):
    f = make_frame(strain=strain, radii=(0.7, 0.5, 1.1))
    p = tmp_path / "h.gsd"
    io.write_gsd(p, f)
    with gsd_hoomd.open(str(p), "r") as traj:
        assert len(traj) == 1
        s = traj[0]
        fl = traj.file
        box = np.asarray(s.configuration.box, dtype=float)
        np.testing.assert_array_equal(box, [*f.box, np.float32(f.tilt / f.box[1]), 0, 0])
        assert abs(box[3]) <= 0.5 * f.box[0] / f.box[1] * (1 + 1e-7)
        assert s.configuration.step == f.step and s.particles.types == ["A", "B", "C"]
        np.testing.assert_array_equal(np.array([0.5, 0.7, 1.1])[s.particles.typeid], f.radii)
        np.testing.assert_allclose(s.particles.diameter, 2 * f.radii, rtol=1e-7)
        np.testing.assert_allclose(s.particles.mass, 4 / 3 * np.pi * f.radii ** 3, rtol=1e-6)
        np.testing.assert_allclose(s.particles.velocity, f.velocities, rtol=1e-6, atol=1e-7)
        assert not fl.chunk_exists(frame=0, name="particles/angmom")
        om = fl.read_chunk(frame=0, name="log/particles/omega")
        assert om.dtype == np.float64 and om.shape == (f.n, 3)
        np.testing.assert_array_equal(om, f.omega)
        assert fl.read_chunk(frame=0, name="log/strain")[0] == f.strain
        assert fl.read_chunk(frame=0, name="log/time")[0] == f.time
        # positions inside HOOMD's centred tilted cell ...
        r = np.asarray(s.particles.position, dtype=float)
        Lx, Ly, Lz, xy = box[:4]
        fx = (r[:, 0] + Lx / 2 - xy * r[:, 1]) / Lx
        fy, fz = (r[:, 1] + Ly / 2) / Ly, (r[:, 2] + Lz / 2) / Lz
        assert all(np.all(q >= 0) and np.all(q < 1) for q in (fx, fy, fz))
        # ... and a lattice translate of the primary-box positions (float32 accuracy)
        off = io.lattice_offsets(r + f.box / 2, f.positions, f.box, f.shift, atol=1e-5)
        assert off is not None and np.all(off[:, 1:] == 0)
    # the same in float64 (no rounding): exact lattice vectors
    r64 = hoomd_positions(f.positions, f.box, f.strain, dtype=np.float64)
    off = io.lattice_offsets(r64 + f.box / 2, f.positions, f.box, f.shift, atol=1e-13)
    assert off is not None and np.all(off[:, 1:] == 0)


def test_gsd_foreign_file_uses_tilt(tmp_path):
    """A GSD file without our log chunks (e.g. from HOOMD): strain from the tilt, float32 positions."""
    p = tmp_path / "foreign.gsd"
    s = gsd_hoomd.Frame()
    s.particles.N = 3
    s.particles.position = np.array([[0.0, 0.0, 0.0], [4.9, -3.9, 2.0], [-4.0, 3.0, -2.9]], dtype=np.float32)
    s.particles.diameter = np.array([1.0, 1.0, 2.0], dtype=np.float32)
    s.configuration.box = [10, 8, 6, 0.25, 0, 0]
    s.configuration.step = 42
    with gsd_hoomd.open(str(p), "w") as t:
        t.append(s)
    g = io.read_gsd(p)
    assert g.strain == 0.25 and g.step == 42 and g.velocities is None and g.omega is None
    np.testing.assert_array_equal(g.radii, [0.5, 0.5, 1.0])
    expect = np.asarray(s.particles.position, dtype=float) + BOX / 2
    assert_same_positions(g.positions, io.wrap_primary(expect, BOX, g.shift)[0], BOX, g.shift)
    assert io.lattice_offsets(g.positions, expect, BOX, g.shift) is not None


def test_gsd_multi_frame_append_truncate(tmp_path):
    p = tmp_path / "traj.gsd"
    frames = [make_frame(seed=k, strain=0.1 * k, step=100 * k, time=k) for k in range(5)]
    io.write_gsd(p, frames[:2])
    for f in frames[2:]:
        io.append_gsd(p, f)
    assert io.gsd_frame_count(p) == 5 == io.frame_count(p)
    for f, g in zip(frames, io.iter_gsd(p)):
        check_round_trip(f, g)
    check_round_trip(frames[1], io.read_gsd(p, 1))
    check_round_trip(frames[3], io.read_gsd(p, -2))
    with pytest.raises(ValueError, match="out of range"):
        io.read_gsd(p, 5)
    io.truncate_gsd(p, 3)
    assert io.gsd_frame_count(p) == 3
    for f, g in zip(frames, io.iter_gsd(p)):
        check_round_trip(f, g)
    io.append_gsd(p, frames[4])  # the truncated file is a valid GSD file to append to
    check_round_trip(frames[4], io.read_gsd(p))
    with pytest.raises(ValueError, match="cannot keep"):
        io.truncate_gsd(p, 9)
    io.truncate_gsd(p, 0)
    assert io.gsd_frame_count(p) == 0
    d = io.info(p)
    assert d["frames"] == 0 and d["n"] is None
    assert "frames:          0" in io.format_info(d)


def test_append_creates_and_frames_without_velocities(tmp_path):
    p = tmp_path / "new.gsd"
    a, b = make_frame(seed=1), make_frame(seed=2, vel=False, omega=False)
    io.append_gsd(p, a)
    io.append_gsd(p, b)
    g = io.read_gsd(p, 1)
    assert g.velocities is None and g.omega is None  # not inherited from frame 0
    check_round_trip(b, g)


# --------------------------------------------------------------------------- tilted cells in the text formats

def _atoms_block(text, n):
    lines = text.splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("Atoms"))
    rows = [line.split() for line in lines[k + 2:k + 2 + n]]
    return np.array([[float(v) for v in r[4:7]] for r in rows])


@pytest.mark.parametrize("strain", STRAINS)
@pytest.mark.parametrize("ext", ["data", "xyz"])
def test_text_positions_are_lattice_translates(tmp_path, ext, strain):
    f = make_frame(strain=strain)
    p = tmp_path / f"t.{ext}"
    io.save(p, f)
    text = p.read_text()
    if ext == "data":
        t = _atoms_block(text, f.n)
        header = [line for line in text.splitlines() if line.endswith("xy xz yz")]
        if strain == 0.0:
            assert not header
            tilt = 0.0
        else:
            tilt = float(header[0].split()[0])
        assert tilt == f.tilt and abs(tilt) <= f.box[0] / 2
    else:
        lines = text.splitlines()
        assert lines[0] == str(f.n)
        lat = lines[1].split('Lattice="')[1].split('"')[0].split()
        np.testing.assert_array_equal(np.array(lat, float).reshape(3, 3),
                                      [[f.box[0], 0, 0], [f.tilt, f.box[1], 0], [0, 0, f.box[2]]])
        assert f"strain={f.strain!r}" in lines[1] and 'pbc="T T T"' in lines[1]
        t = np.array([[float(v) for v in line.split()[1:4]] for line in lines[2:2 + f.n]])
        tilt = f.tilt
    s = t[:, 0] - tilt * t[:, 1] / f.box[1]
    assert np.all(s >= -1e-12) and np.all(s < f.box[0] * (1 + 1e-12))
    off = io.lattice_offsets(t, f.positions, f.box, f.shift, atol=1e-13)
    assert off is not None
    np.testing.assert_array_equal(t[:, 1:], f.positions[:, 1:])  # only x moves (ny = nz = 0)
    np.testing.assert_allclose(to_tilted_cell(f.positions, f.box, tilt), t, rtol=0, atol=0)


def test_strain_ambiguity(tmp_path):
    """γ and γ + m·Lx/Ly are the same lattice; GSD/XYZ keep γ, LAMMPS gives δ'/Ly."""
    m = 7
    a, b = make_frame(strain=0.3), make_frame(strain=0.3 + m * BOX[0] / BOX[1])
    assert abs(a.tilt - b.tilt) < 1e-12
    for ext in ("gsd", "xyz"):
        io.save(tmp_path / f"a.{ext}", a)
        io.save(tmp_path / f"b.{ext}", b)
        assert io.load(tmp_path / f"a.{ext}").strain == a.strain
        assert io.load(tmp_path / f"b.{ext}").strain == b.strain
    io.save(tmp_path / "b.data", b)
    g = io.load(tmp_path / "b.data")
    assert abs(g.strain - 0.3) < 1e-12
    assert abs(reduced_shift(g.strain, BOX) - b.shift) < 1e-12


def test_types_by_radius():
    names, ids = io.radius_types([0.7, 0.5, 0.7, 1.0])
    assert names == ["A", "B", "C"] and ids.tolist() == [1, 0, 1, 2]
    names, ids = io.radius_types(np.linspace(0.5, 1.0, 27))
    assert names == ["S"] and not ids.any()


# --------------------------------------------------------------------------- LAMMPS data as LAMMPS writes it

LAMMPS_FIXTURE = """LAMMPS data file via write_data, version 22 Jul 2025, timestep = 1200, units = lj

3 atoms
2 atom types
0 bonds   # an extra header count, ignored

-1 9 xlo xhi
0.5 8.5 ylo yhi
0 6 zlo zhi
-2.5 0 0 xy xz yz

# a comment line

Atoms # sphere

3 2 1.4 1 8.0 8.25 3.0 0 -1 2
1 1 1 1 -1.5 1.0 0.5 1 0 0
2 1 1 1.9098593171027443 5.0 4.5 5.75 0 0 -1

Velocities

2 0.5 0 0 0 0 1
1 1 2 3 4 5 6   # trailing comment
3 -1 0 0 0 0 0
"""


def test_read_lammps_write_data_fixture(tmp_path):
    p = tmp_path / "lmp.data"
    p.write_text(LAMMPS_FIXTURE)
    g = io.read_lammps_data(p)
    L = np.array([10.0, 8.0, 6.0])
    np.testing.assert_array_equal(g.box, L)
    assert g.strain == -2.5 / 8.0 and g.step == 1200
    np.testing.assert_array_equal(g.radii, [0.5, 0.5, 0.7])
    # ID order; relative to (xlo, ylo, zlo) = (-1, 0.5, 0); then into [0, L) with δ = -2.5 mod 10 = 7.5
    rel = np.array([[-0.5, 0.5, 0.5], [6.0, 4.0, 5.75], [9.0, 7.75, 3.0]])
    expect = rel.copy()
    expect[0, 0] += 10.0  # x = -0.5 → 9.5 (same row: an x translation)
    np.testing.assert_allclose(g.positions, expect, atol=1e-14)
    assert io.lattice_offsets(g.positions, rel, L, 7.5) is not None
    np.testing.assert_array_equal(g.velocities, [[1, 2, 3], [0.5, 0, 0], [-1, 0, 0]])
    np.testing.assert_array_equal(g.omega, [[4, 5, 6], [0, 0, 1], [0, 0, 0]])
    no_flags = "\n".join(" ".join(line.split()[:7]) if line[:2] in ("3 ", "1 ", "2 ") and len(line.split()) == 10
                         else line for line in LAMMPS_FIXTURE.splitlines())
    p.write_text(no_flags)
    np.testing.assert_array_equal(io.read_lammps_data(p).positions, g.positions)


def _lammps_or_skip():
    try:
        import lammps
        lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    except Exception as exc:  # the module or liblammps (libmpi) cannot be loaded
        pytest.skip(f"LAMMPS python module unavailable: {exc!r}")
    return lmp


@pytest.mark.parametrize("strain", [0.0, 0.37, 3.37, -0.8])
def test_lammps_reads_our_file(tmp_path, strain):
    lmp = _lammps_or_skip()
    try:
        f = make_frame(n=60, strain=strain, radii=(0.5, 0.7, 1.3))
        src, dst = tmp_path / "ours.data", tmp_path / "lammps.data"
        io.write_lammps_data(src, f)
        for cmd in ("units lj", "atom_style sphere", "boundary p p p", f"read_data {src}",
                    f"write_data {dst}"):
            lmp.command(cmd)
        assert lmp.get_natoms() == f.n
        mass = np.array([lmp.extract_atom("rmass")[i] for i in range(f.n)])
        ids = np.array([lmp.extract_atom("id")[i] for i in range(f.n)])
        np.testing.assert_allclose(mass, 4 / 3 * np.pi * f.radii[ids - 1] ** 3, rtol=1e-14)
    finally:
        lmp.close()
    g = io.read_lammps_data(dst)
    np.testing.assert_array_equal(g.box, f.box)
    np.testing.assert_array_equal(g.radii, f.radii)
    assert abs(g.strain * f.box[1] - f.tilt) <= 1e-12 * f.box[0]
    assert_same_positions(g.positions, f.positions, f.box, f.shift, tol=1e-10)
    np.testing.assert_allclose(g.velocities, f.velocities, rtol=0, atol=1e-12)
    np.testing.assert_allclose(g.omega, f.omega, rtol=0, atol=1e-12)


# --------------------------------------------------------------------------- errors

def _msg(excinfo, path):
    assert str(path) in str(excinfo.value)


def test_corrupt_gsd(tmp_path):
    good = tmp_path / "good.gsd"
    io.write_gsd(good, [make_frame(seed=k) for k in range(3)])
    data = good.read_bytes()
    cases = {"trunc.gsd": data[: len(data) // 2], "garbage.gsd": os.urandom(512), "empty.gsd": b"",
             "head.gsd": data[:100]}
    for name, content in cases.items():
        p = tmp_path / name
        p.write_bytes(content)
        for fn in (io.read_gsd, io.gsd_frame_count, io.load, io.info, lambda q: list(io.iter_gsd(q)),
                   lambda q: io.truncate_gsd(q, 0), lambda q: io.append_gsd(q, make_frame())):
            with pytest.raises(ValueError) as e:
                fn(p)
            _msg(e, p)
    with pytest.raises(ValueError, match="no such file"):
        io.read_gsd(tmp_path / "missing.gsd")


def test_malformed_lammps(tmp_path):
    good = tmp_path / "g.data"
    io.write_lammps_data(good, make_frame(n=4))
    text = good.read_text().splitlines()
    k = text.index("Atoms # sphere")
    variants = {
        "missing_atom_line.data": text[:k + 2] + text[k + 3:],
        "no_atoms_section.data": text[:k],
        "no_atoms_count.data": [line for line in text if not line.endswith(" atoms")],
        "bad_columns.data": text[:k + 2] + [text[k + 2] + " 7"] + text[k + 3:],
        "bad_number.data": text[:k + 2] + [" ".join(text[k + 2].split()[:3] + ["x"] + text[k + 2].split()[4:])]
        + text[k + 3:],
        "bad_style.data": text[:k] + ["Atoms # atomic"] + text[k + 1:],
        "no_box.data": [line for line in text if not line.endswith("ylo yhi")],
        "junk_line.data": text[:k] + ["Frobnicate"] + text[k:],
    }
    for name, lines in variants.items():
        p = tmp_path / name
        p.write_text("\n".join(lines) + "\n")
        with pytest.raises(ValueError) as e:
            io.read_lammps_data(p)
        _msg(e, p)
    p = tmp_path / "missing_atom_line.data"
    with pytest.raises(ValueError, match=r"missing_atom_line\.data:\d+: Atoms section has 3 of 4 lines"):
        io.read_lammps_data(p)
    (tmp_path / "bin.data").write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(ValueError, match="bin.data"):
        io.load(tmp_path / "bin.data")


def test_malformed_xyz(tmp_path):
    good = tmp_path / "g.xyz"
    io.write_xyz(good, make_frame(n=4))
    lines = good.read_text().splitlines()
    variants = {"trunc.xyz": lines[:-1], "nolattice.xyz": [lines[0], 'Properties=species:S:1:pos:R:3', *lines[2:]],
                "count.xyz": ["x", *lines[1:]], "cols.xyz": lines[:3] + [lines[3] + " 1"] + lines[4:]}
    for name, content in variants.items():
        p = tmp_path / name
        p.write_text("\n".join(content) + "\n")
        with pytest.raises(ValueError) as e:
            io.read_xyz(p)
        _msg(e, p)


def test_unknown_extension(tmp_path):
    for fn in (io.load, io.info, lambda q: io.save(q, make_frame())):
        with pytest.raises(ValueError, match=r"conf\.pdb.*unknown file extension"):
            fn(tmp_path / "conf.pdb")
    with pytest.raises(ValueError, match="unknown file extension"):
        io.convert(tmp_path / "a.gsd", tmp_path / "b.txt")


def test_frame_validation():
    with pytest.raises(ValueError, match="radii"):
        io.Frame(np.zeros((2, 3)), [1.0], BOX)
    with pytest.raises(ValueError, match="box"):
        io.Frame(np.zeros((2, 3)), [1.0, 1.0], [1, 0, 1])
    with pytest.raises(ValueError, match="strain"):
        io.Frame(np.zeros((2, 3)), [1.0, 1.0], BOX, strain=math.inf)
    with pytest.raises(ValueError, match="velocities"):
        io.Frame(np.zeros((2, 3)), [1.0, 1.0], BOX, velocities=np.zeros((3, 3)))


# --------------------------------------------------------------------------- atomic writes, convert, info

def test_atomic_writes_leave_no_temp_and_keep_old_on_failure(tmp_path):
    f = make_frame()
    for ext in ("gsd", "xyz", "data"):
        p = tmp_path / f"a.{ext}"
        io.save(p, f)
        before = p.read_bytes()
        with pytest.raises((ValueError, TypeError)):
            io.save(p, "not a frame")
        assert p.read_bytes() == before
    bad = make_frame(log={"strain": 2.0})
    with pytest.raises(ValueError):
        io.write_gsd(tmp_path / "a.gsd", bad)
    with pytest.raises(ValueError):
        io.append_gsd(tmp_path / "a.gsd", bad)
    assert io.gsd_frame_count(tmp_path / "a.gsd") == 1
    assert sorted(os.listdir(tmp_path)) == ["a.data", "a.gsd", "a.xyz"]


def test_convert_chain_and_info(tmp_path):
    frames = [make_frame(seed=k, strain=0.2 * k + 0.1, step=10 * k, time=0.5 * k,
                         log={"energy": float(k), "z": np.arange(40)}) for k in range(3)]
    io.write_gsd(tmp_path / "t.gsd", frames)
    assert io.convert(tmp_path / "t.gsd", tmp_path / "t.xyz", index=None) == 3
    assert io.frame_count(tmp_path / "t.xyz") == 3
    io.convert(tmp_path / "t.xyz", tmp_path / "t.data", index=1)
    io.convert(tmp_path / "t.data", tmp_path / "back.gsd")
    g = io.load(tmp_path / "back.gsd")
    check_round_trip(frames[1], g, exact_strain=False)
    with pytest.raises(ValueError, match="one frame"):
        io.convert(tmp_path / "t.gsd", tmp_path / "all.data", index=None)
    for path in (tmp_path / "t.gsd", tmp_path / "t.xyz"):
        d = io.info(path)
        assert d["frames"] == 3 and d["n"] == 40
        assert d["strain"] == [frames[0].strain, frames[2].strain]
        assert d["step"] == [0, 20] and d["time"] == [0.0, 1.0]
        assert d["radius_min"] == 0.5 and d["radius_max"] == 0.7 and d["radius_distinct"] == 2
        assert d["box"] == BOX.tolist() and d["velocities"] and d["omega"]
        assert d["log_scalars"] == ["energy"] and d["log_per_particle"] == ["z"]
        assert abs(d["volume_fraction"] - frames[2].volume_fraction) < 1e-15
        text = io.format_info(d)
        assert "frames:          3" in text and "strain:" in text and "energy" in text
    d = io.info(tmp_path / "t.data")
    assert d["format"] == "lammps" and d["frames"] == 1 and d["step"] == [10, 10]
