"""Score a directory of candidate grasps on a Dask cluster: the pattern to take when a
data set of grasps outgrows one machine.

Each grasp file is read on the client (so the workers need no shared file system), the
grasps are scattered to the workers in chunks (Grasp objects pickle), each chunk is scored
with gf.evaluate on its worker (force closure, the Ferrari-Canny epsilon, the vertices of
the polar polytope and the least sigma for a wrench), and the columns come back and are
joined into one table, in the files' order. A grasp the library refuses is an error in its
own row; a worker's exception (gf.GraspError, gf.InternalError) comes back to the client
as that exception.

    pip install "dask[distributed]"
    python examples/python/dask_scoring.py                    # 200 generated candidates
    python examples/python/dask_scoring.py DIR                # every *.toml / *.json in DIR
    python examples/python/dask_scoring.py DIR --scheduler tcp://host:8786 --csv scores.csv

Without DIR it writes N random candidate grasps (4 point contacts on a sphere of radius
30 mm, friction 0.5) into a temporary folder first. Without --scheduler it starts a
LocalCluster of 2 worker processes on this machine and closes it at the end; with it, it
uses that cluster.
"""

from __future__ import annotations

import argparse
import csv
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import graspforce as gf


def write_candidates(folder: Path, count: int, seed: int = 1) -> None:
    """`count` random grasp files: 4 point contacts on a sphere of radius 30 mm, each
    normal within about 20 degrees of the inward radius."""
    rng = np.random.default_rng(seed)
    for i in range(count):
        lines = ["friction_sides = 8", ""]
        for _ in range(4):
            p = rng.normal(size=3)
            p = [float(x) for x in 30 * p / np.linalg.norm(p)]
            n = [float(-x / 30 + 0.2 * e) for x, e in zip(p, rng.normal(size=3))]
            lines += [
                "[[contacts]]",
                f"position = [{p[0]!r}, {p[1]!r}, {p[2]!r}]",
                f"normal = [{n[0]!r}, {n[1]!r}, {n[2]!r}]",
                "friction = 0.5",
                "max_force = 10.0",
                "",
            ]
        (folder / f"candidate_{i:05}.toml").write_text("\n".join(lines))


def score(grasps: list, wrench: list[float]) -> dict:
    """On a worker: one chunk's columns (one thread: the worker processes run side by
    side)."""
    return gf.evaluate(grasps, wrench=wrench, jobs=1)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("folder", nargs="?", type=Path, help="a folder of grasp files")
    parser.add_argument("--candidates", type=int, default=200, help="grasps to generate without a folder")
    parser.add_argument("--chunk", type=int, default=25, help="grasps per task")
    parser.add_argument("--scheduler", help="a running cluster's scheduler address")
    parser.add_argument("--csv", type=Path, help="write the whole table here")
    parser.add_argument("--wrench", default="0,0,-9.81,0,0,0", help="fx,fy,fz,tx,ty,tz")
    args = parser.parse_args()
    wrench = [float(x) for x in args.wrench.split(",")]

    from dask.distributed import Client, LocalCluster

    with tempfile.TemporaryDirectory() as tmp:
        folder = args.folder
        if folder is None:
            folder = Path(tmp)
            write_candidates(folder, args.candidates)
        files = sorted(p for p in folder.iterdir() if p.suffix in (".toml", ".json"))
        if not files:
            print(f"{folder}: no grasp files (*.toml, *.json)", file=sys.stderr)
            return 1
        grasps, names, unreadable = [], [], []
        for path in files:
            try:
                grasps.append(gf.Grasp.load(path))
                names.append(path.name)
            except (gf.GraspError, OSError) as e:
                unreadable.append(f"{path.name}: {e}")
        if not grasps:
            print("\n".join(unreadable), file=sys.stderr)
            return 1

        cluster = None
        if args.scheduler:
            client = Client(args.scheduler, timeout=60)
        else:
            cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
            client = Client(cluster, timeout=60)
        try:
            start = time.perf_counter()
            chunks = [grasps[k : k + args.chunk] for k in range(0, len(grasps), args.chunk)]
            futures = client.map(score, client.scatter(chunks), wrench=wrench, pure=False)
            parts = client.gather(futures)
            seconds = time.perf_counter() - start
        finally:
            client.close()
            if cluster is not None:
                cluster.close()

    table = {k: np.concatenate([p[k] for p in parts]) for k in ("force_closure", "epsilon", "vertices", "sigma")}
    errors = sum((p["error"] for p in parts), [])
    print(f"{len(grasps)} grasps from {folder} scored in {seconds:.2f} s on {len(chunks)} tasks")
    print(f"force-closure: {int(table['force_closure'].sum())}, refused: {sum(e is not None for e in errors)}, unreadable: {len(unreadable)}")
    order = np.argsort(-table["epsilon"], kind="stable")
    print(f"\n{'grasp':24} {'epsilon':>10} {'vertices':>9} {'sigma':>9}")
    for i in order[:10]:
        print(f"{names[i]:24} {table['epsilon'][i]:10.5f} {table['vertices'][i]:9d} {table['sigma'][i]:9.4f}")
    for line in unreadable:
        print(line, file=sys.stderr)
    if args.csv:
        with args.csv.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["grasp", "force_closure", "epsilon", "vertices", "sigma", "error"])
            for i, name in enumerate(names):
                w.writerow([name, bool(table["force_closure"][i]), repr(float(table["epsilon"][i])),
                            int(table["vertices"][i]), repr(float(table["sigma"][i])), errors[i] or ""])
        print(f"\nwrote {args.csv}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
