"""A Kinect-v1-like depth camera: pinhole rays, exact ray-shape intersections and the sensor's errors.

Metres; the camera and world frames have x right, y down, z forward.  A shape's ``intersect(origin, d)`` gives,
for unit rays ``d`` (N, 3) from ``origin`` (3,), the distance along each (inf: a miss) and the unit normal
there, facing the ray.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from helpers import checks

_EPS = 1e-9


def _vectors(shape, *names: str) -> None:
    """Store the named fields of the frozen dataclass ``shape`` as checked 3-vectors."""
    for name in names:
        object.__setattr__(shape, name, checks.vector(getattr(shape, name), name))


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _facing(normal: np.ndarray, d: np.ndarray) -> np.ndarray:
    """The normals (3,) or (N, 3), each flipped if needed to face its ray ``d`` (N, 3)."""
    normal = np.broadcast_to(normal, d.shape)
    sign = np.where(np.einsum("ij,ij->i", normal, d) > 0, -1.0, 1.0)
    return normal * sign[:, None]


def rotation(yaw_deg: float = 0.0, pitch_deg: float = 0.0, roll_deg: float = 0.0) -> np.ndarray:
    """Camera-to-world rotation R = R_y(yaw) R_x(pitch) R_z(roll) (degrees): turned right by yaw, tilted down
    by pitch, rolled clockwise as the camera sees it by roll.  R @ [0, 0, 1] is the optical axis."""
    y, p, r = np.radians([checks.real(yaw_deg, "yaw_deg"), checks.real(pitch_deg, "pitch_deg"),
                          checks.real(roll_deg, "roll_deg")])
    yaw = np.array([[np.cos(y), 0, np.sin(y)], [0, 1, 0], [-np.sin(y), 0, np.cos(y)]])
    pitch = np.array([[1, 0, 0], [0, np.cos(p), np.sin(p)], [0, -np.sin(p), np.cos(p)]])
    roll = np.array([[np.cos(r), -np.sin(r), 0], [np.sin(r), np.cos(r), 0], [0, 0, 1]])
    return yaw @ pitch @ roll


@dataclass(frozen=True)
class Rectangle:
    """The points ``center + a half_u + b half_v``, |a|, |b| <= 1 (m), of non-zero perpendicular half edges."""

    center: np.ndarray
    half_u: np.ndarray
    half_v: np.ndarray

    def __post_init__(self):
        _vectors(self, "center", "half_u", "half_v")
        nu, nv = np.linalg.norm(self.half_u), np.linalg.norm(self.half_v)
        if nu == 0 or nv == 0 or abs(self.half_u @ self.half_v) > 1e-9 * nu * nv:
            raise ValueError("half_u, half_v: need two non-zero perpendicular half-edge vectors")

    @property
    def normal(self) -> np.ndarray:
        return _unit(np.cross(self.half_u, self.half_v))

    def intersect(self, origin: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = self.normal
        denom = d @ n
        with np.errstate(divide="ignore", invalid="ignore"):
            r = ((self.center - origin) @ n) / denom
        q = origin + r[:, None] * d - self.center
        a = (q @ self.half_u) / (self.half_u @ self.half_u)
        b = (q @ self.half_v) / (self.half_v @ self.half_v)
        hit = (np.abs(denom) > _EPS) & (r > _EPS) & (np.abs(a) <= 1) & (np.abs(b) <= 1)
        return np.where(hit, r, np.inf), _facing(n, d)


@dataclass(frozen=True)
class Triangle:
    """The triangle with corners ``a``, ``b``, ``c``, not collinear (Möller-Trumbore intersection)."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray

    def __post_init__(self):
        _vectors(self, "a", "b", "c")
        if np.linalg.norm(np.cross(self.b - self.a, self.c - self.a)) < 1e-12:
            raise ValueError("a, b, c: the triangle's corners are collinear")

    @property
    def center(self) -> np.ndarray:
        return (self.a + self.b + self.c) / 3

    @property
    def normal(self) -> np.ndarray:
        return _unit(np.cross(self.b - self.a, self.c - self.a))

    def intersect(self, origin, d):
        e1, e2 = self.b - self.a, self.c - self.a
        p = np.cross(d, e2)
        det = p @ e1
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / det
            s = origin - self.a
            u = (p @ s) * inv
            q = np.cross(s, e1)
            v = (d @ q) * inv
            r = (q @ e2) * inv
        hit = (np.abs(det) > _EPS) & (u >= 0) & (v >= 0) & (u + v <= 1) & (r > _EPS)
        return np.where(hit, r, np.inf), _facing(self.normal, d)


