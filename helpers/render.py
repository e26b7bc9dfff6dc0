"""Execute the notebooks and write the static site, or refresh their stored outputs.

Usage::

    python -m helpers.render                 # execute every notebook into site/ (committed notebooks untouched)
    python -m helpers.render --out DIR       # the same, into DIR
    python -m helpers.render --refresh [NB …] # re-execute notebooks in place, storing fresh outputs for nbval

Every notebook runs top to bottom in a fresh kernel started with this
interpreter (so the pinned environment is the one used), with the
notebook's own folder as working directory.  Refreshing strips timing
metadata so a re-run that changes nothing leaves the file byte-identical.
"""

from __future__ import annotations

import argparse
import html
import sys
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOK_DIR = ROOT / "notebooks"
CELL_TIMEOUT = 600  # seconds


def notebook_paths(directory: Path = NOTEBOOK_DIR) -> list[Path]:
    """The companion's notebooks, in reading order (their file names start with a number)."""
    directory = Path(directory)
    if not directory.is_dir():
        raise FileNotFoundError(f"notebook folder not found: {directory}")
    return sorted(p for p in directory.glob("*.ipynb") if not p.name.startswith("_"))


def execute(path: Path) -> nbformat.NotebookNode:
    """Run the notebook at ``path`` top to bottom in a fresh kernel and return the executed copy."""
    from jupyter_client.manager import KernelManager
    from nbclient import NotebookClient

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"notebook not found: {path}")
    nb = nbformat.read(path, as_version=4)
    km = KernelManager(kernel_name="python3")
    km.kernel_spec.argv[0] = sys.executable  # this interpreter, not whatever 'python' is on PATH
    client = NotebookClient(nb, km=km, timeout=CELL_TIMEOUT, record_timing=False,
                            resources={"metadata": {"path": str(path.parent)}})
    client.execute()
    for cell in nb.cells:  # keep stored notebooks free of per-run noise
        cell.metadata.pop("execution", None)
    return nb


def refresh(paths: list[Path]) -> None:
    """Re-execute ``paths`` in place, storing their outputs (what nbval compares against)."""
    for path in paths:
        print(f"executing {path.name} …", flush=True)
        nb = execute(path)
        nbformat.write(nb, path)


def summary(nb: nbformat.NotebookNode) -> tuple[str, str]:
    """(title, one-line summary): the first ``# `` heading and ``metadata.companion.summary``."""
    title = ""
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("# "):
                    title = line[2:].strip()
                    break
        if title:
            break
    return title, nb.metadata.get("companion", {}).get("summary", "")


def build_site(out: Path, paths: list[Path]) -> Path:
    """Execute each notebook and write one HTML page per notebook plus ``index.html`` into ``out``."""
    from nbconvert import HTMLExporter

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    exporter = HTMLExporter(template_name="lab")
    entries = []
    for path in paths:
        print(f"rendering {path.name} …", flush=True)
        nb = execute(path)
        body, _ = exporter.from_notebook_node(nb)
        page = path.with_suffix(".html").name
        (out / page).write_text(body, encoding="utf-8")
        entries.append((page, *summary(nb)))
    items = "\n".join(
        f'<li><a href="{html.escape(page)}">{html.escape(title or page)}</a> — {html.escape(text)}</li>'
        for page, title, text in entries)
    index = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>16-811 Assignment 3 companion</title></head>
<body><h1>16-811 Assignment 3 — a notebook companion</h1>
<ol>
{items}
</ol></body></html>
"""
    (out / "index.html").write_text(index, encoding="utf-8")
    return out / "index.html"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m helpers.render", description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "site", help="site folder (default: site/)")
    parser.add_argument("--refresh", nargs="*", type=Path, metavar="NB",
                        help="re-execute these notebooks (default: all) in place instead of building the site")
    args = parser.parse_args(argv)
    if args.refresh is not None:
        refresh(args.refresh or notebook_paths())
        return 0
    index = build_site(args.out, notebook_paths())
    print(f"site written: {index}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
