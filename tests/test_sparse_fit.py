import numpy as np
import pytest
from builders import random_sparse, rounded
from rejections import each_rejection, rejects

from helpers.candidates import Atom, candidates, design_matrix
from helpers.sparse_fit import dense_fit, rounding_noise, sparse_fit


INTERVALS = [(0.0, 1.0, 101), (0.0, 10.0, 101), (-1.0, 2.0, 61), (2.0, 5.0, 121), (5.0, 10.0, 51)]


@pytest.mark.parametrize("seed", range(8))
def test_recovers_random_sparse_combinations(seed):
    rng = np.random.default_rng(seed)
    for a, b, n in INTERVALS:
        x = np.linspace(a, b, n)
        atoms = candidates(a, b)  # the full default dictionary: powers to x^8, k up to 10
        truth = random_sparse(rng, candidates(a, b, 5, 6))
        y = rounded(sum(c * f(x) for f, c in truth.items()))
        piece = sparse_fit(x, y, atoms, noise=rounding_noise(y))
        assert piece is not None
        assert set(piece.atoms) == {type(f)(f.kind, f.k, a, b) for f in truth}
        for f, c in zip(piece.atoms, piece.coefficients):
            assert c == pytest.approx(truth[f], rel=1e-7)


def test_pure_polynomial_with_cancelling_coefficients():
    # -37.5 + 37.5x - 7.5x^2 + 0.5x^3 = 25 + (x-5)^3/2 on [5, 10]: no greedy path through single monomials
    x = np.linspace(5, 10, 51)
    y = -37.5 + 37.5 * x - 7.5 * x**2 + 0.5 * x**3
    piece = sparse_fit(x, y, candidates(5, 10), noise=rounding_noise(y))
    assert [a.label for a in piece.atoms] == ["1", "x", "x^2", "x^3"]
    np.testing.assert_allclose(piece.coefficients, [-37.5, 37.5, -7.5, 0.5], rtol=1e-10)
    assert piece.rms_residual < 1e-12


def test_no_sparse_combination_gives_none():
    x = np.linspace(0, 1, 101)
    assert sparse_fit(x, np.exp(x), candidates(0, 1), noise=rounding_noise(np.exp(x))) is None
    # eleven terms are needed but at most ten allowed
    atoms = candidates(0, 1)
    y = sum(atoms[j](x) for j in range(9, 20))
    assert sparse_fit(x, y, atoms, noise=rounding_noise(y), max_terms=10) is None
    assert len(sparse_fit(x, y, atoms, noise=rounding_noise(y), max_terms=11).atoms) == 11


def test_two_equally_good_descriptions_give_none():
    # near 0, sin(pi x) ~ pi x: at 3 digits the samples cannot tell x from sin(pi x)
    x = np.linspace(0, 0.02, 21)
    y = rounded(np.pi * x, 3)
    atoms = (Atom("power", 1), Atom("sin", 1))
    assert sparse_fit(x, y, atoms[:1], noise=rounding_noise(y, 3)).terms.keys() == {"x"}
    assert sparse_fit(x, y, atoms, noise=rounding_noise(y, 3)) is None
    y = rounded(np.pi * x, 15)  # at 15 digits they can
    assert sparse_fit(x, y, atoms, noise=rounding_noise(y, 15)).terms.keys() == {"x"}


def test_a_small_term_is_kept_when_the_digits_establish_it_and_refused_when_they_do_not():
    x = np.linspace(0.0, 10.0, 101)
    atoms = candidates(0.0, 10.0)
    f = x**2 + 1e-6 * np.sin(np.pi * x / 5)  # the sine is a millionth of the square: 15 digits resolve it
    piece = sparse_fit(x, rounded(f), atoms, noise=rounding_noise(rounded(f)))
    assert piece is not None and len(piece.atoms) == 2
    assert piece.coefficients[[a.kind for a in piece.atoms].index("sin")] == pytest.approx(1e-6, rel=1e-6)
    # to one significant digit a 2-term formula reproduces the 2015 data, but neither term stands out of its
    # uncertainty: no description, rather than a confident wrong one
    g = np.where(x <= 5, 10 * x - x**2, -37.5 + 37.5 * x - 7.5 * x**2 + 0.5 * x**3)
    assert sparse_fit(x, rounded(g, 1), atoms, noise=rounding_noise(rounded(g, 1), 1)) is None


