//! `Contact` and `Grasp`: a grasp from Python values or from a grasp file, validated by the
//! library (paper Section II, eq. 1–9, and the contact models), and its offline phase.

use crate::arrays::{self, fixed, is_bool, short_repr};
use crate::error::{
    self, contact_error, field_error, grasp_error, guard, integer_refused, type_error,
};
use crate::table::Table;
use graspforce::budget::MAX_WRENCHES;
use graspforce::prelude::*;
use graspforce::{ConeApproximation, ContactModel, ContactSpec, ForceTable, GraspSpec};
use numpy::{PyArray1, PyArray3};
use pyo3::prelude::*;
use pyo3::types::{PyString, PyTuple, PyType};
use std::path::PathBuf;
use std::sync::Arc;

/// One contact of a grasp, as a grasp file's `[[contacts]]` table writes it.
///
/// Contact(position, normal, *, friction, max_force, model="point",
///         torsional_friction=None, friction_sides=None, tangent=None)
///
/// position: r_i, the contact point in the object frame (3 numbers).
/// normal: n_i, the inward normal (3 numbers, any nonzero length).
/// friction: mu_i >= 0, Coulomb friction: required for a point or soft contact (as in a
///     grasp file; 0.0 is allowed), none for a frictionless one.
/// max_force: f_i^U > 0, the normal force that counts as one unit of sigma (eq. 3).
/// model: "point" (point contact with friction, eq. 2; also for None), "frictionless" (a
///     push along n) or "soft" (friction and a torsion about n under an elliptic limit
///     surface).
/// torsional_friction: mu_tau >= 0 of a soft contact, the largest torsion about n per
///     unit normal force (a length); only soft contacts have it.
/// friction_sides: this contact's own number of cone sides (3 to 4096), overriding the
///     grasp's.
/// tangent: the first tangent o_i (3 numbers); by default normalize(z x n), or x when n is
///     along z.
///
/// Each field is checked as the library checks a grasp file, and a bad one raises
/// ContactError (a GraspError; `.field` names the field, `.contact` is None) saying what
/// would be valid; a value of the wrong type (a str, a bool where a number goes) raises
/// GraspTypeError (also a TypeError). Vectors may be any sequence or numpy array of 3 real
/// numbers, in any layout.
#[pyclass(module = "graspforce", frozen)]
#[derive(Clone)]
pub struct Contact {
    pub(crate) spec: ContactSpec,
}

/// The most cone sides a contact may have: a cone of `n` sides has at least `n` generators
/// (a soft one more), and the offline phase takes at most `MAX_WRENCHES` primitive wrenches
/// in all. The bound also keeps every generator count far from overflowing.
pub(crate) const MAX_SIDES: usize = MAX_WRENCHES;

/// The model named by a Python value: None for "point", else a name a grasp file gives.
fn model_of(obj: Option<&Bound<'_, PyAny>>, input: &str) -> PyResult<ContactModel> {
    match obj.filter(|m| !m.is_none()) {
        None => Ok(ContactModel::Point),
        Some(m) => match m.cast::<PyString>() {
            Ok(name) => model_named(name.to_str()?, input),
            Err(_) => Err(error::on_field(
                type_error(model_message(&short_repr(m), input)),
                None,
                "model",
            )),
        },
    }
}

/// The name a grasp file gives a model, or a `GraspError` listing the valid names.
fn model_named(name: &str, input: &str) -> PyResult<ContactModel> {
    ContactModel::ALL
        .into_iter()
        .find(|m| m.name() == name)
        .ok_or_else(|| model_refused(&format!("{name:?}"), input))
}

fn model_refused(shown: &str, input: &str) -> PyErr {
    contact_error(model_message(shown, input), None, "model")
}

fn model_message(shown: &str, input: &str) -> String {
    format!("{input}: `model` is {shown}; choose \"point\", \"frictionless\" or \"soft\"")
}

fn approximation_named(name: &str) -> PyResult<ConeApproximation> {
    match name {
        "inscribed" => Ok(ConeApproximation::Inscribed),
        "circumscribed" => Ok(ConeApproximation::Circumscribed),
        other => Err(approximation_refused(&format!("{other:?}"))),
    }
}

fn approximation_refused(shown: &str) -> PyErr {
    field_error(approximation_message(shown), "cone_approximation")
}

