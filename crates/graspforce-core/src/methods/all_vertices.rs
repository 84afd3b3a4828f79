//! The maximum over every vertex (eq. 17), then the force maps (eq. 11).

use super::{Method, MethodKind};
use crate::error::Result;
use crate::linalg::Vec6;
use crate::mapped::{within_map_limit, write_mapped, write_mapped_within};
use crate::scale::{hand_wrench, solve_scaled};
use crate::solution::Solution;
use crate::table::ForceTable;

/// Eq. 17: `p(w) = max_l w·u_l` over every vertex, then `f_i = D_{i,l} w` (eq. 11).
#[derive(Debug, Clone)]
pub struct AllVertices<'t> {
    table: &'t ForceTable,
}

impl<'t> AllVertices<'t> {
    /// The method over `table`.
    pub fn new(table: &'t ForceTable) -> Self {
        AllVertices { table }
    }
}

impl Method for AllVertices<'_> {
    fn name(&self) -> &'static str {
        MethodKind::AllVertices.name()
    }

    fn solve(&mut self, w_ext: &Vec6, out: &mut Solution) -> Result<()> {
        let t = self.table;
        if !within_map_limit(t, w_ext) {
            return solve_tested(t, w_ext, out);
        }
        let w = w_ext.map(|x| -x);
        let (l, sigma) = t.best_vertex(&w);
        write_mapped_within(t, l as usize, &w, sigma, 0, out);
        Ok(())
    }

    fn reset(&mut self) {}
}

/// [`Method::solve`] for a wrench outside the table's bound: not finite, or large enough
/// that the answer is tested (and rescaled if it overflowed).
#[cold]
#[inline(never)]
fn solve_tested(t: &ForceTable, w_ext: &Vec6, out: &mut Solution) -> Result<()> {
    let w = hand_wrench(w_ext)?;
    solve_scaled(&w, out, MethodKind::AllVertices, |w, out| {
        let (l, sigma) = t.best_vertex(w);
        write_mapped(t, l as usize, w, sigma, 0, out, MethodKind::AllVertices)
    })
}
