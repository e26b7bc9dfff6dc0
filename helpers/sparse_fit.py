"""Sparse least squares: the fewest candidate functions whose combination reproduces samples to their rounding.

Least squares is solved by the SVD (``numpy.linalg.lstsq``) or Householder QR, never by the normal equations.
A fit is exact when the residuals over each sample's error level sigma_i (:func:`rounding_noise`) have RMS
<= RMS_LIMIT and none exceeds MAX_LIMIT, each residual being allowed the round-off of evaluating the fitted
combination, ROUNDOFF_ULPS * eps * sum_j |c_j a_j(x_i)| (its terms may cancel: -37.5 + 37.5x - 7.5x^2 + 0.5x^3).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from helpers import checks
from helpers.candidates import Atom, Piece, design_matrix

RMS_LIMIT = 2.0  # RMS of residual/sigma still called exact (rounding alone gives <= 1/sqrt(3))
MAX_LIMIT = 3.0  # largest |residual|/sigma still called exact (rounding alone gives about 1)
UNCERTAINTY_SAFETY = 10.0  # coefficient uncertainty = this * RMS_LIMIT * (its noise amplification)
FLOAT_ULPS = 16.0  # float64 floor of sigma, in units of eps*max|y| (round-off of evaluating the terms)
SIGNIFICANCE = 2.0  # each coefficient at least this many times its uncertainty, else not established
EPS = float(np.finfo(float).eps)
MIN_DISTANCE = 1e-7  # an atom closer than this (unit-norm columns) to the span of the chosen ones is skipped
ROUNDOFF_ULPS = 4.0  # round-off allowed in a residual, in units of eps*sum_j |c_j a_j(x_i)| (measured <= 2.4)
PROJECTION_ULPS = 64.0  # round-off of a projection residual y - Q Q^T y, in units of eps*||y||_2 (measured <= 28)


def rounding_noise(y: np.ndarray, digits: int = 15) -> np.ndarray:
    """Each sample's error level sigma_i (units of y) when y is given to ``digits`` significant digits:
    sigma_i = sqrt(u_i^2 + (FLOAT_ULPS*eps*max|y|)^2), u_i = 0.5 * 10**(floor(log10|y_i|) + 1 - digits)
    the rounding half unit (0 for y_i = 0), and at least the smallest normal float."""
    checks.integer(digits, "digits", minimum=1, maximum=17)
    a = np.abs(checks.real_array(y, "y", ndim=1, min_rows=1))
    u = np.zeros_like(a)
    u[a > 0] = 0.5 * 10.0 ** (np.floor(np.log10(a[a > 0])) + 1 - digits)
    # hypot: no overflow for y near 1e300; the floor: all-zero samples still have an error level
    return np.maximum(np.hypot(u, FLOAT_ULPS * EPS * float(np.max(a))), np.finfo(float).tiny)


@dataclass(frozen=True)
class DenseFit:
    """Least squares with every atom at once, by the SVD on unit-norm columns: coefficients of the atoms, RMS
    residual (units of y), singular values and numerical rank of the scaled design matrix.  When ``rank`` <
    len(atoms) the data do not determine the coefficients: lstsq returns the minimum-norm solution of many."""

    atoms: tuple[Atom, ...]
    coefficients: np.ndarray
    rms_residual: float
    singular_values: np.ndarray
    rank: int


def dense_fit(x: np.ndarray, y: np.ndarray, atoms: Sequence[Atom]) -> DenseFit:
    """min ||A c - y||_2 over all ``atoms`` together, A[i, j] = atoms[j](x_i), by ``numpy.linalg.lstsq`` on
    unit-norm columns (singular values below eps*max(n, N)*s_max count as zero)."""
    x, y = checks.real_array(x, "x", ndim=1), checks.real_array(y, "y", ndim=1)
    A = design_matrix(atoms, x)
    scale = np.linalg.norm(A, axis=0)
    if np.any(scale == 0):
        raise ValueError(f"atoms: {atoms[int(np.argmin(scale))].label} vanishes at every sample")
    c, _, rank, s = np.linalg.lstsq(A / scale, y, rcond=None)
    return DenseFit(tuple(atoms), c / scale, _rms(A / scale @ c - y), s, int(rank))


def _rms(r: np.ndarray) -> float:
    return float(np.sqrt(np.mean(r**2)))


def _exact(r: np.ndarray, slack: np.ndarray) -> bool:
    """Whether weighted residuals r_i / sigma_i are at the data's error level, allowing each its round-off slack."""
    return _rms(r) <= RMS_LIMIT + _rms(slack) and float(np.max(np.abs(r) - slack, initial=0.0)) <= MAX_LIMIT


