"""Tests for helpers.pointcloud.hallway: the planes of a hallway, against synthetic and simulated ground truth."""

import tracemalloc

import numpy as np
import pytest

from _clouds import image_of, random_rotation, true_plane
from helpers.pointcloud import hallway as hallway_module
from helpers.pointcloud.camera import Camera, Rectangle, Sensor, rotation
from helpers.pointcloud.hallway import HALLWAY_SIGMAS, candidate_planes, chosen_planes, find_planes, hallway_names
from helpers.pointcloud.planes import Plane
from helpers.pointcloud.scenes import Part, Scene, simulate
from helpers.pointcloud.surface_noise import kinect_sigma, noise_threshold
from rejections import each_rejection, rejects


def rect(rng, n, centre, u, v):
    s = rng.uniform(-1, 1, (n, 2))
    return np.asarray(centre, float) + s[:, :1] * np.asarray(u, float) + s[:, 1:] * np.asarray(v, float)


def hallway(rng, clutter=True):
    """A synthetic hallway with known planes: floor y = 1.2, ceiling y = -1.3, walls x = -1, x = 1.1,
    noise along the viewing rays from the Kinect model.  Returns (points, labels, true planes)."""
    parts = [rect(rng, 3000, [0, 1.2, 3.5], [1.0, 0, 0], [0, 0, 3]),  # floor
             rect(rng, 3000, [0, -1.3, 3.5], [1.0, 0, 0], [0, 0, 3]),  # ceiling
             rect(rng, 1200, [-1, 0, 3.5], [0, 1.2, 0], [0, 0, 3]),  # left wall
             rect(rng, 1000, [1.1, 0, 3.5], [0, 1.2, 0], [0, 0, 3])]  # right wall
    if clutter:  # a box against the right wall (face parallel to it, larger than the wall), a box top
        parts += [rect(rng, 1500, [0.6, 0.3, 2.5], [0, 0.9, 0], [0, 0, 1.0]),
                  rect(rng, 300, [0.85, 0.3, 1.5], [0.25, 0, 0], [0, 0.9, 0]),
                  rect(rng, 400, [-0.6, 0.7, 4.0], [0.4, 0, 0], [0, 0, 0.5])]
    pts = np.vstack(parts)
    labels = np.repeat(np.arange(len(parts)), [len(x) for x in parts])
    rays = pts / np.linalg.norm(pts, axis=1, keepdims=True)
    pts = pts + rng.normal(size=(len(pts), 1)) * kinect_sigma(pts[:, 2])[:, None] * rays
    truth = {"floor": Plane([0, -1.0, 0], 1.2), "ceiling": Plane([0, 1.0, 0], 1.3),
             "left wall": Plane([1.0, 0, 0], 1.0), "right wall": Plane([-1.0, 0, 0], 1.1)}
    return pts, labels, truth


# ---------------------------------------------------------------- find_planes

def check_hallway(results, pts, labels, truth, *, recall=0.97, precision=0.97):
    """Names, planes and masks against the truth; ``precision`` allows for points near where a surface
    meets another (within the band of both), which go to the nearer plane."""
    names = hallway_names([r.plane for r in results])
    assert sorted(names) == sorted(truth)
    for name, r in zip(names, results):
        assert r.plane.angle_to(truth[name]) < 1.0, name
        assert abs(r.plane.offset - truth[name].offset) < 0.01, name
        k = list(truth).index(name)
        assert np.mean(r.inliers[labels == k]) >= recall, name
        assert np.mean(labels[r.inliers] == k) >= precision, name
    assert np.sum([r.inliers for r in results], axis=0).max() <= 1  # masks do not overlap


def test_find_planes_clean_synthetic_hallway():
    pts, labels, truth = hallway(np.random.default_rng(1), clutter=False)
    results = find_planes(pts, 4)
    check_hallway(results, pts, labels, truth)
    assert [r.count for r in results] == sorted((r.count for r in results), reverse=True)


def test_find_planes_prefers_the_hallway_over_larger_clutter():
    pts, labels, truth = hallway(np.random.default_rng(2))
    assert np.sum(labels == 4) > np.sum(labels == 3)  # the box face is a larger patch than the right wall
    check_hallway(find_planes(pts, 4), pts, labels, truth, precision=0.93)


