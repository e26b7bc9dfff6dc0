"""RANSAC for the dominant plane of a point cloud, with local optimisation (LO-RANSAC).  The points are not
centred on a common origin, so a glitch row far away is an outlier like any other; the sizes below were chosen
by measurement (``bench/README.md``).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from helpers import checks
from helpers.pointcloud.planes import Plane, as_points, as_thresholds, tls_normal, tls_plane

#: Hypotheses in the first batch; each further batch is twice as large, up to BATCH.
FIRST_BATCH = 16
BATCH = 128
#: The local optimisation stops when a refit wins no more points, or after MAX_ROUNDS refits.
MAX_ROUNDS = 20
#: Hypotheses are scored on a random sample of this many points (drawn once per call, with replacement).
SCORED = 1024
#: At most this many distances per matrix product (small products run on one BLAS thread: bench/README.md).
SLAB = 1 << 16


@dataclass(frozen=True, eq=False)
class PlaneResult:
    """A ``plane`` found in a cloud, its boolean ``inliers`` mask, the three-point samples drawn (``iterations``) and
    those :func:`required_iterations` asked for (``required``, 0 if none)."""

    plane: Plane
    inliers: np.ndarray
    iterations: int
    required: float = 0.0

    @property
    def capped(self) -> bool:
        """Whether ``max_iterations`` stopped the sampling before the bound was met."""
        return self.iterations < self.required

    @property
    def count(self) -> int:
        """Number of inliers."""
        return int(np.count_nonzero(self.inliers))


def required_iterations(inlier_ratio: float, probability: float = 0.999, sample_size: int = 3) -> float:
    """Samples needed so that with ``probability`` p at least one is all inliers: ``log(1-p) / log(1-w^s)`` for
    the inlier ratio ``w`` and sample size ``s`` (3 for a plane); ``inf`` when ``w = 0``, 1 when ``w = 1``."""
    w = checks.in_range(inlier_ratio, "inlier_ratio", 0, 1)
    s = checks.integer(sample_size, "sample_size", minimum=1)
    return _required(w ** s, checks.in_range(probability, "probability", 0, 1, low_open=True, high_open=True))


def _required(good: float, p: float) -> float:
    if good == 0:
        return math.inf
    return 1.0 if good >= 1 else max(1.0, math.log(1 - p) / math.log1p(-good))


def _hypotheses(q: np.ndarray, samples: np.ndarray) -> np.ndarray:
    """Rows ``(n, d)``: the plane through each sample (k, 3) of ``q`` (3, N), ``n`` along ``(b - a) x (c - a)``;
    degenerate samples (``|u x v| <= 1e-6 |u| |v|``) left out."""
    a, b, c = (q[:, corner] for corner in samples.T)  # (3, k) each
    u, v = b - a, c - a
    with np.errstate(over="ignore", invalid="ignore"):  # a glitch row far away: an inf here is skipped
        normal = np.array([u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]])
        square = (normal * normal).sum(axis=0)
        ok = square > 1e-12 * (u * u).sum(axis=0) * (v * v).sum(axis=0)
    normal = normal[:, ok] / np.sqrt(square[ok])
    return np.vstack([normal, -(normal * a[:, ok]).sum(axis=0)]).T


def _distances(h: np.ndarray, qh: np.ndarray) -> np.ndarray:
    """``|h @ qh|`` for planes ``h`` (k, 4) or (4,) and homogeneous points ``qh`` (4, N), SLAB values at a time."""
    d = np.empty(h.shape[:-1] + qh.shape[1:])
    step = max(1, SLAB // len(h)) if h.ndim == 2 else SLAB // 32
    for i in range(0, qh.shape[1], step):
        np.matmul(h, qh[:, i:i + step], out=d[..., i:i + step])
    return np.abs(d, out=d)


def _optimise(qh: np.ndarray, t, h: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Refit ``h = (n, d)`` by TLS on its inliers ``mask`` (weights ``(t_min / t_i)^2``, the inverse noise
    variance, for per-point thresholds) and reselect them, while the count grows."""
    weights = None if np.ndim(t) == 0 else (t.min() / t) ** 2
    count = np.count_nonzero(mask)
    for _ in range(MAX_ROUNDS):
        if count < 3:
            break
        c, normal, flat = tls_normal(qh[:3].compress(mask, axis=1).T,
                                     None if weights is None else weights[mask] / weights[mask].max())
        if not flat:  # the inliers are collinear: nothing to refit
            break
        refit = np.append(normal, -normal @ c)
        new = _distances(refit, qh) <= t
        new_count = np.count_nonzero(new)
        if new_count < count:
            break
        grew = new_count > count
        h, mask, count = refit, new, new_count
        if not grew:  # points at the band's edge may still swap in and out
            break
    return h, mask


