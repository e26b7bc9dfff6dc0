"""Identify the simplest analytic description of samples: breakpoints, then a sparse dictionary fit per piece.

``identify(x, y)`` finds where a low-order finite difference of the samples jumps (a breakpoint), and on
each piece picks the fewest functions of :func:`helpers.dictionary.dictionary` (powers and sinusoids)
whose least-squares combination reproduces the samples to the data's precision
(:func:`helpers.sparse.sparse_fit`).  Also here: reading a samples file (one series of values separated by
white space).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Sequence

import numpy as np
import sympy
from scipy.optimize import brentq

from helpers import checks
from helpers.dictionary import Atom, Piece, dictionary, significant
from helpers.sparse import MAX_LIMIT, rounding_noise, sparse_fit

MIN_PIECE = 10  # fewest samples a piece (and the data) may have
MIN_CONTRAST = 10.0  # a break must stand out this much above the differences' background


def load_samples(path: str | Path) -> np.ndarray:
    """The numbers in a text file holding one series of values separated by white space, on any number of
    lines (UTF-8, a byte-order mark allowed).  Lines are counted by newlines only.

    A file whose every line holds exactly two numbers looks like an ``x y`` table, not one series: it is
    refused (ValueError) rather than read as x and y interleaved; read it with ``numpy.loadtxt(path,
    unpack=True)``.  FileNotFoundError / IsADirectoryError when ``path`` is not a file."""
    path = checks.existing_file(path, "path", what="sample file")
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        start = err.start + (3 if raw.startswith(b"\xef\xbb\xbf") else 0)
        line = raw[:start].count(b"\n") + 1
        raise ValueError(f"{path}, line {line}: not UTF-8 text (byte {raw[start]:#04x})") from None
    values, per_line = [], []
    for lineno, line in enumerate(text.split("\n"), start=1):  # str.splitlines would also break at \f, U+2028
        tokens = line.split()
        for token in tokens:
            try:
                v = float(token)
            except ValueError:
                raise checks.at_line(path, lineno, f"{token!r} is not a number") from None
            if not math.isfinite(v):
                raise checks.at_line(path, lineno, f"{token!r} is not a finite number")
            values.append(v)
        if tokens:
            per_line.append(len(tokens))
    if not values:
        raise ValueError(f"{path}: the file holds no numbers")
    if len(per_line) >= 3 and set(per_line) == {2}:
        raise ValueError(f"{path}: every one of its {len(per_line)} lines holds two numbers, like an x y table; "
                         f"load_samples reads one series of values separated by white space, so it does not "
                         f"guess: read the columns with numpy.loadtxt(path, unpack=True)")
    return np.array(values)


def sample_points(n: int, x0: float, step: float) -> np.ndarray:
    """The grid x_i = x0 + i*step, i = 0..n-1 (units of x)."""
    n = checks.integer(n, "n", minimum=1)
    return checks.real(x0, "x0") + checks.real(step, "step", positive=True) * np.arange(n)


def check_samples(x: Sequence[float], y: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """x and y as float arrays, after checking: 1-D, equal lengths, >= 10 samples, finite, x increasing."""
    x = checks.real_array(x, "x", ndim=1, min_rows=MIN_PIECE)
    y = checks.real_array(y, "y", ndim=1)
    if x.size != y.size:
        raise ValueError(f"x, y: lengths differ ({x.size} x values, {y.size} y values)")
    steps = np.diff(x)
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0])
        raise ValueError(f"x: must be strictly increasing, but x[{i}] = {x[i]} >= x[{i + 1}] = {x[i + 1]}")
    return x, y


@dataclass(frozen=True)
class BreakEstimate:
    """Where the samples' finite differences jump most: the stencil y[index..index+order] straddles a break.

    ``contrast`` = |D^m y| there / (its largest value on the flanks + noise of D^m y), at the best order m.
    """

    index: int
    order: int
    contrast: float


def locate_break(y: np.ndarray, *, digits: int = 15, max_order: int = 8, noise: float | None = None) -> BreakEstimate:
    """The most isolated jump of the m-th differences D^m y_i = sum_k (-1)^(m-k) C(m, k) y_(i+k), m = 1..max_order.

    A smooth piece sampled at spacing h has D^m y ~ (omega h)^m, shrinking with m when omega h < 1, while a
    jump of the j-th derivative gives D^m y ~ 2^m h^j at the m stencils that straddle it.  Each |D^m y_i| is
    compared with the largest |D^m y| on its flanks -- the 2(m + 1) values on each side beyond the m + 1
    nearest (the smooth background; other breaks further away do not interfere) -- plus the rounding noise
    sqrt(C(2m, m)) * max sigma_i (:func:`helpers.sparse.rounding_noise`; or ``noise``, when given, for
    max sigma_i, units of y).  The largest ratio wins.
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
    return best


