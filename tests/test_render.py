"""The site build (docs/build.py), the refresh of stored outputs and figures (docs/refresh.py), and the
browser check (.ci/site_check.py), on tiny notebooks written here.

Expected values come from the inputs (the notebooks' own bytes, a PNG made here, the cells written
here), never from the code under test.  Each test that runs a kernel runs one small notebook.
"""

from __future__ import annotations

import base64
import importlib.util
import io
import json
import os
import re
import shutil
import sys
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_output
from PIL import Image

ROOT = Path(__file__).resolve().parent.parent


def load(name: str, path: Path):
    """Import the script at ``path`` (the site's tooling lives outside the helpers package)."""
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


build = load("site_build", ROOT / "docs" / "build.py")
refresh = load("site_refresh", ROOT / "docs" / "refresh.py")
site_check = load("site_check", ROOT / ".ci" / "site_check.py")


def png(width: int, height: int) -> bytes:
    buffer = io.BytesIO()
    Image.new("RGB", (width, height), (200, 30, 30)).save(buffer, format="PNG")
    return buffer.getvalue()


def tiny_notebook(extra=()):
    """A notebook with math, a parameters cell, a figure, a check cell, a removed plumbing cell and a glued number."""
    nb = new_notebook(cells=[
        new_markdown_cell("# Tiny $x^2$\n\nThe ratio $\\frac{a}{b}$ and\n\n$$\n\\sum_{k=0}^{N} k\n$$\n"),
        new_code_cell("N = 3", metadata={"tags": ["parameters"]}),
        new_code_cell("import matplotlib.pyplot as plt\nplt.plot([0, 1], [0, N])\nplt.title('line')\nplt.show()"),
        new_code_cell("assert N == 3\nprint('certified')", metadata={"tags": ["check"]}),
        new_code_cell("print('plumbing')", metadata={"tags": ["remove-cell"]}),
        new_code_cell("from myst_nb import glue\nglue('answer', 6 * 7, display=False)"),
        new_markdown_cell("The glued answer is {glue}`answer`."),
        *extra])
    nb.metadata["companion"] = {"summary": "A tiny notebook for the tests."}
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    return nb


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """A site built from one tiny notebook, with MPLBACKEND=Agg in the shell."""
    folder = tmp_path_factory.mktemp("nbs")
    nbformat.write(tiny_notebook(), folder / "01_tiny.ipynb")
    out = tmp_path_factory.mktemp("built") / "site"
    before = os.environ.get("MPLBACKEND")
    os.environ["MPLBACKEND"] = "Agg"
    try:
        assert build.main(["--notebooks", str(folder), "--out", str(out), "--jobs", "1"]) == 0
    finally:
        os.environ.pop("MPLBACKEND") if before is None else os.environ.__setitem__("MPLBACKEND", before)
    return folder, out


# --- the site build ------------------------------------------------------------------------------

def test_build_executes_draws_inline_under_agg_and_folds_cells(built):
    folder, out = built
    page = (out / "notebooks" / "01_tiny.html").read_text(encoding="utf-8")
    article = page[page.index('<article class="bd-article">'):]
    assert len(re.findall(r"<img\b", article)) == 1  # the figure, drawn although MPLBACKEND=Agg
    assert len(re.findall(r"<math\b", article)) == 3 and "$" not in re.sub(r"<[^>]+>", "", article)
    assert "certified" in article and "plumbing" not in page  # ran; remove-cell removed
    cells = article.split('<div class="cell ')[1:]
    assert [("<details" in c, "certified" in c) for c in cells] == [(False, False), (True, False), (True, True), (True, False)]
    assert "The glued answer is" in article and re.search(r"The glued answer is .{0,200}42", article, re.S)
    assert (out / "_sources" / "notebooks" / "01_tiny.ipynb").read_bytes() == (folder / "01_tiny.ipynb").read_bytes()
    index = (out / "index.html").read_text(encoding="utf-8")
    assert 'href="notebooks/01_tiny.html"' in index and "A tiny notebook for the tests." in index
    assert (out / "searchindex.js").is_file()
    assert not list(out.parent.glob(".site-build-*"))  # the temporary folder is gone


