"""The surfaces of a hallway as a walking robot meets them: :func:`survey` gives what stands on each, how rough
each is and how much of it is free, :func:`verdict` which to take.  :func:`sequential_ransac` is the official
solutions' route for (d), kept for comparison.  Distances in metres.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import ConvexHull, Delaunay, cKDTree

from helpers import checks
from helpers.pointcloud.planes import Plane, as_points, as_thresholds, fit_plane, rms_distance, unit_vector
from helpers.pointcloud.ransac import PlaneResult, ransac_plane
from helpers.pointcloud.surface_noise import Roughness, own_roughness

#: The robot's reach (m): its body stands about 0.2 m off the surface it walks on; what is farther passes over it.
REACH = 0.2
#: Side of a grid cell in a surface's plane (m), about a suction foot: a cell holding an obstacle takes no foot.
CELL = 0.1
#: Roughness beyond the sensor (m) up to which a suction cup seals: its lip gives a few millimetres.
MAX_ROUGHNESS = 0.005
#: Points whose nearest neighbours give a point's local face (:func:`standing`).
NEIGHBOURS = 16


@dataclass(frozen=True, eq=False)
class Footprint:
    """The part of a plane a scan shows: the convex hull of its points' feet (projections, along ``axes`` from
    ``origin``), gridded in cells of side ``cell`` (m); ``cells``: the indices ``(i, j)`` of those in the hull."""

    axes: np.ndarray
    origin: np.ndarray
    hull: Delaunay
    cell: float
    cells: np.ndarray

    def feet(self, points) -> np.ndarray:
        """In-plane coordinates (m) of each point's foot: ``(u . p, v . p) - origin`` for the axes ``u, v``."""
        return np.asarray(points, dtype=float) @ self.axes.T - self.origin

    def contains(self, points) -> np.ndarray:
        """Mask: the points whose feet fall inside the footprint."""
        return self.hull.find_simplex(self.feet(points)) >= 0

    @property
    def area(self) -> float:
        """Area shown (m^2): the number of cells in the hull times a cell's area."""
        return len(self.cells) * self.cell ** 2


def footprint(points, plane: Plane, *, cell: float = CELL) -> Footprint:
    """The :class:`Footprint` of a surface's ``points`` (at least 3, not collinear) in ``plane``: convex, as a
    camera's view of a plane is (holes are where something hides it); its grid follows the feet's principal axes."""
    p = as_points(points)
    cell = checks.real(cell, "cell", positive=True)
    u = unit_vector(np.cross(plane.normal, np.eye(3)[int(np.argmin(np.abs(plane.normal)))]), "u")
    basis = np.array([u, np.cross(plane.normal, u)])
    flat = p @ basis.T
    axes = np.linalg.svd(flat - flat.mean(axis=0), full_matrices=False)[2] @ basis
    origin = (p @ axes.T).mean(axis=0)
    feet = p @ axes.T - origin
    hull = Delaunay(feet[ConvexHull(feet).vertices])  # the hull's corners only: a fast find_simplex
    low, high = np.floor(feet.min(axis=0) / cell), np.ceil(feet.max(axis=0) / cell)
    grid = np.stack(np.meshgrid(np.arange(low[0], high[0]), np.arange(low[1], high[1]), indexing="ij"), -1)
    grid = grid.reshape(-1, 2)
    inside = hull.find_simplex((grid + 0.5) * cell) >= 0
    return Footprint(axes, origin, hull, cell, grid[inside].astype(np.int64))


def standing(points, planes) -> np.ndarray:
    """Mask: the points of something standing across ``planes`` (a box's side), even inside a surface's band: the
    TLS plane of a point's NEIGHBOURS nearest points is over 60 degrees from every plane, and their centroid on
    every plane's open side (:meth:`Plane.open_side`: it rises into the open, not into a recess)."""
    p = as_points(points)
    _, near = cKDTree(p).query(p, k=min(NEIGHBOURS, len(p)))
    centroids = p[near].mean(axis=1)
    q = p[near] - centroids[:, None, :]
    faces = np.linalg.eigh(np.einsum("nki,nkj->nij", q, q))[1][:, :, 0]
    across = np.abs(faces @ np.array([pl.normal for pl in planes]).T).max(axis=1) < 0.5
    return across & np.all([pl.open_side(p) * pl.distance(centroids) >= 0 for pl in planes], axis=0)


