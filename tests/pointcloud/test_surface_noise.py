"""Tests for helpers.pointcloud.surface_noise: the Kinect noise model, the sensor's share of a surface's spread, and the
surface's own roughness, against closed forms and simulated walls with known bumps."""

import numpy as np
import pytest

from helpers.pointcloud.planes import Plane, rms_distance
from helpers.pointcloud.surface_noise import (MAX_INCIDENCE_DEG, Roughness, kinect_sigma, noise_threshold,
                                              own_roughness, sensor_rms)
from rejections import each_rejection, rejects


def sigma(z, theta):
    """Nguyen et al.'s axial noise (m) at depth z (m) and incidence theta (rad), written out."""
    return 0.0012 + 0.0019 * (z - 0.4) ** 2 + 1e-4 / np.sqrt(z) * theta ** 2 / (np.pi / 2 - theta) ** 2


def test_kinect_sigma_values():
    assert kinect_sigma(2.0) == pytest.approx(0.0012 + 0.0019 * 1.6 ** 2)
    assert kinect_sigma([0.4, 5.0]) == pytest.approx([0.0012, 0.0012 + 0.0019 * 4.6 ** 2])
    assert kinect_sigma(0.1) == pytest.approx(0.0012)  # clipped below the model's range
    assert kinect_sigma(1.5) == pytest.approx(0.0035, abs=5e-5)  # the docstring's "3.5 mm at 1.5 m"
    pts = np.array([[0, 0, 1.5], [1, 2, 3.0]])
    assert noise_threshold(pts) == pytest.approx(3 * kinect_sigma([1.5, 3.0]))
    assert noise_threshold(pts, k=2) == pytest.approx(2 * kinect_sigma([1.5, 3.0]))


def test_sensor_rms_projects_depth_noise_onto_the_normal():
    rng = np.random.default_rng(7)
    facing = np.c_[rng.uniform(-0.5, 0.5, (100, 2)), np.full(100, 2.5)]  # the plane z = 2.5, seen head-on
    theta = np.arctan(np.hypot(facing[:, 0], facing[:, 1]) / 2.5)  # each ray's angle to the normal
    expected = np.sqrt(np.mean(sigma(2.5, theta) ** 2))
    assert sensor_rms(facing, Plane([0, 0, 1.0], -2.5)) == pytest.approx(expected, rel=1e-12)
    # a plane through the camera contains its own viewing rays: depth noise does not leave it
    through = np.c_[rng.uniform(-1, 1, 100), np.zeros(100), rng.uniform(1, 4, 100)]
    assert sensor_rms(through, Plane([0, 1.0, 0], 0.0)) == pytest.approx(0.0, abs=1e-15)
    # simulated: depth noise along the rays gives that spread about a wall seen obliquely
    wall = np.c_[np.full(20000, -1.2), rng.uniform(-1, 1, 20000), rng.uniform(1, 4, 20000)]
    incidence = np.arccos(1.2 / np.linalg.norm(wall, axis=1))  # the wall's normal is the x axis
    noisy = wall * (1 + rng.normal(size=(20000, 1)) * sigma(wall[:, 2], incidence)[:, None] / wall[:, 2:])
    plane = Plane([1.0, 0, 0], 1.2)
    assert rms_distance(noisy, plane) == pytest.approx(sensor_rms(wall, plane), rel=0.03)
    assert MAX_INCIDENCE_DEG == 80.0  # grazing rays are clipped at the sensor's limit, so the spread stays finite
    grazing = np.array([[-1.2, 0.0, 50.0], [-1.2, 0.1, 60.0], [-1.2, 0.0, 70.0]])
    assert np.isfinite(sensor_rms(grazing, plane))
    with pytest.raises(ValueError, match="points"):
        sensor_rms(-facing, plane)


def noisy_wall(rng, roughness, n=6000, strip=0):
    """The wall x = -1.5 seen from the camera: sensor noise along the rays (Kinect model with incidence),
    bumps of RMS ``roughness`` along the normal, and ``strip`` points of a perpendicular surface crossing it."""
    wall = np.c_[np.full(n, -1.5), rng.uniform(-1, 1, n), rng.uniform(1.5, 4.5, n)]
    incidence = np.arccos(1.5 / np.linalg.norm(wall, axis=1))
    depth_error = rng.normal(size=n) * sigma(wall[:, 2], incidence)
    pts = wall * (1 + depth_error / wall[:, 2])[:, None] + np.outer(rng.normal(0, roughness, n), [1.0, 0, 0])
    jamb = np.c_[rng.uniform(-1.6, -1.45, strip), rng.uniform(-1, 1, strip), np.full(strip, 3.0)]  # crosses it
    return np.vstack([pts, jamb]), Plane([1.0, 0, 0], 1.5)


@pytest.mark.parametrize("roughness", [0.0, 0.004, 0.012])
def test_own_roughness_recovers_the_simulated_bumps(roughness):
    pts, plane = noisy_wall(np.random.default_rng(8), roughness, strip=150)
    result = own_roughness(pts, plane)
    assert isinstance(result, Roughness) and result.core <= len(pts)
    assert abs(result.rms - roughness) <= max(result.resolution, 0.1 * roughness)
    assert result.sensor == pytest.approx(sensor_rms(pts[:6000], plane), rel=0.05)
    # the plain difference sqrt(RMS^2 - sensor^2) is pulled up by the strip crossing the wall
    plain = np.sqrt(max(rms_distance(pts, plane) ** 2 - sensor_rms(pts, plane) ** 2, 0.0))
    assert abs(plain - roughness) > abs(result.rms - roughness) + 0.001


def test_own_roughness_resolution_shrinks_with_more_points():
    rng = np.random.default_rng(9)
    few, plane = noisy_wall(rng, 0.0, n=500)
    many, _ = noisy_wall(rng, 0.0, n=8000)
    assert own_roughness(many, plane).resolution < 0.6 * own_roughness(few, plane).resolution
    assert own_roughness(few, plane).rms <= own_roughness(few, plane).resolution  # no false roughness




REJECTED = {
    "points behind the camera": (lambda: noise_threshold(-np.ones((3, 3))), ValueError, "points: need positive"),
}


@each_rejection(REJECTED)
def test_rejects_bad_input(call, error, start):
    rejects(call, error, start)
