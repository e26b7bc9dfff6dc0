"""Figures (and one text formatter) for notebook 01, approximating a function on an interval.

Every plot function returns ``(fig, ax)`` built with :func:`helpers.plotting.figure` and labelled with
:func:`helpers.plotting.label`; the notebook ends the cell with ``plt.show()``.  All quantities are
dimensionless (x and function values carry no units), so the axis labels carry none.
"""

from __future__ import annotations

from typing import Callable, Mapping, Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.polynomial import Polynomial

from helpers import checks
from helpers.norms import evaluate
from helpers.plotting import COLORS, CURVE_COLORS as _CYCLE, figure, label

Function = Callable[[np.ndarray], np.ndarray]
X_LABEL = "x"


def _curves(curves: Mapping[str, Function], name: str) -> Mapping[str, Function]:
    if not isinstance(curves, Mapping) or not curves:
        raise (TypeError if not isinstance(curves, Mapping) else ValueError)(
            f"{name}: need a non-empty mapping label -> curve")
    return curves


def _samples(samples: int) -> int:
    return checks.integer(samples, "samples", minimum=2)


def _values(values: Sequence[float], name: str, *, positive: bool = False) -> np.ndarray:
    """A 1-D float array of finite values >= 0 (> 0 when ``positive``: a log axis), checked, naming ``name``."""
    out = checks.real_array(values, name, ndim=1, min_rows=1)
    if np.any(out <= 0 if positive else out < 0):
        raise ValueError(f"{name}: values must be finite and {'> 0' if positive else '>= 0'} (log axis), "
                         f"got {out.tolist()}")
    return out


def plot_functions(curves: Mapping[str, Function], a: float, b: float, *, title: str, ylabel: str,
                   xlabel: str = X_LABEL, samples: int = 801, ylim: tuple[float, float] | None = None,
                   ax: Axes | None = None) -> tuple[Figure, Axes]:
    """Plot each ``label -> vectorised callable`` on [a, b]; the first curve is drawn thicker (the function)."""
    a, b = checks.interval(a, b)
    curves = _curves(curves, "curves")
    t = np.linspace(a, b, _samples(samples))
    fig, ax = figure() if ax is None else (ax.figure, ax)
    for i, (name, g) in enumerate(curves.items()):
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
    a, b = checks.interval(a, b)
    errors = _curves(errors, "errors")
    points, levels = points or {}, levels or {}
    for name, level in levels.items():
        checks.real(level, f"levels[{name!r}]", nonnegative=True)
    t = np.linspace(a, b, _samples(samples))
    fig, ax = figure() if ax is None else (ax.figure, ax)
    for i, (name, e) in enumerate(errors.items()):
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
    label(ax, title, X_LABEL, ylabel, legend=False)
    ax.legend(frameon=False, loc="upper center", bbox_to_anchor=(0.5, -0.14), ncols=3)  # below: the curve
    # reaches the top and bottom of the axes at the alternation points
    return fig, ax


def plot_error_vs_degree(degrees: Sequence[int], errors: Mapping[str, Sequence[float]], *, title: str,
                         ylabel: str = "max |f - p| on [a, b]") -> tuple[Figure, Axes]:
    """Semi-log plot of the sup-norm error against the degree, one marked line per method (zeros not drawn)."""
    if isinstance(degrees, (str, bytes)) or not isinstance(degrees, (Sequence, np.ndarray, range)):
        raise TypeError(f"degrees: need a sequence of non-negative integers, got {degrees!r}")
    if len(degrees) == 0:
        raise ValueError("degrees: need at least one degree")
    degrees = np.array([checks.integer(d, "degrees", minimum=0) for d in degrees])
    errors = _curves(errors, "errors")
    fig, ax = figure()
    markers = "os^Dv"
    for i, (name, err) in enumerate(errors.items()):
        err = _values(err, f"errors[{name!r}]")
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
    """Log-log plot of deviations against the grid step, with dotted reference lines of slope ``orders``.

    Each reference line c dx^k runs a factor 3 (or more) above the curve whose fitted log-log slope is closest to
    k (c = 3 max dev/dx^k over that curve), so it shows the slope beside the data without covering it.
    """
    steps = _values(steps, "steps", positive=True)
    deviations = _curves(deviations, "deviations")
    devs = {}
    for name, dev in deviations.items():
        devs[name] = _values(dev, f"deviations[{name!r}]", positive=True)
        if devs[name].shape != steps.shape:
            raise ValueError(f"deviations[{name!r}]: {devs[name].size} values for {steps.size} steps")
    orders = list(orders)
    for order in orders:
        checks.real(order, "orders", positive=True)
    fig, ax = figure()
    for i, (name, dev) in enumerate(devs.items()):
        ax.loglog(steps, dev, marker="os"[i % 2], color=_CYCLE[i % len(_CYCLE)], label=name)
    end = int(np.argmin(steps))
    slopes = {name: np.polyfit(np.log(steps), np.log(dev), 1)[0] if len(np.unique(steps)) > 1 else np.nan
              for name, dev in devs.items()}
    for order in orders:
        matched = min(devs, key=lambda name: abs(slopes[name] - order) if np.isfinite(slopes[name]) else 0)
        c = 3 * float(np.max(devs[matched] / steps ** order))
        ax.loglog(steps, c * steps ** order, ":", color=COLORS["muted"], linewidth=1)
        ax.text(steps[end], c * steps[end] ** order, f"  slope {order}", color=COLORS["muted"], fontsize=8,
                va="center")
    label(ax, title, "grid step Δx", ylabel)
    return fig, ax


def power_coefficients(poly, degree: int) -> np.ndarray:
    """The coefficients c_0..c_degree of ``poly`` in the power basis of x (any numpy series; zero-padded)."""
    degree = checks.integer(degree, "degree", minimum=0)
    if not hasattr(poly, "convert"):
        raise TypeError(f"poly: must be a numpy.polynomial series, got {type(poly).__name__}")
    coef = np.asarray(poly.convert(kind=Polynomial).coef, dtype=float)
    if len(coef) > degree + 1 and np.any(coef[degree + 1:] != 0):
        raise ValueError(f"degree: the polynomial has degree {len(coef) - 1} > {degree}")
    return np.r_[coef, np.zeros(max(0, degree + 1 - len(coef)))][:degree + 1]


def polynomial_text(poly, digits: int = 4, var: str = "x") -> str:
    """The polynomial in the power basis as text, e.g. ``1.6002 x``; coefficients below round-off print as 0.

    Coefficients smaller than 1e-12 times the largest are dropped, so tiny round-off of either sign never
    changes the text (stable notebook output).
    """
    if not hasattr(poly, "convert"):
        raise TypeError(f"poly: must be a numpy.polynomial series, got {type(poly).__name__}")
    digits = checks.integer(digits, "digits", minimum=0)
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
