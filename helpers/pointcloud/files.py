"""Files of problem 4: point clouds in the course's text format, where a notebook finds them, and the
bundled scans' ground truth.

A point-cloud file has one point per line, ``x y z`` in metres separated by white space (the course's files
and ours use single spaces and 5 significant digits); blank lines are ignored.  A bundled scan is two files,
``NAME.txt`` (its points) and ``NAME.truth.json`` (its ground truth, see :func:`truth_json`), written by
:func:`write_scan`; ``python -m helpers.pointcloud --out DIR`` simulates the four scenes of
:mod:`helpers.pointcloud.scenes` and writes both files for each, byte-identical to the committed ``data/``:
points with 5 significant digits (:func:`format_points`), truth floats with 10, so the text does not
depend on the last bits of a floating-point result.

The truth file is JSON: ``scene``, ``seed``, ``points`` (count), ``surfaces`` (each with ``name``,
``planar``, ``normal``, ``offset``, ``roughness``; plane ``normal . p + offset = 0`` in the camera frame,
metres) and ``labels`` (one surface index per point, -1 = unknown), the labels on one line.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import os
import re
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from helpers import checks
from helpers.atomic import write_atomic
from helpers.pointcloud.scenes import SCENE_NAMES, Scan, Surface, Truth, simulate

ROOT = Path(__file__).resolve().parent.parent.parent
#: The bundled scans' folder in a source checkout (and so in an editable install); see :func:`data_folder`.
DATA_DIR = ROOT / "data"
_NAME = re.compile(r"^[A-Za-z0-9_\-]+$")
#: A number as the course's files write it: plain ASCII decimal, optionally with an exponent (nan and inf
#: are read, then refused as not finite).  ``1_000`` and other scripts' digits are not numbers here.
_DECIMAL = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|[+-]?(?:nan|inf|infinity)",
                      re.ASCII | re.IGNORECASE)
_ROW = re.compile(r"at row (\d+)")


def data_folder() -> Path:
    """The folder of the bundled scans: :data:`DATA_DIR` in a source checkout or an editable install, else
    (a package installed without its data) the first ``data/`` holding ``clear_table.txt`` in the current
    folder or one of its parents, such as a notebook's run from ``notebooks/``.  FileNotFoundError naming
    every place looked in."""
    here = Path.cwd()
    places = [DATA_DIR, *(folder / "data" for folder in (here, *here.parents))]
    for place in places:
        if (place / "clear_table.txt").is_file():
            return place
    raise FileNotFoundError(f"the bundled scans (data/clear_table.txt, ...) are not installed with the package: "
                            f"looked in {DATA_DIR} and in data/ of {here} and of each folder above it; run from "
                            "the repository or pass the data folder (data_dir=, --out)")


def format_points(points) -> str:
    """Text of an (N, 3) array in the course's format: "x y z" per line with '%.5g', newline-terminated."""
    p = checks.real_array(points, "points", ndim=2, columns=3)
    return "".join("%.5g %.5g %.5g\n" % tuple(row) for row in p.tolist())


def _line_problem(line: str) -> str | None:
    """What is wrong with one line of a point-cloud file (None if nothing: three finite decimal numbers,
    or nothing but white space and a comment)."""
    tokens = line.split("#", 1)[0].split()
    if not tokens:
        return None
    if len(tokens) != 3:
        return f"expected 3 numbers (x y z), found {len(tokens)}"
    for token in tokens:
        if not _DECIMAL.fullmatch(token):
            return f"{token!r} is not a number"
        if not math.isfinite(float(token)):
            return f"{token!r} is not finite"
    return None


def _bad_line(path: Path, row: int | None) -> ValueError:
    """The error for the first offending line of the file (lines end at '\n' only), run only when numpy's
    parse failed or found a non-finite value.  ``row`` is the 0-based data row numpy names (blank and
    comment lines not counted): the file is read up to it, line by line; only if that line looks fine is
    every line checked."""
    if row is not None:
        with path.open(encoding="utf-8-sig", newline="\n") as f:
            data = ((n, line) for n, line in enumerate(f, start=1) if line.split("#", 1)[0].strip())
            number, line = next(itertools.islice(data, row, None), (0, ""))
        if problem := _line_problem(line):
            return checks.at_line(path, number, problem)
    with path.open(encoding="utf-8-sig", newline="\n") as f:
        for number, line in enumerate(f, start=1):
            if problem := _line_problem(line):
                return checks.at_line(path, number, problem)
    return ValueError(f"{path}: could not be read as x y z lines")  # pragma: no cover


