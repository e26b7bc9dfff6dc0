"""Identify the simplest analytic description of samples: breakpoints, then a sparse fit per piece.

``identify(x, y)`` splits where a finite difference of the samples jumps (a breakpoint) and on each piece picks
the fewest candidate functions (:mod:`helpers.candidates`) that reproduce the samples to their rounding
(:func:`helpers.sparse_fit.sparse_fit`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np
import sympy
from scipy.optimize import brentq

from helpers import checks
from helpers.candidates import Atom, Piece, candidates, significant, tolerance
from helpers.samples import MIN_SAMPLES as MIN_PIECE
from helpers.samples import check_samples
from helpers.sparse_fit import MAX_LIMIT, rounding_noise, sparse_fit

MIN_CONTRAST = 10.0  # a break must stand out this much above the differences' background
MAX_MATRIX = 4_000_000  # largest design matrix (samples x candidates, 32 MB) the search may build


@dataclass(frozen=True)
class BreakEstimate:
    """Where the finite differences jump most: the stencil y[index..index+order] straddles a break.
    ``contrast`` = |D^m y| there / (its largest value on the flanks + noise of D^m y), at the best order m."""

    index: int
    order: int
    contrast: float


def locate_break(y: np.ndarray, *, digits: int = 15, max_order: int = 8, noise: float | None = None,
                 min_contrast: float = MIN_CONTRAST) -> BreakEstimate:
    """The most isolated jump of the differences D^m y_i = sum_k (-1)^(m-k) C(m, k) y_(i+k), m = 1..max_order.

    A smooth piece at spacing h has D^m y ~ (omega h)^m, while a jump of the j-th derivative gives D^m y ~ 2^m h^j
    at the stencils straddling it.  Each |D^m y_i| is compared with the largest |D^m y| on its flanks (the 2(m + 1)
    values on each side beyond the m + 1 nearest) plus sqrt(C(2m, m)) * noise, where noise is max sigma_i
    (:func:`helpers.sparse_fit.rounding_noise`, or ``noise`` when given, units of y).  The largest ratio wins.
    ValueError when it is below ``min_contrast``: no stencil stands out, so there is no break to locate.
    """
    y = checks.real_array(y, "y", ndim=1, min_rows=4)
    checks.integer(max_order, "max_order", minimum=1)
    noise = float(np.max(rounding_noise(y, digits))) if noise is None else noise
    best = BreakEstimate(0, 1, 0.0)
    for m in range(1, min(max_order, y.size - 3) + 1):
        d = np.abs(np.diff(y, m))
        gap, width = m + 1, 2 * (m + 1)
        padded = np.r_[np.zeros(gap + width), d, np.zeros(gap + width)]
        windows = np.lib.stride_tricks.sliding_window_view(padded, width).max(axis=1)  # windows[k]: padded[k:k+width]
        left, right = windows[:d.size], windows[2 * gap + width + 1:][:d.size]  # d[i-gap-width:i-gap], d[i+gap+1:...]
        flanks = np.maximum(left, np.r_[right, np.zeros(d.size - right.size)])
        ratio = d / (flanks + noise * math.sqrt(math.comb(2 * m, m)) + 1e-300)
        i = int(np.argmax(ratio))
        if ratio[i] > best.contrast:
            best = BreakEstimate(i, m, float(ratio[i]))
    if best.contrast < min_contrast:
        raise ValueError(f"y: no stencil stands out, so no break is located: the most isolated jump of the "
                         f"differences (order {best.order}) is {best.contrast:.2g} times its surroundings, below "
                         f"{min_contrast:g} (a smooth function, or a break too faint for the rounding)")
    return best


def vanishing_order(y: np.ndarray, sigma: np.ndarray, max_order: int = 8) -> int:
    """The lowest order k with every |D^k y_i| <= 100 * 2^k * max sigma_i (zero to rounding): the degree of a
    polynomial piece plus one.  ValueError when no order up to ``max_order`` vanishes."""
    y = checks.real_array(y, "y", ndim=1)
    for k in range(1, min(max_order, y.size - 2) + 1):
        if np.max(np.abs(np.diff(y, k))) <= 100 * 2**k * float(np.max(sigma)):
            return k
    raise ValueError(f"y: no order of differences up to {min(max_order, y.size - 2)} vanishes to rounding: "
                     f"not a polynomial piece of degree < {max_order}")


@dataclass(frozen=True)
class IdentifiedFunction:
    """A piecewise sum of candidate functions; piece k covers (lo_k, hi_k], the first also its lo.
    ``resolution[k]`` (units of x): how well the data pin down breakpoint k (0 at a shared sample)."""

    pieces: tuple[Piece, ...]
    resolution: tuple[float, ...] = ()

    @property
    def breakpoints(self) -> tuple[float, ...]:
        return tuple(p.hi for p in self.pieces[:-1])

    def __call__(self, x: np.ndarray | float) -> np.ndarray:
        """The piece covering each x (at a breakpoint the left one; beyond the samples the first or last)."""
        x = np.asarray(x, dtype=float)
        k = np.searchsorted(np.array(self.breakpoints), x, side="left")
        return np.select([k == i for i in range(len(self.pieces))], [p(x) for p in self.pieces])

    def _point(self, v: float, k: int) -> str:
        """End point or breakpoint k - 1, with the digits its resolution supports."""
        r = self.resolution[k - 1] if 0 < k < len(self.pieces) and self.resolution else 0.0
        return format(float(v), ".12g") if r == 0 or v == 0 else ("-" if v < 0 else "") + significant(v, r)

    def interval_latex(self, i: int, latex: bool = True) -> str:
        """Piece i's interval in LaTeX (``0 \\le x \\le 5``, ``5 < x \\le 10``) or plain text."""
        p, le = self.pieces[i], (r"\le" if latex else "<=")
        return f"{self._point(p.lo, i)} {le if i == 0 else '<'} x {le} {self._point(p.hi, i + 1)}"

    def __str__(self) -> str:
        formulas = [str(p) for p in self.pieces]
        width = max(len(f) for f in formulas)
        return "\n".join(f"{f.ljust(width)}   for {self.interval_latex(i, False)}" for i, f in enumerate(formulas))

    def latex(self) -> str:
        """``f(x) = ...`` in LaTeX, a ``cases`` environment when there are several pieces."""
        if len(self.pieces) == 1:
            return rf"f(x) = {self.pieces[0].latex()}, \quad {self.interval_latex(0)}"
        rows = r" \\ ".join(f"{p.latex()} & {self.interval_latex(i)}" for i, p in enumerate(self.pieces))
        return rf"f(x) = \begin{{cases}} {rows} \end{{cases}}"

    def _repr_latex_(self) -> str:
        return f"$$ {self.latex()} $$"

    def sympy(self, x: sympy.Symbol) -> list[sympy.Expr]:
        """Each piece's formula in sympy: coefficients that are simple fractions within their uncertainty
        as exact rationals, the others as floats with the digits the data support."""
        def coef(p: Piece, j: int) -> sympy.Expr:
            f = p.exact_coefficient(j)
            if f is not None:
                return sympy.Rational(f.numerator, f.denominator)
            c = p.coefficients[j]
            tol = tolerance(p.uncertainties[j] if p.uncertainties else 1e-12 * abs(c), c)
            return sympy.Float(("-" if c < 0 else "") + significant(c, tol))

        return [sum((coef(p, j) * a.sympy(x) for j, a in enumerate(p.atoms)), sympy.Integer(0)) for p in self.pieces]


