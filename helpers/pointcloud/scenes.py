"""The four bundled scans: scenes built from the shapes of :mod:`.camera`, seen by its simulated Kinect.

``simulate(name, seed)`` gives a :class:`Scan`: the points in the camera frame (m) and their :class:`Truth`,
the surface each point was measured on.  Clutter is labelled too: each visible box face is a surface of its
own, the cat one non-planar surface.  A rough surface carries bumps along its normal, a sum of random plane
waves 5-50 cm long of the given RMS height.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import pairwise

import numpy as np

from helpers import checks
from helpers.pointcloud.camera import Camera, Capsule, Ellipsoid, Rectangle, Sensor, Triangle, cast, rotation

SCENE_NAMES = ("clear_table", "cluttered_table", "clean_hallway", "cluttered_hallway")
SEEDS = {"clear_table": 3537, "cluttered_table": 3888, "clean_hallway": 16524, "cluttered_hallway": 14594}
_WAVES = 24  # plane waves per rough surface


@dataclass(frozen=True)
class Part:
    """One shape of a scene, the name of the surface it belongs to, and that surface's RMS roughness (m, >= 0)."""

    shape: Rectangle | Triangle | Ellipsoid | Capsule
    surface: str
    roughness: float = 0.0

    def __post_init__(self):
        checks.real(self.roughness, "roughness", nonnegative=True)


@dataclass(frozen=True)
class Scene:
    """Parts (world frame), a camera and a sensor.  The rays go through pixel positions ``stride`` (>= 1)
    pixels apart; a ``density`` (points/m^2) instead samples the rectangles uniformly by area."""

    name: str
    parts: tuple[Part, ...]
    camera: Camera
    sensor: Sensor
    stride: float = 1
    density: float | None = None

    def __post_init__(self):
        for part in self.parts or (None,):  # an empty tuple is refused as well
            checks.instance(part, Part, "parts", "a non-empty tuple of Part")
        checks.in_range(self.stride, "stride", 1, np.inf)
        if self.density is not None:
            checks.real(self.density, "density", positive=True)


@dataclass(frozen=True)
class Surface:
    """A true surface; if ``planar``, its plane normal . p + offset = 0 in the camera frame (m), the unit
    normal toward the camera (so offset > 0), else ``normal = offset = None``."""

    name: str
    normal: np.ndarray | None
    offset: float | None
    planar: bool
    roughness: float


@dataclass(frozen=True)
class Truth:
    """Per-point ``labels``, each the index in ``surfaces`` of the surface it was measured on (-1: unknown)."""

    labels: np.ndarray
    surfaces: tuple[Surface, ...]

    def counts(self) -> np.ndarray:
        """The number of points on each surface, in the order of ``surfaces``."""
        return np.bincount(self.labels[self.labels >= 0], minlength=len(self.surfaces))

    def index(self, name: str) -> int:
        """The index of the surface called ``name`` (ValueError naming the choices for another name)."""
        names = [s.name for s in self.surfaces]
        return names.index(checks.one_of(name, names, "name"))

    def surface(self, name: str) -> Surface:
        return self.surfaces[self.index(name)]

    def mask(self, name: str) -> np.ndarray:
        """Which points are labelled with the surface called ``name``."""
        return self.labels == self.index(name)


@dataclass(frozen=True)
class Scan:
    """A simulated scan: ``points`` (N, 3) in the camera frame (m), their ``truth``, the scene's name, the seed."""

    points: np.ndarray
    truth: Truth
    scene: str
    seed: int


def box_faces(name: str, center, size, faces, yaw_deg: float = 0.0) -> list[Part]:
    """The faces of an upright box (``size``: width x, height y, depth z in m; turned by ``yaw_deg``), each a
    surface of its own.  ``faces`` maps the faces to build, "left"/"right" (-x/+x), "top"/"bottom" (-y/+y)
    and "near"/"far" (-z/+z), to the names that follow ``name`` ({"left": "front"}: "<name> front")."""
    c = checks.vector(center, "center")
    hx, hy, hz = checks.vector(size, "size", positive=True) / 2
    R = rotation(yaw_deg)
    ex, ey, ez = R[:, 0], R[:, 1], R[:, 2]
    table = {"left": (-hx * ex, hz * ez, hy * ey), "right": (hx * ex, hz * ez, hy * ey),
             "top": (-hy * ey, hx * ex, hz * ez), "bottom": (hy * ey, hx * ex, hz * ez),
             "near": (-hz * ez, hx * ex, hy * ey), "far": (hz * ez, hx * ex, hy * ey)}
    parts = []
    for face, label in dict(faces).items():
        shift, u, v = table[checks.one_of(face, tuple(table), "faces")]
        parts.append(Part(Rectangle(c + shift, u, v), f"{name} {label}"))
    return parts


