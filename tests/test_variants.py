"""Notebooks 01 and 02 on problems they were not written for, run through papermill as a student would
(``papermill -p NAME VALUE``), with what they print checked against closed forms and known formulas."""

import os
import re
import sys
from fractions import Fraction
from pathlib import Path

import papermill
import sympy as sp

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"


def run(name: str, tmp_path: Path, monkeypatch, **parameters) -> list:
    """Execute notebooks/<name>.ipynb with ``parameters`` in a kernel of this interpreter; its code cells."""
    monkeypatch.setenv("PATH", str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", ""))
    out = papermill.execute_notebook(NOTEBOOKS / f"{name}.ipynb", tmp_path / f"{name}.ipynb", parameters=parameters,
                                     cwd=str(NOTEBOOKS), progress_bar=False, log_output=False)
    return [c for c in out.cells if c.cell_type == "code"]


def text(cell) -> str:
    """Everything a cell printed or displayed as plain text."""
    parts = []
    for o in cell.get("outputs", []):
        parts.append(o.get("text", "") or o.get("data", {}).get("text/plain", ""))
    return "\n".join(parts)


def tagged(cells, tag: str) -> list:
    return [c for c in cells if tag in c.get("metadata", {}).get("tags", [])]


def answer(cells, part: str) -> tuple[str, str]:
    """The (official, ours) columns of one row of the answers table."""
    for line in text(tagged(cells, "answers")[0]).splitlines():
        if line.strip().startswith(part):
            columns = re.split(r"\s{2,}", line.strip())
            return columns[1], columns[2]
    raise AssertionError(f"no row {part!r} in the answers table")


def test_01_on_sqrt_over_0_1_degree_1(tmp_path, monkeypatch):
    # Closed form: the best line for sqrt on [0, 1] is x + 1/8, error 1/8, alternating at 0, 1/4, 1.
    cells = run("01_approximating_sinh", tmp_path, monkeypatch, FUNCTION="sqrt(x)", LOWER=0, UPPER=1, DEGREE=1)
    assert answer(cells, "(c) L_inf error") == ("—", "0.1250")
    assert answer(cells, "(c) best uniform p(x)") == ("—", "0.1250 + 1.0000 x")
    assert answer(cells, "(c) alternation points") == ("—", "0.0000, 0.2500, 1.0000")
    # least squares, from the normal equations on [0, 1] (Hilbert matrix): p = 4/15 + 4/5 x
    assert answer(cells, "(d) least-squares p(x)") == ("—", "0.2667 + 0.8000 x")
    lower, upper = map(float, re.match(r"([\d.]+) <= E_1\(f\) <= ([\d.]+)", text(tagged(cells, "check")[1])).groups())
    assert abs(lower - 0.125) < 1e-11 and abs(upper - 0.125) < 1e-11       # de la Vallée Poussin bounds meet at 1/8
    assert "the route p = f(c) + beta (x - c) applies: False" in "\n".join(text(c) for c in cells)


def exact_samples(f, xs, digits: int = 15) -> str:
    """f at the rational points xs, each rounded to ``digits`` significant digits (the data file's text)."""
    return " ".join(f"{float(f(t)):.{digits - 1}e}" for t in xs) + "\n"


def test_02_on_a_generated_file_with_another_break_and_grid(tmp_path, monkeypatch):
    # Known formula: a quadratic up to x = 5/2, then the same plus (x - 5/2)^3 / 4, which keeps f, f' and f''
    # continuous (C^2; only f''' jumps, by 3/2: Delta^2 has no step, Delta^3 steps, Delta^4 bursts at x = 5/2),
    # sampled at x_i = 1 + i/20, i = 0..60 (on [1, 4]), written with 15 significant digits.
    x = sp.Symbol("x")
    left = 3 - x + 2 * x**2
    right = sp.expand(left + (x - sp.Rational(5, 2)) ** 3 / 4)
    xs = [1 + Fraction(i, 20) for i in range(61)]
    f = lambda t: left.subs(x, sp.Rational(t.numerator, t.denominator)) if t <= Fraction(5, 2) else \
        right.subs(x, sp.Rational(t.numerator, t.denominator))
    data = tmp_path / "generated.txt"
    data.write_text(exact_samples(f, xs))
    cells = run("02_identifying_a_function", tmp_path, monkeypatch, DATA=str(data), X0=1.0, STEP=0.05, DIGITS=15)
    table = text(tagged(cells, "answers")[0])
    assert re.search(r"breakpoints\s+—\s+2\.5\s", table)
    found = [re.search(rf"piece {k}\s+—\s+(.*?)\s+for (.*?)\s{{2,}}", table).groups() for k in (1, 2)]
    assert [where for _, where in found] == ["1 <= x <= 2.5", "2.5 < x <= 4"]
    for (formula, _), truth in zip(found, (left, right)):
        assert sp.expand(sp.sympify(formula.replace("^", "**"), locals={"x": x}) - truth) == 0, formula
    # the assignment's route (differences, then lstsq on 1, x, x^2 and 1, x, x^2, x^3) finds the same fractions
    assert "identify and the route agree exactly: True" in text(tagged(cells, "check")[-1])
