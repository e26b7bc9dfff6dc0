"""The planes of a hallway: floor, ceiling and two walls, chosen by what makes a hallway a hallway.

:func:`find_planes` extracts candidate planar patches one after another with :func:`helpers.ransac.ransac_plane`,
adds for each patch the densest parallel slabs across from it, and chooses the arrangement of candidates that
forms facing parallel pairs, perpendicular to each other, meeting at their edges.  :func:`hallway_names`
names planes by the direction their normals point.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from helpers.planes import Plane, as_count, as_points, as_seed, as_thresholds, check_not_collinear, fit_plane_weighted
from helpers.ransac import PlaneResult, local_optimisation, ransac_plane
from helpers.surface_noise import noise_threshold

#: Two planes count as parallel when their normals are within this angle (degrees), perpendicular when
#: within this angle of 90 degrees.
ANGLE_TOL = 10.0
#: At most this many planes face each other in perpendicular pairs (three pairs: a box-shaped room).
MAX_COUNT = 6
#: Default inlier threshold of find_planes, in Kinect noise standard deviations at each point's depth.
HALLWAY_SIGMAS = 2.0


def _surfaces(p: np.ndarray, t: np.ndarray, planes: list[Plane]) -> list[tuple[Plane, np.ndarray]]:
    """Split the points among ``planes``, let each plane's band grow to its surface's roughness, refit.

    A point belongs to the plane it is nearest to in units of that plane's band half-width, if within it.
    The band is ``max(t_i, 3 s)`` with ``s = 1.4826 median |residual|`` over the plane's own points (a robust
    Gaussian standard deviation: boxes touching a wall put strips of their faces into its band), so a
    surface rougher than the threshold allows keeps its rough points.  Each plane is refit by TLS on its
    points weighted by ``(1 - (r_i / band_i)^2)^2 / band_i^2`` (inverse noise variance, times Tukey's
    biweight so that strips crossing the band pull less), until the split stops changing.
    """
    bands = [t] * len(planes)
    owner = None
    for _ in range(12):
        scaled = np.array([np.abs(pl.distance(p)) / b for pl, b in zip(planes, bands)])
        scaled[scaled > 1] = np.inf
        new = np.where(np.isfinite(scaled.min(axis=0)), np.argmin(scaled, axis=0), -1)
        if owner is not None and np.array_equal(new, owner):
            break
        owner = new
        for k in range(len(planes)):
            own = owner == k
            if np.count_nonzero(own) < 3:
                continue
            mine, band = p[own], bands[k][own]
            r = planes[k].distance(mine) / band
            planes[k] = fit_plane_weighted(mine, (1 - r ** 2) ** 2 / band ** 2)
            bands[k] = np.maximum(t, 3 * 1.4826 * np.median(np.abs(planes[k].distance(mine))))
    return [(pl, owner == k) for k, pl in enumerate(planes)]


def _candidates(p, t, min_support, max_candidates, rng):
    """Planar patches found one after another by RANSAC on the points not yet explained.

    A patch parallel to an earlier one and within twice the threshold of it (median over its points) is the
    rest of that surface's noise or roughness, not a surface of its own: its points are set aside."""
    left = np.arange(len(p))
    found = []
    while len(found) < max_candidates and len(left) >= max(min_support, 3):
        try:
            r = ransac_plane(p[left], t[left], seed=int(rng.integers(2**32)))
        except ValueError:  # the rest is degenerate (collinear)
            break
        if r.count < min_support:
            break
        members = left[r.inliers]
        reach = 2 * np.median(t[members])
        duplicate = any(pl.angle_to(r.plane) < ANGLE_TOL and np.median(np.abs(pl.distance(p[members]))) <= reach
                        for pl, _ in found)
        if not duplicate:
            found.append((r.plane, r.iterations))
        left = left[~r.inliers]
    return found


def _partners(p, t, plane: Plane, min_support: int, peaks: int = 2) -> list[Plane]:
    """Planes parallel to ``plane`` where the points are densest across from it (the other side of a
    hallway): the ``peaks`` highest peaks, of at least ``min_support``, of the count of points within ``t_i``
    of each offset ``u_i = n . p_i + d`` (n turned toward the inside), each polished like a RANSAC winner.
    ``p`` should hold only points off the surfaces perpendicular to ``plane`` (those cross every slab)."""
    side = 1.0 if np.mean(plane.distance(p)) >= 0 else -1.0
    n, base = side * plane.normal, side * plane.offset
    u = p @ n + base  # distance from ``plane``, positive inside the cloud
    far = u > 4 * t
    order = np.argsort(u[far], kind="stable")
    us, ts = u[far][order], t[far][order]
    found = []
    alive = np.ones(len(us), dtype=bool)
    for _ in range(peaks):
        if not len(us):
            break
        cum = np.concatenate([[0], np.cumsum(alive)])
        counts = cum[np.searchsorted(us, us + ts, side="right")] - cum[np.searchsorted(us, us - ts, side="left")]
        counts[~alive] = 0
        j = int(np.argmax(counts))
        if counts[j] < min_support:
            break
        found.append(local_optimisation(p, t, Plane(n, base - us[j])).plane)
        alive &= np.abs(us - us[j]) > 3 * ts[j]
    return found