fn approximation_message(shown: &str) -> String {
    format!(
        "Grasp: `cone_approximation` is {shown}; choose \"inscribed\" (generators on the exact \
         cones, the default) or \"circumscribed\" (around them)"
    )
}

/// The cone approximation named by a Python value: None for "inscribed".
fn approximation_of(obj: Option<&Bound<'_, PyAny>>) -> PyResult<ConeApproximation> {
    match obj.filter(|a| !a.is_none()) {
        None => Ok(ConeApproximation::Inscribed),
        Some(a) => match a.cast::<PyString>() {
            Ok(name) => approximation_named(name.to_str()?),
            Err(_) => Err(error::on_field(
                type_error(approximation_message(&short_repr(a))),
                None,
                "cone_approximation",
            )),
        },
    }
}

/// The words of a refused number of cone sides: what is valid, and why.
fn sides_problem(shown: &str) -> String {
    format!(
        "is {shown}; give an integer from 3 to {MAX_SIDES} (a cone of n sides has n primitive \
         wrenches or more, and the offline phase takes at most {MAX_WRENCHES})"
    )
}

/// A number of cone sides from Python: an integer from 0 to [`MAX_SIDES`] (the library
/// refuses fewer than 3 in its own words).
pub(crate) fn sides(obj: &Bound<'_, PyAny>, input: &str) -> PyResult<usize> {
    match obj.extract::<usize>() {
        Ok(n) if n <= MAX_SIDES && !is_bool(obj) => Ok(n),
        _ => Err(error::on_field(
            integer_refused(
                obj,
                format!(
                    "{input}: `friction_sides` {}",
                    sides_problem(&short_repr(obj))
                ),
            ),
            None,
            "friction_sides",
        )),
    }
}

/// A real number from Python (a bool is refused: `friction=True` is not a coefficient).
fn number(obj: &Bound<'_, PyAny>, input: &str, field: &str) -> PyResult<f64> {
    let not_one = if is_bool(obj) {
        " (a bool is not one)"
    } else {
        ""
    };
    match obj.extract::<f64>() {
        Ok(x) if not_one.is_empty() => Ok(x),
        _ => Err(error::on_field(
            type_error(format!(
                "{input}: `{field}` is {}; give a number{not_one}",
                short_repr(obj)
            )),
            None,
            field,
        )),
    }
}

impl Contact {
    /// Checks one contact as the library checks it in a grasp (its own fields only; the
    /// grasp's cone sides do not change them), in `Contact(...)`'s words.
    fn checked(spec: ContactSpec) -> PyResult<Contact> {
        let one = GraspSpec {
            friction_sides: 3,
            cone_approximation: ConeApproximation::Inscribed,
            contacts: vec![spec],
        };
        match graspforce::Grasp::from_spec(&one, "Contact") {
            Ok(_) => Ok(Contact {
                spec: one.contacts.into_iter().next().expect("one contact"),
            }),
            Err(graspforce::CoreError::Contact { field, problem, .. }) => Err(contact_error(
                format!("Contact: `{field}` {problem}"),
                None,
                field,
            )),
            Err(e) => Err(error::library(&e.into())),
        }
    }

    fn vec3_or_none(v: &Option<[f64; 3]>) -> Option<Vec<f64>> {
        v.map(|v| v.to_vec())
    }
}

