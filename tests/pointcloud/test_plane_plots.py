"""Tests for helpers.pointcloud.plane_plots: the figures contain what they claim, in the shared colours."""

import matplotlib

matplotlib.use("Agg")
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import to_hex  # noqa: E402

from helpers.pointcloud import plane_plots  # noqa: E402
from helpers.pointcloud import Plane  # noqa: E402
from helpers.plotting import COLORS, SURFACE_COLORS  # noqa: E402


@pytest.fixture
def scene():
    rng = np.random.default_rng(0)
    floor = np.c_[rng.uniform(-1, 1, 200), np.full(200, 1.0), rng.uniform(1, 4, 200)]
    wall = np.c_[np.full(100, -1.0), rng.uniform(-1, 1, 100), rng.uniform(1, 4, 100)]
    junk = rng.uniform(-0.5, 0.5, (30, 3)) + [0, 0, 2]
    pts = np.vstack([floor, wall, junk])
    masks = [np.arange(330) < 200, (np.arange(330) >= 200) & (np.arange(330) < 300)]
    return pts, masks, [Plane([0, -1.0, 0], 1.0), Plane([1.0, 0, 0], 1.0)]


def test_cloud_3d_colours_points_and_planes(scene):
    pts, masks, planes = scene
    fig, ax = plane_plots.cloud_3d(pts, masks, ["wall", "floor"], planes, title="T")
    assert ax is fig.axes[0] and ax.name == "3d"
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["other points", "wall (200 points)", "floor (100 points)"]
    colours = [to_hex(c.get_facecolor()[0], keep_alpha=False) for c in ax.collections[:1] + ax.collections[1::2]]
    assert colours == [COLORS["muted"], SURFACE_COLORS[1], SURFACE_COLORS[0]]  # "floor" by name, "wall" the first free
    assert len(ax.collections) == 1 + 2 * 2  # rest, then points and a translucent plane per surface
    assert ax.get_title() == "T" and "(m)" in ax.get_xlabel()
    # the view is (x, z, -y): the points of masks[0] (on y = 1) are drawn at height -1, those of the wall x = -1
    first, second = ax.collections[1]._offsets3d, ax.collections[3]._offsets3d
    assert np.allclose(first[2], -1.0) and np.allclose(first[1], pts[:200, 2]) and np.allclose(second[0], -1.0)


def test_outliers_are_grey_in_every_view(scene):
    pts, masks, _ = scene
    fig, ax = plane_plots.cloud_3d(pts, masks, ["wall", "floor"], title="T", emphasise_others=True)
    quiet = plane_plots.cloud_3d(pts, masks, ["wall", "floor"], title="T")[1].collections[0]
    loud = ax.collections[0]
    assert to_hex(loud.get_facecolor()[0], keep_alpha=False) == COLORS["muted"]
    assert loud.get_sizes()[0] > quiet.get_sizes()[0] and loud.get_alpha() > quiet.get_alpha()
    fig, axes = plane_plots.projections(pts, masks, ["floor", "wall"], title="T", emphasise_others=True)
    for ax in axes:
        assert to_hex(ax.collections[-1].get_facecolor()[0], keep_alpha=False) == COLORS["muted"]
        assert len(ax.collections[-1].get_offsets()) == 30  # the points on no surface, drawn last


def test_plane_patch_lies_on_the_plane(scene):
    pts, masks, planes = scene
    x, z, minus_y = plane_plots._patch(planes[1], pts[masks[1]])
    assert np.allclose(x, -1.0)  # the wall x = -1 ...
    assert minus_y.min() == pytest.approx(-pts[masks[1], 1].max()) and z.max() == pytest.approx(pts[masks[1], 2].max())


def test_projections_draw_the_other_points_below_when_asked(scene):
    pts, masks, _ = scene
    _, axes = plane_plots.projections(pts, masks, ["floor", "wall"], title="T")
    assert axes[0].collections[2].get_zorder() > axes[0].collections[0].get_zorder()  # the rest on top
    _, axes = plane_plots.projections(pts, masks, ["floor", "wall"], title="T", others_below=True, size=4)
    floor, _, rest = axes[0].collections
    assert rest.get_zorder() < floor.get_zorder() and np.all(floor.get_sizes() == 4)


