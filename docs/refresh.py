"""Refresh what is committed from the notebooks: their stored outputs, or the README's figures.

Usage (from the repository root)::

    python docs/refresh.py                          # re-execute every notebook, store its outputs
    python docs/refresh.py notebooks/01_*.ipynb     # only these
    python docs/refresh.py --figures                # docs/figures/NN_name.png from the stored outputs

Each notebook runs top to bottom in a fresh kernel of this interpreter (the pinned environment), in its own
folder (nbclient, as nbval runs it), and is written back through a temporary file that keeps the notebook's
file mode, without timing metadata: a run that changes nothing leaves it byte-identical.  A notebook that
cannot be read (a merge conflict, say), cannot be written, or has a failing cell is left as it was; the run
goes on with the others and ends with the lists of notebooks refreshed and not (exit status 1 if any was not).

``--figures`` writes, for each notebook, the figure its ``metadata.companion.figure`` names (1-based, else
its first) from its stored outputs to ``docs/figures/{stem}.png``, rewriting only those that changed.
"""

from __future__ import annotations

import argparse
import base64
import os
import sys
from pathlib import Path

import nbformat
from jupyter_client.manager import KernelManager
from nbclient import NotebookClient
from nbclient.exceptions import CellExecutionError

from helpers.atomic import write_atomic

ROOT = Path(__file__).resolve().parent.parent
FIGURES = ROOT / "docs" / "figures"
PROG = "python docs/refresh.py"


def notebook_paths(folder: Path = ROOT / "notebooks") -> list[Path]:
    """The notebooks of ``folder`` in reading order (file-name order)."""
    return sorted(p for p in Path(folder).glob("*.ipynb") if not p.name.startswith(("_", ".")))


def read_notebook(path: Path) -> nbformat.NotebookNode:
    """The notebook at ``path``; ValueError, in one line, for a file that is not a readable notebook."""
    try:
        return nbformat.read(path, as_version=4)
    except (OSError, ValueError) as exc:  # nbformat's NotJSONError is a ValueError
        raise ValueError(f"{path}: not a readable notebook ({type(exc).__name__}; a merge conflict?)") from None


def execute(path: Path) -> bytes:
    """The notebook at ``path`` run top to bottom in a fresh kernel, serialised as ``nbformat.write`` does."""
    nb = read_notebook(path)
    manager = KernelManager(kernel_name="python3")
    manager.kernel_spec.argv[0] = sys.executable  # this interpreter, not whatever 'python' is on PATH
    try:
        NotebookClient(nb, km=manager, timeout=600, record_timing=False,
                       resources={"metadata": {"path": str(path.parent)}}).execute()
    except CellExecutionError:
        number, error = next((k, o) for k, c in enumerate(nb.cells, 1) for o in c.get("outputs", [])
                             if o.output_type == "error")
        raise ValueError(f"{path}: cell {number} failed: {error.ename}: {error.evalue}") from None
    finally:
        if manager.has_kernel:
            manager.shutdown_kernel(now=True)
    for cell in nb.cells:
        cell.metadata.pop("execution", None)
        if cell.cell_type == "code":
            cell.outputs = merge_streams(cell.outputs)
    return (nbformat.writes(nb).rstrip("\n") + "\n").encode("utf-8")


def merge_streams(outputs: list) -> list:
    """Consecutive outputs of one stream merged, as nbval compares them: where the kernel cut a print into
    messages varies from run to run."""
    merged = []
    for out in outputs:
        if merged and out.output_type == "stream" == merged[-1].output_type and out.name == merged[-1].name:
            merged[-1].text += out.text
        else:
            merged.append(out)
    return merged


def refresh(paths: list[Path]) -> tuple[list[Path], list[str]]:
    """Re-execute ``paths`` in place; return those refreshed, and why each other one was not."""
    done, failed = [], []
    for path in paths:
        print(f"executing {path} …", flush=True)
        try:
            if not (os.access(path, os.W_OK) and os.access(path.parent, os.W_OK)):
                raise ValueError(f"{path}: no such notebook, or cannot write it")
            write_atomic(path, execute(path))
            done.append(path)
        except ValueError as exc:
            print(f"{PROG}: {exc}; left unchanged", file=sys.stderr, flush=True)
            failed.append(str(exc))
    return done, failed


def cover_figure(path: Path) -> bytes | None:
    """The PNG of a notebook's cover figure, from its stored outputs (None if it has no figure)."""
    nb = read_notebook(path)
    pngs = [o.data["image/png"] for c in nb.cells for o in c.get("outputs", []) if "image/png" in o.get("data", {})]
    number = nb.metadata.get("companion", {}).get("figure", 1)
    if pngs and not (type(number) is int and 1 <= number <= len(pngs)):
        raise ValueError(f"{path}: metadata companion.figure = {number!r}, expected 1 to {len(pngs)}")
    return base64.b64decode(pngs[number - 1]) if pngs else None


def refresh_figures(paths: list[Path], folder: Path = FIGURES) -> list[Path]:
    """Write each notebook's cover figure to ``folder/{stem}.png``; return the files that changed."""
    covers = {folder / f"{path.stem}.png": cover_figure(path) for path in paths}  # all checked before any write
    changed = [target for target, png in covers.items()
               if png is not None and (not target.is_file() or target.read_bytes() != png)]
    for target in changed:
        write_atomic(target, covers[target])
    return changed


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("notebooks", nargs="*", type=Path, metavar="NB", help="default: every notebook in notebooks/")
    parser.add_argument("--figures", action="store_true", help="write the README's figures from the stored outputs")
    args = parser.parse_args(argv)
    paths = args.notebooks or notebook_paths()
    if args.figures:
        try:
            changed = refresh_figures(paths)
        except (OSError, ValueError) as exc:
            print(f"{PROG}: {exc}", file=sys.stderr)
            return 1
        print(f"README figures: {len(changed)} rewritten" + "".join(f"\n  {p}" for p in changed))
        return 0
    done, failed = refresh(paths)
    print(f"refreshed ({len(done)}): {', '.join(p.name for p in done) or 'none'}")
    print(f"not refreshed ({len(failed)})" + "".join(f"\n  {reason}" for reason in failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
