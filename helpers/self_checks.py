"""Self-checks for the practice notebooks: what holds and what does not about a student's answer, in words.

Each check takes what the student computed (a coefficient list, a polynomial, a formula, a plane, a number),
tests the property that proves an answer right — equioscillation for a best uniform approximation,
orthogonality of the residual for a least-squares projection, every sample reproduced to the data's rounding
for an identified formula, the total-least-squares optimality conditions for a plane — and returns a
:class:`Verdict`. A failed verdict says where the answer goes wrong and which way to move, but never prints
the right answer: only the student's own numbers, rounded to two significant digits, and ratios.
Functions ``f`` and ``p`` are vectorised callables (numpy ufuncs, ``numpy.polynomial`` objects).

- Problem 1: :func:`taylor_terms` (a); :func:`minimax` (c); :func:`least_squares` (d); :func:`error_norms` (c), (d)
- Problem 2: :func:`break_location`, :func:`reproduces_samples`
- Problem 3: :func:`chebyshev_polynomial`, :func:`orthogonality` (a); :func:`length` (b)
- Problem 4: :func:`tls_plane` (a); :func:`ransac_inliers` (b), (c); :func:`hallway_planes` (d), (e); :func:`smoothness` (e)
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from itertools import combinations

import numpy as np
import sympy
from scipy import integrate, optimize

from helpers import checks
from helpers.pointcloud.planes import Plane, fit_graph_plane, unit_vector
from helpers.taylor import taylor_coefficients

__all__ = ["Verdict", "taylor_terms", "minimax", "least_squares", "error_norms", "reproduces_samples",
           "break_location", "chebyshev_polynomial", "orthogonality", "length", "tls_plane", "ransac_inliers",
           "hallway_planes", "smoothness"]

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

    def _repr_markdown_(self) -> str:
        """The verdict for Jupyter, Markdown's special characters escaped so the message shows as written."""
        return ("✅ " if self.passed else "❌ ") + re.sub(r"([\\`*_|<>\[\]#])", r"\\\1", self.message)


def _g(value: float) -> str:
    """Two significant digits, trailing zeros kept (0.70, 2.0e-08), so no answer can be read off."""
    return f"{value:#.2g}".rstrip(".")


def _x(value: float) -> str:
    """A position to two significant digits, as short as it goes (2, -1, 1.1)."""
    return f"{value:.2g}"


def _values(f, x: np.ndarray, name: str) -> np.ndarray:
    """``f(x)`` as a float array of ``x``'s shape (a constant is broadcast)."""
    checks.function(f, name)
    return np.broadcast_to(np.asarray(f(x), dtype=float), np.shape(x)).copy()


# ----------------------------------------------------------------------------------------------- problem 1
def _term(x, x0, k: int) -> str:
    """The name of the term of (x - x0)^k: "the constant term", "term x", "term (x - 1)^3"."""
    base = f"{x}" if x0 == 0 else f"({x} - {x0})"
    return "the constant term" if k == 0 else f"term {base}" + (f"^{k}" if k > 1 else "")


