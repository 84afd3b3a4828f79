//! The online phase: the exact, warm-started walk over simplicial bases.
//!
//! At basis `B` the coordinates `λ = M_B^{-1} w` (eq. 10 for a simplicial facet) are the
//! force coefficients. If all are nonnegative, `λ` is optimal: primal feasible
//! (`λ >= 0`, `W λ = w`) with the same value as the dual vertex `u_B` of eq. 14
//! (`Σ λ = w·u_B`). Otherwise a coordinate `λ_j < 0` says the step that drops `b_j` raises
//! `w·u`; its ratio test was done offline, so the step is one table look-up. The bases
//! form the lexicographic triangulation, so each step strictly increases the perturbed
//! objective `Σ_j λ_j (1 + ε^{b_j + 1})`: no basis is visited twice and the walk ends.
//!
//! Reads a [`ForceTable`] and nothing else; never allocates.

use super::{Method, MethodKind};
use crate::error::{Error, Result};
use crate::linalg::{Vec6, dot6};
use crate::polytope::NO_NEIGHBOUR;
use crate::scale::{Finite, hand_wrench, unit_scaled};
use crate::solution::{ContactForce, Solution, Status};
use crate::table::ForceTable;
use alloc::format;

/// `λ_j` counts as negative below `−NEGATIVE · Σ|λ|`.
const NEGATIVE: f64 = 1e-12;

/// The exact online walk (Section IV-B, stepping between simplicial bases of eq. 14): the
/// default method. Keeps the last solution basis for the next instant.
#[derive(Debug, Clone)]
pub struct Walk<'t> {
    table: &'t ForceTable,
    current: Option<u32>,
    max_steps: u32,
    /// The largest `Σ_j |λ_j|` whose forces are surely finite (the table's, computed once).
    lambda_limit: f64,
    /// The largest `Σ_c |w_c|` whose answer is surely finite (the table's).
    wrench_limit: f64,
}

/// The former name of [`Walk`], kept for this release.
#[deprecated(since = "0.2.0", note = "renamed `Walk`")]
pub type Solver<'t> = Walk<'t>;

impl<'t> Walk<'t> {
    /// A solver with no warm start yet.
    pub fn new(table: &'t ForceTable) -> Walk<'t> {
        Walk {
            table,
            current: None,
            max_steps: default_step_bound(table),
            lambda_limit: table.lambda_limit(),
            wrench_limit: table.walk_wrench_limit(),
        }
    }

    /// The walk's step bound; past it the exact fallback (eq. 17, then the bases of the
    /// optimal vertex) answers.
    pub fn max_steps(&self) -> u32 {
        self.max_steps
    }

    /// Sets the step bound.
    pub fn set_max_steps(&mut self, steps: u32) {
        self.max_steps = steps;
    }

    /// The basis the next instant starts from, if any.
    pub fn warm_start(&self) -> Option<u32> {
        self.current
    }

    /// Forgets the warm start: the next instant is a cold start from the seeds.
    pub fn reset_warm_start(&mut self) {
        self.current = None;
    }

    /// Sets the basis the next instant starts from, as [`Walk::warm_start`] returned it
    /// (`None`, or a basis the table does not have: a cold start).
    pub fn set_warm_start(&mut self, basis: Option<u32>) {
        self.current = basis.filter(|&b| (b as usize) < self.table.bases().len());
    }

    /// Solves one instant: `w = −w_ext`, walk to the optimal basis, then the forces.
    ///
    /// Errors, after which the warm start is kept and the next instant can be solved:
    /// [`Error::NonFiniteWrench`] for a NaN or infinite component of `w_ext`, and
    /// [`Error::ResultNotFinite`] when `w_ext` is so large that sigma or a force is not
    /// finite in `f64` (`out` then holds no answer to use).
    pub fn solve(&mut self, w_ext: &Vec6, out: &mut Solution) -> Result<()> {
        // One test before the walk instead of two around it: a sum within the table's
        // bound proves `w_ext` finite (the sum is NaN or infinite otherwise) and every
        // number of the answer finite, at any basis. Other wrenches take the tested path.
        let size = w_ext.iter().fold(0.0, |s, x| s + x.abs());
        let within = size <= self.wrench_limit; // false for NaN
        if !within {
            return self.solve_tested(w_ext, out);
        }
        let w = w_ext.map(|x| -x);
        let t = self.table;
        let b = match self.current {
            Some(b) => b,
            None => cold_start(t, &w),
        };
        let walked = walk(t, b, &w, self.max_steps);
        if walked.status == Status::Fallback {
            uncovered(&walked.lambda, w_ext)?;
        }
        self.current = Some(walked.basis);
        write_solution(t, &walked, out);
        Ok(())
    }
}

impl Walk<'_> {
    /// [`Walk::solve`] for a wrench outside the table's bound: not finite, or large
    /// enough that the answer is tested after the walk (and rescaled if it overflowed).
    #[cold]
    #[inline(never)]
    fn solve_tested(&mut self, w_ext: &Vec6, out: &mut Solution) -> Result<()> {
        let w = hand_wrench(w_ext)?;
        let t = self.table;
        let b = match self.current {
            Some(b) => b,
            None => cold_start(t, &w),
        };
        let walked = walk(t, b, &w, self.max_steps);
        // One test covers every number of the answer: each force component is at most
        // Σ|λ_j| times the largest edge component, and sigma at most Σ|λ_j| (false for NaN).
        let size = walked.lambda.iter().fold(0.0, |s, x| s + x.abs());
        if size > self.lambda_limit || size.is_nan() {
            return self.rescaled(b, &w, w_ext, out);
        }
        if walked.status == Status::Fallback {
            uncovered(&walked.lambda, w_ext)?;
        }
        self.current = Some(walked.basis);
        write_solution(t, &walked, out);
        Ok(())
    }

