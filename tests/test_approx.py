"""helpers.approx against closed forms, Chebyshev's equioscillation certificate, a linear program, and sympy."""

import math

import numpy as np
import pytest
import sympy as sp
from numpy.polynomial import Chebyshev, Legendre, Polynomial
from builders import dense_l2
from rejections import each_rejection, rejects
from scipy import integrate, optimize

from helpers.approx import discrete_least_squares, least_squares, minimax, polynomial_text
from helpers.approx import power_coefficients as helpers_power_coefficients


def power_coefficients(poly, degree):
    coef = poly.convert(kind=Polynomial).coef
    return np.r_[coef, np.zeros(degree + 1 - len(coef))]


def dense_max_error(f, poly, a, b, m=200_001):
    x = np.linspace(a, b, m)
    return float(np.max(np.abs(f(x) - poly(x))))


def assert_equioscillates(result, f, a, b, degree, rtol=1e-9):
    """Chebyshev's theorem: n + 2 or more alternating points with |e| = max |e| certify the best approximation."""
    pts = result.points
    assert len(pts) >= degree + 2
    assert np.all(np.diff(pts) > 0) and pts[0] >= a and pts[-1] <= b
    e = f(pts) - result.poly(pts)
    noise = 20 * np.finfo(float).eps * np.max(np.abs(f(np.linspace(a, b, 1001))))  # round-off in f - p
    assert np.allclose(np.abs(e), result.error, rtol=rtol, atol=noise)
    assert np.all(e != 0) and np.all(np.sign(e[1:]) == -np.sign(e[:-1]))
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


@pytest.mark.parametrize("n", range(12))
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
    assert np.allclose(r.points, [-1, -1 / 2, 0, 1 / 2, 1], atol=1e-7)  # every point at the level: n + 3, symmetric


def test_sinh_quadratic_is_b_x_with_the_reference_equation():
    # independent: (2 + x2) cosh x2 = sinh 2 + sinh x2 solved by bracketing, b = cosh x2
    x2 = optimize.brentq(lambda t: (2 + t) * np.cosh(t) - np.sinh(2) - np.sinh(t), 0.5, 1.5, xtol=1e-15)
    b = np.cosh(x2)
    r = minimax(np.sinh, -2, 2, 2)
    assert np.allclose(power_coefficients(r.poly, 2), [0, b, 0], atol=1e-12)
    assert r.error == pytest.approx(np.sinh(2) - 2 * b, rel=1e-12)
    assert np.allclose(r.points, [-2, -x2, x2, 2], atol=1e-7)
    assert r.error == pytest.approx(0.4263935032220100, abs=1e-13)  # REFERENCE.md
    line = minimax(np.sinh, -2, 2, 1)  # the same b x is the best line, at all four points, one more than n + 2
    assert np.allclose(line.points, [-2, -x2, x2, 2], atol=1e-7)


def test_degree_zero_is_the_midrange():
    r = minimax(np.exp, 0, 1, 0)
    assert power_coefficients(r.poly, 0)[0] == pytest.approx((1 + math.e) / 2, rel=1e-14)
    assert r.error == pytest.approx((math.e - 1) / 2, rel=1e-14)
    assert np.allclose(r.points, [0, 1])


def test_polynomial_of_the_degree_is_reproduced():
    f = lambda x: 3 - 2 * x + 0.5 * x ** 3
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
    f = lambda x: np.cos(10 * x) + x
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
    f = lambda x: 1 / (1 + 25 * x ** 2)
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
        inner, _ = integrate.quad(lambda t, k=k: (np.exp(t) - r.poly(t)) * t ** k, a, b, epsabs=1e-13)
        assert abs(inner) < 1e-10
    assert r.poly.domain.tolist() == [a, b]


