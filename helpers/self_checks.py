"""Self-checks for the practice notebooks: each tests the property that proves a student's answer right and
returns a :class:`Verdict`; a failed one says where the answer goes wrong and which way to move, never the answer
(only the student's own numbers, to two significant digits, and ratios). ``f`` and ``p`` are vectorised callables.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from itertools import combinations

import numpy as np
import sympy
from scipy import integrate

from helpers import checks
from helpers.chebyshev import chebyshev_T
from helpers.norms import EPS, evaluate, interval, l2_norm, local_extrema, sup_norm, values
from helpers.pointcloud import Plane, fit_graph_plane, fit_plane, rms_distance
from helpers.pointcloud import mean_distance as plane_mean_distance
from helpers.pointcloud.planes import as_points, as_thresholds, unit_vector
from helpers.sparse_fit import rounding_noise
from helpers.taylor import taylor_coefficients

__all__ = ["Verdict", "break_location", "chebyshev_polynomial", "error_norms", "hallway_planes", "least_squares",
           "length", "minimax", "orthogonality", "ransac_inliers", "reproduces_samples", "smoothness", "taylor_terms",
           "tls_plane"]

#: Sample counts tried when a residual is not orthogonal on the interval: is it a fit on that many equispaced points?
COMMON_SAMPLE_COUNTS = (5, 10, 11, 20, 21, 40, 41, 50, 51, 100, 101, 200, 201, 500, 501, 1000, 1001)

#: Derivatives computed at least up to this order to tell whether f has a Taylor series at all.
ANALYTIC_ORDER = 8


@dataclass(frozen=True)
class Verdict:
    """The outcome of one self-check: ``passed`` and a ``message`` a student can read (no answer in it)."""

    passed: bool
    message: str

    def __str__(self) -> str:
        return ("✓ " if self.passed else "✗ ") + self.message

    __repr__ = __str__

    def _repr_markdown_(self) -> str:  # Markdown's special characters escaped: the message shows as written
        return ("✅ " if self.passed else "❌ ") + re.sub(r"([\\`*_|<>\[\]#])", r"\\\1", self.message)


def _g(value: float) -> str:
    """Two significant digits, trailing zeros kept (0.70, 2.0e-08), so no answer can be read off."""
    return f"{value:#.2g}".rstrip(".")


def _x(value: float) -> str:
    """A position to two significant digits, as short as it goes (2, -1, 1.1)."""
    return f"{value:.2g}"


# ----------------------------------------------------------------------------------------------- problem 1
def taylor_terms(f_expr, x, x0, coefficients) -> Verdict:
    """The student's Taylor coefficients c_0, c_1, ... of (x - x0)^k (or polynomial in ``x``) against f^(k)(x0)/k!
    (:func:`helpers.taylor.taylor_coefficients`; floats to 1e-12 relative, a non-number never matches), naming the
    first wrong term. Where f has no Taylor series at x0, only an empty list is right."""
    f_expr, x0 = sympy.sympify(f_expr), sympy.sympify(x0)
    if isinstance(coefficients, sympy.Expr):
        coefficients = sympy.Poly(sympy.expand(coefficients.subs(x, x + x0)), x).all_coeffs()[::-1]
    coefficients = list(coefficients)
    try:
        exact = taylor_coefficients(f_expr, x, x0, max(len(coefficients) - 1, ANALYTIC_ORDER))
    except ValueError:  # not analytic at x0
        why = f"f has no Taylor series about {x0}: it is not analytic there (a kink, a jump, a pole or a branch point)"
        if not coefficients:
            return Verdict(True, f"{why}, where differentiating misleads; you rightly give no terms")
        return Verdict(False, f"{why}, so no coefficients are right; differentiating there misleads")
    if not coefficients:
        return Verdict(False, f"you give no terms, but f has a Taylor series about {x0}")
    for k, given in enumerate(coefficients):
        try:
            difference = abs(complex(sympy.N(sympy.sympify(given) - exact[k], 30)))
        except TypeError:  # not a number: an unevaluated derivative, DiracDelta(0), a free symbol
            difference = float("nan")
        if not difference <= 1e-12 * max(1.0, abs(complex(sympy.N(exact[k])))):  # nan never matches
            base = f"{x}" if x0 == 0 else f"({x} - {x0})"
            term = "the constant term" if k == 0 else f"term {base}" + (f"^{k}" if k > 1 else "")
            prime = "'" * k if k <= 3 else f"^({k})"
            shown = f"{given:.6g}" if isinstance(given, float) else f"{given}"
            return Verdict(False, f"{term}: yours {shown}, which is not f{prime}({x0})/{k}!")
    return Verdict(True, f"all {len(coefficients)} terms match f^(k)({x0})/k! for k = 0..{len(coefficients) - 1}")


def _error(f, p, a: float, b: float):
    """e = f - p (f and p checked on 4001 equispaced points of [a, b]), those points, and the round-off level of
    e's values, 8 eps (max |f| + max |p|)."""
    grid = np.linspace(a, b, 4001)
    size = np.max(np.abs(evaluate(f, grid, "f"))) + np.max(np.abs(evaluate(p, grid, "p")))
    return (lambda t: values(f, t) - values(p, t)), grid, 8 * EPS * float(size)


