"""helpers.checks: numpy's convention (TypeError for a wrong type, ValueError for a bad value), messages that
start with the argument's name, and the values that must pass through unchanged. The refusals are grouped by
check, each distinct one once (another argument for the same refusal proves nothing more)."""

from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from rejections import rejects

from helpers import checks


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


TESTS = Path(__file__).resolve().parent

# Each distinct refusal of each check once: {check: [(call, error, start of the message), ...]}
REJECTED = {
    "integer": [(lambda: checks.integer(True, "n"), TypeError, "n: need an integer, got True"),
                (lambda: checks.integer(-1, "n", minimum=0), ValueError, "n: need an integer >= 0, got -1"),
                (lambda: checks.integer(18, "digits", maximum=17), ValueError, "digits: need an integer <= 17")],
    "real": [(lambda: checks.real("1", "x"), TypeError, "x: need a real number"),
             (lambda: checks.real(np.nan, "x"), ValueError, "x: need a finite number, got nan"),
             (lambda: checks.real(0.0, "step", positive=True), ValueError, "step: need a positive"),
             (lambda: checks.real(-1e-300, "tol", nonnegative=True), ValueError, "tol: need a number >= 0")],
    "interval": [(lambda: checks.interval(1, 1), ValueError, "a, b: need a < b, got 1.0 and 1.0"),
                 (lambda: checks.interval(0, "1", ("lo", "hi")), TypeError, "hi: need a real number")],
    "real_array": [
        (lambda: checks.real_array([True, False], "w"), TypeError, "w: need real numbers, got booleans"),
        (lambda: checks.real_array([1, 2], "p", ndim=2, columns=3), ValueError,
         "p: need a (N, 3) array, got shape (2,)"),
        (lambda: checks.real_array(np.zeros((4, 2)), "p", columns=3), ValueError, "p: need 3 columns"),
        (lambda: checks.real_array(np.zeros((2, 3)), "p", min_rows=3), ValueError, "p: need at least 3 rows"),
        (lambda: checks.real_array([[0, 1], [np.nan, 2]], "p"), ValueError,
         "p: need finite numbers, got nan at index (1, 0) (0-based)"),
        (lambda: checks.real_array([np.nan], "t", finite=False, positive=True), ValueError,
         "t: need positive numbers, got nan at index 0"),
        (lambda: checks.real_array(np.float64("nan"), "z"), ValueError, "z: need finite numbers, got nan")],
    "function": [(lambda: checks.function("sin"), TypeError, "f: need a callable, got 'sin'")],
    "existing_file": [(lambda: checks.existing_file(3), TypeError, "path: need a file path"),
                      (lambda: checks.existing_file("/nonexistent/scan.txt", what="scan file"), FileNotFoundError,
                       "/nonexistent/scan.txt: no such scan file"),
                      (lambda: checks.existing_file(TESTS), IsADirectoryError, f"{TESTS}: is a directory, not a file")],
    "vector": [(lambda: checks.vector([1, 2], "up"), ValueError, "up: need 3 numbers, got 2")],
    "instance": [(lambda: checks.instance(2.0, str, "latex", "a str"), TypeError,
                  "latex: need a str, got 2.0 of type float")],
    "one_of": [(lambda: checks.one_of("tan", ("cos", "sin"), "kind"), ValueError,
                "kind: must be one of ('cos', 'sin')"),
               (lambda: checks.one_of(True, (1, 2), "k"), ValueError, "k: must be one of (1, 2), got True")],
    "in_range": [(lambda: checks.in_range(1.5, "w", 0, 1), ValueError, "w: need a number in [0, 1], got 1.5"),
                 (lambda: checks.in_range(1, "p", 0, 1, high_open=True), ValueError, "p: need a number in [0, 1)"),
                 (lambda: checks.in_range(0, "p", 0, 1, low_open=True), ValueError, "p: need a number in (0, 1]")],
    "length": [(lambda: checks.length([1.0], "y", 2, "values (one per x)"), ValueError,
                "y: need 2 values (one per x), got 1")],
    "rotation": [(lambda: checks.rotation(np.diag([1.0, 1.0, -1.0]), "axes"), ValueError,
                  "axes: need a 3x3 rotation matrix (orthogonal, determinant +1)")],
}


@pytest.mark.parametrize("cases", list(REJECTED.values()), ids=list(REJECTED))
def test_rejects_bad_input(cases):
    for call, error, start in cases:
        rejects(call, error, start)
