"""``python docs/practice.py [--out DIR] [notebooks...]`` writes the practice notebooks (default: notebooks/ into
practice/): in code cells each region from ``### BEGIN SOLUTION`` to ``### END SOLUTION`` (nbgrader's markers)
becomes ``# YOUR CODE HERE`` and ``raise NotImplementedError``; the ``answers`` cell, outputs and execution
counts go. Unbalanced markers are refused, naming notebook and cell; writes are atomic and keep the mode."""

import argparse
import os
import re
import sys
import tempfile
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parent.parent
MARKER = re.compile(r"^([ \t]*)### (BEGIN|END) SOLUTION[ \t]*$")  # group 1: the indentation kept


def blank(source: str, where: str) -> tuple[str, int]:
    """``source`` with each solution region replaced, and how many there were; ValueError if unbalanced."""
    out, inside, regions = [], False, 0
    for line in source.splitlines():
        marker = MARKER.match(line)
        if marker and (marker[2] == "BEGIN") == inside:
            raise ValueError(f"{where}: {line.strip()!r} {'inside a region' if inside else 'without a BEGIN'}")
        if marker:
            inside = marker[2] == "BEGIN"
            regions += inside
            out += [marker[1] + "# YOUR CODE HERE", marker[1] + "raise NotImplementedError"] if inside else []
        elif not inside:
            out.append(line)
    if inside:
        raise ValueError(f"{where}: '### BEGIN SOLUTION' without an '### END SOLUTION'")
    return "\n".join(out), regions


def practice(nb: nbformat.NotebookNode, name: str) -> tuple[nbformat.NotebookNode, int]:
    """The practice edition of ``nb`` (a copy) and its number of solution regions."""
    nb, total = nbformat.from_dict(nb), 0  # from_dict copies every dict and list
    numbered = [(k, c) for k, c in enumerate(nb.cells, start=1) if "answers" not in c.metadata.get("tags", [])]
    for number, cell in numbered:  # cells numbered as in the chapter, from 1
        if cell.cell_type == "code":
            cell.source, regions = blank(cell.source, f"{name}, cell {number}")
            cell.outputs, cell.execution_count, total = [], None, total + regions
    nb.cells = [cell for _, cell in numbered]
    return nb, total


def write_atomic(nb: nbformat.NotebookNode, path: Path, source: Path) -> None:
    """Write ``nb`` to ``path`` by a temporary file renamed over it, with the mode of ``path`` (or ``source``)."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            nbformat.write(nb, handle)
        os.chmod(tmp, (path if path.exists() else source).stat().st_mode & 0o7777)
        os.replace(tmp, path)
    except BaseException:  # nothing half-written is left behind
        os.unlink(tmp)
        raise


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(prog="python docs/practice.py", description="Write the practice notebooks.")
    parser.add_argument("--out", type=Path, default=ROOT / "practice", help="folder to write (default: practice/)")
    parser.add_argument("notebooks", nargs="*", type=Path, help="default: every notebook in notebooks/")
    args = parser.parse_args(argv)
    paths = args.notebooks or sorted((ROOT / "notebooks").glob("[0-9]*.ipynb"))
    try:  # every notebook read and checked before anything is written
        books = [(path, *practice(nbformat.read(path, as_version=4), path.name)) for path in paths]
    except (OSError, ValueError) as exc:
        sys.exit(f"practice: {exc}")
    for path, nb, regions in books:
        if regions:
            args.out.mkdir(parents=True, exist_ok=True)
            write_atomic(nb, args.out / path.name, path)
        print(f"{path.name}: " + (f"{regions} solution regions blanked" if regions else "no solution region, skipped"))


if __name__ == "__main__":
    main()
