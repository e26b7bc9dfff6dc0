"""helpers.approx against closed forms, Chebyshev's equioscillation certificate, a linear program, and sympy."""

import math

import numpy as np
import pytest
import sympy as sp
from numpy.polynomial import Chebyshev, Polynomial
from scipy import integrate, optimize

from helpers.approx import least_squares, l2_norm, minimax, sup_norm
from helpers.approx_plots import (plot_error_vs_degree, plot_errors, plot_functions, plot_grid_convergence,
                                  polynomial_text, power_coefficients as series_power_coefficients)


def power_coefficients(poly, degree):
    coef = poly.convert(kind=Polynomial).coef
    return np.r_[coef, np.zeros(degree + 1 - len(coef))]


def dense_max_error(f, poly, a, b, m=200_001):
    x = np.linspace(a, b, m)
    return float(np.max(np.abs(f(x) - poly(x))))


def assert_equioscillates(result, f, a, b, degree, rtol=1e-9):
    """Chebyshev's theorem: n + 2 alternating points with |e| = max |e| certify the best approximation."""
    pts = result.points
    assert len(pts) == degree + 2
    assert np.all(np.diff(pts) > 0) and pts[0] >= a and pts[-1] <= b
    e = f(pts) - result.poly(pts)
    noise = 20 * np.finfo(float).eps * np.max(np.abs(f(np.linspace(a, b, 1001))))  # round-off in f - p
    assert np.allclose(np.abs(e), result.error, rtol=rtol, atol=noise)
    assert np.all(np.sign(e[1:]) == -np.sign(e[:-1]))
    # the reported error is the true maximum (a dense sample never exceeds it)
    assert dense_max_error(f, result.poly, a, b) <= result.error * (1 + 1e-12) + 1e-15


def linear_program_error(f, a, b, degree, m=1501):
    """min over p of max over a grid of |f - p|, by linear programming (a lower bound of the best error)."""
    x = np.linspace(a, b, m)
    t = (2 * x - a - b) / (b - a)
    V = np.polynomial.chebyshev.chebvander(t, degree)
    ones = np.ones((m, 1))
    A = np.block([[V, -ones], [-V, -ones]])
    rhs = np.r_[f(x), -f(x)]
    cost = np.r_[np.zeros(degree + 1), 1.0]
    res = optimize.linprog(cost, A_ub=A, b_ub=rhs, bounds=[(None, None)] * (degree + 1) + [(0, None)],
                           method="highs")
    assert res.status == 0
    return res.fun


# ----------------------------------------------------------------------------------- closed forms (REFERENCE)
def test_sqrt_degree_1_is_x_plus_one_eighth():
    r = minimax(np.sqrt, 0, 1, 1)
    assert np.allclose(power_coefficients(r.poly, 1), [1 / 8, 1], atol=1e-13)
    assert r.error == pytest.approx(1 / 8, abs=1e-14)
    assert np.allclose(r.points, [0, 1 / 4, 1], atol=1e-7)  # the interior extremum is where sqrt'(x) = 1


@pytest.mark.parametrize("n", range(0, 12))
def test_power_by_one_degree_less_gives_monic_chebyshev(n):
    r = minimax(lambda x: x ** (n + 1), -1, 1, n)
    assert r.error == pytest.approx(2.0 ** -n, rel=1e-12)
    # x^(n+1) - p = 2^-n T_{n+1}, extrema at cos(k pi/(n+1))
    residual = Polynomial([0] * (n + 1) + [1]) - r.poly.convert(kind=Polynomial)
    assert np.allclose(residual.convert(kind=Chebyshev).coef, [0] * (n + 1) + [2.0 ** -n], atol=1e-12)
    assert np.allclose(r.points, np.sort(np.cos(np.pi * np.arange(n + 2) / (n + 1))), atol=1e-7)


def test_abs_degree_2_is_x_squared_plus_one_eighth():
    r = minimax(np.abs, -1, 1, 2)
    assert np.allclose(power_coefficients(r.poly, 2), [1 / 8, 0, 1], atol=1e-12)
    assert r.error == pytest.approx(1 / 8, abs=1e-13)
    assert_equioscillates(r, np.abs, -1, 1, 2)


