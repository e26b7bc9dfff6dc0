"""Figures of point clouds and the simulated sensor: depth image, 3D view by surface, noise curve.

Clouds are in the camera frame (x right, y down, z forward, m); the 3D views plot (x, z, -y), so up is up
(:func:`scatter_3d` and :func:`frame_3d`, shared with :mod:`.plane_plots`).  A surface's colour follows its
name.  Each figure draws into ``ax`` if given, else a new figure, and returns ``(fig, ax)``.
"""

from __future__ import annotations

import numpy as np

from helpers.display import table
from helpers.plotting import COLORS, SURFACE_COLORS, figure, label, surface_colors
from helpers.pointcloud.camera import Camera

#: Axis labels of the 3D view: plotted x, y, z are the camera's x, z and -y.
VIEW_LABELS = ("x, right (m)", "depth z, forward (m)", "height -y, up (m)")


def _axes(ax, projection=None):
    return figure(projection=projection) if ax is None else (ax.figure, ax)


def view_coordinates(points) -> np.ndarray:
    """Camera-frame points (N, 3) to the 3D view's coordinates (x, z, -y): right, forward, up."""
    p = np.asarray(points, dtype=float)
    return np.column_stack([p[:, 0], p[:, 2], -p[:, 1]])


def scatter_3d(ax, points, **style):
    """Scatter camera-frame ``points`` on the 3D axes ``ax`` at (x, z, -y), ``style`` passed to ``ax.scatter``."""
    return ax.scatter(*view_coordinates(points).T, **style)


def frame_3d(ax, points, title: str, *, elev: float = 20.0, azim: float = -60.0):
    """Finish a 3D view of camera-frame ``points``: the same scale on all axes, the viewing angles (degrees),
    the title and the axis labels."""
    view = view_coordinates(points)
    ax.set_box_aspect(np.ptp(view, axis=0) + 1e-9)
    ax.view_init(elev=elev, azim=azim)
    ax.locator_params(nbins=5)
    label(ax, title, VIEW_LABELS[0], VIEW_LABELS[1], zlabel=VIEW_LABELS[2], legend=False)
    return ax


def depth_image(points, *, title: str = "Depth image", ax=None):
    """The points re-projected into the image of the default :class:`~.camera.Camera`, coloured by depth z (m)."""
    p, cam = np.asarray(points, dtype=float), Camera()
    fig, ax = _axes(ax)
    uv = cam.project(p)
    art = ax.scatter(uv[:, 0], uv[:, 1], c=p[:, 2], s=5, marker="s", cmap="viridis", linewidths=0)
    ax.set_xlim(0, cam.width)
    ax.set_ylim(cam.height, 0)  # image rows grow downward
    ax.set_aspect("equal")
    fig.colorbar(art, ax=ax, label="depth z (m)", shrink=0.8)
    label(ax, title, "u (pixel column)", "v (pixel row)", legend=False)
    return fig, ax


def labelled_cloud(points, labels, names, *, title: str = "Points by surface", ax=None):
    """3D scatter of the points coloured by ``labels`` (index into ``names``; -1 = unlabelled): the largest
    surfaces, as many as there are surface colours, each in its name's colour, largest first; the rest grey."""
    p, labels, names = np.asarray(points, dtype=float), np.asarray(labels), list(names)
    fig, ax = _axes(ax, projection="3d")
    counts = np.bincount(labels[labels >= 0], minlength=len(names))
    order = [k for k in np.argsort(-counts, kind="stable")[:len(SURFACE_COLORS)] if counts[k] > 0]
    shown = np.isin(labels, order)
    if np.any(~shown):
        scatter_3d(ax, p[~shown], s=1, color=COLORS["muted"], alpha=0.5, label=f"other ({int(np.sum(~shown))})")
    for colour, k in zip(surface_colors([names[k] for k in order]), order):
        scatter_3d(ax, p[labels == k], s=1, color=colour, label=f"{names[k]} ({counts[k]})")
    frame_3d(ax, p, title, azim=-70.0)
    ax.legend(loc="center left", bbox_to_anchor=(1.18, 0.5), fontsize=7, markerscale=6, frameon=False)
    return fig, ax


def noise_curve(sensor, *, measured=None, ax=None):
    """The ``sensor``'s axial sigma (mm) against depth at incidences 0, 70 and 80 degrees, its depth step and,
    if given, ``measured`` = (depths, sigmas) in metres."""
    z = np.linspace(sensor.min_depth, sensor.max_depth, 200)
    fig, ax = _axes(ax)
    for colour, th in zip(("data", "alt", "extra"), (0.0, 70.0, 80.0)):
        ax.plot(z, 1e3 * sensor.axial_sigma(z, np.radians(th)), color=COLORS[colour],
                label=f"model $\\sigma_z$, incidence {th:.0f}°")
    ax.plot(z, 1e3 * sensor.depth_step(z), color=COLORS["muted"], linestyle="--", label="depth step (quantisation)")
    if measured is not None:
        mz, ms = (np.asarray(a, dtype=float) for a in measured)
        ax.plot(mz, 1e3 * ms, "o", color=COLORS["fit"], label="measured on simulated walls")
    label(ax, "Kinect-v1 depth noise against range", "depth z (m)", "standard deviation (mm)")
    return fig, ax


def overview(points, labels, names, *, title: str):
    """A depth image (left) and the 3D view coloured by surface (right) of one scan."""
    fig, axes = figure(2, 1, size=(11.0, 4.2))
    depth_image(points, ax=axes[0], title=f"{title}: depth image")
    axes[1].remove()
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    labelled_cloud(points, labels, names, ax=ax3, title=f"{title}: points by true surface")
    return fig, (axes[0], ax3)


def surface_table(truth, *, caption: str = ""):
    """The true surfaces with points (of a :class:`~.scenes.Truth`): count, plane, roughness."""
    rows = []
    for s, n in zip(truth.surfaces, truth.counts()):
        if n == 0:
            continue
        plane = ("-", "-") if s.normal is None else (
            "(" + ", ".join(f"{round(v, 3) + 0.0:+.3f}" for v in s.normal) + ")", f"{s.offset:.3f}")
        rows.append((s.name, int(n), "yes" if s.planar else "no", *plane, f"{1e3 * s.roughness:.1f}"))
    return table(["surface", "points", "planar", "normal n (camera frame)", "offset d (m)", "roughness (mm)"],
                 rows, caption=caption)
