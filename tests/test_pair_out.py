"""pair_lubrication(out=...) (issue 14, item 5): results written into caller-owned arrays are those of the
allocating call, bit for bit; bad out arrays name themselves; a call with out= allocates no output-sized
arrays; the geometry errors (checked in C++, in place) name the argument and the pair."""

import tracemalloc

import numpy as np
import pytest

import polylub
from polylub import PairResult


def pairs(M, seed=2):
    rng = np.random.default_rng(seed)
    a = rng.uniform(0.5, 2.0, M)
    b = rng.uniform(0.5, 2.0, M)
    n = rng.normal(size=(M, 3))
    n /= np.linalg.norm(n, axis=1)[:, None]
    x1 = rng.normal(size=(M, 3))
    x2 = x1 + ((a + b) * (1 + rng.uniform(1e-3, 0.2, M) / 2))[:, None] * n
    v = [rng.normal(size=(M, 3)) for _ in range(4)]
    E = np.array([[0, 0.5, 0], [0.5, 0, 0], [0, 0, 0]])
    return dict(x1=x1, x2=x2, a=a, b=b, U1=v[0], U2=v[1], w1=v[2], w2=v[3], E=E, Omega=[0, 0, -0.5])


def empty(M):
    return PairResult(*(np.empty((M, 3)) for _ in range(4)), np.empty((M, 3, 3)), np.empty((M, 3, 3)))


@pytest.mark.parametrize("form", ["simplified", "full", "lammps_poly"])
def test_out_equals_fresh_outputs(form):
    p = pairs(300)
    ref = polylub.pair_lubrication(**p, form=form)
    out = empty(300)
    got = polylub.pair_lubrication(**p, form=form, out=out)
    assert got is out
    for k in ("F1", "F2", "T1", "T2", "S1", "S2"):
        assert np.array_equal(getattr(got, k), getattr(ref, k)), k
    six = [np.empty((300, 3)) for _ in range(4)] + [None, None]  # no stresslets
    r = polylub.pair_lubrication(**p, form=form, out=six)
    # (the kernel without stresslets takes another path: equal to rounding)
    assert r.S1 is None and np.allclose(r.F1, ref.F1, rtol=1e-13, atol=1e-13 * np.abs(ref.F1).max())
    assert np.allclose(r.T2, ref.T2, rtol=1e-13, atol=1e-13 * np.abs(ref.T2).max())


def test_single_pair_out():
    p = {k: (v[0] if isinstance(v, np.ndarray) and v.ndim and len(v) == 5 else v) for k, v in pairs(5).items()}
    ref = polylub.pair_lubrication(**p)
    out = PairResult(*(np.empty(3) for _ in range(4)), np.empty((3, 3)), np.empty((3, 3)))
    polylub.pair_lubrication(**p, out=out)
    assert np.array_equal(out.F1, ref.F1) and np.array_equal(out.S2, ref.S2)


def test_bad_out_names_the_array():
    p = pairs(10)
    e = empty(10)
    good = [e.F1, e.F2, e.T1, e.T2, e.S1, e.S2]
    cases = {
        "out.F2: expected shape": 1, "out.S1: expected a float64": 4, "out.T1: must be C-contiguous": 2,
        "out.T2: must be C-contiguous and writeable": 3,
    }
    for msg, k in cases.items():
        o = list(good)
        if k == 1:
            o[1] = np.empty((9, 3))
        elif k == 4:
            o[4] = np.empty((10, 3, 3), dtype=np.float32)
        elif k == 2:
            o[2] = np.empty((3, 10)).T
        else:
            o[3] = np.empty((10, 3))
            o[3].flags.writeable = False
        with pytest.raises(ValueError, match="^" + msg):
            polylub.pair_lubrication(**p, out=o)
    with pytest.raises(ValueError, match="^out: S1 and S2"):
        polylub.pair_lubrication(**p, out=good[:5] + [None])
    with pytest.raises(ValueError, match="^out: expected a PairResult or six arrays"):
        polylub.pair_lubrication(**p, out=good[:4])


