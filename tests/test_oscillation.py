"""Oscillatory shear (issue 14): the engine's oscillating flow, the moduli of oscillation.py, the
[[protocol]] kind "oscillation" and its exact restarts.

References: the harmonic fit against interval means computed here by quadrature from the definition; the
engine's box strain against γ_c + γ0 sin ω(t − t0) itself; the linear limit against the instantaneous
stress of the frozen configuration (at γ0 → 0 the configuration does not change over a cycle, so that
σ_xy(t) = μ η_r(config) γ̇(t): G''/(μω) is the configuration's η_r and G' vanishes); stress control
against strain control at the same amplitude."""

import json
import math
import os
import signal
import subprocess
import sys

import numpy as np
import pytest

from polylub import Simulation, Suspension
from polylub.checkpoint import load_checkpoint
from polylub.oscillation import harmonic_fit, moduli
from polylub.protocol import ProtocolError, parse, stages
from polylub.table import read_table

from checkpoint_wait import wait_for_checkpoint


def _susp(n=60, phi=0.40, seed=5):
    return Suspension.random(n, phi, 1.4, 0.5, seed)


def _rows(h):
    """The rheology.csv columns of an engine history (instantaneous records: span 0)."""
    return dict(time=h.time, span=np.zeros(len(h)), sigma_xy=h.sigma[:, 0, 1], rate_unit=h.rate_unit,
                strain=h.strain, N1=h.N1, N2=h.N2, pressure=h.pressure, shear_rate=h.shear_rate)


def test_harmonic_fit_of_interval_means():
    """Rows of uneven spans holding the interval means of σ(t) (by quadrature here): the fit that uses the
    exact mean of each basis function recovers G', G'', I3/I1 whatever the spans."""
    rng = np.random.default_rng(2)
    omega, t0, g0, G1, G2 = 2.5, 0.7, 0.03, 4.0, 30.0
    a3, b3, drift = 0.4, -0.3, 0.05
    edges = t0 + np.cumsum(np.r_[0.0, rng.uniform(0.2, 1.8, 240)]) * (6 * 2 * math.pi / omega) / 240

    def sigma(t):
        p = omega * (t - t0)
        return 1.3 + drift * t + g0 * (G1 * np.sin(p) + G2 * np.cos(p)) + a3 * np.sin(3 * p) + b3 * np.cos(3 * p)

    means = []
    for a, b in zip(edges[:-1], edges[1:]):
        s = np.linspace(a, b, 2001)
        means.append(np.trapezoid(sigma(s), s) / (b - a))
    t, span = edges[1:], np.diff(edges)
    strain = 0.2 + g0 * np.sin(omega * (t - t0))
    s1, s3 = harmonic_fit(t, span, np.array(means), omega, t0)
    g1, _ = harmonic_fit(t, span, strain, omega, t0, point=True)
    G = s1 / g1
    assert G.real == pytest.approx(G1, rel=1e-5) and G.imag == pytest.approx(G2, rel=1e-6)
    assert abs(s3) / abs(s1) == pytest.approx(math.hypot(a3, b3) / (g0 * math.hypot(G1, G2)), rel=1e-5)
    # the same rows read as point values are off by the interval averaging: the exact means matter
    p1, _ = harmonic_fit(t, span, np.array(means), omega, t0, point=True)
    assert abs((p1 / g1).imag - G2) > 1e-3 * G2


@pytest.mark.parametrize("integrator", ["euler", "predictor_corrector"])
def test_engine_follows_the_imposed_strain_and_lands_on_cycles(integrator):
    sim = Simulation(_susp(), friction=0.0, integrator=integrator)
    sim.compute_stress()
    sim.clear_history()
    g_c, t0 = sim.strain, sim.time
    amp, omega, spc = 0.02, 3.0, 64
    sim.set_oscillation(strain_amplitude=amp, omega=omega, steps_per_cycle=spc)
    T = 2 * math.pi / omega
    acc = sim.run_until(t0 + 2 * T)
    assert sim.time == pytest.approx(t0 + 2 * T, abs=1e-12)
    h = sim.stress_history()
    p = omega * (h.time - t0)
    assert np.allclose(h.strain, g_c + amp * np.sin(p), rtol=0, atol=1e-13)
    assert np.allclose(h.shear_rate, amp * omega * np.cos(p), rtol=0, atol=1e-13)
    assert np.all(h.rate_unit == amp * omega)
    assert len(h) - 1 >= 2 * spc and np.max(np.diff(h.time)) <= T / spc * (1 + 1e-12)
    assert acc == pytest.approx(8 * amp, rel=2e-3)  # ∫|dγ| over two cycles (between records: chords)
    assert np.isfinite(h.sigma).all()


