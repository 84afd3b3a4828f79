//! The summary `solve` reports on standard error: how many instants, sigma's range, the
//! vertex changes, and how well the answers balance the wrench and keep to their cones.

use crate::contact::is_soft;
use crate::io::stdio::note;
use crate::num::Num;
use crate::words::count;
use graspforce::{
    CONE_TOLERANCE, ForceFault, ForceTable, MethodKind, Solution, Status, WrenchSample,
};
use std::collections::BTreeMap;
use std::time::Duration;

/// A number for a person: six decimals (`0.150000`), or six significant digits with an
/// exponent when that would hide it (`1.399441e307`).
struct Short(f64);

impl std::fmt::Display for Short {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0.abs() {
            a if a == 0.0 || (1e-3..1e9).contains(&a) => write!(f, "{:.6}", self.0),
            _ => write!(f, "{:.6e}", self.0),
        }
    }
}

/// What `solve` reports on standard error when it is done. Fixed size: it does not grow
/// with the stream.
pub(super) struct Stats {
    pub(super) count: usize,
    pub(super) time: Duration,
    sigma_min: f64,
    sigma_max: f64,
    changes: usize,
    last_vertex: Option<u32>,
    residual: f64,
    violation: f64,
    outside: usize,
    over_bound: usize,
    over_max_force: usize,
    fallbacks: usize,
    /// Answers with a status that is not an optimum: by status name.
    unusual: BTreeMap<String, usize>,
    /// The grasp has soft contacts (their sets are limit surfaces, not cones).
    soft: bool,
    /// `sigma_exact` (with `--exact`): its range, and that of the linearization's gap
    /// `(sigma − sigma_exact) / sigma_exact`.
    exact: Option<ExactStats>,
}

/// What `--exact` adds to the summary.
struct ExactStats {
    min: f64,
    max: f64,
    gap_min: f64,
    gap_max: f64,
    /// Named in the summary: `inscribed` (sigma above sigma_exact) or `circumscribed`.
    approximation: &'static str,
}

impl Stats {
    pub(super) fn new(table: &ForceTable, exact: bool) -> Stats {
        let grasp = table.grasp();
        Stats {
            count: 0,
            time: Duration::ZERO,
            sigma_min: f64::INFINITY,
            sigma_max: f64::NEG_INFINITY,
            changes: 0,
            last_vertex: None,
            residual: 0.0,
            violation: 0.0,
            outside: 0,
            over_bound: 0,
            over_max_force: 0,
            fallbacks: 0,
            unusual: BTreeMap::new(),
            soft: grasp.contacts().iter().any(is_soft),
            exact: exact.then(|| ExactStats {
                min: f64::INFINITY,
                max: f64::NEG_INFINITY,
                gap_min: f64::INFINITY,
                gap_max: f64::NEG_INFINITY,
                approximation: grasp.cone_approximation().name(),
            }),
        }
    }

    pub(super) fn add(
        &mut self,
        table: &ForceTable,
        sol: &Solution,
        sigma_exact: Option<f64>,
        (residual, violation): (f64, f64),
    ) {
        self.count += 1;
        if let (Some(e), Some(x)) = (&mut self.exact, sigma_exact) {
            e.min = e.min.min(x);
            e.max = e.max.max(x);
            // Both zero (the zero wrench) is no gap.
            let d = sol.sigma - x;
            let gap = if d == 0.0 {
                0.0
            } else {
                d / x.abs().max(f64::MIN_POSITIVE)
            };
            e.gap_min = e.gap_min.min(gap);
            e.gap_max = e.gap_max.max(gap);
        }
        self.sigma_min = self.sigma_min.min(sol.sigma);
        self.sigma_max = self.sigma_max.max(sol.sigma);
        if self.last_vertex.is_some_and(|v| v != sol.vertex) {
            self.changes += 1;
        }
        self.last_vertex = Some(sol.vertex);
        self.residual = self.residual.max(residual);
        self.violation = self.violation.max(violation);
        if violation > CONE_TOLERANCE {
            self.outside += 1;
        }
        let contacts = table.grasp().contacts();
        if sol.sigma > 1.0 {
            self.over_bound += 1;
            if sol
                .forces
                .iter()
                .zip(contacts)
                .any(|(f, c)| f.local[0] > c.max_force())
            {
                self.over_max_force += 1;
            }
        }
        match sol.status {
            Status::Optimal | Status::ForceMap | Status::LinearProgram => {}
            Status::Fallback => self.fallbacks += 1,
            #[allow(unreachable_patterns)]
            other => *self.unusual.entry(format!("{other:?}")).or_default() += 1,
        }
    }

    pub(super) fn report(&self, method: MethodKind) {
        if self.count == 0 {
            note!("0 instants solved by {method}");
            return;
        }
        note!(
            "{} by {method} in {:.3} ms: sigma {} to {}, {} vertex changes",
            count(self.count, "instant", "instants"),
            self.time.as_secs_f64() * 1e3,
            Short(self.sigma_min),
            Short(self.sigma_max),
            self.changes,
        );
        note!(
            "equilibrium residual at most {:.1e} (relative); {} a force outside its \
             linearized friction cone{} (worst {:.1e} of the largest of max_force, the force and \
             the load)",
            self.residual,
            count(self.outside, "instant puts", "instants put"),
            if self.soft {
                " or a soft contact's limit surface"
            } else {
                ""
            },
            self.violation
        );
        if let Some(e) = &self.exact {
            note!(
                "sigma_exact (exact cones and limit surfaces) {} to {}; sigma ({}) minus \
                 sigma_exact, relative to sigma_exact, {} to {}",
                Short(e.min),
                Short(e.max),
                e.approximation,
                Short(e.gap_min),
                Short(e.gap_max),
            );
        }
        if self.over_bound > 0 {
            note!(
                "{} sigma > 1, more force than the bounds allow (the sum of \
                 f_n / max_force over the contacts is above 1); at {} of them a normal force \
                 exceeds its contact's max_force",
                count(self.over_bound, "instant needs", "instants need"),
                self.over_max_force
            );
        }
        if self.fallbacks > 0 {
            note!(
                "{} the walk's step bound and answered by the exact fallback",
                count(self.fallbacks, "instant hit", "instants hit")
            );
        }
        for (status, n) in &self.unusual {
            note!(
                "{} with status {status}: not a certified optimum",
                count(*n, "instant was answered", "instants were answered")
            );
        }
    }
}

/// The library's check of an answer ([`Solution::check`]): its equilibrium residual,
/// relative to the load (or the largest contact wrench when larger), and its worst cone
/// violation; an error for the instant when the forces fail it (equilibrium for every
/// method, the cones for every method but `paper` and `all-vertices`, whose departures
/// from the cones are counted instead) or cannot be checked.
pub(super) fn measure(
    table: &ForceTable,
    s: &WrenchSample,
    sol: &Solution,
) -> Result<(f64, f64), String> {
    match sol.check(table, &s.w_ext) {
        Ok(c) => Ok((c.residual, c.cone_violation)),
        Err(ForceFault::NotFinite { .. }) => Err(format!(
            "the answer (sigma = {}) cannot be checked in double precision; give the \
             wrench in larger units",
            Num(sol.sigma)
        )),
        Err(fault) => Err(format!("{fault} (sigma = {})", Num(sol.sigma))),
    }
}
