"""Shared fixtures: the repository's example grasps, their models written again in numpy
(reference.py), and random force-closure grasps."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))

import graspforce as gf  # noqa: E402
import reference as ref  # noqa: E402

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"


def example(name: str) -> Path:
    return EXAMPLES / f"{name}.toml"


@pytest.fixture(scope="session")
def teapot():
    """The paper's trajectory: t and W_ext."""
    return gf.teapot_trajectory()


@pytest.fixture(scope="session")
def tables():
    """Built tables of the example grasps, by name."""
    return {
        name: gf.Grasp.load(example(name)).build()
        for name in ["teapot_a", "teapot_b", "teapot_a_soft", "pinch_soft"]
    }


def contact_of(spec: dict) -> gf.Contact:
    """A gf.Contact from a grasp-file contact dict."""
    kw = {k: v for k, v in spec.items() if k not in ("position", "normal")}
    return gf.Contact(spec["position"], spec["normal"], **kw)


def grasp_of(spec: dict) -> gf.Grasp:
    """A gf.Grasp from a grasp-file dict."""
    return gf.Grasp(
        [contact_of(c) for c in spec["contacts"]],
        friction_sides=spec["friction_sides"],
        cone_approximation=spec.get("cone_approximation", "inscribed"),
    )


def random_spec(rng: np.random.Generator) -> dict:
    """A random grasp description: 3 to 6 contacts on a sphere of radius 0.05 to 50, each
    normal within about 35 degrees of the inward radius, with every contact model, some
    contacts with their own cone sides or tangents, and both cone approximations."""
    radius = float(rng.choice([0.05, 1.0, 50.0]))
    contacts = []
    for _ in range(int(rng.integers(3, 7))):
        p = rng.normal(size=3)
        p /= np.linalg.norm(p)
        n = -p + 0.35 * rng.normal(size=3)
        c = {
            "position": list(radius * p),
            "normal": list(n),
            "max_force": float(rng.uniform(1.0, 20.0)),
        }
        kind = rng.random()
        if kind < 0.15:
            c["model"] = "frictionless"
        else:
            c["friction"] = float(rng.uniform(0.2, 1.0))
            if kind < 0.35:
                c["model"] = "soft"
                c["torsional_friction"] = float(rng.uniform(0.05, 0.3) * radius)
            if rng.random() < 0.2:
                c["friction_sides"] = int(rng.integers(3, 9))
            if rng.random() < 0.2:
                c["tangent"] = list(rng.normal(size=3))
        contacts.append(c)
    return {
        "friction_sides": int(rng.integers(4, 9)),
        "cone_approximation": "circumscribed" if rng.random() < 0.2 else "inscribed",
        "contacts": contacts,
    }


def random_grasps(count: int, seed: int):
    """The first `count` random grasps that build, with their descriptions, and the
    descriptions refused as not force-closure (the tests check those with an LP)."""
    rng = np.random.default_rng(seed)
    built, refused = [], []
    while len(built) < count:
        spec = random_spec(rng)
        grasp = grasp_of(spec)
        try:
            table = grasp.build()
        except gf.GraspError as e:
            assert "not force-closure" in str(e), str(e)
            refused.append(spec)
            continue
        built.append((spec, table))
    return built, refused


@pytest.fixture(scope="session")
def random_tables():
    return random_grasps(200, seed=20261214)
