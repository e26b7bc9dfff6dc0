"""Builders shared by several test modules: random rigid motions, noisy points on a known plane and the
simulator's true planes (the plane tests); the bad intervals and functions every approximation routine must
refuse (test_approx, test_norms).  Imported as ``from _builders import ...`` (pytest
puts this folder on ``sys.path``)."""

import math

import numpy as np

from helpers.planes import Plane


def random_rotation(rng):
    """A random proper rotation (QR of a Gaussian matrix, signs fixed so that it is uniform, det = +1)."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def plane_points(rng, normal, offset, n=500, half=1.0, sigma=0.0):
    """Points on n . p + offset = 0 (uniform on a square of side 2 half), with Gaussian noise along n."""
    normal = np.asarray(normal, float) / np.linalg.norm(normal)
    u = np.cross(normal, [1.0, 0, 0] if abs(normal[0]) < 0.9 else [0, 1.0, 0])
    u /= np.linalg.norm(u)
    v = np.cross(normal, u)
    s = rng.uniform(-half, half, (n, 2))
    points = -offset * normal + s[:, :1] * u + s[:, 1:] * v
    return points + rng.normal(0, sigma, (n, 1)) * normal if sigma else points


def true_plane(truth, name):
    """The simulator's true plane of the surface ``name`` (a helpers.scenes.Truth)."""
    return Plane.from_surface(truth.surfaces[truth.index(name)])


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
