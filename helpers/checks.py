"""The input checks every helper shares, in numpy's convention: ``TypeError`` for a value of the wrong type (a
string for a number, a bool for an integer, a complex array for coordinates), ``ValueError`` for a bad value (a
negative degree, an empty interval, a NaN), ``FileNotFoundError`` / ``IsADirectoryError`` for a path. Every message
starts with the argument's name as the caller wrote it (``"degree: ..."``), or with the file and line.
"""

from __future__ import annotations

import numbers
import os
from collections.abc import Callable
from pathlib import Path

import numpy as np

__all__ = ["at_line", "existing_file", "function", "in_range", "instance", "integer", "interval", "length", "one_of",
           "real", "real_array", "rotation", "seed", "vector"]


def _is_bool(value: object) -> bool:
    return isinstance(value, (bool, np.bool_))


def integer(value: object, name: str, *, minimum: int | None = None, maximum: int | None = None) -> int:
    """``value`` as a Python int (numpy's and sympy's accepted; a bool, 2.0 or "3" refused), checked
    ``minimum <= value <= maximum`` (either bound may be None)."""
    if _is_bool(value) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name}: need an integer, got {value!r} of type {type(value).__name__}")
    v = int(value)
    if minimum is not None and v < minimum:
        raise ValueError(f"{name}: need an integer >= {minimum}, got {v}")
    if maximum is not None and v > maximum:
        raise ValueError(f"{name}: need an integer <= {maximum}, got {v}")
    return v


def real(value: object, name: str, *, positive: bool = False, nonnegative: bool = False,
         finite: bool = True) -> float:
    """``value`` as a float: a real number (not a bool or a string), finite (unless ``finite=False``), > 0 with
    ``positive``, >= 0 with ``nonnegative``."""
    if _is_bool(value) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: need a real number, got {value!r} of type {type(value).__name__}")
    v = float(value)
    if finite and not np.isfinite(v):
        raise ValueError(f"{name}: need a finite number, got {v}")
    if positive and not v > 0:
        raise ValueError(f"{name}: need a positive number, got {v}")
    if nonnegative and not v >= 0:
        raise ValueError(f"{name}: need a number >= 0, got {v}")
    return v


def interval(a: object, b: object, names: tuple[str, str] = ("a", "b")) -> tuple[float, float]:
    """``(float(a), float(b))``: two finite reals with a < b."""
    lo, hi = real(a, names[0]), real(b, names[1])
    if not lo < hi:
        raise ValueError(f"{names[0]}, {names[1]}: need {names[0]} < {names[1]}, got {lo} and {hi}")
    return lo, hi


def real_array(values: object, name: str, *, ndim: int | None = None, columns: int | None = None,
               min_rows: int = 0, finite: bool = True, positive: bool = False) -> np.ndarray:
    """``values`` as a float ndarray of real numbers (booleans, complex numbers, strings and objects refused, not
    read as 0/1 or truncated), checked for ``ndim``, ``columns`` (the last axis), ``min_rows``, and entries finite
    (``finite``) and > 0 (``positive``), naming the first bad entry's 0-based index."""
    arr = np.asarray(values)
    if arr.dtype.kind not in "iuf":
        what = {"b": "booleans", "c": "complex numbers", "U": "strings", "S": "bytes", "O": "Python objects"}
        raise TypeError(f"{name}: need real numbers, got {what.get(arr.dtype.kind, f'dtype {arr.dtype}')}")
    arr = arr.astype(float, copy=False)
    if ndim is not None and arr.ndim != ndim:
        shape = f"(N, {columns})" if columns is not None and ndim == 2 else f"{ndim}-d"
        raise ValueError(f"{name}: need a {shape} array, got shape {arr.shape}")
    if columns is not None and (arr.ndim == 0 or arr.shape[-1] != columns):
        raise ValueError(f"{name}: need {columns} columns, got shape {arr.shape}")
    if arr.ndim and len(arr) < min_rows:
        raise ValueError(f"{name}: need at least {min_rows} {'rows' if arr.ndim > 1 else 'values'}, got {len(arr)}")
    for wanted, bad in (("finite", finite and ~np.isfinite(arr)), ("positive", positive and ~(arr > 0))):
        if np.any(bad):
            where = tuple(int(i[0]) for i in np.nonzero(bad)) if arr.ndim else ()  # nonzero refuses 0-d arrays
            at = f" at index {where[0] if len(where) == 1 else where} (0-based)" if arr.ndim else ""
            raise ValueError(f"{name}: need {wanted} numbers, got {arr[bad][0]}{at}")
    return arr