def piece_candidates(x0: float, xn: float, lo: float, hi: float, max_degree: int = 8,
                     max_frequency: int = 10) -> tuple[Atom, ...]:
    """Candidates for a piece covering [lo, hi] of data spanning [x0, xn]: the powers, the sinusoids of the
    whole span (the course's basis, shared by all pieces), then those of the piece's own span when it differs."""
    atoms = candidates(x0, xn, max_degree, max_frequency)
    if (lo, hi) == (x0, xn):
        return atoms

    def known(w: Atom) -> bool:  # the same function as a whole-span sinusoid (same omega, phase mod 2 pi)
        return any(a.kind == w.kind and math.isclose(a.omega, w.omega, rel_tol=1e-12)
                   and abs((t := a.omega * (w.a - a.a) / (2 * math.pi)) - round(t)) < 1e-9 for a in atoms)

    return atoms + tuple(w for w in candidates(lo, hi, 0, max_frequency)[1:] if not known(w))


@dataclass
class _Search:
    """The search of :func:`identify`: sparse fits of samples i..j and their best splits, each remembered."""

    x: np.ndarray
    y: np.ndarray
    sigma: np.ndarray
    max_degree: int
    max_frequency: int
    max_terms: int
    max_pieces: int
    fits: dict = field(default_factory=dict)
    found: dict = field(default_factory=dict)
    contrast: dict = field(default_factory=dict)  # (i, j) -> the clearest jump's contrast, where none sufficed

    def fit(self, i: int, j: int) -> Piece | None:
        """The sparse fit of samples i..j (inclusive) by :func:`piece_candidates`, or None."""
        if (i, j) not in self.fits:
            x = self.x
            atoms = piece_candidates(x[0], x[-1], x[i], x[j], self.max_degree, self.max_frequency)
            p = sparse_fit(x[i:j + 1], self.y[i:j + 1], atoms, noise=self.sigma[i:j + 1], max_terms=self.max_terms)
            self.fits[i, j] = None if p is None else replace(p, first=i, last=j)
        return self.fits[i, j]

    def solve(self, i: int, j: int) -> tuple[Piece, ...] | None:
        """The best pieces for samples i..j: one fit, else the best split at the break the differences show."""
        if (i, j) not in self.found:
            single = self.fit(i, j)
            self.found[i, j] = (single,) if single is not None else None
            if single is None and self.max_pieces > 1 and j - i + 1 >= 2 * MIN_PIECE - 1:
                self.found[i, j] = self.split(i, j)
        return self.found[i, j]

    def locate(self, i: int, j: int) -> tuple[int, int] | None:
        """The samples start..stop that may hold the break in i..j, from the differences of every s-th sample,
        s = 1, 2, 4, ... (a coarser step lifts a derivative's jump above the noise); None if none stands out."""
        _require_uniform(self.x[i:j + 1])
        noise = float(np.max(self.sigma[i:j + 1]))
        stride, clearest = 1, 0.0
        while (j - i) // stride + 1 >= 2 * MIN_PIECE - 1:
            est = locate_break(self.y[i:j + 1:stride], noise=noise, min_contrast=0.0)
            if est.contrast >= MIN_CONTRAST:
                start = i + stride * est.index
                return start, start + stride * (est.order + 1)
            clearest = max(clearest, est.contrast)
            stride *= 2
        self.contrast[i, j] = clearest  # recorded only when no step located it
        return None

    def shortlist(self, i: int, j: int, window: tuple[int, int]) -> range:
        """The samples p of the window where the break may sit: when the samples either side of it fit one
        piece each, those that the left formula reproduces up to and the right one beyond (to 10 MAX_LIMIT sigma)."""
        lo, hi = window[0] - 1, window[1]
        left = self.fit(i, lo - 1) if lo - i >= MIN_PIECE else None
        right = self.fit(hi + 1, j) if j - hi >= MIN_PIECE else None
        if left is None or right is None:
            return range(lo, hi)
        t = np.arange(lo, hi + 1)
        fits = lambda piece: np.abs(self.y[t] - piece(self.x[t])) <= 10 * MAX_LIMIT * self.sigma[t]
        left_fails, right_fails = np.flatnonzero(~fits(left)), np.flatnonzero(~fits(right))
        first = lo + int(right_fails[-1]) if right_fails.size else lo
        last = lo + int(left_fails[0]) if left_fails.size else hi
        return range(first, min(last, hi))

    def split(self, i: int, j: int) -> tuple[Piece, ...] | None:
        """The best split of samples i..j at a shared sample p or a gap p, p + 1 near the located break."""
        window = self.locate(i, j)
        if window is None:
            return None
        best, best_score = None, None
        for p in self.shortlist(i, j, window):
            for q in (p, p + 1):
                if p - i + 1 < MIN_PIECE or j - q + 1 < MIN_PIECE or (q == p and p < window[0]):
                    continue
                left = self.solve(i, p)
                if left is None or (best_score is not None and
                                    (len(left) + 1, sum(len(t.atoms) for t in left) + 1) > best_score[:2]):
                    continue  # no right side could make this split the best: do not fit it
                right = self.solve(q, j)
                if right is None or len(left) + len(right) > self.max_pieces:
                    continue
                score = (len(left) + len(right), sum(len(t.atoms) for t in left + right), q - p,
                         sum(t.rms_residual for t in left + right))
                if best_score is None or score < best_score:
                    best, best_score = left + right, score
        return best