def test_sinh_quadratic_is_b_x_with_the_reference_equation():
    # independent: (2 + x2) cosh x2 = sinh 2 + sinh x2 solved by bracketing, b = cosh x2
    x2 = optimize.brentq(lambda t: (2 + t) * np.cosh(t) - np.sinh(2) - np.sinh(t), 0.5, 1.5, xtol=1e-15)
    b = np.cosh(x2)
    r = minimax(np.sinh, -2, 2, 2)
    assert np.allclose(power_coefficients(r.poly, 2), [0, b, 0], atol=1e-12)
    assert r.error == pytest.approx(np.sinh(2) - 2 * b, rel=1e-12)
    assert np.allclose(r.points, [-2, -x2, x2, 2], atol=1e-7)
    assert r.error == pytest.approx(0.4263935032220100, abs=1e-13)  # REFERENCE.md


def test_degree_zero_is_the_midrange():
    r = minimax(np.exp, 0, 1, 0)
    assert power_coefficients(r.poly, 0)[0] == pytest.approx((1 + math.e) / 2, rel=1e-14)
    assert r.error == pytest.approx((math.e - 1) / 2, rel=1e-14)
    assert np.allclose(r.points, [0, 1])


def test_polynomial_of_the_degree_is_reproduced():
    f = lambda x: 3 - 2 * x + 0.5 * x ** 3  # noqa: E731
    r = minimax(f, -1, 2, 3)
    assert np.allclose(power_coefficients(r.poly, 3), [3, -2, 0, 0.5], atol=1e-12)
    assert r.error < 1e-13


def test_constant_function_is_reproduced():
    r = minimax(lambda x: 2.5, 0, 1, 3)  # a scalar result is broadcast
    assert np.allclose(power_coefficients(r.poly, 3), [2.5, 0, 0, 0]) and r.error == 0


@pytest.mark.parametrize("n", range(1, 9))
def test_oscillation_beyond_reach_leaves_the_trend(n):
    # cos(10x) equioscillates at x = k pi/10, k = 0..9, in [0, 3]: for n + 2 <= 10 the best p for cos(10x) + x is x
    r = minimax(lambda x: np.cos(10 * x) + x, 0, 3, n)
    assert np.allclose(power_coefficients(r.poly, n), [0, 1] + [0] * (n - 1), atol=1e-9)
    assert r.error == pytest.approx(1, abs=1e-12)


def test_degree_zero_needs_non_adjacent_extrema():
    # the best constant is the mid-range; the global max and min of f are separated by other extrema
    f = lambda x: np.cos(10 * x) + x  # noqa: E731
    x = np.linspace(0, 3, 3_000_001)
    top, bottom = f(x).max(), f(x).min()
    r = minimax(f, 0, 3, 0)
    assert r.error == pytest.approx((top - bottom) / 2, abs=1e-9)
    assert power_coefficients(r.poly, 0)[0] == pytest.approx((top + bottom) / 2, abs=1e-9)


# ---------------------------------------------------------------------------------- the alternation property
CASES = [
    (np.exp, -1, 1, 3), (np.exp, 0, 2, 7), (np.abs, -1, 1, 5), (np.abs, -1, 1, 4),  # |x|, 4: n + 3 points
    (np.sinh, -2, 2, 1), (np.sinh, -2, 2, 3), (np.cos, 0, 10, 6), (lambda x: np.abs(x - 0.3), 0, 1, 3),
    (lambda x: 1 / (1 + 25 * x ** 2), -1, 1, 12), (np.sqrt, 0, 1, 5), (lambda x: np.tanh(20 * x), -1, 1, 15),
]


@pytest.mark.parametrize("f, a, b, n", CASES)
def test_error_equioscillates_at_n_plus_2_points(f, a, b, n):
    assert_equioscillates(minimax(f, a, b, n), f, a, b, n)


@pytest.mark.parametrize("f, a, b, n", [(np.abs, -1, 1, 4), (np.exp, 0, 2, 3), (lambda x: np.abs(x - 0.3), 0, 1, 3)])
def test_error_agrees_with_a_linear_program(f, a, b, n):
    lower = linear_program_error(f, a, b, n)
    r = minimax(f, a, b, n)
    assert lower <= r.error * (1 + 1e-9)
    assert r.error == pytest.approx(lower, rel=1e-4)  # the grid LP only sees 1501 points


