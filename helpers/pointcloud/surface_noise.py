"""Noise on a scanned surface: the depth sensor's noise and the surface's own roughness beyond it.

A point seen by a Kinect-style camera (camera frame, metres) lies off its surface's plane for two reasons: depth
noise along its viewing ray, growing with range and viewing angle (:func:`kinect_sigma`), and the surface's own
bumps.  :func:`noise_threshold` turns the first into inlier thresholds, :func:`sensor_rms` predicts the spread it
alone causes about a plane, and :func:`own_roughness` estimates the second.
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


def kinect_sigma(depth, incidence=0.0) -> np.ndarray:
    """Kinect v1 axial depth noise (m) at ``depth`` z (m, positive) and viewing ``incidence`` (rad, in [0, pi/2)),
    Nguyen et al. 2012 (:meth:`helpers.pointcloud.camera.Sensor.axial_sigma`):
    ``0.0012 + 0.0019 (z - 0.4)^2 + 0.0001 / sqrt(z) * theta^2 / (pi/2 - theta)^2``, with z < 0.4 m taken as 0.4 m.
    """
    z = checks.real_array(depth, "depth", positive=True)
    th = checks.real_array(incidence, "incidence")
    if np.any(th < 0) or np.any(th >= np.pi / 2):
        raise ValueError("incidence: need viewing angles in [0, pi/2) radians")
    return Sensor.axial_sigma(np.maximum(z, 0.4), th)


def noise_threshold(points, *, k: float = 3.0) -> np.ndarray:
    """Per-point inlier threshold ``k * sigma_z(z_i)`` (metres) from :func:`kinect_sigma` at normal incidence,
    for camera-frame ``points`` (z > 0): compute it before moving a cloud.  A depth error changes a point's
    distance to a plane by at most ``|p| / z`` (<= 1.204 in a 57 x 43 degree view) times itself, so ``k = 3``
    keeps practically all of a flat surface; notebook 04 uses ``k = 2`` (a wider band leans onto clutter)."""
    k = checks.real(k, "k", positive=True)
    p = as_points(points, minimum=1)
    return k * kinect_sigma(checks.real_array(p[:, 2], "points", positive=True))


def _surface_points(points, plane, minimum: int = 1) -> np.ndarray:
    checks.instance(plane, Plane, "plane", "a Plane")
    p = as_points(points, minimum=minimum)
    checks.real_array(p[:, 2], "points", positive=True)  # in front of the camera
    return p


def _sensor_spread(p: np.ndarray, plane: Plane) -> np.ndarray:
    """Each point's expected distance spread from depth noise: ``sigma_z(z_i, theta_i) |n . p_i| / z_i``."""
    along = np.abs(p @ plane.normal)
    theta = np.arccos(np.clip(along / np.linalg.norm(p, axis=1), 0.0, 1.0))
    sigma = Sensor.axial_sigma(np.maximum(p[:, 2], 0.4), np.minimum(theta, np.radians(MAX_INCIDENCE_DEG)))
    return sigma * along / p[:, 2]


def sensor_rms(points, plane: Plane) -> float:
    """RMS point-to-plane distance (m) that the Kinect's depth noise alone would cause.

    A depth error ``dz`` moves ``p = z rho`` by ``dz rho``, and its distance to the plane by ``dz (n . rho)``: point
    ``i`` spreads by ``sigma_z(z_i, theta_i) |n . p_i| / z_i``, with ``cos theta_i = |n . p_i| / |p_i|`` (clipped at
    ``MAX_INCIDENCE_DEG``).
    """
    return float(np.sqrt(np.mean(_sensor_spread(_surface_points(points, plane), plane) ** 2)))


@dataclass(frozen=True)
class Roughness:
    """A surface's own roughness beyond the sensor's noise (metres): ``rms``, the RMS height of its bumps;
    ``resolution``, the least roughness the data tell from none (``sqrt(2 SE)``, SE the standard error of
    ``rms^2``); ``sensor``, the RMS sensor spread over the core; ``core``, the number of points used."""

    rms: float
    resolution: float
    sensor: float
    core: int


def own_roughness(points, plane: Plane, *, sigmas: float = CORE_SIGMAS) -> Roughness:
    """Maximum-likelihood roughness ``rho`` of a surface from its points' distances ``r_i`` to ``plane``.

    Model: ``r_i ~ Normal(0, s_i^2 + rho^2)``, ``s_i`` the sensor spread of point ``i`` (:func:`sensor_rms`).
    Strips of other surfaces crossing the band are not Gaussian, so only the core
    ``|r_i| <= k sqrt(s_i^2 + rho^2)`` (``k = sigmas``) is used: ``rho`` solves the truncated-Gaussian moment
    equation ``mean_core r_i^2 / (s_i^2 + rho^2) = 1 - 2 k phi(k) / (2 Phi(k) - 1)``, alternating with the core
    until it settles; ``rho = 0`` when the sensor alone explains the spread.
    """
    p = _surface_points(points, plane, minimum=3)
    k = checks.in_range(sigmas, "sigmas", 1, 10)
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


__all__ = ["CORE_SIGMAS", "MAX_INCIDENCE_DEG", "Roughness", "kinect_sigma", "noise_threshold", "own_roughness",
           "sensor_rms"]
