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


def test_math_wraps_latex():
    assert math(r" \frac{1}{2} ")._repr_latex_() == r"$$ \frac{1}{2} $$"


#: One row per check: (call, exception, start of the message).
REJECTED = {
    "ragged rows": (lambda: table(["a", "b"], [(1, 2), (3,)]), ValueError, r"rows\[1\]: has 1 cells, expected 2"),
    "latex blank": (lambda: math("  "), ValueError, "latex: need a non-empty LaTeX string"),
    "latex not a str": (lambda: math(0.5), TypeError, "latex: need a str"),
}


@pytest.mark.parametrize("call, error, match", REJECTED.values(), ids=REJECTED.keys())
def test_rejects_bad_input(call, error, match):
    with pytest.raises(error, match="^" + match):
        call()
