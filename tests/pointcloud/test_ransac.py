"""Tests for helpers.pointcloud.ransac: robust single planes and the hallway's planes, against independent truth."""

import math

import numpy as np
import pytest

from _clouds import image_of, plane_points, random_rotation, true_plane
from helpers.pointcloud.planes import Plane, fit_plane, tls_plane
from helpers.pointcloud.surface_noise import noise_threshold
from helpers.pointcloud.ransac import (BATCH, FIRST_BATCH, SCORED, PlaneResult, _hypotheses, local_optimisation,
                                       ransac_plane, required_iterations)
from helpers.pointcloud.files import DATA_DIR, load_points
from helpers.pointcloud.scenes import simulate
from rejections import each_rejection, rejects


# ---------------------------------------------------------------- required_iterations

def test_required_iterations_closed_form():
    assert required_iterations(0.5, 0.99) == pytest.approx(math.log(0.01) / math.log(1 - 0.125))
    assert required_iterations(0.25, 0.999) == pytest.approx(math.log(0.001) / math.log(1 - 0.25 ** 3))
    assert required_iterations(1.0) == 1.0 and math.isinf(required_iterations(0.0))
    assert required_iterations(0.5, 0.99, sample_size=2) == pytest.approx(math.log(0.01) / math.log(0.75))


# ---------------------------------------------------------------- ransac_plane

def outlier_scene(rng, outlier_fraction, n=2000):
    truth = Plane([0.1, -0.9, -0.35], 1.6)
    n_out = round(outlier_fraction * n)
    inliers = plane_points(rng, truth.normal, truth.offset, n - n_out, sigma=0.003)
    outliers = rng.uniform(-1, 1, (n_out, 3)) * 1.0 + inliers.mean(axis=0)
    pts = np.vstack([inliers, outliers])
    return pts, np.arange(n) < n - n_out, truth


@pytest.mark.parametrize("fraction", [0.0, 0.3, 0.6])
def test_ransac_recovers_the_plane_with_up_to_60_percent_outliers(fraction):
    rng = np.random.default_rng(11)
    pts, on_plane, truth = outlier_scene(rng, fraction)
    result = ransac_plane(pts, 0.01, seed=3)
    assert result.plane.angle_to(truth) < 0.5
    assert abs(result.plane.offset - truth.offset) < 0.005
    assert np.mean(result.inliers[on_plane]) > 0.99  # 3.3 sigma band: practically all plane points
    band = np.abs(truth.distance(pts)) <= 0.01  # outliers inside the band are inliers by definition
    assert np.mean(band[result.inliers]) > 0.99


def test_ransac_result_counts_its_inliers():
    rng = np.random.default_rng(2)
    pts, _, _truth = outlier_scene(rng, 0.2)
    result = ransac_plane(pts, 0.01)
    plane, mask = result.plane, result.inliers
    assert isinstance(result, PlaneResult)
    assert mask.dtype == bool and mask.shape == (len(pts),) and result.count == int(mask.sum())
    # the inliers are the points within the threshold of the plane, and the plane is (up to the last
    # reselection) the TLS plane of its inliers: the local optimisation ends on a refit
    assert np.array_equal(mask, np.abs(plane.distance(pts)) <= 0.01)
    _w, v = np.linalg.eigh(np.cov(pts[mask].T))
    assert plane.angle_to(Plane(v[:, 0], -v[:, 0] @ pts[mask].mean(axis=0))) < 0.01


def test_ransac_is_deterministic_per_seed():
    rng = np.random.default_rng(5)
    pts, _, _ = outlier_scene(rng, 0.5)
    a, b = ransac_plane(pts, 0.01, seed=7), ransac_plane(pts, 0.01, seed=7)
    assert np.array_equal(a.plane.normal, b.plane.normal) and a.plane.offset == b.plane.offset
    assert np.array_equal(a.inliers, b.inliers) and a.iterations == b.iterations


def test_ransac_iteration_count_follows_the_formula():
    rng = np.random.default_rng(6)
    exact = plane_points(rng, [0, 0, 1.0], 2.0, 3000)
    assert ransac_plane(exact, 0.01).iterations == FIRST_BATCH  # w = 1: the first batch suffices
    pts, _, _ = outlier_scene(rng, 0.75, n=4000)  # w = 0.25: about 438 samples for p = 0.999
    result = ransac_plane(pts, 0.01, probability=0.999)
    needed = required_iterations(result.count / len(pts), 0.999)  # w: the best inlier ratio found
    assert needed <= result.iterations < needed + BATCH and 0.25 <= result.count / len(pts) < 0.26
    with pytest.warns(RuntimeWarning, match="max_iterations = 50"):
        assert ransac_plane(pts, 0.01, max_iterations=50).iterations == 50


