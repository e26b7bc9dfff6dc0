"""Small, deterministic output objects for notebooks: tables and LaTeX.

Both render as HTML/LaTeX in Jupyter and as plain text elsewhere, and their
text is a pure function of their content, so nbval can compare it exactly.
"""

from __future__ import annotations

import html
from dataclasses import dataclass
from typing import Sequence


@dataclass(frozen=True)
class Table:
    """A table of already-formatted cells.  Build it with :func:`table`."""

    headers: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]
    caption: str = ""

    def __str__(self) -> str:
        cols = [self.headers, *self.rows]
        widths = [max(len(r[i]) for r in cols) for i in range(len(self.headers))]
        line = lambda r: "  ".join(c.rjust(w) for c, w in zip(r, widths))  # noqa: E731
        out = [self.caption] if self.caption else []
        out += [line(self.headers), "  ".join("-" * w for w in widths), *(line(r) for r in self.rows)]
        return "\n".join(out)

    __repr__ = __str__

    def _repr_html_(self) -> str:
        esc = html.escape
        head = "".join(f"<th>{esc(h)}</th>" for h in self.headers)
        body = "".join("<tr>" + "".join(f"<td>{esc(c)}</td>" for c in r) + "</tr>" for r in self.rows)
        cap = f"<caption>{esc(self.caption)}</caption>" if self.caption else ""
        return f'<table class="companion-table">{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'


def _fmt(value: object, floatfmt: str) -> str:
    if isinstance(value, bool) or value is None:
        return str(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return format(value, floatfmt)
    try:  # numpy scalars
        import numpy as np

        if isinstance(value, np.integer):
            return str(int(value))
        if isinstance(value, np.floating):
            return format(float(value), floatfmt)
    except ImportError:  # pragma: no cover
        pass
    return str(value)


def table(headers: Sequence[str], rows: Sequence[Sequence[object]], *, floatfmt: str = ".6g",
          caption: str = "") -> Table:
    """Make a :class:`Table`; floats are formatted with ``floatfmt`` (a ``format`` spec)."""
    headers = tuple(str(h) for h in headers)
    out = []
    for i, row in enumerate(rows):
        row = tuple(_fmt(v, floatfmt) for v in row)
        if len(row) != len(headers):
            raise ValueError(f"rows[{i}]: has {len(row)} cells, expected {len(headers)} (one per header)")
        out.append(row)
    return Table(headers, tuple(out), caption)


@dataclass(frozen=True)
class Math:
    """A displayed equation; renders with MathJax in Jupyter and as LaTeX source in plain text."""

    latex: str

    def __str__(self) -> str:
        return self.latex

    __repr__ = __str__

    def _repr_latex_(self) -> str:
        return f"$$ {self.latex} $$"


def math(latex: str) -> Math:
    """Wrap a LaTeX string (without ``$`` delimiters) for display."""
    if not isinstance(latex, str):
        raise TypeError(f"latex: need a str, got {type(latex).__name__}")
    if not latex.strip():
        raise ValueError("latex: need a non-empty LaTeX string")
    return Math(latex.strip())
