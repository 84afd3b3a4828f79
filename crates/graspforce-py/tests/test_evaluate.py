"""graspforce.evaluate and evaluate_arrays, many grasps scored at once, against independent
tools on grasps the test builds itself (reference.py): force closure by an LP
(scipy.optimize.linprog), epsilon, the hardest wrench and the vertex count by qhull
(scipy.spatial.ConvexHull) on the primitive wrenches, sigma by linprog; the same figures
as Grasp.build()'s table; input order, thread counts, per-row errors, the array form
equal to the list form, and bad arguments."""

import os
import sys
import threading
import time

import numpy as np
import pytest

import graspforce as gf
import reference as ref
from conftest import example, grasp_of

COUNT = 220
KEYS = ["force_closure", "epsilon", "vertices", "sigma", "hardest", "torque_scale", "error"]


def generators(model: str, sides: int) -> int:
    if model == "frictionless":
        return 1
    if model == "point":
        return sides
    return (2 * max(1, sides // 4) + 1) * sides + 2


def random_spec(rng: np.random.Generator, most_wrenches: int = 160) -> dict:
    """A random grasp description: 3 to 10 contacts on a sphere of radius 0.05 to 50, normals
    within about 50 degrees of the inward radius (so that many are not force-closure),
    3 to 16 cone sides, every contact model (soft contacts with their own 3 to 5 sides),
    some contacts with their own sides or tangents, both cone approximations; at most
    `most_wrenches` primitive wrenches, so that qhull's hulls stay quick."""
    while True:
        radius = float(rng.choice([0.05, 1.0, 50.0]))
        sides = int(rng.integers(3, 17))
        contacts, wrenches = [], 0
        for _ in range(int(rng.integers(3, 11))):
            p = rng.normal(size=3)
            p /= np.linalg.norm(p)
            c = {
                "position": list(radius * p),
                "normal": list(-p + 0.5 * rng.normal(size=3)),
                "max_force": float(rng.uniform(1.0, 20.0)),
            }
            kind, own = rng.random(), sides
            if kind < 0.15:
                c["model"] = "frictionless"
            else:
                c["friction"] = float(rng.uniform(0.1, 1.0))
                if kind < 0.3:
                    c["model"] = "soft"
                    c["torsional_friction"] = float(rng.uniform(0.05, 0.3) * radius)
                    own = c["friction_sides"] = int(rng.integers(3, 6))
                elif rng.random() < 0.15:
                    own = c["friction_sides"] = int(rng.integers(3, 17))
                if rng.random() < 0.2:
                    c["tangent"] = list(rng.normal(size=3))
            wrenches += generators(c.get("model", "point"), own)
            contacts.append(c)
        if wrenches <= most_wrenches:
            return {
                "friction_sides": sides,
                "cone_approximation": "circumscribed" if rng.random() < 0.2 else "inscribed",
                "contacts": contacts,
            }


@pytest.fixture(scope="module")
def batch():
    """COUNT random grasps, their models in numpy, an external wrench, and evaluate()'s
    answer on every core."""
    rng = np.random.default_rng(20261215)
    specs = [random_spec(rng) for _ in range(COUNT)]
    grasps = [grasp_of(s) for s in specs]
    models = [ref.model_of(s) for s in specs]
    wrench = rng.normal(size=6)
    return specs, grasps, models, wrench, gf.evaluate(grasps, wrench)


def assert_same(a, b, what=""):
    """Two answers equal column by column, NaN equal to NaN."""
    assert sorted(a) == sorted(b) == sorted(KEYS), what
    for k in KEYS:
        if k == "error":
            assert a[k] == b[k], f"{what}: error"
        else:
            np.testing.assert_array_equal(a[k], b[k], err_msg=f"{what}: {k}")


def row(out, i):
    return {k: out[k][i] for k in KEYS}


def test_columns_have_the_promised_shapes_and_dtypes(batch):
    *_, out = batch
    assert sorted(out) == sorted(KEYS)
    dtypes = {"force_closure": np.bool_, "epsilon": np.float64, "vertices": np.int64,
              "sigma": np.float64, "hardest": np.float64, "torque_scale": np.float64}
    for k, dtype in dtypes.items():
        assert out[k].dtype == dtype, k
        assert out[k].shape == ((COUNT, 6) if k == "hardest" else (COUNT,)), k
    assert isinstance(out["error"], list) and len(out["error"]) == COUNT


def test_the_random_grasps_cover_what_they_should(batch):
    specs, _, _, _, out = batch
    contacts = [len(s["contacts"]) for s in specs]
    sides = [s["friction_sides"] for s in specs]
    models = [c.get("model", "point") for s in specs for c in s["contacts"]]
    assert (min(contacts), max(contacts)) == (3, 10)
    assert (min(sides), max(sides)) == (3, 16)
    assert min(models.count(m) for m in ["point", "frictionless", "soft"]) >= 100
    fc = int(out["force_closure"].sum())
    assert fc >= 100 and COUNT - fc >= 30, fc
    assert out["error"] == [None] * COUNT


def test_force_closure_equals_an_lp(batch):
    """Force-closure exactly when the origin is strictly inside conv{w_k}: a strictly
    positive combination of every w_k sums to zero (the LP's margin is positive)."""
    _, _, models, _, out = batch
    for i, model in enumerate(models):
        margin = ref.force_closure_margin(model)
        if out["force_closure"][i]:
            assert margin > 1e-9, (i, margin)
        else:
            assert margin <= 1e-9, (i, margin)


def test_force_closure_figures_equal_qhull_and_linprog(batch):
    """epsilon is the distance from the origin to the nearest facet of qhull's hull (moments
    divided by rho), the vertex count its number of facets, the hardest wrench a unit
    direction whose support is epsilon, sigma linprog's optimum."""
    _, _, models, wrench, out = batch
    for i, model in enumerate(models):
        if not out["force_closure"][i]:
            continue
        hull = ref.scaled_hull(model)
        eps = float(np.min(-hull.equations[:, -1]))
        assert out["vertices"][i] == ref.merged_facets(hull.equations), i
        assert abs(out["epsilon"][i] - eps) <= 1e-9 * eps, (i, out["epsilon"][i], eps)
        assert abs(out["torque_scale"][i] - model.rho) <= 1e-14 * model.rho, i
        # The hand wrench -hardest, in scaled units, is a unit vector along which the hull
        # reaches only epsilon: the normal of a nearest facet.
        h = out["hardest"][i].copy()
        h[3:] /= model.rho
        assert abs(np.linalg.norm(h) - 1.0) <= 1e-12, i
        reach = float(np.max(hull.points @ -h))
        assert abs(reach - eps) <= 1e-9 * eps, (i, reach, eps)
        want = ref.lp_sigma(model, wrench)
        assert abs(out["sigma"][i] - want) <= 1e-7 * want, (i, out["sigma"][i], want)


def test_not_force_closure_rows(batch):
    """No figures, and the wrench reported as hardest cannot be balanced at all."""
    _, _, models, _, out = batch
    unresisted = 0
    for i, model in enumerate(models):
        if out["force_closure"][i]:
            continue
        assert out["epsilon"][i] == 0.0 and out["vertices"][i] == 0, i
        assert np.isnan(out["sigma"][i]), i
        assert abs(out["torque_scale"][i] - model.rho) <= 1e-14 * model.rho, i
        h = out["hardest"][i]
        if np.isnan(h).all():
            continue
        assert np.isfinite(h).all(), i
        assert not ref.feasible(model, h), (i, h)
        unresisted += 1
    assert unresisted >= 30


def test_equals_the_built_tables(batch):
    """Vertices, epsilon and the hardest wrench equal those of Grasp.build()'s table, for
    the first 40 force-closure grasps."""
    _, grasps, _, _, out = batch
    done = 0
    for i, grasp in enumerate(grasps):
        if not out["force_closure"][i]:
            continue
        table = grasp.build()
        assert out["vertices"][i] == table.vertices, i
        assert out["epsilon"][i] == table.epsilon, i
        info = table.info()
        np.testing.assert_array_equal(out["hardest"][i], info["hardest_external_wrench"])
        assert out["torque_scale"][i] == info["epsilon_torque_scale"], i
        done += 1
        if done == 40:
            break
    assert done == 40


def test_order_and_thread_counts_do_not_change_the_answers(batch):
    _, grasps, _, wrench, out = batch
    assert_same(gf.evaluate(grasps, wrench, jobs=1), out, "jobs=1")
    back = gf.evaluate(grasps[::-1], wrench, jobs=2)
    assert_same({k: back[k][::-1] for k in KEYS}, out, "reversed, jobs=2")
    # Any iterable of grasps; the wrench as a list.
    some = gf.evaluate(tuple(grasps[:7]), list(wrench), jobs=3)
    assert_same(some, {k: out[k][:7] for k in KEYS}, "a tuple")
    some = gf.evaluate(iter(grasps[:7]), wrench)
    assert_same(some, {k: out[k][:7] for k in KEYS}, "an iterator")


def test_calls_from_many_threads_with_other_jobs_agree(batch):
    """The pool of the last `jobs` is kept for the next call, and replaced when a call asks
    for another count: calls on a replaced pool still finish, with the same answers."""
    _, grasps, _, wrench, out = batch
    part = {k: out[k][:24] for k in KEYS}
    answers, failures = [], []

    def run(jobs):
        try:
            for _ in range(3):
                answers.append((jobs, gf.evaluate(grasps[:24], wrench, jobs=jobs)))
        except Exception as e:  # noqa: BLE001 - reported below
            failures.append(e)

    threads = [threading.Thread(target=run, args=(j,)) for j in (1, 2, 3, 2, 1, 3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert failures == []
    assert len(answers) == 18
    for jobs, got in answers:
        assert_same(got, part, f"jobs={jobs}")


@pytest.mark.skipif(not os.path.exists("/proc/self/task"), reason="needs Linux's /proc")
def test_the_last_pool_is_kept_for_the_next_call(batch):
    """After a call with jobs=5 its five threads (named graspforce-N) stay, where jobs=2 had
    two; the next call with five starts none; jobs=1 and a single grasp run on the calling
    thread and keep the pool."""
    _, grasps, _, wrench, out = batch

    def pool_ids():
        ids = set()
        for task in os.listdir("/proc/self/task"):
            try:
                with open(f"/proc/self/task/{task}/comm") as f:
                    if f.read().startswith("graspforce-"):
                        ids.add(task)
            except OSError:  # a thread that ended meanwhile
                pass
        return ids

    def pool_threads():
        return len(pool_ids())

    def settled(want):
        # The threads of a replaced pool end soon after it is replaced.
        deadline = time.monotonic() + 30
        while pool_threads() != want and time.monotonic() < deadline:
            time.sleep(0.01)
        return pool_threads()

    gf.evaluate(grasps[:4], jobs=2)
    assert settled(2) == 2
    gf.evaluate(grasps[:4], jobs=5)
    assert settled(5) == 5
    five = pool_ids()
    gf.evaluate(grasps[:4], jobs=5)
    assert pool_ids() == five
    serial = gf.evaluate(grasps[:4], wrench, jobs=1)
    assert pool_ids() == five
    assert_same(serial, {k: out[k][:4] for k in KEYS}, "jobs=1")
    one = gf.evaluate(grasps[:1], wrench, jobs=7)
    assert pool_ids() == five
    assert_same(one, {k: out[k][:1] for k in KEYS}, "one grasp, jobs=7")


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs os.fork")
# Python 3.12 and later warn of forking a process with threads; forking is what is tested.
@pytest.mark.filterwarnings("ignore::DeprecationWarning")
def test_a_forked_child_starts_its_own_pool(batch):
    """multiprocessing's workers are forks of a process whose kept pool has threads the
    child lacks: the child starts its own pool instead of waiting on them for ever."""
    _, grasps, _, wrench, out = batch
    for jobs in (2, None):
        gf.evaluate(grasps[:4], wrench, jobs=jobs)
        pid = os.fork()
        if pid == 0:  # the child: exit 0 when its answers are the parent's
            ok = False
            try:
                got = gf.evaluate(grasps[:4], wrench, jobs=jobs)
                ok = all(
                    np.array_equal(got[k], out[k][:4], equal_nan=True)
                    for k in KEYS
                    if k != "error"
                )
            finally:
                os._exit(0 if ok else 1)
        deadline = time.monotonic() + 60
        while True:
            done, status = os.waitpid(pid, os.WNOHANG)
            if done:
                break
            if time.monotonic() > deadline:
                os.kill(pid, 9)
                os.waitpid(pid, 0)
                pytest.fail(f"the forked child hung in evaluate(jobs={jobs})")
            time.sleep(0.02)
        assert os.waitstatus_to_exitcode(status) == 0, f"jobs={jobs}"


def test_without_a_wrench_sigma_is_nan(batch):
    _, grasps, _, _, out = batch
    bare = gf.evaluate(grasps[:20])
    assert np.isnan(bare["sigma"]).all()
    assert_same(bare | {"sigma": out["sigma"][:20]}, {k: out[k][:20] for k in KEYS}, "bare")


def test_empty_batch():
    out = gf.evaluate([])
    assert out["hardest"].shape == (0, 6) and out["error"] == []
    assert all(out[k].shape == (0,) for k in KEYS if k not in ("hardest", "error"))


def teapot_spec():
    return ref.read_grasp_file(example("teapot_a"))


def test_a_refused_grasp_is_an_error_in_its_row_and_the_others_go_on():
    good_spec = teapot_spec()
    thin_spec = dict(good_spec, contacts=[dict(c) for c in good_spec["contacts"]])
    thin_spec["contacts"][2]["friction"] = 1e-9  # cone edges within round-off of each other
    good, thin = grasp_of(good_spec), grasp_of(thin_spec)
    w = [0.0, 0.0, -1.0, 0.0, 0.0, 0.0]
    alone = gf.evaluate([good], w)
    out = gf.evaluate([good, thin, good], w)
    for i in (0, 2):
        assert_same({k: out[k][i : i + 1] for k in KEYS}, alone, f"row {i}")
    message = out["error"][1]
    assert message.startswith("contact 3: friction 1e-9") and "nothing was built" in message
    assert not out["force_closure"][1] and out["epsilon"][1] == 0 and out["vertices"][1] == 0
    assert np.isnan(out["sigma"][1]) and np.isnan(out["hardest"][1]).all()
    with pytest.raises(gf.GraspError, match="contact 3: friction 1e-9"):
        thin.build()


def test_the_memory_budget_holds_for_each_grasp():
    """A budget that a small grasp fits and the teapot's 861 vertices do not: the teapot's
    row names its file and the max_memory argument; the small grasp is answered."""
    small = grasp_of(dict(teapot_spec(), friction_sides=4))
    big = gf.Grasp.load(example("teapot_a"))
    out = gf.evaluate([small, big, small], max_memory=400_000)
    assert out["error"][0] is None and out["error"][2] is None
    assert out["vertices"][0] == out["vertices"][2] == small.build().vertices
    message = out["error"][1]
    assert message.startswith(str(example("teapot_a"))), message
    assert "memory budget" in message and "max_memory" in message, message
    assert out["vertices"][1] == 0


def test_evaluate_releases_the_interpreter():
    """While one thread is inside evaluate, another runs Python code. The switch interval is
    raised so that, were the interpreter held, the other thread could not run until
    evaluate returned; once it has run, it waits (releasing the interpreter)."""
    grasps = [gf.Grasp.load(example("teapot_b"))] * 20
    window, ticks, done = {}, [], threading.Event()

    def run():
        window["start"] = time.perf_counter()
        gf.evaluate(grasps, jobs=1)
        window["end"] = time.perf_counter()
        done.set()

    old = sys.getswitchinterval()
    sys.setswitchinterval(10.0)
    try:
        worker = threading.Thread(target=run)
        worker.start()
        while not done.is_set() and len(ticks) < 1000:
            ticks.append(time.perf_counter())
        done.wait()
        worker.join()
    finally:
        sys.setswitchinterval(old)
    assert any(window["start"] < t < window["end"] for t in ticks)


# The array form.


def random_arrays(rng, g, m):
    p = rng.normal(size=(g, m, 3))
    p /= np.linalg.norm(p, axis=2, keepdims=True)
    p *= rng.choice([0.05, 1.0, 50.0], size=(g, 1, 1))
    n = -p / np.linalg.norm(p, axis=2, keepdims=True) + 0.4 * rng.normal(size=(g, m, 3))
    return p, n, rng.uniform(0.1, 1.0, size=(g, m)), rng.uniform(1.0, 20.0, size=(g, m))


def list_form(p, n, mu, f_max, sides):
    mu = np.broadcast_to(mu, p.shape[:2])
    f_max = np.broadcast_to(f_max, p.shape[:2])
    return [
        gf.Grasp(
            [
                gf.Contact(p[i, j], n[i, j], friction=float(mu[i, j]), max_force=float(f_max[i, j]))
                for j in range(p.shape[1])
            ],
            friction_sides=sides,
        )
        for i in range(p.shape[0])
    ]


@pytest.mark.parametrize("m, sides", [(3, 5), (4, 8), (6, 12)])
def test_array_form_equals_list_form(m, sides):
    rng = np.random.default_rng(100 + m)
    p, n, mu, f_max = random_arrays(rng, 30, m)
    w = rng.normal(size=6)
    got = gf.evaluate_arrays(p, n, mu, f_max, friction_sides=sides, wrench=w, jobs=2)
    want = gf.evaluate(list_form(p, n, mu, f_max, sides), w)
    assert_same(got, want, f"m={m}")
    assert 0 < got["force_closure"].sum() < 30  # both kinds of rows took part


def test_array_form_broadcasts_and_defaults():
    rng = np.random.default_rng(5)
    p, n, mu, _ = random_arrays(rng, 12, 4)
    # friction one number, max_force the default 1.0, friction_sides the default 8.
    got = gf.evaluate_arrays(p, n, 0.6)
    assert_same(got, gf.evaluate(list_form(p, n, 0.6, 1.0, 8)), "scalars")
    # One value a contact, the same in every grasp: shape (m,); one a grasp: (G, 1).
    got = gf.evaluate_arrays(p, n, mu[0], mu[:, :1] * 10)
    assert_same(got, gf.evaluate(list_form(p, n, mu[0], mu[:, :1] * 10, 8)), "broadcast")
    # Other real dtypes and nested lists.
    ints = rng.integers(1, 6, size=p.shape) * rng.choice([-1, 1], size=p.shape)
    got = gf.evaluate_arrays(ints.tolist(), -ints.astype(np.float32), np.float32(0.5))
    want = gf.evaluate(list_form(ints.astype(float), -ints.astype(float), 0.5, 1.0, 8))
    assert_same(got, want, "dtypes")
    empty = gf.evaluate_arrays(np.zeros((0, 3, 3)), np.zeros((0, 3, 3)), 0.5)
    assert empty["hardest"].shape == (0, 6) and empty["error"] == []


def test_a_bad_contact_is_an_error_in_its_grasps_row():
    rng = np.random.default_rng(9)
    p, n, mu, f_max = random_arrays(rng, 10, 5)
    good = gf.evaluate_arrays(p, n, mu, f_max)
    n[3, 2] = 0.0
    mu[5, 1] = -0.2
    p[7, 0, 1] = np.nan
    f_max[8, 4] = 0.0
    out = gf.evaluate_arrays(p, n, mu, f_max)
    expected = {
        3: "grasp 3, contact 3 (positions[3, 2]): `normal` is [0.0, 0.0, 0.0], zero; give a nonzero inward normal",
        5: "grasp 5, contact 2 (positions[5, 1]): `friction` is -0.2; the friction coefficient must be a finite number >= 0",
        7: "grasp 7, contact 1 (positions[7, 0]): `position` is",
        8: "grasp 8, contact 5 (positions[8, 4]): `max_force` is 0; the force bound must be a finite number > 0",
    }
    for i in range(10):
        if i in expected:
            assert out["error"][i].startswith(expected[i]), out["error"][i]
            assert not out["force_closure"][i] and out["vertices"][i] == 0
            assert np.isnan(out["hardest"][i]).all() and np.isnan(out["torque_scale"][i])
        else:
            assert_same({k: out[k][i : i + 1] for k in KEYS},
                        {k: good[k][i : i + 1] for k in KEYS}, f"grasp {i}")


P = np.tile(np.eye(3)[None], (2, 1, 1))


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"positions": P[0]}, r"positions must have shape \(G, m, 3\).*got shape \(3, 3\); for one grasp give positions\[None\]"),
        ({"normals": np.ones((2, 3, 2))}, r"normals must have shape \(G, m, 3\).*got shape \(2, 3, 2\)"),
        ({"normals": -np.ones((2, 4, 3))}, r"normals has shape \(2, 4, 3\) but positions \(2, 3, 3\)"),
        ({"positions": np.zeros((2, 0, 3)), "normals": np.zeros((2, 0, 3))}, r"positions has shape \(2, 0, 3\): no contacts"),
        ({"positions": np.full((2, 3, 3), "a")}, r"positions has dtype <U1"),
        ({"friction": np.ones(2)}, r"friction must be a number or have shape \(G, m\) = \(2, 3\).*got shape \(2,\)"),
        ({"max_force": np.ones((3, 3))}, r"max_force must be a number or have shape \(G, m\) = \(2, 3\).*got shape \(3, 3\)"),
        ({"friction": "x"}, r"friction has dtype <U1"),
        ({"friction_sides": 2}, r"`friction_sides` is 2; a linearized friction cone needs at least 3 sides"),
        ({"friction_sides": 4.5}, r"`friction_sides` is 4.5; give an integer from 3 to 4096"),
        ({"wrench": np.ones(5)}, r"wrench must have shape \(6,\).*got shape \(5,\)"),
        ({"wrench": [0, 0, np.inf, 0, 0, 0]}, r"wrench: the external wrench .* has a non-finite component"),
        ({"jobs": 0}, r"`jobs` is 0; give a number of threads from 1 to 1024"),
        ({"jobs": "2"}, r"`jobs` is '2'"),
    ],
)
def test_array_form_bad_arguments_raise(kwargs, message):
    args = {"positions": P, "normals": -P, "friction": 0.5} | kwargs
    with pytest.raises(gf.GraspError, match=message):
        gf.evaluate_arrays(**args)


def test_list_form_bad_arguments_raise():
    g = gf.Grasp.load(example("teapot_a"))
    with pytest.raises(gf.GraspError, match=r"`grasps` is <graspforce.Grasp .*for one grasp give \[grasp\]"):
        gf.evaluate(g)
    with pytest.raises(gf.GraspError, match=r"`grasps` is 3; give a sequence of graspforce.Grasp"):
        gf.evaluate(3)
    with pytest.raises(gf.GraspError, match=r"grasps\[1\] is 'teapot', not a graspforce.Grasp"):
        gf.evaluate([g, "teapot"])
    with pytest.raises(gf.GraspError, match=r"wrench must have shape \(6,\).*got shape \(2, 6\)"):
        gf.evaluate([g], np.ones((2, 6)))
    with pytest.raises(gf.GraspError, match=r"wrench: the external wrench \[0.0, NaN"):
        gf.evaluate([g], [0, np.nan, 0, 0, 0, 0])
    with pytest.raises(gf.GraspError, match=r"`jobs` is -1"):
        gf.evaluate([g], jobs=-1)
    with pytest.raises(gf.GraspError, match=r"`jobs` is 2000"):
        gf.evaluate([g], jobs=2000)
