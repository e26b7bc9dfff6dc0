"""Noise on a scanned surface (camera frame, metres): the Kinect's depth noise along the viewing rays, as inlier
thresholds (:func:`noise_threshold`) and as the spread it causes about a plane (:func:`sensor_rms`), and the
surface's own roughness beyond it (:func:`own_roughness`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq
from scipy.special import ndtr

from helpers import checks
from helpers.pointcloud.camera import Sensor
from helpers.pointcloud.planes import Plane, as_points

#: Viewing angles beyond this (degrees: the sensor returns no points there) are clipped in the incidence term.
MAX_INCIDENCE_DEG = Sensor().max_incidence_deg
#: Core of a surface for :func:`own_roughness`: residuals within this many expected standard deviations.
CORE_SIGMAS = 2.5


def kinect_sigma(depth) -> np.ndarray:
    """Kinect v1 axial depth noise head-on, ``0.0012 + 0.0019 (z - 0.4)^2`` m at ``depth`` z > 0 (m; below 0.4 m,
    as at 0.4 m), Nguyen et al. 2012 (:meth:`helpers.pointcloud.camera.Sensor.axial_sigma`)."""
    return Sensor.axial_sigma(np.maximum(checks.real_array(depth, "depth", positive=True), 0.4), 0.0)


def noise_threshold(points, *, k: float = 3.0) -> np.ndarray:
    """Per-point inlier threshold ``k * kinect_sigma(z_i)`` (m) for camera-frame ``points``: compute it before
    moving a cloud.  A depth error moves a point off a plane by at most ``|p| / z`` (<= 1.204 in a Kinect's view)
    times itself, so ``k = 3`` keeps practically all of a flat surface (a wider band leans onto clutter)."""
    k = checks.real(k, "k", positive=True)
    p = as_points(points, minimum=1)
    return k * kinect_sigma(checks.real_array(p[:, 2], "points", positive=True))


def _surface_points(points, plane, minimum: int = 1) -> np.ndarray:
    checks.instance(plane, Plane, "plane", "a Plane")
    p = as_points(points, minimum=minimum)
    checks.real_array(p[:, 2], "points", positive=True)  # in front of the camera
    return p


def _sensor_spread(p: np.ndarray, plane: Plane) -> np.ndarray:
    along = np.abs(p @ plane.normal)
    theta = np.arccos(np.clip(along / np.linalg.norm(p, axis=1), 0.0, 1.0))
    sigma = Sensor.axial_sigma(np.maximum(p[:, 2], 0.4), np.minimum(theta, np.radians(MAX_INCIDENCE_DEG)))
    return sigma * along / p[:, 2]


def sensor_rms(points, plane: Plane) -> float:
    """RMS point-to-plane distance (m) the Kinect's depth noise alone would cause: a depth error ``dz`` moves
    ``p = z rho`` by ``dz rho``, so point ``i`` spreads by ``sigma_z(z_i, theta_i) |n . p_i| / z_i``, its viewing
    angle ``cos theta_i = |n . p_i| / |p_i|`` clipped at ``MAX_INCIDENCE_DEG``."""
    return float(np.sqrt(np.mean(_sensor_spread(_surface_points(points, plane), plane) ** 2)))


@dataclass(frozen=True)
class Roughness:
    """A surface's own roughness (m): ``rms``, the RMS height of its bumps; ``resolution``, the least the data tell
    from none (``sqrt(2 SE)``, SE the standard error of ``rms^2``); ``sensor``, the RMS sensor spread over the
    ``core`` points used."""

    rms: float
    resolution: float
    sensor: float
    core: int

    @property
    def bound(self) -> float:
        """The most roughness (m) the data do not rule out: ``sqrt(rms^2 + resolution^2)``, two SE above ``rms^2``."""
        return float(np.hypot(self.rms, self.resolution))


def own_roughness(points, plane: Plane) -> Roughness:
    """Maximum-likelihood roughness ``rho`` of a surface from its points' distances ``r_i`` to ``plane``.

    Model: ``r_i ~ Normal(0, s_i^2 + rho^2)``, ``s_i`` the sensor spread of point ``i`` (:func:`sensor_rms`).
    Strips of other surfaces crossing the band are not Gaussian, so only the core
    ``|r_i| <= k sqrt(s_i^2 + rho^2)`` (``k = CORE_SIGMAS``) is used: ``rho`` solves the truncated-Gaussian moment
    equation ``mean_core r_i^2 / (s_i^2 + rho^2) = 1 - 2 k phi(k) / (2 Phi(k) - 1)``, alternating with the core
    until it settles; 0 when the sensor alone explains the spread.
    """
    p = _surface_points(points, plane, minimum=3)
    k = CORE_SIGMAS
    r2, s2 = plane.distance(p) ** 2, _sensor_spread(p, plane) ** 2
    kept = 1.0 - 2 * k * np.exp(-k * k / 2) / np.sqrt(2 * np.pi) / (2 * ndtr(k) - 1)
    rho2, core = 0.0, None
    for _ in range(50):
        new = r2 <= k * k * (s2 + rho2)
        if core is not None and np.array_equal(new, core):
            break
        core = new
        if np.count_nonzero(core) < 3:
            raise ValueError("points: fewer than 3 points lie within the core band of the plane")
        rc, sc = r2[core], s2[core]
        excess = lambda x: float(np.mean(rc / (sc + x))) - kept  # noqa: E731  (decreasing in x)
        rho2 = 0.0 if excess(0.0) <= 0 else brentq(excess, 0.0, float(rc.max()) / kept, xtol=1e-14)
    se = float(np.sqrt(2.0 / np.sum(1.0 / (s2[core] + rho2) ** 2)))  # Fisher information of rho^2
    return Roughness(float(np.sqrt(rho2)), float(np.sqrt(2 * se)), float(np.sqrt(np.mean(s2[core]))),
                     int(np.count_nonzero(core)))

