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

import math
import numbers
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq
from scipy.special import ndtr

from helpers.camera import Sensor

#: Relative size of the second singular value of the centred points below which they count as collinear
#: (the one collinearity test of problem 4: fitting, RANSAC and the hallway all use :func:`check_not_collinear`).
COLLINEAR_TOL = 1e-9
#: Viewing angles beyond this (degrees, the sensor's own limit: it returns no points there) are clipped
#: before the incidence term of the noise model, which grows without bound toward 90 degrees.
MAX_INCIDENCE_DEG = Sensor().max_incidence_deg
#: Core of a surface for :func:`own_roughness`: residuals within this many expected standard deviations.
CORE_SIGMAS = 2.5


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
        if n.shape != (3,) or not np.isfinite(n).all():
            raise ValueError(f"normal: need 3 finite numbers, got {self.normal!r}")
        if not _is_real(self.offset) or not math.isfinite(float(self.offset)):
            raise ValueError(f"offset: need a finite number (metres), got {self.offset!r}")
        length = _length(n)
        if length == 0.0:
            raise ValueError("normal: must not be the zero vector")
        n, d = _canonical(n, float(self.offset), length)
        object.__setattr__(self, "normal", n)
        object.__setattr__(self, "offset", d)

    @classmethod
    def _unchecked(cls, normal: np.ndarray, offset: float) -> "Plane":
        """The plane of a non-zero finite float (3,) ``normal`` and a finite float ``offset`` computed internally
        (no checks: the constructor's normalisation and orientation only, for the inner loops of RANSAC)."""
        plane = object.__new__(cls)
        n, d = _canonical(normal, offset, _length(normal))
        object.__setattr__(plane, "normal", n)
        object.__setattr__(plane, "offset", d)
        return plane

    @classmethod
    def through(cls, point, normal) -> "Plane":
        """The plane with the given ``normal`` (any length) through ``point``: ``offset = -n . point``."""
        p = np.asarray(point, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f"point: need 3 finite numbers, got {point!r}")
        n = np.asarray(normal, dtype=float)
        return cls(n, -float(n @ p) if n.shape == (3,) else 0.0)

    @classmethod
    def from_surface(cls, surface) -> "Plane":
        """The plane of a ground-truth surface (anything with ``.normal`` and ``.offset``, e.g.
        :class:`helpers.scenes.Surface`); ValueError for a surface that is not planar (``normal`` is None)."""
        normal, offset = getattr(surface, "normal", None), getattr(surface, "offset", None)
        if normal is None or offset is None:
            raise ValueError(f"surface: need a planar surface with a normal and an offset, got {surface!r}")
        return cls(normal, offset)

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


def _length(n: np.ndarray) -> float:
    """Euclidean length of a float vector: ``sqrt(n . n)``, what numpy.linalg.norm computes, minus its overhead."""
    return math.sqrt(float(n @ n))


def _canonical(n: np.ndarray, d: float, length: float) -> tuple[np.ndarray, float]:
    """``(n, d) / length``, turned so that ``d > 0`` (for ``d == 0``: the largest ``|n_i|`` positive); the
    normal read-only."""
    n, d = n / length, d / length
    if d < 0 or (d == 0 and n[np.argmax(np.abs(n))] < 0):
        n, d = -n, -d
    n = n + 0.0  # turns -0.0 into 0.0 so printing is stable
    n.flags.writeable = False
    return n, d + 0.0


def _is_real(x) -> bool:
    """A real number (Python or numpy scalar), not a bool or a string."""
    return isinstance(x, numbers.Real) and not isinstance(x, (bool, np.bool_))


