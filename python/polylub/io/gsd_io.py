"""HOOMD-schema GSD trajectories (readable by gsd, HOOMD-blue, OVITO and freud).

What a frame holds
------------------
Standard HOOMD chunks (single precision, for third-party readers):

* ``configuration/box = [Lx, Ly, Lz, xy, 0, 0]`` with ``xy = δ'/Ly``, ``δ'``
  the Lees–Edwards shift ``γ·Ly mod Lx`` reduced to ``[−Lx/2, Lx/2)``: the
  triclinic box with that tilt has exactly the LE image lattice;
* ``particles/position``: HOOMD's centred convention, ``r = p − L/2`` for the
  primary-box position ``p``, with x moved by a multiple of Lx into the tilted
  cell (``−1/2 ≤ (x − xy·y)/Lx < 1/2``); y and z are never moved, so the
  lab-frame velocity needs no image correction;
* ``particles/diameter = 2a``, ``particles/mass = 4/3 π a³`` (density 1),
  ``particles/velocity`` (lab frame), ``particles/typeid``/``types`` (one type
  per distinct radius, ``"A"``, ``"B"``, ... by increasing radius; more than
  26 distinct radii share type ``"S"``); ``particles/angmom`` is not written;
* ``configuration/step``.

Exact float64 data under ``log/`` (what :func:`read_gsd` uses when present):

* ``log/strain`` (the accumulated strain, not reduced), ``log/time``,
  ``log/box_lengths`` (Lx, Ly, Lz);
* ``log/particles/position64``: the *primary-box* positions ``p`` in
  ``[0, L)`` (not the centred HOOMD ones), ``log/particles/radius``,
  ``log/particles/velocity64``, ``log/particles/omega`` (angular velocity);
* every entry of ``Frame.log``: scalars → ``log/<name>``, per-particle arrays
  → ``log/particles/<name>``.

Files from other programs (no ``log/particles/position64``) are read from the
single-precision chunks: strain = ``xy`` (the reduced strain), positions
``r + L/2`` wrapped into the primary box.

A frame written without velocities reads back with ``velocities=None``;
note that HOOMD-schema readers (which take a chunk missing from a frame from
frame 0) would show frame 0's ``particles/velocity`` for it.

Writing: :func:`write_gsd` with ``mode="w"`` replaces the file atomically;
``mode="a"`` (and :func:`append_gsd`) appends in place — GSD's design keeps
the frames already in the file intact if the writer is killed — then fsyncs.
"""

from __future__ import annotations

import os
from typing import Iterable, Iterator, Union

import numpy as np

from .._atomic import atomic_path, fsync_path
from ._frame import Frame, centred_shift, radius_types, reduced_shift, split_log, wrap_primary

#: Scalar log names written by this module (not allowed in ``Frame.log``).
RESERVED_SCALARS = ("strain", "time", "box_lengths")
#: Per-particle log names (under ``log/particles/``) written by this module.
RESERVED_PARTICLE = ("position64", "radius", "velocity64", "omega")

_ERRORS = (RuntimeError, OSError, KeyError, ValueError, MemoryError, TypeError, EOFError)


def _gsd():
    try:
        import gsd.fl
        import gsd.hoomd
    except ImportError as exc:  # pragma: no cover - gsd is installed in the project venv
        raise ImportError("polylub.io: GSD files need the 'gsd' package (pip install gsd)") from exc
    return gsd


def _fail(path, exc) -> ValueError:
    """A ValueError ``"<path>: <reason>"`` for an exception raised while reading ``path``."""
    if isinstance(exc, ValueError) and str(exc).startswith(os.fspath(path) + ":"):
        return exc
    if isinstance(exc, FileNotFoundError):
        reason = "no such file"
    elif isinstance(exc, OSError) and exc.strerror:
        reason = exc.strerror
    else:
        reason = str(exc) or type(exc).__name__
    return ValueError(f"{os.fspath(path)}: {reason}")


def _raise(path, exc):
    """Re-raise ``exc`` as the ValueError of :func:`_fail` (chained)."""
    err = _fail(path, exc)
    if err is exc:
        raise exc
    raise err from exc


