//! `evaluate` and `evaluate_arrays`: many grasps scored at once (the library's
//! `graspforce::batch`), the quality-only offline path of each on a pool of threads with
//! the interpreter released, the answers as numpy columns in input order.
//!
//! A grasp that is not force-closure is an answer (`force_closure` false); one the library
//! refuses (degenerate, over the memory budget) is an error in its own row, and the batch
//! goes on. Bad arguments (a wrench of the wrong shape, arrays of the wrong shape or dtype)
//! raise `GraspError` before anything runs.

use crate::arrays::{
    self, build_options, fixed, is_bool, real_array, shape_text, short_repr, slice_of,
};
use crate::error::{self, field_error, grasp_error, guard, integer_refused, type_error};
use crate::grasp::{Grasp, sides};
use graspforce::batch::evaluate_with;
use graspforce::{
    BuildOptions, ConeApproximation, ContactModel, ContactSpec, CoreError, Error, Evaluation,
    GraspSpec, Vec6,
};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyString};
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

/// The most worker threads `jobs` may ask for (as `graspforce quality --jobs`).
const MAX_JOBS: usize = 1024;

/// One grasp's answer: its evaluation, or why it has none.
type Row = Result<Evaluation, String>;

/// `wrench`, checked as `Solver.solve` checks `w_ext`: six finite numbers.
fn wrench_arg(wrench: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Vec6>> {
    let Some(obj) = wrench.filter(|w| !w.is_none()) else {
        return Ok(None);
    };
    let w = fixed::<6>(obj, "wrench", "[fx, fy, fz, tx, ty, tz]")?;
    if w.iter().all(|x| x.is_finite()) {
        Ok(Some(w))
    } else {
        Err(error::about(
            "wrench",
            &Error::Core(CoreError::NonFiniteWrench(w)),
        ))
    }
}

/// `jobs`: None (a thread per core) or a number of threads.
fn jobs_arg(jobs: Option<&Bound<'_, PyAny>>) -> PyResult<Option<usize>> {
    let Some(obj) = jobs.filter(|j| !j.is_none()) else {
        return Ok(None);
    };
    match obj.extract::<i64>() {
        Ok(n) if (1..=MAX_JOBS as i64).contains(&n) && !is_bool(obj) => Ok(Some(n as usize)),
        _ => Err(integer_refused(
            obj,
            format!(
                "`jobs` is {}; give a number of threads from 1 to {MAX_JOBS}, or None for one \
                 per core",
                short_repr(obj)
            ),
        )),
    }
}

/// Where a batch runs.
enum Workers {
    /// The calling thread, one grasp after another (`jobs=1`): no pool to wake.
    Serial,
    /// A pool of `jobs` threads (`jobs=None`: one per core).
    Pool(Arc<rayon::ThreadPool>),
}

/// The threads of `jobs=None`: `RAYON_NUM_THREADS` when it is set to a number of threads
/// (at most `MAX_JOBS`), as for rayon's own pool, otherwise one per core. (Not rayon's
/// global pool itself: a child made by `os.fork` would wait for ever on its parent's
/// threads.) Read once, as rayon does: counting the cores reads cgroup files, about 10 µs.
fn threads_per_core() -> usize {
    static THREADS: OnceLock<usize> = OnceLock::new();
    *THREADS.get_or_init(|| {
        std::env::var("RAYON_NUM_THREADS")
            .ok()
            .and_then(|v| v.trim().parse::<usize>().ok())
            .filter(|&n| n >= 1)
            .map(|n| n.min(MAX_JOBS))
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
    })
}

/// The pool of the last `jobs` (of 2 or more threads) asked for, kept for the next call:
/// a planner that scores its candidates in many small calls pays for starting the threads
/// once, not per call. With the id of the process that started it: a child made by
/// `os.fork` (as `multiprocessing` makes its workers) has none of its threads, and starts
/// its own.
static LAST_POOL: Mutex<Option<KeptPool>> = Mutex::new(None);

struct KeptPool {
    process: u32,
    threads: usize,
    pool: Arc<rayon::ThreadPool>,
}

/// The workers of `jobs` threads for `grasps` grasps: the last call's pool when it had as
/// many threads; the calling thread for one thread or one grasp (not worth the hop to a
/// pool's thread, tens of µs to wake it), leaving the kept pool as it is.
fn workers(jobs: Option<usize>, grasps: usize) -> PyResult<Workers> {
    let n = jobs.unwrap_or_else(threads_per_core);
    if n == 1 || grasps <= 1 {
        return Ok(Workers::Serial);
    }
    let process = std::process::id();
    // A panic while the lock was held leaves at worst a pool that still works.
    let mut last = LAST_POOL.lock().unwrap_or_else(PoisonError::into_inner);
    match last.take() {
        Some(kept) if kept.process == process && kept.threads == n => {
            let pool = Arc::clone(&kept.pool);
            *last = Some(kept);
            return Ok(Workers::Pool(pool));
        }
        // A parent's pool, whose threads are not in this process: left alone, neither
        // used nor dropped.
        Some(kept) if kept.process != process => std::mem::forget(kept),
        // Replaced: it ends when the calls still running on it are done.
        _ => {}
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(n)
        // Named, so that a profiler or `top -H` tells them from the interpreter's.
        .thread_name(|i| format!("graspforce-{i}"))
        .build()
        .map_err(|e| PyRuntimeError::new_err(format!("cannot start {n} worker threads: {e}")))?;
    let pool = Arc::new(pool);
    *last = Some(KeptPool {
        process,
        threads: n,
        pool: Arc::clone(&pool),
    });
    Ok(Workers::Pool(pool))
}

/// `batch::evaluate_with` on `workers`: the same answers, in input order, wherever it runs.
fn evaluate_on(
    workers: &Workers,
    grasps: &[graspforce::Grasp],
    wrench: Option<&Vec6>,
    options: &BuildOptions,
) -> Vec<graspforce::Result<Evaluation>> {
    match workers {
        Workers::Serial => grasps
            .iter()
            .map(|g| Evaluation::of(g, wrench, options))
            .collect(),
        Workers::Pool(pool) => pool.install(|| evaluate_with(grasps, wrench, options)),
    }
}

/// The rows as the dict of columns `evaluate` returns; `scales` holds each grasp's torque
/// scale (NaN where no grasp could be made).
fn columns<'py>(py: Python<'py>, rows: &[Row], scales: &[f64]) -> PyResult<Bound<'py, PyDict>> {
    let g = rows.len();
    let mut force_closure = Vec::with_capacity(g);
    let mut epsilon = Vec::with_capacity(g);
    let mut vertices = Vec::with_capacity(g);
    let mut sigma = Vec::with_capacity(g);
    let mut hardest = Vec::with_capacity(g * 6);
    let torque_scale = scales.to_vec();
    let errors = PyList::empty(py);
    for row in rows {
        let (e, message) = match row {
            Ok(e) => (Some(e), None),
            Err(m) => (None, Some(m.as_str())),
        };
        force_closure.push(e.is_some_and(|e| e.force_closure));
        epsilon.push(e.map_or(0.0, Evaluation::epsilon));
        vertices.push(e.and_then(|e| e.vertices).map_or(0, |l| l as i64));
        sigma.push(e.and_then(|e| e.sigma).unwrap_or(f64::NAN));
        hardest.extend(
            e.and_then(Evaluation::weakest_wrench)
                .unwrap_or([f64::NAN; 6]),
        );
        errors.append(message)?;
    }
    let d = PyDict::new(py);
    d.set_item("force_closure", PyArray1::from_vec(py, force_closure))?;
    d.set_item("epsilon", PyArray1::from_vec(py, epsilon))?;
    d.set_item("vertices", PyArray1::from_vec(py, vertices))?;
    d.set_item("sigma", PyArray1::from_vec(py, sigma))?;
    d.set_item("hardest", arrays::matrix(py, hardest, g, 6))?;
    d.set_item("torque_scale", PyArray1::from_vec(py, torque_scale))?;
    d.set_item("error", errors)?;
    Ok(d)
}