def _obstacles(p, results, footprints, reach: float) -> list[np.ndarray]:
    """Per surface S, the points standing on it: on none of the surfaces (unless :func:`standing`), on S's open
    side within ``reach``, behind none of the surfaces (what is seen through a door stands on nothing), with
    their feet in S's footprint."""
    planes = [r.plane for r in results]
    u = np.array([pl.open_side(p) * pl.distance(p) for pl in planes])
    on_surface = np.any([r.inliers for r in results], axis=0) & ~standing(p, planes)
    free = ~on_surface & np.all(u >= 0, axis=0)
    return [free & (u[k] > 0) & (u[k] <= reach) & f.contains(p) for k, f in enumerate(footprints)]


def occupied_share(points, mask, surface: Footprint) -> float:
    """Share of ``surface``'s cells that hold the foot of at least one of the points in ``mask``."""
    if not len(surface.cells):
        return 0.0
    key = lambda ij: ij[:, 0] * (1 << 32) + ij[:, 1]  # noqa: E731  (one integer per cell)
    occupied = np.floor(surface.feet(np.asarray(points)[mask]) / surface.cell).astype(np.int64)
    return float(np.mean(np.isin(key(surface.cells), key(occupied))))


@dataclass(frozen=True, eq=False)
class SurfaceReport:
    """One surface (m, m^2): ``rms``, the RMS distance of its points to their TLS plane, and ``eigen``,
    ``sqrt(lambda_min)`` of their N-normalised covariance (the solutions' two measures); ``roughness`` beyond the
    sensor; ``obstacles``, the mask of the points standing on it; the ``area`` shown, the share ``occupied``."""

    name: str
    count: int
    rms: float
    eigen: float
    roughness: Roughness
    obstacles: np.ndarray
    area: float
    occupied: float

    @property
    def free_area(self) -> float:
        """Obstacle-free area (m^2): ``area * (1 - occupied)``."""
        return self.area * (1.0 - self.occupied)

    @property
    def plain(self) -> float:
        """``sqrt(max(rms^2 - sensor^2, 0))``: the sensor's share removed from the RMS, not robust to clutter."""
        return float(np.sqrt(max(self.rms ** 2 - self.roughness.sensor ** 2, 0.0)))


def survey(points, results, names, *, reach: float = REACH, cell: float = CELL) -> tuple[SurfaceReport, ...]:
    """A :class:`SurfaceReport` per surface: ``results`` (PlaneResults over camera-frame ``points``) named
    ``names``, obstacles within ``reach`` (m) on a grid of ``cell`` (m), :func:`own_roughness` about each plane."""
    p = as_points(points)
    reach = checks.real(reach, "reach", positive=True)
    checks.length(names, "names", len(results), "names, one per result")  # zip would drop the rest
    areas = [footprint(p[r.inliers], r.plane, cell=cell) for r in results]
    masks = _obstacles(p, results, areas, reach)
    reports = []
    for name, r, mask, area in zip(names, results, masks, areas):
        own = p[r.inliers]
        rms = rms_distance(own, fit_plane(own))
        eigen = float(np.sqrt(max(np.linalg.eigvalsh(np.cov(own.T, bias=True))[0], 0.0)))
        reports.append(SurfaceReport(str(name), r.count, rms, eigen, own_roughness(own, r.plane), mask,
                                     area.area, occupied_share(p, mask, area)))
    return tuple(reports)


@dataclass(frozen=True)
class SafestSurface:
    """The safest surface (None when none is safe), the rule applied, and one reason per surface."""

    safest: str | None
    rule: str
    reasons: tuple[tuple[str, str], ...]

    def __str__(self) -> str:
        head = f"safest: the {self.safest}" if self.safest else "safest: none (no surface passes the rule)"
        return "\n".join([f"rule: {self.rule}", head, *(f"  {name}: {why}" for name, why in self.reasons)])


def _reason(s: SurfaceReport, best: SurfaceReport | None, max_roughness: float) -> str:
    r = s.roughness
    rough = f"{1e3 * r.rms:.1f} mm beyond the sensor, up to {1e3 * r.bound:.1f} mm not ruled out"
    free = f"{s.free_area:.1f} m² free ({100 * s.occupied:.1f} % occupied)"
    if r.rms ** 2 - r.resolution ** 2 > max_roughness ** 2:  # rougher than the limit even two SE below rms^2
        return f"too rough: {1e3 * r.rms:.1f} mm beyond the sensor (over {1e3 * max_roughness:g} mm); {free}"
    if r.bound > max_roughness:  # no one can vouch for it: the scan does not resolve the limit there
        return (f"cannot tell: this scan resolves only {1e3 * r.resolution:.1f} mm there ({rough}: over the "
                f"{1e3 * max_roughness:g} mm limit); {free}")
    if best is None:
        return f"smooth enough ({rough}), but no free area: {free}"
    if s is best:
        return f"smooth enough ({rough}) and the most obstacle-free area: {free}"
    return f"smooth enough ({rough}), but less free area: {free}"