    /// The walk again for a wrench so large that `M_B^{-1} w` overflowed on the way, or
    /// whose answer may be near `f64::MAX`: the LP is homogeneous (`λ(c w) = c λ(w)`), so
    /// the walk is run on `w` scaled by a power of two to a largest component near 1
    /// (exactly), `λ` is scaled back and the answer written; an error if a number of it is
    /// not finite. Off the usual path: it costs nothing unless needed.
    #[cold]
    fn rescaled(&mut self, start: u32, w: &Vec6, w_ext: &Vec6, out: &mut Solution) -> Result<()> {
        let too_large = || Error::ResultNotFinite {
            method: MethodKind::Walk.name(),
            w_ext: *w_ext,
        };
        let (unit, factor) = unit_scaled(w).ok_or_else(too_large)?;
        let walked = walk(self.table, start, &unit, self.max_steps);
        if walked.status == Status::Fallback {
            uncovered(&walked.lambda, w_ext)?;
        }
        let walked = Walked {
            lambda: walked.lambda.map(|x| x * factor),
            ..walked
        };
        write_solution(self.table, &walked, out);
        // Every number, each tested.
        let mut finite = Finite::new();
        finite.add(out.sigma);
        for x in out.forces.iter().flat_map(|f| f.numbers()) {
            finite.add(*x);
        }
        if !finite.holds() {
            return Err(too_large());
        }
        self.current = Some(walked.basis);
        Ok(())
    }
}

/// The exact fallback's answer must have `λ >= 0` to 1e-9 of `Σ|λ|`: the bases of a
/// vertex cover its facet, so one of them does (for a table the loader accepted, this is
/// proved; see [`crate::table_file`]). Otherwise the table is numerically defeated and the
/// answer is an error, never a row reported as optimal.
#[cold]
fn uncovered(lambda: &Vec6, w_ext: &Vec6) -> Result<()> {
    let scale: f64 = lambda.iter().map(|x| x.abs()).sum();
    let min = lambda.iter().copied().fold(f64::INFINITY, f64::min);
    if min >= -1e-9 * scale {
        Ok(())
    } else {
        Err(Error::Inaccurate {
            method: MethodKind::Walk.name(),
            w_ext: *w_ext,
            problem: format!(
                "no basis of the optimal vertex has nonnegative coordinates (the smallest is \
                 {min:e} of {scale:e}), so the table's bases do not cover that facet; \
                 rebuild the table"
            ),
        })
    }
}

