"""The planes of a hallway: floor, ceiling and two walls, chosen by what makes a hallway a hallway.

:func:`candidate_planes` over-segments the cloud by sequential RANSAC; :func:`find_planes` adds for each patch the
densest parallel slabs across from it and chooses the candidates that form facing parallel pairs, perpendicular
to each other, meeting at their edges; :func:`hallway_names` names the planes by where they are.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from helpers import checks
from helpers.pointcloud.planes import Plane, as_points, as_thresholds, tls_plane, unit_vector
from helpers.pointcloud.ransac import PlaneResult, homogeneous, local_optimisation, search
from helpers.pointcloud.surface_noise import noise_threshold

#: Two planes are parallel within this angle (degrees), perpendicular within it of 90 degrees.
ANGLE_TOL = 10.0
#: At most this many planes face each other in perpendicular pairs (three pairs: a box-shaped room).
MAX_COUNT = 6
#: Default inlier threshold of find_planes, in Kinect noise standard deviations at each point's depth.
HALLWAY_SIGMAS = 2.0
#: The default thresholds' noise model is refused beyond this depth (m): a row there would be everyone's inlier.
MAX_MODEL_DEPTH = 100.0
#: Points per chunk when counting the points on and behind each plane (bounded memory).
CHUNK = 1 << 16


def _inputs(points, threshold, seed, min_support):
    """The checked (N, 3) points, one threshold per point, the support and the random generator."""
    p = as_points(points)
    if threshold is None:
        if p[:, 2].max() > MAX_MODEL_DEPTH:
            far = int(np.argmax(p[:, 2]))
            raise ValueError(f"points: row {far} lies {p[far, 2]:g} m deep, beyond the {MAX_MODEL_DEPTH:g} m "
                             "up to which the default threshold's noise model is used; pass threshold= (metres)")
        t = noise_threshold(p, k=HALLWAY_SIGMAS)
    else:
        t = np.broadcast_to(as_thresholds(threshold, len(p)), (len(p),))
    min_support = checks.integer(max(3, math.ceil(0.01 * len(p))) if min_support is None else min_support,
                                 "min_support", minimum=3)
    return p, t, min_support, np.random.default_rng(checks.seed(seed))


def _candidates(p, t, min_support, max_candidates, rng) -> list[PlaneResult]:
    """:func:`candidate_planes` on checked inputs.  RANSAC's cap stops it early on the last small patches,
    without a warning: the search only proposes, :func:`find_planes` checks what it chooses."""
    qh = homogeneous(p)
    left = np.arange(len(p))
    found = []
    while len(found) < max_candidates and len(left) >= max(min_support, 3):
        r = search(qh[:, left], t[left], np.random.default_rng(int(rng.integers(2**32))), 0.999, 10_000)
        if r is None or r.count < min_support:  # None: every sample of the rest was degenerate
            break
        members = left[r.inliers]
        reach = 2 * np.median(t[members])
        duplicate = any(f.plane.angle_to(r.plane) < ANGLE_TOL
                        and np.median(np.abs(f.plane.distance(p[members]))) <= reach for f in found)
        if not duplicate:
            mask = np.zeros(len(p), dtype=bool)
            mask[members] = True
            found.append(PlaneResult(r.plane, mask, r.iterations))
        left = left[~r.inliers]
    return found


def candidate_planes(points, threshold=None, *, seed: int = 0, min_support: int | None = None,
                     max_candidates: int = 16) -> tuple[PlaneResult, ...]:
    """The patches :func:`find_planes` starts from: RANSAC's best plane, RANSAC on the points it left, and so on,
    until a patch has under ``min_support`` points (default 1 %) or ``max_candidates`` are found.  A patch
    parallel to an earlier one and within twice the threshold of it is that surface's noise: dropped.  The
    masks (over all ``points``) do not overlap; ``threshold`` as in :func:`find_planes`."""
    p, t, min_support, rng = _inputs(points, threshold, seed, min_support)
    max_candidates = checks.integer(max_candidates, "max_candidates", minimum=1)
    return tuple(_candidates(p, t, min_support, max_candidates, rng))


def _partners(p, t, plane: Plane, min_support: int, peaks: int = 2) -> list[Plane]:
    """Planes parallel to ``plane`` where ``p`` is densest across from it: the ``peaks`` highest peaks (of at least
    ``min_support``) of the count of points within ``t_i`` of each ``u_i = n . p_i + d``, each polished."""
    side = plane.open_side(p)
    n, base = side * plane.normal, side * plane.offset
    u = p @ n + base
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


def _tallies(p: np.ndarray, t: np.ndarray, planes: list[Plane], inward: np.ndarray):
    """Points on each plane turned by ``inward`` (within ``t_i``), behind it (beyond ``2 t_i``), and
    ``crossing[j, k]``, those on ``j`` behind ``k``, counted CHUNK points at a time."""
    h = np.array([np.append(pl.normal, pl.offset) for pl in planes]) * inward[:, None]
    support, beyond = np.zeros(len(planes), dtype=np.int64), np.zeros(len(planes), dtype=np.int64)
    crossing = np.zeros((len(planes), len(planes)), dtype=np.int64)
    for start in range(0, len(p), CHUNK):
        pc, tc = p[start:start + CHUNK], t[start:start + CHUNK]
        d = h[:, :3] @ pc.T + h[:, 3:]
        on, behind = np.abs(d) <= tc, d < -2 * tc
        support += on.sum(axis=1)
        beyond += behind.sum(axis=1)
        crossing += on.astype(np.int64) @ behind.T.astype(np.int64)
    return support, beyond, crossing


def _relations(planes: list[Plane], inward: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``facing``: parallel with the ``inward``-turned normals opposite; ``square``: perpendicular."""
    normals = np.array([pl.normal for pl in planes]) * inward[:, None]
    cos = normals @ normals.T
    return cos <= -np.cos(np.radians(ANGLE_TOL)), np.abs(cos) <= np.sin(np.radians(ANGLE_TOL))


