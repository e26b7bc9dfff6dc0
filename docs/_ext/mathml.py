"""TeX formulas as MathML Core, for the site's pages: math with no script and no network.

:func:`tex_to_mathml` converts with ``latex2mathml``, after rewriting the few constructs it mistranslates
(``aligned``, ``\\operatorname*``, ``\\arg``, bare ``\\\\`` lines), and then adds the TeX typesetting that
MathML Core leaves out: a thin space after function names, unary signs, unstretched fences around one line,
primes beside their symbol, movable limits under min/max/lim, bars that hug their content.
"""

from __future__ import annotations

import html
import re
from xml.etree import ElementTree

from latex2mathml.converter import convert as _latex2mathml

_OPERATORNAME_SPACED = re.compile(r"\\operatorname\*?\{([^{}]*\\[,;:! ][^{}]*)\}")
_TEX_COMMAND = re.compile(r"\\[A-Za-z]+")


def _normalise_tex(tex: str) -> str:
    """Rewrite the few constructs latex2mathml mistranslates into equivalents it handles."""
    tex = re.sub(r"\\(begin|end)\{(aligned|gather\*?|gathered)\}", r"\\\1{align*}", tex)
    tex = _OPERATORNAME_SPACED.sub(r"\\mathrm{\1}", tex)
    tex = tex.replace(r"\operatorname*{", r"\operatorname{")
    tex = re.sub(r"\\arg(?![A-Za-z])", r"\\operatorname{arg}", tex)
    if r"\\" in tex and r"\begin" not in tex:  # several display lines without an environment
        tex = r"\begin{align*}" + tex + r"\end{align*}"
    return tex


_NAMES = ("(?:sin|cos|tan|cot|sec|csc|sinh|cosh|tanh|coth|arcsin|arccos|arctan|exp|log|ln|det|sign|sgn|tr|"
          "rank|diag|span|dim|ker)")
_FUNCTION = re.compile(  # a function name (or its power, sin^2) applied to an argument without parentheses
    rf"((?<!<msup>)(?<!<msub>)(?<!<msubsup>)<mi>{_NAMES}</mi>"
    rf"|<msup><mi>{_NAMES}</mi>(?:<mn>[^<]*</mn>|<mrow><mn>[^<]*</mn></mrow>)</msup>)"
    r"(?=(?:<mrow>)*<(?:mi|mn|msub|msup|mfrac|msqrt)\b)")
_UNARY = re.compile(  # a sign right after an opening bracket, a relation, a comma or a space
    r"((?:<mrow>|<mspace[^>]*/>|</mspace>|<mo[^>]*>"
    r"(?:&#x0002[8C];|&#x0005B;|&#x0007B;|&#x0003D;|&#x0003[CE];|&#x0226[45];|[(\[,=<>])</mo>))"
    r"<mo>(&#x02212;|&#x0002B;|&#x000B1;)</mo>")


_MATHML_NS = "http://www.w3.org/1998/Math/MathML"
_TALL = {"mfrac", "mtable", "munderover", "munder", "mover", "msubsup", "msqrt", "mroot", "mstyle"}


def _local(element: ElementTree.Element) -> str:
    return element.tag.rpartition("}")[2]


def _xml(element: ElementTree.Element, root: bool = True) -> str:
    """Serialise a MathML element tree (as HTML's foreign content: default namespace on ``<math>``)."""
    attrs = "".join(f' {k}="{html.escape(v)}"' for k, v in element.attrib.items())
    if root:
        attrs = f' xmlns="{_MATHML_NS}"' + attrs
    inner = html.escape(element.text or "", quote=False) + "".join(_xml(c, False) for c in element)
    tail = html.escape(element.tail or "", quote=False) if not root else ""
    return f"<{_local(element)}{attrs}>{inner}</{_local(element)}>{tail}"


def _bars_and_big(root: ElementTree.Element) -> None:
    """``|x|`` and ``\\|x\\|``: bars hug their content as in TeX; ``\\big(``, hardly bigger than ``(``,
    is drawn as one (Chromium pads stretched fences)."""
    for mo in root.iter(f"{{{_MATHML_NS}}}mo"):
        if mo.text in ("|", "\u2016") and mo.get("lspace") is None:
            mo.set("lspace", "0")
            mo.set("rspace", "0")
        if mo.get("minsize") == "1.2em":
            mo.attrib.pop("minsize")
            mo.attrib.pop("maxsize", None)
            mo.set("stretchy", "false")


def _unstretch_small_fences(root: ElementTree.Element) -> None:
    """``\\left( s_2 \\right)`` around one line: keep the parentheses at their normal size.

    Chromium pads stretched fences even when they stretch to nothing, which TeX does not."""
    def is_fence(e: ElementTree.Element, form: str) -> bool:
        return _local(e) == "mo" and e.get("stretchy") == "true" and e.get("form") == form

    for row in root.iter(f"{{{_MATHML_NS}}}mrow"):
        kids = list(row)
        if len(kids) >= 2 and is_fence(kids[0], "prefix") and is_fence(kids[-1], "postfix"):
            if not any(_local(d) in _TALL for k in kids[1:-1] for d in k.iter()):
                kids[0].set("stretchy", "false")
                kids[-1].set("stretchy", "false")


def _inline_primes(root: ElementTree.Element) -> None:
    """``f'`` is ``f`` followed by a prime glyph, as in TeX, not a prime raised as a superscript."""
    for parent in root.iter():
        for i, child in enumerate(list(parent)):
            kids = list(child)
            if (_local(child) == "msup" and len(kids) == 2 and _local(kids[1]) in ("mi", "mo")
                    and (kids[1].text or "") in ("\u2032", "\u2033", "\u2034")):
                row = ElementTree.Element(f"{{{_MATHML_NS}}}mrow")
                row.append(kids[0])
                prime = ElementTree.SubElement(row, f"{{{_MATHML_NS}}}mo", lspace="0", rspace="0")
                prime.text = kids[1].text
                row.tail = child.tail
                parent.remove(child)
                parent.insert(i, row)


