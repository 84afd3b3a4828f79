"""Hostile input to every entry point of the package: non-finite, signed-zero, huge and tiny
numbers; wrong shapes, dtypes and memory layouts; masked arrays; bools where numbers go;
empty and very long batches; cone sides, thread counts and memory budgets out of range;
duplicated contacts, zero and non-unit normals. Each answer is either right (checked
against scipy and numpy, reference.py) or an exception of a sensible type whose message
names the argument (and the row or contact) and what would be valid; bad rows of a batch
evaluation land in its `error` column and the good rows keep their answers.

Inputs that once ended the interpreter (an allocation that failed) run in a child process
with a bounded address space, so that a regression fails the test instead of the run.
"""

import math
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import graspforce as gf
import reference as ref
from conftest import example, grasp_of

# Six contacts at the centres of the faces of the cube [-1, 1]^3, normals inward.
FACES = [
    ([0.0, 0.0, -1.0], [0.0, 0.0, 1.0]),
    ([0.0, 0.0, 1.0], [0.0, 0.0, -1.0]),
    ([0.0, -1.0, 0.0], [0.0, 1.0, 0.0]),
    ([0.0, 1.0, 0.0], [0.0, -1.0, 0.0]),
    ([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
    ([1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]),
]
POSITIONS = np.array([p for p, _ in FACES])
NORMALS = np.array([n for _, n in FACES])
WRENCH = np.array([0.1, 0.2, -1.0, 0.05, 0.0, 0.02])


def cube_spec(positions=POSITIONS, normals=NORMALS, friction=0.5, max_force=1.0, sides=4) -> dict:
    return {
        "friction_sides": sides,
        "contacts": [
            {"position": list(map(float, p)), "normal": list(map(float, n)), "friction": friction, "max_force": max_force}
            for p, n in zip(positions, normals)
        ],
    }


CUBE = cube_spec()
CUBE_MODEL = ref.model_of(CUBE)
CUBE_VERTICES, CUBE_EPSILON = ref.hull_figures(CUBE_MODEL)


def contact(**kw):
    args = dict(position=[0.0, 0.0, -1.0], normal=[0.0, 0.0, 1.0], friction=0.5, max_force=1.0)
    args.update(kw)
    pos, normal = args.pop("position"), args.pop("normal")
    return gf.Contact(pos, normal, **args)


def raises(fn, *parts, kind=gf.GraspError):
    """Calls fn, expects `kind`, and checks that its message has every part (and no word of
    the implementation)."""
    with pytest.raises(kind) as e:
        fn()
    message = str(e.value)
    for p in parts:
        assert p in message, message
    for word in ("panic", "Rust", "PyErr", "unwrap", "usize", "i64"):
        assert word not in message, message
    return message


def isolated(code: str, headroom: int = 1 << 30, timeout: float = 300):
    """Runs `code` (after `import numpy as np, graspforce as gf`) in a fresh interpreter
    whose address space is limited to what it has after the imports plus `headroom` bytes;
    returns the completed process. An allocation that fails then fails fast, whether it ends
    in a MemoryError or ends the process. Linux only (RLIMIT_AS, /proc)."""
    if not sys.platform.startswith("linux"):
        pytest.skip("the address-space limit of the child process needs Linux")
    prelude = textwrap.dedent(
        f"""
        import resource
        import numpy as np
        import graspforce as gf
        with open("/proc/self/status") as f:
            size = next(int(l.split()[1]) * 1024 for l in f if l.startswith("VmSize:"))
        limit = size + {headroom}
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        """
    )
    return subprocess.run(
        [sys.executable, "-c", prelude + textwrap.dedent(code)],
        capture_output=True,
        text=True,
        timeout=timeout,
    )


@pytest.fixture(scope="module")
def cube_table():
    return grasp_of(CUBE).build()


# --- Contact and Grasp: numbers -----------------------------------------------------------


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize("field", ["position", "normal", "tangent"])
def test_non_finite_vectors(field, value):
    v = [value, 1.0, 0.0]
    raises(lambda: contact(**{field: v}), "Contact", f"`{field}`", "finite")


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize("field", ["friction", "max_force", "torsional_friction"])
def test_non_finite_numbers(field, value):
    kw = {"model": "soft", "torsional_friction": 0.1} if field == "torsional_friction" else {}
    kw[field] = value
    raises(lambda: contact(**kw), "Contact", f"`{field}`", "finite")


@pytest.mark.parametrize("field", ["friction", "max_force", "torsional_friction", "friction_sides"])
@pytest.mark.parametrize("value", [True, False, np.True_])
def test_a_bool_is_not_a_number(field, value):
    """friction=True once meant 1.0, max_force=True 1 N, friction_sides=True one side."""
    kw = {"model": "soft", "torsional_friction": 0.1} if field == "torsional_friction" else {}
    kw[field] = value
    raises(lambda: contact(**kw), "Contact", f"`{field}`", f"is {value!r}")


def test_signed_zero_and_tiny_numbers():
    """-0.0 is 0 where 0 is valid; a subnormal coordinate is a number like any, a force
    bound below 1e-50 too small to square."""
    assert contact(friction=-0.0).friction == 0.0
    assert contact(position=[-0.0, 0.0, -1.0]).position == [0.0, 0.0, -1.0]
    raises(lambda: contact(normal=[0.0, 0.0, -0.0]), "`normal`", "zero", "nonzero")
    raises(lambda: contact(max_force=-0.0), "`max_force`", "> 0")
    raises(lambda: contact(max_force=5e-324), "`max_force`", "is 5e-324", "too small for f64")
    assert contact(position=[5e-324, 0.0, -1.0]).position == [5e-324, 0.0, -1.0]
    # A subnormal normal is still a direction.
    g = gf.Grasp([contact(normal=[0.0, 0.0, 5e-324])], 4)
    np.testing.assert_array_equal(g.frames[0, 0], [0.0, 0.0, 1.0])


@pytest.mark.parametrize(
    "kw, field",
    [
        ({"friction": 1e308}, "`friction`"),
        ({"max_force": 1e308}, "`max_force`"),
        ({"position": [1e308, 0.0, 0.0]}, "`position`"),
        ({"model": "soft", "torsional_friction": 1e308}, "`torsional_friction`"),
    ],
)
def test_huge_numbers_are_refused_before_they_overflow(kw, field):
    raises(lambda: contact(**kw), field, "too large for f64")


@pytest.mark.parametrize("sides", [0, 1, 2])
def test_too_few_sides(sides):
    raises(lambda: contact(friction_sides=sides), "`friction_sides`", f"is {sides}", "at least 3")
    raises(lambda: gf.Grasp([contact()], sides), "`friction_sides`", "at least 3")
    raises(lambda: gf.evaluate_arrays(POSITIONS[None], NORMALS[None], 0.5, friction_sides=sides), "`friction_sides`", "at least 3")


@pytest.mark.parametrize("sides", [-1, 3.0, "8", 10**30])
def test_sides_that_are_not_a_count(sides):
    raises(lambda: contact(friction_sides=sides), "`friction_sides`", "give an integer")
    raises(lambda: gf.Grasp([contact()], sides), "`friction_sides`", "give an integer")
    raises(lambda: gf.evaluate_arrays(POSITIONS[None], NORMALS[None], 0.5, friction_sides=sides), "`friction_sides`", "give an integer")


@pytest.mark.parametrize("sides", [4097, 10**9, 2**63 - 2])
def test_more_sides_than_the_offline_phase_takes(sides):
    """A cone of n sides has n primitive wrenches or more and the offline phase takes 4096
    in all: more sides were once taken and refused (or worse) only later."""
    parts = ("`friction_sides`", f"is {sides}", "from 3 to 4096")
    raises(lambda: contact(friction_sides=sides), *parts)
    raises(lambda: contact(model="soft", torsional_friction=0.1, friction_sides=sides), *parts)
    raises(lambda: gf.Grasp([contact()], sides), *parts)
    raises(lambda: gf.evaluate_arrays(POSITIONS[None], NORMALS[None], 0.5, friction_sides=sides), *parts)
    # A grasp file and a pickle are refused in the same words, naming the contact.
    text = example("teapot_a").read_text().replace("friction_sides = 10", f"friction_sides = {sides}", 1)
    assert text != example("teapot_a").read_text()
    raises(lambda: gf.Grasp.from_toml(text), "<toml>", *parts)
    soft = 'model = "soft"\ntorsional_friction = 0.1\nfriction_sides = %d\n' % sides
    text = example("teapot_a").read_text().replace("[[contacts]]\n", "[[contacts]]\n" + soft, 1)
    raises(lambda: gf.Grasp.from_toml(text), "<toml>", "contact 1", *parts)
    g = gf.Grasp.load(example("teapot_a"))
    (restore, (state,)) = g.__reduce__()
    raises(lambda: restore((sides,) + state[1:]), "pickled Grasp", *parts)
    c = contact()
    (restore, (state,)) = c.__reduce__()
    raises(lambda: restore(state[:6] + (sides,) + state[7:]), "Contact", *parts)


def test_the_most_sides_are_taken():
    g = gf.Grasp([contact(friction_sides=4096)], 3)
    assert g.generators == [4096]
    out = gf.evaluate([gf.Grasp([contact(), contact(position=[0.0, 0.0, 1.0], normal=[0.0, 0.0, -1.0])], 4096)])
    assert "8192 primitive wrenches" in out["error"][0] and "4096" in out["error"][0]


def test_a_soft_cone_whose_generator_count_would_wrap_runs_no_build():
    """A soft contact of 2^63 - 2 sides has (2 L + 1) n + 2 generators, which wraps to 4 in
    64-bit arithmetic: the build then tried to make them all and the process died."""
    code = """
        try:
            c = [gf.Contact(p, n, friction=0.5, max_force=1.0) for p, n in %r]
            c[0] = gf.Contact([0, 0, -1], [0, 0, 1], friction=0.5, max_force=1.0, model="soft",
                              torsional_friction=0.1, friction_sides=2**63 - 2)
            gf.Grasp(c, 4).build()
        except gf.GraspError as e:
            print("GraspError:", e)
    """ % (FACES,)
    done = isolated(code)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "GraspError" in done.stdout and "from 3 to 4096" in done.stdout, done.stdout


def test_primitive_wrenches_of_a_grasp_too_large_for_the_offline_phase():
    """Grasp(..., 10**9).primitive_wrenches() once asked for 6e9 wrenches and the process
    died; a grasp the offline phase cannot take is refused in words."""
    g = gf.Grasp([contact(friction_sides=4096), contact(position=[0.0, 0.0, 1.0], normal=[0.0, 0.0, -1.0])], 4096)
    raises(lambda: g.primitive_wrenches(), "8192 primitive wrenches", "4096", "friction_sides")
    assert len(gf.Grasp([contact(friction_sides=4096)], 3).primitive_wrenches()["wrench"]) == 4096
    code = """
        text = open(%r).read().replace("friction_sides = 10", "friction_sides = 1000000000", 1)
        try:
            gf.Grasp.from_toml(text).primitive_wrenches()
        except gf.GraspError as e:
            print("GraspError:", e)
    """ % str(example("teapot_a"))
    done = isolated(code)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "GraspError" in done.stdout, done.stdout


# --- Contact and Grasp: other values --------------------------------------------------------


def test_model_and_cone_approximation_values():
    """None is the default (as for the other optional fields); a value that is not a name
    is refused with the names, not with a bare TypeError."""
    assert contact(model=None).model == "point"
    assert gf.Grasp([contact()], 4, cone_approximation=None).cone_approximation == "inscribed"
    raises(lambda: contact(model=1), "`model` is 1", '"point", "frictionless" or "soft"')
    raises(lambda: contact(model="POINT"), '`model` is "POINT"', '"point"')
    raises(lambda: gf.Grasp([contact()], 4, cone_approximation=0), "`cone_approximation` is 0", '"inscribed"')
    raises(lambda: gf.Grasp([contact()], 4, cone_approximation="outer"), '`cone_approximation` is "outer"', '"circumscribed"')


@pytest.mark.parametrize(
    "value, part",
    [
        ([0.0, 0.0], "got shape (2,)"),
        ([0.0, 0.0, 1.0, 0.0], "got shape (4,)"),
        ([[0.0, 0.0, 1.0]], "got shape (1, 3)"),
        (5.0, "got shape (1,)"),
        ([0.0, [0.0], 1.0], "not an array of numbers"),
        (np.array([0, 0, 1], dtype=bool), "dtype bool"),
        (np.array([0, 0, 1], dtype=object), "dtype object"),
        (np.array([0, 0, 1], dtype=complex), "dtype complex128"),
        ("abc", "dtype <U3"),
        (None, "dtype object"),
    ],
)
def test_bad_vectors(value, part):
    raises(lambda: contact(normal=value), "`normal`", part)


@pytest.mark.parametrize(
    "make",
    [
        lambda v: v.astype(np.int32),
        lambda v: v.astype(np.float32),
        lambda v: v.astype(">f8"),
        lambda v: v.astype(np.longdouble),
        lambda v: np.repeat(v, 2)[::2],
        lambda v: v[::-1].copy()[::-1],
        lambda v: np.frombuffer(v.tobytes()),
        lambda v: v.tolist(),
        lambda v: tuple(v),
        lambda v: np.ma.masked_array(v, mask=[False, False, False]),
    ],
)
def test_vectors_of_any_real_dtype_and_layout(make):
    v = np.array([0.0, 0.0, -2.0])
    c = gf.Contact(make(v), make(-v), friction=0.5, max_force=1.0)
    assert c.position == [0.0, 0.0, -2.0] and c.normal == [0.0, 0.0, 2.0]


def test_masked_vectors():
    """numpy.asarray reads a masked entry's hidden value: it was taken as if given."""
    v = np.ma.masked_array([0.0, 7.0, -1.0], mask=[False, True, False])
    raises(lambda: contact(position=v), "`position`", "masked", "masked entries (1 of 3)")
    raises(lambda: contact(tangent=v), "`tangent`", "masked")


def test_zero_and_non_unit_normals():
    raises(lambda: contact(normal=[0, 0, 0]), "`normal`", "zero", "nonzero")
    for scale in (1e-300, 7.5, 1e300):
        spec = cube_spec(normals=NORMALS * scale)
        out = gf.evaluate([grasp_of(spec)])
        assert out["force_closure"][0] and out["error"][0] is None
        assert out["vertices"][0] == CUBE_VERTICES
        assert out["epsilon"][0] == pytest.approx(CUBE_EPSILON, rel=1e-9)


def test_duplicated_contacts():
    """Every contact twice: the same hull of primitive wrenches, so the same epsilon,
    vertices and sigma (by qhull and linprog on the duplicated model)."""
    spec = dict(CUBE, contacts=CUBE["contacts"] * 2)
    model = ref.model_of(spec)
    vertices, epsilon = ref.hull_figures(model)
    sigma = ref.lp_sigma(model, WRENCH)
    out = gf.evaluate([grasp_of(spec)], wrench=WRENCH)
    assert out["vertices"][0] == vertices == CUBE_VERTICES
    assert out["epsilon"][0] == pytest.approx(epsilon, rel=1e-9)
    assert out["sigma"][0] == pytest.approx(sigma, rel=1e-7)
    table = grasp_of(spec).build()
    assert table.vertices == vertices
    assert table.solver().solve(WRENCH).sigma == pytest.approx(sigma, rel=1e-7)
    # One contact six times spans no six dimensions: not force-closure, and said so.
    one = grasp_of(dict(CUBE, contacts=CUBE["contacts"][:1] * 6))
    assert ref.force_closure_margin(ref.model_of(dict(CUBE, contacts=CUBE["contacts"][:1] * 6))) == 0.0
    out = gf.evaluate([one])
    assert not out["force_closure"][0] and out["error"][0] is None
    raises(lambda: one.build(), "not force-closure")


@pytest.mark.parametrize(
    "contacts, part",
    [
        (contact(), "give a list of graspforce.Contact"),
        (5, "give a list of graspforce.Contact"),
        ([], "empty"),
        ([contact(), "x"], "contact 2"),
        ([contact(), None], "contact 2"),
    ],
)
def test_bad_contact_lists(contacts, part):
    raises(lambda: gf.Grasp(contacts, 4), part)


# --- Memory budgets and thread counts -----------------------------------------------------


BAD_BUDGETS = [-1, 2**64, True, np.False_, 1.5, "4GiB"]


@pytest.mark.parametrize("budget", BAD_BUDGETS)
def test_bad_memory_budgets(budget, tmp_path, cube_table):
    """A negative budget was an OverflowError without the argument's name, True one byte."""
    parts = ("`max_memory`", "bytes", "None for the default")
    g = grasp_of(CUBE)
    raises(lambda: g.build(max_memory=budget), *parts)
    raises(lambda: gf.evaluate([g], max_memory=budget), *parts)
    raises(lambda: gf.evaluate_arrays(POSITIONS[None], NORMALS[None], 0.5, max_memory=budget), *parts)
    path = tmp_path / "t.gft"
    cube_table.save(path)
    raises(lambda: gf.Table.load(path, max_memory=budget), *parts)


def test_tiny_memory_budgets(tmp_path, cube_table):
    g = grasp_of(CUBE)
    for budget in (0, 1, 1000):
        raises(lambda: g.build(max_memory=budget), "memory budget", "max_memory")
        out = gf.evaluate([g, g], max_memory=budget)
        assert all("max_memory" in e for e in out["error"])
        assert not out["force_closure"].any()
    path = tmp_path / "t.gft"
    cube_table.save(path)
    raises(lambda: gf.Table.load(path, max_memory=0), "memory budget of 0 bytes", "max_memory")
    assert gf.Table.load(path, max_memory=np.uint64(1 << 30)).vertices == cube_table.vertices
    assert g.build(max_memory=2**64 - 1).vertices == CUBE_VERTICES


@pytest.mark.parametrize("jobs", [0, -1, 1025, 10**30, 2.0, "2", True, np.True_])
def test_bad_thread_counts(jobs):
    raises(lambda: gf.evaluate([grasp_of(CUBE)], jobs=jobs), "`jobs`", "from 1 to 1024")
    raises(lambda: gf.evaluate_arrays(POSITIONS[None], NORMALS[None], 0.5, jobs=jobs), "`jobs`", "from 1 to 1024")


@pytest.mark.parametrize("jobs", [None, 1, np.int64(2), 1024])
def test_thread_counts(jobs):
    out = gf.evaluate([grasp_of(CUBE)] * 3, jobs=jobs)
    np.testing.assert_allclose(out["epsilon"], CUBE_EPSILON, rtol=1e-9)


# --- evaluate ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "grasps, part",
    [
        (None, "`grasps` is None"),
        (5, "`grasps` is 5"),
        ("abc", "`grasps` is 'abc'"),
        (b"abc", "`grasps` is b'abc'"),
        ("g", "for one grasp give [grasp]"),
        (["g", 1], "grasps[1] is 1"),
        (["g", None], "grasps[1] is None"),
        (["g", "g", contact()], "grasps[2] is Contact("),
    ],
)
def test_bad_grasp_lists(grasps, part):
    g = grasp_of(CUBE)
    fill = lambda x: g if isinstance(x, str) and x == "g" else x  # noqa: E731
    arg = g if grasps == "g" else [fill(x) for x in grasps] if isinstance(grasps, list) else grasps
    raises(lambda: gf.evaluate(arg), part)


def test_empty_and_duplicated_batches():
    out = gf.evaluate([])
    assert out["hardest"].shape == (0, 6) and out["error"] == []
    assert all(len(out[k]) == 0 for k in ("force_closure", "epsilon", "vertices", "sigma", "torque_scale"))
    out = gf.evaluate_arrays(np.zeros((0, 6, 3)), np.zeros((0, 6, 3)), 0.5, wrench=WRENCH)
    assert out["hardest"].shape == (0, 6) and out["error"] == []
    g = grasp_of(CUBE)
    out = gf.evaluate(iter([g, g, g]), wrench=WRENCH)
    np.testing.assert_allclose(out["epsilon"], CUBE_EPSILON, rtol=1e-9)
    np.testing.assert_allclose(out["sigma"], ref.lp_sigma(CUBE_MODEL, WRENCH), rtol=1e-7)


@pytest.mark.parametrize(
    "wrench, part",
    [
        ([0.0] * 5, "got shape (5,)"),
        ([0.0] * 7, "got shape (7,)"),
        (np.zeros((1, 6)), "got shape (1, 6)"),
        (np.zeros((3, 6)), "got shape (3, 6)"),
        (1.0, "got shape (1,)"),
        ([math.nan] + [0.0] * 5, "non-finite"),
        ([0.0] * 5 + [-math.inf], "non-finite"),
        (np.zeros(6, dtype=complex), "dtype complex128"),
        (np.zeros(6, dtype=bool), "dtype bool"),
        ("abcdef", "dtype <U6"),
        (np.ma.masked_array(np.ones(6), mask=[True] + [False] * 5), "masked"),
    ],
)
def test_bad_evaluate_wrenches(wrench, part):
    raises(lambda: gf.evaluate([grasp_of(CUBE)], wrench=wrench), "wrench", part)
    raises(lambda: gf.evaluate_arrays(POSITIONS[None], NORMALS[None], 0.5, wrench=wrench), "wrench", part)


@pytest.mark.parametrize("scale", [1e300, 1e-300, 1e-308, 5e-324, -0.0])
def test_evaluate_wrench_extremes(scale):
    """sigma is positively homogeneous: sigma(c w) = c sigma(w), by linprog on w."""
    sigma = ref.lp_sigma(CUBE_MODEL, np.ones(6))
    out = gf.evaluate([grasp_of(CUBE)], wrench=np.full(6, scale))
    assert out["error"] == [None]
    assert out["sigma"][0] == pytest.approx(abs(scale) * sigma, rel=1e-9, abs=1e-323)


def test_evaluate_wrench_whose_sigma_overflows():
    """sigma(1e308 [1, ..., 1]) = 6e308 by linprog on [1, ..., 1]: past f64, an error in
    the row (the grasp's other figures kept)."""
    assert ref.lp_sigma(CUBE_MODEL, np.ones(6)) * 1e308 > np.finfo(float).max
    out = gf.evaluate([grasp_of(CUBE)], wrench=np.full(6, 1e308))
    assert "too large" in out["error"][0]


def test_bad_rows_of_evaluate_arrays_keep_the_good_ones():
    """One bad contact in each of several grasps: those rows carry the error (grasp and
    contact, the contact from 1 with its entry in the arrays) and the others are right, by
    qhull and linprog."""
    G = 8
    P = np.repeat(POSITIONS[None], G, axis=0)
    N = np.repeat(NORMALS[None], G, axis=0)
    mu = np.full((G, 6), 0.5)
    f = np.full((G, 6), 1.0)
    N[1, 2] = 0.0
    N[2, 3, 0] = math.nan
    P[4, 0, 1] = math.inf
    mu[5, 4] = -0.5
    f[6, 5] = 0.0
    mu[7, 1] = math.nan
    out = gf.evaluate_arrays(P, N, mu, f, friction_sides=4, wrench=WRENCH)
    bad = {
        1: "grasp 1, contact 3 (positions[1, 2]): `normal`",
        2: "grasp 2, contact 4 (positions[2, 3]): `normal`",
        4: "grasp 4, contact 1 (positions[4, 0]): `position`",
        5: "grasp 5, contact 5 (positions[5, 4]): `friction`",
        6: "grasp 6, contact 6 (positions[6, 5]): `max_force`",
        7: "grasp 7, contact 2 (positions[7, 1]): `friction`",
    }
    sigma = ref.lp_sigma(CUBE_MODEL, WRENCH)
    for g in range(G):
        if g in bad:
            assert out["error"][g].startswith(bad[g]), out["error"][g]
            assert not out["force_closure"][g] and out["vertices"][g] == 0
            assert math.isnan(out["sigma"][g]) and np.isnan(out["hardest"][g]).all()
        else:
            assert out["error"][g] is None
            assert out["vertices"][g] == CUBE_VERTICES
            assert out["epsilon"][g] == pytest.approx(CUBE_EPSILON, rel=1e-9)
            assert out["sigma"][g] == pytest.approx(sigma, rel=1e-7)


@pytest.mark.parametrize(
    "positions, normals, part",
    [
        (POSITIONS[None, :, :2], NORMALS[None, :, :2], "got shape (1, 6, 2)"),
        (np.zeros((2, 0, 3)), np.zeros((2, 0, 3)), "no contacts"),
        (POSITIONS, NORMALS, "for one grasp give positions[None]"),
        (POSITIONS[0], NORMALS[0], "got shape (3,)"),
        (1.0, 1.0, "got shape (1,)"),
        (POSITIONS[None, None], NORMALS[None, None], "got shape (1, 1, 6, 3)"),
        ([POSITIONS.tolist(), POSITIONS[:3].tolist()], NORMALS[None], "not an array of numbers"),
        (POSITIONS[None], NORMALS[None, :5], "normals has shape (1, 5, 3) but positions (1, 6, 3)"),
        (POSITIONS[None].astype(bool), NORMALS[None], "dtype bool"),
        (POSITIONS[None].astype(object), NORMALS[None], "dtype object"),
        (POSITIONS[None].astype(complex), NORMALS[None], "dtype complex128"),
        (np.ma.masked_array(POSITIONS[None], mask=POSITIONS[None] == 1.0), NORMALS[None], "masked"),
    ],
)
def test_bad_arrays_of_evaluate_arrays(positions, normals, part):
    raises(lambda: gf.evaluate_arrays(positions, normals, 0.5), part)


@pytest.mark.parametrize(
    "friction, part",
    [
        (np.full((2, 6), 0.5), "(G, m) = (1, 6)"),
        (np.full(7, 0.5), "got shape (7,)"),
        (np.full((6, 1), 0.5), "got shape (6, 1)"),
        (True, "dtype bool"),
        (None, "dtype object"),
        ("0.5", "dtype <U3"),
        (0.5 + 0j, "dtype complex128"),
    ],
)
def test_bad_friction_of_evaluate_arrays(friction, part):
    raises(lambda: gf.evaluate_arrays(POSITIONS[None], NORMALS[None], friction), "friction", part)


@pytest.mark.parametrize(
    "make",
    [
        lambda a: a.astype(np.float32),
        lambda a: a.astype(">f8"),
        lambda a: np.asfortranarray(a),
        lambda a: a[::-1][::-1],
        lambda a: np.repeat(a, 2, axis=-1)[..., ::2],
        lambda a: np.frombuffer(a.tobytes()).reshape(a.shape),
        lambda a: a.tolist(),
    ],
)
def test_evaluate_arrays_of_any_layout(make):
    P = np.repeat(POSITIONS[None], 3, axis=0)
    N = np.repeat(NORMALS[None], 3, axis=0)
    out = gf.evaluate_arrays(make(P), make(N), 0.5, friction_sides=4)
    assert out["error"] == [None] * 3
    np.testing.assert_allclose(out["epsilon"], CUBE_EPSILON, rtol=1e-6)


def test_twenty_thousand_grasps():
    """20,000 grasps in one call: every row answered in input order, a bad one in the
    middle an error of its own; a non-grasp at the end of a list of 20,000 refused before
    any work. Time and memory stay those of the grasps themselves."""
    G = 20_000
    rng = np.random.default_rng(7)
    P = POSITIONS[None] + 0.05 * rng.normal(size=(G, 6, 3))
    N = NORMALS[None] + 0.2 * rng.normal(size=(G, 6, 3))
    N[12_345, 3] = 0.0
    start = time.perf_counter()
    out = gf.evaluate_arrays(P, N, 0.5, friction_sides=3)
    assert time.perf_counter() - start < 300
    assert len(out["error"]) == G and out["hardest"].shape == (G, 6)
    assert out["error"][12_345].startswith("grasp 12345, contact 4 (positions[12345, 3]): `normal`")
    assert sum(e is not None for e in out["error"]) == 1
    # Spot checks against qhull, rows far apart.
    checked = 0
    for g in (0, 9_999, 19_999):
        model = ref.model_of(cube_spec(P[g], N[g], sides=3))
        margin = ref.force_closure_margin(model)
        if margin > 1e-6:
            assert out["force_closure"][g]
            assert out["epsilon"][g] == pytest.approx(ref.hull_figures(model)[1], rel=1e-6)
            checked += 1
        elif margin < -1e-6:
            assert not out["force_closure"][g]
            checked += 1
    assert checked > 0
    grasps = [grasp_of(cube_spec(P[g], N[g], sides=3)) for g in range(0, G, 1000)] * 1000
    start = time.perf_counter()
    raises(lambda: gf.evaluate(grasps + [5]), f"grasps[{len(grasps)}] is 5")
    assert time.perf_counter() - start < 10


# --- Solver ----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "make",
    [
        lambda w: w.astype(np.float32),
        lambda w: w.astype(">f8"),
        lambda w: np.repeat(w, 2)[::2],
        lambda w: w[::-1].copy()[::-1],
        lambda w: np.frombuffer(w.tobytes()),
        lambda w: w.tolist(),
        lambda w: tuple(w),
        lambda w: w.astype(np.longdouble),
        lambda w: np.ma.masked_array(w, mask=False),
    ],
)
def test_solve_of_any_layout(make, cube_table):
    w = WRENCH.astype(np.float32).astype(float)
    s = cube_table.solver().solve(make(w))
    assert s.sigma == pytest.approx(ref.lp_sigma(CUBE_MODEL, w), rel=1e-7)


