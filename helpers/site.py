"""The companion's static site as HTML: one page per notebook, the index, and math as MathML.

Math is converted from TeX to MathML at build time (:func:`helpers.mathml.tex_to_mathml`), so the
pages need no script and no network: Chromium (109 and later), Firefox and Safari render MathML Core natively,
in the STIX Math font that the site carries (``site_assets/fonts/``, SIL Open Font License) when
the reader's system has no math font of its own.  Both ``$…$`` (inline) and ``$$…$$`` (display)
are typeset, in markdown cells, in HTML outputs (table headers) and in ``text/latex`` outputs.
A page that would still show TeX source is an error, found by :func:`raw_tex` on the page's
:func:`visible_text`.

The page and index layouts are the templates ``page.html`` and ``index.html`` in
``helpers/site_assets/``, beside the shared ``style.css``.
"""

from __future__ import annotations

import base64
import html
import re
from dataclasses import dataclass
from html.parser import HTMLParser
from pathlib import Path
from string import Template
from typing import Sequence
from xml.etree import ElementTree

import mistune
from mistune.plugins.math import INLINE_MATH_PATTERN, parse_inline_math
from pygments import highlight
from pygments.formatters import HtmlFormatter
from pygments.lexers import PythonLexer

from helpers.mathml import tex_to_mathml

ASSETS = Path(__file__).with_name("site_assets")
FIGURE_DIR = "figures"  # PNG outputs, under the site folder
THUMB_DIR = "thumbs"  # index-card thumbnails, under the site folder


@dataclass(frozen=True)
class Rendered:
    """An HTML fragment and the number of formulas typeset in it."""

    html: str
    formulas: int


@dataclass(frozen=True)
class Figure:
    """A PNG output of a notebook; ``name`` is its file name under the site's ``figures/``."""

    name: str
    png: bytes


@dataclass(frozen=True)
class Page:
    """One notebook as a site page.

    ``title`` is the notebook's first ``# `` heading (TeX allowed), ``summary`` its
    ``metadata.companion.summary``, ``body`` the HTML of its cells, ``formulas`` the number of
    formulas typeset in the body, ``cover`` the 0-based index in ``figures`` of the figure shown
    on the index card and in the README (``None`` when the notebook has no figure).
    """

    slug: str
    title: str
    summary: str
    body: str
    figures: tuple[Figure, ...]
    formulas: int
    cover: int | None

    @property
    def filename(self) -> str:
        return f"{self.slug}.html"

    @property
    def thumbnail(self) -> str | None:
        """Site-relative path of the index-card thumbnail (``None`` without a figure)."""
        return None if self.cover is None else f"{THUMB_DIR}/{self.slug}.png"


# --- math ----------------------------------------------------------------------------------

def _math_html(tex: str, display: bool) -> str:
    mathml = tex_to_mathml(tex, display)
    return f'<span class="math-display">{mathml}</span>' if display else mathml


# --- markdown and HTML ---------------------------------------------------------------------

def _slugify(text: str) -> str:
    text = re.sub(r"<[^>]+>", "", text)
    return re.sub(r"[^a-z0-9]+", "-", html.unescape(text).lower()).strip("-") or "section"


class _Renderer(mistune.HTMLRenderer):
    """Mistune's HTML renderer with anchored headings and site links (raw HTML passes through)."""

    def heading(self, text: str, level: int, **attrs) -> str:
        return f'<h{level} id="{_slugify(text)}">{text}</h{level}>\n'

    def link(self, text: str, url: str, title: str | None = None) -> str:
        """Links to a sibling notebook (``NN_name.ipynb#part``) point at its page instead."""
        url = re.sub(r"^(?:\./)?([^:/?#]+)\.ipynb(?=#|$)", r"\1.html", url)
        return super().link(text, url, title)


# mistune's inline math, but allowed to continue over a line break inside its paragraph (as in Jupyter)
_INLINE_MATH = INLINE_MATH_PATTERN.replace(r"[^$\\\n]", r"[^$\\]")
assert _INLINE_MATH != INLINE_MATH_PATTERN, "mistune's inline math pattern changed"


def markdown_html(source: str) -> Rendered:
    """HTML for a markdown cell's ``source``, with its ``$…$`` and ``$$…$$`` math as MathML."""
    count = [0]

    def block(_renderer, text: str) -> str:
        count[0] += 1
        return _math_html(text, display=True) + "\n"

    def inline(_renderer, text: str) -> str:
        count[0] += 1
        return _math_html(text, display=False)

    md = mistune.create_markdown(renderer=_Renderer(escape=False),
                                 plugins=["math", "table", "strikethrough", "url"])
    md.inline.register("inline_math", _INLINE_MATH, parse_inline_math, before="codespan")
    md.renderer.register("block_math", block)
    md.renderer.register("inline_math", inline)
    return Rendered(md(source), count[0])


