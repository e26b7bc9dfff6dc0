"""Refresh what is committed from the notebooks: their stored outputs, or the README's figures.

Usage (from the repository root)::

    python docs/refresh.py                          # re-execute every notebook, store its outputs
    python docs/refresh.py notebooks/01_*.ipynb     # only these
    python docs/refresh.py --figures                # docs/figures/NN_name.png from the stored outputs

Each notebook runs top to bottom in a fresh kernel started with this interpreter (the pinned
environment), in its own folder, with figures drawn inline whatever ``MPLBACKEND`` says.  It is
written to a temporary file beside it and renamed over it, without execution timing metadata, so a
run that changes nothing leaves the file byte-identical.  A notebook whose cell fails is left exactly
as it was; the run goes on with the others, names the failing cell, and ends with the lists of
notebooks refreshed and not refreshed (exit status 1 if any failed).

``--figures`` writes, for each notebook, the figure its ``metadata.companion.figure`` names (1-based,
else its first) from its stored outputs to ``docs/figures/{stem}.png``, rewriting only those that
changed.  It executes nothing; refresh the notebooks first.
"""

from __future__ import annotations

import argparse
import base64
import os
import sys
import tempfile
from pathlib import Path

import nbformat

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = ROOT / "notebooks"
FIGURES = ROOT / "docs" / "figures"
CELL_TIMEOUT = 600  # seconds
INLINE_BACKEND = "module://matplotlib_inline.backend_inline"
PROG = "python docs/refresh.py"


class Refused(Exception):
    """A bad argument, found before anything runs; the message is one line."""


class CellFailed(Exception):
    """A cell raised while the notebook ran; the message names the notebook and the cell."""


def notebook_paths(folder: Path = NOTEBOOKS) -> list[Path]:
    """The notebooks of ``folder`` in reading order (file-name order)."""
    return sorted(p for p in Path(folder).glob("*.ipynb") if not p.name.startswith(("_", ".")))


def check_notebooks(paths: list[Path]) -> None:
    """Each of ``paths`` is an existing notebook file."""
    if not paths:
        raise Refused(f"no notebooks in {NOTEBOOKS}")
    for path in paths:
        if path.is_dir():
            raise Refused(f"{path}: is a folder, not a notebook")
        if not path.is_file():
            raise Refused(f"{path}: no such notebook")
        if path.suffix != ".ipynb":
            raise Refused(f"{path}: not a notebook (.ipynb)")


def check_writable(paths: list[Path]) -> None:
    """Each of ``paths`` is an existing notebook in a folder we can write (for the temporary file)."""
    check_notebooks(paths)
    for path in paths:
        if not (os.access(path, os.W_OK) and os.access(path.parent, os.W_OK | os.X_OK)):
            raise Refused(f"{path}: cannot write it (read-only checkout?)")


def execute(path: Path) -> nbformat.NotebookNode:
    """The notebook at ``path`` run top to bottom in a fresh kernel, without timing metadata."""
    from jupyter_client.manager import KernelManager
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError

    nb = nbformat.read(path, as_version=4)
    env = dict(os.environ, MPLBACKEND=INLINE_BACKEND)
    km = KernelManager(kernel_name="python3")
    km.kernel_spec.argv[0] = sys.executable  # this interpreter, not whatever 'python' is on PATH
    client = NotebookClient(nb, km=km, timeout=CELL_TIMEOUT, record_timing=False,
                            resources={"metadata": {"path": str(path.parent)}})
    try:
        client.execute(env=env)
    except CellExecutionError as exc:
        number, cell = next(((k, c) for k, c in enumerate(nb.cells, 1)
                             if any(o.get("output_type") == "error" for o in c.get("outputs", []))), (None, None))
        where = f"cell {number} ({_first_line(cell.source)!r})" if cell is not None else "a cell"
        error = next((f"{o.ename}: {o.evalue}" for o in cell.outputs if o.output_type == "error"), "")
        raise CellFailed(f"{path}: {where} failed: {error or str(exc).splitlines()[-1]}") from None
    finally:  # the client does not stop a kernel it was handed
        if km.has_kernel:
            km.shutdown_kernel(now=True)
    for cell in nb.cells:  # keep stored notebooks free of per-run noise
        cell.metadata.pop("execution", None)
        if cell.cell_type == "code":
            cell.outputs = coalesce_streams(cell.outputs)
    return nb