def _alternations(es: np.ndarray, level: float) -> int:
    """How many points of alternating sign the extrema of modulus >= ``level`` give (same-sign runs merged)."""
    s = np.sign(es[np.abs(es) >= level])
    s = s[s != 0]
    return 0 if s.size == 0 else 1 + int(np.count_nonzero(s[1:] != s[:-1]))


def minimax(f, p, a, b, degree, *, tolerance: float = 1e-3) -> Verdict:
    """Is p the best uniform approximation of degree <= n to f on [a, b]? Exactly when e = f - p reaches max |e|
    (to ``tolerance``, relative) with alternating signs at n + 2 or more points (Chebyshev). If not, says where |e|
    peaks and up to which level e alternates at n + 2 points (the de la Vallée Poussin lower bound)."""
    n, (a, b) = checks.integer(degree, "degree", minimum=0), interval(a, b)
    tol = checks.real(tolerance, "tolerance", positive=True)
    if hasattr(p, "trim") and p.trim().degree() > n:
        return Verdict(False, f"your p has degree {p.trim().degree()}, more than {n}")
    e, grid, _ = _error(f, p, a, b)
    xs, es = local_extrema(e, grid, EPS * float(np.max(np.abs(e(grid)))))
    peak = float(np.max(np.abs(es)))
    if peak == 0:
        return Verdict(True, "your p equals f on the whole interval: no polynomial does better")
    count = _alternations(es, (1 - tol) * peak)
    if count >= n + 2:
        return Verdict(True, f"your error reaches its maximum modulus {peak:#.4g} with alternating signs at "
                             f"{count} points (at least {n + 2} needed): equioscillating, so p is the best")
    level = next((v for v in sorted(set(np.abs(es)), reverse=True) if _alternations(es, v) >= n + 2), None)
    at = xs[np.abs(es) >= (1 - tol) * peak]
    where = " and ".join(f"x = {_x(t)}" for t in at[:3])
    move = "at the ends" if all(min(t - a, b - t) <= 1e-9 * (b - a) for t in at) else "near " + where
    head = f"your error peaks at {where} with {_g(peak)}"
    if level is None:
        return Verdict(False, f"{head} but alternates in sign at only {_alternations(es, 0)} of its extrema "
                              f"(at least {n + 2} needed): not equioscillating; lower the error {move}")
    ratio = peak / level
    excess = f"{ratio:.2g} times that" if ratio >= 1.1 else f"{100 * (ratio - 1):.2g}% above it"
    return Verdict(False, f"{head} but alternates at {n + 2} points only up to {_g(level)} (the peak is "
                          f"{excess}): not equioscillating; lower the error {move}")


