//! Contacts, grasps, tangent frames and primitive wrenches (paper Section II, eq. 1–9).
//!
//! This module knows nothing of polytopes: it turns a grasp description into the `K`
//! primitive wrenches `w_ij = G_i s_ij` that the offline phase works on, `K` the sum of the
//! contacts' generator counts (`m n` when every contact is a point contact with `n` sides).

use crate::error::{Error, Result};
use crate::linalg::{Vec6, cross3, dot3, norm3, normalize3, normalize3_safe, scale_to_unit_max};
#[cfg_attr(feature = "std", allow(unused_imports))] // std's own `f64` methods, when linked
use crate::math::Real;
use crate::text::{contacts_text, short_number};
use alloc::borrow::ToOwned;
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;
use serde::Serialize;

pub mod model;

pub use model::{ConeApproximation, ContactModel};

/// The most primitive wrenches `K` the offline phase takes (ten contacts with 64
/// sides are 640); more cone sides than this at one contact are refused as a grasp is
/// validated.
pub const MAX_WRENCHES: usize = 4096;

/// One contact as a grasp file describes it (TOML or JSON): plain data, the input of
/// [`Grasp::from_spec`], which validates it. It serializes in the grasp file's form; grasp
/// files are read by the std crate's strict reader (`GraspFile`), which has the one schema
/// that parses them.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct ContactSpec {
    /// The contact model (`point` when absent).
    #[serde(skip_serializing_if = "is_default")]
    pub model: ContactModel,
    /// Contact point `r_i` in the object frame.
    pub position: [f64; 3],
    /// Inward normal `n_i` (normalized on load; zero is an error).
    pub normal: [f64; 3],
    /// Coulomb friction coefficient `mu_i >= 0` (0, or absent from a file, for a
    /// frictionless contact).
    pub friction: f64,
    /// Force bound `f_i^U > 0`, the normal force that counts as one unit of sigma (eq. 3).
    pub max_force: f64,
    /// Optional first tangent `o_i`; projected onto the tangent plane and normalized.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tangent: Option<[f64; 3]>,
    /// Soft contacts only: `mu_tau >= 0`, the largest torsion about the normal per unit
    /// normal force (a length, in the position's units).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub torsional_friction: Option<f64>,
    /// This contact's own number of cone sides, overriding the grasp's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction_sides: Option<usize>,
}

fn is_default<T: Default + PartialEq>(x: &T) -> bool {
    *x == T::default()
}

/// A grasp as a grasp file describes it: the number of cone sides and the contacts. Plain
/// data, the input of [`Grasp::from_spec`]; it serializes in the grasp file's form (see
/// [`ContactSpec`]).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct GraspSpec {
    /// `n >= 3`, the sides of each linearized friction cone (eq. 5), for every contact
    /// without its own.
    pub friction_sides: usize,
    /// Generators on the exact cones (`inscribed`, the default) or around them.
    #[serde(skip_serializing_if = "is_default")]
    pub cone_approximation: ConeApproximation,
    /// The contacts, numbered from 1 in messages.
    pub contacts: Vec<ContactSpec>,
}

/// A validated contact with its orthonormal frame `{n_i, o_i, t_i}`, `n_i = o_i × t_i`.
///
/// Its fields are private: a contact comes from [`Grasp::from_spec`] (which validates a
/// [`ContactSpec`]) or [`Grasp::restore`], from a grasp file through the std crate's strict
/// reader, or from a table file through its loader, which validates what it decodes. The
/// accessors return numbers, models and 3-vectors by value.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    position: [f64; 3],
    normal: [f64; 3],
    tangent: [f64; 3],
    bitangent: [f64; 3],
    friction: f64,
    max_force: f64,
    model: ContactModel,
    torsional_friction: f64,
    friction_sides: Option<usize>,
}

impl Contact {
    /// Contact point `r_i` in the object frame.
    #[inline]
    pub fn position(&self) -> [f64; 3] {
        self.position
    }

    /// Unit inward normal `n_i`.
    #[inline]
    pub fn normal(&self) -> [f64; 3] {
        self.normal
    }

