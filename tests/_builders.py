"""Builders shared by several test modules: the bad intervals and functions every approximation routine must
refuse (test_approx, test_norms).  Imported as ``from _builders import ...`` (pytest puts this folder on
``sys.path``); the point-cloud tests' builders are tests/pointcloud/_clouds.py."""

import math

import numpy as np


#: (a, b, message) triples that every routine taking an interval [a, b] must refuse with a ValueError.
BAD_INTERVALS = [(1, 1, "a, b"), (2, -2, "a, b"), (np.nan, 1, "a:"), (0, np.inf, "b:"),
                 (-np.inf, 0, "a:"), ("0", 1, "a:"), (0, None, "b:"), (True, 2, "a:")]

#: (f, message) pairs: functions on [0, 1] that every routine taking a vectorised f must refuse.
BAD_FUNCTIONS = [
    (lambda x: np.where(x < 0.25, -np.inf, x), "non-finite"),
    (lambda x: np.where(x > 0.5, np.nan, x), "non-finite"),
    (lambda x: x[:-1], "shape"),
    (lambda x: np.stack([x, x]), "shape"),
    (lambda x: x + 1j, "real"),
    (lambda x: math.sin(x), "vectorised"),
    (lambda x: 1.0 if x > 0.5 else 0.0, "vectorised"),
    ("sin", "callable"),
]
