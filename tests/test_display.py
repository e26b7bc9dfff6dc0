import numpy as np
import pytest

from helpers.display import math, table


def test_table_formats_floats_and_ints_and_aligns():
    t = table(["n", "error"], [(2, 0.5), (np.int64(3), np.float64(0.25))], floatfmt=".3f")
    assert t.rows == (("2", "0.500"), ("3", "0.250"))
    lines = str(t).splitlines()
    assert len({len(line) for line in lines}) == 1  # every line padded to one width
    assert "<td>0.250</td>" in t._repr_html_()


def test_table_escapes_html():
    assert "&lt;b&gt;" in table(["x"], [("<b>",)])._repr_html_()


def test_table_rejects_ragged_rows():
    with pytest.raises(ValueError, match=r"rows\[1\]"):
        table(["a", "b"], [(1, 2), (3,)])


def test_table_needs_headers():
    with pytest.raises(ValueError, match="headers"):
        table([], [])


def test_math_wraps_latex():
    assert math(r" \frac{1}{2} ")._repr_latex_() == r"$$ \frac{1}{2} $$"
    with pytest.raises(ValueError, match="latex"):
        math("  ")