    /// Unit tangent `o_i`.
    #[inline]
    pub fn tangent(&self) -> [f64; 3] {
        self.tangent
    }

    /// Unit tangent `t_i = n_i × o_i`.
    #[inline]
    pub fn bitangent(&self) -> [f64; 3] {
        self.bitangent
    }

    /// The Coulomb friction coefficient `mu_i >= 0` (eq. 2).
    #[inline]
    pub fn friction(&self) -> f64 {
        self.friction
    }

    /// The force bound `f_i^U > 0`, the normal force that counts as one unit of sigma
    /// (eq. 3).
    #[inline]
    pub fn max_force(&self) -> f64 {
        self.max_force
    }

    /// The contact model.
    #[inline]
    pub fn model(&self) -> ContactModel {
        self.model
    }

    /// `mu_tau` of a soft contact, the largest torsion about the normal per unit normal
    /// force (0 for the other models).
    #[inline]
    pub fn torsional_friction(&self) -> f64 {
        self.torsional_friction
    }

    /// This contact's own number of cone sides `n` (eq. 5), if it has one.
    #[inline]
    pub fn friction_sides(&self) -> Option<usize> {
        self.friction_sides
    }

    /// This contact, just validated, with the frame `{n, o, t}` it was stored with (in a
    /// table file, a pickle) kept bit for bit: accepted when each stored vector lies within
    /// 1e-14 of the validated one in every component (validating a validated frame again
    /// moves it by a last bit at most), so that what was written out reads back equal.
    pub(crate) fn with_stored_frame(
        self,
        frame: [[f64; 3]; 3],
        number: usize,
        origin: &str,
    ) -> Result<Contact> {
        let own = [self.normal, self.tangent, self.bitangent];
        for ((field, stored), own) in ["normal", "tangent", "bitangent"]
            .into_iter()
            .zip(&frame)
            .zip(&own)
        {
            if !stored
                .iter()
                .zip(own)
                .all(|(x, y)| (x - y).abs() <= STORED_FRAME)
            {
                return Err(Error::Contact {
                    origin: origin.to_owned(),
                    contact: number,
                    field,
                    problem: format!(
                        "is {stored:?}, but validating the contact gives {own:?}: a stored \
                         frame must be the validated one to {STORED_FRAME:e} (unit vectors, \
                         orthonormal, t = n × o); write it again from a valid grasp"
                    ),
                });
            }
        }
        let [normal, tangent, bitangent] = frame;
        Ok(Contact {
            normal,
            tangent,
            bitangent,
            ..self
        })
    }
}

/// How far a stored frame may lie from the one validating its contact again gives.
const STORED_FRAME: f64 = 1e-14;

impl Contact {
    /// A local force `[f_n, f_o, f_t]` (eq. 1) expressed in the object frame.
    #[inline]
    pub fn to_object(&self, f: &[f64; 3]) -> [f64; 3] {
        let (n, o, t) = (&self.normal, &self.tangent, &self.bitangent);
        [
            n[0] * f[0] + o[0] * f[1] + t[0] * f[2],
            n[1] * f[0] + o[1] * f[1] + t[1] * f[2],
            n[2] * f[0] + o[2] * f[1] + t[2] * f[2],
        ]
    }

    /// The wrench of an object-frame force and a torsion `tau` about the normal applied at
    /// this contact: `G_i f` (Section II) plus `[0; tau n]`.
    #[inline]
    pub fn wrench_with_torsion(&self, f_object: &[f64; 3], tau: f64) -> Vec6 {
        let mut w = self.wrench_of(f_object);
        for a in 0..3 {
            w[3 + a] += tau * self.normal[a];
        }
        w
    }

    /// The wrench `G_i f` (Section II) of an object-frame force applied at this contact.
    #[inline]
    pub fn wrench_of(&self, f_object: &[f64; 3]) -> Vec6 {
        let tau = cross3(&self.position, f_object);
        [
            f_object[0],
            f_object[1],
            f_object[2],
            tau[0],
            tau[1],
            tau[2],
        ]
    }
}

