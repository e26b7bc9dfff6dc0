"""helpers.mathml: TeX to MathML, checked by an XML parser on the structure of the result.

Expected structures come from the TeX source (a fraction has two parts, two rows are two rows), never
from the code under test.
"""

from __future__ import annotations

from xml.etree import ElementTree

import pytest

from helpers.mathml import tex_to_mathml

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
