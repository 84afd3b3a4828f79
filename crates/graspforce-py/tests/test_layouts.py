"""Arrays in every layout numpy makes are taken, and answer bit for bit as an aligned
C-contiguous float64 copy of the same numbers does: C- and F-ordered, strided (rows,
columns, reversed), not aligned (numpy.frombuffer at an odd offset, as a chunk arrives in
a Dask worker), big-endian, read-only."""

import numpy as np
import pytest

import graspforce as gf
from conftest import example


def unaligned(a):
    """The numbers of `a`, C-ordered, in memory that is not 8-byte aligned."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    buf = bytearray(a.nbytes + 1)
    u = np.frombuffer(buf, dtype=np.float64, count=a.size, offset=1).reshape(a.shape)
    u[...] = a
    assert not u.flags.aligned and u.flags.c_contiguous
    return u


def strided(a):
    """The numbers of `a` in every other row of a larger array (not contiguous)."""
    a = np.asarray(a, dtype=np.float64)
    big = np.zeros((2 * a.shape[0],) + a.shape[1:]) if a.ndim else np.zeros(2)
    big[::2] = a
    view = big[::2]
    assert not view.flags.c_contiguous or a.shape[0] <= 1
    return view


def column_strided(a):
    """The numbers of `a` (2-D or more) every other column of a wider array."""
    a = np.asarray(a, dtype=np.float64)
    shape = a.shape[:-1] + (2 * a.shape[-1],)
    big = np.zeros(shape)
    big[..., ::2] = a
    return big[..., ::2]


def reversed_twice(a):
    """The numbers of `a` through a view with negative strides."""
    a = np.asarray(a, dtype=np.float64)
    r = np.ascontiguousarray(a[::-1])
    return r[::-1]


def layouts(a):
    """`a` in every layout, by name."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    out = {
        "C": a.copy(),
        "unaligned C": unaligned(a),
        "F": np.asfortranarray(a),
        "unaligned F": unaligned(a.T).T,
        "strided rows": strided(a),
        "reversed": reversed_twice(a),
        "big-endian": a.astype(">f8"),
        "read-only": a.copy(),
        "unaligned strided": unaligned(np.repeat(a, 2, axis=0))[::2],
    }
    out["read-only"].flags.writeable = False
    if a.ndim >= 2:
        out["strided columns"] = column_strided(a)
    return out


def same_bits(x, y):
    x, y = np.asarray(x), np.asarray(y)
    return x.dtype == y.dtype and x.shape == y.shape and x.tobytes() == y.tobytes()


def test_the_layouts_are_what_they_say(teapot):
    _, W = teapot
    ls = layouts(W[:10])
    assert not ls["unaligned C"].flags.aligned
    assert not ls["unaligned F"].flags.aligned and ls["unaligned F"].flags.f_contiguous
    assert not ls["unaligned strided"].flags.aligned
    assert not ls["unaligned strided"].flags.c_contiguous
    assert ls["F"].flags.f_contiguous and not ls["F"].flags.c_contiguous
    assert ls["reversed"].strides[0] < 0
    for name, a in ls.items():
        assert np.array_equal(a, W[:10]), name


@pytest.mark.parametrize("name", list(layouts(np.zeros((3, 6)))))
def test_solve_batch_in_every_layout(tables, teapot, name):
    _, W = teapot
    table = tables["teapot_a"]
    expected = table.solver().solve_batch(np.ascontiguousarray(W))
    got = table.solver().solve_batch(layouts(W)[name])
    assert list(got) == list(expected)
    for key in expected:
        assert same_bits(got[key], expected[key]), (name, key)


@pytest.mark.parametrize("name", list(layouts(np.zeros((3, 6)))))
def test_solve_batch_with_out_in_every_layout(tables, teapot, name):
    _, W = teapot
    table = tables["teapot_a"]
    expected = table.solver().solve_batch(W)
    out = {"sigma": np.empty(len(W)), "forces": np.empty((len(W), table.contacts, 3))}
    got = table.solver().solve_batch(layouts(W)[name], out=out)
    assert got["sigma"] is out["sigma"] and got["forces"] is out["forces"]
    assert same_bits(out["sigma"], expected["sigma"]) and same_bits(out["forces"], expected["forces"])


