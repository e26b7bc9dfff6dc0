"""Samples of an unknown function: reading a samples file, the grid they sit on, and checking (x, y).

A samples file holds one series of values separated by white space, on any number of lines (problem 2's
``data/problem2.txt``: 101 values on one line).  It is parsed by ``numpy.loadtxt``, as point clouds are
(:func:`helpers.pointcloud.load_points`), so both loaders accept and refuse the same numbers.
"""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Sequence

import numpy as np

from helpers import checks

MIN_SAMPLES = 10  # fewest samples the data (and each piece of an identified function) may have


def _read(lines) -> np.ndarray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # "input contained no data": an empty file, reported below
        return np.loadtxt(lines, dtype=np.float64, ndmin=2, encoding="utf-8-sig")


def _first_bad_byte(raw: bytes) -> int:
    try:
        raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        return err.start + (3 if raw.startswith(b"\xef\xbb\xbf") else 0)
    return 0


def _is_number(token: str) -> bool:
    try:
        _read([token])
    except ValueError:
        return False
    return True


def _by_line(path: Path) -> tuple[np.ndarray, list[int]]:
    """The values line by line (lines of different lengths; counted by '\n' only) and each line's count;
    ValueError naming the file, the line and the token for the first that is not a finite number."""
    values, per_line = [], []
    for number, line in enumerate(path.read_text(encoding="utf-8-sig").split("\n"), start=1):
        tokens = line.split("#")[0].split()
        try:
            row = _read([line]).ravel()
        except ValueError:
            bad = next((t for t in tokens if not _is_number(t)), line.strip()[:40])
            raise checks.at_line(path, number, f"{bad!r} is not a number") from None
        if not np.all(np.isfinite(row)):
            bad = tokens[int(np.argmin(np.isfinite(row)))] if len(tokens) == row.size else str(row)
            raise checks.at_line(path, number, f"{bad!r} is not a finite number")
        values.append(row)
        per_line += [row.size] if row.size else []
    return np.concatenate(values) if values else np.empty(0), per_line


def load_samples(path: str | Path) -> np.ndarray:
    """The numbers in a text file holding one series of values separated by white space, on any number of
    lines (UTF-8, a byte-order mark allowed; text after '#' ignored), parsed by ``numpy.loadtxt``.

    ValueError naming the file and the line (counting '\\n' only) for a token that is not a finite number; for
    a file with no numbers; and for a file whose every line (3 or more) holds exactly two numbers: that is an
    ``x y`` table, not one series, and is refused rather than read as x and y interleaved (read it with
    ``numpy.loadtxt(path, unpack=True)``).  FileNotFoundError / IsADirectoryError when ``path`` is not a file.
    """
    path = checks.existing_file(path, "path", what="sample file")
    try:
        table = _read(path)  # the fast path: lines of equal length
        values, per_line = table.ravel(), [table.shape[1]] * table.shape[0] if table.size else []
        if not np.all(np.isfinite(values)):
            values, per_line = _by_line(path)
    except UnicodeDecodeError:
        raw = path.read_bytes()
        bad = _first_bad_byte(raw)
        raise checks.at_line(path, raw[:bad].count(b"\n") + 1, f"not UTF-8 text (byte {raw[bad]:#04x})") from None
    except ValueError:  # lines of different lengths, or a bad token: find which, line by line
        values, per_line = _by_line(path)
    if not values.size:
        raise ValueError(f"{path}: the file holds no numbers")
    if len(per_line) >= 3 and set(per_line) == {2}:
        raise ValueError(f"{path}: every one of its {len(per_line)} lines holds two numbers, like an x y table; "
                         f"load_samples reads one series of values separated by white space, so it does not "
                         f"guess: read the columns with numpy.loadtxt(path, unpack=True)")
    return values


def sample_points(n: int, x0: float, step: float) -> np.ndarray:
    """The grid x_i = x0 + i*step, i = 0..n-1 (units of x)."""
    n = checks.integer(n, "n", minimum=1)
    return checks.real(x0, "x0") + checks.real(step, "step", positive=True) * np.arange(n)


def check_samples(x: Sequence[float], y: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """x and y as float arrays, after checking: 1-D, equal lengths, >= MIN_SAMPLES, finite, x increasing."""
    x = checks.real_array(x, "x", ndim=1, min_rows=MIN_SAMPLES)
    y = checks.real_array(y, "y", ndim=1)
    checks.length(y, "y", x.size, "values (one per x)")
    steps = np.diff(x)
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0])
        raise ValueError(f"x: must be strictly increasing, but x[{i}] = {x[i]} >= x[{i + 1}] = {x[i + 1]}")
    return x, y
