"""Robust plane fitting: RANSAC for one dominant plane, and the planes of a hallway.

:func:`ransac_plane` draws minimal samples of three points, scores many hypotheses per matrix product, stops
when the adaptive bound ``N = log(1 - p) / log(1 - w^3)`` is reached, and polishes the winner by total least
squares on its inliers (a local optimisation).  :func:`find_planes` extracts candidate planar patches one after
another and chooses among them the arrangement that makes a hallway a hallway.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from helpers.planes import Plane, as_points, noise_threshold

#: Relative size of the scatter matrix's middle eigenvalue below which points count as collinear.
COLLINEAR_TOL = 1e-12

#: Hypotheses scored per matrix product (64 x 4 x 1024 stays under OpenBLAS's threading threshold: small
#: products run on one thread, so there is no wait for busy cores).
BATCH = 64
#: The first batch is smaller (the batches double up to BATCH): when most points are inliers it is enough.
FIRST_BATCH = 16
#: Hypotheses are first scored on a random subset of at most this many points ...
SUBSET = 1024
#: ... the best this many of them are kept ...
FINALISTS = 8
#: ... and the best this many of those on different surfaces are polished by local optimisation.
POLISHED = 3
#: Two hypotheses are on the same surface if their normals are within 5 degrees and their offsets within
#: twice the (median) threshold.
COS_SAME = math.cos(math.radians(5.0))
#: At most this many refit-and-reselect rounds in the local optimisation.
LO_ROUNDS = 8


@dataclass(frozen=True, eq=False)
class PlaneResult:
    """A plane found in a cloud: the ``plane``, the boolean ``inliers`` mask over the input points, and
    ``iterations``, the number of three-point samples drawn.  Unpacks as ``plane, inliers = result``."""

    plane: Plane
    inliers: np.ndarray
    iterations: int

    def __iter__(self):
        return iter((self.plane, self.inliers))

    @property
    def count(self) -> int:
        """Number of inliers."""
        return int(np.count_nonzero(self.inliers))


def required_iterations(inlier_ratio: float, probability: float = 0.999, sample_size: int = 3) -> float:
    """Samples needed so that with ``probability`` at least one is all inliers: ``log(1-p) / log(1-w^s)``.

    ``w`` is the inlier ratio and ``s`` the sample size (3 for a plane); ``inf`` when ``w = 0``, 1 when ``w = 1``.
    """
    if not 0 <= inlier_ratio <= 1:
        raise ValueError(f"inlier_ratio: need a number in [0, 1], got {inlier_ratio!r}")
    if not 0 < probability < 1:
        raise ValueError(f"probability: need a number strictly between 0 and 1, got {probability!r}")
    if not (isinstance(sample_size, int) and sample_size >= 1):
        raise ValueError(f"sample_size: need a positive integer, got {sample_size!r}")
    good = inlier_ratio ** sample_size
    if good == 0:
        return math.inf
    if good >= 1:
        return 1.0
    return max(1.0, math.log(1 - probability) / math.log1p(-good))


def _thresholds(threshold, n: int, *, expand: bool = True) -> np.ndarray | float:
    """The threshold as one per point (or, with ``expand=False``, a common one stays a float)."""
    t = np.asarray(threshold, dtype=float)
    if t.ndim == 0:
        if not (np.isfinite(t) and t > 0):
            raise ValueError("threshold: need positive finite distances (metres)")
        return np.full(n, float(t)) if expand else float(t)
    if t.shape != (n,):
        raise ValueError(f"threshold: need a number or one per point (shape ({n},)), got shape {t.shape}")
    if not np.all(np.isfinite(t)) or not np.all(t > 0):
        raise ValueError("threshold: need positive finite distances (metres)")
    return t


def _check_not_collinear(q: np.ndarray) -> None:
    """Reject collinear or coincident point sets; ``q`` is (3, N), centred (test on the 3x3 scatter matrix)."""
    lam = np.linalg.eigvalsh(q @ q.T)
    if lam[1] <= COLLINEAR_TOL * max(lam[2], np.finfo(float).tiny):
        raise ValueError("points: all points are collinear (or coincident), so they do not determine a plane")


def _tls_weighted(q: np.ndarray, weights: np.ndarray) -> tuple[np.ndarray, float]:
    """Weighted TLS plane ``(normal, offset)`` of the points ``q`` ((3, N), roughly centred): minimises
    ``sum w_i (n . q_i + d)^2``.  The minimiser passes through the weighted centroid ``c``; its normal is the
    eigenvector of the scatter matrix ``sum w_i (q_i - c)(q_i - c)^T`` with the smallest eigenvalue (for 0/1
    weights the same plane as the SVD of the centred inliers).
    """
    k = weights.sum()
    c = np.einsum("ij,j->i", q, weights) / k
    scatter = (q * weights) @ q.T - k * np.outer(c, c)
    normal = np.linalg.eigh(scatter)[1][:, 0]
    return normal, -float(normal @ c)


def _dot(normal: np.ndarray, q: np.ndarray) -> np.ndarray:
    """``normal @ q`` for q of shape (3, N), elementwise (no multi-threaded BLAS call for a 3-vector)."""
    return normal[0] * q[0] + normal[1] * q[1] + normal[2] * q[2]


def _polish(q: np.ndarray, t: np.ndarray, normal: np.ndarray, offset: float) -> tuple[np.ndarray, float, np.ndarray]:
    """Local optimisation: refit by TLS on the inliers and reselect, while that gains inliers.

    Inliers are weighted by ``1 / t_i^2`` (inverse noise variance when ``t`` is proportional to the noise),
    which for one common threshold is the plain TLS fit of the inliers."""
    mask = np.abs(_dot(normal, q) + offset) <= t
    best = (normal, offset, mask, -1)
    for _ in range(LO_ROUNDS):
        if np.count_nonzero(mask) < 3:
            break
        normal, offset = _tls_weighted(q, mask.astype(float) if np.ndim(t) == 0 else mask / t ** 2)
        new = np.abs(_dot(normal, q) + offset) <= t
        count = int(np.count_nonzero(new))
        if count <= best[3]:  # no more points gained: the refits have settled
            break
        best = (normal, offset, new, count)
        mask = new
    return best[0], best[1], best[2]


def ransac_plane(points, threshold, *, seed: int = 0, probability: float = 0.999,
                 max_iterations: int = 10_000) -> PlaneResult:
    """The plane with most points within ``threshold`` (metres; a number or one per point) of it.

    Samples of three points are drawn with ``numpy.random.default_rng(seed)``; collinear samples are rejected.
    Batches of hypotheses (``FIRST_BATCH`` = 16, doubling up to ``BATCH`` = 64) are scored by one matrix product
    each, on a random subset of ``SUBSET`` points; the
    sampling stops after ``required_iterations(w, probability)`` samples, ``w`` the best inlier ratio so far
    (or after ``max_iterations``).  Of the ``FINALISTS`` best, the ``POLISHED`` best on different surfaces
    (``COS_SAME``) are refit by total least squares on their inliers among all points, with the inliers
    reselected while that gains points (local optimisation), and the one with most inliers wins.
    Same input and seed give the same result.
    """
    p = as_points(points)
    t = _thresholds(threshold, len(p), expand=False)
    if not 0 < probability < 1:
        raise ValueError(f"probability: need a number strictly between 0 and 1, got {probability!r}")
    if not (isinstance(max_iterations, (int, np.integer)) and max_iterations >= 1):
        raise ValueError(f"max_iterations: need a positive integer, got {max_iterations!r}")
    n = len(p)
    centre = np.ones(n) @ p / n
    q = np.subtract(p.T, centre[:, None], order="C")  # (3, N) rows contiguous, centred: planes are found for q, shifted back at the end
    rng = np.random.default_rng(seed)
    sub = rng.integers(0, n, size=SUBSET) if n > SUBSET else np.arange(n)  # with replacement: cheap, unbiased
    # scored in float32, homogeneous: |[n, d] . [q, 1]| <= t for a whole batch by one matrix product
    qs = np.vstack([q[:, sub], np.ones(len(sub))]).astype(np.float32)
    ts = np.float32(t) if np.ndim(t) == 0 else t[sub].astype(np.float32)
    ones = np.ones(len(sub), dtype=np.float32)
    top = np.empty((0, 4))
    top_counts = np.empty(0)
    drawn, needed = 0, float(max_iterations)
    while drawn < min(needed, max_iterations):
        k = min(FIRST_BATCH << min(drawn // FIRST_BATCH, 8), BATCH, max_iterations - drawn)  # 16, 32, 64, 64 ...
        idx = rng.integers(0, n, size=(3, k))
        drawn += k
        a = q[:, idx[0]]
        u, v = q[:, idx[1]] - a, q[:, idx[2]] - a
        normals = np.stack([u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]])
        length = np.sqrt(np.einsum("ij,ij->j", normals, normals))
        ok = length > 1e-6 * np.sqrt(np.einsum("ij,ij->j", u, u) * np.einsum("ij,ij->j", v, v))
        if not np.any(ok):
            continue
        normals = normals[:, ok] / length[ok]
        hyp = np.vstack([normals, -np.einsum("ij,ij->j", normals, a[:, ok])]).T  # (K, 4)
        d = hyp.astype(np.float32) @ qs
        np.abs(d, out=d)
        np.less_equal(d, ts, out=d)
        top = np.vstack([top, hyp])
        top_counts = np.concatenate([top_counts, d @ ones])
        keep = np.argsort(-top_counts, kind="stable")[:FINALISTS]
        top, top_counts = top[keep], top_counts[keep]
        needed = required_iterations(min(1.0, top_counts[0] / len(sub)), probability)
    if len(top_counts) == 0:
        _check_not_collinear(q)  # collinear data make every sample degenerate: say so
        raise ValueError("points: every sample drawn was degenerate (collinear); no plane hypothesis")
    polished, seen = [], []
    reach = 2 * float(np.median(t))
    for h in top:  # best first by their count on the subset
        if len(polished) == POLISHED:
            break
        if any(abs(h[:3] @ g[:3]) > COS_SAME and abs(h[3] - np.sign(h[:3] @ g[:3]) * g[3]) < reach for g in seen):
            continue  # the same surface as one already polished: local optimisation would end alike
        seen.append(h)
        polished.append(_polish(q, t, h[:3], float(h[3])))
    normal, offset, mask = max(polished, key=lambda r: np.count_nonzero(r[2]))  # first of equals
    return PlaneResult(Plane.through(centre - offset * normal, normal), mask, drawn)


# ---------------------------------------------------------------- several planes: the hallway

#: Two planes count as parallel when their normals are within this angle (degrees), perpendicular when
#: within this angle of 90 degrees.
ANGLE_TOL = 10.0
#: At most this many planes face each other in perpendicular pairs (three pairs: a box-shaped room).
MAX_COUNT = 6
#: Default inlier threshold of find_planes, in Kinect noise standard deviations at each point's depth.
HALLWAY_SIGMAS = 2.0


def _surfaces(p: np.ndarray, t: np.ndarray, planes: list[Plane]) -> list[tuple[Plane, np.ndarray]]:
    """Split the points among ``planes`` and grow each plane's band to its own roughness.

    A point belongs to the plane it is nearest to in units of that plane's band half-width, if within it.
    Each plane is refit by TLS weighted by ``1 / band_i^2`` on its points.  The band is ``max(t_i, 3 s)``, ``s = 1.4826 median |residual|`` over the plane's own points (the
    Gaussian standard deviation, estimated robustly because boxes touching a wall put strips of their faces
    into its band), so a surface rougher than the threshold allows keeps its rough points; each plane is
    refit by TLS on its points, until the split stops changing.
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
            if np.count_nonzero(own) >= 3:  # inverse-variance weighted TLS on its points
                c = np.ones(np.count_nonzero(own)) @ p[own] / np.count_nonzero(own)
                u = planes[k].distance(p[own]) / bands[k][own]  # Tukey biweight: strips crossing the band count less
                normal, offset = _tls_weighted(np.ascontiguousarray((p[own] - c).T), (1 - u ** 2) ** 2 / bands[k][own] ** 2)
                planes[k] = Plane.through(c - offset * normal, normal)
                s = 1.4826 * np.median(np.abs(planes[k].distance(p[own])))  # robust: clutter strips touch walls
                bands[k] = np.maximum(t, 3 * s)
    return [(pl, owner == k) for k, pl in enumerate(planes)]