def test_parity_case_abs_degree_4_equals_degree_5():
    # |x| is even, so its best degree-4 and degree-5 approximations coincide (n + 3 equioscillation points)
    r4, r5 = minimax(np.abs, -1, 1, 4), minimax(np.abs, -1, 1, 5)
    assert r4.error == pytest.approx(r5.error, rel=1e-11)
    x = np.linspace(-1, 1, 101)
    assert np.allclose(r4.poly(x), r5.poly(x), atol=1e-10)


def test_degree_60_on_a_smooth_function():
    f = lambda x: 1 / (1 + 25 * x ** 2)  # noqa: E731
    r = minimax(f, -1, 1, 60)
    assert_equioscillates(r, f, -1, 1, 60, rtol=1e-7)
    # Bernstein ellipse rate: E_n ~ rho^-n with rho = (1 + sqrt(26))/5 for the pole at +-i/5
    rho = (1 + math.sqrt(26)) / 5
    assert 0.1 < r.error * rho ** 60 < 10


def test_degree_60_on_abs():
    r = minimax(np.abs, -1, 1, 60)
    assert_equioscillates(r, np.abs, -1, 1, 60, rtol=1e-7)
    assert r.error * 60 == pytest.approx(0.2801694990, rel=0.01)  # Bernstein's constant, limit of n E_n(|x|)


def test_accuracy_limited_function_still_returns():
    r = minimax(np.exp, -1, 1, 30)  # the best error (~1e-44) is far below round-off
    assert r.error < 1e-14


# ------------------------------------------------------------------------------------ symmetry and shifting
@pytest.mark.parametrize("f, a, b, n", [(np.exp, -1, 2, 4), (np.abs, -1, 1, 3), (np.sqrt, 0, 1, 2)])
def test_shift_invariance(f, a, b, n):
    c = 7.25
    r = minimax(f, a, b, n)
    s = minimax(lambda x: f(x - c), a + c, b + c, n)
    assert s.error == pytest.approx(r.error, rel=1e-9)
    x = np.linspace(a, b, 51)
    assert np.allclose(s.poly(x + c), r.poly(x), atol=1e-9)
    assert np.allclose(s.points, r.points + c, atol=1e-6)


def test_reflection_and_parity():
    r = minimax(np.exp, 0.5, 2, 3)
    s = minimax(lambda x: np.exp(-x), -2, -0.5, 3)
    x = np.linspace(-2, -0.5, 31)
    assert np.allclose(s.poly(x), r.poly(-x), atol=1e-10)
    even = minimax(np.cos, -3, 3, 3)  # even f: odd coefficients vanish
    assert np.allclose(power_coefficients(even.poly, 3)[1::2], 0, atol=1e-10)


def test_scaling():
    r = minimax(np.exp, 0, 1, 2)
    s = minimax(lambda x: -250 * np.exp(x), 0, 1, 2)
    assert s.error == pytest.approx(250 * r.error, rel=1e-9)


# ---------------------------------------------------------------------------------------------- least squares
def test_least_squares_sinh_against_sympy_normal_equations():
    x = sp.Symbol("x")
    gram = sp.Matrix(3, 3, lambda i, j: sp.integrate(x ** (i + j), (x, -2, 2)))
    rhs = sp.Matrix(3, 1, lambda i, _: sp.integrate(x ** i * sp.sinh(x), (x, -2, 2)))
    exact = [float(c) for c in gram.LUsolve(rhs)]
    r = least_squares(np.sinh, -2, 2, 2)
    assert np.allclose(power_coefficients(r.poly, 2), exact, atol=1e-13)
    slope = sp.Rational(3, 16) * (sp.exp(2) + 3 * sp.exp(-2))  # <sinh, x> / <x, x>
    assert exact[1] == pytest.approx(float(slope), rel=1e-15)
    l2 = sp.sqrt(sp.integrate((sp.sinh(x) - slope * x) ** 2, (x, -2, 2)))
    assert r.error == pytest.approx(float(l2), rel=1e-12)
    assert r.error == pytest.approx(0.5018942386, abs=1e-10)  # REFERENCE.md


