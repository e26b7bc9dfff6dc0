"""Noise on a scanned surface: the depth sensor's noise and the surface's own roughness beyond it.

A point on a surface seen by a Kinect-style depth camera (camera frame: x right, y down, z forward, metres)
lies off the surface's plane for two reasons: the sensor's depth noise, which grows with range and viewing
angle (:func:`kinect_sigma`, the model of :meth:`helpers.pointcloud.camera.Sensor.axial_sigma`) and moves the point
along its viewing ray, and the surface's own bumps.  :func:`noise_threshold` turns the first into per-point
inlier thresholds for RANSAC, :func:`sensor_rms` predicts the spread it alone causes about a plane, and
:func:`own_roughness` estimates the second (a :class:`Roughness`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq
from scipy.special import ndtr

from helpers import checks
from helpers.pointcloud.camera import Sensor
from helpers.pointcloud.planes import Plane, as_points

#: Viewing angles beyond this (degrees, the sensor's own limit: it returns no points there) are clipped
#: before the incidence term of the noise model, which grows without bound toward 90 degrees.
MAX_INCIDENCE_DEG = Sensor().max_incidence_deg
#: Core of a surface for :func:`own_roughness`: residuals within this many expected standard deviations.
CORE_SIGMAS = 2.5


def _depths(depth, name: str) -> np.ndarray:
    """Check ``depth`` holds finite positive depths z (metres); return them as a float array."""
    return checks.real_array(depth, name, positive=True)  # in front of the camera


def kinect_sigma(depth, incidence=0.0) -> np.ndarray:
    """Kinect v1 axial depth noise (m) at ``depth`` z (m) and viewing ``incidence`` (rad, angle between the ray
    and the surface normal): the sensor model of :meth:`helpers.pointcloud.camera.Sensor.axial_sigma` (Nguyen et al. 2012),
    ``0.0012 + 0.0019 (z - 0.4)^2 + 0.0001 / sqrt(z) * theta^2 / (pi/2 - theta)^2``.

    The model holds for z >= 0.4 m, so smaller positive depths are taken as 0.4 m.  Head-on: about 3.5 mm at
    1.5 m, 6 mm at 2 m, 4 cm at 5 m; the incidence term adds little below 60 degrees.
    """
    z = _depths(depth, "depth")
    th = checks.real_array(incidence, "incidence")
    if np.any(th < 0) or np.any(th >= np.pi / 2):
        raise ValueError("incidence: need viewing angles in [0, pi/2) radians")
    return Sensor.axial_sigma(np.maximum(z, 0.4), th)


def noise_threshold(points, *, k: float = 3.0) -> np.ndarray:
    """Per-point inlier threshold ``k * sigma_z(z_i)`` (metres) from :func:`kinect_sigma` at normal incidence.

    ``points`` must be in the camera frame (metres, z = depth forward, all z > 0), since the noise depends on
    the depth: a rotated or shifted cloud needs its thresholds computed before it is moved.  The depth error
    moves a point along its viewing ray, changing its distance to a plane by at most ``|p| / z`` (<= 1.204 in a
    Kinect's 57 x 43 degree field of view) times the depth error (see :func:`sensor_rms`), so ``k = 3`` keeps
    practically all of a flat surface's points under Gaussian depth noise, at any range.  Keeping every point
    is not all a band is for: on a surface seen obliquely (``|n . p| / z`` well below 1) a band of several of
    its points' own deviations lets the plane with most inliers lean onto clutter that touches the surface,
    which is why notebook 04 uses ``k = 2`` (its part (c)).
    """
    k = checks.real(k, "k", positive=True)
    p = as_points(points, minimum=1)
    return k * kinect_sigma(_depths(p[:, 2], "points"))


def _sensor_spread(p: np.ndarray, plane: Plane) -> np.ndarray:
    """Each point's expected distance spread from depth noise: ``sigma_z(z_i, theta_i) |n . p_i| / z_i``."""
    along = np.abs(p @ plane.normal)
    theta = np.arccos(np.clip(along / np.linalg.norm(p, axis=1), 0.0, 1.0))
    theta = np.minimum(theta, np.radians(MAX_INCIDENCE_DEG))
    return kinect_sigma(p[:, 2], theta) * along / p[:, 2]


def _surface_points(points, plane, minimum: int = 1) -> np.ndarray:
    checks.instance(plane, Plane, "plane", "a Plane")
    p = as_points(points, minimum=minimum)
    _depths(p[:, 2], "points")
    return p


def sensor_rms(points, plane: Plane) -> float:
    """RMS point-to-plane distance (m) that the Kinect's depth noise alone would cause.

    A point is ``p = z rho`` with ``rho = p / z`` along its viewing ray, so a depth error ``dz`` moves it by
    ``dz rho`` and its distance to the plane by ``dz (n . rho)``: the expected spread of point ``i`` is
    ``sigma_z(z_i, theta_i) |n . p_i| / z_i`` (:func:`kinect_sigma`, ``cos theta_i = |n . p_i| / |p_i|`` the
    viewing angle, clipped at ``MAX_INCIDENCE_DEG``), small where the rays graze the surface.
    """
    p = _surface_points(points, plane)
    return float(np.sqrt(np.mean(_sensor_spread(p, plane) ** 2)))


@dataclass(frozen=True)
class Roughness:
    """A surface's own roughness beyond the sensor's noise (all in metres).

    ``rms``: the estimated RMS height of the surface's bumps; ``resolution``: the smallest roughness the data
    can tell from none (``sqrt(2 SE)``, SE the standard error of ``rms^2``): an ``rms`` below it is no evidence
    of roughness; ``sensor``: the RMS sensor spread over the core; ``core``: the number of points used."""

    rms: float
    resolution: float
    sensor: float
    core: int


def own_roughness(points, plane: Plane, *, sigmas: float = CORE_SIGMAS) -> Roughness:
    """Maximum-likelihood roughness ``rho`` of a surface from its points' distances ``r_i`` to ``plane``.

    Model: ``r_i ~ Normal(0, s_i^2 + rho^2)`` with ``s_i`` the sensor spread of point ``i`` (see
    :func:`sensor_rms`; range and viewing angle differ from point to point) and ``rho`` the RMS height of the
    surface itself (bumps along the normal).  Strips of other surfaces that cross the band (a box side, a
    door jamb) are not Gaussian about the plane, so only the *core* ``|r_i| <= sigmas * sqrt(s_i^2 + rho^2)``
    is used, and ``rho`` solves the truncated-Gaussian moment equation
    ``mean_core r_i^2 / (s_i^2 + rho^2) = 1 - 2 k phi(k) / (2 Phi(k) - 1)`` (k = ``sigmas``), alternating with
    the core until it settles; ``rho = 0`` when the sensor alone explains the spread.
    """
    p = _surface_points(points, plane, minimum=3)
    k = checks.in_range(sigmas, "sigmas", 1, 10)  # the core's half-width, in standard deviations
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
