"""Planes ``n . p + d = 0`` (``n`` a unit normal, ``d`` in metres) in a depth camera's frame (x right, y down,
z forward, camera at the origin): the plane object, total-least-squares fitting, distances and smoothness.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from helpers import checks

#: Relative size of the second singular value of the centred points below which they count as collinear.
COLLINEAR_TOL = 1e-9
#: Per-point inlier thresholds may span at most this ratio (see :func:`as_thresholds`).
MAX_THRESHOLD_RATIO = 1e100


def unit_vector(value, name: str) -> np.ndarray:
    """``value`` (3 finite numbers, not all zero) scaled to unit length; divided by its largest ``|component|``
    first, so that ``|v|`` cannot overflow (TypeError / ValueError naming ``name``)."""
    v = checks.vector(value, name)
    scale = float(np.abs(v).max())
    if scale == 0.0:
        raise ValueError(f"{name}: must not be the zero vector")
    v = v / scale
    return v / np.sqrt(v @ v)


@dataclass(frozen=True, eq=False)
class Plane:
    """The plane ``normal . p + offset = 0``, ``offset`` in metres.  Any non-zero normal is rescaled to unit
    length with the offset and turned toward the camera, ``offset > 0`` (through the origin: its largest
    component positive), so that printed normals do not depend on the sign an SVD returns."""

    normal: np.ndarray
    offset: float

    def __post_init__(self) -> None:
        v = checks.vector(self.normal, "normal")
        n, scale = unit_vector(v, "normal"), float(np.abs(v).max())
        d = checks.real(self.offset, "offset") / scale / float(np.linalg.norm(v / scale))  # |v| cannot overflow
        if d < 0 or (d == 0 and n[np.argmax(np.abs(n))] < 0):
            n, d = -n, -d
        n = n + 0.0  # turns -0.0 into 0.0 so printing is stable
        n.flags.writeable = False
        object.__setattr__(self, "normal", n)
        object.__setattr__(self, "offset", d + 0.0)

    @classmethod
    def from_surface(cls, surface) -> Plane:
        """The plane of a simulated :class:`helpers.pointcloud.scenes.Surface`; ValueError if it is not planar."""
        if surface.normal is None or surface.offset is None:
            raise ValueError(f"surface: {getattr(surface, 'name', surface)!r} is not planar, so it has no plane")
        return cls(surface.normal, surface.offset)

    def distance(self, points) -> np.ndarray:
        """Signed distance ``n . p + d`` (metres) of each point; positive on the camera's side."""
        return np.asarray(points, dtype=float) @ self.normal + self.offset

    def open_side(self, points) -> float:
        """+1 or -1: the sign of the median distance of ``points`` (+1 at 0), the side most of them lie on (a
        hallway's inside, wherever the camera stands); one far-off point cannot turn a median."""
        return -1.0 if np.median(self.distance(points)) < 0 else 1.0

    def angle_to(self, other: Plane) -> float:
        """Angle between the two planes in degrees, in [0, 90] (normals compared up to sign)."""
        checks.instance(other, Plane, "other", "a Plane")
        sine = float(np.linalg.norm(np.cross(self.normal, other.normal)))
        return float(np.degrees(np.arctan2(sine, abs(float(self.normal @ other.normal)))))  # accurate near 0

    def __repr__(self) -> str:
        nx, ny, nz = self.normal
        return f"Plane(normal=({nx:.6f}, {ny:.6f}, {nz:.6f}), offset={self.offset:.6f})"


def as_points(points, name: str = "points", *, minimum: int = 3) -> np.ndarray:
    """``points`` as a finite float (N, 3) array of at least ``minimum`` rows (TypeError for booleans,
    complex numbers or strings, ValueError naming the first non-finite entry)."""
    return checks.real_array(points, name, ndim=2, columns=3, min_rows=minimum)


def as_thresholds(threshold, n: int) -> np.ndarray | float:
    """An inlier ``threshold`` (metres): one positive float, or an (n,) array at most MAX_THRESHOLD_RATIO apart
    (refits weigh points by ``(t_min / t_i)^2``: a wider span leaves all weights but one at zero)."""
    if np.ndim(threshold) == 0:  # a number, or a 0-d array
        return checks.real(threshold.item() if isinstance(threshold, np.ndarray) else threshold, "threshold",
                           positive=True)
    t = checks.real_array(threshold, "threshold", ndim=1, positive=True)
    checks.length(t, "threshold", n, "distances (m), one per point")
    if t.max() > MAX_THRESHOLD_RATIO * t.min():
        raise ValueError(f"threshold: need distances at most {MAX_THRESHOLD_RATIO:g} times apart, got {t.min():g} m "
                         f"(index {int(t.argmin())}) to {t.max():g} m (index {int(t.argmax())})")
    return t