def _sphere_hits(oc: np.ndarray, d: np.ndarray, radius: float) -> np.ndarray:
    """The nearest positive root r of |oc + r d|^2 = radius^2 for the unit rays d (N, 3); inf for none."""
    b = d @ oc
    h = b * b - (oc @ oc - radius * radius)
    root = np.sqrt(np.where(h >= 0, h, 0.0))
    near, far = -b - root, -b + root
    r = np.where(near > _EPS, near, np.where(far > _EPS, far, np.inf))
    return np.where(h >= 0, r, np.inf)


@dataclass(frozen=True)
class Ellipsoid:
    """The ellipsoid with semi-axes ``radii`` (m, each > 0) along the columns of the rotation ``axes``."""

    center: np.ndarray
    radii: np.ndarray
    axes: np.ndarray = field(default_factory=lambda: np.eye(3))

    def __post_init__(self):
        _vectors(self, "center")
        object.__setattr__(self, "radii", checks.vector(self.radii, "radii", positive=True))
        object.__setattr__(self, "axes", checks.rotation(self.axes, "axes"))

    def intersect(self, origin, d):
        o = ((origin - self.center) @ self.axes) / self.radii  # the frame where the ellipsoid is the unit sphere
        dl = (d @ self.axes) / self.radii
        scale = np.linalg.norm(dl, axis=1)
        r = _sphere_hits(o, dl / scale[:, None], 1.0) / scale  # the same point, at the world ray's length
        q = o + np.where(np.isfinite(r), r, 0.0)[:, None] * dl
        n = _unit((q / self.radii) @ self.axes.T)
        return r, _facing(n, d)


@dataclass(frozen=True)
class Capsule:
    """The points within ``radius`` (m, > 0) of the segment from ``a`` to ``b`` (a != b)."""

    a: np.ndarray
    b: np.ndarray
    radius: float

    def __post_init__(self):
        _vectors(self, "a", "b")
        if not checks.real(self.radius, "radius") > 0 or np.allclose(self.a, self.b):
            raise ValueError("radius, a, b: need radius > 0 and a != b")

    def intersect(self, origin, d):
        axis = _unit(self.b - self.a)
        length = float(np.linalg.norm(self.b - self.a))
        oa = origin - self.a
        dp = d - np.outer(d @ axis, axis)  # the components perpendicular to the axis
        op = oa - (oa @ axis) * axis
        qa = np.einsum("ij,ij->i", dp, dp)
        qb = dp @ op
        qc = op @ op - self.radius ** 2
        h = qb * qb - qa * qc
        with np.errstate(divide="ignore", invalid="ignore"):
            near = (-qb - np.sqrt(np.where(h >= 0, h, 0.0))) / qa
        s = oa @ axis + near * (d @ axis)
        r_cyl = np.where((h >= 0) & (qa > _EPS) & (near > _EPS) & (s >= 0) & (s <= length), near, np.inf)
        r = np.minimum(r_cyl, np.minimum(_sphere_hits(origin - self.a, d, self.radius),
                                         _sphere_hits(origin - self.b, d, self.radius)))
        p = origin + np.where(np.isfinite(r), r, 0.0)[:, None] * d
        t = np.clip((p - self.a) @ axis, 0.0, length)
        n = _unit(p - (self.a + t[:, None] * axis))
        return r, _facing(n, d)


