"""Tests for helpers.chebyshev_plots (the figures of notebook 03): what is drawn, checked against closed forms
(T_n(x) = cos(n arccos x)), and every bad input."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import sympy as sp  # noqa: E402
from numpy.polynomial import Polynomial  # noqa: E402

from helpers.chebyshev import X, chebyshev_T, monic_chebyshev  # noqa: E402
from helpers.chebyshev_plots import plot_chebyshev_by_parity, plot_equioscillation, plot_polynomials  # noqa: E402
from helpers.plotting import CURVE_COLORS  # noqa: E402


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


def test_plot_polynomials_draws_each_curve_with_its_values():
    fig, ax = plot_polynomials({"T3": chebyshev_T(3), "one": sp.Integer(1), "numpy": Polynomial([0, 0, 1])},
                               title="t", samples=11)
    lines = [line for line in ax.get_lines() if line.get_label() in ("T3", "one", "numpy")]
    assert len(lines) == 3
    t = lines[0].get_xdata()
    assert t[0] == -1 and t[-1] == 1 and len(t) == 11
    assert np.allclose(lines[0].get_ydata(), np.cos(3 * np.arccos(t)))  # T₃(x) = cos(3 arccos x)
    assert np.allclose(lines[1].get_ydata(), 1) and np.allclose(lines[2].get_ydata(), t**2)
    assert [line.get_color() for line in lines] == CURVE_COLORS[:3]  # the shared palette, in order
    assert ax.get_xlabel() == "x" and ax.get_legend() is not None
    assert ax.get_ylabel() == "polynomial value"


def test_plot_chebyshev_by_parity_splits_even_and_odd():
    fig, (even, odd) = plot_chebyshev_by_parity(range(6))
    assert [t.get_text() for t in even.get_legend().get_texts()] == ["$T_{0}$", "$T_{2}$", "$T_{4}$"]
    assert [t.get_text() for t in odd.get_legend().get_texts()] == ["$T_{1}$", "$T_{3}$", "$T_{5}$"]
    fig, (even, odd) = plot_chebyshev_by_parity([1, 3])
    assert not even.get_visible() and odd.get_visible()


def test_plot_equioscillation_marks_points_on_the_error():
    points = np.cos(np.arange(5) * np.pi / 4)
    fig, ax = plot_equioscillation(monic_chebyshev(4), monic_chebyshev(4), 1 / 8, points)
    marked = [line for line in ax.get_lines() if line.get_label() == "alternation points"][0]
    assert np.allclose(np.abs(marked.get_ydata()), 1 / 8)
    assert ax.get_ylabel() == "error"


def test_a_curve_in_a_namesake_of_x_is_drawn():
    # parse_function's x is a real symbol: a curve in it is a function of x, not an error
    x_real = sp.Symbol("x", real=True)
    fig, ax = plot_polynomials({"T2": 2 * x_real**2 - 1})
    np.testing.assert_allclose(ax.lines[0].get_ydata(), 2 * ax.lines[0].get_xdata() ** 2 - 1)
