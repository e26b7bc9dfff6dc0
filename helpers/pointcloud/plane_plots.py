"""Figures of notebook 04, each returning ``(fig, ax)`` or ``(fig, axes)``; no input checks.  Camera-frame clouds
are shown with x right, depth into the picture and -y up; a surface's colour follows its name
(:func:`helpers.plotting.surface_colors`), points on no surface are grey.
"""

from __future__ import annotations

import numpy as np

from helpers.pointcloud.planes import Plane, unit_vector
from helpers.pointcloud.scene_plots import VIEW_LABELS, frame_3d, scatter_3d, view_coordinates
from helpers.plotting import COLORS, CURVE_COLORS, figure, label, surface_colors

#: Camera-frame column, sign and label of each projection axis name.
_AXES = {"x": (0, 1.0, VIEW_LABELS[0]), "z": (2, 1.0, VIEW_LABELS[1]), "y": (1, -1.0, VIEW_LABELS[2])}
_SEEN = {("x", "z"): "seen from above", ("x", "y"): "seen along the view", ("z", "y"): "seen from the side"}
#: Colours of the candidate patches (matplotlib's tab20, darker shades first).
PATCH_COLORS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#bcbd22", "#17becf",
                "#aec7e8", "#ffbb78", "#98df8a", "#ff9896", "#c5b0d5", "#c49c94", "#f7b6d2", "#dbdb8d", "#9edae5"]
#: Style of the points on no surface: small and faint, or (``emphasise_others``) larger and darker.
_OTHERS = {False: dict(s=1, color=COLORS["muted"], alpha=0.35), True: dict(s=5, color=COLORS["muted"], alpha=0.9)}


def _marker_sizes(legend, size: float = 25.0):
    for handle in legend.legend_handles:
        if hasattr(handle, "set_sizes"):  # scatter handles (lines keep their width)
            handle.set_sizes([size])
            handle.set_alpha(1.0)
    return legend


def _split(points, masks):
    p = np.asarray(points, dtype=float)
    masks = [np.asarray(m, dtype=bool) for m in masks]
    rest = ~np.any(masks, axis=0) if masks else np.ones(len(p), dtype=bool)
    return p, masks, rest


