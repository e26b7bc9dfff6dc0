"""A Kinect-v1-like depth camera: pinhole rays, exact ray-shape intersections, and the sensor's errors.

Frames and units: metres; the camera frame has x right, y down, z forward (the course's convention).
Scenes are built in a *world* frame with the same axes (y down, so "up" is -y); a :class:`Camera`
holds its pose in that frame.  Every ray direction handed to a shape is a unit vector, and every
``intersect`` returns the distance ``r`` along the ray (``inf`` for a miss) and the unit surface
normal facing the ray.

The sensor (:class:`Sensor`) follows Nguyen, Izadi & Lovell (2012): axial noise
sigma_z(z, theta) = 0.0012 + 0.0019 (z - 0.4)^2 + 0.0001/sqrt(z) * theta^2 / (pi/2 - theta)^2  (m),
depth from disparity in steps of 1/8 px, i.e. steps in 1/z of constant size, a depth step of
about 2.85e-3 z^2 m (Khoshelham and Elberink, Sensors 12(2), 2012); no return outside the working range or
beyond a grazing angle, and valid returns lost at random with probability ``dropout`` (0 by default).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from helpers import checks

_EPS = 1e-9


def _rows(value, name: str) -> np.ndarray:
    """``value`` as a finite (N, 3) float array."""
    return checks.real_array(value, name, ndim=2, columns=3)


def _vector_fields(shape, *names: str) -> None:
    """Check and store the named fields of a frozen dataclass ``shape`` as 3-vectors of floats."""
    for name in names:
        object.__setattr__(shape, name, checks.vector(getattr(shape, name), name))


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _facing(normal: np.ndarray, d: np.ndarray) -> np.ndarray:
    """Flip ``normal`` (N, 3) where needed so that it faces against the rays ``d`` (N, 3)."""
    sign = np.where(np.einsum("ij,ij->i", normal, d) > 0, -1.0, 1.0)
    return normal * sign[:, None]


def rotation(yaw_deg: float = 0.0, pitch_deg: float = 0.0, roll_deg: float = 0.0) -> np.ndarray:
    """Camera-to-world rotation for a camera turned right by ``yaw``, tilted down by ``pitch``, rolled
    clockwise (as the camera sees it) by ``roll``; all in degrees.  ``R @ [0, 0, 1]`` is the optical axis.

    R = R_y(yaw) R_x(pitch) R_z(roll): turning about the vertical y, then tilting about the camera's x, then
    rolling about its optical axis z."""
    y, p, r = np.radians([checks.real(yaw_deg, "yaw_deg"), checks.real(pitch_deg, "pitch_deg"),
                           checks.real(roll_deg, "roll_deg")])
    yaw = np.array([[np.cos(y), 0, np.sin(y)], [0, 1, 0], [-np.sin(y), 0, np.cos(y)]])
    pitch = np.array([[1, 0, 0], [0, np.cos(p), np.sin(p)], [0, -np.sin(p), np.cos(p)]])
    roll = np.array([[np.cos(r), -np.sin(r), 0], [np.sin(r), np.cos(r), 0], [0, 0, 1]])
    return yaw @ pitch @ roll


# ---------------------------------------------------------------- shapes (world frame)

@dataclass(frozen=True)
class Rectangle:
    """A finite planar rectangle: ``center + a*half_u + b*half_v`` for |a|, |b| <= 1 (half_u ⟂ half_v)."""

    center: np.ndarray
    half_u: np.ndarray
    half_v: np.ndarray

    def __post_init__(self):
        _vector_fields(self, "center", "half_u", "half_v")
        nu, nv = np.linalg.norm(self.half_u), np.linalg.norm(self.half_v)
        if nu == 0 or nv == 0 or abs(self.half_u @ self.half_v) > 1e-9 * nu * nv:
            raise ValueError("half_u, half_v: need two non-zero perpendicular half-edge vectors")

    @property
    def normal(self) -> np.ndarray:
        """Unit normal half_u x half_v (its sign is arbitrary; ground truth orients it toward the camera)."""
        return _unit(np.cross(self.half_u, self.half_v))

    @property
    def area(self) -> float:
        """Area 4 |half_u| |half_v| (m^2)."""
        return 4.0 * float(np.linalg.norm(self.half_u) * np.linalg.norm(self.half_v))

    def intersect(self, origin: np.ndarray, d: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = self.normal
        denom = d @ n
        with np.errstate(divide="ignore", invalid="ignore"):
            r = ((self.center - origin) @ n) / denom
        q = origin + r[:, None] * d - self.center
        a = (q @ self.half_u) / (self.half_u @ self.half_u)
        b = (q @ self.half_v) / (self.half_v @ self.half_v)
        hit = (np.abs(denom) > _EPS) & (r > _EPS) & (np.abs(a) <= 1) & (np.abs(b) <= 1)
        return np.where(hit, r, np.inf), _facing(np.broadcast_to(n, d.shape), d)

    def sample(self, count: int, rng: np.random.Generator) -> np.ndarray:
        """``count`` points uniform over the rectangle's area, (count, 3)."""
        ab = rng.uniform(-1.0, 1.0, size=(count, 2))
        return self.center + ab[:, :1] * self.half_u + ab[:, 1:] * self.half_v


