"""Figures (and one text formatter) for notebook 01, approximating a function on an interval.

Every plot function returns ``(fig, ax)`` built with :func:`helpers.plotting.figure` and labelled with
:func:`helpers.plotting.label`; the notebook ends the cell with ``plt.show()``.  All quantities are
dimensionless (x and function values carry no units).
"""

from __future__ import annotations

from typing import Callable, Mapping, Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.polynomial import Polynomial

from helpers.approx import check_interval, evaluate
from helpers.plotting import COLORS, figure, label

Function = Callable[[np.ndarray], np.ndarray]
_CYCLE = [COLORS[k] for k in ("data", "fit", "alt", "extra", "accent", "muted")] + ["#8c564b", "#e377c2"]


def _curves(curves: Mapping[str, Function], name: str) -> Mapping[str, Function]:
    if not curves:
        raise ValueError(f"{name}: need at least one curve")
    return curves


def plot_functions(curves: Mapping[str, Function], a: float, b: float, *, title: str, ylabel: str,
                   xlabel: str = "x", samples: int = 801, ylim: tuple[float, float] | None = None,
                   ax: Axes | None = None) -> tuple[Figure, Axes]:
    """Plot each ``label -> vectorised callable`` on [a, b]; the first curve is drawn thicker (the function)."""
    a, b = check_interval(a, b)
    t = np.linspace(a, b, int(samples))
    fig, ax = figure() if ax is None else (ax.figure, ax)
    for i, (name, g) in enumerate(_curves(curves, "curves").items()):
        ax.plot(t, evaluate(g, t, name), color=_CYCLE[i % len(_CYCLE)], label=name,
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
    a, b = check_interval(a, b)
    points, levels = points or {}, levels or {}
    t = np.linspace(a, b, int(samples))
    fig, ax = figure() if ax is None else (ax.figure, ax)
    for i, (name, e) in enumerate(_curves(errors, "errors").items()):
        color = _CYCLE[i % len(_CYCLE)]
        ax.plot(t, evaluate(e, t, name), color=color, label=name)
        if name in levels:
            for sign in (-1, 1):
                ax.axhline(sign * levels[name], color=color, linewidth=0.9, linestyle="--")
        if name in points:
            p = np.asarray(points[name], dtype=float)
            ax.plot(p, evaluate(e, p, name), "o", color=COLORS["accent"], markersize=7, zorder=5,
                    label=f"alternation points ({len(p)})")
    ax.axhline(0, color=COLORS["muted"], linewidth=0.7)
    label(ax, title, "x", ylabel, legend=False)
    ax.legend(frameon=False, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncols=3)  # below: the curve
    # reaches the top and bottom of the axes at the alternation points
    return fig, ax


def plot_error_vs_degree(degrees: Sequence[int], errors: Mapping[str, Sequence[float]], *, title: str,
                         ylabel: str = "max |f - p| on [a, b]") -> tuple[Figure, Axes]:
    """Semi-log plot of the sup-norm error against the degree, one marked line per method."""
    degrees = np.asarray(degrees)
    fig, ax = figure()
    markers = "os^Dv"
    for i, (name, err) in enumerate(_curves(errors, "errors").items()):
        err = np.asarray(err, dtype=float)
        if err.shape != degrees.shape:
            raise ValueError(f"errors[{name!r}]: {err.size} values for {degrees.size} degrees")
        ax.semilogy(degrees, err, marker=markers[i % len(markers)], color=_CYCLE[i % len(_CYCLE)], label=name)
    ax.axhline(np.finfo(float).eps, color=COLORS["muted"], linewidth=0.8, linestyle=":")
    ax.text(degrees[0], np.finfo(float).eps * 2, "machine epsilon", color=COLORS["muted"], fontsize=8)
    ax.set_xticks(degrees)
    label(ax, title, "degree n", ylabel)
    return fig, ax


def plot_grid_convergence(steps: Sequence[float], deviations: Mapping[str, Sequence[float]], *, title: str,
                          ylabel: str, orders: Sequence[int] = (1, 2)) -> tuple[Figure, Axes]:
    """Log-log plot of deviations against the grid step, with dotted reference lines of slope ``orders``."""
    steps = np.asarray(steps, dtype=float)
    fig, ax = figure()
    for i, (name, dev) in enumerate(_curves(deviations, "deviations").items()):
        ax.loglog(steps, np.asarray(dev, dtype=float), marker="os"[i % 2], color=_CYCLE[i % len(_CYCLE)],
                  label=name)
    top = max(float(np.max(np.asarray(d, dtype=float))) for d in deviations.values())
    for order in orders:
        ax.loglog(steps, top * (steps / steps.max()) ** order, ":", color=COLORS["muted"], linewidth=1)
        ax.text(steps[-1], top * (steps[-1] / steps.max()) ** order, f"  slope {order}", color=COLORS["muted"],
                fontsize=8, va="center")
    label(ax, title, "grid step h", ylabel)
    return fig, ax


def power_coefficients(poly, degree: int) -> np.ndarray:
    """The coefficients c_0..c_degree of ``poly`` in the power basis of x (any numpy series; zero-padded)."""
    coef = np.asarray(poly.convert(kind=Polynomial).coef, dtype=float)
    if len(coef) > degree + 1 and np.any(coef[degree + 1:] != 0):
        raise ValueError(f"degree: the polynomial has degree {len(coef) - 1} > {degree}")
    return np.r_[coef, np.zeros(max(0, degree + 1 - len(coef)))][:degree + 1]


def polynomial_text(poly, digits: int = 4, var: str = "x") -> str:
    """The polynomial in the power basis as text, e.g. ``1.6002 x``; coefficients below round-off print as 0.

    Coefficients smaller than 1e-12 times the largest are dropped, so tiny round-off of either sign never
    changes the text (stable notebook output).
    """
    coef = np.asarray(poly.convert(kind=Polynomial).coef, dtype=float)
    scale = float(np.max(np.abs(coef))) if coef.size else 0.0
    terms = []
    for k, c in enumerate(coef):
        if abs(c) <= 1e-12 * scale or round(c, digits) == 0:
            continue
        power = "" if k == 0 else (f" {var}" if k == 1 else f" {var}^{k}")
        sign = "-" if c < 0 else "+"
        terms.append((sign, f"{abs(c):.{digits}f}{power}"))
    if not terms:
        return "0"
    text = ("-" if terms[0][0] == "-" else "") + terms[0][1]
    return text + "".join(f" {s} {t}" for s, t in terms[1:])