def as_points(points, name: str = "points", *, minimum: int = 3, check_finite: bool = True) -> np.ndarray:
    """Check ``points`` is a finite (N, 3) array with at least ``minimum`` rows; return it as float.

    ``check_finite=False`` (as in scipy.linalg) leaves the finiteness check to the caller, who may have a
    cheaper one (e.g. a finite column sum: a NaN or infinity anywhere makes the sum non-finite)."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"{name}: need an (N, 3) array of x, y, z, got shape {p.shape}")
    if len(p) < minimum:
        raise ValueError(f"{name}: need at least {minimum} points, got {len(p)}")
    if check_finite and not np.isfinite(p).all():
        bad = int(np.flatnonzero(~np.isfinite(p).all(axis=1))[0])
        raise ValueError(f"{name}: non-finite value in row {bad} (0-based): {p[bad]}")
    return p


def as_thresholds(threshold, n: int, *, expand: bool = True) -> np.ndarray | float:
    """Check an inlier ``threshold`` (metres: one positive number, or one per point for ``n`` points) and
    return it as an (n,) array (with ``expand=False`` a single number stays a float)."""
    if type(threshold) is float or type(threshold) is int:  # the common case, without numpy's overhead
        if not (math.isfinite(threshold) and threshold > 0):
            raise ValueError(f"threshold: need positive finite distances (metres), got {threshold!r}")
        return np.full(n, float(threshold)) if expand else float(threshold)
    try:
        t = np.asarray(threshold, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"threshold: need positive finite distances (metres), got {threshold!r}") from None
    if t.ndim == 0:
        if isinstance(threshold, (str, bytes, bool, np.bool_)) or not (np.isfinite(t) and t > 0):
            raise ValueError(f"threshold: need positive finite distances (metres), got {threshold!r}")
        return np.full(n, float(t)) if expand else float(t)
    if t.shape != (n,):
        raise ValueError(f"threshold: need a number or one per point (shape ({n},)), got shape {t.shape}")
    if not np.all(np.isfinite(t)) or not np.all(t > 0):
        raise ValueError("threshold: need positive finite distances (metres)")
    return t


def as_seed(seed) -> int:
    """Check a random ``seed``: a non-negative integer (not a bool)."""
    if not (isinstance(seed, (int, np.integer)) and not isinstance(seed, (bool, np.bool_)) and seed >= 0):
        raise ValueError(f"seed: need a non-negative integer, got {seed!r}")
    return int(seed)


def as_count(value, name: str, minimum: int = 1) -> int:
    """Check an integer argument ``name`` (not a bool) is at least ``minimum``."""
    if not (isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_)) and value >= minimum):
        raise ValueError(f"{name}: need an integer >= {minimum}, got {value!r}")
    return int(value)


def _principal(points: np.ndarray, name: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centroid, singular values and right singular vectors of the centred points; rejects collinear sets:
    the second singular value at most ``COLLINEAR_TOL`` times the first."""
    centroid = points.mean(axis=0)
    _, s, vt = np.linalg.svd(points - centroid, full_matrices=False)
    if s[1] <= COLLINEAR_TOL * max(s[0], np.finfo(float).tiny):
        raise ValueError(f"{name}: all points are collinear (or coincident), so they do not determine a plane")
    return centroid, s, vt


def check_not_collinear(points, name: str = "points") -> None:
    """Raise ValueError if the (N, 3) ``points`` are collinear or coincident (they determine no plane)."""
    _principal(as_points(points, name), name)


def fit_plane(points) -> Plane:
    """Total-least-squares plane: minimises the sum of squared orthogonal distances ``sum (n . p_i + d)^2``.

    The minimiser passes through the centroid ``c`` and its normal is the right singular vector of the centred
    points ``P - c`` with the smallest singular value, so ``d = -n . c``.  Unlike ``z = a x + b y + c`` it treats
    the three coordinates alike and so fits planes of any orientation (walls included).
    """
    p = as_points(points)
    centroid, _, vt = _principal(p, "points")
    return Plane.through(centroid, vt[2])


def fit_plane_weighted(points, weights) -> Plane:
    """Weighted TLS plane: minimises ``sum w_i (n . p_i + d)^2`` for weights ``w_i >= 0`` (not all zero).

    It passes through the weighted centroid ``c``; its normal is the eigenvector of the weighted scatter matrix
    ``sum w_i (p_i - c)(p_i - c)^T`` with the least eigenvalue (0/1 weights: the TLS plane of the chosen points).
    """
    p = as_points(points)
    w = np.asarray(weights, dtype=float)
    if w.shape != (len(p),) or not np.all(np.isfinite(w)) or np.any(w < 0) or not w.sum() > 0:
        raise ValueError(f"weights: need {len(p)} finite non-negative weights, not all zero")
    c = w @ p / w.sum()
    q = p - c
    normal = np.linalg.eigh((q.T * w) @ q)[1][:, 0]
    return Plane.through(c, normal)


def fit_graph_plane(points) -> Plane:
    """The least-squares plane ``z = a x + b y + c`` (minimises the squared *depth* residuals, not the
    orthogonal ones), as the Plane ``a x + b y - z + c = 0``.  It cannot represent a plane containing the z
    direction (a wall seen from inside a hallway); shown beside :func:`fit_plane` as the wrong model."""
    p = as_points(points)
    check_not_collinear(p)
    (a, b, c), *_ = np.linalg.lstsq(np.c_[p[:, :2], np.ones(len(p))], p[:, 2], rcond=None)
    return Plane([a, b, -1.0], c)


def rotation_between(a, b) -> np.ndarray:
    """The rotation matrix ``R`` taking the direction of ``a`` to that of ``b`` (both non-zero 3-vectors) by
    the smallest angle: Rodrigues' formula ``R = I + K + K^2 / (1 + cos)`` with ``K`` the cross-product matrix
    of ``a x b`` (unit vectors); for opposite directions, a half turn about an axis perpendicular to ``a``."""
    vecs = []
    for name, v in (("a", a), ("b", b)):
        v = np.asarray(v, dtype=float)
        if v.shape != (3,) or not np.all(np.isfinite(v)) or not np.linalg.norm(v) > 0:
            raise ValueError(f"{name}: need a non-zero 3-vector of finite numbers")
        vecs.append(v / np.linalg.norm(v))
    a, b = vecs
    c = float(a @ b)
    if c < -1 + 1e-12:  # opposite: turn by pi about the unit axis u perpendicular to a, R = 2 u u^T - I
        u = np.cross(a, np.eye(3)[np.argmin(np.abs(a))])
        u /= np.linalg.norm(u)
        return 2 * np.outer(u, u) - np.eye(3)
    v = np.cross(a, b)
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + k + k @ k / (1 + c)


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
    check_not_collinear(p)
    lam = np.linalg.eigvalsh(np.cov(p.T, bias=True))
    return float(np.sqrt(max(lam[0], 0.0)))


