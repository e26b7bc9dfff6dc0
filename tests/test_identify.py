import importlib.util
import warnings
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import sympy
from builders import random_sparse, rounded
from rejections import each_rejection, rejects

from helpers.candidates import Atom, candidates
from helpers.identify import identify, locate_break, vanishing_order
from helpers.samples import check_samples, load_samples, sample_points
from helpers.sparse_fit import rounding_noise

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "data" / "problem2.txt"


def f_2015(x):
    """The published 2015 answer, written independently of the data script."""
    x = np.asarray(x, dtype=float)
    return np.where(x <= 5, 10 * x - x**2, -37.5 + 37.5 * x - 7.5 * x**2 + 0.5 * x**3)


def random_function(rng, a, b, max_terms=4):
    """A random sparse function of the candidates on [a, b] (powers to 4, sinusoids to 5)."""
    return random_sparse(rng, candidates(a, b, 4, 5), max_terms)


def same_functions(atoms):
    """Atoms as the functions they are: a sinusoid by kind, omega and phase (mod 2 pi)."""
    return {("power", a.k) if a.kind == "power" else
            (a.kind, round(a.omega, 9), round((a.omega * a.a) % (2 * np.pi), 6) % round(2 * np.pi, 6))
            for a in atoms}


def evaluate(terms, x):
    return sum((c * f(x) for f, c in terms.items()), np.zeros_like(x))


# --- the data file -------------------------------------------------------------------------------------

def test_data_file_holds_the_2015_function():
    text = DATA.read_text()
    assert text.count("\n") == 1 and len(text.split()) == 101
    assert all(len(t.split("e")[0].replace("-", "").replace(".", "")) == 15 for t in text.split())
    for i, token in enumerate(text.split()):  # these values are exact decimals: compare as rationals
        x = Fraction(i, 10)
        exact = 10 * x - x**2 if x <= 5 else Fraction(-75, 2) + Fraction(75, 2) * x - Fraction(15, 2) * x**2 + x**3 / 2
        assert Fraction(token) == exact
    np.testing.assert_allclose(load_samples(DATA), f_2015(np.arange(101) / 10), rtol=5e-15, atol=0)


