"""solve_batch from four threads at once answers as it does serially, and runs with the
interpreter released."""

import sys
import threading
import time

import numpy as np

import graspforce as gf


def long_trajectory(teapot, repeats):
    _, W = teapot
    return np.tile(W, (repeats, 1)) * np.repeat(np.linspace(0.5, 2.0, repeats), len(W))[:, None]


def same(a, b):
    return all(np.array_equal(a[k], b[k]) for k in a)


def test_four_threads_at_once_equal_serial(tables, teapot):
    W = long_trajectory(teapot, 20)
    names = ["teapot_a", "teapot_b", "teapot_a_soft", "teapot_a"]
    serial = [tables[n].solver().solve_batch(W) for n in names]
    results = [None] * 4
    start = threading.Barrier(4)

    def run(i):
        solver = tables[names[i]].solver()  # two threads share teapot_a's table
        start.wait()
        results[i] = solver.solve_batch(W)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i in range(4):
        assert same(results[i], serial[i]), names[i]


def test_one_solver_shared_by_threads(tables, teapot):
    """Calls on one solver take turns: every answer still optimal (sigma is unique; the
    forces may be another optimum where several exist)."""
    _, W = teapot
    table = tables["teapot_a"]
    want = table.solver().solve_batch(W)["sigma"]
    shared = table.solver()
    got = [None] * 4

    def run(i):
        if i % 2:
            got[i] = shared.solve_batch(W)["sigma"]
        else:
            got[i] = np.array([shared.solve(w).sigma for w in W])

    threads = [threading.Thread(target=run, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for g in got:
        np.testing.assert_allclose(g, want, rtol=1e-12, atol=0)


def test_batch_releases_the_interpreter(tables, teapot):
    """While one thread is inside solve_batch, another runs Python code. The switch interval
    is raised so that, were the interpreter held, the other thread could not run at all."""
    W = long_trajectory(teapot, 300)
    solver = tables["teapot_a"].solver()
    window = {}
    ticks = []
    done = threading.Event()

    def batch():
        window["start"] = time.perf_counter()
        solver.solve_batch(W)
        window["end"] = time.perf_counter()
        done.set()

    old = sys.getswitchinterval()
    sys.setswitchinterval(10.0)
    try:
        worker = threading.Thread(target=batch)
        worker.start()
        while not done.is_set():
            ticks.append(time.perf_counter())
        worker.join()
    finally:
        sys.setswitchinterval(old)
    inside = [t for t in ticks if window["start"] < t < window["end"]]
    assert len(inside) > 0, "no Python code ran while solve_batch was running"


def test_build_from_threads(teapot):
    """Builds of one grasp in several threads give the same table."""
    from conftest import example

    grasp = gf.Grasp.load(example("teapot_b"))
    tables = [None] * 4

    def run(i):
        tables[i] = grasp.build()

    threads = [threading.Thread(target=run, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    info = [t.info() for t in tables]
    for i in info:
        i.pop("offline_ms")
    assert all(i == info[0] for i in info)
