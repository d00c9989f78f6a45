"""The LF_DEM preset and LF_DEM parameter files (issue 15, items 3-4): ``[model] preset = "lfdem"`` and
``presets.simulation_kwargs`` reproduce LF_DEM's strain-zero stress on its benchmark; an LF_DEM parameter file
maps onto the same config in polylub's units (lfdem.py, from ../shared/spec/lfdem.md §1.2-1.3, §3.5, §6.2)
and runs with one command; what polylub cannot reproduce is exit 2 with one line naming the key."""

import hashlib
import math
import os
import subprocess
import sys

import pytest

from polylub import Simulation, Suspension, presets
from polylub.config import ConfigError, resolve, simulation_kwargs
from polylub.lfdem import LfdemError, lfdem_config

HERE = os.path.dirname(__file__)
BENCH = os.path.join(HERE, "..", "..", "shared", "bench", "lfdem", "D3N500VF0.55Bidi1.4_0.5Cubic_1.dat")
DATA = os.path.join(HERE, "data", "lfdem", "D3N500VF0.55Bidi1.4_0.5Cubic_1.dat")
CONF = BENCH if os.path.exists(BENCH) else DATA
SIX_PI = 6 * math.pi
#: ../shared/bench/lfdem/p_mu0.txt, copied into examples/ (the README's LF_DEM run)
with open(os.path.join(HERE, "..", "examples", "lfdem_p_mu0.txt"), encoding="utf-8") as _f:
    P_MU0 = _f.read()

#: sha256 of ../shared/bench/lfdem/p_mu0.txt
P_MU0_SHA256 = "4a570bd0fb93d0c6ef019c545f8f01ff3be2aeb88638e689dca32aea7c101d1d"
#: LF_DEM's strain-zero stress of the benchmark (issue 15)
LFDEM_ZERO = dict(eta_r=28.1306, N1=-2.46287, N2=1.60687, pressure=-2.90441)


def test_the_example_is_the_benchmark_file():
    """examples/lfdem_p_mu0.txt is ../shared/bench/lfdem/p_mu0.txt (where shared/ is there) and keeps its statements."""
    bench = os.path.join(os.path.dirname(BENCH), "p_mu0.txt")
    if os.path.exists(bench):
        with open(bench, encoding="utf-8") as f:
            assert f.read() == P_MU0
    # without ../shared (a fresh clone) the copy is checked against the benchmark file's digest
    assert hashlib.sha256(P_MU0.encode("utf-8")).hexdigest() == P_MU0_SHA256
    assert "friction_model = 0;" in P_MU0 and "kn = 10000h;" in P_MU0 and "time_end = 5h;" in P_MU0


def _suspension():
    from polylub.io import load
    fr = load(CONF)
    return Suspension(fr.positions, fr.radii, fr.box), fr.strain


def _check_zero(st):
    for key, value in LFDEM_ZERO.items():
        assert getattr(st, key) == pytest.approx(value, rel=1e-5, abs=0), key


def test_preset_keywords_reproduce_lfdem():
    """Simulation(**presets.simulation_kwargs("lfdem", ...)) with the benchmark's kn = 1e4h, kt = 5e3h: LF_DEM's
    strain-zero stress to 1e-5 (the dashpot follows the given kn: 4 kn t_n, t_n = 1e-3)."""
    s, strain = _suspension()
    kw = presets.simulation_kwargs("lfdem", friction=0.0, kn=SIX_PI * 1e4, kt=SIX_PI * 5e3, tol=1e-12)
    assert kw["dashpot"] == pytest.approx(SIX_PI * 40) and kw["tangential_dashpot"] == pytest.approx(
        SIX_PI * math.log(1e3))
    _check_zero(Simulation(s, **kw, strain=strain).compute_stress())


