"""Best polynomial approximation of a function on an interval [a, b].

- :func:`minimax` -- the best uniform (L-infinity) polynomial of a given degree, by the Remez exchange algorithm;
- :func:`least_squares` -- the best continuous L2 polynomial, by Legendre projection;
- :func:`discrete_least_squares` -- the weighted least-squares polynomial through equispaced samples (QR);
- :func:`sup_norm`, :func:`l2_norm` -- the two norms of a callable on [a, b] (from :mod:`helpers.norms`);
- :func:`l2_inner_product` -- the exact (sympy) inner product of two expressions on [a, b], quad where needed;
- :func:`polynomial_text`, :func:`power_coefficients` -- a result's polynomial in the power basis, as text.

Functions are *vectorised* callables, checked by :func:`helpers.norms.evaluate`: ``f(x)`` for a float ndarray
``x`` returns a real array of the same shape (a 0-d result is broadcast); anything else is a ``ValueError``.

Polynomials are returned as :mod:`numpy.polynomial` series with ``domain=[a, b]`` (Chebyshev for minimax,
Legendre for least squares), so they are evaluated in a well-conditioned basis at any degree.
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import Chebyshev, Legendre, Polynomial
from numpy.polynomial import chebyshev as C
from numpy.polynomial import legendre as L
from scipy import integrate, linalg

from helpers import checks
from helpers.norms import EPS, Function, chebyshev_grid, evaluate, interval, l2_norm, local_extrema, values
from helpers.norms import sup_norm  # noqa: F401  re-exported: helpers.approx is where the notebooks find the norms


# --------------------------------------------------------------------------------------------- input checks
#: The highest degrees the methods support (a higher degree is refused at once).  minimax: each Remez step solves a dense system of degree + 2
#: unknowns (O(n^3) work) and searches 16 (n + 2) grid points, so a step at degree 1000 already takes seconds
#: (degree 10**6 would need terabytes); least_squares: its Gauss-Legendre rules of up to 8 (2n + 8) points
#: cost O(points^3) each (about 40 s at degree 300), and the L2 error of a smooth f reaches its round-off
#: floor 4 (n + 2) eps max|f| at far lower degrees.
MAX_DEGREE = {"minimax": 1000, "least_squares": 200}


def _degree(degree: object, method: str) -> int:
    """``degree`` checked: an integer (TypeError) from 0 to MAX_DEGREE[method] (ValueError)."""
    return checks.integer(degree, "degree", minimum=0, maximum=MAX_DEGREE[method])


# ------------------------------------------------------------------------------------------------ minimax
@dataclass(frozen=True)
class Minimax:
    """The best uniform approximation p of degree <= n to f on [a, b].

    poly: p as a Chebyshev series with domain [a, b].
    error: max_{a<=x<=b} |f(x) - p(x)|, the L-infinity error (units of f), measured after convergence.
    points: n + 2 distinct increasing points where f - p takes the values +-error (to round-off) with
        strictly alternating, nonzero signs: the certificate of optimality by Chebyshev's equioscillation
        theorem, checked before it is returned.  EMPTY when no such certificate exists: when the error is at
        round-off level (f is a polynomial of degree n to working precision, and the signs of e are noise),
        or when f is discontinuous and the extremes are one-sided limits at a jump (no point attains them).
    iterations: the number of Remez steps taken (over all sampling grids).
    """

    poly: Chebyshev
    error: float
    points: np.ndarray
    iterations: int

    @property
    def certified(self) -> bool:
        """True when :attr:`points` holds an alternation certificate (n + 2 points)."""
        return len(self.points) == len(self.poly.coef) + 1


def _alternating(x: np.ndarray, e: np.ndarray, tiny: float) -> tuple[np.ndarray, np.ndarray]:
    """Collapse every run of consecutive same-sign values to its largest |e|, so that signs alternate.

    A value with |e| <= ``tiny`` is a zero of the error and counts with whichever sign alternates (this is
    what lets the exchange leave a reference that is symmetric like f, where the levelled error h is 0).
    """
    sign = np.sign(e)
    if np.all(np.abs(e) <= tiny):
        return x[:1], e[:1]
    first = int(np.flatnonzero(np.abs(e) > tiny)[0])
    sign[:first + 1] = sign[first] * (-1.0) ** np.arange(first, -1, -1)
    keep = [0]
    for i in range(1, len(x)):
        s = -sign[keep[-1]] if abs(e[i]) <= tiny else sign[i]
        sign[i] = s
        if s == sign[keep[-1]]:
            if abs(e[i]) > abs(e[keep[-1]]):
                keep[-1] = i
        else:
            keep.append(i)
    return x[keep], e[keep]


def _exchange(x: np.ndarray, e: np.ndarray, m: int, tiny: float) -> tuple[np.ndarray, np.ndarray]:
    """Choose ``m`` alternating extrema that contain the global max of |e| (multi-point exchange).

    After collapsing same-sign runs, surplus points are dropped smallest |e| first: an end point alone, an
    interior point together with its smaller neighbour (dropping two neighbours keeps the signs alternating),
    and, when one point too many is left, the smaller end.  The global maximum is never dropped, and the kept
    points need not be consecutive, so e.g. the global max and min of f can both enter a degree-0 reference.
    By de la Vallee Poussin's theorem the smallest kept |e| bounds the best error from below.  The points are
    held in a linked list and a heap, so that tens of thousands of extrema cost O(K log K), not O(K^2).
    """
    x, e = _alternating(x, e, tiny)
    if len(x) <= m:
        return x, e
    size = np.abs(e)
    top = int(np.argmax(size))
    guarded = np.where(np.arange(len(x)) == top, np.inf, size)
    k = len(x)
    before, after = list(range(-1, k - 1)), list(range(1, k)) + [-1]  # neighbours still kept; -1: none
    alive, ends, count = np.ones(k, bool), [0, k - 1], k
    heap = [(float(s), i) for i, s in enumerate(guarded)]
    heapq.heapify(heap)

    def drop(i: int) -> None:
        alive[i] = False
        p, q = before[i], after[i]
        if p >= 0:
            after[p] = q
        else:
            ends[0] = q
        if q >= 0:
            before[q] = p
        else:
            ends[1] = p

    while count > m:
        first, last = ends
        if count - m == 1:
            drop(first if (last == top or (size[first] <= size[last] and first != top)) else last)
            break
        _, i = heapq.heappop(heap)
        if alive[i]:
            pair = [i] if i in ends else [i, before[i] if guarded[before[i]] <= guarded[after[i]] else after[i]]
            for j in pair:
                drop(j)
            count -= len(pair)
    keep = np.flatnonzero(alive)
    return x[keep], e[keep]


_MAX_GRID = 2 ** 17 + 1  # the finest sampling grid minimax tries before giving up


def _certificate(err: Function, candidates: list[np.ndarray], m: int, norm: float, floor: float) -> np.ndarray:
    """The first candidate that is a valid alternation set (see :class:`Minimax`), else an empty array.

    Valid: ``m`` points of the window [-1, 1] at least 1e-12 apart, where e is nonzero, alternates in sign and
    has modulus ``norm`` to within 1e-9 norm + ``floor``.
    """
    if norm <= floor:
        return np.empty(0)
    for pts in candidates:
        if len(pts) != m or not np.all(np.diff(pts) > 1e-12):  # in the window [-1, 1]: neighbouring floats
            continue  # at a jump are one point (one-sided limits), not two
        e = err(pts)
        signs = np.sign(e)
        if np.all(signs != 0) and np.all(signs[1:] == -signs[:-1]) and \
                np.all(np.abs(np.abs(e) - norm) <= 1e-9 * norm + floor):
            return pts
    return np.empty(0)


def _top_alternation(x: np.ndarray, e: np.ndarray, norm: float, tol: float) -> np.ndarray:
    """The points, in order, of the longest sign-alternating run of extrema where |e| >= norm - tol (greedy:
    each such extremum whose sign differs from the last one taken).  n + 2 of them certify p (Chebyshev)."""
    picked, last = [], 0.0
    for xi, ei in zip(x, e):
        if abs(ei) >= norm - tol and np.sign(ei) != last:
            picked.append(xi)
            last = np.sign(ei)
    return np.array(picked)


def _extrema(err: Function, grid: np.ndarray, ref: np.ndarray, floor: float) -> tuple[np.ndarray, np.ndarray]:
    """All local extrema of ``err`` on the grid (see :func:`local_extrema`; maxima refined until flat to half the
    round-off floor), both endpoints always included (they may be zeros of e, see :func:`_alternating`)."""
    xs, es = local_extrema(err, np.union1d(grid, ref), floor / 2)
    xs, keep = np.unique(np.r_[xs, -1.0, 1.0], return_index=True)
    return xs, np.r_[es, values(err, np.r_[-1.0, 1.0])][keep]


def _new_reference(err: Function, grid: np.ndarray, ref: np.ndarray, level: float, m: int,
                   floor: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The extrema of e (:func:`_extrema`) and the exchange (:func:`_exchange`) over them: (xs, es, new reference).

    When they alternate fewer than m times and max |e| is not yet the level h (converged), they are sought
    again on grids 4 times finer (an early p can oscillate between grid points), up to 2^17 + 1 points; if
    still too few (e is flat, or 0, between them, as an early p for a narrow peak leaves it), the old reference
    joins them: e = +-h alternates on it by construction, so the merged set alternates at least m times.
    """
    for size in _grid_sizes(len(grid)):
        xs, es = _extrema(err, chebyshev_grid(-1, 1, size), ref, floor)
        new_ref, _ = _exchange(xs, es, m, floor)
        if len(new_ref) >= m or np.max(np.abs(es)) - level <= 1e-12 * np.max(np.abs(es)) + floor:
            return xs, es, new_ref
    merged, keep = np.unique(np.r_[xs, ref], return_index=True)
    return xs, es, _exchange(merged, np.r_[es, values(err, ref)][keep], m, floor)[0]