def least_squares(f, p, a, b, degree, *, tolerance: float = 1e-3) -> Verdict:
    """Is p the continuous least-squares polynomial of degree <= n to f on [a, b]: |<f - p, x^k>| <= tolerance
    ||f - p|| ||x^k|| for k <= n, <u, v> = integral_a^b u v dx? If not, says whether f - p is orthogonal on N
    equispaced samples instead (a discrete fit, N in :data:`COMMON_SAMPLE_COUNTS`), or how far each moment is."""
    n, (a, b) = checks.integer(degree, "degree", minimum=0), interval(a, b)
    tol = checks.real(tolerance, "tolerance", positive=True)
    e, _, noise = _error(f, p, a, b)
    norm, moments = l2_norm(e, a, b, noise=noise), np.zeros(n + 1)
    for k in range(n + 1 if norm > 0 else 0):
        bound = norm * np.sqrt((b ** (2 * k + 1) - a ** (2 * k + 1)) / (2 * k + 1))  # Cauchy-Schwarz
        moments[k] = integrate.quad(lambda t, k=k: e(t) * t**k, a, b, limit=200, epsabs=1e-9 * bound)[0] / bound
    if np.all(np.abs(moments) <= tol):
        return Verdict(True, f"your residual f - p is orthogonal to 1, ..., x^{n} on [{_x(a)}, {_x(b)}]: "
                             f"p is the continuous least-squares polynomial")
    discrete = {}
    for count in (m for m in COMMON_SAMPLE_COUNTS if m > n + 1):
        t = np.linspace(a, b, count)
        r, powers = e(t), np.vander(t, n + 1, increasing=True)
        discrete[count] = np.max(np.abs(r @ powers) / (np.linalg.norm(r) * np.linalg.norm(powers, axis=0)))
    best = min(discrete, key=discrete.get, default=None)
    if best is not None and discrete[best] <= tol:
        return Verdict(False, f"your residual is orthogonal on {best} equispaced samples but not on the "
                              f"interval: a discrete fit; the continuous one needs integrals, not sums")
    bad = ", ".join(f"x^{k}: {_g(m)}" for k, m in enumerate(moments) if abs(m) > tol)
    return Verdict(False, f"your residual is not orthogonal to every power up to x^{n}: <f - p, x^k> / "
                          f"(||f - p|| ||x^k||) should be 0 but is, for {bad}")


def error_norms(f, p, a, b, sup, l2, *, tolerance: float = 1e-3) -> Verdict:
    """The student's ``sup`` = max |f - p| and ``l2`` = (integral_a^b (f - p)^2 dx)^(1/2) against their own p
    (relative ``tolerance``), naming the usual slips: the squared L2 norm, the mean square or its root, the ends."""
    (a, b), tol = interval(a, b), checks.real(tolerance, "tolerance", positive=True)
    sup, l2 = checks.real(sup, "sup"), checks.real(l2, "l2")
    e, _, noise = _error(f, p, a, b)
    true_sup, true_l2 = sup_norm(e, a, b), l2_norm(e, a, b, noise=noise)
    slips = {"the square of the L2 norm": true_l2**2, "the mean-square error (divided by b - a)": true_l2**2 / (b - a),
             "the root-mean-square error": true_l2 / np.sqrt(b - a)}
    problems = []
    if abs(sup - true_sup) > tol * true_sup:
        ends = max(abs(float(e(a))), abs(float(e(b)))) >= (1 - tol) * true_sup
        hint = " (it is reached at an end of the interval)" if sup < true_sup and ends else ""
        problems.append(f"your L∞ error {_g(sup)} is {'below' if sup < true_sup else 'above'} max |f - p|{hint}")
    if abs(l2 - true_l2) > tol * true_l2:
        slip = [name for name, v in slips.items() if abs(l2 - v) <= tol * v]
        what = f"that is {slip[0]}" if slip else ("too small" if l2 < true_l2 else "too large")
        problems.append(f"your L2 error {_g(l2)} is not (∫ (f - p)² dx)^(1/2): {what}")
    if problems:
        return Verdict(False, "; ".join(problems))
    return Verdict(True, f"your L∞ error {sup:#.4g} and L2 error {l2:#.4g} are those of your p")


