"""Format dispatch by file extension, conversion and file summaries.

Extensions: ``.gsd`` (HOOMD GSD trajectory), ``.data`` / ``.lmp`` /
``.lammps`` (LAMMPS data file, one frame), ``.xyz`` / ``.extxyz`` (extended
XYZ, one or more frames), ``.dat`` (LF_DEM text configuration, one frame, in
LF_DEM's axes on disk: lfdem.py).  Every read error — unknown extension, missing,
corrupt or malformed file — is a ValueError whose message starts with the
file name.
"""

from __future__ import annotations

import os
import struct
from typing import Iterable, Iterator, List, Union

import numpy as np

from .._atomic import atomic_write_text
from ._frame import Frame
from .gsd_io import gsd_series, iter_gsd, read_gsd, write_gsd
from .lammps_data import read_lammps_data, write_lammps_data
from .lfdem import read_lfdem, write_lfdem
from .lfdem_data import is_lfdem_data, lfdem_rheology, read_lfdem_data
from .xyz import iter_xyz, read_xyz, write_xyz

#: Extension (lower case) → format name.
FORMATS = {".gsd": "gsd", ".data": "lammps", ".lmp": "lammps", ".lammps": "lammps",
           ".xyz": "xyz", ".extxyz": "xyz", ".dat": "lfdem"}
_ONE_FRAME = {"lammps": ("a LAMMPS data file", read_lammps_data, write_lammps_data),
              "lfdem": ("an LF_DEM text configuration", read_lfdem, write_lfdem)}

_UNEXPECTED = (IndexError, KeyError, TypeError, OverflowError, struct.error, UnicodeError, EOFError)


def detect_format(path) -> str:
    """``"gsd"``, ``"lammps"``, ``"xyz"`` or ``"lfdem"`` from the extension of ``path``."""
    ext = os.path.splitext(os.fspath(path))[1].lower()
    if ext not in FORMATS:
        known = ", ".join(sorted(FORMATS))
        raise ValueError(f"{os.fspath(path)}: unknown file extension {ext or '(none)'!r}; known: {known}")
    return FORMATS[ext]


def _guarded(path, fn, *args):
    try:
        return fn(*args)
    except _UNEXPECTED as exc:
        raise ValueError(f"{os.fspath(path)}: unreadable ({type(exc).__name__}: {exc})") from exc


def load(path, index: int = -1) -> Frame:
    """Read frame ``index`` of ``path`` (a LAMMPS data file or an LF_DEM configuration has only frame 0 / -1)."""
    fmt = detect_format(path)
    if fmt == "gsd":
        return _guarded(path, read_gsd, path, index)
    if fmt == "xyz":
        return _guarded(path, read_xyz, path, index)
    what, read, _ = _ONE_FRAME[fmt]
    if index not in (0, -1):
        raise ValueError(f"{os.fspath(path)}: {what} holds one frame; index {index} out of range")
    return _guarded(path, read, path)


def iter_frames(path) -> Iterator[Frame]:
    """All frames of ``path``, in order."""
    fmt = detect_format(path)
    if fmt in _ONE_FRAME:
        yield load(path)
        return
    it = iter_gsd(path) if fmt == "gsd" else iter_xyz(path)
    while True:
        try:
            frame = next(it)
        except StopIteration:
            return
        except _UNEXPECTED as exc:
            raise ValueError(f"{os.fspath(path)}: unreadable ({type(exc).__name__}: {exc})") from exc
        yield frame


def frame_count(path) -> int:
    """Number of frames in ``path``."""
    fmt = detect_format(path)
    if fmt == "gsd":
        return len(_guarded(path, gsd_series, path)["step"])
    if fmt == "xyz":
        return sum(1 for _ in iter_frames(path))
    load(path)
    return 1


def save(path, frames: Union[Frame, Iterable[Frame]]) -> None:
    """Write one frame (or, for GSD and XYZ, several) to ``path``, atomically."""
    fmt = detect_format(path)
    frames = [frames] if isinstance(frames, Frame) else list(frames)
    if fmt == "gsd":
        write_gsd(path, frames, mode="w")
    elif fmt == "xyz":
        write_xyz(path, frames)
    else:
        what, _, write = _ONE_FRAME[fmt]
        if len(frames) != 1:
            raise ValueError(f"{os.fspath(path)}: {what} holds exactly one frame, got {len(frames)}")
        write(path, frames[0])


