"""Benchmark: helpers.pointcloud.ransac_plane against Open3D's PointCloud.segment_plane on the bundled scans.

Both get a 1 cm threshold; Open3D runs with ransac_n=3, num_iterations=1000 and its own early stop (and its
default threads), ours with its defaults (p = 0.999, adaptive iteration count).  For each scan and each of 7
seeds the two run alternately in this one process, which of them goes first swapping from one repeat to the
next, with the garbage collector paused while timing.  The whole schedule runs ``--rounds`` times (the
machine's speed drifts over seconds); the table gives median wall-clock times over all calls of all rounds,
their ratio, the median of the per-pair ratios, the range of the per-round ratios, and inlier counts.  Not
part of the test suite: see bench/README.md.
"""

from __future__ import annotations

import argparse
import gc
import statistics
import time

import numpy as np
import open3d as o3d

from helpers.pointcloud import SCENE_NAMES, load_points, locate_scan, ransac_plane

THRESHOLD = 0.01  # metres
SEEDS = range(7)
#: The target: at most this fraction of Open3D's median time (1.0 on the tables), with at least its best count.
TARGET = {"clean_hallway": 0.2, "cluttered_hallway": 0.2}


def run(names=SCENE_NAMES, repeats: int = 15, alternate: bool = True, rounds: int = 3) -> list[dict]:
    """One table row per scan: median times (ms) of both libraries over all calls of all rounds, their
    ratio, the median per-pair ratio, the range of the per-round ratios, the inlier counts, and the verdict."""
    if repeats < 1 or rounds < 1:
        raise ValueError(f"repeats, rounds: need at least 1 each, got {repeats} and {rounds}")
    scans = {name: load_points(locate_scan(name).path) for name in names}
    timed = {name: [] for name in names}
    for _ in range(rounds):  # each round times every scan, so slow spells of the machine hit all scans
        for name, points in scans.items():
            timed[name].append(time_scan(points, repeats, alternate))
    rows = []
    for name, parts in timed.items():
        ours_t, theirs_t, ours_n, theirs_n = ([x for part in parts for x in part[i]] for i in range(4))
        ours, theirs = statistics.median(ours_t), statistics.median(theirs_t)
        paired = statistics.median(a / b for a, b in zip(ours_t, theirs_t))
        per_round = [statistics.median(part[0]) / statistics.median(part[1]) for part in parts]
        rows.append({"scan": name, "points": len(scans[name]), "ours_ms": 1e3 * ours, "open3d_ms": 1e3 * theirs,
                     "ratio": ours / theirs, "paired": paired, "low": min(per_round), "high": max(per_round),
                     "ours_min": min(ours_n), "ours_max": max(ours_n),
                     "open3d_min": min(theirs_n), "open3d_max": max(theirs_n),
                     "target": TARGET.get(name, 1.0),
                     "met": ours <= TARGET.get(name, 1.0) * theirs and min(ours_n) >= max(theirs_n)})
    return rows


def time_scan(points, repeats: int, alternate: bool) -> tuple[list, list, list, list]:
    """One round on one scan: our and Open3D's times (s) and inlier counts, over all seeds and repeats."""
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
    return ours_t, theirs_t, ours_n, theirs_n


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15, help="timed runs per seed and round (default 15)")
    parser.add_argument("--rounds", type=int, default=3, help="times the whole schedule runs (default 3)")
    parser.add_argument("--blocks", action="store_true",
                        help="time each library's runs for a seed in a block instead of alternating call by call")
    parser.add_argument("--scans", nargs="+", default=list(SCENE_NAMES), choices=SCENE_NAMES,
                        help="only these bundled scans (default: all four)")
    args = parser.parse_args()
    print(f"open3d {o3d.__version__}, numpy {np.__version__}; threshold {THRESHOLD} m, seeds {list(SEEDS)}")
    print("calls alternate one by one" if not args.blocks else "calls in blocks of --repeats per library and seed")
    print(f"{'scan':18s} {'points':>6s} {'ours ms':>8s} {'open3d ms':>9s} {'ratio':>6s} {'paired':>6s} "
          f"{'rounds':>9s} {'ours inliers':>13s} {'open3d inliers':>15s}  target")
    for r in run(args.scans, repeats=args.repeats, alternate=not args.blocks, rounds=args.rounds):
        print(f"{r['scan']:18s} {r['points']:6d} {r['ours_ms']:8.2f} {r['open3d_ms']:9.2f} {r['ratio']:6.2f} "
              f"{r['paired']:6.2f} {r['low']:4.2f}-{r['high']:4.2f} "
              f"{r['ours_min']:6d}-{r['ours_max']:<6d} {r['open3d_min']:7d}-{r['open3d_max']:<7d}  "
              f"<= {r['target']:.1f}x {'met' if r['met'] else 'NOT met'}")


if __name__ == "__main__":
    main()
