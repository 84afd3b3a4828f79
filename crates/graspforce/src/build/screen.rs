//! A scale-aware look at a grasp's primitive wrenches (eq. 9) before the hull: friction
//! cones so thin, or wrenches of two contacts so close, that the facets of conv{w_k} they
//! form differ only within round-off.
//!
//! Distances are measured in a scaled wrench space, forces by their own size and torques by
//! that times the grasp's length `L` (the largest `|r_i|`), and always relative to the
//! wrenches compared, so nothing depends on units, on `f_i^U` or on the grasp's size.
//!
//! Below [`SNAP`] the difference cannot change sigma by more than about `SNAP` relative
//! (far below the 1e-9 the online answers keep), and the wrenches are made to coincide
//! exactly, which the hull handles (equal wrenches are a clean degeneracy: a frictionless
//! contact has `n` of them). Between [`SNAP`] and the thresholds below, the grasp is
//! refused with [`Error::Degenerate`], naming the contacts.

use crate::error::{Error, GraspChange};
use crate::grasp::model::torsion_levels;
use crate::grasp::{ContactModel, Grasp, PrimitiveWrenches};
use crate::linalg::{Vec6, norm6};
use std::f64::consts::{FRAC_PI_2, TAU};

/// Relative differences up to this are treated as exact coincidence.
pub(super) const SNAP: f64 = 1e-11;

/// The least thinness `mu (1 − cos(2 pi / n))` of a friction cone with friction: the gap
/// between an edge of eq. 5 and the chord of its neighbours, relative to the normal force.
/// Thinner cones put facets of conv{w_k} within round-off of each other: on the paper's
/// grasps and random ones, one contact with ten sides and friction 1e-5 builds, 1e-6 does
/// about half the time and 1e-7 .. 1e-10 rarely. The cut-off is where every such grasp
/// built, so that the least friction the refusal advises builds too.
const THIN: f64 = 2e-6;

/// The least thinness of a soft contact's torsion rings: `mu_tau / L` times the sagitta
/// `1 − cos Δφ` of their latitude step `Δφ` (the gap between a ring and the chord of its
/// neighbours, relative to the grasp's moments) times the azimuthal sagitta
/// `1 − cos(2 pi / n)`. Torsion rings are a small lift of a whole cone out of its subspace,
/// harder on the hull than a thin cone. On the paper's grasps (a) and (b) with soft
/// fingertips and 4 to 16 sides, builds failed up to 3.7e-7 of this measure and succeeded
/// from 3.1e-7 (one grasp, 12 sides) and mostly above 1e-6; the two-finger pinch built
/// down to 1e-7 of its size. Fingertips have `mu_tau / L` near 1e-2.
const THIN_TORSION: f64 = 4e-7;

/// The least relative distance between wrenches of two contacts, unless they coincide:
/// copies moved by 1e-4 of the grasp's size build, by 1e-5 (the teapot's contact copied
/// 1 µm away) not always, by 1e-6 .. 1e-9 rarely.
const APART: f64 = 1e-4;

/// The largest torsional friction of a soft contact relative to the grasp's size,
/// `mu_tau / L`: its poles' torsion `mu_tau f^U` then dwarfs their moments `|r × f| <= L f^U`
/// and forces, which keep only `1 / (mu_tau / L)` of their relative precision in the sum
/// `r × f + tau n`. Past it the hull is built from wrenches whose force parts are round-off
/// (the pinch with `mu_tau = 1e6` mm, 5e4 of its size, is not built; with 1e12 its forces
/// miss equilibrium by 2e-5 of the load). Physical fingertips have `mu_tau / L` near 1e-2.
const THICK_TORSION: f64 = 1e3;

/// Below these a grasp counts as delicate: the build is validated before it is returned.
const DELICATE_THIN: f64 = 1e-2;
const DELICATE_APART: f64 = 1e-2;
const DELICATE_RATIO: f64 = 1e3;

