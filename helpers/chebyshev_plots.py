"""Figures for notebook 03 (Chebyshev polynomials; dimensionless): each returns ``(fig, ax)``, unchecked inputs."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import sympy as sp
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from helpers.chebyshev import X, chebyshev_T
from helpers.plotting import COLORS, CURVE_COLORS, figure, label, legend_below


def _numeric(f: object) -> Callable[[np.ndarray], np.ndarray]:
    """A vectorised function from a callable, or from a sympy expression in its one free symbol (x if none)."""
    if not isinstance(f, sp.Basic):
        return f
    func = sp.lambdify(sorted(f.free_symbols, key=str)[:1] or [X], f, "numpy")
    return lambda t: np.broadcast_to(np.asarray(func(t), dtype=float), np.shape(t))


def _finish(ax: Axes, title: str, ylabel: str) -> None:
    """Title and labels, x limited to the curves, the legend under the axes."""
    ax.set_xlim(-1, 1)
    label(ax, title, "x", ylabel, legend=False)
    legend_below(ax, 4)


def plot_chebyshev_by_parity(degrees: Sequence[int]) -> tuple[Figure, list[Axes]]:
    """Tₙ on [−1, 1] with y = ±1 marked: even n (even functions) left, odd n (odd functions) right."""
    t = np.linspace(-1, 1, 801)
    fig, axes = figure(2, size=(10.0, 4.6))
    for ax, parity, name in zip(axes, (0, 1), ("even", "odd")):
        chosen = sorted({int(n) for n in degrees if n % 2 == parity})
        if not chosen:
            ax.set_visible(False)
            continue
        for i, n in enumerate(chosen):
            ax.plot(t, chebyshev_T(n, t), color=CURVE_COLORS[i % len(CURVE_COLORS)], label=f"$T_{{{n}}}$")
        for level in (-1.0, 1.0):
            ax.axhline(level, color=COLORS["muted"], linewidth=0.8, linestyle=":")
        _finish(ax, f"{name} degrees: $T_n(-x) = {'' if parity == 0 else '-'}T_n(x)$", "$T_n(x)$")
    return fig, axes


def plot_equioscillation(error: object, reference: object, level: float, points: Sequence[float] | None = None, *,
                         title: str = "", error_label: str = "error",
                         reference_label: str = "reference") -> tuple[Figure, Axes]:
    """An ``error`` curve and a ``reference`` curve (dashed; each a callable or a sympy expression) on [−1, 1],
    with the band ±``level`` and the ``points`` where the error attains it."""
    t = np.linspace(-1, 1, 801)
    err = _numeric(error)
    fig, ax = figure()
    ax.plot(t, err(t), color=COLORS["fit"], label=error_label)
    ax.plot(t, _numeric(reference)(t), color=COLORS["data"], linestyle="--", label=reference_label)
    ax.axhline(level, color=COLORS["muted"], linewidth=0.8, linestyle=":", label=f"±{level:.6g}")
    ax.axhline(-level, color=COLORS["muted"], linewidth=0.8, linestyle=":")
    if points is not None:
        p = np.asarray(points, dtype=float)
        ax.plot(p, err(p), "o", color=COLORS["accent"], label="alternation points", clip_on=False, zorder=3)
    _finish(ax, title, "error")
    return fig, ax
