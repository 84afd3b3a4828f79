"""The exception classes and their attributes: OSError for files, GraspTypeError (a
GraspError and a TypeError) for wrong types, GraspError subclasses with `contact` (from 1,
as in grasp files and messages), `field`, `unresisted_wrench`, `row`; InternalError (a
RuntimeError) for a panic, never pyo3_runtime.PanicException."""

import math
import subprocess
import sys

import numpy as np
import pytest
from scipy.optimize import linprog

import graspforce as gf
from conftest import example

CLASSES = [
    "GraspError", "ContactError", "NotForceClosureError", "DegenerateGraspError",
    "BudgetError", "TableFileError", "WrenchError", "GraspTypeError", "InternalError",
]


def test_the_classes():
    for name in CLASSES:
        cls = getattr(gf, name)
        assert cls.__module__ == "graspforce" and cls.__name__ == name
        assert name in gf.__all__
        assert issubclass(cls, Exception)
    for name in CLASSES[1:-1]:
        assert issubclass(getattr(gf, name), gf.GraspError)
    assert issubclass(gf.GraspError, ValueError)
    assert issubclass(gf.GraspTypeError, TypeError)
    assert issubclass(gf.InternalError, RuntimeError)
    assert not issubclass(gf.InternalError, gf.GraspError)
    # Every GraspError has the attributes, None when they do not apply.
    e = gf.GraspError("x")
    assert e.contact is None and e.field is None
    assert gf.NotForceClosureError("x").unresisted_wrench is None
    assert gf.WrenchError("x").row is None


def test_files_raise_os_errors(tmp_path):
    with pytest.raises(FileNotFoundError) as e:
        gf.Grasp.load(tmp_path / "missing.toml")
    assert e.value.filename == str(tmp_path / "missing.toml")
    assert "missing.toml" in str(e.value) and "cannot read" in str(e.value)
    with pytest.raises(FileNotFoundError):
        gf.Table.load(tmp_path / "missing.gft")
    table = gf.Grasp.load(example("teapot_a")).build()
    with pytest.raises(FileNotFoundError) as e:
        table.save(tmp_path / "no_folder" / "t.gft")
    assert "no_folder" in str(e.value)
    (tmp_path / "file").write_text("x")
    with pytest.raises(NotADirectoryError):
        table.save(tmp_path / "file" / "t.gft")
    with pytest.raises(IsADirectoryError):
        gf.Grasp.load(tmp_path)
    # A file that is there but is not a table file is bad input, not a system error.
    (tmp_path / "t.gft").write_bytes(b"GRSPFTAB" + bytes(40))
    with pytest.raises(gf.TableFileError):
        gf.Table.load(tmp_path / "t.gft")
    with pytest.raises(gf.TableFileError):
        gf.Table.from_bytes(b"not a table")


def contact(**kw):
    args = dict(position=[0.0, 0.0, -1.0], normal=[0.0, 0.0, 1.0], friction=0.5, max_force=1.0)
    args.update(kw)
    return gf.Contact(args.pop("position"), args.pop("normal"), **args)


def type_error(fn, *parts):
    with pytest.raises(TypeError) as e:
        fn()
    assert isinstance(e.value, gf.GraspTypeError) and isinstance(e.value, gf.GraspError)
    for p in parts:
        assert p in str(e.value), str(e.value)
    return e.value


def test_wrong_types_raise_type_errors(tables):
    solver = tables["teapot_a"].solver()
    grasp = gf.Grasp.load(example("teapot_a"))
    type_error(lambda: solver.solve(np.array(["a"] * 6)), "w_ext", "dtype")
    type_error(lambda: solver.solve("abcdef"), "w_ext", "dtype")
    type_error(lambda: solver.solve_batch(np.zeros((3, 6), dtype=complex)), "dtype complex128")
    type_error(lambda: solver.solve_batch(np.zeros((3, 6), dtype=bool)), "dtype bool")
    type_error(lambda: solver.solve_batch("W"), "W_ext")
    assert type_error(lambda: contact(position="abc"), "`position`").field == "position"
    assert type_error(lambda: contact(max_force="ten"), "`max_force`").field == "max_force"
    assert type_error(lambda: contact(friction=True), "a bool is not one").field == "friction"
    assert type_error(lambda: contact(model=3), "`model`").field == "model"
    type_error(lambda: contact(friction_sides=4.0), "`friction_sides`")
    e = type_error(lambda: gf.Grasp([contact(), "x"], 4), "contact 2", "not a graspforce.Contact")
    assert e.contact == 2
    type_error(lambda: gf.Grasp(5, 4), "`contacts`")
    type_error(lambda: gf.Grasp([contact()], "4"), "`friction_sides`")
    type_error(lambda: gf.evaluate("abc"), "`grasps`")
    type_error(lambda: gf.evaluate([grasp, 1]), "grasps[1]")
    type_error(lambda: gf.evaluate([grasp], jobs="2"), "`jobs`")
    type_error(lambda: gf.evaluate([grasp], max_memory=1.5), "`max_memory`")
    type_error(lambda: gf.evaluate([grasp], wrench=["a"] * 6), "wrench")
    p = np.zeros((1, 3, 3), dtype=complex)
    type_error(lambda: gf.evaluate_arrays(p, p.real, 0.5), "positions", "complex")
    type_error(lambda: solver.solve_batch(np.zeros((2, 6)), outputs=[1]), "outputs")
    type_error(lambda: solver.solve_batch(np.zeros((2, 6)), out=[np.zeros(2)]), "`out`")
    type_error(lambda: solver.solve_batch(np.zeros((2, 6)), out={"sigma": np.zeros(2, np.float32)}), "float32")
    type_error(lambda: solver.solve_batch(np.zeros((2, 6)), out={"vertex": np.zeros(2)}), "int64")


