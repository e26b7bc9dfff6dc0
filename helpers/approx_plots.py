"""Figures for notebook 01, each ``(fig, ax)`` from :func:`helpers.plotting.figure`: curves are vectorised callables
(a scalar result broadcast); x and the values are dimensionless, so the labels carry no units."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from helpers.norms import Function, values
from helpers.plotting import COLORS, CURVE_COLORS, figure, label, legend_below

def plot_functions(curves: Mapping[str, Function], a: float, b: float, *, title: str,
                   ylabel: str) -> tuple[Figure, Axes]:
    """Each ``label -> callable`` on 801 points of [a, b]; the first curve (the function) drawn thicker."""
    t = np.linspace(a, b, 801)
    fig, ax = figure()
    for i, (name, g) in enumerate(curves.items()):
        ax.plot(t, values(g, t), color=CURVE_COLORS[i % len(CURVE_COLORS)], label=name,
                linewidth=2.6 if i == 0 else 1.4, linestyle="-" if i < 2 else (0, (5, 2)))
    ax.axhline(0, color=COLORS["muted"], linewidth=0.7)
    label(ax, title, "x", ylabel)
    return fig, ax


def plot_errors(errors: Mapping[str, Function], a: float, b: float, *, title: str,
                points: Mapping[str, np.ndarray] | None = None,
                levels: Mapping[str, float] | None = None) -> tuple[Figure, Axes]:
    """Error curves on [a, b]; ``points[label]`` marked on that curve, the lines +-``levels[label]`` dashed."""
    points, levels = points or {}, levels or {}
    t = np.linspace(a, b, 1601)
    fig, ax = figure()
    for i, (name, e) in enumerate(errors.items()):
        color = CURVE_COLORS[i % len(CURVE_COLORS)]
        ax.plot(t, values(e, t), color=color, label=name)
        for level in [s * levels[name] for s in (-1, 1)] if name in levels else []:
            ax.axhline(level, color=color, linewidth=0.9, linestyle="--")
        if name in points:
            p = np.asarray(points[name], dtype=float)
            ax.plot(p, values(e, p), "o", color=COLORS["accent"], markersize=7, zorder=5,
                    label=f"alternation points ({len(p)})")
    ax.axhline(0, color=COLORS["muted"], linewidth=0.7)
    label(ax, title, "x", "error f(x) - p(x)", legend=False)
    legend_below(ax, 3, y=-0.14)  # the curve reaches the top and bottom of the axes at the alternation points
    return fig, ax


def plot_error_vs_degree(degrees: Sequence[int], errors: Mapping[str, Sequence[float]], *,
                         title: str) -> tuple[Figure, Axes]:
    """Semi-log plot of the sup-norm error against the degree, one marked line per method (zeros not drawn)."""
    degrees = np.asarray(degrees)
    fig, ax = figure()
    for i, (name, err) in enumerate(errors.items()):
        ax.semilogy(degrees, err, marker="os^Dv"[i % 5], color=CURVE_COLORS[i % len(CURVE_COLORS)], label=name)
    ax.axhline(np.finfo(float).eps, color=COLORS["muted"], linewidth=0.8, linestyle=":")
    ax.text(degrees[0], np.finfo(float).eps * 2, "machine epsilon", color=COLORS["muted"], fontsize=8)
    ax.set_xticks(degrees)
    label(ax, title, "degree n", "max |f - p| on [a, b]")
    return fig, ax