/// A validated grasp: its contacts, the number of cone sides `n` (eq. 5) and the cone
/// approximation.
///
/// Its fields are private, so that nothing changes a grasp once validated: a grasp comes
/// from [`Grasp::from_spec`] (or [`Grasp::restore`]), from a grasp file through the std
/// crate's strict reader, or from a table file through its loader. To change one, change its [`Grasp::to_spec`] and
/// validate that again ([`Grasp::with_sides`] and [`Grasp::with_approximation`] do it for
/// the cone sides and the approximation).
///
/// A contact's fields cannot be written:
///
/// ```compile_fail,E0616
/// use graspforce_core::grasp::{ContactSpec, Grasp, GraspSpec};
///
/// let spec = GraspSpec {
///     friction_sides: 4,
///     contacts: vec![ContactSpec {
///         position: [0.0, 0.0, 1.0],
///         normal: [0.0, 0.0, -1.0],
///         friction: 0.5,
///         max_force: 10.0,
///         ..ContactSpec::default()
///     }],
///     ..GraspSpec::default()
/// };
/// let mut grasp = Grasp::from_spec(&spec, "one contact").unwrap();
/// grasp.contacts[0].normal = [0.0; 3];
/// ```
///
/// They are read through accessors:
///
/// ```
/// use graspforce_core::grasp::{ContactSpec, Grasp, GraspSpec};
///
/// let spec = GraspSpec {
///     friction_sides: 4,
///     contacts: vec![ContactSpec {
///         position: [0.0, 0.0, 1.0],
///         normal: [0.0, 0.0, -2.0],
///         friction: 0.5,
///         max_force: 10.0,
///         ..ContactSpec::default()
///     }],
///     ..GraspSpec::default()
/// };
/// let grasp = Grasp::from_spec(&spec, "one contact")?;
/// assert_eq!(grasp.contacts()[0].normal(), [0.0, 0.0, -1.0]); // normalized
/// assert_eq!(grasp.friction_sides(), 4);
/// # Ok::<(), graspforce_core::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Grasp {
    contacts: Vec<Contact>,
    friction_sides: usize,
    cone_approximation: ConeApproximation,
}

/// The `K` primitive wrenches of a grasp, contact by contact in file order, each contact's
/// generators in the order of [`model::generators`] (for a point contact with `n` sides,
/// `k = first_i + (j - 1)` for cone edge `j = 1..=n`, paper Section III-B).
#[derive(Debug, Clone, PartialEq)]
pub struct PrimitiveWrenches {
    /// `w_k = G_i s_ij` (eq. 9), in the user's units.
    pub wrench: Vec<Vec6>,
    /// The contact `i` (0-based) each wrench belongs to.
    pub contact: Vec<u32>,
    /// `s_ij` in the contact's local frame `(n, o, t)` (eq. 5).
    pub local: Vec<[f64; 3]>,
    /// `s_ij` in the object frame.
    pub object: Vec<[f64; 3]>,
    /// The torsion about the normal of each generator (nonzero for soft contacts only).
    pub torsion: Vec<f64>,
    /// Where each contact's wrenches start, and `K` last (`m + 1` entries).
    pub first: Vec<u32>,
}

impl PrimitiveWrenches {
    /// `K`.
    pub fn len(&self) -> usize {
        self.wrench.len()
    }

    /// True when there are no wrenches.
    pub fn is_empty(&self) -> bool {
        self.wrench.is_empty()
    }

    /// The indices of contact `i`'s wrenches.
    pub fn of_contact(&self, i: usize) -> core::ops::Range<usize> {
        self.first[i] as usize..self.first[i + 1] as usize
    }
}

const PARALLEL_TOL: f64 = 1e-9;

/// Default first tangent: `o = normalize(z × n)`, or `x` when `n ∥ z`.
pub fn default_tangent(normal: &[f64; 3]) -> [f64; 3] {
    let zxn = cross3(&[0.0, 0.0, 1.0], normal);
    if norm3(&zxn) <= PARALLEL_TOL {
        [1.0, 0.0, 0.0]
    } else {
        normalize3(&zxn)
    }
}