# ----------------------------------------------------------------------------------------------- bad input
#: The refusals that stop a wrong answer or a run that cannot finish (the checks themselves are tested in
#: test_checks, the evaluation of f in test_norms).
REJECTED = {
    # fewer powers than the polynomial has would drop its leading terms (numpy: "negative dimensions")
    "power coefficients cut short": (lambda: helpers_power_coefficients(Legendre([1, 2, 3]), 1), ValueError,
                                     "degree: need an integer >= 2, got 1"),
    "minimax degree 1e6": (lambda: minimax(np.sinh, -2, 2, 10**6), ValueError,
                           "degree: need an integer <= 1000, got 1000000"),
    "weights negative": (lambda: discrete_least_squares(np.exp, 0, 1, 2, 11, weights=np.r_[-1.0, np.ones(10)]),
                         ValueError, "weights: need 'equal', 'trapezoid' or 11 weights >= 0"),
    # issue 21: an end beyond the float range was an OverflowError; a width that overflows blamed f
    "an end beyond floats": (lambda: minimax(np.sin, 0, 10**400, 2), ValueError, "a, b: need finite numbers"),
    "a width beyond floats": (lambda: minimax(np.sin, -1e308, 1.7e308, 2), ValueError,
                              "a, b: the width b - a of [-1e+308, 1.7e+308] overflows"),
    # issue 21: 10**9 samples was killed for memory
    "samples beyond memory": (lambda: discrete_least_squares(np.sinh, -2, 2, 2, 10**9), ValueError,
                              "samples: need an integer <= 10000000"),
}


@each_rejection(REJECTED)
def test_rejects_bad_input(call, error, start):
    rejects(call, error, start)


def test_unresolvable_oscillation_is_refused_without_contradiction():
    # issue 21: took 130 s and said "grid of 262145 points ... pass a larger samples= up to 131073"
    with pytest.raises(RuntimeError, match="oscillates too fast") as info:
        minimax(lambda x: np.sin(1e5 * x) + x ** 5, -1, 1, 3)
    assert "samples" not in str(info.value)


def test_a_narrow_peak_is_approximated_and_certified():
    # issue 21: "found only 3 alternating extrema" at degree 4 for a smooth function resolved by the grid
    f = lambda x: np.exp(-1e6 * x ** 2)
    r = minimax(f, -1, 1, 4)
    assert_equioscillates(r, f, -1, 1, 4)
    assert r.error >= linear_program_error(f, -1, 1, 4, m=4001) - 1e-9  # the LP grid holds the peak's top (x = 0)


def test_numpy_integer_degree_and_bounds_are_accepted():
    r = minimax(np.exp, np.int64(0), np.float32(1), np.int64(1))
    assert_equioscillates(r, np.exp, 0, 1, 1)


def test_non_convergence_is_reported():
    with pytest.raises(RuntimeError, match="no convergence"):
        minimax(lambda x: 1 / (1 + 25 * x ** 2), -1, 1, 30, max_iterations=2)


def test_results_are_frozen():
    r = minimax(np.exp, 0, 1, 1)
    with pytest.raises(AttributeError):
        r.error = 0.0
    with pytest.raises(AttributeError):
        least_squares(np.exp, 0, 1, 1).poly = None


# ------------------------------------------------------------------- review fixes: resolution and certificate
@pytest.mark.parametrize("w", [2000, 20000])
def test_fast_oscillation_is_resolved_by_refining_the_grid(w):
    # 3183 (w = 2000) or 31831 periods on [0, 10]: the default grid of 1025 points misses most crests
    f = lambda x: np.sin(w * x) + x ** 3
    r = minimax(f, 0, 10, 2)
    x = np.linspace(0, 10, 10_000_001)  # 1e-6 apart: a crest is undershot by at most w^2 (5e-7)^2 / 2 < 1.3e-4
    dense = float(np.max(np.abs(f(x) - r.poly(x))))
    assert dense <= r.error * (1 + 1e-12)  # the reported error is not below the true maximum
    assert r.error - dense < 1.3e-4
    assert len(r.points) == 4 and np.all(np.abs(np.abs(f(r.points) - r.poly(r.points)) - r.error) < 1e-9 * r.error)
    assert r.error >= linear_program_error(f, 0, 10, 2, m=1501) - 1e-9  # a grid LP bounds the best error below


