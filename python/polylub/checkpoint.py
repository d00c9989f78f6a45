"""Restart files of ``polylub run``: the exact state of a run plus the driver's bookkeeping.

A checkpoint is one ``.npz`` (written atomically) holding the arrays of
:meth:`polylub.Simulation.checkpoint` and a JSON ``meta`` string: the
resolved config, the polylub version, the checkpoint format, and how many
rheology rows and trajectory frames the run had written when it was taken.
"""

from __future__ import annotations

import json
import zipfile

import numpy as np

from . import __version__
from ._atomic import atomic_path
from .config import ConfigError
from .simulation import CHECKPOINT_FORMAT

__all__ = ["save_checkpoint", "load_checkpoint"]

_ARRAYS = ("positions", "radii", "box", "angles", "history_i", "history_j", "history_data", "run_state")


def save_checkpoint(path, state: dict, meta: dict):
    """``state``: Simulation.checkpoint(); ``meta``: JSON-serialisable driver data."""
    full = dict(meta, version=__version__, checkpoint_format=CHECKPOINT_FORMAT, params=state["params"],
                strain=state["strain"], time=state["time"], step=state["step"])
    arrays = {k: np.asarray(state[k]) for k in _ARRAYS}
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            np.savez(f, meta=np.array(json.dumps(full)), **arrays)


def load_checkpoint(path):
    """Returns (state for Simulation.from_checkpoint, meta).  Raises ConfigError naming the file."""
    try:
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            arrays = {k: np.array(z[k]) for k in _ARRAYS}
    except FileNotFoundError:
        raise ConfigError(f"{path}: no checkpoint here") from None
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, EOFError, json.JSONDecodeError) as e:
        raise ConfigError(f"{path}: not a readable polylub checkpoint ({type(e).__name__}: {e})") from None
    fmt = meta.get("checkpoint_format")
    if fmt != CHECKPOINT_FORMAT:
        raise ConfigError(f"{path}: checkpoint format {fmt} written by polylub {meta.get('version', '?')} is not "
                          f"compatible with polylub {__version__} (format {CHECKPOINT_FORMAT})")
    state = dict(arrays, checkpoint_format=fmt, params=meta["params"], strain=meta["strain"], time=meta["time"],
                 step=meta["step"])
    return state, meta