@dataclass(frozen=True)
class IdentifiedFunction:
    """A piecewise sum of dictionary functions; piece k covers (lo_k, hi_k], the first also its lo.

    ``resolution[k]`` (units of x) is how well the data pin down breakpoint k: 0 at a shared sample,
    else the half width of the range where the two pieces agree to the data's error level.
    """

    pieces: tuple[Piece, ...]
    resolution: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.pieces, tuple) or not self.pieces or not all(isinstance(p, Piece) for p in self.pieces):
            raise ValueError(f"pieces: need a non-empty tuple of Piece, got {self.pieces!r}")
        for k, p in enumerate(self.pieces):
            if not p.lo <= p.hi:
                raise ValueError(f"pieces: piece {k} has lo = {p.lo} > hi = {p.hi}")
            if k and p.lo != self.pieces[k - 1].hi:
                raise ValueError(f"pieces: piece {k} starts at {p.lo}, "
                                 f"not where piece {k - 1} ends ({self.pieces[k - 1].hi})")
        if self.resolution and (len(self.resolution) != len(self.pieces) - 1 or min(self.resolution) < 0):
            raise ValueError(f"resolution: need one value >= 0 per breakpoint, got {self.resolution!r}")

    @property
    def breakpoints(self) -> tuple[float, ...]:
        """The x where one piece hands over to the next (units of x)."""
        return tuple(p.hi for p in self.pieces[:-1])

    @property
    def n_terms(self) -> int:
        return sum(len(p.atoms) for p in self.pieces)

    def piece_index(self, x: np.ndarray | float) -> np.ndarray:
        """Which piece covers each x; x beyond the samples goes to the first or last piece."""
        return np.searchsorted(np.array(self.breakpoints), np.asarray(x, dtype=float), side="left")

    def derivative(self, x: np.ndarray | float, order: int = 1) -> np.ndarray:
        """The ``order``-th derivative of the piece covering each x (at a breakpoint: the left piece's)."""
        x = np.asarray(x, dtype=float)
        k = self.piece_index(x)
        out = np.zeros_like(x)
        for i, piece in enumerate(self.pieces):
            out = np.where(k == i, piece.derivative(x, order), out)
        return out

    def __call__(self, x: np.ndarray | float) -> np.ndarray:
        return self.derivative(x, 0)

    def _point(self, v: float, k: int) -> str:
        """End point or breakpoint k - 1, with the digits its resolution supports."""
        r = self.resolution[k - 1] if 0 < k < len(self.pieces) and self.resolution else 0.0
        return format(float(v), ".12g") if r == 0 or v == 0 else ("-" if v < 0 else "") + significant(v, r)

    def _interval(self, i: int, latex: bool) -> str:
        p, le = self.pieces[i], (r"\le" if latex else "<=")
        lo, hi = self._point(p.lo, i), self._point(p.hi, i + 1)
        return f"{lo} {le if i == 0 else '<'} x {le} {hi}"

    def __str__(self) -> str:
        formulas = [str(p) for p in self.pieces]
        width = max(len(f) for f in formulas)
        return "\n".join(f"{f.ljust(width)}   for {self._interval(i, False)}" for i, f in enumerate(formulas))

    def latex(self) -> str:
        """``f(x) = ...`` in LaTeX, a ``cases`` environment when there are several pieces."""
        if len(self.pieces) == 1:
            return rf"f(x) = {self.pieces[0].latex()}, \quad {self._interval(0, True)}"
        rows = r" \\ ".join(f"{p.latex()} & {self._interval(i, True)}" for i, p in enumerate(self.pieces))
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
            tol = p.uncertainties[j] if len(p.uncertainties) == len(p.coefficients) else 1e-12 * abs(c)
            return sympy.Float(("-" if c < 0 else "") + significant(c, max(tol, 1e-15 * abs(c))))

        return [sum((coef(p, j) * a.sympy(x) for j, a in enumerate(p.atoms)), sympy.Integer(0)) for p in self.pieces]