#[pymethods]
impl Contact {
    #[new]
    #[pyo3(
        signature = (position, normal, *, friction = None, max_force, model = None, torsional_friction = None, friction_sides = None, tangent = None),
        text_signature = "(position, normal, *, friction=None, max_force, model=\"point\", torsional_friction=None, friction_sides=None, tangent=None)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        position: &Bound<'_, PyAny>,
        normal: &Bound<'_, PyAny>,
        friction: Option<&Bound<'_, PyAny>>,
        max_force: &Bound<'_, PyAny>,
        model: Option<&Bound<'_, PyAny>>,
        torsional_friction: Option<&Bound<'_, PyAny>>,
        friction_sides: Option<&Bound<'_, PyAny>>,
        tangent: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Contact> {
        guard(|| {
            let input = "Contact";
            let model = model_of(model, input)?;
            let vector = |obj: &Bound<'_, PyAny>, field: &str| {
                fixed::<3>(obj, &format!("Contact: `{field}`"), "[x, y, z]")
                    .map_err(|e| error::on_field(e, None, field))
            };
            let friction = match (friction.filter(|f| !f.is_none()), model) {
                (Some(f), _) => number(f, input, "friction")?,
                // As in a grasp file: only a frictionless contact goes without.
                (None, ContactModel::Frictionless) => 0.0,
                (None, model) => {
                    return Err(contact_error(
                        format!(
                            "Contact: `friction` is missing; a {} contact needs its friction \
                             coefficient (a number >= 0, such as friction=0.5), or set \
                             model=\"frictionless\"",
                            model.name()
                        ),
                        None,
                        "friction",
                    ));
                }
            };
            let spec = ContactSpec {
                model,
                position: vector(position, "position")?,
                normal: vector(normal, "normal")?,
                friction,
                max_force: number(max_force, input, "max_force")?,
                tangent: tangent
                    .filter(|t| !t.is_none())
                    .map(|t| vector(t, "tangent"))
                    .transpose()?,
                torsional_friction: torsional_friction
                    .filter(|t| !t.is_none())
                    .map(|t| number(t, input, "torsional_friction"))
                    .transpose()?,
                friction_sides: friction_sides
                    .filter(|n| !n.is_none())
                    .map(|n| sides(n, input))
                    .transpose()?,
            };
            Contact::checked(spec)
        })
    }

    /// r_i, the contact point in the object frame.
    #[getter]
    fn position(&self) -> Vec<f64> {
        self.spec.position.to_vec()
    }

    /// n_i, the inward normal as given (the grasp normalizes it).
    #[getter]
    fn normal(&self) -> Vec<f64> {
        self.spec.normal.to_vec()
    }

    /// mu_i, the Coulomb friction coefficient.
    #[getter]
    fn friction(&self) -> f64 {
        self.spec.friction
    }

    /// f_i^U, the force bound.
    #[getter]
    fn max_force(&self) -> f64 {
        self.spec.max_force
    }

    /// "point", "frictionless" or "soft".
    #[getter]
    fn model(&self) -> &'static str {
        self.spec.model.name()
    }

    /// mu_tau of a soft contact, None for the other models.
    #[getter]
    fn torsional_friction(&self) -> Option<f64> {
        self.spec.torsional_friction
    }

    /// This contact's own cone sides, or None (the grasp's).
    #[getter]
    fn friction_sides(&self) -> Option<usize> {
        self.spec.friction_sides
    }

    /// The first tangent o_i as given, or None (the default frame).
    #[getter]
    fn tangent(&self) -> Option<Vec<f64>> {
        Contact::vec3_or_none(&self.spec.tangent)
    }

    fn __repr__(&self) -> String {
        let s = &self.spec;
        let mut r = format!(
            "Contact(position={:?}, normal={:?}, friction={:?}, max_force={:?}",
            s.position, s.normal, s.friction, s.max_force
        );
        if s.model != ContactModel::Point {
            r.push_str(&format!(", model={:?}", s.model.name()));
        }
        if let Some(t) = s.torsional_friction {
            r.push_str(&format!(", torsional_friction={t:?}"));
        }
        if let Some(n) = s.friction_sides {
            r.push_str(&format!(", friction_sides={n}"));
        }
        if let Some(t) = s.tangent {
            r.push_str(&format!(", tangent={t:?}"));
        }
        r.push(')');
        r
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Contact>()
            .is_ok_and(|o| o.get().spec == self.spec)
    }

    /// Pickling: the fields as given.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let s = &slf.get().spec;
        let state = (
            s.position.to_vec(),
            s.normal.to_vec(),
            s.friction,
            s.max_force,
            s.model.name(),
            s.torsional_friction,
            s.friction_sides,
            Contact::vec3_or_none(&s.tangent),
        );
        crate::pickle::reduce::<Contact>(py, state)
    }

    /// Rebuilds a pickled contact (checked again).
    #[classmethod]
    #[allow(clippy::type_complexity)]
    fn _from_state(
        _cls: &Bound<'_, PyType>,
        state: (
            [f64; 3],
            [f64; 3],
            f64,
            f64,
            String,
            Option<f64>,
            Option<usize>,
            Option<[f64; 3]>,
        ),
    ) -> PyResult<Contact> {
        guard(|| {
            let (
                position,
                normal,
                friction,
                max_force,
                model,
                torsional_friction,
                friction_sides,
                tangent,
            ) = state;
            Contact::checked(ContactSpec {
                model: model_named(&model, "Contact")?,
                position,
                normal,
                friction,
                max_force,
                tangent,
                torsional_friction,
                friction_sides,
            })
        })
    }
}