def test_preset_defaults_and_precedence():
    """The preset sets what the user did not give, in LF_DEM's units (kn = 2000h = 6 pi mu gamma_dot 2000, the
    dashpot 4 kn t_n); a given kn carries the dashpot; an overlap target replaces kn; the user's values win."""
    cfg = resolve({"model": {"preset": "lfdem"}, "flow": {"shear_rate": 2.0, "viscosity": 3.0}})
    c, lub, run = cfg["contact"], cfg["lubrication"], cfg["run"]
    assert c["kn"] == pytest.approx(SIX_PI * 3.0 * 2.0 * 2000) and c["kt"] is None and c["kt_ratio"] == 0.5
    assert c["dashpot"] == pytest.approx(4 * c["kn"] * 1e-3 / 2.0)
    assert c["tangential_dashpot"] == pytest.approx(SIX_PI * 3.0 * math.log(1e3))
    assert (lub["form"], lub["regularization"], lub["h_min"], lub["h_max"], lub["in_contact"], lub["einstein"]) == (
        "lfdem", "shift", 1e-3, 0.5, "off", False)
    assert (c["scheme"], c["mean_radius_springs"], c["lubrication_dashpot"]) == ("explicit", True, True)
    assert (run["integrator"], run["step_length"], run["max_strain_step"]) == ("predictor_corrector", 1e-3, 1e-3)
    cfg = resolve({"model": {"preset": "lfdem"}, "contact": {"kn": 100.0}, "lubrication": {"h_max": 0.3}})
    assert cfg["contact"]["dashpot"] == pytest.approx(0.4) and cfg["lubrication"]["h_max"] == 0.3
    cfg = resolve({"model": {"preset": "lfdem"}, "contact": {"overlap": 0.01}})
    assert cfg["contact"]["kn"] is None and cfg["contact"]["overlap"] == 0.01
    assert resolve({})["lubrication"]["form"] == resolve({"model": {"preset": "polylub"}})["lubrication"]["form"]
    with pytest.raises(ConfigError, match=r"model.preset: 'lfdem' sets contact.kn and contact.dashpot"):
        resolve({"model": {"preset": "lfdem"}, "flow": {"control": "stress", "stress": 10.0}})
    with pytest.raises(ConfigError, match=r"model.preset: unknown value 'lf_dem'.*did you mean 'lfdem'"):
        resolve({"model": {"preset": "lf_dem"}})
    with pytest.raises(ConfigError, match=r"contact.lubrication_dashpot: LF_DEM's contact model needs"):
        resolve({"model": {"preset": "lfdem"}, "contact": {"scheme": "implicit"}})


def test_parameter_file_is_the_preset_and_reproduces_lfdem(tmp_path):
    """LF_DEM's p_mu0.txt as a config: the preset with kn = 6 pi 1e4, kt = 6 pi 5e3, dashpot 6 pi 40,
    tangential 6 pi ln(1e3), its step and output clocks; LF_DEM's strain-zero stress to 1e-5."""
    p = tmp_path / "p_mu0.txt"
    p.write_text(P_MU0)
    cfg = resolve(lfdem_config(p, CONF))
    c, run = cfg["contact"], cfg["run"]
    assert cfg["model"]["preset"] == "lfdem" and cfg["system"]["distribution"] == "file"
    assert c["friction"] == 0 and c["kn"] == pytest.approx(SIX_PI * 1e4) and c["kt"] == pytest.approx(SIX_PI * 5e3)
    assert c["dashpot"] == pytest.approx(SIX_PI * 40) and c["tangential_dashpot"] == pytest.approx(
        SIX_PI * math.log(1e3))
    assert (run["strain"], run["step_length"], run["max_strain_step"], run["integrator"]) == (
        5.0, 1e-3, 1e-3, "predictor_corrector")
    assert cfg["output"]["rheology_every"] == 0.02
    kw = simulation_kwargs(cfg)
    pre = presets.simulation_kwargs("lfdem", friction=0.0, kn=SIX_PI * 1e4, kt=SIX_PI * 5e3)
    for k, v in pre.items():
        assert kw[k] == pytest.approx(v) if isinstance(v, float) else kw[k] == v, k
    s, strain = _suspension()
    kw["tol"] = 1e-12
    _check_zero(Simulation(s, **kw, strain=strain).compute_stress())


