"""Test data the test modules share (``tests/`` is on ``sys.path``, as for ``rejections``)."""

from __future__ import annotations

import numpy as np
from scipy import integrate


def rounded(v, digits: int = 15) -> np.ndarray:
    """Samples as a data file holds them: rounded to ``digits`` significant digits."""
    return np.array([float(f"{t:.{digits - 1}e}") for t in v])


def random_sparse(rng: np.random.Generator, atoms, max_terms: int = 5) -> dict:
    """1 to ``max_terms`` of ``atoms``, each with a coefficient of modulus 0.5 to 3 and a random sign."""
    idx = rng.choice(len(atoms), size=int(rng.integers(1, max_terms + 1)), replace=False)
    coef = rng.choice([-1, 1], size=idx.size) * rng.uniform(0.5, 3, size=idx.size)
    return {atoms[i]: c for i, c in zip(idx, coef)}


def dense_l2(f, poly, a: float, b: float, m: int = 20_001) -> float:
    """||f - poly||_2 on [a, b] by the trapezoid rule on ``m`` points: a second method beside quadrature."""
    x = np.linspace(a, b, m)
    return float(np.sqrt(integrate.trapezoid((f(x) - poly(x)) ** 2, x)))