def _check_search(x: np.ndarray, y: np.ndarray, max_degree: int, max_frequency: int, max_terms: int,
                  max_pieces: int) -> None:
    """Refuse at once a search that cannot finish, overflows, or has no digits to work with."""
    checks.integer(max_degree, "max_degree", minimum=0)
    checks.integer(max_frequency, "max_frequency", minimum=0)
    checks.integer(max_pieces, "max_pieces", minimum=1)
    checks.integer(max_terms, "max_terms", minimum=1)
    size = x.size * (max_degree + 1 + 4 * max_frequency)  # powers, then sinusoids of the span and of a piece
    if size > MAX_MATRIX:
        raise ValueError(f"max_degree, max_frequency: {max_degree} and {max_frequency} on {x.size} samples need a "
                         f"design matrix of {size:,} numbers (more than {MAX_MATRIX:,}): lower them")
    if max_degree * math.log10(max(float(np.max(np.abs(x))), 1.0)) > 300:
        raise ValueError(f"x: |x| up to {np.max(np.abs(x)):.3g} overflows x^{max_degree} in double precision; "
                         f"rescale x (to [0, 1], say) or lower max_degree")
    if 0 < np.max(np.abs(y)) < np.finfo(float).tiny:
        raise ValueError(f"y: every sample is subnormal (|y| < {np.finfo(float).tiny:.3g}), so none holds its "
                         f"significant digits; multiply y by a power of ten first")


