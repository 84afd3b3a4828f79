//! The library's error type: every message says what is wrong, where, and what would be valid.
//!
//! One error per layer: this crate's [`Error`] names what its own layer does (files,
//! parsing, the budget, the build, the exact cones) and holds the core's
//! ([`graspforce_core::Error`]: grasp validation, table bytes, the online methods) as
//! [`Error::Core`], with the core's message.

use graspforce_core::text::contacts_text;
use std::path::PathBuf;

/// What the user can change, and one change to a grasp: the core's, re-exported.
pub use graspforce_core::error::{GraspChange, Remedy};

/// Everything that can go wrong between a grasp file and a force.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("{}: {action}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What was being done ("cannot read", "cannot write").
        action: &'static str,
        /// The operating system's reason.
        source: std::io::Error,
    },

    /// A grasp file is not valid TOML or JSON of the grasp schema (syntax, unknown or missing
    /// keys, wrong types).
    #[error("{origin}: {message}")]
    Parse {
        /// The file name, or `<input>`.
        origin: String,
        /// The parser's message, with line and column where it has them.
        message: String,
    },

    /// The origin is not strictly inside the convex hull of the primitive wrenches, so some
    /// external wrench cannot be balanced and the linear program (eq. 14) is unbounded.
    #[error("the grasp is not force-closure: {reason}{}", unresisted_text(.unresisted))]
    NotForceClosure {
        /// Why, in words.
        reason: String,
        /// An external wrench `[fx, fy, fz, tx, ty, tz]` (unit length) that no admissible
        /// contact forces can balance, when one was found.
        unresisted: Option<[f64; 6]>,
    },

    /// The grasp has more primitive wrenches than the offline phase takes; nothing was built.
    #[error(
        "{contacts} contacts with {friction_sides}-sided cones (or their own) make {wrenches} \
         primitive wrenches, more than the {max} the offline phase takes; nothing was built. \
         Use fewer friction cone sides (`friction_sides`), fewer contacts, or point contacts \
         for soft ones (a soft contact has (2L + 1) n + 2 generators)"
    )]
    TooManyWrenches {
        /// Contacts `m`.
        contacts: usize,
        /// Cone sides `n`.
        friction_sides: usize,
        /// `K`, the sum of the contacts' generator counts.
        wrenches: usize,
        /// The most the offline phase takes.
        max: usize,
        /// The most cone sides (`friction_sides`, from 3) with which the grasp has at most
        /// `max` primitive wrenches, or `None` when even 3 make too many.
        max_sides: Option<usize>,
    },

    /// The table's estimated size exceeds the memory budget; nothing was built.
    #[error(
        "the offline table would have about {vertices} vertices and need about {} (estimated \
         from a pilot build with {pilot_sides}-sided cones, which has {pilot_vertices} \
         vertices), more than the memory budget of {}; nothing was built. To fit, {}, or \
         raise the memory budget",
        human_bytes(*bytes),
        human_bytes(*budget),
        fit_advice(*max_sides)
    )]
    OverBudget {
        /// Predicted vertices.
        vertices: usize,
        /// Predicted peak bytes of the build.
        bytes: usize,
        /// Vertices of the pilot build.
        pilot_vertices: usize,
        /// Cone sides of the pilot build.
        pilot_sides: usize,
        /// The memory budget, in bytes.
        budget: usize,
        /// The most cone sides predicted to fit, when fewer than the grasp has.
        max_sides: Option<usize>,
    },

    /// The build outgrew its memory budget and stopped.
    #[error(
        "the build stopped at {vertices} vertices, the most that fit in the memory budget of \
         {} for {contacts} contacts; use fewer friction cone sides or fewer contacts, or \
         raise the memory budget",
        human_bytes(*budget)
    )]
    BudgetReached {
        /// The vertex limit that stopped it.
        vertices: usize,
        /// The memory budget, in bytes.
        budget: usize,
        /// Contacts `m`.
        contacts: usize,
    },

    /// A wrench stream has a bad line.
    #[error("{origin}: line {line}: {problem}")]
    Wrenches {
        /// The file name.
        origin: String,
        /// 1-based line number in the file (the header is line 1).
        line: usize,
        /// What is wrong and what would be valid.
        problem: String,
    },

    /// A table file is larger than the memory budget; nothing was read.
    #[error(
        "{origin}: the table file is {bytes} bytes, more than the memory budget of {budget} \
         bytes; raise the memory budget"
    )]
    TableTooLarge {
        /// The file name.
        origin: String,
        /// The file's size.
        bytes: u64,
        /// The memory budget, in bytes.
        budget: usize,
    },

    /// An input file (a grasp file, or a table file read from a device or a pipe) holds more
    /// bytes than may be read; reading stopped there and nothing was parsed.
    #[error("{origin}: the {what} is larger than {}, the most that is read{}", limit_text(*limit), advice(.what))]
    InputTooLarge {
        /// The file name.
        origin: String,
        /// What the file was read as: `"grasp file"` or `"table file"`.
        what: &'static str,
        /// The most bytes accepted; `limit + 1` were read.
        limit: u64,
    },

    /// The grasp is too degenerate to build reliably in double precision (friction cones
    /// so thin, or contacts so close, that the facets of conv{w_k} differ only within
    /// round-off, or a grasp within round-off of the edge of force closure); nothing was
    /// built.
    #[error("{}: {reason}; nothing was built. {advice}", contacts_text(.contacts))]
    Degenerate {
        /// The contacts involved, 1-based, ascending.
        contacts: Vec<usize>,
        /// What makes them degenerate.
        reason: String,
        /// What would be valid.
        advice: String,
        /// The changes that [`Error::Degenerate::advice`] names, to apply by program:
        /// together they give a grasp that builds (or is refused only as not
        /// force-closure, when the change takes away what held the grasp).
        remedies: Vec<GraspChange>,
    },

    /// An error of the core (grasp validation, a table file's bytes, the online methods
    /// and the baselines that share their errors), with the core's message: each message
    /// is written once, in the layer that raises it.
    #[error(transparent)]
    Core(#[from] graspforce_core::Error),

    /// Even the pilot build of [`crate::budget::estimate`], with few cone sides, outgrew the
    /// memory budget (or the budget holds no vertex at all: `pilot_vertices` 0); nothing
    /// was built.
    #[error("{}", pilot_over_budget(*pilot_vertices, *pilot_sides, *budget, *contacts, *vertex_bytes))]
    PilotOverBudget {
        /// The vertex limit the pilot reached.
        pilot_vertices: usize,
        /// Cone sides of the pilot build.
        pilot_sides: usize,
        /// The memory budget, in bytes.
        budget: usize,
        /// Contacts `m`.
        contacts: usize,
        /// Bytes a vertex of this build takes.
        vertex_bytes: usize,
    },

    /// An allocation of the offline phase failed: the memory budget is more than the system
    /// gives (the address-space limit, `ulimit -v`, or the memory left); nothing was built.
    #[error(
        "the offline phase could not allocate {} (the system refused it: the address-space \
         limit, ulimit -v, or the memory left), within the memory budget of {}; nothing was \
         built. Lower the memory budget to what the system gives, or use fewer friction cone \
         sides or fewer contacts",
        human_bytes(*bytes),
        human_bytes(*budget)
    )]
    OutOfMemory {
        /// The bytes of the allocation that failed.
        bytes: usize,
        /// The memory budget, in bytes.
        budget: usize,
    },

    /// The conic solver of the exact reference ([`crate::exact`]) stopped without reaching
    /// its `Solved` status for one external wrench, so no exact sigma is reported.
    #[error(
        "exact reference: the conic solver stopped with status {status} after {iterations} \
         iterations for the external wrench {w_ext:?}; {}",
        exact_advice(status)
    )]
    ExactNotSolved {
        /// The conic solver's status, by name (`PrimalInfeasible`, `MaxIterations`,
        /// `AlmostSolved`, `NumericalError`, ...).
        status: String,
        /// Interior-point iterations taken.
        iterations: u32,
        /// The external wrench of the instant.
        w_ext: [f64; 6],
    },
}