def test_failed_build_leaves_the_previous_site_intact(built, tmp_path, capsys):
    folder, out = built
    site = tmp_path / "site"
    shutil.copytree(out, site)
    before = {p: p.read_bytes() for p in site.rglob("*") if p.is_file()}
    bad = tmp_path / "nbs"
    bad.mkdir()
    nbformat.write(tiny_notebook([new_code_cell("1 / 0")]), bad / "01_tiny.ipynb")
    assert build.main(["--notebooks", str(bad), "--out", str(site), "--jobs", "1"]) == 1
    assert "previous site is unchanged" in capsys.readouterr().err
    assert {p: p.read_bytes() for p in site.rglob("*") if p.is_file()} == before
    assert not list(tmp_path.glob(".site-build-*"))


def test_swap_puts_the_old_site_back_when_the_new_one_cannot_be_moved_in(tmp_path):
    old = tmp_path / "site"
    old.mkdir()
    (old / "index.html").write_text("old")
    with pytest.raises(OSError):
        build.swap_in(tmp_path / "missing", old, tmp_path / "attic")
    assert (old / "index.html").read_text() == "old"


@pytest.mark.parametrize("case", ["out is a file", "no folder", "no notebooks", "read-only"])
def test_bad_build_arguments_get_one_line_before_anything_runs(tmp_path, capsys, monkeypatch, case):
    folder = tmp_path / "nbs"
    folder.mkdir()
    nbformat.write(tiny_notebook([new_code_cell("raise SystemExit('must not run')")]), folder / "01_x.ipynb")
    out = tmp_path / "site"
    if case == "out is a file":
        out.write_text("")
    elif case == "no folder":
        folder = tmp_path / "nowhere"
    elif case == "no notebooks":
        (folder / "01_x.ipynb").unlink()
    else:
        monkeypatch.setattr(build.os, "access", lambda path, mode: False)  # as for a read-only checkout
    monkeypatch.setattr(build, "sphinx", lambda *a: pytest.fail("sphinx ran"))
    assert build.main(["--notebooks", str(folder), "--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("python docs/build.py: --")
    assert {"out is a file": "is a file", "no folder": "no such folder", "no notebooks": "no .ipynb",
            "read-only": "cannot write"}[case] in err


# --- refreshing stored outputs -------------------------------------------------------------------------

def test_refresh_stores_outputs_without_timing_and_is_stable(tmp_path, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")
    path = tmp_path / "01_tiny.ipynb"
    nbformat.write(tiny_notebook(), path)
    assert refresh.main([str(path)]) == 0
    first = path.read_bytes()
    nb = nbformat.reads(first.decode(), as_version=4)
    assert [o.output_type for o in nb.cells[2].outputs] == ["display_data"]  # the figure, under Agg
    assert "image/png" in nb.cells[2].outputs[0].data
    assert not any("execution" in c.metadata for c in nb.cells)
    assert first == (nbformat.writes(nb) + "\n").encode()  # what nbformat.write would have written
    refresh.main([str(path)])
    assert path.read_bytes() == first  # nothing changed, so not a byte changed


def test_the_build_runs_the_notebooks_in_this_interpreter_whatever_other_kernels_exist(tmp_path, monkeypatch):
    """A user-level ``python3`` kernelspec from another environment must not be the one the build starts."""
    from jupyter_client.kernelspec import KernelSpecManager

    other = tmp_path / "user" / "kernels" / "python3"
    other.mkdir(parents=True)
    (other / "kernel.json").write_text(json.dumps({"argv": ["/elsewhere/bin/python", "-m", "ipykernel_launcher",
                                                            "-f", "{connection_file}"], "language": "python",
                                                   "display_name": "another environment"}))
    monkeypatch.setenv("JUPYTER_DATA_DIR", str(tmp_path / "user"))  # where a user's kernelspecs live
    monkeypatch.setenv("JUPYTER_PREFER_ENV_PATH", "0")  # as outside a virtual environment: the user's wins
    assert KernelSpecManager().get_kernel_spec("python3").argv[0] == "/elsewhere/bin/python"
    ours = build.this_interpreters_kernel(tmp_path / "ours")
    monkeypatch.setenv("JUPYTER_PATH", str(ours))
    assert KernelSpecManager().get_kernel_spec("python3").argv[0] == sys.executable


def test_stream_outputs_cut_by_the_kernel_are_stored_merged():
    """How a print reaches the notebook in pieces depends on when the kernel flushed; what is stored may not."""
    cut = [new_output("stream", name="stdout", text="scans:"), new_output("stream", name="stdout", text=" a, b\n"),
           new_output("stream", name="stderr", text="x\n"), new_output("execute_result", data={"text/plain": "1"}),
           new_output("stream", name="stdout", text="after\n")]
    merged = refresh.coalesce_streams(cut)
    assert [(o.output_type, o.get("name"), o.get("text")) for o in merged] == [
        ("stream", "stdout", "scans: a, b\n"), ("stream", "stderr", "x\n"), ("execute_result", None, None),
        ("stream", "stdout", "after\n")]


def test_a_failing_cell_names_itself_and_leaves_the_notebook_byte_identical(tmp_path, capsys):
    bad, good = tmp_path / "01_bad.ipynb", tmp_path / "02_good.ipynb"
    nbformat.write(tiny_notebook([new_code_cell("x = 1\nraise ValueError('broken on purpose')")]), bad)
    nbformat.write(new_notebook(cells=[new_code_cell("print(6 * 7)")]), good)
    original = bad.read_bytes()
    assert refresh.main([str(bad), str(good)]) == 1
    captured = capsys.readouterr()
    assert bad.read_bytes() == original
    assert f"{bad}: cell 8 ('x = 1') failed: ValueError: broken on purpose" in captured.err
    assert "refreshed (1): 02_good.ipynb" in captured.out and "not refreshed (1): 01_bad.ipynb" in captured.out
    assert nbformat.read(good, as_version=4).cells[0].outputs[0].text == "42\n"
    assert not [p for p in tmp_path.iterdir() if p.suffix == ".tmp"]


@pytest.mark.parametrize("case", ["missing", "folder", "read-only"])
def test_bad_refresh_arguments_get_one_line_before_any_notebook_runs(tmp_path, capsys, monkeypatch, case):
    good = tmp_path / "01_good.ipynb"
    nbformat.write(new_notebook(cells=[new_code_cell("print(1)")]), good)
    original = good.read_bytes()
    other = {"missing": tmp_path / "02_missing.ipynb", "folder": tmp_path, "read-only": good}[case]
    if case == "read-only":
        monkeypatch.setattr(refresh.os, "access", lambda path, mode: False)
    monkeypatch.setattr(refresh, "execute", lambda path: pytest.fail("a notebook ran"))
    assert refresh.main([str(good), str(other)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("python docs/refresh.py: ")
    assert {"missing": "no such notebook", "folder": "is a folder", "read-only": "cannot write"}[case] in err
    assert good.read_bytes() == original


def test_write_atomic_leaves_the_old_file_when_the_write_fails(tmp_path, monkeypatch):
    path = tmp_path / "n.ipynb"
    path.write_bytes(b"old")

    def full_disk(*args):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(refresh.os, "replace", full_disk)
    with pytest.raises(OSError):
        refresh.write_atomic(path, b"new and longer")
    assert path.read_bytes() == b"old" and [p.name for p in tmp_path.iterdir()] == ["n.ipynb"]


# --- the README's figures ----------------------------------------------------------------------------

def figure_notebook(sizes, figure=None):
    nb = new_notebook(cells=[new_code_cell("plt.show()", outputs=[new_output(
        "display_data", data={"image/png": base64.b64encode(png(*s)).decode(), "text/plain": "<Figure>"})])
        for s in sizes])
    if figure is not None:
        nb.metadata["companion"] = {"figure": figure}
    return nb


def test_figures_come_from_the_stored_outputs_and_unchanged_ones_are_not_rewritten(tmp_path):
    folder, figures = tmp_path / "nbs", tmp_path / "figures"
    folder.mkdir()
    figures.mkdir()
    nbformat.write(figure_notebook([(10, 10), (30, 20)], figure=2), folder / "01_a.ipynb")
    nbformat.write(figure_notebook([(40, 10)]), folder / "02_b.ipynb")
    nbformat.write(new_notebook(cells=[new_code_cell("1")]), folder / "03_none.ipynb")
    paths = refresh.notebook_paths(folder)
    assert refresh.refresh_figures(paths, figures) == [figures / "01_a.png", figures / "02_b.png"]
    assert (figures / "01_a.png").read_bytes() == png(30, 20) and (figures / "02_b.png").read_bytes() == png(40, 10)
    assert refresh.refresh_figures(paths, figures) == []


def test_a_bad_figure_number_is_refused_before_any_figure_is_written(tmp_path):
    folder, figures = tmp_path / "nbs", tmp_path / "figures"
    folder.mkdir()
    figures.mkdir()
    nbformat.write(figure_notebook([(10, 10)]), folder / "01_a.ipynb")
    nbformat.write(figure_notebook([(10, 10)], figure=3), folder / "02_b.ipynb")
    with pytest.raises(refresh.Refused, match=r"02_b.ipynb: metadata companion.figure = 3, expected 1 to 1"):
        refresh.refresh_figures(refresh.notebook_paths(folder), figures)
    assert list(figures.iterdir()) == []


# --- the browser check itself (only where Debian's chromium and chromedriver are installed) -------------

needs_chromium = pytest.mark.skipif(not (site_check.CHROMIUM.exists() and site_check.CHROMEDRIVER.exists()),
                                    reason="needs /usr/bin/chromium and /usr/bin/chromedriver")


@needs_chromium
def test_site_check_passes_the_built_site_and_catches_each_fault(built, tmp_path):
    _, out = built
    site = tmp_path / "site"
    shutil.copytree(out, site)
    good = {r.page: r.problems for r in site_check.check_site(site, {"ratio": "01_"})}
    assert good == {"index.html": (), "notebooks/01_tiny.html": (), "search.html": (), "(from file://)": ()}
    page = site / "notebooks" / "01_tiny.html"
    text = page.read_text(encoding="utf-8")
    text = text.replace("<p>The ratio", "<p>Raw $y^2$ and \\frac{c}{d}. The ratio", 1)
    text = re.sub(r'src="(\.\./_images/[^"]+)"', 'src="../_images/missing.png"', text, count=1)
    text = re.sub(r'(<a [^>]*href=")\.\./index\.html"', r'\1../gone.html"', text, count=1)
    text = text.replace("</head>", '<link rel="stylesheet" href="http://cdn.example.org/x.css"><style>@font-face '
                        '{font-family: Gone; src: url(fonts/gone.otf)} p {font-family: Gone}</style></head>')
    page.write_text(text, encoding="utf-8")
    empty = {"alltitles": {}, "docnames": [], "envversion": {}, "filenames": [], "indexentries": {}, "objects": {},
             "objnames": {}, "objtypes": {}, "terms": {}, "titles": [], "titleterms": {}}
    (site / "searchindex.js").write_text(f"Search.setIndex({json.dumps(empty)})", encoding="utf-8")  # finds nothing
    bad = {r.page: " | ".join(r.problems) for r in site_check.check_site(site, {"ratio": "01_"})}
    page_faults = bad["notebooks/01_tiny.html"]
    assert "raw TeX" in page_faults and "\\frac" in page_faults
    assert "images that did not load" in page_faults
    assert "broken link: gone.html" in page_faults
    assert "resources from outside the site" in page_faults
    assert "fonts that did not load: ['Gone']" in page_faults
    assert "searching 'ratio' does not list" in bad["(from file://)"]
    assert (site / "screenshots" / "notebooks__01_tiny.png").read_bytes()[:4] == b"\x89PNG"