def taylor_terms(f_expr, x, x0, coefficients) -> Verdict:
    """The student's Taylor coefficients c_k of (x - x0)^k against f^(k)(x0)/k!, term by term (exact, sympy).

    ``coefficients``: c_0, c_1, ... (numbers or sympy expressions; floats are compared to 1e-12 relative), or
    the student's polynomial as a sympy expression in ``x``. The verdict names the first wrong term; a term
    counts as given when it is in the list, so a series of order N needs N + 1 coefficients. The exact
    coefficients are :func:`helpers.taylor.taylor_coefficients` (limits where f^(k)(x0) is 0/0, as sin(x)/x at 0);
    where f has no Taylor series at x0 (a kink, a jump, a pole or a branch point, seen in the derivatives up to
    order :data:`ANALYTIC_ORDER` at least) only an empty list is right.
    A coefficient that is not a finite number (nan, zoo, DiracDelta(0) from differentiating a kink) never matches."""
    f_expr, x0 = sympy.sympify(f_expr), sympy.sympify(x0)
    if isinstance(coefficients, sympy.Expr):
        shifted = sympy.Poly(sympy.expand(coefficients.subs(x, x + x0)), x)
        coefficients = shifted.all_coeffs()[::-1]
    coefficients = list(coefficients)
    try:
        exact = taylor_coefficients(f_expr, x, x0, max(len(coefficients) - 1, ANALYTIC_ORDER))
    except ValueError:  # not analytic at x0
        if not coefficients:
            return Verdict(True, f"f has no Taylor series about {x0}, and you give no terms")
        return Verdict(False, f"f has no Taylor series about {x0}: it is not analytic there (a kink, a jump, a pole "
                              f"or a branch point), so no coefficients are right; differentiating there misleads")
    if not coefficients:
        return Verdict(False, f"you give no terms, but f has a Taylor series about {x0}")
    for k, given in enumerate(coefficients):
        try:
            difference = abs(complex(sympy.N(sympy.sympify(given) - exact[k], 30)))
        except TypeError:  # not a number: an unevaluated derivative, DiracDelta(0), a free symbol
            difference = float("nan")
        if not difference <= 1e-12 * max(1.0, abs(complex(sympy.N(exact[k])))):  # nan never matches
            prime = "'" * k if k <= 3 else f"^({k})"
            shown = f"{given:.6g}" if isinstance(given, float) else f"{given}"
            return Verdict(False, f"{_term(x, x0, k)}: yours {shown}, which is not f{prime}({x0})/{k}!")
    return Verdict(True, f"all {len(coefficients)} terms match f^(k)({x0})/k! for k = 0..{len(coefficients) - 1}")


def _extrema(e, a: float, b: float, samples: int = 4001) -> tuple[np.ndarray, np.ndarray]:
    """The local extrema (x, e(x)) of e on [a, b], endpoints included: a grid of ``samples`` points, each
    interior grid extremum refined by bounded scalar maximisation of ±e between its neighbours."""
    grid = np.linspace(a, b, samples)
    v = _values(e, grid, "f - p")
    slope = np.diff(v)
    inner = np.flatnonzero(slope[:-1] * slope[1:] < 0) + 1
    xs, es = [a], [v[0]]
    for i in inner:
        sign = 1.0 if v[i] >= 0 else -1.0
        best = optimize.minimize_scalar(lambda t: -sign * float(e(t)), bounds=(grid[i - 1], grid[i + 1]),
                                        method="bounded", options={"xatol": 1e-12})
        t = best.x if -best.fun >= sign * v[i] else grid[i]
        xs.append(float(t)), es.append(float(e(t)))
    xs.append(b), es.append(v[-1])
    return np.array(xs), np.array(es)


def _alternations(es: np.ndarray, level: float) -> int:
    """How many points of alternating sign the extrema of modulus >= ``level`` give (same-sign runs merged)."""
    s = np.sign(es[np.abs(es) >= level])
    s = s[s != 0]
    return 0 if s.size == 0 else 1 + int(np.count_nonzero(s[1:] != s[:-1]))


def minimax(f, p, a, b, degree, *, tolerance: float = 1e-3) -> Verdict:
    """Is p the best uniform approximation of degree <= n to f on [a, b]? (Chebyshev's theorem.)

    True exactly when e = f - p reaches max |e| with alternating signs at n + 2 or more points; a point counts
    when |e| there is within ``tolerance`` (relative) of max |e|. If not, the verdict says where |e| peaks,
    the level at which e does alternate at n + 2 points (the de la Vallée Poussin lower bound: no p of degree
    <= n does better), and where to lower the error. Units: those of f."""
    n, (a, b) = checks.integer(degree, "degree", minimum=0), checks.interval(a, b)
    tol = checks.real(tolerance, "tolerance", positive=True)
    if hasattr(p, "trim") and p.trim().degree() > n:
        return Verdict(False, f"your p has degree {p.trim().degree()}, more than {n}")
    xs, es = _extrema(lambda t: _values(f, t, "f") - _values(p, t, "p"), a, b)
    peak = float(np.max(np.abs(es)))
    count = _alternations(es, (1 - tol) * peak)
    if peak == 0:
        return Verdict(True, "your p equals f on the whole interval: no polynomial does better")
    if count >= n + 2:
        return Verdict(True, f"your error reaches its maximum modulus {_g(peak)} with alternating signs at "
                             f"{count} points (at least {n + 2} needed): equioscillating, so p is the best")
    levels = [lv for lv in sorted(set(np.abs(es)), reverse=True) if _alternations(es, lv) >= n + 2]
    at = xs[np.abs(es) >= (1 - tol) * peak]
    where = " and ".join(f"x = {_x(t)}" for t in at[:3])
    ends = all(min(t - a, b - t) <= 1e-9 * (b - a) for t in at)
    move = "at the ends" if ends else "near " + where
    head = f"your error peaks at {where} with {_g(peak)}"
    if not levels:
        return Verdict(False, f"{head} but alternates in sign at only {_alternations(es, 0)} of its extrema "
                              f"(at least {n + 2} needed): not equioscillating; lower the error {move}")
    ratio = peak / levels[0]
    excess = f"{ratio:.2g} times that" if ratio >= 1.1 else f"{100 * (ratio - 1):.2g}% above it"
    return Verdict(False, f"{head} but alternates at {n + 2} points only up to {_g(levels[0])} (the peak is "
                          f"{excess}): not equioscillating; lower the error {move}")