def cast(shapes, origin: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where each unit ray ``d`` (N, 3) from ``origin`` (3,) first hits ``shapes`` (nearer shapes hide farther
    ones): the index of the shape (-1 for none), the distance (m; inf) and the unit normal facing the ray (0)."""
    d = np.asarray(d, dtype=float)
    best = np.full(len(d), np.inf)
    index = np.full(len(d), -1)
    normal = np.zeros_like(d)
    for k, shape in enumerate(shapes):
        r, n = shape.intersect(origin, d)
        closer = r < best
        best[closer], index[closer], normal[closer] = r[closer], k, n[closer]
    return index, best, normal


@dataclass(frozen=True)
class Camera:
    """A pinhole camera of ``width`` x ``height`` pixels with field of view ``fov_deg`` (horizontal, vertical;
    degrees, each in (0, 180)) at ``position`` (world, m), turned by the camera-to-world ``rotation``."""

    width: int = 640
    height: int = 480
    fov_deg: tuple[float, float] = (57.0, 43.0)
    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))

    def __post_init__(self):
        for name in ("width", "height"):
            object.__setattr__(self, name, checks.integer(getattr(self, name), name, minimum=1))
        fov = [checks.in_range(angle, "fov_deg", 0, 180, low_open=True, high_open=True)
               for angle in checks.vector(self.fov_deg, "fov_deg", size=2)]
        object.__setattr__(self, "fov_deg", tuple(fov))
        _vectors(self, "position")
        object.__setattr__(self, "rotation", checks.rotation(self.rotation, "rotation"))

    @property
    def focal(self) -> tuple[float, float]:
        """Focal lengths (fx, fy) in pixels: f = (size/2) / tan(fov/2)."""
        return (self.width / 2 / np.tan(np.radians(self.fov_deg[0]) / 2),
                self.height / 2 / np.tan(np.radians(self.fov_deg[1]) / 2))

    def pixel_rays(self, stride: float = 1) -> np.ndarray:
        """Unit rays (camera frame) through pixel positions ``stride`` (> 0) pixels apart, from half a stride
        inside the corner, row by row: stride 1 gives every pixel centre."""
        s = checks.real(stride, "stride", positive=True)
        fx, fy = self.focal
        v, u = np.meshgrid(np.arange(s / 2, self.height, s), np.arange(s / 2, self.width, s), indexing="ij")
        d = np.stack([(u.ravel() - self.width / 2) / fx, (v.ravel() - self.height / 2) / fy,
                      np.ones(u.size)], axis=1)
        return _unit(d)

    def project(self, points: np.ndarray) -> np.ndarray:
        """Pixel coordinates (u, v) = (fx x/z + W/2, fy y/z + H/2) of camera-frame points (N, 3); ValueError
        unless every z > 0 (a point behind the camera would land on a mirrored pixel)."""
        p = checks.real_array(points, "points", ndim=2, columns=3)
        if not np.all(p[:, 2] > 0):
            raise ValueError("points: need z > 0 (in front of the camera) to project")
        fx, fy = self.focal
        return np.stack([fx * p[:, 0] / p[:, 2] + self.width / 2, fy * p[:, 1] / p[:, 2] + self.height / 2], 1)

    def to_camera(self, p_world: np.ndarray) -> np.ndarray:
        """Points (N, 3) from the world frame to the camera frame: R^T (p - position)."""
        return (np.asarray(p_world, dtype=float) - self.position) @ self.rotation


@dataclass(frozen=True)
class Sensor:
    """The depth sensor (m, degrees): no return outside [min_depth, max_depth], beyond ``max_incidence_deg`` or
    (probability ``dropout``) at random; else Nguyen's noise, rounded to depth steps of 1/8-pixel disparity,
    about 2.85e-3 z^2 m (Khoshelham and Elberink, Sensors 12(2), 2012)."""

    min_depth: float = 0.5
    max_depth: float = 5.5
    max_incidence_deg: float = 80.0
    dropout: float = 0.0
    step_coefficient: float = 2.85e-3  # the depth step is step_coefficient z^2

    def __post_init__(self):
        checks.real(self.min_depth, "min_depth", positive=True)
        checks.interval(self.min_depth, self.max_depth, ("min_depth", "max_depth"))
        checks.in_range(self.max_incidence_deg, "max_incidence_deg", 0, 90, low_open=True, high_open=True)
        checks.in_range(self.dropout, "dropout", 0, 1, high_open=True)
        checks.real(self.step_coefficient, "step_coefficient", positive=True)

    @staticmethod
    def axial_sigma(z, incidence=0.0) -> np.ndarray:
        """Nguyen, Izadi and Lovell (2012): sigma_z = 0.0012 + 0.0019 (z - 0.4)^2 + 0.0001/sqrt(z) th^2/(pi/2 - th)^2
        (m) at depth z > 0 (m) and incidence 0 <= th < pi/2 (rad).  Unchecked, on the simulator's hot path."""
        z, th = np.asarray(z, dtype=float), np.asarray(incidence, dtype=float)
        return 0.0012 + 0.0019 * (z - 0.4) ** 2 + 0.0001 / np.sqrt(z) * th ** 2 / (np.pi / 2 - th) ** 2

    def depth_step(self, z) -> np.ndarray:
        """The spacing of the representable depths near z: step_coefficient z^2 (m)."""
        return self.step_coefficient * np.asarray(z, dtype=float) ** 2

    def measure(self, z, incidence, rng: np.random.Generator) -> np.ndarray:
        """Measured depths (m) of true depths ``z`` (inf: no hit) seen at ``incidence`` (rad); NaN for no return.
        Nguyen's sigma includes the rounding, so the Gaussian added before it has variance sigma^2 - step^2/12;
        the sum is rounded to the nearest representable depth, 1/z a whole multiple of step_coefficient."""
        z, th = np.asarray(z, dtype=float), np.asarray(incidence, dtype=float)
        lost = rng.random(z.shape) < self.dropout
        gauss = rng.standard_normal(z.shape)
        valid = (z >= self.min_depth) & (z <= self.max_depth) & ~lost & (th <= np.radians(self.max_incidence_deg))
        zc, thc = np.where(valid, z, 1.0), np.where(valid, th, 0.0)
        var = np.maximum(self.axial_sigma(zc, thc) ** 2 - self.depth_step(zc) ** 2 / 12, 0.0)
        c = self.step_coefficient
        return np.where(valid, 1.0 / (np.round(1.0 / ((zc + np.sqrt(var) * gauss) * c)) * c), np.nan)
