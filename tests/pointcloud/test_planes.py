"""Tests for helpers.pointcloud.planes: the Plane object, TLS fitting, smoothness, the input checks."""

import numpy as np
import pytest

from _clouds import plane_points, true_plane
from helpers.pointcloud.files import load_truth
from helpers.pointcloud.planes import (Plane, fit_graph_plane, fit_plane, mean_distance, tls_plane,
                                       rms_distance, rotation_between, smoothness)
from rejections import each_rejection, rejects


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
    pl = Plane([0, 0, 1.0], -2.0)  # the plane z = 2, normal toward the camera (-z)
    d = pl.distance(np.array([[0, 0, 0], [1, 2, 2], [5, -3, 3.5]]))
    assert np.allclose(d, [2.0, 0.0, -1.5])


def test_angle_between_planes_closed_form():
    a = Plane([0, 0, 1.0], 1.0)
    for deg in (0.0, 12.5, 45.0, 89.0):
        r = np.radians(deg)
        b = Plane([np.sin(r), 0, np.cos(r)], 3.0)
        assert a.angle_to(b) == pytest.approx(deg, abs=1e-6)
    assert a.angle_to(Plane([0, 0, -1.0], 1.0)) == pytest.approx(0.0)  # orientation does not matter


def test_plane_from_a_simulated_surface():
    truth = load_truth("clear_table")
    s = truth.surfaces[truth.index("table")]
    pl = true_plane(truth, "table")
    assert np.allclose(pl.normal, s.normal) and pl.offset == pytest.approx(s.offset)
    with pytest.raises(ValueError, match="surface"):
        Plane.from_surface(load_truth("cluttered_table").surfaces[1])  # the cat is not planar


def test_repr_is_stable():
    assert repr(Plane([0, 0, 1.0], 1.0)) == "Plane(normal=(0.000000, 0.000000, 1.000000), offset=1.000000)"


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
    _w, v = np.linalg.eigh(np.cov(pts.T))
    assert fit.angle_to(Plane(v[:, 0], -v[:, 0] @ pts.mean(axis=0))) < 1e-8


def test_fit_handles_a_wall_that_z_of_x_y_cannot():
    rng = np.random.default_rng(2)
    wall = plane_points(rng, [1.0, 0.0, 0.0], 1.2, 400, half=2.0, sigma=0.002) + [0, 0, 3.0]  # x = -1.2
    fit = fit_plane(wall)
    assert fit.angle_to(Plane([1.0, 0, 0], 1.2)) < 0.5 and smoothness(wall, fit) < 0.003
    coef, *_ = np.linalg.lstsq(np.c_[wall[:, :2], np.ones(len(wall))], wall[:, 2], rcond=None)
    z_residual = wall[:, 2] - np.c_[wall[:, :2], np.ones(len(wall))] @ coef
    assert np.sqrt(np.mean(z_residual ** 2)) > 0.5  # z = ax + by + c misses the wall by metres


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
    tilted = Plane(fit_plane(pts).normal + [0.02, 0, 0], fit_plane(pts).offset)
    assert smoothness(pts, tilted) > np.sqrt(lam_min)


# ---------------------------------------------------------------- small tools


def test_weighted_tls_plane_is_the_plane_of_repeated_points():
    # the refits' weighted TLS: weights 1/3, 2/3, 1 weigh as points repeated once, twice, three times
    rng = np.random.default_rng(12)
    pts = np.vstack([plane_points(rng, [0.3, -1, 0.2], 1.4, 200, sigma=0.003), rng.uniform(-1, 1, (50, 3))])
    w = rng.integers(1, 4, 250)
    assert tls_plane(pts, w / 3).angle_to(fit_plane(np.repeat(pts, w, axis=0))) < 1e-9


