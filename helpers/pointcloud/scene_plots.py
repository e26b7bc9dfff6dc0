"""Figures for point clouds and the simulated sensor: depth image, labelled 3D view, noise curve.

Point clouds are in the camera frame (x right, y down, z forward, metres).  3D views show "up" as up:
they plot (x, z, -y), see :func:`view_coordinates`; :func:`scatter_3d` and :func:`frame_3d` are the one
3D-scatter implementation, also used by :mod:`helpers.plane_plots`.  A surface's colour follows its name
(:func:`helpers.plotting.surface_colors`).  Every figure function draws into ``ax`` if given (else a new
companion figure) and returns ``(fig, ax)``.  Nothing is checked here beyond what numpy and matplotlib
report: the notebooks call these with data the fitting helpers have already checked.
"""

from __future__ import annotations

import numpy as np

from helpers.display import Table, table
from helpers.pointcloud.camera import Camera, Sensor
from helpers.plotting import COLORS, SURFACE_COLORS, figure, label, surface_colors

#: Axis labels of the 3D view: plotted x, y, z are the camera's x, z and -y.
VIEW_LABELS = ("x, right (m)", "depth z, forward (m)", "height -y, up (m)")


def _axes(ax, projection=None):
    return figure(projection=projection) if ax is None else (ax.figure, ax)


def view_coordinates(points) -> np.ndarray:
    """Camera-frame points (N, 3) to the 3D view's coordinates (x, z, -y): right, forward, up."""
    p = np.asarray(points, dtype=float)
    return np.column_stack([p[:, 0], p[:, 2], -p[:, 1]])


def scatter_3d(ax, points, **style):
    """Scatter camera-frame ``points`` on the 3D axes ``ax`` in view coordinates (x, z, -y); ``style`` goes
    to ``ax.scatter`` (s, color, alpha, label, ...).  Returns the scatter's PathCollection."""
    return ax.scatter(*view_coordinates(points).T, **style)


def frame_3d(ax, points, title: str, *, elev: float = 20.0, azim: float = -60.0):
    """Finish a 3D view of camera-frame ``points``: equal scale on all axes (box aspect = the points'
    extent), the viewing angles ``elev``, ``azim`` (degrees), the title and the axis labels with units."""
    view = view_coordinates(points)
    ax.set_box_aspect(np.ptp(view, axis=0) + 1e-9)
    ax.view_init(elev=elev, azim=azim)
    ax.locator_params(nbins=5)
    label(ax, title, VIEW_LABELS[0], VIEW_LABELS[1], zlabel=VIEW_LABELS[2], legend=False)
    return ax


def depth_image(points, *, camera: Camera | None = None, title: str = "Depth image", ax=None,
                colorbar: bool = True):
    """The points re-projected into the camera's image (pixels), coloured by depth z (m)."""
    p = np.asarray(points, dtype=float)
    cam = Camera() if camera is None else camera
    fig, ax = _axes(ax)
    uv = cam.project(p)
    art = ax.scatter(uv[:, 0], uv[:, 1], c=p[:, 2], s=5, marker="s", cmap="viridis", linewidths=0)
    ax.set_xlim(0, cam.width)
    ax.set_ylim(cam.height, 0)  # image rows grow downward
    ax.set_aspect("equal")
    if colorbar:
        fig.colorbar(art, ax=ax, label="depth z (m)", shrink=0.8)
    label(ax, title, "u (pixel column)", "v (pixel row)", legend=False)
    return fig, ax


def labelled_cloud(points, labels, names, *, title: str = "Points by surface", ax=None,
                   elev: float = 20.0, azim: float = -70.0, top: int = len(SURFACE_COLORS)):
    """3D scatter of the points coloured by ``labels`` (index into ``names``; -1 = unlabelled).

    The ``top`` largest surfaces (at most len(SURFACE_COLORS)) get their own colour, by name as in every
    point-cloud figure (:func:`helpers.plotting.surface_colors`), and a legend entry, largest first; the
    rest are grey ("other")."""
    p, labels, names = np.asarray(points, dtype=float), np.asarray(labels), list(names)
    fig, ax = _axes(ax, projection="3d")
    counts = np.bincount(labels[labels >= 0], minlength=len(names))
    order = [k for k in np.argsort(-counts, kind="stable")[:top] if counts[k] > 0]
    shown = np.isin(labels, order)
    if np.any(~shown):
        scatter_3d(ax, p[~shown], s=1, color=COLORS["muted"], alpha=0.5, label=f"other ({int(np.sum(~shown))})")
    for colour, k in zip(surface_colors([names[k] for k in order]), order):
        scatter_3d(ax, p[labels == k], s=1, color=colour, label=f"{names[k]} ({counts[k]})")
    frame_3d(ax, p, title, elev=elev, azim=azim)
    ax.legend(loc="center left", bbox_to_anchor=(1.18, 0.5), fontsize=7, markerscale=6, frameon=False)
    return fig, ax


def noise_curve(sensor: Sensor | None = None, *, depths=None, measured=None, ax=None,
                incidences_deg=(0.0, 70.0, 80.0)):
    """The model's axial sigma (mm) against depth for a few incidence angles, the depth step, and
    optionally ``measured`` = (depths, sigmas) in metres, e.g. from simulated flat walls."""
    s = Sensor() if sensor is None else sensor
    z = np.linspace(s.min_depth, s.max_depth, 200) if depths is None else np.asarray(depths, dtype=float)
    fig, ax = _axes(ax)
    for colour, th in zip(("data", "alt", "extra"), incidences_deg):
        ax.plot(z, 1e3 * s.axial_sigma(z, np.radians(th)), color=COLORS[colour],
                label=f"model $\\sigma_z$, incidence {th:.0f}°")
    ax.plot(z, 1e3 * s.depth_step(z), color=COLORS["muted"], linestyle="--", label="depth step (quantisation)")
    if measured is not None:
        mz, ms = (np.asarray(a, dtype=float) for a in measured)
        ax.plot(mz, 1e3 * ms, "o", color=COLORS["fit"], label="measured on simulated walls")
    label(ax, "Kinect-v1 depth noise against range", "depth z (m)", "standard deviation (mm)")
    return fig, ax


def overview(points, labels, names, *, title: str, camera: Camera | None = None):
    """A depth image (left) and the 3D view coloured by surface (right) of one scan."""
    fig, axes = figure(2, 1, size=(11.0, 4.2))
    depth_image(points, camera=camera, ax=axes[0], title=f"{title}: depth image")
    axes[1].remove()
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    labelled_cloud(points, labels, names, ax=ax3, title=f"{title}: points by true surface")
    return fig, (axes[0], ax3)


def surface_table(truth, *, caption: str = "", min_points: int = 1) -> Table:
    """The ground-truth surfaces (a :class:`helpers.pointcloud.Truth`) with at least ``min_points`` points:
    count, plane (n, d), roughness."""
    counts = truth.counts()
    rows = []
    for s, n in zip(truth.surfaces, counts):
        if n < min_points:
            continue
        plane = ("-", "-") if s.normal is None else (
            "(" + ", ".join(f"{round(v, 3) + 0.0:+.3f}" for v in s.normal) + ")", f"{s.offset:.3f}")
        rows.append((s.name, int(n), "yes" if s.planar else "no", *plane, f"{1e3 * s.roughness:.1f}"))
    return table(["surface", "points", "planar", "normal n (camera frame)", "offset d (m)", "roughness (mm)"],
                 rows, caption=caption)