def _moments(e, a: float, b: float, n: int) -> np.ndarray:
    """<e, x^k> / (||e|| ||x^k||) for k = 0..n on [a, b] (continuous inner product, by quad): 0 when orthogonal."""
    norm_e = float(np.sqrt(integrate.quad(lambda t: e(t) ** 2, a, b, limit=200, epsabs=0)[0]))
    out = np.zeros(n + 1)
    for k in range(n + 1 if norm_e > 0 else 0):
        scale = norm_e * np.sqrt((b ** (2 * k + 1) - a ** (2 * k + 1)) / (2 * k + 1))  # Cauchy-Schwarz bound
        out[k] = integrate.quad(lambda t: e(t) * t**k, a, b, limit=200, epsabs=1e-9 * scale)[0] / scale
    return out


def least_squares(f, p, a, b, degree, *, tolerance: float = 1e-3) -> Verdict:
    """Is p the continuous least-squares polynomial of degree <= n to f on [a, b]?

    True when the residual e = f - p is orthogonal to 1, x, ..., x^n: |<e, x^k>| <= tolerance ||e|| ||x^k||
    with <u, v> = integral_a^b u v dx. If not, the verdict says whether e is orthogonal on N equispaced
    samples instead (a discrete fit: sum_i e(x_i) x_i^k = 0, the N of :data:`COMMON_SAMPLE_COUNTS` that fits
    best, to the same tolerance), or else how far each moment is from 0."""
    n, (a, b) = checks.integer(degree, "degree", minimum=0), checks.interval(a, b)
    tol = checks.real(tolerance, "tolerance", positive=True)
    e = lambda t: _values(f, np.asarray(t, float), "f") - _values(p, np.asarray(t, float), "p")  # noqa: E731
    moments = _moments(e, a, b, n)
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
    """The student's L∞ error ``sup`` = max |f - p| and L2 error ``l2`` = (integral_a^b (f - p)^2 dx)^(1/2) on
    [a, b] against their own p (relative ``tolerance``). Names the usual slips: the squared L2 norm, the
    mean square integral/(b - a) or its root, a maximum that misses the ends."""
    (a, b), tol = checks.interval(a, b), checks.real(tolerance, "tolerance", positive=True)
    e = lambda t: _values(f, np.asarray(t, float), "f") - _values(p, np.asarray(t, float), "p")  # noqa: E731
    true_sup = float(np.max(np.abs(_extrema(e, a, b)[1])))
    square = integrate.quad(lambda t: float(e(t)) ** 2, a, b, limit=200)[0]
    slips = {"the square of the L2 norm": square, "the mean-square error (divided by b - a)": square / (b - a),
             "the root-mean-square error": np.sqrt(square / (b - a))}
    problems, sup, l2 = [], checks.real(sup, "sup"), checks.real(l2, "l2")
    if abs(sup - true_sup) > tol * true_sup:
        ends = max(abs(float(e(a))), abs(float(e(b)))) >= (1 - tol) * true_sup
        hint = " (it is reached at an end of the interval)" if sup < true_sup and ends else ""
        problems.append(f"your L∞ error {_g(sup)} is {'below' if sup < true_sup else 'above'} max |f - p|{hint}")
    if abs(l2 - np.sqrt(square)) > tol * np.sqrt(square):
        slip = [name for name, v in slips.items() if abs(l2 - v) <= tol * v]
        what = f"that is {slip[0]}" if slip else ("too small" if l2 < np.sqrt(square) else "too large")
        problems.append(f"your L2 error {_g(l2)} is not (∫ (f - p)² dx)^(1/2): {what}")
    if problems:
        return Verdict(False, "; ".join(problems))
    return Verdict(True, f"your L∞ error {_g(sup)} and L2 error {_g(l2)} are those of your p")


