"""helpers.taylor against known series and sympy's own ``series`` (an independent expansion)."""

import numpy as np
import pytest
import sympy as sp
from rejections import each_rejection, rejects

from helpers.taylor import J, K, analytic_series, taylor_series

x = sp.Symbol("x")


def test_sinh_general_term_is_odd_powers_over_factorials():
    t = taylor_series(sp.sinh(x), x)
    assert t.start == 0
    assert sp.simplify(t.subseries_coefficient(2, 1) - 1 / sp.factorial(2 * J + 1)) == 0
    assert t.subseries_coefficient(2, 0) == 0
    for k in range(20):  # the formula, far beyond the terms it was checked on
        expected = sp.Rational(1, sp.factorial(k)) if k % 2 else 0
        assert sp.simplify(t.coefficient.subs(K, k)) == expected


def test_partial_sums_agree_with_sympy_series():
    for expr, x0 in [(sp.sinh(x), 0), (sp.Rational(1, 2) + sp.sin(x), 0), (sp.exp(x), 1), (sp.exp(sp.sin(x)), 0),
                     (sp.cos(2 * x) + x ** 2, sp.pi / 4)]:
        t = taylor_series(expr, x, x0)
        expected = sp.series(expr, x, x0, 8).removeO()
        assert sp.simplify(t.partial_sum(7) - expected) == 0, expr


def test_general_term_with_a_polynomial_part():
    t = taylor_series(sp.Rational(1, 2) + sp.sin(x), x)
    assert sp.simplify(t.subseries_coefficient(2, 1) - (-1) ** J / sp.factorial(2 * J + 1)) == 0
    assert [t.coefficient.subs(K, k) for k in range(5)] == [sp.Rational(1, 2), 1, 0, sp.Rational(-1, 6), 0]


def test_formula_valid_from_a_later_index():
    t = taylor_series(sp.log(1 + x), x)  # a_0 = 0 but the formula -(-1)^k / k is undefined at k = 0
    assert t.start == 1
    for k in range(1, 15):
        assert t.coefficient.subs(K, k) == sp.Rational((-1) ** (k + 1), k)


def test_shifted_centre():
    t = taylor_series(sp.exp(x), x, 1)
    assert sp.simplify(t.coefficient - sp.E / sp.factorial(K)) == 0
    assert sp.expand(t.partial_sum(3) - sp.E * sum((x - 1) ** k / sp.factorial(k) for k in range(4))) == 0


def test_no_formula_still_gives_partial_sums():
    t = taylor_series(sp.exp(sp.sin(x)), x)  # sympy.fps finds no formula for exp(sin x)
    assert t.coefficient is None and t.subseries_coefficient(2, 1) is None
    assert sp.expand(t.partial_sum(5)) == 1 + x + x ** 2 / 2 - x ** 4 / 8 - x ** 5 / 15


def test_numpy_polynomial_matches_partial_sum():
    t = taylor_series(sp.sinh(x), x, sp.Rational(1, 3))
    p = t.polynomial(6)
    grid = np.linspace(-2, 2, 9)
    exact = [float(t.partial_sum(6).subs(x, v)) for v in grid]
    assert np.allclose(p(grid), exact, rtol=1e-13)
    assert t.polynomial(3).degree() == 3
    assert taylor_series(x ** 2, x).polynomial(4).coef.tolist() == [0, 0, 1, 0, 0]


#: One row per refusal: (call, exception, start of the message); the checks themselves are tested in test_checks.
REJECTED = {
    # a modulus or residue out of range gave a formula for terms that are not there
    "residue of the modulus": (lambda: taylor_series(sp.sinh(x), x).subseries_coefficient(2, 3), ValueError,
                               "residue: need an integer <= 1, got 3"),
    "expr a list": (lambda: taylor_series([x], x), TypeError, "expr: need a sympy expression"),
    "expr without x": (lambda: taylor_series(sp.Integer(3), x), ValueError, "expr: need a sympy expression in x"),
    "x0 a bool": (lambda: taylor_series(sp.sin(x), x, True), TypeError, "x0: need a number"),  # issue 21
    "sign at its jump": (lambda: taylor_series(sp.sign(x), x), ValueError, "expr: sign"),  # issue 21
    "x0 infinite": (lambda: taylor_series(sp.sin(x), x, sp.oo), ValueError, "x0: need a finite number"),
    "not analytic": (lambda: taylor_series(1 / x, x), ValueError, "expr: 1/x is not analytic at x0 = 0"),
}


@each_rejection(REJECTED)
def test_rejects_bad_input(call, error, start):
    rejects(call, error, start)


def test_a_symbolic_parameter_is_not_taken_for_a_singularity():
    a = sp.Symbol("a")
    t = taylor_series(sp.sinh(a * x), x)  # was: "not analytic at x0 = 0"
    assert sp.expand(t.partial_sum(5) - (a * x + (a * x) ** 3 / 6 + (a * x) ** 5 / 120)) == 0
    assert t.coefficients(7)[6:] == [0, a**7 / 5040]
    with pytest.raises(ValueError, match="not analytic"):
        taylor_series(sp.sqrt(a + x) / x, x)  # a genuine pole, with a parameter


@pytest.mark.parametrize("expr", [sp.sin(x) / x, sp.LambertW(x)])
def test_removable_singularities_are_analytic(expr):
    # issue 21: both were called "not analytic at 0" (0/0 when the derivatives are substituted)
    t = taylor_series(expr, x)
    assert sp.expand(t.partial_sum(6) - sp.series(expr, x, 0, 7).removeO()) == 0


def test_the_latex_and_the_missing_series():
    assert taylor_series(sp.sinh(x), x).latex() == r"\sum_{j=0}^{\infty} \frac{x^{2 j + 1}}{\left(2 j + 1\right)!}"
    assert taylor_series(sp.exp(sp.sin(x)), x).latex(2).endswith(r"+ \cdots")
    assert analytic_series(sp.Abs(x), x) is None and analytic_series(sp.sqrt(x), x) is None