/// A grasp: its contacts, the cone sides n of each linearized friction cone (eq. 5), and
/// whether the generators sit on the exact cones ("inscribed", the default: sigma is an
/// upper bound on the exact optimum) or around them ("circumscribed": a lower bound).
///
/// Grasp(contacts, friction_sides, cone_approximation="inscribed")
///
/// contacts: a sequence of Contact.
/// friction_sides: n, 3 to 4096, for every contact without its own.
/// cone_approximation: "inscribed" (also for None) or "circumscribed".
///
/// Grasp.load(path) reads a grasp file (TOML, or JSON when the name ends in .json); a file
/// with more than 4096 cone sides anywhere is refused as Grasp(...) refuses them.
/// Normals are normalized and tangent frames completed as the library does; a bad field
/// raises GraspError naming the contact (from 1) and the field.
#[pyclass(module = "graspforce", frozen)]
pub struct Grasp {
    pub(crate) grasp: graspforce::Grasp,
    /// The grasp file it was read from, named first in the messages of its build.
    pub(crate) origin: Option<String>,
}

impl Grasp {
    fn from_spec(spec: &GraspSpec, origin: &str) -> PyResult<graspforce::Grasp> {
        graspforce::Grasp::from_spec(spec, origin).map_err(|e| error::library(&e.into()))
    }

    /// A pickled grasp: validated as [`Grasp::from_spec`], its frames kept as they were.
    fn restore(
        spec: &GraspSpec,
        bitangents: &[[f64; 3]],
        origin: &str,
    ) -> PyResult<graspforce::Grasp> {
        graspforce::Grasp::restore(spec, bitangents, origin).map_err(|e| error::library(&e.into()))
    }
}

