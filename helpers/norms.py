"""Norms of a function on an interval [a, b], and the checked evaluation every approximation helper shares.

- :func:`sup_norm` -- max |g| on [a, b], sampled and refined at every local extremum;
- :func:`l2_norm` -- sqrt(integral_a^b g^2 dx), by adaptive quadrature;
- :func:`local_extrema` -- all local extrema of g over a grid, endpoints and kinks included;
- :func:`evaluate` -- the checked evaluation of a function on a grid.

Functions are *vectorised* callables: ``f(x)`` for a float ndarray ``x`` returns a real array of the same shape.
A 0-d (scalar) result is broadcast, so constants such as ``lambda x: 1.0`` are accepted; any other shape, a
non-real or a non-finite value is rejected with a ``ValueError`` naming the argument.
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
def evaluate(f: Function, x: np.ndarray, name: str = "f") -> np.ndarray:
    """``f(x)`` as a float array of ``x``'s shape, checked: real, finite, same shape (0-d results broadcast)."""
    checks.function(f, name)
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

    ``grid`` must be a 1-D array of at least 3 finite, strictly increasing points; ``g`` a vectorised callable
    (it is called as given: wrap it with :func:`evaluate` for checked values); ``ytol`` >= 0 (units of g).
    """
    checks.function(g, "g")
    grid = checks.real_array(grid, "grid", ndim=1, min_rows=3)
    if not np.all(np.diff(grid) > 0):
        raise ValueError("grid: points must be strictly increasing (sort them, drop duplicates)")
    ytol = checks.real(ytol, "ytol", nonnegative=True)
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


# ------------------------------------------------------------------------------------------------- norms
def _resolution_grid(a: float, b: float, m: int) -> np.ndarray:
    return a + (b - a) * (_chebyshev_points(m) + 1) / 2


def sup_norm(g: Function, a: float, b: float, *, samples: int = 2049) -> float:
    """The sup norm max_{a<=x<=b} |g(x)| of a vectorised callable g.

    |g| is sampled on ``samples`` Chebyshev points of [a, b] and every local maximum is refined by golden-section
    search, so the result is accurate to round-off provided no two extrema of g fall between neighbouring samples.
    """
    checks.function(g, "g")
    a, b = checks.interval(a, b)
    grid = _resolution_grid(a, b, checks.integer(samples, "samples", minimum=3))
    gg = lambda t: evaluate(g, t, "g")  # noqa: E731
    _, vals = local_extrema(gg, grid, EPS * float(np.max(np.abs(gg(grid)))))
    return float(np.max(np.abs(vals)))


def l2_norm(g: Function, a: float, b: float, *, noise: float = 0.0) -> float:
    """The L2 norm sqrt(integral_a^b g(x)^2 dx) of a vectorised callable g (units: those of g times sqrt(x)).

    Adaptive Gauss-Kronrod quadrature (``scipy.integrate.quad``) to a relative accuracy of about 1e-13 on the
    squared norm; kinks are handled by its adaptive bisection.  ``noise`` is the absolute round-off level of the
    values of g (units of g; e.g. c eps max|f| when g = f - p is a small difference).  The quadrature's error
    estimate is accepted when below 1e-10 of the integral or below the floor that this noise and the round-off
    of g^2 impose on any quadrature, (b - a) (2 max|g| + noise) (noise + 8 eps max|g|).
    RuntimeError only when the estimate exceeds both (quadrature genuinely failed).
    """
    checks.function(g, "g")
    a, b = checks.interval(a, b)
    noise = checks.real(noise, "noise", nonnegative=True)
    probe = evaluate(g, _resolution_grid(a, b, 33), "g")  # g must be vectorised (quad calls it point by point)
    square = lambda t: float(evaluate(g, np.array([t]), "g")[0] ** 2)  # noqa: E731
    out = integrate.quad(square, a, b, epsabs=1e-300, epsrel=1e-13, limit=1000, full_output=1)
    value, abserr = out[0], out[1]
    top = max(float(np.max(np.abs(probe))), np.sqrt(max(value, 0.0) / (b - a)))  # a lower bound of max|g|
    floor = (b - a) * (2 * top + noise) * (noise + 8 * EPS * top)
    if len(out) == 4 and abserr > max(1e-10 * value, floor):
        raise RuntimeError(f"l2_norm: quadrature did not converge ({out[3].splitlines()[0]}), "
                           f"integral {value:.6g} +- {abserr:.2g}")
    return float(np.sqrt(value))
