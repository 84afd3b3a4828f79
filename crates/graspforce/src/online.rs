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

use crate::error::Result;
use crate::linalg::{Vec6, dot6, mat_vec6};
use crate::polytope::NO_NEIGHBOUR;
use crate::solution::{ContactForce, Method, Solution, hand_wrench};
use crate::table::ForceTable;

/// `λ_j` counts as negative below `−NEGATIVE · Σ|λ|`.
const NEGATIVE: f64 = 1e-12;

/// The exact online solver. Keeps the last solution basis for the next instant.
#[derive(Debug, Clone)]
pub struct Solver<'t> {
    table: &'t ForceTable,
    current: Option<u32>,
    max_steps: u32,
}

impl<'t> Solver<'t> {
    /// A solver with no warm start yet.
    pub fn new(table: &'t ForceTable) -> Solver<'t> {
        Solver {
            table,
            current: None,
            max_steps: default_step_bound(table),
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

    /// Solves one instant: `w = −w_ext`, walk to the optimal basis, then the forces.
    pub fn solve(&mut self, w_ext: &Vec6, out: &mut Solution) -> Result<()> {
        let w = hand_wrench(w_ext)?;
        let t = self.table;
        let bases = t.bases();
        let mut b = match self.current {
            Some(b) => b,
            None => cold_start(t, &w),
        };
        let mut steps = 0;
        let mut fallback = false;
        let lambda = loop {
            let basis = &bases[b as usize];
            let lambda = mat_vec6(&basis.inverse, &w);
            let (j, min) = most_negative(&lambda);
            let scale: f64 = lambda.iter().map(|x| x.abs()).sum();
            if min >= -NEGATIVE * scale {
                break lambda;
            }
            let next = basis.neighbour[j];
            if next == NO_NEIGHBOUR || steps >= self.max_steps {
                fallback = true;
                b = exact_basis(t, &w);
                break mat_vec6(&bases[b as usize].inverse, &w);
            }
            b = next;
            steps += 1;
        };
        self.current = Some(b);
        write_solution(t, b, &lambda, steps, fallback, out);
        Ok(())
    }
}

impl Method for Solver<'_> {
    fn name(&self) -> &'static str {
        "walk"
    }
    fn solve(&mut self, w_ext: &Vec6, out: &mut Solution) -> Result<()> {
        Solver::solve(self, w_ext, out)
    }
    fn reset(&mut self) {
        self.reset_warm_start();
    }
}

/// A bound no walk should reach: every basis at most once, and never more than 4096.
fn default_step_bound(t: &ForceTable) -> u32 {
    (t.bases().len() as u32).clamp(1, 4096)
}

#[inline(always)]
fn most_negative(lambda: &Vec6) -> (usize, f64) {
    let mut j = 0;
    let mut min = lambda[0];
    for (i, &x) in lambda.iter().enumerate().skip(1) {
        if x < min {
            min = x;
            j = i;
        }
    }
    (j, min)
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

/// Exact without walking: the optimal vertex by eq. 17, then its basis whose smallest
/// coordinate is largest (nonnegative, since the bases cover the facet).
fn exact_basis(t: &ForceTable, w: &Vec6) -> u32 {
    let (l, _) = t.best_vertex(w);
    let mut best = (t.bases_of(l as usize)[0], f64::NEG_INFINITY);
    for &b in t.bases_of(l as usize) {
        let lambda = mat_vec6(&t.bases()[b as usize].inverse, w);
        let min = most_negative(&lambda).1;
        if min > best.1 {
            best = (b, min);
        }
    }
    best.0
}

/// Forces from basis coordinates: `f_i = Σ_{k ∈ B, contact i} λ_k s_k` (eq. 6).
#[inline]
fn write_solution(
    t: &ForceTable,
    b: u32,
    lambda: &Vec6,
    steps: u32,
    fallback: bool,
    out: &mut Solution,
) {
    let basis = &t.bases()[b as usize];
    let edges = t.edges();
    out.forces.fill(ContactForce::default());
    let mut sigma = 0.0;
    for (&k, &l) in basis.members.iter().zip(lambda) {
        let e = &edges[k as usize];
        let f = &mut out.forces[e.contact as usize];
        for a in 0..3 {
            f.local[a] += l * e.local[a];
            f.object[a] += l * e.object[a];
        }
        sigma += l;
    }
    out.sigma = sigma;
    out.vertex = basis.facet;
    out.basis = b;
    out.support = basis.members;
    out.lambda = *lambda;
    out.steps = steps;
    out.fallback = fallback;
}