#[pymethods]
impl Grasp {
    #[new]
    #[pyo3(
        signature = (contacts, friction_sides, cone_approximation = None),
        text_signature = "(contacts, friction_sides, cone_approximation=\"inscribed\")"
    )]
    fn new(
        contacts: &Bound<'_, PyAny>,
        friction_sides: &Bound<'_, PyAny>,
        cone_approximation: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Grasp> {
        guard(|| {
            let mut specs = Vec::new();
            let items = contacts.try_iter().map_err(|_| {
                error::on_field(
                    type_error(format!(
                        "Grasp: `contacts` is {}; give a list of graspforce.Contact",
                        short_repr(contacts)
                    )),
                    None,
                    "contacts",
                )
            })?;
            for (i, item) in items.enumerate() {
                let item = item?;
                let c = item.cast::<Contact>().map_err(|_| {
                    error::on_field(
                        type_error(format!(
                            "Grasp: contact {} is {}, not a graspforce.Contact",
                            i + 1,
                            short_repr(&item)
                        )),
                        Some(i + 1),
                        "contacts",
                    )
                })?;
                specs.push(c.get().spec.clone());
            }
            if specs.is_empty() {
                return Err(field_error(
                    "Grasp: `contacts` is empty; give at least one graspforce.Contact",
                    "contacts",
                ));
            }
            let spec = GraspSpec {
                friction_sides: sides(friction_sides, "Grasp")?,
                cone_approximation: approximation_of(cone_approximation)?,
                contacts: specs,
            };
            Ok(Grasp {
                grasp: Grasp::from_spec(&spec, "Grasp")?,
                origin: None,
            })
        })
    }

    /// Reads a grasp file: JSON when the name ends in .json, TOML otherwise (the format of
    /// docs/file-formats.md). Raises GraspError (ContactError for a contact's field,
    /// with `.contact` from 1 and `.field`) naming the file, the contact and the field of
    /// anything invalid, and OSError (FileNotFoundError, PermissionError, ...) for a file
    /// that cannot be read.
    #[classmethod]
    fn load(_cls: &Bound<'_, PyType>, path: PathBuf) -> PyResult<Grasp> {
        guard(|| {
            let grasp = graspforce::Grasp::load(&path).map_err(|e| error::library(&e))?;
            Ok(Grasp {
                grasp,
                origin: Some(path.display().to_string()),
            })
        })
    }

    /// Parses a grasp file's text (TOML).
    #[classmethod]
    fn from_toml(_cls: &Bound<'_, PyType>, text: &str) -> PyResult<Grasp> {
        guard(|| {
            let grasp =
                graspforce::Grasp::from_toml_str(text, "<toml>").map_err(|e| error::library(&e))?;
            Ok(Grasp {
                grasp,
                origin: None,
            })
        })
    }

    /// Runs the offline phase (the polar polytope, its bases and force maps) and returns the
    /// Table. Raises NotForceClosureError when the grasp is not force-closure (with
    /// `.unresisted_wrench`, a wrench it cannot resist), DegenerateGraspError when it is too
    /// degenerate for double precision (with `.contacts`), BudgetError when its table would
    /// exceed max_memory bytes (an integer >= 0; None for the default, 4 GiB); all are
    /// GraspError. Other Python threads run meanwhile.
    #[pyo3(signature = (max_memory = None))]
    fn build(&self, py: Python<'_>, max_memory: Option<&Bound<'_, PyAny>>) -> PyResult<Table> {
        guard(|| {
            let options = arrays::build_options(max_memory)?;
            let grasp = &self.grasp;
            let built = py.detach(|| ForceTable::build_with(grasp, &options));
            match built {
                Ok(t) => Ok(Table::new(Arc::new(t))),
                Err(e) => Err(error::refused(self.origin.as_deref(), grasp, &e)),
            }
        })
    }

    /// The contacts, validated: unit normals, and each tangent explicit.
    #[getter]
    fn contacts(&self) -> Vec<Contact> {
        self.grasp
            .contacts()
            .iter()
            .map(|c| Contact { spec: c.to_spec() })
            .collect()
    }

    /// n, the cone sides of every contact without its own.
    #[getter]
    fn friction_sides(&self) -> usize {
        self.grasp.friction_sides()
    }

    /// "inscribed" or "circumscribed".
    #[getter]
    fn cone_approximation(&self) -> &'static str {
        self.grasp.cone_approximation().name()
    }

    /// The grasp file it was read from, or None.
    #[getter]
    fn path(&self) -> Option<String> {
        self.origin.clone()
    }

    /// The contact frames, shape (m, 3, 3): row 0 the unit normal n_i, row 1 the tangent
    /// o_i, row 2 t_i = n_i x o_i (local forces are [f_n, f_o, f_t] in this frame, eq. 1).
    #[getter]
    fn frames<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        let data: Vec<f64> = (self.grasp.contacts().iter())
            .flat_map(|c| {
                c.normal()
                    .into_iter()
                    .chain(c.tangent())
                    .chain(c.bitangent())
            })
            .collect();
        arrays::cube(py, data, (self.grasp.len(), 3, 3))
    }

    /// The number of generators (primitive wrenches) of each contact: n for a point contact,
    /// 1 for a frictionless one, (2L + 1) n + 2 for a soft one (L = max(1, n // 4)).
    #[getter]
    fn generators(&self) -> Vec<usize> {
        (0..self.grasp.len())
            .map(|i| self.grasp.generators_of(i))
            .collect()
    }

    /// The primitive wrenches w_k = [R s; r x R s + tau n] (eq. 9 with the torsion), contact
    /// by contact: a dict of numpy arrays `wrench` (K, 6), `contact` (K,) (0-based),
    /// `local` (K, 3) (s_k in (n, o, t)), `object` (K, 3), `torsion` (K,). A grasp of more
    /// than 4096 primitive wrenches (the most the offline phase takes) raises GraspError.
    fn primitive_wrenches<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        guard(|| {
            let k = self.grasp.wrench_count();
            if k > MAX_WRENCHES {
                return Err(grasp_error(format!(
                    "the grasp has {k} primitive wrenches, more than the {MAX_WRENCHES} the offline \
                 phase takes, and primitive_wrenches() lists only those of a grasp it takes; use \
                 fewer friction cone sides (`friction_sides`) or fewer contacts"
                )));
            }
            let pw = self.grasp.primitive_wrenches();
            let k = pw.len();
            let d = pyo3::types::PyDict::new(py);
            let flat3 = |v: &[[f64; 3]]| v.iter().flatten().copied().collect::<Vec<f64>>();
            d.set_item(
                "wrench",
                arrays::matrix(py, pw.wrench.iter().flatten().copied().collect(), k, 6),
            )?;
            d.set_item(
                "contact",
                PyArray1::from_vec(py, pw.contact.iter().map(|&c| c as i64).collect()),
            )?;
            d.set_item("local", arrays::matrix(py, flat3(&pw.local), k, 3))?;
            d.set_item("object", arrays::matrix(py, flat3(&pw.object), k, 3))?;
            d.set_item("torsion", PyArray1::from_vec(py, pw.torsion.clone()))?;
            Ok(d.into_any())
        })
    }

    /// m, the number of contacts.
    fn __len__(&self) -> usize {
        self.grasp.len()
    }

    fn __repr__(&self) -> String {
        let counts = self.grasp.model_counts();
        let models: Vec<String> = (ContactModel::ALL.iter().zip(counts))
            .filter(|(_, n)| *n > 0)
            .map(|(m, n)| format!("{n} {}", m.name()))
            .collect();
        let from = match &self.origin {
            Some(p) => format!(" from {p:?}"),
            None => String::new(),
        };
        format!(
            "<graspforce.Grasp{from}: {} contacts ({}), {} sides, {} primitive wrenches>",
            self.grasp.len(),
            models.join(", "),
            self.grasp.friction_sides(),
            self.grasp.wrench_count()
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Grasp>()
            .is_ok_and(|o| o.get().grasp == self.grasp)
    }

    /// Pickling: every validated number, so that the grasp comes back bit for bit.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let g = &slf.get().grasp;
        let contacts: Vec<_> = g
            .contacts()
            .iter()
            .map(|c| {
                (
                    c.model().name(),
                    c.position(),
                    c.normal(),
                    c.tangent(),
                    c.bitangent(),
                    c.friction(),
                    c.max_force(),
                    c.torsional_friction(),
                    c.friction_sides(),
                )
            })
            .collect();
        let state = (
            g.friction_sides(),
            g.cone_approximation().name(),
            contacts,
            slf.get().origin.clone(),
        );
        crate::pickle::reduce::<Grasp>(py, state)
    }

    /// Rebuilds a pickled grasp: validated again, then given its exact frames back.
    #[classmethod]
    #[allow(clippy::type_complexity)]
    fn _from_state(
        _cls: &Bound<'_, PyType>,
        state: (
            usize,
            String,
            Vec<(
                String,
                [f64; 3],
                [f64; 3],
                [f64; 3],
                [f64; 3],
                f64,
                f64,
                f64,
                Option<usize>,
            )>,
            Option<String>,
        ),
    ) -> PyResult<Grasp> {
        guard(|| {
            let (friction_sides, approximation, contacts, origin) = state;
            let mut specs = Vec::with_capacity(contacts.len());
            for (model, position, normal, tangent, _, friction, max_force, mu_tau, own) in &contacts
            {
                let model = model_named(model, "Grasp")?;
                specs.push(ContactSpec {
                    model,
                    position: *position,
                    normal: *normal,
                    friction: *friction,
                    max_force: *max_force,
                    tangent: Some(*tangent),
                    torsional_friction: (model == ContactModel::Soft).then_some(*mu_tau),
                    friction_sides: *own,
                });
            }
            let spec = GraspSpec {
                friction_sides,
                cone_approximation: approximation_named(&approximation)?,
                contacts: specs,
            };
            // Normalizing a unit vector again may move its last bit: the frames are restored as
            // they were, once they agree with the validated ones (to 1e-14).
            let bitangents: Vec<[f64; 3]> = contacts.iter().map(|c| c.4).collect();
            let grasp = Grasp::restore(&spec, &bitangents, "pickled Grasp")?;
            Ok(Grasp { grasp, origin })
        })
    }
}

/// A table's grasp as a Python `Grasp`.
pub fn of_table(table: &ForceTable) -> Grasp {
    Grasp {
        grasp: table.grasp().clone(),
        origin: None,
    }
}
