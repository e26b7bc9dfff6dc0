"""helpers.checks: numpy's convention (TypeError for a wrong type, ValueError for a bad value), messages that
start with the argument's name, and the values that must pass through unchanged."""

import numpy as np
import sympy as sp

from helpers import checks
from rejections import each_rejection, rejects


def test_accepted_values_come_back_as_plain_python_or_float_arrays(tmp_path):
    assert checks.integer(np.int64(3), "n") == 3 and type(checks.integer(sp.Integer(3), "n")) is int
    assert checks.real(np.float32(0.5), "x") == 0.5 and checks.real(2, "x") == 2.0
    assert checks.real(np.inf, "x", finite=False) == np.inf
    assert checks.interval(np.int64(0), 1.5) == (0.0, 1.5)
    arr = checks.real_array([[1, 2, 3]], "points", ndim=2, columns=3, min_rows=1)
    assert arr.dtype == float and arr.shape == (1, 3)
    assert checks.function(np.sin) is np.sin and checks.seed(0) == 0
    v = checks.vector((0, -1, 0), "up")
    assert v.dtype == float and v.tolist() == [0.0, -1.0, 0.0]
    assert checks.instance("s", str, "x", "a str") == "s" and checks.one_of("sin", ("cos", "sin"), "kind") == "sin"
    assert checks.in_range(0, "p", 0, 1) == 0.0 and checks.in_range(1e300, "s", 1, np.inf) == 1e300
    checks.length([1, 2], "y", 2, "values")
    assert "vector" in checks.__all__
    f = tmp_path / "a.txt"
    f.write_text("1\n")
    assert checks.existing_file(str(f)) == f
    err = checks.at_line(f, 12, "'x' is not a number")
    assert isinstance(err, ValueError) and str(err) == f"{f}, line 12: 'x' is not a number"