def coalesce_streams(outputs: list) -> list:
    """Consecutive stream outputs of one name (stdout, stderr) merged into one, as nbval compares them: how a
    print is cut into messages depends on when the kernel flushed, which varies from run to run."""
    merged = []
    for out in outputs:
        if merged and out.get("output_type") == "stream" and merged[-1].get("output_type") == "stream" \
                and merged[-1].get("name") == out.get("name"):
            merged[-1]["text"] = merged[-1]["text"] + out["text"]
        else:
            merged.append(out)
    return merged


def _first_line(source: str) -> str:
    return next((line.strip() for line in source.splitlines() if line.strip()), "")[:60]


def write_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as out:
            out.write(data)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def notebook_bytes(nb: nbformat.NotebookNode) -> bytes:
    """``nb`` serialised exactly as ``nbformat.write`` does (so unchanged outputs stay byte-identical)."""
    text = nbformat.writes(nb)
    return (text if text.endswith("\n") else text + "\n").encode("utf-8")


def refresh(paths: list[Path]) -> tuple[list[Path], list[tuple[Path, str]]]:
    """Re-execute ``paths`` in place; return those refreshed and those not, with the reason."""
    check_writable(paths)
    done, failed = [], []
    for path in paths:
        print(f"executing {path} …", flush=True)
        try:
            data = notebook_bytes(execute(path))
        except CellFailed as exc:
            print(f"{PROG}: {exc}; {path.name} left unchanged", file=sys.stderr, flush=True)
            failed.append((path, str(exc)))
            continue
        write_atomic(path, data)
        done.append(path)
    return done, failed


def cover_figure(path: Path) -> bytes | None:
    """The PNG of a notebook's cover figure, from its stored outputs (None if it has no figure)."""
    nb = nbformat.read(path, as_version=4)
    pngs = [o["data"]["image/png"] for c in nb.cells for o in c.get("outputs", [])
            if "image/png" in o.get("data", {})]
    number = nb.metadata.get("companion", {}).get("figure", 1)
    if isinstance(number, bool) or not isinstance(number, int) or not 1 <= number <= max(len(pngs), 1):
        raise Refused(f"{path}: metadata companion.figure = {number!r}, expected 1 to {len(pngs)}")
    return base64.b64decode(pngs[number - 1]) if pngs else None


def refresh_figures(paths: list[Path], folder: Path = FIGURES) -> list[Path]:
    """Write each notebook's cover figure to ``folder/{stem}.png``; return the files that changed."""
    covers = {path: cover_figure(path) for path in paths}  # every notebook checked before any write
    if not os.access(folder, os.W_OK | os.X_OK):
        raise Refused(f"{folder}: cannot write there (read-only checkout?)")
    changed = []
    for path, png in covers.items():
        target = folder / f"{path.stem}.png"
        if png is not None and (not target.is_file() or target.read_bytes() != png):
            write_atomic(target, png)
            changed.append(target)
    return changed


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0])
    parser.add_argument("notebooks", nargs="*", type=Path, metavar="NB",
                        help="notebooks to refresh (default: every notebook in notebooks/)")
    parser.add_argument("--figures", action="store_true",
                        help="write the README's figures (docs/figures/) from the stored outputs instead")
    args = parser.parse_args(argv)
    paths = args.notebooks or notebook_paths()
    try:
        if args.figures:
            check_notebooks(paths)
            changed = refresh_figures(paths)
            print(f"README figures: {len(changed)} rewritten"
                  + "".join(f"\n  {p.relative_to(ROOT) if p.is_relative_to(ROOT) else p}" for p in changed))
            return 0
        done, failed = refresh(paths)
    except Refused as exc:
        print(f"{PROG}: {exc}", file=sys.stderr)
        return 2
    print(f"refreshed ({len(done)}): {', '.join(p.name for p in done) or 'none'}")
    print(f"not refreshed ({len(failed)}): {', '.join(p.name for p, _ in failed) or 'none'}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
