"""The bundled scans' files: ``NAME.txt`` (points, the course's format) and ``NAME.truth.json`` (ground truth).

``python -m helpers.scan_files --out DIR`` (or ``python -m helpers.scenes --out DIR``) simulates the four
scenes of :mod:`helpers.scenes` and writes both files for each, byte-identical to the committed ``data/``:
points with 5 significant digits (:func:`helpers.io.format_points`), truth floats with 10, so the text does
not depend on the last bits of a floating-point result.

The truth file is JSON: ``scene``, ``seed``, ``points`` (count), ``surfaces`` (each with ``name``,
``planar``, ``normal``, ``offset``, ``roughness``; plane ``normal . p + offset = 0`` in the camera frame,
metres) and ``labels`` (one surface index per point, -1 = unknown), the labels on one line.
"""

from __future__ import annotations

import argparse
import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from helpers.io import DATA_DIR, format_points
from helpers.scenes import SCENE_NAMES, Scan, Surface, Truth, simulate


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
    if not isinstance(truth, Truth):
        raise ValueError(f"truth: need a helpers.scenes.Truth, got {truth!r}")
    if not isinstance(scene_name, str) or not scene_name:
        raise ValueError(f"scene_name: need a non-empty name, got {scene_name!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed: need a non-negative integer, got {seed!r}")
    surfaces = [{"name": s.name, "planar": s.planar,
                 "normal": None if s.normal is None else [_ten_digits(v) for v in s.normal],
                 "offset": None if s.offset is None else _ten_digits(s.offset), "roughness": _ten_digits(s.roughness)}
                for s in truth.surfaces]
    head = json.dumps({"scene": scene_name, "seed": int(seed), "points": int(len(truth.labels)),
                       "surfaces": surfaces}, indent=1)
    return head[:-2] + ',\n "labels": ' + json.dumps([int(v) for v in truth.labels]) + "\n}\n"


def load_truth(name_or_path: str | os.PathLike) -> Truth:
    """Ground truth of a bundled scan (a name from SCENE_NAMES, read from data/) or of a ``.truth.json`` file."""
    if not isinstance(name_or_path, (str, os.PathLike)):
        raise ValueError(f"name_or_path: need a scan name or a file path, got {name_or_path!r}")
    path = DATA_DIR / f"{name_or_path}.truth.json" if name_or_path in SCENE_NAMES else Path(name_or_path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such ground-truth file")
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
    if not isinstance(scan, Scan):
        raise ValueError(f"scan: need a helpers.scenes.Scan, got {scan!r}")
    if not isinstance(out_dir, (str, os.PathLike)):
        raise ValueError(f"out_dir: need a folder path, got {out_dir!r}")
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise ValueError(f"out_dir: {out} exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    files = ScanFiles(out / f"{scan.scene}.txt", out / f"{scan.scene}.truth.json")
    files.points.write_text(format_points(scan.points), encoding="utf-8", newline="\n")
    files.truth.write_text(truth_json(scan.truth, scan.scene, scan.seed), encoding="utf-8", newline="\n")
    return files


def main(argv: list[str] | None = None) -> int:
    """Command line: simulate the scenes (all, or each ``--scene``) and write their files to ``--out``."""
    parser = argparse.ArgumentParser(prog="python -m helpers.scenes", description="Write the bundled scans.")
    parser.add_argument("--out", type=Path, default=DATA_DIR, help="output folder (default: data/)")
    parser.add_argument("--scene", action="append", choices=SCENE_NAMES, help="only this scene (repeatable)")
    args = parser.parse_args(argv)
    for name in args.scene or SCENE_NAMES:
        scan = simulate(name)
        files = write_scan(scan, args.out)
        print(f"{files.points.name}: {len(scan.points)} points")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
