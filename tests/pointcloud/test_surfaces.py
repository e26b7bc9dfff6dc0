"""Tests for helpers.pointcloud.surfaces: obstacles, roughness and the verdict against the simulator's ground
truth (labels per point, the true planes and roughness of every surface), footprints against closed forms,
the verdict rule on made-up reports, and sequential RANSAC's stopping rule."""

import numpy as np
import pytest

from helpers.pointcloud import (DATA_DIR, Plane, PlaneResult, Roughness, find_planes, hallway_names, load_points,
                                load_truth, noise_threshold, simulate)
from helpers.pointcloud.surfaces import (REACH, SurfaceReport, footprint, occupied_share, sequential_ransac,
                                         standing, survey, verdict)

#: One worker runs this module, so that the bundled hallway's fixtures below are computed once, not once per worker.
pytestmark = pytest.mark.xdist_group("test_surfaces.py")

FOUR = ("floor", "ceiling", "left wall", "right wall")
OPENINGS = ("door", "door recess")  # seen through an opening in the left wall


def hallway(points):
    found = find_planes(points, 4, threshold=noise_threshold(points, k=2.0), seed=0)
    return found, hallway_names(found, points=points)


@pytest.fixture(scope="module")
def bundled():
    points = load_points(DATA_DIR / "cluttered_hallway.txt")
    truth = load_truth(DATA_DIR / "cluttered_hallway.truth.json")
    found, names = hallway(points)
    return points, truth, found, names, survey(points, found, names)


def true_obstacles(points, truth, name):
    """From the ground truth alone: the points labelled clutter (none of the four surfaces, not the door or
    its recess) within REACH of the true plane of surface ``name`` on the camera's side (the true normals point
    toward the camera, which stands inside the hallway), behind none of the four true planes, with their feet
    in the footprint of the points labelled ``name``; and that footprint."""
    labels = np.array([s.name for s in truth.surfaces], dtype=object)[truth.labels]
    planes = {nm: Plane.from_surface(truth.surface(nm)) for nm in FOUR}
    u = np.array([planes[nm].distance(points) for nm in FOUR])
    area = footprint(points[truth.mask(name)], planes[name])
    d = planes[name].distance(points)
    mask = ~np.isin(labels, FOUR + OPENINGS) & (d > 0) & (d <= REACH) & np.all(u >= 0, axis=0) & area.contains(points)
    return mask, area


@pytest.fixture(scope="module")
def truth_obstacles(bundled):
    """:func:`true_obstacles` of each of the four surfaces of the bundled hallway: {name: (mask, area)}."""
    points, truth, *_ = bundled
    return {name: true_obstacles(points, truth, name) for name in FOUR}


def test_obstacle_counts_match_the_truth_labelled_clutter_within_reach(bundled, truth_obstacles):
    *_, reports = bundled
    for report in reports:
        mask, _ = truth_obstacles[report.name]
        assert abs(report.obstacles.sum() - mask.sum()) <= 0.1 * mask.sum(), (report.name, report.obstacles.sum(),
                                                                                mask.sum())
    assert sum(mask.sum() for mask, _ in truth_obstacles.values()) > 500  # not vacuous


def test_the_door_and_its_recess_stand_on_no_surface(bundled):
    points, truth, found, _names, reports = bundled
    opening = truth.mask("door") | truth.mask("door recess")
    within = np.abs([r.plane.distance(points) for r in found]).min(axis=0) <= REACH
    assert np.count_nonzero(opening & within) > 50  # the recess is within reach of the ceiling and the left wall
    for report in reports:
        assert not np.any(report.obstacles & opening), report.name


def test_occupied_shares_match_the_truth(bundled, truth_obstacles):
    points, *_, reports = bundled
    for report in reports:
        mask, area = truth_obstacles[report.name]
        assert report.area == pytest.approx(area.area, rel=0.1), report.name
        assert report.occupied == pytest.approx(occupied_share(points, mask, area), rel=0.2, abs=0.002), report.name