def verdict(reports, *, max_roughness: float = MAX_ROUGHNESS) -> SafestSurface:
    """The rule: a surface is fit for suction when the scan rules out a roughness beyond the sensor over
    ``max_roughness`` (m): :attr:`Roughness.bound` at most that; too rough when ``rms^2 - resolution^2`` exceeds
    its square; else the scan cannot tell.  Of the fit surfaces, the safest has the most free area (none without)."""
    max_roughness = checks.real(max_roughness, "max_roughness", positive=True)
    fit = [s for s in reports if s.roughness.bound <= max_roughness and s.free_area > 0]
    best = max(fit, key=lambda s: s.free_area, default=None)
    rule = (f"fit for suction: the scan rules out over {1e3 * max_roughness:g} mm of roughness beyond the sensor; "
            "of those, the most obstacle-free area")
    return SafestSurface(None if best is None else best.name, rule,
                         tuple((s.name, _reason(s, best, max_roughness)) for s in reports))


@dataclass(frozen=True)
class TruthRow:
    """One surface of a simulated scan, truth beside ours: roughness (m), obstacle points, share occupied."""

    name: str
    true_roughness: float
    roughness: float
    true_obstacles: int
    obstacles: int
    true_occupied: float
    occupied: float


def against_truth(points, truth, reports, *, reach: float = REACH, cell: float = CELL) -> tuple[TruthRow, ...]:
    """The reports of :func:`survey` beside the simulator's ``truth``: as :func:`survey`'s obstacles, with the
    labels and true planes; a surface mostly behind a reported one (a door in its recess) is never clutter."""
    p = as_points(points)
    names = [s.name for s in reports]
    planes = [Plane.from_surface(truth.surface(nm)) for nm in names]
    u = np.array([pl.distance(p) for pl in planes])  # true normals point toward the camera
    labels = truth.labels
    opening = [k for k in range(len(truth.surfaces))
               if np.any(labels == k) and np.any(np.median(u[:, labels == k], axis=1) < 0)]
    clutter = ~np.isin(labels, [truth.index(nm) for nm in names] + opening) & np.all(u >= 0, axis=0)
    rows = []
    for s, pl, d in zip(reports, planes, u):
        area = footprint(p[truth.mask(s.name)], pl, cell=cell)
        mask = clutter & (d > 0) & (d <= reach) & area.contains(p)
        rows.append(TruthRow(s.name, truth.surface(s.name).roughness, s.roughness.rms, int(mask.sum()),
                             int(s.obstacles.sum()), occupied_share(p, mask, area), s.occupied))
    return tuple(rows)


def sequential_ransac(points, threshold, count: int, *, seed: int = 0, tries: int = 5) -> list[PlaneResult]:
    """The official solutions' route for (d), ``count`` times: :func:`ransac_plane` on the points left (seeds
    ``seed``, ``seed + 1``, ...) until a plane holds ``0.8 / count`` of all the points or ``tries`` are made (then
    the largest), its inliers removed.  ``threshold``: metres, one or one per point; masks over all ``points``."""
    p = as_points(points)
    t = np.broadcast_to(as_thresholds(threshold, len(p)), (len(p),))
    count = checks.integer(count, "count", minimum=1)
    tries = checks.integer(tries, "tries", minimum=1)
    left, results = np.arange(len(p)), []
    for _ in range(count):
        runs = []
        for attempt in range(tries):
            runs.append(ransac_plane(p[left], t[left], seed=seed + len(results) * tries + attempt))
            if runs[-1].count >= 0.8 * len(p) / count:
                break
        best = max(runs, key=lambda r: r.count)
        inliers = np.zeros(len(p), dtype=bool)
        inliers[left[best.inliers]] = True
        results.append(PlaneResult(best.plane, inliers, sum(r.iterations for r in runs)))
        left = left[~best.inliers]
    return results

