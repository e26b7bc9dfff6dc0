import numpy as np
import pytest
import sympy as sp
from rejections import each_rejection, rejects

from helpers.parameters import data_path, exact_interval, exact_number, parse_function


def test_parse_function_reads_sympy_text_and_vectorises():
    f = parse_function("sinh(x)")
    assert f.expr == sp.sinh(f.x) and f.x.is_real
    t = np.linspace(-2, 2, 5)
    np.testing.assert_allclose(f.numeric(t), np.sinh(t), rtol=1e-15)
    g = parse_function("Abs(x)")
    assert sp.simplify(g.expr.subs(g.x, -3)) == 3          # Abs of a real symbol, not a complex modulus
    np.testing.assert_allclose(g.numeric(t), np.abs(t))


def test_special_functions_work_on_arrays():
    # issue 21: besselj failed only when called (NameError), gamma said "must accept a numpy array"
    from scipy import special

    t = np.linspace(0.5, 3, 6)
    np.testing.assert_allclose(parse_function("besselj(0,x)").numeric(t), special.j0(t), rtol=1e-14)
    np.testing.assert_allclose(parse_function("gamma(x)").numeric(t), special.gamma(t), rtol=1e-14)


def test_rationals_and_sympy_floats_are_exact():
    # issue 21: Fraction(1, 3) became 0, Fraction(-7, 2) became -3, sympy.Float(0.5) became 0
    from fractions import Fraction

    assert exact_number(Fraction(1, 3), "LOWER") == sp.Rational(1, 3)
    assert exact_number(Fraction(-7, 2), "LOWER") == sp.Rational(-7, 2)
    assert exact_number(sp.Float(0.5), "LOWER") == sp.Rational(1, 2)
    assert exact_interval(Fraction(1, 2), Fraction(2, 3)) == (sp.Rational(1, 2), sp.Rational(2, 3))


def test_exact_numbers_and_intervals():
    assert exact_number(-2, "LOWER") == -2 and exact_number("-pi/2", "LOWER") == -sp.pi / 2
    assert exact_number(0.1, "STEP") == sp.Rational(1, 10) and exact_number(np.int64(3), "N") == 3
    assert exact_interval("-pi/2", "pi/2") == (-sp.pi / 2, sp.pi / 2)


#: One row per refusal, each naming the parameter: (call, exception, start of the message).
OTHER_SYMBOL = "FUNCTION: cannot use 'a*x' as a function of x (not a finite expression in x alone; its symbols: a, x"
REJECTED = {
    "unreadable": (lambda: parse_function("sin(x"), ValueError, "FUNCTION: cannot use 'sin(x'"),
    "another symbol": (lambda: parse_function("a*x"), ValueError, OTHER_SYMBOL),
    # issue 21: never returned; KeyError 'ComplexInfinity'; PrintMethodNotImplementedError
    "too many digits": (lambda: parse_function("9**9**9"), ValueError,
                        "FUNCTION: cannot use '9**9**9' as a function of x (a number of more than 10000 digits)"),
    "infinite": (lambda: parse_function("1/0"), ValueError,
                 "FUNCTION: cannot use '1/0' as a function of x (not a finite expression"),
    "not numeric": (lambda: parse_function("Integral(x,x)"), ValueError, "FUNCTION: cannot use 'Integral(x,x)'"),
    "end a bool": (lambda: exact_number(True, "LOWER"), TypeError, "LOWER: need a number"),
    "end complex": (lambda: exact_number("I", "UPPER"), ValueError, "UPPER: need a finite real number"),
    "ends reversed": (lambda: exact_interval(2, "-pi"), ValueError, "LOWER, UPPER: need LOWER < UPPER"),
}


@each_rejection(REJECTED)
def test_bad_parameters_name_the_parameter(call, error, start):
    rejects(call, error, start)


def test_data_path_relative_to_the_working_folder(tmp_path, monkeypatch):
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "s.txt").write_text("1 2 3\n")
    monkeypatch.chdir(tmp_path / "data")
    assert data_path("s.txt").resolve() == tmp_path / "data" / "s.txt"
    assert data_path("data/s.txt", base=tmp_path) == tmp_path / "data" / "s.txt"
    assert data_path(str(tmp_path / "data" / "s.txt"), base="/nonexistent") == tmp_path / "data" / "s.txt"
    with pytest.raises(FileNotFoundError, match="no such data file"):
        data_path("missing.txt", base=tmp_path)
    with pytest.raises(IsADirectoryError):
        data_path("data", base=tmp_path)
    with pytest.raises(TypeError, match="^DATA:"):
        data_path(3)
