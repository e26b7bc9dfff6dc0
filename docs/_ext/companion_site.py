"""The companion's Sphinx extension: MathML math, folded cells, the index's cards, page counts.

- ``html_math_renderer = "mathml"``: every ``$…$``, ``$$…$$`` and ``text/latex`` output is converted to
  MathML at build time by :func:`mathml.tex_to_mathml`; nothing typesets in the browser.  TeX that cannot be
  converted is a warning at its notebook cell (the build runs with ``-W``, so it fails).
- Cell tags: a code cell tagged ``check`` is folded whole (MyST-NB's ``hide-cell``); every other code cell
  but the ``parameters`` cell has its source folded (``hide-input``), so the text and the results lead.
  ``remove-cell`` and the other MyST-NB tags work as MyST-NB documents them.
- ``{companion-cards}``: one card per notebook (its title, its ``metadata.companion.summary`` and its figure,
  the one ``metadata.companion.figure`` names, 1-based, else the first).
- Every page carries ``<meta name="companion-formulas">`` and ``companion-figures``: the number of formulas
  and images in its body, counted on the document tree, for the browser check (``.ci/site_check.py``).
"""

from __future__ import annotations

import json
import re

from docutils import nodes
from sphinx.util import logging
from sphinx.util.docutils import SphinxDirective
from sphinx.util.osutil import relative_uri

from mathml import plain_text, tex_to_mathml

logger = logging.getLogger(__name__)

SHOWN = {"parameters", "hide-cell", "hide-input", "remove-input", "remove-cell", "show-input"}


# --- math -----------------------------------------------------------------------------------------

def _mathml(self, node: nodes.Element, tex: str, display: bool) -> str:
    try:
        return tex_to_mathml(tex, display)
    except ValueError as exc:
        logger.warning("%s", exc, location=node, type="companion", subtype="math")
        return f'<code class="math-error">{self.encode(tex)}</code>'


def visit_math(self, node: nodes.math) -> None:
    self.body.append(_mathml(self, node, node.astext(), display=False))
    raise nodes.SkipNode


def visit_displaymath(self, node: nodes.math_block) -> None:
    self.body.append(self.starttag(node, "div", CLASS="math-display"))
    if node.get("number"):
        self.body.append(f'<span class="eqno">({node["number"]})</span>')
    self.body.append(_mathml(self, node, node.astext(), display=True) + "</div>\n")
    raise nodes.SkipNode


# --- cell tags and notebook metadata -------------------------------------------------------------

def fold_cells(notebook: dict) -> dict:
    """``notebook`` (as JSON) with ``check`` cells folded whole and other code folded, as module doc says."""
    for cell in notebook.get("cells", []):
        if cell.get("cell_type") != "code":
            continue
        tags = cell.setdefault("metadata", {}).setdefault("tags", [])
        if "check" in tags and "hide-cell" not in tags:
            tags.append("hide-cell")
        elif not SHOWN & set(tags):
            tags.append("hide-input")
    return notebook


def read_notebook(app, docname: str, source: list[str]) -> None:
    """``source-read``: fold a notebook's cells and keep its summary and cover-figure number."""
    if not str(app.env.doc2path(docname)).endswith(".ipynb"):
        return
    notebook = fold_cells(json.loads(source[0]))
    companion = notebook.get("metadata", {}).get("companion", {})
    figure = companion.get("figure", 1)
    if isinstance(figure, bool) or not isinstance(figure, int) or figure < 1:
        logger.warning("metadata companion.figure = %r: expected a figure number (1, 2, …)", figure,
                       location=docname, type="companion", subtype="metadata")
        figure = 1
    pages = _pages(app.env)
    pages[docname] = {"summary": str(companion.get("summary", "")), "figure": figure, "image": None}
    source[0] = json.dumps(notebook)


def _pages(env) -> dict:
    if not hasattr(env, "companion_pages"):
        env.companion_pages = {}
    return env.companion_pages


