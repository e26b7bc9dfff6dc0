"""Tests of the site builder (helpers.render, helpers.site) on tiny synthetic notebooks.

Nothing here starts a kernel or a browser: pages are built from stored outputs (``run=False``).
Expected values come from the inputs (a PNG made here, formulas counted in the source), from an
XML parser, or from Pillow, never from the code under test.
"""

from __future__ import annotations

import base64
import io
import re
from xml.etree import ElementTree

import nbformat
import pytest
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook, new_output
from PIL import Image

from helpers import browser_check, render
from helpers.site import (github_math_problems, index_document, latex_output_html, markdown_html,
                          notebook_page, page_document, plain_title, raw_tex, typeset_html, visible_text)

def png(width: int, height: int, color=(200, 30, 30)) -> bytes:
    buffer = io.BytesIO()
    Image.new("RGB", (width, height), color).save(buffer, format="PNG")
    return buffer.getvalue()


def image_output(data: bytes):
    return new_output("display_data", data={"image/png": base64.b64encode(data).decode(),
                                            "text/plain": "<Figure size 640x480 with 1 Axes>"})


def notebook(title="Approximating $\\sinh x$", summary="Best lines for sinh.", figures=((320, 200),), meta=None):
    cells = [new_markdown_cell(f"# {title}\n\nThe error $\\|f - p\\|_\\infty$ and\n\n$$\n\\frac{{a}}{{b}}\n$$\n"),
             new_code_cell("print('<b> & 1')", outputs=[new_output("stream", name="stdout", text="<b> & 1\n")])]
    for w, h in figures:
        cells.append(new_code_cell("plt.show()", outputs=[image_output(png(w, h))]))
    cells.append(new_code_cell("table(...)", outputs=[new_output(
        "execute_result", data={"text/html": "<table><tr><th>$L_\\infty$ error</th></tr></table>",
                                "text/plain": "L_inf"}, execution_count=4)]))
    nb = new_notebook(cells=cells)
    nb.metadata["companion"] = {"summary": summary, **(meta or {})}
    return nb


def math_elements(fragment: str) -> list[ElementTree.Element]:
    """The <math> elements of an HTML fragment, parsed by an XML parser (they must be well formed)."""
    return [ElementTree.fromstring(m) for m in re.findall(r"<math\b.*?</math>", fragment, re.S)]


# --- markdown, HTML and LaTeX outputs ---------------------------------------------------------

def test_markdown_inline_and_display_math_are_counted_and_typeset():
    source = "Let $a_1 = b_1$ and $c$.\n\n$$\n\\sum_{k=0}^{n} k\n$$\n\nCode `$x$` stays."
    r = markdown_html(source)
    maths = math_elements(r.html)
    assert r.formulas == 3 == len(maths)
    assert [m.get("display") for m in maths] == ["inline", "inline", "block"]
    assert "<em>" not in r.html  # the underscores of a_1 ... b_1 are not emphasis
    assert "<code>$x$</code>" in r.html


def test_inline_math_may_continue_over_a_line_break():
    r = markdown_html("and $a +\nb$ on $(5, 10]$ — costs 5 and $6 here")
    assert r.formulas == 2
    assert "".join(math_elements(r.html)[0].itertext()) == "a+b"


def test_display_math_inside_a_paragraph_keeps_the_paragraph_valid():
    r = markdown_html("Before $$x^2$$ after.")
    assert "<div" not in r.html and r.formulas == 1


def test_links_to_sibling_notebooks_point_at_their_pages():
    r = markdown_html("[see](02_identifying.ipynb#part-b) and [web](https://example.org/a.ipynb)")
    assert 'href="02_identifying.html#part-b"' in r.html
    assert 'href="https://example.org/a.ipynb"' in r.html


def test_headings_get_anchors():
    assert '<h2 id="a-deriving-t-n">' in markdown_html("## (a) Deriving T_n").html


def test_math_in_html_outputs_is_typeset_but_not_inside_pre():
    r = typeset_html("<table><tr><th>$L_\\infty$ &amp; $x &lt; 1$</th></tr></table><pre>$y$</pre>")
    assert r.formulas == 2
    maths = math_elements(r.html)
    assert "<" in "".join(maths[1].itertext())  # &lt; was unescaped before typesetting
    assert "<pre>$y$</pre>" in r.html


