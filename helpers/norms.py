"""Norms of a function on an interval [a, b], and the evaluation every approximation helper shares.

- :func:`sup_norm` -- max |g| on [a, b], sampled and refined at every local extremum;
- :func:`l2_norm` -- sqrt(integral_a^b g^2 dx), by adaptive quadrature told where g peaks;
- :func:`local_extrema` -- all local extrema of g over a grid, endpoints and kinks included;
- :func:`evaluate` -- the checked evaluation of a function on a grid (at entry points), :func:`values` the
  unchecked one (on hot paths, once the function has passed :func:`evaluate`).

Functions are *vectorised* callables: ``f(x)`` for a float ndarray ``x`` returns a real array of the same shape.
A 0-d (scalar) result is broadcast, so constants such as ``lambda x: 1.0`` are accepted; any other shape, a
non-real or a non-finite value is rejected by :func:`evaluate` with a ``ValueError`` naming the argument.
"""

from __future__ import annotations

from typing import Callable

import numpy as np
from scipy import integrate

from helpers import checks

EPS = float(np.finfo(float).eps)
_GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0  # 0.618..., the golden-section shrink factor

Function = Callable[[np.ndarray], np.ndarray]


# --------------------------------------------------------------------------------------------- input checks
def interval(a: object, b: object) -> tuple[float, float]:
    """:func:`helpers.checks.interval`, and ValueError for an end or a width b - a beyond the float range."""
    try:
        a, b = checks.interval(a, b)
    except OverflowError:  # float(10**400)
        raise ValueError("a, b: need finite numbers, got an end beyond the float range") from None
    if not np.isfinite(b - a):
        raise ValueError(f"a, b: the width b - a of [{a}, {b}] overflows a float; rescale the problem")
    return a, b


def evaluate(f: Function, x: np.ndarray, name: str = "f") -> np.ndarray:
    """``f(x)`` as a float array of ``x``'s shape, checked: real, finite, same shape (0-d results broadcast)."""
    checks.function(f, name)
    x = np.asarray(x, dtype=float)
    try:
        y = np.asarray(f(x))
    except (TypeError, ValueError) as exc:  # math.sin(array), "truth value of an array is ambiguous", ...
        raise ValueError(f"{name}: must accept a numpy array (be vectorised); calling it failed: {exc}") from exc
    if y.dtype.kind not in "biuf" or y.shape not in ((), x.shape):
        raise ValueError(f"{name}: must return one real number per input point (be vectorised), got dtype "
                         f"{y.dtype} and shape {y.shape} for input of shape {x.shape}")
    y = values(f, x, y)
    bad = ~np.isfinite(y)
    if bad.any():
        raise ValueError(f"{name}: returned a non-finite value {y[bad][0]} at x = {float(x[bad][0])!r}")
    return y


def values(f: Function, x: np.ndarray, y: object = None) -> np.ndarray:
    """``f(x)`` (or the given ``y``) as a float array of ``x``'s shape, unchecked: for hot paths."""
    x = np.asarray(x, dtype=float)
    return np.broadcast_to(np.asarray(f(x) if y is None else y, dtype=float), x.shape)


