"""The cost of building a polygon at its limits: the shape check is bounded.

Before issue 24, a polygon with 512 small triangular holes (an 11,983-character URL) took
18 s to check, in the server's process, on every rerun. Now at most ``MAX_HOLES`` holes and
``MAX_TOTAL_VERTICES`` vertices in all are accepted, every pair of edges is compared at once
in blocks, and the dashboard caches a parsed section. This prints the time to build the
largest polygons the limits admit, each against the baseline of a plain square measured in
the same run, and the time to refuse one past a limit. Prints figures; asserts nothing.

    python benchmarks/bench_polygon.py
"""

from __future__ import annotations

import contextlib
import math
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
from crosslink.errors import InvalidParameterError  # noqa: E402
from crosslink.sections import MAX_HOLES, MAX_TOTAL_VERTICES, MAX_VERTICES, Polygon  # noqa: E402


def ring(cx: float, cy: float, r: float, n: int) -> tuple[tuple[float, float], ...]:
    return tuple((cx + r * math.cos(2 * math.pi * k / n), cy + r * math.sin(2 * math.pi * k / n))
                 for k in range(n))  # fmt: skip


def grid(holes: int, per_hole: int, outline: int) -> tuple[tuple, tuple]:
    """An outline of ``outline`` vertices (a circle) and a square grid of small round holes."""
    side = max(1, math.ceil(math.sqrt(holes)))
    pitch = 0.06 / side
    rings = [ring(-0.03 + pitch * (i + 0.5), -0.03 + pitch * (j + 0.5), pitch / 4, per_hole)
             for i in range(side) for j in range(side)][:holes]  # fmt: skip
    return ring(0.0, 0.0, 0.045, outline), tuple(rings)


def timed(outer: tuple, holes: tuple, repeats: int = 5) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        with contextlib.suppress(InvalidParameterError):
            Polygon(outer=outer, holes=holes)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    base = timed(((0, 0), (0.05, 0), (0.05, 0.05), (0, 0.05)), ())
    print(f"baseline: a square, {base * 1e3:.3f} ms")
    print(f"{'polygon':55} {'vertices':>8} {'time [ms]':>10} {'× base':>8}")
    cases = [
        ("outline of 500", 0, 3, MAX_VERTICES),
        (f"{MAX_HOLES} holes of 15 + outline of 500", MAX_HOLES, 15, MAX_VERTICES),
        ("3 holes of 500 + outline of 496", 3, MAX_VERTICES, 496),
        (f"{MAX_HOLES} triangles + outline of 500", MAX_HOLES, 3, MAX_VERTICES),
        ("past a limit: 512 triangles (refused)", 512, 3, 4),
        ("past a limit: 4 holes of 500 + 500 (refused)", 4, MAX_VERTICES, MAX_VERTICES),
    ]
    for label, holes, per_hole, outline in cases:
        outer, rings = grid(holes, per_hole, outline)
        seconds = timed(outer, rings)
        total = outline + holes * per_hole
        print(f"{label:55} {total:8} {seconds * 1e3:10.2f} {seconds / base:8.0f}")
    print(f"limits: {MAX_VERTICES} vertices per ring, {MAX_HOLES} holes, "
          f"{MAX_TOTAL_VERTICES} vertices in all")


if __name__ == "__main__":
    main()
