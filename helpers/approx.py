"""Best polynomial approximation of a function on an interval [a, b].

- :func:`minimax` -- the best uniform (L-infinity) polynomial of a given degree, by the Remez exchange algorithm;
- :func:`least_squares` -- the best continuous L2 polynomial, by Legendre projection;
- :func:`sup_norm`, :func:`l2_norm` -- the two norms of a callable on [a, b].

Functions are *vectorised* callables: ``f(x)`` for a float ndarray ``x`` returns a real array of the same shape.
A 0-d (scalar) result is broadcast, so constants such as ``lambda x: 1.0`` are accepted; any other shape, a
non-real or a non-finite value is rejected with a ``ValueError`` naming the argument.

Polynomials are returned as :mod:`numpy.polynomial` series with ``domain=[a, b]`` (Chebyshev for minimax,
Legendre for least squares), so they are evaluated in a well-conditioned basis at any degree.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from typing import Callable

import numpy as np
from numpy.polynomial import Chebyshev, Legendre
from numpy.polynomial import chebyshev as C
from numpy.polynomial import legendre as L
from scipy import integrate

EPS = float(np.finfo(float).eps)
_GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0  # 0.618..., the golden-section shrink factor

Function = Callable[[np.ndarray], np.ndarray]


# --------------------------------------------------------------------------------------------- input checks
def check_interval(a: float, b: float) -> tuple[float, float]:
    """Return ``(float(a), float(b))`` after checking that both are finite reals with ``a < b``."""
    out = []
    for name, v in (("a", a), ("b", b)):
        if isinstance(v, bool) or not isinstance(v, (numbers.Real, np.floating, np.integer)):
            raise ValueError(f"{name}: the interval bound must be a real number, got {v!r}")
        v = float(v)
        if not np.isfinite(v):
            raise ValueError(f"{name}: the interval bound must be finite, got {v}")
        out.append(v)
    if not out[0] < out[1]:
        raise ValueError(f"a, b: need a < b, got a={out[0]}, b={out[1]}")
    return out[0], out[1]


def check_degree(degree: int) -> int:
    """Return ``degree`` as an ``int`` after checking it is a non-negative integer (bool and 2.0 are rejected)."""
    if isinstance(degree, bool) or not isinstance(degree, (numbers.Integral, np.integer)):
        raise ValueError(f"degree: must be a non-negative integer, got {degree!r}")
    if degree < 0:
        raise ValueError(f"degree: must be a non-negative integer, got {degree}")
    return int(degree)


def evaluate(f: Function, x: np.ndarray, name: str = "f") -> np.ndarray:
    """``f(x)`` as a float array of ``x``'s shape, checked: real, finite, same shape (0-d results broadcast)."""
    if not callable(f):
        raise ValueError(f"{name}: must be a callable, got {type(f).__name__}")
    x = np.asarray(x, dtype=float)
    try:
        y = f(x)
    except (TypeError, ValueError) as exc:  # math.sin(array), "truth value of an array is ambiguous", ...
        raise ValueError(f"{name}: must accept a numpy array (be vectorised); calling it failed: {exc}") from exc
    y = np.asarray(y)
    if y.dtype.kind not in "biuf":
        raise ValueError(f"{name}: must return real numbers, got dtype {y.dtype}")
    if y.shape == ():
        y = np.broadcast_to(y, x.shape)
    elif y.shape != x.shape:
        raise ValueError(f"{name}: returned shape {y.shape} for input of shape {x.shape}; a vectorised "
                         f"function must return one value per input point")
    y = y.astype(float)
    bad = ~np.isfinite(y)
    if bad.any():
        raise ValueError(f"{name}: returned a non-finite value {y[bad][0]} at x = {float(x[bad][0])!r}")
    return y


# ------------------------------------------------------------------------------------- extrema of a function
def _chebyshev_points(m: int) -> np.ndarray:
    """The ``m`` Chebyshev extreme points cos(pi k/(m-1)) on [-1, 1], in increasing order."""
    if m == 1:
        return np.zeros(1)
    return np.sin(np.pi * np.arange(-(m - 1), m, 2) / (2 * (m - 1)))  # = -cos(pi k/(m-1)), exactly symmetric


