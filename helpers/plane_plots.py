"""Figures for notebook 04: point clouds with their planes, 2D projections, residual histograms.

Clouds are in a depth camera's frame (x right, y down, z forward); every figure shows them with x to the
right, z (depth) into the picture and -y up, so floors are at the bottom.  A surface's colour follows its
name (:data:`helpers.plotting.NAMED`: the floor or a table is always blue, the ceiling red, ...; other names take the
remaining colours in order, see :func:`helpers.plotting.surface_colors`), for its points and its translucent plane alike;
unexplained points are grey.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from helpers.planes import Plane, as_points
from helpers.plotting import COLORS, NAMED, SURFACE_COLORS, figure, label, surface_colors  # noqa: F401

_AXES = {"x": (0, 1.0, "x, right (m)"), "y": (1, -1.0, "height -y, up (m)"), "z": (2, 1.0, "depth z, forward (m)")}


_SEEN = {("x", "z"): "seen from above", ("x", "y"): "seen along the view", ("z", "y"): "seen from the side"}


def _view(points: np.ndarray) -> np.ndarray:
    """Camera coordinates to plotting coordinates (x, z, -y)."""
    return np.column_stack([points[:, 0], points[:, 2], -points[:, 1]])


def _check(points, masks, names):
    p = as_points(points, minimum=1)
    masks = [np.asarray(m, dtype=bool) for m in masks]
    if any(m.shape != (len(p),) for m in masks):
        raise ValueError(f"masks: need boolean masks of shape ({len(p)},)")
    if len(names) != len(masks):
        raise ValueError(f"names: need one name per mask, got {len(names)} for {len(masks)}")
    if len(masks) > len(SURFACE_COLORS):
        raise ValueError(f"masks: at most {len(SURFACE_COLORS)} surfaces can be coloured")
    return p, masks


def _patch(plane: Plane, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Grid over the rectangle, in the plane, that spans ``points`` projected onto it."""
    n = plane.normal
    u = np.cross(n, [0.0, 1.0, 0.0] if abs(n[1]) < 0.9 else [1.0, 0.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(n, u)
    origin = -plane.offset * n
    a, b = (points - origin) @ u, (points - origin) @ v
    s, t = np.meshgrid(np.linspace(a.min(), a.max(), 2), np.linspace(b.min(), b.max(), 2))
    corners = origin + s[..., None] * u + t[..., None] * v
    view = _view(corners.reshape(-1, 3)).reshape(2, 2, 3)
    return view[..., 0], view[..., 1], view[..., 2]


def cloud_3d(points, masks, names, planes=None, *, title: str, others: str = "other points",
             emphasise_others: bool = False, elev: float = 20.0, azim: float = -60.0,
             size: tuple[float, float] = (7.0, 5.5)) -> Figure:
    """3D scatter: points of ``masks[i]`` named ``names[i]`` in ``surface_colors(names)[i]``, the rest grey (or,
    with ``emphasise_others``, larger and in the accent colour: outliers), and (if given) ``planes[i]`` as a
    translucent patch spanning its own points."""
    p, masks = _check(points, masks, names)
    if planes is not None and len(planes) != len(masks):
        raise ValueError(f"planes: need one plane per mask, got {len(planes)} for {len(masks)}")
    fig, ax = figure(size=size, projection="3d")
    rest = ~np.any(masks, axis=0) if masks else np.ones(len(p), dtype=bool)
    view = _view(p)
    if rest.any():
        style = dict(s=4, color=COLORS["accent"], alpha=0.8) if emphasise_others else \
            dict(s=1, color=COLORS["muted"], alpha=0.35)
        ax.scatter(*view[rest].T, label=others, **style)
    for i, (m, name, colour) in enumerate(zip(masks, names, surface_colors(names))):
        ax.scatter(*view[m].T, s=1, color=colour, alpha=0.6, label=f"{name} ({m.sum()} points)")
        if planes is not None and m.sum() >= 3:
            ax.plot_surface(*_patch(planes[i], p[m]), color=colour, alpha=0.25, linewidth=0)
    ax.view_init(elev=elev, azim=azim)
    ax.set_box_aspect(np.ptp(view, axis=0) + 1e-9)
    label(ax, title, _AXES["x"][2], _AXES["z"][2], zlabel=_AXES["y"][2], legend=False)
    ax.legend(frameon=False, markerscale=8, loc="upper left", fontsize=8)
    return fig


def projections(points, masks, names, *, title: str, views=(("x", "z"), ("z", "y")),
                others: str = "other points") -> Figure:
    """2D projections (default: from above, x against depth; from the side, height against depth), the
    surfaces coloured as in :func:`cloud_3d`; these show what a 3D view hides behind the nearest surface."""
    p, masks = _check(points, masks, names)
    fig, axes = figure(len(views), size=(4.4 * len(views) + 1.4, 4.0))
    axes = axes if isinstance(axes, list) else [axes]
    rest = ~np.any(masks, axis=0) if masks else np.ones(len(p), dtype=bool)
    for ax, (h, v) in zip(axes, views):
        (ih, sh, lh), (iv, sv, lv) = _AXES[h], _AXES[v]
        for m, name, colour in zip(masks, names, surface_colors(names)):
            ax.scatter(sh * p[m, ih], sv * p[m, iv], s=1, color=colour, alpha=0.6, label=name)
        if rest.any():  # on top: the points no surface explains are what these views are for
            ax.scatter(sh * p[rest, ih], sv * p[rest, iv], s=1, color=COLORS["muted"], alpha=0.5, label=others)
        ax.set_aspect("equal", adjustable="datalim")
        seen = _SEEN.get((h, v), f"{v} against {h}")
        label(ax, f"{title}, {seen}", lh, lv, legend=False)
    fig.legend(*axes[-1].get_legend_handles_labels(), frameon=False, markerscale=8, fontsize=8,
               loc="outside right center")
    return fig


def residual_histogram(residuals, *, title: str, label_text: str = "signed distance to the plane",
                       sigma: float | None = None, bins: int = 60) -> Figure:
    """Histogram of signed point-to-plane distances in millimetres, with the Gaussian of standard deviation
    ``sigma`` (metres) and the same count overlaid when given."""
    r = np.asarray(residuals, dtype=float)
    if r.ndim != 1 or len(r) < 2 or not np.all(np.isfinite(r)):
        raise ValueError("residuals: need a 1-D array of at least 2 finite distances (metres)")
    if sigma is not None and not sigma > 0:
        raise ValueError(f"sigma: need a positive standard deviation, got {sigma!r}")
    fig, ax = figure()
    mm = 1e3 * r
    counts, edges, _ = ax.hist(mm, bins=bins, color=COLORS["data"], alpha=0.7, label=label_text)
    if sigma is not None:
        x = np.linspace(edges[0], edges[-1], 300)
        s = 1e3 * sigma
        width = edges[1] - edges[0]
        ax.plot(x, len(mm) * width * np.exp(-0.5 * (x / s) ** 2) / (s * np.sqrt(2 * np.pi)), color=COLORS["fit"],
                label=f"Gaussian, sigma = {s:.2f} mm")
    label(ax, title, "signed distance (mm)", "points per bin")
    return fig
