"""pair_style polylub (LAMMPS plugin, lammps/): tests through the lammps module.

(a) two-body forces, torques and stresslets against polylub.pair_lubrication
    (to 1e-12), for every order, with the gap floor and the cutoff;
(b) a 200-sphere lognormal polydisperse periodic cloud: total force zero to
    round-off, every atom against a pairwise polylub sum with minimum images;
(c) identical results for newton on/off, 1 and 2 MPI ranks, 1 and 2 OpenMP
    threads (polylub/omp, bit for bit);
(d) fix deform xy erate remap v: streaming velocity and fluid spin γ̇/2, the
    affine pair for several box lengths, across the periodic boundary, and
    the one-body drag that vanishes for affine motion;
(e) the stresslet virial: compute stress/atom and compute pressure;
(f) loading by `plugin load` and by LAMMPS_PLUGIN_PATH (the errors: test_lammps_plugin_errors.py);
(g) a sheared N = 500 bidisperse suspension with gran/hooke contacts run for
    5,000 steps.
The side-by-side with lubricate/poly is tests/test_lammps_plugin_vs_lubricate_poly.py.

Everything skips, with the reason, only if the lammps module cannot be
imported; a missing plugin is built (cmake) on first use.
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(REPO, "lammps", "python"))

import polylub_lammps as pl  # noqa: E402
from lammps_pairs import _f, _random_pairs, _reference, _rel, _run_pairs, _set_gaps, _sym6  # noqa: E402

pytestmark = pytest.mark.skipif(pl.import_lammps() is None,
                                reason="LAMMPS unavailable: " + pl.why_unavailable())

import polylub  # noqa: E402


# --------------------------------------------------------------------------
# (a) many isolated pairs in one box (the harness: tests/lammps_pairs.py; the other forms:
#     tests/test_lammps_plugin_forms.py)
# --------------------------------------------------------------------------

@pytest.mark.parametrize("order", ["leading", "log", "full"])
def test_two_body_matches_polylub(order):
    rng = np.random.default_rng({"leading": 1, "log": 2, "full": 3}[order])
    pairs = _random_pairs(rng, 24)
    # a few at and below the floor, in contact and overlapping
    _set_gaps(pairs, (1e-3, 2e-4, 0.0, -0.01))
    mu, h_min, h_max = 0.73, 1e-3, 1.0 if order != "leading" else 1.5
    got = _run_pairs(pairs, f"pair_style polylub {mu} {h_min} {h_max} order {order}")
    ref = _reference(got["pairs"], order, h_min, mu=mu)
    worst = 0.0
    for k in range(len(pairs)):
        for lab, g, w in (("F1", got["F"][2 * k], ref.F1[k]), ("F2", got["F"][2 * k + 1], ref.F2[k]),
                          ("T1", got["T"][2 * k], ref.T1[k]), ("T2", got["T"][2 * k + 1], ref.T2[k])):
            e = _rel(g, w)
            worst = max(worst, e)
            assert e < 1e-12, (k, lab, g, w)
        # F2 = -F1 exactly
        assert np.array_equal(got["F"][2 * k + 1], -got["F"][2 * k])
        # stress/atom (virial only) reports +S_i
        for q, Sref in ((0, ref.S1[k]), (1, ref.S2[k])):
            assert _rel(got["S"][2 * k + q], _sym6(Sref), 1e-300) < 1e-12, (k, q)
    # compute pressure: P = -(1/V) sum S
    Ssum = _sym6(ref.S1.sum(axis=0) + ref.S2.sum(axis=0))
    assert _rel(got["P"] * got["vol"], -Ssum) < 1e-12
    assert worst < 1e-12


def test_two_body_shift_regularization_matches_polylub():
    """regularization shift: the plugin evaluates the scalars at max(xi, 0) + h_min, as the pair API and the
    engine do (include/polylub/pair.hpp, regularized_gap); it differs from the floor."""
    rng = np.random.default_rng(11)
    pairs = _random_pairs(rng, 12)
    _set_gaps(pairs, (5e-3, 0.0, -0.01))
    got = _run_pairs(pairs, "pair_style polylub 1.0 0.01 1.0 regularization shift")
    ref = _reference(got["pairs"], "log", 1e-2, regularization="shift")
    floor = _reference(got["pairs"], "log", 1e-2)
    for k in range(len(pairs)):
        assert _rel(got["F"][2 * k], ref.F1[k]) < 1e-12 and _rel(got["T"][2 * k + 1], ref.T2[k]) < 1e-12, k
        assert _rel(got["S"][2 * k], _sym6(ref.S1[k])) < 1e-12, k
    assert _rel(ref.F1[0], floor.F1[0]) > 0.1  # xi = 5e-3: shifted to 0.015, floored to 0.01


def test_two_body_in_contact_off_matches_polylub():
    """in_contact off: touching and overlapping pairs carry no lubrication, as in the pair API and the engine
    (include/polylub/pair.hpp, carries_lubrication); the others are unchanged."""
    rng = np.random.default_rng(12)
    pairs = _random_pairs(rng, 10)
    _set_gaps(pairs, (-0.01, -1e-4, 2e-3))
    got = _run_pairs(pairs, "pair_style polylub 1.0 0.001 1.0 in_contact off")
    ref = _reference(got["pairs"], "log", 1e-3, in_contact="off")
    frozen = _reference(got["pairs"], "log", 1e-3)
    for k in range(len(pairs)):
        assert np.allclose(got["F"][2 * k], ref.F1[k], rtol=1e-12, atol=1e-300), k
        assert np.allclose(got["T"][2 * k + 1], ref.T2[k], rtol=1e-12, atol=1e-300), k
    assert not np.any(ref.F1[:2]) and not np.any(ref.S1[:2])  # overlapping: nothing
    assert np.linalg.norm(frozen.F1[0]) > 0 and _rel(ref.F1[2], frozen.F1[2]) == 0.0  # open: the same


def test_two_body_cutoff_and_strain_correction_without_flow():
    """Beyond h_max nothing acts; strain_correction without fix deform (E = 0)
    changes nothing."""
    rng = np.random.default_rng(7)
    pairs = _random_pairs(rng, 4, gaps=[0.49, 0.51, 0.3, 0.02])
    got = _run_pairs(pairs, "pair_style polylub 1.0 0.001 0.5 strain_correction yes")
    assert np.any(got["F"][0] != 0) and np.all(got["F"][2:4] == 0) and np.all(got["T"][2:4] == 0)
    ref = _reference(got["pairs"], "log", 1e-3, strain_correction=True)
    for k in (0, 2, 3):
        assert _rel(got["F"][2 * k], ref.F1[k]) < 1e-12
        assert _rel(got["T"][2 * k + 1], ref.T2[k]) < 1e-12


def test_newton_off_two_body_same():
    rng = np.random.default_rng(11)
    pairs = _random_pairs(rng, 6)
    on = _run_pairs(pairs, "pair_style polylub 1.0 0.001 1.0", newton="on")
    off = _run_pairs(pairs, "pair_style polylub 1.0 0.001 1.0", newton="off")
    for k in ("F", "T", "S"):
        assert _rel(off[k], on[k]) < 1e-14


# --------------------------------------------------------------------------
# (b) polydisperse cloud
# --------------------------------------------------------------------------

def _cloud(n=200, sigma=0.3, phi=0.35, seed=5):
    x, r, box = pl.lognormal_packing(n, sigma, phi, seed)
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(n, 3)); w = rng.normal(size=(n, 3))
    return x, r, box, v, w


def _run_cloud(x, r, box, v, w, tmp_path, style="pair_style polylub 1.0 0.001 1.0", newton="on"):
    data = pl.write_data(os.path.join(tmp_path, "cloud.data"), x, r, box)
    lmp = pl.new_lammps()
    try:
        for c in ["units lj", "atom_style sphere", "atom_modify map array", f"newton {newton}",
                  "comm_modify vel yes", "boundary p p p", f"read_data {data}", style,
                  "pair_coeff * *", "neighbor 0.3 bin"]:
            lmp.command(c)
        pl.set_state(lmp, v=v, omega=w)
        lmp.command("run 0 post no")
        return pl.gather(lmp, "f"), pl.gather(lmp, "torque")
    finally:
        lmp.close()


def _cloud_reference(x, r, box, v, w, h_min=1e-3, h_max=1.0, order="log"):
    n = len(r)
    d = x[None, :, :] - x[:, None, :]
    d -= box * np.round(d / box)
    R = np.linalg.norm(d, axis=2)
    S = r[:, None] + r[None, :]
    xi = 2 * (R - S) / S
    i, j = np.nonzero(np.triu(xi < h_max, 1))
    res = polylub.pair_lubrication(np.zeros((len(i), 3)), d[i, j], r[i], r[j], v[i], v[j], w[i], w[j],
                                   order=order, h_min=h_min, pair_only=True)
    F = np.zeros((n, 3)); T = np.zeros((n, 3))
    np.add.at(F, i, res.F1); np.add.at(F, j, res.F2)
    np.add.at(T, i, res.T1); np.add.at(T, j, res.T2)
    return F, T, len(i)


@pytest.mark.parametrize("order,newton", [("log", "on"), ("log", "off"), ("full", "off")])
def test_polydisperse_cloud_momentum_and_reference(tmp_path, order, newton):
    """At order full the simplified kernel is not symmetric under 1 <-> 2, so
    the plugin orders each pair by atom ID: with newton off (each periodic
    ghost pair evaluated from both sides) momentum is still conserved."""
    x, r, box, v, w = _cloud()
    assert r.max() / r.min() > 2.0                      # really polydisperse
    F, T = _run_cloud(x, r, box, v, w, str(tmp_path), newton=newton,
                      style=f"pair_style polylub 1.0 0.001 1.0 order {order}")
    Fr, Tr, npairs = _cloud_reference(x, r, box, v, w, order=order)
    assert npairs > 300
    scale = np.abs(F).sum()
    assert np.linalg.norm(F.sum(axis=0)) < 1e-14 * scale, F.sum(axis=0)
    fs, ts = np.abs(Fr).max(), np.abs(Tr).max()
    assert np.abs(F - Fr).max() < 1e-12 * fs
    assert np.abs(T - Tr).max() < 1e-12 * ts


def test_trimmed_list_follows_rebuilds(tmp_path):
    """The plugin trims LAMMPS's neighbour list by the actual radii after each
    rebuild.  Two halves of the cloud are driven through each other at fixed
    velocities (fix move: v stays what the forces were computed with), with
    many list rebuilds; the forces of the last step equal those of a fresh
    evaluation (run 0 rebuilds everything) of the same state."""
    x, r, box, v, w = _cloud(seed=9)
    data = pl.write_data(os.path.join(str(tmp_path), "cloud.data"), x, r, box)
    lmp = pl.new_lammps()
    try:
        for c in ["units lj", "atom_style sphere", "atom_modify map array", "newton on",
                  "comm_modify vel yes", "boundary p p p", f"read_data {data}",
                  "pair_style polylub 1.0 0.01 1.0", "pair_coeff * *", "neighbor 0.2 bin",
                  "neigh_modify delay 0 every 1 check yes",
                  "variable odd atom id%2", "group odd variable odd",
                  "group even subtract all odd",
                  "fix 1 odd move linear 1.0 0.3 0.0", "fix 2 even move linear -1.0 0.0 -0.4",
                  "timestep 2e-3"]:
            lmp.command(c)
        lmp.command("run 300 post no")
        F1 = pl.gather(lmp, "f"); T1 = pl.gather(lmp, "torque")
        lmp.command("run 0 post no")
        F2 = pl.gather(lmp, "f"); T2 = pl.gather(lmp, "torque")
    finally:
        lmp.close()
    assert np.abs(F2).max() > 0
    assert np.abs(F1 - F2).max() <= 1e-12 * np.abs(F2).max()
    assert np.abs(T1 - T2).max() <= 1e-12 * np.abs(T2).max()


# --------------------------------------------------------------------------
# (c) newton on/off, MPI ranks, OpenMP threads: the sheared N = 500 system
# --------------------------------------------------------------------------

SHEAR_IN = """
${package}
units           lj
atom_style      sphere
boundary        p p p
newton          ${newton}
comm_modify     mode single vel yes
read_data       ${data}
${load}
pair_style      hybrid/overlay ${style} 1.0 0.002 1.0 drag yes gran/hooke 1.0e4 0.0 0.0 0.0 0.0 0
pair_coeff      * * ${style}
pair_coeff      * * gran/hooke
neighbor        0.3 bin
neigh_modify    delay 0 every 1 check yes
variable        vtop equal 0.1*ly
velocity        all ramp vx 0.0 ${vtop} y $(ylo) $(yhi) sum no units box
set             group all omega 0 0 -0.05
timestep        5e-4
fix             1 all nve/sphere
fix             2 all deform 1 xy erate 0.1 remap v flip yes
compute         s all stress/atom NULL virial
compute         p all pressure NULL pair
variable        eta equal -c_p[4]/0.1
thermo_style    custom step c_p[4] v_eta
thermo          ${nsteps}
dump            d all custom ${nsteps} ${dump} id fx fy fz tqx tqy tqz c_s[1] c_s[2] c_s[3] c_s[4] c_s[5] c_s[6]
dump_modify     d sort id format float %.17g
run             ${nsteps}
print           "PRESSURE $(c_p[1]:%.17g) $(c_p[2]:%.17g) $(c_p[3]:%.17g) $(c_p[4]:%.17g) $(c_p[5]:%.17g) $(c_p[6]:%.17g)"
"""


def _shear_run(tmp_path, tag, newton="on", ranks=1, threads=1, style="polylub", nsteps=20,
               use_path=False, suffix_omp=False):
    inp = os.path.join(tmp_path, "in.shear")
    with open(inp, "w") as fh:
        fh.write(SHEAR_IN)
    dump = os.path.join(tmp_path, f"dump.{tag}")
    load = "" if use_path else f"plugin load {pl.ensure_plugin()}"
    package = f"package omp {threads}" if style.endswith("/omp") else ""
    log = os.path.join(tmp_path, f"log.{tag}")
    args = [pl.lmp_executable(), "-in", inp, "-log", log, "-nocite", "-screen", "none",
            "-var", "newton", newton, "-var", "data", pl.bench_file("data.noov_N500"),
            "-var", "style", style, "-var", "nsteps", str(nsteps), "-var", "dump", dump,
            "-var", "load", load, "-var", "package", package]
    if suffix_omp:   # every style with an /omp variant uses it: hybrid/overlay/omp, gran/hooke/omp
        args += ["-sf", "omp", "-pk", "omp", str(threads)]
    if ranks > 1:
        args = [pl.mpiexec(), "-n", str(ranks)] + args
    env = pl.subprocess_env(omp_threads=threads, plugin_path=use_path)
    p = subprocess.run(args, env=env, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        txt = open(log).read()[-3000:] if os.path.exists(log) else ""
        raise AssertionError(f"lmp failed ({p.returncode}):\n{txt}\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")
    d = pl.read_dump(dump)
    line = [l for l in open(log).read().splitlines() if l.startswith("PRESSURE ")][-1]
    d["pressure"] = np.array([float(t) for t in line.split()[1:]])
    return d


def _cols(d, names):
    return np.stack([d[c] for c in names], axis=1)


FT = ["fx", "fy", "fz", "tqx", "tqy", "tqz"]
SC = [f"c_s[{k}]" for k in range(1, 7)]


@pytest.fixture(scope="module")
def shear_reference(tmp_path_factory):
    return _shear_run(str(tmp_path_factory.mktemp("shear")), "ref")


def _assert_close(a, b, tol):
    for names in (FT[:3], FT[3:], SC):
        x, y = _cols(a, names), _cols(b, names)
        assert np.abs(x - y).max() <= tol * np.abs(y).max(), (names, np.abs(x - y).max(), np.abs(y).max())
    # the global pressure tensor (stresslet + contact virial, compute pressure)
    assert np.abs(a["pressure"] - b["pressure"]).max() <= tol * np.abs(b["pressure"]).max()


def test_newton_off_matches_newton_on(shear_reference, tmp_path):
    d = _shear_run(str(tmp_path), "off", newton="off")
    assert np.array_equal(d["id"], shear_reference["id"])
    _assert_close(d, shear_reference, 1e-12)


@pytest.mark.parametrize("newton", ["on", "off"])
def test_two_mpi_ranks_match_one(shear_reference, tmp_path, newton):
    d = _shear_run(str(tmp_path), "mpi" + newton, newton=newton, ranks=2)
    assert len(d["id"]) == 500
    _assert_close(d, shear_reference, 1e-12)


def test_omp_threads_bit_for_bit(shear_reference, tmp_path):
    d1 = _shear_run(str(tmp_path), "omp1", style="polylub/omp", threads=1)
    d2 = _shear_run(str(tmp_path), "omp2", style="polylub/omp", threads=2)
    for c in FT + SC + ["pressure"]:
        assert np.array_equal(d1[c], shear_reference[c]), c
        assert np.array_equal(d2[c], shear_reference[c]), c


def test_suffix_omp_with_other_omp_styles(shear_reference, tmp_path):
    """-sf omp: polylub/omp next to gran/hooke/omp and hybrid/overlay/omp (whose
    per-thread force arrays the OPENMP package reduces): nothing is lost."""
    d = _shear_run(str(tmp_path), "sf", threads=2, suffix_omp=True)
    _assert_close(d, shear_reference, 1e-12)


def test_plugin_path_loading(shear_reference, tmp_path):
    """LAMMPS_PLUGIN_PATH=lammps/build loads polylubplugin.so at start-up."""
    d = _shear_run(str(tmp_path), "path", use_path=True)
    for c in FT:
        assert np.array_equal(d[c], shear_reference[c]), c


# --------------------------------------------------------------------------
# (d) fix deform xy erate remap v
# --------------------------------------------------------------------------

def _deform_run(pairs, L, gdot, style, extra=(), steps=1):
    """Pairs at given absolute positions in a periodic prism [-L/2, L/2]^3
    under fix deform xy erate gdot remap v; one step without an integrator
    (x, v, omega stay as set) and its forces."""
    lmp = pl.new_lammps()
    try:
        h = L / 2
        for c in ["units lj", "atom_style sphere", "atom_modify map array", "newton on",
                  "comm_modify vel yes", "boundary p p p",
                  f"region box prism {-h} {h} {-h} {h} {-h} {h} 0 0 0 units box",
                  "create_box 1 box"]:
            lmp.command(c)
        X = []; V = []; W = []
        for p in pairs:
            for q, r in (("1", p["a"]), ("2", p["b"])):
                x = p["x" + q]
                lmp.command(f"create_atoms 1 single {_f(x[0])} {_f(x[1])} {_f(x[2])} units box")
                lmp.command(f"set atom {len(X) + 1} diameter {_f(2 * r)}")
                X.append(x); V.append(p["U" + q]); W.append(p["w" + q])
        lmp.command("set type 1 density 1.0")
        lmp.command(style)
        lmp.command("pair_coeff * *")
        lmp.command("neighbor 0.3 bin")
        for c in extra:
            lmp.command(c)
        lmp.command(f"fix d all deform 1 xy erate {_f(gdot)} remap v")
        lmp.command("timestep 1e-12")
        pl.set_state(lmp, v=np.array(V), omega=np.array(W))
        Xl = pl.gather(lmp, "x")
        lmp.command(f"run {steps} post no")
        return dict(F=pl.gather(lmp, "f"), T=pl.gather(lmp, "torque"), x=Xl,
                    ylo=lmp.extract_box()[0][1])
    finally:
        lmp.close()


def _affine_pair(a, b, nvec, gap, gdot, ylo, centre=(0.3, -0.2, 0.1)):
    """Both spheres translate with the streaming velocity of LAMMPS's imposed
    flow, v = gdot*(y - ylo) e_x, and spin with the fluid, omega = -gdot/2 e_z."""
    nvec = np.asarray(nvec, float); nvec /= np.linalg.norm(nvec)
    x1 = np.asarray(centre, float)
    x2 = x1 + (a + b + gap) * nvec
    U = lambda x: np.array([gdot * (x[1] - ylo), 0.0, 0.0])  # noqa: E731
    Om = np.array([0.0, 0.0, -0.5 * gdot])
    return dict(a=a, b=b, x1=x1, x2=x2, U1=U(x1), U2=U(x2), w1=Om, w2=Om)


def _shear_E_Omega(gdot):
    E = np.zeros((3, 3)); E[0, 1] = E[1, 0] = 0.5 * gdot
    return E, np.array([0.0, 0.0, -0.5 * gdot])


@pytest.mark.parametrize("strain_correction", ["no", "yes"])
def test_affine_pair_independent_of_box_length(strain_correction):
    gdot = 0.3
    E, Om = _shear_E_Omega(gdot)
    dirs = [[1, 0, 0], [1, 1, 0], [0.3, -0.8, 0.5], [0, 0, 1]]
    results = []
    for L in (12.0, 24.0, 60.0):
        ylo = -L / 2
        pairs = [_affine_pair(1.0, 1.4, d, 0.02, gdot, ylo) for d in dirs]
        res = []
        for p in pairs:
            r = _deform_run([p], L, gdot, f"pair_style polylub 1.0 0.001 1.0 strain_correction {strain_correction}")
            ref = polylub.pair_lubrication(r["x"][0], r["x"][1], p["a"], p["b"], p["U1"], p["U2"],
                                           p["w1"], p["w2"], E=E, Omega=Om, h_min=1e-3,
                                           strain_correction=strain_correction == "yes", pair_only=True)
            scale = max(np.linalg.norm(ref.F1), 1e-300)
            assert np.linalg.norm(r["F"][0] - ref.F1) < 1e-12 * scale + 1e-13
            assert np.linalg.norm(r["T"][1] - ref.T2) < 1e-12 * max(np.linalg.norm(ref.T2), scale) + 1e-13
            res.append(np.concatenate([r["F"].ravel(), r["T"].ravel()]))
        results.append(np.array(res))
        # along the vorticity axis the affine pair feels nothing at all
        assert np.abs(res[-1]).max() < 1e-13
    # the same forces and torques whatever the box length (LAMMPS's
    # lubricate/poly takes the fluid spin as gdot*Ly/2: see the side-by-side)
    for r in results[1:]:
        assert np.abs(r - results[0]).max() <= 1e-12 * np.abs(results[0]).max()


def test_affine_one_body_drag_vanishes_for_any_box_length():
    """drag yes adds -6 pi mu a (U - v_inf(x)) and -8 pi mu a^3 (omega - Omega):
    zero for spheres moving and spinning with the imposed flow (v_inf from the
    box rates, Omega = -gdot/2 e_z), whatever Ly and wherever in the box."""
    gdot = 0.25
    for L in (10.0, 30.0, 90.0):
        ylo = -L / 2
        # two spheres beyond h_max (also through the periodic images), L/2 apart in y
        p = _affine_pair(1.0, 1.7, [0.0, 1.0, 0.0], L / 2 - 2.7, gdot, ylo, centre=(0.7, ylo + 1.0, -0.4))
        with_drag = _deform_run([p], L, gdot, "pair_style polylub 2.5 0.001 0.5 drag yes")
        assert np.abs(with_drag["F"]).max() < 1e-12 * 6 * np.pi * 2.5 * gdot * L
        assert np.abs(with_drag["T"]).max() < 1e-12 * 8 * np.pi * 2.5 * gdot
        # and a sphere that does not follow the flow feels exactly the drag
        q = dict(p); q["U1"] = p["U1"] + np.array([0.1, -0.2, 0.3]); q["w2"] = p["w2"] + np.array([0.0, 0.5, 0.0])
        r = _deform_run([q], L, gdot, "pair_style polylub 2.5 0.001 0.5 drag yes")
        assert np.allclose(r["F"][0], -6 * np.pi * 2.5 * 1.0 * np.array([0.1, -0.2, 0.3]), rtol=1e-12,
                           atol=1e-12 * gdot * L)
        assert np.allclose(r["T"][1], -8 * np.pi * 2.5 * 1.7 ** 3 * np.array([0.0, 0.5, 0.0]), rtol=1e-12,
                           atol=1e-12)


def test_affine_pair_across_periodic_boundary():
    """A pair straddling the y boundary: the ghost image carries the streaming
    velocity of its position (remap v), so the pair equals the unwrapped one."""
    gdot, L = 0.4, 16.0
    ylo = -L / 2
    rng = np.random.default_rng(3)
    for nv in ([0.3, -0.9, 0.2], [0.1, -1.0, 0.0]):
        p = _affine_pair(1.0, 1.4, nv, 0.05, gdot, ylo, centre=(0.5, ylo + 0.8, 0.3))
        # non-affine parts too
        p["U1"] = p["U1"] + 0.1 * rng.normal(size=3); p["w2"] = p["w2"] + 0.1 * rng.normal(size=3)
        assert p["x2"][1] < ylo
        inside = dict(p)
        inside["x2"] = p["x2"] + np.array([0.0, L, 0.0])
        inside["U2"] = p["U2"] + np.array([gdot * L, 0.0, 0.0])   # its streaming velocity there
        r = _deform_run([inside], L, gdot, "pair_style polylub 1.0 0.001 1.0")
        ref = polylub.pair_lubrication(r["x"][0], r["x"][1] - [0.0, L, 0.0], p["a"], p["b"], p["U1"], p["U2"],
                                       p["w1"], p["w2"], h_min=1e-3, pair_only=True)
        assert np.linalg.norm(r["F"][0] - ref.F1) < 1e-11 * np.linalg.norm(ref.F1)
        assert np.linalg.norm(r["T"][0] - ref.T1) < 1e-11 * np.linalg.norm(ref.T1)
        assert np.linalg.norm(r["T"][1] - ref.T2) < 1e-11 * np.linalg.norm(ref.T2)


def test_einstein_stresslet_and_pressure_under_shear():
    """drag yes adds the Einstein stresslet (20/3) pi mu a^3 E per sphere:
    -P_xy V = sum (20/3) pi mu a^3 gdot/2 for isolated spheres."""
    gdot, L, mu = 0.2, 20.0, 1.3
    p = _affine_pair(1.0, 1.5, [0, 1, 0], 6.0, gdot, -L / 2)
    lmp = pl.new_lammps()
    try:
        h = L / 2
        for c in ["units lj", "atom_style sphere", "atom_modify map array", "comm_modify vel yes",
                  f"region box prism {-h} {h} {-h} {h} {-h} {h} 0 0 0 units box", "create_box 1 box"]:
            lmp.command(c)
        for k, (q, r) in enumerate((("1", 1.0), ("2", 1.5))):
            x = p["x" + q]
            lmp.command(f"create_atoms 1 single {_f(x[0])} {_f(x[1])} {_f(x[2])} units box")
            lmp.command(f"set atom {k + 1} diameter {_f(2 * r)}")
        for c in [f"pair_style polylub {mu} 0.001 1.0 drag yes", "pair_coeff * *",
                  f"fix d all deform 1 xy erate {gdot} remap v", "timestep 1e-12",
                  "compute p all pressure NULL virial", "compute s all stress/atom NULL virial",
                  "thermo_style custom step c_p[4] vol", "thermo 1"]:
            lmp.command(c)
        pl.set_state(lmp, v=np.array([p["U1"], p["U2"]]), omega=np.array([p["w1"], p["w2"]]))
        lmp.command("run 1 post no")
        vol = lmp.get_thermo("vol")
        pxy = lmp.extract_compute("p", 0, 1)[3]
        nloc = lmp.extract_global("nlocal")
        ids = np.array(lmp.numpy.extract_atom("id")[:nloc])
        Sa = np.array(lmp.numpy.extract_compute("s", 1, 2)[:nloc])[np.argsort(ids)]
    finally:
        lmp.close()
    want = [(20 / 3) * np.pi * mu * a ** 3 * 0.5 * gdot for a in (1.0, 1.5)]
    assert Sa[:, 3] == pytest.approx(want, rel=1e-12)
    assert np.abs(Sa[:, [0, 1, 2, 4, 5]]).max() < 1e-14
    assert -pxy * vol == pytest.approx(sum(want), rel=1e-12)


# --------------------------------------------------------------------------
# (g) sheared N = 500 suspension with contacts, 5,000 steps
# --------------------------------------------------------------------------

def test_sheared_suspension_5000_steps_stable(tmp_path):
    lmp = pl.new_lammps()
    try:
        for c in ["units lj", "atom_style sphere", "boundary p p p", "newton on",
                  "comm_modify mode single vel yes", f"read_data {pl.bench_file('data.noov_N500')}",
                  "pair_style hybrid/overlay polylub 1.0 0.002 1.0 drag yes gran/hooke 1.0e4 0.0 0.0 0.0 0.0 0",
                  "pair_coeff * * polylub", "pair_coeff * * gran/hooke",
                  "neighbor 0.3 bin", "neigh_modify delay 0 every 1 check yes",
                  "variable vtop equal 0.1*ly",
                  "velocity all ramp vx 0.0 ${vtop} y $(ylo) $(yhi) sum no units box",
                  "set group all omega 0 0 -0.05", "timestep 5e-4", "fix 1 all nve/sphere",
                  "fix 2 all deform 1 xy erate 0.1 remap v flip yes",
                  "compute p all pressure NULL pair", "variable eta equal 1.0-c_p[4]/0.1",
                  "fix av all ave/time 10 100 1000 v_eta",
                  "thermo_style custom step ke c_p[4] f_av", "thermo 1000"]:
            lmp.command(c)
        etas = []
        for block in range(5):
            lmp.command("run 1000 post no")
            etas.append(lmp.extract_fix("av", 0, 0))
            F = pl.gather(lmp, "f"); V = pl.gather(lmp, "v"); W = pl.gather(lmp, "omega")
            assert np.all(np.isfinite(F)) and np.all(np.isfinite(V)) and np.all(np.isfinite(W))
        assert lmp.get_natoms() == 500
        assert lmp.extract_global("ntimestep") == 5000
        # velocities stay of the order of the imposed flow (no blow-up)
        Ly = lmp.extract_box()[1][1] - lmp.extract_box()[0][1]
        assert np.abs(V).max() < 2.0 * 0.1 * Ly
        # overlaps stay small compared with the radii
        X = pl.gather(lmp, "x"); r = pl.gather(lmp, "radius")
        lo, hi, xy, yz, xz, _, _ = lmp.extract_box()
    finally:
        lmp.close()
    eta = np.array(etas)
    assert np.all(np.isfinite(eta)) and np.all(eta > 1.0), eta
    # minimum image in the tilted box: fractional coordinates
    H = np.array([[hi[0] - lo[0], xy, xz], [0.0, hi[1] - lo[1], yz], [0.0, 0.0, hi[2] - lo[2]]])
    lam = np.linalg.solve(H, (X - np.array(lo)).T).T
    dl = lam[None, :, :] - lam[:, None, :]
    dl -= np.round(dl)
    d = dl @ H.T
    R = np.linalg.norm(d, axis=2) + np.eye(len(r)) * 1e9
    overlap = (r[:, None] + r[None, :] - R) / np.minimum(r[:, None], r[None, :])
    assert overlap.max() < 0.02, overlap.max()


# --------------------------------------------------------------------------
# the example
# --------------------------------------------------------------------------

def test_example_shear_polydisperse(tmp_path):
    """lammps/examples/in.shear_polydisperse on its polylub-generated data file
    (a short run): it prints a finite eta_r > 1."""
    ex = os.path.join(REPO, "lammps", "examples")
    data = os.path.join(str(tmp_path), "data.lognormal")
    subprocess.run([sys.executable, os.path.join(ex, "make_polydisperse_data.py"), "--n", "300",
                    "-o", data], check=True, capture_output=True, timeout=120)
    log = os.path.join(str(tmp_path), "log.example")
    p = subprocess.run([pl.lmp_executable(), "-in", "in.shear_polydisperse", "-log", log, "-screen", "none",
                        "-nocite", "-var", "data", data, "-var", "plugin", pl.ensure_plugin(),
                        "-var", "nsteps", "1000"],
                       cwd=ex, env=pl.subprocess_env(), capture_output=True, text=True, timeout=120)
    txt = open(log).read() if os.path.exists(log) else ""
    assert p.returncode == 0, txt[-2000:] + p.stderr[-1000:]
    line = [l for l in txt.splitlines() if l.startswith("eta_r = ")][-1]
    eta = float(line.split()[2])
    assert np.isfinite(eta) and eta > 1.0, line
