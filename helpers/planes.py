"""Planes in 3D point clouds: the plane object, total-least-squares fitting, smoothness, sensor noise.

A plane is the set of points p with ``n . p + d = 0`` for a unit normal ``n`` and an offset ``d`` (metres).
Point clouds here are in a depth camera's frame (x right, y down, z forward, metres, camera at the origin),
so every :class:`Plane` is stored in one canonical orientation: **the normal points toward the camera**, i.e.
the origin lies on the positive side and ``d >= 0``.  This makes printed normals independent of the sign an
SVD happens to return.  Robust fitting (RANSAC) lives in :mod:`helpers.ransac` and the planes of a hallway
in :mod:`helpers.hallway`; their entry points are re-exported at the end of this module, so the whole API of
problem 4 can be imported from ``helpers.planes``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Relative size of the second singular value below which a point set counts as collinear.
COLLINEAR_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class Plane:
    """The plane ``normal . p + offset = 0``; ``normal`` is a unit vector, ``offset`` is in metres.

    The constructor accepts any non-zero normal and rescales it (and the offset) to unit length, then orients
    it toward the origin (the camera): ``offset > 0``.  Tie-break for a plane through the origin
    (``offset == 0``): the normal's largest-magnitude component (the first such) is made positive.
    """

    normal: np.ndarray
    offset: float

    def __post_init__(self) -> None:
        n = np.asarray(self.normal, dtype=float)
        if n.shape != (3,) or not np.all(np.isfinite(n)):
            raise ValueError(f"normal: need 3 finite numbers, got {self.normal!r}")
        if not np.isfinite(self.offset):
            raise ValueError(f"offset: need a finite number, got {self.offset!r}")
        length = float(np.linalg.norm(n))
        if length == 0.0:
            raise ValueError("normal: must not be the zero vector")
        n, d = n / length, float(self.offset) / length
        if d < 0 or (d == 0 and n[np.argmax(np.abs(n))] < 0):
            n, d = -n, -d
        n = n + 0.0  # turns -0.0 into 0.0 so printing is stable
        n.flags.writeable = False
        object.__setattr__(self, "normal", n)
        object.__setattr__(self, "offset", d + 0.0)

    @classmethod
    def through(cls, point, normal) -> "Plane":
        """The plane with the given ``normal`` (any length) through ``point``: ``offset = -n . point``."""
        p = np.asarray(point, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f"point: need 3 finite numbers, got {point!r}")
        n = np.asarray(normal, dtype=float)
        return cls(n, -float(n @ p) if n.shape == (3,) else 0.0)

    def distance(self, points) -> np.ndarray:
        """Signed distance ``n . p + d`` (metres) of each point; positive on the camera's side."""
        p = np.asarray(points, dtype=float)
        if p.ndim == 0 or p.shape[-1] != 3:
            raise ValueError(f"points: need shape (3,) or (N, 3), got {p.shape}")
        return p @ self.normal + self.offset

    def angle_to(self, other: "Plane") -> float:
        """Angle between the two planes in degrees, in [0, 90] (normals compared up to sign)."""
        if not isinstance(other, Plane):
            raise ValueError(f"other: need a Plane, got {type(other).__name__}")
        sine = float(np.linalg.norm(np.cross(self.normal, other.normal)))
        return float(np.degrees(np.arctan2(sine, abs(float(self.normal @ other.normal)))))  # accurate near 0

    def transformed(self, rotation, translation) -> "Plane":
        """The image of this plane under ``p -> R p + t``: normal ``R n``, offset ``d - (R n) . t``."""
        r = np.asarray(rotation, dtype=float)
        t = np.asarray(translation, dtype=float)
        if r.shape != (3, 3) or not np.allclose(r @ r.T, np.eye(3), atol=1e-9):
            raise ValueError("rotation: need a 3x3 orthogonal matrix")
        if t.shape != (3,) or not np.all(np.isfinite(t)):
            raise ValueError(f"translation: need 3 finite numbers, got {translation!r}")
        n = r @ self.normal
        return Plane(n, self.offset - float(n @ t))

    def __repr__(self) -> str:
        nx, ny, nz = self.normal
        return f"Plane(normal=({nx:.6f}, {ny:.6f}, {nz:.6f}), offset={self.offset:.6f})"


def as_points(points, name: str = "points", *, minimum: int = 3) -> np.ndarray:
    """Check ``points`` is a finite (N, 3) array with at least ``minimum`` rows; return it as float."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"{name}: need an (N, 3) array of x, y, z, got shape {p.shape}")
    if len(p) < minimum:
        raise ValueError(f"{name}: need at least {minimum} points, got {len(p)}")
    if not np.all(np.isfinite(p)):
        bad = int(np.flatnonzero(~np.all(np.isfinite(p), axis=1))[0])
        raise ValueError(f"{name}: non-finite value in row {bad} (0-based): {p[bad]}")
    return p


def _principal(points: np.ndarray, name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centroid, singular values and right singular vectors of the centred points; rejects collinear sets."""
    centroid = points.mean(axis=0)
    _, s, vt = np.linalg.svd(points - centroid, full_matrices=False)
    if s[1] <= COLLINEAR_TOL * max(s[0], np.finfo(float).tiny):
        raise ValueError(f"{name}: all points are collinear (or coincident), so they do not determine a plane")
    return centroid, s, vt