def test_linear_limit_is_the_frozen_configuration():
    """γ0 = 1e-4: G''/(μω) is the instantaneous η_r of the starting configuration, G' ≪ G''.  (A
    configuration whose interacting pairs stay the same: a pair that crosses the cut-off h_max changes η_r by
    a step, 0.5 % at this size for seed 5.)"""
    sim = Simulation(_susp(seed=1), friction=0.0, viscosity=2.0)
    eta0 = sim.compute_stress().eta_r
    sim.clear_history()
    omega = 1.7
    sim.set_oscillation(strain_amplitude=1e-4, omega=omega, steps_per_cycle=200)
    t0 = sim.time
    sim.run_until(t0 + 2 * 2 * math.pi / omega)
    h = sim.stress_history()
    assert h.pairs.min() == h.pairs.max()
    m = moduli(_rows(h), omega, t0, 2, 0, viscosity=2.0)
    assert m["eta_prime_r"] == pytest.approx(eta0, rel=1e-4)
    assert abs(m["G_storage"]) < 1e-4 * m["G_loss"]
    assert m["strain_amplitude"] == pytest.approx(1e-4, rel=1e-9) and m["I3_I1"] < 1e-4


def test_stress_oscillation_matches_strain_oscillation():
    omega, g0 = 1.0, 2e-3
    a = Simulation(_susp(), friction=0.0)
    eta0 = a.compute_stress().eta_r
    a.clear_history()
    a.set_oscillation(strain_amplitude=g0, omega=omega, steps_per_cycle=200)
    t0 = a.time
    a.run_until(t0 + 2 * 2 * math.pi / omega)
    ma = moduli(_rows(a.stress_history()), omega, t0, 2, 0)
    b = Simulation(_susp(), friction=0.0)
    b.compute_stress()
    b.clear_history()
    sigma0 = eta0 * g0 * omega  # the stress amplitude of that strain amplitude (μ = 1)
    b.set_oscillation(stress_amplitude=sigma0, omega=omega, steps_per_cycle=200)
    b.run_until(t0 + 2 * 2 * math.pi / omega)
    hb = b.stress_history()
    assert np.all(hb.rate_unit == sigma0)
    assert np.allclose(hb.sigma[:, 0, 1] * sigma0, sigma0 * np.sin(omega * (hb.time - t0)), rtol=0,
                       atol=1e-9 * sigma0)  # the target, met exactly
    mb = moduli(_rows(hb), omega, t0, 2, 0)
    assert mb["stress_amplitude"] == pytest.approx(sigma0, rel=1e-9)
    assert mb["strain_amplitude"] == pytest.approx(g0, rel=2e-2)
    assert mb["G_loss"] == pytest.approx(ma["G_loss"], rel=2e-2)


def test_protocol_keys():
    seg = parse([{"kind": "oscillation", "strain_amplitude": [0.01, 1.0], "levels": 3, "cycles": 4}])[0]
    st = stages([seg], "rate", 1.0)
    assert [s["value"] for s in st] == pytest.approx([0.01, 0.1, 1.0])
    assert all(s["omega"] == 1.0 and s["cycles"] == 4 and s["skip_cycles"] == 1 for s in st)
    assert st[0]["length"] == pytest.approx(4 * 0.01 * 4)
    # an oscillation leaves the flow of the segments after it as it was
    st = stages(parse([{"kind": "oscillation", "stress_amplitude": 2.0, "cycles": 2},
                       {"kind": "reversal", "strain": 1.0}]), "rate", 1.5)
    assert st[0]["control"] == "stress" and st[1]["control"] == "rate" and st[1]["value"] == -1.5
    bad = [({"strain_amplitude": 0.1}, r"protocol\[0\]\.cycles"),
           ({"strain_amplitude": 0.1, "stress_amplitude": 1.0, "cycles": 2}, r"protocol\[0\]\.strain_amplitude.*not both"),
           ({"cycles": 2}, r"protocol\[0\]\.strain_amplitude"),
           ({"strain_amplitude": -0.1, "cycles": 2}, r"protocol\[0\]\.strain_amplitude: must be > 0"),
           ({"strain_amplitude": 0.1, "cycles": 2, "skip_cycles": 2}, r"protocol\[0\]\.skip_cycles"),
           ({"strain_amplitude": 0.1, "cycles": 2, "levels": 3}, r"protocol\[0\]\.levels: only with"),
           ({"strain_amplitude": 0.1, "cycles": 2, "omega": 0}, r"protocol\[0\]\.omega: must be > 0"),
           ({"strain_amplitude": 0.1, "cycles": 2, "strain": 1.0}, r"protocol\[0\]\.strain: not a key"),
           ({"strain_amplitude": 0.1, "cycles": 2, "rows_per_cycle": 600}, r"protocol\[0\]\.rows_per_cycle")]
    for extra, msg in bad:
        with pytest.raises(ProtocolError, match=msg):
            parse([dict(kind="oscillation", **extra)])