def test_zero_samples_need_no_terms():
    x = np.linspace(0, 1, 11)
    piece = sparse_fit(x, np.zeros(11), candidates(0, 1), noise=1e-12)
    assert piece.atoms == () and piece(0.3) == 0


def test_rounding_noise_is_each_samples_half_unit():
    y = np.array([-2.0, 0.03, 0.0, 87.5])
    u = rounding_noise(y, 6)  # half units of the 6th significant digit, computed by hand
    floor = 16 * np.finfo(float).eps * 87.5
    np.testing.assert_allclose(u, np.sqrt(np.array([5e-6, 5e-8, 0.0, 5e-5]) ** 2 + floor**2), rtol=1e-12)
    assert rounding_noise(y, 15)[1] == pytest.approx(floor, rel=1e-3)  # the float64 floor dominates


def test_exact_is_judged_per_sample():
    # y spans 1e-3 .. 1e2 at 6 digits: a fit whose error sits on the small samples must be refused
    x = np.linspace(0, 1, 51)
    y = rounded(0.001 + 100 * x**4, 6)
    atoms = candidates(0, 1, 4, 0)
    assert [a.label for a in sparse_fit(x, y, atoms, noise=rounding_noise(y, 6)).atoms] == ["1", "x^4"]
    y_bad = y + np.where(x < 0.1, 2e-5, 0)  # 2e-5 is tiny next to max|y|, but 40 half units of those samples
    piece = sparse_fit(x, y_bad, atoms, noise=rounding_noise(y, 6))
    assert piece is None or len(piece.atoms) > 2


def test_coefficient_uncertainties_cover_the_error():
    x = np.linspace(0, 1, 101)
    for digits in (5, 8, 12, 15):
        y = rounded(2 - 3 * x**2 + 4 / 7 * np.cos(2 * np.pi * x), digits)
        piece = sparse_fit(x, y, candidates(0, 1), noise=rounding_noise(y, digits))
        truth = {"1": 2, "x^2": -3, "cos(2*pi*x)": 4 / 7}
        assert set(piece.terms) == set(truth)
        for (name, c), u in zip(piece.terms.items(), piece.uncertainties):
            assert abs(c - truth[name]) <= u < 1e4 * 10.0 ** -digits * 10


def test_dense_fit_reports_rank_and_fits():
    x = np.linspace(0, 10, 101)
    atoms = candidates(0, 10, 9, 10)
    fit = dense_fit(x, np.sin(x), atoms)
    assert fit.rank < len(atoms)  # 30 nearly dependent columns: numerically rank deficient
    scale = np.linalg.norm(design_matrix(atoms, x), axis=0)
    np.testing.assert_allclose(fit.singular_values, np.linalg.svd(design_matrix(atoms, x) / scale, compute_uv=False),
                               rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(design_matrix(atoms, x) @ fit.coefficients, np.sin(x), atol=1e-6)
    twice = dense_fit(np.arange(5.0), np.ones(5), candidates(0, 1, 0, 0) * 2)  # two equal columns
    assert twice.rank == 1 and twice.coefficients == pytest.approx([0.5, 0.5])  # the minimum-norm solution


X11 = np.linspace(0, 1, 11)
ATOMS = candidates(0, 1)

#: One row per refusal that guards a wrong answer (call, exception, start of the message).
REJECTED = {
    "lengths differ": (lambda: sparse_fit(X11, X11[:-1], ATOMS, noise=1e-12), ValueError,
                       "y: need 11 values (one per x), got 10"),
    "noise negative": (lambda: sparse_fit(X11, X11, ATOMS, noise=-1.0), ValueError,
                       "noise: need positive numbers, got -1.0"),
}


@each_rejection(REJECTED)
def test_rejects_bad_input(call, error, start):
    rejects(call, error, start)


def test_design_matrix_has_one_column_per_atom():
    assert design_matrix(ATOMS, X11).shape == (11, len(ATOMS))


def test_all_zero_samples_have_a_positive_error_level():
    # a floor of the smallest normal float: with sigma = 0 a check of a misfit against it divides 0 by 0
    sigma = rounding_noise(np.zeros(5))
    assert np.all(sigma > 0) and np.all(sigma <= np.finfo(float).tiny)
