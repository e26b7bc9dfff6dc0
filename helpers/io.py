"""Point clouds in the course's text format, and where the notebooks find them.

The format: one point per line, ``x y z`` in metres separated by white space (the course's files and
ours use single spaces and 5 significant digits).  Blank lines are ignored.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
DATA_DIR = ROOT / "data"
_NAME = re.compile(r"^[A-Za-z0-9_\-]+$")


def format_points(points: np.ndarray) -> str:
    """Text of an (N, 3) array in the course's format: "x y z" per line with '%.5g', newline-terminated."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"points: need an (N, 3) array, got shape {p.shape}")
    if not np.all(np.isfinite(p)):
        raise ValueError("points: contains NaN or Inf")
    return "".join("%.5g %.5g %.5g\n" % tuple(row) for row in p.tolist())


def _bad_line(path: Path, lines: list[str]) -> ValueError:
    """The error for the first offending line (slow pass, only run when the fast parse failed)."""
    for number, line in enumerate(lines, start=1):
        tokens = line.split()
        if not tokens:
            continue
        if len(tokens) != 3:
            return ValueError(f"{path}, line {number}: expected 3 numbers (x y z), found {len(tokens)}")
        for token in tokens:
            try:
                value = float(token)
            except ValueError:
                return ValueError(f"{path}, line {number}: {token!r} is not a number")
            if not math.isfinite(value):
                return ValueError(f"{path}, line {number}: {token!r} is not finite")
    return ValueError(f"{path}: could not be read as x y z lines")  # pragma: no cover


def load_points(path: str | os.PathLike) -> np.ndarray:
    """Read a point cloud, one ``x y z`` line per point (m), into an (N, 3) float64 array.

    Raises FileNotFoundError if there is no such file, ValueError (naming the file and the 1-based
    line) for an empty file, a line without exactly 3 columns, a non-numeric token, NaN or Inf, or
    fewer than 3 points."""
    if not isinstance(path, (str, os.PathLike)):
        raise ValueError(f"path: need a file path, got {path!r}")
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such point-cloud file")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not a text file ({exc.reason} at byte {exc.start})") from None
    lines = text.splitlines()
    widths = [len(line.split()) for line in lines]
    tokens = text.split()
    if not tokens:
        raise ValueError(f"{path}: empty file, no points")
    try:
        if any(w not in (0, 3) for w in widths):
            raise ValueError
        points = np.array(list(map(float, tokens)), dtype=np.float64).reshape(-1, 3)
    except ValueError:
        raise _bad_line(path, lines) from None
    if not np.all(np.isfinite(points)):
        raise _bad_line(path, lines)
    if len(points) < 3:
        raise ValueError(f"{path}: only {len(points)} point(s); a plane needs at least 3")
    return points


@dataclass(frozen=True)
class ScanSource:
    """Which file a notebook reads for scan ``name``: ``origin`` is "course" or "bundled"."""

    name: str
    path: Path
    origin: str
    shown: str  # the path relative to the data folder's parent, e.g. "data/clear_table.txt"

    def __str__(self) -> str:
        if self.origin == "course":
            return f"Using the course's own scan {self.shown}."
        return (f"Using the bundled simulated scan {self.shown} "
                f"(put the course's file at {self.shown.rsplit('/', 1)[0]}/course/{self.name}.txt to use it).")


def locate_scan(name: str, data_dir: str | os.PathLike | None = None) -> ScanSource:
    """Find scan ``name``: ``<data_dir>/course/<name>.txt`` (a student's copy of the course's file)
    if present, else the bundled ``<data_dir>/<name>.txt``.  ``data_dir`` defaults to the repo's data/;
    it is resolved first (so ``"data/sub/.."`` is shown as ``data/...``)."""
    if not isinstance(name, str) or not _NAME.match(name):
        raise ValueError(f"name: need a plain scan name such as 'clear_table', got {name!r}")
    if data_dir is not None and not isinstance(data_dir, (str, os.PathLike)):
        raise ValueError(f"data_dir: need a folder path, got {data_dir!r}")
    data = (DATA_DIR if data_dir is None else Path(data_dir)).resolve()
    if not data.is_dir():
        raise FileNotFoundError(f"data_dir: {data} is not a folder")
    folder = data.name or str(data)
    for origin, rel in (("course", f"course/{name}.txt"), ("bundled", f"{name}.txt")):
        if (data / rel).is_file():
            return ScanSource(name, data / rel, origin, f"{folder}/{rel}")
    raise FileNotFoundError(f"name: no scan {name!r}: neither {folder}/course/{name}.txt "
                            f"nor {folder}/{name}.txt exists in {data}")