impl Grasp {
    /// The contacts `i = 1..=m`, in file order.
    #[inline]
    pub fn contacts(&self) -> &[Contact] {
        &self.contacts
    }

    /// `n >= 3`, the sides of each linearized friction cone (eq. 5) of a contact without
    /// its own ([`Grasp::sides_of`] gives each contact's).
    #[inline]
    pub fn friction_sides(&self) -> usize {
        self.friction_sides
    }

    /// Generators on the exact cones or around them.
    #[inline]
    pub fn cone_approximation(&self) -> ConeApproximation {
        self.cone_approximation
    }

    /// A grasp written out before (a pickle) and read back, its contacts' frames kept bit
    /// for bit: `spec` as [`Grasp::to_spec`] gives it (each tangent `o_i` explicit) and
    /// each contact's bitangent `t_i`. Validated as [`Grasp::from_spec`] validates `spec`;
    /// each stored frame `{n_i, o_i, t_i}` must then be the validated one to 1e-14 (a
    /// validated frame validated again moves by a last bit at most), and is kept as
    /// stored, so that the grasp read back equals the one written.
    pub fn restore(spec: &GraspSpec, bitangents: &[[f64; 3]], origin: &str) -> Result<Grasp> {
        if bitangents.len() != spec.contacts.len() {
            return Err(Error::Field {
                origin: origin.to_owned(),
                field: "contacts",
                problem: format!(
                    "are {}, but {} bitangents are given; give one for each contact",
                    spec.contacts.len(),
                    bitangents.len()
                ),
            });
        }
        let mut grasp = Grasp::from_spec(spec, origin)?;
        let stored = spec.contacts.iter().zip(bitangents);
        for (i, (c, (s, t))) in grasp.contacts.iter_mut().zip(stored).enumerate() {
            let frame = [s.normal, s.tangent.unwrap_or(c.tangent), *t];
            *c = c.clone().with_stored_frame(frame, i + 1, origin)?;
        }
        Ok(grasp)
    }

    /// A grasp of contacts as they are, for the table loader, which has checked them.
    pub(crate) fn from_checked(
        contacts: Vec<Contact>,
        friction_sides: usize,
        cone_approximation: ConeApproximation,
    ) -> Grasp {
        Grasp {
            contacts,
            friction_sides,
            cone_approximation,
        }
    }

    /// Validates a specification: finite numbers, nonzero normals, `mu >= 0`, `f^U > 0`,
    /// `3 <= n <= 4096`, tangents not parallel to their normals, each model's own fields,
    /// and scales whose squares stay in `f64`'s range ([`LARGEST_WRENCH`],
    /// [`SMALLEST_SCALE`]).
    pub fn from_spec(spec: &GraspSpec, origin: &str) -> Result<Grasp> {
        if let Some(problem) = sides_problem(spec.friction_sides) {
            return Err(Error::Field {
                origin: origin.to_owned(),
                field: "friction_sides",
                problem,
            });
        }
        if spec.contacts.is_empty() {
            return Err(Error::Field {
                origin: origin.to_owned(),
                field: "contacts",
                problem: "is empty; give at least one [[contacts]] table".to_owned(),
            });
        }
        let contacts = spec
            .contacts
            .iter()
            .enumerate()
            .map(|(i, c)| validate_contact(c, i + 1, origin))
            .collect::<Result<Vec<_>>>()?;
        let reach = contacts
            .iter()
            .flat_map(|c| c.position)
            .fold(0.0f64, |m, x| m.max(x.abs()));
        if reach > 0.0 && reach < SMALLEST_SCALE {
            return Err(Error::Field {
                origin: origin.to_owned(),
                field: "contacts",
                problem: format!(
                    "all lie within {} of the origin, too small for f64 arithmetic: graspforce \
                     takes a farthest contact from {SMALLEST_SCALE:e}, so that squared moments \
                     stay in range; express the grasp in other units (for example metres as \
                     micrometres)",
                    short_number(reach)
                ),
            });
        }
        Ok(Grasp {
            contacts,
            friction_sides: spec.friction_sides,
            cone_approximation: spec.cone_approximation,
        })
    }