_TAG = re.compile(r"(<[^>]*>)")
_DOLLAR_MATH = re.compile(r"\$\$(.+?)\$\$|\$(?!\s)([^$]+?)(?<!\s)\$", re.S)
_VERBATIM = {"pre", "code", "script", "style", "math", "textarea"}


def typeset_html(fragment: str) -> Rendered:
    """``fragment`` (an HTML output, e.g. a table) with ``$…$``/``$$…$$`` in its text as MathML."""
    out, count, verbatim = [], 0, 0
    for part in _TAG.split(fragment):
        if part.startswith("<"):
            m = re.match(r"</?\s*([A-Za-z0-9]+)", part)
            if m and m.group(1).lower() in _VERBATIM and not part.endswith("/>"):
                verbatim += -1 if part.startswith("</") else 1
            out.append(part)
        elif verbatim > 0 or "$" not in part:
            out.append(part)
        else:
            def sub(m: re.Match) -> str:
                nonlocal count
                count += 1
                display = m.group(1) is not None
                return _math_html(html.unescape(m.group(1) if display else m.group(2)), display)
            out.append(_DOLLAR_MATH.sub(sub, part))
    return Rendered("".join(out), count)


def latex_output_html(latex: str) -> Rendered:
    """HTML for a ``text/latex`` output: one displayed formula, or text with ``$`` math."""
    text = latex.strip()
    for left, right in (("$$", "$$"), ("$", "$"), (r"\[", r"\]")):
        inner = text[len(left):-len(right)] if len(text) > len(left + right) else ""
        if text.startswith(left) and text.endswith(right) and "$" not in inner:
            return Rendered(_math_html(inner, display=True), 1)
    if text.startswith(r"\begin") and "$" not in text:
        return Rendered(_math_html(text, display=True), 1)
    return typeset_html(f"<p>{html.escape(text, quote=False)}</p>")


_SUB = str.maketrans("0123456789+-−=()aeoxhklmnpstij", "₀₁₂₃₄₅₆₇₈₉₊₋₋₌₍₎ₐₑₒₓₕₖₗₘₙₚₛₜᵢⱼ")
_SUP = str.maketrans("0123456789+-−=()ni", "⁰¹²³⁴⁵⁶⁷⁸⁹⁺⁻⁻⁼⁽⁾ⁿⁱ")
_SPACED_OPERATORS = set("=<>≤≥≈≠+−×·→∈")


def _plain(element: ElementTree.Element) -> str:
    """Plain text of a MathML element: Unicode sub/superscripts where they exist, spaced operators."""
    tag = element.tag.split("}")[-1]
    children = list(element)
    if tag in ("msub", "msup") and len(children) == 2:
        base, script = _plain(children[0]), _plain(children[1]).replace(" ", "")
        table, mark = (_SUB, "_") if tag == "msub" else (_SUP, "^")
        if script and all(ord(c) in table for c in script):
            return base + script.translate(table)
        return f"{base}{mark}{script}"
    if tag == "mfrac" and len(children) == 2:
        return f"{_plain(children[0])}/{_plain(children[1])}"
    if tag == "msqrt":
        return "√" + "".join(_plain(child) for child in children)
    if tag == "mspace":
        return " "
    if tag == "mo":
        text = (element.text or "").strip()
        return f" {text} " if text in _SPACED_OPERATORS and element.get("form") != "prefix" else (
            f"{text} " if text == "," else text)
    if tag in ("mi", "mn", "mtext"):
        text = element.text or ""
        return f"{text} " if len(text) > 1 and tag == "mi" else text
    return "".join(_plain(child) for child in children)


def plain_title(title: str) -> str:
    """``title`` with its ``$…$`` math as plain Unicode text (for ``<title>``, alt text, navigation)."""
    def plain(m: re.Match) -> str:
        try:
            root = ElementTree.fromstring(tex_to_mathml(m.group(1) or m.group(2)))
        except ValueError:
            return m.group(0)
        return re.sub(r"\s+", " ", _plain(root)).strip()
    return _DOLLAR_MATH.sub(plain, title).strip()


# --- notebooks -----------------------------------------------------------------------------

_ANSI = re.compile(r"\x1b\[[0-9;]*[A-Za-z]")
_MIME_ORDER = ("image/png", "image/svg+xml", "text/html", "text/latex", "text/markdown", "text/plain")


def _text(value: str | list[str]) -> str:
    return "".join(value) if isinstance(value, list) else value


def _pre(text: str, kind: str) -> str:
    return f'<pre class="{kind}">{html.escape(_ANSI.sub("", text), quote=False)}</pre>'


