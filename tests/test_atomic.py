"""helpers.atomic: a write replaces the file whole or not at all, and keeps the file's mode (issue 21: the
temporary file's owner-only 0600 used to replace a 0644 notebook or scan)."""

import os
import stat

import pytest
from rejections import rejects

from helpers import atomic
from helpers.atomic import write_atomic


@pytest.mark.parametrize("existing", [0o644, 0o640, None])
def test_the_mode_is_kept_or_the_umasks(tmp_path, existing):
    """Issue 21: the temporary file's 0600 replaced a 0644 file; a new file gets the umask's mode."""
    path = tmp_path / "f.txt"
    if existing is not None:
        path.write_text("old")
        path.chmod(existing)
    umask = os.umask(0o027)
    try:
        write_atomic(path, "new\n")
        write_atomic(tmp_path / "b.bin", b"\x00\x01")
    finally:
        os.umask(umask)
    assert path.read_text() == "new\n" and (tmp_path / "b.bin").read_bytes() == b"\x00\x01"
    assert path.stat().st_mode & 0o777 == (0o666 & ~0o027 if existing is None else existing)


def test_the_old_file_survives_a_failed_write_and_keeps_its_mode(tmp_path, monkeypatch):
    old, new = tmp_path / "old.txt", tmp_path / "new.txt"
    old.write_bytes(b"old")
    old.chmod(0o604)
    write_atomic(old, b"newer")
    write_atomic(new, b"new")
    assert (old.read_bytes(), stat.S_IMODE(old.stat().st_mode)) == (b"newer", 0o604)
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(new.stat().st_mode) == 0o666 & ~umask
    monkeypatch.setattr(atomic.os, "replace", lambda *a: (_ for _ in ()).throw(OSError("disk full")))
    rejects(lambda: write_atomic(old, b"lost"), OSError, "disk full")
    assert old.read_bytes() == b"newer" and sorted(p.name for p in tmp_path.iterdir()) == ["new.txt", "old.txt"]