def record_figure(app, doctree: nodes.document) -> None:
    """``doctree-read``: the cover figure of a notebook (its image output named by companion.figure)."""
    page = _pages(app.env).get(app.env.docname)
    if page is None:
        return
    images = [n["candidates"].get("*") for n in doctree.findall(nodes.image)]
    images = [i for i in images if i]
    if not images:
        return
    if page["figure"] > len(images):
        logger.warning("metadata companion.figure = %d, but the notebook has %d figures", page["figure"],
                       len(images), location=app.env.docname, type="companion", subtype="metadata")
        page["figure"] = 1
    page["image"] = images[page["figure"] - 1]


def purge(app, env, docname: str) -> None:
    _pages(env).pop(docname, None)


def merge(app, env, docnames, other) -> None:
    _pages(env).update({d: p for d, p in _pages(other).items() if d in docnames})


# --- the index's cards ------------------------------------------------------------------------------

class cards_node(nodes.General, nodes.Element):
    """Placeholder for the cards, filled once every notebook has been read."""


class CompanionCards(SphinxDirective):
    """``{companion-cards}``: a card per notebook, in file-name order."""

    def run(self):
        return [cards_node()]


def fill_cards(app, doctree: nodes.document, docname: str) -> None:
    """``doctree-resolved``: replace the placeholder with one card per notebook page."""
    for placeholder in list(doctree.findall(cards_node)):
        env, builder = app.env, app.builder
        cards = []
        for number, (name, page) in enumerate(sorted(_pages(env).items()), 1):
            href = builder.get_relative_uri(docname, name)
            heading = nodes.paragraph("", "", *env.titles[name].deepcopy().children)
            title = re.sub(r"^<p>|</p>$", "", builder.render_partial(heading)["fragment"].strip())
            image = ""
            if page["image"] and page["image"] in env.images:
                builder.images[page["image"]] = env.images[page["image"]][1]  # copied to _images/
                src = relative_uri(builder.get_target_uri(docname), f"_images/{env.images[page['image']][1]}")
                image = f'<img src="{src}" alt="{_attr(plain_text(title))} (figure)" loading="lazy">'
            label = name.rpartition("/")[2].split("_")[0] if "_" in name else str(number)
            cards.append(f'<a class="companion-card" href="{href}">{image}<span class="text">'
                         f'<span class="num">{_attr(label)}</span><strong>{title}</strong>'
                         f'<span class="summary">{_attr(page["summary"])}</span></span></a>')
        placeholder.replace_self(nodes.raw("", '<nav class="companion-cards">' + "\n".join(cards) + "</nav>",
                                           format="html"))


def _attr(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;").replace('"', "&quot;")


# --- per page ------------------------------------------------------------------------------------------

def page_context(app, pagename: str, templatename: str, context: dict, doctree) -> None:
    """``html-page-context``: a plain-text ``<title>``, and the page's formula and figure counts."""
    if context.get("title"):
        context["title"] = _attr(plain_text(context["title"]))
    maths = images = 0  # search.html has no document tree: no formulas, no figures
    if doctree is not None:
        maths = sum(1 for _ in doctree.findall(lambda n: isinstance(n, (nodes.math, nodes.math_block))))
        images = sum(1 for _ in doctree.findall(nodes.image))
        for raw in doctree.findall(nodes.raw):  # the cards, and HTML outputs
            maths += len(re.findall(r"<math\b", raw.astext()))
            images += len(re.findall(r"<img\b", raw.astext()))
    context["metatags"] = context.get("metatags", "") + (
        f'\n<meta name="companion-formulas" content="{maths}">\n<meta name="companion-figures" content="{images}">')


def setup(app):
    app.add_html_math_renderer("mathml", (visit_math, None), (visit_displaymath, None))
    app.add_node(cards_node)
    app.add_directive("companion-cards", CompanionCards)
    app.connect("source-read", read_notebook)
    app.connect("doctree-read", record_figure)
    app.connect("env-purge-doc", purge)
    app.connect("env-merge-info", merge)
    app.connect("doctree-resolved", fill_cards)
    app.connect("html-page-context", page_context)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True, "env_version": 1}