def _arrangement(planes: list[Plane], inward: np.ndarray, support, beyond, crossing, count: int):
    """Indices of the ``count`` planes that best make a hallway (step 2 of :func:`find_planes`), or None."""
    facing, square = _relations(planes, inward)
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


def _choice(p, t, count: int, min_support: int, max_candidates, rng) -> list[tuple[Plane, int]]:
    """Steps 1 and 2 of :func:`find_planes`: the chosen candidates as (plane, samples drawn)."""
    count = checks.integer(count, "count", minimum=1, maximum=MAX_COUNT)
    max_candidates = checks.integer(max_candidates, "max_candidates", minimum=count)
    if len(p) < count * min_support:
        raise ValueError(f"count: {count} planes of {min_support} points each need more than {len(p)} points")
    found = _candidates(p, t, min_support, max_candidates, rng)
    if not found:
        tls_plane(p)  # collinear points: say so
    if len(found) < count:
        raise ValueError(f"count: found only {len(found)} planar patches of >= {min_support} points, "
                         f"fewer than count = {count}")
    candidates = [(f.plane, f.iterations) for f in found]  # (plane, samples drawn), then the partners of each
    for f in found:  # sought off the patches perpendicular to it (those cross every slab)
        pool = np.ones(len(p), dtype=bool)
        for other in found:
            if abs(other.plane.normal @ f.plane.normal) < 0.5:
                pool &= np.abs(other.plane.distance(p)) > t
        candidates += [(partner, f.iterations) for partner in _partners(p[pool], t[pool], f.plane, min_support)]
    planes = [pl for pl, _ in candidates]
    inward = np.array([pl.open_side(p) for pl in planes])
    chosen = _arrangement(planes, inward, *_tallies(p, t, planes, inward), count)
    if chosen is None:
        raise ValueError(f"count: no {count} of the {len(planes)} planar patches form {count // 2} facing "
                         "parallel pairs with all planes parallel or perpendicular")
    return [candidates[k] for k in chosen]