def test_points_are_empty_at_round_off_level():
    r = minimax(np.exp, 0, 1, 20)  # best error ~1e-30, far below round-off: e's signs are noise
    assert r.error < 1e-14
    assert r.points.shape == (0,)


@pytest.mark.parametrize("n", [1, 2, 3])
def test_points_are_empty_at_a_jump_never_duplicated(n):
    step = lambda x: np.where(x < 0.5, 0.0, 1.0)
    r = minimax(step, 0, 1, n)
    assert r.error == pytest.approx(0.5, abs=1e-9)  # no polynomial comes closer than half the jump
    assert r.points.shape == (0,)


def mp_least_squares_error(f_mp, a, b, n):
    """||f - p||_2 of the L2 projection onto degree n, at 30 digits by mpmath (coefficients and the integral)."""
    import mpmath as mp

    with mp.workdps(30):
        half, mid = mp.mpf(b - a) / 2, mp.mpf(a + b) / 2
        leg = lambda k, t: mp.legendre(k, t)
        coef = [(2 * k + 1) / mp.mpf(2) * mp.quad(lambda t, k=k: f_mp(mid + half * t) * leg(k, t), [-1, 1])
                for k in range(n + 1)]
        err2 = half * mp.quad(lambda t: (f_mp(mid + half * t) - sum(c * leg(k, t) for k, c in enumerate(coef))) ** 2,
                              [-1, 0, 1])
        return float(mp.sqrt(err2))


@pytest.mark.parametrize("n", [2, 4, 6])
def test_least_squares_error_matches_mpmath(n):
    import mpmath as mp

    r = least_squares(np.exp, 0, 1, n)
    assert r.error == pytest.approx(mp_least_squares_error(mp.exp, 0, 1, n), rel=1e-9)


@pytest.mark.parametrize("f, a, b, degrees", [
    (np.exp, 0, 1, [0, 5, 6, 7, 10, 14, 20]), (np.exp, -1, 1, [6, 11, 15]), (np.cos, -1, 1, [6, 11, 15]),
    (np.sinh, -2, 2, [7, 12, 16]),
])
def test_least_squares_at_high_degree_has_orthogonal_residual(f, a, b, degrees):
    # used to raise RuntimeError from l2_norm once the error reached round-off (exp on [0, 1] from degree 6)
    ref = Chebyshev.interpolate(f, 80, domain=[a, b])  # f to round-off, by interpolation: no Gauss rule involved
    for n in degrees:
        r = least_squares(f, a, b, n)
        # <ref - p, P_k> = c_k (b - a)/(2k + 1) exactly, c_k the Legendre coefficients of ref - p (orthogonality)
        residual = (ref - r.poly.convert(kind=Chebyshev, domain=[a, b])).convert(kind=Legendre, domain=[a, b])
        inner = residual.coef[:n + 1] * (b - a) / (2 * np.arange(n + 1) + 1)
        assert np.max(np.abs(inner)) < 1e-13 * (b - a), (n, inner)
        assert 0 <= r.error < 1e-12 + 10 * dense_l2(f, r.poly, a, b)
        assert r.error >= 0.9 * dense_l2(f, r.poly, a, b) - 1e-14  # agrees with a dense trapezoid sum


# ------------------------------------------------------------------------------------- discrete least squares
def test_discrete_least_squares_equal_weights_is_numpy_fit():
    x = np.linspace(-2, 2, 41)
    p = discrete_least_squares(np.sinh, -2, 2, 2, 41)
    theirs = np.polynomial.Legendre.fit(x, np.sinh(x), 2, domain=[-2, 2])
    assert np.allclose(p.coef, theirs.coef, atol=1e-13) and p.domain.tolist() == [-2, 2]
    assert power_coefficients(p, 2)[1] == pytest.approx(1.487633, abs=1e-6)  # notebook 01, step 0.1


