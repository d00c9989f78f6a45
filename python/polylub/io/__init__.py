"""Configuration and trajectory I/O: GSD (HOOMD schema), LAMMPS data, extended XYZ, LF_DEM text configurations.

A :class:`Frame` is one configuration in the engine's Lees–Edwards box
(``src/engine/box.hpp``): positions in the orthorhombic primary box
``[0, L)``, radii, box lengths and the accumulated strain γ (the image row one
period up in y slides by ``δ = γ·Ly`` in +x), plus optional lab-frame
velocities, angular velocities, step, time and a ``log`` dict.

All three formats store the equivalent triclinic cell with tilt ``δ'`` (``δ
mod Lx`` reduced to ``[−Lx/2, Lx/2)``) and positions inside it; readers map
positions back into the primary box by lattice translations.  GSD and XYZ
also keep the full strain; a LAMMPS data file keeps only ``δ'`` and reads
back the reduced strain ``δ'/Ly`` (same image lattice).

Every writer replaces its file atomically (temp file in the same directory,
fsync, ``os.replace``), except :func:`append_gsd` / ``write_gsd(mode="a")``
which append in place.  Every read failure is a ValueError ``"<path>: ..."``.

Example::

    from polylub import io
    frame = io.Frame(positions, radii, box, strain=0.4, velocities=u)
    io.save("conf.gsd", frame)          # or .data / .xyz
    back = io.load("conf.gsd")
    print(io.format_info(io.info("conf.gsd")))
"""

from ._frame import Frame, lattice_offsets, radius_types, wrap_primary
from .convert import FORMATS, convert, detect_format, format_info, frame_count, info, iter_frames, load, save
from .lfdem import read_lfdem, write_lfdem
from .lfdem_data import lfdem_rheology, read_lfdem_data
from .lfdem_params import read_lfdem_params
from .gsd_io import append_gsd, gsd_frame_count, gsd_series, iter_gsd, read_gsd, truncate_gsd, write_gsd
from .lammps_data import read_lammps_data, write_lammps_data
from .xyz import iter_xyz, read_xyz, write_xyz, xyz_frame_count

__all__ = [
    "Frame", "FORMATS", "load", "save", "convert", "info", "format_info", "detect_format",
    "frame_count", "iter_frames",
    "write_gsd", "append_gsd", "read_gsd", "iter_gsd", "gsd_frame_count", "gsd_series", "truncate_gsd",
    "write_lammps_data", "read_lammps_data", "read_lfdem", "write_lfdem", "read_lfdem_data", "lfdem_rheology", "read_lfdem_params",
    "write_xyz", "read_xyz", "iter_xyz", "xyz_frame_count",
    "wrap_primary", "lattice_offsets", "radius_types",
]
