"""Taylor series of a sympy expression: the general term (from sympy's formal power series) and partial sums.

    f(x) = sum_{k>=0} a_k (x - x0)^k,   a_k = f^(k)(x0) / k!

:func:`taylor_series` asks ``sympy.fps`` for a closed formula of a_k in the summation index k and *checks* it
against the coefficients obtained by differentiation (k = 0 .. ``check_terms``), so a formula that sympy gets
wrong, or that holds only from some index on, is never passed off as the general term.  Partial sums are always
built from the derivatives, so they exist even when no formula is found (for instance tan x).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from helpers import checks
from numpy.polynomial import Polynomial
from sympy.series.formal import Coeff, FormalPowerSeries

K = sp.Symbol("k", integer=True, nonnegative=True)  # the summation index
J = sp.Symbol("j", integer=True, nonnegative=True)  # the index of a sub-series k = m j + r


@dataclass(frozen=True)
class TaylorSeries:
    """The Taylor series of ``expr`` in ``variable`` about ``center``.

    coefficient: a_k as a sympy expression in the index ``k`` (a non-negative integer symbol), valid for all
        k >= ``start``; ``None`` when sympy finds no formula.  Terms below ``start`` come from
        :meth:`coefficient_at`.
    """

    expr: sp.Expr
    variable: sp.Symbol
    center: sp.Expr
    coefficient: sp.Expr | None
    start: int = 0
    index: sp.Symbol = K

    @property
    def general_term(self) -> sp.Expr | None:
        """a_k (x - x0)^k, the k-th term as a sympy expression in k and x (``None`` without a formula)."""
        if self.coefficient is None:
            return None
        return self.coefficient * (self.variable - self.center) ** self.index

    def coefficient_at(self, k: int) -> sp.Expr:
        """The exact coefficient a_k = f^(k)(x0) / k!, by differentiation."""
        return self.coefficients(checks.integer(k, "k", minimum=0))[-1]

    def coefficients(self, order: int) -> list[sp.Expr]:
        """The exact coefficients [a_0, ..., a_order] (see :func:`taylor_coefficients`)."""
        return taylor_coefficients(self.expr, self.variable, self.center, checks.integer(order, "order", minimum=0))

    def partial_sum(self, order: int) -> sp.Expr:
        """The Taylor polynomial sum_{k=0}^{order} a_k (x - x0)^k (a sympy expression, exact coefficients)."""
        x, x0 = self.variable, self.center
        return sp.Add(*[c * (x - x0) ** k for k, c in enumerate(self.coefficients(order))])

    def subseries_coefficient(self, modulus: int, residue: int) -> sp.Expr | None:
        """a_{m j + r} simplified as an expression in j (e.g. m = 2, r = 1 gives the odd terms).

        Only meaningful for m j + r >= ``start``; ``None`` without a formula.
        """
        modulus = checks.integer(modulus, "modulus", minimum=1)
        residue = checks.integer(residue, "residue", minimum=0, maximum=modulus - 1)
        if self.coefficient is None:
            return None
        a = sp.piecewise_fold(self.coefficient.subs(self.index, modulus * J + residue))
        return sp.combsimp(sp.simplify(a))

    def polynomial(self, order: int) -> Polynomial:
        """The Taylor polynomial of ``order`` as a numpy Polynomial in x (float coefficients, for plotting)."""
        x = self.variable
        coef = sp.Poly(sp.expand(self.partial_sum(order)), x).all_coeffs()[::-1]
        return Polynomial(np.array([float(c) for c in coef] + [0.0] * (order + 1 - len(coef))))

    def agreement(self, order: int) -> list[bool]:
        """For k = ``start`` .. ``order``: does the general term give a_k = f^(k)(x0)/k! (by differentiation)?
        Empty without a formula.  A check on finitely many k, not a proof for all k."""
        if self.coefficient is None:
            return []
        exact = self.coefficients(order)
        return [_is_zero(self.coefficient.subs(self.index, k) - exact[k]) for k in range(self.start, order + 1)]

    def latex(self, terms: int = 5) -> str:
        """The series as LaTeX: the sum of the general term over the one parity that survives (sinh: odd powers,
        summed over j), or over k; without a formula, the first ``terms`` + 1 terms followed by dots."""
        x, c = self.variable, self.center
        if self.coefficient is None:
            return sp.latex(self.partial_sum(terms)) + r" + \cdots"
        sums = [(self.subseries_coefficient(2, r) * (x - c) ** (2 * J + r), J, 0) for r in (0, 1)]
        single = [s for s, other in zip(sums, sums[::-1]) if other[0] == 0 and self.start == 0]
        term, index, start = (single or [(self.general_term, self.index, self.start)])[0]
        return rf"\sum_{{{index}={start}}}^{{\infty}} {sp.latex(term)}"


def _finite_number(c: sp.Expr, x: sp.Symbol) -> bool:
    """True for a coefficient that is a finite value (possibly in symbolic parameters) free of x."""
    return not (c.has(sp.nan, sp.zoo, sp.oo, -sp.oo, sp.Subs, sp.Derivative, sp.DiracDelta) or x in c.free_symbols
                or c.is_finite is False)


def taylor_coefficients(expr: sp.Expr, x: sp.Symbol, x0: sp.Expr, order: int) -> list[sp.Expr]:
    """The exact coefficients a_k = f^(k)(x0)/k!, k = 0..order, of expr in x about x0.

    By differentiation and substitution; where that gives no finite value (0/0 at a removable singularity, as
    sin(x)/x or LambertW(x) at 0; an unevaluated derivative, as sign(x) at 0), from sympy's series about x0
    from the right and from the left, which must agree and be a power series in x - x0.  ValueError (not
    analytic at x0) otherwise: a pole, a branch point, a kink or a jump.
    """
    out, derivative = [], expr
    for k in range(order + 1):
        out.append(derivative.subs(x, x0) / sp.factorial(k))
        derivative = sp.diff(derivative, x)
    if all(_finite_number(c, x) for c in out):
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
    """The Taylor series of ``expr`` in ``x`` about ``x0``, with a verified general term where sympy finds one.

    ``sympy.fps`` proposes a formula for a_k; it is kept only if it equals f^(k)(x0)/k! for every
    k = ``start`` .. ``check_terms``, where ``start`` is the smallest index from which it holds.
    Symbolic parameters are allowed (``sinh(a*x)``): the coefficients and partial sums are exact expressions
    in them; the general term is None when sympy's fps finds no formula (it finds none for sinh(a*x)).
    TypeError unless ``x`` is a sympy Symbol and ``expr`` a sympy expression (or a number); ValueError when
    ``expr`` does not contain x, x0 is not a finite number, or expr has no power series at x0 (see
    :func:`taylor_coefficients`).
    """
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
