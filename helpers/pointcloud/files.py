"""Files of problem 4: point clouds in the course's format, finding the scans, and the bundled scans' truth.

A bundled scan is ``NAME.txt`` (5 significant digits) and ``NAME.truth.json`` (floats to 10, so that the text
does not depend on the last bits of a result); ``python -m helpers.pointcloud --out DIR`` simulates the four
scenes and writes both, byte for byte as in ``data/``.
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import re
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from helpers import checks
from helpers.atomic import write_atomic
from helpers.pointcloud.scenes import SCENE_NAMES, Scan, Surface, Truth, simulate

#: The bundled scans' folder in a source checkout (and so in an editable install); see :func:`data_folder`.
DATA_DIR = Path(__file__).resolve().parents[2] / "data"
_NAME = re.compile(r"^[A-Za-z0-9_\-]+$")
_ROW = re.compile(r"(.*) at row (\d+)")  # the end of numpy's message for a bad row
_COLUMNS = re.compile(r"the number of columns changed from (\d+) to (\d+)")


def data_folder() -> Path:
    """The bundled scans' folder: :data:`DATA_DIR`, else (a package installed without its data) the first
    ``data/`` holding ``clear_table.txt`` in the current folder or above it, as from ``notebooks/``.
    FileNotFoundError naming every place looked in."""
    here = Path.cwd()
    for place in (DATA_DIR, *(folder / "data" for folder in (here, *here.parents))):
        if (place / "clear_table.txt").is_file():
            return place
    raise FileNotFoundError(f"the bundled scans (data/clear_table.txt, ...) are not installed with the package: "
                            f"looked in {DATA_DIR} and in data/ of {here} and of each folder above it; run from "
                            "the repository or pass the data folder (data_dir=, --out)")


def format_points(points) -> str:
    """The (N, 3) points in the course's format: "x y z" lines with 5 significant digits, each ending in a newline."""
    p = checks.real_array(points, "points", ndim=2, columns=3)
    return "".join(f"{x:.5g} {y:.5g} {z:.5g}\n" for x, y, z in p.tolist())


def _line_of_row(path: Path, row: int) -> int:
    """The line (from 1) of data row ``row`` (from 0; blank and comment lines are not rows), in constant memory;
    ``row + 1`` if the file has no such row."""
    with path.open(encoding="utf-8-sig") as f:
        data = (number for number, line in enumerate(f, start=1) if line.split("#", 1)[0].strip())
        return next(itertools.islice(data, row, None), row + 1)