def _patch(plane: Plane, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Grid over the rectangle, in the plane, that spans ``points`` projected onto it (view coordinates)."""
    n = plane.normal
    u = unit_vector(np.cross(n, [0.0, 1.0, 0.0] if abs(n[1]) < 0.9 else [1.0, 0.0, 0.0]), "u")
    v = np.cross(n, u)
    origin = -plane.offset * n
    a, b = (points - origin) @ u, (points - origin) @ v
    s, t = np.meshgrid(np.linspace(a.min(), a.max(), 2), np.linspace(b.min(), b.max(), 2))
    corners = origin + s[..., None] * u + t[..., None] * v
    view = view_coordinates(corners.reshape(-1, 3)).reshape(2, 2, 3)
    return view[..., 0], view[..., 1], view[..., 2]


def cloud_3d(points, masks, names, planes=None, *, title: str, others: str = "other points",
             emphasise_others: bool = False, elev: float = 20.0, azim: float = -60.0):
    """3D scatter: points of ``masks[i]`` named ``names[i]`` in their colour, the rest grey (larger and darker
    with ``emphasise_others``), and ``planes[i]`` (if given) as a translucent patch spanning its own points."""
    p, masks, rest = _split(points, masks)
    fig, ax = figure(size=(7.0, 5.5), projection="3d")
    if rest.any():
        scatter_3d(ax, p[rest], label=others, **_OTHERS[bool(emphasise_others)])
    for i, (m, name, colour) in enumerate(zip(masks, names, surface_colors(names))):
        scatter_3d(ax, p[m], s=1, color=colour, alpha=0.6, label=f"{name} ({m.sum()} points)")
        if planes is not None and m.sum() >= 3:
            ax.plot_surface(*_patch(planes[i], p[m]), color=colour, alpha=0.25, linewidth=0)
    frame_3d(ax, p, title, elev=elev, azim=azim)
    _marker_sizes(ax.legend(frameon=False, loc="upper left", fontsize=8))
    return fig, ax


def projections(points, masks, names, *, title: str, views=(("x", "z"), ("z", "y")),
                others: str = "other points", emphasise_others: bool = False, colors=None,
                others_below: bool = False, size: float = 1.0):
    """2D projections, one panel per view (default: from above and from the side), coloured as by
    :func:`cloud_3d`, the other points on top unless ``others_below``; ``colors`` (one per mask) replaces the
    colours by name, ``size`` is the coloured points' marker size."""
    p, masks, rest = _split(points, masks)
    colors = surface_colors(names) if colors is None else list(colors)
    fig, axes = figure(len(views), size=(4.4 * len(views) + 1.4, 4.0))
    axes = axes if isinstance(axes, list) else [axes]
    for ax, (h, v) in zip(axes, views):
        (ih, sh, lh), (iv, sv, lv) = _AXES[h], _AXES[v]
        for m, name, colour in zip(masks, names, colors):
            ax.scatter(sh * p[m, ih], sv * p[m, iv], s=size, color=colour, alpha=0.6, label=name, zorder=2)
        if rest.any():
            ax.scatter(sh * p[rest, ih], sv * p[rest, iv], label=others, zorder=1 + 2 * (not others_below),
                       **_OTHERS[bool(emphasise_others)])
        ax.set_aspect("equal", adjustable="datalim")
        label(ax, _SEEN.get((h, v), f"{v} against {h}"), lh, lv, legend=False)
    fig.suptitle(title)
    _marker_sizes(fig.legend(*axes[-1].get_legend_handles_labels(), frameon=False, fontsize=8,
                             loc="outside right center"))
    return fig, axes


def residual_histogram(residuals, *, title: str, gaussians: dict[str, float]):
    """Histogram of signed point-to-plane distances in millimetres, with, for each ``label: sigma`` (metres)
    of ``gaussians``, the zero-mean Gaussian of that standard deviation and the same count."""
    fig, ax = figure()
    mm = 1e3 * np.asarray(residuals, dtype=float)
    _, edges, _ = ax.hist(mm, bins=60, color=COLORS["data"], alpha=0.7, label="signed distance to the plane")
    x = np.linspace(edges[0], edges[-1], 300)
    width = edges[1] - edges[0]
    for (name, sigma), colour in zip(gaussians.items(), CURVE_COLORS[1:4]):
        s = 1e3 * sigma
        ax.plot(x, len(mm) * width * np.exp(-0.5 * (x / s) ** 2) / (s * np.sqrt(2 * np.pi)), color=colour,
                label=f"{name}: Gaussian, sigma = {s:.2f} mm")
    label(ax, title, "signed distance (mm)", "points per bin")
    return fig, ax


def _in_plane_axis(reference: Plane, others) -> np.ndarray:
    """A unit direction in the ``reference`` plane along which the plane of ``others`` most tilted from it
    rises fastest; for planes all parallel to it, the in-plane direction closest to the camera's x (or z) axis."""
    n = reference.normal
    hinge = max((np.cross(n, pl.normal) for pl in others), key=np.linalg.norm)
    if np.linalg.norm(hinge) >= 1e-12:
        return unit_vector(np.cross(unit_vector(hinge, "hinge"), n), "u")
    u = np.array([1.0, 0.0, 0.0]) - n[0] * n  # x projected into the plane
    return unit_vector(u if np.linalg.norm(u) >= 1e-9 else np.array([0.0, 0.0, 1.0]) - n[2] * n, "u")


def side_view(points, planes, names, *, title: str, reference: int = 0, masks=(), mask_names=(),
              others: str = "other points"):
    """Nearly parallel planes seen edge-on, as lines over the points, looking along the line where
    ``planes[reference]`` and the plane most tilted from it meet (the tilt at its full angle).  Horizontal:
    ``s = u . (p - c)`` (m), ``c`` the centroid moved onto the reference plane and ``u`` in it, across the line;
    vertical: ``h``, the signed distance to the reference plane (m); plane k is the line
    ``n_k . (c + s u + h n_ref) + d_k = 0``.  Points of ``masks[i]`` (named ``mask_names[i]``) are coloured."""
    p, masks, rest = _split(points, masks)
    planes = list(planes)
    ref = planes[reference]
    u = _in_plane_axis(ref, planes)
    c = p.mean(axis=0)
    c = c - ref.distance(c) * ref.normal
    s, h = (p - c) @ u, ref.distance(p)
    fig, ax = figure()
    if rest.any():
        ax.scatter(s[rest], h[rest], label=others, **_OTHERS[True])
    for m, name, colour in zip(masks, mask_names, surface_colors(mask_names)):
        ax.scatter(s[m], h[m], s=1, color=colour, alpha=0.5, label=name)
    line = np.linspace(s.min(), s.max(), 2)
    for pl, name, colour in zip(planes, names, CURVE_COLORS[:6]):
        height = -(pl.normal @ c + pl.offset + line * (pl.normal @ u)) / (pl.normal @ ref.normal)
        tilt = "reference" if pl is ref else f"tilted {pl.angle_to(ref):.2f}°"
        ax.plot(line, height, color=colour, label=f"{name} ({tilt})")
    label(ax, title, "s, across the line the planes share (m)",
          f"height above the {names[reference]} (m)", legend=False)
    _marker_sizes(ax.legend(frameon=False, fontsize=8, loc="best"))
    return fig, ax


def patch_map(points, masks, *, title: str, views=(("x", "z"), ("x", "y"))):
    """Candidate planar patches in the views of :func:`projections`: patch k's points in ``PATCH_COLORS[k]``,
    labelled ``k + 1`` with its count; a point in several masks goes to the first."""
    p, masks, _ = _split(points, masks)
    owner = np.full(len(p), -1)
    for k in range(len(masks) - 1, -1, -1):  # the first mask wins
        owner[masks[k]] = k
    named = [f"{k + 1} ({np.count_nonzero(owner == k)} points)" for k in range(len(masks))]
    return projections(p, [owner == k for k in range(len(masks))], named, title=title, views=views,
                       others="in no patch", colors=PATCH_COLORS[:len(masks)])
