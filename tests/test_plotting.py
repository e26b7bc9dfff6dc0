import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from helpers import plotting  # noqa: E402


def test_figure_single_and_grid():
    before = dict(matplotlib.rcParams)
    fig, ax = plotting.figure()
    assert tuple(fig.get_size_inches()) == plotting.SIZE
    fig2, axes = plotting.figure(2, 2)
    assert len(axes) == 4
    assert dict(matplotlib.rcParams) == before  # no global state changed
    plt.close("all")


def test_label_sets_everything_and_legend():
    fig, ax = plotting.figure()
    ax.plot([0, 1], [0, 1], label="line")
    plotting.label(ax, "T", "x (m)", "y (m)")
    assert (ax.get_title(), ax.get_xlabel(), ax.get_ylabel()) == ("T", "x (m)", "y (m)")
    assert ax.get_legend() is not None
    plt.close(fig)


def test_figure_rejects_bad_grid():
    with pytest.raises(ValueError, match="ncols"):
        plotting.figure(0)


def test_surface_colors_fixed_by_name_and_distinct():
    names = ["box", "ceiling", "cat", "floor", "left wall"]
    colours = plotting.surface_colors(names)
    assert colours[1] == plotting.SURFACE_COLORS[plotting.NAMED["ceiling"]]
    assert colours[3] == plotting.SURFACE_COLORS[plotting.NAMED["floor"]]
    assert len(set(colours)) == len(names)  # unnamed surfaces avoid the named ones' colours
    assert plotting.surface_colors(["ceiling"]) == [colours[1]]  # the same in every figure


def test_surface_colors_rejects_too_many():
    with pytest.raises(ValueError, match="names"):
        plotting.surface_colors([f"s{i}" for i in range(len(plotting.SURFACE_COLORS) + 1)])


def test_curve_colors_are_the_roles_then_distinct_extras():
    colors = plotting.CURVE_COLORS
    assert colors[:6] == [plotting.COLORS[k] for k in ("data", "fit", "alt", "extra", "accent", "muted")]
    assert len(colors) == 8 and len(set(colors)) == 8
    assert all(matplotlib.colors.is_color_like(c) for c in colors)


def _run_in_kernel(source: str, env: dict) -> list[dict]:
    """Outputs of one code cell executed in a fresh IPython kernel started with the environment ``env``."""
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(source)])
    NotebookClient(nb, timeout=120, kernel_name="python3").execute(env=env)
    return nb.cells[0].outputs


def test_figures_are_drawn_inline_in_a_kernel_started_with_MPLBACKEND_Agg():
    import os

    env = {**os.environ, "MPLBACKEND": "Agg"}  # a headless shell's setting, inherited by the kernel
    outputs = _run_in_kernel("import matplotlib.pyplot as plt\nfrom helpers import plotting\n"
                             "fig, ax = plotting.figure()\nax.plot([0, 1], [0, 1])\nplt.show()", env)
    assert any("image/png" in o.get("data", {}) for o in outputs), outputs


def test_draw_inline_in_kernel_does_nothing_outside_a_kernel():
    assert plotting.draw_inline_in_kernel() is False
    assert matplotlib.get_backend().lower() == "agg"
