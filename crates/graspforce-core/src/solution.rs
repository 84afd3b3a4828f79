//! What every online method returns: the contact forces, sigma, the solution vertex, and
//! how the answer was reached.

use crate::linalg::Vec6;
use crate::table::{ForceTable, Generator};
use alloc::vec;
use alloc::vec::Vec;

/// One contact's force in its local frame `(n, o, t)` (eq. 1) and in the object frame,
/// and its torsion about the normal.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C)]
pub struct ContactForce {
    /// `[f_n, f_o, f_t]`.
    pub local: [f64; 3],
    /// `[f_x, f_y, f_z]`.
    pub object: [f64; 3],
    /// `tau_n`, the torsion about the normal `n` a soft contact transmits (0 for the other
    /// models).
    pub torsion: f64,
}

impl ContactForce {
    /// Adds `l` times a generator's contribution ([`Generator`]).
    #[inline(always)]
    pub fn add_scaled(&mut self, l: f64, e: &Generator) {
        for (x, y) in self
            .local
            .iter_mut()
            .chain(self.object.iter_mut())
            .zip(&e.force)
        {
            *x += l * y;
        }
        self.torsion += l * e.torsion;
    }

    /// Every number of the force: local, object frame, torsion.
    pub fn numbers(&self) -> impl Iterator<Item = &f64> {
        self.local
            .iter()
            .chain(&self.object)
            .chain(core::iter::once(&self.torsion))
    }

    /// Every number of the force, to change.
    pub fn numbers_mut(&mut self) -> impl Iterator<Item = &mut f64> {
        self.local
            .iter_mut()
            .chain(self.object.iter_mut())
            .chain(core::iter::once(&mut self.torsion))
    }
}

/// How an answer was reached, and so what it guarantees.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum Status {
    /// The walk reached a basis whose coordinates `λ = M_B^{-1} w` are all nonnegative:
    /// sigma is the optimum, every force lies in its linearized cone, and
    /// [`crate::Certificate::of`] proves it.
    #[default]
    Optimal,
    /// The walk hit its step bound or a face left unmatched, and the exact fallback (eq. 17,
    /// then the best basis of the optimal vertex) answered: optimal as well, with a
    /// certificate, but not as fast.
    Fallback,
    /// Forces from the vertex's force maps, `f_i = D_{i,l} w` (eq. 11): sigma is optimal,
    /// the forces are the least-norm split, which can leave a friction cone at a degenerate
    /// vertex. No basis, no certificate.
    ForceMap,
    /// Forces from a linear program's `λ` (the simplex method per instant). No basis, no
    /// certificate.
    LinearProgram,
}

/// The answer for one instant. Allocate once with [`Solution::new`] and reuse: solving
/// writes into it without allocating.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// `sigma = Σ_i f_in / f_i^U` (eq. 3), the optimal value `p(w)` (eq. 13).
    pub sigma: f64,
    /// The solution vertex `l` (0-based index into [`ForceTable::vertices`]).
    pub vertex: u32,
    /// The simplicial basis that carries the force, for the methods that walk bases.
    pub basis: Option<u32>,
    /// The wrenches that carry force (the basis members), when [`Solution::basis`] is set.
    pub support: [u32; 6],
    /// Their coefficients `λ` (eq. 6), when [`Solution::basis`] is set.
    pub lambda: [f64; 6],
    /// Pivots (or vertex moves) taken for this instant.
    pub steps: u32,
    /// How the answer was reached.
    pub status: Status,
    /// The contact forces, one per contact.
    pub forces: Vec<ContactForce>,
}

impl Solution {
    /// A solution buffer for a table's grasp.
    pub fn new(table: &ForceTable) -> Solution {
        Solution {
            sigma: 0.0,
            vertex: 0,
            basis: None,
            support: [0; 6],
            lambda: [0.0; 6],
            steps: 0,
            status: Status::Optimal,
            forces: vec![ContactForce::default(); table.contacts()],
        }
    }

    /// The resultant wrench `Σ_i G_i f_i` (eq. 4) of the forces and the soft contacts'
    /// torsions `tau_i n_i`, in the object frame.
    pub fn resultant(&self, table: &ForceTable) -> Vec6 {
        let mut w = [0.0; 6];
        for (f, c) in self.forces.iter().zip(table.grasp().contacts()) {
            let wi = c.wrench_with_torsion(&f.object, f.torsion);
            for (a, b) in w.iter_mut().zip(wi) {
                *a += b;
            }
        }
        w
    }

    /// The largest distance of a contact force outside the set its generators span (its
    /// linearized friction cone, or a soft contact's limit surface: [`Grasp::violation`]),
    /// divided by that contact's `f_i^U`, and the contact (0-based).
    ///
    /// [`Grasp::violation`]: crate::Grasp::violation
    pub fn cone_violation(&self, table: &ForceTable) -> (f64, usize) {
        let g = table.grasp();
        let mut worst = (0.0, 0);
        for (i, (f, c)) in self.forces.iter().zip(g.contacts()).enumerate() {
            let v = g.violation(i, &f.local, f.torsion) / c.max_force();
            if v > worst.0 {
                worst = (v, i);
            }
        }
        worst
    }
}