def _tls(points: np.ndarray) -> Plane:
    c = np.ones(len(points)) @ points / len(points)
    normal, offset = _tls_weighted(np.ascontiguousarray((points - c).T), np.ones(len(points)))
    return Plane.through(c - offset * normal, normal)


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


def _partners(p, t, plane: Plane, min_support: int, peaks: int = 4) -> list[Plane]:
    """Planes parallel to ``plane`` where the points are densest across from it (the other side of a
    hallway): peaks of the count of points within ``t_i`` of the offset ``u_i = n . p_i`` (n turned inward),
    each polished like a RANSAC winner (TLS refit on its points and reselection).  ``p`` should hold only
    points not on surfaces perpendicular to ``plane`` (those cross every parallel slab)."""
    n = plane.normal if np.mean(plane.distance(p)) >= 0 else -plane.normal
    base = float(plane.offset if n is plane.normal else -plane.offset)
    u = p @ n + base  # distance from ``plane``, positive inside the cloud
    far = u > 4 * t
    order = np.argsort(u[far], kind="stable")
    us, ts = u[far][order], t[far][order]
    found = []
    alive = np.ones(len(us), dtype=bool)
    for _ in range(peaks):
        cum = np.concatenate([[0], np.cumsum(alive)])
        counts = cum[np.searchsorted(us, us + ts, side="right")] - cum[np.searchsorted(us, us - ts, side="left")]
        counts[~alive] = 0
        j = int(np.argmax(counts)) if len(counts) else 0
        if not len(counts) or counts[j] < min_support:
            break
        centre = np.ones(len(p)) @ p / len(p)
        q = np.ascontiguousarray((p - centre).T)
        normal, offset, _ = _polish(q, t, n, base - us[j] + float(n @ centre))
        found.append(Plane.through(centre - offset * normal, normal))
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
       each plane refit by TLS on its points (see ``_surfaces``); the masks do not overlap.

    ``threshold`` (metres, a number or one per point) defaults to ``noise_threshold(points, k=2)``, twice the
    Kinect depth noise at each point's depth, so it grows with range (1.2 cm at 2 m, 8 cm at 5 m): 2 rather
    than 3 standard deviations because far away a 3-sigma slab is thick enough to let a slightly tilted plane
    through a wall and a recessed door outscore the wall itself; rough surfaces widen their own band later.
    """
    p = as_points(points)
    _check_not_collinear(np.ascontiguousarray((p - p.mean(axis=0)).T))
    if not (isinstance(count, (int, np.integer)) and 1 <= count <= MAX_COUNT):
        raise ValueError(f"count: need an integer from 1 to {MAX_COUNT}, got {count!r}")
    t = noise_threshold(p, k=HALLWAY_SIGMAS) if threshold is None else _thresholds(threshold, len(p))
    if min_support is None:
        min_support = max(3, math.ceil(0.01 * len(p)))
    if not (isinstance(min_support, (int, np.integer)) and min_support >= 3):
        raise ValueError(f"min_support: need an integer >= 3, got {min_support!r}")
    if not (isinstance(max_candidates, (int, np.integer)) and max_candidates >= count):
        raise ValueError(f"max_candidates: need an integer >= count = {count}, got {max_candidates!r}")
    if len(p) < count * min_support:
        raise ValueError(f"count: {count} planes of {min_support} points each need more than {len(p)} points")
    rng = np.random.default_rng(seed)
    found = _candidates(p, t, min_support, max_candidates, rng)
    if len(found) < count:
        raise ValueError(f"count: found only {len(found)} planar patches of >= {min_support} points, "
                         f"fewer than count = {count}")
    on_found = np.array([np.abs(pl.distance(p)) <= t for pl, _ in found])
    for pl, it in list(found):  # complete the hallway: parallel surfaces across from each patch
        across = [k for k, (q, _) in enumerate(found[:len(on_found)]) if abs(q.normal @ pl.normal) < 0.5]
        pool = ~on_found[across].any(axis=0) if across else np.ones(len(p), dtype=bool)
        found += [(partner, it) for partner in _partners(p[pool], t[pool], pl, min_support, peaks=2)]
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
    if up.shape != (3,) or right.shape != (3,) or abs(up @ right) > 1e-6 * np.linalg.norm(up) * np.linalg.norm(right):
        raise ValueError("up, right: need two perpendicular 3-vectors")
    up, right = up / np.linalg.norm(up), right / np.linalg.norm(right)
    back = np.cross(right, up)  # toward the camera in a right-handed x right, y down, z forward frame
    names = []
    for pl in planes:
        if not isinstance(pl, Plane):
            raise ValueError(f"planes: need Plane objects, got {type(pl).__name__}")
        scores = [pl.normal @ up, pl.normal @ right, pl.normal @ back]
        k = int(np.argmax(np.abs(scores)))
        names.append([("floor", "ceiling"), ("left wall", "right wall"), ("far wall", "near wall")][k][int(scores[k] < 0)])
    return names
