"""Tests for helpers.planes: the Plane object, TLS fitting, smoothness, the noise model."""

import numpy as np
import pytest

from helpers.planes import (Plane, covariance_rms, fit_plane, kinect_sigma, noise_threshold, rms_distance, sensor_rms,
                            smoothness)


def random_rotation(rng):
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
    return -offset * normal + s[:, :1] * u + s[:, 1:] * v + rng.normal(0, sigma, (n, 1)) * normal if sigma else \
        -offset * normal + s[:, :1] * u + s[:, 1:] * v


# ---------------------------------------------------------------- Plane

def test_plane_is_normalised_and_faces_the_camera():
    pl = Plane([0.0, 0.0, -2.0], -4.0)  # z = -2, given with the normal away from the origin
    assert np.allclose(pl.normal, [0, 0, 1]) and pl.offset == pytest.approx(2.0)
    assert pl.distance(np.zeros(3)) > 0  # the camera is on the positive side
    far = Plane([0.0, 0.0, 1.0], -3.0)  # z = 3 ahead of the camera: normal must point back, -z
    assert np.allclose(far.normal, [0, 0, -1]) and far.offset == pytest.approx(3.0)


def test_plane_through_origin_tie_break():
    pl = Plane([0.0, -2.0, 1.0], 0.0)  # largest component is negative -> flipped
    assert pl.offset == 0.0
    assert np.allclose(pl.normal, np.array([0, 2, -1]) / np.sqrt(5))
    assert np.allclose(Plane([0.0, 2.0, -1.0], 0.0).normal, pl.normal)


def test_plane_is_frozen_and_read_only():
    pl = Plane([1.0, 0, 0], 1.0)
    with pytest.raises(AttributeError):
        pl.offset = 2.0
    with pytest.raises(ValueError):
        pl.normal[0] = 5.0


def test_distance_is_signed_orthogonal_distance():
    pl = Plane.through([0, 0, 2.0], [0, 0, 1.0])  # the plane z = 2, normal toward the camera (-z)
    d = pl.distance(np.array([[0, 0, 0], [1, 2, 2], [5, -3, 3.5]]))
    assert np.allclose(d, [2.0, 0.0, -1.5])


def test_angle_between_planes_closed_form():
    a = Plane([0, 0, 1.0], 1.0)
    for deg in (0.0, 12.5, 45.0, 89.0):
        r = np.radians(deg)
        b = Plane([np.sin(r), 0, np.cos(r)], 3.0)
        assert a.angle_to(b) == pytest.approx(deg, abs=1e-6)
    assert a.angle_to(Plane([0, 0, -1.0], 1.0)) == pytest.approx(0.0)  # orientation does not matter


def test_transformed_plane_contains_transformed_points():
    rng = np.random.default_rng(4)
    pl = Plane([0.3, -0.9, -0.2], 1.7)
    pts = plane_points(rng, pl.normal, pl.offset, 50)
    rot, shift = random_rotation(rng), rng.normal(size=3)
    moved = pl.transformed(rot, shift)
    assert np.allclose(moved.distance(pts @ rot.T + shift), 0, atol=1e-12)


def test_repr_is_stable():
    assert repr(Plane([0, 0, 1.0], 1.0)) == "Plane(normal=(0.000000, 0.000000, 1.000000), offset=1.000000)"


@pytest.mark.parametrize("normal, offset, match", [
    ([0, 0, 0], 1.0, "normal"), ([1, 0], 1.0, "normal"), ([np.nan, 0, 1], 1.0, "normal"),
    ([0, 0, 1], np.inf, "offset")])
def test_plane_rejects_bad_input(normal, offset, match):
    with pytest.raises(ValueError, match=match):
        Plane(normal, offset)


def test_plane_methods_reject_bad_input():
    pl = Plane([0, 0, 1.0], 1.0)
    with pytest.raises(ValueError, match="points"):
        pl.distance(np.zeros((4, 2)))
    with pytest.raises(ValueError, match="other"):
        pl.angle_to("floor")
    with pytest.raises(ValueError, match="rotation"):
        pl.transformed(2 * np.eye(3), np.zeros(3))
    with pytest.raises(ValueError, match="translation"):
        pl.transformed(np.eye(3), [0, 1])
    with pytest.raises(ValueError, match="point"):
        Plane.through([0, np.nan, 0], [0, 0, 1])


