import matplotlib

matplotlib.use("Agg")

import numpy as np

from helpers import identify_plots as plots

x = np.linspace(0, 10, 101)
y = np.where(x <= 5, 10 * x - x**2, 25 + (x - 5) ** 3 / 2)


def labelled(ax):
    return ax.get_title() and ax.get_xlabel() and ax.get_ylabel()


def test_samples_and_differences():
    fig = plots.plot_samples(x, y)
    assert labelled(fig.axes[0]) and fig.axes[0].get_legend() is not None
    fig = plots.plot_differences(x, y, (1, 2, 3), breaks=(5.0,), shade=(4.7, 5.1))
    assert len(fig.axes) == 3 and all(labelled(ax) for ax in fig.axes)
    centres = fig.axes[2].lines[0].get_xdata()   # third differences drawn at the stencil centres
    np.testing.assert_allclose(centres, x[:-3] + 0.15)
    np.testing.assert_allclose(fig.axes[2].lines[0].get_ydata(), np.diff(y, 3))
    assert [ax.get_legend() for ax in fig.axes] == [None, None, None] and len(fig.legends) == 1   # one, for all


def test_singular_values_and_coefficient_errors():
    fig = plots.plot_singular_values({"A": np.array([4.0, 2.0, 1e-3])})
    np.testing.assert_allclose(fig.axes[0].lines[0].get_ydata(), [1, 0.5, 2.5e-4])
    fig = plots.plot_coefficient_errors(["1", "x"], {"svd": np.array([1e-12, 0.0]), "normal": np.array([1e-8, 1e-9])})
    assert fig.axes[0].get_yscale() == "log" and len(fig.axes[0].patches) == 4


def test_identified_shows_the_residual():
    fig = plots.plot_identified(x, y, lambda t: np.where(t <= 5, 10 * t - t**2, 25 + (t - 5) ** 3 / 2),
                                breaks=(5.0,))
    top, bottom = fig.axes
    assert labelled(top) and labelled(bottom)
    np.testing.assert_allclose(bottom.lines[0].get_ydata(), 0, atol=1e-12)
    assert top.get_legend() is not None and bottom.get_legend() is None    # the legend once, not per panel
