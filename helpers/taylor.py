"""Taylor series f(x) = sum_k a_k (x - x0)^k, a_k = f^(k)(x0)/k!, of a sympy expression: exact coefficients and
partial sums, and a general term a_k from ``sympy.fps``, kept only where it matches the coefficients."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp
from numpy.polynomial import Polynomial
from sympy.series.formal import Coeff, FormalPowerSeries

from helpers import checks

K = sp.Symbol("k", integer=True, nonnegative=True)  # the summation index
J = sp.Symbol("j", integer=True, nonnegative=True)  # the index of a sub-series k = m j + r


@dataclass(frozen=True)
class TaylorSeries:
    """The Taylor series of ``expr`` in ``variable`` about ``center``; ``coefficient``: a_k in the index :data:`K`,
    valid for k >= ``start`` (checked on finitely many k), None when sympy finds no formula."""

    expr: sp.Expr
    variable: sp.Symbol
    center: sp.Expr
    coefficient: sp.Expr | None
    start: int = 0

    def coefficients(self, order: int) -> list[sp.Expr]:
        """The exact coefficients [a_0, ..., a_order] (see :func:`taylor_coefficients`)."""
        return taylor_coefficients(self.expr, self.variable, self.center, checks.integer(order, "order", minimum=0))

    def partial_sum(self, order: int) -> sp.Expr:
        """The Taylor polynomial sum_{k=0}^{order} a_k (x - x0)^k, exact."""
        return sp.Add(*[c * (self.variable - self.center) ** k for k, c in enumerate(self.coefficients(order))])

    def subseries_coefficient(self, modulus: int, residue: int) -> sp.Expr | None:
        """a_{m j + r} simplified, in :data:`J` (m = 2, r = 1: the odd terms; 0 <= r < m); None without a formula."""
        modulus = checks.integer(modulus, "modulus", minimum=1)
        residue = checks.integer(residue, "residue", minimum=0, maximum=modulus - 1)
        if self.coefficient is None:
            return None
        a = sp.piecewise_fold(self.coefficient.subs(K, modulus * J + residue))
        return sp.combsimp(sp.simplify(a))

    def polynomial(self, order: int) -> Polynomial:
        """The Taylor polynomial of ``order`` as a numpy Polynomial in x (float coefficients, for plotting)."""
        coef = sp.Poly(sp.expand(self.partial_sum(order)), self.variable).all_coeffs()[::-1]
        return Polynomial(np.array([float(c) for c in coef] + [0.0] * (order + 1 - len(coef))))

    def agreement(self, order: int) -> list[bool]:
        """For k = ``start`` .. ``order``: does the general term give a_k?  Empty without a formula."""
        if self.coefficient is None:
            return []
        exact = self.coefficients(order)
        return [_is_zero(self.coefficient.subs(K, k) - exact[k]) for k in range(self.start, order + 1)]

    def latex(self, terms: int = 5) -> str:
        """The series as LaTeX: over the one parity that survives (sinh: odd powers, summed over j), or over k;
        without a formula, the first ``terms`` + 1 terms and dots."""
        x, c = self.variable, self.center
        if self.coefficient is None:
            return sp.latex(self.partial_sum(terms)) + r" + \cdots"
        if self.start == 0:
            even, odd = self.subseries_coefficient(2, 0), self.subseries_coefficient(2, 1)
            for a_j, r, other in ((even, 0, odd), (odd, 1, even)):
                if other == 0:
                    return rf"\sum_{{{J}=0}}^{{\infty}} {sp.latex(a_j * (x - c) ** (2 * J + r))}"
        return rf"\sum_{{{K}={self.start}}}^{{\infty}} {sp.latex(self.coefficient * (x - c) ** K)}"


def _finite_number(c: sp.Expr, x: sp.Symbol) -> bool:
    """True for a coefficient that is a finite value (possibly in symbolic parameters) free of x."""
    return not (c.has(sp.nan, sp.zoo, sp.oo, -sp.oo, sp.Subs, sp.Derivative, sp.DiracDelta) or x in c.free_symbols
                or c.is_finite is False)


def taylor_coefficients(expr: sp.Expr, x: sp.Symbol, x0: sp.Expr, order: int) -> list[sp.Expr]:
    """The exact a_k = f^(k)(x0)/k!, k = 0..order, by differentiation; where that gives no finite value (0/0 as
    sin(x)/x at 0, an unevaluated derivative as sign(x) at 0), from sympy's series from the right and from the left,
    which must agree and be a power series: else ValueError, not analytic at x0 (a pole, branch point, kink, jump)."""
    out, derivative = [], expr
    for k in range(order + 1):
        out.append(derivative.subs(x, x0) / sp.factorial(k))
        if not _finite_number(out[-1], x):
            break
        derivative = sp.diff(derivative, x)
    else:
        return out
    s = sp.Dummy("s")
    sides = [sp.expand(sp.series(expr, x, x0, order + 1, dir=d).removeO().subs(x, x0 + s)) for d in "+-"]
    out = [sides[0].coeff(s, k) for k in range(order + 1)]
    if sp.expand(sides[0] - sides[1]) != 0 or not sides[0].is_polynomial(s) or \
            not all(_finite_number(c, x) for c in out):
        raise ValueError(f"expr: {expr} is not analytic at x0 = {x0} (no power series in {x} - {x0} there)")
    return out


def _is_zero(value: sp.Expr) -> bool:
    value = sp.expand(sp.piecewise_fold(value))
    return value == 0 or sp.simplify(value) == 0


def _expand_coeff(formula: sp.Expr, k: sp.Symbol) -> sp.Expr:
    """Replace sympy's unevaluated ``Coeff(p, x, k)`` (the polynomial part of an fps) by an explicit Piecewise."""
    replacements = {}
    for c in formula.atoms(Coeff):
        p, x, _ = c.args
        terms = sp.Poly(p, x).terms()
        replacements[c] = sp.Piecewise(*[(v, sp.Eq(k, e[0])) for e, v in terms], (0, True))
    return formula.xreplace(replacements)


