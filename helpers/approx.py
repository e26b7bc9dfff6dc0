"""Best polynomial approximation of a vectorised callable f on [a, b]: uniform (:func:`minimax`, Remez exchange),
continuous least squares (:func:`least_squares`, Legendre projection) and discrete least squares through equispaced
samples (:func:`discrete_least_squares`); polynomials are numpy series with ``domain=[a, b]``."""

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

#: The highest degrees refused at once as unable to finish: a Remez step costs O(n^3) and a search of 16 (n + 2)
#: points; least_squares takes about 15 s at degree 200, its integrand being n + 1 Legendre polynomials.
MAX_DEGREE = {"minimax": 1000, "least_squares": 200}


@dataclass(frozen=True)
class Minimax:
    """The best uniform approximation ``poly`` (a Chebyshev series) of degree <= n to f on [a, b], its ``error``
    max |f - p| (units of f), the Remez ``iterations`` and ``points``: all the increasing points, n + 2 or more, where
    f - p = +-error with alternating signs (Chebyshev's certificate), or none when the error is at round-off level or
    its extremes are one-sided limits at a jump."""

    poly: Chebyshev
    error: float
    points: np.ndarray
    iterations: int


def _alternating(x: np.ndarray, e: np.ndarray, tiny: float) -> tuple[np.ndarray, np.ndarray]:
    """Collapse every run of consecutive same-sign values to its largest |e|, so that signs alternate; a zero
    (|e| <= ``tiny``) takes whichever sign alternates, so that a reference as symmetric as f (level 0) is left."""
    sign = np.sign(e)
    if np.all(np.abs(e) <= tiny):
        return x[:1], e[:1]
    first = int(np.flatnonzero(np.abs(e) > tiny)[0])
    sign[0] = sign[first] * (-1.0) ** first
    keep = [0]
    for i in range(1, len(x)):
        sign[i] = -sign[keep[-1]] if abs(e[i]) <= tiny else sign[i]
        if sign[i] != sign[keep[-1]]:
            keep.append(i)
        elif abs(e[i]) > abs(e[keep[-1]]):
            keep[-1] = i
    return x[keep], e[keep]


def _exchange(x: np.ndarray, e: np.ndarray, m: int, tiny: float) -> tuple[np.ndarray, np.ndarray]:
    """``m`` alternating extrema holding the global max of |e|: the others dropped smallest |e| first, an end alone,
    an interior one with its smaller neighbour (signs keep alternating), the smaller end when one too many is left.
    A linked list and a heap make K extrema cost O(K log K)."""
    x, e = _alternating(x, e, tiny)
    k = len(x)
    if k <= m:
        return x, e
    guarded = np.r_[np.inf, np.abs(e), np.inf]  # nodes 1..k between two sentinels, which are never dropped
    guarded[1 + int(np.argmax(np.abs(e)))] = np.inf  # nor is the global maximum
    before, after = list(range(-1, k + 1)), list(range(1, k + 3))  # the neighbours still kept
    alive, count = np.ones(k + 2, bool), k
    heap = [(float(guarded[i]), i) for i in range(1, k + 1)]
    heapq.heapify(heap)

    def drop(i: int) -> None:
        alive[i] = False
        p, q = before[i], after[i]
        after[p], before[q] = q, p

    while count > m:
        first, last = after[0], before[k + 1]
        if count - m == 1:
            drop(first if guarded[first] <= guarded[last] else last)
            break
        _, i = heapq.heappop(heap)
        if alive[i]:
            p, q = before[i], after[i]
            pair = [i] if i in (first, last) else [i, p if guarded[p] <= guarded[q] else q]
            for j in pair:
                drop(j)
            count -= len(pair)
    keep = np.flatnonzero(alive[1:-1])
    return x[keep], e[keep]


_MAX_GRID = 2 ** 17 + 1  # the finest sampling grid minimax tries before giving up


