"""Robust plane fitting: RANSAC for the dominant plane of a point cloud.

:func:`ransac_plane` draws minimal samples of three points, scores many hypotheses per matrix product, stops
when the adaptive bound ``N = log(1 - p) / log(1 - w^3)`` is reached, and polishes the winner by total least
squares on its inliers (a local optimisation).  Several planes (a hallway) are found by :mod:`helpers.hallway`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import lapack

from helpers.planes import Plane, as_count, as_points, as_seed, as_thresholds, check_not_collinear

#: Hypotheses scored per matrix product (64 x 4 x 1024 stays under OpenBLAS's threading threshold: small
#: products run on one thread, so there is no wait for busy cores).
BATCH = 64
#: The first batch is smaller (the batches double up to BATCH): when most points are inliers it is enough.
FIRST_BATCH = 16
#: Hypotheses are first scored on a random subset of at most this many points ...
SUBSET = 1024
#: ... the best this many of them are kept ...
FINALISTS = 8
#: ... and the best this many of those on different surfaces are polished by local optimisation ...
POLISHED = 3
#: ... among those with at least this fraction of the leader's count on the subset (one far behind could only
#: win by crawling onto another surface during its polish) ...
RIVAL_FRACTION = 0.5
#: ... where a finalist is on the surface of one already polished if at least this fraction of its inliers
#: on the subset are that one's inliers too.
SHARED_FRACTION = 0.5
#: At most this many refit-and-reselect rounds in the local optimisation, which stops once at most this
#: fraction of the inliers changes side.
LO_ROUNDS = 8
SETTLED_FRACTION = 0.001
#: Largest RMS distance of the points from their centroid (metres): a guard against overflow in the
#: products of coordinates (a single point far away still drags the centroid and costs precision before that).
MAX_SPREAD = 1e30
#: Largest ratio of the largest to the smallest per-point threshold: beyond it the weights ``(t_min / t)^2``
#: would underflow to zero.
MAX_THRESHOLD_RATIO = 1e100

#: The rows y, z, x, y of a vector: the three 2x2 minors of a cross product are then slices of them.
_CYCLIC = np.array([1, 2, 0, 1])
_CYCLIC.flags.writeable = False
#: Ones for counting a batch's inliers on the subset by one matrix-vector product (a constant, read-only).
_ONES32 = np.ones(SUBSET, dtype=np.float32)
_ONES32.flags.writeable = False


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
    return _samples_needed(inlier_ratio ** sample_size, math.log(1 - probability))


def _samples_needed(good: float, log_miss: float) -> float:
    """``log(1-p) / log(1-g)`` (at least 1; ``inf`` for ``g = 0``) for the probability ``g`` that one sample
    is all inliers and ``log_miss = log(1-p)``: :func:`required_iterations` without its input checks, for the
    sampling loop."""
    if good == 0:
        return math.inf
    if good >= 1:
        return 1.0
    return max(1.0, log_miss / math.log1p(-good))


def _least_eigenvector(scatter: np.ndarray) -> np.ndarray:
    """Unit eigenvector of the symmetric 3x3 ``scatter`` with the smallest eigenvalue: LAPACK's symmetric
    eigensolver ``dsyevd`` (the one behind ``numpy.linalg.eigh``) called directly, without eigh's overhead."""
    _, vectors, info = lapack.dsyevd(scatter)
    return vectors[:, 0] if info == 0 else np.linalg.eigh(scatter)[1][:, 0]


def _plane_from_homogeneous_moments(moments: np.ndarray) -> np.ndarray:
    """The weighted TLS plane ``h = (n, d)`` (minimising ``sum w_i (n . q_i + d)^2``) from the 4x4 moments
    ``[[second, first], [first^T, k]]`` with ``k = sum w_i``, ``first = sum w_i q_i``, ``second = sum w_i q_i
    q_i^T``: it passes through the centroid ``c = first / k``, its normal is the eigenvector of the scatter
    ``second - k c c^T`` with the least eigenvalue (for 0/1 weights the SVD plane of the selected points)."""
    first, k = moments[:3, 3], moments[3, 3]
    h = np.empty(4)
    h[:3] = normal = _least_eigenvector(moments[:3, :3] - np.multiply.outer(first, first / k))
    h[3] = -float(normal @ first) / k
    return h