# ------------------------------------------------------------------------------------- extrema of a function
def chebyshev_grid(a: float, b: float, m: int) -> np.ndarray:
    """The ``m`` >= 2 Chebyshev extreme points (a + b)/2 - (b - a)/2 cos(pi k/(m - 1)) of [a, b], increasing.

    Computed as sines of symmetric angles, so exactly symmetric about the centre and accurate near the ends.
    Not numpy's ``chebpts2`` (cosines): its points are off by ulps, which on an ill-conditioned exchange (floor(4x)
    at degree 10) sends the Remez iteration to a singular reference instead of the answer.
    """
    t = np.sin(np.pi * np.arange(-(m - 1), m, 2) / (2 * (m - 1)))
    return (a + b) / 2 + (b - a) / 2 * t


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
        active = k = k[(hi[k] - lo[k] > xtol) & (spread > ytol)]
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

    Unchecked (it runs inside the Remez loop): ``grid`` is a 1-D float array of at least 3 strictly increasing
    points, ``g`` a vectorised callable returning finite floats (see :func:`evaluate`), ``ytol`` >= 0 (units of g).
    """
    y = values(g, grid)
    s = np.where(y < 0, -1.0, 1.0)
    sy = s * y
    up = np.r_[True, sy[1:] >= s[1:] * y[:-1]]  # not beaten by the left neighbour
    down = np.r_[sy[:-1] > s[:-1] * y[1:], True]  # beats the right neighbour
    idx = np.flatnonzero(up & down)
    inner = idx[(idx > 0) & (idx < len(grid) - 1)]  # an end candidate is its own maximum: no search
    sc = s[inner]
    xtol = 4 * EPS * max(abs(grid[0]), abs(grid[-1]), grid[-1] - grid[0])
    xr, vr = _golden_maximise(lambda t, i: sc[i] * values(g, t), grid[inner - 1], grid[inner + 1],
                              sc * y[inner - 1], sc * y[inner + 1], xtol, ytol)
    x = grid[idx].copy()
    better = vr > sy[inner]
    x[np.searchsorted(idx, inner)[better]] = xr[better]
    x = np.sort(x, kind="stable")
    return x, values(g, x)


# ------------------------------------------------------------------------------------------------- norms
def sup_norm(g: Function, a: float, b: float, *, samples: int = 2049) -> float:
    """The sup norm max_{a<=x<=b} |g(x)| of a vectorised callable g.

    |g| is sampled on ``samples`` Chebyshev points of [a, b] and every local maximum is refined by golden-section
    search, so the result is accurate to round-off provided no two extrema of g fall between neighbouring samples.
    """
    a, b = interval(a, b)
    grid = chebyshev_grid(a, b, checks.integer(samples, "samples", minimum=3))
    _, vals = local_extrema(g, grid, EPS * float(np.max(np.abs(evaluate(g, grid, "g")))))
    return float(np.max(np.abs(vals)))


def l2_norm(g: Function, a: float, b: float, *, noise: float = 0.0) -> float:
    """The L2 norm sqrt(integral_a^b g(x)^2 dx) of a vectorised callable g (units: those of g times sqrt(x)).

    Adaptive Gauss-Kronrod quadrature (``scipy.integrate.quad``) to a relative accuracy of about 1e-13 on the
    squared norm, told as break points the local extrema of g on 2049 Chebyshev points of [a, b] (so that it
    does not step over a peak narrower than its first panels, as exp(-1e6 x^2) would be); kinks are handled by
    its adaptive bisection.  ``noise`` is the absolute round-off level of the values of g (units of g; e.g.
    c eps max|f| when g = f - p is a small difference).  The quadrature's error estimate is accepted when below
    1e-10 of the integral or below the floor that this noise and the round-off of g^2 impose on any quadrature,
    (b - a) (2 max|g| + noise) (noise + 8 eps max|g|).  RuntimeError only when the estimate exceeds both.
    """
    a, b = interval(a, b)
    noise = checks.real(noise, "noise", nonnegative=True)
    grid = chebyshev_grid(a, b, 2049)
    probe = evaluate(g, grid, "g")  # g must be vectorised (quad calls it point by point)
    peaks = local_extrema(g, grid)[0]
    peaks = peaks[(peaks > a) & (peaks < b)]
    floor = lambda top: (b - a) * (2 * top + noise) * (noise + 8 * EPS * top)  # noqa: E731  (units of g^2 x)
    out = integrate.quad(lambda t: float(values(g, np.array([t]))[0] ** 2), a, b, points=peaks if len(peaks) else None,
                         epsabs=floor(float(np.max(np.abs(probe)))), epsrel=1e-13, limit=1000 + 2 * len(peaks),
                         full_output=1)  # no refining below the floor: there it would chase round-off
    value, abserr = out[0], out[1]
    top = max(float(np.max(np.abs(probe))), np.sqrt(max(value, 0.0) / (b - a)))  # a lower bound of max|g|
    if len(out) == 4 and abserr > max(1e-10 * value, floor(top)):
        raise RuntimeError(f"l2_norm: quadrature did not converge ({out[3].splitlines()[0]}), "
                           f"integral {value:.6g} +- {abserr:.2g}")
    return float(np.sqrt(value))