def _point_file(path) -> Path:
    """``path`` as the Path of something to read points from: an existing file other than a folder (a
    device such as /dev/null, or a pipe, reads like a file); ValueError for an empty name."""
    if isinstance(path, str) and not path.strip():
        raise ValueError(f"path: need a file name, got {path!r}")
    if isinstance(path, (str, os.PathLike)) and Path(path).exists() and not Path(path).is_dir():
        return Path(path)
    return checks.existing_file(path, "path", what="point-cloud file")


def load_points(path: str | os.PathLike) -> np.ndarray:
    """Read a point cloud, one ``x y z`` line per point (m), into an (N, 3) float64 array.

    Parsed by ``numpy.loadtxt`` (UTF-8, a byte-order mark allowed; text after '#' ignored; numbers in plain
    decimal notation).  Raises FileNotFoundError / IsADirectoryError for a missing file or a folder,
    numpy's MemoryError if it does not fit, and ValueError naming the file and the line (counting
    '\n' only) for a line without exactly 3 numbers, a token that is not a decimal number (``1_000``), NaN
    or Inf; or naming the file for fewer than 3 points.  A bad line costs one more pass over the file up to
    it, in constant memory.
    """
    path = _point_file(path)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # "input contained no data": reported below
            points = np.loadtxt(path, dtype=np.float64, ndmin=2, encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not a UTF-8 text file ({exc.reason} at byte {exc.start})") from None
    except ValueError as exc:
        row = _ROW.search(str(exc))
        raise _bad_line(path, int(row.group(1)) if row else None) from None
    if points.size and points.shape[1] != 3 or not np.isfinite(points).all():  # the first such row, else row 0
        raise _bad_line(path, int(np.argmin(np.isfinite(points).all(axis=1))) if points.shape[1] == 3 else 0)
    if len(points) < 3:
        raise ValueError(f"{path}: {'empty file, no points' if not points.size else f'only {len(points)} point(s)'}"
                         f"; a plane needs at least 3")
    return points


@dataclass(frozen=True)
class ScanSource:
    """Which file a notebook reads for scan ``name``: ``origin`` is "course" or "bundled"."""

    name: str
    path: Path
    origin: str
    shown: str  # the path relative to the data folder's parent, e.g. "data/clear_table.txt"

    def __str__(self) -> str:
        if self.origin == "course":
            return f"Using the course's own scan {self.shown}."
        return (f"Using the bundled simulated scan {self.shown} "
                f"(put the course's file at {self.shown.rsplit('/', 1)[0]}/course/{self.name}.txt to use it).")


def locate_scan(name: str, data_dir: str | os.PathLike | None = None) -> ScanSource:
    """Find scan ``name``: ``<data_dir>/course/<name>.txt`` (a student's copy of the course's file)
    if present, else the bundled ``<data_dir>/<name>.txt``.  ``data_dir`` defaults to :func:`data_folder`;
    it is resolved first (so ``"data/sub/.."`` is shown as ``data/...``)."""
    if not _NAME.match(checks.instance(name, str, "name", "a scan name (str)")):
        raise ValueError(f"name: need a plain scan name such as 'clear_table', got {name!r}")
    data = (data_folder() if data_dir is None else Path(data_dir)).resolve()  # not a folder: found in none
    folder = data.name or str(data)
    for origin, rel in (("course", f"course/{name}.txt"), ("bundled", f"{name}.txt")):
        if (data / rel).is_file():
            return ScanSource(name, data / rel, origin, f"{folder}/{rel}")
    raise FileNotFoundError(f"name: no scan {name!r}: neither {folder}/course/{name}.txt "
                            f"nor {folder}/{name}.txt exists in {data}")


@dataclass(frozen=True)
class ScanFiles:
    """The two files written for one scan: ``points`` (``NAME.txt``) and ``truth`` (``NAME.truth.json``)."""

    points: Path
    truth: Path


def _ten_digits(x: float) -> float:
    """x rounded to 10 significant digits; a rounding residue below 1e-12 (a normal's zero component) is 0."""
    return 0.0 if abs(x) < 1e-12 else float(f"{x:.10g}")


def truth_json(truth: Truth, scene_name: str, seed: int) -> str:
    """The ground truth as JSON text (floats to 10 significant digits, so the file is reproducible)."""
    seed = checks.seed(seed)
    surfaces = [{"name": s.name, "planar": s.planar,
                 "normal": None if s.normal is None else [_ten_digits(v) for v in s.normal],
                 "offset": None if s.offset is None else _ten_digits(s.offset), "roughness": _ten_digits(s.roughness)}
                for s in truth.surfaces]
    head = json.dumps({"scene": scene_name, "seed": int(seed), "points": len(truth.labels),
                       "surfaces": surfaces}, indent=1)
    return head[:-2] + ',\n "labels": ' + json.dumps([int(v) for v in truth.labels]) + "\n}\n"


def load_truth(name_or_path: str | os.PathLike) -> Truth:
    """Ground truth of a bundled scan (a name from SCENE_NAMES, read from :func:`data_folder`) or of a
    ``.truth.json`` file."""
    path = data_folder() / f"{name_or_path}.truth.json" if name_or_path in SCENE_NAMES else name_or_path
    path = checks.existing_file(path, "name_or_path", what="ground-truth file")
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        surfaces = tuple(Surface(s["name"], None if s["normal"] is None else np.array(s["normal"], float),
                                 s["offset"], bool(s["planar"]), float(s["roughness"])) for s in doc["surfaces"])
        labels = np.array(doc["labels"], dtype=np.int64)
    except (ValueError, KeyError, TypeError) as exc:
        raise ValueError(f"{path}: not a ground-truth file ({exc})") from None
    if labels.ndim != 1 or labels.size and (labels.min() < -1 or labels.max() >= len(surfaces)):
        raise ValueError(f"{path}: labels must be integers in [-1, {len(surfaces)})")
    for s in surfaces:
        if s.planar != (s.normal is not None) or (s.normal is not None and abs(np.linalg.norm(s.normal) - 1) > 1e-6):
            raise ValueError(f"{path}: surface {s.name!r} needs a unit normal exactly when planar")
    return Truth(labels, surfaces)


def write_scan(scan: Scan, out_dir: str | os.PathLike) -> ScanFiles:
    """Write ``<scene>.txt`` (x y z per line, 5 significant digits) and ``<scene>.truth.json`` into ``out_dir``
    (created if missing)."""
    checks.instance(scan, Scan, "scan", "a helpers.pointcloud.Scan")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)  # FileExistsError if out_dir is a file
    files = ScanFiles(out / f"{scan.scene}.txt", out / f"{scan.scene}.truth.json")
    write_atomic(files.points, format_points(scan.points))
    write_atomic(files.truth, truth_json(scan.truth, scan.scene, scan.seed))
    return files