def tls_normal(points: np.ndarray, weights: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, bool]:
    """Weighted centroid ``c``, the least right singular vector of the rows ``sqrt(w_i) (p_i - c)`` (weights in
    [0, 1], None: all 1; the points scaled to at most 1 first), and whether the points span a plane (the second
    singular value above COLLINEAR_TOL times the first)."""
    scale = max(float(np.abs(points).max()), np.finfo(float).tiny)
    q = points / scale
    c = q.mean(axis=0) if weights is None else weights @ q / weights.sum()
    q = q - c
    if weights is not None:
        q *= np.sqrt(weights)[:, None]
    _, s, vt = np.linalg.svd(q, full_matrices=False)
    return c * scale, vt[2], len(s) > 1 and s[1] > COLLINEAR_TOL * max(s[0], np.finfo(float).tiny)


def tls_plane(points: np.ndarray, weights: np.ndarray | None = None, name: str = "points") -> Plane:
    """The (weighted) TLS plane of checked points; ValueError if they do not span a plane, naming the row
    farthest from the median point (a glitch row far away makes the rest look like one point)."""
    centroid, normal, flat = tls_normal(points, weights)
    if not flat:
        far = int(np.argmax(np.abs(points - np.median(points, axis=0)).max(axis=1)))
        raise ValueError(f"{name}: the points do not determine a plane: they lie within {COLLINEAR_TOL:g} of "
                         f"their extent of one line (collinear or coincident; the farthest from the median "
                         f"point is row {far}, {points[far].tolist()})")
    return Plane(normal, -float(normal @ centroid))


def fit_plane(points) -> Plane:
    """Total-least-squares plane, minimising ``sum (n . p_i + d)^2``: through the centroid ``c``, ``n`` the right
    singular vector of ``P - c`` with the least singular value, ``d = -n . c``; walls included."""
    return tls_plane(as_points(points))


def fit_graph_plane(points) -> Plane:
    """The plane ``z = a x + b y + c`` minimising the squared *depth* residuals, as ``a x + b y - z + c = 0``
    (it cannot represent a wall, a plane containing the z direction)."""
    p = as_points(points)
    tls_plane(p)  # collinear points: refused, as by fit_plane
    (a, b, c), *_ = np.linalg.lstsq(np.c_[p[:, :2], np.ones(len(p))], p[:, 2], rcond=None)
    return Plane([a, b, -1.0], c)


def rotation_between(a, b) -> np.ndarray:
    """The smallest rotation taking the direction of ``a`` to that of ``b``: ``R = I + K + K^2 / (1 + cos)``, ``K``
    the cross-product matrix of ``a x b`` (unit vectors); for opposite directions ``2 u u^T - I``, ``u`` ⟂ ``a``."""
    a, b = unit_vector(a, "a"), unit_vector(b, "b")
    c = float(a @ b)
    if c < -1 + 1e-12:
        u = unit_vector(np.cross(a, np.eye(3)[np.argmin(np.abs(a))]), "axis")
        return 2 * np.outer(u, u) - np.eye(3)
    v = np.cross(a, b)
    k = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + k + k @ k / (1 + c)


def _distances(points, plane: Plane) -> np.ndarray:
    return checks.instance(plane, Plane, "plane", "a Plane").distance(as_points(points, minimum=1))


def mean_distance(points, plane: Plane) -> float:
    """Mean orthogonal point-to-plane distance ``mean_i |n . p_i + d|`` in metres (the course's accuracy figure)."""
    return float(np.mean(np.abs(_distances(points, plane))))


def rms_distance(points, plane: Plane) -> float:
    """Root-mean-square signed distance ``sqrt(mean (n . p_i + d)^2)`` in metres."""
    return float(np.sqrt(np.mean(_distances(points, plane) ** 2)))


def smoothness(points, plane: Plane) -> float:
    """A surface's smoothness score (m, at least 3 points): its RMS distance to ``plane``, which about their TLS
    plane is ``sqrt(lambda_min)`` of their N-normalised covariance."""
    return rms_distance(as_points(points), plane)