def _remez(fx: Function, n: int, grid: np.ndarray, ref: np.ndarray, floor: float,
           max_iterations: int) -> tuple[np.ndarray, float, list[np.ndarray], int]:
    """Remez steps on one sampling grid of [-1, 1] from the reference ``ref``, until converged.

    p = 0 is tried first: when f itself equioscillates at n + 2 points or more (sin(100x) has 64 extrema of
    modulus 1, so for every degree up to 62), 0 is the best approximation and any reference of n + 2 of those
    extrema would be ill-conditioned (p would fit their round-off and grow between them: the exchange cycles).
    After each step, p is accepted as soon as its error equioscillates at n + 2 points to round-off.

    Returns (Chebyshev coefficients, max |e| over the local extrema, candidate alternation sets, iterations).
    """
    m = n + 2
    signs = (-1.0) ** np.arange(m)
    xs, es = _extrema(fx, grid, ref, floor)
    norm = float(np.max(np.abs(es)))
    top = _top_alternation(xs, es, norm, 1e-12 * norm + floor)
    if len(top) >= m and norm > floor:
        return np.zeros(n + 1), norm, [top[:m]], 0
    for iteration in range(1, max_iterations + 1):
        solution = np.linalg.solve(np.column_stack([C.chebvander(ref, n), signs]), fx(ref))
        coef, level = solution[:-1], abs(solution[-1])
        err = lambda t: fx(t) - C.chebval(t, coef)  # noqa: E731
        xs, es, new_ref = _new_reference(err, grid, ref, level, m, floor)
        norm = float(np.max(np.abs(es)))
        if norm <= floor or norm - level <= 1e-12 * norm + floor:  # converged (or f is of degree n)
            return coef, norm, [new_ref, ref], iteration
        top = _top_alternation(xs, es, norm, 1e-12 * norm + floor)
        if len(top) >= m:  # e already equioscillates at n + 2 points or more: p is best (Chebyshev)
            return coef, norm, [top[:m], new_ref], iteration
        if len(new_ref) < m:  # only when p is wild (a singular reference): no exchange can continue
            raise RuntimeError(f"minimax: found only {len(new_ref)} alternating extrema of the error, need {m} "
                               f"(degree {n}), even on a grid of {_MAX_GRID} points")
        ref = new_ref
    raise RuntimeError(f"minimax: no convergence in {max_iterations} iterations (degree {n}): levelled error "
                       f"{level:.6g} vs max error {norm:.6g}")


