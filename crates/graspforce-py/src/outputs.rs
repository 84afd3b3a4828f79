//! The outputs of `Solver.solve_batch`: which to compute (`outputs=`), where each goes (a
//! fresh numpy array, or the caller's, `out=`), and the loop that solves the rows into
//! them.
//!
//! Each answer is written straight into its column, one store a number, whether the column
//! is a new array or the caller's: a batch into the caller's arrays allocates nothing and
//! touches no memory but theirs, so its cost per instant stays the walk's as the batch
//! grows (fresh arrays of a million rows are 240 MB of new pages a call).

use crate::arrays::{is_bool, shape_text, short_repr};
use crate::error::{field_error, grasp_error, type_error};
use graspforce::budget::human_bytes;
use graspforce::{ForceTable, Vec6};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyReadwriteArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::PyMemoryError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::mem::MaybeUninit;

/// The outputs, in the order of the returned dict.
pub const NAMES: [&str; 5] = ["sigma", "vertex", "forces", "local_forces", "torsion"];

/// Output `k` of [`NAMES`]: its numbers per instant (of `m` contacts), and whether they are
/// int64 (the vertex) rather than float64.
fn per_instant(k: usize, m: usize) -> usize {
    match k {
        0 | 1 => 1,
        2 | 3 => 3 * m,
        _ => m,
    }
}

/// The shape of output `k` for `n` instants of `m` contacts.
fn shape(k: usize, n: usize, m: usize) -> Vec<usize> {
    match k {
        0 | 1 => vec![n],
        2 | 3 => vec![n, m, 3],
        _ => vec![n, m],
    }
}

/// `outputs=` and the keys of `out=`: which outputs to compute. None computes all five
/// without `out`, and those `out` names with it.
pub fn chosen(
    outputs: Option<&Bound<'_, PyAny>>,
    out: Option<&Bound<'_, PyDict>>,
) -> PyResult<[bool; 5]> {
    let index = |name: &Bound<'_, PyAny>, what: &str| -> PyResult<usize> {
        let refused = |shown: String| {
            format!(
                "{what} names {shown}; the outputs are \"sigma\", \"vertex\", \"forces\", \
                 \"local_forces\" and \"torsion\""
            )
        };
        let Ok(s) = name.cast::<PyString>() else {
            return Err(type_error(refused(short_repr(name))));
        };
        let s = s.to_str()?;
        NAMES
            .iter()
            .position(|n| *n == s)
            .ok_or_else(|| field_error(refused(format!("{s:?}")), "outputs"))
    };
    let mut named = [false; 5];
    match outputs.filter(|o| !o.is_none()) {
        None => match out {
            None => named = [true; 5],
            Some(d) => {
                for key in d.keys() {
                    named[index(&key, "out")?] = true;
                }
            }
        },
        Some(o) if o.is_instance_of::<PyString>() => named[index(o, "outputs")?] = true,
        Some(o) => {
            let items = o.try_iter().map_err(|_| {
                type_error(format!(
                    "`outputs` is {}; give names of outputs, such as (\"sigma\", \"vertex\")",
                    short_repr(o)
                ))
            })?;
            for item in items {
                named[index(&item?, "outputs")?] = true;
            }
            if let Some(d) = out {
                for key in d.keys() {
                    let k = index(&key, "out")?;
                    if !named[k] {
                        return Err(field_error(
                            format!(
                                "out has an array for '{}', which `outputs` does not name; \
                                 name it in `outputs`, or leave it out of `out`",
                                NAMES[k]
                            ),
                            "out",
                        ));
                    }
                }
            }
        }
    }
    if !named.contains(&true) {
        return Err(field_error(
            "`outputs` names no output; name at least one, such as (\"sigma\",)",
            "outputs",
        ));
    }
    Ok(named)
}

