//! The paper's walk as published (Section IV-B with eq. 11).

use super::{Method, MethodKind};
use crate::error::Result;
use crate::linalg::{Vec6, dot6};
use crate::mapped::write_mapped;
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
        let w = hand_wrench(w_ext)?;
        solve_scaled(&w, out, MethodKind::Paper, |w, out| self.solve_hand(w, out))
    }

    fn reset(&mut self) {
        self.current = 0;
    }
}

impl PaperWalk<'_> {
    /// The walk and the forces for the hand wrench `w`.
    fn solve_hand(&mut self, w: &Vec6, out: &mut Solution) -> Result<()> {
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
        write_mapped(t, l1, &w, v1, steps, out, MethodKind::Paper)?;
        self.current = l1 as u32;
        Ok(())
    }
}