def test_discrete_least_squares_weights_are_applied():
    x = np.linspace(0, 3, 31)
    w = np.r_[0.5, np.ones(29), 0.5]
    p = discrete_least_squares(np.exp, 0, 3, 4, 31, weights="trapezoid")
    theirs = np.polyfit(x, np.exp(x), 4, w=np.sqrt(w))[::-1]  # polyfit's w multiplies the residuals
    assert np.allclose(power_coefficients(p, 4), theirs, rtol=1e-10)
    custom = discrete_least_squares(np.exp, 0, 3, 4, 31, weights=w)
    assert np.allclose(custom.coef, p.coef, atol=1e-14)


def test_discrete_least_squares_converges_to_the_projection():
    exact = least_squares(np.sinh, -2, 2, 2).poly.coef
    dev = {}
    for kind in ("equal", "trapezoid"):
        dev[kind] = [np.max(np.abs(discrete_least_squares(np.sinh, -2, 2, 2, m, weights=kind).coef - exact))
                     for m in (41, 401, 4001)]
    assert np.allclose(np.log10(np.array(dev["equal"][:-1]) / dev["equal"][1:]), 1, atol=0.05)  # order 1 in the step
    assert np.allclose(np.log10(np.array(dev["trapezoid"][:-1]) / dev["trapezoid"][1:]), 2, atol=0.05)  # order 2


def test_discrete_least_squares_interpolates_with_degree_plus_one_samples():
    p, x = discrete_least_squares(np.exp, 0, 1, 3, 4), np.linspace(0, 1, 4)
    assert np.allclose(p(x), np.exp(x), atol=1e-14)


# ----------------------------------------------------- issue 14: many more extrema than n + 2, jumps, limits
@pytest.mark.parametrize("k, n", [(100, 24), (100, 30), (100, 45), (100, 60), (50, 19), (50, 23), (50, 28)])
def test_a_function_that_already_equioscillates_is_approximated_by_zero(k, n):
    # sin(kx) has 2 floor(k/pi + 1/2) extrema of modulus 1 and alternating sign on [-1, 1] (64 for k = 100, 32
    # for k = 50): for n + 2 <= that count, p = 0 is the best approximation (Chebyshev) with error 1.
    f = lambda x: np.sin(k * x)
    r = minimax(f, -1, 1, n)
    assert r.error == pytest.approx(1, abs=1e-12)
    assert np.max(np.abs(r.poly.coef)) < 1e-9
    assert_equioscillates(r, f, -1, 1, n)


@pytest.mark.parametrize("n", [45, 46])
def test_sin_50x_beyond_its_extrema_count_converges_and_is_certified(n):
    f = lambda x: np.sin(50 * x)
    r = minimax(f, -1, 1, n)
    assert r.error < 1 and r.error >= linear_program_error(f, -1, 1, n, m=4001) - 1e-9
    assert_equioscillates(r, f, -1, 1, n)


def test_a_discontinuous_function_converges_to_half_its_jump():
    r = minimax(lambda x: np.floor(4 * x), -1, 1, 10)
    assert r.error == pytest.approx(0.5, abs=1e-9)  # no continuous p comes closer than half a jump of 1
    assert r.points.shape == (0,)  # the extremes are one-sided limits at the jumps: no point attains them


