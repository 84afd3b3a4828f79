"""sigma from Solver.solve and Solver.solve_batch equals scipy.optimize.linprog (HiGHS) on
the same linearized problem, whose primitive wrenches the test builds itself
(reference.py): both teapot trajectories, the soft teapot, the soft pinch, and 200 random
force-closure grasps of every contact model."""

import numpy as np
import pytest

import graspforce as gf
import reference as ref
from conftest import example

REL = 1e-7


def assert_sigma(got, want, what):
    got, want = np.asarray(got), np.asarray(want)
    err = np.abs(got - want) / np.maximum(np.abs(want), 1e-300)
    worst = int(np.argmax(err))
    assert err[worst] <= REL, f"{what}: instant {worst}: {got[worst]!r} vs linprog {want[worst]!r}"


@pytest.mark.parametrize("name", ["teapot_a", "teapot_b", "teapot_a_soft", "pinch_soft"])
def test_trajectory_sigma_equals_linprog(name, tables, teapot):
    _, W = teapot
    model = ref.model_of(ref.read_grasp_file(example(name)))
    want = np.array([ref.lp_sigma(model, w) for w in W])
    table = tables[name]
    batch = table.solver().solve_batch(W)
    assert_sigma(batch["sigma"], want, f"{name}, solve_batch")
    solver = table.solver()
    one = [solver.solve(w).sigma for w in W]
    assert_sigma(one, want, f"{name}, solve")


def test_random_grasps_sigma_equals_linprog(random_tables):
    built, _ = random_tables
    assert len(built) >= 200
    rng = np.random.default_rng(7)
    models = {"point": 0, "frictionless": 0, "soft": 0}
    for g, (spec, table) in enumerate(built):
        for c in spec["contacts"]:
            models[c.get("model", "point")] += 1
        model = ref.model_of(spec)
        # Wrenches of every size and direction, moments scaled to the grasp's size.
        W = rng.normal(size=(4, 6)) * np.array([1, 1, 1, model.rho, model.rho, model.rho])
        W *= rng.choice([1e-3, 1.0, 1e3], size=(4, 1))
        want = np.array([ref.lp_sigma(model, w) for w in W])
        assert_sigma(table.solver().solve_batch(W)["sigma"], want, f"grasp {g}, solve_batch")
        solver = table.solver()
        assert_sigma([solver.solve(w).sigma for w in W], want, f"grasp {g}, solve")
    # Every model took part.
    assert min(models.values()) >= 50, models


def test_refused_grasps_are_not_force_closure(random_tables):
    """Each random grasp the package refused as not force-closure is so by an LP."""
    _, refused = random_tables
    for spec in refused:
        margin = ref.force_closure_margin(ref.model_of(spec))
        assert margin <= 1e-9, (margin, spec)
