"""Atomic file writes: a reader never sees half a file, and the file keeps its permissions."""

from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

__all__ = ["write_atomic"]


def write_atomic(path: str | os.PathLike, data: str | bytes) -> None:
    """Write ``data`` (str as UTF-8, or bytes) to ``path`` through a temporary file in its folder and ``os.replace``,
    keeping the mode of the file replaced, or giving a new one the umask's (not the temporary file's 0600)."""
    path = Path(path)
    blob = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    try:
        mode = stat.S_IMODE(path.stat().st_mode)
    except FileNotFoundError:
        umask = os.umask(0o022)  # reading the umask means setting it: put it straight back
        os.umask(umask)
        mode = 0o666 & ~umask
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(blob)
        os.chmod(tmp, mode)
        os.replace(tmp, path)
    finally:  # nothing half-written is left behind (after os.replace, tmp is gone)
        if os.path.lexists(tmp):
            os.unlink(tmp)