def function(f: object, name: str = "f") -> Callable:
    """``f`` itself, if it can be called."""
    if not callable(f):
        raise TypeError(f"{name}: need a callable, got {f!r} of type {type(f).__name__}")
    return f


def seed(value: object, name: str = "seed") -> int:
    """A random seed: an integer >= 0."""
    return integer(value, name, minimum=0)


def existing_file(path: object, name: str = "path", *, what: str = "file") -> Path:
    """``path`` (a str or os.PathLike) as a Path to an existing regular file; ``what`` names the kind of file."""
    if not isinstance(path, (str, os.PathLike)):
        raise TypeError(f"{name}: need a file path (str or os.PathLike), got {type(path).__name__}")
    p = Path(path)
    if p.is_dir():
        raise IsADirectoryError(f"{p}: is a directory, not a {what}")
    if not p.is_file():
        raise FileNotFoundError(f"{p}: no such {what}")
    return p


def at_line(path: object, line: int, message: str) -> ValueError:
    """The ValueError for a bad line of a data file: ``"<path>, line <line>: <message>"`` (lines from 1)."""
    return ValueError(f"{path}, line {line}: {message}")


def vector(value: object, name: str, size: int = 3, *, positive: bool = False) -> np.ndarray:
    """``value`` as a float vector of ``size`` finite reals (a point, a direction; ``positive``: each > 0)."""
    v = real_array(value, name, ndim=1, positive=positive)
    length(v, name, size, "numbers")
    return v


def instance(value: object, types: type | tuple[type, ...], name: str, what: str):
    """``value`` itself if it is an instance of ``types`` (a class or a tuple); ``what`` says what was needed."""
    if not isinstance(value, types):
        raise TypeError(f"{name}: need {what}, got {value!r:.60} of type {type(value).__name__}")
    return value


def one_of(value: object, choices, name: str):
    """``value`` itself if it is one of ``choices`` (of the same type: True is not 1)."""
    if not any(value is c or (type(value) is type(c) and value == c) for c in choices):
        raise ValueError(f"{name}: must be one of {tuple(choices)}, got {value!r:.60}")
    return value


def in_range(value: object, name: str, low: float, high: float, *, low_open: bool = False,
             high_open: bool = False) -> float:
    """``value`` as a finite float from ``low`` to ``high``, each end included unless ``low_open`` / ``high_open``."""
    v = real(value, name)
    if not (low < v if low_open else low <= v) or not (v < high if high_open else v <= high):
        raise ValueError(f"{name}: need a number in {'(' if low_open else '['}{low:g}, {high:g}"
                         f"{')' if high_open else ']'}, got {v}")
    return v


def length(values, name: str, expected: int, what: str) -> None:
    """ValueError unless ``len(values) == expected`` (one y per x: ``zip`` would cut a shorter list silently)."""
    if len(values) != expected:
        raise ValueError(f"{name}: need {expected} {what}, got {len(values)}")


def rotation(value: object, name: str) -> np.ndarray:
    """``value`` as a 3x3 rotation matrix: orthogonal with determinant +1 (within 1e-9); a reflection would
    mirror a scene."""
    r = real_array(value, name, ndim=2, columns=3)
    if r.shape != (3, 3) or not np.allclose(r.T @ r, np.eye(3), atol=1e-9) or np.linalg.det(r) < 0:
        raise ValueError(f"{name}: need a 3x3 rotation matrix (orthogonal, determinant +1)")
    return r