_LIMIT_OPERATORS = {"min", "max", "lim", "sup", "inf", "liminf", "limsup", "det", "gcd", "Pr"}
_UNDER = {"msub": "munder", "msubsup": "munderover"}


def _movable_limits(root: ElementTree.Element) -> None:
    """``\\min_{x}``, ``\\lim_{n}``…: limits under the operator in display math, as a subscript inline."""
    for element in root.iter():
        kids = list(element)
        if (_local(element) in _UNDER and kids and _local(kids[0]) == "mo"
                and (kids[0].text or "") in _LIMIT_OPERATORS):
            element.tag = f"{{{_MATHML_NS}}}{_UNDER[_local(element)]}"
            kids[0].set("movablelimits", "true")


def _polish(mathml: str) -> str:
    """TeX's spacing where MathML Core has none: ``sinh x`` gets a thin space, the minus of
    ``[-2, 2]`` is unary (prefix) rather than binary, fences around one line do not stretch,
    primes sit beside their symbol, limits of min/max/lim go under them in display math."""
    mathml = _FUNCTION.sub(r'\1<mspace width="0.167em"></mspace>', mathml)
    mathml = _UNARY.sub(r'\1<mo form="prefix">\2</mo>', mathml)
    root = ElementTree.fromstring(mathml)
    _bars_and_big(root)
    _unstretch_small_fences(root)
    _inline_primes(root)
    _movable_limits(root)
    return _xml(root)


_MTEXT = re.compile(r"(<mtext[^>]*>)(.*?)(</mtext>)", re.S)


def _escape_mtext(m: re.Match) -> str:
    """latex2mathml copies ``\\text{…}`` verbatim: resolve TeX escapes, then escape for XML."""
    text = re.sub(r"\\([&%$_{}#])", r"\1", m.group(2))
    text = re.sub(r"&(?!#x?[0-9A-Fa-f]+;)", "&amp;", text).replace("<", "&lt;").replace(">", "&gt;")
    return m.group(1) + text + m.group(3)


def tex_to_mathml(tex: str, display: bool = False) -> str:
    """MathML Core for the TeX formula ``tex`` (without ``$`` delimiters).

    Raises ValueError for malformed TeX, for output that is not well-formed XML, and for commands
    the converter does not know (they would otherwise appear as raw ``\\command`` text).
    """
    if not isinstance(tex, str) or not tex.strip():
        raise ValueError("tex: need a non-empty TeX formula")
    try:
        mathml = _latex2mathml(_normalise_tex(tex.strip()), display="block" if display else "inline")
    except Exception as exc:  # latex2mathml raises its own exception types
        raise ValueError(f"tex: cannot typeset {tex!r}: {exc or type(exc).__name__}") from exc
    mathml = _MTEXT.sub(_escape_mtext, mathml)
    try:
        ElementTree.fromstring(mathml)
    except ElementTree.ParseError as exc:
        raise ValueError(f"tex: {tex!r} gives malformed MathML ({exc})") from exc
    leftover = _TEX_COMMAND.findall(html.unescape(re.sub(r"<[^>]*>", " ", mathml)))
    if leftover:
        raise ValueError(f"tex: {', '.join(sorted(set(leftover)))} not supported in {tex!r}")
    return _polish(mathml)


_SUB = str.maketrans("0123456789+-−=()aeoxhklmnpstij", "₀₁₂₃₄₅₆₇₈₉₊₋₋₌₍₎ₐₑₒₓₕₖₗₘₙₚₛₜᵢⱼ")
_SUP = str.maketrans("0123456789+-−=()ni", "⁰¹²³⁴⁵⁶⁷⁸⁹⁺⁻⁻⁼⁽⁾ⁿⁱ")
_SPACED_OPERATORS = set("=<>≤≥≈≠+−×·→∈")


def _plain(element: ElementTree.Element) -> str:
    """Plain text of a MathML element: Unicode sub/superscripts where they exist, spaced operators."""
    tag, children = _local(element), list(element)
    if tag in ("msub", "msup") and len(children) == 2:
        base, script = _plain(children[0]), _plain(children[1]).replace(" ", "")
        table, mark = (_SUB, "_") if tag == "msub" else (_SUP, "^")
        if script and all(ord(c) in table for c in script):
            return base + script.translate(table)
        return f"{base}{mark}{script}"
    if tag == "mfrac" and len(children) == 2:
        return f"{_plain(children[0])}/{_plain(children[1])}"
    if tag == "mspace":
        return " "
    if tag == "mo":
        text = (element.text or "").strip()
        return f" {text} " if text in _SPACED_OPERATORS and element.get("form") != "prefix" else text
    if tag in ("mi", "mn", "mtext"):
        text = element.text or ""
        return f"{text} " if len(text) > 1 and tag == "mi" else text
    return (element.text or "").strip() + "".join(_plain(child) for child in children)


def plain_text(fragment: str) -> str:
    """The text of an HTML ``fragment``, its MathML as plain Unicode (``cos nθ``, ``x²``): for ``<title>``
    and alt text, where markup cannot go."""
    def math(m: re.Match) -> str:
        return _plain(ElementTree.fromstring(m.group(0)))
    text = re.sub(r"<math\b.*?</math>", math, fragment, flags=re.S)
    return re.sub(r"\s+", " ", html.unescape(re.sub(r"<[^>]+>", "", text))).strip()
