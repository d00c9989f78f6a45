"""Bounded rheology tables (coarsen.py, issue 14): each row is the trapezoid time average of the per-step records
of its strain interval, and the span-weighted mean of the rows is the time mean of the records themselves.

The references are written here from the definition with numpy's trapezoid rule over the records of each row."""

import json
import math

import numpy as np
import pytest

from polylub.coarsen import MAX_FIELDS, Coarsener
from polylub.rheology import FIELDS, PARTS, Rheology, StressHistory, _tensor

NAMES = [f[0] for f in FIELDS]
INT = {f[0] for f in FIELDS if f[1]}


def synthetic(H=401, seed=3, rate_control=False, viscosity=2.0):
    """Records with uneven steps, a fluctuating shear rate (stress control) and random stresses and counts."""
    rng = np.random.default_rng(seed)
    dt = np.r_[0.0, rng.uniform(0.2e-3, 1.8e-3, H - 1)]
    rate = np.full(H, 1.5) if rate_control else rng.uniform(0.5, 2.0, H)
    time = np.cumsum(dt)
    strain = np.r_[0.0, np.cumsum(0.5 * (rate[1:] + rate[:-1]) * dt[1:])]
    rec = {n: (rng.integers(0, 50, H) if n in INT else rng.uniform(0.0, 1.0, H)) for n in NAMES}
    rec.update(step=np.arange(H), strain=strain, time=time, shear_rate=rate, rate_unit=np.abs(rate), dt=dt)
    dim = {p: _tensor(rng.normal(3.0, 1.0, (H, 6))) for p in PARTS}  # dimensional stresses
    parts = {p: v / (viscosity * rate)[:, None, None] for p, v in dim.items()}
    return StressHistory(rec, parts, n=100, viscosity=viscosity), dim


def trap(x, t, lo, hi):
    """Mean of x over records lo..hi by the trapezoid rule in t."""
    return np.trapezoid(x[lo:hi + 1], t[lo:hi + 1], axis=0) / (t[hi] - t[lo])


def test_rows_are_trapezoid_time_averages():
    h, dim = synthetic()
    every = 0.01
    rows = Coarsener(every).rows(h)
    assert rows.span[0] == 0 and rows.step[0] == 0 and np.all(rows.span[1:] > 0)
    ends = np.asarray(rows.step, dtype=int)
    t = h.time
    for r in range(1, len(rows)):
        lo, hi = ends[r - 1], ends[r]
        assert rows.span[r] == pytest.approx(t[hi] - t[lo], rel=1e-12)
        assert rows.dt[r] == pytest.approx((t[hi] - t[lo]) / (hi - lo), rel=1e-12)
        assert rows.strain[r] == h.strain[hi] and rows.time[r] == t[hi]
        rate = trap(h.shear_rate, t, lo, hi)
        assert rows.shear_rate[r] == pytest.approx(rate, rel=1e-12)
        for p in PARTS:  # the mean dimensional stress, in units of mu <rate>_row
            ref = trap(dim[p], t, lo, hi) / (h.viscosity * rate)
            assert np.allclose(rows.parts[p][r], ref, rtol=1e-11, atol=1e-13), p
        assert rows.contacts[r] == pytest.approx(trap(h.contacts.astype(float), t, lo, hi), rel=1e-12)
        for n in MAX_FIELDS:
            assert rows.records[n][r] == np.max(h.records[n][lo + 1:hi + 1])
        # each row ends at the last record before its edge of strain, the next record lies beyond it
        if r < len(rows) - 1:
            assert np.floor(h.strain[hi] / every - 1e-9) < np.floor(h.strain[hi + 1] / every - 1e-9)
            assert np.floor(h.strain[lo + 1] / every - 1e-9) == np.floor(h.strain[hi] / every - 1e-9)
    assert ends[-1] == len(h) - 1


@pytest.mark.parametrize("control", ["rate", "stress"])
def test_summary_of_rows_is_the_summary_of_records(control):
    h, _ = synthetic(rate_control=control == "rate")
    rows = Coarsener(0.013).rows(h)
    fine = Rheology.from_history(h, 0.0, control, 3.0, detect=False)
    coarse = Rheology.from_history(rows, 0.0, control, 3.0, detect=False)
    for k in ("eta_r", "N1", "N2", "pressure", "shear_rate", "contact_number"):
        assert getattr(coarse, k) == pytest.approx(getattr(fine, k), rel=1e-11), k
    assert coarse.strain_window == fine.strain_window
    # a skipped transient: the rows that begin after it, the records after it (one row apart at most)
    fine = Rheology.from_history(h, 0.2, control, 3.0, detect=False)
    coarse = Rheology.from_history(rows, 0.2, control, 3.0, detect=False)
    assert coarse.eta_r == pytest.approx(fine.eta_r, rel=0.02)
    assert abs(coarse.strain_window[0] - 0.2) <= 0.013 + 2e-3
    # with the detected window (each on its own grid), within the error bars
    fine = Rheology.from_history(h, 0.0, control, 3.0)
    coarse = Rheology.from_history(rows, 0.0, control, 3.0)
    assert abs(coarse.eta_r - fine.eta_r) < 2 * math.hypot(coarse.eta_r_err, fine.eta_r_err)


def test_segments_with_a_json_state_give_the_same_rows():
    h, _ = synthetic(H=600)
    whole = Coarsener(0.01)
    out_a, out_b = [], []
    b = Coarsener(0.01)
    for lo, hi in ((0, 150), (150, 151), (151, 420), (420, 600)):
        seg = StressHistory({n: h.records[n][lo:hi] for n in NAMES}, {p: h.parts[p][lo:hi] for p in PARTS},
                            n=h.n, viscosity=h.viscosity)
        out_a.append(whole.rows(seg))
        b = Coarsener(0.01, json.loads(json.dumps(b.state())))  # as a resumed run reads it
        out_b.append(b.rows(seg))
    for ra, rb in zip(out_a, out_b):
        for n in NAMES:
            assert np.array_equal(ra.records[n], rb.records[n]), n
        for p in PARTS:
            assert np.array_equal(ra.parts[p], rb.parts[p]), p
    # the rows of the segments still cover every step once: their span-weighted mean is the records' mean
    span = np.concatenate([r.span for r in out_a])
    eta = np.concatenate([r.eta_r * r.shear_rate for r in out_a])  # dimensional / viscosity
    ref = np.trapezoid(h.eta_r * h.shear_rate, h.time) / (h.time[-1] - h.time[0])
    assert np.sum(span * eta) / np.sum(span) == pytest.approx(ref, rel=1e-12)
    assert np.concatenate([r.step for r in out_a])[-1] == 599


def test_every_zero_writes_the_records():
    h, _ = synthetic(H=50)
    rows = Coarsener(0.0).rows(h)
    assert len(rows) == len(h) and np.all(rows.span == 0)
    assert np.array_equal(rows.step, h.step) and np.allclose(rows.eta_r, h.eta_r, rtol=1e-12)