@pytest.mark.parametrize("latex", ["$$ x^2 $$", "$\\displaystyle \\frac{1}{2}$", "\\[ y \\]",
                                   "\\begin{align*} a &= b \\end{align*}"])
def test_latex_outputs_are_one_displayed_formula(latex):
    r = latex_output_html(latex)
    assert r.formulas == 1
    assert [m.get("display") for m in math_elements(r.html)] == ["block"]


@pytest.mark.parametrize("title, plain", [
    ("Approximating $\\sinh x$ on $[-2, 2]$", "Approximating sinh x on [−2, 2]"),
    ("Polynomials from $\\cos n\\theta$", "Polynomials from cos nθ"),
    ("Deriving $T_n$ and $x^2$, $T_{n+1}$, $x^{p}$", "Deriving Tₙ and x², Tₙ₊₁, x^p"),
    ("$\\frac{1}{2}$ and $\\sqrt{2}$", "1/2 and √2"),
    ("No math", "No math")])
def test_plain_title_turns_the_tex_into_text(title, plain):
    assert plain_title(title) == plain


# --- pages and the index ----------------------------------------------------------------------

def test_notebook_page_collects_title_summary_figures_and_formulas():
    page = notebook_page(notebook(figures=((320, 200), (90, 60))), "01_sinh")
    assert page.title == "Approximating $\\sinh x$" and page.summary == "Best lines for sinh."
    assert [f.name for f in page.figures] == ["01_sinh-1.png", "01_sinh-2.png"]
    assert page.figures[1].png == png(90, 60)
    assert page.cover == 0 and page.thumbnail == "thumbs/01_sinh.png"
    assert 'src="figures/01_sinh-2.png" width="90" height="60"' in page.body
    # $\sinh x$, $\|f - p\|_\infty$, \frac{a}{b}, $L_\infty$: four formulas, all in the body
    assert page.formulas == 4 == len(math_elements(page.body))
    assert "&lt;b&gt; &amp; 1" in page.body  # stream text escaped
    assert page.body.count('<details class="code">') == 4  # every code cell folded


def test_repeated_headings_get_unique_anchors():
    nb = notebook()
    nb.cells += [new_markdown_cell("## Check"), new_markdown_cell("## Check\n\n### Check")]
    ids = re.findall(r'<h[1-6] id="([^"]+)"', notebook_page(nb, "nb").body)
    assert ids[-3:] == ["check", "check-2", "check-3"] and len(set(ids)) == len(ids)


def test_cover_figure_from_metadata():
    page = notebook_page(notebook(figures=((10, 10), (20, 10)), meta={"figure": 2}), "nb")
    assert page.cover == 1


@pytest.mark.parametrize("cover", [0, 3, "1", True, 1.0])
def test_bad_cover_figure_is_rejected(cover):
    with pytest.raises(ValueError, match="companion.figure"):
        notebook_page(notebook(figures=((10, 10), (20, 10)), meta={"figure": cover}), "nb")


def test_untypesettable_math_names_the_cell():
    nb = notebook()
    nb.cells.append(new_markdown_cell("An unknown command $\\foo x$."))
    with pytest.raises(ValueError, match=r"nb cell 5: tex: \\foo not supported"):
        notebook_page(nb, "nb")


@pytest.mark.parametrize("slug", ["", "a b", "../x", "..", None])
def test_bad_slug_is_rejected(slug):
    with pytest.raises(ValueError, match="slug"):
        notebook_page(notebook(), slug)


def test_notebook_without_figures_has_no_cover():
    page = notebook_page(notebook(figures=()), "plain")
    assert page.cover is None and page.thumbnail is None and page.figures == ()


def test_page_document_navigation_and_math_count():
    pages = [notebook_page(notebook(title=f"Part {k}"), f"0{k}_part") for k in range(3)]
    doc = page_document(pages[1], pages[0], pages[2], "Companion")
    assert doc.count('href="index.html"') == 2  # "Index", in the top and bottom bars
    assert 'rel="prev" href="00_part.html"' in doc and 'rel="next" href="02_part.html"' in doc
    meta = int(re.search(r'name="companion-formulas" content="(\d+)"', doc).group(1))
    assert meta == doc.count("<math ")
    assert raw_tex(visible_text(doc)) == []
    first = page_document(pages[0], None, pages[1], "Companion")
    assert 'rel="prev"' not in first