# ---------------------------------------------------------------- fit_plane

def test_fit_recovers_an_exact_plane_of_any_orientation():
    rng = np.random.default_rng(0)
    for _ in range(5):
        normal = rng.normal(size=3)
        truth = Plane(normal, rng.uniform(0.5, 3))
        fit = fit_plane(plane_points(rng, truth.normal, truth.offset, 40))
        assert fit.angle_to(truth) < 1e-8 and fit.offset == pytest.approx(truth.offset, abs=1e-10)
        assert np.allclose(fit.normal, truth.normal)  # same canonical orientation


def test_fit_is_the_total_least_squares_minimiser():
    rng = np.random.default_rng(1)
    pts = plane_points(rng, [0.2, -1.0, -0.4], 1.8, 300, sigma=0.01)
    fit = fit_plane(pts)
    best = np.sum(fit.distance(pts) ** 2)
    for _ in range(50):  # any other plane has a larger sum of squared orthogonal distances
        other = Plane(fit.normal + rng.normal(scale=1e-3, size=3), fit.offset + rng.normal(scale=1e-3))
        assert np.sum(other.distance(pts) ** 2) > best
    # second method: the eigenvector of the covariance matrix with the smallest eigenvalue
    w, v = np.linalg.eigh(np.cov(pts.T))
    assert fit.angle_to(Plane(v[:, 0], -v[:, 0] @ pts.mean(axis=0))) < 1e-8


def test_fit_handles_a_wall_that_z_of_x_y_cannot():
    rng = np.random.default_rng(2)
    wall = plane_points(rng, [1.0, 0.0, 0.0], 1.2, 400, half=2.0, sigma=0.002) + [0, 0, 3.0]  # x = -1.2
    fit = fit_plane(wall)
    assert fit.angle_to(Plane([1.0, 0, 0], 1.2)) < 0.5 and smoothness(wall, fit) < 0.003
    coef, *_ = np.linalg.lstsq(np.c_[wall[:, :2], np.ones(len(wall))], wall[:, 2], rcond=None)
    z_residual = wall[:, 2] - np.c_[wall[:, :2], np.ones(len(wall))] @ coef
    assert np.sqrt(np.mean(z_residual ** 2)) > 0.5  # z = ax + by + c misses the wall by metres


@pytest.mark.parametrize("points, match", [
    (np.zeros((5, 2)), r"\(N, 3\)"), (np.zeros(3), r"\(N, 3\)"), (np.zeros((2, 3)), "at least 3"),
    (np.array([[0, 0, 1.0], [1, 0, np.nan], [0, 1, 1]]), "non-finite"),
    (np.outer(np.arange(6.0), [1, 2, 3]), "collinear"), (np.ones((4, 3)), "collinear")])
def test_fit_rejects_bad_input(points, match):
    with pytest.raises(ValueError, match=match):
        fit_plane(points)


# ---------------------------------------------------------------- smoothness

def test_smoothness_is_rms_distance_in_metres():
    rng = np.random.default_rng(3)
    base = plane_points(rng, [0, 0, 1.0], 2.0, 200)
    pts = base + np.where(np.arange(200) % 2 == 0, 0.004, -0.004)[:, None] * [0, 0, 1.0]  # +-4 mm exactly
    assert smoothness(pts, Plane([0, 0, 1.0], 2.0)) == pytest.approx(0.004, rel=1e-9)
    assert rms_distance(pts[:1], Plane([0, 0, 1.0], 2.0)) == pytest.approx(0.004)


