"""Tests for helpers.plane_plots: the figures contain what they claim, in the shared colours."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.colors import to_hex  # noqa: E402

from helpers import plane_plots  # noqa: E402
from helpers.planes import Plane  # noqa: E402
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
    fig = plane_plots.cloud_3d(pts, masks, ["wall", "floor"], planes, title="T")
    ax = fig.axes[0]
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels == ["other points", "wall (200 points)", "floor (100 points)"]
    colours = [to_hex(c.get_facecolor()[0], keep_alpha=False) for c in ax.collections[:1] + ax.collections[1::2]]
    assert colours[1:] == [SURFACE_COLORS[1], SURFACE_COLORS[0]]  # "floor" by name, "wall" the first free one
    assert plane_plots.surface_colors(["box", "ceiling", "cat", "table"]) == [SURFACE_COLORS[k] for k in (2, 1, 3, 0)]
    assert len(ax.collections) == 1 + 2 * 2  # rest, then points and a translucent plane per surface
    assert ax.get_title() == "T" and "(m)" in ax.get_xlabel()
    fig = plane_plots.cloud_3d(pts, masks, ["wall", "floor"], title="T", emphasise_others=True)
    assert to_hex(fig.axes[0].collections[0].get_facecolor()[0], keep_alpha=False) == COLORS["accent"]
    plt.close("all")


def test_plane_patch_lies_on_the_plane(scene):
    pts, masks, planes = scene
    x, z, minus_y = plane_plots._patch(planes[1], pts[masks[1]])
    assert np.allclose(x, -1.0)  # the wall x = -1 ...
    assert minus_y.min() == pytest.approx(-pts[masks[1], 1].max()) and z.max() == pytest.approx(pts[masks[1], 2].max())


def test_projections_and_histogram(scene):
    pts, masks, _ = scene
    fig = plane_plots.projections(pts, masks, ["floor", "wall"], title="T")
    assert len(fig.axes) == 2 and fig.axes[0].get_title() == "T, seen from above"
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["floor", "wall", "other points"]
    fig2 = plane_plots.residual_histogram(np.linspace(-0.01, 0.01, 100), title="H", sigma=0.004)
    ax = fig2.axes[0]
    assert ax.get_xlabel() == "signed distance (mm)" and len(ax.lines) == 1
    assert sum(p.get_height() for p in ax.patches) == 100
    plt.close("all")


def test_plots_reject_bad_input(scene):
    pts, masks, planes = scene
    with pytest.raises(ValueError, match="masks"):
        plane_plots.cloud_3d(pts, [np.ones(3, bool)], ["a"], title="T")
    with pytest.raises(ValueError, match="names"):
        plane_plots.projections(pts, masks, ["a"], title="T")
    with pytest.raises(ValueError, match="planes"):
        plane_plots.cloud_3d(pts, masks, ["a", "b"], planes[:1], title="T")
    with pytest.raises(ValueError, match="residuals"):
        plane_plots.residual_histogram([np.nan, 1.0], title="H")
    with pytest.raises(ValueError, match="sigma"):
        plane_plots.residual_histogram([0.0, 1.0], title="H", sigma=0)
    with pytest.raises(ValueError, match="masks"):
        plane_plots.cloud_3d(pts, [masks[0]] * 9, list("abcdefghi"), title="T")
