import numpy as np
import pytest
from rejections import each_rejection, rejects

from helpers.pointcloud import scenes
from helpers.pointcloud.camera import Camera, Rectangle, Sensor, rotation

COURSE_SIZES = {"clear_table": 3537, "cluttered_table": 3888, "clean_hallway": 16524, "cluttered_hallway": 14594}


@pytest.fixture(scope="module")
def scans():
    return {name: scenes.simulate(name) for name in scenes.SCENE_NAMES}


def tls_normal(points):
    """Total-least-squares plane normal: the last right singular vector of the centred points."""
    centred = points - points.mean(axis=0)
    return np.linalg.svd(centred, full_matrices=False)[2][-1]


def wall_scene(distance):
    wall = scenes.Part(Rectangle([0, 0, distance], [10, 0, 0], [0, 10, 0]), "wall")
    return scenes.Scene("wall", (wall,), Camera(), Sensor(), stride=4)


# ---------------------------------------------------------------- the simulator end to end

@pytest.mark.parametrize("distance", [1.0, 2.0, 4.0])
def test_wall_facing_the_camera_has_the_models_noise(distance):
    scan = scenes.simulate(wall_scene(distance), seed=11)
    z = scan.points[:, 2]
    assert len(z) == 160 * 120  # every ray returns at these ranges
    # the wall is perpendicular to the optical axis: true depth = distance for every pixel; the model's
    # sigma varies a little with the incidence angle, so compare with its RMS over the pixels
    d = scan.points / np.linalg.norm(scan.points, axis=1, keepdims=True)
    model = np.sqrt(np.mean(Sensor.axial_sigma(distance, np.arccos(d[:, 2])) ** 2))
    assert z.std() == pytest.approx(model, rel=0.1)
    assert abs(z.mean() - distance) < 0.1 * model


def test_no_returns_beyond_range():
    assert len(scenes.simulate(wall_scene(6.0), seed=1).points) == 0
    assert len(scenes.simulate(wall_scene(0.4), seed=1).points) == 0


def test_planes_in_camera_frame_match_hand_geometry():
    # a floor 1.2 m below a camera pitched down 30 deg, made of two coplanar rectangles: the plane's normal
    # (toward the camera, i.e. up) in the camera frame is (0, -cos 30, -sin 30), its offset the camera height
    near, far = (scenes.Part(Rectangle([0, 1.2, z], [5, 0, 0], [0, 0, 2.5]), "floor") for z in (2.5, 7.5))
    cam = Camera(rotation=rotation(pitch_deg=30))
    scan = scenes.simulate(scenes.Scene("floor", (near, far), cam, Sensor(), stride=8), seed=0)
    (s,) = scan.truth.surfaces
    assert s.planar
    np.testing.assert_allclose(s.normal, [0, -np.cos(np.pi / 6), -np.sin(np.pi / 6)], atol=1e-12)
    assert s.offset == pytest.approx(1.2)
    assert np.sqrt(np.mean((scan.points @ s.normal + s.offset) ** 2)) < 0.02  # on it, up to the sensor's noise


def test_same_seed_same_scan_other_seed_other_noise(scans):
    a, b = scans["cluttered_table"], scenes.simulate("cluttered_table", seed=scenes.SEEDS["cluttered_table"])
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.truth.labels, b.truth.labels)
    c = scenes.simulate("cluttered_table", seed=6)
    assert len(a.points) != len(c.points) or not np.array_equal(a.points, c.points)


def test_sizes_like_the_courses(scans):
    for name, scan in scans.items():
        assert len(scan.points) == pytest.approx(COURSE_SIZES[name], rel=0.1), name


# ---------------------------------------------------------------- ground truth consistent with geometry

def test_labelled_points_lie_on_their_planes(scans):
    for name, scan in scans.items():
        p, truth = scan.points, scan.truth
        for k, s in enumerate(truth.surfaces):
            on = truth.labels == k
            if not s.planar or not on.any():
                continue
            dist = p[on] @ s.normal + s.offset
            length = np.linalg.norm(p[on], axis=1)
            cos = np.abs(p[on] @ s.normal) / length  # cos of the incidence angle
            z = p[on, 2]
            # an axial error e moves the point e / (z / |p|) along its ray, i.e. e |p| cos / z off the plane
            axial = 5 * Sensor.axial_sigma(z, np.arccos(np.clip(cos, 0, 1))) + Sensor().depth_step(z)
            assert np.all(np.abs(dist) <= axial * length * cos / z + 5 * s.roughness), (name, s.name)
            assert s.offset > 0 and abs(np.linalg.norm(s.normal) - 1) < 1e-9


def test_spread_about_each_plane_is_the_models(scans):
    """RMS point-to-plane distance = sqrt(mean((sigma_z |p| cos / z)^2) + roughness^2) within 15 %."""
    for name, scan in scans.items():
        p, truth = scan.points, scan.truth
        for k, s in enumerate(truth.surfaces):
            on = truth.labels == k
            if not s.planar or on.sum() < 300:
                continue
            length = np.linalg.norm(p[on], axis=1)
            cos = np.abs(p[on] @ s.normal) / length
            perp = Sensor.axial_sigma(p[on, 2], np.arccos(cos)) * length * cos / p[on, 2]
            predicted = np.sqrt(np.mean(perp ** 2) + s.roughness ** 2)
            rms = np.sqrt(np.mean((p[on] @ s.normal + s.offset) ** 2))
            assert rms == pytest.approx(predicted, rel=0.15), (name, s.name)