    /// The specification this grasp would be written as (normals normalized, frames explicit).
    pub fn to_spec(&self) -> GraspSpec {
        GraspSpec {
            friction_sides: self.friction_sides,
            cone_approximation: self.cone_approximation,
            contacts: self.contacts.iter().map(Contact::to_spec).collect(),
        }
    }

    /// `ρ`, the largest distance of a contact from the object origin (1 when every contact
    /// sits there): the length that divides moments in the Ferrari–Canny norm of
    /// `Quality` (the std crate's).
    pub fn torque_scale(&self) -> f64 {
        let rho = self
            .contacts
            .iter()
            .map(|c| norm3(&c.position))
            .fold(0.0f64, f64::max);
        if rho > 0.0 { rho } else { 1.0 }
    }

    /// The same grasp with `friction_sides` cone sides at every contact (each contact's own
    /// number dropped).
    pub fn with_sides(&self, friction_sides: usize) -> Grasp {
        let mut g = self.clone();
        g.friction_sides = friction_sides;
        for c in &mut g.contacts {
            c.friction_sides = None;
        }
        g
    }

    /// The same grasp with another cone approximation.
    pub fn with_approximation(&self, cone_approximation: ConeApproximation) -> Grasp {
        let mut g = self.clone();
        g.cone_approximation = cone_approximation;
        g
    }

    /// The cone sides of contact `i`: its own, or the grasp's.
    pub fn sides_of(&self, i: usize) -> usize {
        self.contacts[i]
            .friction_sides
            .unwrap_or(self.friction_sides)
    }

    /// The factor on contact `i`'s friction (and torsional friction) that its generators
    /// use: 1 when inscribed, [`model::circumscribed_factor`] when circumscribed.
    pub fn scale_of(&self, i: usize) -> f64 {
        let c = &self.contacts[i];
        match self.cone_approximation {
            ConeApproximation::Inscribed => 1.0,
            ConeApproximation::Circumscribed => model::circumscribed_factor(
                c.model,
                c.friction,
                c.torsional_friction,
                self.sides_of(i),
            ),
        }
    }

    /// How far contact `i`'s local force `f` and torsion `tau` lie outside the set its
    /// generators span, in force units (0 inside): for a point or frictionless contact the
    /// linearized cone itself (eq. 5), and no torsion; for a soft contact its elliptic
    /// limit surface (scaled as the generators are), which contains the generators' hull.
    pub fn violation(&self, i: usize, f: &[f64; 3], tau: f64) -> f64 {
        let c = &self.contacts[i];
        let mu = c.friction * self.scale_of(i);
        match c.model {
            ContactModel::Soft if c.torsional_friction > 0.0 => {
                model::limit_surface_violation(mu, c.torsional_friction * self.scale_of(i), f, tau)
            }
            ContactModel::Frictionless => crate::cone::violation(0.0, 3, f).max(tau.abs()),
            _ => crate::cone::violation(mu, self.sides_of(i), f).max(tau.abs()),
        }
    }

    /// The number of generators (primitive wrenches) of contact `i`.
    pub fn generators_of(&self, i: usize) -> usize {
        let c = &self.contacts[i];
        model::generator_count(c.model, c.friction, c.torsional_friction, self.sides_of(i))
    }

    /// `K`, the number of primitive wrenches, without forming them (saturating).
    pub fn wrench_count(&self) -> usize {
        (0..self.len()).fold(0usize, |k, i| k.saturating_add(self.generators_of(i)))
    }

    /// How many contacts have each model, in [`ContactModel::ALL`]'s order.
    pub fn model_counts(&self) -> [usize; 3] {
        let mut n = [0; 3];
        for c in &self.contacts {
            n[c.model as usize] += 1;
        }
        n
    }