def load_points(path: str | os.PathLike) -> np.ndarray:
    """An (N, 3) array of the points of a file of ``x y z`` lines (m; UTF-8; blank lines and text after '#'
    ignored), read by ``numpy.loadtxt``.  FileNotFoundError or IsADirectoryError for what cannot be read like a
    file; ValueError for an empty name, fewer than 3 points, or, naming the file and the line, a line without
    3 finite numbers."""
    if isinstance(path, str) and not path.strip():
        raise ValueError(f"path: need a file name, got {path!r}")
    exists = isinstance(path, (str, os.PathLike)) and Path(path).exists() and not Path(path).is_dir()
    path = Path(path) if exists else checks.existing_file(path, "path", what="point-cloud file")
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # "input contained no data": reported below
            points = np.loadtxt(path, dtype=np.float64, ndmin=2, encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not a UTF-8 text file ({exc.reason} at byte {exc.start})") from None
    except ValueError as exc:
        found = _ROW.match(str(exc))
        if found is None:
            raise ValueError(f"{path}: {exc}") from None
        row, problem = int(found.group(2)), found.group(1)
        columns = _COLUMNS.match(problem)
        if columns:  # numpy counts these rows from 1; the first row may be the bad one
            first, later = map(int, columns.groups())
            row, problem = (row - 1, later) if first == 3 else (0, first)
            problem = f"need 3 numbers (x y z) a line, found {problem}"
        raise checks.at_line(path, _line_of_row(path, row), problem) from None
    if points.size and points.shape[1] != 3:
        raise checks.at_line(path, _line_of_row(path, 0), f"need 3 numbers (x y z) a line, found {points.shape[1]}")
    if not np.isfinite(points).all():
        row = int(np.argmin(np.isfinite(points).all(axis=1)))
        raise checks.at_line(path, _line_of_row(path, row), "a coordinate is not finite (NaN or infinite)")
    if len(points) < 3:
        raise ValueError(f"{path}: {'empty file, no points' if not points.size else f'only {len(points)} point(s)'}"
                         f"; a plane needs at least 3")
    return points


@dataclass(frozen=True)
class ScanSource:
    """The file a notebook reads for scan ``name``: ``origin`` "course", "bundled" or "own" (in a folder of the
    student's own); ``shown``, such as "data/clear_table.txt", is its path from the data folder's parent."""

    name: str
    path: Path
    origin: str
    shown: str

    def __str__(self) -> str:
        if self.origin == "course":
            return f"Using the course's own scan {self.shown}."
        if self.origin == "own":
            return f"Using your own scan {self.shown}."
        return (f"Using the bundled simulated scan {self.shown} "
                f"(put the course's file at {self.shown.rsplit('/', 1)[0]}/course/{self.name}.txt to use it).")


def _bundled_folder() -> Path | None:
    try:
        return data_folder().resolve()
    except FileNotFoundError:
        return None


def locate_scan(name: str, data_dir: str | os.PathLike | None = None) -> ScanSource:
    """Scan ``name`` (a plain name, no path): ``<data_dir>/course/<name>.txt``, a student's copy of the course's
    file, if present, else ``<data_dir>/<name>.txt`` (origin "bundled" in :func:`data_folder`, else "own").
    ``data_dir`` (default :func:`data_folder`) is resolved first, so ``"data/sub/.."`` is shown as ``data/...``.
    FileNotFoundError if neither exists."""
    if not _NAME.match(checks.instance(name, str, "name", "a scan name (str)")):
        raise ValueError(f"name: need a plain scan name such as 'clear_table', got {name!r}")
    data = (data_folder() if data_dir is None else Path(data_dir)).resolve()
    folder = data.name or str(data)
    plain = "bundled" if data_dir is None or data == _bundled_folder() else "own"  # own: a folder of the student's
    for origin, rel in (("course", f"course/{name}.txt"), (plain, f"{name}.txt")):
        if (data / rel).is_file():
            return ScanSource(name, data / rel, origin, f"{folder}/{rel}")
    raise FileNotFoundError(f"name: no scan {name!r}: neither {folder}/course/{name}.txt "
                            f"nor {folder}/{name}.txt exists in {data}")


def _ten_digits(x: float) -> float:
    """x to 10 significant digits; a residue below 1e-12 (a normal's zero component) is 0."""
    return 0.0 if abs(x) < 1e-12 else float(f"{x:.10g}")


def truth_json(truth: Truth, scene_name: str, seed: int) -> str:
    """The ground truth as JSON text: ``scene``, ``seed``, ``points`` (the count), ``surfaces`` (``name``,
    ``planar``, ``normal``, ``offset``, ``roughness``, floats to 10 significant digits) and, on one line,
    ``labels``."""
    surfaces = [{"name": s.name, "planar": s.planar,
                 "normal": None if s.normal is None else [_ten_digits(v) for v in s.normal],
                 "offset": None if s.offset is None else _ten_digits(s.offset), "roughness": _ten_digits(s.roughness)}
                for s in truth.surfaces]
    head = json.dumps({"scene": scene_name, "seed": int(seed), "points": len(truth.labels),
                       "surfaces": surfaces}, indent=1)
    return head[:-2] + ',\n "labels": ' + json.dumps([int(v) for v in truth.labels]) + "\n}\n"


def load_truth(name_or_path: str | os.PathLike) -> Truth:
    """The ground truth of a bundled scan (a name from SCENE_NAMES, read from :func:`data_folder`) or of a
    ``.truth.json`` file; ValueError unless each label indexes a surface (or is -1) and a surface has a unit
    normal exactly when it is planar."""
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


def write_scan(scan: Scan, out_dir: str | os.PathLike) -> tuple[Path, Path]:
    """Write ``<scene>.txt`` and ``<scene>.truth.json`` into ``out_dir`` (created if missing); their paths."""
    checks.instance(scan, Scan, "scan", "a helpers.pointcloud.Scan")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    points, truth = out / f"{scan.scene}.txt", out / f"{scan.scene}.truth.json"
    write_atomic(points, format_points(scan.points))
    write_atomic(truth, truth_json(scan.truth, scan.scene, scan.seed))
    return points, truth


def _out_folder(out: str) -> Path:
    """The ``--out`` folder, refused before anything is simulated if its name is empty, it is a file, or it
    would be written in a folder that cannot be written."""
    if not out.strip():
        raise argparse.ArgumentTypeError("need a folder name, got ''")
    existing = next(p for p in (Path(out), *Path(out).absolute().parents) if p.exists())  # the folder or its parent
    if not existing.is_dir():
        raise argparse.ArgumentTypeError(f"{existing} is a file, not a folder")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise argparse.ArgumentTypeError(f"cannot write in {existing} (permission denied)")
    return Path(out)


def main(argv: list[str] | None = None) -> int:
    """The command line: simulate the scenes (all, or each ``--scene``) and write their files to ``--out``."""
    parser = argparse.ArgumentParser(prog="python -m helpers.pointcloud", description="Write the bundled scans.")
    parser.add_argument("--out", type=_out_folder, help="output folder (default: the bundled data/ folder)")
    parser.add_argument("--scene", action="append", choices=SCENE_NAMES, help="only this scene (repeatable)")
    args = parser.parse_args(argv)
    out = args.out or data_folder()
    for name in args.scene or SCENE_NAMES:
        scan = simulate(name)
        print(f"{write_scan(scan, out)[0].name}: {len(scan.points)} points")
    return 0