/// Evaluates many grasps at once: force closure, the Ferrari-Canny epsilon, the number of
/// vertices of the polar polytope (eq. 12; facets of conv{w_k}) and, for an external
/// wrench, the least sigma (eq. 3) that balances it (eq. 17), for each grasp.
///
/// evaluate(grasps, wrench=None, *, jobs=None, max_memory=None)
///
/// grasps: a sequence of graspforce.Grasp (any contact models).
/// wrench: an external wrench [fx, fy, fz, tx, ty, tz] (6 finite numbers), or None.
/// jobs: grasps evaluated at once, each on its own thread; None for one per core; 1 for
///     one after another on the calling thread. The threads of the last jobs given are
///     kept for the next call that gives as many.
/// max_memory: the memory budget in bytes of each grasp's build (an integer >= 0; None for
///     the default, 4 GiB); as many builds run at once as there are jobs.
///
/// Only the facets of each wrench hull are computed (the vertices of eq. 12, none of the
/// neighbours, bases or force maps a Solver reads), so a grasp costs less than
/// Grasp.build(); the vertices and epsilon are those of its table. The interpreter is
/// released meanwhile.
///
/// Returns a dict of columns, row g for grasps[g]:
///   force_closure (G,) bool;
///   epsilon (G,) float64, 0 when not force-closure (moments divided by torque_scale);
///   vertices (G,) int64, 0 when not force-closure or failed;
///   sigma (G,) float64, NaN without a wrench or when not force-closure;
///   hardest (G, 6) float64: the external wrench hardest to resist (of unit scaled norm);
///       when not force-closure, one that cannot be resisted, if found; else NaN;
///   torque_scale (G,) float64: rho, the length that divides moments in epsilon's norm
///       (the farthest contact's distance from the origin), for every grasp (NaN only
///       for a grasp of `evaluate_arrays` whose contacts could not be made);
///   error: a list of G entries, None, or the message of a grasp the library refused
///       (degenerate, over the memory budget), whose other columns are 0, False or NaN.
///
/// A bad argument raises GraspError, or GraspTypeError (also a TypeError) for one of the
/// wrong type; `wrench` may be any sequence or array of 6 real numbers, in any layout.
#[pyfunction]
#[pyo3(signature = (grasps, wrench = None, *, jobs = None, max_memory = None))]
pub fn evaluate<'py>(
    py: Python<'py>,
    grasps: &Bound<'py, PyAny>,
    wrench: Option<&Bound<'py, PyAny>>,
    jobs: Option<&Bound<'py, PyAny>>,
    max_memory: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let not_grasps = |obj: &Bound<'_, PyAny>| {
            let hint = if obj.cast::<Grasp>().is_ok() {
                "; for one grasp give [grasp]"
            } else {
                ""
            };
            type_error(format!(
                "`grasps` is {}; give a sequence of graspforce.Grasp{hint}",
                short_repr(obj)
            ))
        };
        // A string iterates, but over characters.
        if grasps.is_instance_of::<PyString>() || grasps.is_instance_of::<PyBytes>() {
            return Err(not_grasps(grasps));
        }
        let items = grasps.try_iter().map_err(|_| not_grasps(grasps))?;
        let mut list = Vec::new();
        let mut origins = Vec::new();
        for (i, item) in items.enumerate() {
            let item = item?;
            let g = item.cast::<Grasp>().map_err(|_| {
                type_error(format!(
                    "grasps[{i}] is {}, not a graspforce.Grasp",
                    short_repr(&item)
                ))
            })?;
            list.push(g.get().grasp.clone());
            origins.push(g.get().origin.clone());
        }
        let wrench = wrench_arg(wrench)?;
        let jobs = jobs_arg(jobs)?;
        let options = build_options(max_memory)?;
        let workers = workers(jobs, list.len())?;
        let answers = py.detach(|| evaluate_on(&workers, &list, wrench.as_ref(), &options));
        let rows: Vec<Row> = (answers.into_iter().zip(list.iter().zip(&origins)))
            .map(|(a, (g, origin))| a.map_err(|e| error::refusal(origin.as_deref(), g, &e)))
            .collect();
        let scales: Vec<f64> = list.iter().map(graspforce::Grasp::torque_scale).collect();
        columns(py, &rows, &scales)
    })
}

