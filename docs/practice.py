"""``python docs/practice.py [--out DIR] [--chapters DIR] [notebooks...]``: the chapters with their solutions
blanked (default: those of notebooks/ with solution regions, into practice/); unbalanced markers refused first;
writes atomic."""

import argparse
import re
from pathlib import Path

import nbformat

from helpers.atomic import write_atomic

ROOT = Path(__file__).resolve().parent.parent
# nbgrader's markers, group 1 the indentation kept, group 3 BEGIN or END; in Markdown also inside an HTML comment
# (<!-- ### BEGIN SOLUTION -->), which Jupyter and the site do not show
MARKER = re.compile(r"^([ \t]*)(<!-- )?### (BEGIN|END) SOLUTION(?(2) -->)[ \t]*$", re.MULTILINE)
FILLER = {"code": ["# YOUR CODE HERE", "raise NotImplementedError"], "markdown": ["YOUR ANSWER HERE"]}


def blank(source: str, where: str, filler: list[str]) -> str:
    """``source`` with each solution region replaced by ``filler``; ValueError naming ``where`` if unbalanced."""
    out, inside = [], False
    for line in source.splitlines():
        marker = MARKER.match(line)
        if marker and (marker[3] == "BEGIN") == inside:
            raise ValueError(f"{where}: {line.strip()!r} {'inside a region' if inside else 'without a BEGIN'}")
        if marker:
            inside = marker[3] == "BEGIN"
            out += [marker[1] + text for text in filler] if inside else []
        elif not inside:
            out.append(line)
    if inside:
        raise ValueError(f"{where}: '### BEGIN SOLUTION' without an '### END SOLUTION'")
    return "\n".join(out)


def practice(nb: nbformat.NotebookNode, name: str) -> nbformat.NotebookNode:
    """A copy of ``nb``: each region from ``### BEGIN SOLUTION`` to ``### END SOLUTION`` (nbgrader's markers) in code
    and Markdown replaced by :data:`FILLER`, indented alike; the ``answers`` cell, outputs, execution counts gone."""
    nb = nbformat.from_dict(nb)  # copies every dict and list
    numbered = [(k, c) for k, c in enumerate(nb.cells, start=1) if "answers" not in c.metadata.get("tags", [])]
    for number, cell in numbered:  # cells numbered as in the chapter, from 1
        if cell.cell_type in FILLER:
            cell.source = blank(cell.source, f"{name}, cell {number}", FILLER[cell.cell_type])
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
    nb.cells = [cell for _, cell in numbered]
    return nb


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python docs/practice.py", description="Write the practice notebooks.")
    parser.add_argument("--out", type=Path, default=ROOT / "practice", help="folder to write (default: practice/)")
    parser.add_argument("--chapters", type=Path, default=ROOT / "notebooks",
                        help="folder of chapters (default: notebooks/)")
    parser.add_argument("notebooks", nargs="*", type=Path, help="default: those of --chapters with solution regions")
    args = parser.parse_args(argv)
    paths = args.notebooks or sorted(args.chapters.glob("[0-9]*.ipynb"))
    try:  # every notebook read and checked before anything is written
        read = {p: nbformat.read(p, as_version=4) for p in paths}
        books = {p: practice(nb, p.name) for p, nb in read.items()
                 if args.notebooks or any(MARKER.search(cell.source) for cell in nb.cells)}
    except (OSError, ValueError) as exc:
        raise SystemExit(f"practice: {exc}") from None
    for path, nb in books.items():
        args.out.mkdir(parents=True, exist_ok=True)
        write_atomic(args.out / path.name, nbformat.writes(nb) + "\n")
    print(f"practice notebooks written to {args.out}: {', '.join(p.name for p in books) or 'none'}")


if __name__ == "__main__":
    main()
