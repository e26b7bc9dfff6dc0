"""The site's TeX → MathML conversion and cell folding (docs/_ext/companion_site.py), without a build.

MathML is parsed back with ElementTree and checked structurally; expected values come from the TeX written
here, not from the code under test.
"""

from __future__ import annotations

import sys
from pathlib import Path
from xml.etree import ElementTree

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "docs" / "_ext"))
from companion_site import fold_cells, tex_to_mathml
from rejections import rejects

M = "{http://www.w3.org/1998/Math/MathML}"


def test_a_fraction_becomes_a_mathml_fraction_inline_or_displayed():
    root = ElementTree.fromstring(tex_to_mathml(r"\frac{x^{2k+1}}{(2k+1)!}", display=True))
    assert root.tag == M + "math" and root.get("display") == "block"
    numerator, denominator = next(root.iter(M + "mfrac"))
    assert [e.text for e in numerator.iter(M + "mi")] == ["x", "k"]
    assert "".join(e.text or "" for e in denominator.iter()).replace(" ", "") == "(2k+1)!"
    assert ElementTree.fromstring(tex_to_mathml("x")).get("display") == "inline"


def test_aligned_becomes_a_table_of_rows_without_stray_ampersands():
    root = ElementTree.fromstring(tex_to_mathml(r"\begin{aligned} a &= b \\ c &= d \end{aligned}", display=True))
    assert len(list(root.iter(M + "mtr"))) == 2
    assert "&" not in "".join(root.itertext())


def test_spaced_as_tex_does_function_names_unary_signs_and_bars():
    def parts(tex):
        return [(e.tag[len(M):], e.text, e.get("form"), e.get("lspace")) for e in ElementTree.fromstring(
            tex_to_mathml(tex)).iter() if e.tag[len(M):] in ("mi", "mo", "mspace", "mn")]
    assert parts(r"\sinh x")[:3] == [("mi", "sinh", None, None), ("mspace", None, None, None), ("mi", "x", None, None)]
    assert ("mspace", None, None, None) not in parts(r"\sinh(x)")
    assert ("mo", "\u2212", "prefix", None) in parts("[-2, 2]")
    assert ("mo", "\u2212", None, None) in parts("(a) - b")  # after a closing bracket: binary
    assert [p for p in parts("|x|") if p[0] == "mo"] == [("mo", "|", None, "0")] * 2


@pytest.mark.parametrize("tex, start", [(r"\notacommand{x}", r"\notacommand not supported"),
                                        (r"\text{a & b}", "cannot typeset")])  # the MathML made is not well-formed
def test_tex_that_would_show_raw_or_break_the_page_is_refused(tex, start):
    rejects(lambda: tex_to_mathml(tex), ValueError, start)


def test_check_cells_fold_whole_other_code_folds_parameters_and_tagged_cells_stay():
    def cell(kind, *tags):
        return {"cell_type": kind, "metadata": {"tags": list(tags)}, "source": ""}
    notebook = {"cells": [cell("markdown"), cell("code", "parameters"), cell("code"), cell("code", "check"),
                          cell("code", "remove-cell"), cell("code", "answers")]}
    tags = [c["metadata"]["tags"] for c in fold_cells(notebook)["cells"]]
    assert tags == [[], ["parameters"], ["hide-input"], ["check", "hide-cell"], ["remove-cell"],
                    ["answers", "hide-input"]]


def test_code_in_a_beyond_the_assignment_section_folds_whole_up_to_the_next_heading_of_its_level():
    def cell(kind, source=""):
        return {"cell_type": kind, "metadata": {}, "source": source}
    notebook = {"cells": [cell("markdown", "## Part (c)"), cell("code"),
                          cell("markdown", "Text.\n\n## Beyond the assignment: other functions"), cell("code"),
                          cell("markdown", "### A subsection"), cell("code"),
                          cell("markdown", "## Part (d)"), cell("code")]}
    tags = [c["metadata"]["tags"] for c in fold_cells(notebook)["cells"] if c["cell_type"] == "code"]
    assert tags == [["hide-input"], ["hide-cell"], ["hide-cell"], ["hide-input"]]
