"""Execute the notebooks and write the static site, or refresh their stored outputs.

Usage::

    python -m helpers.render                 # execute every notebook into site/ (committed notebooks untouched)
    python -m helpers.render --out DIR       # the same, into DIR
    python -m helpers.render --notebooks DIR # render the notebooks of another folder
    python -m helpers.render --stored        # render the stored outputs, without executing (preview)
    python -m helpers.render --figures DIR   # write the README figures to DIR (default docs/figures/)
    python -m helpers.render --refresh [NB …] # re-execute notebooks in place, storing fresh outputs for nbval

The site (``index.html``, one page per notebook, ``style.css``, ``figures/``, ``thumbs/``,
``fonts/``) is laid out by :mod:`helpers.site`.  Rendering the companion's own ``notebooks/``
also refreshes ``docs/figures/NN_name.png``: one figure per notebook (its
``metadata.companion.figure``, 1-based, else its first) for the README.

Every notebook runs top to bottom in a fresh kernel started with this
interpreter (so the pinned environment is the one used), with the
notebook's own folder as working directory.  Refreshing strips timing
metadata so a re-run that changes nothing leaves the file byte-identical.
"""

from __future__ import annotations

import argparse
import io
import os
import shutil
import sys
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import nbformat
from nbclient.exceptions import CellExecutionError

from helpers.site import (ASSETS, FIGURE_DIR, THUMB_DIR, github_math_problems, index_document, notebook_page,
                          page_document, raw_tex, stylesheet, visible_text)

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOK_DIR = ROOT / "notebooks"
FIGURES_DIR = ROOT / "docs" / "figures"  # one figure per notebook, shown by the README
CELL_TIMEOUT = 600  # seconds
THUMB_WIDTH = 440  # pixels: index-card thumbnails
DEFAULT_TITLE = "Notebook companion"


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
    try:
        client.execute()
    finally:  # the client does not stop a kernel it was handed
        if km.has_kernel:
            km.shutdown_kernel(now=True)
    for cell in nb.cells:  # keep stored notebooks free of per-run noise
        cell.metadata.pop("execution", None)
    return nb


def refresh(paths: list[Path]) -> None:
    """Re-execute ``paths`` in place, storing their outputs (what nbval compares against)."""
    for path in paths:
        print(f"executing {path.name} …", flush=True)
        nb = execute(path)
        nbformat.write(nb, path)


@dataclass(frozen=True)
class Intro:
    """What the index says first: the site's ``title`` and a markdown ``text`` about the companion."""

    title: str
    text: str


def site_intro(readme: Path = ROOT / "README.md") -> Intro:
    """The index's title and intro: the README's ``# `` heading and the paragraph under it."""
    if not Path(readme).is_file():
        return Intro(DEFAULT_TITLE, "")
    lines = Path(readme).read_text(encoding="utf-8").splitlines()
    start = next((i for i, ln in enumerate(lines) if ln.startswith("# ")), None)
    if start is None:
        return Intro(DEFAULT_TITLE, "")
    paragraph: list[str] = []
    for line in lines[start + 1:]:
        if line.strip() and not line.startswith("#"):
            paragraph.append(line)
        elif paragraph or line.startswith("#"):
            break
    return Intro(lines[start][2:].strip(), "\n".join(paragraph))