def hoomd_box(box, strain: float) -> np.ndarray:
    """``[Lx, Ly, Lz, xy, 0, 0]`` (float64) for the LE box at ``strain``."""
    Lx, Ly, Lz = (float(v) for v in box)
    tilt = centred_shift(reduced_shift(strain, box), Lx)
    return np.array([Lx, Ly, Lz, tilt / Ly, 0.0, 0.0])


def hoomd_positions(positions, box, strain: float, dtype=np.float32) -> np.ndarray:
    """Primary-box positions → HOOMD centred positions inside the tilted cell.

    The result differs from ``p − L/2`` by ``nx·Lx`` in x only.  With
    ``dtype=np.float32`` the rounded values are nudged by an ulp where needed
    so that they lie inside the single-precision box a reader sees.
    """
    L = np.asarray(box, dtype=np.float64)
    p, _ = wrap_primary(positions, L, reduced_shift(strain, L))
    box6 = hoomd_box(L, strain).astype(dtype).astype(np.float64)
    r = np.empty_like(p)
    r[:, 1] = (p[:, 1] - 0.5 * L[1]).astype(dtype)
    r[:, 2] = (p[:, 2] - 0.5 * L[2]).astype(dtype)
    x = p[:, 0] - 0.5 * L[0]
    r[:, 0] = x - L[0] * np.floor((x + 0.5 * box6[0] - box6[3] * r[:, 1]) / L[0])
    out = r.astype(dtype)
    if np.dtype(dtype) != np.float64:
        _nudge_into_cell(out, box6)
    return out


def _nudge_into_cell(r, box6) -> None:
    """Move rounded coordinates by single ulps until ``0 ≤ fraction < 1`` (in place)."""
    Lx, Ly, Lz, xy = box6[:4]
    for axis, L in ((1, Ly), (2, Lz), (0, Lx)):
        col = r[:, axis]
        for _ in range(8):
            f = col.astype(np.float64) + 0.5 * L
            if axis == 0:
                f -= xy * r[:, 1].astype(np.float64)
            hi, lo = f >= L, f < 0.0
            if not (hi.any() or lo.any()):
                break
            col[hi] = np.nextafter(col[hi], col.dtype.type(-np.inf))
            col[lo] = np.nextafter(col[lo], col.dtype.type(np.inf))


def _as_chunk(name: str, value) -> np.ndarray:
    arr = np.asarray(value)
    if arr.ndim == 0:
        arr = arr.reshape(1)
    if arr.ndim > 2:
        raise ValueError(f"log entry {name!r}: GSD stores only 1- or 2-dimensional arrays")
    if arr.dtype.kind == "b":
        arr = arr.astype(np.uint8)
    return np.ascontiguousarray(arr)


def _to_gsd_frame(frame: Frame):
    gsd = _gsd()
    if not isinstance(frame, Frame):
        raise TypeError(f"expected a polylub.io.Frame, got {type(frame).__name__}")
    scalars, per_particle = split_log(frame, reserved=RESERVED_SCALARS + RESERVED_PARTICLE)
    n, L = frame.n, frame.box
    p, _ = wrap_primary(frame.positions, L, frame.shift)
    types, typeid = radius_types(frame.radii)
    g = gsd.hoomd.Frame()
    g.configuration.step = frame.step
    g.configuration.dimensions = 3
    g.configuration.box = hoomd_box(L, frame.strain).astype(np.float32)
    g.particles.N = n
    g.particles.types = types
    g.particles.typeid = typeid.astype(np.uint32)
    g.particles.position = hoomd_positions(p, L, frame.strain)
    g.particles.diameter = (2.0 * frame.radii).astype(np.float32)
    g.particles.mass = (4.0 / 3.0 * np.pi * frame.radii ** 3).astype(np.float32)
    g.log["strain"] = np.array([frame.strain])
    g.log["time"] = np.array([frame.time])
    g.log["box_lengths"] = L.copy()
    g.log["particles/position64"] = p
    g.log["particles/radius"] = frame.radii.copy()
    if frame.velocities is not None:
        g.particles.velocity = frame.velocities.astype(np.float32)
        g.log["particles/velocity64"] = frame.velocities.copy()
    if frame.omega is not None:
        g.log["particles/omega"] = frame.omega.copy()
    for name, value in scalars.items():
        g.log[name] = _as_chunk(name, value)
    for name, value in per_particle.items():
        g.log["particles/" + name] = _as_chunk(name, value)
    return g


