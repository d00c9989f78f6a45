"""Jamming-point diagnostics of a measured flow curve (docs/validation.md §2.6).

The divergence fits, with the exponent fixed or free, are polylub.flowcurve's
(``fit_divergence``, ``profile_beta``).  This module adds an estimator that
does not assume the exponent:

* ``isostatic_crossing``: the phi at which the mean contact number of the spheres that
  carry contacts (rattlers excluded, Z / contact_fraction) extrapolates to an isostatic
  value, Z_iso = 6 for frictionless spheres (2 x 3 translational degrees of freedom per
  sphere, e.g. O'Hern et al., PRE 68, 011306 (2003)).  A linear fit through the densest
  points; a heuristic bracket, not a measurement of phi_J.

All take plain sequences, so tests can feed synthetic data.
"""

from __future__ import annotations

import numpy as np


def isostatic_crossing(phi, z, z_iso=6.0, last=3):
    """Linear extrapolation of Z(phi) through the ``last`` densest points to Z = z_iso.

    Returns dict(phi_iso, slope, points) or None when Z does not grow."""
    x = np.asarray(phi, float)
    z = np.asarray(z, float)
    order = np.argsort(x)
    xs, zs = x[order][-last:], z[order][-last:]
    if xs.size < 2:
        return None
    slope, icpt = np.polyfit(xs, zs, 1)
    if slope <= 0:
        return None
    return dict(phi_iso=float((z_iso - icpt) / slope), slope=float(slope), points=[float(v) for v in xs],
                z_iso=float(z_iso))