@dataclass(frozen=True)
class Triangle:
    """A flat triangle with corners ``a``, ``b``, ``c`` (Möller-Trumbore intersection)."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray

    def __post_init__(self):
        _vector_fields(self, "a", "b", "c")
        if np.linalg.norm(np.cross(self.b - self.a, self.c - self.a)) < 1e-12:
            raise ValueError("a, b, c: the triangle's corners are collinear")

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
        n = _unit(np.cross(e1, e2))
        return np.where(hit, r, np.inf), _facing(np.broadcast_to(n, d.shape), d)


def _sphere_hits(oc: np.ndarray, d: np.ndarray, radius: float) -> np.ndarray:
    """Nearest positive root r of |oc + r d|^2 = radius^2 for unit d; oc is (3,) or (N, 3)."""
    b = np.einsum("...j,...j->...", oc, d) if oc.ndim == 2 else d @ oc
    c = np.einsum("...j,...j->...", oc, oc) if oc.ndim == 2 else oc @ oc
    h = b * b - (c - radius * radius)
    root = np.sqrt(np.where(h >= 0, h, 0.0))
    near, far = -b - root, -b + root
    r = np.where(near > _EPS, near, np.where(far > _EPS, far, np.inf))
    return np.where(h >= 0, r, np.inf)


@dataclass(frozen=True)
class Ellipsoid:
    """An ellipsoid with semi-axes ``radii`` along the columns of ``axes`` (a rotation, local to world)."""

    center: np.ndarray
    radii: np.ndarray
    axes: np.ndarray = field(default_factory=lambda: np.eye(3))

    def __post_init__(self):
        object.__setattr__(self, "center", checks.vector(self.center, "center"))
        object.__setattr__(self, "radii", checks.vector(self.radii, "radii", positive=True))  # semi-axes (m)
        object.__setattr__(self, "axes", checks.rotation(self.axes, "axes"))

    def intersect(self, origin, d):
        o = ((origin - self.center) @ self.axes) / self.radii  # unit-sphere frame
        dl = (d @ self.axes) / self.radii
        scale = np.linalg.norm(dl, axis=1)
        r = _sphere_hits(o, dl / scale[:, None], 1.0) / scale  # same point, world ray length
        q = o + np.where(np.isfinite(r), r, 0.0)[:, None] * dl
        n = _unit((q / self.radii) @ self.axes.T)
        return r, _facing(n, d)


@dataclass(frozen=True)
class Capsule:
    """All points within ``radius`` of the segment from ``a`` to ``b`` (a cylinder with round caps)."""

    a: np.ndarray
    b: np.ndarray
    radius: float

    def __post_init__(self):
        object.__setattr__(self, "a", checks.vector(self.a, "a"))
        object.__setattr__(self, "b", checks.vector(self.b, "b"))
        if not checks.real(self.radius, "radius") > 0 or np.allclose(self.a, self.b):
            raise ValueError("radius, a, b: need radius > 0 and a != b")

    def intersect(self, origin, d):
        axis = _unit(self.b - self.a)
        length = float(np.linalg.norm(self.b - self.a))
        oa = origin - self.a
        dp = d - np.outer(d @ axis, axis)  # components perpendicular to the axis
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


@dataclass(frozen=True)
class Hits:
    """Where N rays first hit a scene: ``index`` (N,) of the shape hit (-1 for none), ``distance`` (N,) along
    the ray (m; inf for none) and the unit ``normal`` (N, 3) there, facing the ray (zeros for none)."""

    index: np.ndarray
    distance: np.ndarray
    normal: np.ndarray


def cast(shapes, origin: np.ndarray, d: np.ndarray) -> Hits:
    """Nearest hit of unit rays ``d`` (N, 3) from ``origin`` (3,) among ``shapes``, as :class:`Hits`.

    Each shape's ``intersect`` gives its distance along every ray; the smallest wins, so nearer shapes
    hide farther ones (occlusion).  The rays are taken as given (:meth:`Camera.pixel_rays` makes them)."""
    origin, d = checks.vector(origin, "origin"), np.asarray(d, dtype=float)
    best = np.full(len(d), np.inf)
    index = np.full(len(d), -1)
    normal = np.zeros_like(d)
    for k, shape in enumerate(shapes):
        r, n = shape.intersect(origin, d)
        closer = r < best
        best[closer], index[closer], normal[closer] = r[closer], k, n[closer]
    return Hits(index, best, normal)


# ---------------------------------------------------------------- camera and sensor

@dataclass(frozen=True)
class Camera:
    """A pinhole depth camera: ``width`` x ``height`` pixels, field of view ``fov_deg`` (horizontal,
    vertical), at ``position`` (world, m) with camera-to-world rotation ``rotation``."""

    width: int = 640
    height: int = 480
    fov_deg: tuple[float, float] = (57.0, 43.0)
    position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    rotation: np.ndarray = field(default_factory=lambda: np.eye(3))

    def __post_init__(self):
        for name in ("width", "height"):
            object.__setattr__(self, name, checks.integer(getattr(self, name), name, minimum=1))
        fov = checks.vector(self.fov_deg, "fov_deg", size=2)  # (horizontal, vertical), degrees
        for angle in fov:
            checks.in_range(angle, "fov_deg", 0, 180, low_open=True, high_open=True)
        object.__setattr__(self, "fov_deg", tuple(fov.tolist()))
        object.__setattr__(self, "position", checks.vector(self.position, "position"))
        object.__setattr__(self, "rotation", checks.rotation(self.rotation, "rotation"))

    @property
    def focal(self) -> tuple[float, float]:
        """Focal lengths (fx, fy) in pixels: f = (size/2) / tan(fov/2)."""
        return (self.width / 2 / np.tan(np.radians(self.fov_deg[0]) / 2),
                self.height / 2 / np.tan(np.radians(self.fov_deg[1]) / 2))

    def pixel_rays(self, stride: float = 1) -> np.ndarray:
        """Unit ray directions (camera frame) on a grid of pixel positions ``stride`` pixels apart,
        starting half a stride from the corner, row by row; stride 1 gives every pixel centre."""
        s = checks.real(stride, "stride", positive=True)
        fx, fy = self.focal
        v, u = np.meshgrid(np.arange(s / 2, self.height, s), np.arange(s / 2, self.width, s), indexing="ij")
        d = np.stack([(u.ravel() - self.width / 2) / fx, (v.ravel() - self.height / 2) / fy,
                      np.ones(u.size)], axis=1)
        return _unit(d)

    def project(self, points: np.ndarray) -> np.ndarray:
        """Pixel coordinates (u, v) of camera-frame points (N, 3): u = fx x/z + W/2, v = fy y/z + H/2."""
        p = _rows(points, "points")
        if not np.all(p[:, 2] > 0):
            raise ValueError("points: need z > 0 (in front of the camera) to project")
        (fx, fy) = self.focal
        return np.stack([fx * p[:, 0] / p[:, 2] + self.width / 2, fy * p[:, 1] / p[:, 2] + self.height / 2], 1)

    def to_world(self, d_cam: np.ndarray) -> np.ndarray:
        """Directions (N, 3) from the camera frame to the world frame: R d (rotation only)."""
        return _rows(d_cam, "d_cam") @ self.rotation.T

    def to_camera(self, p_world: np.ndarray) -> np.ndarray:
        """Points (N, 3) from the world frame to the camera frame: R^T (p - position)."""
        return (_rows(p_world, "p_world") - self.position) @ self.rotation


@dataclass(frozen=True)
class Sensor:
    """The depth sensor's error model (distances in metres, angles in degrees)."""

    min_depth: float = 0.5
    max_depth: float = 5.5
    max_incidence_deg: float = 80.0
    dropout: float = 0.0  # probability that a valid return is lost anyway
    step_coefficient: float = 2.85e-3  # depth step = step_coefficient * z^2 (1/8-pixel disparity steps)
    noise: bool = True
    quantise: bool = True

    def __post_init__(self):
        checks.real(self.min_depth, "min_depth", positive=True)
        checks.interval(self.min_depth, self.max_depth, ("min_depth", "max_depth"))
        checks.in_range(self.max_incidence_deg, "max_incidence_deg", 0, 90, low_open=True, high_open=True)
        checks.in_range(self.dropout, "dropout", 0, 1, high_open=True)  # a probability
        checks.real(self.step_coefficient, "step_coefficient", positive=True)

    @staticmethod
    def axial_sigma(z, incidence=0.0) -> np.ndarray:
        """Nguyen et al.: sigma_z = 0.0012 + 0.0019 (z-0.4)^2 + 0.0001/sqrt(z) th^2/(pi/2-th)^2 (m), for
        depths z > 0 (m) and incidence angles 0 <= th < pi/2 (rad; edge-on, th = pi/2, sigma is infinite).
        The bare formula, on the simulator's hot path: :func:`helpers.pointcloud.kinect_sigma` is the checked
        entry point."""
        z, th = np.asarray(z, dtype=float), np.asarray(incidence, dtype=float)
        return 0.0012 + 0.0019 * (z - 0.4) ** 2 + 0.0001 / np.sqrt(z) * th ** 2 / (np.pi / 2 - th) ** 2

    def depth_step(self, z) -> np.ndarray:
        """Spacing of the representable depths near z: step_coefficient * z^2 (m)."""
        return self.step_coefficient * np.asarray(z, dtype=float) ** 2

    def quantised(self, z) -> np.ndarray:
        """Nearest representable depth: 1/z rounded to a multiple of step_coefficient (disparity steps)."""
        c = self.step_coefficient
        return 1.0 / (np.round(1.0 / (np.asarray(z, dtype=float) * c)) * c)

    def measure(self, z, incidence, rng: np.random.Generator) -> np.ndarray:
        """Measured depths for true depths ``z`` seen at ``incidence`` (rad); NaN where there is no return.

        Nguyen's sigma is the total spread of real measurements, quantisation included, so the Gaussian
        part added before rounding has variance sigma^2 - step^2/12 (the rounding adds step^2/12 back)."""
        z, th = np.asarray(z, dtype=float), np.asarray(incidence, dtype=float)  # z > 0 (inf = no hit), th >= 0
        lost = rng.random(z.shape) < self.dropout
        gauss = rng.standard_normal(z.shape)
        valid = ((z >= self.min_depth) & (z <= self.max_depth) & ~lost
                 & (th <= np.radians(self.max_incidence_deg)))
        zc, thc = np.where(valid, z, 1.0), np.where(valid, th, 0.0)
        out = zc
        if self.noise:
            var = self.axial_sigma(zc, thc) ** 2
            if self.quantise:
                var = np.maximum(var - self.depth_step(zc) ** 2 / 12, 0.0)
            out = zc + np.sqrt(var) * gauss
        if self.quantise:
            out = self.quantised(out)
        return np.where(valid, out, np.nan)