@pytest.mark.parametrize(
    "w_ext, part",
    [
        (np.zeros((1, 6)), "got shape (1, 6)"),
        (1.0, "got shape (1,)"),
        (None, "dtype object"),
        (np.zeros(6, dtype=object), "dtype object"),
        (np.full(6, np.inf), "non-finite"),
        (np.full(6, -1e308), "too large"),
        (np.full(6, 1e308), "too large"),
        (np.ma.masked_array(WRENCH, mask=[False, True] + [False] * 4), "masked"),
    ],
)
def test_bad_solve_wrenches(w_ext, part, cube_table):
    solver = cube_table.solver()
    solver.solve(WRENCH)
    warm = solver.warm_start
    raises(lambda: solver.solve(w_ext), "w_ext", part)
    assert solver.warm_start == warm


@pytest.mark.parametrize("scale", [1e300, 1e-300, 1e-308, 5e-324, -0.0, 0.0])
def test_solve_extremes(scale, cube_table):
    sigma = ref.lp_sigma(CUBE_MODEL, np.ones(6))
    s = cube_table.solver().solve(np.full(6, scale))
    assert s.sigma == pytest.approx(abs(scale) * sigma, rel=1e-9, abs=1e-323)
    assert np.isfinite(s.forces).all()


@pytest.mark.parametrize(
    "make",
    [
        lambda W: W.astype(np.float32).astype(float),
        lambda W: W.astype(">f8"),
        lambda W: np.asfortranarray(W),
        lambda W: W[::-1][::-1],
        lambda W: np.repeat(W, 2, axis=1)[:, ::2],
        lambda W: np.frombuffer(W.tobytes()).reshape(W.shape),
        lambda W: W.tolist(),
        lambda W: np.ma.masked_array(W, mask=False),
    ],
)
def test_solve_batch_of_any_layout(make, cube_table):
    rng = np.random.default_rng(3)
    W = rng.normal(size=(20, 6))
    out = cube_table.solver().solve_batch(make(W))
    np.testing.assert_allclose(out["sigma"], [ref.lp_sigma(CUBE_MODEL, w) for w in W], rtol=1e-7)