# ----------------------------------------------------------------------------------------------- problem 2
def reproduces_samples(x, y, g, digits) -> Verdict:
    """Does the formula g reproduce every sample y_i to the data's rounding, |g(x_i) - y_i| <= sigma_i
    (:func:`helpers.sparse_fit.rounding_noise` for samples written with ``digits`` significant digits)?"""
    x, y = checks.real_array(x, "x", ndim=1), checks.real_array(y, "y", ndim=1)
    checks.length(y, "y", len(x), "samples, one per x")
    sigma = rounding_noise(y, digits)
    ratio = np.abs(evaluate(g, x, "g") - y) / sigma
    worst = int(np.argmax(ratio))
    misfit = f"{ratio[worst] * sigma[worst]:.1e} at x = {x[worst]:g}"
    if ratio[worst] <= 1:
        return Verdict(True, f"your formula reproduces all {x.size} samples to the data's rounding ({digits} "
                             f"significant digits): largest misfit {misfit}")
    return Verdict(False, f"your formula misses {int(np.count_nonzero(ratio > 1))} of {x.size} samples by more "
                          f"than the data's rounding ({digits} significant digits): the largest misfit is {misfit}, "
                          f"{ratio[worst]:.1e} times the rounding there")


def break_location(x, y, b, *, digits: int = 15, max_order: int = 8) -> Verdict:
    """Is ``b`` the break where the finite differences of the equispaced samples say? At the lowest order k whose
    nonzero differences (beyond 4 x 2^k times the rounding) are at most k consecutive ones, a break at b makes
    nonzero exactly those whose stencil [x_i, x_(i+k)] has b strictly inside; else says which way to move b."""
    x, y = checks.real_array(x, "x", ndim=1, min_rows=3), checks.real_array(y, "y", ndim=1)
    h, b = np.diff(x), checks.real(b, "b")
    if x.shape != y.shape or np.ptp(h) > 1e-9 * abs(h[0]) or h[0] <= 0:
        raise ValueError("x: need increasing, equally spaced samples, one per y")
    noise = float(np.max(rounding_noise(y, digits)))
    for k in range(1, min(max_order, x.size - 1) + 1):
        nonzero = np.flatnonzero(np.abs(np.diff(y, k)) > 4 * 2**k * noise)
        if 0 < nonzero.size <= k and np.all(np.diff(nonzero) == 1):
            break
    else:
        return Verdict(False, f"the differences of order up to {max_order} show no single local break")
    near = 1e-9 * h[0]  # a b within round-off of a sample is that sample (e.g. a mean of stencil centres)
    if np.array_equal(np.flatnonzero((x[:-k] < b - near) & (b + near < x[k:])), nonzero):
        return Verdict(True, f"your break x = {b:g} is where the differences say: the order-{k} differences "
                             f"vanish to the data's rounding except the {nonzero.size} whose samples lie on "
                             f"both sides of it")
    side = "right" if np.mean(x[nonzero] + x[nonzero + k]) / 2 > b else "left"
    return Verdict(False, f"your break x = {b:g} is not where the order-{k} differences say: the ones that do "
                          f"not vanish have samples on both sides of a point to the {side} of yours; move it {side}")