def test_a_search_stopped_by_max_iterations_says_so_and_records_the_bound():
    # issue 21: 1 % plane points among uniform outliers; the cap stops the search long before the bound
    rng = np.random.default_rng(21)
    pts = np.vstack([plane_points(rng, [0, 0, 1.0], 2.0, 200, half=0.5), rng.uniform(-3, 3, (19_800, 3))])
    with pytest.warns(RuntimeWarning, match=r"the bound asks for [\d,]+ at the best plane's inlier ratio"):
        result = ransac_plane(pts, 0.003, max_iterations=300)
    assert result.iterations == 300 and result.capped
    assert result.required == pytest.approx(required_iterations(result.count / len(pts)), rel=1e-12)
    assert not ransac_plane(plane_points(rng, [0, 0, 1.0], 2.0, 500), 0.01).capped  # w = 1: 16 samples do


def test_thresholds_too_far_apart_for_the_refit_weights_are_refused():
    # issue 21: "Eigenvalues did not converge" for thresholds 1e-300 and 0.003 (the weights underflow)
    pts = plane_points(np.random.default_rng(22), [0, 0, 1.0], 2.0, 1000)
    with pytest.raises(ValueError, match=r"threshold: need distances at most 1e\+100 times apart.*index 0"):
        ransac_plane(pts, np.r_[1e-300, np.full(999, 0.003)])


def test_ransac_is_equivariant_under_rotation_and_translation():
    rng = np.random.default_rng(8)
    pts, _, truth = outlier_scene(rng, 0.4)
    base = ransac_plane(pts, 0.01)
    for _ in range(3):
        rot, shift = random_rotation(rng), rng.uniform(-3, 3, 3)
        moved = ransac_plane(pts @ rot.T + shift, 0.01)
        expected = image_of(base.plane, rot, shift)
        assert moved.plane.angle_to(expected) < 0.05 and abs(moved.plane.offset - expected.offset) < 0.001
        assert moved.plane.angle_to(image_of(truth, rot, shift)) < 0.5


def test_ransac_picks_the_larger_of_two_planes_of_nearly_equal_size():
    # a floor of 1100 points and a wall of 1000 meeting it: on a 1024-point subset their counts differ by
    # sampling noise, so the winner must be decided on all points, after polishing both
    rng = np.random.default_rng(14)
    floor, wall = Plane([0, -1.0, 0], 1.0), Plane([0, 0, -1.0], 2.5)
    pts = np.vstack([plane_points(rng, floor.normal, floor.offset, 1100, sigma=0.003),
                     plane_points(rng, wall.normal, wall.offset, 1000, sigma=0.003)])
    for seed in range(6):
        result = ransac_plane(pts, 0.01, seed=seed)
        assert result.plane.angle_to(floor) < 0.5 and result.count >= 1090, seed


def test_hypotheses_are_the_planes_through_their_three_points():
    rng = np.random.default_rng(15)
    q = rng.normal(size=(3, 40))
    q[:, 5] = q[:, 4]  # a coincident pair ...
    q[:, 8] = 2 * q[:, 6] - q[:, 7]  # ... and a collinear triple: both degenerate
    samples = np.array([[0, 4, 6, 9], [1, 5, 7, 10], [2, 11, 8, 12]])
    hyp = _hypotheses(q, samples.T)
    assert hyp.shape == (2, 4)  # the degenerate samples are left out
    for h, (a, b, c) in zip(hyp, samples[:, [0, 3]].T):
        normal = np.cross(q[:, b] - q[:, a], q[:, c] - q[:, a])
        assert abs(np.linalg.norm(h[:3]) - 1) < 1e-12 and abs(h[:3] @ normal - np.linalg.norm(normal)) < 1e-12
        assert np.allclose(h[:3] @ q[:, [a, b, c]] + h[3], 0, atol=1e-12)
    # the boundary: an angle at a of 2e-6 rad is kept, one of 0.5e-6 rad is degenerate
    corner = np.array([[0.0, 1.0, 1.0, 0.0, 1.0, 1.0], [0.0, 0.0, 2e-6, 0.0, 0.0, 0.5e-6], [0.0] * 6])
    assert len(_hypotheses(corner, np.array([[0, 1, 2]]))) == 1
    assert len(_hypotheses(corner, np.array([[3, 4, 5]]))) == 0


def test_ransac_accepts_per_point_thresholds():
    rng = np.random.default_rng(9)
    pts, on_plane, truth = outlier_scene(rng, 0.3)
    result = ransac_plane(pts, np.full(len(pts), 0.01))
    assert result.plane.angle_to(truth) < 0.5 and np.mean(result.inliers[on_plane]) > 0.99


