"""Tests for helpers.chebyshev against independent truth: sympy.chebyshevt, sympy's trigonometric expansion,
numpy's Chebyshev class, the Beta-function moments, and numerical quadrature with scipy's algebraic weight.
The figures of helpers.chebyshev_plots are tested in test_chebyshev_plots.py."""

import numpy as np
import pytest
import sympy as sp
from numpy.polynomial import Chebyshev, Polynomial
from rejections import each_rejection, rejects
from scipy.integrate import quad

from helpers.chebyshev import (
    X,
    chebyshev_length,
    chebyshev_T,
    chebyshev_T_by_recurrence,
    de_moivre_derivation,
    gram_matrix,
    inner_product,
    monic_chebyshev,
)

THETA = sp.Symbol("theta", real=True)


def weighted_quad(f):
    """∫₋₁¹ f(x) (1 − x²)^(−1/2) dx by QUADPACK's algebraic-weight rule (independent of sympy)."""
    value, _ = quad(f, -1, 1, weight="alg", wvar=(-0.5, -0.5), epsabs=1e-13, epsrel=1e-13)
    return value


# --- the polynomials ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("build", [chebyshev_T, chebyshev_T_by_recurrence])
def test_T0_to_T40_match_sympy(build):
    for n in range(41):
        assert sp.expand(build(n) - sp.chebyshevt(n, X)) == 0, n


def test_defining_identity_T_n_of_cos_is_cos_n_theta():
    # sympy's own trigonometric expansion of cos(nθ) is a route independent of de Moivre's sum
    for n in range(13):
        assert sp.expand(chebyshev_T(n, sp.cos(THETA)) - sp.expand_trig(sp.cos(n * THETA))) == 0, n


def test_known_low_degrees_and_custom_variable():
    y = sp.Symbol("y")
    assert chebyshev_T(0) == 1
    assert chebyshev_T(1, y) == y
    assert sp.expand(chebyshev_T(6, y) - (32 * y**6 - 48 * y**4 + 18 * y**2 - 1)) == 0
    assert sp.expand(chebyshev_T(7) - (64 * X**7 - 112 * X**5 + 56 * X**3 - 7 * X)) == 0
    assert chebyshev_T(5, sp.Integer(1)) == 1  # Tₙ(1) = cos 0 = 1
    assert chebyshev_T(5, -1) == -1  # a Python number is accepted as the argument


def test_integer_like_degrees_are_accepted():
    assert chebyshev_T(np.int64(4)) == chebyshev_T(sp.Integer(4)) == chebyshev_T(4)


def test_matches_numpy_chebyshev_coefficients():
    for n in range(16):
        ours = sp.Poly(chebyshev_T(n), X).all_coeffs()[::-1]
        theirs = Chebyshev.basis(n).convert(kind=Polynomial).coef
        assert [int(c) for c in ours] == [round(c) for c in theirs]


def test_de_moivre_derivation_steps():
    c, s = sp.symbols("c s", real=True)
    for n in range(10):
        d = de_moivre_derivation(n, c, s)
        assert d.n == n
        # the binomial step is the real part of (c + i s)ⁿ, computed here by sympy directly
        assert sp.expand(d.binomial - sp.re(sp.expand((c + sp.I * s) ** n))) == 0
        assert sp.expand(d.substituted - d.binomial.subs(s**2, 1 - c**2)) == 0
        assert sp.expand(d.polynomial - sp.chebyshevt(n, c)) == 0
        assert not d.substituted.has(s) and not d.polynomial.has(s)


def test_monic_chebyshev_is_monic_with_sup_norm_two_to_one_minus_n():
    grid = np.linspace(-1, 1, 20001)
    for n in range(1, 12):
        p = sp.Poly(monic_chebyshev(n), X)
        assert p.LC() == 1 and p.degree() == n
        values = np.polyval([float(c) for c in p.all_coeffs()], grid)
        assert np.max(np.abs(values)) == pytest.approx(2.0 ** (1 - n), rel=1e-12)


# --- the inner product -----------------------------------------------------------------------------------------

def test_orthogonality_of_all_pairs_up_to_degree_20():
    Ts = [chebyshev_T(n) for n in range(21)]
    for m in range(21):
        for n in range(m + 1, 21):
            assert inner_product(Ts[m], Ts[n]) == 0, (m, n)


def test_moments_match_beta_function():
    # ∫ x²ᵏ (1 − x²)^(−1/2) dx = B(k + 1/2, 1/2) = Γ(k + 1/2) Γ(1/2) / Γ(k + 1)
    for k in range(12):
        beta = sp.gamma(k + sp.Rational(1, 2)) * sp.gamma(sp.Rational(1, 2)) / sp.gamma(k + 1)
        assert sp.simplify(inner_product(X**k, X**k) - beta) == 0
        assert inner_product(X ** (2 * k + 1), 1) == 0


def test_inner_product_matches_quadrature_for_non_orthogonal_pairs():
    rng = np.random.default_rng(811)
    for _ in range(6):
        a, b = rng.integers(-5, 6, size=5), rng.integers(-5, 6, size=4)
        g = sum(int(c) * X**k for k, c in enumerate(a))
        h = sum(int(c) * X**k for k, c in enumerate(b))
        exact = float(inner_product(g, h))
        numeric = weighted_quad(lambda t, a=a, b=b: np.polyval(a[::-1], t) * np.polyval(b[::-1], t))
        assert exact == pytest.approx(numeric, rel=1e-10, abs=1e-10)