def cat(paw_center, heading_deg: float = 0.0, size: float = 1.0) -> list[Part]:
    """A cat standing with its paws around ``paw_center``, facing ``heading_deg`` about the vertical (0: +x,
    90: +z), of ellipsoids (body, head, muzzle), triangles (ears) and capsules (legs, an S-shaped tail).
    At ``size`` 1 its body is 0.42 m long and its ear tips 0.37 m above its paws."""
    s = checks.real(size, "size", positive=True)
    R = rotation(-heading_deg)  # the cat's frame: x forward along the spine, z to its left, up = -y
    base = checks.vector(paw_center, "paw_center")

    def at(x, h, z):  # offsets in the cat's frame (m; h is the height above the paws), times the size
        return base + s * (R @ np.array([x, -h, z]))

    parts = [Ellipsoid(at(0, 0.19, 0), s * np.array([0.21, 0.085, 0.09]), R),  # body
             Ellipsoid(at(0.21, 0.27, 0), s * np.array([0.065, 0.06, 0.06]), R),  # head
             Ellipsoid(at(0.265, 0.25, 0), s * np.array([0.03, 0.025, 0.03]), R)]  # muzzle
    for side in (-1, 1):  # ears
        parts.append(Triangle(at(0.20, 0.31, 0.025 * side), at(0.23, 0.31, 0.05 * side),
                              at(0.22, 0.37, 0.045 * side)))
    for x in (0.13, -0.13):  # legs
        for side in (-1, 1):
            parts.append(Capsule(at(x, 0.015, 0.045 * side), at(x, 0.16, 0.045 * side), 0.02 * s))
    tail = [at(-0.20, 0.20, 0), at(-0.30, 0.18, 0.03), at(-0.36, 0.26, 0.05), at(-0.35, 0.34, 0.04)]
    parts += [Capsule(a, b, 0.017 * s) for a, b in pairwise(tail)]
    return [Part(p, "cat") for p in parts]


def _wall_x(name, x, y0, y1, z0, z1, roughness=0.0):
    return Part(Rectangle([x, (y0 + y1) / 2, (z0 + z1) / 2], [0, (y1 - y0) / 2, 0], [0, 0, (z1 - z0) / 2]),
                name, roughness)


def _wall_y(name, y, x0, x1, z0, z1, roughness=0.0):
    return Part(Rectangle([(x0 + x1) / 2, y, (z0 + z1) / 2], [(x1 - x0) / 2, 0, 0], [0, 0, (z1 - z0) / 2]),
                name, roughness)


def _table_scene(name: str, with_cat: bool) -> Scene:
    # The table top (the rest of the room cropped away, as in the course's scans) 0.74 m above the floor, seen
    # by a camera 1.6 m up, pitched down and slightly rolled.
    top = -0.74
    parts = [_wall_y("table", top, -0.42, 0.42, 1.3, 2.1, roughness=0.0022)]
    if with_cat:
        parts += cat([0.15, top, 1.95], heading_deg=200.0, size=0.8)
    cam = Camera(position=[0.0, -1.6, 0.0], rotation=rotation(yaw_deg=2.0, pitch_deg=26.0, roll_deg=3.0))
    return Scene(name, tuple(parts), cam, Sensor(), stride=3)


def _clean_hallway() -> Scene:
    # A square tube 2 m across from 2.6 m to 5.4 m ahead, sampled uniformly by area (the course's file looks
    # synthetic), seen slightly obliquely from before its open end.
    h, z0, z1 = 1.0, 2.6, 5.4
    parts = (_wall_y("floor", h, -h, h, z0, z1), _wall_y("ceiling", -h, -h, h, z0, z1),
             _wall_x("left wall", -h, -h, h, z0, z1), _wall_x("right wall", h, -h, h, z0, z1))
    cam = Camera(position=[0.03, -0.02, 0.0], rotation=rotation(yaw_deg=1.5, pitch_deg=1.0))
    return Scene("clean_hallway", parts, cam, Sensor(), density=740.0)