def homogeneous(p: np.ndarray) -> np.ndarray:
    """The checked (N, 3) points as homogeneous columns ``(p, 1)``, (4, N)."""
    qh = np.empty((4, len(p)))
    qh[:3], qh[3] = p.T, 1.0
    return qh


def local_optimisation(points, threshold, plane: Plane) -> PlaneResult:
    """Improve ``plane``: refit it by TLS on its inliers (within ``threshold``, metres, one or one per point, then
    weighted by ``1 / t_i^2``), reselect, and repeat while the count grows (``iterations`` = 0)."""
    qh = homogeneous(as_points(points))
    t = as_thresholds(threshold, qh.shape[1])
    h = np.append(checks.instance(plane, Plane, "plane", "a Plane").normal, plane.offset)
    h, mask = _optimise(qh, t, h, _distances(h, qh) <= t)
    return PlaneResult(Plane(h[:3], h[3]), mask, 0)


def ransac_plane(points, threshold, *, seed: int = 0, probability: float = 0.999,
                 max_iterations: int = 10_000) -> PlaneResult:
    """The plane with most points within ``threshold`` (metres; one or one per point) of it.

    Batches of samples (FIRST_BATCH, doubling up to BATCH; ``default_rng(seed)``) are scored at once on SCORED
    points drawn once; each batch's best is polished by :func:`local_optimisation` on all the points, and the
    best polished plane wins.  Sampling stops after ``required_iterations(w, probability)`` samples, ``w`` the
    best inlier ratio so far, or at ``max_iterations`` with a RuntimeWarning (the result is ``capped``).
    """
    p = as_points(points)
    t = as_thresholds(threshold, len(p))
    rng = np.random.default_rng(checks.seed(seed))
    probability = checks.in_range(probability, "probability", 0, 1, low_open=True, high_open=True)
    max_iterations = checks.integer(max_iterations, "max_iterations", minimum=1)
    result = search(homogeneous(p), t, rng, probability, max_iterations)
    if result is None:
        tls_plane(p)  # collinear data make every sample degenerate: say so
        raise ValueError(f"points: all {max_iterations} samples drawn were degenerate (repeated points); "
                         "no plane hypothesis (max_iterations: draw more)")
    if result.capped:
        warnings.warn(f"ransac_plane: stopped at max_iterations = {max_iterations} samples, but for "
                      f"probability {probability} the bound asks for {result.required:,.0f} at the best plane's "
                      f"inlier ratio {result.count / len(p):.3g}; the plane may be wrong (raise max_iterations)",
                      RuntimeWarning, stacklevel=2)
    return result


def search(qh: np.ndarray, t, rng: np.random.Generator, probability: float,
           max_iterations: int) -> PlaneResult | None:
    """:func:`ransac_plane` on checked homogeneous points ``qh`` (4, N) and thresholds ``t``, without the
    warning; None if every sample was degenerate."""
    n = qh.shape[1]
    qs, ts = qh, t  # the points hypotheses are scored on: all of them, or a random sample of SCORED
    if n > SCORED:
        scored = rng.integers(0, n, SCORED)
        qs, ts = qh.take(scored, axis=1), (t if np.ndim(t) == 0 else t[scored])
    best, best_count, drawn, needed, size = None, -1, 0, math.inf, FIRST_BATCH
    while drawn < min(needed, max_iterations):
        k = min(size, BATCH, max_iterations - drawn)
        hyp = _hypotheses(qh[:3], rng.integers(0, n, size=(k, 3)))
        drawn, size = drawn + k, 2 * size
        if not len(hyp):
            continue
        within = _distances(hyp, qs) <= ts  # (k, scored points): the points each hypothesis explains
        top = np.argmax(within.sum(axis=1))  # the batch's best hypothesis, and its inliers in the whole cloud
        h, mask = hyp[top], (within[top] if qs is qh else _distances(hyp[top], qh) <= t)
        h, mask = _optimise(qh, t, h, mask)
        count = int(np.count_nonzero(mask))
        if count > best_count:
            best, best_count = (h, mask), count
            needed = _required((best_count / n) ** 3, probability)
    if best is None:
        return None
    return PlaneResult(Plane(best[0][:3], best[0][3]), best[1], drawn, needed)