def test_units_suffixes_and_defaults(tmp_path):
    """Suffixes (spec §1.2): a force in another force's units is a multiple of it, a time in a force's units is
    t/F; LF_DEM's defaults where the file is silent (friction_model 1, mu_static 1, kn 2000h, kt 0.5kn, t_n
    1e-3h, time_end 10h); critical load (model 2, Coulomb above F_CL on F_n - F_CL) and repulsion (Derjaguin)."""
    p = tmp_path / "p.txt"
    p.write_text("kn = 300h; kt = 0.2kn; contact_relaxation_time = 0.5kn; critical_load = 2h; repulsion = 0.5cl;"
                 "repulsive_length = 0.02; mu_static = 0.7; dt_max = 5e-4h; integration_method = 0;")
    cfg = resolve(lfdem_config(p))
    c = cfg["contact"]
    assert c["kn"] == pytest.approx(SIX_PI * 300) and c["kt"] == pytest.approx(SIX_PI * 60)
    assert c["dashpot"] == pytest.approx(SIX_PI * 4 * 300 * (0.5 / 300))
    assert c["friction"] == 0.7 and c["critical_load"] == pytest.approx(SIX_PI * 2) and c["critical_load_shifted"]
    assert c["repulsion"] == pytest.approx(SIX_PI * 1.0) and c["repulsion_derjaguin"] and c["debye_length"] == 0.02
    assert cfg["run"]["max_strain_step"] == 5e-4 and cfg["run"]["integrator"] == "euler"
    p.write_text("lub_reduce_parameter = 1e-2;")
    cfg = resolve(lfdem_config(p))
    c = cfg["contact"]
    assert c["friction"] == 1.0 and c["kn"] == pytest.approx(SIX_PI * 2000) and c["kt"] == pytest.approx(SIX_PI * 1000)
    assert c["dashpot"] == pytest.approx(SIX_PI * 4 * 2000 * 1e-3)
    assert c["tangential_dashpot"] == pytest.approx(SIX_PI * math.log(100)) and cfg["lubrication"]["h_min"] == 1e-2
    assert cfg["run"]["strain"] == 10.0
    p.write_text("lubrication_model = normal; friction_model = 0; contact_relaxation_time = -1h;")
    cfg = resolve(lfdem_config(p))
    assert cfg["lubrication"]["order"] == "leading" and cfg["contact"]["tangential_dashpot"] == 0.0
    assert cfg["contact"]["dashpot"] == pytest.approx(SIX_PI / 1e-3)  # c_n = 1/delta


def test_automatic_stiffness_maps_onto_the_lfdem_law(tmp_path):
    """auto_determine_knkt (spec §4.5) is contact.stiffness_law = 'lfdem' from the file's kn, with LF_DEM's
    targets, memories, interval (its output interval), start and bounds (6 pi times, its defaults where silent)."""
    p = tmp_path / "p.txt"
    p.write_text("auto_determine_knkt = true; overlap_target = 0.03; disp_tan_target = -1; memory_strain_k = 0.05;"
                 "time_interval_output_data = 0.01h; kn = 5000h; max_kn_auto_det = 2e5h;")
    c = resolve(lfdem_config(p))["contact"]
    assert (c["stiffness_law"], c["overlap"], c["tangential_target"], c["overlap_memory"], c["overlap_relax"]) == (
        "lfdem", 0.03, 0.0, 0.01, 0.05)
    assert (c["stiffness_interval"], c["stiffness_start"]) == (0.01, 0.2) and c["kn"] == pytest.approx(SIX_PI * 5000)
    for key, value in (("kn_min", 1e3), ("kn_max", 2e5), ("kt_min", 1e3), ("kt_max", 1e6)):
        assert c[key] == pytest.approx(SIX_PI * value), key
    with pytest.raises(ConfigError, match=r"contact.stiffness_law: 'lfdem' adjusts a given contact.kn"):
        resolve({"contact": {"stiffness_law": "lfdem", "overlap": 0.01}})
    p.write_text("auto_determine_knkt = true; fixed_dt = true; dt = 1e-4h;")
    with pytest.raises(LfdemError, match=r"fixed_dt: with auto_determine_knkt"):
        lfdem_config(p)