# ----------------------------------------------------------------------------------------------- problem 2
def _rounding(y: np.ndarray, digits: int) -> np.ndarray:
    """Half a unit in the last of ``digits`` significant digits of each sample (a zero sample takes the
    smallest nonzero sample's), plus 16 ulps of max |y| for the arithmetic of evaluating a formula."""
    size = np.abs(y)
    size = np.where(size > 0, size, np.min(size[size > 0]) if np.any(size > 0) else 1.0)
    half_unit = 0.5 * 10.0 ** (np.floor(np.log10(size)) - digits + 1)
    return half_unit + 16 * np.finfo(float).eps * float(np.max(np.abs(y)))


def reproduces_samples(x, y, g, digits) -> Verdict:
    """Does the formula g reproduce every sample y_i = g(x_i) to the data's rounding?

    ``digits``: the significant digits the samples were written with (problem2.txt: 15). A sample counts as
    reproduced when |g(x_i) - y_i| is at most half a unit in its last digit (see :func:`_rounding`)."""
    x, y = checks.real_array(x, "x", ndim=1), checks.real_array(y, "y", ndim=1)
    if x.shape != y.shape:
        raise ValueError(f"x, y: need the same number of samples, got {x.size} and {y.size}")
    tol = _rounding(y, checks.integer(digits, "digits", minimum=1))
    ratio = np.abs(_values(g, x, "g") - y) / tol
    worst = int(np.argmax(ratio))
    misfit = f"{ratio[worst] * tol[worst]:.1e} at x = {x[worst]:g}"
    if ratio[worst] <= 1:
        return Verdict(True, f"your formula reproduces all {x.size} samples to the data's rounding ({digits} "
                             f"significant digits): largest misfit {misfit}")
    return Verdict(False, f"your formula misses {int(np.count_nonzero(ratio > 1))} of {x.size} samples by more "
                          f"than the data's rounding ({digits} significant digits): the largest misfit is {misfit}, "
                          f"{ratio[worst]:.1e} times the rounding there")


def break_location(x, y, b, *, digits: int = 15, max_order: int = 8) -> Verdict:
    """Is ``b`` the break of a piecewise polynomial where the finite differences say?

    The k-th difference of equispaced samples of a polynomial of degree < k vanishes (to the rounding, at
    most 2^k times half a unit; a margin of 4 on that). Take the lowest order k at which the nonzero k-th
    differences are at most k consecutive ones (local to one break): each spans [x_i, x_(i+k)], and a break at b makes nonzero exactly
    the spans with b strictly inside. The verdict says whether b gives that set, else which way to move b."""
    x, y = checks.real_array(x, "x", ndim=1, min_rows=3), checks.real_array(y, "y", ndim=1)
    h, b = np.diff(x), checks.real(b, "b")
    if x.shape != y.shape or np.ptp(h) > 1e-9 * abs(h[0]) or h[0] <= 0:
        raise ValueError("x: need increasing, equally spaced samples, one per y")
    noise = np.max(_rounding(y, checks.integer(digits, "digits", minimum=1)))
    for k in range(1, min(max_order, x.size - 1) + 1):
        nonzero = np.flatnonzero(np.abs(np.diff(y, k)) > 4 * 2**k * noise)
        if 0 < nonzero.size <= k and np.all(np.diff(nonzero) == 1):
            break
    else:
        return Verdict(False, f"the differences of order up to {max_order} show no single local break")
    near = 1e-9 * h[0]  # a b within round-off of a sample is that sample (e.g. a mean of stencil centres)
    straddle = np.flatnonzero((x[:-k] < b - near) & (b + near < x[k:]))
    if np.array_equal(straddle, nonzero):
        return Verdict(True, f"your break x = {b:g} is where the differences say: the order-{k} differences "
                             f"vanish to the data's rounding except the {nonzero.size} whose samples lie on "
                             f"both sides of it")
    centre = float(np.mean((x[nonzero] + x[nonzero + k]) / 2))
    side = "right" if centre > b else "left"
    return Verdict(False, f"your break x = {b:g} is not where the order-{k} differences say: the ones that do "
                          f"not vanish have samples on both sides of a point to the {side} of yours; move it {side}")


