"""Sparse least squares: the fewest candidate functions whose combination reproduces samples exactly.

Least squares is solved by the SVD (``numpy.linalg.lstsq``) or Householder QR, never by the normal
equations, which square the condition number.  "Exact" is judged against each sample's own error level
sigma_i (:func:`rounding_noise`: the half unit of its last given digit, with a float64 floor): the
residuals divided by sigma_i must have RMS <= RMS_LIMIT and none may exceed MAX_LIMIT.  Rows are weighted
by 1/sigma_i, so samples given to more absolute precision count more.

The solver's own round-off is part of the acceptance, so that the answer does not depend on the number of
samples: a fitted combination sum_j c_j a_j(x_i) is only known to about eps * sum_j |c_j a_j(x_i)| (its
terms may cancel: -37.5 + 37.5x - 7.5x^2 + 0.5x^3 at x = 10 sums terms of up to 750 to 87.5), so each
residual is allowed ROUNDOFF_ULPS times that on top of the data's error level (:func:`_fit`).  The search
screens supports by projections y - Q Q^T y, whose round-off grows with the length of y (measured on the
2015 data: up to 33 sigma at 2,000 samples, against 2.8 sigma for y - A c), so a screen allows for that
(PROJECTION_ULPS * eps * ||y||_2, weighted) and every support it passes is then judged by y - A c.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from helpers import checks
from helpers.candidates import Atom, Piece, design_matrix

RMS_LIMIT = 2.0  # RMS of residual/sigma still called exact (rounding alone gives <= 1/sqrt(3))
MAX_LIMIT = 3.0  # largest |residual|/sigma still called exact (rounding alone gives about 1)
UNCERTAINTY_SAFETY = 10.0  # coefficient uncertainty = this * RMS_LIMIT * (its noise amplification)
FLOAT_ULPS = 16.0  # float64 floor of sigma, in units of eps*max|y| (round-off of evaluating the terms)
SIGNIFICANCE = 2.0  # each coefficient at least this many times its (conservative) uncertainty, else not established
EPS = float(np.finfo(float).eps)
MIN_DISTANCE = 1e-7  # an atom closer than this (unit-norm columns) to the span of the chosen ones is skipped
ROUNDOFF_ULPS = 4.0  # round-off allowed in a residual, in units of eps*sum_j |c_j a_j(x_i)| (measured <= 2.4)
PROJECTION_ULPS = 64.0  # round-off of a projection residual, in units of eps*||y||_2 (weighted; measured <= 28)


def rounding_noise(y: np.ndarray, digits: int = 15, *, exponent: int = 0) -> np.ndarray:
    """Each sample's error level sigma_i (units of y) when y is given to ``digits`` significant digits.

    sigma_i = sqrt(u_i^2 + (FLOAT_ULPS*eps*max|y|)^2) with the rounding half unit
    u_i = 0.5 * 10**(floor(log10|y_i|) + 1 - digits) (0 for y_i = 0): |rounding error| <= u_i.
    ``exponent`` E returns sigma_i * 2**-E instead, computed without underflow or overflow: the noise of
    y * 2**-E, for data far from 1 in magnitude (1e-300, 1e300); exactly 2**-E sigma_i otherwise.
    """
    checks.integer(digits, "digits", minimum=1, maximum=17)
    a = np.abs(checks.real_array(y, "y", ndim=1, min_rows=1))
    u = np.zeros_like(a)
    nz = a > 0
    power = np.floor(np.log10(a[nz])) + 1 - digits  # u_i = 0.5 * 10**power * 2**-E
    direct = np.abs(power) < 300  # 10**power and the power of two are then exact scalings of normal numbers
    u[np.flatnonzero(nz)[direct]] = np.ldexp(0.5 * 10.0 ** power[direct], -exponent)
    u[np.flatnonzero(nz)[~direct]] = np.exp(np.log(0.5) + power[~direct] * np.log(10.0) - exponent * np.log(2.0))
    floor = FLOAT_ULPS * EPS * float(np.max(np.ldexp(a, -exponent)))
    return np.sqrt(u**2 + floor**2) if floor > 0 else np.maximum(u, np.finfo(float).tiny)


@dataclass(frozen=True)
class LeastSquares:
    """Least-squares solution of A c ~ y by the SVD: coefficients, RMS residual, singular values of A."""

    coefficients: np.ndarray
    rms_residual: float
    singular_values: np.ndarray
    rank: int

    @property
    def condition_number(self) -> float:
        """sigma_max / sigma_min of A, as computed: when ``rank`` < number of columns, sigma_min is
        round-off (often ~eps*sigma_max, rarely exactly 0, which gives inf) and the true value is >= 1/eps."""
        s = self.singular_values
        return float(s[0] / s[-1]) if s[-1] > 0 else math.inf


def least_squares(A: np.ndarray, y: np.ndarray) -> LeastSquares:
    """min ||A c - y||_2 by ``numpy.linalg.lstsq`` (SVD-based; singular values < eps*max(n, N)*s_max dropped).

    A NaN would only give "SVD did not converge", so finiteness is checked; numpy reports shapes itself."""
    A, y = checks.real_array(A, "A", ndim=2), checks.real_array(y, "y", ndim=1)
    c, _, rank, s = np.linalg.lstsq(A, y, rcond=None)
    return LeastSquares(c, float(np.sqrt(np.mean((A @ c - y) ** 2))), s, int(rank))


@dataclass(frozen=True)
class DenseFit:
    """Least squares with every atom of a candidate set at once (columns scaled to unit norm, SVD).

    When ``rank`` < len(atoms) the coefficients are not determined by the data: lstsq returns the
    minimum-norm solution among infinitely many that fit equally well.
    """

    atoms: tuple[Atom, ...]
    coefficients: np.ndarray  # of the unscaled atoms
    fit: LeastSquares  # of the scaled system: rank, singular values, RMS residual (units of y)

    def __call__(self, x: np.ndarray | float) -> np.ndarray:
        return design_matrix(self.atoms, np.atleast_1d(np.asarray(x, dtype=float))) @ self.coefficients


def dense_fit(x: np.ndarray, y: np.ndarray, atoms: Sequence[Atom]) -> DenseFit:
    """min ||A c - y||_2 over all ``atoms`` together, A[i, j] = atoms[j](x_i), by the SVD on unit-norm columns."""
    x, y = checks.real_array(x, "x", ndim=1), checks.real_array(y, "y", ndim=1)
    A = design_matrix(atoms, x)
    scale = np.linalg.norm(A, axis=0)
    if np.any(scale == 0):
        raise ValueError(f"atoms: {atoms[int(np.argmin(scale))].label} vanishes at every sample")
    fit = least_squares(A / scale, y)
    return DenseFit(tuple(atoms), fit.coefficients / scale, fit)


def _rms(r: np.ndarray) -> float:
    return float(np.sqrt(np.mean(r**2)))


def _exact(r: np.ndarray, slack: np.ndarray | float = 0.0) -> bool:
    """Whether weighted residuals r_i / sigma_i are at the data's own error level, plus the round-off
    ``slack`` (per sample or one value, units of sigma_i) the solver itself leaves in them (see :func:`_fit`)."""
    slack = np.broadcast_to(np.asarray(slack, dtype=float), r.shape)
    return _rms(r) <= RMS_LIMIT + _rms(slack) and float(np.max(np.abs(r) - slack, initial=0.0)) <= MAX_LIMIT


def _fit(A: np.ndarray, y: np.ndarray, support: Sequence[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """SVD least squares on the columns ``support`` of A: (coefficients c, residual y - A c, round-off slack).

    The slack ROUNDOFF_ULPS * eps * sum_j |A_ij c_j| is what float64 leaves in residual i whatever the
    solver: the error of evaluating the (possibly cancelling) combination, and of c itself."""
    if not support:
        return np.empty(0), y.copy(), np.zeros_like(y)
    cols = A[:, list(support)]
    c = np.linalg.lstsq(cols, y, rcond=None)[0]
    return c, y - cols @ c, ROUNDOFF_ULPS * EPS * (np.abs(cols) @ np.abs(c))


def _screen(R: np.ndarray, slack: float) -> np.ndarray:
    """Which columns of the projection residuals R (n, m) may be exact, allowing ``slack`` (units of sigma)
    for their round-off: those that pass must still be judged by :func:`_fit` and :func:`_exact`."""
    return (np.sqrt(np.mean(R**2, axis=0)) <= RMS_LIMIT + slack) & (np.max(np.abs(R), axis=0) <= MAX_LIMIT + slack)


def _extend(P: np.ndarray, Q: np.ndarray, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Gram-Schmidt step for each column p_j of P (n-by-m) against each of B orthonormal bases Q (B, n, k):
    (unit vectors u_j orthogonal to Q, residuals r - u_j u_j.r), each of shape (B, n, m).

    r (B, n) is the residual of y off span(Q).  Columns within MIN_DISTANCE of span(Q) come back as NaN
    (adding them would make the fit ill-conditioned).
    """
    V = np.broadcast_to(P, (Q.shape[0],) + P.shape)
    for _ in range(2):  # the second pass keeps V orthogonal to Q at round-off
        V = V - Q @ (np.swapaxes(Q, 1, 2) @ V)
    norms = np.linalg.norm(V, axis=1, keepdims=True)
    U = V / np.where(norms > MIN_DISTANCE, norms, np.nan)
    return U, r[:, :, None] - U * np.einsum("bnm,bn->bm", U, r)[:, None, :]


