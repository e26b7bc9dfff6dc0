"""Tests of helpers.self_checks: right answers (from closed forms, sympy, synthetic planes) pass; the usual wrong
answers fail with the message that says why, and no failing message gives the right answer away."""

from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import sympy
from numpy.polynomial import Polynomial
from scipy.optimize import brentq

from helpers import self_checks as sc

# Problem 1, independently: the minimax slope b = cosh x2 with (2 + x2) cosh x2 = sinh 2 + sinh x2, the Legendre
# (continuous least-squares) slope <sinh, x>/<x, x> = 3 (e^2 + 3 e^-2)/16.
X2 = brentq(lambda t: (2 + t) * np.cosh(t) - np.sinh(2) - np.sinh(t), 0.5, 1.5)
MINIMAX_SLOPE = np.cosh(X2)
MINIMAX_ERROR = np.sinh(2) - 2 * MINIMAX_SLOPE
LEGENDRE_SLOPE = 3 * (np.e**2 + 3 * np.exp(-2)) / 16
ANSWER_DIGITS = ("1.600", "0.4264", "0.426", "1.4616", "1.461", "0.5953", "0.5019")


def line(slope):
    return Polynomial([0.0, slope])


def assert_no_answer(verdict):
    assert not verdict.passed
    for digits in ANSWER_DIGITS:
        assert digits not in verdict.message and digits not in str(verdict) and digits not in verdict._repr_markdown_()


def test_closed_forms_are_those_of_the_reference():
    assert MINIMAX_SLOPE == pytest.approx(1.6002334523125044, rel=1e-14)
    assert LEGENDRE_SLOPE == pytest.approx(1.4615741154, rel=1e-10)


def test_verdict_prints_a_mark_and_the_message():
    right, wrong = sc.Verdict(True, "fine"), sc.Verdict(False, "not fine")
    assert str(right) == "✓ fine" and repr(wrong) == "✗ not fine"
    assert wrong._repr_markdown_() == "❌ not fine"
    assert sc.Verdict(False, "<T_6, T_7> = |e|*2")._repr_markdown_() == r"❌ \<T\_6, T\_7\> = \|e\|\*2"


# ------------------------------------------------------------------------------------------------ 1(a)
def test_taylor_terms_of_sinh_pass_and_a_wrong_term_is_named():
    x = sympy.Symbol("x")
    right = [sympy.Integer(1) / sympy.factorial(k) if k % 2 else 0 for k in range(8)]
    assert sc.taylor_terms(sympy.sinh(x), x, 0, right).passed
    assert sc.taylor_terms(sympy.sinh(x), x, 0, sympy.series(sympy.sinh(x), x, 0, 8).removeO()).passed
    wrong = sc.taylor_terms(sympy.sinh(x), x, 0, [0, 1, 0, sympy.Rational(1, 3)])
    assert not wrong.passed and wrong.message == "term x^3: yours 1/3, which is not f'''(0)/3!"


def test_taylor_terms_name_the_term_and_show_the_students_float():
    x = sympy.Symbol("x")
    wrong = sc.taylor_terms(sympy.sinh(x), x, 0, [0.0, 0.5])
    assert wrong.message == "term x: yours 0.5, which is not f'(0)/1!"
    assert sc.taylor_terms(sympy.sinh(x), x, 0, [0.0, 1.0, 0.0, 1 / 6]).passed  # floats to 1e-12
    assert not sc.taylor_terms(sympy.sinh(x), x, 0, [0.0, 1.0, 0.0, 0.1667]).passed


def test_taylor_terms_about_another_centre():
    x = sympy.Symbol("x")
    assert sc.taylor_terms(sympy.exp(x), x, 1, [sympy.E, np.e, sympy.E / 2]).passed
    wrong = sc.taylor_terms(sympy.exp(x), x, 1, [sympy.E, sympy.E, sympy.E])
    assert "term (x - 1)^2" in wrong.message and "f''(1)/2!" in wrong.message