def _png_size(png: bytes) -> tuple[int, int]:
    """(width, height) in pixels from a PNG's IHDR chunk."""
    if png[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("png: not a PNG image")
    return int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")


def _code_html(source: str, count: int | None) -> str:
    first = next((ln for ln in source.splitlines() if ln.strip()), "")
    label = f"[{count}]" if count else "code"
    code = highlight(source, PythonLexer(), HtmlFormatter(nowrap=True))
    return (f'<details class="code"><summary><span class="label">{label}</span> '
            f'<code>{html.escape(first)}</code></summary>'
            f'<pre class="highlight">{code}</pre></details>')


def _output_html(output, slug: str, title: str, figures: list[Figure]) -> Rendered:
    """HTML for one output of a code cell; a PNG is appended to ``figures`` and linked by name."""
    kind = output.output_type
    if kind == "stream":
        return Rendered(_pre(_text(output.text), f"stream {output.name}"), 0)
    if kind == "error":
        return Rendered(_pre("\n".join(output.traceback) or output.evalue, "error"), 0)
    data = output.get("data", {})
    mime = next((m for m in _MIME_ORDER if m in data), None)
    value = _text(data[mime]) if mime else ""
    if mime == "image/png":
        png = base64.b64decode(value)
        figures.append(Figure(f"{slug}-{len(figures) + 1}.png", png))
        w, h = _png_size(png)
        alt = html.escape(f"Figure {len(figures)} of {plain_title(title)}")
        return Rendered(f'<figure><img src="{FIGURE_DIR}/{figures[-1].name}" width="{w}" height="{h}" '
                        f'alt="{alt}"></figure>', 0)
    if mime in ("text/html", "image/svg+xml"):
        r = typeset_html(value)
    elif mime == "text/latex":
        r = latex_output_html(value)
    elif mime == "text/markdown":
        r = markdown_html(value)
    else:
        r = Rendered(_pre(value, "text") if mime else "", 0)
    return Rendered(f'<div class="rich">{r.html}</div>', r.formulas)


def notebook_page(nb, slug: str) -> Page:
    """The :class:`Page` for an executed notebook ``nb`` (an ``nbformat`` v4 node) named ``slug``.

    Figures are named ``{slug}-{k}.png`` (k = 1, 2, … in order of appearance); the cover is
    ``metadata.companion.figure`` (1-based) if set, else the first figure.  Math that cannot be
    typeset raises ValueError naming the slug and the 1-based cell number.
    """
    if not isinstance(slug, str) or not re.fullmatch(r"[A-Za-z0-9_.-]+", slug) or ".." in slug:
        raise ValueError(f"slug: {slug!r} must be a non-empty file stem of letters, digits, '_', '.', '-'")
    companion = nb.metadata.get("companion", {})
    title, parts, figures, formulas = "", [], [], 0
    for number, cell in enumerate(nb.cells, 1):
        source = _text(cell.source)
        try:
            if cell.cell_type == "markdown":
                if not title:
                    title = next((ln[2:].strip() for ln in source.splitlines() if ln.startswith("# ")), "")
                r = markdown_html(source)
                parts.append(f'<section class="cell markdown">{r.html}</section>')
                formulas += r.formulas
            elif cell.cell_type == "code" and (source.strip() or cell.get("outputs")):
                outputs = [_output_html(o, slug, title, figures) for o in cell.get("outputs", [])]
                formulas += sum(r.formulas for r in outputs)
                code = _code_html(source, cell.get("execution_count")) if source.strip() else ""
                parts.append(f'<section class="cell code">{code}<div class="outputs">'
                             f'{"".join(r.html for r in outputs)}</div></section>')
        except ValueError as exc:
            raise ValueError(f"{slug} cell {number}: {exc}") from exc
    cover = companion.get("figure")
    if cover is None:
        cover = 0 if figures else None
    elif isinstance(cover, bool) or not isinstance(cover, int) or not 1 <= cover <= len(figures):
        raise ValueError(f"{slug}: metadata companion.figure = {cover!r}, expected 1 to {len(figures)}")
    else:
        cover -= 1
    return Page(slug, title or slug, str(companion.get("summary", "")), _unique_ids("\n".join(parts)),
                tuple(figures), formulas, cover)


def _unique_ids(body: str) -> str:
    """Number repeated heading anchors (``check``, ``check-2``, …) so every id is unique."""
    seen: dict[str, int] = {}

    def renumber(m: re.Match) -> str:
        seen[m.group(1)] = seen.get(m.group(1), 0) + 1
        n = seen[m.group(1)]
        return m.group(0) if n == 1 else f'{m.group(0)[:-1]}-{n}"'
    return re.sub(r'(?<=<h[1-6] )id="([^"]+)"', renumber, body)


# --- documents -----------------------------------------------------------------------------

def _template(name: str) -> Template:
    return Template((ASSETS / name).read_text(encoding="utf-8"))


def _inline(text: str) -> Rendered:
    r = markdown_html(text)
    return Rendered(re.sub(r"^<p>|</p>\s*$", "", r.html.strip()), r.formulas)


def page_document(page: Page, previous: Page | None, following: Page | None, site_title: str) -> str:
    """The HTML document of ``page``, with a navigation bar to the index and its neighbours."""
    def link(other: Page | None, rel: str, arrow: str) -> str:
        if other is None:
            return f'<span class="{rel} none"></span>'
        text = html.escape(plain_title(other.title))
        label = f'<span class="t">{text}</span>'
        label = f"{arrow} {label}" if rel == "prev" else f"{label} {arrow}"
        return f'<a class="{rel}" rel="{rel}" href="{html.escape(other.filename)}" title="{text}">{label}</a>'

    nav = (f'<nav class="bar"><a class="home" href="index.html">Index</a>'
           f'<span class="site">{html.escape(site_title)}</span>'
           f'{link(previous, "prev", "←")}{link(following, "next", "→")}</nav>')
    return _template("page.html").substitute(
        title=html.escape(plain_title(page.title)), site_title=html.escape(site_title), nav=nav,
        body=page.body, formulas=page.formulas, figures=len(page.figures))


def index_document(pages: Sequence[Page], site_title: str, intro: str) -> str:
    """The index: ``site_title``, the markdown ``intro``, and one card per page in order."""
    cards, formulas = [], 0
    for number, page in enumerate(pages):
        title, summary = _inline(page.title), _inline(page.summary)
        formulas += title.formulas + summary.formulas
        thumb = (f'<img src="{page.thumbnail}" alt="">' if page.thumbnail
                 else '<span class="nothumb"></span>')
        num = html.escape(page.slug.split("_")[0]) if "_" in page.slug else str(number)
        cards.append(f'<li class="card"><a href="{html.escape(page.filename)}">{thumb}'
                     f'<span class="text"><span class="num">{num}</span><strong>{title.html}</strong>'
                     f'<span class="summary">{summary.html}</span></span></a></li>')
    intro_html = markdown_html(intro) if intro else Rendered("", 0)
    return _template("index.html").substitute(
        site_title=html.escape(site_title), intro=intro_html.html, cards="\n".join(cards),
        formulas=formulas + intro_html.formulas, figures=sum(p.thumbnail is not None for p in pages))


def stylesheet() -> str:
    """The site's one stylesheet: ``site_assets/style.css`` plus the code-highlighting colours."""
    return ((ASSETS / "style.css").read_text(encoding="utf-8") + "\n/* code highlighting (Pygments) */\n"
            + HtmlFormatter(style="default").get_style_defs(".highlight"))


# --- checks ----------------------------------------------------------------------------------

class _VisibleText(HTMLParser):
    SKIP = {"head", "script", "style", "pre", "code", "math", "template"}
    VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source", "wbr"}

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.depth, self.chunks = 0, []

    def handle_starttag(self, tag, attrs):
        if tag in self.SKIP and tag not in self.VOID:
            self.depth += 1

    def handle_startendtag(self, tag, attrs):
        pass

    def handle_endtag(self, tag):
        if tag in self.SKIP:
            self.depth = max(0, self.depth - 1)

    def handle_data(self, data):
        if not self.depth:
            self.chunks.append(data)


def visible_text(document: str) -> str:
    """The prose of an HTML ``document``: its text outside code, collapsed cells, math and ``<head>``."""
    parser = _VisibleText()
    parser.feed(document)
    parser.close()
    return " ".join(parser.chunks)


_RAW_TEX = re.compile(r"\$\$|\$[^$]+\$|\\[A-Za-z]+|\\[()\[\]]|[_^]\{")


def raw_tex(text: str) -> list[str]:
    """TeX source left in ``text`` (``$$``, ``$…$``, ``\\command``, ``\\(``, ``_{``…): the typesetting misses."""
    return [m.group(0)[:60] for m in _RAW_TEX.finditer(text)]


_MACRO = re.compile(r"\\(newcommand|renewcommand|def|DeclareMathOperator|let)\b")


def github_math_problems(source: str) -> list[str]:
    """Math in markdown ``source`` that GitHub's notebook view may not render, one message per problem."""
    problems = []
    for number, line in enumerate(source.splitlines(), 1):
        stripped = line.strip()
        if "$$" in stripped and stripped != "$$":
            problems.append(f"line {number}: `$$` not on a line of its own")
        if _MACRO.search(line):
            problems.append(f"line {number}: custom macro ({_MACRO.search(line).group(0)})")
        if re.search(r"\\[(\[]", line):
            problems.append(f"line {number}: `\\(` or `\\[` delimiters (use `$` and `$$`)")
        singles = re.sub(r"`[^`]*`|\\\$|\$\$", "", line).count("$")
        if singles % 2:
            problems.append(f"line {number}: inline `$` math runs over the end of the line")
    return problems