def _inverse_r(A: np.ndarray, support: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    """(Q, R^-1) of the QR factorisation of A's columns ``support`` (no normal equations)."""
    Q, R = np.linalg.qr(A[:, list(support)])
    return Q, np.linalg.solve(R, np.eye(len(support)))  # R is small and triangular


def _removal_growth(A: np.ndarray, y: np.ndarray, support: tuple[int, ...]) -> np.ndarray:
    """Increase of ||r||^2 when each atom of ``support`` is dropped: c_i^2 / [(A_S^T A_S)^-1]_ii.

    With A_S = QR, c = R^-1 Q^T y and the diagonal is the squared row norms of R^-1.
    """
    Q, Rinv = _inverse_r(A, support)
    return (Rinv @ (Q.T @ y)) ** 2 / np.sum(Rinv**2, axis=1)


def _prune(A: np.ndarray, y: np.ndarray, support: tuple[int, ...]) -> tuple[int, ...]:
    """Backward pruning: drop, one at a time, the atom whose removal raises the residual least, while exact."""
    while support:
        i = int(np.argmin(_removal_growth(A, y, support)))
        trial = support[:i] + support[i + 1:]
        if not _exact(*_fit(A, y, trial)[1:]):
            break
        support = trial
    return support


def _improve(A: np.ndarray, y: np.ndarray, support: tuple[int, ...], candidates: Sequence[int],
             limit: int) -> tuple[int, ...]:
    """Forward-backward steps: add one atom, prune; keep the result whenever it has fewer atoms."""
    improved = True
    while improved:
        improved = False
        for j in candidates:
            if j in support or len(support) + 1 > limit:
                continue
            if int(np.argmin(_removal_growth(A, y, support + (j,)))) == len(support):
                continue  # j itself would be pruned first, leading back to the (pruned) support
            trial = _prune(A, y, support + (j,))
            if len(trial) < len(support):
                support, improved = trial, True
                break
    return tuple(sorted(support))


def _rival(A: np.ndarray, y: np.ndarray, support: tuple[int, ...], candidates: Sequence[int]) -> bool:
    """Whether swapping one atom of ``support`` for another candidate is also exact: then the data do not
    single out one description of this size (e.g. samples given to too few digits)."""
    others = np.array([j for j in candidates if j not in support], dtype=int)
    if others.size == 0:
        return False
    screen = PROJECTION_ULPS * EPS * float(np.linalg.norm(y))
    for i in range(len(support)):
        rest = list(support[:i] + support[i + 1:])
        Q = np.linalg.qr(A[:, rest])[0] if rest else np.empty((y.size, 0))
        _, R = _extend(A[:, others], Q[None], (y - Q @ (Q.T @ y))[None])
        for j in others[_screen(R[0], screen)]:  # NaN columns (dependent on the rest) compare False
            if _exact(*_fit(A, y, rest + [int(j)])[1:]):
                return True
    return False


@dataclass(frozen=True)
class _System:
    """The weighted, column-normalised system of :func:`sparse_fit`: A[:, j] = atom_j(x)/sigma scaled to unit
    norm (0 for an atom that vanishes at every sample), b = y/sigma; ``limit`` the most atoms a support may use."""

    A: np.ndarray
    b: np.ndarray
    wscale: np.ndarray  # the norm of each weighted column, to scale the coefficients back
    powers: list  # usable powers, by degree
    others: np.ndarray  # usable sinusoids
    candidates: list  # every usable atom
    limit: int
    screen: float  # the round-off allowed in a projection residual (units of sigma)


def _system(x: np.ndarray, sigma: np.ndarray, y: np.ndarray, atoms: Sequence[Atom]) -> _System:
    """Rows weighted by 1/sigma_i, columns scaled to unit norm; atoms below MIN_DISTANCE at every sample dropped."""
    raw = design_matrix(atoms, x)
    scale = np.linalg.norm(raw, axis=0)
    bound = np.array([1.0 if a.kind != "power" else float(np.max(np.abs(x))) ** a.k for a in atoms])
    usable = scale > MIN_DISTANCE * math.sqrt(x.size) * bound  # e.g. sin(k*pi*t) vanishing at every sample
    weighted = raw / sigma[:, None]
    wscale = np.linalg.norm(weighted, axis=0)
    A = np.where(usable, weighted / np.where(usable, wscale, 1.0), 0.0)
    b = y / sigma
    powers = sorted((j for j in range(len(atoms)) if atoms[j].kind == "power" and usable[j]), key=lambda j: atoms[j].k)
    others = np.array([j for j in range(len(atoms)) if atoms[j].kind != "power" and usable[j]], dtype=int)
    return _System(A, b, wscale, powers, others, [j for j in range(len(atoms)) if usable[j]],
                   (x.size - 1) // 2,  # at least as many samples to spare as terms: an exact fit is then evidence
                   PROJECTION_ULPS * EPS * float(np.linalg.norm(b)))


def _grow(s: _System, beam: list, beam_width: int) -> list:
    """One beam-search step: every support in ``beam`` (each of k atoms, with its orthonormal basis Q and its
    residual) plus one more sinusoid; the ``beam_width`` new supports of k + 1 atoms with the smallest residual."""
    Qs = np.stack([e[1] for e in beam])  # (B, n, k)
    U, R = _extend(s.A[:, s.others], Qs, np.stack([e[2] for e in beam]))  # (B, n, m) each
    res = np.sqrt(np.mean(R**2, axis=1))  # (B, m)
    column = {int(j): i for i, j in enumerate(s.others)}
    for e, row in zip(beam, res):
        row[[column[j] for j in e[0] if j in column]] = np.nan  # already in that support
    grown, seen = [], set()
    for flat in np.argsort(np.where(np.isfinite(res), res, np.inf), axis=None, kind="stable"):
        bi, i = divmod(int(flat), s.others.size)
        if not np.isfinite(res[bi, i]) or len(grown) == beam_width:
            break
        key = tuple(sorted(beam[bi][0] + (int(s.others[i]),)))
        if key not in seen:
            seen.add(key)
            grown.append((key, np.concatenate([Qs[bi], U[bi, :, i:i + 1]], axis=1), R[bi, :, i]))
    return grown


def _beam_search(s: _System, base: tuple[int, ...], max_terms: int, beam_width: int) -> tuple[int, ...] | None:
    """The first exact support found by a beam search: all of ``base`` (powers), plus sinusoids one at a time."""
    Q = np.linalg.qr(s.A[:, list(base)])[0] if base else np.empty((s.b.size, 0))
    beam = [(base, Q, s.b - Q @ (Q.T @ s.b))]  # (support, orthonormal basis of its columns, residual)
    for _ in range(max_terms + 1):
        res = np.stack([e[2] for e in beam], axis=1)
        hits = np.flatnonzero(_screen(res, s.screen))
        for h in hits[np.argsort(np.mean(res[:, hits] ** 2, axis=0), kind="stable")]:
            if _exact(*_fit(s.A, s.b, beam[int(h)][0])[1:]):  # the screen passed it: judge it by y - A c
                return beam[int(h)][0]
        beam = [e for e in beam if len(e[0]) < s.limit]
        if not beam or s.others.size == 0:
            return None
        beam = _grow(s, beam, beam_width)
        if not beam:
            return None
    return None


def _smallest_support(s: _System, max_terms: int, beam_width: int) -> tuple[int, ...] | None:
    """Over degrees d = -1, 0, 1, ...: the beam search from the powers 1..x^d, pruned; the smallest exact
    support (then the smallest residual), improved by forward-backward steps; None if there is none."""
    best = None  # (number of terms, residual, support)
    for d in range(-1, len(s.powers)):
        base = tuple(s.powers[:d + 1])
        if len(base) > s.limit or (best is not None and len(base) >= best[0]):
            break  # more powers alone would not give fewer terms
        Q = np.linalg.qr(s.A[:, list(base) + list(s.others)])[0]  # Householder: spans every column given
        if _rms(s.b - Q @ (Q.T @ s.b)) > RMS_LIMIT + s.screen:
            continue  # not even all atoms together reproduce y at this degree, so no subset does
        support = _beam_search(s, base, max_terms, beam_width)
        if support is not None:
            support = tuple(sorted(_prune(s.A, s.b, support)))
            _, r, slack = _fit(s.A, s.b, support)
            if _exact(r, slack) and (best is None or (len(support), _rms(r)) < best[:2]):
                best = (len(support), _rms(r), support)
    return None if best is None else _improve(s.A, s.b, best[2], s.candidates, s.limit)


def sparse_fit(x: np.ndarray, y: np.ndarray, atoms: Sequence[Atom], *, noise: float | np.ndarray,
               max_terms: int = 10, beam_width: int = 8) -> Piece | None:
    """The fewest atoms whose least-squares combination reproduces y to its error level, or None (also when
    swapping one chosen atom for another is exact too, or when a coefficient is smaller than SIGNIFICANCE
    times its uncertainty: the samples then do not determine the description).

    ``noise`` is sigma_i (units of y; a scalar or one per sample, e.g. :func:`rounding_noise`).  Rows are
    weighted by 1/sigma_i and a support is exact when the weighted residuals have RMS <= RMS_LIMIT and
    max <= MAX_LIMIT.  Powers are searched as nested spaces, because monomials on one interval are strongly
    correlated and a sparse polynomial often has large cancelling coefficients
    (-37.5 + 37.5x - 7.5x^2 + 0.5x^3 = 25 + (x-5)^3/2) that no greedy path reaches: for degree d = -1, 0, 1, ...
    all of 1..x^d are taken, and a beam search adds the other atoms (sinusoids), keeping the ``beam_width``
    supports of each size with the smallest residual; a degree is skipped at once when not even all its
    atoms together reach RMS_LIMIT.  Each exact support is pruned backwards; the smallest over all degrees
    then takes forward-backward steps (add any atom, prune) while they remove atoms.  A support uses at most
    (n - 1)/2 atoms, so that an exact fit is evidence.  Coefficients come from the SVD; their uncertainties
    UNCERTAINTY_SAFETY * RMS_LIMIT * ||row of R^-1|| (weighted QR, no normal equations) go into the Piece.
    """
    x, y = checks.real_array(x, "x", ndim=1, min_rows=4), checks.real_array(y, "y", ndim=1)
    checks.length(y, "y", x.size, "values (one per x)")
    checks.integer(max_terms, "max_terms", minimum=0)
    checks.integer(beam_width, "beam_width", minimum=1)
    sigma = checks.real_array(np.broadcast_to(noise, y.shape) if np.ndim(noise) == 0 else noise, "noise",
                              ndim=1, positive=True)
    checks.length(sigma, "noise", y.size, "values (a number, or one per sample)")
    s = _system(x, sigma, y, atoms)
    support = _smallest_support(s, max_terms, beam_width)
    if support is None or len(support) > max_terms or _rival(s.A, s.b, support, s.candidates):
        return None
    c = _fit(s.A, s.b, support)[0]
    coef = c / s.wscale[list(support)]
    gain = np.sqrt(np.sum(_inverse_r(s.A, support)[1] ** 2, axis=1)) if support else np.empty(0)
    errors = UNCERTAINTY_SAFETY * RMS_LIMIT * gain / s.wscale[list(support)]  # sigma has the float64 floor in it
    if np.any(np.abs(coef) < SIGNIFICANCE * errors):
        return None  # a term the samples cannot tell from zero: they do not establish this description
    residual = y - design_matrix([atoms[j] for j in support], x) @ coef if support else y
    return Piece(float(x[0]), float(x[-1]), tuple(atoms[j] for j in support), tuple(float(v) for v in coef),
                 _rms(residual), 0, x.size - 1, tuple(float(e) for e in errors))
