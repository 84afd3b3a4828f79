//! The cone program of the exact reference: each contact's exact set in variables scaled so
//! that its cone is a standard one, and the matrix, cones and objective in Clarabel's form.

use crate::grasp::{Contact, ContactModel, Grasp};
use crate::linalg::Vec6;
use clarabel::algebra::CscMatrix;
use clarabel::solver::SupportedConeT;

/// The exact set of one contact, as the cone program holds it. Its variables are the
/// contact's unknowns divided by `f^U s` (`s` the wrench's scale, module docs of
/// [`crate::exact`]) and, for the tangential and torsional ones, by `mu` and `mu_tau`:
/// `x_n = f_n / (f^U s)`, `y_o = f_o / (mu f^U s)`, `y_t = f_t / (mu f^U s)`,
/// `y_tau = tau / (mu_tau f^U s)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum ExactSet {
    /// `x_n >= 0`, nothing else: a frictionless contact (or one whose friction is 0).
    Normal,
    /// `||(y_o, y_t)|| <= x_n`: the circular cone of eq. 2, `SOC(3)`.
    Cone { mu: f64 },
    /// `||(y_o, y_t, y_tau)|| <= x_n`: the elliptic limit surface
    /// `(f_o² + f_t²)/mu² + (tau/mu_tau)² <= f_n²`, `SOC(4)`.
    Soft { mu: f64, mu_tau: f64 },
    /// `|y_tau| <= x_n`: a soft contact without friction, pure torsion `|tau| <= mu_tau f_n`
    /// (two linear rows).
    Torsion { mu_tau: f64 },
}

impl ExactSet {
    /// A contact's exact set, from its model alone (the cone sides and the cone
    /// approximation of the linearized problem play no part): a soft contact with
    /// `mu_tau = 0` is a point contact, one with `mu = 0` transmits torsion alone, one with
    /// both 0 is frictionless.
    pub(crate) fn of(c: &Contact) -> ExactSet {
        let (mu, mu_tau) = (c.friction(), c.torsional_friction());
        match c.model() {
            ContactModel::Frictionless => ExactSet::Normal,
            ContactModel::Point if mu == 0.0 => ExactSet::Normal,
            ContactModel::Point => ExactSet::Cone { mu },
            ContactModel::Soft => match (mu > 0.0, mu_tau > 0.0) {
                (false, false) => ExactSet::Normal,
                (true, false) => ExactSet::Cone { mu },
                (false, true) => ExactSet::Torsion { mu_tau },
                (true, true) => ExactSet::Soft { mu, mu_tau },
            },
        }
    }

    /// The number of variables: `x_n`, then `y_o, y_t` (with friction), then `y_tau` (with
    /// torsion).
    pub(crate) fn len(self) -> usize {
        match self {
            ExactSet::Normal => 1,
            ExactSet::Torsion { .. } => 2,
            ExactSet::Cone { .. } => 3,
            ExactSet::Soft { .. } => 4,
        }
    }

    /// `(mu, mu_tau)`: the factors from the scaled variables back to `f_o, f_t` and `tau`
    /// (0 where the set has no such variable).
    pub(crate) fn factors(self) -> (f64, f64) {
        match self {
            ExactSet::Normal => (0.0, 0.0),
            ExactSet::Cone { mu } => (mu, 0.0),
            ExactSet::Soft { mu, mu_tau } => (mu, mu_tau),
            ExactSet::Torsion { mu_tau } => (0.0, mu_tau),
        }
    }

    /// The local force `[f_n, f_o, f_t]` and the torsion of the scaled variables `x` (this
    /// contact's slice), for `k = f^U s`.
    pub(crate) fn force(self, x: &[f64], k: f64) -> ([f64; 3], f64) {
        let (mu, mu_tau) = self.factors();
        match self {
            ExactSet::Normal => ([k * x[0], 0.0, 0.0], 0.0),
            ExactSet::Torsion { .. } => ([k * x[0], 0.0, 0.0], k * mu_tau * x[1]),
            ExactSet::Cone { .. } => ([k * x[0], k * mu * x[1], k * mu * x[2]], 0.0),
            ExactSet::Soft { .. } => ([k * x[0], k * mu * x[1], k * mu * x[2]], k * mu_tau * x[3]),
        }
    }

    /// The wrenches (eq. 4, with the torsion `[0; tau n]`) of one unit of each variable,
    /// before the row scaling: `f^U G_i e_n`, then `mu f^U G_i e_o` and `mu f^U G_i e_t`,
    /// then `mu_tau f^U [0; n_i]`.
    fn columns(self, c: &Contact) -> Vec<Vec6> {
        let (mu, mu_tau) = self.factors();
        let f = c.max_force();
        let unit = |a: usize, size: f64| {
            let mut e = [0.0; 3];
            e[a] = size;
            c.wrench_of(&c.to_object(&e))
        };
        let torsion = || c.wrench_with_torsion(&[0.0; 3], mu_tau * f);
        match self {
            ExactSet::Normal => vec![unit(0, f)],
            ExactSet::Torsion { .. } => vec![unit(0, f), torsion()],
            ExactSet::Cone { .. } => vec![unit(0, f), unit(1, mu * f), unit(2, mu * f)],
            ExactSet::Soft { .. } => vec![unit(0, f), unit(1, mu * f), unit(2, mu * f), torsion()],
        }
    }
}