fn exact_advice(status: &str) -> &'static str {
    match status {
        "PrimalInfeasible" | "AlmostPrimalInfeasible" => {
            "no contact forces inside the exact friction cones and limit surfaces balance it: \
             the grasp is not force-closure for this wrench"
        }
        "AlmostSolved" => {
            "it reached only reduced accuracy, short of the tolerances of the exact reference"
        }
        _ => "the problem is too badly conditioned for the conic solver; check the grasp's units",
    }
}

fn limit_text(limit: u64) -> String {
    if limit >= 1 << 20 && limit.is_multiple_of(1 << 20) {
        format!("{} MiB", limit >> 20)
    } else if limit >= 1 << 10 && limit.is_multiple_of(1 << 10) {
        format!("{} KiB", limit >> 10)
    } else {
        format!("{limit} bytes")
    }
}

fn advice(what: &str) -> &'static str {
    match what {
        "table file" => " under the memory budget; raise the memory budget, or check the path",
        _ => "; a grasp file is a few hundred bytes per contact, so check the path",
    }
}

fn fit_advice(max_sides: Option<usize>) -> String {
    match max_sides {
        Some(n) => {
            format!("use at most {n} friction cone sides (`friction_sides`), fewer contacts")
        }
        None => "use fewer contacts".to_owned(),
    }
}