def _moments(qh: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The weighted 4x4 moments ``(qh * w) @ qh.T`` of the homogeneous points ``qh`` ((4, N)) for weights ``w``
    ((N,), boolean or float); the weighting row by row (numpy is slower broadcasting ``w`` over the rows)."""
    w = w.astype(float)
    weighted = np.empty(qh.shape)
    for row in range(len(qh)):
        np.multiply(qh[row], w, out=weighted[row])
    return weighted @ qh.T


def _centred(p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The homogeneous (4, N) points ``[p_i - c; 1]`` of the (N, 3) float ``p`` centred on their centroid
    ``c = ones @ p / N`` (for conditioning: the float32 scoring and the moments see coordinates of the size
    of the cloud, wherever it is), and ``c``.  This also checks the points: a NaN or an infinity anywhere
    makes the sum of squares ``|p - c|^2`` non-finite, and only then are the rows searched (ValueError naming
    the row); points whose RMS distance from their centroid exceeds ``MAX_SPREAD`` (metres), or whose sums
    overflow, are refused."""
    n = len(p)
    qh = np.empty((4, n))
    qh[3] = 1.0
    with np.errstate(invalid="ignore", over="ignore"):
        centre = np.ones(n) @ p / n
        np.subtract(p.T, centre[:, None], out=qh[:3])
        flat = qh[:3].reshape(-1)
        square = float(flat @ flat)
    if not math.isfinite(square) or square > n * MAX_SPREAD ** 2:
        as_points(p)  # ValueError naming a non-finite row
        raise ValueError(f"points: coordinates too large to fit (largest |value| {float(np.abs(p).max()):.3g}, "
                         f"their RMS distance from their centroid above {MAX_SPREAD:.0e} m or overflowing): "
                         f"give them in metres")
    return qh, centre


def _weights(t) -> np.ndarray | None:
    """Weights of the inliers in a refit: inverse noise variance ``(t_min / t_i)^2`` for per-point thresholds
    ``t`` (scaled to at most 1, which leaves the plane unchanged and cannot overflow), ``None`` for one.
    ValueError if the thresholds span more than ``MAX_THRESHOLD_RATIO`` (the weights would underflow)."""
    if not isinstance(t, np.ndarray):
        return None
    low, high = float(t.min()), float(t.max())
    if high > MAX_THRESHOLD_RATIO * low:
        raise ValueError(f"threshold: per-point thresholds from {low:.3g} to {high:.3g} m span more than a "
                         f"factor {MAX_THRESHOLD_RATIO:.0e}")
    return (low / t) ** 2


def _refine(qh: np.ndarray, t, weights, h: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """Local optimisation of the plane ``h = (n, d)`` on the homogeneous points ``qh`` ((4, N)): refit by TLS
    on the inliers ``|h . qh_i| <= t_i`` and reselect, until the inliers settle (change by at most 0.1 %) or stop
    gaining.  Returns ``(h, inliers, count)`` of the last refit that gained.

    ``weights`` (``None`` for all 1) weight the inliers in the fit.  The 4x4 moments of the inliers are formed
    once; after that only the points that changed side are added to or taken from them (a rank-few update),
    so each further round costs one distance pass over the points and a 3x3 eigenproblem."""
    d = h @ qh
    mask = np.abs(d, out=d) <= t
    count = int(np.count_nonzero(mask))
    moments = _moments(qh, mask if weights is None else mask * weights)
    best, best_count = (h, mask), -1
    for _ in range(LO_ROUNDS):
        if count < 3:
            break
        h = _plane_from_homogeneous_moments(moments)
        d = h @ qh
        new = np.abs(d, out=d) <= t
        changed = (new ^ mask).nonzero()[0]
        entering = new[changed]
        count += 2 * int(np.count_nonzero(entering)) - len(changed)
        if count <= best_count:  # no more points gained
            break
        best, best_count = (h, new), count
        if len(changed) <= SETTLED_FRACTION * count:  # settled
            break
        dw = np.where(entering, 1.0, -1.0)
        if weights is not None:
            dw *= weights[changed]
        qc = qh.take(changed, axis=1)
        moments += (qc * dw) @ qc.T
        mask = new
    return best[0], best[1], best_count


def local_optimisation(points, threshold, plane: Plane) -> PlaneResult:
    """Improve ``plane`` for ``points`` (N, 3): refit by TLS on its inliers (within ``threshold``, metres, a number
    or one per point) and reselect them, while that gains points (at most ``LO_ROUNDS`` rounds, see
    :func:`_refine`).  Per-point thresholds weight the inliers by ``1 / t_i^2`` (inverse noise variance when
    ``t`` is proportional to the noise); one common threshold gives the plain TLS fit of the inliers.  Returns
    a refit, never ``plane`` itself: the last one that gained points over the refit before it (the first refit
    always counts, even if it holds fewer points than ``plane``), with its inliers (``iterations`` = 0:
    nothing is sampled)."""
    p = as_points(points, check_finite=False)
    qh, centre = _centred(p)
    t = as_thresholds(threshold, len(p), expand=False)
    if not isinstance(plane, Plane):
        raise ValueError(f"plane: need a Plane, got {type(plane).__name__}")
    h = np.append(plane.normal, plane.offset + float(plane.normal @ centre))
    h, mask, _ = _refine(qh, t, _weights(t), h)
    return PlaneResult(Plane._unchecked(h[:3], float(h[3]) - float(h[:3] @ centre)), mask, 0)


def _indices(rng: np.random.Generator, n: int, size: int) -> np.ndarray:
    """``size`` random indices into ``n`` points: ``floor(u n)`` for ``u`` drawn uniform in [0, 1) by ``rng``
    (a few microseconds cheaper per call than ``rng.integers``, which matters on small clouds)."""
    return (rng.random(size) * n).astype(np.intp)


def _hypotheses(q: np.ndarray, samples: np.ndarray) -> np.ndarray:
    """The planes through the samples' points a, b, c as rows ``(n, d)``: the unit normal ``n`` along
    ``(b - a) x (c - a)`` and ``d = -n . a``, for the (3, N) points ``q`` and the (3, k) sample indices.
    Degenerate samples are left out: collinear or coincident points, where the sine of the angle at a is
    below 1e-6 (``|u x v|^2 <= 1e-12 |u|^2 |v|^2``)."""
    s = q.take(samples, axis=1)  # (3 coordinates, 3 corners a b c, k samples)
    uv = s[:, 1:] - s[:, :1]  # u = b - a, v = c - a
    r = uv.take(_CYCLIC, axis=0)  # coordinates y z x y: (u x v)_i = r_i(u) r_i+1(v) - r_i+1(u) r_i(v)
    normals = r[:3, 0] * r[1:, 1] - r[1:, 0] * r[:3, 1]
    square = (normals * normals).sum(axis=0)
    lengths = (uv * uv).sum(axis=0)  # |u|^2, |v|^2
    ok = square > 1e-12 * lengths[0] * lengths[1]
    if not ok.all():
        normals, square, s = normals[:, ok], square[ok], s[..., ok]
    normals /= np.sqrt(square)
    hyp = np.empty((len(square), 4))
    hyp[:, :3] = normals.T
    hyp[:, 3] = -(normals * s[:, 0]).sum(axis=0)
    return hyp


def _subset_refit(qsub: np.ndarray, wsub, h: np.ndarray, inliers: np.ndarray) -> np.ndarray:
    """The first, cheap local-optimisation step for the hypothesis ``h``: the TLS plane of its ``inliers``
    (float 0/1) among the subset ``qsub`` ((4, m) homogeneous, metres, float64), weighted by ``wsub`` (or
    ``None``: all 1); ``h`` itself if those are fewer than 3."""
    if inliers.sum() < 3:
        return h
    return _plane_from_homogeneous_moments(_moments(qsub, inliers if wsub is None else inliers * wsub))


def _sample(q: np.ndarray, qs: np.ndarray, ts, rng: np.random.Generator, samples: np.ndarray,
            probability: float, max_iterations: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """The sampling loop of :func:`ransac_plane`: hypotheses from three-point samples of the (3, N) points
    ``q`` (the first batch's sample indices given, the later ones drawn from ``rng``), scored a batch at a
    time on the float32 homogeneous subset ``qs`` ((4, m)) against the thresholds ``ts``, until
    ``required_iterations(w, probability)`` or ``max_iterations`` samples are drawn.  Returns the
    ``FINALISTS`` best hypotheses (rows ``(n, d)``, best first), their counts and their inliers on the subset
    (float32 0/1 rows, ``|h . qs_i| <= ts_i``), and the number of samples drawn; ``None`` for the first three
    if every sample was degenerate."""
    n, m = q.shape[1], qs.shape[1]
    ones = _ONES32[:m]
    top = top_counts = rows = None
    drawn, needed = 0, float(max_iterations)
    log_miss = math.log(1 - probability)
    while drawn < min(needed, max_iterations):
        if samples is None:
            k = min(FIRST_BATCH << min(drawn // FIRST_BATCH, 8), BATCH, max_iterations - drawn)  # 16, 32, 64 ...
            samples = _indices(rng, n, 3 * k).reshape(3, k)
        hyp = _hypotheses(q, samples)
        drawn, samples = drawn + samples.shape[1], None
        if not len(hyp):
            continue
        d = hyp.astype(np.float32) @ qs  # |[n, d] . [q, 1]| <= t for the whole batch by one product
        np.abs(d, out=d)
        np.less_equal(d, ts, out=d)  # 1 for an inlier, 0 else
        counts = d @ ones
        first = top is None
        if not first:
            hyp, counts = np.concatenate([top, hyp]), np.concatenate([top_counts, counts])
        keep = (-counts).argsort(kind="stable")[:FINALISTS]
        top, top_counts = hyp[keep], counts[keep]
        rows = d[keep] if first else None  # after one batch, the finalists' rows of its product
        needed = _samples_needed(min(1.0, float(top_counts[0]) / m) ** 3, log_miss)
    if top is not None and rows is None:  # several batches: their inliers anew, by one product
        rows = top.astype(np.float32) @ qs
        np.less_equal(np.abs(rows, out=rows), ts, out=rows)
    return top, top_counts, rows, drawn


def _polish(qh: np.ndarray, t, weights, sub: np.ndarray, qsub: np.ndarray, top: np.ndarray,
            top_counts: np.ndarray, inliers: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The polishing step of :func:`ransac_plane`: local optimisation of the leader among the finalists
    ``top`` and of up to ``POLISHED - 1`` rivals (at least ``RIVAL_FRACTION`` of its count on the subset,
    sharing less than ``SHARED_FRACTION`` of their subset ``inliers`` with each one polished before), each
    from its refit on the subset (``sub``: its indices, ``qsub``: its homogeneous points).  Returns the plane
    ``h`` and the inlier mask of the one with most inliers among all points ``qh``."""
    wsub = None if weights is None else weights[sub]
    counts = top_counts.tolist()
    rivals = [j for j in range(len(counts)) if counts[j] >= RIVAL_FRACTION * counts[0]]  # best first
    polished = []
    while rivals and len(polished) < POLISHED:
        j = rivals.pop(0)
        polished.append(_refine(qh, t, weights, _subset_refit(qsub, wsub, top[j], inliers[j])))
        if rivals and len(polished) < POLISHED:  # drop those on j's surface: mostly j's inliers
            shared = (inliers[rivals] @ inliers[j]).tolist()
            rivals = [i for i, c in zip(rivals, shared) if c < SHARED_FRACTION * counts[i]]
    h, mask, _ = max(polished, key=lambda r: r[2])  # first of equals
    return h, mask


def ransac_plane(points, threshold, *, seed: int = 0, probability: float = 0.999,
                 max_iterations: int = 10_000) -> PlaneResult:
    """The plane with most points within ``threshold`` (metres; a number or one per point) of it.

    Samples of three points are drawn with ``numpy.random.default_rng(seed)`` (index ``floor(u n)`` for ``u``
    uniform in [0, 1): cheaper than ``integers``, and within ``n 2^-53`` of uniform); collinear samples are
    rejected.
    Batches of hypotheses (``FIRST_BATCH`` = 16, doubling up to ``BATCH`` = 64) are scored by one matrix product
    each, on a random subset of ``SUBSET`` points; the sampling stops after ``required_iterations(w,
    probability)`` samples, ``w`` the best inlier ratio so far (or after ``max_iterations``).

    Of the ``FINALISTS`` best, at most ``POLISHED`` are polished: the leader, and the next best with at least
    ``RIVAL_FRACTION`` of its count that share less than ``SHARED_FRACTION`` of their subset inliers with each
    one polished before (another surface).  Each is refit by total least squares on its inliers in the subset,
    then on its inliers among all points, with the inliers reselected while that gains points (local
    optimisation, weighted by ``1 / t_i^2`` for per-point thresholds, see :func:`local_optimisation`), and
    the one with most inliers wins.

    The result is the plain, unweighted TLS plane of an inlier set, the winner's inliers reselected from it:
    the local optimisation's last refit for one common threshold, and one more unweighted refit for per-point
    thresholds.  That plane is :func:`helpers.planes.fit_plane`'s (the least eigenvector of the inliers' 3x3
    scatter matrix is the SVD's least right singular vector of the centred inliers; the 3x3 eigenproblem is
    the cheaper way to it), and its inliers are exactly the points within the threshold of it.  Same input
    and seed give the same result (the hypotheses are scored in float32; a point within float32 rounding of
    the threshold may count either way on another machine, the final inliers are selected in float64).
    """
    p = as_points(points, check_finite=False)
    n = len(p)
    t = as_thresholds(threshold, n, expand=False)
    seed = as_seed(seed)
    if not 0 < probability < 1:
        raise ValueError(f"probability: need a number strictly between 0 and 1, got {probability!r}")
    max_iterations = as_count(max_iterations, "max_iterations")
    weights = _weights(t)
    qh, centre = _centred(p)  # (4, N): the distance of every point to a plane h = (n, d) is h @ qh
    rng = np.random.Generator(np.random.PCG64(seed))  # numpy.random.default_rng(seed), minus its overhead
    k = min(FIRST_BATCH, max_iterations)
    # one draw for the scoring subset (with replacement: cheap, unbiased) and the first batch's samples
    draws = _indices(rng, n, (SUBSET if n > SUBSET else 0) + 3 * k)
    sub = draws[:SUBSET] if n > SUBSET else np.arange(n)
    qsub = qh.take(sub, axis=1)
    qs = qsub.astype(np.float32)
    with np.errstate(over="ignore"):  # a threshold beyond float32's range is infinite there: all inliers
        ts = t[sub].astype(np.float32) if isinstance(t, np.ndarray) else np.float32(t)
    first = draws[len(draws) - 3 * k:].reshape(3, k)
    top, top_counts, inliers, drawn = _sample(qh[:3], qs, ts, rng, first, probability, max_iterations)
    if top is None:
        check_not_collinear(p)  # collinear data make every sample degenerate: say so
        raise ValueError(f"points: every one of the {drawn} samples drawn was degenerate (collinear or repeated "
                         f"points); no plane hypothesis (max_iterations: draw more)")
    h, mask = _polish(qh, t, weights, sub, qsub, top, top_counts, inliers)
    if isinstance(t, np.ndarray) and np.count_nonzero(mask) >= 3:  # the last refit unweighted, then reselect
        h = _plane_from_homogeneous_moments(_moments(qh, mask))
        d = h @ qh
        mask = np.abs(d, out=d) <= t
    return PlaneResult(Plane._unchecked(h[:3], float(h[3]) - float(h[:3] @ centre)), mask, drawn)
