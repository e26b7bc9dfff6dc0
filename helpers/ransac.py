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
#: ... and the best this many of those on different surfaces are polished by local optimisation.
POLISHED = 3
#: Two hypotheses are on the same surface if their normals are within 5 degrees and their offsets within
#: twice the (median) threshold.
COS_SAME = math.cos(math.radians(5.0))
#: At most this many refit-and-reselect rounds in the local optimisation.
LO_ROUNDS = 8


#: The Levi-Civita symbol: ``(u x v)_i = eps_ijk u_j v_k``.
_LEVI_CIVITA = np.zeros((3, 3, 3))
_LEVI_CIVITA[0, 1, 2] = _LEVI_CIVITA[1, 2, 0] = _LEVI_CIVITA[2, 0, 1] = 1.0
_LEVI_CIVITA[0, 2, 1] = _LEVI_CIVITA[2, 1, 0] = _LEVI_CIVITA[1, 0, 2] = -1.0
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
    good = inlier_ratio ** sample_size
    if good == 0:
        return math.inf
    if good >= 1:
        return 1.0
    return max(1.0, math.log(1 - probability) / math.log1p(-good))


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
    first = moments[:3, 3]
    c = first / moments[3, 3]
    h = np.empty(4)
    h[:3] = normal = _least_eigenvector(moments[:3, :3] - first[:, None] * c)
    h[3] = -float(normal @ c)
    return h


def _homogeneous(q: np.ndarray) -> np.ndarray:
    """The (4, N) array ``[q; 1]`` of the (3, N) points ``q``: then ``h @ qh`` is ``n . q_i + d`` for a plane
    ``h = (n, d)``, and ``(qh * w) @ qh.T`` holds all the moments ``[[sum w q q^T, sum w q], [., sum w]]``."""
    qh = np.empty((4, q.shape[1]))
    qh[:3] = q
    qh[3] = 1.0
    return qh


def _moments(qh: np.ndarray, w: np.ndarray) -> np.ndarray:
    """The weighted 4x4 moments ``(qh * w) @ qh.T`` of the homogeneous points ``qh`` ((4, N)) for weights ``w``
    ((N,), boolean or float); the weighting row by row (numpy is slower broadcasting ``w`` over the rows)."""
    w = w.astype(float)
    weighted = np.empty(qh.shape)
    for row in range(len(qh)):
        np.multiply(qh[row], w, out=weighted[row])
    return weighted @ qh.T


