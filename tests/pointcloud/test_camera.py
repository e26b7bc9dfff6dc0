import numpy as np
import pytest
from rejections import each_rejection, rejects

from helpers.pointcloud.camera import Camera, Capsule, Ellipsoid, Rectangle, Sensor, Triangle, cast, rotation

O = np.zeros(3)


def unit(*v):
    v = np.array(v, dtype=float)
    return (v / np.linalg.norm(v))[None, :]


# ---------------------------------------------------------------- rotation and camera

def test_rotation_points_the_optical_axis():
    np.testing.assert_allclose(rotation(pitch_deg=90) @ [0, 0, 1], [0, 1, 0], atol=1e-12)  # looking down (+y)
    np.testing.assert_allclose(rotation(yaw_deg=90) @ [0, 0, 1], [1, 0, 0], atol=1e-12)  # looking right
    np.testing.assert_allclose(rotation(roll_deg=90) @ [0, 0, 1], [0, 0, 1], atol=1e-12)
    r = rotation(10, 20, 30)
    np.testing.assert_allclose(r.T @ r, np.eye(3), atol=1e-12)
    assert np.linalg.det(r) == pytest.approx(1.0)
    # yaw 90 then pitch 90: looking down regardless of the yaw, the camera's x axis turned to -z
    np.testing.assert_allclose(rotation(90, 90) @ [0, 0, 1], [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(rotation(90, 90) @ [1, 0, 0], [0, 0, -1], atol=1e-12)


def test_camera_rays_span_the_field_of_view():
    cam = Camera()
    d = cam.pixel_rays(1)
    assert d.shape == (640 * 480, 3)
    np.testing.assert_allclose(np.linalg.norm(d, axis=1), 1.0)
    # the first pixel centre is half a pixel inside the corner: its angles are just under half the FOV
    fx, fy = cam.focal
    assert np.degrees(np.arctan(320 / fx)) == pytest.approx(28.5)
    assert np.degrees(np.arctan(240 / fy)) == pytest.approx(21.5)
    uv = cam.project(d * 3.0)  # projecting the rays gives back the pixel centres
    np.testing.assert_allclose(uv[0], [0.5, 0.5], atol=1e-9)
    np.testing.assert_allclose(uv[641], [1.5, 1.5], atol=1e-9)
    assert cam.pixel_rays(4).shape == (160 * 120, 3)


def test_to_camera_undoes_the_pose():
    cam = Camera(position=[1, -2, 3], rotation=rotation(20, 10, 5))
    p = np.array([[0.3, -0.2, 2.0]])
    np.testing.assert_allclose(cam.to_camera(cam.position + p @ cam.rotation.T), p, atol=1e-12)


# ---------------------------------------------------------------- shapes against hand-computed rays

def test_rectangle_hits_and_misses():
    rect = Rectangle([0, 0, 2], [1, 0, 0], [0, 0.5, 0])
    r, n = rect.intersect(O, np.vstack([unit(0, 0, 1), unit(0.4, 0.2, 2), unit(1.2, 0, 2), unit(0, 0, -1)]))
    assert r[0] == pytest.approx(2.0)
    assert r[1] == pytest.approx(np.sqrt(0.4 ** 2 + 0.2 ** 2 + 4))  # hits (0.4, 0.2, 2)
    assert np.isinf(r[2]) and np.isinf(r[3])  # x = 1.2 is past the edge; the last ray points away
    np.testing.assert_allclose(n[0], [0, 0, -1])  # the normal faces the ray
    with pytest.raises(ValueError, match="perpendicular"):
        Rectangle([0, 0, 2], [1, 0, 0], [1, 1, 0])


def test_triangle_barycentric_inside_and_outside():
    tri = Triangle([0, 0, 5], [1, 0, 5], [0, 1, 5])
    r, _ = tri.intersect(O, np.vstack([unit(0.2, 0.2, 5), unit(0.6, 0.6, 5), unit(-0.1, 0.5, 5)]))
    assert r[0] == pytest.approx(np.sqrt(0.08 + 25))
    assert np.isinf(r[1]) and np.isinf(r[2])
    with pytest.raises(ValueError, match="collinear"):
        Triangle([0, 0, 0], [1, 1, 1], [2, 2, 2])


def test_ellipsoid_axis_aligned_and_rotated():
    e = Ellipsoid([0, 0, 3], [1, 2, 0.5])
    r, n = e.intersect(O, unit(0, 0, 1))
    assert r[0] == pytest.approx(2.5)
    np.testing.assert_allclose(n[0], [0, 0, -1], atol=1e-12)
    r, n = e.intersect(np.array([0, -5, 3.0]), unit(0, 1, 0))  # along y: the 2 m semi-axis
    assert r[0] == pytest.approx(3.0)
    quarter = rotation(roll_deg=90)  # the 2 m axis now lies along x
    r, n = Ellipsoid([0, 0, 3], [1, 2, 0.5], quarter).intersect(np.array([-5, 0, 3.0]), unit(1, 0, 0))
    assert r[0] == pytest.approx(3.0)
    np.testing.assert_allclose(n[0], [-1, 0, 0], atol=1e-12)
    with pytest.raises(ValueError, match="radii"):
        Ellipsoid([0, 0, 3], [1, 0, 1])


def test_capsule_body_and_caps():
    c = Capsule([-1, 0, 4], [1, 0, 4], 0.5)
    r, n = c.intersect(O, unit(0, 0, 1))
    assert r[0] == pytest.approx(3.5)  # the cylinder's near side
    np.testing.assert_allclose(n[0], [0, 0, -1], atol=1e-12)
    r, n = c.intersect(np.array([3.0, 0, 4]), unit(-1, 0, 0))
    assert r[0] == pytest.approx(1.5)  # the round cap at x = 1.5
    r, _ = c.intersect(O, unit(0, 2, 4))
    assert np.isinf(r[0])
    with pytest.raises(ValueError, match="radius"):
        Capsule([0, 0, 0], [0, 0, 0], 1)


@pytest.mark.parametrize("shape, inside", [
    (Ellipsoid([0.1, -0.2, 3], [0.6, 0.4, 0.3], rotation(30, 20, 10)),
     lambda p: np.sum(((p - [0.1, -0.2, 3]) @ rotation(30, 20, 10) / [0.6, 0.4, 0.3]) ** 2, axis=-1) - 1),
    (Capsule([-0.4, 0.1, 2.5], [0.5, -0.3, 3.2], 0.25),
     lambda p: _segment_distance(p, np.array([-0.4, 0.1, 2.5]), np.array([0.5, -0.3, 3.2])) - 0.25),
])
def test_curved_hits_are_first_crossings(shape, inside):
    """Independent check by the implicit function f (< 0 inside): f = 0 at the hit, f > 0 all along
    the ray before it, and rays reported as misses never enter the shape."""
    rng = np.random.default_rng(0)
    d = rng.normal([0, 0, 1], 0.25, size=(400, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    r, n = shape.intersect(O, d)
    hit = np.isfinite(r)
    assert 50 < hit.sum() < 400
    np.testing.assert_allclose(inside(r[hit, None] * d[hit]), 0, atol=1e-9)
    steps = np.linspace(0, 1, 400)[:-1]
    along = d[:, None, :] * np.where(hit, r, 8.0)[:, None, None] * steps[None, :, None]
    assert np.all(inside(along.reshape(-1, 3)) > -1e-9)
    assert np.all(np.einsum("ij,ij->i", n[hit], d[hit]) < 0)  # normals face the rays


def _segment_distance(p, a, b):
    t = np.clip((p - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1)
    return np.linalg.norm(p - (a + t[..., None] * (b - a)), axis=-1)


def test_cast_nearest_hit_wins_and_casts_a_shadow():
    wall = Rectangle([0, 0, 4], [2, 0, 0], [0, 2, 0])
    board = Rectangle([0, 0, 2], [0.5, 0, 0], [0, 0.5, 0])
    d = np.vstack([unit(0, 0, 1), unit(0.2, 0, 4), unit(0.3, 0, 2), unit(1.5, 0, 4), unit(3, 0, 4)])
    index, distance, normal = cast([wall, board], O, d)
    # (0.2, 0, 4) lies in the board's shadow (the ray crosses z = 2 at x = 0.1); (0.3, 0, 2) is the board's edge
    assert index.tolist() == [1, 1, 1, 0, -1]
    np.testing.assert_allclose(distance[:4], [2.0, np.sqrt(0.01 + 4), np.sqrt(0.09 + 4), np.sqrt(2.25 + 16)])
    assert np.isinf(distance[4])
    np.testing.assert_allclose(normal[:4], np.tile([0, 0, -1], (4, 1)))  # both boards face the camera
    np.testing.assert_array_equal(normal[4], 0)
    # the order of the shapes does not matter: the nearest wins either way
    np.testing.assert_array_equal(cast([board, wall], O, d)[0], [0, 0, 0, 1, -1])


# ---------------------------------------------------------------- the sensor

def test_axial_sigma_is_nguyens_formula():
    s = Sensor()
    assert s.axial_sigma(2.0) == pytest.approx(0.0012 + 0.0019 * 1.6 ** 2)  # about 6 mm at 2 m
    assert s.axial_sigma(5.0) == pytest.approx(0.0414, abs=1e-4)  # about 4 cm at 5 m
    th = np.radians(60)
    assert s.axial_sigma(1.0, th) - s.axial_sigma(1.0) == pytest.approx(1e-4 * th ** 2 / (np.pi / 2 - th) ** 2)
    assert s.depth_step(2.0) == pytest.approx(2.85e-3 * 4)


def test_measured_depths_sit_on_the_disparity_grid():
    s = Sensor()
    z = np.linspace(0.6, 5.0, 1000)
    m = s.measure(z, np.zeros(1000), np.random.default_rng(3))
    k = 1 / (m * s.step_coefficient)
    np.testing.assert_allclose(k, np.round(k), atol=1e-6)  # 1/z is a whole number of steps
    assert np.all(np.abs(m - z) <= 5 * s.axial_sigma(z) + 0.5 * s.depth_step(z))
    assert len(np.unique(m[z > 4.5])) < 40  # few representable depths far away


@pytest.mark.parametrize("z", [1.0, 2.0, 4.0])
def test_measured_spread_matches_the_model(z):
    rng = np.random.default_rng(7)
    s = Sensor()
    m = s.measure(np.full(40000, z), np.zeros(40000), rng)
    assert abs(m.mean() - z) < 0.05 * s.axial_sigma(z)
    assert m.std() == pytest.approx(s.axial_sigma(z), rel=0.1)  # total spread, quantisation included


def test_missing_returns_out_of_range_and_at_grazing():
    s = Sensor(min_depth=0.5, max_depth=5.0, max_incidence_deg=80)
    z = np.array([0.3, 1.0, 6.0, 2.0, 2.0])
    th = np.radians([0, 0, 0, 79, 81])
    m = s.measure(z, th, np.random.default_rng(0))
    assert np.isnan(m).tolist() == [True, False, True, False, True]
    lossy = Sensor(dropout=0.25).measure(np.full(20000, 2.0), np.zeros(20000), np.random.default_rng(1))
    assert np.isnan(lossy).mean() == pytest.approx(0.25, abs=0.015)


def test_a_reflection_is_not_a_camera_rotation():
    """A mirror matrix is orthogonal, but as a camera pose it would turn the right-handed camera frame into a
    left-handed one (left and right swapped in every scan): refused, here and for an ellipsoid's axes."""
    mirror = np.diag([-1.0, 1.0, 1.0])
    assert np.allclose(mirror.T @ mirror, np.eye(3))
    with pytest.raises(ValueError, match=r"^rotation: need a 3x3 rotation matrix \(orthogonal, determinant \+1\)"):
        Camera(rotation=mirror)
    with pytest.raises(ValueError, match=r"^axes: need a 3x3 rotation matrix \(orthogonal, determinant \+1\)"):
        Ellipsoid([0, 0, 3], [1, 1, 1], rotation(30.0) @ mirror)
    Camera(rotation=rotation(30.0, 10.0, -5.0))  # a proper rotation is fine


REJECTED = {
    "a field of view of 180 degrees or more": (lambda: Camera(fov_deg=(57.0, 190.0)), ValueError,
                                               "fov_deg: need a number in (0, 180), got 190.0"),
    "no depth range": (lambda: Sensor(min_depth=3.0, max_depth=2.0), ValueError,
                       "min_depth, max_depth: need min_depth < max_depth"),
    # a flag is not an angle (True would turn the camera by 1 degree)
    "a boolean angle": (lambda: rotation(True), TypeError, "yaw_deg: need a real number"),
    # one point, not a (1, 3) array: named, not numpy's IndexError
    "one point to project": (lambda: Camera().project([0.1, 0.2, 2.0]), ValueError, "points: need"),
}


@each_rejection(REJECTED)
def test_rejections(call, error, start):
    rejects(call, error, start)