def _grid_sizes(samples: int) -> list[int]:
    """The sampling grids minimax tries: ``samples`` points, then 4 times finer (each contains the last), up to
    :data:`_MAX_GRID` points."""
    return [4 ** k * (samples - 1) + 1 for k in range(10) if 4 ** k * (samples - 1) + 1 <= _MAX_GRID]


def _resolved(fx: Function, coef: np.ndarray, size: int, norm: float, floor: float) -> bool:
    """True when max |e| on the grid of ``size`` points (4 times finer than the last) is no larger than ``norm``
    (to 1e-10 norm + floor): the last grid found every extremum of e that the finer one sees."""
    err = lambda t: fx(t) - C.chebval(t, coef)  # noqa: E731
    _, es = local_extrema(err, chebyshev_grid(-1, 1, size), max(floor / (2 * len(coef) + 2), 1e-12 * norm))
    return norm <= floor or float(np.max(np.abs(es))) <= norm * (1 + 1e-10) + floor


def minimax(f: Function, a: float, b: float, degree: int, *, max_iterations: int = 100,
            samples: int | None = None) -> Minimax:
    """Best uniform polynomial approximation of degree <= ``degree`` to ``f`` on [a, b] (Remez exchange).

    Start from the *reference* of n + 2 Chebyshev extreme points; at each step solve the levelled system
    p(x_k) + (-1)^k h = f(x_k), k = 0..n+1, for the Chebyshev coefficients of p and the level h; locate all local
    extrema of e = f - p (endpoints and kinks included, see :func:`local_extrema`) on a grid of ``samples``
    Chebyshev points (default max(16 (n + 2), 1025)) and take as new reference n + 2 alternating extrema
    containing the global maximum (see :func:`_exchange`).  Stop when max|e| - |h| is at round-off level:
    below 1e-12 max|e| plus an absolute floor of 2 (n + 2) eps max|f| (units of f).  Each maximum of |e| is
    refined until flat to half that floor (finer is noise: e itself is uncertain at that level).

    Resolution check: after convergence, max|e| is measured again on a grid 4 times finer.  If it is larger
    (beyond 1e-10 max|e| + floor), the grid missed extrema of e (f oscillates faster than it resolves): the
    exchange continues on the finer grid, and so on up to 2^17 + 1 points; RuntimeError if even that grid
    does not reproduce its own maximum.  This is a check by sampling, not a proof: an f with features far below
    the finest grid's spacing can still escape it.

    When f shares the symmetry of the reference (f even with n even, or odd with n odd) the first level h is 0
    and the best error equioscillates at n + 3 points: zeros of e count with either sign in the exchange, and
    the surplus extremum is dropped, which breaks the symmetry.

    Raises ValueError for bad input, RuntimeError if the exchange does not converge or the grids cannot resolve f.
    """
    checks.function(f)
    a, b = interval(a, b)
    n = _degree(degree, "minimax")
    checks.integer(max_iterations, "max_iterations", minimum=1)
    m = n + 2
    samples = max(16 * m, 1025) if samples is None else \
        checks.integer(samples, "samples", minimum=2 * m, maximum=_MAX_GRID)  # 2 (degree + 2)
    to_x = lambda t: (a + b) / 2 + (b - a) / 2 * t  # noqa: E731  window [-1, 1] -> domain [a, b]
    fx = lambda t: values(f, to_x(t))  # noqa: E731
    sizes = _grid_sizes(samples)
    ref, total = chebyshev_grid(-1, 1, m), 0
    for size, finer in zip(sizes, sizes[1:] + [4 * (sizes[-1] - 1) + 1]):
        fnorm = float(np.max(np.abs(evaluate(f, to_x(chebyshev_grid(-1, 1, finer))))))  # checked once per grid
        floor = 2 * m * EPS * fnorm  # round-off level of e = f - p (measured: 1-10 eps max|f|)
        coef, norm, candidates, steps = _remez(fx, n, chebyshev_grid(-1, 1, size), ref, floor, max_iterations)
        total += steps
        if _resolved(fx, coef, finer, norm, floor):
            break
        ref = next((c for c in candidates if len(c) == m), ref)
    else:
        raise RuntimeError(f"minimax: max |f - p| on the finest grid ({sizes[-1]} points) is exceeded on one 4 "
                           f"times finer (degree {n}): f oscillates too fast for any grid minimax uses to resolve")
    points = _certificate(lambda t: fx(t) - C.chebval(t, coef), candidates, m, norm, floor)
    return Minimax(Chebyshev(coef, domain=[a, b]), norm, to_x(points), total)


