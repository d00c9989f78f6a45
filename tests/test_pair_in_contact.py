"""The in-contact rule of the pair API (include/polylub/pair.hpp, carries_lubrication), the one the engine
(``lubrication_in_contact``) and the plugin (``in_contact``) use: "frozen" gives a touching or overlapping pair
the lubrication of the regularised gap at contact, "off" none."""

import numpy as np
import pytest

import polylub


def _pairs(xis, seed=4):
    rng = np.random.default_rng(seed)
    M = len(xis)
    a, b = rng.uniform(0.8, 1.2, M), rng.uniform(1.0, 1.5, M)
    n = rng.normal(size=(M, 3))
    n /= np.linalg.norm(n, axis=1)[:, None]
    x1 = rng.normal(size=(M, 3))
    x2 = x1 + ((a + b) * (1 + 0.5 * np.asarray(xis)))[:, None] * n
    return dict(x1=x1, x2=x2, a=a, b=b, U1=rng.normal(size=(M, 3)), U2=rng.normal(size=(M, 3)),
                w1=rng.normal(size=(M, 3)), w2=rng.normal(size=(M, 3)))


@pytest.mark.parametrize("form", ["simplified", "full"])
def test_off_drops_only_the_pairs_in_contact(form):
    xis = [-0.02, -1e-5, -1e-9, 1e-4, 0.003, 0.2]  # (xi = 0 exactly is not representable in x2)
    p = _pairs(xis)
    frozen = polylub.pair_lubrication(**p, form=form, h_min=1e-3)
    off = polylub.pair_lubrication(**p, form=form, h_min=1e-3, in_contact="off")
    for k, xi in enumerate(xis):
        for name in ("F1", "F2", "T1", "T2", "S1", "S2"):
            g, f = getattr(off, name)[k], getattr(frozen, name)[k]
            if xi <= 0:
                assert not np.any(g), (k, name)
                assert np.any(f), (k, name)  # frozen: lubricated
            else:
                assert np.array_equal(g, f), (k, name)


def test_frozen_is_the_lubrication_at_contact():
    """At xi <= 0 "frozen" floors the scalars at h_min: the same forces as the same pair (normal, radii,
    velocities) at a gap below h_min (the simplified form sees the geometry only through n and the scalars)."""
    p = _pairs([-0.01])
    q = {k: np.concatenate([v, v]) for k, v in p.items()}
    n = (p["x2"][0] - p["x1"][0]) / np.linalg.norm(p["x2"][0] - p["x1"][0])
    q["x2"][1] = q["x1"][1] + (q["a"][1] + q["b"][1]) * (1 + 0.5 * 5e-4) * n  # xi = 5e-4 < h_min
    r = polylub.pair_lubrication(**q, h_min=1e-3)
    for name in ("F1", "T1", "T2"):
        assert np.allclose(getattr(r, name)[0], getattr(r, name)[1], rtol=1e-13, atol=0), name


def test_bad_in_contact():
    p = _pairs([0.1])
    with pytest.raises(ValueError, match="^in_contact: unknown value 'maybe'"):
        polylub.pair_lubrication(**p, h_min=1e-3, in_contact="maybe")
    with pytest.raises(ValueError, match="^in_contact: 'off' acts on touching pairs, which need h_min"):
        polylub.pair_lubrication(**p, in_contact="off")