def test_out_allocates_no_outputs():
    M = 20000
    p = pairs(M)
    del p["E"], p["Omega"]
    out = empty(M)
    polylub.pair_lubrication(**p, out=out)
    tracemalloc.start()
    polylub.pair_lubrication(**p, out=out)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    assert peak < 24 * M  # less than one (M, 3) float64 array: only the checks' small temporaries


@pytest.mark.parametrize("use_out", [False, True])
def test_geometry_errors_name_the_pair(use_out):
    p = pairs(4)
    kw = dict(out=empty(4)) if use_out else {}
    q = dict(p, x2=p["x2"].copy())
    q["x2"][1] = q["x1"][1]
    with pytest.raises(ValueError, match=r"^x2: coincides with x1 for pair 1; the normal is undefined"):
        polylub.pair_lubrication(**q, **kw)
    q = dict(p, x2=p["x2"].copy())
    d = q["x2"][2] - q["x1"][2]
    q["x2"][2] = q["x1"][2] + d / np.linalg.norm(d) * (p["a"][2] + p["b"][2] - 0.1)
    with pytest.raises(ValueError, match=r"^x2: spheres touch or overlap \(gap h = -0.1 <= 0 for pair 2\); pass h_min"):
        polylub.pair_lubrication(**q, **kw)
    r = polylub.pair_lubrication(**q, h_min=1e-3, **kw)  # floored: finite
    assert np.all(np.isfinite(r.F1))
    # ... and, without the affine flow (whose relative velocity E·r would see the separation), the pair moved
    # out to the floored gap xi = h_min: the floor sets the scalars, the true geometry only n
    still = dict(E=np.zeros((3, 3)), Omega=np.zeros(3))
    f = dict(q, x2=q["x2"].copy(), **still)
    f["x2"][2] = q["x1"][2] + d / np.linalg.norm(d) * (p["a"][2] + p["b"][2]) * (1.0 + 0.5e-3)
    over = polylub.pair_lubrication(**dict(q, **still), h_min=1e-3)
    at = polylub.pair_lubrication(**f, h_min=1e-3)
    for name in ("F1", "F2", "T1", "T2", "S1", "S2"):
        np.testing.assert_allclose(getattr(over, name), getattr(at, name), rtol=1e-10, atol=1e-10, err_msg=name)
    assert np.linalg.norm(over.F1[2]) > 10.0 * np.linalg.norm(over.F1[0])  # the near-contact pair dominates


def test_bad_values_name_the_argument():
    """Finiteness and the symmetry and trace of E are checked in C++, in place, with the messages of _checks."""
    p = pairs(6)
    for name, k in (("U1", (3, 1)), ("x2", (0, 2)), ("Omega", None)):
        q = dict(p)
        if k is None:
            q[name] = [0.0, np.inf, 0.0]
        else:
            q[name] = p[name].copy()
            q[name][k] = np.nan
        with pytest.raises(ValueError, match=f"^{name}: contains NaN or inf"):
            polylub.pair_lubrication(**q)
    q = dict(p, a=p["a"].copy())
    q["a"][4] = np.inf
    with pytest.raises(ValueError, match="^a: contains NaN or inf"):
        polylub.pair_lubrication(**q)
    E = np.tile(p["E"], (6, 1, 1))
    E[5, 0, 1] += 0.2
    with pytest.raises(ValueError, match=r"^E: must be symmetric \(max \|E - E\^T\| = 0.2\)"):
        polylub.pair_lubrication(**dict(p, E=E))
    with pytest.raises(ValueError, match=r"^E: must be traceless \(max \|tr E\| = 0.3\)"):
        polylub.pair_lubrication(**dict(p, E=p["E"] + 0.1 * np.eye(3)))
    with pytest.raises(ValueError, match=r"^E: expected shape \(3, 3\) or \(M, 3, 3\)"):
        polylub.pair_lubrication(**dict(p, E=np.zeros(3)))
