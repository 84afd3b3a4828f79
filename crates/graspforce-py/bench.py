"""How fast graspforce is from Python, on the paper's grasp (a) over its teapot trajectory.

One run prints, from that run:
- Solver.solve_batch per instant (the 1000 instants in one call, arrays back), beside the
  Rust walk per instant measured by `graspforce bench` (median and mean of its walk);
- one Solver.solve call from Python (a wrench in, a Solution out);
- scipy.optimize.linprog (HiGHS) per instant on the same linearized problem, and the
  speed-up of solve_batch and of solve over it;
- solve_batch per instant at 1,000, 100,000 and 1,000,000 rows, on the teapot trajectory
  tiled and on random wrenches: new arrays for every output (the default), the caller's
  arrays for every output (out=), and sigma and vertex alone into the caller's arrays
  (outputs=, out=); beside the Rust walk per instant on the very same rows in the same
  run (Solver._time_walk: the library's walk over the rows, timed in Rust around the loop,
  nothing written), each call from a cold start.

Run from anywhere in the repository, with the package installed:

    python crates/graspforce-py/bench.py              # everything
    python crates/graspforce-py/bench.py --scaling    # the rows table alone
    GRASPFORCE=target/release/graspforce python crates/graspforce-py/bench.py   # that binary

This is a benchmark, not a test: nothing here asserts a time. Times on a shared machine
move from minute to minute; the ratios of one run are the figures to read.
"""

from __future__ import annotations

import os

# One BLAS thread: numpy's thread pool would otherwise compete with the timed code for the
# machine's cores (nothing timed here calls BLAS).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import statistics  # noqa: E402
import subprocess  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

import graspforce as gf  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
GRASP = ROOT / "examples" / "teapot_a.toml"


def machine() -> str:
    model = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model}, {os.cpu_count()} logical CPUs, {platform.system()}"


def rust_walk() -> dict | None:
    """`graspforce bench` on the same grasp and trajectory: the walk's per-instant times."""
    # GRASPFORCE=path/to/graspforce: that binary instead of building one.
    binary = os.environ.get("GRASPFORCE")
    command = [binary] if binary else ["cargo", "run", "--release", "-q", "--"]
    cmd = [*command, "bench", str(GRASP), "--trajectory", "teapot", "--json"]
    try:
        out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError) as e:
        print(f"(the Rust figure is missing: {' '.join(cmd)} failed: {e})")
        return None
    return json.loads(out.stdout)["online"]["walk"]


def per_call(fn, calls: int, rounds: int) -> list[float]:
    """Seconds per call of fn(), one figure per round."""
    out = []
    for _ in range(rounds):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        out.append((time.perf_counter() - start) / calls)
    return out


def timed(fn) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start


