"""Builders shared by the point-cloud tests: random rigid motions, noisy points on a known plane and the
simulator's true planes.  Imported as ``from _clouds import ...`` (pytest puts this folder on ``sys.path``)."""

import numpy as np

from helpers.pointcloud.planes import Plane


def random_rotation(rng):
    """A random proper rotation (QR of a Gaussian matrix, signs fixed so that it is uniform, det = +1)."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def image_of(plane, rotation, shift):
    """The image of ``plane`` under ``p -> R p + t``: normal ``R n``, offset ``d - (R n) . t``."""
    normal = rotation @ plane.normal
    return Plane(normal, plane.offset - normal @ shift)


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
    """The simulator's true plane of the surface ``name`` (a helpers.pointcloud.Truth)."""
    return Plane.from_surface(truth.surfaces[truth.index(name)])