def _fit(A: np.ndarray, y: np.ndarray, support: Sequence[int]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """SVD least squares on the columns ``support`` of A: (coefficients c, residual y - A c, its round-off slack)."""
    cols = A[:, list(support)]
    c = np.linalg.lstsq(cols, y, rcond=None)[0] if support else np.empty(0)
    return c, y - cols @ c, ROUNDOFF_ULPS * EPS * (np.abs(cols) @ np.abs(c))


def _screen(R: np.ndarray, slack: float) -> np.ndarray:
    """Which columns of the projection residuals R (n, m) may be exact: those that pass go on to :func:`_fit`."""
    return (np.sqrt(np.mean(R**2, axis=0)) <= RMS_LIMIT + slack) & (np.max(np.abs(R), axis=0) <= MAX_LIMIT + slack)


def _extend(P: np.ndarray, Q: np.ndarray, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Gram-Schmidt step of each column p_j of P (n, m) against each of B orthonormal bases Q (B, n, k), twice:
    (unit vectors u_j orthogonal to Q, residuals r - u_j u_j.r), each (B, n, m), where r (B, n) is the residual
    of y off span(Q).  Columns within MIN_DISTANCE of span(Q) come back as NaN."""
    V = np.broadcast_to(P, (Q.shape[0],) + P.shape)
    for _ in range(2):
        V = V - Q @ (np.swapaxes(Q, 1, 2) @ V)
    norms = np.linalg.norm(V, axis=1, keepdims=True)
    U = V / np.where(norms > MIN_DISTANCE, norms, np.nan)
    return U, r[:, :, None] - U * np.einsum("bnm,bn->bm", U, r)[:, None, :]


def _inverse_r(A: np.ndarray, support: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    """(Q, R^-1) of the QR factorisation of A's columns ``support``."""
    Q, R = np.linalg.qr(A[:, list(support)])
    return Q, np.linalg.solve(R, np.eye(len(support)))


def _prune(A: np.ndarray, y: np.ndarray, support: tuple[int, ...]) -> tuple[int, ...]:
    """Drop, one at a time while the fit stays exact, the atom whose removal raises ||r||^2 least:
    c_i^2 / [(A_S^T A_S)^-1]_ii, with A_S = QR, c = R^-1 Q^T y and the diagonal the squared rows of R^-1."""
    while support:
        Q, Rinv = _inverse_r(A, support)
        i = int(np.argmin((Rinv @ (Q.T @ y)) ** 2 / np.sum(Rinv**2, axis=1)))
        trial = support[:i] + support[i + 1:]
        if not _exact(*_fit(A, y, trial)[1:]):
            break
        support = trial
    return tuple(sorted(support))


@dataclass(frozen=True)
class _System:
    """The weighted system: A[:, j] = atom_j(x)/sigma scaled to unit norm (0 where unusable), b = y/sigma."""

    A: np.ndarray
    b: np.ndarray
    wscale: np.ndarray  # the norm of each weighted column, to scale the coefficients back
    powers: list  # usable powers, by degree
    others: np.ndarray  # usable sinusoids
    limit: int  # the most atoms a support may use: (n - 1)/2, so that an exact fit is evidence
    screen: float  # the round-off allowed in a projection residual (units of sigma)


def _system(x: np.ndarray, sigma: np.ndarray, y: np.ndarray, atoms: Sequence[Atom]) -> _System:
    """Rows weighted by 1/sigma_i, columns scaled to unit norm; atoms below MIN_DISTANCE at every sample unusable."""
    raw = design_matrix(atoms, x)
    bound = np.array([1.0 if a.kind != "power" else float(np.max(np.abs(x))) ** a.k for a in atoms])
    usable = np.linalg.norm(raw, axis=0) > MIN_DISTANCE * math.sqrt(x.size) * bound  # e.g. sin(k pi t) at t = 0, 1
    weighted = raw / sigma[:, None]
    wscale = np.linalg.norm(weighted, axis=0)
    A = np.where(usable, weighted / np.where(usable, wscale, 1.0), 0.0)
    b = y / sigma
    powers = sorted((j for j, a in enumerate(atoms) if a.kind == "power" and usable[j]), key=lambda j: atoms[j].k)
    others = np.array([j for j, a in enumerate(atoms) if a.kind != "power" and usable[j]], dtype=int)
    return _System(A, b, wscale, powers, others, (x.size - 1) // 2, PROJECTION_ULPS * EPS * float(np.linalg.norm(b)))


def _grow(s: _System, beam: list, beam_width: int) -> list:
    """One beam-search step: each (support, orthonormal basis Q, residual) of ``beam`` plus one more sinusoid;
    the ``beam_width`` new supports with the smallest residual."""
    Qs = np.stack([e[1] for e in beam])
    U, R = _extend(s.A[:, s.others], Qs, np.stack([e[2] for e in beam]))
    res = np.sqrt(np.mean(R**2, axis=1))  # (B, m)
    for e, row in zip(beam, res):
        row[np.isin(s.others, e[0])] = np.nan  # already in that support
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
    Q = np.linalg.qr(s.A[:, list(base)])[0]
    beam = [(base, Q, s.b - Q @ (Q.T @ s.b))]
    for _ in range(max_terms + 1):
        res = np.stack([e[2] for e in beam], axis=1)
        hits = np.flatnonzero(_screen(res, s.screen))
        for h in hits[np.argsort(np.mean(res[:, hits] ** 2, axis=0), kind="stable")]:
            if _exact(*_fit(s.A, s.b, beam[h][0])[1:]):
                return beam[h][0]
        beam = [e for e in beam if len(e[0]) < s.limit] if s.others.size else []
        beam = _grow(s, beam, beam_width) if beam else []
        if not beam:
            return None
    return None


def _smallest_support(s: _System, max_terms: int, beam_width: int) -> tuple[int, ...] | None:
    """Over degrees d = -1, 0, 1, ...: the beam search from the powers 1..x^d, pruned; the smallest exact
    support (then the smallest residual), or None."""
    best = None  # (number of terms, residual, support)
    for d in range(-1, len(s.powers)):
        base = tuple(s.powers[:d + 1])
        if len(base) > s.limit or (best is not None and len(base) >= best[0]):
            break  # more powers alone would not give fewer terms
        Q = np.linalg.qr(s.A[:, list(base) + list(s.others)])[0]
        if _rms(s.b - Q @ (Q.T @ s.b)) > RMS_LIMIT + s.screen:
            continue  # not even all atoms together reproduce y at this degree, so no subset does
        support = _beam_search(s, base, max_terms, beam_width)
        if support is not None:
            support = _prune(s.A, s.b, support)
            r = _fit(s.A, s.b, support)[1]
            if best is None or (len(support), _rms(r)) < best[:2]:
                best = (len(support), _rms(r), support)
    return None if best is None else best[2]


def _rival(s: _System, support: tuple[int, ...]) -> bool:
    """Whether swapping one atom of ``support`` for another usable one is also exact: then the data do not
    single out one description of this size (e.g. samples given to too few digits)."""
    others = np.array([j for j in s.powers + list(s.others) if j not in support], dtype=int)
    for i in range(len(support) if others.size else 0):
        rest = support[:i] + support[i + 1:]
        Q = np.linalg.qr(s.A[:, list(rest)])[0]
        R = _extend(s.A[:, others], Q[None], (s.b - Q @ (Q.T @ s.b))[None])[1][0]
        if any(_exact(*_fit(s.A, s.b, rest + (int(j),))[1:]) for j in others[_screen(R, s.screen)]):
            return True
    return False


def sparse_fit(x: np.ndarray, y: np.ndarray, atoms: Sequence[Atom], *, noise: float | np.ndarray,
               max_terms: int = 10, beam_width: int = 8) -> Piece | None:
    """The fewest atoms whose least-squares combination reproduces y to its error level ``noise`` (sigma_i,
    units of y: a number or one per sample), or None: also when swapping one chosen atom for another is exact
    too, or when a coefficient is below SIGNIFICANCE times its uncertainty (the samples do not determine it).

    Monomials on one interval are strongly correlated and a sparse polynomial may have large cancelling
    coefficients that no greedy path reaches, so powers are taken as nested spaces 1..x^d, d = -1, 0, 1, ...;
    a beam search adds sinusoids one at a time, keeping the ``beam_width`` supports of each size with the
    smallest residual, and each exact support is pruned backwards.  A support has at most (n - 1)/2 atoms.
    Uncertainties UNCERTAINTY_SAFETY * RMS_LIMIT * ||row of R^-1|| (weighted QR) go into the Piece.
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
    if support is None or len(support) > max_terms or _rival(s, support):
        return None
    scale = s.wscale[list(support)]
    coef = _fit(s.A, s.b, support)[0] / scale
    errors = UNCERTAINTY_SAFETY * RMS_LIMIT * np.sqrt(np.sum(_inverse_r(s.A, support)[1] ** 2, axis=1)) / scale
    if np.any(np.abs(coef) < SIGNIFICANCE * errors):
        return None  # a term the samples cannot tell from zero: they do not establish this description
    chosen = tuple(atoms[j] for j in support)
    return Piece(float(x[0]), float(x[-1]), chosen, tuple(float(v) for v in coef),
                 _rms(y - design_matrix(chosen, x) @ coef), 0, x.size - 1, tuple(float(e) for e in errors))
