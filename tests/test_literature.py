"""Internal-consistency checks of validation/literature.py (published reference numbers)."""

import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "validation"))

import literature as lit  # noqa: E402


# ---------------- Boyer et al. 2011 law ----------------

def test_boyer_mu_known_points():
    # J -> 0: mu -> mu1 (quasi-static friction coefficient)
    assert lit.boyer2011_mu(1e-16) == pytest.approx(0.32, abs=1e-6)
    # at J = J0 the frictional part is halfway between mu1 and mu2
    J0 = 0.005
    expected = 0.32 + 0.5 * (0.7 - 0.32) + J0 + 2.5 * 0.585 * np.sqrt(J0)
    assert lit.boyer2011_mu(J0) == pytest.approx(expected, rel=1e-12)
    # J = 1 by hand: 0.32 + 0.38/1.005 + 1 + 1.4625
    assert lit.boyer2011_mu(1.0) == pytest.approx(0.32 + 0.38 / 1.005 + 1.0 + 1.4625, rel=1e-12)


def test_boyer_mu_increasing_and_phi_decreasing():
    J = np.logspace(-7, 1, 200)
    assert np.all(np.diff(lit.boyer2011_mu(J)) > 0)
    assert np.all(np.diff(lit.boyer2011_phi(J)) < 0)
    assert lit.boyer2011_phi(0.0) == pytest.approx(0.585)
    assert lit.boyer2011_phi(1.0) == pytest.approx(0.585 / 2)


def test_boyer_phi_J_inverse_roundtrip():
    phi = np.linspace(0.05, 0.58, 50)
    assert lit.boyer2011_phi(lit.boyer2011_J_of_phi(phi)) == pytest.approx(phi, rel=1e-12)
    with pytest.raises(ValueError):
        lit.boyer2011_J_of_phi(0.585)


def test_boyer_eta_r_equals_mu_over_J_and_eta_n_equals_inverse_J():
    phi = np.array([0.3, 0.45, 0.55])
    J = lit.boyer2011_J_of_phi(phi)
    assert lit.boyer2011_eta_r(phi) == pytest.approx(lit.boyer2011_mu(J) / J, rel=1e-12)
    assert lit.boyer2011_eta_n(phi) == pytest.approx(1.0 / J, rel=1e-12)
    # eta_s / eta_n = mu(J)
    assert lit.boyer2011_eta_r(phi) / lit.boyer2011_eta_n(phi) == pytest.approx(lit.boyer2011_mu(J))


def test_boyer_eta_r_dilute_limit_is_einstein():
    # 2.5 phi_m / sqrt(J) = 2.5 phi phi_m/(phi_m - phi) -> 2.5 phi; frictional terms are O(phi^2)
    for phi in (1e-3, 1e-2):
        eta = lit.boyer2011_eta_r(phi)
        assert eta - 1.0 == pytest.approx(2.5 * phi, rel=0.05)


def test_boyer_eta_r_monotonic_and_divergent():
    phi = np.linspace(0.01, 0.58, 300)
    eta = lit.boyer2011_eta_r(phi)
    assert np.all(np.diff(eta) > 0)
    # close to phi_m: eta ~ mu1 phi^2/(phi_m - phi)^2
    phi_c = 0.585 - 1e-4
    asym = 0.32 * phi_c**2 / (0.585 - phi_c) ** 2
    assert lit.boyer2011_eta_r(phi_c) == pytest.approx(asym, rel=0.01)
    assert lit.boyer2011_eta_r(0.58) > 1e3


def test_boyer_law_describes_digitised_data():
    d = lit.BOYER2011_MU_J_DIGITISED["data"]
    J, mu = d[:, 0], d[:, 1]
    assert d.shape == (51, 2)
    assert np.all(J > 0) and np.all(mu > 0)
    # data increase with J (rank correlation), despite scatter
    rank = lambda x: np.argsort(np.argsort(x))
    rho = np.corrcoef(rank(J), rank(mu))[0, 1]
    assert rho > 0.95
    # the published-form law with default constants reproduces the points within scatter
    resid = mu - lit.boyer2011_mu(J)
    assert np.sqrt(np.mean(resid**2)) < 0.05
    assert np.max(np.abs(resid)) < 0.15
    # stored refit numbers are consistent with the recalled constants within 2 sigma
    rf = lit.BOYER2011_MU_J_DIGITISED["refit_phi_m_fixed"]
    assert abs(rf["mu1"][0] - 0.32) < 2 * rf["mu1"][1]
    assert abs(rf["mu2"][0] - 0.7) < 2 * rf["mu2"][1]