@pytest.mark.parametrize("text, msg", [
    ("friction_model = 3;", r"friction_model: 3: polylub reproduces models 0"),
    ("sd_coeff = 2;", r"sd_coeff: only the Stokes drag"),
    ("log_time_interval = true;", r"log_time_interval: logarithmic output clocks are not reproduced"),
    ("critical_load = 1b;", r"critical_load: the unit suffix 'b' cannot be converted"),
    ("kn = 2kt; kt = 0.5kn;", r"kt: .* \(a circular definition\)"),
    ("mu_dynamic = 0.5;", r"mu_dynamic: a dynamic coefficient other than mu_static"),
    ("contact_relaxation_time_tan = 1e-3h;", r"contact_relaxation_time_tan: must be <= 0 with lubrication"),
    ("cohesion = 1h;", r"cohesion: not reproduced"),
    ("lubrication_model = squeeze;", r"lubrication_model: expected tangential, normal or none"),
    ("kn = 1e4h; bogus = 1;", r"bogus: not a parameter that polylub reads"),
])
def test_unsupported_input_names_the_key(tmp_path, text, msg):
    p = tmp_path / "p.txt"
    p.write_text(text)
    with pytest.raises(LfdemError, match=msg):
        lfdem_config(p)


def _cli(*args, cwd):
    return subprocess.run([sys.executable, "-m", "polylub", *args], capture_output=True, text=True, cwd=cwd,
                          env=dict(os.environ, OMP_NUM_THREADS="1"))


def test_cli_runs_and_converts_lfdem_input(tmp_path):
    """``polylub run PARAMS CONF`` runs LF_DEM's input as is; ``polylub convert PARAMS run.toml --conf CONF``
    writes the same config; bad input is exit 2 with one line naming the key or argument."""
    p = tmp_path / "p_mu0.txt"
    p.write_text(P_MU0)
    r = _cli("convert", str(p), "run.toml", "--conf", CONF, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    r = _cli("run", str(p), CONF, "--out", "lf", "--set", "run.strain=0.003", "--set", "output.plots=false",
             "--set", "run.skip_strain=0", "--set", "output.rheology_every=0", "--quiet", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    from polylub.config import load_config
    ran, conv = load_config(tmp_path / "lf" / "config.toml"), load_config(tmp_path / "run.toml")
    conv["run"].update(strain=0.003, skip_strain=0.0)
    conv["output"].update(plots=False, rheology_every=0.0)
    assert ran == conv
    import json
    with open(tmp_path / "lf" / "summary.json") as f:
        st = json.load(f)["steady"]
    # per sphere of the file's 500 (a run from a file counts its spheres from the checkpoint): a few contacts
    assert 0 < st["contact_number"] < 0.1 and 0 < st["contact_fraction"] < 0.1
    assert st["eta_r"] == pytest.approx(LFDEM_ZERO["eta_r"], rel=0.05)
    for args, msg in [(("run", str(p)), "an LF_DEM parameter file runs with its configuration"),
                      (("convert", CONF, "x.gsd", "--conf", CONF), "--conf: only when converting"),
                      (("run", str(tmp_path / "run.toml"), CONF), "a configuration argument goes with an LF_DEM")]:
        r = _cli(*args, cwd=tmp_path)
        assert r.returncode == 2 and msg in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    q = tmp_path / "q.txt"
    q.write_text("kn = 1e4h; sd_coeff = 0.5;")
    r = _cli("run", str(q), CONF, cwd=tmp_path)
    assert r.returncode == 2 and "sd_coeff" in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
    bad = tmp_path / "bad.dat"
    for text, msg in [("# lx ly lz vf\n# 10 10 10\n1 1 1 1\n", "header: 4 keys but 3 values"),
                      ("# lx ly lz vf\n# 10 10 10 0.1\n1 1 1 1 7\n", "line 3: expected 4 columns 'x y z radius'")]:
        bad.write_text(text)
        r = _cli("run", str(p), str(bad), cwd=tmp_path)
        assert r.returncode == 2 and msg in r.stderr and len(r.stderr.strip().splitlines()) == 1, r.stderr