def _cluttered_hallway() -> Scene:
    # The floor at y = 0, the ceiling at y = -2.1, the left wall (rough plaster) at x = -1.6 with a door
    # recessed 0.15 m into it, the right wall at x = 1.8; a cabinet and a box against the right wall, a stack
    # of boxes against the left.
    left_x, right_x, ceiling_y = -1.6, 1.8, -2.1
    z0, z1 = -0.5, 14.0
    door = (4.3, 5.2, -1.95)  # the door's z from and to, the height of its top
    plaster = 0.012

    def jamb(z):  # a side of the door's recess, from the wall to the door, at depth z
        return Part(Rectangle([left_x - 0.075, door[2] / 2, z], [0.075, 0, 0], [0, -door[2] / 2, 0]), "door recess")

    parts = [_wall_y("floor", 0.0, left_x, right_x, z0, z1, 0.001),
             _wall_y("ceiling", ceiling_y, left_x, right_x, z0, z1, 0.0015),
             _wall_x("left wall", left_x, ceiling_y, 0.0, z0, door[0], plaster),
             _wall_x("left wall", left_x, ceiling_y, 0.0, door[1], z1, plaster),
             _wall_x("left wall", left_x, ceiling_y, door[2], door[0], door[1], plaster),
             _wall_x("door", left_x - 0.15, door[2], 0.0, door[0], door[1], 0.0005), jamb(door[0]), jamb(door[1]),
             _wall_y("door recess", door[2], left_x - 0.15, left_x, door[0], door[1]),
             _wall_x("right wall", right_x, ceiling_y, 0.0, z0, z1, 0.002)]
    parts += box_faces("cabinet", [right_x - 0.225, -0.9, 2.9], [0.45, 1.8, 1.0], {"left": "front", "near": "side"})
    right_box = {"left": "front", "near": "side", "top": "top"}
    left_box = {"right": "front", "near": "side", "top": "top"}
    parts += box_faces("box 1", [right_x - 0.3, -0.25, 4.6], [0.6, 0.5, 0.6], right_box)
    parts += box_faces("box 2", [left_x + 0.3, -0.25, 3.6], [0.6, 0.5, 0.6], left_box)
    parts += box_faces("box 3", [left_x + 0.25, -0.7, 3.62], [0.4, 0.4, 0.4], left_box, yaw_deg=8.0)
    cam = Camera(position=[0.1, -1.05, 0.0], rotation=rotation(yaw_deg=0.0, pitch_deg=1.2, roll_deg=-1.5))
    return Scene("cluttered_hallway", tuple(parts), cam, Sensor(max_depth=5.4, dropout=0.01), stride=3.9)


def flat_wall(distance: float, sensor: Sensor | None = None, stride: float = 2) -> Scene:
    """A large smooth wall facing the camera at ``distance`` (m, > 0): every pixel's true depth."""
    checks.real(distance, "distance", positive=True)
    wall = Part(Rectangle([0, 0, distance], [50, 0, 0], [0, 50, 0]), "wall")
    return Scene(f"wall at {distance:g} m", (wall,), Camera(), Sensor() if sensor is None else sensor, stride=stride)


def scene(name: str) -> Scene:
    """The scene called ``name``, one of :data:`SCENE_NAMES`."""
    builders = {"clear_table": lambda: _table_scene("clear_table", False),
                "cluttered_table": lambda: _table_scene("cluttered_table", True),
                "clean_hallway": _clean_hallway, "cluttered_hallway": _cluttered_hallway}
    return builders[checks.one_of(name, SCENE_NAMES, "name")]()


def surfaces_of(sc: Scene) -> tuple[Surface, ...]:
    """The scene's surfaces in order of first appearance.  One is planar when its parts are flat and coplanar;
    its plane n . p + c = 0 is then turned into the camera frame, the normal toward the camera."""
    out = []
    for name in dict.fromkeys(p.surface for p in sc.parts):
        parts = [p for p in sc.parts if p.surface == name]
        normal = offset = None
        if all(isinstance(p.shape, (Rectangle, Triangle)) for p in parts):
            planes = [(p.shape.normal, -float(p.shape.normal @ p.shape.center)) for p in parts]
            n0, c0 = planes[0]
            if all(abs(n @ n0) > 1 - 1e-12 and abs(np.sign(n @ n0) * c - c0) < 1e-9 for n, c in planes[1:]):
                off = float(n0 @ sc.camera.position + c0)
                sign = 1.0 if off > 0 else -1.0
                normal, offset = sign * (sc.camera.rotation.T @ n0), sign * off
        out.append(Surface(name, normal, offset, normal is not None, float(parts[0].roughness)))
    return tuple(out)