def _checked_centroid(p: np.ndarray) -> np.ndarray:
    """The centroid ``ones @ p / N`` of the (N, 3) float ``points``, which also checks they are finite: a NaN
    or an infinity anywhere makes its column's sum non-finite, and only then are the rows searched (ValueError
    naming the row; finite points whose sum overflows are refused too, as no plane can be fitted to them)."""
    with np.errstate(invalid="ignore", over="ignore"):
        centre = np.ones(len(p)) @ p / len(p)
    if not np.isfinite(centre).all():
        as_points(p)
        raise ValueError(f"points: coordinates too large to fit (their sum overflows; largest |value| "
                         f"{float(np.abs(p).max()):.3g}): give them in metres")
    return centre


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
        if len(changed) <= 0.001 * count:  # settled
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
    the last refit that gained, with its inliers (``iterations`` = 0: nothing is sampled)."""
    p = as_points(points, check_finite=False)
    centre = _checked_centroid(p)  # centred for conditioning
    t = as_thresholds(threshold, len(p), expand=False)
    if not isinstance(plane, Plane):
        raise ValueError(f"plane: need a Plane, got {type(plane).__name__}")
    weights = 1.0 / t ** 2 if isinstance(t, np.ndarray) else None
    h = np.append(plane.normal, plane.offset + float(plane.normal @ centre))
    h, mask, _ = _refine(_homogeneous((p - centre).T), t, weights, h)
    return PlaneResult(Plane._unchecked(h[:3], float(h[3]) - float(h[:3] @ centre)), mask, 0)


def ransac_plane(points, threshold, *, seed: int = 0, probability: float = 0.999,
                 max_iterations: int = 10_000) -> PlaneResult:
    """The plane with most points within ``threshold`` (metres; a number or one per point) of it.

    Samples of three points are drawn with ``numpy.random.default_rng(seed)``; collinear samples are rejected.
    Batches of hypotheses (``FIRST_BATCH`` = 16, doubling up to ``BATCH`` = 64) are scored by one matrix product
    each, on a random subset of ``SUBSET`` points; the
    sampling stops after ``required_iterations(w, probability)`` samples, ``w`` the best inlier ratio so far
    (or after ``max_iterations``).  Of the ``FINALISTS`` best, the ``POLISHED`` best on different surfaces
    (``COS_SAME``) are refit by total least squares on their inliers among all points, with the inliers
    reselected while that gains points (local optimisation, weighted by ``1 / t_i^2`` for per-point
    thresholds, see :func:`local_optimisation`), and the one with most inliers wins.  The result is the plain,
    unweighted TLS plane of an inlier set, the winner's inliers reselected from it: the local optimisation's
    last refit for one common threshold, and one more unweighted refit for per-point thresholds.  That plane is
    :func:`helpers.planes.fit_plane`'s (the least eigenvector of the inliers' 3x3 scatter matrix is the SVD's
    least right singular vector of the centred inliers; the 3x3 eigenproblem is the cheaper way to it), and its
    inliers are exactly the points within the threshold of it.  Same input and seed give the same result (the hypotheses
    are scored in float32; a point within float32 rounding of the threshold may count either way on another
    machine, the final inliers are selected in float64).
    """
    p = as_points(points, check_finite=False)
    n = len(p)
    centre = _checked_centroid(p)
    t = as_thresholds(threshold, n, expand=False)
    seed = as_seed(seed)
    if not 0 < probability < 1:
        raise ValueError(f"probability: need a number strictly between 0 and 1, got {probability!r}")
    max_iterations = as_count(max_iterations, "max_iterations")
    # homogeneous, (4, N), rows contiguous, centred (shifted back at the end): the distance of every point to
    # a plane h = (n, d) is one product h @ qh
    qh = np.empty((4, n))
    q = qh[:3]
    np.subtract(p.T, centre[:, None], out=q)
    qh[3] = 1.0
    rng = np.random.Generator(np.random.PCG64(seed))  # numpy.random.default_rng(seed), minus its overhead
    k = min(FIRST_BATCH, max_iterations)
    # one draw for the scoring subset (with replacement: cheap, unbiased) and the first batch's samples
    draws = rng.integers(0, n, size=(SUBSET if n > SUBSET else 0) + 3 * k)
    sub = draws[:SUBSET] if n > SUBSET else np.arange(n)
    samples = draws[len(draws) - 3 * k:].reshape(3, k)
    # scored in float32, homogeneous: |[n, d] . [q, 1]| <= t for a whole batch by one matrix product
    qs = qh.take(sub, axis=1).astype(np.float32)
    ts = t[sub].astype(np.float32) if isinstance(t, np.ndarray) else np.float32(t)
    ones = _ONES32[:len(sub)]
    top = top_counts = None
    drawn, needed = 0, float(max_iterations)
    log_miss = math.log(1 - probability)  # needed = log(1 - p) / log(1 - w^3), as in required_iterations
    while drawn < min(needed, max_iterations):
        if samples is None:
            k = min(FIRST_BATCH << min(drawn // FIRST_BATCH, 8), BATCH, max_iterations - drawn)  # 16, 32, 64 ...
            samples = rng.integers(0, n, size=(3, k))
        s = q.take(samples, axis=1)  # (3 coordinates, 3 corners a b c, k samples)
        drawn, samples = drawn + k, None
        uv = s[:, 1:] - s[:, :1]  # u = b - a, v = c - a
        normals = np.einsum("ijk,jn,kn->in", _LEVI_CIVITA, uv[:, 0], uv[:, 1])  # u x v
        square = np.einsum("ij,ij->j", normals, normals)
        lengths = np.einsum("ijk,ijk->jk", uv, uv)  # |u|^2, |v|^2
        ok = square > 1e-12 * lengths[0] * lengths[1]  # sine of the angle at a > 1e-6
        a = s[:, 0]
        if not ok.all():
            if not ok.any():
                continue
            normals, square, a = normals[:, ok], square[ok], a[:, ok]
        normals /= np.sqrt(square)
        hyp = np.empty((len(square), 4))  # rows (n, d) with |n| = 1
        hyp[:, :3] = normals.T
        hyp[:, 3] = -np.einsum("ij,ij->j", normals, a)
        d = hyp.astype(np.float32) @ qs
        np.abs(d, out=d)
        np.less_equal(d, ts, out=d)
        counts = d @ ones
        if top is not None:
            hyp, counts = np.concatenate([top, hyp]), np.concatenate([top_counts, counts])
        keep = (-counts).argsort(kind="stable")[:FINALISTS]
        top, top_counts = hyp[keep], counts[keep]
        w3 = min(1.0, float(top_counts[0]) / len(sub)) ** 3
        needed = math.inf if w3 == 0 else 1.0 if w3 >= 1 else max(1.0, log_miss / math.log1p(-w3))
    if top is None:
        check_not_collinear(p)  # collinear data make every sample degenerate: say so
        raise ValueError("points: every sample drawn was degenerate (collinear); no plane hypothesis")
    weights = 1.0 / t ** 2 if isinstance(t, np.ndarray) else None
    polished = []
    reach = 2 * (float(np.median(t)) if isinstance(t, np.ndarray) else t)
    left = top  # best first by their count on the subset
    while len(left) and len(polished) < POLISHED:
        h = left[0]
        polished.append(_refine(qh, t, weights, h))
        if len(polished) == POLISHED:
            break
        cos = left[:, :3] @ h[:3]  # the same surface as h: local optimisation would end alike
        left = left[~((np.abs(cos) > COS_SAME) & (np.abs(left[:, 3] - np.sign(cos) * h[3]) < reach))]
    h, mask, _ = max(polished, key=lambda r: r[2])  # first of equals
    if weights is not None and np.count_nonzero(mask) >= 3:  # the final refit is unweighted TLS, then reselect
        h = _plane_from_homogeneous_moments(_moments(qh, mask))
        d = h @ qh
        mask = np.abs(d, out=d) <= t
    return PlaneResult(Plane._unchecked(h[:3], float(h[3]) - float(h[:3] @ centre)), mask, drawn)