def test_least_squares_abs_closed_form():
    # <|x|, x^i> on [-1, 1] = 2/(i + 2) for even i, 0 for odd i; Hilbert-like Gram matrix 2/(i+j+1) for even i+j
    n = 6
    gram = np.array([[2 / (i + j + 1) if (i + j) % 2 == 0 else 0 for j in range(n + 1)] for i in range(n + 1)])
    rhs = np.array([2 / (i + 2) if i % 2 == 0 else 0 for i in range(n + 1)])
    r = least_squares(np.abs, -1, 1, n)
    assert np.allclose(power_coefficients(r.poly, n), np.linalg.solve(gram, rhs), atol=1e-10)


def test_least_squares_residual_is_orthogonal_to_polynomials():
    a, b, n = 0.0, 3.0, 5
    r = least_squares(np.exp, a, b, n)
    for k in range(n + 1):
        inner, _ = integrate.quad(lambda t: (np.exp(t) - r.poly(t)) * t ** k, a, b, epsabs=1e-13)
        assert abs(inner) < 1e-10
    assert r.poly.domain.tolist() == [a, b]


# -------------------------------------------------------------------------------------------------- norms
def test_sup_norm_values():
    assert sup_norm(np.sin, 0, 10) == pytest.approx(1, abs=1e-13)
    assert sup_norm(lambda x: x * (1 - x), 0, 1) == pytest.approx(0.25, abs=1e-14)
    assert sup_norm(lambda x: x - 1 / 3, 0, 1) == pytest.approx(2 / 3, abs=1e-15)  # at an endpoint
    assert sup_norm(lambda x: 1 - np.abs(x - 0.3141592), 0, 1) == pytest.approx(1, abs=1e-13)  # a kink
    peak = lambda x: np.exp(-((x - 0.123456) / 1e-3) ** 2)  # noqa: E731  narrower than most sample gaps
    assert sup_norm(peak, -5, 5) == pytest.approx(1, abs=1e-12)


def test_sup_norm_beats_sampling():
    g = lambda x: np.abs(x - 0.1234567)  # noqa: E731  kink minimum of -g is a maximum of |1 - g|
    h = lambda x: 1 - g(x)  # noqa: E731
    sampled = np.max(np.abs(h(np.linspace(0, 1, 1001))))
    assert sampled < 1 - 1e-5
    assert sup_norm(h, 0, 1) == pytest.approx(1, abs=1e-13)


def test_l2_norm_values():
    assert l2_norm(np.sin, 0, np.pi) == pytest.approx(math.sqrt(math.pi / 2), rel=1e-13)
    assert l2_norm(np.abs, -1, 1) == pytest.approx(math.sqrt(2 / 3), rel=1e-13)
    assert l2_norm(lambda x: 2.0, 0, 4) == pytest.approx(4, rel=1e-14)  # scalar results are broadcast
    assert l2_norm(lambda x: 0 * x, 0, 1) == 0


# ----------------------------------------------------------------------------------------------- bad input
FUNCS = {
    "minimax": lambda f, a, b: minimax(f, a, b, 2),
    "least_squares": lambda f, a, b: least_squares(f, a, b, 2),
    "sup_norm": lambda f, a, b: sup_norm(f, a, b),
    "l2_norm": lambda f, a, b: l2_norm(f, a, b),
}


@pytest.mark.parametrize("call", FUNCS.values(), ids=FUNCS.keys())
@pytest.mark.parametrize("a, b, match", [(1, 1, "a, b"), (2, -2, "a, b"), (np.nan, 1, "a:"), (0, np.inf, "b:"),
                                         (-np.inf, 0, "a:"), ("0", 1, "a:"), (0, None, "b:"), (True, 2, "a:")])
def test_bad_interval(call, a, b, match):
    with pytest.raises(ValueError, match=match):
        call(np.exp, a, b)