def _bumps(points: np.ndarray, part: Part, rng: np.random.Generator) -> np.ndarray:
    """The height (m) of the part's bumps at ``points``: roughness sqrt(2/K) sum_k sin(k_k . p + phi_k), K waves
    of random directions (in the plane of a rectangle), wavelengths and phases."""
    if isinstance(part.shape, Rectangle):
        alpha = rng.uniform(0, 2 * np.pi, _WAVES)
        u, v = (part.shape.half_u / np.linalg.norm(part.shape.half_u),
                part.shape.half_v / np.linalg.norm(part.shape.half_v))
        dirs = np.cos(alpha)[:, None] * u + np.sin(alpha)[:, None] * v
    else:
        dirs = rng.standard_normal((_WAVES, 3))
        dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    k = dirs * (2 * np.pi / np.exp(rng.uniform(np.log(0.05), np.log(0.5), _WAVES)))[:, None]
    phase = rng.uniform(0, 2 * np.pi, _WAVES)
    return part.roughness * np.sqrt(2 / _WAVES) * np.sin(points @ k.T + phase).sum(axis=1)


def simulate(scene_name: str | Scene, seed: int | None = None) -> Scan:
    """Scan the scene ``scene_name`` (one of SCENE_NAMES, or a Scene) with the random ``seed`` (default: the
    bundled file's).  The nearest hit of each ray wins; its depth is moved by the surface's bumps, then
    measured by the sensor (noise, depth steps, missing returns)."""
    sc = scene_name if isinstance(scene_name, Scene) else scene(scene_name)
    seed = checks.seed(SEEDS.get(sc.name, 0) if seed is None else seed)
    rng = np.random.default_rng(seed)
    cam, shapes = sc.camera, [p.shape for p in sc.parts]
    surfaces = surfaces_of(sc)
    names = [s.name for s in surfaces]
    label_of_part = np.array([names.index(p.surface) for p in sc.parts])
    if sc.density is None:
        d_cam = cam.pixel_rays(sc.stride)
        idx, r, n = cast(shapes, cam.position, d_cam @ cam.rotation.T)
    else:
        d_cam, idx, r, n = _area_samples(sc, shapes, rng)
    d_w = d_cam @ cam.rotation.T
    hit = idx >= 0
    cos = np.clip(-np.einsum("ij,ij->i", d_w, n), 0.0, 1.0)
    r = np.where(hit, r, np.inf)
    for k, part in enumerate(sc.parts):  # a rough surface lies its bump's height along the normal, toward the camera
        on = np.flatnonzero(idx == k)
        if part.roughness > 0 and on.size:
            p_w = cam.position + r[on, None] * d_w[on]
            bump_rng = np.random.default_rng([seed, names.index(part.surface)])
            r[on] -= _bumps(p_w, part, bump_rng) / np.maximum(cos[on], 1e-3)
    z = sc.sensor.measure(np.where(hit, r * d_cam[:, 2], np.inf), np.arccos(cos), rng)
    keep = np.isfinite(z)
    points = d_cam[keep] * (z[keep] / d_cam[keep, 2])[:, None]
    return Scan(points, Truth(label_of_part[idx[keep]], surfaces), sc.name, int(seed))


def _area_samples(sc: Scene, shapes, rng):
    """Points uniform by area on the rectangles, kept where the camera sees them, in raster order: their rays
    (camera frame), part indices, distances and normals."""
    cam, found = sc.camera, []
    for k, part in enumerate(sc.parts):
        if not isinstance(part.shape, Rectangle):
            continue
        u, v = part.shape.half_u, part.shape.half_v
        count = round(sc.density * 4.0 * float(np.linalg.norm(u) * np.linalg.norm(v)))  # density x area
        ab = rng.uniform(-1.0, 1.0, size=(count, 2))
        d_w = part.shape.center + ab[:, :1] * u + ab[:, 1:] * v - cam.position
        ray_length = np.linalg.norm(d_w, axis=1)
        d_w = d_w / ray_length[:, None]
        d_cam = d_w @ cam.rotation
        uv = cam.project(np.where(d_cam[:, 2:] > 0, d_cam, 1.0))
        inside = ((d_cam[:, 2] > 0) & (uv[:, 0] >= 0) & (uv[:, 0] < cam.width)
                  & (uv[:, 1] >= 0) & (uv[:, 1] < cam.height))
        index, distance, normal = cast(shapes, cam.position, d_w[inside])
        seen = (index == k) & (np.abs(distance - ray_length[inside]) < 1e-6)
        found.append((d_cam[inside][seen], index[seen], distance[seen], normal[seen]))
    d_cam, idx, r, n = (np.concatenate(a) for a in zip(*found))
    uv = cam.project(d_cam)
    order = np.lexsort((uv[:, 0], np.floor(uv[:, 1])))
    return d_cam[order], idx[order], r[order], n[order]
