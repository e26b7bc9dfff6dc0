import numpy as np
import pytest
import sympy as sp

from helpers.parameters import data_path, exact_interval, exact_number, parse_function


def test_parse_function_reads_sympy_text_and_vectorises():
    f = parse_function("sinh(x)")
    assert f.expr == sp.sinh(f.x) and f.x.is_real
    t = np.linspace(-2, 2, 5)
    np.testing.assert_allclose(f.numeric(t), np.sinh(t), rtol=1e-15)
    g = parse_function("Abs(x)")
    assert sp.simplify(g.expr.subs(g.x, -3)) == 3          # Abs of a real symbol, not a complex modulus
    np.testing.assert_allclose(g.numeric(t), np.abs(t))


def test_exact_numbers_and_intervals():
    assert exact_number(-2, "LOWER") == -2 and exact_number("-pi/2", "LOWER") == -sp.pi / 2
    assert exact_number(0.1, "STEP") == sp.Rational(1, 10) and exact_number(np.int64(3), "N") == 3
    assert exact_interval("-pi/2", "pi/2") == (-sp.pi / 2, sp.pi / 2)


@pytest.mark.parametrize("call, error, match", [
    (lambda: parse_function(3), TypeError, r"^FUNCTION: need a sympy-readable string"),
    (lambda: parse_function("sin(x"), ValueError, r"^FUNCTION: sympy cannot read"),
    (lambda: parse_function("a*x"), ValueError, r"^FUNCTION: 'a\*x' contains a besides x"),
    (lambda: exact_number(True, "LOWER"), TypeError, r"^LOWER: need a number"),
    (lambda: exact_number("oo", "UPPER"), ValueError, r"^UPPER: need a finite real number"),
    (lambda: exact_number("I", "UPPER"), ValueError, r"^UPPER: need a finite real number"),
    (lambda: exact_interval(2, "-pi"), ValueError, r"^LOWER, UPPER: need LOWER < UPPER"),
])
def test_bad_parameters_name_the_parameter(call, error, match):
    with pytest.raises(error, match=match):
        call()


def test_data_path_relative_to_the_notebook(tmp_path):
    (tmp_path / "data").mkdir()
    (tmp_path / "data" / "s.txt").write_text("1 2 3\n")
    assert data_path("data/s.txt", base=tmp_path) == tmp_path / "data" / "s.txt"
    assert data_path(str(tmp_path / "data" / "s.txt"), base="/nonexistent") == tmp_path / "data" / "s.txt"
    with pytest.raises(FileNotFoundError, match="no such data file"):
        data_path("missing.txt", base=tmp_path)
    with pytest.raises(IsADirectoryError):
        data_path("data", base=tmp_path)
    with pytest.raises(TypeError, match="^DATA:"):
        data_path(3)