# ------------------------------------------------------------------------------------------ least squares
@dataclass(frozen=True)
class LeastSquares:
    """The best continuous least-squares polynomial p of degree <= n to f on [a, b].

    poly: p as a Legendre series with domain [a, b]; its coefficients are the projections
        c_k = <f, P_k> / <P_k, P_k> onto the Legendre polynomials shifted to [a, b].
    error: the L2 error ||f - p||_2 = sqrt(integral_a^b (f - p)^2 dx) (units of f times sqrt(x)).
    """

    poly: Legendre
    error: float


def _gauss_moments(ft: Function, n: int, scale: float) -> tuple[np.ndarray | None, list]:
    """The Legendre moments integral_{-1}^{1} f(x(t)) P_k(t) dt, k = 0..n, by Gauss-Legendre rules of m and 2m
    points, m = max(64, 2n + 8), doubled until two agree to 1e-14 ``scale`` (None if they never do); and the
    last two rules as (nodes, weights, values of f)."""
    previous, rules = None, []
    for m in max(64, 2 * n + 8) * 2 ** np.arange(4):
        t, w = L.leggauss(int(m))
        rules.append((t, w, ft(t)))
        current = (L.legvander(t, n) * (w * rules[-1][2])[:, None]).sum(axis=0)
        if previous is not None and np.max(np.abs(current - previous)) <= 1e-14 * scale:
            return current, rules[-2:]
        previous = current
    return None, rules[-2:]