def test_cat_points_stand_on_the_table(scans):
    scan = scans["cluttered_table"]
    table = scan.truth.surfaces[scan.truth.index("table")]
    cat = scan.points[scan.truth.labels == scan.truth.index("cat")]
    height = cat @ table.normal + table.offset  # the camera looks down: "above the table" is its side
    assert len(cat) > 200
    assert 0.2 < height.max() < 0.35  # ears of an 0.8-size cat, 0.37 * 0.8 m above its paws
    assert height.min() > -0.02


def test_cat_tilts_a_plain_least_squares_plane(scans):
    clear, cluttered = tls_normal(scans["clear_table"].points), tls_normal(scans["cluttered_table"].points)
    tilt = np.degrees(np.arccos(min(1.0, abs(clear @ cluttered))))
    assert tilt > 1.0
    table = scans["clear_table"].truth.surfaces[0]
    assert np.degrees(np.arccos(min(1.0, abs(clear @ table.normal)))) < 0.5  # without the cat TLS is right


def test_clear_table_accuracy_like_the_courses(scans):
    p = scans["clear_table"].points
    mean_distance = np.abs((p - p.mean(axis=0)) @ tls_normal(p)).mean()
    assert 0.0022 < mean_distance < 0.0033  # the course's TLS figure is 2.737 mm
    assert 1.45 < p[:, 2].min() and p[:, 2].max() < 2.35


def test_clean_hallway_four_roughly_equal_surfaces(scans):
    counts = scans["clean_hallway"].truth.counts()
    assert len(counts) == 4 and counts.min() > 0.95 * counts.max()


def test_cluttered_hallway_largest_planes_are_not_the_four_walls(scans):
    truth = scans["cluttered_hallway"].truth
    counts = truth.counts()
    planar = [k for k, s in enumerate(truth.surfaces) if s.planar]
    largest = sorted(planar, key=lambda k: -counts[k])[:4]
    names = {truth.surfaces[k].name for k in largest}
    assert names != {"floor", "ceiling", "left wall", "right wall"}
    assert {truth.surfaces[k].name for k in largest[:2]} == {"floor", "ceiling"}
    walls = [counts[truth.index(w)] for w in ("left wall", "right wall")]
    assert max(walls) < 0.5 * counts[truth.index("floor")]
    rough = {s.name: s.roughness for s in truth.surfaces}
    assert rough["left wall"] > 4 * max(rough["right wall"], rough["floor"], rough["ceiling"])
    assert scans["cluttered_hallway"].points[:, 2].max() > 5.2


# ---------------------------------------------------------------- building blocks and bad input

def test_box_faces_names_and_normals():
    parts = scenes.box_faces("crate", [0, -0.5, 3], [1.0, 1.0, 2.0], {"near": "side", "left": "front"})
    assert [p.surface for p in parts] == ["crate side", "crate front"]
    near, left = (p.shape for p in parts)
    np.testing.assert_allclose(near.center, [0, -0.5, 2])
    np.testing.assert_allclose(abs(near.normal), [0, 0, 1])
    np.testing.assert_allclose(left.center, [-0.5, -0.5, 3])
    np.testing.assert_allclose(np.linalg.norm(np.cross(left.half_u, left.half_v)) * 4, 2.0)  # 2 m x 1 m


def test_cat_stands_where_it_is_put():
    parts = scenes.cat([1.0, -0.5, 3.0], heading_deg=90.0, size=2.0)
    body = parts[0].shape
    # the body's centre is 0.19 m (times the size) above the paws: up is -y
    np.testing.assert_allclose(body.center, [1.0, -0.5 - 2 * 0.19, 3.0], atol=1e-12)
    assert {p.surface for p in parts} == {"cat"}


def test_truth_counts_and_lookup(scans):
    truth = scans["cluttered_hallway"].truth
    assert truth.counts().sum() == len(truth.labels)
    assert truth.surfaces[truth.index("door")].planar
    assert truth.surfaces[truth.index("door recess")].normal is None
    assert truth.surface("door") is truth.surfaces[truth.index("door")]
    assert truth.surface("left wall").roughness == pytest.approx(0.012)
    door = truth.mask("door")
    assert door.dtype == bool
    np.testing.assert_array_equal(np.flatnonzero(door), np.flatnonzero(truth.labels == truth.index("door")))
    assert truth.mask("floor").sum() == truth.counts()[truth.index("floor")]
    for lookup in (truth.index, truth.surface, truth.mask):
        with pytest.raises(ValueError, match="name"):
            lookup("window")


def test_the_cluttered_hallway_is_built_as_documented():
    """The scene's comment gives the room: floor y = 0, ceiling y = -2.1, left wall x = -1.6, right x = +1.8."""
    sc = scenes.scene("cluttered_hallway")
    centre = {p.surface: p.shape.center for p in sc.parts if p.surface in ("floor", "ceiling", "right wall")}
    assert centre["floor"][1] == 0.0 and centre["ceiling"][1] == pytest.approx(-2.1)
    assert centre["right wall"][0] == pytest.approx(1.8)
    left = [p for p in sc.parts if p.surface == "left wall"]
    assert len(left) == 3 and all(p.shape.center[0] == pytest.approx(-1.6) for p in left)
    assert all(p.roughness == pytest.approx(0.012) for p in left)




REJECTED = {
    "an unknown scene": (lambda: scenes.simulate("kitchen"), ValueError, "name: must be one of ("),
    "an unknown face of a box": (lambda: scenes.box_faces("b", [0, 0, 3], [1, 1, 1], {"front": "x"}), ValueError,
                                 "faces: must be one of ("),
    "a negative roughness": (lambda: scenes.Part(Rectangle([0, 0, 3], [1, 0, 0], [0, 1, 0]), "wall", roughness=-0.1),
                             ValueError, "roughness: need"),
}


@each_rejection(REJECTED)
def test_rejections(call, error, start):
    rejects(call, error, start)
