"""A notebook's ``parameters`` cell (literals, so that papermill can set them) read into what the notebook
computes with: a sympy-readable function, exact interval ends, a data path; a bad one is named."""

from __future__ import annotations

import numbers
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import sympy as sp
from sympy.parsing.sympy_parser import parse_expr

from helpers import checks


@dataclass(frozen=True)
class ParsedFunction:
    """A function of one real variable: ``expr`` in the symbol ``x`` and ``numeric``, its numpy version."""

    expr: sp.Expr
    x: sp.Symbol
    numeric: Callable[[np.ndarray], np.ndarray]


#: The most decimal digits a number in FUNCTION may have (sympy would compute 9**9**9, 369 million digits, for ever).
MAX_DIGITS = 10_000


def _too_large(expr: sp.Expr) -> bool:
    """True when an unevaluated power of numbers in ``expr`` has more than MAX_DIGITS digits (by logarithms)."""
    for p in sp.preorder_traversal(expr):
        if isinstance(p, sp.Pow) and p.base.is_number and p.exp.is_number:
            base, exp = abs(complex(sp.N(p.base, 5))), abs(complex(sp.N(p.exp, 5)))
            if base > 0 and exp * abs(np.log10(base)) > MAX_DIGITS:
                return True
    return False


def parse_function(text: object, name: str = "FUNCTION", variable: str = "x") -> ParsedFunction:
    """``text`` (``"sinh(x)"``) as a sympy expression in the real symbol ``variable`` and, by ``lambdify`` with
    scipy before numpy (``gamma``, ``besselj`` work on arrays), vectorised.  TypeError unless a string; ValueError
    if sympy cannot read it, or it holds another symbol, a number of more than MAX_DIGITS digits, an infinity
    (``"1/0"``) or what numpy cannot evaluate (tried on one point)."""
    checks.instance(text, str, name, 'a sympy-readable string such as "sinh(x)"')
    x = sp.Symbol(variable, real=True)
    try:
        if _too_large(parse_expr(text, local_dict={variable: x}, evaluate=False)):
            raise ValueError(f"a number of more than {MAX_DIGITS} digits")
        expr = sp.sympify(text, locals={variable: x})
        if not isinstance(expr, sp.Expr) or expr.free_symbols - {x} or expr.has(sp.zoo, sp.oo, -sp.oo, sp.nan):
            raise ValueError(f"not a finite expression in {variable} alone; its symbols: "
                             f"{', '.join(sorted(map(str, getattr(expr, 'free_symbols', ())))) or 'none'}")
        numeric = sp.lambdify(x, expr, ["scipy", "numpy"])
        with np.errstate(all="ignore"):
            numeric(np.array([0.5]))  # an unknown function fails here, not in the first use
    except Exception as exc:  # noqa: BLE001  sympy's and the printer's many exception types: all mean "cannot use this"
        raise ValueError(f"{name}: cannot use {text!r} as a function of {variable} ({exc})") from None
    return ParsedFunction(expr, x, numeric)


def exact_number(value: object, name: str) -> sp.Expr:
    """A finite real number as an exact sympy number: ``0.1`` -> 1/10 (floats as they print), ``"-pi/2"`` -> -pi/2,
    ``Fraction(1, 3)`` -> 1/3.  TypeError for a bool or a non-number non-string, ValueError otherwise."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (str, numbers.Real, sp.Expr)):
        raise TypeError(f"{name}: need a number or a string such as \"-pi/2\", got {type(value).__name__}")
    exact = isinstance(value, (str, sp.Basic, numbers.Rational))  # numbers.Rational: int, numpy integers, Fraction
    try:
        v = sp.sympify(value if exact else repr(float(value)))
    except (sp.SympifyError, SyntaxError, TypeError, OverflowError) as exc:
        raise ValueError(f"{name}: sympy cannot read {value!r} ({exc})") from exc
    if not (isinstance(v, sp.Expr) and v.is_number and v.is_real and v.is_finite):
        raise ValueError(f"{name}: need a finite real number, got {value!r}")
    return sp.nsimplify(v, rational=True) if v.has(sp.Float) else v


def exact_interval(lower: object, upper: object) -> tuple[sp.Expr, sp.Expr]:
    """The ends LOWER < UPPER as exact sympy numbers (ValueError unless LOWER < UPPER)."""
    a, b = exact_number(lower, "LOWER"), exact_number(upper, "UPPER")
    if not bool(a < b):
        raise ValueError(f"LOWER, UPPER: need LOWER < UPPER, got {a} and {b}")
    return a, b


def data_path(path: object, name: str = "DATA", *, base: str | Path = ".") -> Path:
    """``path`` as an existing file: absolute as given, else relative to ``base``, by default the working folder
    (a kernel's is the folder it was started in: the notebook's for Jupyter and nbval, papermill's ``--cwd``)."""
    p = Path(checks.instance(path, (str, Path), name, "a file path (str or Path)"))
    return checks.existing_file(p if p.is_absolute() else Path(base) / p, name, what="data file")