def fit_plane(points) -> Plane:
    """Total-least-squares plane: minimises the sum of squared orthogonal distances ``sum (n . p_i + d)^2``.

    The minimiser passes through the centroid ``c`` and its normal is the right singular vector of the centred
    points ``P - c`` with the smallest singular value, so ``d = -n . c``.  Unlike ``z = a x + b y + c`` it treats
    the three coordinates alike and so fits planes of any orientation (walls included).
    """
    p = as_points(points)
    centroid, _, vt = _principal(p, "points")
    return Plane.through(centroid, vt[2])


def rms_distance(points, plane: Plane) -> float:
    """Root-mean-square signed distance ``sqrt(mean (n . p_i + d)^2)`` in metres."""
    if not isinstance(plane, Plane):
        raise ValueError(f"plane: need a Plane, got {type(plane).__name__}")
    p = as_points(points, minimum=1)
    return float(np.sqrt(np.mean(plane.distance(p) ** 2)))


def smoothness(points, plane: Plane) -> float:
    """Smoothness score of a surface: RMS point-to-plane distance in metres (lower is smoother).

    ``sqrt(mean_i (n . p_i + d)^2)`` over the surface's points.  When ``plane`` is the TLS plane of exactly these
    points this equals ``sqrt(lambda_min)`` of their covariance normalised by N (see :func:`covariance_rms`).
    """
    if not isinstance(plane, Plane):
        raise ValueError(f"plane: need a Plane, got {type(plane).__name__}")
    return rms_distance(as_points(points), plane)


def covariance_rms(points) -> float:
    """``sqrt`` of the smallest eigenvalue of the N-normalised covariance ``(1/N) sum (p_i - c)(p_i - c)^T`` (m).

    That eigenvalue is the mean squared orthogonal residual about the TLS plane, so this equals
    ``smoothness(points, fit_plane(points))``; about any other plane the RMS distance is larger.
    """
    p = as_points(points)
    lam = np.linalg.eigvalsh(np.cov(p.T, bias=True))
    return float(np.sqrt(max(lam[0], 0.0)))


def kinect_sigma(depth) -> np.ndarray:
    """Kinect v1 axial depth noise ``sigma_z(z) = 0.0012 + 0.0019 (z - 0.4)^2`` in metres (Nguyen et al. 2012).

    ``depth`` is z (metres, forward); the model holds for z >= 0.4 m, so smaller depths are clipped to 0.4 m.
    About 3.4 mm at 1.5 m, 6 mm at 2 m, 4 cm at 5 m.
    """
    z = np.asarray(depth, dtype=float)
    if not np.all(np.isfinite(z)):
        raise ValueError("depth: need finite depths (metres)")
    return 0.0012 + 0.0019 * (np.maximum(z, 0.4) - 0.4) ** 2


def noise_threshold(points, *, k: float = 3.0) -> np.ndarray:
    """Per-point inlier threshold ``k * sigma_z(z_i)`` (metres) from :func:`kinect_sigma`.

    The depth error moves a point along its viewing ray, changing its distance to a plane by at most
    ``|p| / z`` (<= 1.2 in a Kinect's field of view) times the depth error (see :func:`sensor_rms`), so ``k = 3``
    keeps practically all of a flat surface's points under Gaussian depth noise, at any range.
    """
    if not k > 0:
        raise ValueError(f"k: need a positive number of standard deviations, got {k!r}")
    return k * kinect_sigma(as_points(points, minimum=1)[:, 2])


def sensor_rms(points, plane: Plane) -> float:
    """RMS point-to-plane distance (m) that the Kinect's depth noise alone would cause.

    A point is ``p = z rho`` with ``rho = p / z`` along its viewing ray, so a depth error ``dz`` moves it by
    ``dz rho`` and its distance to the plane by ``dz (n . rho)``: the expected spread of point ``i`` is
    ``sigma_z(z_i) |n . p_i| / z_i`` (:func:`kinect_sigma`), small where the rays graze the surface.
    """
    if not isinstance(plane, Plane):
        raise ValueError(f"plane: need a Plane, got {type(plane).__name__}")
    p = as_points(points, minimum=1)
    if np.any(p[:, 2] <= 0):
        raise ValueError("points: need positive depths z (points in front of the camera)")
    spread = kinect_sigma(p[:, 2]) * np.abs(p @ plane.normal) / p[:, 2]
    return float(np.sqrt(np.mean(spread ** 2)))


# The rest of the API, re-exported lazily (PEP 562): those modules import this one, so they load on first use.
_ELSEWHERE = {"PlaneResult": "helpers.ransac", "ransac_plane": "helpers.ransac",
              "required_iterations": "helpers.ransac", "find_planes": "helpers.hallway",
              "hallway_names": "helpers.hallway"}


def __getattr__(name: str):
    if name in _ELSEWHERE:
        import importlib

        return getattr(importlib.import_module(_ELSEWHERE[name]), name)
    raise AttributeError(f"module 'helpers.planes' has no attribute {name!r}")


__all__ = ["Plane", "PlaneResult", "as_points", "covariance_rms", "find_planes", "fit_plane", "hallway_names",
           "kinect_sigma", "noise_threshold", "ransac_plane", "required_iterations", "rms_distance", "sensor_rms",
           "smoothness"]