@pytest.mark.parametrize("call", FUNCS.values(), ids=FUNCS.keys())
@pytest.mark.parametrize("f, match", [
    (lambda x: np.where(x < 0.25, -np.inf, x), "non-finite"),
    (lambda x: np.where(x > 0.5, np.nan, x), "non-finite"),
    (lambda x: x[:-1], "shape"),
    (lambda x: np.stack([x, x]), "shape"),
    (lambda x: x + 1j, "real"),
    (lambda x: math.sin(x), "vectorised"),
    (lambda x: 1.0 if x > 0.5 else 0.0, "vectorised"),
    ("sin", "callable"),
])
def test_bad_function(call, f, match):
    with pytest.raises(ValueError, match=match):
        call(f, 0, 1)


@pytest.mark.parametrize("fn", [minimax, least_squares])
@pytest.mark.parametrize("degree", [-1, 2.5, 2.0, "2", True, None])
def test_bad_degree(fn, degree):
    with pytest.raises(ValueError, match="degree"):
        fn(np.exp, 0, 1, degree)


def test_numpy_integer_degree_and_bounds_are_accepted():
    r = minimax(np.exp, np.int64(0), np.float32(1), np.int64(1))
    assert_equioscillates(r, np.exp, 0, 1, 1)


def test_bad_options():
    with pytest.raises(ValueError, match="max_iterations"):
        minimax(np.exp, 0, 1, 2, max_iterations=0)
    with pytest.raises(ValueError, match="samples"):
        sup_norm(np.exp, 0, 1, samples=2)


def test_non_convergence_is_reported():
    with pytest.raises(RuntimeError, match="no convergence"):
        minimax(lambda x: 1 / (1 + 25 * x ** 2), -1, 1, 30, max_iterations=2)


def test_results_are_frozen():
    r = minimax(np.exp, 0, 1, 1)
    with pytest.raises(AttributeError):
        r.error = 0.0
    with pytest.raises(AttributeError):
        least_squares(np.exp, 0, 1, 1).poly = None


# ------------------------------------------------------------------ helpers.approx_plots (notebook 01's figures)
def test_polynomial_text_is_stable_under_round_off():
    assert polynomial_text(Polynomial([1e-17, 1.60023345, -2e-17])) == "1.6002 x"
    assert polynomial_text(Polynomial([-1e-17, 1.60023345, 2e-17])) == "1.6002 x"
    assert polynomial_text(Chebyshev([0.5, -1, 0.25])) == "0.2500 - 1.0000 x + 0.5000 x^2"  # 0.5 - x + 0.25 (2x^2 - 1)
    assert polynomial_text(Polynomial([-2.0]), digits=1) == "-2.0"
    assert polynomial_text(Polynomial([0.0])) == "0"


def test_series_power_coefficients_pad_and_check_degree():
    p = Chebyshev([1, 0, 1], domain=[0, 2])  # T2(x - 1) = 2(x - 1)^2 - 1
    assert np.allclose(series_power_coefficients(p, 3), [2, -4, 2, 0])
    with pytest.raises(ValueError, match="degree"):
        series_power_coefficients(p, 1)


def test_plot_functions_draw_and_check_input():
    import matplotlib.pyplot as plt

    fig, ax = plot_functions({"f": np.sin, "g": np.cos}, 0, 1, title="t", ylabel="v")
    assert [line.get_label() for line in ax.get_lines()[:2]] == ["f", "g"]
    fig2, ax2 = plot_errors({"e": np.sin}, 0, 3, title="t", points={"e": np.array([np.pi / 2])}, levels={"e": 1})
    assert any(line.get_label().startswith("alternation points") for line in ax2.get_lines())
    fig3, ax3 = plot_error_vs_degree([0, 1, 2], {"E": [1, 0.1, 0.01]}, title="t")
    assert ax3.get_yscale() == "log"
    fig4, ax4 = plot_grid_convergence([0.1, 0.01], {"d": [1e-2, 1e-3]}, title="t", ylabel="d")
    assert ax4.get_xscale() == "log"
    with pytest.raises(ValueError, match="curves"):
        plot_functions({}, 0, 1, title="t", ylabel="v")
    with pytest.raises(ValueError, match="a, b"):
        plot_errors({"e": np.sin}, 1, 0, title="t")
    with pytest.raises(ValueError, match="errors"):
        plot_error_vs_degree([0, 1], {"E": [1.0]}, title="t")
    for f in (fig, fig2, fig3, fig4):
        plt.close(f)