def test_find_planes_is_equivariant_and_deterministic():
    rng = np.random.default_rng(3)
    pts, labels, truth = hallway(rng)
    a, b = find_planes(pts, 4, threshold=0.03, seed=4), find_planes(pts, 4, threshold=0.03, seed=4)
    assert all(np.array_equal(x.inliers, y.inliers) and x.plane.offset == y.plane.offset for x, y in zip(a, b))
    rot, shift = random_rotation(rng), rng.uniform(-2, 2, 3)
    moved = find_planes(pts @ rot.T + shift, 4, threshold=0.03, seed=4)
    for r in moved:  # each found plane is the image of a true plane, and its points are that surface's
        name = min(truth, key=lambda nm: r.plane.angle_to(image_of(truth[nm], rot, shift))
                   + abs(r.plane.offset - image_of(truth[nm], rot, shift).offset))
        image = image_of(truth[name], rot, shift)
        assert r.plane.angle_to(image) < 1.0 and abs(r.plane.offset - image.offset) < 0.01
        assert np.mean(labels[r.inliers] == list(truth).index(name)) > 0.93


def test_find_planes_on_a_moved_simulated_scan():
    """The real data path: per-point thresholds from the noise model in the camera frame, then any rigid
    motion gives the moved planes and the same masks; the default threshold refuses points behind the camera."""
    scan = simulate("cluttered_hallway")
    t = noise_threshold(scan.points, k=HALLWAY_SIGMAS)
    here = find_planes(scan.points, 4)
    rng = np.random.default_rng(5)
    for _ in range(2):
        rot, shift = random_rotation(rng), rng.uniform(-3, 3, 3)
        moved = find_planes(scan.points @ rot.T + shift, 4, threshold=t)
        for a, b in zip(here, moved):
            image = image_of(a.plane, rot, shift)
            assert b.plane.angle_to(image) < 0.05 and abs(b.plane.offset - image.offset) < 0.002
            assert np.mean(a.inliers == b.inliers) > 0.99
    behind = scan.points @ np.diag([1.0, 1.0, -1.0])  # turned to face away: depths z < 0
    with pytest.raises(ValueError, match="points"):
        find_planes(behind, 4)


def test_hallway_names():
    planes = [Plane([0, -1.0, 0], 1), Plane([0, 1.0, 0], 1), Plane([1.0, 0, 0], 1), Plane([-1.0, 0, 0], 1),
              Plane([0, 0, -1.0], 5)]
    assert hallway_names(planes) == ["floor", "ceiling", "left wall", "right wall", "far wall"]


@pytest.mark.parametrize("scene, recall, precision", [("clean_hallway", 0.97, 0.97), ("cluttered_hallway", 0.95, 0.85)])
def test_hallways_against_simulator_truth(scene, recall, precision):
    """Angles within a degree; the fitted plane within a centimetre of the true one where the surface's
    points are (the offset itself is an extrapolation to the camera: a wall seen only 4-5 m away has its
    offset off by a few cm for a tenth of a degree); labels recovered."""
    scan = simulate(scene)
    results = find_planes(scan.points, 4)
    names = hallway_names([r.plane for r in results])
    assert sorted(names) == ["ceiling", "floor", "left wall", "right wall"]
    for name, r in zip(names, results):
        plane, mine = true_plane(scan.truth, name), scan.truth.labels == scan.truth.index(name)
        assert r.plane.angle_to(plane) < 1.0, name
        on_surface = scan.points[mine] - np.outer(plane.distance(scan.points[mine]), plane.normal)
        assert np.abs(r.plane.distance(on_surface.mean(axis=0))) < 0.01, name
        if scene == "clean_hallway":
            assert abs(r.plane.offset - plane.offset) < 0.01, name
        assert np.mean(r.inliers[mine]) >= recall, name
        assert np.mean(mine[r.inliers]) >= precision, name


# ---------------------------------------------------------------- names by position, on simulated hallways

