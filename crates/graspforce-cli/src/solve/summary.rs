//! The summary `solve` reports on standard error: how many instants, sigma's range, the
//! vertex changes, and how well the answers balance the wrench and keep to their cones.

use crate::offline::is_soft;
use crate::output::Num;
use crate::{count, note};
use graspforce::{ForceTable, MethodKind, Solution, Status, Vec6, WrenchSample};
use std::collections::BTreeMap;
use std::time::Duration;

/// The Euclidean norm, without overflow for components near the largest `f64`; NaN when a
/// component is.
fn norm(v: &[f64]) -> f64 {
    if v.iter().any(|x| x.is_nan()) {
        return f64::NAN;
    }
    let m = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    m * v.iter().map(|x| (x / m) * (x / m)).sum::<f64>().sqrt()
}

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

/// A force counts as outside its linearized cone when it is farther out than this, relative
/// to the larger of its contact's `max_force` and its own magnitude (round-off grows with
/// both).
const CONE_TOLERANCE: f64 = 1e-9;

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
            soft: grasp.contacts.iter().any(is_soft),
            exact: exact.then(|| ExactStats {
                min: f64::INFINITY,
                max: f64::NEG_INFINITY,
                gap_min: f64::INFINITY,
                gap_max: f64::NEG_INFINITY,
                approximation: grasp.cone_approximation.name(),
            }),
        }
    }

    /// The equilibrium residual of an answer, relative to the wrench, and its worst cone
    /// violation, relative to the larger of `max_force` and the force; an error when they
    /// cannot be computed in double precision (torques of huge forces overflow), as then
    /// nothing shows the answer is right.
    pub(super) fn measure(
        &mut self,
        table: &ForceTable,
        s: &WrenchSample,
        sol: &Solution,
    ) -> Result<(f64, f64), String> {
        // Both measures are relative, so an answer too large for the torques of its forces
        // is measured scaled down by a power of two (exact), as the methods solve it.
        let big = s
            .w_ext
            .iter()
            .chain(sol.forces.iter().flat_map(|f| f.numbers()))
            .fold(0.0f64, |m, x| m.max(x.abs()));
        if big > 1e150 && big.is_finite() {
            let c = 2f64.powi(100 - big.log2().ceil() as i32);
            let mut scaled = sol.clone();
            for x in scaled.forces.iter_mut().flat_map(|f| f.numbers_mut()) {
                *x *= c;
            }
            let sample = WrenchSample {
                t: s.t,
                w_ext: s.w_ext.map(|x| x * c),
            };
            return self.measure_exact(table, &sample, &scaled, sol.sigma);
        }
        self.measure_exact(table, s, sol, sol.sigma)
    }

    fn measure_exact(
        &mut self,
        table: &ForceTable,
        s: &WrenchSample,
        sol: &Solution,
        sigma: f64,
    ) -> Result<(f64, f64), String> {
        let grasp = table.grasp();
        // The resultant `Σ_i G_i f_i` (eq. 4), with a soft contact's torsion `tau_i n_i`.
        let mut sum: Vec6 = s.w_ext;
        for (f, c) in sol.forces.iter().zip(&grasp.contacts) {
            let w = c.wrench_with_torsion(&f.object, f.torsion);
            for (a, b) in sum.iter_mut().zip(w) {
                *a += b;
            }
        }
        let residual = norm(&sum) / norm(&s.w_ext).max(1e-300);

        // Each contact's distance outside the set its generators span (its linearized cone,
        // or a soft contact's limit surface), relative to the larger of its max_force and
        // its force; NaN when any is.
        let mut worst = 0.0f64;
        for (i, (f, c)) in sol.forces.iter().zip(&grasp.contacts).enumerate() {
            let v = grasp.violation(i, &f.local, f.torsion) / c.max_force.max(norm(&f.local));
            worst = if worst.is_nan() || v.is_nan() {
                f64::NAN
            } else {
                worst.max(v)
            };
        }
        if residual.is_finite() && worst.is_finite() {
            Ok((residual, worst))
        } else {
            Err(format!(
                "the answer (sigma = {}) cannot be checked in double precision: the torques of \
                 its forces overflow; give the wrench in larger units",
                Num(sigma)
            ))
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
        let contacts = &table.grasp().contacts;
        if sol.sigma > 1.0 {
            self.over_bound += 1;
            if sol
                .forces
                .iter()
                .zip(contacts)
                .any(|(f, c)| f.local[0] > c.max_force)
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
             linearized friction cone{} (worst {:.1e} of the larger of max_force and the force)",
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