REJECTED = {
    "integer from a bool": (lambda: checks.integer(True, "n"), TypeError, "n: need an integer, got True"),
    "integer from 2.0": (lambda: checks.integer(2.0, "n"), TypeError, "n: need an integer, got 2.0 of type float"),
    "integer from a string": (lambda: checks.integer("3", "n"), TypeError, "n: need an integer"),
    "integer from a symbol": (lambda: checks.integer(sp.Symbol("n"), "n"), TypeError, "n: need an integer"),
    "integer below": (lambda: checks.integer(-1, "n", minimum=0), ValueError, "n: need an integer >= 0, got -1"),
    "integer above": (lambda: checks.integer(18, "digits", maximum=17), ValueError, "digits: need an integer <= 17"),
    "real from a string": (lambda: checks.real("1", "x"), TypeError, "x: need a real number"),
    "real from a bool": (lambda: checks.real(False, "x"), TypeError, "x: need a real number"),
    "real complex": (lambda: checks.real(1j, "x"), TypeError, "x: need a real number"),
    "real NaN": (lambda: checks.real(np.nan, "x"), ValueError, "x: need a finite number, got nan"),
    "real not positive": (lambda: checks.real(0.0, "step", positive=True), ValueError, "step: need a positive"),
    "real negative": (lambda: checks.real(-1e-300, "tol", nonnegative=True), ValueError, "tol: need a number >= 0"),
    "interval empty": (lambda: checks.interval(1, 1), ValueError, "a, b: need a < b, got 1.0 and 1.0"),
    "interval named": (lambda: checks.interval(0, "1", ("lo", "hi")), TypeError, "hi: need a real number"),
    "array of booleans": (lambda: checks.real_array([True, False], "w"), TypeError,
                          "w: need real numbers, got booleans"),
    "array of complex": (lambda: checks.real_array([1j], "w"), TypeError, "w: need real numbers, got complex"),
    "array of strings": (lambda: checks.real_array(["1"], "w"), TypeError, "w: need real numbers, got strings"),
    "array of objects": (lambda: checks.real_array([1, None], "w"), TypeError, "w: need real numbers, got Python"),
    "array ndim": (lambda: checks.real_array([1, 2], "p", ndim=2, columns=3), ValueError,
                   "p: need a (N, 3) array, got shape (2,)"),
    "array columns": (lambda: checks.real_array(np.zeros((4, 2)), "p", columns=3), ValueError, "p: need 3 columns"),
    "array rows": (lambda: checks.real_array(np.zeros((2, 3)), "p", min_rows=3), ValueError, "p: need at least 3 rows"),
    "array NaN located": (lambda: checks.real_array([[0, 1], [np.nan, 2]], "p"), ValueError,
                          "p: need finite numbers, got nan at index (1, 0) (0-based)"),
    "array not positive": (lambda: checks.real_array([1.0, 0.0], "size", positive=True), ValueError,
                           "size: need positive numbers, got 0.0 at index 1 (0-based)"),
    "NaN not positive": (lambda: checks.real_array([np.nan], "t", finite=False, positive=True), ValueError,
                         "t: need positive numbers, got nan at index 0"),
    "NaN scalar": (lambda: checks.real_array(np.float64("nan"), "z"), ValueError, "z: need finite numbers, got nan"),
    "not callable": (lambda: checks.function("sin"), TypeError, "f: need a callable, got 'sin'"),
    "seed negative": (lambda: checks.seed(-1), ValueError, "seed: need an integer >= 0"),
    "seed a float": (lambda: checks.seed(1.0), TypeError, "seed: need an integer"),
    "path a number": (lambda: checks.existing_file(3), TypeError, "path: need a file path"),
    "vector of 2": (lambda: checks.vector([1, 2], "up"), ValueError, "up: need 3 numbers, got 2"),
    "instance": (lambda: checks.instance(2.0, str, "latex", "a str"), TypeError, "latex: need a str, got 2.0 of type float"),
    "one of": (lambda: checks.one_of("tan", ("cos", "sin"), "kind"), ValueError, "kind: must be one of ('cos', 'sin')"),
    "one of, not equal": (lambda: checks.one_of(True, (1, 2), "k"), ValueError, "k: must be one of (1, 2), got True"),
    "in range, closed": (lambda: checks.in_range(1.5, "w", 0, 1), ValueError, "w: need a number in [0, 1], got 1.5"),
    "in range, open": (lambda: checks.in_range(1, "p", 0, 1, high_open=True), ValueError, "p: need a number in [0, 1)"),
    "in range, NaN": (lambda: checks.in_range(np.nan, "p", 0, 1), ValueError, "p: need a finite number, got nan"),
    "in range, open below": (lambda: checks.in_range(0, "p", 0, 1, low_open=True), ValueError, "p: need a number in (0, 1]"),
    "in range, a string": (lambda: checks.in_range("1", "p", 0, 1), TypeError, "p: need a real number"),
    "rotation a reflection": (lambda: checks.rotation(np.diag([1.0, 1.0, -1.0]), "axes"), ValueError,
                              "axes: need a 3x3 rotation matrix (orthogonal, determinant +1)"),
    "rotation not orthogonal": (lambda: checks.rotation(2 * np.eye(3), "r"), ValueError, "r: need a 3x3 rotation"),
    "rotation 2x3": (lambda: checks.rotation(np.eye(3)[:2], "r"), ValueError, "r: need a 3x3 rotation"),
    "length": (lambda: checks.length([1.0], "y", 2, "values (one per x)"), ValueError, "y: need 2 values (one per x), got 1"),
    "vector of strings": (lambda: checks.vector(["1", "2", "3"], "up"), TypeError, "up: need real numbers"),
    "missing file": (lambda: checks.existing_file("/nonexistent/scan.txt", what="scan file"), FileNotFoundError,
                     "/nonexistent/scan.txt: no such scan file"),
}


@each_rejection(REJECTED)
def test_rejects_bad_input(call, error, start):
    rejects(call, error, start)


def test_a_directory_given_as_a_file(tmp_path):
    rejects(lambda: checks.existing_file(tmp_path), IsADirectoryError, f"{tmp_path}: is a directory, not a file")
