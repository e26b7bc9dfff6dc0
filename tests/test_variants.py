"""Notebooks 01 and 02 on problems they were not written for, run through papermill as a student would
(``papermill -p NAME VALUE``), with what they print checked against closed forms and known formulas."""

import os
import re
import sys
from fractions import Fraction
from pathlib import Path

import papermill
import pytest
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