def _frames_list(frames) -> list:
    if isinstance(frames, Frame):
        return [frames]
    return list(frames)


def write_gsd(path, frames: Union[Frame, Iterable[Frame]], mode: str = "w") -> None:
    """Write frames to a GSD file.

    ``mode="w"``: replace ``path`` atomically with the given frames.
    ``mode="a"``: append to ``path`` in place (created if missing).
    All frames are converted (and validated) before the file is touched.
    """
    gsd = _gsd()
    if mode not in ("w", "a"):
        raise ValueError(f"write_gsd: mode must be 'w' or 'a', got {mode!r}")
    converted = [_to_gsd_frame(f) for f in _frames_list(frames)]
    path = os.fspath(path)
    if mode == "a" and os.path.exists(path):
        try:
            with gsd.hoomd.open(path, "a") as traj:
                for g in converted:
                    traj.append(g)
                traj.flush()
        except _ERRORS as exc:
            _raise(path, exc)
        fsync_path(path)
        return
    with atomic_path(path) as tmp:
        with gsd.hoomd.open(tmp, "w") as traj:
            for g in converted:
                traj.append(g)


def append_gsd(path, frame: Frame) -> None:
    """Append one frame to ``path`` in place (creating the file if needed)."""
    write_gsd(path, [frame], mode="a")


def _open(path):
    gsd = _gsd()
    try:
        return gsd.hoomd.open(os.fspath(path), "r")
    except _ERRORS as exc:
        _raise(path, exc)


def gsd_frame_count(path) -> int:
    """Number of frames in a GSD file."""
    with _open(path) as traj:
        return len(traj)


def _chunk(fl, idx: int, name: str):
    return fl.read_chunk(frame=idx, name=name) if fl.chunk_exists(frame=idx, name=name) else None


def _read_frame(traj, idx: int, path) -> Frame:
    fl = traj.file
    g = traj[idx]
    box6 = np.asarray(g.configuration.box, dtype=np.float64)
    where = f"{os.fspath(path)}: frame {idx}"
    if box6[4] != 0.0 or box6[5] != 0.0:
        raise ValueError(f"{where}: box tilts xz/yz = {box6[4]}, {box6[5]} are not a Lees-Edwards box")
    lengths = _chunk(fl, idx, "log/box_lengths")
    L = np.asarray(lengths, dtype=np.float64) if lengths is not None else box6[:3].copy()
    if L.shape != (3,):
        raise ValueError(f"{where}: log/box_lengths has shape {L.shape}")
    strain_chunk = _chunk(fl, idx, "log/strain")
    tilt_file = box6[3] * box6[1]
    if strain_chunk is not None:
        strain = float(np.asarray(strain_chunk).reshape(-1)[0])
        d = centred_shift(reduced_shift(strain, L), L[0]) - tilt_file
        if abs(d - L[0] * round(d / L[0])) > 1e-4 * L[0]:
            raise ValueError(f"{where}: log/strain = {strain!r} disagrees with the box tilt xy = {box6[3]!r}")
    else:
        strain = tilt_file / L[1]
    shift = reduced_shift(strain, L)
    n = int(g.particles.N)
    p64 = _chunk(fl, idx, "log/particles/position64")
    if p64 is not None and np.shape(p64) == (n, 3):
        pos = np.asarray(p64, dtype=np.float64)
    else:
        pos = np.asarray(g.particles.position, dtype=np.float64) + 0.5 * box6[:3]
    pos, _ = wrap_primary(pos, L, shift)
    r64 = _chunk(fl, idx, "log/particles/radius")
    radii = (np.asarray(r64, dtype=np.float64) if r64 is not None and np.shape(r64) == (n,)
             else 0.5 * np.asarray(g.particles.diameter, dtype=np.float64))
    v64 = _chunk(fl, idx, "log/particles/velocity64")
    if v64 is not None and np.shape(v64) == (n, 3):
        vel = np.asarray(v64, dtype=np.float64)
    elif p64 is None and (fl.chunk_exists(frame=idx, name="particles/velocity")
                          or fl.chunk_exists(frame=0, name="particles/velocity")):
        vel = np.asarray(g.particles.velocity, dtype=np.float64)
    else:
        vel = None
    om = _chunk(fl, idx, "log/particles/omega")
    omega = np.asarray(om, dtype=np.float64) if om is not None and np.shape(om) == (n, 3) else None
    t = _chunk(fl, idx, "log/time")
    time = float(np.asarray(t).reshape(-1)[0]) if t is not None else 0.0
    skip = set(RESERVED_SCALARS) | {"particles/" + k for k in RESERVED_PARTICLE}
    log = {}
    for key, value in g.log.items():
        if key in skip:
            continue
        arr = np.array(value)
        if key.startswith("particles/"):
            log[key[len("particles/"):]] = arr
        else:
            log[key] = arr.reshape(()).item() if arr.shape == (1,) else arr
    try:
        return Frame(pos, radii, L, strain=strain, velocities=vel, omega=omega,
                     step=int(g.configuration.step), time=time, log=log)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from exc


