import math
from fractions import Fraction

import numpy as np
import pytest
from rejections import each_rejection, rejects

from helpers.candidates import (
    Atom,
    Piece,
    as_fraction,
    candidates,
    design_matrix,
    format_sum,
    significant,
)


def test_atoms_evaluate_their_closed_forms():
    x = np.linspace(5, 10, 11)
    assert np.array_equal(Atom("power", 3)(x), x**3)
    np.testing.assert_allclose(Atom("sin", 2, 5, 10)(x), np.sin(2 * np.pi * (x - 5) / 5), atol=1e-15)
    np.testing.assert_allclose(Atom("cos", 3, 5, 10)(x), np.cos(3 * np.pi * (x - 5) / 5), atol=1e-15)
    assert Atom("cos", 1, 0, 2).omega == pytest.approx(np.pi / 2)


def test_labels_and_latex():
    assert [Atom("power", k).label for k in range(3)] == ["1", "x", "x^2"]
    assert Atom("sin", 1, 0, 1).label == "sin(pi*x)"
    assert Atom("cos", 2, 5, 10).label == "cos(2*pi*(x - 5)/5)"
    assert Atom("sin", 3, -1, 2).label == "sin(pi*(x + 1))"      # 3*pi/3 simplified
    assert Atom("sin", 1, 0.5, 1).label == "sin(2*pi*(x - 0.5))"  # not pi*(x - 0.5)/0.5
    assert Atom("cos", 3, -3, 7).label == "cos(3*pi*(x + 3)/10)"
    assert Atom("power", 3).latex() == "x^{3}"
    assert Atom("sin", 1, 0, 5).latex() == r"\sin\left(\frac{\pi x}{5}\right)"


def test_dictionary_holds_powers_then_sinusoids():
    atoms = candidates(0, 1, max_degree=3, max_frequency=2)
    assert [a.label for a in atoms] == ["1", "x", "x^2", "x^3", "cos(pi*x)", "sin(pi*x)", "cos(2*pi*x)",
                                        "sin(2*pi*x)"]
    assert len(candidates(5, 10)) == 9 + 20
    A = design_matrix(atoms, np.array([0.0, 0.5]))
    np.testing.assert_allclose(A[1], [1, 0.5, 0.25, 0.125, 0, 1, -1, 0], atol=1e-15)


@pytest.mark.parametrize("value, expected", [(-37.5, Fraction(-75, 2)), (4 / 7, Fraction(4, 7)),
                                             (0.1 + 0.2, Fraction(3, 10)), (10.0, Fraction(10)),
                                             (-7.499999999999, Fraction(-15, 2))])
def test_simple_fractions_are_recognised(value, expected):
    assert as_fraction(value) == expected


@pytest.mark.parametrize("value", [math.pi, math.sqrt(2), math.e / 7])
def test_other_numbers_are_not_fractions(value):
    assert as_fraction(value) is None


def test_fractions_follow_the_coefficients_accuracy():
    assert as_fraction(-0.1369, tol=1e-13) == Fraction(-1369, 10000)
    assert as_fraction(1 / 997, tol=1e-14) == Fraction(1, 997)
    assert as_fraction(1 / 997, tol=1e-6) is None          # too many fractions within 1e-6 to trust q = 997
    assert as_fraction(0.3333333334, tol=1e-13) is None     # off 1/3 by 6.7e-11: not 1/3 at this accuracy
    assert as_fraction(0.3333333334, tol=1e-9) == Fraction(1, 3)
    # the false-match chance: random numbers rarely land within tol of a fraction with q <= Q(tol)
    rng = np.random.default_rng(0)
    hits = sum(as_fraction(v, tol=1e-10) is not None for v in rng.uniform(-5, 5, 2000))
    assert hits <= 10


def test_numbers_print_with_the_digits_they_have():
    assert format_sum([Atom("power", 1)], [5.90490000001], uncertainties=[1e-9]) == "5.9049*x"
    assert format_sum([Atom("power", 0)], [-0.1369], uncertainties=[1e-13]) == "-0.1369"
    assert format_sum([Atom("power", 1)], [0.3333333334], uncertainties=[1e-13]) == "0.3333333334*x"
    assert format_sum([Atom("power", 1)], [-37.5], uncertainties=[1e-10]) == "-75/2*x"
    assert format_sum([Atom("power", 1)], [-37.5], uncertainties=[1e-2]) == "-37.5*x"  # too coarse for q = 2
    assert format_sum([Atom("power", 2)], [-1.86], uncertainties=[1e-12]) == "-1.86*x^2"  # not -93/50
    assert format_sum([Atom("power", 2)], [0.4], uncertainties=[1e-12]) == "2/5*x^2"  # q <= 10: a fraction
    assert significant(math.pi, 1e-3) == "3.142" and significant(-1234.5, 1.0) == "1234"


def test_format_sum_writes_the_2015_pieces():
    right = candidates(5, 10, 3, 0)
    assert format_sum(right, [-37.5, 37.5, -7.5, 0.5]) == "-75/2 + 75/2*x - 15/2*x^2 + 1/2*x^3"
    assert format_sum(right, [-37.5, 37.5, -7.5, 0.5], latex=True) == \
        r"-\frac{75}{2} + \frac{75}{2} x - \frac{15}{2} x^{2} + \frac{1}{2} x^{3}"
    assert format_sum(right[1:3], [10.0, -1.0]) == "10*x - x^2"
    assert format_sum(right[:1], [0.0]) == "0"
    assert format_sum([Atom("sin", 1)], [math.pi]) == "3.14159265359*sin(pi*x)"  # default tol 1e-12


def test_piece_maps_labels_to_coefficients_and_evaluates():
    atoms = (Atom("power", 1), Atom("cos", 1))
    p = Piece(0.0, 1.0, atoms, (2.0, -0.5), 0.0, 0, 10)
    assert dict(p.terms) == {"x": 2.0, "cos(pi*x)": -0.5}
    assert p(0.5) == pytest.approx(1.0)
    assert str(p) == "2*x - 1/2*cos(pi*x)"
    with pytest.raises(TypeError):
        p.terms["x"] = 3.0  # read-only


#: One row per check: (call, exception, start of the message); the checks themselves are tested in test_checks.
REJECTED = {
    "kind": (lambda: Atom("tan", 1), ValueError, "kind: must be one of"),
    "sinusoid k 0": (lambda: Atom("sin", 0), ValueError, "k: need an integer >= 1"),
    "coefficients per atom": (lambda: format_sum(candidates(0, 1, 1, 0), [1.0]), ValueError,
                              "coefficients: need 2 coefficients (one per atom), got 1"),
    # evaluated, a piece one coefficient short would drop the last atom's term
    "piece coefficients per atom": (lambda: Piece(0, 1, candidates(0, 1, 1, 0), (2.0,), 0.0, 0, 10), ValueError,
                                    "coefficients: need 2 coefficients (one per atom), got 1"),
}


@each_rejection(REJECTED)
def test_rejects_bad_input(call, error, start):
    rejects(call, error, start)
