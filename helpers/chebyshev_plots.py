"""Figures for notebook 03 (Chebyshev polynomials), in the companion style of :mod:`helpers.plotting`.

Every function returns ``(fig, ax)``; the notebook calls ``plt.show()``.  Inputs are not checked here
(the notebook passes what it has just computed; matplotlib and sympy report the rest).  All quantities here are
dimensionless (x ∈ [−1, 1] and polynomial values).
"""

from __future__ import annotations

from typing import Callable, Mapping, Sequence

import numpy as np
import sympy as sp
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from helpers.chebyshev import X, chebyshev_T
from helpers.plotting import COLORS, CURVE_COLORS as _CYCLE, figure, label


def _numeric(f: object, x: sp.Symbol) -> Callable[[np.ndarray], np.ndarray]:
    """A vectorised numpy function from a sympy expression in ``x`` (any symbol of that name) or a callable."""
    if isinstance(f, sp.Basic):
        namesakes = [v for v in f.free_symbols if v.name == x.name] or [x]
        func = sp.lambdify(namesakes[0], f, "numpy")
        return lambda t: np.broadcast_to(np.asarray(func(t), dtype=float), np.shape(t))
    return lambda t: np.asarray(f(t), dtype=float)


def _legend_below(ax: Axes, ncols: int) -> None:
    ax.legend(frameon=False, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=ncols)


def plot_polynomials(curves: Mapping[str, object], *, x: sp.Symbol = X, interval: Sequence[float] = (-1.0, 1.0),
                     title: str = "", ylabel: str = "polynomial value", samples: int = 801,
                     ax: Axes | None = None) -> tuple[Figure, Axes]:
    """Plot each ``label → curve`` (sympy expression in ``x`` or callable) on ``interval``, with y = ±1 marked.

    Draws into ``ax`` if given, else into a new figure.
    """
    t = np.linspace(interval[0], interval[1], samples)
    fig, ax = figure() if ax is None else (ax.figure, ax)
    for i, (name, f) in enumerate(curves.items()):
        ax.plot(t, _numeric(f, x)(t), color=_CYCLE[i % len(_CYCLE)], label=name)
    for level in (-1.0, 1.0):
        ax.axhline(level, color=COLORS["muted"], linewidth=0.8, linestyle=":")
    ax.set_xlim(t[0], t[-1])
    label(ax, title, "x", ylabel)
    _legend_below(ax, min(len(curves), 4))
    return fig, ax


def plot_chebyshev_by_parity(degrees: Sequence[int], *, x: sp.Symbol = X) -> tuple[Figure, list[Axes]]:
    """Tₙ on [−1, 1] for the given degrees: even n (even functions) left, odd n (odd functions) right."""
    degrees = sorted({int(n) for n in degrees})
    fig, axes = figure(2, size=(10.0, 4.6))
    for ax, parity, name in zip(axes, (0, 1), ("even", "odd")):
        chosen = [n for n in degrees if n % 2 == parity]
        if chosen:
            plot_polynomials({f"$T_{{{n}}}$": chebyshev_T(n, x) for n in chosen}, x=x, ax=ax,
                             title=f"{name} degrees: $T_n(-x) = {'' if parity == 0 else '-'}T_n(x)$",
                             ylabel="$T_n(x)$")
        else:
            ax.set_visible(False)
    return fig, axes


def plot_equioscillation(error: object, reference: object, level: float, points: Sequence[float] | None = None, *,
                         x: sp.Symbol = X, interval: Sequence[float] = (-1.0, 1.0), title: str = "",
                         error_label: str = "error", reference_label: str = "reference",
                         samples: int = 801) -> tuple[Figure, Axes]:
    """Overlay an ``error`` curve and a ``reference`` curve (dashed) with the band ±``level`` and the ``points``
    where the error attains it."""
    t = np.linspace(interval[0], interval[1], samples)
    err, ref = _numeric(error, x), _numeric(reference, x)
    fig, ax = figure()
    ax.plot(t, err(t), color=COLORS["fit"], label=error_label)
    ax.plot(t, ref(t), color=COLORS["data"], linestyle="--", label=reference_label)
    ax.axhline(level, color=COLORS["muted"], linewidth=0.8, linestyle=":", label=f"±{level:.6g}")
    ax.axhline(-level, color=COLORS["muted"], linewidth=0.8, linestyle=":")
    if points is not None:
        p = np.asarray(points, dtype=float)
        ax.plot(p, err(p), "o", color=COLORS["accent"], label="alternation points", clip_on=False, zorder=3)
    ax.set_xlim(t[0], t[-1])
    label(ax, title, "x", "error")
    _legend_below(ax, 4)
    return fig, ax