def test_taylor_terms_never_match_what_is_not_a_number():
    # differentiating sin(x)/x at 0 gives nan (0/0), though its series is 1 - x^2/6 + ...; sqrt(x) at 0 gives zoo
    x = sympy.Symbol("x", real=True)
    naive = [sympy.diff(sympy.sin(x) / x, x, k).subs(x, 0) / sympy.factorial(k) for k in range(4)]
    assert naive[0] is sympy.nan and not sc.taylor_terms(sympy.sin(x) / x, x, 0, naive).passed
    assert sc.taylor_terms(sympy.sin(x) / x, x, 0, [1, 0, sympy.Rational(-1, 6)]).passed  # the limits
    assert not sc.taylor_terms(sympy.sqrt(x), x, 0, [0, sympy.zoo]).passed


def test_taylor_terms_where_f_has_no_series():
    # |x| has a kink at 0: differentiating gives 0, 0, 2 DiracDelta(0), ..., which is no series at all
    x = sympy.Symbol("x", real=True)
    naive = [sympy.diff(sympy.Abs(x), x, k).subs(x, 0) / sympy.factorial(k) for k in range(4)]
    wrong = sc.taylor_terms(sympy.Abs(x), x, 0, naive)
    assert not wrong.passed and wrong.message.startswith("f has no Taylor series about 0: it is not analytic")
    right = sc.taylor_terms(sympy.Abs(x), x, 0, [])
    assert right.passed and "not analytic" in right.message and "differentiating misleads" in right.message
    assert not sc.taylor_terms(sympy.Abs(x), x, 1, []).passed  # analytic at 1: terms are expected

# ------------------------------------------------------------------------------------------------ 1(c)
def test_minimax_slope_equioscillates():
    verdict = sc.minimax(np.sinh, line(MINIMAX_SLOPE), -2, 2, 2)
    assert verdict.passed and "4 points" in verdict.message and "modulus 0.4264 " in verdict.message  # the table's


def test_minimax_of_a_polynomial_by_itself():
    cubic = Polynomial([1, -2, 0, 3])
    assert sc.minimax(cubic, cubic, -1, 1, 3).passed


def test_minimax_closed_form_sqrt():
    # sqrt(x) on [0, 1], degree 1: p = x + 1/8 (error 1/8 at 0, 1/4 and 1)
    assert sc.minimax(np.sqrt, Polynomial([1 / 8, 1]), 0, 1, 1).passed
    assert not sc.minimax(np.sqrt, Polynomial([1 / 10, 1]), 0, 1, 1).passed


def test_minimax_closed_forms_exp_and_abs():
    # exp on [0, 1], degree 1: slope m = e - 1, interior point xi = ln m, intercept (1 + m - m xi)/2
    m = np.e - 1
    assert sc.minimax(np.exp, Polynomial([(1 + m - m * np.log(m)) / 2, m]), 0, 1, 1).passed
    near_best = np.polynomial.Chebyshev.interpolate(np.exp, 1, domain=[0, 1])  # close, but not the best
    assert "not equioscillating" in sc.minimax(np.exp, near_best, 0, 1, 1).message
    # |x| on [-1, 1], degree 2: x^2 + 1/8, alternating at 5 = n + 3 points (the kink at 0 among them)
    best = sc.minimax(np.abs, Polynomial([1 / 8, 0, 1]), -1, 1, 2)
    assert best.passed and "at 5 points" in best.message


def test_least_squares_slope_as_minimax_fails_and_says_where():
    verdict = sc.minimax(np.sinh, line(LEGENDRE_SLOPE), -2, 2, 2)
    assert verdict.message.startswith("your error peaks at x = -2 and x = 2 with 0.70 but alternates at 4 points "
                                      "only up to 0.29")
    assert "not equioscillating; lower the error at the ends" in verdict.message
    assert_no_answer(verdict)


def test_taylor_truncation_as_minimax_fails():
    cubic = Polynomial([0, 1, 0, 1 / 6])
    verdict = sc.minimax(np.sinh, cubic, -2, 2, 3)
    assert "alternates in sign at only 2 of its extrema (at least 5 needed)" in verdict.message
    assert_no_answer(verdict)
    assert sc.minimax(np.sinh, cubic, -2, 2, 2).message == "your p has degree 3, more than 2"