/// `obj` as the contacts' vectors of G grasps, shape (G, m, 3), m >= 1.
fn contact_vectors<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    what: &str,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let a = real_array(obj, name)?;
    let shape = a.shape().to_vec();
    if shape.len() != 3 || shape[2] != 3 {
        let hint = if shape.len() == 2 && shape[1] == 3 {
            format!("; for one grasp give {name}[None]")
        } else {
            String::new()
        };
        return Err(grasp_error(format!(
            "{name} must have shape (G, m, 3), the {what} [x, y, z] of the m contacts of \
             each of G grasps; got shape {}{hint}",
            shape_text(&shape)
        )));
    }
    if shape[1] == 0 {
        return Err(grasp_error(format!(
            "{name} has shape {}: no contacts; a grasp needs at least one",
            shape_text(&shape)
        )));
    }
    Ok(a)
}

/// `obj`, a number or an array that broadcasts to (G, m), as a C-contiguous (G, m) array.
fn per_contact<'py>(
    obj: &Bound<'py, PyAny>,
    name: &str,
    (g, m): (usize, usize),
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let a = real_array(obj, name)?;
    let np = obj.py().import("numpy")?;
    let wide = np.call_method1("broadcast_to", (&a, (g, m))).map_err(|_| {
        grasp_error(format!(
            "{name} must be a number or have shape (G, m) = ({g}, {m}), one a contact (or a \
             shape that broadcasts to it); got shape {}",
            shape_text(a.shape())
        ))
    })?;
    // A copy unless the broadcast is an aligned C-contiguous array already.
    real_array(&wide, name)
}

