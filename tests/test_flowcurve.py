"""polylub.flowcurve: the divergence fit eta = C (1 - phi/phi_J)^-beta with the exponent fixed or free, its
weights and the flow-curve files, on synthetic curves whose answer is known."""

import numpy as np
import pytest

from polylub import flowcurve as fc

PHI = np.array([0.50, 0.52, 0.54, 0.56, 0.58, 0.60, 0.62])


def _curve(beta, phi_j, C, rel_noise=0.0, seed=0, phi=PHI):
    rng = np.random.default_rng(seed)
    eta = C * (1 - phi / phi_j) ** -beta
    eta = eta * (1 + rel_noise * rng.standard_normal(phi.size))
    return eta, np.full(phi.size, max(rel_noise, 1e-3)) * eta


@pytest.mark.parametrize("beta,phi_j", [(2.0, 0.66), (2.0, 0.686), (1.5, 0.645), (2.8, 0.70)])
def test_free_exponent_recovers_exact_curve(beta, phi_j):
    eta, err = _curve(beta, phi_j, 1.3)
    f = fc.fit_divergence(PHI, eta, err, beta=None)
    assert f["beta"] == pytest.approx(beta, abs=0.03)
    assert f["phi_J"] == pytest.approx(phi_j, abs=1.5e-3)
    assert f["C"] == pytest.approx(1.3, rel=0.05)
    assert f["chi2"] < 1e-2 and f["dof"] == PHI.size - 3


@pytest.mark.parametrize("beta", [2.0, 1.5, 3.0])
def test_fixed_exponent_recovers_exact_curve(beta):
    eta, err = _curve(beta, 0.66, 0.8)
    f = fc.fit_divergence(PHI, eta, err, beta=beta)
    assert f["beta"] == beta and f["beta_err"] == 0.0
    assert f["phi_J"] == pytest.approx(0.66, abs=2e-4)
    assert f["C"] == pytest.approx(0.8, rel=5e-3)
    assert f["dof"] == PHI.size - 2 and f["phi_range"] == pytest.approx([0.50, 0.62])


def test_fixed_exponent_with_noise():
    phi = np.array([0.40, 0.45, 0.50, 0.52, 0.54, 0.56, 0.58])
    eta = 1.3 * (1 - phi / 0.62) ** -2
    f = fc.fit_divergence(phi, eta * (1 + 0.01 * np.sin(7 * phi)), 0.02 * eta)
    assert f["phi_J"] == pytest.approx(0.62, abs=3 * f["phi_J_err"] + 1e-3)
    assert 0 < f["phi_J_err"] < 0.01 and f["C"] == pytest.approx(1.3, rel=0.05)


def test_free_exponent_with_noise_brackets_truth():
    hits = 0
    for seed in range(12):
        eta, err = _curve(2.0, 0.66, 1.3, rel_noise=0.02, seed=seed)
        f = fc.fit_divergence(PHI, eta, err, beta=None)
        assert np.isfinite(f["phi_J_err"]) and f["phi_J_err"] > 0 and f["beta_err"] > 0
        hits += abs(f["phi_J"] - 0.66) <= 2 * f["phi_J_err"]
    assert hits >= 9  # roughly 2-sigma coverage over 12 noisy realisations


def test_profile_prefers_true_exponent():
    eta, err = _curve(2.0, 0.66, 1.3, rel_noise=0.01, seed=3)
    prof = fc.profile_beta(PHI, eta, err)
    best = min(prof, key=lambda p: p["chi2"])
    assert best["beta"] == 2.0
    p2 = [p for p in prof if p["beta"] == 2.0][0]
    assert p2["phi_J"] == pytest.approx(0.66, abs=0.01)
    # the profile at beta = 2 is the fixed-exponent fit
    assert p2["phi_J"] == pytest.approx(fc.fit_divergence(PHI, eta, err)["phi_J"], abs=1e-3)
    # a larger assumed exponent pushes phi_J up, a smaller one down
    pj = [p["phi_J"] for p in prof]
    assert np.all(np.diff(pj) > 0)


def test_refuses_too_few_or_bad_points():
    assert fc.fit_divergence(PHI[:3], [1.0, 2.0, 3.0], beta=None) is None
    assert fc.fit_divergence(PHI[:2], [1.0, 2.0]) is None
    assert fc.fit_divergence(PHI[:4], [1.0, 2.0, -3.0, 4.0]) is None
    assert fc.fit_divergence(PHI[:4], [1.0, 2.0, np.nan, 4.0], beta=None) is None


def test_weights():
    w = fc.log_weights([10.0, 10.0, 10.0, 10.0], [1.0, 0.01, np.nan, -1.0])
    assert w == pytest.approx([100.0, 1e4, 400.0, 400.0])  # 10 %, floored at 1 %, 5 % where unusable
    assert fc.log_weights([2.0, 3.0]) == pytest.approx([400.0, 400.0])


def test_files_round_trip(tmp_path):
    keys = ["system.phi"]
    rows = [dict({"system.phi": p}, **{c: float(i) for i, c in enumerate(fc.CURVE_COLUMNS)}) for p in (0.5, 0.55)]
    for r in rows:
        r["completed"] = True
        r["stationary"] = r["system.phi"] < 0.52
    fit = dict(phi_J=0.6, phi_J_err=0.01, C=1.0)
    fc.write_flow_curve(str(tmp_path), keys, rows, fit)
    back, fit2, key = fc.read_flow_curve(str(tmp_path))
    assert key == "system.phi" and fit2 == fit
    assert back == rows
    with pytest.raises(ValueError, match="not a readable flow curve"):
        fc.read_flow_curve(str(tmp_path / "missing"))