    /// For a grasp refused as not force-closure: which of its contacts are frictionless,
    /// and what would resist more (`None` when none is).
    pub fn frictionless_hint(&self) -> Option<String> {
        let frictionless: Vec<usize> = (self.contacts.iter().enumerate())
            .filter(|(_, c)| c.model == ContactModel::Frictionless)
            .map(|(i, _)| i + 1)
            .collect();
        (!frictionless.is_empty()).then(|| {
            format!(
                "{} {} frictionless (each pushes along its normal only), a contact with \
                 friction (model = \"point\" or \"soft\") resists more",
                contacts_text(&frictionless),
                if frictionless.len() == 1 { "is" } else { "are" }
            )
        })
    }

    /// True when every contact is a point contact (the paper's grasps).
    pub fn all_point(&self) -> bool {
        self.contacts.iter().all(|c| c.model == ContactModel::Point)
    }

    /// `m`.
    pub fn len(&self) -> usize {
        self.contacts.len()
    }

    /// True when there are no contacts (a validated grasp always has some).
    pub fn is_empty(&self) -> bool {
        self.contacts.is_empty()
    }

    /// The primitive wrenches `w_ij = G_i s_ij` (eq. 9), with a soft contact's torsion:
    /// `[R s; r × (R s) + tau n]`.
    pub fn primitive_wrenches(&self) -> PrimitiveWrenches {
        let k = self.wrench_count();
        let mut out = PrimitiveWrenches {
            wrench: Vec::with_capacity(k),
            contact: Vec::with_capacity(k),
            local: Vec::with_capacity(k),
            object: Vec::with_capacity(k),
            torsion: Vec::with_capacity(k),
            first: Vec::with_capacity(self.len() + 1),
        };
        for (i, c) in self.contacts.iter().enumerate() {
            out.first.push(out.wrench.len() as u32);
            let (n, scale) = (self.sides_of(i), self.scale_of(i));
            model::generators(
                c.model,
                c.friction,
                c.torsional_friction,
                c.max_force,
                n,
                scale,
                &mut |(s, tau)| {
                    let e = c.to_object(&s);
                    out.wrench.push(c.wrench_with_torsion(&e, tau));
                    out.contact.push(i as u32);
                    out.local.push(s);
                    out.object.push(e);
                    out.torsion.push(tau);
                },
            );
        }
        out.first.push(out.wrench.len() as u32);
        out
    }
}

/// The weight `f_ref / f_i^U` of each primitive wrench of contact `i` for the whitening
/// (eq. 9 scaled back to unit force bounds), `f_ref` the geometric mean of the bounds: the
/// cone of the wrenches, and so force closure, does not depend on force bounds.
pub fn whitening_weights(grasp: &Grasp, pw: &PrimitiveWrenches) -> Vec<f64> {
    let m = grasp.len().max(1) as f64;
    let log_mean = grasp.contacts.iter().map(|c| c.max_force.ln()).sum::<f64>() / m;
    pw.contact
        .iter()
        .map(|&c| (log_mean - grasp.contacts[c as usize].max_force.ln()).exp())
        .collect()
}

