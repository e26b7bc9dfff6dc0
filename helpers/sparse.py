"""Sparse least squares: the fewest dictionary functions whose combination reproduces samples exactly.

Least squares is solved by the SVD (``numpy.linalg.lstsq``) or Householder QR, never by the normal
equations, which square the condition number.  "Exact" means: RMS residual <= tol, with
:func:`exact_tolerance` = SAFETY * (0.5*10**(1 - digits) + eps) * max|y| -- the rounding of ``digits``
significant digits plus one unit of float64 round-off, with a safety factor.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from helpers.dictionary import Atom, Piece, design_matrix

SAFETY = 10.0  # factor between the data's rounding level and the residual still called exact
MIN_DISTANCE = 1e-7  # an atom closer than this (unit-norm columns) to the span of the chosen ones is skipped


def exact_tolerance(y: np.ndarray, digits: int = 15) -> float:
    """RMS residual accepted as exact for samples y given to ``digits`` significant digits (units of y)."""
    if not isinstance(digits, (int, np.integer)) or not 1 <= digits <= 17:
        raise ValueError(f"digits: must be an integer from 1 to 17, got {digits!r}")
    y = np.asarray(y, dtype=float)
    if y.size == 0 or not np.all(np.isfinite(y)):
        raise ValueError("y: need a non-empty array of finite values")
    return SAFETY * (0.5 * 10.0 ** (1 - digits) + np.finfo(float).eps) * float(np.max(np.abs(y)))


@dataclass(frozen=True)
class LeastSquares:
    """Least-squares solution of A c ~ y by the SVD: coefficients, RMS residual, singular values of A."""

    coefficients: np.ndarray
    rms_residual: float
    singular_values: np.ndarray
    rank: int

    @property
    def condition_number(self) -> float:
        """sigma_max / sigma_min of A (inf when A is rank deficient)."""
        s = self.singular_values
        return float(s[0] / s[-1]) if s[-1] > 0 else math.inf


def least_squares(A: np.ndarray, y: np.ndarray) -> LeastSquares:
    """min ||A c - y||_2 by ``numpy.linalg.lstsq`` (SVD-based; singular values < eps*max(n, N)*s_max dropped)."""
    A, y = np.asarray(A, dtype=float), np.asarray(y, dtype=float)
    if A.ndim != 2 or y.ndim != 1 or A.shape[0] != y.size:
        raise ValueError(f"A, y: need A of shape (n, N) and y of length n, got {A.shape} and {y.shape}")
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(y))):
        raise ValueError("A, y: must be finite")
    c, _, rank, s = np.linalg.lstsq(A, y, rcond=None)
    return LeastSquares(c, float(np.sqrt(np.mean((A @ c - y) ** 2))), s, int(rank))


def _rms(r: np.ndarray) -> float:
    return float(np.sqrt(np.mean(r**2)))


def _refit(A: np.ndarray, y: np.ndarray, support: Sequence[int]) -> tuple[np.ndarray, float]:
    """SVD least squares on the columns ``support`` of A: (coefficients, RMS residual)."""
    if not support:
        return np.empty(0), _rms(y)
    c = np.linalg.lstsq(A[:, list(support)], y, rcond=None)[0]
    return c, _rms(y - A[:, list(support)] @ c)


def _extend(A: np.ndarray, Q: np.ndarray, r: np.ndarray, allowed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Gram-Schmidt step for each allowed column j: (unit vectors u_j orthogonal to Q, residuals r - u_j u_j.r).

    Q (n-by-k, orthonormal) spans the chosen columns and r is the residual of y off them.  Columns within
    MIN_DISTANCE of span(Q) come back as NaN (adding them would make the fit ill-conditioned).
    """
    P = A[:, allowed]
    for _ in range(2):  # the second pass keeps P orthogonal to Q at round-off
        P = P - Q @ (Q.T @ P)
    norms = np.linalg.norm(P, axis=0)
    U = P / np.where(norms > MIN_DISTANCE, norms, np.nan)
    return U, r[:, None] - U * (U.T @ r)


def _removal_growth(A: np.ndarray, y: np.ndarray, support: tuple[int, ...]) -> np.ndarray:
    """Increase of ||r||^2 when each atom of ``support`` is dropped: c_i^2 / [(A_S^T A_S)^-1]_ii.

    With A_S = QR, c = R^-1 Q^T y and the diagonal is the squared row norms of R^-1 (no normal equations).
    """
    Q, R = np.linalg.qr(A[:, list(support)])
    Rinv = np.linalg.solve(R, np.eye(len(support)))  # R is small and triangular
    return (Rinv @ (Q.T @ y)) ** 2 / np.sum(Rinv**2, axis=1)


def _prune(A: np.ndarray, y: np.ndarray, support: tuple[int, ...], tol: float) -> tuple[int, ...]:
    """Backward pruning: drop, one at a time, the atom whose removal raises the residual least, while <= tol."""
    while support:
        i = int(np.argmin(_removal_growth(A, y, support)))
        trial = support[:i] + support[i + 1:]
        if _refit(A, y, trial)[1] > tol:
            break
        support = trial
    return support


def _improve(A: np.ndarray, y: np.ndarray, support: tuple[int, ...], tol: float,
             candidates: Sequence[int], limit: int) -> tuple[int, ...]:
    """Forward-backward steps: add one atom, prune; keep the result whenever it has fewer atoms."""
    improved = True
    while improved:
        improved = False
        for j in candidates:
            if j in support or len(support) + 1 > limit:
                continue
            if int(np.argmin(_removal_growth(A, y, support + (j,)))) == len(support):
                continue  # j itself would be pruned first, leading back to the (pruned) support
            trial = _prune(A, y, support + (j,), tol)
            if len(trial) < len(support):
                support, improved = trial, True
                break
    return tuple(sorted(support))


