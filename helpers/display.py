"""Deterministic output objects for notebooks: a :class:`Table` (drawn by ``tabulate``) shows as a Markdown table
in Jupyter and on the site, so a cell may hold math (``"$\\beta x$"``), and as aligned text elsewhere; a :class:`Math`
shows as a displayed equation. Their text is a pure function of their content, so nbval compares it exactly.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from tabulate import tabulate

from helpers import checks


def _markdown_cell(text: str) -> str:
    """``text`` for a Markdown table cell: shown as written (``x**2``, ``a_b``, ``<T6, T7>``) but for its ``$…$``
    math, which is typeset; a ``|`` is escaped everywhere, or it would end the cell."""
    parts = re.split(r"(\$[^$]+\$)", text)  # odd indices: the math
    text = "".join(part if k % 2 else re.sub(r"([\\`*_<>\[\]])", r"\\\1", part) for k, part in enumerate(parts))
    return text.replace("|", r"\|")


@dataclass(frozen=True)
class Table:
    """A table of formatted cells, the first column left-aligned, the others right. Build it with :func:`table`."""

    headers: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    caption: str = ""

    def _draw(self, fmt: str, escape=str) -> str:
        """In tabulate's ``fmt``, every cell and the caption passed through ``escape``; the caption above."""
        rows = [[escape(cell) for cell in row] for row in self.rows]
        align = ("left",) + ("right",) * (len(self.headers) - 1)
        text = tabulate(rows, [escape(h) for h in self.headers], tablefmt=fmt, disable_numparse=True, colalign=align)
        if not self.caption:
            return text
        gap = "\n" if fmt == "simple" else "\n\n"  # Markdown needs a blank line before a table
        return f"{escape(self.caption)}{gap}{text}"

    def __str__(self) -> str:
        return self._draw("simple")

    __repr__ = __str__

    def _repr_markdown_(self) -> str:
        return self._draw("pipe", _markdown_cell)


def table(headers: Sequence[str], rows: Sequence[Sequence[object]], *, floatfmt: str = ".6g",
          caption: str = "") -> Table:
    """A :class:`Table`: floats (Python's and numpy's) formatted with ``floatfmt``, everything else with ``str``;
    ValueError for a row whose length is not the headers'."""
    headers = tuple(str(h) for h in headers)
    out = []
    for i, row in enumerate(rows):
        checks.length(row, f"rows[{i}]", len(headers), "cells (one per header)")
        out.append(tuple(format(float(v), floatfmt) if isinstance(v, (float, np.floating)) else str(v) for v in row))
    return Table(headers, tuple(out), caption)


@dataclass(frozen=True)
class Math:
    """A displayed equation: typeset in Jupyter and on the site, its LaTeX source in plain text."""

    latex: str

    def __str__(self) -> str:
        return self.latex

    __repr__ = __str__

    def _repr_latex_(self) -> str:
        return f"$$ {self.latex} $$"


def math(latex: str) -> Math:
    """Wrap a LaTeX string (without ``$`` delimiters) for display."""
    return Math(latex.strip())