/// Grasp `g` of the arrays (each row-major, `m` contacts a grasp), checked as
/// `Grasp(...)` checks its contacts; a refusal names the grasp (its row, from 0) and the
/// contact (from 1, as everywhere), with the entry of `positions` it is.
fn grasp_of_rows(
    g: usize,
    m: usize,
    (positions, normals, friction, max_force): (&[f64], &[f64], &[f64], &[f64]),
    friction_sides: usize,
) -> Result<graspforce::Grasp, String> {
    let v3 = |a: &[f64], i: usize| -> [f64; 3] { a[i * 3..i * 3 + 3].try_into().expect("3") };
    let contacts = (g * m..(g + 1) * m)
        .map(|i| ContactSpec {
            model: ContactModel::Point,
            position: v3(positions, i),
            normal: v3(normals, i),
            friction: friction[i],
            max_force: max_force[i],
            tangent: None,
            torsional_friction: None,
            friction_sides: None,
        })
        .collect();
    let spec = GraspSpec {
        friction_sides,
        cone_approximation: ConeApproximation::Inscribed,
        contacts,
    };
    graspforce::Grasp::from_spec(&spec, "evaluate_arrays").map_err(|e| match e {
        CoreError::Contact {
            contact,
            field,
            problem,
            ..
        } => format!(
            "grasp {g}, contact {contact} (positions[{g}, {}]): `{field}` {problem}",
            contact - 1
        ),
        e => format!("grasp {g}: {}", error::phrase(&Error::Core(e))),
    })
}