def _write_if_changed(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` unless it already holds exactly these bytes (keeps mtimes and git quiet)."""
    if not path.is_file() or path.read_bytes() != data:
        path.write_bytes(data)


def _thumbnail(png: bytes, width: int = THUMB_WIDTH) -> bytes:
    """A PNG of ``png`` scaled down to ``width`` pixels (never up), aspect ratio kept."""
    from PIL import Image

    with Image.open(io.BytesIO(png)) as image:
        image = image.convert("RGBA")
        if image.width > width:
            image = image.resize((width, round(image.height * width / image.width)), Image.LANCZOS)
        buffer = io.BytesIO()
        image.save(buffer, format="PNG")
    return buffer.getvalue()


def check_math(paths: list[Path]) -> list[str]:
    """Warnings for markdown math that GitHub may not render, as ``file cell N line M: problem``."""
    warnings = []
    for path in paths:
        nb = nbformat.read(path, as_version=4)
        for number, cell in enumerate(nb.cells, 1):
            if cell.cell_type == "markdown":
                warnings += [f"{path.name} cell {number} {p}" for p in github_math_problems(cell.source)]
    return warnings


def build_site(out: Path, paths: list[Path], figures: Path | None = None, *, run: bool = True,
               jobs: int = 1) -> Path:
    """Write the site into ``out``: one page per notebook, ``index.html``, ``style.css``, figures, fonts.

    Each notebook is executed in a fresh kernel, ``jobs`` kernels at a time (``run=False``
    renders the stored outputs instead).  With ``figures`` a folder, each notebook's cover figure is also written there as
    ``{notebook stem}.png`` (for the README).  Raises ValueError if a page would show raw TeX.
    """
    out = Path(out)
    if not paths:
        raise ValueError("paths: no notebooks to render")
    def load(path: Path) -> nbformat.NotebookNode:
        print(f"{'executing' if run else 'reading stored outputs of'} {path.name} …", flush=True)
        if not run:
            return nbformat.read(path, as_version=4)
        try:
            return execute(path)
        except CellExecutionError as exc:
            raise RuntimeError(f"{path.name}: a cell failed\n{exc}") from None

    if jobs < 1:
        raise ValueError(f"jobs: need at least 1 kernel at a time, got {jobs}")
    with ThreadPoolExecutor(max_workers=jobs) as pool:  # each notebook has its own kernel process
        notebooks = list(pool.map(load, paths))
    pages = [notebook_page(nb, path.stem) for nb, path in zip(notebooks, paths)]
    intro = site_intro()
    site_title = intro.title
    documents = {page.filename: page_document(page, pages[i - 1] if i else None,
                                              pages[i + 1] if i + 1 < len(pages) else None, site_title)
                 for i, page in enumerate(pages)}
    documents["index.html"] = index_document(pages, site_title, intro.text)
    for name, document in documents.items():
        leftover = raw_tex(visible_text(document))
        if leftover:
            raise ValueError(f"{name}: TeX left untypeset in the page: {leftover[:5]}")
    for sub in (FIGURE_DIR, THUMB_DIR):  # only now that every page is sound: replace the old site
        (out / sub).mkdir(parents=True, exist_ok=True)
        for stale in (out / sub).glob("*.png"):
            stale.unlink()
    for page in pages:
        for figure in page.figures:
            (out / FIGURE_DIR / figure.name).write_bytes(figure.png)
        if page.cover is not None:
            cover = page.figures[page.cover].png
            (out / page.thumbnail).write_bytes(_thumbnail(cover))
            if figures is not None:
                Path(figures).mkdir(parents=True, exist_ok=True)
                _write_if_changed(Path(figures) / f"{page.slug}.png", cover)
    for name, document in documents.items():
        (out / name).write_text(document, encoding="utf-8")
    (out / "style.css").write_text(stylesheet(), encoding="utf-8")
    shutil.copytree(ASSETS / "fonts", out / "fonts", dirs_exist_ok=True)
    return out / "index.html"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m helpers.render", description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "site", help="site folder (default: site/)")
    parser.add_argument("--notebooks", type=Path, default=NOTEBOOK_DIR, metavar="DIR",
                        help="folder of the notebooks to render or refresh (default: notebooks/)")
    parser.add_argument("--figures", type=Path, default=None, metavar="DIR",
                        help="where to write one figure per notebook (default: docs/figures/ when rendering "
                             "the companion's own notebooks/, else nowhere)")
    parser.add_argument("--stored", action="store_true",
                        help="render the stored outputs instead of executing the notebooks (quick preview)")
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), metavar="N",
                        help="notebooks executed at the same time (default: 2, or 1 on one core)")
    parser.add_argument("--refresh", nargs="*", type=Path, metavar="NB",
                        help="re-execute these notebooks (default: all) in place instead of building the site")
    args = parser.parse_args(argv)
    if args.refresh is not None:
        refresh(args.refresh or notebook_paths(args.notebooks))
        return 0
    paths = notebook_paths(args.notebooks)
    for warning in check_math(paths):
        print(f"warning: {warning} (GitHub may not render it)", file=sys.stderr)
    figures = args.figures
    if figures is None and args.notebooks.resolve() == NOTEBOOK_DIR:
        figures = FIGURES_DIR
    try:
        index = build_site(args.out, paths, figures, run=not args.stored, jobs=args.jobs)
    except (ValueError, RuntimeError) as exc:
        print(f"python -m helpers.render: {exc}", file=sys.stderr)
        return 1
    print(f"site written: {index}")
    if figures is not None:
        print(f"README figures: {figures}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