fn unresisted_text(w: &Option<[f64; 6]>) -> String {
    match w {
        Some(w) => format!(
            "; for example it cannot resist the external wrench along [{:.4}, {:.4}, {:.4}, {:.4}, {:.4}, {:.4}]",
            w[0], w[1], w[2], w[3], w[4], w[5]
        ),
        None => String::new(),
    }
}

/// Shorthand for results of this crate.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// The message of [`Error::PilotOverBudget`].
fn pilot_over_budget(
    vertices: usize,
    sides: usize,
    budget: usize,
    contacts: usize,
    vertex_bytes: usize,
) -> String {
    if vertices == 0 {
        return format!(
            "the memory budget of {budget} bytes holds no vertex of a build for {contacts} \
             contacts (one takes {vertex_bytes} bytes); nothing was built. Raise the memory \
             budget"
        );
    }
    format!(
        "even a pilot build with {sides}-sided cones has more than {vertices} vertices, the \
         most that fit in the memory budget of {} for {contacts} contacts; nothing was built. \
         Use fewer contacts, or raise the memory budget",
        human_bytes(budget)
    )
}

/// `1.5 GiB`, `310 MiB`, `12 KiB`.
pub fn human_bytes(bytes: usize) -> String {
    let b = bytes as f64;
    if b >= (1u64 << 30) as f64 {
        format!("{:.1} GiB", b / (1u64 << 30) as f64)
    } else if b >= (1u64 << 20) as f64 {
        format!("{:.0} MiB", b / (1u64 << 20) as f64)
    } else {
        format!("{:.0} KiB", b / 1024.0)
    }
}

impl Error {
    /// The changes a refusal as [`Error::Degenerate`] advises (none for other errors).
    pub fn remedies(&self) -> &[GraspChange] {
        match self {
            Error::Degenerate { remedies, .. } => remedies,
            _ => &[],
        }
    }