# ----------------------------------------------------------------------------------------------- problem 3
def chebyshev_polynomial(n, expr, x) -> Verdict:
    """Is ``expr`` (a sympy polynomial in ``x``) T_n, with T_n(cos θ) = cos nθ? Names the lowest wrong power."""
    n = checks.integer(n, "n", minimum=0)
    difference = sympy.expand(sympy.sympify(expr) - chebyshev_T(n, x))
    if not difference.is_polynomial(x):
        return Verdict(False, f"your T_{n} is not a polynomial in {x}: write cos {n}θ in powers of cos θ")
    difference = sympy.Poly(difference, x)
    if difference.is_zero:
        return Verdict(True, f"your T_{n} satisfies T_{n}(cos θ) = cos {n}θ")
    wrong = min(m[0] for m in difference.monoms())
    return Verdict(False, f"your T_{n} is not cos {n}θ written in cos θ: the coefficient of {x}^{wrong} is wrong "
                          f"(expand cos {n}θ with cos(a + b) = cos a cos b - sin a sin b, or use the recurrence)")


def _number(value, name: str) -> float:
    """A sympy or Python number as a float (TypeError naming ``name`` otherwise)."""
    if isinstance(value, sympy.Basic):
        if not value.is_number:
            raise TypeError(f"{name}: need a number, got the expression {value}")
        return float(sympy.N(value, 30))
    return checks.real(value, name)


def _theta_integral(m: int, n: int) -> str:
    """What <T_m, T_n> becomes under x = cos θ, written out: "∫_0^π cos 6θ cos 7θ dθ"."""
    if m == n:
        return "∫_0^π dθ" if n == 0 else f"∫_0^π cos² {n}θ dθ"
    return f"∫_0^π cos {m}θ cos {n}θ dθ"


def orthogonality(value, m, n, *, tolerance: float = 1e-9) -> Verdict:
    """The student's <T_m, T_n> = integral_-1^1 T_m T_n (1 - x²)^(-1/2) dx against 0, π/2 or π (absolute
    ``tolerance``); hints, never the value."""
    m, n = checks.integer(m, "m", minimum=0), checks.integer(n, "n", minimum=0)
    exact = 0.0 if m != n else (np.pi if n == 0 else np.pi / 2)
    v = _number(value, "value")
    if abs(v - exact) <= tolerance:
        return Verdict(True, f"your <T_{m}, T_{n}> is right")
    if m != n and (m + n) % 2:
        hint = f"T_{m} T_{n} (1 - x²)^(-1/2) is an odd function on [-1, 1]: what does that make its integral?"
    else:
        hint = f"substitute x = cos θ: the integral becomes {_theta_integral(m, n)}"
    return Verdict(False, f"your <T_{m}, T_{n}> = {_g(v)} is not right: {hint}")


def length(value, n, *, tolerance: float = 1e-9) -> Verdict:
    """The student's ||T_n|| = <T_n, T_n>^(1/2) (or the squared length, said so) against the exact one. ``n``: an
    integer >= 0, or a positive sympy Symbol (every n >= 1: ``value`` must then simplify to a number)."""
    general = isinstance(n, sympy.Symbol) and bool(n.is_positive)
    if general and sympy.simplify(sympy.sympify(value)).has(n):
        return Verdict(False, f"your length still depends on {n}: simplify it for an integer {n} >= 1 "
                              f"(sin 2π{n} = 0)")
    k = 1 if general else checks.integer(n, "n", minimum=0)
    squared, v = (np.pi if k == 0 else np.pi / 2), _number(value, "value")
    if abs(v - np.sqrt(squared)) <= tolerance:
        return Verdict(True, f"your length of T_{n} is right")
    if abs(v - squared) <= tolerance:
        return Verdict(False, f"your value is <T_{n}, T_{n}>, the squared length: the length is its square root")
    integral = f"∫_0^π cos² {n}θ dθ" if general else _theta_integral(k, k)
    return Verdict(False, f"your length of T_{n} = {_g(v)} is not right: with x = cos θ, <T_{n}, T_{n}> becomes "
                          f"{integral}, and the length is its square root")