def _golden_maximise(h: Callable[[np.ndarray, np.ndarray], np.ndarray], lo: np.ndarray, hi: np.ndarray,
                     hlo: np.ndarray, hhi: np.ndarray, xtol: float, ytol: float) -> tuple[np.ndarray, np.ndarray]:
    """Maximise a function on every bracket [lo_i, hi_i] at once by golden-section search.

    ``h(t, i)`` is the objective of bracket ``i`` (an index array) at the points ``t``; ``hlo``, ``hhi`` are its
    values at the bracket ends.  Each step shrinks every active bracket by 0.618 with one vectorised call; the
    search needs no derivative, so it tolerates kinks.  A bracket is done when narrower than ``xtol`` or flat to
    ``ytol`` (its four values within ``ytol`` of each other: a smooth maximum, found to round-off).
    Returns (x, objective at x) for the best interior point of each bracket.
    """
    lo, hi, hlo, hhi = lo.copy(), hi.copy(), hlo.copy(), hhi.copy()
    c = hi - _GOLDEN * (hi - lo)
    d = lo + _GOLDEN * (hi - lo)
    active = np.arange(len(lo))
    fc, fd = h(c, active), h(d, active)
    for _ in range(200):
        k = active
        spread = np.maximum(np.maximum(hlo[k], hhi[k]), np.maximum(fc[k], fd[k])) - \
            np.minimum(np.minimum(hlo[k], hhi[k]), np.minimum(fc[k], fd[k]))
        done = (hi[k] - lo[k] <= xtol) | (spread <= ytol)
        active = k = k[~done]
        if not len(k):
            break
        left = fc[k] >= fd[k]  # the maximum lies in [lo, d]
        L, R = k[left], k[~left]
        hi[L], hhi[L], d[L], fd[L] = d[L], fd[L], c[L], fc[L]
        lo[R], hlo[R], c[R], fc[R] = c[R], fc[R], d[R], fd[R]
        new = np.where(left, hi[k] - _GOLDEN * (hi[k] - lo[k]), lo[k] + _GOLDEN * (hi[k] - lo[k]))
        fnew = h(new, k)
        c[L], fc[L] = new[left], fnew[left]
        d[R], fd[R] = new[~left], fnew[~left]
    take_c = fc >= fd
    return np.where(take_c, c, d), np.where(take_c, fc, fd)