def test_wrong_values_are_not_type_errors(tables):
    """An integer out of range, a name that is not valid, a shape: GraspError, a
    ValueError, and not a TypeError."""
    grasp = gf.Grasp.load(example("teapot_a"))
    solver = tables["teapot_a"].solver()
    for fn in [
        lambda: gf.evaluate([grasp], jobs=0),
        lambda: gf.evaluate([grasp], max_memory=-1),
        lambda: contact(friction_sides=2),
        lambda: contact(friction_sides=10**6),
        lambda: contact(model="hard"),
        lambda: solver.solve([1, 2, 3]),
        lambda: solver.solve_batch(np.zeros((2, 6)), outputs=["sigma", "speed"]),
        lambda: solver.solve_batch(np.zeros((2, 6)), out={"sigma": np.zeros(3)}),
    ]:
        with pytest.raises(gf.GraspError) as e:
            fn()
        assert isinstance(e.value, ValueError) and not isinstance(e.value, TypeError), str(e.value)


def pinch_point():
    """The pinch with point contacts: it cannot resist a torque about the line between
    the fingertips."""
    text = example("pinch_soft").read_text()
    return gf.Grasp.from_toml(text.replace('model = "soft"\n', "").replace("torsional_friction = 2.0", ""))


def test_not_force_closure_error_has_the_unresisted_wrench():
    grasp = pinch_point()
    with pytest.raises(gf.NotForceClosureError) as e:
        grasp.build()
    w = e.value.unresisted_wrench
    assert isinstance(w, np.ndarray) and w.shape == (6,) and w.dtype == np.float64
    assert abs(np.linalg.norm(w) - 1) < 1e-9
    # Independently: no nonnegative combination of the primitive wrenches balances it (the
    # hand would produce -w), by an LP.
    Wk = grasp.primitive_wrenches()["wrench"]
    res = linprog(np.zeros(len(Wk)), A_eq=Wk.T, b_eq=-w, bounds=(0, None), method="highs")
    assert res.status == 2, res  # infeasible
    # A resisted wrench is feasible in the same LP (the check can fail).
    res = linprog(np.zeros(len(Wk)), A_eq=Wk.T, b_eq=[0, 0, 1, 0, 0, 0], bounds=(0, None), method="highs")
    assert res.status == 0
    assert isinstance(e.value, gf.GraspError) and isinstance(e.value, ValueError)


def bad_file(tmp_path, index, field, old, new):
    """teapot_a with contact `index` (0-based) given `new` instead of `old` in `field`."""
    text = example("teapot_a").read_text()
    parts = text.split("[[contacts]]")
    parts[index + 1] = parts[index + 1].replace(old, new, 1)
    assert old in text
    path = tmp_path / "bad.toml"
    path.write_text("[[contacts]]".join(parts))
    return path


def test_contact_errors_count_contacts_from_one(tmp_path):
    path = bad_file(tmp_path, 2, "friction", "friction = 0.2", "friction = -0.2")
    with pytest.raises(gf.ContactError) as e:
        gf.Grasp.load(path)
    assert e.value.contact == 3 and e.value.field == "friction"
    assert "contact 3" in str(e.value) and str(path) in str(e.value)
    path = bad_file(tmp_path, 0, "normal", "normal = [0.0, 0.0, 1.0]", "normal = [0.0, 0.0, 0.0]")
    with pytest.raises(gf.ContactError) as e:
        gf.Grasp.load(path)
    assert e.value.contact == 1 and e.value.field == "normal" and "contact 1" in str(e.value)
    # A single Contact(...) has no number in a grasp.
    with pytest.raises(gf.ContactError) as e:
        contact(normal=[0, 0, 0])
    assert e.value.contact is None and e.value.field == "normal"
    # A grasp-level field.
    with pytest.raises(gf.GraspError) as e:
        gf.Grasp([contact()], 2)
    assert e.value.field == "friction_sides" and e.value.contact is None


def test_evaluate_counts_contacts_from_one():
    """evaluate_arrays names a refused contact as Grasp does (from 1), with its entry in
    the arrays; evaluate's rows say what Grasp.build says."""
    p = np.array([[[0, 0, -1], [1, 0, 0], [-1, 0, 0]]] * 3, dtype=float)
    n = -p
    n[1, 1] = 0.0  # grasp 1 (a row, from 0), its second contact
    q = gf.evaluate_arrays(p, n, 0.5, jobs=1)
    assert q["error"][0] is None and q["error"][2] is None
    message = q["error"][1]
    assert message.startswith("grasp 1, contact 2 (positions[1, 1]): `normal`"), message
    with pytest.raises(gf.ContactError) as e:
        gf.Contact(p[1, 1], n[1, 1], friction=0.5, max_force=1.0)
    assert e.value.field == "normal" and "`normal`" in message