CONFIG = """
[system]
n = 60
phi = 0.40
seed = 4
[contact]
friction = 0.0
[run]
strain = 1.0
skip_strain = 0.05
[output]
checkpoint_every = 0.05
trajectory_every = 0.05
plots = {plots}
rheology_every = {every}
[[protocol]]
kind = "steady"
strain = 0.1
[[protocol]]
kind = "oscillation"
strain_amplitude = 0.05
omega = 2.0
cycles = 4
steps_per_cycle = 100
rows_per_cycle = 20
[[protocol]]
kind = "steady"
strain = 0.05
"""


def _env():
    return dict(os.environ, OMP_NUM_THREADS="1")


def _cmd(*args):
    return [sys.executable, "-m", "polylub", *args]


def _run(tmp_path, name, every=1e-3, plots="false"):
    cfg = tmp_path / f"{name}.toml"
    cfg.write_text(CONFIG.format(every=every, plots=plots))
    out = tmp_path / name
    p = subprocess.run(_cmd("run", str(cfg), "--out", str(out), "--quiet"), capture_output=True, text=True,
                       env=_env(), timeout=600)
    assert p.returncode == 0, p.stderr
    return cfg, out, p.stdout


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    return _run(tmp_path_factory.mktemp("osc"), "A", plots="true")


def test_run_reports_moduli_rows_and_plots(reference, tmp_path):
    cfg, out, stdout = reference
    assert "stage 1 (oscillation, strain amplitude 0.05, omega 2): G' =" in stdout
    s = json.loads((out / "summary.json").read_text())
    o = s["protocol"][1]["oscillation"]
    assert o["cycles_used"] == 3 and o["G_loss"] > 0 and abs(o["G_storage"]) < 0.2 * o["G_loss"]
    assert o["strain_amplitude"] == pytest.approx(0.05, rel=1e-6)
    t = read_table(out / "rheology.csv")
    assert np.count_nonzero(t["stage"] == 1) == 4 * 20  # rows_per_cycle rows per cycle, on the time grid
    osc = t["stage"] == 1
    assert np.all(t["rate_unit"][osc] == pytest.approx(0.1))
    assert (out / "protocol.png").stat().st_size > 0
    with __import__("gsd.fl").fl.open(str(out / "trajectory.gsd"), "r") as f:
        times = [float(f.read_chunk(i, "log/time")[0]) for i in range(f.nframes)]
    # a stroboscopic frame at every cycle's end: t0 + kT for k = 1..4
    t0 = s["protocol"][1]["oscillation"]["t0"]
    for k in range(1, 5):
        assert min(abs(x - (t0 + k * math.pi)) for x in times) < 1e-9, k
    # per-step rows give the same moduli: the fit does not depend on the rows
    _, out2, _ = _run(tmp_path, "B", every=0.0)
    o2 = json.loads((out2 / "summary.json").read_text())["protocol"][1]["oscillation"]
    assert o2["G_loss"] == pytest.approx(o["G_loss"], rel=1e-3)
    assert o2["G_storage"] == pytest.approx(o["G_storage"], abs=2e-3 * o["G_loss"])


def test_interrupted_mid_oscillation_resumes_bitwise(reference, tmp_path):
    cfg, ref, _ = reference
    out = tmp_path / "C"
    p = subprocess.Popen(_cmd("run", str(cfg), "--out", str(out)), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, env=_env())
    ck = out / "checkpoint" / "state.npz"
    assert wait_for_checkpoint(ck, p, lambda m: m["stage"] == 1 and m.get("cycle", 0) >= 1)
    p.send_signal(signal.SIGSTOP)  # frozen at once: the SIGINT then ends it at the next cycle's end
    _, seen = load_checkpoint(ck)
    p.send_signal(signal.SIGINT)
    p.send_signal(signal.SIGCONT)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 128 + int(signal.SIGINT), err
    _, meta = load_checkpoint(ck)
    if seen["stage"] == 1 and seen["cycle"] <= 2:  # (a slow poll may see a later cycle)
        assert meta["stage"] == 1 and 1 <= meta["cycle"] < 4, meta["cycle"]  # stopped inside the oscillation
    r = subprocess.run(_cmd("resume", str(out), "--quiet"), capture_output=True, text=True, env=_env(), timeout=600)
    assert r.returncode == 0, r.stderr
    assert (ref / "rheology.csv").read_bytes() == (out / "rheology.csv").read_bytes()
    a = json.loads((ref / "summary.json").read_text())["protocol"]
    b = json.loads((out / "summary.json").read_text())["protocol"]
    assert a == b
    sa, _ = load_checkpoint(ref / "checkpoint" / "state.npz")
    sb, _ = load_checkpoint(ck)
    for k in ("positions", "angles", "history_data"):
        assert np.array_equal(sa[k], sb[k]), k


