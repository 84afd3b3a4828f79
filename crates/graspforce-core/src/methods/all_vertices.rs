//! The maximum over every vertex (eq. 17), then the force maps (eq. 11).

use super::{Method, MethodKind};
use crate::error::Result;
use crate::linalg::Vec6;
use crate::mapped::write_mapped;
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
        let w = hand_wrench(w_ext)?;
        let t = self.table;
        solve_scaled(&w, out, MethodKind::AllVertices, |w, out| {
            let (l, sigma) = t.best_vertex(w);
            write_mapped(t, l as usize, w, sigma, 0, out, MethodKind::AllVertices)
        })
    }

    fn reset(&mut self) {}
}
