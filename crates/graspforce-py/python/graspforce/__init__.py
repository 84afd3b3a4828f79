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
prints, or a subclass with attributes: gf.ContactError (.contact, counted from 1 as in
grasp files, and .field), gf.NotForceClosureError (.unresisted_wrench), gf.WrenchError
(.row, from 0), gf.DegenerateGraspError, gf.BudgetError, gf.TableFileError; a wrong type
raises gf.GraspTypeError (a GraspError and a TypeError), a file that cannot be read or
written an OSError (FileNotFoundError, ...), a bug gf.InternalError (a RuntimeError).
Arrays of any layout numpy makes are taken.
"""

from .graspforce import (
    BudgetError,
    Contact,
    ContactError,
    DegenerateGraspError,
    Grasp,
    GraspError,
    GraspTypeError,
    InternalError,
    NotForceClosureError,
    Solution,
    Solver,
    Table,
    TableFileError,
    WrenchError,
    __version__,
    _panic_for_test,
    evaluate,
    evaluate_arrays,
    teapot_trajectory,
)

__all__ = [
    "BudgetError",
    "Contact",
    "ContactError",
    "DegenerateGraspError",
    "Grasp",
    "GraspError",
    "GraspTypeError",
    "InternalError",
    "NotForceClosureError",
    "Solution",
    "Solver",
    "Table",
    "TableFileError",
    "WrenchError",
    "__version__",
    "evaluate",
    "evaluate_arrays",
    "teapot_trajectory",
]
