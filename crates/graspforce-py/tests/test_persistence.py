"""Saved tables load and answer bit for bit as the tables they were saved from; Grasp,
Table, Solver and Solution survive pickling."""

import pickle

import numpy as np
import pytest

import graspforce as gf
from conftest import example


def bits(a):
    return np.ascontiguousarray(a).tobytes()


def same_answers(t1, t2, W):
    a, b = t1.solver().solve_batch(W), t2.solver().solve_batch(W)
    return set(a) == set(b) and all(bits(a[k]) == bits(b[k]) for k in a)


@pytest.mark.parametrize("name", ["teapot_a", "teapot_a_soft", "pinch_soft"])
def test_saved_table_answers_bit_identically(name, tables, teapot, tmp_path):
    _, W = teapot
    table = tables[name]
    path = tmp_path / f"{name}.gft"
    table.save(path)
    loaded = gf.Table.load(path)
    assert same_answers(table, loaded, W)
    assert loaded.to_bytes() == table.to_bytes() == path.read_bytes()
    # The same figures, but for table_bytes, which counts the memory each one holds, and
    # offline_ms: a file does not store its build time (the same grasp, the same bytes).
    info, loaded_info = table.info(), loaded.info()
    assert info.pop("table_bytes") > 0 and loaded_info.pop("table_bytes") > 0
    assert info.pop("offline_ms") > 0 and loaded_info.pop("offline_ms") == 0
    assert loaded_info == info
    assert loaded.grasp == table.grasp
    s1, s2 = table.solver().solve(W[3]), loaded.solver().solve(W[3])
    assert s1.certificate == s2.certificate


def test_save_replaces_atomically(tables, tmp_path):
    path = tmp_path / "t.gft"
    tables["pinch_soft"].save(path)
    tables["teapot_a"].save(path)
    assert gf.Table.load(path).vertices == tables["teapot_a"].vertices
    assert [p.name for p in tmp_path.iterdir()] == ["t.gft"]


def test_pickle_round_trips(tables, teapot):
    _, W = teapot
    for name in ["teapot_a", "teapot_a_soft"]:
        table = tables[name]
        grasp = gf.Grasp.load(example(name))
        for protocol in (2, pickle.HIGHEST_PROTOCOL):
            g = pickle.loads(pickle.dumps(grasp, protocol))
            assert g == grasp and g.path == grasp.path
            np.testing.assert_array_equal(g.frames, grasp.frames)
            assert [c == d for c, d in zip(g.contacts, grasp.contacts)]
            t = pickle.loads(pickle.dumps(table, protocol))
            assert same_answers(t, table, W)
            assert t.to_bytes() == table.to_bytes()
            c = grasp.contacts[1]
            assert pickle.loads(pickle.dumps(c, protocol)) == c
            solver = table.solver()
            s = solver.solve(W[10])
            u = pickle.loads(pickle.dumps(s, protocol))
            for attr in ("sigma", "vertex", "basis", "steps", "status", "certificate"):
                assert getattr(u, attr) == getattr(s, attr), attr
            for attr in ("forces", "local_forces", "torsion", "w_ext"):
                assert bits(getattr(u, attr)) == bits(getattr(s, attr)), attr
            v = pickle.loads(pickle.dumps(solver, protocol))
            assert v.warm_start == solver.warm_start
            assert bits(v.solve(W[11]).forces) == bits(solver.solve(W[11]).forces)
    # A grasp pickled builds the same table.
    g = pickle.loads(pickle.dumps(gf.Grasp.load(example("teapot_b"))))
    assert same_answers(g.build(), tables["teapot_b"], W)


def test_pickled_grasps_cross_processes(tables, teapot):
    """A grasp pickled to another process builds there and answers as here."""
    import multiprocessing as mp

    _, W = teapot
    ctx = mp.get_context("spawn")
    with ctx.Pool(1) as pool:
        got = pool.apply(_solve_in_child, (gf.Grasp.load(example("teapot_a")), W[:50]))
    want = tables["teapot_a"].solver().solve_batch(W[:50])
    assert all(bits(got[k]) == bits(want[k]) for k in want)


def _solve_in_child(grasp, W):
    return grasp.build().solver().solve_batch(W)