def local_extrema(g: Function, grid: np.ndarray, ytol: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """All local extrema of g on the interval spanned by the sorted ``grid``, endpoints and kinks included.

    A grid value is a candidate when it is a local maximum of s g, s = sign(g) (a maximum where g > 0, a
    minimum where g < 0; the two ends count when not beaten by their one neighbour).  Each interior candidate
    is refined by golden-section search for the maximum of s g between its two neighbours (to round-off in x,
    or until the bracket is flat to ``ytol``, the round-off level of g), keeping the better of the grid point
    and the refined point.  Returns the points (increasing) and the values of g there (signed).
    """
    y = g(grid)
    s = np.where(y < 0, -1.0, 1.0)
    sy = s * y
    up = np.r_[True, sy[1:] >= s[1:] * y[:-1]]  # not beaten by the left neighbour
    down = np.r_[sy[:-1] > s[:-1] * y[1:], True]  # beats the right neighbour
    idx = np.flatnonzero(up & down)
    inner = idx[(idx > 0) & (idx < len(grid) - 1)]  # an end candidate is its own maximum: no search
    sc = s[inner]
    xtol = 4 * EPS * max(abs(grid[0]), abs(grid[-1]), grid[-1] - grid[0])
    xr, vr = _golden_maximise(lambda t, i: sc[i] * g(t), grid[inner - 1], grid[inner + 1], sc * y[inner - 1],
                              sc * y[inner + 1], xtol, ytol)
    x = grid[idx].copy()
    better = vr > sy[inner]
    x[np.searchsorted(idx, inner)[better]] = xr[better]
    order = np.argsort(x, kind="stable")
    x = x[order]
    return x, g(x)


def _resolution_grid(a: float, b: float, m: int) -> np.ndarray:
    return a + (b - a) * (_chebyshev_points(m) + 1) / 2


def sup_norm(g: Function, a: float, b: float, *, samples: int = 2049) -> float:
    """The sup norm max_{a<=x<=b} |g(x)| of a vectorised callable g.

    |g| is sampled on ``samples`` Chebyshev points of [a, b] and every local maximum is refined by golden-section
    search, so the result is accurate to round-off provided no two extrema of g fall between neighbouring samples.
    """
    a, b = check_interval(a, b)
    if isinstance(samples, bool) or not isinstance(samples, (numbers.Integral, np.integer)) or samples < 3:
        raise ValueError(f"samples: must be an integer >= 3, got {samples!r}")
    grid = _resolution_grid(a, b, int(samples))
    gg = lambda t: evaluate(g, t, "g")  # noqa: E731
    _, vals = local_extrema(gg, grid, EPS * float(np.max(np.abs(gg(grid)))))
    return float(np.max(np.abs(vals)))


def l2_norm(g: Function, a: float, b: float) -> float:
    """The L2 norm sqrt(integral_a^b g(x)^2 dx) of a vectorised callable g (units: those of g times sqrt(x)).

    Adaptive Gauss-Kronrod quadrature (``scipy.integrate.quad``) to a relative accuracy of about 1e-13 on the
    squared norm; kinks are handled by its adaptive bisection.
    """
    a, b = check_interval(a, b)
    evaluate(g, _resolution_grid(a, b, 33), "g")  # g must be vectorised (quad below calls it point by point)
    square = lambda t: float(evaluate(g, np.array([t]), "g")[0] ** 2)  # noqa: E731
    out = integrate.quad(square, a, b, epsabs=1e-300, epsrel=1e-13, limit=1000, full_output=1)
    value, abserr = out[0], out[1]
    if len(out) == 4 and abserr > 1e-10 * max(value, 1e-300):
        raise RuntimeError(f"l2_norm: quadrature did not converge ({out[3].splitlines()[0]}), "
                           f"integral {value:.6g} +- {abserr:.2g}")
    return float(np.sqrt(value))


# ------------------------------------------------------------------------------------------------ minimax
@dataclass(frozen=True)
class Minimax:
    """The best uniform approximation p of degree <= n to f on [a, b].

    poly: p as a Chebyshev series with domain [a, b].
    error: max_{a<=x<=b} |f(x) - p(x)|, the L-infinity error (units of f), measured after convergence.
    points: n + 2 sorted points where f - p takes the values +-error with alternating signs (the certificate of
        optimality by Chebyshev's equioscillation theorem).
    iterations: the number of Remez steps taken.
    """

    poly: Chebyshev
    error: float
    points: np.ndarray
    iterations: int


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
    By de la Vallee Poussin's theorem the smallest kept |e| bounds the best error from below.
    """
    x, e = _alternating(x, e, tiny)
    if len(x) < m:
        return x, e
    keep = list(range(len(x)))
    top = int(np.argmax(np.abs(e)))
    while len(keep) > m:
        size = np.abs(e[keep])
        if len(keep) - m == 1:
            drop = [0] if (keep[-1] == top or (size[0] <= size[-1] and keep[0] != top)) else [len(keep) - 1]
        else:
            size[keep.index(top)] = np.inf
            i = int(np.argmin(size))
            if i in (0, len(keep) - 1):
                drop = [i]
            else:
                drop = [i, i - 1 if size[i - 1] <= size[i + 1] else i + 1]
        keep = [k for pos, k in enumerate(keep) if pos not in drop]
    return x[keep], e[keep]


def minimax(f: Function, a: float, b: float, degree: int, *, max_iterations: int = 100) -> Minimax:
    """Best uniform polynomial approximation of degree <= ``degree`` to ``f`` on [a, b] (Remez exchange).

    Start from the n + 2 Chebyshev extreme points; at each step solve the levelled system
    p(x_k) + (-1)^k h = f(x_k), k = 0..n+1, for the Chebyshev coefficients of p and the level h; locate all local
    extrema of e = f - p (endpoints and kinks included, see :func:`local_extrema`) and take as new reference n + 2
    alternating extrema containing the global maximum (see :func:`_exchange`).  Stop when max|e| - |h| is at
    round-off level: below 1e-12 max|e| plus an absolute floor of 2 (n + 2) eps max|f| (units of f).

    When f shares the symmetry of the reference (f even with n even, or odd with n odd) the first level h is 0
    and the best error equioscillates at n + 3 points: zeros of e count with either sign in the exchange, and
    the surplus extremum is dropped, which breaks the symmetry.

    Raises ValueError for bad input, RuntimeError if no alternating reference exists or it does not converge.
    """
    a, b = check_interval(a, b)
    n = check_degree(degree)
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, (numbers.Integral, np.integer)) \
            or max_iterations < 1:
        raise ValueError(f"max_iterations: must be a positive integer, got {max_iterations!r}")
    m = n + 2
    to_x = lambda t: (a + b) / 2 + (b - a) / 2 * t  # noqa: E731  window [-1, 1] -> domain [a, b]
    fx = lambda t: evaluate(f, to_x(t))  # noqa: E731
    grid = _chebyshev_points(max(16 * m, 1025))
    fnorm = float(np.max(np.abs(fx(grid))))
    floor = 2 * (n + 2) * EPS * fnorm  # round-off level of e = f - p (measured: 1-10 eps max|f|)
    signs = (-1.0) ** np.arange(m)
    ref = _chebyshev_points(m)
    for iteration in range(1, max_iterations + 1):
        system = np.column_stack([C.chebvander(ref, n), signs])
        solution = np.linalg.solve(system, fx(ref))
        coef, level = solution[:-1], abs(solution[-1])
        err = lambda t: fx(t) - C.chebval(t, coef)  # noqa: E731
        xs, es = local_extrema(err, np.union1d(grid, ref), EPS * fnorm)
        if xs[0] > -1:  # the endpoints are always candidates (they may be zeros of e, see _alternating)
            xs, es = np.r_[-1.0, xs], np.r_[err(np.array([-1.0])), es]
        if xs[-1] < 1:
            xs, es = np.r_[xs, 1.0], np.r_[es, err(np.array([1.0]))]
        norm = float(np.max(np.abs(es)))
        new_ref, new_e = _exchange(xs, es, m, floor)
        if norm <= floor or norm - level <= 1e-12 * norm + floor:  # converged (or f is a polynomial of degree n)
            points = new_ref if len(new_ref) == m else ref
            return Minimax(Chebyshev(coef, domain=[a, b]), norm, to_x(points), iteration)
        if len(new_ref) < m:
            raise RuntimeError(f"minimax: found only {len(new_ref)} alternating extrema of the error, need {m} "
                               f"(degree {n}); f may be too rough to resolve on the sampling grid")
        ref = new_ref
    raise RuntimeError(f"minimax: no convergence in {max_iterations} iterations (degree {n}): levelled error "
                       f"{level:.6g} vs max error {norm:.6g}")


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


def least_squares(f: Function, a: float, b: float, degree: int) -> LeastSquares:
    """Continuous L2-best polynomial of degree <= ``degree`` to ``f`` on [a, b], by Legendre projection.

    With x = (a + b)/2 + (b - a)/2 t, c_k = (2k + 1)/2 integral_{-1}^{1} f(x(t)) P_k(t) dt for all k at once:
    by Gauss-Legendre quadrature once rules of N and 2N points agree to 1e-14 (smooth f), else by adaptive
    vector quadrature (``scipy.integrate.quad_vec``), which resolves kinks in f.
    """
    a, b = check_interval(a, b)
    n = check_degree(degree)
    half, mid = (b - a) / 2, (a + b) / 2
    ft = lambda t: evaluate(f, mid + half * np.asarray(t, dtype=float))  # noqa: E731
    scale = max(1.0, float(np.max(np.abs(ft(_chebyshev_points(33))))))
    previous, moments = None, None
    for m in max(64, 2 * n + 8) * 2 ** np.arange(4):  # Gauss-Legendre rules of m and 2m points until they agree
        t, w = L.leggauss(int(m))
        current = (L.legvander(t, n) * (w * ft(t))[:, None]).sum(axis=0)
        if previous is not None and np.max(np.abs(current - previous)) <= 1e-14 * scale:
            moments = current
            break
        previous = current
    if moments is None:  # not smooth enough for Gauss rules: adaptive quadrature
        moments, _ = integrate.quad_vec(lambda t: ft(np.array([t]))[0] * L.legvander(np.array([t]), n)[0],
                                        -1.0, 1.0, epsabs=1e-14 * scale, epsrel=1e-13, norm="max", limit=2000)
    poly = Legendre((2 * np.arange(n + 1) + 1.0) / 2 * moments, domain=[a, b])
    return LeastSquares(poly, l2_norm(lambda x: evaluate(f, x) - poly(x), a, b))
