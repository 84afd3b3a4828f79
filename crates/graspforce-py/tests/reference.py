"""The linearized force problem written again in numpy, for the tests: contact frames,
generators (paper eq. 5 for point contacts; the contact models of docs/contact-models.md),
primitive wrenches (eq. 9 with the torsion), the LP (eq. 7-8) solved by
scipy.optimize.linprog (HiGHS), and the checks of an answer (cones, limit surfaces,
equilibrium). Nothing here calls graspforce.

A grasp is described by a dict with the fields of a grasp file (docs/file-formats.md):
{"friction_sides": n, "cone_approximation": ..., "contacts": [{"position", "normal",
"friction", "max_force", "model", "torsional_friction", "friction_sides", "tangent"}]}.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog, nnls
from scipy.spatial import ConvexHull


def read_grasp_file(path) -> dict:
    """A TOML grasp file as a dict."""
    with open(path, "rb") as f:
        return tomllib.load(f)


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def frame(normal, tangent=None) -> np.ndarray:
    """R = [n o t] (columns): n the unit normal, o the first tangent (the given one projected
    onto the tangent plane, or normalize(z x n), or x when n is along z), t = n x o."""
    n = unit(normal)
    if tangent is None:
        zxn = np.cross([0.0, 0.0, 1.0], n)
        o = np.array([1.0, 0.0, 0.0]) if np.linalg.norm(zxn) <= 1e-9 else unit(zxn)
    else:
        t = np.asarray(tangent, dtype=float)
        o = unit(t - (t @ n) * n)
    return np.column_stack([n, o, np.cross(n, o)])


def _unit_generators(model: str, mu: float, mu_tau: float, sides: int):
    """Generators per unit normal force, (f_o / mu, f_t / mu, tau / mu_tau) coordinates
    aside: a list of (s / f^U, tau / f^U) before any circumscribed scaling."""
    if model == "frictionless":
        return [((1.0, 0.0, 0.0), 0.0)]
    angles = [2 * math.pi * j / sides for j in range(1, sides + 1)]
    if model == "point" or mu_tau == 0.0:
        return [((1.0, mu * math.cos(a), mu * math.sin(a)), 0.0) for a in angles]
    # Soft: poles (pure torsion) and rings at latitudes +-l pi / (2 (L + 1)), l = 0..L,
    # from the negative pole to the positive one.
    if mu == 0.0:
        return [((1.0, 0.0, 0.0), -mu_tau), ((1.0, 0.0, 0.0), mu_tau)]
    levels = max(1, sides // 4)
    out = []
    for i in range(-(levels + 1), levels + 2):
        phi = i * (math.pi / 2) / (levels + 1)
        if abs(i) == levels + 1:
            out.append(((1.0, 0.0, 0.0), math.copysign(mu_tau, phi)))
            continue
        for a in angles:
            out.append(
                (
                    (1.0, mu * math.cos(phi) * math.cos(a), mu * math.cos(phi) * math.sin(a)),
                    mu_tau * math.sin(phi),
                )
            )
    return out


def circumscribed_factor(model: str, mu: float, mu_tau: float, sides: int) -> float:
    """The factor that makes the generators' hull contain the exact cone or limit
    surface: 1 / (the distance from the origin to the nearest face of the hull of the unit
    generators in normalized coordinates), found here by qhull (scipy.spatial.ConvexHull)."""
    if model == "frictionless" or (model == "soft" and mu == 0.0 and mu_tau > 0.0):
        return 1.0
    gens = _unit_generators(model, 1.0, 1.0 if mu_tau > 0 else 0.0, sides)
    if model == "point" or mu_tau == 0.0:
        pts = np.array([[s[1], s[2]] for s, _ in gens])
    else:
        pts = np.array([[s[1], s[2], tau] for s, tau in gens])
    hull = ConvexHull(pts)
    return 1.0 / np.min(-hull.equations[:, -1])


@dataclass
class Contact:
    position: np.ndarray
    R: np.ndarray  # columns n, o, t
    model: str
    mu: float  # as the generators use it (scaled when circumscribed)
    mu_tau: float
    max_force: float
    local: np.ndarray  # (k, 3) generators s
    torsion: np.ndarray  # (k,)

    @property
    def normal(self) -> np.ndarray:
        return self.R[:, 0]


@dataclass
class Model:
    contacts: list[Contact]
    W: np.ndarray  # (K, 6) primitive wrenches, contact by contact
    owner: np.ndarray  # (K,) contact of each wrench
    rho: float  # the farthest contact from the origin


def model_of(spec: dict) -> Model:
    """The generators and primitive wrenches of a grasp description."""
    approx = spec.get("cone_approximation", "inscribed")
    contacts, rows, owner = [], [], []
    for i, c in enumerate(spec["contacts"]):
        model = c.get("model", "point")
        mu = float(c.get("friction", 0.0))
        mu_tau = float(c.get("torsional_friction", 0.0))
        sides = int(c.get("friction_sides", spec["friction_sides"]))
        scale = circumscribed_factor(model, mu, mu_tau, sides) if approx == "circumscribed" else 1.0
        f = float(c["max_force"])
        gens = _unit_generators(model, mu * scale, mu_tau * scale, sides)
        local = f * np.array([s for s, _ in gens])
        torsion = f * np.array([tau for _, tau in gens])
        R = frame(c["normal"], c.get("tangent"))
        r = np.asarray(c["position"], dtype=float)
        for s, tau in zip(local, torsion):
            force = R @ s
            rows.append(np.concatenate([force, np.cross(r, force) + tau * R[:, 0]]))
            owner.append(i)
        contacts.append(Contact(r, R, model, mu * scale, mu_tau * scale, f, local, torsion))
    rho = max(np.linalg.norm(c.position) for c in contacts)
    return Model(contacts, np.array(rows), np.array(owner), rho)


HIGHS = {"primal_feasibility_tolerance": 1e-10, "dual_feasibility_tolerance": 1e-10}


def lp_sigma(model: Model, w_ext) -> float:
    """The least sigma = sum lambda (eq. 7) with W lambda = -w_ext (eq. 8), lambda >= 0, by
    HiGHS."""
    K = len(model.W)
    res = linprog(
        np.ones(K),
        A_eq=model.W.T,
        b_eq=-np.asarray(w_ext, dtype=float),
        bounds=(0, None),
        method="highs",
        options=HIGHS,
    )
    assert res.status == 0, res.message
    return float(res.fun)


def force_closure_margin(model: Model) -> float:
    """The largest t with W^T lambda = 0, sum lambda = 1, lambda >= t (lambda >= 0): positive
    exactly when the origin is inside conv{w_k} with every wrench in some strictly positive
    combination; 0 when some direction cannot be resisted. Also 0 when W does not span R^6."""
    W = model.W
    if np.linalg.matrix_rank(W) < 6:
        return 0.0
    K = len(W)
    c = np.zeros(K + 1)
    c[-1] = -1.0
    A_eq = np.zeros((7, K + 1))
    A_eq[:6, :K] = W.T
    A_eq[6, :K] = 1.0
    b_eq = np.zeros(7)
    b_eq[6] = 1.0
    A_ub = np.hstack([-np.eye(K), np.ones((K, 1))])
    res = linprog(
        c, A_ub=A_ub, b_ub=np.zeros(K), A_eq=A_eq, b_eq=b_eq,
        bounds=[(0, None)] * K + [(None, 1.0)], method="highs",
    )
    if res.status == 2:
        return 0.0  # the origin is outside conv{w_k}
    assert res.status == 0, res.message
    return float(-res.fun)


def inside_own_generators(c: Contact, f_local, tau) -> float:
    """The distance of (f, tau) from the cone of this contact's generators (NNLS residual),
    divided by f^U: 0 for a force the linearized model admits."""
    G = np.vstack([c.local.T, c.torsion[None, :]])
    _, residual = nnls(G, np.concatenate([f_local, [tau]]))
    return residual / c.max_force


def cone_violation(c: Contact, f_local, tau) -> float:
    """How far (f, tau) lies outside the contact's linearized cone (point contacts: the
    n-sided pyramid of eq. 5, face by face; frictionless: the normal ray) or outside its
    limit surface (soft: (f_o^2 + f_t^2)/mu^2 + (tau/mu_tau)^2 <= f_n^2, which contains the
    generators' hull), divided by f^U."""
    fn, fo, ft = f_local
    v = max(0.0, -fn)
    if c.model == "frictionless":
        return max(v, abs(fo), abs(ft), abs(tau)) / c.max_force
    if c.model == "point" or c.mu_tau == 0.0:
        n = len(c.local)
        for j in range(1, n + 1):
            a = 2 * math.pi * (j + 0.5) / n
            v = max(v, fo * math.cos(a) + ft * math.sin(a) - c.mu * fn * math.cos(math.pi / n))
        return max(v, abs(tau)) / c.max_force
    if c.mu == 0.0:
        return max(v, abs(fo), abs(ft), abs(tau) - c.mu_tau * fn) / c.max_force
    r = math.sqrt(fo * fo + ft * ft + (tau * c.mu / c.mu_tau) ** 2)
    return max(v, r - c.mu * fn) / c.max_force


def resultant(model: Model, object_forces, torsion) -> np.ndarray:
    """sum_i [f_i; r_i x f_i + tau_i n_i] (eq. 4 with the torsions)."""
    w = np.zeros(6)
    for c, f, tau in zip(model.contacts, object_forces, torsion):
        w[:3] += f
        w[3:] += np.cross(c.position, f) + tau * c.normal
    return w


def teapot_wrench(t) -> np.ndarray:
    """The paper's external wrench (Section V), one row per time."""
    t = np.asarray(t, dtype=float)
    pi = np.pi
    a = 2 + 0.5 * np.sin(2.4 * pi * t)
    return np.column_stack(
        [
            0.5 * np.cos(2.4 * pi * t),
            a * np.sin(0.4 * pi * t),
            a * np.cos(0.4 * pi * t) - 5,
            np.cos(np.sin(1.2 * pi * t)) * np.sin(np.cos(0.4 * pi * t)),
            np.sin(np.sin(1.2 * pi * t)),
            np.cos(np.sin(1.2 * pi * t)) * np.cos(np.cos(0.4 * pi * t)),
        ]
    )


def hull_figures(model: Model) -> tuple[int, float]:
    """By qhull: the number of facets of conv{w_k} (simplices merged by their hyperplane),
    which are the vertices of the polar polytope (eq. 12), and the distance from the origin
    to the nearest facet with moments divided by rho (the Ferrari-Canny epsilon)."""
    scaled = model.W.copy()
    scaled[:, 3:] /= model.rho
    hull = ConvexHull(scaled)
    eqs = hull.equations
    planes = np.empty((0, eqs.shape[1]))
    for e in eqs:
        if len(planes) == 0 or np.min(np.max(np.abs(planes - e), axis=1)) > 1e-7:
            planes = np.vstack([planes, e])
    return len(planes), float(np.min(-eqs[:, -1]))


def scaled_hull(model: Model) -> ConvexHull:
    """qhull's hull of the primitive wrenches with moments divided by rho (the norm of the
    Ferrari-Canny epsilon), triangulated ("Qt"): one equation [n, b] (n the unit outward
    normal, n.w + b = 0 on the facet) per simplex."""
    scaled = model.W.copy()
    scaled[:, 3:] /= model.rho
    return ConvexHull(scaled, qhull_options="Qt")


def merged_facets(equations: np.ndarray, tol: float = 1e-7) -> int:
    """The number of facets of a triangulated hull: its simplices grouped by hyperplane,
    two in one group when their equations differ by at most `tol` in every component (as
    hull_figures merges them), the groups the connected components of that relation (a
    k-d tree finds the pairs, so that hulls of many thousand simplices are counted fast)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    n = len(equations)
    pairs = cKDTree(equations).query_pairs(tol, p=np.inf, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return int(connected_components(graph, directed=False)[0])


def feasible(model: Model, w_ext) -> bool:
    """Whether some lambda >= 0 has W lambda = -w_ext (eq. 8): the external wrench can be
    balanced at all, by HiGHS."""
    K = len(model.W)
    res = linprog(
        np.zeros(K),
        A_eq=model.W.T,
        b_eq=-np.asarray(w_ext, dtype=float),
        bounds=(0, None),
        method="highs",
        options=HIGHS,
    )
    assert res.status in (0, 2), res.message
    return res.status == 0
