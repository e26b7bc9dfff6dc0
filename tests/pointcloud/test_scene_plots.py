"""Tests for helpers.pointcloud.scene_plots (drawn with Agg, which conftest.py selects)."""

import numpy as np
import pytest
from matplotlib.colors import to_hex

from helpers.plotting import COLORS, NAMED, SURFACE_COLORS, figure
from helpers.pointcloud import Camera, Sensor, scene_plots, scenes


@pytest.fixture(scope="module")
def table_scan():
    return scenes.simulate("cluttered_table")


def test_view_coordinates_put_up_up():
    p = np.array([[1.0, 2.0, 3.0], [-0.5, -1.0, 4.0]])  # camera frame: y down
    np.testing.assert_array_equal(scene_plots.view_coordinates(p), [[1.0, 3.0, -2.0], [-0.5, 4.0, 1.0]])


def test_scatter_3d_draws_view_coordinates_and_frame_3d_sets_equal_scale():
    p = np.array([[0.0, 0.0, 1.0], [2.0, -1.0, 5.0], [1.0, 0.5, 3.0]])
    _, ax = figure(projection="3d")
    art = scene_plots.scatter_3d(ax, p, s=2, color="k", label="pts")
    xs, ys, zs = art._offsets3d
    np.testing.assert_array_equal(np.column_stack([xs, ys, zs]), scene_plots.view_coordinates(p))
    assert art.get_label() == "pts"
    scene_plots.frame_3d(ax, p, "a title", elev=10.0, azim=-30.0)
    assert (ax.elev, ax.azim) == (10.0, -30.0)
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == scene_plots.VIEW_LABELS
    assert ax.get_title() == "a title"
    aspect = ax.get_box_aspect()
    np.testing.assert_allclose(aspect / aspect[0], [1.0, 2.0, 0.75])  # extents 2 (x), 4 (z), 1.5 (-y)


def test_depth_image_puts_points_at_their_pixels(table_scan):
    cam = Camera()
    _, ax = scene_plots.depth_image(table_scan.points, title="t")
    assert ax.get_xlabel() == "u (pixel column)" and ax.get_ylim() == (480, 0)
    np.testing.assert_allclose(ax.collections[0].get_offsets(), cam.project(table_scan.points))


def test_labelled_cloud_colours_surfaces_by_name(table_scan):
    names = [s.name for s in table_scan.truth.surfaces]
    _, ax = scene_plots.labelled_cloud(table_scan.points, table_scan.truth.labels, names)
    n_table, n_cat = table_scan.truth.counts()[[names.index("table"), names.index("cat")]]
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts == [f"table ({n_table})", f"cat ({n_cat})"]
    colours = {c.get_label(): to_hex(c.get_facecolor()[0]) for c in ax.collections}
    assert colours[texts[0]] == SURFACE_COLORS[NAMED["table"]]  # the table is the table's colour in every figure
    assert colours[texts[1]] not in (SURFACE_COLORS[NAMED["table"]], COLORS["muted"])


def test_labelled_cloud_colour_does_not_depend_on_size_rank():
    # the floor keeps its colour whether it is the largest surface or not
    rng = np.random.default_rng(0)
    p = rng.normal([0, 0, 3], 0.3, size=(60, 3))
    for labels in (np.r_[np.zeros(40, int), np.ones(20, int)], np.r_[np.zeros(20, int), np.ones(40, int)]):
        _, ax = scene_plots.labelled_cloud(p, labels, ["ceiling", "floor"])
        colours = {c.get_label().split(" (")[0]: to_hex(c.get_facecolor()[0]) for c in ax.collections}
        assert colours == {"floor": SURFACE_COLORS[NAMED["floor"]], "ceiling": SURFACE_COLORS[NAMED["ceiling"]]}


def test_labelled_cloud_greys_what_is_beyond_the_palette():
    many = len(SURFACE_COLORS) + 1
    p = np.random.default_rng(1).normal([0, 0, 3], 0.3, size=(10 * many + 3, 3))
    labels = np.r_[np.repeat(np.arange(many), 10), -1, -1, -1]
    labels[0] = 1  # s1 has 11 points, s0 9: one colour too few, so s0 is grey with the 3 unlabelled points
    _, ax = scene_plots.labelled_cloud(p, labels, [f"s{k}" for k in range(many)])
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts[:3] == ["other (12)", "s1 (11)", "s2 (10)"]
    assert len(texts) == many and to_hex(ax.collections[0].get_facecolor()[0]) == COLORS["muted"]


def test_noise_curve_draws_the_model(table_scan):
    sensor = Sensor()
    _, ax = scene_plots.noise_curve(sensor, measured=([1, 2], [0.002, 0.006]))
    assert ax.get_ylabel() == "standard deviation (mm)" and len(ax.get_lines()) == 5
    z, mm = ax.get_lines()[0].get_data()
    np.testing.assert_allclose(mm, 1e3 * (0.0012 + 0.0019 * (z - 0.4) ** 2))  # incidence 0: Nguyen's curve


def test_overview_and_surface_table(table_scan):
    names = [s.name for s in table_scan.truth.surfaces]
    _, (ax_img, ax3) = scene_plots.overview(table_scan.points, table_scan.truth.labels, names, title="cat")
    assert ax_img.get_title() == "cat: depth image" and ax3.name == "3d"
    text = str(scene_plots.surface_table(table_scan.truth))
    table = table_scan.truth.surface("table")
    assert f"{table.offset:.3f}" in text and "cat" in text