/// `out[name]`, checked: a plain numpy array of `dtype` and exactly `shape`, C-contiguous,
/// aligned and writeable, borrowed for writing (refused when it shares memory with `W_ext`
/// or another output).
pub fn caller_array<'py, T: numpy::Element>(
    a: &Bound<'py, PyAny>,
    name: &str,
    dtype: &str,
    shape: &[usize],
) -> PyResult<PyReadwriteArrayDyn<'py, T>> {
    let need = format!(
        "give a C-contiguous, aligned, writeable {dtype} array of shape {} (as \
         numpy.empty({}, dtype=numpy.{dtype}) makes)",
        shape_text(shape),
        shape_text(shape)
    );
    if !a.is_instance_of::<numpy::PyUntypedArray>() || is_bool(a) {
        return Err(type_error(format!(
            "out['{name}'] is {}; {need}",
            short_repr(a)
        )));
    }
    let Ok(typed) = a.cast::<PyArrayDyn<T>>() else {
        let dtype_now: String = a.getattr("dtype")?.str()?.extract()?;
        return Err(type_error(format!(
            "out['{name}'] has dtype {dtype_now}; {need}"
        )));
    };
    if typed.shape() != shape {
        return Err(field_error(
            format!(
                "out['{name}'] has shape {}; {need}",
                shape_text(typed.shape())
            ),
            "out",
        ));
    }
    let writeable: bool = a.getattr("flags")?.getattr("writeable")?.extract()?;
    if !(typed.is_c_contiguous() && typed.is_aligned() && writeable) {
        return Err(field_error(
            format!("out['{name}'] is not C-contiguous, aligned and writeable; {need}"),
            "out",
        ));
    }
    typed.try_readwrite().map_err(|_| {
        field_error(
            format!(
                "out['{name}'] shares memory with W_ext or with another output; give each \
                 output its own array"
            ),
            "out",
        )
    })
}

/// A fresh column of `len` numbers, or a `MemoryError` naming the bytes the answers need.
pub fn fresh<T>(len: usize, bytes_needed: usize, n: usize) -> PyResult<Vec<T>> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| {
        PyMemoryError::new_err(format!(
            "W_ext: the answers of its {n} instants need {}, more memory than is free; solve \
             it in slices of fewer rows, or choose fewer outputs (`outputs=`), or give \
             arrays to write into (`out=`)",
            human_bytes(bytes_needed)
        ))
    })?;
    Ok(v)
}

/// The bytes of the fresh columns among `named` (those not in `given`), for `n` instants.
pub fn fresh_bytes(named: &[bool; 5], given: &[bool; 5], n: usize, m: usize) -> usize {
    (0..5)
        .filter(|&k| named[k] && !given[k])
        .map(|k| per_instant(k, m).saturating_mul(8).saturating_mul(n))
        .fold(0usize, usize::saturating_add)
}

/// The numbers of output `k` for `n` instants of `m` contacts.
pub fn length(k: usize, n: usize, m: usize) -> Option<usize> {
    n.checked_mul(per_instant(k, m))
}

/// The shape of output `k`, for messages and arrays.
pub fn shape_of(k: usize, n: usize, m: usize) -> Vec<usize> {
    shape(k, n, m)
}

/// A slice of numbers seen as slots to write (each is written before it is read).
pub fn slots<T>(s: &mut [T]) -> &mut [MaybeUninit<T>] {
    // SAFETY: `MaybeUninit<T>` has the layout of `T`; the slots are only written, with
    // valid values of `T`, so the slice holds valid `T`s throughout.
    unsafe { &mut *(s as *mut [T] as *mut [MaybeUninit<T>]) }
}

/// Where each output of a batch goes: `n` rows' slots, or nothing.
#[derive(Default)]
pub struct Columns<'a> {
    pub sigma: Option<&'a mut [MaybeUninit<f64>]>,
    pub vertex: Option<&'a mut [MaybeUninit<i64>]>,
    pub forces: Option<&'a mut [MaybeUninit<f64>]>,
    pub local: Option<&'a mut [MaybeUninit<f64>]>,
    pub torsion: Option<&'a mut [MaybeUninit<f64>]>,
}

