"""The site (docs/conf.py and its extension, built by sphinx-build from stored outputs), the refresh of
stored outputs and figures (docs/refresh.py), and the browser check (.ci/site_check.py), on tiny notebooks
written here.  Expected values come from the inputs written here, never from the code under test; only the
refresh tests start a kernel, one small notebook each.
"""

from __future__ import annotations

import base64
import importlib.util
import io
import re
import shutil
import stat
import sys
from pathlib import Path

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_output
from PIL import Image
from rejections import rejects
from sphinx.cmd.build import build_main

from helpers.display import table

ROOT = Path(__file__).resolve().parent.parent


def load(name: str, path: Path):
    """Import the script at ``path`` (the site's tooling lives outside the helpers package)."""
    spec = importlib.util.spec_from_file_location(name, path)
    module = sys.modules[name] = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


refresh = load("site_refresh", ROOT / "docs" / "refresh.py")
site_check = load("site_check", ROOT / ".ci" / "site_check.py")


def png(width: int = 40, height: int = 30) -> str:
    buffer = io.BytesIO()
    Image.new("RGB", (width, height), (200, 30, 30)).save(buffer, format="PNG")
    return base64.b64encode(buffer.getvalue()).decode()


def stored_notebook() -> nbformat.NotebookNode:
    """A notebook with stored outputs that its code would not give (so a page showing them was not executed),
    math in the title and text, a figure, a Markdown table holding math, a check cell and a removed cell."""
    def code(source, outputs=(), tags=()):
        cell = new_code_cell(source, metadata={"tags": list(tags)} if tags else {}, execution_count=1)
        cell.outputs = list(outputs)
        return cell
    answers = table(["part", "ours"], [("(a) <T_6>", "x**(2*j + 1)"), ("(c)", "$|e| \\le \\beta x$")])
    return new_notebook(cells=[
        new_markdown_cell("# Tiny $\\cos n\\theta$\n\nThe ratio $\\frac{a}{b}$ and\n\n$$\n\\begin{aligned} a &= b \\\\ c &= d \\end{aligned}\n$$\n"),
        code("N = 3", tags=["parameters"]),
        code("print(N)", [new_output("stream", name="stdout", text="stored 42\n")]),
        code("plot()", [new_output("display_data", {"image/png": png(), "text/plain": "<Figure size 40x30 with 1 Axes>"})]),
        code("answers()", [new_output("execute_result", {"text/markdown": answers._repr_markdown_(),
                                                          "text/plain": str(answers)}, execution_count=1)]),
        code("certify()", [new_output("stream", name="stdout", text="certified\n")], tags=["check"]),
        code("plumbing()", [new_output("stream", name="stdout", text="plumbing\n")], tags=["remove-cell"]),
    ], metadata={"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}})


def site_source(folder: Path, notebook: nbformat.NotebookNode) -> Path:
    """The site's configuration (docs/conf.py, _ext, _static, and practice.py, which the extension runs) with
    ``notebook`` as its one page."""
    for name in ("conf.py", "_ext", "_static", "practice.py"):
        (shutil.copytree if (ROOT / "docs" / name).is_dir() else shutil.copy)(ROOT / "docs" / name, folder / name)
    (folder / "index.md").write_text("# Tiny site\n\n```{toctree}\n:glob:\n\nnotebooks/*\n```\n", encoding="utf-8")
    (folder / "notebooks").mkdir()
    nbformat.write(notebook, folder / "notebooks" / "01_tiny.ipynb")
    return folder


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Path:
    source = site_source(tmp_path_factory.mktemp("docs"), stored_notebook())
    out = tmp_path_factory.mktemp("site")
    assert build_main(["-W", "-q", "-E", str(source), str(out)]) == 0
    return out


def test_the_site_shows_the_stored_outputs_math_as_mathml_and_folds_cells(built):
    page = (built / "notebooks" / "01_tiny.html").read_text(encoding="utf-8")
    article = page[page.index('<article class="bd-article">'):]
    assert "stored 42" in article  # the stored output: the notebook was not executed
    assert len(re.findall(r"<math\b", article)) == 4 and "<mtable" in article  # title, ratio, aligned, table cell
    assert "$" not in re.sub(r"<[^>]+>", "", article) and "\\frac" not in article
    assert re.search(r"<td[^>]*>\s*(<p>)?<math\b", article)  # the Markdown table's cell holds MathML
    assert "&lt;T_6&gt;" in article and "x**(2*j + 1)" in article  # its text as written, not emphasis
    assert "plumbing" not in page and len(re.findall(r"<img\b", article)) == 1
    cells = article.split('<div class="cell ')[1:]
    assert [("<details" in c, "hide-output" in c or "above-output" in c) for c in cells[:1]] == [(False, False)]
    assert all("<details" in c for c in cells[1:])  # every other code cell folded (the check cell whole)
    assert "<title>Tiny cos n θ" in page and "<h1>Tiny cos n θ</h1>" in page  # no TeX where markup cannot go


def test_math_that_cannot_be_typeset_fails_the_build(tmp_path, capsys):
    notebook = stored_notebook()
    notebook.cells.append(new_markdown_cell("Broken $\\notacommand{x}$ here."))
    (tmp_path / "docs").mkdir()
    source = site_source(tmp_path / "docs", notebook)
    assert build_main(["-W", "-q", "-E", str(source), str(tmp_path / "site")]) != 0
    assert "\\notacommand not supported" in capsys.readouterr().err


def test_refresh_stores_outputs_without_timing_keeps_the_mode_and_is_stable(tmp_path):
    path = tmp_path / "01_run.ipynb"
    nbformat.write(new_notebook(cells=[new_code_cell("for k in range(3):\n    print(k)")]), path)
    path.chmod(0o640)
    assert refresh.main([str(path)]) == 0
    first = path.read_bytes()
    cell = nbformat.reads(first.decode(), as_version=4).cells[0]
    assert [o.text for o in cell.outputs] == ["0\n1\n2\n"] and "execution" not in cell.metadata
    assert stat.S_IMODE(path.stat().st_mode) == 0o640
    assert refresh.main([str(path)]) == 0 and path.read_bytes() == first


def test_a_failing_cell_or_an_unreadable_notebook_is_left_alone_and_the_run_goes_on(tmp_path, capsys):
    failing, conflict = tmp_path / "01_fails.ipynb", tmp_path / "02_conflict.ipynb"
    nbformat.write(new_notebook(cells=[new_code_cell("x = 1"), new_code_cell("1 / 0")]), failing)
    conflict.write_text('{"cells": [\n<<<<<<< HEAD\n', encoding="utf-8")
    before = failing.read_bytes(), conflict.read_bytes()
    assert refresh.main([str(conflict), str(failing)]) == 1
    assert (failing.read_bytes(), conflict.read_bytes()) == before
    out = capsys.readouterr().out
    assert f"{conflict}: not a readable notebook (NotJSONError" in out
    assert f"{failing}: cell 2 failed: ZeroDivisionError" in out


def test_figures_come_from_the_stored_outputs_and_a_bad_number_is_refused_before_any_write(tmp_path):
    notebook = stored_notebook()
    notebook.cells.append(new_code_cell("plot()", execution_count=2))
    notebook.cells[-1].outputs = [new_output("display_data", {"image/png": png(8, 6)})]
    notebook.metadata["companion"] = {"figure": 2}
    path, figures = tmp_path / "01_tiny.ipynb", tmp_path / "figures"
    figures.mkdir()
    nbformat.write(notebook, path)
    assert refresh.refresh_figures([path], figures) == [figures / "01_tiny.png"]
    assert Image.open(figures / "01_tiny.png").size == (8, 6)
    assert refresh.refresh_figures([path], figures) == []  # unchanged: not rewritten
    notebook.metadata["companion"] = {"figure": 3}
    nbformat.write(notebook, path)
    (figures / "01_tiny.png").unlink()
    rejects(lambda: refresh.refresh_figures([path], figures), ValueError, f"{path}: metadata companion.figure = 3")
    assert not list(figures.iterdir())


@pytest.mark.skipif(not (site_check.CHROMIUM.exists() and site_check.CHROMEDRIVER.exists()), reason="no Chromium")
def test_site_check_passes_the_built_page_and_catches_each_fault_in_a_spoiled_copy(built, tmp_path):
    site = tmp_path / "site"
    shutil.copytree(built, site)
    text = (site / "notebooks" / "01_tiny.html").read_text(encoding="utf-8")
    text = text.replace("<p>The ratio", "<p>Raw $y^2$ and \\frac{c}{d}. The ratio", 1)
    text = re.sub(r'src="(\.\./_images/[^"]+)"', 'src="../_images/missing.png"', text, count=1)
    text = re.sub(r'(<a [^>]*href=")\.\./index\.html"', r'\1../gone.html"', text, count=1)
    text = text.replace("</head>", '<link rel="stylesheet" href="http://cdn.example.org/x.css"></head>')
    text = text.replace("<p>Raw", '<table style="width: 5000px; max-width: none"><tr><td>wide</td></tr></table><p>Raw', 1)
    (site / "notebooks" / "02_spoiled.html").write_text(text, encoding="utf-8")
    (site / "searchindex.js").write_text('Search.setIndex({"docnames": [], "filenames": [], "titles": [], '
                                         '"terms": {}, "titleterms": {}, "alltitles": {}, "indexentries": {}, '
                                         '"objects": {}, "objnames": {}, "objtypes": {}, "envversion": {}})')
    found = {name: " | ".join(problems) for name, problems in site_check.check_site(site, {"ratio": "01_"}).items()}
    assert found["index.html"] == found["notebooks/01_tiny.html"] == ""  # the page as built passes
    for fault in ("raw TeX", "\\frac", "images that did not load", "broken link:", "gone.html",
                  "fetched from outside the site", "wider than its column: ['TABLE wide"):
        assert fault in found["notebooks/02_spoiled.html"], fault
    assert "searching 'ratio' does not list 01_" in found["search.html"]
    assert (site / "screenshots" / "notebooks__01_tiny.png").read_bytes()[:4] == b"\x89PNG"
