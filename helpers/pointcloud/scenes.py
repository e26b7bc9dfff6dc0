"""The four bundled scans: scenes built from primitives, seen by the simulated Kinect (:mod:`.camera`).

``simulate(name, seed)`` returns a :class:`Scan` (points in the camera frame, metres, and the ground
:class:`Truth`).  Writing and reading the bundled files (``NAME.txt`` in the course's format and
``NAME.truth.json``) is :mod:`helpers.pointcloud.files`; ``python -m helpers.pointcloud --out DIR``
simulates the four scenes and writes them, byte-identical to the files in ``data/``.

Ground truth: ``labels[i]`` is the index in ``surfaces`` of the surface point ``i`` was measured on.
Every point lies on some surface, so no label is -1 in these scans (-1 is reserved for "unknown").
Clutter is labelled too: each visible box face is a planar surface of its own ("cabinet front", ...),
the cat is one non-planar surface.  A planar surface has its plane ``normal . p + offset = 0`` in the
camera frame with the unit normal pointing toward the camera (so ``offset`` > 0, the camera's distance
to the plane); a non-planar one has ``normal = offset = None``.  ``roughness`` is the RMS height (m) of
the simulated bumps (a sum of random plane waves, wavelengths 5-50 cm), 0 for a smooth surface.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from helpers import checks
from helpers.pointcloud.camera import Camera, Capsule, Ellipsoid, Rectangle, Sensor, Triangle, cast, rotation

SCENE_NAMES = ("clear_table", "cluttered_table", "clean_hallway", "cluttered_hallway")
SEEDS = {"clear_table": 3537, "cluttered_table": 3888, "clean_hallway": 16524, "cluttered_hallway": 14594}
_WAVES = 24  # plane waves per rough surface


@dataclass(frozen=True)
class Part:
    """One shape of a scene, the surface it belongs to, and that surface's roughness (RMS, m)."""

    shape: Rectangle | Triangle | Ellipsoid | Capsule
    surface: str
    roughness: float = 0.0

    def __post_init__(self):
        checks.real(self.roughness, "roughness", nonnegative=True)


@dataclass(frozen=True)
class Scene:
    """Parts in the world frame, a camera and a sensor.  Rays go through a grid of pixel positions
    ``stride`` pixels apart (1 = every pixel; a fractional stride gives an in-between point count);
    ``density`` (points/m^2), if given, instead samples the planar parts uniformly by area."""

    name: str
    parts: tuple[Part, ...]
    camera: Camera
    sensor: Sensor
    stride: float = 1
    density: float | None = None

    def __post_init__(self):
        for part in self.parts or (None,):  # an empty tuple is refused as well
            checks.instance(part, Part, "parts", "a non-empty tuple of Part")
        checks.in_range(self.stride, "stride", 1, np.inf)  # pixels
        if self.density is not None:
            checks.real(self.density, "density", positive=True)


@dataclass(frozen=True)
class Surface:
    """A ground-truth surface: plane normal . p + offset = 0 (camera frame, normal toward the camera)."""

    name: str
    normal: np.ndarray | None
    offset: float | None
    planar: bool
    roughness: float


@dataclass(frozen=True)
class Truth:
    """Per-point surface labels (index into ``surfaces``; -1 = unknown) and the surfaces."""

    labels: np.ndarray
    surfaces: tuple[Surface, ...]

    def counts(self) -> np.ndarray:
        """Number of points on each surface, in the order of ``surfaces``."""
        return np.bincount(self.labels[self.labels >= 0], minlength=len(self.surfaces))

    def index(self, name: str) -> int:
        """Index of the surface called ``name``."""
        names = [s.name for s in self.surfaces]
        return names.index(checks.one_of(name, names, "name"))

    def surface(self, name: str) -> Surface:
        """The surface called ``name`` (its plane, planarity and roughness)."""
        return self.surfaces[self.index(name)]

    def mask(self, name: str) -> np.ndarray:
        """Boolean mask of the points labelled with the surface called ``name``."""
        return self.labels == self.index(name)


@dataclass(frozen=True)
class Scan:
    """A simulated scan: ``points`` (N, 3) in the camera frame (m), its ``truth``, scene and seed."""

    points: np.ndarray
    truth: Truth
    scene: str
    seed: int


# ---------------------------------------------------------------- building blocks