@pytest.mark.parametrize(
    "W_ext, part",
    [
        (np.zeros((0, 5)), "got shape (0, 5)"),
        (np.zeros(6), "for one instant use Solver.solve"),
        (np.zeros((1, 3, 6)), "got shape (1, 3, 6)"),
        (np.zeros((3, 6, 1)), "got shape (3, 6, 1)"),
        ([], "got shape (0,)"),
        ([[0.0] * 6, [0.0] * 5], "not an array of numbers"),
        (np.zeros((2, 6), dtype=bool), "dtype bool"),
        (np.zeros((2, 6), dtype=complex), "dtype complex128"),
        (np.vstack([np.zeros((2, 6)), np.full((1, 6), np.nan)]), "W_ext[2]"),
        (np.ma.masked_array(np.ones((3, 6)), mask=np.eye(3, 6, dtype=bool)), "masked entries (3 of 18)"),
    ],
)
def test_bad_solve_batches(W_ext, part, cube_table):
    raises(lambda: cube_table.solver().solve_batch(W_ext), "W_ext", part)


def test_an_empty_solve_batch(cube_table):
    out = cube_table.solver().solve_batch(np.zeros((0, 6)))
    assert out["sigma"].shape == (0,) and out["forces"].shape == (0, 6, 3)
    assert out["local_forces"].shape == (0, 6, 3) and out["torsion"].shape == (0, 6)


