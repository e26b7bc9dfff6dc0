"""The companion's one figure style: every figure is made by :func:`figure` (one size, font, colour cycle and grid),
applied through ``matplotlib.rc_context`` and the artists' own settings, so importing this changes no global style.
"""

from __future__ import annotations

import itertools

import matplotlib.pyplot as plt
from matplotlib.axes import Axes
from matplotlib.figure import Figure

#: Colours by role, so the same quantity has the same colour in every notebook.
COLORS = {
    "data": "#1f77b4",  # samples, measured points, the function itself
    "fit": "#d62728",  # the best/identified approximation
    "alt": "#2ca02c",  # a second method for comparison
    "extra": "#9467bd",  # a third curve
    "muted": "#7f7f7f",  # reference lines, outliers
    "accent": "#ff7f0e",  # marked points (alternation points, breakpoints)
}

#: Colour cycle for figures with several curves (one per curve, in order): the roles above, then two more.
CURVE_COLORS = [COLORS[k] for k in ("data", "fit", "alt", "extra", "accent", "muted")] + ["#8c564b", "#e377c2"]

#: Colour per surface, used by every point-cloud figure.
SURFACE_COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"]

#: Fixed colour (index into SURFACE_COLORS) of the surfaces every notebook names.
NAMED = {"floor": 0, "table": 0, "ceiling": 1, "left wall": 2, "right wall": 3, "far wall": 4, "near wall": 5}


def surface_colors(names) -> list[str]:
    """Colours of the surfaces ``names`` of one figure: a name in NAMED has its fixed colour; the others take, in
    order, the colours of SURFACE_COLORS that no named surface of the figure uses (round again past the last)."""
    names = list(names)
    fixed = {NAMED[n] for n in names if n in NAMED}
    free = itertools.cycle([k for k in range(len(SURFACE_COLORS)) if k not in fixed])
    return [SURFACE_COLORS[NAMED[n]] if n in NAMED else SURFACE_COLORS[next(free)] for n in names]


STYLE = {
    "figure.dpi": 100,
    "savefig.dpi": 100,
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "legend.fontsize": 9,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "lines.linewidth": 1.6,
    "axes.prop_cycle": plt.cycler(color=list(COLORS.values())),
}

#: Default figure size in inches (width, height).
SIZE = (7.0, 4.2)


def figure(ncols: int = 1, nrows: int = 1, *, size: tuple[float, float] | None = None,
           projection: str | None = None) -> tuple[Figure, Axes | list[Axes]]:
    """A figure in the companion style: ``(fig, ax)`` for one panel, else ``(fig, axes)`` with ``axes`` a flat list;
    ``projection="3d"`` gives 3D axes."""
    if size is None:
        size = (SIZE[0], SIZE[1] * nrows) if ncols == 1 else (SIZE[0] * min(ncols, 2) * 0.75, SIZE[1] * nrows)
    with plt.rc_context(STYLE):
        kw = {"subplot_kw": {"projection": projection}} if projection else {}
        fig, axes = plt.subplots(nrows, ncols, figsize=size, layout="constrained", squeeze=False, **kw)
    flat = [ax for row in axes for ax in row]
    for ax in flat:
        ax.set_prop_cycle(STYLE["axes.prop_cycle"])
        if ax.name != "3d":
            ax.grid(True, alpha=0.3)
            ax.spines[["top", "right"]].set_visible(False)
    return fig, (flat[0] if len(flat) == 1 else flat)


def legend_below(ax: Axes, ncols: int, y: float = -0.16) -> None:
    """The legend under the axes (at ``y``, in axes units), off curves that fill the whole panel."""
    ax.legend(frameon=False, loc="upper center", bbox_to_anchor=(0.5, y), ncols=ncols)


def label(ax: Axes, title: str, xlabel: str, ylabel: str, *, zlabel: str | None = None,
          legend: bool = True) -> Axes:
    """Set the title and axis labels (give units in the label, e.g. ``"x (m)"``) and draw the legend."""
    ax.set_title(title)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if zlabel is not None:
        ax.set_zlabel(zlabel)
    if legend and ax.get_legend_handles_labels()[0]:
        ax.legend(frameon=False)
    return ax