def test_projections_and_histogram(scene):
    pts, masks, _ = scene
    fig, axes = plane_plots.projections(pts, masks, ["floor", "wall"], title="T")
    assert len(axes) == 2 and fig.get_suptitle() == "T" and axes[0].get_title() == "seen from above"
    assert axes[1].get_xlabel().startswith("depth z") and axes[1].get_ylabel().startswith("height -y")
    assert np.allclose(axes[1].collections[0].get_offsets()[:, 1], -1.0)  # the floor, at height -y = -1
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["floor", "wall", "other points"]
    fig2, ax = plane_plots.residual_histogram(np.linspace(-0.01, 0.01, 100), title="H",
                                              gaussians={"measured": 0.004, "model": 0.003})
    assert ax.get_xlabel() == "signed distance (mm)" and len(ax.lines) == 2
    assert sum(p.get_height() for p in ax.patches) == 100
    assert "sigma = 3.00 mm" in ax.get_legend().get_texts()[-1].get_text()
    # each curve is the Gaussian density times count and bin width: its area is about the count
    x, y = ax.lines[0].get_data()
    assert np.sum(np.diff(x) * y[1:]) / (ax.patches[0].get_width()) == pytest.approx(100 * 0.98, rel=0.03)


def test_side_view_draws_each_plane_edge_on_at_its_true_tilt():
    rng = np.random.default_rng(2)
    flat = Plane([0.0, -1.0, 0.0], 1.0)  # the floor y = 1
    tilted = Plane([np.sin(np.radians(5)), -np.cos(np.radians(5)), 0.0], 1.0)  # turned 5 degrees about z
    pts = np.c_[rng.uniform(-1, 1, 300), np.full(300, 1.0) + rng.normal(0, 0.001, 300), rng.uniform(1, 3, 300)]
    mask = np.arange(300) < 250
    fig, ax = plane_plots.side_view(pts, [flat, tilted], ["table", "fit"], title="S", masks=[mask],
                                    mask_names=["inliers"], others="outliers")
    flat_line, tilted_line = ax.lines
    s, h = flat_line.get_data()
    assert np.allclose(h, 0.0)  # the reference is the horizontal axis
    s, h = tilted_line.get_data()
    assert abs(np.degrees(np.arctan2(h[1] - h[0], s[1] - s[0]))) == pytest.approx(5.0, abs=1e-9)  # full angle
    # each drawn line lies on its plane: back in 3D, through the points' centroid moved onto the reference
    u = plane_plots._in_plane_axis(flat, [flat, tilted])
    centre = pts.mean(axis=0) - flat.distance(pts.mean(axis=0)) * flat.normal  # on the reference plane
    back = centre + s[:, None] * u + h[:, None] * flat.normal
    assert np.allclose(tilted.distance(back), 0.0, atol=1e-12)
    assert np.allclose(ax.collections[0].get_offsets()[:, 1], flat.distance(pts[~mask]))  # outliers: true heights
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts[0] == "outliers" and texts[1] == "inliers" and texts[-2:] == ["table (reference)", "fit (tilted 5.00°)"]


def test_patch_map_gives_each_point_to_its_first_patch(scene):
    pts, masks, _ = scene
    both = masks[0] | masks[1]  # overlaps the first patch entirely
    fig, axes = plane_plots.patch_map(pts, [masks[0], both], title="P")
    texts = [t.get_text() for t in fig.legends[0].get_texts()]
    assert texts == ["1 (200 points)", "2 (100 points)", "in no patch"]
    top = axes[0]
    assert [to_hex(c.get_facecolor()[0], keep_alpha=False) for c in top.collections[:2]] == \
        plane_plots.PATCH_COLORS[:2]
    assert len(top.collections[1].get_offsets()) == 100 and len(top.collections[2].get_offsets()) == 30
