import numpy as np
import pytest

from helpers.dictionary import design_matrix, dictionary
from helpers.sparse import exact_tolerance, least_squares, sparse_fit


def rounded(v, digits=15):
    """Samples as a data file holds them: rounded to ``digits`` significant digits."""
    return np.array([float(f"{t:.{digits - 1}e}") for t in v])


def random_sparse(rng, atoms, max_terms=5):
    idx = rng.choice(len(atoms), size=int(rng.integers(1, max_terms + 1)), replace=False)
    coef = rng.choice([-1, 1], size=idx.size) * rng.uniform(0.5, 3, size=idx.size)
    return {atoms[i]: c for i, c in zip(idx, coef)}


INTERVALS = [(0.0, 1.0, 101), (0.0, 10.0, 101), (-1.0, 2.0, 61), (2.0, 5.0, 121), (5.0, 10.0, 51)]


@pytest.mark.parametrize("seed", range(8))
def test_recovers_random_sparse_combinations(seed):
    rng = np.random.default_rng(seed)
    for a, b, n in INTERVALS:
        x = np.linspace(a, b, n)
        atoms = dictionary(a, b)  # the full default dictionary: powers to x^8, k up to 10
        truth = random_sparse(rng, dictionary(a, b, 5, 6))
        y = rounded(sum(c * f(x) for f, c in truth.items()))
        piece = sparse_fit(x, y, atoms, tol=exact_tolerance(y))
        assert piece is not None
        assert set(piece.atoms) == {type(f)(f.kind, f.k, a, b) for f in truth}
        for f, c in zip(piece.atoms, piece.coefficients):
            assert c == pytest.approx(truth[f], rel=1e-7)


def test_pure_polynomial_with_cancelling_coefficients():
    # -37.5 + 37.5x - 7.5x^2 + 0.5x^3 = 25 + (x-5)^3/2 on [5, 10]: no greedy path through single monomials
    x = np.linspace(5, 10, 51)
    y = -37.5 + 37.5 * x - 7.5 * x**2 + 0.5 * x**3
    piece = sparse_fit(x, y, dictionary(5, 10), tol=exact_tolerance(y))
    assert [a.label for a in piece.atoms] == ["1", "x", "x^2", "x^3"]
    np.testing.assert_allclose(piece.coefficients, [-37.5, 37.5, -7.5, 0.5], rtol=1e-10)
    assert piece.rms_residual < 1e-12


def test_no_sparse_combination_gives_none():
    x = np.linspace(0, 1, 101)
    assert sparse_fit(x, np.exp(x), dictionary(0, 1), tol=exact_tolerance(np.exp(x))) is None
    # eleven terms are needed but at most ten allowed
    atoms = dictionary(0, 1)
    y = sum(atoms[j](x) for j in range(9, 20))
    assert sparse_fit(x, y, atoms, tol=exact_tolerance(y), max_terms=10) is None
    assert len(sparse_fit(x, y, atoms, tol=exact_tolerance(y), max_terms=11).atoms) == 11


def test_zero_samples_need_no_terms():
    x = np.linspace(0, 1, 11)
    piece = sparse_fit(x, np.zeros(11), dictionary(0, 1), tol=0.0)
    assert piece.atoms == () and piece(0.3) == 0


def test_exact_tolerance_is_the_rounding_level():
    y = np.array([-2.0, 1.0])
    assert exact_tolerance(y, 15) == pytest.approx(10 * (5e-15 + np.finfo(float).eps) * 2)
    assert exact_tolerance(y, 6) == pytest.approx(10 * (5e-6 + np.finfo(float).eps) * 2)


def test_least_squares_matches_the_svd():
    rng = np.random.default_rng(1)
    A = rng.normal(size=(30, 4))
    c_true = np.array([1.0, -2.0, 0.5, 3.0])
    fit = least_squares(A, A @ c_true)
    np.testing.assert_allclose(fit.coefficients, c_true, rtol=1e-12)
    np.testing.assert_allclose(fit.singular_values, np.linalg.svd(A, compute_uv=False), rtol=1e-12)
    assert fit.condition_number == pytest.approx(np.linalg.cond(A), rel=1e-10)
    assert fit.rank == 4 and fit.rms_residual < 1e-13
    # a residual orthogonal to range(A) is left alone
    r = rng.normal(size=30)
    r -= A @ np.linalg.pinv(A) @ r
    assert least_squares(A, A @ c_true + r).rms_residual == pytest.approx(np.sqrt(np.mean(r**2)))


def test_rank_deficient_design_has_infinite_condition_number():
    A = np.column_stack([np.ones(5), np.ones(5)])
    fit = least_squares(A, np.ones(5))
    assert fit.rank == 1
    assert fit.condition_number > 1e15


def test_bad_inputs():
    x = np.linspace(0, 1, 11)
    atoms = dictionary(0, 1)
    with pytest.raises(ValueError, match="digits"):
        exact_tolerance(x, 0)
    with pytest.raises(ValueError, match="y"):
        exact_tolerance([], 15)
    with pytest.raises(ValueError, match="A, y"):
        least_squares(np.ones((3, 2)), np.ones(4))
    with pytest.raises(ValueError, match="A, y"):
        least_squares(np.full((3, 2), np.nan), np.ones(3))
    with pytest.raises(ValueError, match="x, y"):
        sparse_fit(x, x[:-1], atoms, tol=1e-12)
    with pytest.raises(ValueError, match="x, y"):
        sparse_fit(x, np.full(11, np.inf), atoms, tol=1e-12)
    with pytest.raises(ValueError, match="atoms"):
        sparse_fit(x, x, [], tol=1e-12)
    with pytest.raises(ValueError, match="max_terms"):
        sparse_fit(x, x, atoms, tol=1e-12, max_terms=-1)
    with pytest.raises(ValueError, match="beam_width"):
        sparse_fit(x, x, atoms, tol=1e-12, beam_width=0)
    with pytest.raises(ValueError, match="tol"):
        sparse_fit(x, x, atoms, tol=-1.0)
    assert design_matrix(atoms, x).shape == (11, len(atoms))