def taylor_series(expr: sp.Expr, x: sp.Symbol, x0: sp.Expr = 0, *, check_terms: int = 12) -> TaylorSeries:
    """The Taylor series of ``expr`` in ``x`` about ``x0``, with ``sympy.fps``'s general term where it equals a_k
    for every k = ``start`` .. ``check_terms`` (``start`` below check_terms / 2).  TypeError unless ``x`` is a
    Symbol, ``expr`` an expression and ``x0`` a number; ValueError when expr does not contain x, x0 is not finite,
    or expr has no power series at x0 (see :func:`taylor_coefficients`)."""
    checks.instance(x, sp.Symbol, "x", "a sympy Symbol")
    if isinstance(x0, (bool, np.bool_)):
        raise TypeError(f"x0: need a number, got {x0!r}")
    expr, x0 = sp.sympify(expr), sp.sympify(x0)
    if not isinstance(expr, sp.Expr) or x not in expr.free_symbols:
        raise (ValueError if isinstance(expr, sp.Expr) else TypeError)(
            f"expr: need a sympy expression in {x}, got {expr!r} of type {type(expr).__name__}")
    if not x0.is_number or not x0.is_finite:
        raise ValueError(f"x0: need a finite number, got {x0!r}")
    exact = taylor_coefficients(expr, x, x0, checks.integer(check_terms, "check_terms", minimum=0))
    try:
        series = sp.fps(expr, x, x0)
    except (ValueError, NotImplementedError, TypeError):
        series = None
    if isinstance(series, FormalPowerSeries):
        k_fps = series.ak.variables[0]
        candidate = _expand_coeff(series.ak.formula, k_fps).xreplace({k_fps: K})
        agrees = [_is_zero(candidate.subs(K, k) - exact[k]) for k in range(check_terms + 1)]
        start = next((s for s in range(check_terms + 1) if all(agrees[s:])), None)
        if start is not None and start < check_terms // 2:
            return TaylorSeries(expr, x, x0, candidate, start)
    return TaylorSeries(expr, x, x0, None)


def analytic_series(expr: sp.Expr, x: sp.Symbol, x0: sp.Expr = 0) -> TaylorSeries | None:
    """:func:`taylor_series`, or None where expr has no Taylor series at x0 (|x| at 0, sqrt(x) at 0)."""
    try:
        return taylor_series(expr, x, x0)
    except ValueError as exc:
        if "is not analytic" not in str(exc):
            raise
        return None


def series_latex(series: TaylorSeries | None) -> str:
    """:meth:`TaylorSeries.latex`, or a note in LaTeX when there is no series (``series`` None)."""
    return r"\text{none: not analytic at the centre}" if series is None else series.latex()


def partial_sum_curves(series: TaylorSeries | None, orders: object) -> dict:
    """``{"$S_N(x)$": numpy Polynomial}`` for each order N (nothing when ``series`` is None), for plotting."""
    return {} if series is None else {f"$S_{{{int(N)}}}(x)$": series.polynomial(int(N)) for N in orders}
