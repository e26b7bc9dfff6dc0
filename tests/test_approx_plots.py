"""Tests for helpers.approx_plots (the figures of notebook 01): what is drawn, checked against the inputs (the
inputs are not checked: matplotlib reports what it cannot draw)."""

import matplotlib

matplotlib.use("Agg")
import numpy as np

from helpers.approx_plots import plot_error_vs_degree, plot_errors, plot_functions
from helpers.plotting import CURVE_COLORS


def test_plot_functions_draws_the_values():
    _, ax = plot_functions({"f": np.sin, "g": np.cos}, 0, 1, title="t", ylabel="v")
    f_line, g_line = ax.get_lines()[:2]
    assert [f_line.get_label(), g_line.get_label()] == ["f", "g"]
    assert np.allclose(f_line.get_xdata(), np.linspace(0, 1, 801)) and np.allclose(g_line.get_ydata(),
                                                                                     np.cos(np.linspace(0, 1, 801)))
    assert [f_line.get_color(), g_line.get_color()] == CURVE_COLORS[:2]  # the shared palette
    assert ax.get_xlabel() == "x"


def test_plot_errors_marks_points_and_levels():
    _, ax = plot_errors({"e": np.sin}, 0, 3, title="t", points={"e": np.array([np.pi / 2])}, levels={"e": 1})
    marked = [line for line in ax.get_lines() if line.get_label().startswith("alternation points")]
    assert len(marked) == 1 and np.allclose(marked[0].get_ydata(), 1)
    assert sorted(line.get_ydata()[0] for line in ax.get_lines() if line.get_linestyle() == "--") == [-1, 1]
    assert ax.get_xlabel() == "x" and ax.get_ylabel() == "error f(x) - p(x)"  # no units to state


def test_plot_error_vs_degree_is_semilog_with_the_values():
    _, ax = plot_error_vs_degree(range(3), {"E": [1, 0.1, 0.01]}, title="t")
    assert ax.get_yscale() == "log"
    assert np.allclose(ax.get_lines()[0].get_ydata(), [1, 0.1, 0.01])
    assert list(ax.get_xticks()) == [0, 1, 2] and ax.get_ylabel() == "max |f - p| on [a, b]"


def test_a_constant_curve_is_broadcast():
    _, ax = plot_functions({"one": lambda x: 1.0}, 0, 1, title="t", ylabel="v")
    assert np.array_equal(ax.get_lines()[0].get_ydata(), np.ones(801))
