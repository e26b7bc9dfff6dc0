"""Planes in 3D point clouds: the plane object, total-least-squares fitting, smoothness.

A plane is the set of points p with ``n . p + d = 0`` for a unit normal ``n`` and an offset ``d`` (metres).
Point clouds here are in a depth camera's frame (x right, y down, z forward, metres, camera at the origin),
so every :class:`Plane` is stored in one canonical orientation: **the normal points toward the camera**, i.e.
the origin lies on the positive side and ``d >= 0``.  This makes printed normals independent of the sign an
SVD happens to return.  Robust fitting (RANSAC) lives in :mod:`helpers.ransac`, the planes of a hallway in
:mod:`helpers.hallway`, and the sensor's noise and a surface's own roughness in :mod:`helpers.surface_noise`;
their entry points are re-exported at the end of this module, so the whole API of problem 4 can be imported
from ``helpers.planes``.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

#: Relative size of the second singular value of the centred points below which they count as collinear
#: (the one collinearity test of problem 4: fitting, RANSAC and the hallway all use :func:`check_not_collinear`).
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


def mean_distance(points, plane: Plane) -> float:
    """Mean orthogonal point-to-plane distance ``mean_i |n . p_i + d|`` in metres (the course's accuracy figure)."""
    if not isinstance(plane, Plane):
        raise ValueError(f"plane: need a Plane, got {type(plane).__name__}")
    p = as_points(points, minimum=1)
    return float(np.mean(np.abs(plane.distance(p))))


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


# The rest of the API, re-exported lazily (PEP 562): those modules import this one, so they load on first use.
_ELSEWHERE = {"PlaneResult": "helpers.ransac", "ransac_plane": "helpers.ransac",
              "required_iterations": "helpers.ransac", "find_planes": "helpers.hallway",
              "hallway_names": "helpers.hallway", "CORE_SIGMAS": "helpers.surface_noise",
              "MAX_INCIDENCE_DEG": "helpers.surface_noise", "Roughness": "helpers.surface_noise",
              "kinect_sigma": "helpers.surface_noise", "noise_threshold": "helpers.surface_noise",
              "own_roughness": "helpers.surface_noise", "sensor_rms": "helpers.surface_noise"}


def __getattr__(name: str):
    if name in _ELSEWHERE:
        import importlib

        return getattr(importlib.import_module(_ELSEWHERE[name]), name)
    raise AttributeError(f"module 'helpers.planes' has no attribute {name!r}")


__all__ = ["Plane", "PlaneResult", "Roughness", "as_count", "as_points", "as_seed", "as_thresholds",
           "check_not_collinear", "covariance_rms", "find_planes", "fit_graph_plane", "fit_plane",
           "fit_plane_weighted", "hallway_names", "kinect_sigma", "mean_distance", "noise_threshold", "own_roughness",
           "ransac_plane", "required_iterations", "rms_distance", "rotation_between", "sensor_rms", "smoothness"]
