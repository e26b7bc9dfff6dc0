"""Certificates of a best uniform approximation: if e = f - p, p of degree <= n, alternates in sign at n + 2 points,
min_k |e(x_k)| <= E_n(f) <= max |e| (de la Vallée Poussin); when the bounds meet, p is best (Chebyshev)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from helpers import checks
from helpers.norms import Function, evaluate, sup_norm


@dataclass(frozen=True)
class ErrorBounds:
    """Bounds on the best uniform error E_n(f) (units of f): ``lower <= E_n(f) <= upper``."""

    lower: float
    upper: float

    @property
    def gap(self) -> float:
        """(upper - lower) / upper: 0 certifies that the candidate is the best approximation."""
        return (self.upper - self.lower) / self.upper if self.upper > 0 else 0.0


def vallee_poussin(error: Function, points: object, a: float, b: float, degree: int) -> ErrorBounds:
    """The bounds min_k |e(x_k)| and max |e| on [a, b] for ``error`` e = f - p; ValueError unless ``points`` are
    n + 2 increasing points of [a, b] where e alternates in sign (else the lower bound does not hold)."""
    n = checks.integer(degree, "degree", minimum=0)
    a, b = checks.interval(a, b)
    x = checks.real_array(points, "points", ndim=1)
    checks.length(x, "points", n + 2, "points (degree + 2)")
    if np.any(np.diff(x) <= 0) or x[0] < a or x[-1] > b:
        raise ValueError(f"points: need increasing points of [{a}, {b}], got {x.tolist()}")
    e = evaluate(error, x, "error")
    if np.any(e == 0) or np.any(np.sign(e[1:]) == np.sign(e[:-1])):
        raise ValueError(f"points: the error does not alternate in sign on them (values {e.tolist()})")
    return ErrorBounds(float(np.min(np.abs(e))), sup_norm(error, a, b))


@dataclass(frozen=True)
class RouteConditions:
    """When the best uniform p of degree 1 or 2 is f(c) + beta (x - c), alternating at a, 2c - x2, x2, b: f - f(c)
    ``odd`` about the centre c (then so is p - f(c)), and f''' an ordinary function of one sign on 1999 points inside
    (a, b) (``third_keeps_sign``: e' has at most two zeros, so both ends alternate)."""

    centre: sp.Expr
    third: sp.Expr
    odd: bool
    third_keeps_sign: bool
    degree: int

    @property
    def applies(self) -> bool:
        return self.odd and self.third_keeps_sign and self.degree in (1, 2)

    def __str__(self) -> str:
        return (f"f - f(c) odd about c = {self.centre}: {self.odd};  third derivative {self.third} keeps its sign "
                f"inside: {self.third_keeps_sign};  degree 1 or 2: {self.degree in (1, 2)}\n"
                f"-> the route p = f(c) + beta (x - c) applies: {self.applies}")


def route_conditions(expr: sp.Expr, x: sp.Symbol, a: sp.Expr, b: sp.Expr, degree: int) -> RouteConditions:
    """The conditions of the symmetric route for f = ``expr`` on [a, b] (see :class:`RouteConditions`)."""
    c, s = (a + b) / 2, sp.Dummy("s", real=True)
    g = expr.subs(x, c + s) - expr.subs(x, c)
    third = sp.diff(expr, x, 3)
    inside = np.linspace(float(a), float(b), 2001)[1:-1]
    ordinary = not third.has(sp.DiracDelta, sp.Derivative, sp.Subs)
    with np.errstate(all="ignore"):
        v = np.broadcast_to(sp.lambdify(x, third, "numpy")(inside), inside.shape) if ordinary else np.zeros(1)
    return RouteConditions(c, third, bool(sp.simplify(g.subs(s, -s) + g) == 0),
                           bool(np.all(v > 0) or np.all(v < 0)), checks.integer(degree, "degree", minimum=0))