def _out_folder(parser: argparse.ArgumentParser, out: str | None) -> Path:
    """The ``--out`` folder, checked before anything is simulated: not empty, not a file, writable (or
    creatable); the bundled data folder if not given."""
    if out is None:
        return data_folder()
    if not out.strip():
        parser.error("--out: need a folder name, got ''")
    folder = Path(out)
    existing = next(p for p in (folder, *folder.absolute().parents) if p.exists())  # the folder, or its parent
    if not existing.is_dir():
        parser.error(f"--out: {existing} is a file, not a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        parser.error(f"--out: cannot write in {existing} (permission denied)")
    return folder


def main(argv: list[str] | None = None) -> int:
    """Command line: simulate the scenes (all, or each ``--scene``) and write their files to ``--out``."""
    parser = argparse.ArgumentParser(prog="python -m helpers.pointcloud", description="Write the bundled scans.")
    parser.add_argument("--out", help="output folder (default: the bundled data/ folder)")
    parser.add_argument("--scene", action="append", choices=SCENE_NAMES, help="only this scene (repeatable)")
    args = parser.parse_args(argv)
    out = _out_folder(parser, args.out)
    for name in args.scene or SCENE_NAMES:
        scan = simulate(name)
        files = write_scan(scan, out)
        print(f"{files.points.name}: {len(scan.points)} points")
    return 0
