"""Figures for notebook 02 (identifying a function from samples), in the companion's style.

Each function draws one figure and returns it; the notebook ends the cell with ``plt.show()``.
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np
from matplotlib.figure import Figure

from helpers.plotting import COLORS, figure, label

Curve = Callable[[np.ndarray], np.ndarray]


def _samples(x, y) -> tuple[np.ndarray, np.ndarray]:
    """x, y as float arrays after checking: 1-D, real, equal lengths >= 2, finite."""
    x, y = np.asarray(x), np.asarray(y)
    for name, v in (("x", x), ("y", y)):
        if v.dtype.kind not in "iuf" or v.ndim != 1 or v.size < 2 or not np.all(np.isfinite(v)):
            raise ValueError(f"{name}: need a 1-D array of at least 2 finite real numbers, got {v!r:.60}")
    if x.size != y.size:
        raise ValueError(f"x, y: lengths differ ({x.size} x values, {y.size} y values)")
    return x.astype(float), y.astype(float)


def _curves(name: str, curves: dict) -> dict:
    if not isinstance(curves, dict) or not curves or not all(callable(f) for f in curves.values()):
        raise ValueError(f"{name}: need a non-empty dict of name -> callable, got {curves!r:.60}")
    return curves


def _legend_below(ax, ncols: int = 3) -> None:
    """The legend under the axes, off the curves (samples and fits fill the whole panel)."""
    if ax.get_legend_handles_labels()[0]:
        ax.legend(frameon=False, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncols=ncols)


def _mark_breaks(ax, breaks: Sequence[float]) -> None:
    for i, b in enumerate(breaks):
        ax.axvline(b, color=COLORS["accent"], ls="--", lw=1, label="breakpoint" if i == 0 else None)


def plot_samples(x: np.ndarray, y: np.ndarray, *, title: str = "The samples") -> Figure:
    """The samples (x_i, y_i) as dots."""
    x, y = _samples(x, y)
    fig, ax = figure()
    ax.plot(x, y, ".", color=COLORS["data"], label=f"{len(x)} samples")
    label(ax, title, "x", "f(x)")
    return fig


def plot_differences(x: np.ndarray, y: np.ndarray, orders: Sequence[int] = (1, 2, 3), *,
                     breaks: Sequence[float] = (), shade: tuple[float, float] | None = None) -> Figure:
    """The m-th differences D^m y_i, one panel per order, drawn at the stencil centres x_i + m h / 2.

    ``shade`` = (x_lo, x_hi) highlights a range, e.g. the stencils that straddle a break.  One legend for the
    figure, under the panels.
    """
    x, y = _samples(x, y)
    if not orders or any(isinstance(m, bool) or not isinstance(m, (int, np.integer)) or not 1 <= m < x.size
                         for m in orders):
        raise ValueError(f"orders: need integers from 1 to {x.size - 1}, got {orders!r}")
    fig, axes = figure(1, len(orders), size=(7.0, 2.3 * len(orders)))
    axes = axes if len(orders) > 1 else [axes]
    h = x[1] - x[0]
    for ax, m in zip(axes, orders):
        d = np.diff(y, m)
        ax.plot(x[:-m] + m * h / 2, d, ".-", ms=3, color=COLORS["data"], label="differences at the stencil centres")
        _mark_breaks(ax, breaks)
        if shade is not None:
            ax.axvspan(*shade, color=COLORS["accent"], alpha=0.15, lw=0, label="stencils that see the jump")
        label(ax, f"Differences of order {m}", "x (stencil centre)", f"$\\Delta^{m} y$", legend=False)
    handles, labels = axes[0].get_legend_handles_labels()  # every panel has the same entries: one legend
    fig.legend(handles, labels, loc="outside lower center", ncols=2, frameon=False)
    return fig


def plot_fit_beyond(x: np.ndarray, y: np.ndarray, fits: dict[str, Curve], *, margin: float = 1.0,
                    ylim: tuple[float, float] | None = None) -> Figure:
    """Samples and fitted curves evaluated densely on [x_0 - margin, x_n + margin]: between and beyond the samples."""
    x, y = _samples(x, y)
    _curves("fits", fits)
    if not (np.isfinite(margin) and margin >= 0):
        raise ValueError(f"margin: must be finite and >= 0, got {margin!r}")
    fig, ax = figure()
    t = np.linspace(x[0] - margin, x[-1] + margin, 2401)
    ax.plot(x, y, ".", color=COLORS["data"], label="samples")
    for (name, f), color in zip(fits.items(), (COLORS["fit"], COLORS["alt"], COLORS["extra"])):
        ax.plot(t, f(t), color=color, lw=1.2, label=name)
    ax.axvspan(x[0], x[-1], color=COLORS["muted"], alpha=0.08, lw=0)
    if ylim is not None:
        ax.set_ylim(*ylim)
    label(ax, "Fits between and beyond the samples (shaded: the sampled range)", "x", "f(x)", legend=False)
    _legend_below(ax, 1)
    return fig


def plot_gap_error(x: np.ndarray, errors: dict[str, Curve], *, per_gap: int = 20) -> Figure:
    """|fit - reference| on a dense grid inside [x_0, x_n] (log scale): the error between the samples."""
    x, _ = _samples(x, x)
    _curves("errors", errors)
    if isinstance(per_gap, bool) or not isinstance(per_gap, (int, np.integer)) or per_gap < 1:
        raise ValueError(f"per_gap: must be an integer >= 1, got {per_gap!r}")
    fig, ax = figure()
    t = np.linspace(x[0], x[-1], per_gap * (len(x) - 1) + 1)
    for (name, e), color in zip(errors.items(), (COLORS["fit"], COLORS["alt"], COLORS["extra"])):
        ax.semilogy(t, np.maximum(np.abs(e(t)), 1e-17), color=color, lw=1, label=name)
    label(ax, "Error between the samples", "x", "|fit - identified f| (units of f)", legend=False)
    _legend_below(ax, 2)
    return fig


def plot_singular_values(spectra: dict[str, np.ndarray]) -> Figure:
    """Singular values sigma_k / sigma_1 of design matrices (log scale), with the float64 round-off level."""
    if not isinstance(spectra, dict) or not spectra:
        raise ValueError(f"spectra: need a non-empty dict of name -> singular values, got {spectra!r:.60}")
    for name, s in spectra.items():
        s = np.asarray(s, dtype=float)
        if s.ndim != 1 or s.size == 0 or not s[0] > 0 or np.any(s < 0) or np.any(np.diff(s) > 0):
            raise ValueError(f"spectra: {name!r} must be non-negative, decreasing and start > 0")
    fig, ax = figure()
    for (name, s), color in zip(spectra.items(), (COLORS["fit"], COLORS["alt"], COLORS["extra"])):
        ax.semilogy(np.arange(1, len(s) + 1), s / s[0], "o-", ms=3, color=color, label=name)
    ax.axhline(np.finfo(float).eps, color=COLORS["muted"], ls=":", label="machine epsilon")
    label(ax, "Singular values of the design matrix", "index k", r"$\sigma_k / \sigma_1$", legend=False)
    _legend_below(ax, 2)
    return fig


def plot_identified(x: np.ndarray, y: np.ndarray, model: Curve, *, breaks: Sequence[float] = (),
                    title: str = "Samples and the identified function") -> Figure:
    """Top: samples and the identified function on a dense grid.  Bottom: residual at the samples."""
    x, y = _samples(x, y)
    if not callable(model):
        raise ValueError(f"model: must be callable, got {model!r:.60}")
    fig, (top, bottom) = figure(1, 2, size=(7.0, 6.0))
    t = np.linspace(x[0], x[-1], 2001)
    top.plot(x, y, ".", color=COLORS["data"], label="samples")
    top.plot(t, model(t), color=COLORS["fit"], lw=1.2, label="identified f(x)")
    _mark_breaks(top, breaks)
    label(top, title, "x", "f(x)", legend=False)
    _legend_below(top, 3)
    r = y - model(x)
    bottom.plot(x, r, ".", color=COLORS["fit"])
    _mark_breaks(bottom, breaks)
    bottom.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
    label(bottom, "Residual at the samples", "x", "$y_i - f(x_i)$ (units of f)", legend=False)
    return fig


def plot_coefficient_errors(labels: Sequence[str], errors: dict[str, np.ndarray]) -> Figure:
    """|computed - exact| per coefficient (log scale), one bar group per method."""
    if not labels or not isinstance(errors, dict) or not errors:
        raise ValueError("labels, errors: need term labels and a non-empty dict of name -> errors")
    for name, e in errors.items():
        if np.shape(e) != (len(labels),):
            raise ValueError(f"errors: {name!r} has shape {np.shape(e)}, need one value per label ({len(labels)})")
    fig, ax = figure()
    k = np.arange(len(labels))
    width = 0.8 / len(errors)
    for i, ((name, e), color) in enumerate(zip(errors.items(), (COLORS["fit"], COLORS["alt"], COLORS["extra"]))):
        ax.bar(k + (i - (len(errors) - 1) / 2) * width, np.maximum(np.abs(e), 1e-17), width, color=color, label=name)
    ax.set_yscale("log")
    ax.set_xticks(k, [f"${s}$" for s in labels])
    label(ax, "Coefficient errors: SVD least squares vs normal equations", "term",
          "|computed - exact coefficient|", legend=False)
    _legend_below(ax, 2)
    return fig