def _certificate(xs: np.ndarray, es: np.ndarray, m: int, norm: float, floor: float) -> np.ndarray:
    """Every extremum (``xs``, ``es``) where e alternates in sign with modulus ``norm`` (to 1e-9 norm + ``floor``),
    if there are ``m`` or more, at least 1e-12 apart (neighbouring floats at a jump are one point); else empty."""
    points = _top_alternation(xs, es, norm, 1e-9 * norm + floor) if norm > floor else np.empty(0)
    return points if len(points) >= m and np.all(np.diff(points) > 1e-12) else np.empty(0)


def _top_alternation(x: np.ndarray, e: np.ndarray, norm: float, tol: float) -> np.ndarray:
    """The alternating run of the extrema where |e| >= norm - tol: n + 2 of them certify p (Chebyshev)."""
    big = np.abs(e) >= norm - tol
    return _alternating(x[big], e[big], 0.0)[0]


def _extrema(err: Function, grid: np.ndarray, ref: np.ndarray, floor: float) -> tuple[np.ndarray, np.ndarray]:
    """The local extrema of ``err`` on the grid and the reference, refined until flat to half the round-off
    floor, both ends always included (they may be zeros of e, see :func:`_alternating`)."""
    xs, es = local_extrema(err, np.union1d(grid, ref), floor / 2)
    xs, keep = np.unique(np.r_[xs, -1.0, 1.0], return_index=True)
    return xs, np.r_[es, values(err, np.r_[-1.0, 1.0])][keep]