def test_resume_strain_refused_after_an_oscillation(tmp_path):
    cfg = tmp_path / "E.toml"
    cfg.write_text(CONFIG.format(every=1e-3, plots="false").rsplit("[[protocol]]", 1)[0])
    p = subprocess.run(_cmd("run", str(cfg), "--out", str(tmp_path / "E"), "--quiet"), capture_output=True, text=True,
                       env=_env(), timeout=600)
    assert p.returncode == 0, p.stderr
    r = subprocess.run(_cmd("resume", str(tmp_path / "E"), "--strain", "3"), capture_output=True, text=True,
                       env=_env(), timeout=60)
    assert r.returncode == 2 and "--strain: the run ends in an oscillation" in r.stderr and "Traceback" not in r.stderr


@pytest.mark.parametrize("control", ["strain", "stress"])
def test_checkpoint_mid_oscillation_restores_exactly(control):
    """Simulation.checkpoint half-way through a cycle, restored: the same steps bit for bit."""
    omega = 1.3
    sim = Simulation(_susp(), friction=0.5)
    sim.compute_stress()
    key = "strain_amplitude" if control == "strain" else "stress_amplitude"
    sim.set_oscillation(**{key: 0.05 if control == "strain" else 0.3}, omega=omega, steps_per_cycle=50)
    t0 = sim.time
    T = 2 * math.pi / omega
    sim.run_until(t0 + 0.55 * T)
    state = sim.checkpoint()
    back = Simulation.from_checkpoint(state)
    assert back.oscillation == sim.oscillation
    sim.clear_history()
    back.clear_history()
    sim.run_until(t0 + 1.5 * T)
    back.run_until(t0 + 1.5 * T)
    a, b = sim.stress_history(), back.stress_history()  # b also holds the restored configuration's solve
    assert len(b) == len(a) + 1 and len(a) > 40
    for k in ("time", "strain", "shear_rate", "rate_unit"):
        assert np.array_equal(getattr(a, k), getattr(b, k)[1:]), k
    assert np.array_equal(a.sigma, b.sigma[1:])
    assert np.array_equal(sim.state()["positions"], back.state()["positions"])


def test_strain_targets_refused_while_oscillating_and_params_rebuild():
    sim = Simulation(_susp(), friction=0.0)
    sim.set_oscillation(strain_amplitude=0.01, omega=1.0, steps_per_cycle=40)
    for call in (lambda: sim.run(0.5), lambda: sim.run_to(0.5)):
        with pytest.raises(ValueError, match="the flow oscillates"):
            call()
    assert "oscillation" not in sim.params
    Simulation(_susp(), **sim.params)  # the keywords rebuild a run (the oscillation is sim.oscillation)
    with pytest.raises(ValueError, match="give one of strain_amplitude and stress_amplitude$"):
        sim.set_oscillation(omega=1.0)
    with pytest.raises(ValueError, match="not both"):
        sim.set_oscillation(strain_amplitude=0.1, stress_amplitude=1.0)
    with pytest.raises(ValueError, match="omega: .* too large"):
        sim.set_oscillation(strain_amplitude=0.1, omega=1e308)
    sim.set_flow(shear_rate=1.0)  # a steady flow again: strain targets work
    sim.run_to(sim.strain + 0.001)


def test_moduli_of_one_cycle_have_no_error_bar_not_nan():
    omega = 1.0
    sim = Simulation(_susp(seed=1), friction=0.0)
    sim.compute_stress()
    sim.clear_history()
    sim.set_oscillation(strain_amplitude=1e-3, omega=omega, steps_per_cycle=60)
    t0 = sim.time
    sim.run_until(t0 + 2 * math.pi / omega)
    m = moduli(_rows(sim.stress_history()), omega, t0, 1, 0)
    assert m["G_loss_err"] is None and m["eta_prime_r_err"] is None and m["G_loss"] > 0
    json.dumps(m, allow_nan=False)  # valid JSON: no NaN or Infinity
