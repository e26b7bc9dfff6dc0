"""Small, deterministic output objects for notebooks: tables (drawn by ``tabulate``) and displayed equations.

A :class:`Table` shows as a Markdown table in Jupyter and on the site, so a cell may hold math (``"$\\beta x$"``),
and as aligned plain text elsewhere; a :class:`Math` shows as a displayed equation.  Their text is a pure
function of their content, so nbval compares it exactly.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Sequence

import numpy as np
from tabulate import tabulate

from helpers import checks


@dataclass(frozen=True)
class Table:
    """A table of already-formatted cells (first column left-aligned, the others right).  Build it with
    :func:`table`."""

    headers: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    caption: str = ""

    def _draw(self, fmt: str, headers: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
        align = ("left",) + ("right",) * (len(self.headers) - 1)
        return tabulate(rows, headers, tablefmt=fmt, disable_numparse=True, colalign=align)

    def __str__(self) -> str:
        text = self._draw("simple", self.headers, self.rows)
        return f"{self.caption}\n{text}" if self.caption else text

    __repr__ = __str__

    def _repr_markdown_(self) -> str:
        def escape(cells):
            return [_markdown_cell(c) for c in cells]
        text = self._draw("pipe", escape(self.headers), [escape(r) for r in self.rows])
        return f"{_markdown_cell(self.caption)}\n\n{text}" if self.caption else text


def _markdown_cell(text: str) -> str:
    """``text`` for a Markdown table cell: shown as written (``x**2``, ``a_b``, ``<T6, T7>``), but for its
    ``$…$`` math, which is typeset; a ``|`` is escaped everywhere, or it would end the cell."""
    parts = re.split(r"(\$[^$]+\$)", text)  # odd indices: the math
    text = "".join(part if k % 2 else re.sub(r"([\\`*_<>\[\]])", r"\\\1", part) for k, part in enumerate(parts))
    return text.replace("|", r"\|")


def _cell(value: object, floatfmt: str) -> str:
    return format(float(value), floatfmt) if isinstance(value, (float, np.floating)) else str(value)


def table(headers: Sequence[str], rows: Sequence[Sequence[object]], *, floatfmt: str = ".6g",
          caption: str = "") -> Table:
    """Make a :class:`Table`; floats (Python's and numpy's) are formatted with ``floatfmt`` (a ``format``
    spec), everything else with ``str``.  ValueError for a row whose length is not the headers'."""
    headers = tuple(str(h) for h in headers)
    out = []
    for i, row in enumerate(rows):
        checks.length(row, f"rows[{i}]", len(headers), "cells (one per header)")
        out.append(tuple(_cell(v, floatfmt) for v in row))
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
