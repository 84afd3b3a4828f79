"""solve_batch(W_ext, outputs=..., out=...): only the outputs asked for, written into the
caller's arrays when given, each equal bit for bit to the default call's."""

import numpy as np
import pytest

import graspforce as gf

NAMES = ["sigma", "vertex", "forces", "local_forces", "torsion"]


def empty_out(n, m, names=NAMES):
    shapes = {"sigma": (n,), "vertex": (n,), "forces": (n, m, 3), "local_forces": (n, m, 3), "torsion": (n, m)}
    return {k: np.full(shapes[k], -7, dtype=np.int64 if k == "vertex" else np.float64) for k in names}


def test_the_default_is_unchanged(tables, teapot):
    _, W = teapot
    got = tables["teapot_a_soft"].solver().solve_batch(W)
    assert list(got) == NAMES
    m = tables["teapot_a_soft"].contacts
    assert got["sigma"].shape == (1000,) and got["vertex"].dtype == np.int64
    assert got["forces"].shape == (1000, m, 3) and got["torsion"].shape == (1000, m)
    assert all(a.flags.c_contiguous and a.flags.writeable for a in got.values())


@pytest.mark.parametrize("name", ["teapot_a", "teapot_a_soft"])
def test_out_writes_every_output_in_place(tables, teapot, name):
    _, W = teapot
    table = tables[name]
    expected = table.solver().solve_batch(W)
    out = empty_out(len(W), table.contacts)
    solver = table.solver()
    got = solver.solve_batch(W, out=out)
    assert list(got) == NAMES
    for k in NAMES:
        assert got[k] is out[k]
        assert got[k].tobytes() == expected[k].tobytes(), k
    # Reused: the warm start goes on from the last row, and the answers are the same.
    again = solver.solve_batch(W, out=out)
    assert again["sigma"].tobytes() == expected["sigma"].tobytes()


def test_outputs_choose_what_is_computed(tables, teapot):
    _, W = teapot
    table = tables["teapot_a"]
    expected = table.solver().solve_batch(W)
    for names in [("sigma",), ("sigma", "vertex"), ("vertex", "forces"), ("torsion",), "local_forces"]:
        got = table.solver().solve_batch(W, outputs=names)
        names = [names] if isinstance(names, str) else list(names)
        assert list(got) == [k for k in NAMES if k in names]
        for k in got:
            assert got[k].tobytes() == expected[k].tobytes()
    # Some outputs into the caller's arrays, another new.
    out = empty_out(len(W), table.contacts, ["sigma"])
    got = table.solver().solve_batch(W, outputs=("sigma", "vertex"), out=out)
    assert got["sigma"] is out["sigma"] and list(got) == ["sigma", "vertex"]
    assert got["vertex"].tobytes() == expected["vertex"].tobytes()
    # With out alone, what out names.
    got = table.solver().solve_batch(W, out=out)
    assert list(got) == ["sigma"]


def test_out_views_of_a_larger_buffer(tables, teapot):
    """The leading rows of a larger C-contiguous buffer are a valid out array, and rows
    past them are left alone."""
    _, W = teapot
    table = tables["teapot_a"]
    expected = table.solver().solve_batch(W[:600])
    buf = np.full(1000, -1.0)
    got = table.solver().solve_batch(W[:600], out={"sigma": buf[:600]})
    assert buf[:600].tobytes() == expected["sigma"].tobytes() and (buf[600:] == -1.0).all()
    assert got["sigma"].base is buf


def test_bad_out_arrays(tables, teapot):
    _, W = teapot
    W = W[:10]
    solver = tables["teapot_a"].solver()
    m = tables["teapot_a"].contacts

    def refused(out, *parts, outputs=None):
        with pytest.raises(gf.GraspError) as e:
            solver.solve_batch(W, out=out, outputs=outputs)
        for p in parts:
            assert p in str(e.value), str(e.value)
        return e.value

    refused({"sigma": np.zeros(9)}, "out['sigma']", "shape (9,)", "(10,)")
    refused({"forces": np.zeros((10, m))}, "out['forces']", f"(10, {m}, 3)")
    refused({"sigma": np.zeros(20)[::2]}, "C-contiguous")
    buf = bytearray(81)
    refused({"sigma": np.frombuffer(buf, offset=1, count=10)}, "aligned")
    ro = np.zeros(10)
    ro.flags.writeable = False
    refused({"sigma": ro}, "writeable")
    shared = np.zeros((10, m, 3))
    refused({"forces": shared, "local_forces": shared}, "shares memory")
    Wc = np.ascontiguousarray(W)
    with pytest.raises(gf.GraspError, match="shares memory"):
        solver.solve_batch(Wc, out={"sigma": Wc.reshape(-1)[:10]})
    refused({"speed": np.zeros(10)}, "speed", "outputs are")
    refused({"forces": np.zeros((10, m, 3))}, "`outputs` does not name", outputs=("sigma",))
    with pytest.raises(gf.GraspError, match="names no output"):
        solver.solve_batch(W, outputs=())
    # Nothing was written to W, and a bad out leaves the warm start as it was.
    before = solver.warm_start
    with pytest.raises(gf.GraspError):
        solver.solve_batch(W, out={"sigma": np.zeros(3)})
    assert solver.warm_start == before


def test_an_empty_batch(tables):
    solver = tables["teapot_a"].solver()
    got = solver.solve_batch(np.zeros((0, 6)), out={"sigma": np.zeros(0)}, outputs=("sigma", "forces"))
    assert got["sigma"].shape == (0,) and got["forces"].shape == (0, 4, 3)