def chosen_planes(points, count: int, *, threshold=None, seed: int = 0, min_support: int | None = None,
                  max_candidates: int = 16) -> list[PlaneResult]:
    """Steps 1 and 2 of :func:`find_planes`: the candidates chosen, each with the points within its band."""
    p, t, min_support, rng = _inputs(points, threshold, seed, min_support)
    return [PlaneResult(plane, np.abs(plane.distance(p)) <= t, samples)
            for plane, samples in _choice(p, t, count, min_support, max_candidates, rng)]


def _surfaces(p: np.ndarray, t: np.ndarray, planes: list[Plane]) -> list[tuple[Plane, np.ndarray]]:
    """Step 3 of :func:`find_planes`.  A point goes to the plane nearest in units of its band ``max(t_i, 3 s)``
    (``s = 1.4826 median |r|`` over the plane's points), refit by TLS weighted ``(1 - (r_i / band_i)^2)^2 / band_i^2``
    (Tukey's biweight over the noise variance), until the split stops changing."""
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
            w = (1 - (planes[k].distance(mine) / band) ** 2) ** 2 / band ** 2
            planes[k] = tls_plane(mine[w > 0], w[w > 0] / w.max())
            bands[k] = np.maximum(t, 3 * 1.4826 * np.median(np.abs(planes[k].distance(mine))))
    return [(pl, owner == k) for k, pl in enumerate(planes)]


def find_planes(points, count: int, *, threshold=None, seed: int = 0, min_support: int | None = None,
                max_candidates: int = 16) -> list[PlaneResult]:
    """The ``count`` planes that bound a hallway (floor, ceiling, two walls for ``count = 4``), largest first.

    1. Candidates: the patches of :func:`candidate_planes`, and for each the parallel planes where the points
       are densest across from it (a small far wall is found from the big wall facing it).
    2. Choice: of the sets of ``count`` candidates, pairwise parallel or perpendicular (``ANGLE_TOL``), in
       ``count // 2`` facing pairs (open sides toward each other), with at most 1 % of their points behind
       another (no floor beyond a wall), the one with most points on it less the points behind it.
    3. The points are split among the chosen planes, each band widened to its surface's roughness and each
       plane refit; ValueError if the refit planes no longer make such pairs (the scan is not a hallway).

    ``threshold`` (metres, one or one per point) defaults to ``HALLWAY_SIGMAS`` times the Kinect depth noise of
    camera-frame points: for a moved cloud, compute it before the move.  ``iterations``: the samples drawn by
    the RANSAC that found the patch (or the patch across from it).
    """
    p, t, min_support, rng = _inputs(points, threshold, seed, min_support)
    chosen = _choice(p, t, count, min_support, max_candidates, rng)
    fits = _surfaces(p, t, [plane for plane, _ in chosen])
    facing, square = _relations([pl for pl, _ in fits], np.array([pl.open_side(p) for pl, _ in fits]))
    pairs = list(itertools.combinations(range(count), 2))
    squared = all(facing[i, j] or square[i, j] for i, j in pairs)
    if not squared or sum(facing[i, j] for i, j in pairs) < count // 2:
        raise ValueError(f"points: refit on their surfaces, the {count} planes chosen are no longer "
                         f"{count // 2} facing pair(s), all parallel or perpendicular (within {ANGLE_TOL:g} deg): "
                         "the scan is not a hallway")
    results = [PlaneResult(pl, mask, samples) for (pl, mask), (_, samples) in zip(fits, chosen)]
    return sorted(results, key=lambda r: -r.count)