def box_faces(name: str, center, size, faces, yaw_deg: float = 0.0) -> list[Part]:
    """Faces of an upright box (``size`` = width x, height y, depth z, in m; turned by ``yaw_deg``)
    as rectangles, each a planar surface of its own.  ``faces`` maps the box's faces - "left"/"right"
    (-x/+x), "top"/"bottom" (-y/+y, y is down), "near"/"far" (-z/+z) - to the surface names to use
    after ``name`` (e.g. {"left": "front"} names the -x face "<name> front").  Faces left out are not
    built: a face against a wall or the floor is never seen."""
    c = checks.vector(center, "center")
    size = checks.vector(size, "size", positive=True)  # edge lengths (m)
    hx, hy, hz = size / 2
    R = rotation(yaw_deg)
    ex, ey, ez = R[:, 0], R[:, 1], R[:, 2]
    table = {"left": (-hx * ex, hz * ez, hy * ey), "right": (hx * ex, hz * ez, hy * ey),
             "top": (-hy * ey, hx * ex, hz * ez), "bottom": (hy * ey, hx * ex, hz * ez),
             "near": (-hz * ez, hx * ex, hy * ey), "far": (hz * ez, hx * ex, hy * ey)}
    parts = []
    for face, label in dict(faces).items():
        checks.one_of(face, tuple(table), "faces")
        shift, u, v = table[face]
        parts.append(Part(Rectangle(c + shift, u, v), f"{name} {label}"))
    return parts


def cat(paw_center, heading_deg: float = 0.0, size: float = 1.0) -> list[Part]:
    """A cat standing on a level support at ``paw_center`` (the point between its four paws), facing
    ``heading_deg`` about the vertical (0 = toward +x, 90 = toward +z, i.e. away from a forward-looking
    camera): ellipsoid body, head and muzzle, triangle ears, capsule legs and an S-shaped capsule tail.
    ``size`` 1 is a cat with a 0.42 m long body whose ear tips are 0.37 m above its paws."""
    checks.real(size, "size", positive=True)
    R = rotation(-heading_deg)  # cat frame: x forward along the spine, z to its left, up = -y
    base = checks.vector(paw_center, "paw_center")

    def at(x, h, z):  # cat-frame offsets in metres (h = height above the paws), scaled by size
        return base + size * (R @ np.array([x, -h, z]))

    s = size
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
    parts += [Capsule(a, b, 0.017 * s) for a, b in zip(tail[:-1], tail[1:])]
    return [Part(p, "cat") for p in parts]


def _wall_x(name, x, y0, y1, z0, z1, roughness=0.0):
    return Part(Rectangle([x, (y0 + y1) / 2, (z0 + z1) / 2], [0, (y1 - y0) / 2, 0], [0, 0, (z1 - z0) / 2]),
                name, roughness)


def _wall_y(name, y, x0, x1, z0, z1, roughness=0.0):
    return Part(Rectangle([(x0 + x1) / 2, y, (z0 + z1) / 2], [(x1 - x0) / 2, 0, 0], [0, 0, (z1 - z0) / 2]),
                name, roughness)


# ---------------------------------------------------------------- the four scenes

def _table_scene(name: str, with_cat: bool) -> Scene:
    # World: y down, table top 0.74 m above the floor; camera 1.6 m up, pitched down and slightly rolled.
    # Only the table top (and the cat) are modelled: the rest of the room is cropped away, as in the course.
    top = -0.74
    parts = [_wall_y("table", top, -0.42, 0.42, 1.3, 2.1, roughness=0.0022)]
    if with_cat:
        parts += cat([0.15, top, 1.95], heading_deg=200.0, size=0.8)
    cam = Camera(position=[0.0, -1.6, 0.0], rotation=rotation(yaw_deg=2.0, pitch_deg=26.0, roll_deg=3.0))
    return Scene(name, tuple(parts), cam, Sensor(), stride=3)


def _clean_hallway() -> Scene:
    # A square tube 2 m across from 2.6 m to 5.4 m ahead, sampled uniformly by area (the course's file
    # looks synthetic), seen slightly obliquely by the camera standing back from its open end.
    h, z0, z1 = 1.0, 2.6, 5.4
    parts = (_wall_y("floor", h, -h, h, z0, z1), _wall_y("ceiling", -h, -h, h, z0, z1),
             _wall_x("left wall", -h, -h, h, z0, z1), _wall_x("right wall", h, -h, h, z0, z1))
    cam = Camera(position=[0.03, -0.02, 0.0], rotation=rotation(yaw_deg=1.5, pitch_deg=1.0))
    return Scene("clean_hallway", parts, cam, Sensor(), density=740.0)