def test_inner_product_with_symbolic_coefficients():
    a, b = sp.symbols("a b")
    # ⟨1, 1⟩ = π, ⟨x, x⟩ = π/2, ⟨1, x⟩ = 0
    assert sp.expand(inner_product(a + b * X, a + b * X) - (sp.pi * a**2 + sp.pi * b**2 / 2)) == 0


def test_inner_product_keeps_constants_and_symbols_that_are_not_x():
    y = sp.Symbol("y")
    assert sp.simplify(inner_product(sp.exp(y) * X, X) - sp.exp(y) * sp.pi / 2) == 0  # exp(y) is a coefficient


def test_inner_product_knows_x_by_its_name():
    # Before: parse_function's x (a real symbol) was not the default x, so it was a constant:
    # <T_3, T_3> came out as 16 pi x^6 - 24 pi x^4 + 9 pi x^2 instead of pi/2.
    from helpers.parameters import parse_function
    x_real = parse_function("x").x
    assert inner_product(chebyshev_T(3, x_real), chebyshev_T(3, x_real)) == sp.pi / 2
    assert inner_product(chebyshev_T(2, x_real), chebyshev_T(4, X)) == 0
    assert gram_matrix([chebyshev_T(k, x_real) for k in range(3)]) == sp.diag(sp.pi, sp.pi / 2, sp.pi / 2)


def test_floats_are_evaluated_stably_at_any_degree():
    # Before: T_100(0.5) came out as -2248 (the expanded power form: terms of up to 2^99 cancelling).
    t = np.linspace(-1, 1, 201)
    for n in (100, 1001, 10**5):  # 10**5: far past the symbolic limit, yet Clenshaw keeps every digit but log10(n)
        np.testing.assert_allclose(chebyshev_T(n, t), np.cos(n * np.arccos(t)), atol=1e-9 * max(1, n / 1000))
    assert abs(chebyshev_T(100, 0.5) - np.cos(100 * np.pi / 3)) < 1e-12  # = -0.5
    assert abs(chebyshev_T(100, sp.Float(0.5)) + 0.5) < 1e-12
    assert chebyshev_T(100, sp.Rational(1, 2)) == sp.chebyshevt(100, sp.Rational(1, 2))  # exact stays exact


def test_a_symbolic_degree_beyond_the_limit_is_refused_at_once():
    # Before: chebyshev_T(10**6) never returned (the expansion is quadratic in n).
    for build in (chebyshev_T, chebyshev_T_by_recurrence, monic_chebyshev):
        with pytest.raises(ValueError, match="^n: need an integer <= 1000, got 1000000"):
            build(10**6)


def test_inner_product_in_another_variable():
    y = sp.Symbol("y")
    assert inner_product(y**2, 1, y) == sp.pi / 2


def test_gram_matrix():
    assert gram_matrix([chebyshev_T(n) for n in range(8)]) == sp.diag(sp.pi, *[sp.pi / 2] * 7)
    monomials = gram_matrix([1, X, X**2])
    assert monomials == sp.Matrix([[sp.pi, 0, sp.pi / 2], [0, sp.pi / 2, 0], [sp.pi / 2, 0, 3 * sp.pi / 8]])


# --- the length --------------------------------------------------------------------------------------------------

def test_lengths_0_to_15():
    assert chebyshev_length(0) == sp.sqrt(sp.pi)
    for n in range(1, 16):
        assert sp.simplify(chebyshev_length(n) - sp.sqrt(sp.pi / 2)) == 0, n


def test_lengths_against_quadrature_on_theta():
    # ⟨Tₙ, Tₙ⟩ = ∫₀^π cos²(nθ) dθ, computed numerically
    for n in (0, 1, 4, 9):
        numeric, _ = quad(lambda t, n=n: np.cos(n * t) ** 2, 0, np.pi, epsabs=1e-13, limit=200)
        assert float(chebyshev_length(n)) ** 2 == pytest.approx(numeric, rel=1e-12)


def test_symbolic_length():
    n = sp.Symbol("n", integer=True, positive=True)
    assert sp.simplify(chebyshev_length(n) - sp.sqrt(sp.pi / 2)) == 0
    assert sp.simplify(chebyshev_length(2 * n + 1) - sp.sqrt(sp.pi / 2)) == 0


# --- bad input -----------------------------------------------------------------------------------------------------
#: One row per refusal that guards a wrong answer (call, exception, start of the message); the checks themselves
#: are tested in test_checks.
REJECTED = {
    "degree 2.0": (lambda: chebyshev_T(2.0), TypeError, "n: need an integer"),
    "monic degree 0": (lambda: monic_chebyshev(0), ValueError, "n: need an integer >= 1"),
    "length of a plain symbol": (lambda: chebyshev_length(sp.Symbol("n")), ValueError,
                                 "n: a symbolic degree must be declared a positive integer"),
    "not a polynomial": (lambda: inner_product(sp.Abs(X), 1), ValueError, "g, h: Abs(x) is not a polynomial in x"),
    "s equal to c": (lambda: de_moivre_derivation(3, sp.Symbol("c"), sp.Symbol("c")), ValueError,
                     "s: must be a different symbol from c"),
}


@each_rejection(REJECTED)
def test_rejects_bad_input(call, error, start):
    rejects(call, error, start)
