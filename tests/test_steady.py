"""steady.py (issue 14): the statistical inefficiency and the equilibration detection against pymbar.timeseries
(an independent, maintained implementation of the same published estimators), the error bar against the
exact one of an AR(1) process, and the verdict on stationary, drifting and short series."""

import math

import numpy as np
import pytest

from polylub import steady

pymbar_ts = pytest.importorskip("pymbar.timeseries")  # installed by make test (requirements-dev.txt)


def ar1(T, phi, seed, mean=10.0, sd=1.0):
    rng = np.random.default_rng(seed)
    x = np.empty(T)
    x[0] = rng.normal(0, sd / math.sqrt(1 - phi * phi))
    e = rng.normal(0, sd, T)
    for k in range(1, T):
        x[k] = phi * x[k - 1] + e[k]
    return mean + x


@pytest.mark.parametrize("phi,seed", [(0.0, 1), (0.5, 2), (0.9, 3), (0.97, 4)])
def test_statistical_inefficiency_is_pymbars(phi, seed):
    x = ar1(3000, phi, seed)
    assert steady.statistical_inefficiency(x) == pytest.approx(pymbar_ts.statistical_inefficiency(x), rel=1e-9)
    for mintime in (1, 10):
        assert steady.statistical_inefficiency(x, mintime) == pytest.approx(
            pymbar_ts.statistical_inefficiency(x, mintime=mintime), rel=1e-9)


def test_statistical_inefficiency_of_ar1_is_the_exact_one():
    # g = (1 + phi)/(1 - phi) for AR(1); the estimator's scatter over 20 long series
    phi = 0.8
    g = [steady.statistical_inefficiency(ar1(20000, phi, s)) for s in range(20)]
    assert np.mean(g) == pytest.approx((1 + phi) / (1 - phi), rel=0.08)


def test_equilibration_is_pymbars():
    x = ar1(1500, 0.9, 7)
    x[:200] += np.linspace(8.0, 0.0, 200)  # a transient
    t0, g, neff = steady.detect_equilibration(x, starts=x.size)
    r0, rg, rneff = pymbar_ts.detect_equilibration(x, nskip=1)
    # pymbar searches with its fast estimator of g (increasing lag increments); the start agrees, and our g is
    # its exact estimator on the window
    assert t0 == r0 and g == pytest.approx(pymbar_ts.statistical_inefficiency(x[t0:]), rel=1e-9)
    assert neff == pytest.approx((x.size - t0 + 1) / g, rel=1e-12) and t0 >= 150


def test_error_bar_covers_the_true_mean():
    # the standard error sqrt(var g / T) of 200 AR(1) series: about 68 % of the means within 1 sigma
    inside = []
    for s in range(200):
        x = ar1(1000, 0.9, 100 + s)
        e = math.sqrt(np.var(x) * steady.statistical_inefficiency(x) / x.size)
        inside.append(abs(np.mean(x) - 10.0) < e)
    assert 0.55 < np.mean(inside) < 0.80


def test_verdict_stationary_drifting_short():
    width = 1e-3
    c = (np.arange(3000) + 0.5) * width  # strain 0..3
    ok = [steady.verdict(c, ar1(3000, 0.95, s), 1.0, 3.0, width).stationary for s in range(20)]
    assert sum(ok) >= 19  # at most one false alarm in 20 stationary runs
    # eta_r climbs by 30 % over the run, with 6 % fluctuations (make run before issue 14: 36 to 47, ± 1.4)
    y = ar1(3000, 0.95, 50, sd=0.2) + np.linspace(0.0, 3.0, 3000)
    v = steady.verdict(c, y, 1.0, 3.0, width)
    assert not v.stationary and ("drifts" in v.note or "may not be over" in v.note) and v.suggest_strain >= 1.0
    v = steady.verdict(c[:200], ar1(200, 0.99, 51), 0.0, 0.2, width)  # 0.2 strain of a slow series
    assert not v.stationary and "independent samples" in v.note and v.suggest_strain > 0
    t = ar1(3000, 0.95, 52)
    t[1000:1600] += np.linspace(6.0, 0.0, 600)  # a transient that outlasts skip_strain = 1
    v = steady.verdict(c, t, 1.0, 3.0, width)
    assert v.stationary and 1.3 < v.steady_from < 2.0


def test_short_window_note_never_rounds_up_to_the_threshold(monkeypatch):
    """The note's count of independent samples is rounded down: a window just short of MIN_NEFF must not read
    as holding it (the rigid thickening sweep printed "10.0 independent samples (at least 10 needed)")."""
    import re
    width = 1e-3
    c = (np.arange(200) + 0.5) * width
    y = ar1(200, 0.99, 51)
    neff = steady.verdict(c, y, 0.0, 0.2, width).n_effective
    monkeypatch.setattr(steady, "MIN_NEFF", neff + 1e-6)
    v = steady.verdict(c, y, 0.0, 0.2, width)
    shown = float(re.search(r"holds only ([0-9.]+) independent samples", v.note).group(1))
    assert not v.stationary
    assert shown <= v.n_effective < steady.MIN_NEFF