/// Validates contact `number` (1-based) of a specification read from `origin`: finite
/// numbers, a nonzero normal, `mu >= 0`, `f^U > 0`, a tangent not parallel to the normal,
/// the model's own fields, and scales whose squares stay in `f64`'s range.
pub fn validate_contact(c: &ContactSpec, number: usize, origin: &str) -> Result<Contact> {
    let err = |field: &'static str, problem: String| Error::Contact {
        origin: origin.to_owned(),
        contact: number,
        field,
        problem,
    };
    let finite3 = |field: &'static str, v: &[f64; 3]| {
        if v.iter().all(|x| x.is_finite()) {
            Ok(())
        } else {
            Err(err(
                field,
                format!("is {v:?}; every component must be a finite number"),
            ))
        }
    };
    finite3("position", &c.position)?;
    finite3("normal", &c.normal)?;
    let torsional_friction = validate_model(c, &err)?;
    if !c.friction.is_finite() || c.friction < 0.0 {
        return Err(err(
            "friction",
            format!(
                "is {}; the friction coefficient must be a finite number >= 0",
                short_number(c.friction)
            ),
        ));
    }
    if !c.max_force.is_finite() || c.max_force <= 0.0 {
        return Err(err(
            "max_force",
            format!(
                "is {}; the force bound must be a finite number > 0",
                short_number(c.max_force)
            ),
        ));
    }
    // Any finite nonzero normal is a direction, however large or small its components:
    // normalized by its largest component first, so that nothing overflows or underflows.
    let Some(normal) = normalize3_safe(&c.normal) else {
        return Err(err(
            "normal",
            format!("is {:?}, zero; give a nonzero inward normal", c.normal),
        ));
    };
    let tangent = match &c.tangent {
        None => default_tangent(&normal),
        Some(t) => {
            finite3("tangent", t)?;
            let parallel = || {
                err(
                    "tangent",
                    format!(
                        "is {t:?}, parallel to the normal (or zero); give a direction in the \
                         contact's tangent plane, or leave it out for the default"
                    ),
                )
            };
            // Scaled to a largest component of 1 first, as the normal.
            let t = scale_to_unit_max(t).ok_or_else(parallel)?;
            let tn = dot3(&t, &normal);
            let proj = [
                t[0] - tn * normal[0],
                t[1] - tn * normal[1],
                t[2] - tn * normal[2],
            ];
            if norm3(&proj) <= PARALLEL_TOL * norm3(&t) {
                return Err(parallel());
            }
            normalize3(&proj)
        }
    };
    let bitangent = cross3(&normal, &tangent);
    let contact = Contact {
        position: c.position,
        normal,
        tangent,
        bitangent,
        friction: c.friction,
        max_force: c.max_force,
        model: c.model,
        torsional_friction,
        friction_sides: c.friction_sides,
    };
    check_wrench_scale(&contact, &err)?;
    Ok(contact)
}

impl Contact {
    /// The specification this contact would be written as (its frame explicit).
    pub fn to_spec(&self) -> ContactSpec {
        ContactSpec {
            model: self.model,
            position: self.position,
            normal: self.normal,
            friction: self.friction,
            max_force: self.max_force,
            tangent: Some(self.tangent),
            torsional_friction: (self.model == ContactModel::Soft)
                .then_some(self.torsional_friction),
            friction_sides: self.friction_sides,
        }
    }
}

/// What is wrong with `n` cone sides: fewer than 3, or more than
/// [`MAX_WRENCHES`], the most primitive wrenches a build takes (a contact with more could
/// never be built).
fn sides_problem(n: usize) -> Option<String> {
    let max = MAX_WRENCHES;
    if n < 3 {
        Some(format!(
            "is {n}; a linearized friction cone needs at least 3 sides (give from 3 to {max})"
        ))
    } else if n > max {
        Some(format!(
            "is {n}; a contact with more than {max} sides has more primitive wrenches than \
             the offline phase takes (give from 3 to {max})"
        ))
    } else {
        None
    }
}

