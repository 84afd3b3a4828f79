"""Type stubs of the extension module graspforce.graspforce (re-exported by graspforce)."""

from os import PathLike
from typing import Literal, Mapping, Sequence, TypedDict, final

import numpy as np
import numpy.typing as npt

__version__: str

_Vec3 = Sequence[float] | npt.ArrayLike
_Path = str | PathLike[str]
_Model = Literal["point", "frictionless", "soft"]

# Exceptions. Bad input is a GraspError (a ValueError) or one of its subclasses; a wrong
# type a GraspTypeError (a GraspError and a TypeError); a file that cannot be read or
# written the OSError the system gave (FileNotFoundError, PermissionError,
# IsADirectoryError, ...), with its `filename`; a bug (a Rust panic) an InternalError (a
# RuntimeError), never pyo3_runtime.PanicException.
#
# Counting: contacts are counted from 1, in every message and in every `contact`
# attribute (as grasp files and the command line count them); rows of arrays (`W_ext[3]`,
# `.row`, grasp 3 of evaluate_arrays, `positions[3, 1]`) and index arrays
# (primitive_wrenches()["contact"], Solution.vertex) are numpy indices, from 0.

class GraspError(ValueError):
    """Bad input: the message says what is wrong, where, and what would be valid."""

    contact: int | None
    """The contact (from 1), when the error is about one in a grasp; else None."""
    field: str | None
    """The field or argument, by the name a grasp file or the call gives it; else None."""

class ContactError(GraspError):
    """A contact's field is invalid: `contact` (from 1; None for a single Contact(...)),
    `field` ("normal", "friction", ...)."""

class NotForceClosureError(GraspError):
    """The grasp cannot balance every external wrench."""

    unresisted_wrench: npt.NDArray[np.float64] | None
    """An external wrench [fx, fy, fz, tx, ty, tz] (shape (6,), unit length) that no
    admissible contact forces balance, or None when none was found."""

class DegenerateGraspError(GraspError):
    """Too degenerate to build in double precision (cones too thin, contacts too close)."""

    contacts: tuple[int, ...]
    """The contacts involved (from 1); `contact` is the first."""

class BudgetError(GraspError):
    """The table would not fit in max_memory, or the grasp has too many primitive
    wrenches; nothing was built or read."""

    budget: int | None
    """The memory budget in bytes, when that was the limit."""

class TableFileError(GraspError):
    """Not a table file, another version, or damaged."""

class WrenchError(GraspError):
    """A non-finite external wrench, one too large for the grasp's force bounds, or an
    instant whose forces fail their check (equilibrium and linearized cones, relative to
    the instant, as the command line checks every row that reports forces)."""

    wrench: npt.NDArray[np.float64] | None
    """The wrench, shape (6,)."""
    row: int | None
    """Its row in W_ext (from 0), or None for Solver.solve and evaluate."""

class GraspTypeError(GraspError, TypeError):
    """An argument of the wrong type: a dtype that is not real numbers, a str where an
    array or a number goes, a bool where a number goes, an object that is not a Contact or
    a Grasp in their lists."""

class InternalError(RuntimeError):
    """A bug in graspforce (a Rust panic), with its message; please report it."""

# Arrays: any sequence, or any numpy array of real numbers in any layout (C- or F-ordered,
# strided, not aligned, another byte order, read-only): copied when it is not an aligned
# C-contiguous float64 array. Where a number goes, a bool is refused; a masked array
# (numpy.ma) is taken only when nothing in it is masked. Cone sides are 3 to 4096
# everywhere (the offline phase takes at most 4096 primitive wrenches); a memory budget is
# an integer number of bytes >= 0.

@final
class Contact:
    """One contact of a grasp, as a grasp file's [[contacts]] table writes it."""

    def __new__(
        cls,
        position: _Vec3,
        normal: _Vec3,
        *,
        friction: float | None = None,
        max_force: float,
        model: _Model | None = "point",
        torsional_friction: float | None = None,
        friction_sides: int | None = None,
        tangent: _Vec3 | None = None,
    ) -> Contact:
        """model None is "point"; friction is required for a point or soft contact (0.0
        allowed) and not given for a frictionless one, as in a grasp file; friction_sides,
        when given, is 3 to 4096. A bad field raises ContactError (its `field`), a value of
        the wrong type GraspTypeError."""
    @property
    def position(self) -> list[float]:
        """r_i, the contact point in the object frame."""
    @property
    def normal(self) -> list[float]:
        """n_i, the inward normal as given."""
    @property
    def friction(self) -> float:
        """mu_i, the Coulomb friction coefficient."""
    @property
    def max_force(self) -> float:
        """f_i^U, the force bound."""
    @property
    def model(self) -> _Model:
        """'point', 'frictionless' or 'soft'."""
    @property
    def torsional_friction(self) -> float | None:
        """mu_tau of a soft contact, None for the other models."""
    @property
    def friction_sides(self) -> int | None:
        """This contact's own cone sides, or None (the grasp's)."""
    @property
    def tangent(self) -> list[float] | None:
        """The first tangent o_i as given, or None (the default frame)."""
    def __eq__(self, other: object, /) -> bool: ...