def hallway_names(planes, up=(0.0, -1.0, 0.0), right=(1.0, 0.0, 0.0), *, points=None) -> list[str]:
    """Names of the surfaces of a hallway (or box room) by where they are, one per Plane or PlaneResult.

    Of the parallel pair most nearly perpendicular to ``up`` the floor is the lower along ``up``, then the left
    wall of the pair across ``right``, the near wall of a pair across ``up x right``; lower where they cross the
    line along their normal through the median of ``points`` (the origin without them), so that the names do
    not depend on the camera's pose.  A plane without a partner is named by the side of it where the median of
    the points off its inliers lies (the camera without ``points``).  ``up`` ⟂ ``right``, in the cloud's frame.
    """
    up, right = unit_vector(up, "up"), unit_vector(right, "right")
    if abs(up @ right) > 1e-6:
        raise ValueError(f"up, right: need two perpendicular directions, got cos = {up @ right:.3g}")
    for pl in planes:
        checks.instance(pl, (Plane, PlaneResult), "planes", "Plane or PlaneResult objects")
    p = None if points is None else as_points(points)
    centre, centres = np.zeros(3) if p is None else np.median(p, axis=0), [_reference(pl, p) for pl in planes]
    planes = [pl.plane if isinstance(pl, PlaneResult) else pl for pl in planes]
    axes = [(up, ("floor", "ceiling")), (right, ("left wall", "right wall")),
            (np.cross(up, right), ("near wall", "far wall"))]
    names: list = [None] * len(planes)
    for axis, (low, high) in axes:
        near = [k for k in range(len(planes)) if names[k] is None and abs(planes[k].normal @ axis) >= 0.5]
        pairs = [(i, j) for i, j in itertools.combinations(near, 2) if planes[i].angle_to(planes[j]) < ANGLE_TOL]
        if pairs:
            i, j = max(pairs, key=lambda ij: min(abs(planes[k].normal @ axis) for k in ij))
            names[i], names[j] = _order(planes, i, j, axis, centre, low, high)
        elif near:
            k = max(near, key=lambda k: abs(planes[k].normal @ axis))
            names[k] = _side(planes[k], centres[k], axis, low, high)
    for k in [k for k in range(len(planes)) if names[k] is None]:  # a third plane along an axis: by side
        axis, (low, high) = max(axes, key=lambda a: abs(planes[k].normal @ a[0]))
        names[k] = _side(planes[k], centres[k], axis, low, high)
    return names


def _reference(plane, p: np.ndarray | None) -> np.ndarray:
    """The point a lone ``plane`` is named against (see :func:`hallway_names`)."""
    if p is None:
        return np.zeros(3)
    if isinstance(plane, PlaneResult) and plane.inliers.shape == (len(p),) and not plane.inliers.all():
        return np.median(p[~plane.inliers], axis=0)
    return np.median(p, axis=0)


def _side(plane: Plane, centre: np.ndarray, axis: np.ndarray, low: str, high: str) -> str:
    """``low`` if ``centre`` lies above ``plane`` along ``axis`` (the plane is below it), else ``high``."""
    return low if plane.distance(centre) * np.sign(plane.normal @ axis) > 0 else high


def _order(planes: list[Plane], i: int, j: int, axis: np.ndarray, centre: np.ndarray, low: str, high: str):
    """The names of the parallel planes ``i``, ``j``: ``low`` for the one the line through ``centre`` along ``n``
    (their normal turned toward ``axis``) crosses first, at ``s_k = -(n_k . c + d_k) / (n_k . n)``."""
    n = planes[i].normal * (1.0 if planes[i].normal @ axis >= 0 else -1.0)
    s_i, s_j = (-float(planes[k].distance(centre)) / float(planes[k].normal @ n) for k in (i, j))
    if abs(s_i - s_j) <= 1e-12 * max(abs(s_i), abs(s_j), float(np.abs(centre).max()), 1.0):
        raise ValueError(f"planes: planes {i} and {j} coincide ({planes[i]}), so neither is the {low} "
                         f"nor the {high}")
    return (low, high) if s_i < s_j else (high, low)
