"""Time helpers.approx.minimax for degrees 0..20 (target: under 50 ms each on a smooth f).

Usage: python bench/bench_minimax.py [--repeat N]

For each degree it prints the best of N runs (wall clock), the number of Remez iterations and the error, for
three smooth functions whose best error stays above round-off up to degree 20 (so every degree does real work):
the Runge function 1/(1 + 25 x^2) on [-1, 1], sinh on [-2, 2] (the notebook's case) and cos(10 x) + x on [0, 3].
Then the time minimax takes to refuse two functions no grid it uses can resolve (issue 21: 130 s and 201 s
before the exchange became O(K log K); target: under 15 s each).  Not a test: timings depend on the machine.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from helpers.approx import minimax

CASES = {
    "runge on [-1, 1]": (lambda x: 1 / (1 + 25 * x ** 2), -1.0, 1.0),
    "sinh on [-2, 2]": (np.sinh, -2.0, 2.0),
    "cos(10x)+x on [0, 3]": (lambda x: np.cos(10 * x) + x, 0.0, 3.0),
}


UNRESOLVABLE = {
    "sin(1e5 x) + x^5 on [-1, 1]": lambda x: np.sin(1e5 * x) + x ** 5,
    "sin(1e7 x) cos(3e7 x^2) on [-1, 1]": lambda x: np.sin(1e7 * x) * np.cos(3e7 * x ** 2),
}


def best_time(f, a, b, degree, repeat):
    """The fastest of ``repeat`` runs in seconds, and the last result."""
    best = np.inf
    for _ in range(repeat):
        start = time.perf_counter()
        result = minimax(f, a, b, degree)
        best = min(best, time.perf_counter() - start)
    return best, result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    worst = 0.0
    for name, (f, a, b) in CASES.items():
        print(f"\n{name}\n degree   time (ms)   iterations   error")
        for degree in range(21):
            seconds, r = best_time(f, a, b, degree, args.repeat)
            worst = max(worst, seconds)
            print(f"  {degree:5d}   {1e3 * seconds:9.1f}   {r.iterations:10d}   {r.error:.3e}")
    print(f"\nslowest: {1e3 * worst:.1f} ms (target < 50 ms)")
    for name, f in UNRESOLVABLE.items():
        start = time.perf_counter()
        try:
            minimax(f, -1.0, 1.0, 3)
            outcome = "returned (unexpected)"
        except RuntimeError as exc:
            outcome = str(exc).split(":")[0] + ": refused"
        print(f"{name}, degree 3: {outcome} after {time.perf_counter() - start:.1f} s (target < 15 s)")


if __name__ == "__main__":
    main()