def _depths(depth, name: str) -> np.ndarray:
    z = np.asarray(depth, dtype=float)
    if not np.all(np.isfinite(z)) or not np.all(z > 0):
        raise ValueError(f"{name}: need finite positive depths z (metres, points in front of the camera)")
    return z


def kinect_sigma(depth, incidence=0.0) -> np.ndarray:
    """Kinect v1 axial depth noise (m) at ``depth`` z (m) and viewing ``incidence`` (rad, angle between the ray
    and the surface normal): the sensor model of :meth:`helpers.camera.Sensor.axial_sigma` (Nguyen et al. 2012),
    ``0.0012 + 0.0019 (z - 0.4)^2 + 0.0001 / sqrt(z) * theta^2 / (pi/2 - theta)^2``.

    The model holds for z >= 0.4 m, so smaller positive depths are taken as 0.4 m.  Head-on: about 3.5 mm at
    1.5 m, 6 mm at 2 m, 4 cm at 5 m; the incidence term adds little below 60 degrees.
    """
    z = _depths(depth, "depth")
    th = np.asarray(incidence, dtype=float)
    if not np.all(np.isfinite(th)) or np.any(th < 0) or np.any(th >= np.pi / 2):
        raise ValueError("incidence: need viewing angles in [0, pi/2) radians")
    return Sensor.axial_sigma(np.maximum(z, 0.4), th)


def noise_threshold(points, *, k: float = 3.0) -> np.ndarray:
    """Per-point inlier threshold ``k * sigma_z(z_i)`` (metres) from :func:`kinect_sigma` at normal incidence.

    ``points`` must be in the camera frame (metres, z = depth forward, all z > 0), since the noise depends on
    the depth: a rotated or shifted cloud needs its thresholds computed before it is moved.  The depth error
    moves a point along its viewing ray, changing its distance to a plane by at most ``|p| / z`` (<= 1.204 in a
    Kinect's 57 x 43 degree field of view) times the depth error (see :func:`sensor_rms`), so ``k = 3`` keeps
    practically all of a flat surface's points under Gaussian depth noise, at any range.
    """
    if not (_is_real(k) and np.isfinite(k) and k > 0):
        raise ValueError(f"k: need a positive number of standard deviations, got {k!r}")
    p = as_points(points, minimum=1)
    return k * kinect_sigma(_depths(p[:, 2], "points"))


def _sensor_spread(p: np.ndarray, plane: Plane) -> np.ndarray:
    """Each point's expected distance spread from depth noise: ``sigma_z(z_i, theta_i) |n . p_i| / z_i``."""
    along = np.abs(p @ plane.normal)
    theta = np.arccos(np.clip(along / np.linalg.norm(p, axis=1), 0.0, 1.0))
    theta = np.minimum(theta, np.radians(MAX_INCIDENCE_DEG))
    return kinect_sigma(p[:, 2], theta) * along / p[:, 2]


def _surface_points(points, plane) -> np.ndarray:
    if not isinstance(plane, Plane):
        raise ValueError(f"plane: need a Plane, got {type(plane).__name__}")
    p = as_points(points, minimum=1)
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
    p = _surface_points(points, plane)
    if not (_is_real(sigmas) and 1 <= sigmas <= 10):
        raise ValueError(f"sigmas: need a core half-width from 1 to 10 standard deviations, got {sigmas!r}")
    if len(p) < 3:
        raise ValueError(f"points: need at least 3 points, got {len(p)}")
    r2, s2 = plane.distance(p) ** 2, _sensor_spread(p, plane) ** 2
    k = float(sigmas)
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


# The rest of the API, re-exported lazily (PEP 562): those modules import this one, so they load on first use.
_ELSEWHERE = {"PlaneResult": "helpers.ransac", "ransac_plane": "helpers.ransac",
              "required_iterations": "helpers.ransac", "find_planes": "helpers.hallway",
              "hallway_names": "helpers.hallway"}


def __getattr__(name: str):
    if name in _ELSEWHERE:
        import importlib

        return getattr(importlib.import_module(_ELSEWHERE[name]), name)
    raise AttributeError(f"module 'helpers.planes' has no attribute {name!r}")


__all__ = ["Plane", "PlaneResult", "Roughness", "as_count", "as_points", "as_seed", "as_thresholds",
           "check_not_collinear", "covariance_rms", "find_planes", "fit_graph_plane", "fit_plane",
           "fit_plane_weighted", "hallway_names", "kinect_sigma", "noise_threshold", "own_roughness",
           "ransac_plane", "required_iterations", "rms_distance", "rotation_between", "sensor_rms", "smoothness"]
