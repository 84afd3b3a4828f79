"""Bad input raises GraspError (a ValueError) with a message that says what is wrong and
where."""

import math

import numpy as np
import pytest

import graspforce as gf
from conftest import example


def contact(**kw):
    args = dict(position=[0.0, 0.0, -1.0], normal=[0.0, 0.0, 1.0], friction=0.5, max_force=1.0)
    args.update(kw)
    pos, normal = args.pop("position"), args.pop("normal")
    return gf.Contact(pos, normal, **args)


def raises(fn, *parts):
    with pytest.raises(gf.GraspError) as e:
        fn()
    assert isinstance(e.value, ValueError)
    for p in parts:
        assert p in str(e.value), str(e.value)
    return str(e.value)


def test_grasp_error_is_a_value_error():
    assert issubclass(gf.GraspError, ValueError)
    assert gf.GraspError.__module__ == "graspforce"


def test_zero_normal():
    raises(lambda: contact(normal=[0, 0, 0]), "Contact", "`normal`", "zero", "nonzero")


def test_zero_normal_in_a_file(tmp_path):
    text = example("teapot_a").read_text().replace("normal = [0.0, 0.0, 1.0]", "normal = [0.0, 0.0, 0.0]", 1)
    path = tmp_path / "bad.toml"
    path.write_text(text)
    raises(lambda: gf.Grasp.load(path), str(path), "contact 1", "`normal`", "nonzero")


def test_bad_contact_fields():
    raises(lambda: contact(position=[0, 0]), "`position`", "shape (3,)", "got shape (2,)")
    raises(lambda: contact(position="abc"), "`position`", "dtype")
    raises(lambda: contact(normal=[0, 0, 1j]), "`normal`", "complex")
    raises(lambda: contact(friction=-0.1), "`friction`", ">= 0")
    raises(lambda: contact(friction=math.nan), "`friction`", "finite")
    raises(lambda: contact(max_force=0.0), "`max_force`", "> 0")
    raises(lambda: contact(max_force="ten"), "`max_force`", "number")
    raises(lambda: contact(model="hard"), "`model`", '"point", "frictionless" or "soft"')
    raises(lambda: contact(model="soft"), "`torsional_friction`", "missing")
    raises(lambda: contact(torsional_friction=0.1), "`torsional_friction`", "only a soft contact")
    raises(lambda: contact(model="frictionless"), "`friction`", "frictionless")
    raises(lambda: contact(friction_sides=2), "`friction_sides`", "at least 3")
    raises(lambda: contact(tangent=[0, 0, 2]), "`tangent`", "parallel")


def test_bad_grasp_fields():
    c = contact()
    raises(lambda: gf.Grasp([c], 2), "`friction_sides`", "at least 3")
    raises(lambda: gf.Grasp([], 4), "`contacts`", "empty")
    raises(lambda: gf.Grasp([c, "x"], 4), "contact 2", "not a graspforce.Contact")
    raises(lambda: gf.Grasp([c], 4, cone_approximation="outer"), "`cone_approximation`", "inscribed")
    with pytest.raises(FileNotFoundError, match="cannot read the grasp file: .*'no/such/grasp.toml'"):
        gf.Grasp.load("no/such/grasp.toml")
    raises(lambda: gf.Grasp.from_toml("friction_sides = 4\n"), "contacts")


def test_not_force_closure():
    """The point-contact pinch cannot resist torque about the line between the fingertips;
    the message names a wrench it cannot resist."""
    text = example("pinch_soft").read_text()
    text = text.replace('model = "soft"\n', "").replace("torsional_friction = 2.0", "")
    e = raises(lambda: gf.Grasp.from_toml(text).build(), "not force-closure", "cannot resist")
    # The unresisted wrench is a torque about x (the line through the fingertips).
    w = [float(x) for x in e.split("along [")[1].split("]")[0].split(",")]
    assert abs(abs(w[3]) - 1) < 1e-3 and max(abs(x) for i, x in enumerate(w) if i != 3) < 1e-3
    # A loaded file is named first, and frictionless contacts are named, as the command does.
    frictionless = [contact(model="frictionless", friction=None, position=[0, 0, z], normal=[0, 0, -z]) for z in (-1, 1)]
    raises(lambda: gf.Grasp(frictionless, 4).build(), "not force-closure", "contacts 1 and 2 are frictionless")


def test_bad_wrenches(tables):
    solver = tables["teapot_a"].solver()
    raises(lambda: solver.solve([1, 2, 3]), "w_ext", "shape (6,)", "got shape (3,)")
    raises(lambda: solver.solve(np.zeros((6, 1))), "w_ext", "got shape (6, 1)")
    raises(lambda: solver.solve([0, 0, 1, 0, math.nan, 0]), "w_ext", "non-finite")
    raises(lambda: solver.solve([0, 0, math.inf, 0, 0, 0]), "w_ext", "non-finite")
    raises(lambda: solver.solve(np.array(["a"] * 6)), "w_ext", "dtype")
    raises(lambda: solver.solve([[1, 2], [3]]), "w_ext", "not an array of numbers")
    W = np.zeros((5, 6))
    W[3, 2] = math.nan
    raises(lambda: solver.solve_batch(W), "W_ext[3]", "non-finite")
    raises(lambda: solver.solve_batch(np.zeros(6)), "W_ext", "shape (N, 6)", "got shape (6,)")
    raises(lambda: solver.solve_batch(np.zeros((3, 5))), "W_ext", "got shape (3, 5)")
    raises(lambda: solver.solve_batch(np.zeros((3, 6), dtype=complex)), "W_ext", "dtype complex128")
    raises(lambda: solver.solve_batch(np.zeros((3, 6), dtype=bool)), "W_ext", "dtype bool")
    raises(lambda: solver.solve_batch(np.array([["x"] * 6])), "W_ext", "dtype")


def test_a_bad_wrench_keeps_the_warm_start(tables, teapot):
    _, W = teapot
    solver = tables["teapot_a"].solver()
    solver.solve(W[0])
    before = solver.warm_start
    with pytest.raises(gf.GraspError):
        solver.solve([math.nan] * 6)
    assert solver.warm_start == before


def test_bad_table_files(tmp_path):
    raises(lambda: gf.Table.from_bytes(b"not a table"), "not a graspforce table file")
    path = tmp_path / "t.gft"
    path.write_bytes(b"GRSPFTAB" + bytes(40))
    raises(lambda: gf.Table.load(path), str(path), "table file")
    with pytest.raises(FileNotFoundError, match="cannot read the table file: .*missing.gft'"):
        gf.Table.load(tmp_path / "missing.gft")
    good = gf.Grasp.load(example("teapot_a")).build().to_bytes()
    damaged = bytearray(good)
    damaged[len(good) // 2] ^= 1
    raises(lambda: gf.Table.from_bytes(bytes(damaged)), "corrupted")
    raises(lambda: gf.Table.load(path, max_memory=10), "memory budget", "max_memory")