def test_roughness_is_the_surfaces_own(bundled):
    _points, truth, _found, names, reports = bundled
    rough = {r.name: r.roughness.rms for r in reports}
    assert max(rough, key=rough.get) == "left wall"
    assert rough["left wall"] == pytest.approx(truth.surface("left wall").roughness, rel=0.3)
    assert all(rough[nm] <= 0.003 for nm in ("floor", "ceiling", "right wall")), rough
    # the plain quadrature sqrt(RMS^2 - sensor^2) is pulled up by clutter in the floor's band: not the surface
    floor = reports[names.index("floor")]
    assert floor.plain > 3 * truth.surface("floor").roughness > floor.roughness.rms
    assert all(r.rms == pytest.approx(r.eigen, rel=1e-9) for r in reports)  # the solutions' two measures agree


def test_the_verdict_is_the_same_for_five_seeds_of_the_simulator(bundled):
    *_, reports = bundled
    expected = verdict(reports).safest
    assert expected is not None
    for seed in range(1, 6):
        points = simulate("cluttered_hallway", seed=seed).points
        found, names = hallway(points)
        assert verdict(survey(points, found, names)).safest == expected, seed


def test_footprint_of_a_square_and_its_cells():
    rng = np.random.default_rng(1)
    square = np.c_[rng.uniform(-0.5, 0.5, (4000, 2)), np.full(4000, 2.0)]  # the plane z = 2, 1 m x 1 m
    area = footprint(square, Plane([0, 0, 1.0], -2.0), cell=0.05)
    assert area.area == pytest.approx(1.0, rel=0.05)
    assert area.contains([[0.0, 0.0, 2.3], [0.0, 0.0, 1.0]]).all()  # the foot, not the height, decides
    assert not area.contains([[0.7, 0.0, 2.0]]).any()
    corner = np.c_[rng.uniform(-0.5, 0.0, (500, 2)), np.full(500, 1.9)]  # feet on a quarter of the square
    assert occupied_share(corner, np.ones(500, bool), area) == pytest.approx(0.25, abs=0.03)


def test_a_box_on_a_floor_stands_on_it_even_inside_the_floors_band():
    rng = np.random.default_rng(2)
    floor = np.c_[rng.uniform(-1, 1, 3000), np.full(3000, 1.0), rng.uniform(2, 4, 3000)]  # y = 1 (y down)
    side = np.c_[rng.uniform(-0.3, 0.3, 400), rng.uniform(0.5, 1.0, 400), np.full(400, 3.0)]  # a box's side
    pts = np.vstack([floor, side])
    plane = Plane([0, -1.0, 0], 1.0)
    band = np.abs(plane.distance(pts)) <= 0.03
    up = standing(pts, [plane])
    assert up[:3000].mean() < 0.01 and up[3000:][band[3000:]].mean() > 0.3  # the edge itself is mixed
    result = PlaneResult(plane, band, 0)
    on_floor = survey(pts, [result], ["floor"], reach=0.2)[0].obstacles
    expected = np.r_[np.zeros(3000, bool), 1.0 - pts[3000:, 1] <= 0.2]
    assert not np.any(on_floor & ~expected)
    assert expected.sum() - on_floor.sum() < 0.7 * np.count_nonzero(expected & band)  # without standing: all


def report(name, rough, area, occupied):
    return SurfaceReport(name, 100, 0.01, 0.01, Roughness(rough, 0.001, 0.005, 100), np.zeros(1, bool), area,
                         occupied)


