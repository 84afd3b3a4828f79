"""The forces of every answer, checked with numpy against the test's own model: each inside
its contact's linearized cone or limit surface (and a nonnegative combination of that
contact's generators), the wrench balanced (eq. 4), sigma = sum f_n / f^U (eq. 3), the
object-frame forces the local ones turned by the contact frame, and the certificate's
support reproducing the wrench."""

import numpy as np
import pytest

import reference as ref
from conftest import example

TOL = 1e-9


def check_answer(model, w_ext, sigma, forces, local, torsion, what):
    scale = max(np.abs(w_ext).max(), 1e-300)
    for i, c in enumerate(model.contacts):
        assert ref.cone_violation(c, local[i], torsion[i]) <= TOL, f"{what}: contact {i}"
        assert ref.inside_own_generators(c, local[i], torsion[i]) <= TOL * max(1, sigma), (
            f"{what}: contact {i} is no combination of its generators"
        )
        np.testing.assert_allclose(forces[i], c.R @ local[i], rtol=0, atol=1e-12 * c.max_force * max(1, sigma))
    w = ref.resultant(model, forces, torsion)
    size = max(scale, np.abs(forces).max() * model.rho)
    assert np.abs(w + w_ext).max() <= TOL * size, f"{what}: {w} does not balance {w_ext}"
    want_sigma = sum(local[i][0] / c.max_force for i, c in enumerate(model.contacts))
    assert abs(sigma - want_sigma) <= 1e-12 * max(1.0, sigma), what


@pytest.mark.parametrize("name", ["teapot_a", "teapot_b", "teapot_a_soft", "pinch_soft"])
def test_trajectory_forces(name, tables, teapot):
    _, W = teapot
    model = ref.model_of(ref.read_grasp_file(example(name)))
    out = tables[name].solver().solve_batch(W)
    for k, w in enumerate(W):
        check_answer(
            model, w, out["sigma"][k], out["forces"][k], out["local_forces"][k], out["torsion"][k],
            f"{name}, instant {k}",
        )
    soft = [i for i, c in enumerate(model.contacts) if c.model == "soft"]
    if soft:
        # The soft contacts use their torsion somewhere on the trajectory.
        assert np.abs(out["torsion"][:, soft]).max() > 1e-6
    else:
        assert not out["torsion"].any()


def test_random_grasp_forces(random_tables):
    built, _ = random_tables
    rng = np.random.default_rng(11)
    for g, (spec, table) in enumerate(built):
        model = ref.model_of(spec)
        solver = table.solver()
        for k, w in enumerate(rng.normal(size=(3, 6)) * [1, 1, 1, model.rho, model.rho, model.rho]):
            s = solver.solve(w)
            check_answer(model, w, s.sigma, s.forces, s.local_forces, s.torsion, f"grasp {g}, wrench {k}")


@pytest.mark.parametrize("name", ["teapot_a", "teapot_a_soft", "pinch_soft"])
def test_certificate_reproduces_the_wrench(name, tables, teapot):
    """The certificate's support (wrench indices into the generators in the documented order)
    and lambda, applied to the test's own primitive wrenches, give -w_ext; the dual point
    satisfies every constraint of eq. 12; and the duality gap closes."""
    _, W = teapot
    model = ref.model_of(ref.read_grasp_file(example(name)))
    solver = tables[name].solver()
    for k in range(0, len(W), 7):
        s = solver.solve(W[k])
        cert = s.certificate
        lam = np.array([m["lambda"] for m in cert["support"]])
        idx = [m["wrench"] for m in cert["support"]]
        assert all(model.owner[j] + 1 == m["contact"] for j, m in zip(idx, cert["support"]))
        assert lam.min() >= -1e-12 * lam.sum()
        np.testing.assert_allclose(lam @ model.W[idx], -W[k], rtol=0, atol=1e-9 * np.abs(W[k]).max() * 100)
        u = np.array(cert["dual"])
        assert (model.W @ u).max() <= 1 + 1e-9
        assert abs(lam.sum() - (-W[k]) @ u) <= 1e-9 * lam.sum()
        assert abs(s.sigma - lam.sum()) <= 1e-12 * s.sigma
        assert cert["sigma"] == s.sigma and cert["vertex"] == s.vertex
        assert cert["over_bound"] == (s.sigma > 1)
        for key in ("primal_residual", "dual_residual", "duality_gap"):
            assert 0 <= cert[key] <= 1e-9, (key, cert[key])