def test_solve_in_every_layout(tables, teapot):
    """Each row of the trajectory, as a (6,) array in every layout (a row of an unaligned
    array, of an F-ordered one, every other number of a longer one), from the same warm
    starts: the same answers, bit for bit."""
    _, W = teapot
    table = tables["teapot_a"]
    rows = W[::25]
    reference = table.solver()
    expected = [reference.solve(np.ascontiguousarray(w)) for w in rows]
    variants = {
        "unaligned": [unaligned(w) for w in rows],
        "row of unaligned": list(unaligned(rows)),
        "row of F": list(np.asfortranarray(rows)),
        "every other": [strided(w) for w in rows],
        "big-endian": [w.astype(">f8") for w in rows],
        "reversed": [reversed_twice(w) for w in rows],
        "list": [list(w) for w in rows],
    }
    for name, ws in variants.items():
        solver = table.solver()
        for w, e in zip(ws, expected):
            s = solver.solve(w)
            assert s.sigma.hex() == e.sigma.hex() and s.vertex == e.vertex, name
            assert same_bits(s.forces, e.forces) and same_bits(s.w_ext, e.w_ext), name


def candidates():
    return [gf.Grasp.load(example(n)) for n in ("teapot_a", "teapot_b", "teapot_a_soft", "pinch_soft")]


def test_evaluate_wrench_in_every_layout(teapot):
    _, W = teapot
    grasps = candidates()
    expected = gf.evaluate(grasps, wrench=np.ascontiguousarray(W[7]), jobs=1)
    for name, w in layouts(W[7]).items():
        got = gf.evaluate(grasps, wrench=w, jobs=1)
        for key in ("force_closure", "epsilon", "vertices", "sigma", "hardest", "torque_scale"):
            assert same_bits(got[key], expected[key]), (name, key)
        assert got["error"] == expected["error"]


def random_arrays(g=12, m=4, seed=7):
    rng = np.random.default_rng(seed)
    p = rng.normal(size=(g, m, 3))
    p /= np.linalg.norm(p, axis=2, keepdims=True)
    n = -p + 0.3 * rng.normal(size=(g, m, 3))
    mu = rng.uniform(0.3, 1.0, size=(g, m))
    f = rng.uniform(1.0, 5.0, size=(g, m))
    return p, n, mu, f


@pytest.mark.parametrize("name", list(layouts(np.zeros((3, 2, 3)))))
def test_evaluate_arrays_in_every_layout(name):
    p, n, mu, f = random_arrays()
    w = np.array([0.1, 0.0, -1.0, 0.0, 0.02, 0.0])
    expected = gf.evaluate_arrays(p, n, mu, f, wrench=w, jobs=1)
    assert expected["force_closure"].any()
    got = gf.evaluate_arrays(
        layouts(p)[name], layouts(n)[name], layouts(mu)[name], layouts(f)[name],
        wrench=layouts(w).get(name, w), jobs=1,
    )
    for key in ("force_closure", "epsilon", "vertices", "sigma", "hardest", "torque_scale"):
        assert same_bits(got[key], expected[key]), key
    assert got["error"] == expected["error"]


def test_contact_in_every_layout():
    position, normal, tangent = [0.5, -1.25, 3.0], [0.1, 0.2, -1.0], [1.0, 0.5, 0.3]
    expected = gf.Contact(position, normal, friction=0.5, max_force=2.0, tangent=tangent)
    for name in layouts(np.zeros(3)):
        c = gf.Contact(
            layouts(position)[name], layouts(normal)[name],
            friction=0.5, max_force=2.0, tangent=layouts(tangent)[name],
        )
        assert c == expected, name
        assert [x.hex() for x in c.position] == [x.hex() for x in expected.position]
    # A row of an unaligned (m, 3) array, as a Dask worker receives contact arrays.
    rows = unaligned(np.array([position, normal]))
    assert gf.Contact(rows[0], rows[1], friction=0.5, max_force=2.0, tangent=tangent) == expected


def test_solve_batch_reads_an_unaligned_array_in_place_or_copies_it_untouched(tables, teapot):
    """The caller's unaligned array is not written to."""
    _, W = teapot
    u = unaligned(W)
    before = u.tobytes()
    tables["teapot_a"].solver().solve_batch(u)
    assert u.tobytes() == before