def tube_scan(camera, tilt=np.eye(3), seed=0):
    """A square tube 2 m across (floor y = 1, ceiling y = -1, walls x = -1 and x = +1 in the tube's own frame,
    y down), 2.6 to 5.4 m along z, turned by ``tilt`` in the world, sampled uniformly by area (as the
    course's clean hallway) and seen by ``camera``.  Returns the scan and the tube's up and right in the
    camera frame."""
    h = 1.0  # half the width; the centre 4.0 m and half-length 1.4 m put the tube 2.6 to 5.4 m along z
    sides = {"floor": ([0, h, 4.0], [h, 0, 0], [0, 0, 1.4]), "ceiling": ([0, -h, 4.0], [h, 0, 0], [0, 0, 1.4]),
             "left wall": ([-h, 0, 4.0], [0, h, 0], [0, 0, 1.4]), "right wall": ([h, 0, 4.0], [0, h, 0], [0, 0, 1.4])}
    parts = tuple(Part(Rectangle(tilt @ np.array(c), tilt @ np.array(u, float), tilt @ np.array(v, float)), name)
                  for name, (c, u, v) in sides.items())
    scan = simulate(Scene("tube", parts, camera, Sensor(), density=740.0), seed=seed)
    to_camera = camera.rotation.T
    return scan, to_camera @ tilt @ [0, -1.0, 0], to_camera @ tilt @ [1.0, 0, 0]


def named_right(results, names, truth):
    """Each result's name is that of the true surface most of its points were measured on."""
    for r, name in zip(results, names):
        assert truth.surfaces[np.bincount(truth.labels[r.inliers]).argmax()].name == name


@pytest.mark.parametrize("camera, tilt", [
    (Camera(position=[2.5, -2.5, 0.0], rotation=rotation(yaw_deg=-32.0, pitch_deg=27.9)), np.eye(3)),  # outside
    (Camera(position=[0.1, -0.2, 0.0], rotation=rotation(pitch_deg=10.0, roll_deg=15.0)), np.eye(3)),  # turned
    (Camera(position=[0.0, 0.0, 0.0]), rotation(yaw_deg=8.0, pitch_deg=-6.0, roll_deg=25.0)),  # tilted hallway
], ids=["camera outside the box", "camera rolled 15 and pitched 10 degrees", "hallway tilted in the scene"])
def test_find_planes_and_names_on_simulated_tubes(camera, tilt):
    scan, up, right = tube_scan(camera, tilt)
    if camera.position[0] > 1:  # the camera really stands outside the tube's box (beyond a wall and the ceiling)
        assert all(Plane.from_surface(s).distance(np.zeros(3)) > 0 for s in scan.truth.surfaces)
    results = find_planes(scan.points, 4)
    names = hallway_names(results, up=up, right=right)
    assert sorted(names) == ["ceiling", "floor", "left wall", "right wall"]
    named_right(results, names, scan.truth)


@pytest.mark.parametrize("name", ["clean_hallway", "cluttered_hallway"])
def test_names_do_not_change_when_the_scan_is_moved(name):
    """Property: rotating and translating a bundled scan (with ``up`` and ``right`` rotated alike) leaves
    every surface's name unchanged; the thresholds come from the camera-frame points, before the move."""
    scan = simulate(name)
    t = noise_threshold(scan.points, k=HALLWAY_SIGMAS)
    here = find_planes(scan.points, 4)
    names = hallway_names(here)
    named_right(here, names, scan.truth)
    rng = np.random.default_rng(11)
    for _ in range(3):
        rot, shift = random_rotation(rng), rng.uniform(-5, 5, 3)
        moved = find_planes(scan.points @ rot.T + shift, 4, threshold=t)
        moved_names = hallway_names(moved, up=rot @ [0, -1.0, 0], right=rot @ [1.0, 0, 0])
        named_right(moved, moved_names, scan.truth)
        # and the planes alone, moved exactly: the same names in the same order
        assert hallway_names([image_of(r.plane, rot, shift) for r in here], up=rot @ [0, -1.0, 0],
                             right=rot @ [1.0, 0, 0]) == names


