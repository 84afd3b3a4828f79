//! The paper's walk as published (Section IV-B with eq. 11).

use super::{Method, MethodKind};
use crate::error::Result;
use crate::linalg::{Vec6, dot6};
use crate::mapped::{within_map_limit, write_mapped, write_mapped_within};
use crate::scale::{hand_wrench, solve_scaled};
use crate::solution::Solution;
use crate::table::ForceTable;

/// Section IV-B as published: from the previous solution vertex, move to the first
/// neighbour with a larger `w·u_l` until none is larger; then `f_i = D_{i,l} w` (eq. 11).
/// At a degenerate vertex eq. 11 is the least-norm split, which can leave a friction cone.
#[derive(Debug, Clone)]
pub struct PaperWalk<'t> {
    table: &'t ForceTable,
    current: u32,
}

impl<'t> PaperWalk<'t> {
    /// Starts at vertex 0 (step 4 allows any).
    pub fn new(table: &'t ForceTable) -> Self {
        PaperWalk { table, current: 0 }
    }

    /// The vertex the next instant starts from (the previous solution vertex).
    pub fn warm_start(&self) -> u32 {
        self.current
    }

    /// Sets the vertex the next instant starts from (0 if `l` is not a vertex).
    pub fn set_warm_start(&mut self, l: u32) {
        self.current = if (l as usize) < self.table.vertices().len() {
            l
        } else {
            0
        };
    }
}

impl Method for PaperWalk<'_> {
    fn name(&self) -> &'static str {
        MethodKind::Paper.name()
    }

    fn solve(&mut self, w_ext: &Vec6, out: &mut Solution) -> Result<()> {
        // A sum within the table's bound proves `w_ext` finite (the sum is NaN or infinite
        // otherwise) and every number of the answer finite: no test after the forces.
        // Other wrenches take the tested path, which rescales an answer that overflowed.
        if !within_map_limit(self.table, w_ext) {
            return self.solve_tested(w_ext, out);
        }
        let w = w_ext.map(|x| -x);
        let (l, sigma, steps) = self.walk(&w);
        write_mapped_within(self.table, l, &w, sigma, steps, out);
        self.current = l as u32;
        Ok(())
    }

    fn reset(&mut self) {
        self.current = 0;
    }
}

impl PaperWalk<'_> {
    /// [`Method::solve`] for a wrench outside the table's bound: not finite, or large
    /// enough that the answer is tested (and rescaled if it overflowed).
    #[cold]
    #[inline(never)]
    fn solve_tested(&mut self, w_ext: &Vec6, out: &mut Solution) -> Result<()> {
        let w = hand_wrench(w_ext)?;
        solve_scaled(&w, out, MethodKind::Paper, |w, out| self.solve_hand(w, out))
    }

    /// The walk and the tested forces for the hand wrench `w`.
    fn solve_hand(&mut self, w: &Vec6, out: &mut Solution) -> Result<()> {
        let (l1, v1, steps) = self.walk(w);
        write_mapped(self.table, l1, w, v1, steps, out, MethodKind::Paper)?;
        self.current = l1 as u32;
        Ok(())
    }

    /// From the previous solution vertex, to the first neighbour with a larger `w·u_l`
    /// until none is larger: the vertex, its `w·u_l` (sigma) and the steps taken.
    #[inline(always)]
    fn walk(&self, w: &Vec6) -> (usize, f64, u32) {
        let w = *w;
        let t = self.table;
        let vertices = t.vertices();
        let mut l1 = self.current as usize;
        let mut v1 = dot6(&w, &vertices[l1]);
        let mut steps = 0;
        'walk: loop {
            for &l2 in t.neighbours(l1) {
                let v2 = dot6(&w, &vertices[l2 as usize]);
                if v2 > v1 {
                    l1 = l2 as usize;
                    v1 = v2;
                    steps += 1;
                    continue 'walk;
                }
            }
            break;
        }
        (l1, v1, steps)
    }
}
