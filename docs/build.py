"""Build the companion's site with Sphinx + MyST-NB: every notebook executed in a fresh kernel.

Usage (from the repository root)::

    python docs/build.py                  # writes site/ (open site/index.html from disk)
    python docs/build.py --out DIR        # the same, into DIR
    python docs/build.py --notebooks DIR  # the notebooks of another folder

The committed notebooks and every other tracked file are left alone: the build reads the notebooks,
runs them in a temporary folder beside the site (``.site-build-*``) and, only when every notebook ran
and every page was written without a warning, swaps the new site in whole for the old one.  An
interrupted or failed build leaves the previous site as it was.  The kernels draw figures inline
whatever ``MPLBACKEND`` the shell sets.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
INLINE_BACKEND = "module://matplotlib_inline.backend_inline"
PROG = "python docs/build.py"


class BuildError(Exception):
    """The site could not be built; the message is one line for the reader."""


def notebook_paths(folder: Path) -> list[Path]:
    """The notebooks of ``folder`` in reading order (file-name order: 01, 02, …, 05_appendix…)."""
    return sorted(p for p in Path(folder).glob("*.ipynb") if not p.name.startswith(("_", ".")))


def check_arguments(out: Path, notebooks: Path) -> None:
    """Refuse, in one line and before any notebook runs, what would fail after minutes of work."""
    if out.exists() and not out.is_dir():
        raise BuildError(f"--out {out}: is a file, not a folder")
    if not notebooks.is_dir():
        raise BuildError(f"--notebooks {notebooks}: no such folder")
    if not notebook_paths(notebooks):
        raise BuildError(f"--notebooks {notebooks}: no .ipynb notebooks in it")
    parent = out.resolve().parent
    if not parent.is_dir():
        raise BuildError(f"--out {out}: the folder {parent} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK) or (out.exists() and not os.access(out, os.W_OK | os.X_OK)):
        raise BuildError(f"--out {out}: cannot write there (read-only checkout or folder?)")


def swap_in(new: Path, out: Path, attic: Path) -> None:
    """Make the folder ``new`` the site ``out``; the previous site is moved to ``attic`` (then deleted)."""
    if out.exists():
        os.replace(out, attic)
    try:
        os.replace(new, out)
    except OSError:
        if attic.exists():
            os.replace(attic, out)  # put the previous site back
        raise


def this_interpreters_kernel(folder: Path) -> Path:
    """Write a ``python3`` kernelspec that starts this very interpreter (the pinned environment) under
    ``folder/kernels``, and return ``folder``: put first on ``JUPYTER_PATH``, it wins over any other ``python3``
    kernel (a user-level one from another environment, say) when MyST-NB asks for the notebooks' kernel."""
    spec = folder / "kernels" / "python3"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "Python 3 (the companion's environment)", "language": "python"}), encoding="utf-8")
    return folder


def sphinx(source: Path, html: Path, doctrees: Path, jobs: int) -> int:
    """Run sphinx-build (HTML, warnings are errors) and return its exit status."""
    from sphinx.cmd.build import build_main

    return build_main(["-b", "html", "-c", str(DOCS), "-d", str(doctrees), "-j", str(jobs),
                       "-W", "--keep-going", "-q", str(source), str(html)])


def build(out: Path, notebooks: Path, jobs: int = 2) -> Path:
    """Build the site from ``notebooks`` into ``out`` (swapped in whole); return ``out/index.html``."""
    out, notebooks = Path(out), Path(notebooks).resolve()
    check_arguments(out, notebooks)
    os.environ["MPLBACKEND"] = INLINE_BACKEND  # the kernels inherit it: figures inline, Agg or not
    work = Path(tempfile.mkdtemp(prefix=".site-build-", dir=out.resolve().parent))
    jupyter_path = os.environ.get("JUPYTER_PATH")
    try:
        kernels = this_interpreters_kernel(work / "jupyter")
        os.environ["JUPYTER_PATH"] = os.pathsep.join([str(kernels), *filter(None, [jupyter_path])])
        source = work / "source"
        source.mkdir()
        shutil.copy(DOCS / "index.md", source / "index.md")
        (source / "notebooks").symlink_to(notebooks, target_is_directory=True)
        if sphinx(source, work / "html", work / "doctrees", jobs) != 0:
            raise BuildError("the build failed (see the messages above); the previous site is unchanged")
        swap_in(work / "html", out, work / "previous")
    finally:
        if jupyter_path is None:
            os.environ.pop("JUPYTER_PATH", None)
        else:
            os.environ["JUPYTER_PATH"] = jupyter_path
        shutil.rmtree(work, ignore_errors=True)
    return out / "index.html"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=ROOT / "site", metavar="DIR", help="site folder (default: site/)")
    parser.add_argument("--notebooks", type=Path, default=ROOT / "notebooks", metavar="DIR",
                        help="folder of the notebooks (default: notebooks/)")
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), metavar="N",
                        help="notebooks executed at the same time (default: 2, or 1 on one core)")
    args = parser.parse_args(argv)
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # a stopped build still cleans up after itself
    if args.jobs < 1:
        parser.error(f"--jobs {args.jobs}: need at least 1")
    try:
        index = build(args.out, args.notebooks, args.jobs)
    except BuildError as exc:
        print(f"{PROG}: {exc}", file=sys.stderr)
        return 1
    print(f"site written: {index}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