def _peaks(ft: Function) -> np.ndarray:
    """The interior local extrema of f(x(t)) on 2049 Chebyshev points of [-1, 1], where a narrow feature is."""
    t = local_extrema(ft, chebyshev_grid(-1, 1, 2049))[0]
    return t[(t > -1) & (t < 1)]


def least_squares(f: Function, a: float, b: float, degree: int) -> LeastSquares:
    """Continuous L2-best polynomial of degree <= ``degree`` to ``f`` on [a, b], by Legendre projection.

    With x = (a + b)/2 + (b - a)/2 t, c_k = (2k + 1)/2 integral_{-1}^{1} f(x(t)) P_k(t) dt for all k at once:
    by Gauss-Legendre quadrature once rules of N and 2N points agree to 1e-14 and the larger one also gives
    integral f^2 to 1e-10 of what adaptive quadrature gets when told where f peaks (smooth f, no feature
    narrower than the rule's spacing); else by adaptive vector quadrature (``scipy.integrate.quad_vec``), told
    the same peaks as break points, which resolves kinks and narrow features that 2049 samples see.

    The error ||f - p||_2 of a smooth f comes from the same two Gauss rules, ((b - a)/2 sum_i w_i e(t_i)^2)^(1/2),
    when they agree to the round-off of e (else, and for rough f, from :func:`l2_norm` told that round-off,
    ``noise`` = 4 (n + 2) eps max|f|).  Far below round-off (exp at degree 20, say) the computed error is the
    size of that round-off, not the true, smaller error.
    """
    checks.function(f)
    a, b = interval(a, b)
    n = _degree(degree, "least_squares")
    half, mid = (b - a) / 2, (a + b) / 2
    ft = lambda t: values(f, mid + half * np.asarray(t, dtype=float))  # noqa: E731
    scale = max(1.0, float(np.max(np.abs(evaluate(f, mid + half * chebyshev_grid(-1, 1, 2049))))))
    moments, rules = _gauss_moments(ft, n, scale)
    peaks = _peaks(ft)
    square = integrate.quad(lambda t: ft(t) ** 2, -1, 1, points=peaks if len(peaks) else None, epsrel=1e-12,
                            limit=1000 + 2 * len(peaks))[0]
    if moments is not None and abs(np.sum(rules[-1][1] * rules[-1][2] ** 2) - square) > 1e-10 * square:
        moments = None  # the rules agree, but miss a feature (a peak between their nodes)
    if moments is None:
        moments, _ = integrate.quad_vec(lambda t: ft(np.array([t]))[0] * L.legvander(np.array([t]), n)[0],
                                        -1.0, 1.0, epsabs=1e-14 * scale, epsrel=1e-13, norm="max", limit=2000,
                                        points=peaks if len(peaks) else None)
    coef = (2 * np.arange(n + 1) + 1.0) / 2 * moments
    poly = Legendre(coef, domain=[a, b])
    noise = 4 * (n + 2) * EPS * max(scale, float(np.max(np.abs(rules[-1][2]))))  # round-off of e = f - p
    squares = [half * float(np.sum(w * (v - L.legval(t, coef)) ** 2)) for t, w, v in rules]
    top = max(float(np.max(np.abs(v - L.legval(t, coef)))) for t, _, v in rules)
    if abs(squares[0] - squares[1]) <= 1e-10 * squares[1] + (b - a) * 2 * top * noise:
        return LeastSquares(poly, float(np.sqrt(squares[1])))
    return LeastSquares(poly, l2_norm(lambda x: values(f, x) - poly(x), a, b, noise=noise))


