"""Exact two-sphere results written from the classical solutions (independent of polylub)."""

from __future__ import annotations


def rotlet_images(lam, xi, tol=1e-18, itmax=10 ** 6):
    """Exact X_C^11, X_C^21 (= X_C^12) in units of 8 pi mu a^3: sphere 1 (radius 1,
    centre 0) rotating about the line of centres, sphere 2 (radius lam) fixed, at
    dimensionless gap xi = 2h/(1 + lam).  The image of an axial rotlet in a sphere
    is an axial rotlet at the inverse point, of strength -(radius/distance)^3
    (Jeffery 1915); the torques are the summed strengths."""
    R = (1 + lam) * (1 + xi / 2)
    z, L, S1, S2 = 0.0, 1.0, 1.0, 0.0
    for _ in range(itmax):
        D = R - z
        z = R - lam * lam / D
        L = -L * (lam / D) ** 3
        S2 += L
        L = -L / z ** 3
        z = 1 / z
        S1 += L
        if abs(L) < tol:
            break
    return S1, S2
