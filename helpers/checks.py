"""The input checks every helper shares, in numpy's convention.

- a value of the wrong *type* (a string where a number is wanted, a bool where an integer is, a complex or
  boolean array where real coordinates are) raises ``TypeError``;
- a value of the right type but a bad *value* (a negative degree, an empty interval, a NaN) raises
  ``ValueError``;
- a file that is not there raises ``FileNotFoundError``, a directory given as a file ``IsADirectoryError``.

Every message starts with the name of the argument at fault, as the caller wrote it (``"degree: ..."``), or
with the file and line (``"scan.txt, line 12: ..."``). Only what would otherwise give a silent wrong answer or
a baffling traceback is checked: numpy's own errors are left alone where they are already clear.
"""

from __future__ import annotations

import numbers
import os
from pathlib import Path
from typing import Callable

import numpy as np

__all__ = ["integer", "real", "interval", "real_array", "function", "seed", "existing_file", "at_line", "vector",
           "instance", "one_of", "in_range", "length", "rotation"]


def _is_bool(value: object) -> bool:
    return isinstance(value, (bool, np.bool_))


def integer(value: object, name: str, *, minimum: int | None = None, maximum: int | None = None) -> int:
    """``value`` as a Python int, checked ``minimum <= value <= maximum`` (either bound may be None).

    TypeError for anything that is not an integer (a bool, 2.0, "3"); ValueError when out of range.
    Integers of numpy and sympy (both register as ``numbers.Integral``) are accepted."""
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
    """``value`` as a float: TypeError unless it is a real number (not a bool or a string), ValueError if it
    is not finite (unless ``finite=False``), not > 0 (``positive``) or < 0 (``nonnegative``)."""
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
    """``(float(a), float(b))``: two finite reals with a < b (TypeError / ValueError naming them)."""
    lo, hi = real(a, names[0]), real(b, names[1])
    if not lo < hi:
        raise ValueError(f"{names[0]}, {names[1]}: need {names[0]} < {names[1]}, got {lo} and {hi}")
    return lo, hi


def real_array(values: object, name: str, *, ndim: int | None = None, columns: int | None = None,
               min_rows: int = 0, finite: bool = True, positive: bool = False) -> np.ndarray:
    """``values`` as a float ndarray, checked.

    TypeError if the data are not real numbers: booleans, complex numbers, strings and objects are refused
    rather than silently read as 0/1 or truncated. ValueError for the wrong number of dimensions, of columns
    (``columns``: the length of the last axis), fewer than ``min_rows`` rows, or a non-finite entry (its
    0-based index is named), or with ``positive`` an entry that is not > 0 (named the same way)."""
    arr = np.asarray(values)
    if arr.dtype.kind not in "iuf":
        what = {"b": "booleans", "c": "complex numbers", "U": "strings", "S": "bytes", "O": "Python objects"}
        raise TypeError(f"{name}: need real numbers, got {what.get(arr.dtype.kind, f'dtype {arr.dtype}')}")
    arr = arr.astype(float, copy=False)
    if ndim is not None and arr.ndim != ndim:
        shape = "(N, %d)" % columns if columns is not None and ndim == 2 else f"{ndim}-d"
        raise ValueError(f"{name}: need a {shape} array, got shape {arr.shape}")
    if columns is not None and (arr.ndim == 0 or arr.shape[-1] != columns):
        raise ValueError(f"{name}: need {columns} columns, got shape {arr.shape}")
    if arr.ndim and len(arr) < min_rows:
        raise ValueError(f"{name}: need at least {min_rows} {'rows' if arr.ndim > 1 else 'values'}, got {len(arr)}")
    for wanted, bad in (("finite", ~np.isfinite(arr) if finite else None), ("positive", ~(arr > 0) if positive else None)):
        if bad is not None and bad.any():
            where = tuple(int(i[0]) for i in np.nonzero(bad)) if arr.ndim else ()  # nonzero refuses 0-d arrays
            at = f" at index {where[0] if len(where) == 1 else where} (0-based)" if arr.ndim else ""
            raise ValueError(f"{name}: need {wanted} numbers, got {arr[bad][0]}{at}")
    return arr


def function(f: object, name: str = "f") -> Callable:
    """``f`` itself, after checking it can be called (TypeError otherwise)."""
    if not callable(f):
        raise TypeError(f"{name}: need a callable, got {f!r} of type {type(f).__name__}")
    return f


def seed(value: object, name: str = "seed") -> int:
    """A random seed: a non-negative integer, so that every run draws the same numbers."""
    return integer(value, name, minimum=0)


def existing_file(path: object, name: str = "path", *, what: str = "file") -> Path:
    """``path`` as a Path to an existing regular file.

    TypeError unless a str or os.PathLike; FileNotFoundError if nothing is there; IsADirectoryError if it is
    a directory. ``what`` says what kind of file was expected ("point-cloud file")."""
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
    """``value`` as a float vector of ``size`` finite reals (a point, a direction): :func:`real_array`'s
    TypeError / ValueError (``positive``: each > 0), and ValueError naming ``name`` for another length."""
    v = real_array(value, name, ndim=1, positive=positive)
    length(v, name, size, "numbers")
    return v


def instance(value: object, types: type | tuple[type, ...], name: str, what: str):
    """``value`` itself if it is an instance of ``types`` (a class or a tuple of classes); TypeError
    ``"<name>: need <what>, got <its type>"`` otherwise."""
    if not isinstance(value, types):
        raise TypeError(f"{name}: need {what}, got {value!r:.60} of type {type(value).__name__}")
    return value


def one_of(value: object, choices, name: str):
    """``value`` itself if it is one of ``choices``; ValueError naming the choices otherwise."""
    if not any(value is c or (type(value) is type(c) and value == c) for c in choices):
        raise ValueError(f"{name}: must be one of {tuple(choices)}, got {value!r:.60}")
    return value


def in_range(value: object, name: str, low: float, high: float, *, low_open: bool = False,
             high_open: bool = False) -> float:
    """``value`` as a finite float from ``low`` to ``high``, each end included unless ``low_open`` /
    ``high_open``: :func:`real`'s TypeError and ValueError, and ValueError naming the interval outside it."""
    v = real(value, name)
    if not (low < v if low_open else low <= v) or not (v < high if high_open else v <= high):
        raise ValueError(f"{name}: need a number in {'(' if low_open else '['}{low:g}, {high:g}"
                         f"{')' if high_open else ']'}, got {v}")
    return v


def length(values, name: str, expected: int, what: str) -> None:
    """ValueError ``"<name>: need <expected> <what>, got <len(values)>"`` unless ``len(values) == expected``
    (one coefficient per atom, one y per x: a shorter list would otherwise be cut short by ``zip``)."""
    if len(values) != expected:
        raise ValueError(f"{name}: need {expected} {what}, got {len(values)}")


def rotation(value: object, name: str) -> np.ndarray:
    """``value`` as a 3x3 rotation matrix: orthogonal with determinant +1 (within 1e-9). A reflection is
    refused: it would mirror a scene, turning a right-handed frame into a left-handed one."""
    r = real_array(value, name, ndim=2, columns=3)
    if r.shape != (3, 3) or not np.allclose(r.T @ r, np.eye(3), atol=1e-9) or np.linalg.det(r) < 0:
        raise ValueError(f"{name}: need a 3x3 rotation matrix (orthogonal, determinant +1)")
    return r