def read_gsd(path, index: int = -1) -> Frame:
    """Read frame ``index`` (negative counts from the end) as a :class:`Frame`."""
    with _open(path) as traj:
        count = len(traj)
        i = int(index)
        if not -count <= i < count:
            raise ValueError(f"{os.fspath(path)}: frame index {index} out of range ({count} frames)")
        try:
            return _read_frame(traj, i % count, path)
        except _ERRORS as exc:
            _raise(path, exc)


def iter_gsd(path) -> Iterator[Frame]:
    """Iterate over all frames of a GSD file."""
    with _open(path) as traj:
        for i in range(len(traj)):
            try:
                frame = _read_frame(traj, i, path)
            except _ERRORS as exc:
                _raise(path, exc)
            yield frame


def truncate_gsd(path, n_frames: int) -> None:
    """Keep only the first ``n_frames`` frames (chunks copied verbatim; atomic replace)."""
    gsd = _gsd()
    n_frames = int(n_frames)
    try:
        src = gsd.fl.open(os.fspath(path), "r")
    except _ERRORS as exc:
        _raise(path, exc)
    with src:
        total = src.nframes
        if not 0 <= n_frames <= total:
            raise ValueError(f"{os.fspath(path)}: cannot keep {n_frames} frames of {total}")
        try:
            names = src.find_matching_chunk_names("")
            with atomic_path(path) as tmp:
                with gsd.fl.open(tmp, "w", application=src.application, schema=src.schema,
                                 schema_version=list(src.schema_version)) as dst:
                    for i in range(n_frames):
                        for name in names:
                            if src.chunk_exists(frame=i, name=name):
                                dst.write_chunk(name=name, data=src.read_chunk(frame=i, name=name))
                        dst.end_frame()
        except (RuntimeError, KeyError, MemoryError) as exc:
            _raise(path, exc)


def gsd_series(path) -> dict:
    """Per-frame ``step``, ``strain`` and ``time`` arrays, read without loading particle data."""
    gsd = _gsd()
    try:
        fl = gsd.fl.open(os.fspath(path), "r")
    except _ERRORS as exc:
        _raise(path, exc)
    with fl:
        try:
            steps, strains, times = [], [], []
            box = np.array([1.0, 1.0, 1.0, 0.0, 0.0, 0.0])
            step = 0
            for i in range(fl.nframes):
                b = _chunk(fl, i, "configuration/box")
                box = np.asarray(b, dtype=np.float64) if b is not None else box
                s = _chunk(fl, i, "configuration/step")
                step = int(s[0]) if s is not None else step
                g = _chunk(fl, i, "log/strain")
                t = _chunk(fl, i, "log/time")
                steps.append(step)
                strains.append(float(g[0]) if g is not None else box[3])
                times.append(float(t[0]) if t is not None else 0.0)
        except (RuntimeError, KeyError, MemoryError, IndexError) as exc:
            _raise(path, exc)
    return {"step": np.array(steps, dtype=np.int64), "strain": np.array(strains), "time": np.array(times)}