def test_minimax_tolerance_decides_a_rounded_slope():
    assert sc.minimax(np.sinh, line(1.6002), -2, 2, 2).passed
    steep = sc.minimax(np.sinh, line(1.61), -2, 2, 2)  # too steep: the error peaks inside, not at the ends
    assert steep.message.endswith("lower the error near x = -1.1 and x = 1.1")
    assert sc.minimax(np.sinh, line(1.61), -2, 2, 2, tolerance=0.1).passed


# ------------------------------------------------------------------------------------------------ 1(d)
def test_legendre_slope_is_the_continuous_least_squares():
    assert sc.least_squares(np.sinh, line(LEGENDRE_SLOPE), -2, 2, 2).passed


def test_fit_on_41_samples_is_called_discrete():
    t = np.linspace(-2, 2, 41)
    verdict = sc.least_squares(np.sinh, Polynomial.fit(t, np.sinh(t), 2), -2, 2, 2)
    assert "orthogonal on 41 equispaced samples" in verdict.message and "discrete" in verdict.message
    assert_no_answer(verdict)


def test_numpy_legendre_fit_is_discrete():
    # numpy's Legendre.fit on 101 points: slope 1.47208, not the continuous 1.46157 (REFERENCE.md)
    t = np.linspace(-2, 2, 101)
    fit = np.polynomial.Legendre.fit(t, np.sinh(t), 2)
    assert fit.convert().coef[1] == pytest.approx(1.47208, abs=5e-6)
    assert "orthogonal on 101 equispaced samples" in sc.least_squares(np.sinh, fit, -2, 2, 2).message


def test_minimax_slope_as_least_squares_names_the_moment():
    verdict = sc.least_squares(np.sinh, line(MINIMAX_SLOPE), -2, 2, 2)
    assert "not orthogonal" in verdict.message and "x^1" in verdict.message and "x^0" not in verdict.message
    assert_no_answer(verdict)


def test_error_norms_of_the_minimax_line():
    l2 = np.sqrt(sum(  # integral of (sinh x - b x)^2 over [-2, 2], term by term in closed form
        [(np.sinh(4) / 2 - 2), -2 * MINIMAX_SLOPE * 2 * (2 * np.cosh(2) - np.sinh(2)), MINIMAX_SLOPE**2 * 16 / 3]))
    assert l2 == pytest.approx(0.5953475365, rel=1e-9)
    right = sc.error_norms(np.sinh, line(MINIMAX_SLOPE), -2, 2, MINIMAX_ERROR, l2)
    assert right.passed and "L∞ error 0.4264 and L2 error 0.5953 " in right.message  # the answers table's digits
    slips = sc.error_norms(np.sinh, line(MINIMAX_SLOPE), -2, 2, 0.3, l2**2 / 4)
    assert "below max |f - p| (it is reached at an end of the interval)" in slips.message
    assert "that is the mean-square error" in slips.message
    assert_no_answer(slips)



def test_problem_1_checks_take_lambdified_sympy_as_notebook_01_passes_them():
    # f = x on [0, 1], degree 0: the best constant and the least-squares constant are both 1/2 (closed forms),
    # with L_inf error 1/2 and L2 error (integral of (x - 1/2)^2)^(1/2) = 1/sqrt(12); lambdify of a constant
    # returns a scalar for an array, as notebook 01's sp.lambdify(x, p) does for a constant p
    x = sympy.Symbol("x")
    f, half = sympy.lambdify(x, x), sympy.lambdify(x, sympy.Rational(1, 2))
    assert sc.minimax(f, half, 0, 1, 0).passed and sc.least_squares(f, half, 0, 1, 0).passed
    assert sc.error_norms(f, half, 0, 1, 0.5, 1 / np.sqrt(12)).passed
    assert not sc.minimax(f, sympy.lambdify(x, sympy.Rational(1, 3)), 0, 1, 0).passed