def identify(x: Sequence[float], y: Sequence[float], *, digits: int = 15, max_degree: int = 8,
             max_frequency: int = 10, max_terms: int = 10, max_pieces: int = 4) -> IdentifiedFunction:
    """The simplest piecewise description of samples (x_i, y_i) given to ``digits`` significant digits.

    One sparse fit on all samples (:func:`piece_candidates`); failing that, a split where the finite
    differences jump (:func:`locate_break`), trying each sample near the jump as a shared end point (f
    continuous) and each gap as a jump, recursively: fewest pieces, then fewest terms, then shared samples.
    The samples are scaled by 2**-E (exactly) so that the weights 1/sigma neither underflow nor overflow.
    ValueError when no description exists, saying so when it is the break that could not be located.
    """
    x, y = check_samples(x, y)
    checks.integer(digits, "digits", minimum=1, maximum=17)
    _check_search(x, y, max_degree, max_frequency, max_terms, max_pieces)
    if not np.any(y):
        return IdentifiedFunction((Piece(float(x[0]), float(x[-1]), (), (), 0.0, 0, x.size - 1, ()),))  # f = 0
    E = int(np.frexp(np.max(np.abs(y)))[1])
    sigma = np.ldexp(rounding_noise(y, digits), -E)
    search = _Search(x, np.ldexp(y, -E), sigma, max_degree, max_frequency, max_terms, max_pieces)
    pieces = search.solve(0, x.size - 1)
    if pieces is None and (0, x.size - 1) in search.contrast:  # the break, not the candidates, is what failed
        raise ValueError(f"y: no sparse description found on one piece, and no break could be located to split at "
                         f"(the largest jump of the differences stands {search.contrast[0, x.size - 1]:.2g} times "
                         f"above its background at every step tried, below {MIN_CONTRAST:g}): f is no sparse "
                         f"combination of the candidates, or its break is too faint for {digits} digits")
    if pieces is None:
        raise ValueError(f"y: no sparse description found: no combination of <= {max_terms} candidate functions "
                         f"(powers up to x^{max_degree}, sin/cos up to k = {max_frequency}) on <= {max_pieces} "
                         f"pieces reproduces the samples to {digits} significant digits, or several do equally well "
                         f"(too few digits to tell them apart, or a term from zero)")
    up = lambda v: tuple(float(np.ldexp(t, E)) for t in v)
    pieces = tuple(replace(p, coefficients=up(p.coefficients), uncertainties=up(p.uncertainties),
                           rms_residual=float(np.ldexp(p.rms_residual, E))) for p in pieces)
    return _join(pieces, x, np.ldexp(sigma, E))