def _new_reference(err: Function, grid: np.ndarray, ref: np.ndarray, level: float, m: int,
                   floor: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The extrema of e and the exchange over them (xs, es, new reference); with too few alternations before
    convergence, sought on grids 4 times finer, and then joined by the old reference, where e = +-h alternates."""
    for size in _grid_sizes(len(grid)):
        xs, es = _extrema(err, chebyshev_grid(-1, 1, size), ref, floor)
        new_ref, _ = _exchange(xs, es, m, floor)
        if len(new_ref) >= m or np.max(np.abs(es)) - level <= 1e-12 * np.max(np.abs(es)) + floor:
            return xs, es, new_ref
    merged, keep = np.unique(np.r_[xs, ref], return_index=True)
    return xs, es, _exchange(merged, np.r_[es, values(err, ref)][keep], m, floor)[0]


def _remez(fx: Function, n: int, grid: np.ndarray, ref: np.ndarray, floor: float,
           max_iterations: int) -> tuple[np.ndarray, float, list[np.ndarray], int]:
    """Remez steps on one grid of [-1, 1] from the reference ``ref`` until converged: (Chebyshev coefficients,
    max |e|, candidate alternation sets, steps).  p = 0 is tried first (when f already equioscillates at n + 2
    points, as sin(100x) does up to degree 62, any reference would be ill-conditioned), and p is accepted as soon
    as e equioscillates at n + 2 points."""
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
        err = lambda t, coef=coef: fx(t) - C.chebval(t, coef)
        xs, es, new_ref = _new_reference(err, grid, ref, level, m, floor)
        norm = float(np.max(np.abs(es)))
        if norm <= floor or norm - level <= 1e-12 * norm + floor:  # converged (or f is of degree n)
            return coef, norm, [new_ref, ref], iteration
        top = _top_alternation(xs, es, norm, 1e-12 * norm + floor)
        if len(top) >= m:
            return coef, norm, [top[:m], new_ref], iteration
        if len(new_ref) < m:  # only when p is wild (a singular reference): no exchange can continue
            raise RuntimeError(f"minimax: found only {len(new_ref)} alternating extrema of the error, need {m} "
                               f"(degree {n}), even on a grid of {_MAX_GRID} points")
        ref = new_ref
    raise RuntimeError(f"minimax: no convergence in {max_iterations} iterations (degree {n}): levelled error "
                       f"{level:.6g} vs max error {norm:.6g}")


def _grid_sizes(samples: int) -> list[int]:
    """``samples`` points, then 4 times finer (each grid contains the last), up to :data:`_MAX_GRID` points."""
    return [4 ** k * (samples - 1) + 1 for k in range(10) if 4 ** k * (samples - 1) + 1 <= _MAX_GRID]


def minimax(f: Function, a: float, b: float, degree: int, *, max_iterations: int = 100) -> Minimax:
    """Best uniform polynomial of degree <= n = ``degree`` to ``f`` on [a, b], by the Remez exchange: from n + 2
    Chebyshev points, solve p(x_k) + (-1)^k h = f(x_k), exchange n + 2 alternating extrema of e = f - p (found on
    max(16 (n + 2), 1025) Chebyshev points) holding max |e|, until max |e| - |h| < 1e-12 max |e| + 2 (n + 2) eps
    max |f|; then go on, on grids 4 times finer up to 2^17 + 1 points, while a finer grid finds a larger max |e|.
    RuntimeError if the exchange does not converge or no grid resolves f."""
    checks.function(f)
    a, b = interval(a, b)
    n = checks.integer(degree, "degree", minimum=0, maximum=MAX_DEGREE["minimax"])
    checks.integer(max_iterations, "max_iterations", minimum=1)
    m = n + 2
    to_x = lambda t: (a + b) / 2 + (b - a) / 2 * t
    fx = lambda t: values(f, to_x(t))
    sizes = _grid_sizes(max(16 * m, 1025))
    ref, total = chebyshev_grid(-1, 1, m), 0
    for size, finer in zip(sizes, sizes[1:] + [4 * (sizes[-1] - 1) + 1]):
        fnorm = float(np.max(np.abs(evaluate(f, to_x(chebyshev_grid(-1, 1, finer))))))  # checked once per grid
        floor = 2 * m * EPS * fnorm  # round-off level of e = f - p (measured: 1-10 eps max|f|)
        coef, norm, candidates, steps = _remez(fx, n, chebyshev_grid(-1, 1, size), ref, floor, max_iterations)
        total += steps
        err = lambda t, coef=coef: fx(t) - C.chebval(t, coef)
        _, es = local_extrema(err, chebyshev_grid(-1, 1, finer), max(floor / (2 * m), 1e-12 * norm))
        if norm <= floor or float(np.max(np.abs(es))) <= norm * (1 + 1e-10) + floor:  # the finer grid sees no more
            break
        ref = next((c for c in candidates if len(c) == m), ref)
    else:
        raise RuntimeError(f"minimax: max |f - p| on the finest grid ({sizes[-1]} points) is exceeded on one 4 "
                           f"times finer (degree {n}): f oscillates too fast for any grid minimax uses to resolve")
    xs, es = _extrema(err, chebyshev_grid(-1, 1, size), np.concatenate(candidates), floor)
    points = _certificate(xs, es, m, norm, floor)
    return Minimax(Chebyshev(coef, domain=[a, b]), norm, to_x(points), total)


@dataclass(frozen=True)
class LeastSquares:
    """The best L2 polynomial ``poly`` of degree <= n to f on [a, b], a Legendre series c_k = <f, P_k> / <P_k, P_k>,
    and its ``error`` ||f - p||_2 (units of f times sqrt(x))."""

    poly: Legendre
    error: float


def least_squares(f: Function, a: float, b: float, degree: int) -> LeastSquares:
    """Continuous L2-best polynomial of degree <= ``degree`` to ``f`` on [a, b]: with x = (a + b)/2 + (b - a)/2 t,
    c_k = (2k + 1)/2 integral_{-1}^{1} f(x(t)) P_k(t) dt by ``scipy.integrate.quad_vec`` told where f peaks on
    2049 points (so that it sees narrow features); the error by :func:`l2_norm`, told the round-off 4 (n + 2) eps
    max|f| of e = f - p."""
    checks.function(f)
    a, b = interval(a, b)
    n = checks.integer(degree, "degree", minimum=0, maximum=MAX_DEGREE["least_squares"])
    half, mid = (b - a) / 2, (a + b) / 2
    ft = lambda t: values(f, mid + half * np.asarray(t, dtype=float))
    grid = chebyshev_grid(-1, 1, 2049)
    scale = max(1.0, float(np.max(np.abs(evaluate(f, mid + half * grid)))))
    peaks = local_extrema(ft, grid)[0]
    peaks = peaks[(peaks > -1) & (peaks < 1)]
    moments, _ = integrate.quad_vec(lambda t: ft([t])[0] * L.legvander([t], n)[0], -1.0, 1.0, epsabs=1e-13 * scale,
                                    epsrel=1e-13, norm="max", limit=2000, points=peaks if len(peaks) else None)
    poly = Legendre((2 * np.arange(n + 1) + 1.0) / 2 * moments, domain=[a, b])
    noise = 4 * (n + 2) * EPS * scale
    return LeastSquares(poly, l2_norm(lambda x: values(f, x) - poly(x), a, b, noise=noise))


#: The most samples discrete_least_squares takes (its design matrix has samples x (degree + 1) floats).
MAX_SAMPLES = 10 ** 7


def discrete_least_squares(f: Function, a: float, b: float, degree: int, samples: int, *,
                           weights: str | np.ndarray = "equal") -> Legendre:
    """The Legendre series p of degree <= ``degree`` minimising sum_i w_i (f(x_i) - p(x_i))^2 over N = ``samples``
    points x_i = a + i (b - a)/(N - 1); ``weights`` ``"equal"`` (all 1, as ``Legendre.fit``), ``"trapezoid"`` (ends
    1/2) or N weights >= 0, degree + 1 of them positive.  By Householder QR with rows in decreasing weight: an SVD
    with a cut-off would drop rows of tiny weight (Cox and Higham, 1999)."""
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
    return Legendre(coef, domain=[a, b])


def power_coefficients(poly, degree: int) -> np.ndarray:
    """The coefficients c_0..c_degree in powers of x of a numpy series ``poly`` of degree <= ``degree``, zero-padded
    (``convert`` drops zero leading terms)."""
    coef = poly.convert(kind=Polynomial).coef
    degree = checks.integer(degree, "degree", minimum=len(coef) - 1)  # fewer would drop its leading terms
    return np.r_[coef, np.zeros(degree + 1 - len(coef))]


def polynomial_text(poly, digits: int = 4, var: str = "x", *, latex: bool = False) -> str:
    """The polynomial in powers of x as text, ``1.6002 x`` (``1.6002\\,x`` with ``latex``); coefficients below
    1e-12 of the largest, or that round to 0, are left out, so round-off never changes the text."""
    coef = poly.convert(kind=Polynomial).coef
    scale = float(np.max(np.abs(coef)))
    space, power = (r"\,", "^{%d}") if latex else (" ", "^%d")
    terms = [(c, ("" if k == 0 else space + var + ("" if k == 1 else power % k))) for k, c in enumerate(coef)
             if abs(c) > 1e-12 * scale and round(c, digits) != 0]
    text = " ".join(f"{'-' if c < 0 else '+'} {abs(c):.{digits}f}{v}" for c, v in terms) or "0"
    return text[2:] if text.startswith("+ ") else "-" + text[2:] if text.startswith("- ") else text


def l2_inner_product(u: object, v: object, x: object, a: object, b: object) -> object:
    """<u, v> = integral_a^b u v dx of two sympy expressions in x: exact by sympy where it can integrate, else a
    sympy Float by ``scipy.integrate.quad``."""
    import sympy as sp

    value = sp.integrate(u * v, (x, a, b))
    if value.has(sp.Integral):
        value = sp.Float(integrate.quad(sp.lambdify(x, u * v), float(a), float(b), limit=200)[0])
    return value
