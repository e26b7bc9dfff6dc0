"""Chebyshev polynomials of the first kind, derived from Tₙ(cos θ) = cos(nθ), and their inner product.

De Moivre and the binomial theorem give cos(nθ) = Re (cos θ + i sin θ)ⁿ = Σⱼ C(n, 2j) (−1)ʲ cosⁿ⁻²ʲθ sin²ʲθ, and
sin²θ = 1 − cos²θ makes it a polynomial in x = cos θ:  Tₙ(x) = Σⱼ C(n, 2j) (−1)ʲ xⁿ⁻²ʲ (1 − x²)ʲ.  The inner product
⟨g, h⟩ = ∫₋₁¹ g h (1 − x²)^(−1/2) dx (dimensionless) of polynomials is exact, from the moments
∫₋₁¹ x²ᵏ (1 − x²)^(−1/2) dx = π C(2k, k)/4ᵏ (odd moments vanish).  A degree is a non-negative integer (a float,
even 2.0, is a TypeError: truncating it would hide a bug upstream).
"""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import combinations_with_replacement
from math import comb

import numpy as np
import sympy as sp
from numpy.polynomial import chebyshev as numpy_chebyshev

from helpers import checks

#: The default variable of the polynomials.
X = sp.Symbol("x")
#: The largest degree expanded symbolically (the work grows as n²: T₁₀₀₀ about 1.5 s, T₂₀₀₀ about 20 s).
MAX_SYMBOLIC_DEGREE = 1000


def _degree(n: object, minimum: int = 0) -> int:
    """A degree for a symbolic expansion: an integer from ``minimum`` to MAX_SYMBOLIC_DEGREE."""
    return checks.integer(n, "n", minimum=minimum, maximum=MAX_SYMBOLIC_DEGREE)


def _is_float(x: object) -> bool:
    return isinstance(x, (float, np.floating, np.ndarray, sp.Float)) and not isinstance(x, bool)


def _expr(value: object, name: str) -> sp.Expr:
    """A sympy expression from a sympy expression or a Python/numpy number; TypeError otherwise."""
    if isinstance(value, numbers.Number) and not isinstance(value, bool):
        return sp.sympify(value)
    return checks.instance(value, sp.Expr, name, "a sympy expression or a number")


def _symbol(x: object, name: str = "x") -> sp.Symbol:
    return checks.instance(x, sp.Symbol, name, "a sympy Symbol")


def _as_expr(poly: sp.Poly, x: object) -> sp.Expr:
    """The integer polynomial ``poly`` (in X) as an expression in ``x`` (a symbol or any sympy expression)."""
    x = _expr(x, "x")
    return sp.Add(*(int(c) * x**k for (k,), c in poly.terms()))