def _require_uniform(x: np.ndarray, rtol: float = 1e-6) -> None:
    """Finite differences need equal spacing: ValueError when steps differ by more than rtol * mean step."""
    steps = np.diff(x)
    if np.max(np.abs(steps - steps.mean())) > rtol * steps.mean():
        raise ValueError(f"x: samples must be uniformly spaced to locate a breakpoint by finite differences, "
                         f"but the spacing ranges from {steps.min():.6g} to {steps.max():.6g}")


def _handover(left: Piece, right: Piece, a: float, b: float, tol: float) -> tuple[float, float]:
    """(breakpoint, resolution) in the gap (a, b) between two pieces' samples: the middle of the range where
    they agree to tol (a smooth join), else where they cross (brentq, resolved to tol/|slope|), else the middle."""
    t = np.linspace(a, b, 2001)
    gap = left(t) - right(t)
    flat = np.flatnonzero(np.abs(gap) <= tol)
    if flat.size >= 3:
        return 0.5 * (t[flat[0]] + t[flat[-1]]), 0.5 * (t[flat[-1]] - t[flat[0]]) + (t[1] - t[0])
    if gap[0] * gap[-1] >= 0:
        return 0.5 * (a + b), 0.5 * (b - a)
    at = brentq(lambda v: float(left(v) - right(v)), a, b, xtol=1e-15 * max(1.0, abs(a), abs(b)))
    slope = abs(float(np.interp(at, t, np.gradient(gap, t))))
    return at, min(0.5 * (b - a), max(tol / slope if slope > 0 else math.inf, 1e-15 * max(1.0, abs(at))))


def _join(pieces: tuple[Piece, ...], x: np.ndarray, sigma: np.ndarray) -> IdentifiedFunction:
    """Each piece's [lo, hi]: a shared sample is the breakpoint, a gap is resolved by :func:`_handover`."""
    out, resolution = list(pieces), []
    for k in range(len(out) - 1):
        left, right = out[k], out[k + 1]
        at, r = float(x[left.last]), 0.0
        if right.first != left.last:
            tol = MAX_LIMIT * float(max(sigma[left.last], sigma[right.first]))
            at, r = _handover(left, right, float(x[left.last]), float(x[right.first]), tol)
        out[k], out[k + 1] = replace(left, hi=at), replace(right, lo=at)
        resolution.append(r)
    out[0], out[-1] = replace(out[0], lo=float(x[0])), replace(out[-1], hi=float(x[-1]))
    return IdentifiedFunction(tuple(out), tuple(resolution))
