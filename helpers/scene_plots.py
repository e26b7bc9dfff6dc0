"""Figures for point clouds and the simulated sensor: depth image, labelled 3D view, noise curve.

Point clouds are in the camera frame (x right, y down, z forward, metres).  3D views show "up" as up:
the vertical axis is -y.  Every function draws into ``ax`` if given (else a new companion figure) and
returns ``(fig, ax)``.
"""

from __future__ import annotations

import numpy as np

from helpers.camera import Camera, Sensor
from helpers.display import Table, table
from helpers.plotting import COLORS, SURFACE_COLORS, figure, label


def _points(points) -> np.ndarray:
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) == 0:
        raise ValueError(f"points: need a non-empty (N, 3) array, got shape {p.shape}")
    return p


def _axes(ax, projection=None):
    if ax is None:
        return figure(projection=projection)
    return ax.figure, ax


def depth_image(points, *, camera: Camera | None = None, title: str = "Depth image", ax=None,
                colorbar: bool = True):
    """The points re-projected into the camera's image (pixels), coloured by depth z (m)."""
    p = _points(points)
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
                   elev: float = 20.0, azim: float = -70.0, top: int = 8):
    """3D scatter of the points coloured by ``labels`` (index into ``names``; -1 = unlabelled).

    The ``top`` largest surfaces get their own colour and legend entry; the rest are grey ("other")."""
    p = _points(points)
    labels = np.asarray(labels)
    if labels.shape != (len(p),):
        raise ValueError(f"labels: need one label per point ({len(p)}), got shape {labels.shape}")
    fig, ax = _axes(ax, projection="3d")
    counts = np.bincount(labels[labels >= 0], minlength=len(names))
    order = [k for k in np.argsort(-counts, kind="stable")[:top] if counts[k] > 0]
    shown = np.isin(labels, order)
    if np.any(~shown):
        q = p[~shown]
        ax.scatter(q[:, 0], q[:, 2], -q[:, 1], s=1, color=COLORS["muted"], alpha=0.5,
                   label=f"other ({int(np.sum(~shown))})")
    for colour, k in zip(SURFACE_COLORS, order):
        q = p[labels == k]
        ax.scatter(q[:, 0], q[:, 2], -q[:, 1], s=1, color=colour, label=f"{names[k]} ({counts[k]})")
    span = np.ptp(p, axis=0)
    ax.set_box_aspect((span[0], span[2], span[1]))
    ax.view_init(elev=elev, azim=azim)
    ax.locator_params(nbins=5)
    label(ax, title, "x (m, right)", "z (m, forward)", zlabel="-y (m, up)", legend=False)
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
    """The ground-truth surfaces with at least ``min_points`` points: count, plane (n, d), roughness."""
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
