"""Argument checking shared by the public functions: every error names its argument."""

from __future__ import annotations

import numpy as np


def as_float_array(value, name: str, finite: bool = True) -> np.ndarray:
    """float64 array of ``value``; finite=False leaves the NaN/inf check to the caller (the pair batch checks
    its inputs in C++, in place)."""
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected numbers, got {type(value).__name__}") from None
    if finite and not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: contains NaN or inf")
    return arr


def positive(arr: np.ndarray, name: str) -> np.ndarray:
    if np.any(arr <= 0):
        raise ValueError(f"{name}: must be > 0 (got min {arr.min():g})")
    return arr


def choice(value, name: str, allowed) -> str:
    if value not in allowed:
        raise ValueError(f"{name}: unknown value {value!r}; expected one of {', '.join(map(repr, allowed))}")
    return value


def vector(value, name: str, finite: bool = True) -> np.ndarray:
    arr = as_float_array(value, name, finite)
    if arr.ndim not in (1, 2) or arr.shape[-1] != 3:
        raise ValueError(f"{name}: expected shape (3,) or (M, 3), got {arr.shape}")
    return arr


def per_pair_scalar(value, name: str, finite: bool = True) -> np.ndarray:
    arr = as_float_array(value, name, finite)
    if arr.ndim > 1:
        raise ValueError(f"{name}: expected a scalar or shape (M,), got {arr.shape}")
    return arr


def strain_rate(value, name: str = "E", values: bool = True) -> np.ndarray:
    """A (3, 3) or (M, 3, 3) rate of strain; values=False checks the shape only (the pair batch checks
    finiteness, symmetry and trace in C++, in place, with the same tolerances and messages)."""
    arr = as_float_array(value, name, values)
    if arr.ndim not in (2, 3) or arr.shape[-2:] != (3, 3):
        raise ValueError(f"{name}: expected shape (3, 3) or (M, 3, 3), got {arr.shape}")
    if not values:
        return arr
    scale = np.abs(arr).max(axis=(-2, -1))
    tol = 1e-12 * np.where(scale > 0, scale, 1.0)
    asym = np.abs(arr - np.swapaxes(arr, -1, -2)).max(axis=(-2, -1))
    if np.any(asym > tol):
        raise ValueError(f"{name}: must be symmetric (max |E - E^T| = {asym.max():.3g})")
    trace = np.abs(np.trace(arr, axis1=-2, axis2=-1))
    if np.any(trace > tol):
        raise ValueError(f"{name}: must be traceless (max |tr E| = {trace.max():.3g})")
    return arr
