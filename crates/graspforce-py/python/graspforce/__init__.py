"""graspforce: optimal contact forces for multifingered grasps, at control rate.

A grasp (contacts with friction cones, frictionless contacts or soft fingers) is built once
into a Table, the offline phase; a Solver then answers each external wrench exactly (the
least sigma = sum f_in / f_i^U with every force inside its linearized cone) in tens of
nanoseconds, one instant or a numpy batch at a time::

    import graspforce as gf
    grasp = gf.Grasp.load("examples/teapot_a.toml")
    table = grasp.build()
    solver = table.solver()
    t, W_ext = gf.teapot_trajectory()
    out = solver.solve_batch(W_ext)        # dict of numpy arrays: sigma, vertex, forces, ...
    s = solver.solve(W_ext[0])             # one instant: a Solution

Many candidate grasps are scored at once, on every core, without building their tables::

    q = gf.evaluate(grasps, wrench=W_ext[0])   # force_closure, epsilon, vertices, sigma, ...

Bad input raises gf.GraspError (a ValueError) with the message the graspforce command
prints.
"""

from .graspforce import (
    Contact,
    Grasp,
    GraspError,
    Solution,
    Solver,
    Table,
    __version__,
    evaluate,
    evaluate_arrays,
    teapot_trajectory,
)

__all__ = [
    "Contact",
    "Grasp",
    "GraspError",
    "Solution",
    "Solver",
    "Table",
    "__version__",
    "evaluate",
    "evaluate_arrays",
    "teapot_trajectory",
]
