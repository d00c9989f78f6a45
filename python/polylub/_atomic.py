"""Atomic file output: write to a temporary file beside the target, fsync, rename.

A reader (or a run killed with ``kill -9`` at any moment) sees either the old
file or the new one, never a partial one.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile

__all__ = ["atomic_path", "write_text", "write_bytes", "append_copy"]


def _umask_mode():
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def _fsync_dir(path):
    try:
        fd = os.open(os.path.dirname(os.path.abspath(path)) or ".", os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


@contextlib.contextmanager
def atomic_path(path, copy_existing=False):
    """Yields a temporary path beside ``path``; on success it replaces ``path``.

    ``copy_existing``: the temporary file starts as a copy of ``path`` (for
    appending).  On an exception the temporary file is removed and ``path``
    is left as it was."""
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=directory)
    os.close(fd)
    os.chmod(tmp, _umask_mode())  # mkstemp makes 0600; a replaced output keeps the usual permissions
    try:
        if copy_existing and os.path.exists(path):
            shutil.copyfile(path, tmp)
        yield tmp
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
        _fsync_dir(path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.remove(tmp)
        raise


def write_bytes(path, data: bytes):
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as f:
            f.write(data)


def write_text(path, text: str):
    write_bytes(path, text.encode("utf-8"))


def append_copy(path, text: str):
    """``path`` with ``text`` appended, replaced atomically."""
    with atomic_path(path, copy_existing=True) as tmp:
        with open(tmp, "a", encoding="utf-8") as f:
            f.write(text)
