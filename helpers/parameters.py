"""Read a notebook's ``parameters`` cell: literal values (papermill's convention) into exact sympy objects.

The first code cell of a notebook holds literals only, so ``papermill -p NAME VALUE`` can set them: a function
as a sympy-readable string (``"sinh(x)"``, ``"Abs(x)"``, ``"1/2 + sin(x)"``), interval ends as numbers or
strings (``-2``, ``"-pi/2"``), a data path relative to the notebook. The functions here turn them into what
the notebook computes with, and say which parameter is at fault when one cannot be used.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import sympy as sp

from helpers import checks

__all__ = ["ParsedFunction", "parse_function", "exact_number", "exact_interval", "data_path"]


@dataclass(frozen=True)
class ParsedFunction:
    """A function of one real variable: ``expr`` in the symbol ``x`` and ``numeric``, its numpy version."""

    expr: sp.Expr
    x: sp.Symbol
    numeric: Callable[[np.ndarray], np.ndarray]


def parse_function(text: object, name: str = "FUNCTION", variable: str = "x") -> ParsedFunction:
    """``text`` (e.g. ``"sinh(x)"``) as a sympy expression in the real symbol ``variable``, and vectorised.

    TypeError unless ``text`` is a string; ValueError if sympy cannot read it or it contains another symbol.
    A constant is allowed (its numeric version broadcasts).
    """
    if not isinstance(text, str):
        raise TypeError(f"{name}: need a sympy-readable string such as \"sinh(x)\", got {type(text).__name__}")
    x = sp.Symbol(variable, real=True)
    try:
        expr = sp.sympify(text, locals={variable: x})
    except (sp.SympifyError, SyntaxError, TypeError) as exc:
        raise ValueError(f"{name}: sympy cannot read {text!r} ({exc})") from exc
    if not isinstance(expr, sp.Expr):
        raise ValueError(f"{name}: {text!r} is not an expression in {variable}")
    other = expr.free_symbols - {x}
    if other:
        raise ValueError(f"{name}: {text!r} contains {', '.join(sorted(map(str, other)))} besides {variable}")
    return ParsedFunction(expr, x, sp.lambdify(x, expr, "numpy"))


def exact_number(value: object, name: str) -> sp.Expr:
    """A finite real number as an exact sympy number: ``2`` -> 2, ``0.5`` -> 1/2, ``"-pi/2"`` -> -pi/2.

    Floats become the rational they print as (0.1 -> 1/10). TypeError for a bool or a non-number non-string,
    ValueError for a string sympy cannot read or a value that is not a finite real number.
    """
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (str, numbers.Real, np.integer, np.floating)):
        raise TypeError(f"{name}: need a number or a string such as \"-pi/2\", got {type(value).__name__}")
    try:
        v = sp.sympify(value if isinstance(value, str) else repr(float(value)) if isinstance(
            value, (float, np.floating)) else int(value))
    except (sp.SympifyError, SyntaxError, TypeError) as exc:
        raise ValueError(f"{name}: sympy cannot read {value!r} ({exc})") from exc
    if not (isinstance(v, sp.Expr) and v.is_number and v.is_real and v.is_finite):
        raise ValueError(f"{name}: need a finite real number, got {value!r}")
    return sp.nsimplify(v, rational=True) if v.has(sp.Float) else v


def exact_interval(lower: object, upper: object, names: tuple[str, str] = ("LOWER", "UPPER")) -> tuple[sp.Expr, sp.Expr]:
    """The interval ends as exact sympy numbers, checked: ``lower < upper`` (ValueError otherwise)."""
    a, b = exact_number(lower, names[0]), exact_number(upper, names[1])
    if not bool(a < b):
        raise ValueError(f"{names[0]}, {names[1]}: need {names[0]} < {names[1]}, got {a} and {b}")
    return a, b


def data_path(path: object, name: str = "DATA", *, base: str | Path = ".") -> Path:
    """``path`` as an existing file: absolute as given, relative to ``base`` (the notebook's folder) otherwise."""
    if not isinstance(path, (str, Path)):
        raise TypeError(f"{name}: need a file path (str or Path), got {type(path).__name__}")
    p = Path(path)
    return checks.existing_file(p if p.is_absolute() else Path(base) / p, name, what="data file")
