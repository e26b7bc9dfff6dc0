"""Figures for notebook 02 (identifying a function from samples): each returns its figure, unchecked inputs."""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
from matplotlib.figure import Figure

from helpers.plotting import COLORS, CURVE_COLORS, figure, label, legend_below

Curve = Callable[[np.ndarray], np.ndarray]


def _mark_breaks(ax, breaks: Sequence[float]) -> None:
    for i, b in enumerate(breaks):
        ax.axvline(b, color=COLORS["accent"], ls="--", lw=1, label="breakpoint" if i == 0 else None)


def plot_samples(x: np.ndarray, y: np.ndarray, *, title: str = "The samples") -> Figure:
    """The samples (x_i, y_i) as dots."""
    fig, ax = figure()
    ax.plot(x, y, ".", color=COLORS["data"], label=f"{len(x)} samples")
    label(ax, title, "x", "f(x)")
    return fig


def plot_differences(x: np.ndarray, y: np.ndarray, orders: Sequence[int] = (1, 2, 3), *,
                     breaks: Sequence[float] = (), shade: tuple[float, float] | None = None) -> Figure:
    """The m-th differences D^m y_i, one panel per order, at the stencil centres x_i + m h / 2, one legend below;
    ``shade`` = (x_lo, x_hi) highlights a range, e.g. the stencils that straddle a break."""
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


def plot_singular_values(spectra: dict[str, np.ndarray]) -> Figure:
    """Singular values sigma_k / sigma_1 of design matrices (log scale), with the float64 round-off level."""
    fig, ax = figure()
    for (name, s), color in zip(spectra.items(), CURVE_COLORS[1:4]):
        ax.semilogy(np.arange(1, len(s) + 1), s / s[0], "o-", ms=3, color=color, label=name)
    ax.axhline(np.finfo(float).eps, color=COLORS["muted"], ls=":", label="machine epsilon")
    label(ax, "Singular values of the design matrix", "index k", r"$\sigma_k / \sigma_1$", legend=False)
    legend_below(ax, 2)
    return fig


def plot_identified(x: np.ndarray, y: np.ndarray, model: Curve, *, breaks: Sequence[float] = (),
                    title: str = "Samples and the identified function") -> Figure:
    """Top: samples and the identified function on a dense grid.  Bottom: residual at the samples."""
    fig, (top, bottom) = figure(1, 2, size=(7.0, 6.0))
    t = np.linspace(x[0], x[-1], 2001)
    top.plot(x, y, ".", color=COLORS["data"], label="samples")
    top.plot(t, model(t), color=COLORS["fit"], lw=1.2, label="identified f(x)")
    _mark_breaks(top, breaks)
    label(top, title, "x", "f(x)", legend=False)
    legend_below(top, 3)
    r = y - model(x)
    bottom.plot(x, r, ".", color=COLORS["fit"])
    _mark_breaks(bottom, breaks)
    bottom.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
    label(bottom, "Residual at the samples", "x", "$y_i - f(x_i)$ (units of f)", legend=False)
    return fig


def plot_coefficient_errors(labels: Sequence[str], errors: dict[str, np.ndarray]) -> Figure:
    """|computed - exact| per coefficient (log scale), one bar group per method."""
    fig, ax = figure()
    k = np.arange(len(labels))
    width = 0.8 / len(errors)
    for i, ((name, e), color) in enumerate(zip(errors.items(), CURVE_COLORS[1:4])):
        ax.bar(k + (i - (len(errors) - 1) / 2) * width, np.maximum(np.abs(e), 1e-17), width, color=color, label=name)
    ax.set_yscale("log")
    ax.set_xticks(k, [f"${s}$" for s in labels])
    label(ax, "Coefficient errors: SVD least squares vs normal equations", "term",
          "|computed - exact coefficient|", legend=False)
    legend_below(ax, 2)
    return fig
