"""docs/_ext/mathml.py (TeX to MathML) and the site's Sphinx math renderer, checked by an XML parser on the
structure of the result.

Expected structures come from the TeX source (a fraction has two parts, two rows are two rows), never
from the code under test.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path
from xml.etree import ElementTree

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "docs" / "_ext"))  # the site's extension is not part of helpers/

from companion_site import fold_cells  # noqa: E402
from mathml import plain_text, tex_to_mathml  # noqa: E402

MATHML = "{http://www.w3.org/1998/Math/MathML}"


def test_fraction_becomes_a_well_formed_mathml_fraction():
    root = ElementTree.fromstring(tex_to_mathml(r"\frac{x^{2k+1}}{(2k+1)!}", display=True))
    assert root.tag == MATHML + "math" and root.get("display") == "block"
    fraction = root.find(f".//{MATHML}mfrac")
    assert fraction is not None and len(fraction) == 2
    assert fraction.find(f".//{MATHML}msup") is not None  # x^{2k+1} in the numerator


def test_inline_is_the_default():
    assert ElementTree.fromstring(tex_to_mathml("x")).get("display") == "inline"


def test_aligned_becomes_a_table_without_stray_ampersands():
    mathml = tex_to_mathml(r"\begin{aligned} a &= b \\ c &= d \end{aligned}", display=True)
    root = ElementTree.fromstring(mathml)
    rows = root.findall(f".//{MATHML}mtr")
    assert len(rows) == 2
    assert "&" not in "".join(root.itertext())


def test_function_names_get_a_thin_space_and_a_leading_minus_is_unary():
    root = ElementTree.fromstring(tex_to_mathml(r"\sinh x = [-2, 2]"))
    row = list(root[0])
    assert [e.tag for e in row[:3]] == [MATHML + "mi", MATHML + "mspace", MATHML + "mi"]
    minus = [e for e in root.iter(MATHML + "mo") if e.text == "\u2212"]
    assert len(minus) == 1 and minus[0].get("form") == "prefix"
    binary = ElementTree.fromstring(tex_to_mathml("a - b")).find(f".//{MATHML}mo")
    assert binary.get("form") is None


def test_function_power_is_not_broken_apart():
    root = ElementTree.fromstring(tex_to_mathml(r"\cos^{2}{\left(n\theta\right)} + \sin^2 x"))
    for sup in root.iter(MATHML + "msup"):
        assert len(sup) == 2  # base and exponent only


@pytest.mark.parametrize("tex", [r"\arg\min_x f", r"\operatorname*{arg\,min}_x f", r"\begin{gather} a \\ b \end{gather}"])
def test_constructs_latex2mathml_lacks_are_rewritten(tex):
    root = ElementTree.fromstring(tex_to_mathml(tex))
    assert "\\" not in "".join(root.itertext()) and "linebreak" not in tex_to_mathml(tex)


def test_primes_sit_beside_their_symbol():
    root = ElementTree.fromstring(tex_to_mathml("e'(x) + f''' = 0"))
    assert root.find(f".//{MATHML}msup") is None
    primes = [e.text for e in root.iter(MATHML + "mo") if e.text in ("\u2032", "\u2034")]
    assert primes == ["\u2032", "\u2034"]


def test_minus_after_a_space_is_unary():
    root = ElementTree.fromstring(tex_to_mathml(r"a, \qquad -b"))
    assert [e.get("form") for e in root.iter(MATHML + "mo") if e.text == "\u2212"] == ["prefix"]


def test_limits_of_min_and_lim_are_movable():
    root = ElementTree.fromstring(tex_to_mathml(r"\min_{x} f + \lim_{n \to \infty} a_n", display=True))
    unders = root.findall(f".//{MATHML}munder")
    assert [u[0].text for u in unders] == ["min", "lim"]
    assert all(u[0].get("movablelimits") == "true" for u in unders)


def test_absolute_value_bars_are_not_spaced_like_operators():
    root = ElementTree.fromstring(tex_to_mathml(r"\max |f - p|"))
    assert [(e.get("lspace"), e.get("rspace")) for e in root.iter(MATHML + "mo") if e.text == "|"] == [("0", "0")] * 2


def test_text_in_math_is_escaped():
    root = ElementTree.fromstring(tex_to_mathml(r"\text{a \& b < c, 5\%}"))
    assert "".join(root.itertext()).replace("\xa0", " ") == "a & b < c, 5%"


def test_fences_around_one_line_keep_their_size_and_stretch_around_fractions():
    flat = ElementTree.fromstring(tex_to_mathml(r"\cosh{\left(s_{2} \right)}"))
    tall = ElementTree.fromstring(tex_to_mathml(r"\left(\frac{1}{2}\right)"))
    fences = lambda root: [e.get("stretchy") for e in root.iter(MATHML + "mo") if e.get("fence") == "true"]  # noqa: E731
    assert fences(flat) == ["false", "false"] and fences(tall) == ["true", "true"]
    big = ElementTree.fromstring(tex_to_mathml(r"\big( x \big)^2"))
    assert [(e.get("stretchy"), e.get("minsize")) for e in big.iter(MATHML + "mo")] == [("false", None)] * 2


@pytest.mark.parametrize("tex", ["", "   ", None, 3])
def test_empty_or_non_string_tex_is_rejected(tex):
    with pytest.raises(ValueError, match="tex"):
        tex_to_mathml(tex)


@pytest.mark.parametrize("tex", [r"\foo x", r"\hline", "x^", r"\left( x"])
def test_unknown_commands_and_malformed_tex_are_rejected(tex):
    with pytest.raises(ValueError, match="tex"):
        tex_to_mathml(tex)


def test_plain_text_of_math_for_titles():
    cos, power = tex_to_mathml(r"\cos n\theta"), tex_to_mathml("x^2 + T_6")
    title = f"Chebyshev polynomials from {cos} and {power}"
    assert plain_text(title) == "Chebyshev polynomials from cos nθ and x² + T₆"


# --- the cell tags the site maps onto MyST-NB's ----------------------------------------------------

def test_check_cells_fold_whole_code_folds_parameters_stay():
    notebook = {"cells": [
        {"cell_type": "code", "metadata": {"tags": ["parameters"]}, "source": "N = 3"},
        {"cell_type": "code", "metadata": {}, "source": "x = N"},
        {"cell_type": "code", "metadata": {"tags": ["check"]}, "source": "assert x == 3"},
        {"cell_type": "code", "metadata": {"tags": ["remove-cell"]}, "source": "pass"},
        {"cell_type": "markdown", "metadata": {}, "source": "text"}]}
    tags = [c["metadata"].get("tags") for c in fold_cells(notebook)["cells"]]
    assert tags == [["parameters"], ["hide-input"], ["check", "hide-cell"], ["remove-cell"], None]


# --- the Sphinx math renderer, in a real (tiny, notebook-free) build of the site's configuration ----------

def sphinx_build(tmp_path, markdown):
    from sphinx.cmd.build import build_main

    source = tmp_path / "source"
    source.mkdir()
    (source / "index.md").write_text(markdown, encoding="utf-8")
    status = build_main(["-b", "html", "-c", str(ROOT / "docs"), "-d", str(tmp_path / "doctrees"), "-W", "-q",
                         str(source), str(tmp_path / "html")])
    return status, tmp_path / "html" / "index.html"


def test_sphinx_renders_dollar_math_as_mathml(tmp_path):
    status, page = sphinx_build(tmp_path, "# Page\n\nInline $\\frac{a}{b}$ and\n\n$$\n\\sum_{k=0}^{n} k^2\n$$\n")
    assert status == 0
    html = page.read_text(encoding="utf-8")
    article = html[html.index('<article class="bd-article">'):]
    maths = [ElementTree.fromstring(m) for m in re.findall(r"<math\b.*?</math>", article, re.S)]
    assert [m.get("display") for m in maths] == ["inline", "block"]
    assert len(maths[0].find(f".//{MATHML}mfrac")) == 2
    assert maths[1].find(f".//{MATHML}munderover") is not None  # the sum's limits over and under it
    scripts = re.findall(r'<script[^>]*src="([^"]+)"', html)
    assert scripts and not [s for s in scripts if re.match(r"[a-z]+:|//|.*mathjax", s, re.I)]  # all local
    assert '<meta name="companion-formulas" content="2">' in html


def test_sphinx_build_fails_on_math_it_cannot_typeset(tmp_path, capsys):
    status, _ = sphinx_build(tmp_path, "# Page\n\nAn unknown command $\\foo x$.\n")
    assert status != 0
    assert "\\foo not supported" in capsys.readouterr().err
