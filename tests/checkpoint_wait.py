"""Waiting for a running ``polylub run`` to write a checkpoint (the restart tests)."""

import time

from polylub.checkpoint import load_checkpoint
from polylub.config import ConfigError


def wait_for_checkpoint(path, proc, cond, timeout=300):
    """True once the checkpoint at ``path`` exists and ``cond(meta)`` holds; False if ``proc`` ended first."""
    t0 = time.time()
    while time.time() - t0 < timeout:
        if proc.poll() is not None:
            return False
        try:
            _, meta = load_checkpoint(path)
        except ConfigError:  # not written yet (load_checkpoint names every read error so)
            meta = None
        if meta is not None and cond(meta):  # a failing condition is the test's failure, not a retry
            return True
        time.sleep(0.01)
    raise AssertionError("no checkpoint appeared")
