"""Shapes and dtypes of everything the package returns; the table's figures against qhull
(scipy.spatial.ConvexHull) and the paper; info() against `graspforce info --json`; the
teapot trajectory against the paper's formula; grasps from Python values, TOML and JSON
alike."""

import json
import shutil
import subprocess

import numpy as np
import pytest

import graspforce as gf
import reference as ref
from conftest import ROOT, example, grasp_of


def test_teapot_trajectory_is_the_papers(teapot):
    t, W = teapot
    assert t.shape == (1000,) and t.dtype == np.float64
    assert W.shape == (1000, 6) and W.dtype == np.float64
    np.testing.assert_allclose(t, np.arange(1000) * 0.005, rtol=0, atol=1e-12)
    np.testing.assert_allclose(W, ref.teapot_wrench(t), rtol=0, atol=1e-12)


def test_solution_shapes_and_types(tables, teapot):
    _, W = teapot
    table = tables["teapot_a_soft"]
    m = table.contacts
    s = table.solver().solve(W[0])
    assert isinstance(s, gf.Solution)
    assert isinstance(s.sigma, float) and isinstance(s.vertex, int) and isinstance(s.steps, int)
    assert 0 <= s.vertex < table.vertices and 0 <= s.basis < table.bases
    assert s.status == "optimal"
    for arr, shape in [(s.forces, (m, 3)), (s.local_forces, (m, 3)), (s.torsion, (m,)), (s.w_ext, (6,))]:
        assert isinstance(arr, np.ndarray) and arr.dtype == np.float64 and arr.shape == shape
    np.testing.assert_array_equal(s.w_ext, W[0])
    cert = s.certificate
    assert set(cert) == {
        "sigma", "vertex", "basis", "steps", "support", "dual", "primal_residual",
        "dual_residual", "duality_gap", "over_bound",
    }
    assert len(cert["support"]) == 6 and len(cert["dual"]) == 6
    assert set(cert["support"][0]) == {"wrench", "contact", "edge", "lambda"}


@pytest.mark.parametrize("n", [0, 1, 7])
def test_batch_shapes_and_dtypes(tables, teapot, n):
    _, W = teapot
    table = tables["pinch_soft"]
    out = table.solver().solve_batch(W[:n])
    m = table.contacts
    want = {
        "sigma": ((n,), np.float64),
        "vertex": ((n,), np.int64),
        "forces": ((n, m, 3), np.float64),
        "local_forces": ((n, m, 3), np.float64),
        "torsion": ((n, m), np.float64),
    }
    assert set(out) == set(want)
    for key, (shape, dtype) in want.items():
        assert out[key].shape == shape and out[key].dtype == dtype, key
        assert out[key].flags["C_CONTIGUOUS"] and out[key].flags["WRITEABLE"]


def test_batch_equals_one_at_a_time(tables, teapot):
    """solve_batch carries the warm start as successive solve calls do: the same answers,
    bit for bit."""
    _, W = teapot
    table = tables["teapot_b"]
    out = table.solver().solve_batch(W)
    solver = table.solver()
    for k, w in enumerate(W):
        s = solver.solve(w)
        assert s.sigma == out["sigma"][k] and s.vertex == out["vertex"][k]
        np.testing.assert_array_equal(s.forces, out["forces"][k])
        np.testing.assert_array_equal(s.local_forces, out["local_forces"][k])
        np.testing.assert_array_equal(s.torsion, out["torsion"][k])


def test_wrench_inputs_of_every_kind(tables, teapot):
    _, W = teapot
    table = tables["teapot_a"]
    want = table.solver().solve(W[5]).sigma
    w = W[5]
    for given in [w, list(w), tuple(w), w.copy(), np.asfortranarray(w), W[:, :][5]]:
        assert table.solver().solve(given).sigma == want
    strided = np.zeros(12)
    strided[::2] = w
    assert table.solver().solve(strided[::2]).sigma == want
    ints = np.array([0, 0, -3, 1, 0, 0])
    assert table.solver().solve(ints).sigma == table.solver().solve(ints.astype(float)).sigma
    batch = table.solver().solve_batch(np.asfortranarray(W[:10]))["sigma"]
    np.testing.assert_array_equal(batch, table.solver().solve_batch(W[:10])["sigma"])
    np.testing.assert_array_equal(
        table.solver().solve_batch(W[:10].tolist())["sigma"], batch
    )


@pytest.mark.parametrize("name", ["teapot_a", "teapot_b", "teapot_a_soft", "pinch_soft"])
def test_figures_against_qhull(name, tables):
    """The vertices of the polar polytope are the facets of conv{w_k}, and epsilon the
    distance from the origin to the nearest one (moments divided by rho), both by qhull."""
    model = ref.model_of(ref.read_grasp_file(example(name)))
    facets, epsilon = ref.hull_figures(model)
    table = tables[name]
    assert table.vertices == facets
    assert abs(table.epsilon - epsilon) <= 1e-9 * epsilon
    assert table.primitive_wrenches == len(model.W)
    assert table.contacts == len(model.contacts)