/// The cone program `minimize qᵀx subject to A x + s = b, s ∈ K` of a grasp, in Clarabel's
/// form, with `b` zero but for the six equilibrium rows (set per wrench).
pub(crate) struct Program {
    /// Each contact's exact set, and where its variables start (`m + 1` entries, the total
    /// last).
    pub(crate) sets: Vec<ExactSet>,
    pub(crate) first: Vec<usize>,
    pub(crate) a: CscMatrix<f64>,
    pub(crate) q: Vec<f64>,
    pub(crate) cones: Vec<SupportedConeT<f64>>,
    /// Rows of `A` (and entries of `b`).
    pub(crate) rows: usize,
}

impl Program {
    /// The program of `grasp` with the equilibrium rows scaled by `row_scale` (`D` of the
    /// module docs of [`crate::exact`]). The rows are: the six equilibrium rows (zero
    /// cone); one row `x_n >= 0` per [`ExactSet::Normal`] contact and the two rows
    /// `x_n ∓ y_tau >= 0` per [`ExactSet::Torsion`] contact (one nonnegative cone); then,
    /// per [`ExactSet::Cone`] or [`ExactSet::Soft`] contact, its variables themselves in a
    /// second-order cone (`A = −I`, so `s = x`).
    pub(crate) fn new(grasp: &Grasp, row_scale: &Vec6) -> Program {
        let sets: Vec<ExactSet> = grasp.contacts().iter().map(ExactSet::of).collect();
        let mut first = Vec::with_capacity(sets.len() + 1);
        let mut n = 0;
        for s in &sets {
            first.push(n);
            n += s.len();
        }
        first.push(n);

        let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
        let mut push = |r: usize, c: usize, v: f64| {
            if v != 0.0 {
                rows.push(r);
                cols.push(c);
                vals.push(v);
            }
        };
        for (i, (s, c)) in sets.iter().zip(grasp.contacts()).enumerate() {
            for (j, w) in s.columns(c).iter().enumerate() {
                for r in 0..6 {
                    push(r, first[i] + j, row_scale[r] * w[r]);
                }
            }
        }
        let mut row = 6;
        for (i, s) in sets.iter().enumerate() {
            match s {
                ExactSet::Normal => {
                    push(row, first[i], -1.0);
                    row += 1;
                }
                ExactSet::Torsion { .. } => {
                    push(row, first[i], -1.0);
                    push(row, first[i] + 1, 1.0);
                    push(row + 1, first[i], -1.0);
                    push(row + 1, first[i] + 1, -1.0);
                    row += 2;
                }
                _ => {}
            }
        }
        let mut cones = vec![SupportedConeT::ZeroConeT(6)];
        if row > 6 {
            cones.push(SupportedConeT::NonnegativeConeT(row - 6));
        }
        for (i, s) in sets.iter().enumerate() {
            if matches!(s, ExactSet::Cone { .. } | ExactSet::Soft { .. }) {
                for j in 0..s.len() {
                    push(row + j, first[i] + j, -1.0);
                }
                row += s.len();
                cones.push(SupportedConeT::SecondOrderConeT(s.len()));
            }
        }
        let q = (0..n)
            .map(|k| if first.contains(&k) { 1.0 } else { 0.0 })
            .collect();
        Program {
            a: CscMatrix::new_from_triplets(row, n, rows, cols, vals),
            q,
            cones,
            rows: row,
            sets,
            first,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grasp::ContactSpec;

    fn contact(model: ContactModel, mu: f64, mu_tau: f64) -> Contact {
        let spec = ContactSpec {
            model,
            position: [0.0, 0.0, 1.0],
            normal: [0.0, 0.0, -1.0],
            friction: mu,
            max_force: 2.0,
            tangent: Some([1.0, 0.0, 0.0]),
            torsional_friction: (model == ContactModel::Soft).then_some(mu_tau),
            friction_sides: None,
        };
        crate::grasp::validate_contact(&spec, 1, "test").unwrap()
    }

    #[test]
    fn each_model_has_its_exact_set() {
        use ContactModel::*;
        assert_eq!(
            ExactSet::of(&contact(Frictionless, 0.0, 0.0)),
            ExactSet::Normal
        );
        assert_eq!(ExactSet::of(&contact(Point, 0.0, 0.0)), ExactSet::Normal);
        assert_eq!(
            ExactSet::of(&contact(Point, 0.5, 0.0)),
            ExactSet::Cone { mu: 0.5 }
        );
        assert_eq!(
            ExactSet::of(&contact(Soft, 0.5, 0.0)),
            ExactSet::Cone { mu: 0.5 }
        );
        assert_eq!(
            ExactSet::of(&contact(Soft, 0.0, 0.1)),
            ExactSet::Torsion { mu_tau: 0.1 }
        );
        assert_eq!(ExactSet::of(&contact(Soft, 0.0, 0.0)), ExactSet::Normal);
        assert_eq!(
            ExactSet::of(&contact(Soft, 0.5, 0.1)),
            ExactSet::Soft {
                mu: 0.5,
                mu_tau: 0.1
            }
        );
    }

    #[test]
    fn scaled_variables_map_back_to_forces() {
        let s = ExactSet::Soft {
            mu: 0.5,
            mu_tau: 0.1,
        };
        let (f, tau) = s.force(&[1.0, 0.6, -0.8, 0.25], 2.0);
        assert_eq!(f, [2.0, 0.6, -0.8]);
        assert!((tau - 0.05).abs() < 1e-15);
        // The torsion column is mu_tau f^U about the normal, no force.
        let c = contact(ContactModel::Soft, 0.5, 0.1);
        let cols = s.columns(&c);
        assert_eq!(cols.len(), 4);
        assert_eq!(cols[3], [0.0, 0.0, 0.0, 0.0, 0.0, -0.2]);
    }
}