# ----------------------------------------------------------------------------------------------- problem 3
def _cos_polynomial(n: int, x: sympy.Symbol) -> sympy.Expr:
    """The polynomial q with q(cos θ) = cos nθ: cos nθ expanded in cos θ and sin² θ = 1 - cos² θ (sympy)."""
    theta = sympy.Dummy("theta")
    expanded = sympy.expand(sympy.expand_trig(sympy.cos(n * theta)))
    expanded = expanded.subs(sympy.sin(theta), sympy.sqrt(1 - sympy.cos(theta) ** 2))
    return sympy.expand(expanded.subs(sympy.cos(theta), x))


def chebyshev_polynomial(n, expr, x) -> Verdict:
    """Is ``expr`` (a sympy polynomial in ``x``) the Chebyshev polynomial T_n, i.e. T_n(cos θ) = cos nθ?

    Compared coefficient by coefficient with cos nθ expanded in powers of cos θ; the verdict names the
    lowest power whose coefficient is wrong, without its value."""
    n = checks.integer(n, "n", minimum=0)
    difference = sympy.expand(sympy.sympify(expr) - _cos_polynomial(n, x))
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
    """The integral <T_m, T_n> becomes under x = cos θ, written out: "∫_0^π cos 6θ cos 7θ dθ"."""
    if m == n:
        return "∫_0^π dθ" if n == 0 else f"∫_0^π cos² {n}θ dθ"
    return f"∫_0^π cos {m}θ cos {n}θ dθ"


def orthogonality(value, m, n, *, tolerance: float = 1e-9) -> Verdict:
    """The student's <T_m, T_n> = integral_-1^1 T_m T_n (1 - x²)^(-1/2) dx, against its exact value
    (with x = cos θ it is integral_0^π cos mθ cos nθ dθ). Absolute ``tolerance``; hints, never the value."""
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
    """The student's length ||T_n|| = <T_n, T_n>^(1/2) under the weight (1 - x²)^(-1/2) on [-1, 1], against
    the exact one (dimensionless); says so when the value given is the squared length <T_n, T_n> instead.

    ``n``: an integer >= 0, or a sympy Symbol declared positive (the length for every n >= 1, part (b)).
    ``value``: a number or a sympy expression (for a symbolic n, one that simplifies to a number)."""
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
def _unit_plane(normal, offset) -> tuple[np.ndarray, float]:
    """The plane normal . p + offset = 0 with a unit normal (:class:`~helpers.pointcloud.Plane`'s; ValueError for
    a zero normal)."""
    plane = Plane(normal, offset)
    return plane.normal, plane.offset


def _angle(u: np.ndarray, v: np.ndarray) -> float:
    """Angle between two lines with directions u, v, in degrees, in [0, 90] (:meth:`Plane.angle_to`)."""
    return Plane(u, 0.0).angle_to(Plane(v, 0.0))


def tls_plane(points, normal, offset, mean_distance=None, *, angle_tolerance: float = 0.01,
              tolerance: float = 1e-3) -> Verdict:
    """Is normal . p + offset = 0 the total-least-squares plane of ``points`` (N x 3, metres)?

    The TLS plane minimises the sum of squared orthogonal distances; it passes through the centroid c and
    its normal is the eigenvector of the scatter matrix sum (p - c)(p - c)^T of the smallest eigenvalue.
    Checked: |n . c + d| <= tolerance x RMS spread, the normal within ``angle_tolerance`` degrees of that
    eigenvector, and (if given) ``mean_distance`` = mean |n . p + d| of the student's plane (relative tolerance).
    Pass the computed values, not printed roundings: a normal rounded to 3 decimals is off by up to 0.05°."""
    p = checks.real_array(points, "points", ndim=2, columns=3, min_rows=3)
    n, d = _unit_plane(normal, offset)
    c = p.mean(axis=0)
    values, vectors = np.linalg.eigh((p - c).T @ (p - c) / len(p))
    problems = []
    if abs(n @ c + d) > tolerance * np.sqrt(np.trace((p - c).T @ (p - c)) / len(p)):
        problems.append(f"your plane misses the centroid of the points by {abs(n @ c + d):.1e} m")
    tilt = _angle(n, vectors[:, 0])
    if tilt > angle_tolerance:
        problems.append(f"your normal is {tilt:.2g}° from the eigenvector of the smallest eigenvalue of the "
                        f"scatter matrix (a fit of z = ax + by + c minimises vertical distances, not orthogonal ones)")
    if mean_distance is not None:
        mean, rms = float(np.mean(np.abs(p @ n + d))), float(np.sqrt(np.mean((p @ n + d) ** 2)))
        given = checks.real(mean_distance, "mean_distance", nonnegative=True)
        if abs(given - mean) > tolerance * mean:
            what = "that is the RMS distance" if abs(given - rms) <= tolerance * rms else "recompute it"
            problems.append(f"your mean distance {_g(given)} m is not the mean of |n . p + d| over the points: {what}")
    if problems:
        return Verdict(False, "; ".join(problems))
    return Verdict(True, "your plane passes through the centroid and its normal is the eigenvector of the "
                         "smallest eigenvalue: the TLS plane" + ("" if mean_distance is None else
                                                                  ", and your mean distance is its own"))