def test_data_script_regenerates_the_file_byte_for_byte():
    spec = importlib.util.spec_from_file_location("make_problem2", ROOT / "data" / "make_problem2.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.contents() == DATA.read_text()
    assert module.format_sig(Fraction(1, 3)) == "3.33333333333333e-01"
    assert module.format_sig(Fraction(-87, 1)) == "-8.70000000000000e+01"


# --- the 2015 answer -------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def answer():
    return identify(sample_points(101, 0.0, 0.1), load_samples(DATA))


def test_the_2015_answer(answer):
    left, right = answer.pieces
    assert answer.breakpoints == (5.0,)
    assert (left.lo, left.hi, right.lo, right.hi) == (0.0, 5.0, 5.0, 10.0)
    assert set(left.terms) == {"x", "x^2"} and set(right.terms) == {"1", "x", "x^2", "x^3"}
    np.testing.assert_allclose([left.terms["x"], left.terms["x^2"]], [10, -1], rtol=1e-12)
    np.testing.assert_allclose([right.terms[k] for k in ("1", "x", "x^2", "x^3")], [-37.5, 37.5, -7.5, 0.5],
                               rtol=1e-10)
    assert max(p.rms_residual for p in answer.pieces) < 1e-12


def test_the_2015_answer_prints_with_fractions(answer):
    assert str(answer) == ("10*x - x^2                            for 0 <= x <= 5\n"
                           "-75/2 + 75/2*x - 15/2*x^2 + 1/2*x^3   for 5 < x <= 10")
    assert answer.latex() == (r"f(x) = \begin{cases} 10 x - x^{2} & 0 \le x \le 5 \\ -\frac{75}{2} + "
                              r"\frac{75}{2} x - \frac{15}{2} x^{2} + \frac{1}{2} x^{3} & 5 < x \le 10 \end{cases}")
    assert answer._repr_latex_() == f"$$ {answer.latex()} $$"


def test_the_2015_answer_is_smooth_at_the_break(answer):
    X = sympy.Symbol("x")
    left, right = answer.sympy(X)
    assert sympy.expand(left - (10 * X - X**2)) == 0
    assert sympy.expand(right - (25 + (X - 5) ** 3 / 2)) == 0  # value 25, slope 0, curvature 0 at x = 5
    near = answer(np.array([5 - 1e-9, 5.0, 5 + 1e-9]))  # the evaluated model joins at 25 as its formulas do
    assert near == pytest.approx(25.0, abs=1e-7)


def test_the_2015_answer_between_and_beyond_the_samples(answer):
    t = np.linspace(0, 10, 1001) + 0.0037
    np.testing.assert_allclose(answer(t[t <= 10]), f_2015(t[t <= 10]), rtol=1e-11, atol=1e-11)
    assert answer(11.0) == pytest.approx(-37.5 + 37.5 * 11 - 7.5 * 121 + 0.5 * 1331)  # last piece extends
    assert answer(-1.0) == pytest.approx(-11.0)


def test_locate_break_points_at_x_5():
    y = load_samples(DATA)
    est = locate_break(y)
    assert est.index <= 50 <= est.index + est.order and est.contrast > 1e6
    with pytest.raises(ValueError, match="^y: no stencil stands out"):
        locate_break(np.sin(np.linspace(0, 1, 101)))  # smooth: no isolated jump, so no break (not a made-up one)
    with pytest.raises(ValueError, match="^y: no stencil stands out"):
        locate_break(rounded(y, 5), digits=5)  # at 5 digits the burst hides in the rounding (identify steps wider)


# --- generality --------------------------------------------------------------------------------------

@pytest.mark.parametrize("seed", range(6))
def test_single_random_functions_on_other_intervals(seed):
    rng = np.random.default_rng(100 + seed)
    for a, b, n in [(0.0, 1.0, 101), (-1.0, 2.0, 61), (2.0, 4.0, 81)]:
        x = np.linspace(a, b, n)
        truth = random_function(rng, a, b, 5)
        model = identify(x, rounded(evaluate(truth, x)))
        assert len(model.pieces) == 1 and set(model.pieces[0].atoms) == set(truth)
        t = np.linspace(a, b, 7 * n)  # between the samples
        np.testing.assert_allclose(model(t), evaluate(truth, t), rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("seed", range(6))  # seed % 3: interval, seed % 2: shared sample or jump; all 6 pairs
def test_piecewise_random_functions(seed):
    rng = np.random.default_rng(200 + seed)
    a, b, n = [(0.0, 1.0, 101), (0.0, 10.0, 101), (-1.0, 2.0, 61)][seed % 3]
    x = np.linspace(a, b, n)
    p = int(rng.integers(25, n - 25))
    shared = seed % 2 == 0  # continuous at the sample x_p, or a jump between x_p and x_p+1
    q = p if shared else p + 1
    left, right = random_function(rng, x[0], x[p]), random_function(rng, x[q], x[-1])
    if shared:  # shift the right piece so that it passes through the left one's value at x_p
        one = Atom("power", 0, x[q], x[-1])
        right[one] = right.get(one, 0.0) + evaluate(left, x[p:p + 1])[0] - evaluate(right, x[p:p + 1])[0]
    y = np.where(np.arange(n) <= p, evaluate(left, x), evaluate(right, x))
    model = identify(x, rounded(y))
    got_left, got_right = model.pieces
    assert (got_left.last, got_right.first) == (p, q)
    assert same_functions(got_left.atoms) == same_functions(left)
    assert same_functions(got_right.atoms) == same_functions(f for f, c in right.items() if abs(c) > 1e-12)
    t = np.linspace(a, b, 9 * n)
    truth = np.where(t <= model.breakpoints[0], evaluate(left, t), evaluate(right, t))
    np.testing.assert_allclose(model(t), truth, rtol=1e-8, atol=1e-8)


def test_three_pieces_with_a_jump():
    x = np.linspace(0, 3, 91)
    y = np.select([x <= 1, x <= 2], [x**2, 5 - x], np.sin(np.pi * (x - x[61]) / (3 - x[61])))
    model = identify(x, rounded(y))
    assert [str(p) for p in model.pieces[:2]] == ["x^2", "5 - x"]
    assert model.pieces[2].atoms == (Atom("sin", 1, x[61], 3.0),)  # a sinusoid of the piece's own span
    assert model.breakpoints == pytest.approx(((x[30] + x[31]) / 2, (x[60] + x[61]) / 2))  # no crossings
    assert [(p.first, p.last) for p in model.pieces] == [(0, 30), (31, 60), (61, 90)]


def test_value_jump_breakpoint_sits_between_the_samples():
    x = np.linspace(0, 1, 101)
    model = identify(x, np.where(x <= 0.5, 2 + x, 3 * x))
    assert model.breakpoints[0] == pytest.approx(0.505)  # the lines cross at x = 1, not in (0.5, 0.51): middle
    assert model(0.504) == pytest.approx(2.504) and model(0.506) == pytest.approx(1.518)
    model = identify(x, np.where(x <= 0.5, 1 + x, 3 * x - 0.006))
    assert model.breakpoints[0] == pytest.approx(0.503, abs=1e-12)  # where the two pieces cross


def test_kink_at_a_sample_is_shared_by_both_pieces():
    x = np.linspace(0, 1, 101)
    model = identify(x, np.where(x <= 0.5, 1 + x, 3 * x))  # continuous at x = 0.5
    assert model.breakpoints == (0.5,)
    assert (model.pieces[0].last, model.pieces[1].first) == (50, 50)


def test_rounded_data_is_identified_at_its_own_precision():
    x = np.linspace(0, 1, 101)
    y = rounded(x**3 / 3 + np.sin(np.pi * x), digits=10)
    with pytest.raises(ValueError, match="no sparse description"):
        identify(x, y)  # taken as 15-digit data, the rounding to 10 digits is no exact fit
    model = identify(x, y, digits=10)
    assert str(model) == "1/3*x^3 + sin(pi*x)   for 0 <= x <= 1"


def test_non_uniform_samples_are_fine_without_a_break():
    x = np.sort(np.random.default_rng(3).uniform(0, 1, 60))
    model = identify(x, 2 * x**3 - np.cos(np.pi * (x - x[0]) / (x[-1] - x[0])))
    assert set(model.pieces[0].terms) == {"x^3", f"cos(pi*(x - {x[0]:.12g})/{x[-1] - x[0]:.12g})"}


# --- bad input -----------------------------------------------------------------------------------------

def test_no_sparse_description_found():
    x = np.linspace(0, 1, 101)
    with pytest.raises(ValueError, match="no sparse description found"):
        identify(x, np.exp(x))
    with pytest.raises(ValueError, match="no sparse description found"):
        identify(x[:40], np.random.default_rng(0).normal(size=40))  # noise: no sparse formula, on any pieces


def test_non_uniform_spacing_is_refused_when_a_break_is_needed():
    x = np.linspace(0, 1, 101) ** 1.3
    with pytest.raises(ValueError, match="uniformly spaced"):
        identify(x, np.abs(x - 0.4))


# --- the reviewer's cases: breaks with sinusoids of the whole span, low precision, smooth joins ----------

X100 = np.arange(101) / 100
GLOBAL_CASES = {
    "x^2 then sin(2 pi x)": (X100, lambda x: np.where(x <= 0.3, 1 + x**2, np.sin(2 * np.pi * x)),
                             [{"1", "x^2"}, {"sin(2*pi*x)"}]),
    "f2 jump on cos(pi x)": (X100, lambda x: 1 + np.cos(np.pi * x) + np.where(x > 0.4, 0.5 * (x - 0.4) ** 2, 0),
                             [{"1", "cos(pi*x)"}, {"1", "x", "x^2", "cos(pi*x)"}]),
    "f3 jump on sin(pi x)": (X100, lambda x: np.sin(np.pi * x) + np.where(x > 0.62, (x - 0.62) ** 3, 0),
                             [{"sin(pi*x)"}, {"1", "x", "x^2", "x^3", "sin(pi*x)"}]),
    "on [-3, 7]": (np.linspace(-3, 7, 101), lambda x: np.where(x <= 1.9, x**2, 2 * np.cos(3 * np.pi * (x + 3) / 10)),
                   [{"x^2"}, {"cos(3*pi*(x + 3)/10)"}]),
}


@pytest.mark.parametrize("name", GLOBAL_CASES)
def test_breaks_with_sinusoids_of_the_whole_span(name):
    x, f, terms = GLOBAL_CASES[name]
    model = identify(x, rounded(f(x)))
    assert [set(p.terms) for p in model.pieces] == terms
    t = np.linspace(x[0], x[-1], 997)
    far = np.abs(t - model.breakpoints[0]) > x[1] - x[0]  # the true break may sit anywhere in the gap
    np.testing.assert_allclose(model(t[far]), f(t[far]), rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("seed", range(2))
def test_piecewise_random_functions_in_the_global_basis(seed):
    rng = np.random.default_rng(300 + seed)
    a, b, n = [(0.0, 1.0, 101), (-3.0, 7.0, 101)][seed % 2]
    x = np.linspace(a, b, n)
    p = int(rng.integers(30, n - 30))
    left, right = random_function(rng, a, b, 3), random_function(rng, a, b, 3)
    y = np.where(np.arange(n) <= p, evaluate(left, x), evaluate(right, x))
    model = identify(x, rounded(y))
    assert [set(q.atoms) for q in model.pieces] == [set(left), set(right)]
    assert (model.pieces[0].last, model.pieces[1].first) in {(p, p + 1), (p, p)}


@pytest.mark.parametrize("digits", range(1, 9))  # at 1 digit a 2-term formula fits; its terms are not significant
def test_the_2015_data_at_low_precision_give_the_answer_or_an_error(digits):
    x, y = sample_points(101, 0.0, 0.1), rounded(load_samples(DATA), digits)
    try:
        model = identify(x, y, digits=digits)
    except ValueError as err:
        assert "no sparse description found" in str(err)
        return
    assert [set(p.terms) for p in model.pieces] == [{"x", "x^2"}, {"1", "x", "x^2", "x^3"}]
    assert model.breakpoints == (5.0,)
    np.testing.assert_allclose(model(np.linspace(0, 10, 333)), f_2015(np.linspace(0, 10, 333)),
                               rtol=10.0 ** (2 - digits), atol=10.0 ** (3 - digits))


@pytest.mark.parametrize("digits", range(3, 10))
def test_a_trig_variant_at_low_precision_keeps_its_terms(digits):
    x = X100
    y = rounded(2 - 3 * x**2 + 4 / 7 * np.cos(2 * np.pi * x) + np.sin(3 * np.pi * x) / 4, digits)
    (piece,) = identify(x, y, digits=digits).pieces
    assert set(piece.terms) == {"1", "x^2", "cos(2*pi*x)", "sin(3*pi*x)"}
    for (name, c), u in zip(piece.terms.items(), piece.uncertainties):
        truth = {"1": 2, "x^2": -3, "cos(2*pi*x)": 4 / 7, "sin(3*pi*x)": 0.25}[name]
        assert abs(c - truth) <= u  # the stated uncertainty covers the error ...
        if u < 1e-5:  # ... and, when small, pins the fraction
            assert piece.exact_coefficient(list(piece.terms).index(name)) == Fraction(truth).limit_denominator(10)


def test_a_smooth_join_between_samples_prints_only_the_digits_it_has():
    x = X100
    model = identify(x, rounded(np.where(x <= 0.555, x**3, x**3 + 3 * (x - 0.555) ** 3)))
    assert model.breakpoints[0] == pytest.approx(0.555, abs=1e-4)
    assert 1e-6 < model.resolution[0] < 1e-3  # the pieces agree to round-off over a range of ~1e-5
    assert str(model).split("\n")[0].endswith("for 0 <= x <= 0.555")


def test_coefficients_print_with_supported_digits_and_sympy_agrees():
    x = X100
    model = identify(x, rounded(x**3 / 3 - 0.1369 * np.sin(np.pi * x) + 5.9049 * x))
    assert str(model) == "5.9049*x + 1/3*x^3 - 0.1369*sin(pi*x)   for 0 <= x <= 1"
    X = sympy.Symbol("x")
    (expr,) = model.sympy(X)
    assert sympy.simplify(expr - (sympy.Rational(59049, 10000) * X + X**3 / 3
                                  - sympy.Rational(1369, 10000) * sympy.sin(sympy.pi * X))) == 0
    # 1/3 + 1e-10 is not 1/3 when the data have 15 digits
    model = identify(x, rounded((1 / 3 + 1e-10) * x**2))
    assert model.sympy(X)[0] != X**2 / 3 and "1/3" not in str(model)


# --- real-world input (issue 14) ---------------------------------------------------------------------------

@pytest.mark.parametrize("n", [1001, 1601])  # 1,001 (step 0.01) failed: round-off of the solver > 3 sigma
def test_the_2015_function_is_identified_whatever_the_sample_count(n):
    x = np.linspace(0, 10, n)
    model = identify(x, rounded(f_2015(x)))
    t = sympy.Symbol("x")
    assert model.sympy(t) == [10 * t - t**2, sympy.Rational(-75, 2) + sympy.Rational(75, 2) * t
                              - sympy.Rational(15, 2) * t**2 + t**3 / 2]
    assert model.breakpoints == (5.0,)


def test_all_zero_samples_are_the_zero_function_and_subnormal_ones_are_refused():
    x = np.linspace(0, 1, 20)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no overflow warnings on the way
        zero = identify(x, np.zeros(20))
    assert zero.pieces[0].atoms == () and str(zero).startswith("0 ") and np.all(zero(x) == 0)
    with pytest.raises(ValueError, match="^y: every sample is subnormal"):
        identify(x, np.full(20, 1e-320))


@pytest.mark.parametrize("scale", [1e-300, 1e-150, 1e150, 1e300])
def test_samples_of_any_magnitude_give_the_same_terms(scale):
    x = np.linspace(0, 1, 20)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        model = identify(x, rounded(scale * (1 + x - x**2 / 3)))
    assert [a.label for a in model.pieces[0].atoms] == ["1", "x", "x^2"]
    np.testing.assert_allclose(model.pieces[0].coefficients, scale * np.array([1, 1, -1 / 3]), rtol=1e-12)
    assert "e+" in str(model) or "e-" in str(model) or scale < 1e15  # huge values print in exponent form


# --- bad input ----------------------------------------------------------------------------------------------------
X20 = np.linspace(0, 1, 20)

#: One row per refusal that guards a wrong answer (call, exception, start of the message); the checks themselves
#: are tested in test_checks.
REJECTED = {
    "lengths differ": (lambda: identify(X20, np.zeros(19)), ValueError, "y: need 20 values (one per x), got 19"),
    "too few samples": (lambda: check_samples(X20[:9], np.zeros(9)), ValueError, "x: need at least 10 values"),
    "x not increasing": (lambda: identify(np.r_[X20[:19], 0.5], np.zeros(20)), ValueError,
                         "x: must be strictly increasing"),
    "x overflowing x^8": (lambda: identify(1e40 * X20, X20), ValueError, "x: |x| up to 1e+40 overflows x^8 in double"),
}


@each_rejection(REJECTED)
def test_rejects_bad_input(call, error, start):
    rejects(call, error, start)


def test_a_break_too_faint_at_the_sample_step_is_found_at_a_coarser_one():
    # Before: at 6 digits the break at x = 5 was found with 101 samples and lost from 301 up (its jump in the
    # third differences shrinks as h^2 while the rounding noise stays), with a message blaming the candidates.
    x = np.linspace(0, 10, 301)
    model = identify(x, rounded(f_2015(x), digits=6), digits=6)
    t = sympy.Symbol("x")
    assert model.breakpoints == (5.0,)
    assert model.sympy(t)[0] == 10 * t - t**2 and sympy.expand(model.sympy(t)[1] - (25 + (t - 5) ** 3 / 2)) == 0


def test_a_break_found_at_a_coarser_step_is_not_blamed_when_the_pieces_do_not_fit():
    # Before: a step too fine to see the break was remembered even when a coarser one found it, so pieces
    # beyond the candidates (a cubic with max_degree=1) were reported as "no break could be located".
    x = np.linspace(0, 10, 301)
    with pytest.raises(ValueError) as refused:
        identify(x, rounded(f_2015(x), digits=6), digits=6, max_degree=1, max_frequency=0)
    assert str(refused.value).startswith("y: no sparse description found: no combination")


def test_a_search_that_cannot_finish_is_refused_at_once():
    # Before: max_degree=10**6 died of MemoryError after 37 s, max_frequency=10**5 after 14 s.
    x = sample_points(101, 0.0, 0.1)
    for size in ({"max_degree": 10**6}, {"max_frequency": 10**5}):
        with pytest.raises(ValueError, match="^max_degree, max_frequency: .* need a design matrix"):
            identify(x, f_2015(x), **size)


def test_vanishing_order_is_the_degree_plus_one():
    x = np.linspace(0, 10, 51)
    sigma = rounding_noise  # the half unit of each value's 15th digit
    for degree in range(5):
        assert vanishing_order(rounded(x**degree + 2 * x), sigma(rounded(x**degree + 2 * x))) == max(degree, 1) + 1
    with pytest.raises(ValueError, match="^y: no order of differences"):
        vanishing_order(rounded(np.sin(x)), sigma(rounded(np.sin(x))))