# ------------------------------------------------------------------------------------------------ 2
X = np.arange(101) / 10
DATA = Path(__file__).resolve().parents[1] / "data" / "problem2.txt"
PIECES = [[Fraction(0), Fraction(10), Fraction(-1)],  # 10x - x^2, then -37.5 + 37.5x - 7.5x^2 + 0.5x^3
          [Fraction(-75, 2), Fraction(75, 2), Fraction(-15, 2), Fraction(1, 2)]]


def samples(digits=15):
    """f(i/10) exactly, rounded to ``digits`` significant digits (as data/problem2.txt holds them)."""
    exact = [sum(c * Fraction(i, 10) ** k for k, c in enumerate(PIECES[i > 50])) for i in range(101)]
    return np.array([float(f"{float(v):.{digits - 1}e}") for v in exact])


def formula(t):
    return np.where(t <= 5, 10 * t - t**2, -37.5 + 37.5 * t - 7.5 * t**2 + 0.5 * t**3)


def test_the_formula_reproduces_the_samples_and_the_file():
    assert np.array_equal(samples(), np.loadtxt(DATA))
    assert sc.reproduces_samples(X, np.loadtxt(DATA), formula, 15).passed
    assert sc.reproduces_samples(X, samples(), formula, 15).passed
    assert sc.reproduces_samples(X, samples(6), lambda t: formula(t) * (1 + 1e-7), 6).passed  # within 6 digits


def test_normal_equations_do_not_reproduce_the_samples():
    y, left = samples(), X <= 5
    coefficients = []
    for mask, degree in ((left, 2), (~left, 3)):
        v = np.vander(X[mask], degree + 1, increasing=True)
        coefficients.append(np.linalg.solve(v.T @ v, v.T @ y[mask]))  # the normal equations
    fit = lambda t: np.where(t <= 5, Polynomial(coefficients[0])(t), Polynomial(coefficients[1])(t))
    verdict = sc.reproduces_samples(X, y, fit, 15)
    assert not verdict.passed and "by more than the data's rounding" in verdict.message
    assert "the largest misfit is" in verdict.message


def test_break_where_the_differences_say():
    y = samples()
    assert sc.break_location(X, y, 5).passed
    assert sc.break_location(X, y, 4.95).message.endswith("move it right")
    assert sc.break_location(X, y, 6).message.endswith("move it left")
    assert not sc.break_location(X, X**2, 5).passed  # a single quadratic has no break


def test_break_at_a_sample_within_round_off_is_that_sample():
    y = samples()  # the break x = 5 is a sample; a computed b (a mean of stencil centres) is off by an ulp
    assert sc.break_location(X, y, 5 - 1e-15).passed and sc.break_location(X, y, 5 + 1e-15).passed
    assert sc.break_location(X, y, 5.001).message.endswith("move it left")


# ------------------------------------------------------------------------------------------------ 3
def test_chebyshev_polynomials_against_sympy():
    x = sympy.Symbol("x")
    for n in (0, 1, 6, 7):
        assert sc.chebyshev_polynomial(n, sympy.chebyshevt(n, x), x).passed
    wrong = sc.chebyshev_polynomial(7, sympy.chebyshevt(7, x) + 8 * x**3, x)
    assert "the coefficient of x^3 is wrong" in wrong.message and "56" not in wrong.message
    assert "not a polynomial" in sc.chebyshev_polynomial(7, sympy.cos(7 * sympy.acos(x)), x).message


def test_orthogonality_and_length():
    assert sc.orthogonality(0, 6, 7).passed and sc.orthogonality(sympy.pi / 2, 7, 7).passed
    assert sc.orthogonality(np.pi, 0, 0).passed
    odd = sc.orthogonality(0.5, 6, 7)
    assert "odd function" in odd.message and "= 0 " not in odd.message
    assert "π/2" not in sc.orthogonality(1.0, 6, 6).message
    assert "∫_0^π cos 2θ cos 4θ dθ" in sc.orthogonality(0.1, 2, 4).message  # an even integrand: no parity hint
    assert "∫_0^π dθ" in sc.length(1.0, 0).message and sc.length(np.sqrt(np.pi), 0).passed
    n = sympy.Symbol("n", integer=True, positive=True)
    assert sc.length(sympy.sqrt(sympy.pi / 2), n).passed
    assert "still depends on n" in sc.length(sympy.sqrt(sympy.pi / 2 + 1 / n), n).message
    assert sc.length(sympy.sqrt(sympy.pi / 2 + sympy.sin(2 * sympy.pi * n) / (4 * n)), n).passed  # 0 for integer n
    assert "squared length" in sc.length(sympy.pi / 2, n).message
    assert sc.length(sympy.sqrt(sympy.pi / 2), 6).passed
    assert "squared length" in sc.length(np.pi / 2, 6).message