def sparse_fit(x: np.ndarray, y: np.ndarray, atoms: Sequence[Atom], *, tol: float, max_terms: int = 10,
               beam_width: int = 8) -> Piece | None:
    """The fewest atoms whose least-squares combination has RMS residual <= tol, or None if > max_terms needed.

    Powers are searched as nested spaces, because monomials on one interval are strongly correlated and a
    sparse polynomial often has large cancelling coefficients (-37.5 + 37.5x - 7.5x^2 + 0.5x^3 = 25 + (x-5)^3/2)
    that no greedy path reaches: for degree d = -1, 0, 1, ... all of 1..x^d are taken, and a beam search adds
    the other atoms (sinusoids), keeping the ``beam_width`` supports of each size with the smallest residual
    after refitting; a degree is skipped at once when not even all its atoms together are exact.  Each exact
    support is pruned backwards (every atom whose removal keeps the residual <= tol is dropped); the smallest
    over all degrees then takes forward-backward steps (add any atom, prune) while they remove atoms.  A
    support uses at most (n - 1)/2 atoms, so that an exact fit is evidence.  Columns are scaled to unit norm
    and atoms within MIN_DISTANCE of the span of those chosen are skipped; coefficients come from the SVD.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.ndim != 1 or y.shape != x.shape or x.size < 4:
        raise ValueError(f"x, y: need two 1-D arrays of one length >= 4, got shapes {x.shape} and {y.shape}")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValueError("x, y: must be finite")
    if not atoms:
        raise ValueError("atoms: need at least one dictionary function")
    if not (isinstance(max_terms, (int, np.integer)) and max_terms >= 0):
        raise ValueError(f"max_terms: must be an integer >= 0, got {max_terms!r}")
    if not (isinstance(beam_width, (int, np.integer)) and beam_width >= 1):
        raise ValueError(f"beam_width: must be an integer >= 1, got {beam_width!r}")
    if not tol >= 0:
        raise ValueError(f"tol: must be >= 0, got {tol!r}")
    raw = design_matrix(atoms, x)
    scale = np.linalg.norm(raw, axis=0)
    bound = np.array([1.0 if a.kind != "power" else float(np.max(np.abs(x))) ** a.k for a in atoms])
    usable = scale > MIN_DISTANCE * math.sqrt(x.size) * bound  # e.g. sin(k*pi*t) vanishing at every sample
    A = np.where(usable, raw / np.where(usable, scale, 1.0), 0.0)
    limit = (x.size - 1) // 2  # at least as many samples to spare as terms: an exact fit is then evidence
    powers = sorted((j for j in range(len(atoms)) if atoms[j].kind == "power" and usable[j]), key=lambda j: atoms[j].k)
    candidates = [j for j in range(len(atoms)) if usable[j]]
    others = np.array([j for j in range(len(atoms)) if atoms[j].kind != "power" and usable[j]], dtype=int)

    def exact_support(base: tuple[int, ...]) -> tuple[int, ...] | None:
        Q = np.linalg.qr(A[:, list(base)])[0] if base else np.empty((x.size, 0))
        beam = [(base, Q, y - Q @ (Q.T @ y))]  # (support, orthonormal basis of its columns, residual)
        for _ in range(max_terms + 1):
            hits = [(_rms(r), s) for s, _, r in beam if _rms(r) <= tol]
            if hits:
                return min(hits)[1]
            grown = []  # (residual, beam entry, candidate column, unit vector, new residual)
            for support, Q, r in beam:
                if len(support) < limit:
                    allowed = others[[j not in support for j in others]]
                    U, R = _extend(A, Q, r, allowed)
                    res = np.sqrt(np.mean(R**2, axis=0))
                    grown += [(res[i], support, Q, int(allowed[i]), U[:, i], R[:, i])
                              for i in np.flatnonzero(np.isfinite(res))]
            grown.sort(key=lambda g: g[0])
            beam, seen = [], set()
            for _, support, Q, j, u, r in grown:
                key = tuple(sorted(support + (j,)))
                if key not in seen:
                    seen.add(key)
                    beam.append((key, np.column_stack([Q, u]), r))
                    if len(beam) == beam_width:
                        break
            if not beam:
                return None
        return None

    best = None  # (number of terms, residual, support) over all degrees
    for d in range(-1, len(powers)):
        base = tuple(powers[:d + 1])
        if len(base) > limit:
            break
        Q = np.linalg.qr(A[:, list(base) + list(others)])[0]  # Householder: spans every column given
        if _rms(y - Q @ (Q.T @ y)) > tol:
            continue  # not even all atoms together reproduce y at this degree, so no subset does
        support = exact_support(base)
        if support is not None:
            support = tuple(sorted(_prune(A, y, support, tol)))
            res = _refit(A, y, support)[1]
            if res <= tol and (best is None or (len(support), res) < best[:2]):
                best = (len(support), res, support)
    if best is None:
        return None
    support = _improve(A, y, best[2], tol, candidates, limit)
    if len(support) > max_terms:
        return None
    c, res = _refit(A, y, support)
    coef = tuple(float(c[i] / scale[j]) for i, j in enumerate(support))
    return Piece(float(x[0]), float(x[-1]), tuple(atoms[j] for j in support), coef, res, 0, x.size - 1)
