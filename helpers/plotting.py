"""The companion's figure style, shared by every notebook.

Every figure is made by :func:`figure`, so all notebooks share one size, font,
colour cycle and grid.  The style is applied through ``matplotlib.rc_context``
around figure creation and through explicit artist settings, so importing this
module changes no global style.

One exception, made on purpose: inside a Jupyter (IPython) kernel whose matplotlib
backend is a non-interactive one such as Agg -- what a kernel gets when the shell
that started Jupyter set ``MPLBACKEND=Agg``, common on servers and CI machines --
importing this module switches to the inline backend (``%matplotlib inline``), so
that figures appear in the notebook.  Elsewhere (scripts, tests) nothing changes.
"""

from __future__ import annotations

import matplotlib
import matplotlib.pyplot as plt
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from helpers import checks

#: Backends that draw nowhere on screen (``matplotlib.backends.BackendFilter.NON_INTERACTIVE``).
NON_INTERACTIVE = ("agg", "cairo", "pdf", "pgf", "ps", "svg", "template")


def draw_inline_in_kernel() -> bool:
    """In a Jupyter kernel with a non-interactive backend, switch to the inline backend; True if it did.

    A kernel keeps the ``MPLBACKEND`` of the shell that started it; with ``Agg`` its figures would be drawn
    off-screen and never shown.  Outside a kernel (no IPython, or a terminal IPython) nothing happens."""
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython is pinned in environment.txt
        return False
    shell = get_ipython()
    if shell is None or getattr(shell, "kernel", None) is None:
        return False
    backend = matplotlib.get_backend(auto_select=False)
    if backend is None or backend.lower() not in NON_INTERACTIVE:
        return False
    shell.run_line_magic("matplotlib", "inline")
    return True


draw_inline_in_kernel()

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
    """Colours of the surfaces ``names`` of one figure: a name in NAMED has its fixed colour; the others take,
    in order, the colours of SURFACE_COLORS that no named surface of the figure uses."""
    names = list(names)
    if len(names) > len(SURFACE_COLORS):
        raise ValueError(f"names: at most {len(SURFACE_COLORS)} surfaces can be coloured, got {len(names)}")
    fixed = {NAMED[n] for n in names if n in NAMED}
    free = iter([k for k in range(len(SURFACE_COLORS)) if k not in fixed])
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
    """Create a figure in the companion style.

    Returns ``(fig, ax)`` for a single panel, else ``(fig, axes)`` with ``axes``
    a flat list.  ``projection="3d"`` gives 3D axes.
    """
    ncols, nrows = checks.integer(ncols, "ncols", minimum=1), checks.integer(nrows, "nrows", minimum=1)
    if size is None:
        size = (SIZE[0], SIZE[1] * nrows) if ncols == 1 else (SIZE[0] * min(ncols, 2) * 0.75, SIZE[1] * nrows)
    with plt.rc_context(STYLE):
        kw = {"subplot_kw": {"projection": projection}} if projection else {}
        fig, axes = plt.subplots(nrows, ncols, figsize=size, layout="constrained", squeeze=False, **kw)
    flat = [ax for row in axes for ax in row]
    for ax in flat:
        _style_axes(ax)
    return fig, (flat[0] if len(flat) == 1 else flat)


def _style_axes(ax: Axes) -> None:
    ax.set_prop_cycle(STYLE["axes.prop_cycle"])
    if ax.name != "3d":
        ax.grid(True, alpha=0.3)
        ax.spines[["top", "right"]].set_visible(False)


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
