"""LF_DEM's parameter file (``../shared/spec/lfdem.md`` §8.3), read with LF_DEM's own rules.

Statements are ``key = value;``; all whitespace is removed first.  Comments are ``/* ... */`` only, and a
comment discards everything before its closing ``*/`` in its ``;``-chunk, so a comment must come before the
statement it shares a chunk with: one written after the value wipes the statement, and the empty statement
left is an error (as in LF_DEM).  ``//`` is an error.  Text after the last ``;`` is ignored.  Booleans are
``true``/``false``; every key must be known; a dimensional value carries a unit suffix (§1.2: the first
character in a–z other than ``e``, so ``1e-3h`` is 1e-3 in hydro units), kept as (value, suffix).

``read_lfdem_params(path)`` returns {key: value}: bool, int, float, str, or (float, suffix) for the
dimensional keys.  Errors name the file and the statement (its 1-based number and text) or the key.
"""

from __future__ import annotations

import os
import re

__all__ = ["read_lfdem_params", "PARAM_KINDS", "SUFFIXES"]

#: the unit suffixes of §1.2 (hydro, repulsion, brownian, cohesion, critical load, ft_max, the springs, stress)
SUFFIXES = ("h", "r", "b", "c", "cl", "ft", "kn", "kt", "kr", "s")

_B, _I, _F, _D, _S = "bool", "int", "float", "dimensional", "str"
#: the keys of §8.3 and their kinds
PARAM_KINDS = {
    "lubrication_model": _S, "lub_max_gap": _F, "lub_reduce_parameter": _F, "sd_coeff": _F,
    "friction_model": _I, "mu_static": _F, "mu_dynamic": _F, "mu_rolling": _F,
    "kn": _D, "kt": _D, "kr": _D, "contact_relaxation_time": _D, "contact_relaxation_time_tan": _D,
    "repulsion": _D, "repulsive_length": _F, "repulsive_max_length": _F, "critical_load": _D, "cohesion": _D,
    "ft_max": _D, "interaction_range": _F,
    "integration_method": _I, "fixed_dt": _B, "dt": _D, "disp_max": _F, "dt_min": _D, "dt_max": _D,
    "time_end": _D, "time_interval_output_data": _D, "time_interval_output_config": _D, "log_time_interval": _B,
    "initial_log_time": _D,
    "auto_determine_knkt": _B, "overlap_target": _F, "disp_tan_target": _F, "memory_strain_avg": _F,
    "memory_strain_k": _F, "start_adjust": _F, "min_kn_auto_det": _D, "max_kn_auto_det": _D,
    "min_kt_auto_det": _D, "max_kt_auto_det": _D, "min_dt_auto_det": _D, "max_dt_auto_det": _D,
    "origin_zero_flow": _B, "out_data_particle": _B, "out_data_interaction": _B, "out_binary_conf": _B,
    "out_particle_stress": _B, "theta_shear": _F,
}

_NUM = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")


def _fail(path, msg):
    return ValueError(f"{os.fspath(path)}: {msg}")


def _value(path, n, key, raw):
    kind = PARAM_KINDS[key]
    if kind == _S:
        return raw
    if kind == _B:
        if raw not in ("true", "false"):
            raise _fail(path, f"{key}: expected true or false, got {raw!r} (statement {n})")
        return raw == "true"
    m = _NUM.match(raw)
    if not m:
        raise _fail(path, f"{key}: not a number: {raw!r} (statement {n})")
    num, rest = m.group(0), raw[m.end():]
    if kind == _D:
        if rest not in SUFFIXES:
            raise _fail(path, f"{key}: a dimensional value needs a unit suffix ({', '.join(SUFFIXES)}), got "
                              f"{raw!r} (statement {n})")
        return float(num), rest
    if rest:
        raise _fail(path, f"{key}: expected a plain number, got {raw!r} (statement {n})")
    if kind == _I:
        if not re.fullmatch(r"[+-]?\d+", num):
            raise _fail(path, f"{key}: expected an integer, got {raw!r} (statement {n})")
        return int(num)
    return float(num)


def read_lfdem_params(path) -> dict:
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise _fail(path, f"cannot read ({e.strerror})") from None
    except UnicodeDecodeError:
        raise _fail(path, "not a text file") from None
    text = re.sub(r"\s+", "", text)
    if "//" in text:
        raise _fail(path, "'//' comments are not allowed in an LF_DEM parameter file (use /* ... */)")
    chunks = text.split(";")[:-1]  # the text after the last ';' is ignored
    out = {}
    for n, chunk in enumerate(chunks, 1):
        raw = chunk
        if "*/" in chunk:  # a comment discards everything before its end, in its chunk
            chunk = chunk[chunk.rindex("*/") + 2:]
        if "/*" in chunk:
            raise _fail(path, f"statement {n}: an unterminated /* comment ({raw[:60]!r})")
        if not chunk:
            raise _fail(path, f"statement {n}: empty (a comment after a value wipes its statement: put comments "
                              f"before the key) ({raw[:60]!r})")
        key, eq, value = chunk.partition("=")
        if not eq or not key or not value:
            raise _fail(path, f"statement {n}: expected key = value, got {chunk[:60]!r}")
        if key not in PARAM_KINDS:
            raise _fail(path, f"{key}: not a parameter that polylub reads from LF_DEM files (statement {n}; "
                              "the keys: polylub.io.lfdem_params.PARAM_KINDS)")
        out[key] = _value(path, n, key, value)
    return out