def test_graph_plane_is_the_depth_regression():
    rng = np.random.default_rng(13)
    xy = rng.uniform(-1, 1, (100, 2))
    pts = np.c_[xy, 0.3 * xy[:, 0] - 0.2 * xy[:, 1] + 2.0]  # exactly z = 0.3 x - 0.2 y + 2
    assert fit_graph_plane(pts).angle_to(Plane([0.3, -0.2, -1.0], 2.0)) < 1e-9
    noisy = pts + [0, 0, 1] * rng.normal(0, 0.01, (100, 1))
    pl = fit_graph_plane(noisy)
    z_fit = -(noisy[:, :2] @ pl.normal[:2] + pl.offset) / pl.normal[2]
    coef = np.linalg.solve(np.c_[xy, np.ones(100)].T @ np.c_[xy, np.ones(100)], np.c_[xy, np.ones(100)].T @ noisy[:, 2])
    assert np.allclose(z_fit, np.c_[xy, np.ones(100)] @ coef)  # the normal equations' solution
    with pytest.raises(ValueError, match="collinear"):
        fit_graph_plane(np.outer(np.arange(4.0), [1, 1, 1]))


def test_rotation_between():
    rng = np.random.default_rng(14)
    for _ in range(5):
        a, b = rng.normal(size=3), rng.normal(size=3)
        r = rotation_between(a, b)
        assert np.allclose(r @ r.T, np.eye(3)) and np.linalg.det(r) == pytest.approx(1.0)
        assert np.allclose(r @ (a / np.linalg.norm(a)), b / np.linalg.norm(b))
        axis = np.cross(a, b)
        assert np.allclose(r @ axis, axis)  # the smallest turn is about a x b
    for a in ([1.0, 0, 0], [0, 0, -2.0], [0.3, -0.4, 0.5]):
        r = rotation_between(a, -np.asarray(a))  # opposite directions: a half turn
        assert np.allclose(r @ a, -np.asarray(a)) and np.linalg.det(r) == pytest.approx(1.0)
    assert np.allclose(rotation_between([0, 1.0, 0], [0, 3.0, 0]), np.eye(3))


def test_mean_distance_is_the_mean_absolute_orthogonal_distance():
    plane = Plane([0, 0, 1.0], 2.0)                       # z = -2
    pts = np.array([[0, 0, -1.99], [5, 1, -2.03], [1, -3, -2.0]])
    assert mean_distance(pts, plane) == pytest.approx((0.01 + 0.03 + 0.0) / 3, abs=1e-15)



# ---------------------------------------------------------------- silent wrong answers refused (issue 14)

def test_a_huge_normal_is_scaled_not_overflowed():
    pl = Plane([1e200] * 3, 1.0)  # |n| = sqrt(3e400) overflows a float; the direction is still (1, 1, 1)/sqrt 3
    np.testing.assert_allclose(pl.normal, np.full(3, 1 / np.sqrt(3)), rtol=1e-15)
    assert pl.offset == pytest.approx(1.0 / (np.sqrt(3) * 1e200), rel=1e-15)
    assert Plane([1e-300, 0, 0], 0.0).normal[0] == 1.0


def test_collinear_points_are_refused_weighted_or_not():
    line = np.c_[np.linspace(0, 1, 10), 2 * np.linspace(0, 1, 10), np.ones(10)]
    for fit in (fit_plane, lambda p: tls_plane(p, np.linspace(0.5, 1, 10))):
        with pytest.raises(ValueError, match="collinear"):
            fit(line)


def test_one_far_row_is_named_when_the_points_look_like_a_line():
    # issue 21: with one row at 1e154 the rest shrink to a point beside it; the message names that row
    pts = np.vstack([plane_points(np.random.default_rng(16), [0, 0, 1.0], 2.0, 50), [1e154, 0, 0]])
    with pytest.raises(ValueError, match=r"row 50, \[1e\+154"):
        fit_plane(pts)


REJECTED = {
    "a zero normal": (lambda: Plane([0, 0, 0], 1), ValueError, "normal: must not be the zero vector"),
    "boolean points": (lambda: fit_plane(np.ones((5, 3), dtype=bool)), TypeError, "points: need real numbers"),
}


@each_rejection(REJECTED)
def test_rejects_bad_input(call, error, start):
    rejects(call, error, start)