# ------------------------------------------------------------------------------- issue 21: narrow features, weights
def test_least_squares_sees_a_narrow_peak():
    # issue 21: returned error 4.96e-80 (true 0.0354): the Gauss rules stepped over the peak
    f = lambda x: np.exp(-1e6 * (x - 0.123) ** 2)
    r = least_squares(f, -1, 1, 4)
    pts = [-1, 0.123 - 0.01, 0.123, 0.123 + 0.01, 1]
    for k in range(5):  # the moments against quad told where the peak is
        exact = (2 * k + 1) / 2 * integrate.quad(lambda t, k=k: f(t) * Legendre.basis(k)(t), -1, 1, points=pts[1:-1],
                                                 epsabs=1e-15)[0]
        assert r.poly.coef[k] == pytest.approx(exact, abs=1e-12)
    true = np.sqrt(integrate.quad(lambda t: (f(t) - r.poly(t)) ** 2, -1, 1, points=pts[1:-1], epsabs=1e-15)[0])
    assert r.error == pytest.approx(true, rel=1e-8) and r.error == pytest.approx(0.0354, abs=1e-4)


def test_discrete_least_squares_keeps_tiny_weights():
    # issue 21: weights [1, 1, 1e-30, 1e-30, 1e-30] gave 0.034 + 0.589x - 0.621x^2 (lstsq dropped the light
    # rows). Independent: to within 1e-30, p interpolates the two unit-weight samples, p = L + c (x + 2)(x + 1),
    # and c fits the other three samples by least squares.
    x = np.linspace(-2, 2, 5)
    line = np.polynomial.Polynomial.fit(x[:2], np.sinh(x[:2]), 1).convert()
    shape = np.polynomial.Polynomial([2, 3, 1])  # (x + 2)(x + 1)
    c = np.linalg.lstsq(shape(x[2:])[:, None], np.sinh(x[2:]) - line(x[2:]), rcond=None)[0][0]
    expected = power_coefficients(line + c * shape, 2)
    p = discrete_least_squares(np.sinh, -2, 2, 2, 5, weights=[1, 1, 1e-30, 1e-30, 1e-30])
    assert np.allclose(power_coefficients(p, 2), expected, atol=1e-12)
    assert np.allclose(expected, [0.749, 1.661, -0.264], atol=1e-3)  # the figures


# ------------------------------------------------------------------------------------------ polynomials as text
def test_polynomial_text_is_stable_under_round_off():
    assert polynomial_text(Polynomial([1e-17, 1.60023345, -2e-17])) == "1.6002 x"
    assert polynomial_text(Polynomial([-1e-17, 1.60023345, 2e-17])) == "1.6002 x"
    assert polynomial_text(Chebyshev([0.5, -1, 0.25])) == "0.2500 - 1.0000 x + 0.5000 x^2"  # 0.5 - x + 0.25 (2x^2 - 1)
    assert polynomial_text(Chebyshev([0.5, -1, 0.25]), latex=True) == r"0.2500 - 1.0000\,x + 0.5000\,x^{2}"
    assert polynomial_text(Polynomial([-2.0]), digits=1) == "-2.0"
    assert polynomial_text(Polynomial([0.0])) == "0"
    assert polynomial_text(Polynomial([0, 0, 3]), var="t") == "3.0000 t^2"


def test_power_coefficients_are_padded():
    p = Chebyshev([1, 0, 1], domain=[0, 2])  # T2(x - 1) = 2(x - 1)^2 - 1
    assert np.allclose(helpers_power_coefficients(p, 3), [2, -4, 2, 0])
    assert np.allclose(helpers_power_coefficients(Legendre([0, 1, 0]), 2), [0, 1, 0])  # convert drops the zero x^2


def test_l2_inner_product_exact_and_by_quadrature():
    from helpers.approx import l2_inner_product

    x = sp.Symbol("x", real=True)
    exact = l2_inner_product(sp.sinh(x), x, x, -2, 2)
    assert sp.simplify(exact - (sp.exp(2) + 3 * sp.exp(-2))) == 0  # REFERENCE.md: <sinh, x> = e^2 + 3 e^-2
    numeric = l2_inner_product(sp.sin(sp.sin(x)), x, x, 0, 1)  # sympy cannot integrate this
    assert isinstance(numeric, sp.Float)
    assert float(numeric) == pytest.approx(integrate.quad(lambda t: np.sin(np.sin(t)) * t, 0, 1)[0], rel=1e-12)