def test_the_verdict_rule_in_every_case():
    smooth, rough = 0.001, 0.010
    # roughness matters even for the surface with most free area
    v = verdict([report("floor", rough, 10.0, 0.0), report("ceiling", smooth, 5.0, 0.5)])
    assert v.safest == "ceiling"
    assert dict(v.reasons)["floor"].startswith("too rough") and "most obstacle-free" in dict(v.reasons)["ceiling"]
    # among smooth surfaces, the most free area wins
    assert verdict([report("floor", smooth, 10.0, 0.5), report("ceiling", smooth, 6.0, 0.0)]).safest == "ceiling"
    # no surface is fit, or none has free area: none is safe, and each says why
    for reports in ([report("floor", rough, 10.0, 0.0)], [report("floor", smooth, 10.0, 1.0)]):
        v = verdict(reports)
        assert v.safest is None and "safest: none" in str(v) and "floor" in dict(v.reasons)


def test_a_surface_the_scan_cannot_vouch_for_is_not_fit_for_suction():
    """0 mm beyond the sensor on a far wall (its sensor share above its RMS) means the scan cannot tell, not that
    the wall is perfectly smooth: with a resolution over the limit it is no candidate, even with the most free area
    (it was chosen: its 0 mm passed the limit); a roughness and resolution well under the limit pass, and a
    roughness just over the limit is "too rough" only when two standard errors below it are over it too."""
    far = SurfaceReport("right wall", 100, 0.013, 0.013, Roughness(0.0, 0.006, 0.014, 100), np.zeros(1, bool),
                        10.0, 0.0)
    floor = SurfaceReport("floor", 100, 0.008, 0.008, Roughness(0.002, 0.001, 0.006, 100), np.zeros(1, bool),
                          8.0, 0.05)
    v = verdict([far, floor])
    assert v.safest == "floor"
    assert dict(v.reasons)["right wall"].startswith("cannot tell: this scan resolves only 6.0 mm there")
    assert "(2.0 mm beyond the sensor, up to 2.2 mm not ruled out)" in dict(v.reasons)["floor"]
    v = verdict([far, floor], max_roughness=0.0019)  # the floor's 2 mm could be 2.2, or 1.7: the scan cannot tell
    assert v.safest is None and dict(v.reasons)["floor"].startswith("cannot tell")
    assert dict(verdict([floor], max_roughness=0.0015).reasons)["floor"].startswith("too rough")  # over 1.7 mm


def test_sequential_ransac_stops_at_a_quarter_of_the_points():
    rng = np.random.default_rng(3)
    tube = []
    for axis, value in ((1, 1.0), (1, -1.0), (0, -1.0), (0, 1.0)):  # a square tube seen from inside
        p = np.empty((1500, 3))
        p[:, axis], p[:, 1 - axis], p[:, 2] = value, rng.uniform(-1, 1, 1500), rng.uniform(2, 5, 1500)
        tube.append(p + rng.normal(0, 0.002, (1500, 3)))
    pts = np.vstack(tube)
    found = sequential_ransac(pts, 0.01, 4, seed=0)
    assert sorted(r.count >= 0.8 * len(pts) / 4 for r in found) == [True] * 4
    assert not np.any(np.sum([r.inliers for r in found], axis=0) > 1)  # each point in at most one plane
    # a plane far smaller than a quarter of the points cannot meet the rule: the round tries `tries` times
    small = sequential_ransac(np.vstack([tube[0], tube[1][:100]]), 0.01, 2, seed=0, tries=3)
    assert small[1].count < 0.4 * 1600 and small[1].iterations > small[0].iterations


def test_names_and_thresholds_must_match_the_points_and_planes():
    """A short list of names silently dropped surfaces from the survey (zip); a threshold of the wrong length
    gave numpy's broadcasting error."""
    rng = np.random.default_rng(1)
    pts = np.c_[rng.uniform(-1, 1, (400, 2)), 2.0 + 0.001 * rng.normal(size=400)]
    result = PlaneResult(Plane([0, 0, 1.0], -2.0), np.ones(400, bool), 0)
    with pytest.raises(ValueError, match="^names: need 2 names, one per result, got 1"):
        survey(pts, [result, result], ["floor"])
    with pytest.raises(ValueError, match="^threshold"):
        sequential_ransac(pts, np.full(399, 0.01), 1)
