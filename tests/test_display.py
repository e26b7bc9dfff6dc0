"""helpers.display: tables drawn by tabulate, as plain text and as Markdown (math allowed in cells)."""

import numpy as np

from helpers.display import math, table


def test_table_formats_python_and_numpy_numbers():
    t = table(["n", "error"], [(2, 0.5), (np.int64(3), np.float32(0.25))], floatfmt=".3f")
    assert t.rows == (("2", "0.500"), ("3", "0.250"))


def test_table_text_has_its_caption_then_aligned_columns():
    lines = str(table(["part", "ours"], [("a", 1.5), ("bb", 10)], caption="Answers")).splitlines()
    assert lines[0] == "Answers"
    assert len({len(line) for line in lines[1:]}) == 1  # every line padded to one width
    assert lines[1].split() == ["part", "ours"] and lines[-1].split() == ["bb", "10"]
    assert lines[-1].endswith("10") and lines[-2].endswith("1.5")  # numbers right-aligned


def test_markdown_table_keeps_math_escapes_bars_and_shows_text_as_written():
    md = table(["part", "official"], [("(c) <T_6>", "$|e(x)| \\le 0.43$ for x**2")], caption="2*3*4")._repr_markdown_()
    caption, blank, header, rule, row = md.splitlines()
    assert caption == "2\\*3\\*4" and blank == ""  # not emphasis
    assert [c.strip() for c in header.strip("|").split("|")] == ["part", "official"]
    assert set(rule) <= set("|-:")
    cells = [c.strip() for c in row.replace("\\|", "\0").strip("|").split("|")]
    assert cells == ["(c) \\<T\\_6\\>", "$\0e(x)\0 \\le 0.43$ for x\\*\\*2"]  # math untouched but for its bars


def test_math_wraps_latex():
    assert math(r" \frac{1}{2} ")._repr_latex_() == r"$$ \frac{1}{2} $$"