/// What the screen found.
pub(super) struct Screen {
    /// The wrenches to build the hull of: the primitive wrenches, with those that
    /// coincide within [`SNAP`] made equal.
    pub wrenches: Vec<Vec6>,
    /// The contacts (0-based) whose wrenches were moved.
    pub snapped: Vec<usize>,
    /// Whether the grasp is close enough to a degeneracy to validate its build.
    pub delicate: bool,
    /// The features that make it delicate, for a diagnosis if the build fails.
    pub features: Vec<Feature>,
}

/// One near-degenerate feature of a grasp.
#[derive(Clone, Debug)]
pub(super) enum Feature {
    /// A thin friction cone, of this contact.
    Thin(usize),
    /// A soft contact whose torsion is small beside the grasp's size.
    ThinTorsion(usize),
    /// A soft contact whose torsion is large beside the grasp's size.
    ThickTorsion(usize),
    /// Two contacts with close wrenches, and their relative distance.
    Close(usize, usize, f64),
    /// A contact whose force bound is far from the others' (ratio to the median).
    Bound(usize, f64),
    /// A contact whose friction was within round-off of 0 (its cone made its axis).
    SnappedFriction(usize),
    /// A soft contact whose torsion was within round-off of 0 (made a point contact).
    SnappedTorsion(usize),
    /// A contact whose wrenches were made to coincide with those of an earlier one.
    SnappedCopy(usize, usize),
}

/// `mu (1 − cos(2 pi / n))`.
fn thinness(friction: f64, sides: usize) -> f64 {
    friction * (1.0 - (TAU / sides as f64).cos())
}

/// The least friction whose thinness with `sides` cone sides reaches `cut`, rounded up
/// to one significant digit.
fn least_friction(cut: f64, sides: usize) -> f64 {
    round_up(cut / (1.0 - (TAU / sides as f64).cos()))
}

/// The sagittas of a soft contact's generators with `sides` azimuths: between torsion
/// levels, `1 − cos Δφ`, times between azimuths, `1 − cos(2 pi / n)`.
fn torsion_sagitta(sides: usize) -> f64 {
    let step = FRAC_PI_2 / (torsion_levels(sides) + 1) as f64;
    (1.0 - step.cos()) * (1.0 - (TAU / sides as f64).cos())
}

/// The least torsional friction whose torsion rings pass `cut` with `sides` azimuths on a
/// grasp of size `length`, rounded up to one significant digit.
fn least_torsion(cut: f64, sides: usize, length: f64) -> f64 {
    round_up(cut / torsion_sagitta(sides) * length.max(f64::MIN_POSITIVE))
}

/// The largest torsional friction [`THICK_TORSION`] takes on a grasp of size `length`,
/// rounded down to one significant digit.
fn most_torsion(length: f64) -> f64 {
    round_down(THICK_TORSION * length.max(f64::MIN_POSITIVE))
}

/// `x` rounded up to one significant digit.
fn round_up(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    (x / p).ceil() * p
}

/// `x` rounded down to one significant digit.
fn round_down(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    (x / p).floor() * p
}

/// Several numbers for a message, each once.
fn numbers(values: impl Iterator<Item = f64>) -> String {
    let mut v: Vec<String> = values.map(|x| format!("{x:e}")).collect();
    v.dedup();
    v.join(", ")
}