# ----------------------------------------------------------------------------------------------- problem 4
def tls_plane(points, normal, offset, mean_distance=None, *, angle_tolerance: float = 0.01,
              tolerance: float = 1e-3) -> Verdict:
    """Is normal . p + offset = 0 the TLS plane of ``points`` (N x 3, metres): through their centroid (to
    ``tolerance`` times their RMS spread), its normal within ``angle_tolerance``° of :func:`fit_plane`'s, and
    ``mean_distance`` (if given) the mean |n . p + d| (relative ``tolerance``)? Pass values unrounded."""
    p, plane = as_points(points), Plane(normal, offset)
    c = p.mean(axis=0)
    problems, miss = [], abs(float(plane.normal @ c + plane.offset))
    if miss > tolerance * np.sqrt(np.mean(np.sum((p - c) ** 2, axis=1))):
        problems.append(f"your plane misses the centroid of the points by {miss:.1e} m")
    tilt = plane.angle_to(fit_plane(p))
    if tilt > angle_tolerance:
        problems.append(f"your normal is {tilt:.2g}° from the eigenvector of the smallest eigenvalue of the "
                        f"covariance (a fit of z = ax + by + c minimises vertical distances, not orthogonal ones)")
    if mean_distance is not None:
        mean, rms = plane_mean_distance(p, plane), rms_distance(p, plane)
        given = checks.real(mean_distance, "mean_distance", nonnegative=True)
        if abs(given - mean) > tolerance * mean:
            what = "that is the RMS distance" if abs(given - rms) <= tolerance * rms else "recompute it"
            problems.append(f"your mean distance {_g(given)} m is not the mean of |n . p + d| over the points: {what}")
    if problems:
        return Verdict(False, "; ".join(problems))
    return Verdict(True, "your plane passes through the centroid and its normal is the eigenvector of the "
                         "smallest eigenvalue: the TLS plane" + ("" if mean_distance is None else
                                                                  ", and your mean distance is its own"))


def ransac_inliers(points, normal, offset, threshold, reference_count, *, tolerance: float = 0.01) -> Verdict:
    """The student's plane's inliers, |n . p + d| <= ``threshold`` (metres: one, or one per point), against a
    reference count (RANSAC's): passed when within ``tolerance`` (relative) of it or above."""
    p, plane = as_points(points, minimum=0), Plane(normal, offset)
    t = as_thresholds(threshold, len(p))
    within = f"{t:g} m" if np.ndim(t) == 0 else f"their thresholds ({t.min():.2g} to {t.max():.2g} m)"
    reference = checks.integer(reference_count, "reference_count", minimum=1)
    count = int(np.count_nonzero(np.abs(plane.distance(p)) <= t))
    if count >= (1 - tolerance) * reference:
        return Verdict(True, f"your plane has {count:,} inliers within {within}, as many as the reference finds "
                             f"(to {tolerance:.0%}) or more")
    return Verdict(False, f"your plane has {count:,} inliers within {within}, only {count / reference:.0%} of the "
                          f"reference's: something off the surface is pulling it; fit to the consensus set only")