def _threshold(threshold, count: int) -> tuple[np.ndarray | float, str]:
    """An inlier threshold in metres, one for all points or one per point (as a noise model gives), and its text."""
    if np.ndim(threshold) == 0:
        t = checks.real(threshold, "threshold", positive=True)
        return t, f"{t:g} m"
    t = checks.real_array(threshold, "threshold", ndim=1, positive=True)
    checks.length(t, "threshold", count, "values, one per point")
    return t, f"their thresholds ({t.min():.2g} to {t.max():.2g} m)"


def ransac_inliers(points, normal, offset, threshold, reference_count, *, tolerance: float = 0.01) -> Verdict:
    """The student's plane's inliers (points with |n . p + d| <= ``threshold`` metres, one value or one per
    point) against a reference count (RANSAC's, on the same points and threshold): passed when within
    ``tolerance`` (relative) of it or above. Fewer inliers: the plane is pulled off the surface (by clutter, or
    a non-robust fit)."""
    p = checks.real_array(points, "points", ndim=2, columns=3)
    n, d = _unit_plane(normal, offset)
    t, within = _threshold(threshold, len(p))
    reference = checks.integer(reference_count, "reference_count", minimum=1)
    count = int(np.count_nonzero(np.abs(p @ n + d) <= t))
    if count >= (1 - tolerance) * reference:
        return Verdict(True, f"your plane has {count:,} inliers within {within}, as many as the reference finds "
                             f"(to {tolerance:.0%}) or more")
    return Verdict(False, f"your plane has {count:,} inliers within {within}, only {count / reference:.0%} of the "
                          f"reference's: something off the surface is pulling it; fit to the consensus set only")


def hallway_planes(normals, names, offsets=None, *, up=(0.0, -1.0, 0.0), right=(1.0, 0.0, 0.0),
                   angle_tolerance: float = 5.0) -> Verdict:
    """Are the hallway's four planes pairwise parallel or perpendicular, and named by position?

    Every pair of normals must be within ``angle_tolerance`` degrees of parallel or perpendicular; "floor"
    and "ceiling" along ``up``, "left wall" and "right wall" along ``right`` (camera frame: y down, x right).
    With ``offsets`` (n . p + offset = 0), the floor must lie lower along ``up`` than the ceiling, and the
    left wall lower along ``right`` than the right wall."""
    checks.length(normals, "normals", 4, "normals, one per surface")
    if offsets is not None:
        checks.length(offsets, "offsets", 4, "offsets, one per surface")
    planes = [_unit_plane(nv, 0.0 if offsets is None else offsets[k]) for k, nv in enumerate(normals)]
    units = [nv for nv, _ in planes]
    up, right = unit_vector(up, "up"), unit_vector(right, "right")  # directions: no sign convention
    axes = {"floor": up, "ceiling": up, "left wall": right, "right wall": right}
    if sorted(names) != sorted(axes):
        raise ValueError(f"names: need each of {sorted(axes)} once, got {list(names)}")
    for (i, u), (j, v) in combinations(enumerate(units), 2):
        angle = _angle(u, v)
        if min(angle, 90 - angle) > angle_tolerance:
            return Verdict(False, f"your {names[i]} and {names[j]} meet at {angle:.2g}°: "
                                  f"neither parallel nor perpendicular")
    for name, u in zip(names, units):
        if _angle(u, axes[name]) > angle_tolerance:
            return Verdict(False, f"your {name} is not perpendicular to the {'up' if axes[name] is up else 'right'} "
                                  f"direction: is it named by where it lies?")
    if offsets is not None:
        # along an axis a, the plane n . p + d = 0 lies at a . p = -d sign(n . a) (n nearly parallel to a)
        position = {nm: -d * np.sign(nv @ axes[nm]) for nm, (nv, d) in zip(names, planes)}
        for low, high in (("floor", "ceiling"), ("left wall", "right wall")):
            if position[low] >= position[high]:
                where = "above" if low == "floor" else "right of"
                return Verdict(False, f"your {low} lies {where} your {high}: swap the names")
    return Verdict(True, "your four planes are pairwise parallel or perpendicular and named by where they lie")