/// The fields each model has: `torsional_friction` for soft contacts alone (required, a
/// finite number >= 0), no friction and no cone sides for a frictionless one, at least 3
/// sides wherever a contact gives its own. Returns `mu_tau` (0 unless soft).
fn validate_model(c: &ContactSpec, err: &dyn Fn(&'static str, String) -> Error) -> Result<f64> {
    if let Some(n) = c.friction_sides {
        if c.model == ContactModel::Frictionless {
            return Err(err(
                "friction_sides",
                format!(
                    "is {n}, but a frictionless contact has no friction cone (one force along \
                     its normal); remove it, or use model = \"point\" with friction"
                ),
            ));
        }
        if let Some(problem) = sides_problem(n) {
            return Err(err("friction_sides", problem));
        }
    }
    match c.model {
        ContactModel::Soft => {
            let Some(mu_tau) = c.torsional_friction else {
                return Err(err(
                    "torsional_friction",
                    "is missing; a soft contact needs `torsional_friction`, the largest \
                     torsion about its normal per unit normal force (a length, such as 0.005 \
                     for a 5 mm fingertip patch in metres)"
                        .to_owned(),
                ));
            };
            if !mu_tau.is_finite() || mu_tau < 0.0 {
                return Err(err(
                    "torsional_friction",
                    format!(
                        "is {}; it must be a finite number >= 0",
                        short_number(mu_tau)
                    ),
                ));
            }
            Ok(mu_tau)
        }
        model => {
            if let Some(mu_tau) = c.torsional_friction {
                return Err(err(
                    "torsional_friction",
                    format!(
                        "is {mu_tau}, but only a soft contact resists torsion; set model = \
                         \"soft\" on this contact, or remove the field (it is a {} contact)",
                        model.name()
                    ),
                ));
            }
            if model == ContactModel::Frictionless && c.friction != 0.0 {
                return Err(err(
                    "friction",
                    format!(
                        "is {}, but a frictionless contact has none; remove it (or set it to \
                         0), or use model = \"point\" for a contact with friction",
                        c.friction
                    ),
                ));
            }
            Ok(0.0)
        }
    }
}

/// The largest cone edge `f^U (1 + mu)` and moment `|r| f^U (1 + mu)` of a primitive wrench
/// (eq. 9) that the offline phase takes: its norms and the whitening's covariance square
/// wrench components, which stay within `f64`'s normal range (below 1e200) this way.
pub const LARGEST_WRENCH: f64 = 1e100;

/// The smallest force bound `f^U`, and the smallest distance of the farthest contact from
/// the origin (unless every contact sits there), that the offline phase takes: the squares
/// of forces and moments stay above 1e-200, far from `f64`'s underflow.
pub const SMALLEST_SCALE: f64 = 1e-50;

/// Refuses a contact whose primitive wrenches (eq. 9) have components whose squares leave
/// `f64`'s normal range: a cone edge `f^U (n + mu (cos o + sin t))` of length up to
/// `f^U (1 + mu)`, or its moment `r × f`, past [`LARGEST_WRENCH`]; a force bound below
/// [`SMALLEST_SCALE`].
fn check_wrench_scale(c: &Contact, err: &dyn Fn(&'static str, String) -> Error) -> Result<()> {
    if c.max_force < SMALLEST_SCALE {
        return Err(err(
            "max_force",
            format!(
                "is {}, too small for f64 arithmetic: graspforce takes force bounds from \
                 {SMALLEST_SCALE:e}, so that squared forces stay in range; express the grasp \
                 in other units (for example newtons as micronewtons)",
                short_number(c.max_force)
            ),
        ));
    }
    let edge = c.max_force * (1.0 + c.friction);
    // Written so that NaN is refused too.
    if edge.is_nan() || edge > LARGEST_WRENCH {
        let field = if c.friction > c.max_force {
            "friction"
        } else {
            "max_force"
        };
        return Err(err(
            field,
            format!(
                "makes cone edges of length f^U (1 + mu) = {edge:e} (friction {}, max_force \
                 {}), too large for f64 arithmetic: graspforce takes at most \
                 {LARGEST_WRENCH:e}, so that squared wrenches stay in range; express the grasp \
                 in other units",
                short_number(c.friction),
                short_number(c.max_force),
            ),
        ));
    }
    let r = c.position.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let torsion = c.torsional_friction * c.max_force;
    let moment = r * edge + torsion;
    if moment.is_nan() || moment > LARGEST_WRENCH {
        // The torsion about the normal (a soft contact's mu_tau f^U) when it is the larger
        // part of the moment.
        if torsion.is_nan() || torsion > r * edge {
            return Err(err(
                "torsional_friction",
                format!(
                    "is {}: with max_force {} its torsion mu_tau f^U reaches {torsion:e}, too \
                     large for f64 arithmetic: graspforce takes at most {LARGEST_WRENCH:e}, so \
                     that squared wrenches stay in range; express the grasp in other units",
                    short_number(c.torsional_friction),
                    short_number(c.max_force),
                ),
            ));
        }
        return Err(err(
            "position",
            format!(
                "is {:?}: with max_force {} its moments r × f reach {moment:e}, too large for \
                 f64 arithmetic: graspforce takes at most {LARGEST_WRENCH:e}, so that squared \
                 wrenches stay in range; express the grasp in other units (for example \
                 millimetres as metres, or newtons as kilonewtons)",
                c.position,
                short_number(c.max_force),
            ),
        ));
    }
    Ok(())
}