def hallway_planes(normals, names, offsets=None, *, up=(0.0, -1.0, 0.0), right=(1.0, 0.0, 0.0),
                   angle_tolerance: float = 5.0) -> Verdict:
    """Are the four planes pairwise parallel or perpendicular (to ``angle_tolerance``°), "floor" and "ceiling"
    along ``up``, the walls along ``right``? With ``offsets`` (n . p + offset = 0), is the floor lower along ``up``
    than the ceiling, and the left wall lower along ``right`` than the right wall?"""
    checks.length(normals, "normals", 4, "normals, one per surface")
    if offsets is not None:
        checks.length(offsets, "offsets", 4, "offsets, one per surface")
    planes = [Plane(nv, 0.0 if offsets is None else offsets[k]) for k, nv in enumerate(normals)]
    up, right = unit_vector(up, "up"), unit_vector(right, "right")  # directions: no sign convention
    axes = {"floor": up, "ceiling": up, "left wall": right, "right wall": right}
    if sorted(names) != sorted(axes):
        raise ValueError(f"names: need each of {sorted(axes)} once, got {list(names)}")
    for (i, u), (j, v) in combinations(enumerate(planes), 2):
        angle = u.angle_to(v)
        if min(angle, 90 - angle) > angle_tolerance:
            return Verdict(False, f"your {names[i]} and {names[j]} meet at {angle:.2g}°: "
                                  f"neither parallel nor perpendicular")
    for name, plane in zip(names, planes):
        if plane.angle_to(Plane(axes[name], 0.0)) > angle_tolerance:
            return Verdict(False, f"your {name} is not perpendicular to the {'up' if axes[name] is up else 'right'} "
                                  f"direction: is it named by where it lies?")
    if offsets is not None:
        # along an axis a, the plane n . p + d = 0 lies at a . p = -d sign(n . a) (n nearly parallel to a)
        position = {nm: -pl.offset * np.sign(pl.normal @ axes[nm]) for nm, pl in zip(names, planes)}
        for low, high in (("floor", "ceiling"), ("left wall", "right wall")):
            if position[low] >= position[high]:
                where = "above" if low == "floor" else "right of"
                return Verdict(False, f"your {low} lies {where} your {high}: swap the names")
    return Verdict(True, "your four planes are pairwise parallel or perpendicular and named by where they lie")


def smoothness(points, normal, offset, rms, root_lambda_min, *, tolerance: float = 1e-3,
               angle_tolerance: float = 0.01) -> Verdict:
    """One surface's ``rms`` distance of its ``points`` to the plane normal . p + offset = 0 and
    ``root_lambda_min``, the root of the least eigenvalue of their covariance (1/N) sum (p - c)(p - c)^T (metres),
    against their own values (relative ``tolerance``), telling the usual slips apart. Both right, they agree only
    for the TLS plane (to ``angle_tolerance``°)."""
    p, plane = as_points(points), Plane(normal, offset)
    given_rms = checks.real(rms, "rms", nonnegative=True)
    given_root = checks.real(root_lambda_min, "root_lambda_min", nonnegative=True)
    best, graph = fit_plane(p), fit_graph_plane(p)
    own_rms, lambda_min = rms_distance(p, plane), rms_distance(p, best) ** 2
    near = lambda given, value: abs(given - value) <= tolerance * value
    problems = []
    if not near(given_rms, own_rms):
        hints = ((plane_mean_distance(p, plane), "that is the mean distance, not the root of the mean square"),
                 (rms_distance(p, graph) / abs(graph.normal[2]), ("that is the RMS of the depth residuals of a "
                  "z = ax + by + c fit, which measures vertical distances, not distances to the plane")))
        hint = next((text for value, text in hints if near(given_rms, value)), "recompute it")
        problems.append(f"your RMS {_g(given_rms)} m is not that of the distances |n . p + d| of these points to "
                        f"your plane: {hint}")
    if not near(given_root, np.sqrt(lambda_min)):
        hints = ((lambda_min, "that is λ_min itself (m²): take its square root to compare it with the RMS"),
                 (np.sqrt(lambda_min * len(p)), "that is from the scatter matrix: divide it by N for the covariance"))
        hint = next((text for value, text in hints if near(given_root, value)),
                    "take the least eigenvalue of the covariance (1/N) Σ (p − p̄)(p − p̄)ᵀ, then its square root")
        problems.append(f"your √λ_min {_g(given_root)} is not that of these points: {hint}")
    tilt = plane.angle_to(best)
    if not problems and tilt > angle_tolerance:
        problems.append(f"your normal is {tilt:.2g}° from the least eigenvector of these points' covariance: your "
                        f"plane is not their TLS plane (fit it to them alone, by orthogonal distances), so its RMS "
                        f"exceeds √λ_min")
    if problems:
        return Verdict(False, "; ".join(problems))
    return Verdict(True, "your RMS distance is that of your plane's points and equals their √λ_min: your plane is "
                         "their TLS plane, and the two scores agree")