@pytest.mark.parametrize("far", [1e6, 1e11])
def test_a_glitch_row_far_away_changes_neither_the_surfaces_nor_their_names(far):
    """One far-off point (a sensor glitch) is an outlier like any other: the sides of the planes come from
    medians, which it cannot drag (with means it turned the hallway inside out, or looked collinear)."""
    scan = simulate("cluttered_hallway")
    t = noise_threshold(scan.points, k=HALLWAY_SIGMAS)
    glitched = np.vstack([scan.points, [far, 0.0, far]])
    results = find_planes(glitched, 4, threshold=np.append(t, t.max()))
    names = hallway_names(results, points=glitched)
    assert sorted(names) == ["ceiling", "floor", "left wall", "right wall"]
    assert not any(r.inliers[-1] for r in results)
    named_right([type(r)(r.plane, r.inliers[:-1], r.iterations) for r in results], names, scan.truth)


def test_a_lone_plane_is_named_against_the_cloud_not_the_camera():
    """With the camera above the ceiling (outside the box), a floor found without its ceiling lies below the
    camera and below the cloud: named against the cloud's median it is the floor, against the origin too; the
    ceiling alone lies below the camera but above the cloud, so only the cloud names it right."""
    camera = Camera(position=[2.5, -2.5, 0.0], rotation=rotation(yaw_deg=-32.0, pitch_deg=27.9))
    scan, up, right = tube_scan(camera)
    planes = {s.name: Plane.from_surface(s) for s in scan.truth.surfaces}
    assert hallway_names([planes["ceiling"]], up=up, right=right, points=scan.points) == ["ceiling"]
    assert hallway_names([planes["floor"]], up=up, right=right, points=scan.points) == ["floor"]
    assert hallway_names([planes["ceiling"]], up=up, right=right) == ["floor"]  # the camera's side: wrong here
    assert hallway_names([planes["left wall"], planes["floor"], planes["ceiling"]], up=up, right=right,
                         points=scan.points) == ["left wall", "floor", "ceiling"]


def test_candidate_planes_are_find_planes_first_step():
    """Sequential RANSAC's patches: disjoint masks, each at least min_support points, each a RANSAC plane of
    the points left by the ones before; on the cluttered hallway they include clutter (over-segmentation)."""
    scan = simulate("cluttered_hallway")
    patches = candidate_planes(scan.points, seed=0)
    assert 4 < len(patches) <= 16
    assert np.sum([p.inliers for p in patches], axis=0).max() <= 1
    assert min(p.count for p in patches) >= 0.01 * len(scan.points)
    labels = [scan.truth.surfaces[np.bincount(scan.truth.labels[p.inliers]).argmax()].name for p in patches]
    assert {"floor", "ceiling"} <= set(labels) and any(" " in s and "wall" not in s for s in labels)  # clutter
    assert candidate_planes(scan.points, seed=0)[0].plane.offset == patches[0].plane.offset  # deterministic


def test_chosen_planes_are_find_planes_second_step_on_the_true_surfaces():
    """Step 2 on the cluttered hallway: the four chosen candidates lie on the simulator's floor, ceiling and
    walls (within 2 degrees, most of each band's points measured on that surface), and the refit of step 3
    brings each closer to the true plane (on this scan: from 0.2-1.3 degrees to under 0.35)."""
    scan = simulate("cluttered_hallway")
    chosen, found = chosen_planes(scan.points, 4), find_planes(scan.points, 4)
    names = hallway_names([c.plane for c in chosen])
    assert sorted(names) == ["ceiling", "floor", "left wall", "right wall"]
    for name, c in zip(names, chosen):
        assert c.plane.angle_to(true_plane(scan.truth, name)) < 2.0, name
        assert np.mean(scan.truth.labels[c.inliers] == scan.truth.index(name)) > 0.5, name
    refit = dict(zip(hallway_names([r.plane for r in found]), found))
    for name, c in zip(names, chosen):
        truth = true_plane(scan.truth, name)
        assert refit[name].plane.angle_to(truth) < c.plane.angle_to(truth), name


@pytest.mark.parametrize("name, shift", [("clean_hallway", 1e4), ("clean_hallway", 1e5), ("cluttered_hallway", 1e3)])
def test_names_do_not_change_when_the_cloud_is_moved_far_away(name, shift):
    """Issue 21: compared at the origin, the clean hallway's walls, 0.46 deg apart, swapped at 10^4 m (floor and
    ceiling at 10^5 m), the cluttered one's at 10^3 m: positions are compared where the points are."""
    scan = simulate(name)
    t = noise_threshold(scan.points, k=HALLWAY_SIGMAS)
    moved = scan.points + [0.0, 0.0, shift]  # the thresholds taken before the move
    results = find_planes(moved, 4, threshold=t)
    named_right(results, hallway_names(results, points=moved), scan.truth)


