"""The companion's Sphinx extension: TeX → MathML at build time, and which notebook cells are folded.

- ``html_math_renderer = "mathml"``: every ``$…$``, ``$$…$$`` and ``text/latex`` output becomes MathML Core
  through ``latex2mathml``; nothing typesets in the browser.  TeX it cannot convert (malformed, or a command
  it does not know, which would show as raw ``\\command`` text) is a warning at its cell, so a build with
  ``-W`` fails.
- Titles: plain text where markup cannot go (``<title>``).
- Cell tags, for MyST-NB's own folding: a code cell tagged ``check`` is folded whole (``hide-cell``); every
  other code cell but the ``parameters`` cell has its source folded (``hide-input``), so text and results
  lead; in a section headed "Beyond the assignment…" (to the next heading of its level) code cells are
  folded whole.  A cell that already has a MyST-NB tag (``remove-cell``, ``show-input``, …) keeps it.
- The practice edition: ``docs/practice.py`` writes the chapters with solution regions, blanked, into the site's
  ``practice/``, and each such chapter's page links to its own under its title (nothing of this is in the notebook).
"""

from __future__ import annotations

import html
import importlib.util
import json
import re
from pathlib import Path
from xml.etree import ElementTree

from docutils import nodes
from latex2mathml.converter import convert
from sphinx.util import logging

logger = logging.getLogger(__name__)

LEAVE_OPEN = {"parameters", "hide-cell", "hide-input", "hide-output", "remove-input", "remove-cell",
              "remove-output", "show-input"}


_spec = importlib.util.spec_from_file_location("practice", Path(__file__).resolve().parents[1] / "practice.py")
practice = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(practice)
PRACTICE_LINK = ('<p class="practice-link"><a href="{href}" download>Practice edition</a>: this chapter with its '
                 'solutions blanked, for working the problem first; its check cells say what holds.</p>')

MATHML = "http://www.w3.org/1998/Math/MathML"
ElementTree.register_namespace("", MATHML)


def tex_to_mathml(tex: str, display: bool = False) -> str:
    """MathML for the TeX formula ``tex`` (without ``$``); ValueError if it cannot be converted whole."""
    tex = re.sub(r"\\(begin|end)\{aligned\}", r"\\\1{align*}", tex.strip())  # latex2mathml knows align*
    try:
        root = ElementTree.fromstring(convert(tex, display="block" if display else "inline"))
    except Exception as exc:  # latex2mathml raises its own exception types; ParseError: not well-formed
        raise ValueError(f"cannot typeset {tex!r}: {exc or type(exc).__name__}") from exc
    leftover = sorted(set(re.findall(r"\\[A-Za-z]+", " ".join(root.itertext()))))
    if leftover:
        raise ValueError(f"{', '.join(leftover)} not supported in {tex!r}")
    space_like_tex(root)
    return ElementTree.tostring(root, encoding="unicode")


def space_like_tex(root: ElementTree.Element) -> None:
    """TeX's spacing where MathML Core leaves it to the author: a thin space after a function name applied
    without parentheses (sinh x), a sign that opens a group or follows an operator is unary ([−2, 2]), and
    bars hug what they enclose (|x|)."""
    mi, mo = f"{{{MATHML}}}mi", f"{{{MATHML}}}mo"
    for parent in list(root.iter()):
        kids = list(parent)
        for i, kid in reversed(list(enumerate(kids))):
            if kid.tag == mi and len(kid.text or "") > 1 and i + 1 < len(kids) and kids[i + 1].tag != mo:
                parent.insert(i + 1, ElementTree.Element(f"{{{MATHML}}}mspace", width="0.167em"))
            elif kid.tag == mo and kid.text in ("\u2212", "+", "\u00b1") and (
                    i == 0 or kids[i - 1].tag == mo and kids[i - 1].text not in (")", "]", "}", "|", "\u2016", "\u27e9")):
                kid.set("form", "prefix")
            elif kid.tag == mo and kid.text in ("|", "\u2016"):
                kid.attrib.update(lspace="0", rspace="0")


def _mathml(translator, node: nodes.Element, display: bool) -> str:
    try:
        return tex_to_mathml(node.astext(), display)
    except ValueError as exc:
        logger.warning("%s", exc, location=node, type="companion", subtype="math")
        return f'<code class="math-error">{translator.encode(node.astext())}</code>'


def visit_math(self, node: nodes.math) -> None:
    self.body.append(_mathml(self, node, display=False))
    raise nodes.SkipNode


def visit_displaymath(self, node: nodes.math_block) -> None:
    self.body.append(self.starttag(node, "div", CLASS="math-display") + _mathml(self, node, display=True) + "</div>\n")
    raise nodes.SkipNode


def fold_cells(notebook: dict) -> dict:
    """``notebook`` (as JSON) with the folding tags of the module's docstring added."""
    beyond = 0  # the heading level of the "Beyond the assignment" section we are in (0: none)
    for cell in notebook.get("cells", []):
        tags = cell.setdefault("metadata", {}).setdefault("tags", [])
        if cell.get("cell_type") == "markdown":
            for hashes, heading in re.findall(r"^(#+)\s+(.*)$", "".join(cell.get("source", "")), re.MULTILINE):
                if heading.startswith("Beyond the assignment"):
                    beyond = len(hashes)
                elif len(hashes) <= beyond:  # the section ended
                    beyond = 0
        elif cell.get("cell_type") == "code" and not LEAVE_OPEN & set(tags):
            tags.append("hide-cell" if "check" in tags or beyond else "hide-input")
    return notebook


def link_practice(notebook: dict, href: str) -> dict:
    """``notebook`` (as JSON) with a link to ``href`` under its title, if it has solution regions."""
    cells = notebook.get("cells", [])
    if cells and any(practice.MARKER.search("".join(cell.get("source", ""))) for cell in cells):
        title, _, rest = "".join(cells[0]["source"]).partition("\n")
        cells[0]["source"] = f"{title}\n\n{PRACTICE_LINK.format(href=html.escape(href))}\n\n{rest}"
    return notebook


def read_notebook(app, docname: str, source: list[str]) -> None:
    """``source-read``: fold a notebook's cells, and link its practice edition, before MyST-NB reads it."""
    path = Path(app.env.doc2path(docname))
    if path.suffix == ".ipynb":
        href = "../" * docname.count("/") + f"practice/{path.name}"
        source[0] = json.dumps(link_practice(fold_cells(json.loads(source[0])), href))


def write_practice(app) -> None:
    """``builder-inited``: the practice editions (``python docs/practice.py``) of the site's own chapters (its
    ``notebooks/``) into the site's ``practice/``."""
    practice.main(["--out", str(Path(app.outdir) / "practice"), "--chapters", str(Path(app.srcdir) / "notebooks")])


def plain_titles(app, pagename, templatename, context, doctree) -> None:
    """``html-page-context``: where markup cannot go (``<title>``, the printed page's header) the title is
    plain text, its math as the formula's characters, not TeX."""
    if context.get("title"):
        context["title"] = context["pagetitle"] = html.escape(" ".join(
            html.unescape(re.sub(r"<[^>]+>", " ", context["title"])).split()))


def setup(app):
    app.add_html_math_renderer("mathml", (visit_math, None), (visit_displaymath, None))
    app.connect("builder-inited", write_practice)
    app.connect("source-read", read_notebook)
    app.connect("html-page-context", plain_titles, priority=900)  # after the theme sets pagetitle
    return {"version": "2", "parallel_read_safe": True, "parallel_write_safe": True}