def piece_dictionary(x0: float, xn: float, lo: float, hi: float, max_degree: int = 8,
                     max_frequency: int = 10) -> tuple[Atom, ...]:
    """Candidates for a piece covering [lo, hi] of data spanning [x0, xn]: the powers, the sinusoids of the
    whole span (the course's basis, shared by all pieces), then those of the piece's own span when it differs."""
    atoms = dictionary(x0, xn, max_degree, max_frequency)
    if (lo, hi) == (x0, xn):
        return atoms

    def known(w: Atom) -> bool:  # the same function as a whole-span sinusoid (same omega, phase mod 2 pi)
        return any(a.kind == w.kind and math.isclose(a.omega, w.omega, rel_tol=1e-12)
                   and abs((t := a.omega * (w.a - a.a) / (2 * math.pi)) - round(t)) < 1e-9 for a in atoms)

    return atoms + tuple(w for w in dictionary(lo, hi, 0, max_frequency)[1:] if not known(w))


def identify(x: Sequence[float], y: Sequence[float], *, digits: int = 15, max_degree: int = 8,
             max_frequency: int = 10, max_terms: int = 10, max_pieces: int = 4) -> IdentifiedFunction:
    """The simplest piecewise description of samples (x_i, y_i) by dictionary functions.

    Try one sparse fit on all samples; if no subset of <= max_terms atoms is exact, split where the finite
    differences jump (:func:`locate_break`), trying the break at each sample near the jump (both pieces
    share it: the function is continuous there) and in each gap between samples (a jump in value), and
    recurse on both sides.  The best split has the fewest pieces, then the fewest terms, then shared samples.
    Each piece uses :func:`piece_dictionary`; "exact" is judged against each sample's rounding to ``digits``
    significant digits (:func:`helpers.sparse.rounding_noise`).  Raises ValueError when no description exists.
    """
    x, y = check_samples(x, y)
    checks.integer(digits, "digits", minimum=1, maximum=17)
    if not np.any(y):
        return IdentifiedFunction((Piece(float(x[0]), float(x[-1]), (), (), 0.0, 0, x.size - 1, ()),))  # f = 0
    # Work on y * 2**-E, of magnitude about 1 (exact: a power of two), so that samples of any size (1e-300,
    # 1e300) neither underflow nor overflow in the weights 1/sigma; the result is scaled back at the end.
    if np.max(np.abs(y)) < np.finfo(float).tiny:
        raise ValueError(f"y: every sample is subnormal (|y| < {np.finfo(float).tiny:.3g}), so none holds {digits} "
                         f"significant digits; multiply y by a power of ten first")
    E = int(np.frexp(np.max(np.abs(y)))[1])
    y_given, y = y, np.ldexp(y, -E)
    sigma = rounding_noise(y_given, digits, exponent=E)
    dictionary(x[0], x[-1], max_degree, max_frequency)  # validates max_degree, max_frequency
    checks.integer(max_terms, "max_terms", minimum=1)
    checks.integer(max_pieces, "max_pieces", minimum=1)
    if max_degree * math.log10(max(float(np.max(np.abs(x))), 1.0)) > 300:  # the design matrix would overflow
        raise ValueError(f"x: |x| up to {np.max(np.abs(x)):.3g} overflows x^{max_degree} in double precision; "
                         f"rescale x (to [0, 1], say) or lower max_degree")
    fits: dict[tuple[int, int], Piece | None] = {}
    found: dict[tuple[int, int], tuple[Piece, ...] | None] = {}

    def fit(i: int, j: int) -> Piece | None:
        if (i, j) not in fits:
            atoms = piece_dictionary(x[0], x[-1], x[i], x[j], max_degree, max_frequency)
            p = sparse_fit(x[i:j + 1], y[i:j + 1], atoms, noise=sigma[i:j + 1], max_terms=max_terms)
            fits[i, j] = None if p is None else replace(p, first=i, last=j)
        return fits[i, j]

    def solve(i: int, j: int) -> tuple[Piece, ...] | None:
        """Best pieces for samples i..j (inclusive), or None."""
        if (i, j) in found:
            return found[i, j]
        found[i, j] = None if (single := fit(i, j)) is None else (single,)
        if single is None and max_pieces > 1 and j - i + 1 >= 2 * MIN_PIECE - 1:
            _require_uniform(x[i:j + 1])
            est = locate_break(y[i:j + 1], digits=digits,
                               noise=float(np.max(rounding_noise(y_given[i:j + 1], digits, exponent=E))))
            if est.contrast < MIN_CONTRAST:
                return None  # the differences show no isolated jump: there is no break to split at
            start, best_score = i + est.index, None
            for p in range(start - 1, start + est.order + 1):
                for q in (p, p + 1):  # q == p: shared sample, q == p + 1: break between samples
                    if p - i + 1 < MIN_PIECE or j - q + 1 < MIN_PIECE or (q == p and p < start):
                        continue
                    left = solve(i, p)
                    if left is None or (best_score is not None and
                                        (len(left) + 1, sum(len(t.atoms) for t in left) + 1) > best_score[:2]):
                        continue  # no right side could make this split the best: do not fit it
                    right = solve(q, j)
                    if right is None or len(left) + len(right) > max_pieces:
                        continue
                    score = (len(left) + len(right), sum(len(t.atoms) for t in left + right), q - p,
                             sum(t.rms_residual for t in left + right))
                    if best_score is None or score < best_score:
                        found[i, j], best_score = left + right, score
        return found[i, j]

    pieces = solve(0, x.size - 1)
    if pieces is None:
        raise ValueError(
            f"y: no sparse description found: no combination of <= {max_terms} dictionary functions "
            f"(powers up to x^{max_degree}, sin/cos up to k = {max_frequency}) on <= {max_pieces} pieces "
            f"reproduces the samples to {digits} significant digits, or several do equally well "
            f"(too few digits to tell them apart, or a term from zero)")
    joined = _join(pieces, x, sigma)
    return replace(joined, pieces=tuple(_scaled(p, E) for p in joined.pieces))


