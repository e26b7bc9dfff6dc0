"""Tests for helpers.approx_plots (the figures and the polynomial formatter of notebook 01): what is drawn,
checked against the inputs and closed forms, and every bad input."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from numpy.polynomial import Chebyshev, Legendre, Polynomial  # noqa: E402

from helpers.approx_plots import (plot_error_vs_degree, plot_errors, plot_functions, plot_grid_convergence,  # noqa: E402
                                  polynomial_text, power_coefficients)
from helpers.plotting import CURVE_COLORS  # noqa: E402


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def test_polynomial_text_is_stable_under_round_off():
    assert polynomial_text(Polynomial([1e-17, 1.60023345, -2e-17])) == "1.6002 x"
    assert polynomial_text(Polynomial([-1e-17, 1.60023345, 2e-17])) == "1.6002 x"
    assert polynomial_text(Chebyshev([0.5, -1, 0.25])) == "0.2500 - 1.0000 x + 0.5000 x^2"  # 0.5 - x + 0.25 (2x^2 - 1)
    assert polynomial_text(Polynomial([-2.0]), digits=1) == "-2.0"
    assert polynomial_text(Polynomial([0.0])) == "0"
    assert polynomial_text(Polynomial([0, 0, 3]), var="t") == "3.0000 t^2"


def test_power_coefficients_pad_and_check_degree():
    p = Chebyshev([1, 0, 1], domain=[0, 2])  # T2(x - 1) = 2(x - 1)^2 - 1
    assert np.allclose(power_coefficients(p, 3), [2, -4, 2, 0])
    assert np.allclose(power_coefficients(Legendre([0, 0, 1]), 2), [-0.5, 0, 1.5])  # P2 = (3x^2 - 1)/2
    with pytest.raises(ValueError, match="degree: the polynomial has degree 2"):
        power_coefficients(p, 1)


def test_plot_functions_draws_the_values():
    fig, ax = plot_functions({"f": np.sin, "g": np.cos}, 0, 1, title="t", ylabel="v", samples=5)
    f_line, g_line = ax.get_lines()[:2]
    assert [f_line.get_label(), g_line.get_label()] == ["f", "g"]
    assert np.allclose(f_line.get_xdata(), np.linspace(0, 1, 5)) and np.allclose(g_line.get_ydata(),
                                                                                   np.cos(np.linspace(0, 1, 5)))
    assert [f_line.get_color(), g_line.get_color()] == CURVE_COLORS[:2]  # the shared palette
    assert ax.get_xlabel() == "x"


def test_plot_errors_marks_points_and_levels():
    fig, ax = plot_errors({"e": np.sin}, 0, 3, title="t", points={"e": np.array([np.pi / 2])}, levels={"e": 1})
    marked = [line for line in ax.get_lines() if line.get_label().startswith("alternation points")]
    assert len(marked) == 1 and np.allclose(marked[0].get_ydata(), 1)
    assert sorted(line.get_ydata()[0] for line in ax.get_lines() if line.get_linestyle() == "--") == [-1, 1]
    assert ax.get_xlabel() == "x" and ax.get_ylabel() == "error f(x) - p(x)"  # no units to state


def test_plot_error_vs_degree_is_semilog_with_the_values():
    fig, ax = plot_error_vs_degree(range(3), {"E": [1, 0.1, 0.01]}, title="t")
    assert ax.get_yscale() == "log"
    assert np.allclose(ax.get_lines()[0].get_ydata(), [1, 0.1, 0.01])
    assert list(ax.get_xticks()) == [0, 1, 2] and ax.get_ylabel() == "max |f - p| on [a, b]"


def test_grid_convergence_reference_lines_clear_the_data():
    steps = np.array([0.1, 0.01, 0.001])
    plain, trap = 0.26 * steps, 0.4 * steps ** 2  # the first runs exactly along a slope-1 line
    fig, ax = plot_grid_convergence(steps, {"equal": plain, "trapezoid": trap}, title="t", ylabel="d")
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    guides = [line for line in ax.get_lines() if line.get_linestyle() == ":"]
    assert len(guides) == 2
    for guide, order, data in zip(guides, (1, 2), (plain, trap)):
        y = guide.get_ydata()
        assert np.allclose(np.diff(np.log(y)) / np.diff(np.log(steps)), order)  # the stated slope
        assert np.all(y >= 3 * (1 - 1e-12) * data)  # a factor 3 above the curve of that slope: hides none of it
        assert np.any(y <= 3.01 * data)  # and close enough to compare
    assert "Δx" in ax.get_xlabel()


OK = {"d": [1e-2, 1e-3]}
BAD_INPUTS = {  # one call per check that stops a silent wrong figure or a baffling traceback
    "too few samples": (lambda: plot_functions({"f": np.sin}, 0, 1, title="t", ylabel="v", samples=1),
                        ValueError, "samples:"),
    "samples not an integer": (lambda: plot_errors({"e": np.sin}, 0, 1, title="t", samples=2.5), TypeError,
                               "samples:"),
    "no curves": (lambda: plot_functions({}, 0, 1, title="t", ylabel="v"), ValueError, "curves"),
    "curves not a mapping": (lambda: plot_functions([np.sin], 0, 1, title="t", ylabel="v"), TypeError, "curves"),
    "empty interval": (lambda: plot_errors({"e": np.sin}, 1, 0, title="t"), ValueError, "a, b"),
    "curve not callable": (lambda: plot_errors({"e": "sin"}, 0, 1, title="t"), TypeError, "e: need a callable"),
    "negative level": (lambda: plot_errors({"e": np.sin}, 0, 1, title="t", levels={"e": -1}), ValueError,
                       r"levels\['e'\]"),
    "NaN level": (lambda: plot_errors({"e": np.sin}, 0, 1, title="t", levels={"e": np.nan}), ValueError,
                  r"levels\['e'\]"),
    "degrees a string": (lambda: plot_error_vs_degree("012", {"E": [1.0, 0.1]}, title="t"), TypeError, "degrees:"),
    "no degrees": (lambda: plot_error_vs_degree([], {"E": []}, title="t"), ValueError, "degrees:"),
    "negative degree": (lambda: plot_error_vs_degree([0, -1], {"E": [1.0, 0.1]}, title="t"), ValueError,
                        "degrees:"),
    "bool degree": (lambda: plot_error_vs_degree([True, 1], {"E": [1.0, 0.1]}, title="t"), TypeError, "degrees:"),
    "errors of the wrong length": (lambda: plot_error_vs_degree([0, 1], {"E": [1.0]}, title="t"), ValueError,
                                   r"errors\['E'\]: 1 values for 2 degrees"),
    "negative error": (lambda: plot_error_vs_degree([0, 1], {"E": [1.0, -0.1]}, title="t"), ValueError,
                       r"errors\['E'\]"),
    "zero step on a log axis": (lambda: plot_grid_convergence([0.1, 0.0], OK, title="t", ylabel="d"), ValueError,
                                "steps:"),
    "steps 2-d": (lambda: plot_grid_convergence([[0.1, 0.01]], OK, title="t", ylabel="d"), ValueError, "steps:"),
    "infinite step": (lambda: plot_grid_convergence([0.1, np.inf], OK, title="t", ylabel="d"), ValueError,
                      "steps:"),
    "deviations of the wrong length": (lambda: plot_grid_convergence([0.1, 0.01], {"d": [1, 2, 3]}, title="t",
                                                                     ylabel="d"),
                                       ValueError, r"deviations\['d'\]: 3 values for 2 steps"),
    "zero deviation on a log axis": (lambda: plot_grid_convergence([0.1, 0.01], {"d": [1e-2, 0.0]}, title="t",
                                                                   ylabel="d"),
                                     ValueError, r"deviations\['d'\]"),
    "order 0": (lambda: plot_grid_convergence([0.1, 0.01], OK, title="t", ylabel="d", orders=[0]), ValueError,
                "orders:"),
    "order a string": (lambda: plot_grid_convergence([0.1, 0.01], OK, title="t", ylabel="d", orders=["1"]),
                       TypeError, "orders:"),
    "negative degree to pad to": (lambda: power_coefficients(Polynomial([1, 2]), -1), ValueError, "degree:"),
    "degree not an integer": (lambda: power_coefficients(Polynomial([1, 2]), 1.5), TypeError, "degree:"),
    "coefficients, not a series": (lambda: power_coefficients([1, 2], 1), TypeError, "poly:"),
    "an array, not a series": (lambda: polynomial_text(np.array([1.0, 2.0])), TypeError, "poly:"),
    "negative digits": (lambda: polynomial_text(Polynomial([1.0]), digits=-1), ValueError, "digits:"),
}


@pytest.mark.parametrize("call, error, match", BAD_INPUTS.values(), ids=BAD_INPUTS.keys())
def test_bad_inputs_are_refused_naming_the_argument(call, error, match):
    with pytest.raises(error, match=match):
        call()
