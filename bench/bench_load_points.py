"""Benchmark: helpers.pointcloud.load_points against numpy.loadtxt on a million-point file.

Writes a file of ``--points`` random points in the course's format (5 significant digits, single spaces) to
a temporary folder, then reads it ``--repeats`` times with each reader, each run in a fresh Python process
so that nothing is cached between them.  Reported: the median wall-clock time of a read, and the peak
memory allocated during a second read, traced by ``tracemalloc`` (numpy reports its array buffers to it).
Target (issue 14): ``load_points`` within 2x of ``np.loadtxt`` in both.  The same again for the file with its last line made bad
(``x y six``): the time and memory until each reader fails (issue 21: the line was located by a second, slow
parse of the whole text, 8.1 s and 204 MB against numpy's 0.7 s and 29 MB).  Not part of the test suite.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from helpers.pointcloud import format_points

CHILD = r"""
import json, sys, time, tracemalloc
import numpy as np
from helpers.pointcloud import load_points
path, how = sys.argv[1], sys.argv[2]
read = load_points if how == "load_points" else np.loadtxt
def run():
    try:
        return len(read(path))
    except ValueError as exc:  # the file with a bad last line
        return str(exc)[-40:]
t0 = time.perf_counter()
rows = run()
seconds = time.perf_counter() - t0
tracemalloc.start()  # a second read, traced: numpy reports its buffers to tracemalloc
rows = run()
peak = tracemalloc.get_traced_memory()[1]
print(json.dumps({"seconds": seconds, "kib": peak / 1024, "rows": rows}))
"""


def measure(path: Path, how: str) -> dict:
    """One read in a fresh process: its time (s), its peak memory above the imports (KiB) and rows read."""
    out = subprocess.run([sys.executable, "-c", CHILD, str(path), how], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1_000_000, help="points in the file (default 1,000,000)")
    parser.add_argument("--repeats", type=int, default=3, help="reads per reader (default 3)")
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "cloud.txt"
        text = format_points(rng.uniform(-3, 3, (args.points, 3)) + [0, 0, 4])
        path.write_text(text)
        print(f"{args.points:,} points, {path.stat().st_size / 1e6:.1f} MB; numpy {np.__version__}")
        compare(path, args.repeats, args.points)
        path.write_text(text[:text.rstrip().rfind("\n") + 1] + "1 2 six\n")
        print("the same file, its last line bad (time and memory until the error):")
        compare(path, args.repeats, None)


def compare(path: Path, repeats: int, points: int | None) -> None:
    """Print the two readers' median time and peak memory on ``path`` and their ratios."""
    rows = {}
    for how in ("loadtxt", "load_points"):
        runs = [measure(path, how) for _ in range(repeats)]
        assert all(r["rows"] == points for r in runs) if points else all(isinstance(r["rows"], str) for r in runs)
        rows[how] = (statistics.median(r["seconds"] for r in runs), statistics.median(r["kib"] for r in runs))
    print(f"{'reader':12s} {'time s':>7s} {'peak MiB':>9s}")
    for how, (seconds, kib) in rows.items():
        print(f"{how:12s} {seconds:7.2f} {kib / 1024:9.1f}")
    (t0, m0), (t1, m1) = rows["loadtxt"], rows["load_points"]
    print(f"ratio        {t1 / t0:7.2f} {m1 / m0:9.2f}   target <= 2 in both: "
          f"{'met' if t1 <= 2 * t0 and m1 <= 2 * m0 else 'NOT met'}")


if __name__ == "__main__":
    main()
