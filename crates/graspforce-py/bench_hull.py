"""graspforce's hull against scipy's qhull, one grasp at a time, from Python.

For each size K = m n (m point contacts with n-sided friction cones: K = 9, 12, 16, 24,
40, 64), 30 random force-closure grasps (contacts on a sphere of radius 20-60, inward
normals tilted at random, friction 0.4-1, force bounds 1-20; seeded). For each grasp, on
one thread, the best of three rounds of:
- the quality-only path: one call of `graspforce.evaluate` (force closure, epsilon,
  hardest wrench, vertex count) over the grasp repeated 200 times, `jobs=1`, per grasp;
- the full offline build: 20 calls of `Grasp.build()` (every basis, force map and seed of
  the table);
- 20 calls of `scipy.spatial.ConvexHull(W, qhull_options="Qt")` on the same primitive
  wrenches `W` (qhull's hull alone: no epsilon, no merged facets).
It prints, per K, the median time per grasp of each and the median over grasps of
qhull's time over ours, with the machine; then the time of scipy's call on the smallest
hull of R^6 (seven points, a simplex), its cost before any real work.

    python crates/graspforce-py/bench_hull.py

This is a benchmark, not a test: nothing here asserts a time.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import math  # noqa: E402
import platform  # noqa: E402
import random  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from scipy.spatial import ConvexHull  # noqa: E402

import graspforce as gf  # noqa: E402

SIZES = [(3, 3), (3, 4), (4, 4), (4, 6), (10, 4), (8, 8)]
GRASPS = 30
CALLS = 20
BATCH = 200


def unit(rng: random.Random) -> list[float]:
    while True:
        v = [rng.uniform(-1, 1) for _ in range(3)]
        n = math.sqrt(sum(x * x for x in v))
        if 1e-3 < n <= 1:
            return [x / n for x in v]


def candidate(rng: random.Random, m: int, sides: int) -> gf.Grasp:
    radius = rng.uniform(20, 60)
    contacts = []
    for _ in range(m):
        d, t = unit(rng), unit(rng)
        normal = [-d[i] + 0.4 * t[i] for i in range(3)]
        length = math.sqrt(sum(x * x for x in normal))
        contacts.append(
            gf.Contact(
                position=[x * radius for x in d],
                normal=[x / length for x in normal],
                friction=rng.uniform(0.4, 1.0),
                max_force=rng.uniform(1, 20),
            )
        )
    return gf.Grasp(contacts, friction_sides=sides)


def force_closure(rng: random.Random, m: int, sides: int) -> list[gf.Grasp]:
    grasps = []
    while len(grasps) < GRASPS:
        g = candidate(rng, m, sides)
        if gf.evaluate([g], jobs=1)["force_closure"][0]:
            grasps.append(g)
    return grasps


def per_call(f, calls: int = CALLS) -> float:
    best = math.inf
    for _ in range(3):
        start = time.perf_counter()
        for _ in range(calls):
            f()
        best = min(best, (time.perf_counter() - start) / calls)
    return best


def main() -> None:
    rng = random.Random(15)
    print(f"# {platform.processor() or platform.machine()}, {os.cpu_count()} logical CPUs, "
          f"{platform.system()}; medians over {GRASPS} grasps, per grasp")
    print("| K | m x n | vertices | quality path | full build | qhull (`Qt`) "
          "| qhull / quality | qhull / full build |")
    print("|---|---|---|---|---|---|---|---|")
    for m, sides in SIZES:
        grasps = force_closure(rng, m, sides)
        quality, full, qhull, over_q, over_f, vertices = [], [], [], [], [], []
        for g in grasps:
            w = np.ascontiguousarray(g.primitive_wrenches()["wrench"])
            batch = [g] * BATCH
            q = per_call(lambda: gf.evaluate(batch, jobs=1), 1) / BATCH
            f = per_call(g.build)
            h = per_call(lambda: ConvexHull(w, qhull_options="Qt"))
            quality.append(q)
            full.append(f)
            qhull.append(h)
            over_q.append(h / q)
            over_f.append(h / f)
            vertices.append(int(gf.evaluate([g], jobs=1)["vertices"][0]))
        us = lambda xs: f"{statistics.median(xs) * 1e6:.1f} µs"  # noqa: E731
        print(f"| {m * sides} | {m} x {sides} | {statistics.median(vertices):.0f} | {us(quality)} "
              f"| {us(full)} | {us(qhull)} | {statistics.median(over_q):.1f}x "
              f"| {statistics.median(over_f):.1f}x |")
    simplex = np.vstack([np.eye(6), -np.ones((1, 6))])
    t = per_call(lambda: ConvexHull(simplex, qhull_options="Qt"), 2000)
    print(f"\nqhull on a 7-point simplex of R^6: {t * 1e6:.1f} µs per call")


if __name__ == "__main__":
    main()