def test_friction_is_required_for_point_and_soft_contacts():
    for model in (None, "point", "soft"):
        with pytest.raises(gf.ContactError) as e:
            kw = {"torsional_friction": 0.1} if model == "soft" else {}
            gf.Contact([0, 0, -1], [0, 0, 1], max_force=1.0, model=model, **kw)
        assert e.value.field == "friction" and "missing" in str(e.value), str(e.value)
        assert "frictionless" in str(e.value)
    c = gf.Contact([0, 0, -1], [0, 0, 1], max_force=1.0, model="frictionless")
    assert c.friction == 0.0 and c.model == "frictionless"
    c = gf.Contact([0, 0, -1], [0, 0, 1], friction=0.0, max_force=1.0)
    assert c.friction == 0.0 and c.model == "point"


def test_budget_and_degenerate_errors():
    grasp = gf.Grasp.load(example("teapot_a"))
    with pytest.raises(gf.BudgetError) as e:
        grasp.build(max_memory=1000)
    assert e.value.budget == 1000 and "max_memory" in str(e.value)
    # A fifth contact 1e-5 mm from the first on a 66 mm grasp: too close for double
    # precision.
    text = example("teapot_a").read_text()
    text += "\n[[contacts]]\nposition = [1e-5, 0.0, -20.0]\nnormal = [0.0, 0.0, 1.0]\nfriction = 0.2\nmax_force = 20.0\n"
    with pytest.raises(gf.DegenerateGraspError) as e:
        gf.Grasp.from_toml(text).build()
    assert e.value.contacts == (1, 5) and e.value.contact == 1
    assert str(e.value).startswith("contacts 1 and 5:")
    # One contact's cone too thin.
    text = example("teapot_a").read_text().replace("friction = 0.2", "friction = 1e-7", 1)
    with pytest.raises(gf.DegenerateGraspError) as e:
        gf.Grasp.from_toml(text).build()
    assert e.value.contacts == (1,) and e.value.contact == 1 and "contact 1" in str(e.value)


def test_wrench_errors_name_the_row(tables):
    solver = tables["teapot_a"].solver()
    W = np.zeros((5, 6))
    W[:, 2] = 1.0
    W[3, 4] = math.nan
    with pytest.raises(gf.WrenchError) as e:
        solver.solve_batch(W)
    assert e.value.row == 3 and "W_ext[3]" in str(e.value)
    assert np.isnan(e.value.wrench[4]) and e.value.wrench[2] == 1.0
    with pytest.raises(gf.WrenchError) as e:
        solver.solve([0, 0, math.inf, 0, 0, 0])
    assert e.value.row is None and np.isinf(e.value.wrench[2])
    # With out=, the rows before the bad one are written.
    out = {"sigma": np.full(5, -1.0)}
    with pytest.raises(gf.WrenchError):
        tables["teapot_a"].solver().solve_batch(W, out=out)
    assert (out["sigma"][:3] > 0).all() and (out["sigma"][3:] == -1.0).all()


def test_a_panic_is_an_internal_error():
    with pytest.raises(gf.InternalError) as e:
        gf._panic_for_test()
    assert isinstance(e.value, RuntimeError) and isinstance(e.value, Exception)
    assert "a bug" in str(e.value) and "a panic, for the tests" in str(e.value)
    with pytest.raises(gf.InternalError) as e:
        gf._panic_for_test(in_pool=True)
    assert "on a pool thread" in str(e.value)
    # `except Exception` catches it (PanicException is a BaseException, which it misses).
    try:
        gf._panic_for_test()
    except Exception as caught:
        assert type(caught) is gf.InternalError
    # The module still works afterwards.
    assert gf.Grasp.load(example("teapot_a")).build().vertices > 0


def test_exceptions_pickle_with_their_attributes(tmp_path):
    import pickle

    with pytest.raises(gf.NotForceClosureError) as e:
        pinch_point().build()
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is gf.NotForceClosureError and str(back) == str(e.value)
    assert np.array_equal(back.unresisted_wrench, e.value.unresisted_wrench)
    with pytest.raises(gf.GraspTypeError) as e:
        contact(position="abc")
    back = pickle.loads(pickle.dumps(e.value))
    assert type(back) is gf.GraspTypeError and back.field == "position"


def test_no_backtrace_reaches_stderr_as_a_panic_exception():
    """In a fresh interpreter: the panic's exception is InternalError, and the process
    goes on to exit 0."""
    code = (
        "import graspforce as gf\n"
        "try:\n    gf._panic_for_test()\nexcept Exception as e:\n    print(type(e).__name__)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and r.stdout.strip() == "InternalError", r
    assert "PanicException" not in r.stderr