def _scaled(piece: Piece, exponent: int) -> Piece:
    """``piece`` with its coefficients, their uncertainties and its RMS residual times 2**exponent (exact)."""
    up = lambda v: tuple(float(np.ldexp(t, exponent)) for t in v)  # noqa: E731
    return replace(piece, coefficients=up(piece.coefficients), uncertainties=up(piece.uncertainties),
                   rms_residual=float(np.ldexp(piece.rms_residual, exponent)))


def _require_uniform(x: np.ndarray, rtol: float = 1e-6) -> None:
    """Finite differences need equal spacing: raise ValueError when steps differ by more than rtol*mean step."""
    steps = np.diff(x)
    if np.max(np.abs(steps - steps.mean())) > rtol * steps.mean():
        raise ValueError(f"x: samples must be uniformly spaced to locate a breakpoint by finite differences, "
                         f"but the spacing ranges from {steps.min():.6g} to {steps.max():.6g}")


def _handover(left: Piece, right: Piece, a: float, b: float, tol: float) -> tuple[float, float]:
    """(breakpoint, resolution) in the gap (a, b) between two pieces' samples.

    Where the pieces agree to tol over a range (they join smoothly), the middle of that range; else where
    they cross (brentq), resolved to tol/|slope|; else, with no crossing, the middle of the gap.
    """
    t = np.linspace(a, b, 2001)
    gap = left(t) - right(t)
    flat = np.flatnonzero(np.abs(gap) <= tol)
    if flat.size >= 3:
        lo, hi = t[flat[0]], t[flat[-1]]
        return 0.5 * (lo + hi), 0.5 * (hi - lo) + (t[1] - t[0])
    g = lambda v: float(left(v) - right(v))  # noqa: E731
    if g(a) * g(b) < 0:
        at = brentq(g, a, b, xtol=1e-15 * max(1.0, abs(a), abs(b)))
        slope = abs(float(left.derivative(at) - right.derivative(at)))
        return at, min(0.5 * (b - a), max(tol / slope if slope > 0 else math.inf, 1e-15 * max(1.0, abs(at))))
    return 0.5 * (a + b), 0.5 * (b - a)


def _join(pieces: tuple[Piece, ...], x: np.ndarray, sigma: np.ndarray) -> IdentifiedFunction:
    """Each piece's [lo, hi]: a shared sample is the breakpoint, a gap is resolved by :func:`_handover`."""
    out, resolution = list(pieces), []
    for k in range(len(out) - 1):
        left, right = out[k], out[k + 1]
        if right.first == left.last:
            at, r = float(x[left.last]), 0.0
        else:
            tol = MAX_LIMIT * float(max(sigma[left.last], sigma[right.first]))
            at, r = _handover(left, right, float(x[left.last]), float(x[right.first]), tol)
        out[k], out[k + 1] = replace(left, hi=at), replace(right, lo=at)
        resolution.append(r)
    out[0], out[-1] = replace(out[0], lo=float(x[0])), replace(out[-1], hi=float(x[-1]))
    return IdentifiedFunction(tuple(out), tuple(resolution))