def test_smoothness_equals_sqrt_lambda_min_only_for_the_tls_plane():
    rng = np.random.default_rng(5)
    pts = plane_points(rng, [0.1, -1.0, -0.3], 1.5, 500, sigma=0.005)
    lam_min = np.linalg.eigvalsh(np.cov(pts.T, bias=True))[0]  # N-normalised covariance
    assert smoothness(pts, fit_plane(pts)) == pytest.approx(np.sqrt(lam_min), rel=1e-9)
    assert covariance_rms(pts) == pytest.approx(np.sqrt(lam_min), rel=1e-12)
    tilted = Plane(fit_plane(pts).normal + [0.02, 0, 0], fit_plane(pts).offset)
    assert smoothness(pts, tilted) > covariance_rms(pts)


def test_smoothness_rejects_bad_input():
    with pytest.raises(ValueError, match="plane"):
        smoothness(np.zeros((3, 3)), (0, 0, 1, 0))
    with pytest.raises(ValueError, match="points"):
        smoothness(np.zeros((3, 2)), Plane([0, 0, 1.0], 1.0))
    with pytest.raises(ValueError, match="plane"):
        rms_distance(np.zeros((3, 3)), None)


# ---------------------------------------------------------------- noise model

def test_kinect_sigma_values():
    assert kinect_sigma(2.0) == pytest.approx(0.0012 + 0.0019 * 1.6 ** 2)
    assert kinect_sigma([0.4, 5.0]) == pytest.approx([0.0012, 0.0012 + 0.0019 * 4.6 ** 2])
    assert kinect_sigma(0.1) == pytest.approx(0.0012)  # clipped below the model's range
    pts = np.array([[0, 0, 1.5], [1, 2, 3.0]])
    assert noise_threshold(pts) == pytest.approx(3 * kinect_sigma([1.5, 3.0]))
    assert noise_threshold(pts, k=2) == pytest.approx(2 * kinect_sigma([1.5, 3.0]))


def test_noise_model_rejects_bad_input():
    with pytest.raises(ValueError, match="depth"):
        kinect_sigma([1.0, np.nan])
    with pytest.raises(ValueError, match="k"):
        noise_threshold(np.ones((3, 3)), k=0)
    with pytest.raises(ValueError, match="points"):
        noise_threshold(np.ones((3, 2)))


def test_sensor_rms_projects_depth_noise_onto_the_normal():
    rng = np.random.default_rng(7)
    facing = np.c_[rng.uniform(-0.5, 0.5, (100, 2)), np.full(100, 2.5)]  # the plane z = 2.5, seen head-on
    assert sensor_rms(facing, Plane([0, 0, 1.0], -2.5)) == pytest.approx(float(kinect_sigma(2.5)))
    # a plane through the camera contains its own viewing rays: depth noise does not leave it
    through = np.c_[rng.uniform(-1, 1, 100), np.zeros(100), rng.uniform(1, 4, 100)]
    assert sensor_rms(through, Plane([0, 1.0, 0], 0.0)) == pytest.approx(0.0, abs=1e-15)
    # simulated: depth noise along the rays gives that spread about a wall seen obliquely
    wall = np.c_[np.full(20000, -1.2), rng.uniform(-1, 1, 20000), rng.uniform(1, 4, 20000)]
    noisy = wall * (1 + rng.normal(size=(20000, 1)) * kinect_sigma(wall[:, 2])[:, None] / wall[:, 2:])
    plane = Plane([1.0, 0, 0], 1.2)
    assert rms_distance(noisy, plane) == pytest.approx(sensor_rms(wall, plane), rel=0.03)
    with pytest.raises(ValueError, match="depths"):
        sensor_rms(-facing, plane)
    with pytest.raises(ValueError, match="plane"):
        sensor_rms(facing, None)


@pytest.mark.parametrize("first", ["helpers.ransac", "helpers.hallway", "helpers.planes"])
def test_the_whole_api_imports_from_helpers_planes_in_any_order(first):
    import subprocess
    import sys

    code = (f"import {first}\nfrom helpers.planes import find_planes, ransac_plane, PlaneResult, hallway_names\n"
            "from helpers.hallway import find_planes as f\nfrom helpers.ransac import ransac_plane as r\n"
            "assert f is find_planes and r is ransac_plane")
    subprocess.run([sys.executable, "-c", code], check=True)