class _PrimitiveWrenches(TypedDict):
    wrench: npt.NDArray[np.float64]
    contact: npt.NDArray[np.int64]
    local: npt.NDArray[np.float64]
    object: npt.NDArray[np.float64]
    torsion: npt.NDArray[np.float64]

@final
class Grasp:
    """A grasp: contacts, cone sides, and the cone approximation."""

    def __new__(
        cls,
        contacts: Sequence[Contact],
        friction_sides: int,
        cone_approximation: Literal["inscribed", "circumscribed"] | None = "inscribed",
    ) -> Grasp:
        """friction_sides 3 to 4096; cone_approximation None is "inscribed"."""
    @classmethod
    def load(cls, path: _Path) -> Grasp:
        """Reads a grasp file (TOML, or JSON when the name ends in .json); more than 4096
        cone sides anywhere in it raise GraspError, a bad contact ContactError (`contact`
        from 1, `field`), a file that cannot be read OSError (FileNotFoundError, ...)."""
    @classmethod
    def from_toml(cls, text: str) -> Grasp:
        """Parses a grasp file's text (TOML)."""
    def build(self, max_memory: int | None = None) -> Table:
        """Runs the offline phase and returns the Table (max_memory in bytes, None for
        4 GiB). Raises NotForceClosureError (`unresisted_wrench`), DegenerateGraspError
        (`contacts`) or BudgetError, all GraspError."""
    @property
    def contacts(self) -> list[Contact]:
        """The contacts, validated: unit normals, and each tangent explicit."""
    @property
    def friction_sides(self) -> int:
        """n, the cone sides of every contact without its own."""
    @property
    def cone_approximation(self) -> Literal["inscribed", "circumscribed"]: ...
    @property
    def path(self) -> str | None:
        """The grasp file it was read from, or None."""
    @property
    def frames(self) -> npt.NDArray[np.float64]:
        """The contact frames (m, 3, 3): rows n_i, o_i, t_i."""
    @property
    def generators(self) -> list[int]:
        """The number of generators of each contact."""
    def primitive_wrenches(self) -> _PrimitiveWrenches:
        """The primitive wrenches (eq. 9 with the torsion), contact by contact; a grasp of
        more than 4096 raises GraspError."""
    def __len__(self) -> int: ...
    def __eq__(self, other: object, /) -> bool: ...

class _Info(TypedDict):
    contacts: int
    friction_sides: int
    primitive_wrenches: int
    vertices: int
    max_adjacency: int
    adjacency_histogram: dict[str, int]
    force_closure: bool
    offline_ms: float
    """The build's time; 0 for a table loaded from a file (files do not store it)."""
    degenerate_vertices: int
    bases: int
    unmatched_faces: int
    table_bytes: int
    epsilon: float
    epsilon_torque_scale: float
    hardest_external_wrench: list[float]
    models: dict[str, list[int]]
    generators: list[int]
    cone_approximation: str

@final
class Table:
    """The offline table of a grasp: the polar polytope, its bases and force maps."""

    @property
    def vertices(self) -> int:
        """The number of vertices of the polar polytope."""
    @property
    def max_adjacency(self) -> int:
        """The most neighbours any vertex has."""
    @property
    def bases(self) -> int:
        """The number of simplicial bases."""
    @property
    def primitive_wrenches(self) -> int:
        """K, the number of primitive wrenches."""
    @property
    def contacts(self) -> int:
        """m, the number of contacts."""
    @property
    def epsilon(self) -> float:
        """The Ferrari-Canny quality."""
    @property
    def grasp(self) -> Grasp:
        """The grasp the table was built for."""
    def info(self) -> _Info:
        """The dict `graspforce info GRASP --json` prints."""
    def solver(self) -> Solver:
        """A solver that walks this table."""
    def save(self, path: _Path) -> None:
        """Writes the table file, atomically; OSError (FileNotFoundError for a missing
        folder, ...) when it cannot."""
    @classmethod
    def load(cls, path: _Path, max_memory: int | None = None) -> Table:
        """Reads a table file (checked number by number): OSError when it cannot be read,
        TableFileError when it is not a valid table file, BudgetError over max_memory."""
    def to_bytes(self) -> bytes:
        """The bytes of the table's file."""
    @classmethod
    def from_bytes(cls, data: bytes) -> Table:
        """A table from the bytes of a table file."""

_Output = Literal["sigma", "vertex", "forces", "local_forces", "torsion"]

class _Batch(TypedDict, total=False):
    # The outputs asked for (all five by default), in this order.
    sigma: npt.NDArray[np.float64]
    vertex: npt.NDArray[np.int64]
    forces: npt.NDArray[np.float64]
    local_forces: npt.NDArray[np.float64]
    torsion: npt.NDArray[np.float64]