def test_ransac_ends_on_a_weighted_tls_refit_and_a_reselection():
    """The result's inliers are exactly the points within the threshold of its plane, and that plane is the
    TLS plane of nearly those inliers (the set before the last reselection, which won no points, or the
    refit before one that would have lost points), weighted by 1 / t^2."""
    rng = np.random.default_rng(10)
    pts, _, _ = outlier_scene(rng, 0.4)
    t = rng.uniform(0.005, 0.02, len(pts))  # per-point thresholds: the local optimisation weighs by 1 / t^2
    result = ransac_plane(pts, t)
    assert np.array_equal(result.inliers, np.abs(result.plane.distance(pts)) <= t)
    weights = (t.min() / t[result.inliers]) ** 2
    assert tls_plane(pts[result.inliers], weights).angle_to(result.plane) < 0.1
    single = ransac_plane(pts, 0.01)  # one threshold: the plain TLS plane of (nearly) its inliers
    assert fit_plane(pts[single.inliers]).angle_to(single.plane) < 0.01


# ---------------------------------------------------------------- against the simulator's ground truth

def test_tables_against_simulator_truth():
    """The plain fit is tilted by the cat; RANSAC with a 2-sigma band is not, whatever the seed.  (A 3-sigma
    depth band is 5 to 8 standard deviations along this table's normal: planes leaning about 1 degree onto
    the cat's feet keep every table point and gain some of the cat's, so the consensus maximum leans; see
    notebook 04, part (c).)"""
    clear, cat = simulate("clear_table"), simulate("cluttered_table")
    plane = true_plane(clear.truth, "table")
    fit = fit_plane(clear.points)
    assert fit.angle_to(plane) < 1 and abs(fit.offset - plane.offset) < 0.01
    on_table = cat.truth.labels == cat.truth.index("table")
    assert fit_plane(cat.points).angle_to(plane) > 1  # the plain fit is tilted by the cat ...
    for seed in range(10):  # ... RANSAC is not
        robust = ransac_plane(cat.points, noise_threshold(cat.points, k=2.0), seed=seed)
        assert robust.plane.angle_to(true_plane(cat.truth, "table")) < 0.05  # leaning runs at 3 sigma: from 0.2 deg
        assert abs(robust.plane.offset - true_plane(cat.truth, "table").offset) < 0.003
        assert np.mean(robust.inliers[on_table]) > 0.97 and np.mean(on_table[robust.inliers]) > 0.97


# ---------------------------------------------------------------- the local optimisation's building blocks



def test_ransac_works_at_any_scale_of_the_thresholds():
    rng = np.random.default_rng(26)
    pts, _on_plane, _truth = outlier_scene(rng, 0.3)
    t = rng.uniform(0.005, 0.02, len(pts))
    base = ransac_plane(pts, t)
    for scale in (1e-25, 1e25):  # the same scene in other units: the weights 1 / t^2 must not overflow
        scaled = ransac_plane(pts * scale, t * scale)
        assert np.array_equal(scaled.inliers, base.inliers) and scaled.plane.angle_to(base.plane) < 1e-9


def test_ransac_on_three_points_is_the_plane_through_them():
    pts = np.array([[0.0, 0.0, 2.0], [1.0, 0.0, 2.0], [0.0, 1.0, 2.5]])
    result = ransac_plane(pts, 0.001)
    assert result.count == 3 and np.allclose(result.plane.distance(pts), 0, atol=1e-12)
    # one sample of three (drawn with replacement) repeats a point 7 times in 9: then no hypothesis at all
    outcomes = []
    for seed in range(20):
        try:
            outcomes.append(ransac_plane(pts, 0.001, seed=seed, max_iterations=1).count)
        except ValueError as err:
            assert "all 1 samples drawn were degenerate" in str(err) and "max_iterations" in str(err)
            outcomes.append(0)
    assert set(outcomes) == {0, 3}


def test_ransac_far_from_the_origin():
    # nothing is centred on a common origin and every refit is centred on its own inliers: a kilometre away
    # it works as well as at the origin
    rng = np.random.default_rng(23)
    pts, on_plane, _truth = outlier_scene(rng, 0.4)
    shift = np.array([1000.0, -2000.0, 500.0])
    base, moved = ransac_plane(pts, 0.01), ransac_plane(pts + shift, 0.01)
    expected = image_of(base.plane, np.eye(3), shift)
    assert moved.plane.angle_to(expected) < 1e-6 and abs(moved.plane.offset - expected.offset) < 1e-6
    assert np.mean(moved.inliers[on_plane]) > 0.99


