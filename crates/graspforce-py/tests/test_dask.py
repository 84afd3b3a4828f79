"""A Dask LocalCluster of 2 worker processes: a table scattered to both (tables pickle as
their file's bytes), chunks of a trajectory scattered too (a chunk arrives in a worker as
an array that need not be aligned), each solved on a worker; the gathered answers equal a
local run bit for bit, within a time limit. A bad chunk and a panic come back to the
client as exceptions instead of hanging it."""

import logging
import sys
import time

import numpy as np
import pytest

import graspforce as gf

# Not skipped when dask is missing: scripts/test-all.sh installs dask[distributed].
import cloudpickle  # noqa: E402
from dask.distributed import Client, LocalCluster, wait  # noqa: E402

# The worker functions below go to the workers by value: the workers need not import this
# test module.
cloudpickle.register_pickle_by_value(sys.modules[__name__])

DEADLINE = 120.0  # seconds for the whole exchange with the cluster


def solve_chunk(table, W):
    """On a worker: the chunk's answers from a cold start, and whether it arrived aligned."""
    out = table.solver().solve_batch(W)
    return {"sigma": out["sigma"], "forces": out["forces"], "aligned": bool(W.flags.aligned)}


def solve_unaligned(table, W):
    """On a worker: the chunk copied to memory that is not 8-byte aligned first."""
    buf = bytearray(W.nbytes + 1)
    u = np.frombuffer(buf, dtype=np.float64, count=W.size, offset=1).reshape(W.shape)
    u[...] = W
    return table.solver().solve_batch(u)["sigma"]


def panic():
    gf._panic_for_test()


@pytest.fixture(scope="module")
def client():
    start = time.monotonic()
    with LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        dashboard_address=None,
        silence_logs=logging.ERROR,
    ) as cluster, Client(cluster, timeout=DEADLINE) as c:
        c.wait_for_workers(2, timeout=DEADLINE)
        assert time.monotonic() - start < DEADLINE
        yield c


def gathered(client, futures):
    wait(futures, timeout=DEADLINE)
    return client.gather(futures)


def test_scattered_table_and_chunks_solve_as_a_local_run(client, tables, teapot):
    _, W = teapot
    table = tables["teapot_a"]
    chunks = [np.ascontiguousarray(W[k : k + 250]) for k in range(0, len(W), 250)]
    local = [table.solver().solve_batch(c) for c in chunks]
    start = time.monotonic()
    remote_table = client.scatter(table, broadcast=True, hash=False)
    remote_chunks = client.scatter(chunks, hash=False)
    futures = [client.submit(solve_chunk, remote_table, c, pure=False) for c in remote_chunks]
    results = gathered(client, futures)
    unaligned = gathered(client, [client.submit(solve_unaligned, remote_table, c, pure=False) for c in remote_chunks])
    assert time.monotonic() - start < DEADLINE
    assert len(results) == len(chunks)
    workers = client.scheduler_info()["workers"]
    assert len(workers) == 2
    for r, u, expected in zip(results, unaligned, local):
        assert r["sigma"].tobytes() == expected["sigma"].tobytes()
        assert r["forces"].tobytes() == expected["forces"].tobytes()
        assert u.tobytes() == expected["sigma"].tobytes()


def test_errors_come_back_from_the_workers(client, tables, teapot):
    _, W = teapot
    bad = np.array(W[:20])
    bad[11, 3] = np.nan
    remote_table = client.scatter(tables["teapot_a"], broadcast=True, hash=False)
    future = client.submit(solve_chunk, remote_table, bad, pure=False)
    wait([future], timeout=DEADLINE)
    with pytest.raises(gf.WrenchError) as e:
        future.result(timeout=DEADLINE)
    assert e.value.row == 11
    future = client.submit(panic, pure=False)
    wait([future], timeout=DEADLINE)
    with pytest.raises(gf.InternalError):
        future.result(timeout=DEADLINE)
    # The workers are still there and answer.
    ok = client.submit(solve_chunk, remote_table, np.array(W[:5]), pure=False)
    assert gathered(client, [ok])[0]["sigma"].shape == (5,)


def test_evaluate_on_the_cluster(client, teapot):
    """Candidate grasps scattered in chunks and scored with gf.evaluate on the workers, as
    examples/python/dask_scoring.py does: the same columns as a local run."""
    from conftest import random_spec, grasp_of

    rng = np.random.default_rng(5)
    grasps = [grasp_of(random_spec(rng)) for _ in range(24)]
    _, W = teapot
    local = gf.evaluate(grasps, wrench=W[0], jobs=1)
    chunks = [grasps[k : k + 6] for k in range(0, len(grasps), 6)]
    futures = [client.submit(gf.evaluate, c, W[0], jobs=1, pure=False) for c in client.scatter(chunks, hash=False)]
    parts = gathered(client, futures)
    for key in ("force_closure", "epsilon", "vertices", "sigma", "hardest"):
        joined = np.concatenate([p[key] for p in parts])
        assert joined.tobytes() == local[key].tobytes(), key
    assert sum((p["error"] for p in parts), []) == local["error"]