# ------------------------------------------------------------------------------------- discrete least squares
@dataclass(frozen=True)
class DiscreteLeastSquares:
    """The weighted least-squares polynomial p of degree <= n through equispaced samples of f on [a, b].

    poly: p as a Legendre series with domain [a, b].
    samples: the sample points x_i = a + i step, i = 0..N-1 (units of x).
    step: the actual spacing (b - a)/(N - 1) of the samples (units of x).
    weights: the weights w_i of the minimised sum_i w_i (f(x_i) - p(x_i))^2 (dimensionless).
    """

    poly: Legendre
    samples: np.ndarray
    step: float
    weights: np.ndarray


#: The most samples discrete_least_squares takes (its design matrix has samples x (degree + 1) floats).
MAX_SAMPLES = 10 ** 7


def discrete_least_squares(f: Function, a: float, b: float, degree: int, samples: int, *,
                           weights: str | np.ndarray = "equal") -> DiscreteLeastSquares:
    """Minimise sum_i w_i (f(x_i) - p(x_i))^2 over p of degree <= ``degree``, x_i equispaced on [a, b].

    ``samples`` points N (degree + 1 to MAX_SAMPLES), x_i = a + i (b - a)/(N - 1).  ``weights``: ``"equal"``
    (w_i = 1: the sum is (b - a)/step times a rectangle rule for the integral of (f - p)^2, with full weight on
    both ends; this is ``numpy.polynomial.Legendre.fit``), ``"trapezoid"`` (w_i = 1, ends 1/2: the trapezoid
    rule), or an array of N non-negative weights, at least degree + 1 of them positive.  The system
    sqrt(w_i) p(x_i) = sqrt(w_i) f(x_i) in the Legendre basis of [a, b] (well-conditioned at any degree) is
    solved by Householder QR with its rows in decreasing order of weight, which stays accurate when the weights
    span many orders of magnitude (an SVD with a cut-off would drop the light rows: Cox and Higham, 1999).
    """
    checks.function(f)
    a, b = interval(a, b)
    n = checks.integer(degree, "degree", minimum=0)
    samples = checks.integer(samples, "samples", minimum=max(n + 1, 2), maximum=MAX_SAMPLES)  # degree + 1
    x = np.linspace(a, b, samples)
    named = {"equal": np.ones(samples), "trapezoid": np.r_[0.5, np.ones(samples - 2), 0.5]}
    w = named[weights] if isinstance(weights, str) and weights in named else \
        checks.real_array(weights, "weights", ndim=1)  # another string: TypeError, "need real numbers"
    if w.shape != (samples,) or np.any(w < 0) or np.count_nonzero(w) < n + 1:
        raise ValueError(f"weights: need 'equal', 'trapezoid' or {samples} weights >= 0, at least {n + 1} of "
                         f"them positive, got {weights if isinstance(weights, str) else w.shape}")
    order = np.argsort(-w, kind="stable")
    root = np.sqrt(w[order])
    q, r = np.linalg.qr(root[:, None] * L.legvander((2 * x[order] - a - b) / (b - a), n))
    coef = linalg.solve_triangular(r, q.T @ (root * evaluate(f, x)[order]))
    return DiscreteLeastSquares(Legendre(coef, domain=[a, b]), x, (b - a) / (samples - 1), w)


