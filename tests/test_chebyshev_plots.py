"""Tests for helpers.chebyshev_plots (the figures of notebook 03): what is drawn, checked against closed forms
(T_n(x) = cos(n arccos x))."""

import matplotlib

matplotlib.use("Agg")
import numpy as np
import sympy as sp
from numpy.polynomial import Polynomial

from helpers.chebyshev import monic_chebyshev
from helpers.chebyshev_plots import plot_chebyshev_by_parity, plot_equioscillation
from helpers.plotting import CURVE_COLORS


def test_plot_chebyshev_by_parity_draws_cos_n_arccos():
    _, (even, odd) = plot_chebyshev_by_parity(range(4))
    t = odd.lines[1].get_xdata()
    assert t[0] == -1 and t[-1] == 1
    np.testing.assert_allclose(odd.lines[1].get_ydata(), np.cos(3 * np.arccos(t)), atol=1e-12)  # T_3
    assert [line.get_color() for line in even.lines[:2]] == CURVE_COLORS[:2]  # the shared palette, in order
    assert even.get_xlabel() == "x" and even.get_ylabel() == "$T_n(x)$"


def test_plot_chebyshev_by_parity_splits_even_and_odd():
    _, (even, odd) = plot_chebyshev_by_parity(range(6))
    assert [t.get_text() for t in even.get_legend().get_texts()] == ["$T_{0}$", "$T_{2}$", "$T_{4}$"]
    assert [t.get_text() for t in odd.get_legend().get_texts()] == ["$T_{1}$", "$T_{3}$", "$T_{5}$"]
    _, (even, odd) = plot_chebyshev_by_parity([1, 3])
    assert not even.get_visible() and odd.get_visible()


def test_plot_equioscillation_marks_points_on_the_error():
    points = np.cos(np.arange(5) * np.pi / 4)
    _, ax = plot_equioscillation(monic_chebyshev(4), monic_chebyshev(4), 1 / 8, points)
    marked = next(line for line in ax.get_lines() if line.get_label() == "alternation points")
    assert np.allclose(np.abs(marked.get_ydata()), 1 / 8)
    assert ax.get_ylabel() == "error"


def test_a_curve_in_a_namesake_of_x_is_drawn():
    # parse_function's x is a real symbol: a curve in it is a function of x, not an error
    x_real = sp.Symbol("x", real=True)
    _, ax = plot_equioscillation(2 * x_real**2 - 1, Polynomial([0, 1]), 1.0)
    np.testing.assert_allclose(ax.lines[0].get_ydata(), 2 * ax.lines[0].get_xdata() ** 2 - 1)