    /// What the user can change so that the request goes through, when the error names
    /// one, independent of any front end (which phrases it with its own flag or argument
    /// names): raise the memory budget for a table or a build that does not fit in it,
    /// lower it when the system refused an allocation within it, rebuild a damaged table
    /// file, change a degenerate grasp as [`Error::remedies`] lists, use fewer cone sides
    /// for a grasp with too many primitive wrenches. `None` when the message's own advice
    /// is about the input itself (a contact's field, a file's syntax, a path).
    pub fn remedy(&self) -> Option<Remedy> {
        match self {
            Error::OverBudget { .. }
            | Error::BudgetReached { .. }
            | Error::PilotOverBudget { .. }
            | Error::TableTooLarge { .. }
            | Error::InputTooLarge {
                what: "table file", ..
            } => Some(Remedy::RaiseMemoryBudget),
            Error::OutOfMemory { .. } => Some(Remedy::LowerMemoryBudget),
            Error::Degenerate { remedies, .. } => Some(Remedy::ChangeGrasp(remedies.clone())),
            Error::TooManyWrenches { max_sides, .. } => {
                Some(Remedy::FewerConeSides { most: *max_sides })
            }
            Error::Core(e) => e.remedy(),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Error;
    use graspforce_core::Error as Core;

    /// Every core error converts into [`Error::Core`] and keeps the core's message, written
    /// once there.
    #[test]
    fn the_core_errors_keep_their_messages() {
        let w = [1.0, 2.0, 3.0, 4.0, 5.0, f64::INFINITY];
        let all = [
            Core::NonFiniteWrench(w),
            Core::Solver {
                method: "simplex",
                message: "infeasible".into(),
            },
            Core::Numerical("vertex 3".into()),
            Core::ResultNotFinite {
                method: "walk",
                w_ext: w,
            },
            Core::TableFile {
                origin: "t.gft".into(),
                problem: "is corrupted".into(),
            },
        ];
        for core in all {
            let e = Error::from(core.clone());
            assert!(matches!(&e, Error::Core(c) if *c == core), "{core:?}");
            assert_eq!(e.to_string(), core.to_string());
        }
        let e = Error::from(Core::NonFiniteWrench(w));
        assert_eq!(
            e.to_string(),
            "the external wrench [1.0, 2.0, 3.0, 4.0, 5.0, inf] has a non-finite component"
        );
    }

    /// Each error names the remedy its message advises, which the front ends phrase: the
    /// memory budget for a table or build that does not fit, the system's refusal, a
    /// rebuilt table, the degenerate grasp's changes; none for a contact's own field.
    #[test]
    fn each_error_names_its_remedy() {
        use super::{GraspChange, Remedy};
        let over = Error::OverBudget {
            vertices: 10,
            bytes: 1 << 30,
            pilot_vertices: 5,
            pilot_sides: 6,
            budget: 1 << 20,
            max_sides: Some(8),
        };
        assert_eq!(over.remedy(), Some(Remedy::RaiseMemoryBudget));
        let table = |what| Error::InputTooLarge {
            origin: "t".into(),
            what,
            limit: 1 << 20,
        };
        assert_eq!(
            table("table file").remedy(),
            Some(Remedy::RaiseMemoryBudget)
        );
        assert_eq!(table("grasp file").remedy(), None);
        let oom = Error::OutOfMemory {
            bytes: 1 << 20,
            budget: 1 << 30,
        };
        assert_eq!(oom.remedy(), Some(Remedy::LowerMemoryBudget));
        let damaged = Error::from(Core::TableFile {
            origin: "t.gft".into(),
            problem: "is corrupted".into(),
        });
        assert_eq!(damaged.remedy(), Some(Remedy::RebuildTable));
        let change = GraspChange::Merge { contact: 2, of: 1 };
        let degenerate = Error::Degenerate {
            contacts: vec![1, 2],
            reason: "they touch".into(),
            advice: "merge them".into(),
            remedies: vec![change],
        };
        assert_eq!(degenerate.remedy(), Some(Remedy::ChangeGrasp(vec![change])));
        assert_eq!(degenerate.remedies(), &[change]);
        let normal = Error::from(Core::Contact {
            origin: "g.toml".into(),
            contact: 2,
            field: "normal",
            problem: "is [0.0, 0.0, 0.0], zero; give a nonzero inward normal".into(),
        });
        assert_eq!(normal.remedy(), None);
    }
}