def test_huge_direction_vectors_are_directions():
    """Issue 21: up = (0, -1e300, 0) overflowed its length and named everything 'ceiling'."""
    planes = [Plane([0, -1.0, 0], 1), Plane([0, 1.0, 0], 1), Plane([1.0, 0, 0], 1), Plane([-1.0, 0, 0], 1)]
    expected = ["floor", "ceiling", "left wall", "right wall"]
    assert hallway_names(planes, up=(0, -1e300, 0), right=(1e300, 0, 0)) == expected
    assert hallway_names(planes, up=(0, -1e-300, 0), right=(3e-300, 0, 0)) == expected


def test_identical_planes_are_not_named_as_two_walls():
    """Issue 21: three copies of one plane were 'left wall' and 'right wall'."""
    p = Plane([1.0, 0, 0], 1.0)
    with pytest.raises(ValueError, match="planes 0 and 1 coincide"):
        hallway_names([p, p, p])


def test_a_table_scan_is_not_taken_for_a_hallway():
    """Issue 21: on the table with the cat, two planes 18 deg apart after the refit were named 'near wall';
    the one plane found was the 'ceiling' named against the points, the 'floor' without them."""
    scan = simulate("cluttered_table")
    with pytest.raises(ValueError, match="the scan is not a hallway"):
        find_planes(scan.points, 2)
    (table,) = find_planes(scan.points, 1)
    assert table.plane.angle_to(true_plane(scan.truth, "table")) < 1.0
    assert hallway_names([table], points=scan.points) == hallway_names([table]) == ["floor"]


@pytest.mark.parametrize("far", [1e154, 1e300])
def test_collinear_points_and_a_far_row_are_named_not_counted(far):
    """Issue 21: a catch-all `except ValueError` said "found only 0 planar patches" for collinear points and
    for a cloud with one row at 1e300 (which dwarfs the rest: numerically a line)."""
    line = np.c_[np.linspace(0, 1, 300), np.linspace(0, 2, 300), np.linspace(1, 3, 300)]
    with pytest.raises(ValueError, match="collinear"):
        find_planes(line, 2)
    pts, _, _ = hallway(np.random.default_rng(1), clutter=False)
    with pytest.raises(ValueError, match=f"row {len(pts)}"):
        find_planes(np.vstack([pts, [far, 0.0, far]]), 4)


CLEAN, _, _ = hallway(np.random.default_rng(1), clutter=False)
REJECTED = {
    "too few points for the planes": (lambda: find_planes(CLEAN, 4, min_support=len(CLEAN)), ValueError,
                                      "count: 4 planes of 8200 points each need more than 8200 points"),
    "fewer patches than planes": (lambda: find_planes(CLEAN[CLEAN[:, 1] > 1.0], 4), ValueError, "count: found only"),
    "up not perpendicular to right": (lambda: hallway_names([Plane([0, 1.0, 0], 1)], up=(1, 1, 0)), ValueError,
                                      "up, right: need two perpendicular directions"),
}


@each_rejection(REJECTED)
def test_rejects_bad_input(call, error, start):
    rejects(call, error, start)


def test_find_planes_memory_does_not_grow_with_the_candidates(monkeypatch):
    """Masks are boolean and the tallies are counted CHUNK points at a time, here 1,024 so that this cloud is
    many chunks long, as a 5-million-point scan is at the default: going from 4 to 8 or more patches (and
    their partners across the hallway) adds less than a float per point to the peak, where float masks would
    add a float per point per patch (37 of them over 5 million points once took 5.2 GB)."""
    monkeypatch.setattr(hallway_module, "CHUNK", 1024)
    points = simulate("cluttered_hallway").points
    peaks = []
    for max_candidates in (4, 16):
        assert len(candidate_planes(points, max_candidates=max_candidates)) >= (4 if max_candidates == 4 else 8)
        tracemalloc.start()
        find_planes(points, 4, max_candidates=max_candidates)
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
    assert peaks[1] - peaks[0] < 8 * len(points)