/// Solves every row of `w_ext` (six numbers a row) in order from the warm start `warm`,
/// which follows the walk, writing each answer's outputs into `cols` (each long enough for
/// every row). An error names the first row that failed: the rows before it are written,
/// and the warm start is where they left it.
pub fn solve_rows(
    table: &ForceTable,
    warm: &mut Option<u32>,
    w_ext: &[f64],
    mut cols: Columns<'_>,
) -> Result<(), (usize, graspforce::Error)> {
    let m = table.contacts();
    let mut solver = graspforce::Walk::new(table);
    solver.set_warm_start(*warm);
    let mut out = graspforce::Solution::new(table);
    // Rows that report forces are checked as the command line checks them.
    let forces = cols.forces.is_some() || cols.local.is_some() || cols.torsion.is_some();
    for (row, w) in w_ext.chunks_exact(6).enumerate() {
        let w: &Vec6 = w.try_into().expect("six numbers a row");
        let solved = solver
            .solve(w, &mut out)
            .map_err(graspforce::Error::from)
            .and_then(|()| match forces {
                true => checked(table, w, &out),
                false => Ok(()),
            });
        if let Err(e) = solved {
            *warm = solver.warm_start();
            return Err((row, e));
        }
        if let Some(s) = cols.sigma.as_deref_mut() {
            s[row].write(out.sigma);
        }
        if let Some(v) = cols.vertex.as_deref_mut() {
            v[row].write(i64::from(out.vertex));
        }
        if let Some(f) = cols.forces.as_deref_mut() {
            let f = &mut f[row * 3 * m..(row + 1) * 3 * m];
            for (c, slot) in out.forces.iter().zip(f.chunks_exact_mut(3)) {
                for (slot, x) in slot.iter_mut().zip(c.object) {
                    slot.write(x);
                }
            }
        }
        if let Some(f) = cols.local.as_deref_mut() {
            let f = &mut f[row * 3 * m..(row + 1) * 3 * m];
            for (c, slot) in out.forces.iter().zip(f.chunks_exact_mut(3)) {
                for (slot, x) in slot.iter_mut().zip(c.local) {
                    slot.write(x);
                }
            }
        }
        if let Some(t) = cols.torsion.as_deref_mut() {
            for (c, slot) in out.forces.iter().zip(&mut t[row * m..(row + 1) * m]) {
                slot.write(c.torsion);
            }
        }
    }
    *warm = solver.warm_start();
    Ok(())
}

/// The library walk alone over the rows of `w_ext`, nothing written: the seconds it took
/// and the sum of the sigmas (so that nothing is left out). For benchmarks only.
pub fn walk_only(
    table: &ForceTable,
    warm: &mut Option<u32>,
    w_ext: &[f64],
) -> Result<(f64, f64), (usize, graspforce::Error)> {
    let mut solver = graspforce::Walk::new(table);
    solver.set_warm_start(*warm);
    let mut out = graspforce::Solution::new(table);
    let mut total = 0.0;
    let start = std::time::Instant::now();
    for (row, w) in w_ext.chunks_exact(6).enumerate() {
        let w: &Vec6 = w.try_into().expect("six numbers a row");
        solver.solve(w, &mut out).map_err(|e| (row, e.into()))?;
        total += out.sigma;
    }
    let seconds = start.elapsed().as_secs_f64();
    *warm = solver.warm_start();
    Ok((seconds, std::hint::black_box(total)))
}

/// A 1-D int64 or float64 numpy array taking over `v`, shaped for output `k`.
pub fn into_array<'py, T: numpy::Element>(
    py: Python<'py>,
    v: Vec<T>,
    k: usize,
    n: usize,
    m: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let a = PyArray1::from_vec(py, v);
    if k <= 1 {
        return Ok(a.into_any());
    }
    a.reshape(shape(k, n, m))
        .map(|r| r.into_any())
        .map_err(|e| grasp_error(format!("{}: {e}", NAMES[k])))
}

/// The library's check of an answer's forces ([`graspforce::Solution::check`]: equilibrium
/// and cones, relative to the instant), as an error of the instant when it fails.
pub fn checked(
    table: &ForceTable,
    w_ext: &Vec6,
    sol: &graspforce::Solution,
) -> graspforce::Result<()> {
    match sol.check(table, w_ext) {
        Ok(_) => Ok(()),
        Err(fault) => Err(graspforce::CoreError::Inaccurate {
            method: "walk",
            w_ext: *w_ext,
            problem: fault.to_string(),
        }
        .into()),
    }
}