@final
class Solver:
    """The exact warm-started walk of one table."""

    def solve(self, w_ext: npt.ArrayLike) -> Solution:
        """Solves one instant: w_ext = [fx, fy, fz, tx, ty, tz]."""
    def solve_batch(
        self,
        W_ext: npt.ArrayLike,
        *,
        outputs: _Output | Sequence[_Output] | None = None,
        out: Mapping[_Output, npt.NDArray[np.float64] | npt.NDArray[np.int64]] | None = None,
    ) -> _Batch:
        """Solves the rows of W_ext (N, 6) in order, the interpreter released.

        outputs: which outputs to compute (None: all five; with `out`, those it names).
        out: arrays to write outputs into instead of new ones: sigma float64 (N,), vertex
        int64 (N,), forces and local_forces float64 (N, m, 3), torsion float64 (N, m), each
        C-contiguous, aligned and writeable, none sharing memory; the dict returned holds
        these very arrays. A non-finite row raises WrenchError (`row`; the rows of `out`
        before it are written); new answers too large for the free memory raise
        MemoryError before any row is solved."""
    def _time_walk(self, W_ext: npt.ArrayLike) -> tuple[float, float]:
        """For benchmarks only: the library's walk over the rows, nothing written;
        (seconds, sum of sigma)."""
    @property
    def warm_start(self) -> int | None:
        """The basis the next instant starts from, or None."""
    def reset(self) -> None:
        """Forgets the warm start."""
    @property
    def table(self) -> Table:
        """The table this solver walks."""

# "lambda" is a keyword, hence the functional form.
_SupportMember = TypedDict(
    "_SupportMember", {"wrench": int, "contact": int, "edge": int, "lambda": float}
)

class _Certificate(TypedDict):
    sigma: float
    vertex: int
    basis: int | None
    steps: int
    support: list[_SupportMember]
    dual: list[float]
    primal_residual: float
    dual_residual: float
    duality_gap: float
    over_bound: bool

@final
class Solution:
    """The answer for one instant."""

    @property
    def sigma(self) -> float:
        """sigma = sum f_in / f_i^U (eq. 3), the optimum."""
    @property
    def vertex(self) -> int:
        """The solution vertex (0-based)."""
    @property
    def basis(self) -> int | None:
        """The simplicial basis that carries the forces."""
    @property
    def steps(self) -> int:
        """Walk steps taken for this instant."""
    @property
    def status(self) -> Literal["optimal", "fallback"]: ...
    @property
    def w_ext(self) -> npt.NDArray[np.float64]:
        """The external wrench solved, (6,)."""
    @property
    def forces(self) -> npt.NDArray[np.float64]:
        """Contact forces in the object frame, (m, 3)."""
    @property
    def local_forces(self) -> npt.NDArray[np.float64]:
        """Contact forces in each contact's (n, o, t) frame, (m, 3)."""
    @property
    def torsion(self) -> npt.NDArray[np.float64]:
        """Each contact's torsion about its normal, (m,)."""
    @property
    def certificate(self) -> _Certificate | None:
        """The LP duality certificate, as `solve --certificate` writes it."""

def teapot_trajectory() -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """The paper's teapot trajectory: t (1000,) and W_ext (1000, 6)."""

class _Evaluation(TypedDict):
    force_closure: npt.NDArray[np.bool_]
    epsilon: npt.NDArray[np.float64]
    vertices: npt.NDArray[np.int64]
    sigma: npt.NDArray[np.float64]
    hardest: npt.NDArray[np.float64]
    torque_scale: npt.NDArray[np.float64]
    error: list[str | None]

def evaluate(
    grasps: Sequence[Grasp],
    wrench: npt.ArrayLike | None = None,
    *,
    jobs: int | None = None,
    max_memory: int | None = None,
) -> _Evaluation:
    """Force closure, epsilon, vertices and (for a wrench) sigma of many grasps at once, on
    `jobs` threads (None: one per core; 1: the calling thread; the last pool is kept),
    the interpreter released. Columns of length G in input order; a grasp the library
    refuses is an error in its row of `error`."""

def evaluate_arrays(
    positions: npt.ArrayLike,
    normals: npt.ArrayLike,
    friction: float | npt.ArrayLike,
    max_force: float | npt.ArrayLike = 1.0,
    *,
    friction_sides: int = 8,
    wrench: npt.ArrayLike | None = None,
    jobs: int | None = None,
    max_memory: int | None = None,
) -> _Evaluation:
    """evaluate() for G grasps of m point contacts given as arrays: positions and normals
    (G, m, 3), friction and max_force numbers or (G, m). A bad contact is an error in its
    grasp's row, the grasp by its row (from 0) and the contact from 1 with its entry in the
    arrays ("grasp 3, contact 2 (positions[3, 1]): ...")."""

def _panic_for_test(in_pool: bool = False) -> None:
    """For tests only: a Rust panic (on a pool thread with in_pool), which raises
    InternalError."""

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