def test_a_solve_batch_too_large_for_memory_is_a_memory_error():
    """The answers of 8 million instants of a 4-contact table need 1.9 GB: with 1 GiB
    free that allocation failed and ended the process; now it is a MemoryError."""
    code = """
        table = gf.Grasp.load(%r).build()
        W = np.zeros((8_000_000, 6))
        W[:, 2] = -1.0
        try:
            table.solver().solve_batch(W)
            print("solved")
        except MemoryError as e:
            print("MemoryError:", e)
        print(table.solver().solve_batch(W[:10])["sigma"].shape)
    """ % str(example("teapot_a"))
    done = isolated(code, headroom=1 << 30)
    assert done.returncode == 0, done.stderr[-2000:]
    out = done.stdout
    assert "MemoryError: W_ext" in out and "8000000 instants" in out and "slices" in out, out
    assert "(10,)" in out, out


# --- Scales: answers within the range the library takes, clear refusals outside it --------


@pytest.mark.parametrize("length, force", [(1e-45, 1.0), (1e45, 1e-45), (1e-20, 1e45), (1e40, 1e40)])
def test_answers_follow_the_units(length, force):
    """The cube in other units (lengths times `length`, force bounds times `force`): force
    closure and the vertex count do not change, epsilon (moments divided by rho) scales
    with the force unit, and sigma for the load in those units is linprog's in the cube's
    own."""
    spec = cube_spec(positions=POSITIONS * length, max_force=force)
    w = np.asarray(WRENCH, dtype=float) * np.array([force] * 3 + [force * length] * 3)
    out = gf.evaluate([grasp_of(spec)], wrench=w)
    assert out["error"][0] is None and out["force_closure"][0]
    assert out["vertices"][0] == CUBE_VERTICES
    assert out["torque_scale"][0] == pytest.approx(length, rel=1e-12)
    assert out["epsilon"][0] == pytest.approx(CUBE_EPSILON * force, rel=1e-9)
    assert out["sigma"][0] == pytest.approx(ref.lp_sigma(CUBE_MODEL, WRENCH), rel=1e-9)


@pytest.mark.parametrize(
    "kw, field, words",
    [
        ({"positions": POSITIONS * 1e160}, "`position`", "too large for f64"),
        ({"max_force": 1e-200}, "`max_force`", "too small for f64"),
        ({"max_force": 1e290}, "`max_force`", "too large for f64"),
        ({"positions": POSITIONS * 1e-60}, "`contacts`", "too small for f64"),
    ],
)
def test_scales_past_the_range_are_refused(kw, field, words):
    """Lengths past 1e150 or force bounds below 1e-155 once gave wrong answers (squares
    left f64's range); outside the range the library takes they are refused by field."""
    raises(lambda: grasp_of(cube_spec(**kw)), field, words, "other units")


def test_words_of_a_budget_that_holds_no_vertex():
    e = raises(lambda: gf.Grasp.load(example("teapot_a")).build(max_memory=0), "max_memory")
    assert "holds no vertex" in e and "0-sided" not in e and "more than 0 vertices" not in e


def test_words_of_huge_numbers():
    e = raises(lambda: contact(friction=-1e308), "`friction`")
    assert "-1e308" in e and len(e) < 200, e
    e = raises(lambda: contact(model="frictionless", friction=None, friction_sides=4), "`friction_sides`")
    assert "  " not in e, e