def _cluttered_hallway() -> Scene:
    # World (y down): floor y = 0, ceiling y = -2.1, left wall x = -1.6 (rough plaster), right wall x = +1.8.
    left_x, right_x, ceiling_y = -1.6, 1.8, -2.1
    z0, z1 = -0.5, 14.0
    door = (4.3, 5.2, -1.95)  # z from, z to, top height of a door recessed 0.15 m into the left wall
    plaster = 0.012  # RMS roughness of the left wall (m)

    def jamb(z):  # a side of the door's recess, from the wall plane to the door, at depth z
        return Part(Rectangle([left_x - 0.075, door[2] / 2, z], [0.075, 0, 0], [0, -door[2] / 2, 0]), "door recess")

    parts = [_wall_y("floor", 0.0, left_x, right_x, z0, z1, 0.001),
             _wall_y("ceiling", ceiling_y, left_x, right_x, z0, z1, 0.0015),
             _wall_x("left wall", left_x, ceiling_y, 0.0, z0, door[0], plaster),
             _wall_x("left wall", left_x, ceiling_y, 0.0, door[1], z1, plaster),
             _wall_x("left wall", left_x, ceiling_y, door[2], door[0], door[1], plaster),
             _wall_x("door", left_x - 0.15, door[2], 0.0, door[0], door[1], 0.0005), jamb(door[0]), jamb(door[1]),
             _wall_y("door recess", door[2], left_x - 0.15, left_x, door[0], door[1]),
             _wall_x("right wall", right_x, ceiling_y, 0.0, z0, z1, 0.002)]
    # Clutter: a tall cabinet and a box against the right wall, a stack of boxes against the left.
    parts += box_faces("cabinet", [right_x - 0.225, -0.9, 2.9], [0.45, 1.8, 1.0], {"left": "front", "near": "side"})
    right_box = {"left": "front", "near": "side", "top": "top"}
    left_box = {"right": "front", "near": "side", "top": "top"}
    parts += box_faces("box 1", [right_x - 0.3, -0.25, 4.6], [0.6, 0.5, 0.6], right_box)
    parts += box_faces("box 2", [left_x + 0.3, -0.25, 3.6], [0.6, 0.5, 0.6], left_box)
    parts += box_faces("box 3", [left_x + 0.25, -0.7, 3.62], [0.4, 0.4, 0.4], left_box, yaw_deg=8.0)
    cam = Camera(position=[0.1, -1.05, 0.0], rotation=rotation(yaw_deg=0.0, pitch_deg=1.2, roll_deg=-1.5))
    return Scene("cluttered_hallway", tuple(parts), cam, Sensor(max_depth=5.4, dropout=0.01), stride=3.9)


def flat_wall(distance: float, sensor: Sensor | None = None, stride: float = 2) -> Scene:
    """A large smooth wall facing the camera at ``distance`` m (every pixel's true depth is ``distance``)."""
    checks.real(distance, "distance", positive=True)
    wall = Part(Rectangle([0, 0, distance], [50, 0, 0], [0, 50, 0]), "wall")
    return Scene(f"wall at {distance:g} m", (wall,), Camera(), Sensor() if sensor is None else sensor, stride=stride)


def scene(name: str) -> Scene:
    """The scene called ``name`` (one of :data:`SCENE_NAMES`)."""
    builders = {"clear_table": lambda: _table_scene("clear_table", False),
                "cluttered_table": lambda: _table_scene("cluttered_table", True),
                "clean_hallway": _clean_hallway, "cluttered_hallway": _cluttered_hallway}
    return builders[checks.one_of(name, SCENE_NAMES, "name")]()


# ---------------------------------------------------------------- ground truth

def _plane(shape) -> tuple[np.ndarray, float] | None:
    """World plane (n, c) with n . p + c = 0 of a flat shape, None for a curved one."""
    if isinstance(shape, Rectangle):
        return shape.normal, -float(shape.normal @ shape.center)
    if isinstance(shape, Triangle):
        n = np.cross(shape.b - shape.a, shape.c - shape.a)
        n = n / np.linalg.norm(n)
        return n, -float(n @ shape.a)
    return None