def chebyshev_T(n: int, x: sp.Expr = X) -> sp.Expr:
    """Tₙ(x) = Σⱼ C(n, 2j) (−1)ʲ xⁿ⁻²ʲ (1 − x²)ʲ — cos(nθ) by de Moivre with sin²θ = 1 − cos²θ, x = cos θ.

    ``x``: a symbol, any sympy expression (``cos(theta)``) or an exact number, n <= MAX_SYMBOLIC_DEGREE; a float,
    numpy array or sympy Float is evaluated by Clenshaw's recurrence (``chebval``), stable for any n where the
    expanded power form would lose every digit (T₁₀₀(0.5) = -0.5, not -2248).
    """
    if _is_float(x):
        n = checks.integer(n, "n", minimum=0)
        value = numpy_chebyshev.chebval(np.asarray(x, dtype=float), np.r_[np.zeros(n), 1.0])
        return sp.Float(float(value)) if isinstance(x, sp.Float) else value
    n = _degree(n)
    coefficients: dict[int, int] = {}  # power of x -> integer coefficient
    for j in range(n // 2 + 1):
        outer = comb(n, 2 * j) * (-1) ** j
        for i in range(j + 1):  # (1 − x²)ʲ = Σᵢ C(j, i) (−1)ⁱ x²ⁱ
            power = n - 2 * j + 2 * i
            coefficients[power] = coefficients.get(power, 0) + outer * comb(j, i) * (-1) ** i
    return _as_expr(sp.Poly.from_dict({(k,): c for k, c in coefficients.items() if c}, X, domain=sp.ZZ), x)


def chebyshev_T_by_recurrence(n: int, x: sp.Expr = X) -> sp.Expr:
    """Tₙ from T₀ = 1, T₁ = x, Tₖ₊₁ = 2x Tₖ − Tₖ₋₁ (from cos((k+1)θ) + cos((k−1)θ) = 2 cos θ cos kθ)."""
    n = _degree(n)
    previous, current = sp.Poly(1, X, domain=sp.ZZ), sp.Poly(X, X, domain=sp.ZZ)
    if n == 0:
        return _as_expr(previous, x)
    two_x = sp.Poly(2 * X, X, domain=sp.ZZ)
    for _ in range(n - 1):
        previous, current = current, two_x * current - previous
    return _as_expr(current, x)


def monic_chebyshev(n: int, x: sp.Expr = X) -> sp.Expr:
    """2¹⁻ⁿ Tₙ(x) for n ≥ 1: the monic degree-n polynomial of least sup norm 2¹⁻ⁿ on [−1, 1]."""
    n = _degree(n, minimum=1)  # 2^(1-n) T_n is monic for n >= 1 (T_0 = 1 already is)
    return sp.expand(sp.Rational(1, 2 ** (n - 1)) * chebyshev_T(n, x))


@dataclass(frozen=True)
class DeMoivreDerivation:
    """The steps from cos(nθ) to Tₙ, with c for cos θ and s for sin θ: ``binomial`` Re (c + i s)ⁿ (in c and s),
    ``substituted`` the same with s² = 1 − c² (unexpanded), ``polynomial`` Tₙ(c) expanded."""

    n: int
    binomial: sp.Expr
    substituted: sp.Expr
    polynomial: sp.Expr


def de_moivre_derivation(n: int, c: sp.Symbol, s: sp.Symbol) -> DeMoivreDerivation:
    """cos(nθ) = Σⱼ C(n, 2j)(−1)ʲ cⁿ⁻²ʲ s²ʲ = Σⱼ C(n, 2j)(−1)ʲ cⁿ⁻²ʲ (1 − c²)ʲ = Tₙ(c), step by step."""
    n = _degree(n)
    c, s = _symbol(c, "c"), _symbol(s, "s")
    if c == s:
        raise ValueError("s: must be a different symbol from c")
    terms = [(sp.binomial(n, 2 * j) * (-1) ** j, n - 2 * j, j) for j in range(n // 2 + 1)]
    binomial = sp.Add(*(k * c**p * s ** (2 * j) for k, p, j in terms))
    substituted = sp.Add(*(k * c**p * (1 - c**2) ** j for k, p, j in terms))
    return DeMoivreDerivation(n, binomial, substituted, chebyshev_T(n, c))


def _moment(k: int) -> sp.Expr:
    """∫₋₁¹ xᵏ (1 − x²)^(−1/2) dx = π C(k, k/2)/2ᵏ for even k, 0 for odd k."""
    if k % 2:
        return sp.Integer(0)
    return sp.pi * sp.Rational(int(sp.binomial(k, k // 2)), 2**k)


def inner_product(g: sp.Expr, h: sp.Expr, x: sp.Symbol = X) -> sp.Expr:
    """⟨g, h⟩ = ∫₋₁¹ g(x) h(x) (1 − x²)^(−1/2) dx, exactly, for polynomials g, h in x (coefficients may be
    symbolic): the sum of the coefficients of g·h times the exact moments.  Any symbol named like ``x`` is the
    variable.  ValueError for a product that is not a polynomial in x (use numerical quadrature for it)."""
    x = _symbol(x)
    g, h = _expr(g, "g"), _expr(h, "h")
    # a symbol "x" with other assumptions (parse_function's is real) is the same variable, not a constant
    namesakes = {v: x for v in (g.free_symbols | h.free_symbols) if v.name == x.name and v != x}
    g, h = g.xreplace(namesakes), h.xreplace(namesakes)
    if not (g.is_polynomial(x) and h.is_polynomial(x)):
        raise ValueError(f"g, h: {g * h} is not a polynomial in {x}; only polynomials are integrated exactly "
                         f"(use numerical quadrature)")
    poly = sp.Poly(g, x) * sp.Poly(h, x)
    return sp.expand(sp.Add(*(coeff * _moment(k) for (k,), coeff in poly.terms())))


def gram_matrix(functions: Sequence[sp.Expr], x: sp.Symbol = X) -> sp.Matrix:
    """The symmetric matrix Gᵢⱼ = ⟨fᵢ, fⱼ⟩ of the Chebyshev inner product."""
    functions = list(functions)
    G = sp.zeros(len(functions))
    for i, j in combinations_with_replacement(range(len(functions)), 2):
        G[i, j] = G[j, i] = inner_product(functions[i], functions[j], x)
    return G


def chebyshev_length(n: int | sp.Expr) -> sp.Expr:
    """‖Tₙ‖ = √⟨Tₙ, Tₙ⟩ (√π for n = 0, √(π/2) for n ≥ 1): for an integer n the exact inner product of Tₙ with
    itself; for a sympy expression declared a positive integer, sympy's ∫₀^π cos²(nθ) dθ (x = cos θ)."""
    if isinstance(n, sp.Basic) and not n.is_number:
        if not isinstance(n, sp.Expr) or not (n.is_integer and n.is_positive):
            raise ValueError(f"n: a symbolic degree must be declared a positive integer, got {n!r}")
        theta = sp.Dummy("theta", real=True)
        square = sp.simplify(sp.integrate(sp.cos(n * theta) ** 2, (theta, 0, sp.pi)))
        return sp.sqrt(square)
    tn = chebyshev_T(n)
    return sp.sqrt(inner_product(tn, tn))