impl Method for Walk<'_> {
    fn name(&self) -> &'static str {
        MethodKind::Walk.name()
    }
    fn solve(&mut self, w_ext: &Vec6, out: &mut Solution) -> Result<()> {
        Walk::solve(self, w_ext, out)
    }
    fn reset(&mut self) {
        self.reset_warm_start();
    }
}

/// Where a walk ended.
struct Walked {
    basis: u32,
    lambda: Vec6,
    steps: u32,
    status: Status,
}

/// The walk from basis `b` to a basis whose coordinates of `w` are all nonnegative; past
/// `max_steps`, or at a face left unmatched, the exact fallback.
#[inline(always)]
fn walk(t: &ForceTable, mut b: u32, w: &Vec6, max_steps: u32) -> Walked {
    let bases = t.bases();
    let mut steps = 0;
    loop {
        let basis = &bases[b as usize];
        let lambda = basis.coordinates(w);
        if lambda.iter().fold(f64::INFINITY, |m, &x| m.min(x)) >= 0.0 {
            return Walked {
                basis: b,
                lambda,
                steps,
                status: Status::Optimal,
            };
        }
        let j = most_negative(&lambda);
        let scale: f64 = lambda.iter().map(|x| x.abs()).sum();
        if lambda[j] >= -NEGATIVE * scale {
            return Walked {
                basis: b,
                lambda,
                steps,
                status: Status::Optimal,
            };
        }
        let next = basis.neighbour[j];
        if next == NO_NEIGHBOUR || steps >= max_steps {
            let b = t.optimal_basis(w);
            let lambda = bases[b as usize].coordinates(w);
            return Walked {
                basis: b,
                lambda,
                steps,
                status: Status::Fallback,
            };
        }
        b = next;
        steps += 1;
    }
}

/// A bound no walk should reach: every basis at most once, and never more than 4096.
fn default_step_bound(t: &ForceTable) -> u32 {
    (t.bases().len() as u32).clamp(1, 4096)
}

/// The slot of the smallest coordinate.
#[inline(always)]
fn most_negative(lambda: &Vec6) -> usize {
    let mut j = 0;
    for i in 1..6 {
        if lambda[i] < lambda[j] {
            j = i;
        }
    }
    j
}

/// The first instant: start from the seed whose vertex is best for `w`.
fn cold_start(t: &ForceTable, w: &Vec6) -> u32 {
    let mut best = (0u32, f64::NEG_INFINITY);
    for s in t.seeds() {
        let v = dot6(w, &s.vertex);
        if v > best.1 {
            best = (s.basis, v);
        }
    }
    best.0
}

/// Forces from basis coordinates: `f_i = Σ_{k ∈ B, contact i} λ_k s_k` (eq. 6).
///
/// Basis members are sorted by wrench index and wrench indices are grouped by contact, so
/// the members of one contact are consecutive: one pass over the six members sums each
/// contact's force and writes it once, when the next contact's members begin or at the
/// end; contacts without a member are written as zero.
#[inline(always)]
fn write_solution(t: &ForceTable, walked: &Walked, out: &mut Solution) {
    let Walked {
        basis: b,
        ref lambda,
        steps,
        status,
    } = *walked;
    let basis = &t.bases()[b as usize];
    let generators = t.generators();
    let forces = &mut out.forces[..];
    let mut c = 0;
    let mut sum = ContactForce::default();
    for j in 0..6 {
        let cj = basis.contacts[j] as usize;
        debug_assert!(cj >= c, "basis members must be grouped by contact");
        if cj > c {
            forces[c] = sum;
            forces[c + 1..cj].fill(ContactForce::default());
            sum = ContactForce::default();
            c = cj;
        }
        sum.add_scaled(lambda[j], &generators[basis.members[j] as usize]);
    }
    forces[c] = sum;
    forces[c + 1..].fill(ContactForce::default());
    out.sigma = lambda.iter().sum();
    out.vertex = basis.facet;
    out.basis = Some(b);
    out.support = basis.members;
    out.lambda = *lambda;
    out.steps = steps;
    out.status = status;
}