def convert(src, dst, index: Union[int, None] = -1) -> int:
    """Convert ``src`` to ``dst`` (formats from the extensions); returns the frames written.

    ``index`` selects one frame; ``index=None`` converts all frames (the
    destination must then be GSD or XYZ unless the source has one frame).
    """
    if is_lfdem_data(src):  # an LF_DEM data_* time series: its rheology as CSV, polylub's names and axes
        return _data_to_csv(src, dst)
    detect_format(dst)
    frames: List[Frame] = list(iter_frames(src)) if index is None else [load(src, index)]
    save(dst, frames)
    return len(frames)


def _data_to_csv(src, dst) -> int:
    if os.path.splitext(os.fspath(dst))[1].lower() != ".csv":
        raise ValueError(f"{os.fspath(dst)}: an LF_DEM data file ({os.fspath(src)}) converts to a .csv table")
    cols = lfdem_rheology(read_lfdem_data(src))
    names = list(cols)
    rows = np.column_stack([cols[k] for k in names]) if names else np.zeros((0, 0))
    text = ",".join(names) + "\n" + "".join(",".join(format(v, ".12g") for v in r) + "\n" for r in rows)
    atomic_write_text(dst, text)
    return len(rows)


def info(path) -> dict:
    """Summary of ``path``; particle statistics are those of the last frame.

    Keys: ``path, format, frames, n, volume_fraction, radius_min, radius_max,
    radius_distinct, box, strain, step, time`` (``strain``/``step``/``time``
    are ``[min, max]`` over all frames), ``velocities, omega`` (bool),
    ``log_scalars``, ``log_per_particle`` (names).  For an empty GSD file
    the per-frame entries are None.
    """
    fmt = detect_format(path)
    out = {"path": os.fspath(path), "format": fmt}
    if fmt == "gsd":
        series = _guarded(path, gsd_series, path)
        count = len(series["step"])
        last = load(path, -1) if count else None
    else:
        frames = list(iter_frames(path))
        count, last = len(frames), (frames[-1] if frames else None)
        series = {"step": np.array([f.step for f in frames], dtype=np.int64),
                  "strain": np.array([f.strain for f in frames]), "time": np.array([f.time for f in frames])}
    out["frames"] = count
    if last is None:
        out.update(dict.fromkeys(("n", "volume_fraction", "radius_min", "radius_max", "radius_distinct",
                                  "box", "strain", "step", "time", "velocities", "omega",
                                  "log_scalars", "log_per_particle")))
        return out
    r = last.radii
    out.update({
        "n": last.n,
        "volume_fraction": last.volume_fraction,
        "radius_min": float(r.min()) if r.size else None,
        "radius_max": float(r.max()) if r.size else None,
        "radius_distinct": int(np.unique(r).size),
        "box": [float(v) for v in last.box],
        "strain": [float(series["strain"].min()), float(series["strain"].max())],
        "step": [int(series["step"].min()), int(series["step"].max())],
        "time": [float(series["time"].min()), float(series["time"].max())],
        "velocities": last.velocities is not None,
        "omega": last.omega is not None,
    })
    scalars, per = [], []
    for name, value in last.log.items():
        arr = np.asarray(value)
        (per if arr.ndim >= 1 and arr.shape[0] == last.n else scalars).append(name)
    out["log_scalars"], out["log_per_particle"] = sorted(scalars), sorted(per)
    return out


def _range(v, fmt="{:.6g}") -> str:
    lo, hi = v
    return fmt.format(lo) if lo == hi else f"{fmt.format(lo)} .. {fmt.format(hi)}"


def format_info(d: dict) -> str:
    """Human-readable multi-line rendering of :func:`info`'s dict."""
    lines = [f"file:            {d['path']}", f"format:          {d['format']}", f"frames:          {d['frames']}"]
    if d.get("n") is None:
        return "\n".join(lines)
    box = d["box"]
    lines += [
        f"particles:       {d['n']}  (last frame)",
        f"volume fraction: {d['volume_fraction']:.6g}",
    ]
    if d["radius_min"] is not None:
        lines.append(f"radii:           {d['radius_min']:.6g} .. {d['radius_max']:.6g}"
                     f"  ({d['radius_distinct']} distinct)")
    lines += [
        f"box:             {box[0]:.6g} x {box[1]:.6g} x {box[2]:.6g}",
        f"strain:          {_range(d['strain'])}",
        f"step:            {_range(d['step'], '{:d}')}",
        f"time:            {_range(d['time'])}",
        f"velocities:      {'yes' if d['velocities'] else 'no'}",
        f"angular vel.:    {'yes' if d['omega'] else 'no'}",
        f"log scalars:     {', '.join(d['log_scalars']) or '-'}",
        f"log per-particle:{' ' + ', '.join(d['log_per_particle']) if d['log_per_particle'] else ' -'}",
    ]
    return "\n".join(lines)
