"""Figures for notebook 01, approximating a function on an interval.

Every plot function returns ``(fig, ax)`` built with :func:`helpers.plotting.figure` and labelled with
:func:`helpers.plotting.label`; the notebook ends the cell with ``plt.show()``.  All quantities are
dimensionless (x and function values carry no units), so the axis labels carry none.  Curves are vectorised
callables (a scalar result is broadcast); the inputs are not checked beyond what matplotlib reports.
"""

from __future__ import annotations

from typing import Callable, Mapping, Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from helpers.norms import values
from helpers.plotting import COLORS, CURVE_COLORS as _CYCLE, figure, label

Function = Callable[[np.ndarray], np.ndarray]
X_LABEL = "x"


def plot_functions(curves: Mapping[str, Function], a: float, b: float, *, title: str, ylabel: str,
                   xlabel: str = X_LABEL, samples: int = 801, ylim: tuple[float, float] | None = None,
                   ax: Axes | None = None) -> tuple[Figure, Axes]:
    """Plot each ``label -> vectorised callable`` on [a, b]; the first curve is drawn thicker (the function)."""
    t = np.linspace(a, b, samples)
    fig, ax = figure() if ax is None else (ax.figure, ax)
    for i, (name, g) in enumerate(curves.items()):
        ax.plot(t, values(g, t), color=_CYCLE[i % len(_CYCLE)], label=name,
                linewidth=2.6 if i == 0 else 1.4, linestyle="-" if i < 2 else (0, (5, 2)))
    if ylim is not None:
        ax.set_ylim(*ylim)
    ax.axhline(0, color=COLORS["muted"], linewidth=0.7)
    label(ax, title, xlabel, ylabel)
    return fig, ax


def plot_errors(errors: Mapping[str, Function], a: float, b: float, *, title: str,
                points: Mapping[str, np.ndarray] | None = None, levels: Mapping[str, float] | None = None,
                ylabel: str = "error f(x) - p(x)", samples: int = 1601,
                ax: Axes | None = None) -> tuple[Figure, Axes]:
    """Plot error curves on [a, b]; mark ``points[label]`` on that curve and dash the lines +-``levels[label]``."""
    points, levels = points or {}, levels or {}
    t = np.linspace(a, b, samples)
    fig, ax = figure() if ax is None else (ax.figure, ax)
    for i, (name, e) in enumerate(errors.items()):
        color = _CYCLE[i % len(_CYCLE)]
        ax.plot(t, values(e, t), color=color, label=name)
        for level in [s * levels[name] for s in (-1, 1)] if name in levels else []:
            ax.axhline(level, color=color, linewidth=0.9, linestyle="--")
        if name in points:
            p = np.asarray(points[name], dtype=float)
            ax.plot(p, values(e, p), "o", color=COLORS["accent"], markersize=7, zorder=5,
                    label=f"alternation points ({len(p)})")
    ax.axhline(0, color=COLORS["muted"], linewidth=0.7)
    label(ax, title, X_LABEL, ylabel, legend=False)
    ax.legend(frameon=False, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncols=3)  # below: the curve
    # reaches the top and bottom of the axes at the alternation points
    return fig, ax


def plot_error_vs_degree(degrees: Sequence[int], errors: Mapping[str, Sequence[float]], *, title: str,
                         ylabel: str = "max |f - p| on [a, b]") -> tuple[Figure, Axes]:
    """Semi-log plot of the sup-norm error against the degree, one marked line per method (zeros not drawn)."""
    degrees = np.asarray(degrees)
    fig, ax = figure()
    markers = "os^Dv"
    for i, (name, err) in enumerate(errors.items()):
        ax.semilogy(degrees, err, marker=markers[i % len(markers)], color=_CYCLE[i % len(_CYCLE)], label=name)
    ax.axhline(np.finfo(float).eps, color=COLORS["muted"], linewidth=0.8, linestyle=":")
    ax.text(degrees[0], np.finfo(float).eps * 2, "machine epsilon", color=COLORS["muted"], fontsize=8)
    ax.set_xticks(degrees)
    label(ax, title, "degree n", ylabel)
    return fig, ax
