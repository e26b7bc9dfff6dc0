"""Samples of an unknown function: reading a samples file, the grid they sit on, and checking (x, y).

A samples file holds one series of values separated by white space, on any number of lines (problem 2's
``data/problem2.txt``: 101 values on one line).  Each value is parsed by ``numpy.loadtxt``, as point clouds are
(:func:`helpers.pointcloud.load_points`), so both loaders accept and refuse the same numbers.
"""

from __future__ import annotations

import codecs
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from helpers import checks

MIN_SAMPLES = 10  # fewest samples the data (and each piece of an identified function) may have
#: The reconstructed 2015 file, found through the package (a source checkout or editable install), not the cwd.
PROBLEM2_FILE = Path(__file__).resolve().parents[1] / "data" / "problem2.txt"


def _value(path: Path, line: int, token: str) -> float:
    try:
        value = float(np.loadtxt([token], dtype=np.float64))
    except ValueError:
        value = None
    if value is None or not math.isfinite(value):
        kind = "a number" if value is None else "a finite number"
        raise checks.at_line(path, line, f"{token!r} is not {kind}")
    return value


def load_samples(path: str | Path) -> np.ndarray:
    """The numbers in a text file holding one series of values separated by white space, on any number of
    lines (UTF-8, a byte-order mark allowed; text after '#' ignored).

    ValueError naming the file and the line (counting '\\n' only) for a token that is not a finite number; for
    a file with no numbers; and for a file whose every line (3 or more) holds exactly two numbers: that is an
    ``x y`` table, not one series, and is refused rather than read as x and y interleaved (read it with
    ``numpy.loadtxt(path, unpack=True)``).  FileNotFoundError / IsADirectoryError when ``path`` is not a file.
    """
    path = checks.existing_file(path, "path", what="sample file")
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        bad = err.start + (len(codecs.BOM_UTF8) if raw.startswith(codecs.BOM_UTF8) else 0)
        raise checks.at_line(path, raw[:bad].count(b"\n") + 1, f"not UTF-8 text (byte {raw[bad]:#04x})") from None
    rows = [line.split("#")[0].split() for line in text.split("\n")]
    tokens = [t for r in rows for t in r]
    try:  # one numpy.loadtxt call for all the tokens; token by token only to name a bad one's line
        values = np.loadtxt(tokens, dtype=np.float64, ndmin=1) if tokens else np.empty(0)
    except ValueError:
        values = np.array([])
    if values.size != len(tokens) or not np.isfinite(values).all():
        values = np.array([_value(path, number, t) for number, r in enumerate(rows, start=1) for t in r])
    per_line = [len(r) for r in rows if r]
    if not per_line:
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
