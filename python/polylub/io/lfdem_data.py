"""LF_DEM's ``data_*.dat`` time series (``../shared/spec/lfdem.md`` §8.4), read by column name.

The file::

    # LF_DEM version ...
    # np 500
    # VF 0.55
    # Lx 17.7...   (# Ly, # Lz)
    # flow_type shear
    # data in hydro units.
    #1: time
    #2: cumulated shear strain
    ...
    #37-39: shear strain          (a quantity of several columns)
                                  (a blank line)
    0 0 1 28.1306 ...             (one row per output, 6 significant digits)

Columns are read by name, since the set of stress groups varies.  ``lfdem_rheology`` maps the rheology
to polylub's names and units: LF_DEM's ``viscosity`` (η/η0), ``N1 viscosity`` (σ_xx − σ_zz with z its
gradient axis), ``N2 viscosity`` (σ_zz − σ_yy, y its vorticity) and ``particle pressure`` are polylub's
``eta_r``, ``N1`` (σ_xx − σ_yy, y polylub's gradient), ``N2`` (σ_yy − σ_zz) and ``pressure`` in units of
μγ̇, for data written in hydro units (``-r 1h``).
"""

from __future__ import annotations

import os
import re

import numpy as np

__all__ = ["read_lfdem_data", "lfdem_rheology", "is_lfdem_data", "RHEOLOGY"]

_COL = re.compile(r"^#\s*(\d+)(?:-(\d+))?\s*:\s*(.+?)\s*$")
#: polylub's name of each LF_DEM rheology column
RHEOLOGY = {"cumulated shear strain": "strain", "shear rate": "shear_rate", "viscosity": "eta_r",
            "N1 viscosity": "N1", "N2 viscosity": "N2", "particle pressure": "pressure",
            "contact number": "contact_number", "time": "time"}


def _fail(path, msg):
    return ValueError(f"{os.fspath(path)}: {msg}")


def is_lfdem_data(path) -> bool:
    """Whether the file starts as an LF_DEM output file (``# LF_DEM version``)."""
    try:
        with open(path, encoding="utf-8") as f:
            return f.readline().startswith("# LF_DEM")
    except (OSError, UnicodeDecodeError):
        return False


def read_lfdem_data(path) -> dict:
    """{"header": {np, VF, Lx, Ly, Lz, flow_type, units}, "columns": {name: (rows,) or (rows, m) array}}.
    Raises ValueError naming the file and the line: a missing or malformed header, column numbers that do not
    follow each other, a row with another number of fields than the columns declared, a non-number."""
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
    except OSError as e:
        raise _fail(path, f"cannot read ({e.strerror})") from None
    except UnicodeDecodeError:
        raise _fail(path, "not a text file") from None
    if not lines or not lines[0].startswith("# LF_DEM"):
        raise _fail(path, "line 1: not an LF_DEM output file (expected '# LF_DEM version ...')")
    header, cols, k = {}, [], 1
    while k < len(lines) and lines[k].startswith("#"):
        line = lines[k]
        m = _COL.match(line)
        if m:
            lo, hi = int(m.group(1)), int(m.group(2) or m.group(1))
            expect = cols[-1][2] + 1 if cols else 1
            if lo != expect or hi < lo:
                raise _fail(path, f"line {k + 1}: column {lo} where column {expect} was expected ({line!r})")
            cols.append((m.group(3), lo, hi))
        else:
            body = line[1:].strip()
            if body.startswith("data in ") and body.endswith("units."):
                header["units"] = body[len("data in "):-len(" units.")]
            else:
                key, _, value = body.partition(" ")
                if key == "np":
                    try:
                        header[key] = int(value)
                    except ValueError:
                        raise _fail(path, f"line {k + 1}: np is not an integer ({value!r})") from None
                elif key in ("VF", "Lx", "Ly", "Lz"):
                    try:
                        header[key] = float(value)
                    except ValueError:
                        raise _fail(path, f"line {k + 1}: {key} is not a number ({value!r})") from None
                elif key:
                    header[key] = value.strip()
        k += 1
    if not cols:
        raise _fail(path, "no column definitions ('#k: name' lines) in the header")
    width = cols[-1][2]
    rows = []
    for j in range(k, len(lines)):
        text = lines[j].strip()
        if not text:
            continue
        fields = text.split()
        if len(fields) != width:
            raise _fail(path, f"line {j + 1}: {len(fields)} fields, the header declares {width} columns")
        try:
            rows.append([float(v) for v in fields])
        except ValueError:
            raise _fail(path, f"line {j + 1}: not a row of numbers ({text[:60]!r})") from None
    data = np.array(rows, dtype=float).reshape(-1, width)
    columns = {}
    for name, lo, hi in cols:
        columns[name] = data[:, lo - 1] if lo == hi else data[:, lo - 1:hi]
    return {"header": header, "columns": columns}


def lfdem_rheology(data: dict) -> dict:
    """The rheology of read_lfdem_data's result under polylub's names (RHEOLOGY; the columns present)."""
    units = data["header"].get("units", "hydro")
    if units != "hydro":
        raise ValueError(f"units: the data are in {units!r} units; only hydro units (-r 1h) map onto polylub's "
                         "units of mu*gamma_dot")
    return {ours: data["columns"][theirs] for theirs, ours in RHEOLOGY.items() if theirs in data["columns"]}