# ------------------------------------------------------------------------------------------------ 4
def table_with_cat(seed=0):
    """A table plane 2 m ahead seen from above (normal toward the camera), 3 mm noise, and a cat: a box of points
    standing on it. Returns the points, the true unit normal and offset, and the table's points alone."""
    rng = np.random.default_rng(seed)
    normal = np.array([0.0, -0.96, -0.28]) / np.linalg.norm([0.0, -0.96, -0.28])
    u = np.cross(normal, [1.0, 0.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    centre = np.array([0.0, 0.5, 2.0])
    s = rng.uniform(-0.4, 0.4, (3000, 2))
    table = centre + s[:, :1] * u + s[:, 1:] * v + rng.normal(0, 0.003, (3000, 1)) * normal
    cat = centre + 0.1 * u + rng.uniform(-0.1, 0.1, (600, 1)) * v + rng.uniform(0.02, 0.3, (600, 1)) * normal
    return np.vstack([table, cat]), normal, -float(normal @ centre), table


def tls(points):
    centre = points.mean(axis=0)
    normal = np.linalg.svd(points - centre)[2][-1]
    return normal, -float(normal @ centre)


def test_tls_plane_of_the_table_passes():
    _, _, _, table = table_with_cat()
    normal, offset = tls(table)
    mean = float(np.mean(np.abs(table @ normal + offset)))
    assert sc.tls_plane(table, normal, offset, mean).passed
    assert sc.tls_plane(table, -2 * normal, -2 * offset, mean).passed  # any scale or sign of (n, d)
    rms = float(np.sqrt(np.mean((table @ normal + offset) ** 2)))
    assert "that is the RMS distance" in sc.tls_plane(table, normal, offset, rms).message


def test_graph_fit_is_not_the_tls_plane():
    points, *_ = table_with_cat()
    a, b, c = np.linalg.lstsq(np.column_stack([points[:, 0], points[:, 1], np.ones(len(points))]), points[:, 2],
                              rcond=None)[0]
    verdict = sc.tls_plane(points, [a, b, -1.0], c)
    assert not verdict.passed and "eigenvector of the smallest eigenvalue" in verdict.message


def test_graph_fit_of_the_bundled_clear_table_is_told_apart():
    # on the near-frontal clear table z = ax + by + c is only 0.03 deg from the TLS plane: still not the TLS plane
    points = np.loadtxt(DATA.parent / "clear_table.txt")
    assert sc.tls_plane(points, *tls(points)).passed
    a, b, c = np.linalg.lstsq(np.column_stack([points[:, :2], np.ones(len(points))]), points[:, 2], rcond=None)[0]
    assert "eigenvector of the smallest eigenvalue" in sc.tls_plane(points, [a, b, -1.0], c).message


def test_plain_fit_of_the_cat_scan_as_the_tables_plane():
    points, normal, offset, _ = table_with_cat()
    reference = int(np.count_nonzero(np.abs(points @ normal + offset) <= 0.01))  # the true table's inliers
    cat_pulled = tls(points)
    verdict = sc.ransac_inliers(points, *cat_pulled, 0.01, reference)
    assert not verdict.passed and "pulling it" in verdict.message
    assert sc.tls_plane(points, *cat_pulled).passed  # it is the TLS plane of all points, just not the table's
    assert sc.ransac_inliers(points, normal, offset, 0.01, reference).passed
    per_point = np.full(len(points), 0.01)  # a noise model's threshold, one per point
    assert sc.ransac_inliers(points, normal, offset, per_point, reference).passed
    assert "pulling it" in sc.ransac_inliers(points, *cat_pulled, per_point, reference).message
    n = len(points)
    with pytest.raises(ValueError, match=f"^threshold: need {n} distances \\(m\\), one per point, got {n - 1}"):
        sc.ransac_inliers(points, normal, offset, per_point[1:], reference)


def test_hallway_planes_named_by_position():
    normals = [(0, -1, 0), (0, 1, 0), (1, 0, 0), (-1, 0, 0)]
    offsets = [1.2, 1.3, 1.0, 1.1]  # floor y = 1.2 (below: y points down), ceiling y = -1.3, walls x = -1, 1.1
    names = ["floor", "ceiling", "left wall", "right wall"]
    assert sc.hallway_planes(normals, names, offsets).passed
    swapped = sc.hallway_planes(normals, ["ceiling", "floor", "left wall", "right wall"], offsets)
    assert swapped.message == "your floor lies above your ceiling: swap the names"
    turned = sc.hallway_planes(normals, ["left wall", "right wall", "floor", "ceiling"])
    assert "named by where it lies" in turned.message
    tilted = sc.hallway_planes([(0, -1, 0), (0, 1, 0.3), (1, 0, 0), (-1, 0, 0)], names)
    assert "neither parallel nor perpendicular" in tilted.message
    with pytest.raises(ValueError, match="names"):
        sc.hallway_planes(normals, ["floor", "floor", "left wall", "right wall"])


def test_bad_input_is_refused_naming_the_argument():
    with pytest.raises(ValueError, match="^y: need 101 samples, one per x, got 100"):
        sc.reproduces_samples(X, samples()[:-1], formula, 15)
    with pytest.raises(ValueError, match="^x: need increasing, equally spaced"):
        sc.break_location(X**2, samples(), 5)
    with pytest.raises(ValueError, match="^normal: must not be the zero vector"):
        sc.tls_plane(np.eye(3), [0, 0, 0], 1.0)
    with pytest.raises(TypeError, match="^value: need a number"):
        sc.orthogonality(sympy.Symbol("x"), 6, 7)


def tilted_surface(seed=1, noise=0.005, half_width=1.0):
    """A plane facing the camera at 53 degrees (unit normal (0.8, 0, -0.6)), 3 m ahead, 2 half_width across,
    ``noise`` (5 mm) along its normal: its TLS plane's RMS distance and sqrt(lambda_min) are both near 5 mm, the
    depth residuals of a z = ax + by + c fit 5 / 0.6 = 8.3 mm."""
    rng = np.random.default_rng(seed)
    normal, u, v = np.array([0.8, 0.0, -0.6]), np.array([0.6, 0.0, 0.8]), np.array([0.0, 1.0, 0.0])
    s = rng.uniform(-half_width, half_width, (4000, 2))
    return np.array([0.0, 0.0, 3.0]) + s[:, :1] * u + s[:, 1:] * v + rng.normal(0, noise, (4000, 1)) * normal


def assert_no_score(verdict, *scores):
    """A failed verdict that shows none of the right scores (metres or millimetres, 2 or 3 significant digits)."""
    assert not verdict.passed
    for score in scores:
        for shown in (f"{score:#.2g}", f"{score:#.3g}", f"{1e3 * score:#.2g}", f"{1e3 * score:#.3g}"):
            assert shown not in verdict.message, shown


def test_smoothness_of_a_tls_plane_passes():
    points = tilted_surface()
    normal, offset = tls(points)
    rms = float(np.sqrt(np.mean((points @ normal + offset) ** 2)))
    root = float(np.sqrt(np.linalg.eigvalsh(np.cov(points.T, bias=True))[0]))
    assert abs(rms - 0.005) < 2e-4 and abs(rms - root) < 1e-12  # the closed form: both are the noise's RMS
    verdict = sc.smoothness(points, normal, offset, rms, root)
    assert verdict.passed and "the two scores agree" in verdict.message


def test_smoothness_lambda_min_for_its_root_fails_and_says_so():
    points = tilted_surface()
    normal, offset = tls(points)
    lambda_min = float(np.linalg.eigvalsh(np.cov(points.T, bias=True))[0])
    rms = float(np.sqrt(lambda_min))
    verdict = sc.smoothness(points, normal, offset, rms, lambda_min)
    assert "your √λ_min 2.5e-05 is not that of these points: that is λ_min itself (m²)" in verdict.message
    assert_no_score(verdict, rms)
    scatter = sc.smoothness(points, normal, offset, rms, np.sqrt(lambda_min * len(points)))
    assert "divide it by N" in scatter.message


def test_smoothness_about_a_graph_fit_fails_and_says_why():
    points = tilted_surface()
    design = np.column_stack([points[:, 0], points[:, 1], np.ones(len(points))])
    a, b, c = np.linalg.lstsq(design, points[:, 2], rcond=None)[0]
    depth_rms = float(np.sqrt(np.mean((points[:, 2] - design @ [a, b, c]) ** 2)))
    assert abs(depth_rms - 0.005 / 0.6) < 3e-4  # 5 mm along the normal is 5 / |n_z| mm in depth
    normal, offset = tls(points)
    root = float(np.sqrt(np.linalg.eigvalsh(np.cov(points.T, bias=True))[0]))
    verdict = sc.smoothness(points, normal, offset, depth_rms, root)
    assert verdict.message.startswith("your RMS 0.0083 m is not that of the distances") and \
        "depth residuals of a z = ax + by + c fit" in verdict.message
    assert_no_score(verdict, root)
    # the same fit's own plane, (a, b, -1) . p + c = 0, with its own RMS: the right RMS of the wrong plane. Its
    # tilt from the TLS plane grows with (noise / extent)^2: 0.006 deg here, so a rougher, smaller surface
    points = tilted_surface(noise=0.02, half_width=0.5)
    design = np.column_stack([points[:, 0], points[:, 1], np.ones(len(points))])
    a, b, c = np.linalg.lstsq(design, points[:, 2], rcond=None)[0]
    root = float(np.sqrt(np.linalg.eigvalsh(np.cov(points.T, bias=True))[0]))
    graph = np.array([a, b, -1.0]) / np.linalg.norm([a, b, -1.0]), c / np.linalg.norm([a, b, -1.0])
    own = float(np.sqrt(np.mean((points @ graph[0] + graph[1]) ** 2)))
    tilted = sc.smoothness(points, *graph, own, root)
    assert not tilted.passed and "your plane is not their TLS plane" in tilted.message
    assert sc.smoothness(points, *tls(points), root, root).passed


def test_smoothness_mean_distance_for_the_rms_is_named():
    points = tilted_surface()
    normal, offset = tls(points)
    root = float(np.sqrt(np.linalg.eigvalsh(np.cov(points.T, bias=True))[0]))
    mean = float(np.mean(np.abs(points @ normal + offset)))  # sqrt(2 / pi) of the RMS for Gaussian noise
    verdict = sc.smoothness(points, normal, offset, mean, root)
    assert "that is the mean distance, not the root of the mean square" in verdict.message
    assert_no_score(verdict, root)


def test_the_planes_and_thresholds_are_counted_before_they_are_judged():
    """Three normals for four names passed (one surface was never looked at), and a non-positive threshold was
    reported as a wrong count."""
    normals = [(0, -1.0, 0), (0, 1.0, 0), (1.0, 0, 0)]
    with pytest.raises(ValueError, match="^normals: need 4 normals, one per surface, got 3"):
        sc.hallway_planes(normals, ["floor", "ceiling", "left wall", "right wall"])
    points = np.random.default_rng(0).normal(size=(5, 3))
    with pytest.raises(ValueError, match="^threshold: need positive"):
        sc.ransac_inliers(points, (0, 0, 1.0), 0.0, [0.1, 0.1, 0.0, 0.1, 0.1], 5)
    with pytest.raises(ValueError, match=r"^threshold: need 5 distances \(m\), one per point, got 4"):
        sc.ransac_inliers(points, (0, 0, 1.0), 0.0, [0.1] * 4, 5)
