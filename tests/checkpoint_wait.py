"""Waiting for a running ``polylub run`` to write a checkpoint (the restart tests)."""

import time

from polylub.checkpoint import load_checkpoint


def wait_for_checkpoint(path, proc, cond, timeout=300):
    """True once the checkpoint at ``path`` exists and ``cond(meta)`` holds; False if ``proc`` ended first."""
    t0 = time.time()
    while time.time() - t0 < timeout:
        if proc.poll() is not None:
            return False
        try:
            _, meta = load_checkpoint(path)
            if cond(meta):
                return True
        except Exception:  # not written yet, or being replaced
            pass
        time.sleep(0.01)
    raise AssertionError("no checkpoint appeared")