def _graph_fit_rms(p: np.ndarray) -> float:
    """RMS of the depth residuals z - (ax + by + c) of the least-squares fit of z on x and y (metres): the
    distances to :func:`~helpers.pointcloud.fit_graph_plane`'s plane over its normal's z component."""
    graph = fit_graph_plane(p)
    return float(np.sqrt(np.mean((graph.distance(p) / graph.normal[2]) ** 2)))


def smoothness(points, normal, offset, rms, root_lambda_min, *, tolerance: float = 1e-3,
               angle_tolerance: float = 0.01) -> Verdict:
    """The two smoothness scores of one surface: ``rms``, the RMS distance sqrt(mean (n . p + d)^2) of its
    ``points`` (N x 3, metres) to the student's plane normal . p + offset = 0, and ``root_lambda_min``,
    sqrt of the least eigenvalue of their covariance C = (1/N) sum (p - c)(p - c)^T (metres).

    Each is compared with what the student's own plane and points give (relative ``tolerance``); a wrong one is
    told apart from λ_min itself (m²), the scatter matrix (no 1/N), the mean distance and the depth residuals of
    a z = ax + by + c fit. Both right, they agree only when the plane is the TLS plane of these points: its normal
    within ``angle_tolerance`` degrees of the least eigenvector of C."""
    p = checks.real_array(points, "points", ndim=2, columns=3, min_rows=3)
    n, d = _unit_plane(normal, offset)
    given_rms = checks.real(rms, "rms", nonnegative=True)
    given_root = checks.real(root_lambda_min, "root_lambda_min", nonnegative=True)
    distances = p @ n + d
    own_rms = float(np.sqrt(np.mean(distances ** 2)))
    eigenvalues, eigenvectors = np.linalg.eigh(np.cov(p.T, bias=True))
    lambda_min = max(float(eigenvalues[0]), 0.0)
    near = lambda given, value: abs(given - value) <= tolerance * value  # noqa: E731
    problems = []
    if not near(given_rms, own_rms):
        hints = ((float(np.mean(np.abs(distances))), "that is the mean distance, not the root of the mean square"),
                 (_graph_fit_rms(p), "that is the RMS of the depth residuals of a z = ax + by + c fit, which "
                                     "measures vertical distances, not distances to the plane"))
        hint = next((text for value, text in hints if near(given_rms, value)), "recompute it")
        problems.append(f"your RMS {_g(given_rms)} m is not that of the distances |n . p + d| of these points to "
                        f"your plane: {hint}")
    if not near(given_root, np.sqrt(lambda_min)):
        hints = ((lambda_min, "that is λ_min itself (m²): take its square root to compare it with the RMS"),
                 (np.sqrt(lambda_min * len(p)), "that is from the scatter matrix: divide it by N for the covariance"))
        hint = next((text for value, text in hints if near(given_root, value)),
                    "take the least eigenvalue of the covariance (1/N) Σ (p − p̄)(p − p̄)ᵀ, then its square root")
        problems.append(f"your √λ_min {_g(given_root)} is not that of these points: {hint}")
    tilt = _angle(n, eigenvectors[:, 0])
    if not problems and tilt > angle_tolerance:
        problems.append(f"your normal is {tilt:.2g}° from the least eigenvector of these points' covariance: your "
                        f"plane is not their TLS plane (fit it to them alone, by orthogonal distances), so its RMS "
                        f"exceeds √λ_min")
    if problems:
        return Verdict(False, "; ".join(problems))
    return Verdict(True, "your RMS distance is that of your plane's points and equals their √λ_min: your plane is "
                         "their TLS plane, and the two scores agree")