def test_local_optimisation_improves_a_rough_plane():
    rng = np.random.default_rng(12)
    pts, on_plane, truth = outlier_scene(rng, 0.3)
    start = Plane(truth.normal + [0.01, 0.0, 0.0], truth.offset + 0.003)  # near the truth, misses some points
    before = np.count_nonzero(np.abs(start.distance(pts)) <= 0.01)
    result = local_optimisation(pts, 0.01, start)
    assert result.count > before and result.iterations == 0
    assert result.plane.angle_to(truth) < start.angle_to(truth) and np.mean(result.inliers[on_plane]) > 0.99
    # it ends on a refit: the TLS plane of the inliers of the plane before it
    assert np.array_equal(result.inliers, np.abs(result.plane.distance(pts)) <= 0.01)





# ---------------------------------------------------------------- glitch rows (issue 12)

@pytest.mark.parametrize("far", [1e11, 1e20, 1e200])
@pytest.mark.parametrize("row", [0, 1000, -1])
def test_a_glitch_row_far_away_changes_nothing(far, row):
    """The bundled table scan plus one point ``far`` metres away (a sensor glitch): the same inliers as without
    it (up to 0.1 %), whatever the row, and the same plane up to where the local optimisation ends, which
    depends on the samples drawn (one more point: other samples).  Clean runs with seeds 0-19 end up to
    0.005 degrees and 0.11 mm apart, about 1 % of the threshold: the bound is 2 %.  The glitch itself is an
    outlier.  Before, one glitch at 1e11 m left 214 inliers of 3,523, and at 1e20 m none."""
    points = load_points(DATA_DIR / "clear_table.txt")
    clean = ransac_plane(points, 0.01)
    glitch = np.insert(points, row if row >= 0 else len(points), [far, -far, far], axis=0)
    at = row if row >= 0 else len(points)
    result = ransac_plane(glitch, 0.01)
    assert not result.inliers[at]
    assert np.count_nonzero(np.delete(result.inliers, at) != clean.inliers) <= 0.001 * clean.count
    assert result.plane.angle_to(clean.plane) < 0.01 and abs(result.plane.offset - clean.plane.offset) < 2e-4


@pytest.mark.parametrize("far", [1e11, 1e20, 1e200])
@pytest.mark.parametrize("row", [0, 400, -1])
def test_a_glitch_row_among_the_scored_points_is_an_outlier(far, row):
    """Every 4th point of the table scan (898, so that all of them, the glitch too, are the points the
    hypotheses are scored on) plus one far-off point: the glitch is an outlier and the plane loses none of
    the table's consensus (at least as many of the 898 points within the threshold as without the glitch,
    up to 0.1 %) and stays the table's (within 0.5 degrees).  On so few points the consensus is flat enough
    that the runs may end on different planes holding as many points, so the plane is not compared closer."""
    points = load_points(DATA_DIR / "clear_table.txt")[::4]
    assert len(points) + 1 <= SCORED
    clean = ransac_plane(points, 0.01)
    at = row if row >= 0 else len(points)
    result = ransac_plane(np.insert(points, at, [far, -far, far], axis=0), 0.01)
    assert not result.inliers[at]
    assert np.count_nonzero(np.delete(result.inliers, at)) >= clean.count - 0.001 * clean.count
    assert result.plane.angle_to(clean.plane) < 0.5


def test_a_0d_array_threshold_is_the_number():
    points = plane_points(np.random.default_rng(0), [0, 0, 1.0], 2.0, 50)
    a, b = ransac_plane(points, np.array(0.01)), ransac_plane(points, 0.01)
    assert np.array_equal(a.inliers, b.inliers) and np.array_equal(a.plane.normal, b.plane.normal)
    assert a.plane.offset == b.plane.offset


POINTS = plane_points(np.random.default_rng(0), [0, 0, 1.0], 2.0, 50)
LINE = np.c_[np.arange(9.0), 2 * np.arange(9.0), np.ones(9)]
REJECTED = {
    "thresholds not one per point": (lambda: ransac_plane(POINTS, np.full(3, 0.01)), ValueError,
                                     "threshold: need 50 distances (m), one per point, got 3"),
    "a zero threshold": (lambda: ransac_plane(POINTS, np.r_[np.full(49, 0.01), 0.0]), ValueError,
                         "threshold: need positive numbers, got 0.0 at index 49"),
    "collinear points": (lambda: ransac_plane(LINE, 0.01), ValueError, "points: the points do not determine a plane"),
}


@each_rejection(REJECTED)
def test_rejects_bad_input(call, error, start):
    rejects(call, error, start)