/// Screens `grasp`, whose primitive wrenches are `pw`.
///
/// One rule per check, each refusing on the contacts whose own value caused it and
/// advising a value that passes the same rule ([`GraspChange`]): thin friction cones
/// ([`THIN`]), soft contacts' torsion too small ([`THIN_TORSION`]) or too large
/// ([`THICK_TORSION`]) beside the grasp's size, and wrenches of two contacts closer than
/// [`APART`] unless within [`SNAP`].
pub(super) fn screen(grasp: &Grasp, pw: &PrimitiveWrenches) -> Result<Screen, Error> {
    let length = grasp
        .contacts()
        .iter()
        .map(|c| crate::linalg::norm3(&c.position()))
        .fold(0.0f64, f64::max);
    let inv_length = if length > 0.0 { 1.0 / length } else { 1.0 };
    // A grasp whose contacts all sit at the origin has no moments to compare a torsion
    // with: its size is taken as 1, as the scaled wrenches below take it.
    let size = if length > 0.0 { length } else { 1.0 };
    let mut wrenches = pw.wrench.clone();
    let mut snapped = Vec::new();
    let mut features = Vec::new();
    let mut thin = Vec::new();
    let mut thin_torsion = Vec::new();
    let mut thick_torsion = Vec::new();
    for (i, c) in grasp.contacts().iter().enumerate() {
        let n = grasp.sides_of(i);
        let ks = pw.of_contact(i);
        if c.model() == ContactModel::Soft && c.torsional_friction() > 0.0 {
            // The torsion rings' profile (its sagitta between latitudes), relative to the
            // grasp's moments.
            let relative = c.torsional_friction() * inv_length;
            let t = relative * torsion_sagitta(n);
            if relative > THICK_TORSION {
                thick_torsion.push(i);
            } else if relative <= SNAP {
                // Torsion within round-off of none: the point contact's generators.
                for k in ks.clone() {
                    wrenches[k] = c.wrench_of(&pw.object[k]);
                }
                snapped.push(i);
                features.push(Feature::SnappedTorsion(i));
            } else if t < THIN_TORSION {
                thin_torsion.push(i);
            } else if t < DELICATE_THIN {
                features.push(Feature::ThinTorsion(i));
            } else if relative > THICK_TORSION / DELICATE_RATIO {
                features.push(Feature::ThickTorsion(i));
            }
        }
        if c.friction() == 0.0 || c.model() == ContactModel::Frictionless {
            continue;
        }
        let t = thinness(c.friction(), n);
        if c.friction() <= SNAP {
            // The cone is its axis within round-off: the frictionless contact (a soft one
            // keeps its torsion).
            let axis = c.normal().map(|x| x * c.max_force());
            for k in ks {
                wrenches[k] = c.wrench_with_torsion(&axis, pw.torsion[k]);
            }
            if !snapped.contains(&i) {
                snapped.push(i);
            }
            features.push(Feature::SnappedFriction(i));
        } else if t < THIN {
            thin.push(i);
        } else if t < DELICATE_THIN {
            features.push(Feature::Thin(i));
        }
    }
    if !thick_torsion.is_empty() {
        let most = most_torsion(size);
        return Err(Error::Degenerate {
            contacts: thick_torsion.iter().map(|i| i + 1).collect(),
            reason: format!(
                "torsional friction {} is so large beside the grasp's size ({size:e}) that \
                 the forces and moments of the soft contact's generators are lost in \
                 round-off beside their torsion (more than {THICK_TORSION:e} times the size \
                 is refused)",
                numbers(
                    thick_torsion
                        .iter()
                        .map(|&i| grasp.contacts()[i].torsional_friction())
                )
            ),
            advice: format!(
                "Use torsional_friction at most {most:e} (the same length unit as the \
                 positions)"
            ),
            remedies: thick_torsion
                .iter()
                .map(|&i| GraspChange::Set {
                    contact: i + 1,
                    field: "torsional_friction",
                    value: most,
                })
                .collect(),
        });
    }
    if !thin_torsion.is_empty() {
        let least: Vec<f64> = thin_torsion
            .iter()
            .map(|&i| least_torsion(THIN_TORSION, grasp.sides_of(i), size))
            .collect();
        return Err(Error::Degenerate {
            contacts: thin_torsion.iter().map(|i| i + 1).collect(),
            reason: format!(
                "torsional friction {} is so small beside the grasp's size ({size:e}) that \
                 the torsion levels of the soft contact's generators differ only within \
                 round-off",
                numbers(
                    thin_torsion
                        .iter()
                        .map(|&i| grasp.contacts()[i].torsional_friction())
                )
            ),
            advice: format!(
                "Use model = \"point\" (no torsion), or torsional_friction at least {}",
                numbers(least.iter().copied())
            ),
            remedies: thin_torsion
                .iter()
                .zip(&least)
                .map(|(&i, &value)| GraspChange::Set {
                    contact: i + 1,
                    field: "torsional_friction",
                    value,
                })
                .collect(),
        });
    }
    if !thin.is_empty() {
        let sides = |i: usize| grasp.sides_of(i);
        let least: Vec<f64> = thin
            .iter()
            .map(|&i| least_friction(THIN, sides(i)))
            .collect();
        let mut with: Vec<String> = thin
            .iter()
            .zip(&least)
            .map(|(&i, x)| format!("{x:e} with {}-sided cones", sides(i)))
            .collect();
        with.dedup();
        return Err(Error::Degenerate {
            contacts: thin.iter().map(|i| i + 1).collect(),
            reason: format!(
                "friction {} makes the edges of a friction cone (eq. 5) so close that the \
                 facets of the convex hull of the primitive wrenches they form differ only \
                 within round-off",
                numbers(thin.iter().map(|&i| grasp.contacts()[i].friction()))
            ),
            advice: format!(
                "Set `friction = 0` for a frictionless contact, or at least {}",
                with.join(", ")
            ),
            remedies: thin
                .iter()
                .zip(&least)
                .map(|(&i, &value)| GraspChange::Set {
                    contact: i + 1,
                    field: "friction",
                    value,
                })
                .collect(),
        });
    }
    // Scaled copies: torques by 1/L, so that a relative distance means the same in any
    // units and at any size.
    let scaled: Vec<Vec6> = wrenches
        .iter()
        .map(|w| {
            [
                w[0],
                w[1],
                w[2],
                w[3] * inv_length,
                w[4] * inv_length,
                w[5] * inv_length,
            ]
        })
        .collect();
    let norms: Vec<f64> = scaled.iter().map(norm6).collect();
    let mut closest: Vec<(usize, usize, f64)> = Vec::new();
    // Per wrench: the contacts with a wrench equal to it (or made equal), whose other
    // wrenches it is then as close to as theirs are to each other (the thin-cone check's
    // business, not this one's), and its close wrenches of other contacts.
    let mut twins: Vec<usize> = Vec::new();
    let mut near: Vec<(usize, f64)> = Vec::new();
    for l in 0..wrenches.len() {
        let cl = pw.contact[l] as usize;
        twins.clear();
        near.clear();
        for k in 0..l {
            let ck = pw.contact[k] as usize;
            if ck == cl {
                continue;
            }
            let size = norms[k].max(norms[l]);
            let d2: f64 = (0..6).map(|i| (scaled[k][i] - scaled[l][i]).powi(2)).sum();
            if d2 == 0.0 {
                twins.push(ck);
                continue;
            }
            if d2 >= (DELICATE_APART * size).powi(2) {
                continue;
            }
            let d = d2.sqrt() / size;
            if d <= SNAP {
                wrenches[l] = wrenches[k];
                if !snapped.contains(&cl) {
                    snapped.push(cl);
                    features.push(Feature::SnappedCopy(ck, cl));
                }
                twins.push(ck);
                break;
            }
            if d < DELICATE_APART {
                near.push((ck, d));
            }
        }
        for &(ck, d) in near.iter().filter(|e| !twins.contains(&e.0)) {
            match closest.iter_mut().find(|e| (e.0, e.1) == (ck, cl)) {
                Some(e) => e.2 = e.2.min(d),
                None => closest.push((ck, cl, d)),
            }
        }
    }
    let refused: Vec<&(usize, usize, f64)> = closest.iter().filter(|e| e.2 < APART).collect();
    if let Some(worst) = refused.iter().min_by(|a, b| a.2.total_cmp(&b.2)) {
        let mut contacts: Vec<usize> = refused.iter().flat_map(|e| [e.0 + 1, e.1 + 1]).collect();
        contacts.sort_unstable();
        contacts.dedup();
        return Err(Error::Degenerate {
            contacts,
            reason: format!(
                "the primitive wrenches (eq. 9) of contacts {} and {} nearly coincide (relative \
                 distance {:.1e}, below {APART:e}), so the facets of the convex hull they form \
                 differ only within round-off",
                worst.0 + 1,
                worst.1 + 1,
                worst.2
            ),
            advice: format!(
                "Merge such contacts into one (make contact {} an exact copy of contact {}), \
                 or place them further apart, so that their wrenches differ by at least \
                 {APART:e} relative",
                worst.1 + 1,
                worst.0 + 1
            ),
            remedies: merges(refused.iter().map(|e| (e.0, e.1))),
        });
    }
    features.extend(closest.iter().map(|&(a, b, d)| Feature::Close(a, b, d)));
    let median = median_bound(grasp);
    for (i, c) in grasp.contacts().iter().enumerate() {
        let r = c.max_force() / median;
        if r.max(1.0 / r) > DELICATE_RATIO {
            features.push(Feature::Bound(i, r));
        }
    }
    snapped.sort_unstable();
    Ok(Screen {
        wrenches,
        delicate: !features.is_empty() || !snapped.is_empty(),
        snapped,
        features,
    })
}

