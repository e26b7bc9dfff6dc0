"""Sup and L2 norms of a vectorised callable on [a, b], its local extrema, and its evaluation: checked by
:func:`evaluate` at entry points (one real, finite value per point; 0-d broadcast), by :func:`values` on hot paths."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy import integrate

from helpers import checks

EPS = float(np.finfo(float).eps)
_GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0  # 0.618..., the golden-section shrink factor

Function = Callable[[np.ndarray], np.ndarray]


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
    y = np.broadcast_to(y.astype(float), x.shape)
    bad = ~np.isfinite(y)
    if bad.any():
        raise ValueError(f"{name}: returned a non-finite value {y[bad][0]} at x = {float(x[bad][0])!r}")
    return y


def values(f: Function, x: np.ndarray) -> np.ndarray:
    """``f(x)`` as a float array of ``x``'s shape, unchecked."""
    x = np.asarray(x, dtype=float)
    return np.broadcast_to(np.asarray(f(x), dtype=float), x.shape)


def chebyshev_grid(a: float, b: float, m: int) -> np.ndarray:
    """The ``m`` >= 2 Chebyshev extreme points (a + b)/2 - (b - a)/2 cos(pi k/(m - 1)), increasing, as sines of
    symmetric angles: exactly symmetric, unlike ``chebpts2`` (its ulp asymmetry derails the exchange for floor(4x))."""
    t = np.sin(np.pi * np.arange(-(m - 1), m, 2) / (2 * (m - 1)))
    return (a + b) / 2 + (b - a) / 2 * t


def _golden_maximise(h: Callable[[np.ndarray, np.ndarray], np.ndarray], lo: np.ndarray, hi: np.ndarray,
                     hlo: np.ndarray, hhi: np.ndarray, xtol: float, ytol: float) -> tuple[np.ndarray, np.ndarray]:
    """Maximise ``h(t, i)`` on every bracket [lo_i, hi_i] at once by golden-section search (no derivative, so
    kinks are fine), ``hlo``, ``hhi`` its values at the ends; a bracket is done when narrower than ``xtol`` or
    flat to ``ytol``.  Returns (x, h at x) for the best interior point of each bracket."""
    lo, hi, hlo, hhi = lo.copy(), hi.copy(), hlo.copy(), hhi.copy()
    c = hi - _GOLDEN * (hi - lo)
    d = lo + _GOLDEN * (hi - lo)
    active = np.arange(len(lo))
    fc, fd = h(c, active), h(d, active)
    for _ in range(200):
        k = active
        spread = np.ptp([hlo[k], hhi[k], fc[k], fd[k]], axis=0)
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
    """All local extrema of g on the sorted ``grid``'s span, ends and kinks included: (points, values of g).  A grid
    point where s g, s = sign(g), is not beaten by its neighbours is refined by golden-section search between them,
    to round-off in x or flat to ``ytol`` (units of g).  Unchecked (a hot path): 3 or more increasing points."""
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


def sup_norm(g: Function, a: float, b: float) -> float:
    """max |g| on [a, b]: sampled on 2049 Chebyshev points, every local maximum refined (:func:`local_extrema`),
    so exact to round-off unless two extrema of g fall between neighbouring samples."""
    a, b = interval(a, b)
    grid = chebyshev_grid(a, b, 2049)
    _, vals = local_extrema(g, grid, EPS * float(np.max(np.abs(evaluate(g, grid, "g")))))
    return float(np.max(np.abs(vals)))


def l2_norm(g: Function, a: float, b: float, *, noise: float = 0.0) -> float:
    """sqrt(integral_a^b g^2 dx) (units of g times sqrt(x)), by ``scipy.integrate.quad`` told the local extrema
    of g on 2049 points above ``noise``, the round-off of g's values (units of g).  Its error estimate is accepted
    below 1e-10 of the integral or the floor (b - a)(2 max|g| + noise)(noise + 8 eps max|g|) that round-off sets;
    RuntimeError above both."""
    a, b = interval(a, b)
    noise = checks.real(noise, "noise", nonnegative=True)
    grid = chebyshev_grid(a, b, 2049)
    probe = evaluate(g, grid, "g")  # g must be vectorised (quad calls it point by point)
    peaks, tops = local_extrema(g, grid)
    peaks = peaks[(peaks > a) & (peaks < b) & (np.abs(tops) > noise)]  # an extremum within the noise is no feature
    floor = lambda top: (b - a) * (2 * top + noise) * (noise + 8 * EPS * top)
    out = integrate.quad(lambda t: float(values(g, np.array([t]))[0] ** 2), a, b, points=peaks if len(peaks) else None,
                         epsabs=floor(float(np.max(np.abs(probe)))), epsrel=1e-13, limit=1000 + 2 * len(peaks),
                         full_output=1)  # no refining below the floor: there it would chase round-off
    value, abserr = out[0], out[1]
    top = max(float(np.max(np.abs(probe))), np.sqrt(max(value, 0.0) / (b - a)))  # a lower bound of max|g|
    if len(out) == 4 and abserr > max(1e-10 * value, floor(top)):
        raise RuntimeError(f"l2_norm: quadrature did not converge ({out[3].splitlines()[0]}), "
                           f"integral {value:.6g} +- {abserr:.2g}")
    return float(np.sqrt(value))
