//! The loader's checks of the decoded contacts, field by field, before they become
//! [`Contact`]s: finite numbers, a unit normal and tangent with `t = n × o` (an
//! orthonormal right-handed frame, Section II), `mu >= 0`, `f^U > 0`, each model's own
//! fields, cone sides in range; then each must be what validating its own numbers as a
//! grasp file gives, its frame to 1e-14. The decoded values are kept as stored (never renormalized), so that a
//! loaded table answers as the built one did, bit for bit.

use super::WireContact;
use crate::grasp::{Contact, ContactModel, ContactSpec, MAX_WRENCHES, validate_contact};
use crate::linalg::{cross3, dot3};
#[cfg_attr(feature = "std", allow(unused_imports))] // std's own `f64` methods, when linked
use crate::math::Real;
use crate::text::short_number;
use alloc::format;
use alloc::string::String;
use alloc::vec::Vec;

/// How far from 1 the length of a frame vector, and from 0 the product of two, may be.
/// A built table's frames sit near 1e-16; the check against the frame that validating the
/// contact again gives (1e-14, `Contact::with_stored_frame`) is the finer one.
const FRAME: f64 = 1e-9;

/// The contacts of a decoded table, each checked. The error names the contact (1-based) and the field, and says what is valid.
pub(super) fn checked(wire: &[WireContact]) -> Result<Vec<Contact>, String> {
    wire.iter()
        .enumerate()
        .map(|(i, c)| {
            let number = i + 1;
            check_fields(c)
                .map_err(|(field, problem)| format!("contact {number}: `{field}` {problem}"))?;
            // What a grasp file of its numbers gives, with the stored frame kept: its frame
            // to 1e-14, and wrenches whose squares stay in `f64`'s range.
            let spec = ContactSpec {
                model: c.model,
                position: c.position,
                normal: c.normal,
                friction: c.friction,
                max_force: c.max_force,
                tangent: Some(c.tangent),
                torsional_friction: (c.model == ContactModel::Soft).then_some(c.torsional_friction),
                friction_sides: c.friction_sides,
            };
            validate_contact(&spec, number, "the table")
                .and_then(|again| {
                    again.with_stored_frame([c.normal, c.tangent, c.bitangent], number, "the table")
                })
                .map_err(|e| format!("contact {number}: {e}"))
        })
        .collect()
}

/// What is wrong with one field of a decoded contact: the field and the problem.
type FieldProblem = (&'static str, String);

fn check_fields(c: &WireContact) -> Result<(), FieldProblem> {
    for (field, v) in [
        ("position", &c.position),
        ("normal", &c.normal),
        ("tangent", &c.tangent),
        ("bitangent", &c.bitangent),
    ] {
        if !v.iter().all(|x| x.is_finite()) {
            return Err((
                field,
                format!("is {v:?}; every component must be a finite number"),
            ));
        }
    }
    let at_least = |field: &'static str, x: f64, zero_ok: bool| {
        let ok = x.is_finite() && (x > 0.0 || (zero_ok && x == 0.0));
        match ok {
            true => Ok(()),
            false => Err((
                field,
                format!(
                    "is {}; it must be a finite number {}",
                    short_number(x),
                    if zero_ok { ">= 0" } else { "> 0" }
                ),
            )),
        }
    };
    at_least("friction", c.friction, true)?;
    at_least("max_force", c.max_force, false)?;
    at_least("torsional_friction", c.torsional_friction, true)?;
    check_model(c)?;
    check_frame(c)
}

/// Each model's own fields: a torsional friction on soft contacts alone (0 on the
/// others), no friction and no cone sides on a frictionless one, from 3 to
/// [`MAX_WRENCHES`] sides wherever a contact has its own.
fn check_model(c: &WireContact) -> Result<(), FieldProblem> {
    let model = c.model.name();
    if c.model != ContactModel::Soft && c.torsional_friction != 0.0 {
        return Err((
            "torsional_friction",
            format!(
                "is {}, but this is a {model} contact: only a soft contact resists torsion (0 \
                 for the others)",
                short_number(c.torsional_friction)
            ),
        ));
    }
    if c.model == ContactModel::Frictionless && c.friction != 0.0 {
        return Err((
            "friction",
            format!(
                "is {}, but a frictionless contact has none (0)",
                short_number(c.friction)
            ),
        ));
    }
    match c.friction_sides {
        Some(n) if c.model == ContactModel::Frictionless => Err((
            "friction_sides",
            format!("is {n}, but a frictionless contact has no friction cone (none)"),
        )),
        Some(n) if !(3..=MAX_WRENCHES).contains(&n) => Err((
            "friction_sides",
            format!("is {n}; a contact's own cone sides are from 3 to {MAX_WRENCHES}"),
        )),
        _ => Ok(()),
    }
}

/// The frame `{n, o, t}`: unit normal and tangent, perpendicular, and `t = n × o` (so unit
/// and right-handed), each to [`FRAME`].
fn check_frame(c: &WireContact) -> Result<(), FieldProblem> {
    for (field, v) in [("normal", &c.normal), ("tangent", &c.tangent)] {
        let length = dot3(v, v).sqrt();
        // The components are finite (checked first): the length is a number, perhaps infinite.
        if (length - 1.0).abs() > FRAME {
            return Err((
                field,
                format!(
                    "is {v:?}, of length {}; a contact frame's vectors are unit vectors (to \
                     {FRAME:e})",
                    short_number(length)
                ),
            ));
        }
    }
    let no = dot3(&c.normal, &c.tangent);
    if no.abs() > FRAME {
        return Err((
            "tangent",
            format!(
                "is {:?}, not perpendicular to the normal {:?} (n·o = {no:e}); a contact \
                 frame is orthonormal (to {FRAME:e})",
                c.tangent, c.normal
            ),
        ));
    }
    let want = cross3(&c.normal, &c.tangent);
    if !c
        .bitangent
        .iter()
        .zip(&want)
        .all(|(x, y)| (x - y).abs() <= FRAME)
    {
        return Err((
            "bitangent",
            format!(
                "is {:?}, not n × o = {want:?}; a contact frame is orthonormal and \
                 right-handed (to {FRAME:e})",
                c.bitangent
            ),
        ));
    }
    Ok(())
}
