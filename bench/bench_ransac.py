"""Benchmark: helpers.ransac.ransac_plane against Open3D's PointCloud.segment_plane on the bundled scans.

Both get a 1 cm threshold; Open3D runs with ransac_n=3, num_iterations=1000 and its own early stop (and its
default threads), ours with its defaults (p = 0.999, adaptive iteration count).  For each scan and each of 7
seeds the two run alternately in this one process, which of them goes first swapping from one repeat to the
next, with the garbage collector paused while timing; the table gives median wall-clock times over all runs,
their ratio, the median of the per-pair ratios, and inlier counts.  Not part of the test suite: see
bench/README.md.
"""

from __future__ import annotations

import argparse
import gc
import statistics
import time

import numpy as np
import open3d as o3d

from helpers.io import load_points, locate_scan
from helpers.ransac import ransac_plane
from helpers.scenes import SCENE_NAMES

THRESHOLD = 0.01  # metres
SEEDS = range(7)


def run(names=SCENE_NAMES, repeats: int = 15, alternate: bool = True) -> list[dict]:
    rows = []
    for name in names:
        points = load_points(locate_scan(name).path)
        cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
        ours_t, theirs_t, ours_n, theirs_n = [], [], [], []
        ransac_plane(points, THRESHOLD)  # warm-up (imports, caches)
        cloud.segment_plane(THRESHOLD, 3, 1000)
        def theirs(seed):
            o3d.utility.random.seed(seed)
            t0 = time.perf_counter()
            _, idx = cloud.segment_plane(distance_threshold=THRESHOLD, ransac_n=3, num_iterations=1000)
            theirs_t.append(time.perf_counter() - t0)
            theirs_n.append(len(idx))  # Open3D's threads make its result vary run to run: keep every count

        def ours(seed):
            t0 = time.perf_counter()
            result = ransac_plane(points, THRESHOLD, seed=seed)
            ours_t.append(time.perf_counter() - t0)
            ours_n.append(result.count)

        gc.disable()  # no collection pauses inside a timed call, for either library
        try:
            for seed in SEEDS:
                if alternate:  # alternate the two, so drifts in machine load hit both alike; swap who goes first
                    for r in range(repeats):
                        for call in ((ours, theirs) if r % 2 else (theirs, ours)):
                            call(seed)
                else:  # in blocks: no Open3D worker threads still busy when ours starts
                    for call in (theirs, ours):
                        for _ in range(repeats):
                            call(seed)
        finally:
            gc.enable()
        ours, theirs = statistics.median(ours_t), statistics.median(theirs_t)
        paired = statistics.median(a / b for a, b in zip(ours_t, theirs_t))
        rows.append({"scan": name, "points": len(points), "ours_ms": 1e3 * ours, "open3d_ms": 1e3 * theirs,
                     "ratio": ours / theirs, "paired": paired, "ours_min": min(ours_n), "ours_max": max(ours_n),
                     "open3d_min": min(theirs_n), "open3d_max": max(theirs_n),
                     "met": ours <= 0.5 * theirs and min(ours_n) >= max(theirs_n)})
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15, help="timed runs per seed (default 15)")
    parser.add_argument("--blocks", action="store_true",
                        help="time each library's runs for a seed in a block instead of alternating call by call")
    args = parser.parse_args()
    print(f"open3d {o3d.__version__}, numpy {np.__version__}; threshold {THRESHOLD} m, seeds {list(SEEDS)}")
    print("calls alternate one by one" if not args.blocks else "calls in blocks of --repeats per library and seed")
    print(f"{'scan':18s} {'points':>6s} {'ours ms':>8s} {'open3d ms':>9s} {'ratio':>6s} {'paired':>6s} "
          f"{'ours inliers':>13s} {'open3d inliers':>15s}  target")
    for r in run(repeats=args.repeats, alternate=not args.blocks):
        print(f"{r['scan']:18s} {r['points']:6d} {r['ours_ms']:8.2f} {r['open3d_ms']:9.2f} {r['ratio']:6.2f} "
              f"{r['paired']:6.2f} "
              f"{r['ours_min']:6d}-{r['ours_max']:<6d} {r['open3d_min']:7d}-{r['open3d_max']:<7d}  "
              f"{'met' if r['met'] else 'NOT met'}")


if __name__ == "__main__":
    main()