def scaling(table, W) -> None:
    """solve_batch per instant as the batch grows, with and without out=, beside the Rust
    walk on the same rows."""
    solver = table.solver()
    m = table.contacts
    rng = np.random.default_rng(2026)
    # Random directions with the trajectory's magnitudes (sigma about as large).
    scale = np.abs(W).max(axis=0)
    print(f"{'rows':>9} {'sequence':9} {'Rust walk':>10} {'default':>10} {'out= all':>10} "
          f"{'sigma,vertex':>13}   ratios to the walk")
    for n in (1_000, 100_000, 1_000_000):
        repeats = {1_000: 501, 100_000: 21, 1_000_000: 7}[n]
        tiled = np.ascontiguousarray(np.tile(W, (n // len(W), 1)))
        random = np.ascontiguousarray(rng.normal(size=(n, 6)) * scale)
        for name, rows in (("teapot", tiled), ("random", random)):
            out_all = {
                "sigma": np.empty(n), "vertex": np.empty(n, dtype=np.int64),
                "forces": np.empty((n, m, 3)), "local_forces": np.empty((n, m, 3)),
                "torsion": np.empty((n, m)),
            }
            out_two = {"sigma": out_all["sigma"], "vertex": out_all["vertex"]}

            # The four ways in turn, round after round (each call from a cold start), so
            # that the machine's moods fall on all of them alike; the median of each.
            ways = {
                "walk": lambda: solver._time_walk(rows)[0],
                "default": lambda: timed(lambda: solver.solve_batch(rows)),
                "into": lambda: timed(lambda: solver.solve_batch(rows, out=out_all)),
                "two": lambda: timed(lambda: solver.solve_batch(rows, out=out_two)),
            }
            times = {k: [] for k in ways}
            for _ in range(repeats):
                for k, way in ways.items():
                    solver.reset()
                    times[k].append(way())
            walk, default, into, two = (statistics.median(times[k]) / n for k in ways)
            # The answers agree: the same rows give the same sigmas every way.
            solver.reset()
            assert np.array_equal(solver.solve_batch(rows, outputs="sigma")["sigma"], out_all["sigma"])
            ns = 1e9
            print(f"{n:9,} {name:9} {walk * ns:8.1f} ns {default * ns:7.1f} ns {into * ns:7.1f} ns "
                  f"{two * ns:10.1f} ns   {default / walk:.2f}x {into / walk:.2f}x {two / walk:.2f}x")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--scaling", action="store_true", help="only the rows table")
    args = parser.parse_args()
    print(f"machine: {machine()}")
    print(f"graspforce {gf.__version__}, numpy {np.__version__}")
    table = gf.Grasp.load(GRASP).build()
    solver = table.solver()
    _, W = gf.teapot_trajectory()
    n = len(W)
    print(f"grasp (a): {table.vertices} vertices, {table.bases} bases; {n} instants\n")
    if args.scaling:
        scaling(table, W)
        return

    # Many short rounds, and their median: a round the machine's other work interrupts is
    # an outlier, not a shift (as `graspforce bench` times short batches of one instant).

    # solve_batch: the whole trajectory per call, arrays back; one call a round.
    solver.solve_batch(W)
    batch = [t / n for t in per_call(lambda: solver.solve_batch(W), 1, 3000)]
    batch_ns = statistics.median(batch) * 1e9

    # solve: one call per instant, through the trajectory 50 instants a round (the warm
    # start walks as in a controller); the loop's own cost is measured and taken off.
    chunks = [list(W[k : k + 50]) for k in range(0, n, 50)]
    f = solver.solve

    def rounds(body):
        out = []
        for _ in range(100):
            for rows in chunks:
                start = time.perf_counter()
                body(rows)
                out.append((time.perf_counter() - start) / len(rows))
        return out

    def through(rows):
        for w in rows:
            f(w)

    def empty(rows):
        for w in rows:
            pass

    solve = rounds(through)
    loop = rounds(empty)
    solve_ns = (statistics.median(solve) - statistics.median(loop)) * 1e9

    # linprog (HiGHS) on the same primitive wrenches, per instant.
    from scipy.optimize import linprog

    Wk = table.grasp.primitive_wrenches()["wrench"]
    K = len(Wk)
    sample = W[:: n // 200]
    start = time.perf_counter()
    for w in sample:
        res = linprog(np.ones(K), A_eq=Wk.T, b_eq=-w, bounds=(0, None), method="highs")
        assert res.status == 0
    lp_ns = (time.perf_counter() - start) / len(sample) * 1e9

    walk = rust_walk()
    print(f"{'per instant':44} {'median':>12}")
    print(f"{'Solver.solve_batch (1000 instants a call)':44} {batch_ns:10.1f} ns")
    if walk:
        print(f"{'Rust walk, graspforce bench: median':44} {walk['median_ns']:10.1f} ns")
        print(f"{'Rust walk, graspforce bench: mean of passes':44} {walk['mean_ns']:10.1f} ns")
    print(f"{'Solver.solve, one call from Python':44} {solve_ns:10.1f} ns")
    print(f"{'scipy.optimize.linprog (HiGHS)':44} {lp_ns / 1e3:10.1f} us\n")
    if walk:
        print(f"solve_batch / Rust walk: {batch_ns / walk['median_ns']:.2f}x the median, {batch_ns / walk['mean_ns']:.2f}x the mean")
    print(f"solve one call: {'under' if solve_ns < 1000 else 'over'} 1 us")
    print(f"speed-up over linprog per instant: solve_batch {lp_ns / batch_ns:,.0f}x, solve {lp_ns / solve_ns:,.0f}x\n")
    scaling(table, W)


if __name__ == "__main__":
    main()