def test_teapot_a_has_the_papers_polytope(tables):
    """Section V: 861 vertices, at most 13 neighbours."""
    t = tables["teapot_a"]
    assert (t.vertices, t.max_adjacency) == (861, 13)
    info = t.info()
    assert max(info["adjacency_histogram"], key=lambda k: info["adjacency_histogram"][k]) == "6"


def test_primitive_wrenches_against_the_model(tables):
    for name in ["teapot_a", "teapot_a_soft", "pinch_soft"]:
        spec = ref.read_grasp_file(example(name))
        model = ref.model_of(spec)
        grasp = gf.Grasp.load(example(name))
        pw = grasp.primitive_wrenches()
        K = len(model.W)
        assert pw["wrench"].shape == (K, 6) and pw["local"].shape == (K, 3)
        assert pw["contact"].dtype == np.int64 and pw["torsion"].shape == (K,)
        np.testing.assert_allclose(pw["wrench"], model.W, rtol=0, atol=1e-12 * np.abs(model.W).max())
        np.testing.assert_array_equal(pw["contact"], model.owner)
        assert grasp.generators == list(np.bincount(model.owner))
        frames = grasp.frames
        assert frames.shape == (len(model.contacts), 3, 3)
        for f, c in zip(frames, model.contacts):
            np.testing.assert_allclose(f, c.R.T, rtol=0, atol=1e-15)


def cli():
    """The graspforce command built in this repository, if any."""
    for profile in ("release", "debug"):
        exe = ROOT / "target" / profile / "graspforce"
        if exe.exists():
            return str(exe)
    return shutil.which("graspforce")


@pytest.mark.parametrize("name", ["teapot_a", "teapot_a_soft", "pinch_soft"])
def test_info_is_the_commands(name, tables):
    exe = cli()
    if exe is None:
        pytest.skip("the graspforce command is not built (cargo build)")
    out = subprocess.run([exe, "info", str(example(name)), "--json"], capture_output=True, text=True, check=True)
    want = json.loads(out.stdout)
    got = tables[name].info()
    assert set(got) == set(want)
    for key in want:
        if key != "offline_ms":
            assert got[key] == want[key], key
    assert isinstance(got["offline_ms"], float) and got["offline_ms"] > 0
    assert got["vertices"] == tables[name].vertices
    assert got["max_adjacency"] == tables[name].max_adjacency
    assert got["epsilon"] == tables[name].epsilon


def test_grasp_from_values_toml_and_json_agree(tmp_path):
    spec = ref.read_grasp_file(example("teapot_a_soft"))
    from_file = gf.Grasp.load(example("teapot_a_soft"))
    assert grasp_of(spec) == from_file
    assert gf.Grasp.from_toml(example("teapot_a_soft").read_text()) == from_file
    path = tmp_path / "g.json"
    path.write_text(json.dumps(spec))
    assert gf.Grasp.load(path) == from_file
    # Validated contacts come back normalized, with explicit tangents, and build alike.
    again = gf.Grasp(from_file.contacts, from_file.friction_sides)
    np.testing.assert_allclose(again.frames, from_file.frames, rtol=0, atol=1e-15)
    assert from_file.path == str(example("teapot_a_soft"))
    assert len(from_file) == 4 and from_file.friction_sides == 6
    assert from_file.cone_approximation == "inscribed"
    c = from_file.contacts[0]
    assert c.model == "soft" and c.torsional_friction == 0.6 and c.max_force == 20.0


def test_table_properties(tables):
    t = tables["teapot_a"]
    assert isinstance(t.grasp, gf.Grasp) and t.grasp == gf.Grasp.load(example("teapot_a"))
    assert t.bases == t.info()["bases"] and t.bases >= t.vertices
    s = t.solver()
    assert s.warm_start is None
    s.solve([0, 0, -5, 0, 0, 0])
    assert isinstance(s.warm_start, int)
    s.reset()
    assert s.warm_start is None
    assert s.table.vertices == t.vertices
    for obj in (t, s, t.grasp, t.grasp.contacts[0], s.solve([0, 0, -5, 0, 0, 0])):
        assert repr(obj)


def test_everything_is_documented():
    errors = [getattr(gf, n) for n in gf.__all__ if n.endswith("Error")]
    for cls in [gf.Contact, gf.Grasp, gf.Table, gf.Solver, gf.Solution, *errors]:
        assert cls.__doc__ and len(cls.__doc__) > 40, cls
        for name, member in vars(cls).items():
            # The exceptions' attributes default to None on the class (documented in its
            # docstring).
            if not name.startswith("_") and member is not None:
                assert member.__doc__, f"{cls.__name__}.{name}"
    assert gf.teapot_trajectory.__doc__ and gf.__doc__