/// evaluate() for grasps given as arrays: G grasps of m point contacts each (Coulomb
/// friction, the linearized cones of eq. 5 with friction_sides sides, the default tangent
/// frames, inscribed). For other contact models, own cone sides or tangents, build
/// graspforce.Grasp objects and call evaluate().
///
/// evaluate_arrays(positions, normals, friction, max_force=1.0, *, friction_sides=8,
///                 wrench=None, jobs=None, max_memory=None)
///
/// positions: (G, m, 3), the contact points r_i in the object frame.
/// normals: (G, m, 3), the inward normals n_i (any nonzero length).
/// friction: mu_i >= 0, a number or (G, m) (or a shape that broadcasts to it).
/// max_force: f_i^U > 0, a number or (G, m) (or a shape that broadcasts to it).
/// friction_sides: n, 3 to 4096, the sides of every cone.
/// wrench, jobs, max_memory: as evaluate().
///
/// Returns evaluate()'s dict of columns. A contact the library refuses (a zero or
/// non-finite normal, negative friction, ...) makes its grasp's row an error naming the
/// grasp by its row (from 0) and the contact from 1, as every message counts contacts,
/// with its entry in the arrays ("grasp 3, contact 2 (positions[3, 1]): `normal` is
/// [0.0, 0.0, 0.0], zero; ..."), and the other grasps go on. Arrays may have any layout
/// (C- or F-ordered, strided, unaligned; copied when needed). Arrays of the wrong shape
/// and bad scalar arguments raise GraspError; a wrong dtype or type raises GraspTypeError
/// (also a TypeError).
#[pyfunction]
#[pyo3(
    signature = (positions, normals, friction, max_force = None, *, friction_sides = None, wrench = None, jobs = None, max_memory = None),
    text_signature = "(positions, normals, friction, max_force=1.0, *, friction_sides=8, wrench=None, jobs=None, max_memory=None)"
)]
#[allow(clippy::too_many_arguments)]
pub fn evaluate_arrays<'py>(
    py: Python<'py>,
    positions: &Bound<'py, PyAny>,
    normals: &Bound<'py, PyAny>,
    friction: &Bound<'py, PyAny>,
    max_force: Option<&Bound<'py, PyAny>>,
    friction_sides: Option<&Bound<'py, PyAny>>,
    wrench: Option<&Bound<'py, PyAny>>,
    jobs: Option<&Bound<'py, PyAny>>,
    max_memory: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    guard(|| {
        let p = contact_vectors(positions, "positions", "points")?;
        let n = contact_vectors(normals, "normals", "inward normals")?;
        if p.shape() != n.shape() {
            return Err(grasp_error(format!(
                "normals has shape {} but positions {}; give one normal a contact",
                shape_text(n.shape()),
                shape_text(p.shape())
            )));
        }
        let (g, m) = (p.shape()[0], p.shape()[1]);
        let mu = per_contact(friction, "friction", (g, m))?;
        let one = 1.0f64.into_pyobject(py)?.into_any();
        let f_max = per_contact(max_force.unwrap_or(&one), "max_force", (g, m))?;
        let sides = match friction_sides {
            Some(obj) if !obj.is_none() => sides(obj, "evaluate_arrays")?,
            _ => 8,
        };
        if sides < 3 {
            return Err(field_error(
                format!(
                    "evaluate_arrays: `friction_sides` is {sides}; a linearized friction cone \
                 needs at least 3 sides"
                ),
                "friction_sides",
            ));
        }
        let wrench = wrench_arg(wrench)?;
        let jobs = jobs_arg(jobs)?;
        let options = build_options(max_memory)?;
        let workers = workers(jobs, g)?;
        let (p, n, mu, f_max) = (p.readonly(), n.readonly(), mu.readonly(), f_max.readonly());
        let slices = (
            slice_of(&p, "positions")?,
            slice_of(&n, "normals")?,
            slice_of(&mu, "friction")?,
            slice_of(&f_max, "max_force")?,
        );
        let (rows, scales) = py.detach(|| {
            let built: Vec<Result<graspforce::Grasp, String>> =
                (0..g).map(|i| grasp_of_rows(i, m, slices, sides)).collect();
            let valid: Vec<graspforce::Grasp> = built
                .iter()
                .filter_map(|b| b.as_ref().ok())
                .cloned()
                .collect();
            let mut answers = evaluate_on(&workers, &valid, wrench.as_ref(), &options)
                .into_iter()
                .zip(&valid);
            let rows = built
                .iter()
                .map(|b| match b {
                    Ok(_) => {
                        let (a, grasp) = answers.next().expect("one answer a valid grasp");
                        a.map_err(|e| error::refusal(None, grasp, &e))
                    }
                    Err(message) => Err(message.clone()),
                })
                .collect::<Vec<Row>>();
            let scales: Vec<f64> = built
                .iter()
                .map(|b| b.as_ref().map_or(f64::NAN, graspforce::Grasp::torque_scale))
                .collect();
            (rows, scales)
        });
        columns(py, &rows, &scales)
    })
}