def _arrangement(planes: list[Plane], inward: np.ndarray, on: np.ndarray, behind: np.ndarray, count: int):
    """Indices of the ``count`` planes that best make a hallway (or box room), or ``None``.

    ``inward`` (+-1 per plane) turns each normal toward the inside of the cloud; ``on[k]`` and ``behind[k]``
    mark the points within the threshold of plane k and clearly behind it.  Admissible: every two planes
    parallel or perpendicular (``ANGLE_TOL``), ``count // 2`` parallel pairs facing each other (opposite
    inward normals), and the surfaces meet at their edges: at most 1 % of the chosen surfaces' points lie
    behind another chosen plane (no floor beyond a wall).  Best: most points on, less all points behind.
    """
    normals = np.array([pl.normal for pl in planes]) * inward[:, None]
    cos = normals @ normals.T
    facing = cos <= -np.cos(np.radians(ANGLE_TOL))  # parallel, inward normals opposite: the data is between
    square = np.abs(cos) <= np.sin(np.radians(ANGLE_TOL))  # perpendicular
    support, beyond = on.sum(axis=1), behind.sum(axis=1)
    crossing = on.astype(float) @ behind.T.astype(float)  # [j, k]: points on j that are behind k
    pairs = [(i, j) for i, j in itertools.combinations(range(len(planes)), 2) if facing[i, j]]
    best, best_score = None, -math.inf
    for chosen_pairs in itertools.combinations(pairs, count // 2):
        paired = [k for pair in chosen_pairs for k in pair]
        if len(set(paired)) < len(paired):
            continue
        singles = [k for k in range(len(planes)) if k not in paired] if count % 2 else [None]
        for single in singles:
            combo = paired + ([] if single is None else [single])
            if not all(square[i, j] for (i, j) in itertools.combinations(combo, 2) if not facing[i, j]):
                continue
            if crossing[np.ix_(combo, combo)].sum() > 0.01 * support[combo].sum():
                continue
            score = float(sum(support[k] - beyond[k] for k in combo))
            if score > best_score:
                best, best_score = tuple(combo), score
    return best


def find_planes(points, count: int, *, threshold=None, seed: int = 0, min_support: int | None = None,
                max_candidates: int = 16) -> list[PlaneResult]:
    """The ``count`` planes that bound a hallway (floor, ceiling, two walls for ``count = 4``), largest first.

    1. Candidates: planar patches of at least ``min_support`` points (default 1 % of the points) found one
       after another by :func:`ransac_plane` on the points not yet explained, and, for each patch, the
       planes parallel to it where the points are densest across from it (``_partners``: a small wall seen
       far away is found from the big wall facing it).
    2. Choice: a hallway is two pairs of parallel surfaces facing each other (normals turned toward the
       cloud's centroid are opposite: the data lies between them), the pairs perpendicular, surfaces that
       meet at their edges (no floor extends behind a wall: that is what the extents say), and everything
       lies in front of its surfaces.  Among all sets of ``count`` candidates whose planes are pairwise
       parallel or perpendicular (``ANGLE_TOL``), form ``count // 2`` facing pairs and meet at their edges
       (see ``_arrangement``), the one with most points on it, less the points behind it, wins; so a box face
       in front of a wall, or a box top above the floor, loses to the wall or floor.
    3. The points are split among the chosen planes, each band widened to the surface's own roughness and
       each plane refit by weighted TLS on its points (see ``_surfaces``); the masks do not overlap.

    Each result's ``iterations`` is the number of samples drawn by the RANSAC that found its patch (for a
    partner plane: the patch across from it).

    ``points`` are in the camera frame (metres; x right, y down, z = depth forward, all z > 0) when
    ``threshold`` is left to its default, which depends on the depth: for a moved cloud, compute the
    thresholds before moving it and pass them.  Seen from elsewhere, the normals point toward the origin,
    and :func:`hallway_names` needs the ``up`` and ``right`` of that frame.

    ``threshold`` (metres, a number or one per point) defaults to ``noise_threshold(points, k=2)``, twice the
    Kinect depth noise at each point's depth, so it grows with range (1.2 cm at 2 m, 8 cm at 5 m): 2 rather
    than 3 standard deviations because far away a 3-sigma slab is thick enough to let a slightly tilted plane
    through a wall and a recessed door outscore the wall itself; rough surfaces widen their own band later.
    """
    p = as_points(points)
    check_not_collinear(p)
    if not (isinstance(count, (int, np.integer)) and not isinstance(count, bool) and 1 <= count <= MAX_COUNT):
        raise ValueError(f"count: need an integer from 1 to {MAX_COUNT}, got {count!r}")
    seed = as_seed(seed)
    t = noise_threshold(p, k=HALLWAY_SIGMAS) if threshold is None else as_thresholds(threshold, len(p))
    min_support = as_count(max(3, math.ceil(0.01 * len(p))) if min_support is None else min_support,
                           "min_support", 3)
    max_candidates = as_count(max_candidates, "max_candidates", count)
    if len(p) < count * min_support:
        raise ValueError(f"count: {count} planes of {min_support} points each need more than {len(p)} points")
    rng = np.random.default_rng(seed)
    found = _candidates(p, t, min_support, max_candidates, rng)
    if len(found) < count:
        raise ValueError(f"count: found only {len(found)} planar patches of >= {min_support} points, "
                         f"fewer than count = {count}")
    on_found = np.array([np.abs(pl.distance(p)) <= t for pl, _ in found])
    partners = []
    for pl, it in found:  # complete the hallway: parallel surfaces across from each patch
        across = [k for k, (other, _) in enumerate(found) if abs(other.normal @ pl.normal) < 0.5]
        pool = ~on_found[across].any(axis=0) if across else np.ones(len(p), dtype=bool)
        partners += [(partner, it) for partner in _partners(p[pool], t[pool], pl, min_support)]
    found += partners
    planes = [pl for pl, _ in found]
    dist = np.array([pl.distance(p) for pl in planes])
    inward = np.where(dist.mean(axis=1) >= 0, 1.0, -1.0)  # the side the centroid of the cloud is on
    dist *= inward[:, None]
    chosen = _arrangement(planes, inward, np.abs(dist) <= t, dist < -2 * t, count)
    if chosen is None:
        raise ValueError(f"count: no {count} of the {len(planes)} planar patches form {count // 2} facing "
                         "parallel pairs with all planes parallel or perpendicular")
    fits = _surfaces(p, t, [planes[k] for k in chosen])
    results = [PlaneResult(pl, mask, found[k][1]) for (pl, mask), k in zip(fits, chosen)]
    return sorted(results, key=lambda r: -r.count)


def hallway_names(planes, up=(0.0, -1.0, 0.0), right=(1.0, 0.0, 0.0)) -> list[str]:
    """Names by the direction each (camera-facing) normal points: up -> "floor", down -> "ceiling",
    right -> "left wall", left -> "right wall", toward the camera -> "far wall", away -> "near wall".

    ``up`` and ``right`` are directions in the cloud's frame (defaults: a camera's y down, x right)."""
    up, right = np.asarray(up, dtype=float), np.asarray(right, dtype=float)
    if up.shape != (3,) or right.shape != (3,) or not np.linalg.norm(up) * np.linalg.norm(right) > 0 \
            or abs(up @ right) > 1e-6 * np.linalg.norm(up) * np.linalg.norm(right):
        raise ValueError("up, right: need two perpendicular 3-vectors")
    up, right = up / np.linalg.norm(up), right / np.linalg.norm(right)
    back = np.cross(right, up)  # toward the camera in a right-handed x right, y down, z forward frame
    names = []
    for pl in planes:
        if not isinstance(pl, Plane):
            raise ValueError(f"planes: need Plane objects, got {type(pl).__name__}")
        scores = [pl.normal @ up, pl.normal @ right, pl.normal @ back]
        k = int(np.argmax(np.abs(scores)))
        pair = [("floor", "ceiling"), ("left wall", "right wall"), ("far wall", "near wall")][k]
        names.append(pair[int(scores[k] < 0)])
    return names


# temporary: p4code's candidate_planes supersedes this
def candidate_planes(points, threshold=None, *, seed: int = 0, min_support: int | None = None,
                     max_candidates: int = 16) -> tuple[PlaneResult, ...]:
    """The planar patches :func:`find_planes` starts from (its step 1, before the partners across): RANSAC
    on the points not yet explained, one patch after another, with the same defaults and seed.  Each result's
    ``inliers`` are all the points within ``threshold`` of the patch's plane."""
    p = as_points(points)
    check_not_collinear(p)
    t = noise_threshold(p, k=HALLWAY_SIGMAS) if threshold is None else as_thresholds(threshold, len(p))
    min_support = as_count(max(3, math.ceil(0.01 * len(p))) if min_support is None else min_support,
                           "min_support", 3)
    found = _candidates(p, t, min_support, as_count(max_candidates, "max_candidates", 1),
                        np.random.default_rng(as_seed(seed)))
    return tuple(PlaneResult(pl, np.abs(pl.distance(p)) <= t, it) for pl, it in found)