/// The median force bound of `grasp`'s contacts.
fn median_bound(grasp: &Grasp) -> f64 {
    let mut bounds: Vec<f64> = grasp.contacts().iter().map(|c| c.max_force()).collect();
    bounds.sort_unstable_by(f64::total_cmp);
    bounds[bounds.len() / 2]
}

/// Merges for pairs `(a, b)` (0-based, `a < b`): `b` becomes a copy of `a`, each contact
/// changed once, into a contact that is not changed itself.
fn merges(pairs: impl Iterator<Item = (usize, usize)>) -> Vec<GraspChange> {
    let mut into: Vec<(usize, usize)> = Vec::new();
    for (a, b) in pairs {
        // Follow a chain: a contact already merged into another stands for that one.
        let a = into.iter().find(|e| e.0 == a).map_or(a, |e| e.1);
        if a != b && !into.iter().any(|e| e.0 == b) {
            into.push((b, a));
        }
    }
    into.iter()
        .map(|&(b, a)| GraspChange::Merge {
            contact: b + 1,
            of: a + 1,
        })
        .collect()
}

/// The refusal for a build that failed numerically (or did not validate) on a grasp with
/// the near-degenerate `features` (the contacts named are theirs; all when none was
/// found). Its remedies take every feature away: cones and torsions beyond the delicate
/// range, near copies merged, force bounds at the median.
pub(super) fn diagnose(grasp: &Grasp, features: &[Feature]) -> Error {
    let mut contacts: Vec<usize> = Vec::new();
    let mut reasons: Vec<String> = Vec::new();
    let mut advice: Vec<String> = Vec::new();
    let mut remedies: Vec<GraspChange> = Vec::new();
    let mut advise = |a: String| {
        if !advice.contains(&a) {
            advice.push(a);
        }
    };
    let size = grasp.torque_scale();
    let mut pairs = Vec::new();
    for f in features {
        match *f {
            Feature::Thin(i) => {
                contacts.push(i + 1);
                let c = &grasp.contacts()[i];
                let value = least_friction(DELICATE_THIN, grasp.sides_of(i));
                reasons.push(format!(
                    "contact {} has a thin friction cone (friction {:e})",
                    i + 1,
                    c.friction(),
                ));
                advise(format!(
                    "set the friction of contact {} to 0 or at least {value:e}",
                    i + 1
                ));
                remedies.push(GraspChange::Set {
                    contact: i + 1,
                    field: "friction",
                    value,
                });
            }
            Feature::ThinTorsion(i) => {
                contacts.push(i + 1);
                let value = least_torsion(DELICATE_THIN, grasp.sides_of(i), size);
                reasons.push(format!(
                    "soft contact {} has a torsional friction {:e}, small beside the grasp's \
                     size",
                    i + 1,
                    grasp.contacts()[i].torsional_friction()
                ));
                advise(format!(
                    "use model = \"point\" at contact {} for a contact without torsion, or \
                     torsional_friction at least {value:e}",
                    i + 1
                ));
                remedies.push(GraspChange::Set {
                    contact: i + 1,
                    field: "torsional_friction",
                    value,
                });
            }
            Feature::ThickTorsion(i) => {
                contacts.push(i + 1);
                let value = round_down(THICK_TORSION / DELICATE_RATIO * size);
                reasons.push(format!(
                    "soft contact {} has a torsional friction {:e}, large beside the grasp's \
                     size",
                    i + 1,
                    grasp.contacts()[i].torsional_friction()
                ));
                advise(format!(
                    "use a torsional_friction at most {value:e} at contact {}",
                    i + 1
                ));
                remedies.push(GraspChange::Set {
                    contact: i + 1,
                    field: "torsional_friction",
                    value,
                });
            }
            Feature::Close(a, b, d) => {
                contacts.extend([a + 1, b + 1]);
                reasons.push(format!(
                    "contacts {} and {} have primitive wrenches {d:.1e} apart (relative)",
                    a + 1,
                    b + 1
                ));
                advise(format!(
                    "make contact {} an exact copy of contact {}, or keep them at least \
                     {DELICATE_APART:e} of the grasp's size apart",
                    b + 1,
                    a + 1
                ));
                pairs.push((a, b));
            }
            Feature::Bound(i, r) => {
                contacts.push(i + 1);
                let value = median_bound(grasp);
                reasons.push(format!(
                    "the force bound of contact {} is {r:.1e} times the median",
                    i + 1
                ));
                advise(format!(
                    "keep force bounds within a factor {DELICATE_RATIO:e} of each other (the \
                     median is {value:e})"
                ));
                remedies.push(GraspChange::Set {
                    contact: i + 1,
                    field: "max_force",
                    value,
                });
            }
            Feature::SnappedFriction(i) => {
                contacts.push(i + 1);
                reasons.push(format!(
                    "the friction of contact {} ({:e}) is within round-off of 0",
                    i + 1,
                    grasp.contacts()[i].friction()
                ));
                advise(format!("set the friction of contact {} exactly 0", i + 1));
                remedies.push(GraspChange::Set {
                    contact: i + 1,
                    field: "friction",
                    value: 0.0,
                });
            }
            Feature::SnappedTorsion(i) => {
                contacts.push(i + 1);
                reasons.push(format!(
                    "the torsional friction of contact {} ({:e}) is within round-off of 0",
                    i + 1,
                    grasp.contacts()[i].torsional_friction()
                ));
                advise(format!(
                    "set the torsional friction of contact {} exactly 0",
                    i + 1
                ));
                remedies.push(GraspChange::Set {
                    contact: i + 1,
                    field: "torsional_friction",
                    value: 0.0,
                });
            }
            Feature::SnappedCopy(a, b) => {
                contacts.extend([a + 1, b + 1]);
                reasons.push(format!(
                    "contact {} coincides with contact {} within round-off",
                    b + 1,
                    a + 1
                ));
                advise(format!(
                    "make contact {} an exact copy of contact {}",
                    b + 1,
                    a + 1
                ));
                pairs.push((a, b));
            }
        }
    }
    remedies.extend(merges(pairs.into_iter()));
    if contacts.is_empty() {
        contacts.extend(1..=grasp.len());
        reasons.push("its primitive wrenches are nearly degenerate".to_owned());
        advise("move a contact slightly".to_owned());
    }
    contacts.sort_unstable();
    contacts.dedup();
    let mut advice = advice.join("; ");
    if let Some(first) = advice.get(..1) {
        advice = first.to_uppercase() + &advice[1..];
    }
    Error::Degenerate {
        contacts,
        reason: format!(
            "the facets of the convex hull of the primitive wrenches (eq. 9) cannot be told \
             apart reliably in double precision ({})",
            reasons.join("; ")
        ),
        advice,
        remedies,
    }
}