def test_index_has_one_card_per_page_in_order():
    pages = [notebook_page(notebook(title=f"Part {k}", summary=f"Summary {k} with $x^{k}$"), f"0{k}_p")
             for k in (2, 0, 1)]
    doc = index_document(pages, "The companion", "What it *is*.")
    assert re.findall(r'<li class="card"><a href="([^"]+)"', doc) == ["02_p.html", "00_p.html", "01_p.html"]
    assert doc.count('src="thumbs/') == 3 and "<em>is</em>" in doc
    assert int(re.search(r'companion-formulas" content="(\d+)"', doc).group(1)) == doc.count("<math ") == 3
    assert raw_tex(visible_text(doc)) == []


# --- the raw-TeX and GitHub checks -----------------------------------------------------------

@pytest.mark.parametrize("text", ["see $$x$$", "a $x^2$ b", "the \\frac{1}{2}", "\\(x\\)", "a_{k}", "x^{2}"])
def test_raw_tex_is_found(text):
    assert raw_tex(text)


@pytest.mark.parametrize("text", ["costs 5 dollars", "x = 3, y < 4", "L∞ error 0.4264", ""])
def test_prose_is_not_raw_tex(text):
    assert raw_tex(text) == []


def test_visible_text_skips_code_math_and_head():
    doc = ("<html><head><title>$t$</title></head><body><p>prose</p><pre>$a$</pre><code>\\b</code>"
           "<math><mi>\\c</mi></math><p>more</p></body></html>")
    assert visible_text(doc).split() == ["prose", "more"]


def test_github_math_problems():
    assert github_math_problems("text\n\n$$\nx\n$$\n\nand $y$.") == []
    problems = github_math_problems("a $$x$$ b\n\\newcommand{\\R}{x}\n\\(z\\)\nthe $y +\nz$ and `$` and \\$5")
    assert [p.split(":")[0] for p in problems] == ["line 1", "line 2", "line 3", "line 4", "line 5"]
    assert "runs over the end of the line" in problems[-1]


# --- the whole build, from stored outputs --------------------------------------------------------

def folder_with_markdown(folder, name, markdown):
    """A folder holding one notebook ``name`` (the test notebook plus a markdown cell ``markdown``)."""
    folder.mkdir()
    nb = notebook()
    nb.cells.append(new_markdown_cell(markdown))
    nbformat.write(nb, folder / name)
    return folder


def write_notebooks(folder, count=2):
    folder.mkdir()
    for k in range(count):
        nbformat.write(notebook(title=f"Part {k}", figures=((800, 480),)), folder / f"0{k}_part.ipynb")
    return folder


def test_build_site_writes_pages_figures_thumbnails_and_readme_figures(tmp_path):
    paths = render.notebook_paths(write_notebooks(tmp_path / "nbs"))
    out, figures = tmp_path / "site", tmp_path / "docs"
    index = render.build_site(out, paths, figures, run=False)
    assert index == out / "index.html"
    for name in ["00_part.html", "01_part.html", "style.css", "figures/00_part-1.png", "fonts/STIXMath-Regular.otf"]:
        assert (out / name).is_file(), name
    assert ".highlight" in (out / "style.css").read_text()
    with Image.open(out / "thumbs/01_part.png") as thumb:
        assert thumb.width == render.THUMB_WIDTH and thumb.height == round(480 * render.THUMB_WIDTH / 800)
    assert (figures / "00_part.png").read_bytes() == png(800, 480)
    before = (figures / "00_part.png").stat().st_mtime_ns
    render.build_site(out, paths, figures, run=False)  # unchanged figures are not rewritten
    assert (figures / "00_part.png").stat().st_mtime_ns == before


def test_build_site_refuses_raw_tex(tmp_path):
    folder = folder_with_markdown(tmp_path / "nbs", "00_bad.ipynb", "A formula with a space: $ x $ is left raw.")
    site = tmp_path / "site"
    (site / "figures").mkdir(parents=True)
    (site / "figures" / "old.png").write_bytes(b"an earlier build")
    with pytest.raises(ValueError, match="00_bad.html: TeX left untypeset"):
        render.build_site(site, render.notebook_paths(folder), run=False)
    assert (site / "figures" / "old.png").is_file()  # a failed build leaves the previous site alone


