//! What every online method returns, and the interface they share.

use crate::cone;
use crate::error::{Error, Result};
use crate::linalg::Vec6;
use crate::table::ForceTable;
use std::fmt;
use std::str::FromStr;

/// One contact's force in its local frame `(n, o, t)` (eq. 1) and in the object frame.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
#[repr(C)]
pub struct ContactForce {
    /// `[f_n, f_o, f_t]`.
    pub local: [f64; 3],
    /// `[f_x, f_y, f_z]`.
    pub object: [f64; 3],
}

impl ContactForce {
    /// Adds `l` times an edge force `[n, o, t, x, y, z]` (local, then object frame).
    #[inline(always)]
    pub fn add_scaled(&mut self, l: f64, e: &[f64; 6]) {
        for (x, y) in self.local.iter_mut().chain(self.object.iter_mut()).zip(e) {
            *x += l * y;
        }
    }
}

/// Marks "no basis" in [`Solution::basis`] (methods that do not use bases).
pub const NO_BASIS: u32 = u32::MAX;

/// The answer for one instant. Allocate once with [`Solution::new`] and reuse: solving
/// writes into it without allocating.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// `sigma = Σ_i f_in / f_i^U` (eq. 3), the optimal value `p(w)` (eq. 13).
    pub sigma: f64,
    /// The solution vertex `l` (0-based index into [`ForceTable::vertices`]).
    pub vertex: u32,
    /// The simplicial basis that carries the force, or [`NO_BASIS`].
    pub basis: u32,
    /// The wrenches that carry force (the basis members), when [`Solution::basis`] is set.
    pub support: [u32; 6],
    /// Their coefficients `λ` (eq. 6), when [`Solution::basis`] is set.
    pub lambda: [f64; 6],
    /// Pivots (or vertex moves) taken for this instant.
    pub steps: u32,
    /// True when the step bound was hit and the exact fallback answered.
    pub fallback: bool,
    /// The contact forces, one per contact.
    pub forces: Vec<ContactForce>,
}

impl Solution {
    /// A solution buffer for a table's grasp.
    pub fn new(table: &ForceTable) -> Solution {
        Solution {
            sigma: 0.0,
            vertex: 0,
            basis: NO_BASIS,
            support: [0; 6],
            lambda: [0.0; 6],
            steps: 0,
            fallback: false,
            forces: vec![ContactForce::default(); table.contacts()],
        }
    }

    /// The resultant wrench `Σ_i G_i f_i` (eq. 4) of the forces, in the object frame.
    pub fn resultant(&self, table: &ForceTable) -> Vec6 {
        let mut w = [0.0; 6];
        for (f, c) in self.forces.iter().zip(&table.grasp().contacts) {
            let wi = c.wrench_of(&f.object);
            for (a, b) in w.iter_mut().zip(wi) {
                *a += b;
            }
        }
        w
    }

    /// The largest distance of a contact force outside its linearized friction cone,
    /// divided by that contact's `f_i^U`, and the contact (0-based).
    pub fn cone_violation(&self, table: &ForceTable) -> (f64, usize) {
        let sides = table.grasp().friction_sides;
        let mut worst = (0.0, 0);
        for (i, (f, c)) in self.forces.iter().zip(&table.grasp().contacts).enumerate() {
            let v = cone::violation(c.friction, sides, &f.local) / c.max_force;
            if v > worst.0 {
                worst = (v, i);
            }
        }
        worst
    }
}

/// An online method: maps the external wrench at one instant to optimal contact forces.
pub trait Method {
    /// The method's name as the command line writes it.
    fn name(&self) -> &'static str;
    /// Solves for the external wrench `w_ext` (the hand produces `w = −w_ext`, eq. 4).
    fn solve(&mut self, w_ext: &Vec6, out: &mut Solution) -> Result<()>;
    /// Forgets what the previous instants taught (the warm start).
    fn reset(&mut self);
    /// The warm-start state the next instant starts from (a basis or a vertex index),
    /// for methods that keep one.
    fn warm_state(&self) -> Option<u32> {
        None
    }
    /// Restores a state returned by [`Method::warm_state`] (`None`: as after `reset`).
    fn set_warm_state(&mut self, _state: Option<u32>) {}
}

/// The online methods, by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum MethodKind {
    /// The exact walk over simplicial bases (the default).
    Walk,
    /// Section IV-B and eq. 11 as published.
    Paper,
    /// `max_l w·u_l` over every vertex (eq. 17) and eq. 11.
    AllVertices,
    /// A linear program per instant.
    Simplex,
}

impl MethodKind {
    /// Every method, in the order of Table I plus the exact walk.
    pub const ALL: [MethodKind; 4] = [
        MethodKind::Simplex,
        MethodKind::AllVertices,
        MethodKind::Paper,
        MethodKind::Walk,
    ];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            MethodKind::Walk => "walk",
            MethodKind::Paper => "paper",
            MethodKind::AllVertices => "all-vertices",
            MethodKind::Simplex => "simplex",
        }
    }

    /// A solver of this kind over `table`.
    pub fn solver<'t>(self, table: &'t ForceTable) -> Box<dyn Method + 't> {
        match self {
            MethodKind::Walk => Box::new(crate::online::Solver::new(table)),
            MethodKind::Paper => Box::new(crate::baseline::PaperWalk::new(table)),
            MethodKind::AllVertices => Box::new(crate::baseline::AllVertices::new(table)),
            MethodKind::Simplex => Box::new(crate::baseline::Simplex::new(table)),
        }
    }
}

impl fmt::Display for MethodKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for MethodKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        MethodKind::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| Error::UnknownMethod(s.to_owned()))
    }
}

/// `w = −w_ext`, or an error if a component is not finite.
#[inline]
pub(crate) fn hand_wrench(w_ext: &Vec6) -> Result<Vec6> {
    if w_ext.iter().all(|x| x.is_finite()) {
        Ok(w_ext.map(|x| -x))
    } else {
        Err(Error::NonFiniteWrench(*w_ext))
    }
}
