import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from helpers import plotting


def test_figure_single_and_grid():
    before = dict(matplotlib.rcParams)
    fig, _ = plotting.figure()
    assert tuple(fig.get_size_inches()) == plotting.SIZE
    _, axes = plotting.figure(2, 2)
    assert len(axes) == 4
    assert dict(matplotlib.rcParams) == before  # no global state changed


def test_label_sets_everything_and_legend():
    fig, ax = plotting.figure()
    ax.plot([0, 1], [0, 1], label="line")
    plotting.label(ax, "T", "x (m)", "y (m)")
    assert (ax.get_title(), ax.get_xlabel(), ax.get_ylabel()) == ("T", "x (m)", "y (m)")
    assert ax.get_legend() is not None
    plt.close(fig)


def test_surface_colors_fixed_by_name_and_distinct():
    names = ["box", "ceiling", "cat", "floor", "left wall"]
    colours = plotting.surface_colors(names)
    assert colours[1] == plotting.SURFACE_COLORS[plotting.NAMED["ceiling"]]
    assert colours[3] == plotting.SURFACE_COLORS[plotting.NAMED["floor"]]
    assert len(set(colours)) == len(names)  # unnamed surfaces avoid the named ones' colours
    assert plotting.surface_colors(["ceiling"]) == [colours[1]]  # the same in every figure


def test_curve_colors_are_the_roles_then_distinct_extras():
    colors = plotting.CURVE_COLORS
    assert colors[:6] == [plotting.COLORS[k] for k in ("data", "fit", "alt", "extra", "accent", "muted")]
    assert len(colors) == 8 and len(set(colors)) == 8
    assert all(matplotlib.colors.is_color_like(c) for c in colors)


def test_more_unnamed_surfaces_than_colours_reuse_the_free_colours():
    """Past the palette, surface_colors ended in a bare StopIteration; now the free colours come round again."""
    names = ["floor"] + [f"patch {k}" for k in range(12)]
    colours = plotting.surface_colors(names)
    assert len(colours) == 13 and colours[0] == plotting.SURFACE_COLORS[0]
    assert plotting.SURFACE_COLORS[0] not in colours[1:] and colours[1] == colours[1 + len(set(colours[1:]))]