def test_cli_reports_a_bad_page_and_fails(tmp_path, capsys):
    folder = folder_with_markdown(tmp_path / "nbs", "00_bad.ipynb", "Unknown $\\foo$.")
    assert render.main(["--notebooks", str(folder), "--out", str(tmp_path / "site"), "--stored"]) == 1
    assert "00_bad cell 5" in capsys.readouterr().err


def test_build_site_needs_notebooks(tmp_path):
    with pytest.raises(ValueError, match="paths"):
        render.build_site(tmp_path / "site", [], run=False)


def test_build_site_needs_a_kernel(tmp_path):
    with pytest.raises(ValueError, match="jobs"):
        render.build_site(tmp_path / "site", render.notebook_paths(write_notebooks(tmp_path / "nbs")), jobs=0)


def test_notebook_paths_missing_folder(tmp_path):
    with pytest.raises(FileNotFoundError, match="notebook folder"):
        render.notebook_paths(tmp_path / "nowhere")


def test_cli_renders_another_folder_without_touching_readme_figures(tmp_path, capsys):
    folder = write_notebooks(tmp_path / "nbs", count=1)
    assert render.main(["--notebooks", str(folder), "--out", str(tmp_path / "site"), "--stored"]) == 0
    assert (tmp_path / "site" / "00_part.html").is_file()
    assert "README figures" not in capsys.readouterr().out


def test_math_github_may_not_render_is_reported_per_cell(tmp_path, capsys):
    folder = folder_with_markdown(tmp_path / "nbs", "00_warn.ipynb", "Fine $x$.\n\nInline display $$y$$ here.")
    assert render.check_math([folder / "00_warn.ipynb"]) == [
        "00_warn.ipynb cell 5 line 3: `$$` not on a line of its own"]
    assert render.main(["--notebooks", str(folder), "--out", str(tmp_path / "site"), "--stored"]) == 0
    assert "warning: 00_warn.ipynb cell 5 line 3" in capsys.readouterr().err


def test_site_intro_reads_the_readme(tmp_path):
    readme = tmp_path / "README.md"
    readme.write_text("# The title\n\nFirst paragraph,\nstill first.\n\nSecond.\n", encoding="utf-8")
    assert render.site_intro(readme) == render.Intro("The title", "First paragraph,\nstill first.")
    assert render.site_intro(tmp_path / "missing.md") == render.Intro(render.DEFAULT_TITLE, "")


# --- the browser check itself (only where Debian's chromium and chromedriver are installed) -----

needs_chromium = pytest.mark.skipif(not (browser_check.CHROMIUM.exists() and browser_check.CHROMEDRIVER.exists()),
                                    reason="needs /usr/bin/chromium and /usr/bin/chromedriver")


@needs_chromium
def test_browser_check_passes_a_built_page_and_catches_each_fault(tmp_path):
    paths = render.notebook_paths(write_notebooks(tmp_path / "nbs"))
    site = tmp_path / "site"
    render.build_site(site, paths, run=False)
    # one browser session: 00_part stays as built (must pass), 01_part gets one of each fault
    page = site / "01_part.html"
    text = page.read_text(encoding="utf-8")
    text = text.replace("<p>The error", "<p>Raw $x^2$ and \\frac{a}{b}. The error", 1)
    text = text.replace("figures/01_part-1.png", "figures/missing.png")
    text = text.replace('rel="prev" href="00_part.html"', 'rel="prev" href="gone.html"')
    text = text.replace("</head>", '<link rel="stylesheet" href="http://cdn.example.org/x.css"><style>@font-face '
                        '{font-family: Gone; src: url(fonts/gone.otf)} p {font-family: Gone}</style></head>')
    page.write_text(text, encoding="utf-8")
    (site / "02_orphan.html").write_text((site / "00_part.html").read_text(encoding="utf-8"), encoding="utf-8")
    bad = {r.page: " | ".join(r.problems) for r in browser_check.check_site(site)}
    assert "raw TeX" in bad["01_part.html"] and "\\frac" in bad["01_part.html"]
    assert "images that did not load" in bad["01_part.html"]
    assert "broken link: gone.html" in bad["01_part.html"]
    assert "resources from outside the site" in bad["01_part.html"]
    assert "fonts that did not load: ['Gone']" in bad["01_part.html"]
    assert "pages not linked from the index: ['02_orphan.html']" in bad["index.html"]
    assert bad["00_part.html"] == ""  # the page as built passes
    assert (site / "screenshots" / "00_part.png").read_bytes()[:4] == b"\x89PNG"
