"""Atomic file replacement: write to a temporary file in the target's directory,
flush + fsync it, then ``os.replace`` it over the target (and fsync the
directory), so a reader never sees a half-written file and a crash leaves
either the old or the new file.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from typing import Iterator

__all__ = ["atomic_path", "atomic_write_text", "write_text", "fsync_path"]


def _default_mode() -> int:
    """``0o666`` masked by the process umask (read from /proc when possible)."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return 0o666 & ~int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    return 0o644


def fsync_path(path: str) -> None:
    """fsync an existing file (or directory) by path; errors from directories are ignored."""
    is_dir = os.path.isdir(path)
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        if is_dir:
            return
        raise
    try:
        os.fsync(fd)
    except OSError:
        if not is_dir:
            raise
    finally:
        os.close(fd)


@contextlib.contextmanager
def atomic_path(path, copy_existing: bool = False) -> Iterator[str]:
    """Yield a temporary path next to ``path``; on success it replaces ``path``.

    The body writes a complete file at the yielded path (it exists, empty, or
    with ``copy_existing`` a copy of ``path`` to append to).
    On an exception the temporary file is removed and ``path`` is untouched.
    The new file gets the mode of the file it replaces, or ``0o666 & ~umask``.
    """
    path = os.fspath(path)
    directory = os.path.dirname(os.path.abspath(path))
    base = os.path.basename(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{base}.", suffix=".tmp", dir=directory)
    os.close(fd)
    try:
        if copy_existing and os.path.exists(path):
            shutil.copyfile(path, tmp)
        yield tmp
        fsync_path(tmp)
        try:
            mode = os.stat(path).st_mode & 0o7777
        except OSError:
            mode = _default_mode()
        os.chmod(tmp, mode)
        os.replace(tmp, path)
        fsync_path(directory)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def atomic_write_text(path, text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())


write_text = atomic_write_text