def test_boyer_refit_reproducible():
    scipy_opt = pytest.importorskip("scipy.optimize")
    d = lit.BOYER2011_MU_J_DIGITISED["data"]
    f = lambda J, m1, m2, J0: lit.boyer2011_mu(J, mu1=m1, mu2=m2, J0=J0)
    p, cov = scipy_opt.curve_fit(f, d[:, 0], d[:, 1], p0=(0.32, 0.7, 0.005))
    rf = lit.BOYER2011_MU_J_DIGITISED["refit_phi_m_fixed"]
    for val, key in zip(p, ("mu1", "mu2", "J0")):
        assert val == pytest.approx(rf[key][0], abs=rf[key][1] / 2)


# ---------------- other forms ----------------

def test_krieger_dougherty_and_divergence_forms():
    assert lit.krieger_dougherty_eta_r(0.0, 0.64) == pytest.approx(1.0)
    # slope at phi=0 is the intrinsic viscosity 2.5
    h = 1e-6
    assert (lit.krieger_dougherty_eta_r(h, 0.64) - 1) / h == pytest.approx(2.5, rel=1e-4)
    assert lit.divergence_fit_eta_r(0.29, 0.58, A=1.0) == pytest.approx(4.0)
    with pytest.raises(ValueError):
        lit.divergence_fit_eta_r(0.6, 0.58)


def test_other_correlations_dilute_and_monotone():
    phi = np.linspace(0.0, 0.6, 100)
    for f in (lit.zarraga2000_eta_r, lit.morris_boulay1999_eta_s):
        eta = f(phi)
        assert eta[0] == pytest.approx(1.0)
        assert np.all(np.diff(eta) > 0)
    assert lit.morris_boulay1999_eta_n(0.0) == pytest.approx(0.0)
    assert np.all(np.diff(lit.morris_boulay1999_eta_n(phi)) > 0)


# ---------------- bookkeeping ----------------

def test_every_entry_has_citation_and_source_and_valid_status():
    for name, entry in lit.ALL_ENTRIES.items():
        assert "citation" in entry or "source" in entry, name
        statuses = list(lit.iter_status_fields(entry))
        assert statuses, f"{name} has no status field"
        for path, status in statuses:
            assert status in lit.ALLOWED_STATUS, f"{name}.{path} = {status!r}"


def test_data_sets_have_sources():
    # every numeric data array in the module has a non-empty source string
    for name, entry in lit.ALL_ENTRIES.items():
        if isinstance(entry.get("data"), np.ndarray):
            assert isinstance(entry.get("source"), str) and len(entry["source"]) > 20, name


def test_unverified_numbers_are_flagged():
    # the jamming fractions asked for were not found in a source; they must say so
    jf = lit.MARI2014["jamming_fractions"]
    assert jf["phi_J_mu0"]["status"] == lit.STATUS_MEMORY
    assert jf["phi_J_mu1"]["status"] == lit.STATUS_MEMORY
    assert jf["phi_J_mu1"]["value"] < jf["phi_J_mu0"]["value"]  # friction lowers phi_J
    assert lit.BOYER2011["constants"]["J0"]["status"] == lit.STATUS_MEMORY
    assert lit.MARI2014["eta_r_table"] is None


def test_lf_dem_defaults():
    d = lit.LF_DEM_DEFAULTS
    assert d["status"] == lit.STATUS_VERIFIED
    assert d["lub_reduce_parameter"] == 1e-3
    assert d["lub_max_gap"] == 0.5
    assert d["mu_static"] == 1.0


def test_boyer_reference_values_quoted_in_LITERATURE_md():
    # values quoted in validation/LITERATURE.md (computed from the law with default constants)
    table = {0.30: (3.31, 1.11), 0.40: (7.39, 4.67), 0.50: (31.9, 34.6), 0.55: (145.0, 247.0)}
    for phi, (eta_s, eta_n) in table.items():
        assert lit.boyer2011_eta_r(phi) == pytest.approx(eta_s, rel=0.01)
        assert lit.boyer2011_eta_n(phi) == pytest.approx(eta_n, rel=0.01)