def surfaces_of(sc: Scene) -> tuple[Surface, ...]:
    """The scene's surfaces in order of first appearance, planes in the camera frame (normal toward it)."""
    out = []
    for name in dict.fromkeys(p.surface for p in sc.parts):
        parts = [p for p in sc.parts if p.surface == name]
        planes = [_plane(p.shape) for p in parts]
        normal = offset = None
        if all(pl is not None for pl in planes):
            (n0, c0), coplanar = planes[0], True
            for n, c in planes[1:]:
                s = np.sign(n @ n0)
                coplanar &= bool(abs(n @ n0) > 1 - 1e-12 and abs(s * c - c0) < 1e-9)
            if coplanar:
                n_cam = sc.camera.rotation.T @ n0
                off = float(n0 @ sc.camera.position + c0)
                sign = 1.0 if off > 0 else -1.0
                normal, offset = sign * n_cam, sign * off
        out.append(Surface(name, normal, offset, normal is not None, float(parts[0].roughness)))
    return tuple(out)


def _bumps(points: np.ndarray, part: Part, rng: np.random.Generator) -> np.ndarray:
    """Height (m) of the surface's bumps at ``points``: sigma sqrt(2/K) sum_k sin(k_k . p + phi_k)."""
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
    """Scan the scene ``scene_name`` (a name from SCENE_NAMES, or a Scene) with random seed ``seed``
    (default: the seed of the bundled file).  Nearest hits win; each hit's depth is displaced by the
    surface's bumps, then measured by the sensor (noise, quantisation, missing returns)."""
    sc = scene_name if isinstance(scene_name, Scene) else scene(scene_name)
    seed = checks.seed(SEEDS.get(sc.name, 0) if seed is None else seed)
    rng = np.random.default_rng(seed)
    cam, shapes = sc.camera, [p.shape for p in sc.parts]
    surfaces = surfaces_of(sc)
    names = [s.name for s in surfaces]
    label_of_part = np.array([names.index(p.surface) for p in sc.parts])
    if sc.density is None:
        d_cam = cam.pixel_rays(sc.stride)
        hits = cast(shapes, cam.position, cam.to_world(d_cam))
        idx, r, n = hits.index, hits.distance, hits.normal
    else:
        d_cam, idx, r, n = _area_samples(sc, shapes, rng)
    d_w = cam.to_world(d_cam)
    hit = idx >= 0
    cos = np.clip(-np.einsum("ij,ij->i", d_w, n), 0.0, 1.0)
    r = np.where(hit, r, np.inf)
    for k, part in enumerate(sc.parts):  # bumps: the rough surface lies h along the normal, toward the camera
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
    """Points uniform by area on the planar parts, kept where the camera sees them, in raster order."""
    cam = sc.camera
    rays, index, dist, normal = [], [], [], []
    for k, part in enumerate(sc.parts):
        if not isinstance(part.shape, Rectangle):
            continue
        p = part.shape.sample(int(round(sc.density * part.shape.area)), rng)
        d_w = p - cam.position
        ray_length = np.linalg.norm(d_w, axis=1)
        d_w = d_w / ray_length[:, None]
        d_cam = d_w @ cam.rotation
        uv = cam.project(np.where(d_cam[:, 2:] > 0, d_cam, 1.0))
        inside = ((d_cam[:, 2] > 0) & (uv[:, 0] >= 0) & (uv[:, 0] < cam.width)
                  & (uv[:, 1] >= 0) & (uv[:, 1] < cam.height))
        hits = cast(shapes, cam.position, d_w[inside])
        seen = (hits.index == k) & (np.abs(hits.distance - ray_length[inside]) < 1e-6)
        rays.append(d_cam[inside][seen])
        index.append(hits.index[seen])
        dist.append(hits.distance[seen])
        normal.append(hits.normal[seen])
    d_cam, idx, r, n = (np.concatenate(a) for a in (rays, index, dist, normal))
    uv = cam.project(d_cam)
    order = np.lexsort((uv[:, 0], np.floor(uv[:, 1])))
    return d_cam[order], idx[order], r[order], n[order]