# ------------------------------------------------------------------------------------ polynomials as text
def power_coefficients(poly, degree: int) -> np.ndarray:
    """The coefficients c_0..c_degree of ``poly`` (any numpy.polynomial series) in the power basis of x,
    zero-padded; ValueError when ``poly`` has a nonzero coefficient above ``degree``."""
    coef = np.asarray(poly.convert(kind=Polynomial).coef, dtype=float)
    if np.any(coef[checks.integer(degree, "degree", minimum=0) + 1:] != 0):
        raise ValueError(f"degree: the polynomial has degree {len(coef) - 1} > {degree}")
    return np.r_[coef, np.zeros(max(0, degree + 1 - len(coef)))][:degree + 1]


def polynomial_text(poly, digits: int = 4, var: str = "x", *, latex: bool = False) -> str:
    """The polynomial in the power basis as text, e.g. ``1.6002 x`` (``1.6002\\,x`` with ``latex``).

    Coefficients smaller than 1e-12 times the largest, or that round to 0, are dropped, so tiny round-off of
    either sign never changes the text (stable notebook output).
    """
    coef = np.asarray(poly.convert(kind=Polynomial).coef, dtype=float)
    scale = float(np.max(np.abs(coef))) if coef.size else 0.0
    space, power = (r"\,", "^{%d}") if latex else (" ", "^%d")
    terms = [(c, ("" if k == 0 else space + var + ("" if k == 1 else power % k))) for k, c in enumerate(coef)
             if abs(c) > 1e-12 * scale and round(c, digits) != 0]
    text = " ".join(f"{'-' if c < 0 else '+'} {abs(c):.{digits}f}{v}" for c, v in terms) or "0"
    return text[2:] if text.startswith("+ ") else "-" + text[2:] if text.startswith("- ") else text


def l2_inner_product(u: object, v: object, x: object, a: object, b: object) -> object:
    """<u, v> = integral_a^b u v dx of two sympy expressions in x: exact by sympy where it can integrate, else a
    sympy Float by ``scipy.integrate.quad`` (limit 200) on float(a), float(b)."""
    import sympy as sp

    value = sp.integrate(u * v, (x, a, b))
    if value.has(sp.Integral):
        value = sp.Float(integrate.quad(sp.lambdify(x, u * v), float(a), float(b), limit=200)[0])
    return value
