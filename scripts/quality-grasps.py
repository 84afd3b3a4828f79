#!/usr/bin/env python3
"""Writes N random grasp files for timing `graspforce quality` (docs/performance.md, "Evaluating
many grasps"): 3-5 point contacts on a sphere of radius 20-60 with inward normals tilted by up
to 0.5, friction 0.2-1.0, force bounds 1-20, 4-8 cone sides. Seeded, so the same N gives
the same files.

    scripts/quality-grasps.py 10000 /tmp/grasps
    graspforce quality /tmp/grasps/*.toml --jobs 1 > /dev/null
"""

import math
import random
import sys
from pathlib import Path


def unit(rng):
    while True:
        v = [rng.uniform(-1, 1) for _ in range(3)]
        n = math.sqrt(sum(x * x for x in v))
        if 1e-3 < n <= 1:
            return [x / n for x in v]


def main():
    count, out = int(sys.argv[1]), Path(sys.argv[2])
    out.mkdir(parents=True, exist_ok=True)
    rng = random.Random(15)
    for g in range(count):
        radius = rng.uniform(20, 60)
        lines = [f"friction_sides = {rng.randint(4, 8)}"]
        for _ in range(rng.randint(3, 5)):
            d = unit(rng)
            tilt = unit(rng)
            normal = [-a + 0.5 * rng.random() * b for a, b in zip(d, tilt)]
            lines += [
                "",
                "[[contacts]]",
                f"position = [{', '.join(repr(radius * x) for x in d)}]",
                f"normal = [{', '.join(repr(x) for x in normal)}]",
                f"friction = {rng.uniform(0.2, 1.0)!r}",
                f"max_force = {rng.uniform(1.0, 20.0)!r}",
            ]
        (out / f"grasp{g:05}.toml").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
