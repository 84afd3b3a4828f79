//! The exact reference: the force distribution problem with the exact circular friction
//! cones, as a second-order cone program solved by Clarabel.
//!
//! With contact `i` pressing with the local force `f_i = [f_in, f_io, f_it]` (paper eq. 1)
//! in its frame `{n_i, o_i, t_i}`, the grasp balances the external wrench when
//! `Σ_i G_i f_i = −w_ext` (eq. 4), and Coulomb friction asks for `f_i` inside the circular
//! cone `sqrt(f_io² + f_it²) <= mu_i f_in` (eq. 2), which implies `f_in >= 0`. The least
//! `sigma = Σ_i f_in / f_i^U` (eq. 3) under these constraints is `sigma_exact`:
//!
//! ```text
//! minimize    Σ_i f_in / f_i^U
//! subject to  Σ_i G_i R_i f_i = −w_ext          (R_i = [n_i o_i t_i], eq. 4)
//!             ||(f_io, f_it)|| <= mu_i f_in      (eq. 2; mu_i > 0)
//!             f_io = f_it = 0,  f_in >= 0        (mu_i = 0: a frictionless contact)
//! ```
//!
//! The linearized problem of the rest of the crate replaces each cone by the pyramid of
//! eq. 5–9, whose edges lie on the cone, so its sigma is an upper bound on `sigma_exact`.
//! This module is a reference for that bound, not an online method: each solve runs an
//! interior-point method (tens of iterations, some allocation).
//!
//! **Scaling.** The solver works on `x_i = f_i / (f_i^U s)`, where `s = |D w_ext|` and
//! `D = diag(1/F, 1/F, 1/F, 1/(F L), 1/(F L), 1/(F L))` with `F = max_i f_i^U` and `L =
//! max_i |r_i|`: the equilibrium rows `D G_i R_i f_i^U` are of order one, the right-hand
//! side `−D w_ext / s` is a unit vector, and the objective `Σ_i x_in = sigma / s`, so the
//! solver's absolute and relative tolerances (1e-10) are relative to the wrench.

use crate::error::{Error, Result};
use crate::grasp::Grasp;
use crate::linalg::Vec6;
use crate::solution::ContactForce;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// The tolerances of the exact reference: the duality gap (absolute and relative) and the
/// primal and dual feasibility, in the scaled units of the module docs.
pub const EXACT_TOLERANCE: f64 = 1e-10;

/// The answer of the exact reference for one external wrench.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactSolution {
    /// `sigma_exact = Σ_i f_in / f_i^U` (eq. 3) of the forces below: the optimum with the
    /// exact circular cones (eq. 2).
    pub sigma: f64,
    /// The contact forces, one per contact, in the local frame `(n, o, t)` (eq. 1) and in
    /// the object frame.
    pub forces: Vec<ContactForce>,
    /// The conic solver's status by name; always `Solved` in an answer (any other status is
    /// [`Error::ExactNotSolved`]).
    pub status: String,
    /// Interior-point iterations taken (0 for the zero wrench, answered without the solver).
    pub iterations: u32,
}

/// The exact reference for one grasp: the second-order cone program of the module docs,
/// its structure (matrix, cones, scaling) set up once by [`ExactSolver::new`], re-solved
/// for each external wrench by [`ExactSolver::solve`].
pub struct ExactSolver {
    grasp: Grasp,
    /// The row scaling `D` of the equilibrium rows.
    row_scale: Vec6,
    solver: DefaultSolver<f64>,
    /// The right-hand side `b`; only its first six entries (the equilibrium) change.
    b: Vec<f64>,
}

impl std::fmt::Debug for ExactSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExactSolver")
            .field("contacts", &self.grasp.len())
            .field("row_scale", &self.row_scale)
            .finish_non_exhaustive()
    }
}

/// The solver's settings: quiet, tight tolerances, and no presolve (so that the
/// right-hand side can be updated in place between solves).
fn settings() -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        tol_gap_abs: EXACT_TOLERANCE,
        tol_gap_rel: EXACT_TOLERANCE,
        tol_feas: EXACT_TOLERANCE,
        max_iter: 400,
        presolve_enable: false,
        ..DefaultSettings::default()
    }
}

impl ExactSolver {
    /// Sets up the cone program of a grasp (module docs). The variables are
    /// `x = [x_1n, x_1o, x_1t, x_2n, ...]`; the rows are, in Clarabel's form `A x + s = b`,
    /// `s` in the cone: the six equilibrium rows and `x_io = x_it = 0` of frictionless
    /// contacts (zero cone), `x_in >= 0` of frictionless contacts (nonnegative cone), and
    /// `(mu_i x_in, x_io, x_it)` of each contact with friction (second-order cone).
    pub fn new(grasp: &Grasp) -> Result<ExactSolver> {
        let m = grasp.len();
        let n = 3 * m;
        let force = grasp
            .contacts
            .iter()
            .map(|c| c.max_force)
            .fold(0.0, f64::max);
        let length = grasp
            .contacts
            .iter()
            .map(|c| crate::linalg::norm3(&c.position))
            .fold(0.0, f64::max);
        let length = if length > 0.0 { length } else { 1.0 };
        let row_scale: Vec6 = std::array::from_fn(|r| {
            if r < 3 {
                1.0 / force
            } else {
                1.0 / (force * length)
            }
        });

        let frictionless: Vec<usize> = (0..m)
            .filter(|&i| grasp.contacts[i].friction == 0.0)
            .collect();
        let frictional: Vec<usize> = (0..m)
            .filter(|&i| grasp.contacts[i].friction != 0.0)
            .collect();

        let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
        let mut push = |r: usize, c: usize, v: f64| {
            if v != 0.0 {
                rows.push(r);
                cols.push(c);
                vals.push(v);
            }
        };
        // Equilibrium: column (i, a) is D G_i R_i f_i^U e_a.
        for (i, c) in grasp.contacts.iter().enumerate() {
            for a in 0..3 {
                let mut e = [0.0; 3];
                e[a] = c.max_force;
                let w = c.wrench_of(&c.to_object(&e));
                for r in 0..6 {
                    push(r, 3 * i + a, row_scale[r] * w[r]);
                }
            }
        }
        let mut row = 6;
        for &i in &frictionless {
            push(row, 3 * i + 1, -1.0);
            push(row + 1, 3 * i + 2, -1.0);
            row += 2;
        }
        let zero_rows = row;
        for &i in &frictionless {
            push(row, 3 * i, -1.0);
            row += 1;
        }
        for &i in &frictional {
            push(row, 3 * i, -grasp.contacts[i].friction);
            push(row + 1, 3 * i + 1, -1.0);
            push(row + 2, 3 * i + 2, -1.0);
            row += 3;
        }
        let rows_total = row;
        let a = CscMatrix::new_from_triplets(rows_total, n, rows, cols, vals);
        let p = CscMatrix::zeros((n, n));
        let q: Vec<f64> = (0..n).map(|k| if k % 3 == 0 { 1.0 } else { 0.0 }).collect();
        let mut cones = vec![SupportedConeT::ZeroConeT(zero_rows)];
        if !frictionless.is_empty() {
            cones.push(SupportedConeT::NonnegativeConeT(frictionless.len()));
        }
        cones.extend(
            frictional
                .iter()
                .map(|_| SupportedConeT::SecondOrderConeT(3)),
        );
        // Set up with a unit wrench along fz; every solve overwrites it.
        let mut b = vec![0.0; rows_total];
        b[2] = 1.0;
        let solver =
            DefaultSolver::new(&p, &q, &a, &b, &cones, settings()).map_err(|e| Error::Solver {
                method: "exact",
                message: format!("cannot set up the cone program: {e}"),
            })?;
        Ok(ExactSolver {
            grasp: grasp.clone(),
            row_scale,
            solver,
            b,
        })
    }

    /// The grasp this solver was set up for.
    pub fn grasp(&self) -> &Grasp {
        &self.grasp
    }

    /// `sigma_exact` and the optimal forces for the external wrench `w_ext`
    /// `[fx, fy, fz, tx, ty, tz]` (module docs).
    ///
    /// Errors: [`Error::NonFiniteWrench`] for a NaN or infinite component;
    /// [`Error::ExactNotSolved`] when the conic solver ends in any status but `Solved`
    /// (`PrimalInfeasible` when no forces in the exact cones balance the wrench);
    /// [`Error::ResultNotFinite`] when the answer overflows `f64`.
    pub fn solve(&mut self, w_ext: &Vec6) -> Result<ExactSolution> {
        if w_ext.iter().any(|x| !x.is_finite()) {
            return Err(Error::NonFiniteWrench(*w_ext));
        }
        let m = self.grasp.len();
        // s = |D w_ext|, computed without overflow: scaled by its largest entry first.
        let dw: Vec6 = std::array::from_fn(|r| self.row_scale[r] * w_ext[r]);
        let big = dw.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        if big == 0.0 {
            return Ok(ExactSolution {
                sigma: 0.0,
                forces: vec![ContactForce::default(); m],
                status: SolverStatus::Solved.to_string(),
                iterations: 0,
            });
        }
        let scale = big * dw.iter().map(|x| (x / big).powi(2)).sum::<f64>().sqrt();
        for (b, d) in self.b.iter_mut().zip(&dw) {
            *b = -d / scale;
        }
        self.solver.update_b(&self.b).map_err(|e| Error::Solver {
            method: "exact",
            message: format!("cannot update the cone program: {e}"),
        })?;
        self.solver.solve();
        let sol = &self.solver.solution;
        if sol.status != SolverStatus::Solved {
            return Err(Error::ExactNotSolved {
                status: sol.status.to_string(),
                iterations: sol.iterations,
                w_ext: *w_ext,
            });
        }
        let mut sigma = 0.0;
        let forces: Vec<ContactForce> = self
            .grasp
            .contacts
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let k = scale * c.max_force;
                let local = [k * sol.x[3 * i], k * sol.x[3 * i + 1], k * sol.x[3 * i + 2]];
                sigma += local[0] / c.max_force;
                ContactForce {
                    local,
                    object: c.to_object(&local),
                    torsion: 0.0,
                }
            })
            .collect();
        let finite = sigma.is_finite()
            && forces
                .iter()
                .all(|f| f.local.iter().chain(&f.object).all(|x| x.is_finite()));
        if !finite {
            return Err(Error::ResultNotFinite {
                method: "exact",
                w_ext: *w_ext,
            });
        }
        Ok(ExactSolution {
            sigma,
            forces,
            status: sol.status.to_string(),
            iterations: sol.iterations,
        })
    }
}

/// `sigma_exact` and the optimal forces of one grasp for one external wrench: a one-off
/// [`ExactSolver`]. To solve many wrenches on one grasp, keep an [`ExactSolver`].
pub fn solve(grasp: &Grasp, w_ext: &Vec6) -> Result<ExactSolution> {
    ExactSolver::new(grasp)?.solve(w_ext)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO: &str = r#"
friction_sides = 4
[[contacts]]
position = [0.0, 0.0, -1.0]
normal = [0.0, 0.0, 1.0]
friction = 0.5
max_force = 10.0
[[contacts]]
position = [0.0, 0.0, 1.0]
normal = [0.0, 0.0, -1.0]
friction = 0.5
max_force = 10.0
"#;

    #[test]
    fn a_squeeze_on_two_opposed_fingers_costs_its_weight_over_friction() {
        // A tangential load of 1 along x, shared by two opposed fingers with mu = 0.5:
        // the least normal force that carries it is 1 / (2 mu) per finger = 1, sigma =
        // 2 * 1 / 10, whatever the cone is (the load is along a cone edge direction).
        let g = Grasp::from_toml_str(TWO, "t").unwrap();
        let s = solve(&g, &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
        assert!((s.sigma - 0.2).abs() < 1e-9, "{}", s.sigma);
        // Along a diagonal the circular cone costs the same; the 4-sided pyramid more.
        let d = std::f64::consts::FRAC_1_SQRT_2;
        let s = solve(&g, &[d, d, 0.0, 0.0, 0.0, 0.0]).unwrap();
        assert!((s.sigma - 0.2).abs() < 1e-9, "{}", s.sigma);
        assert_eq!(s.status, "Solved");
    }

    #[test]
    fn an_unbalanced_wrench_names_the_status() {
        // Pulling the object off one finger: nothing in its cone can balance that.
        let one = Grasp::from_toml_str(
            "friction_sides = 4\n[[contacts]]\nposition = [0.0, 0.0, 0.0]\n\
             normal = [0.0, 0.0, 1.0]\nfriction = 0.5\nmax_force = 1.0\n",
            "t",
        )
        .unwrap();
        let e = solve(&one, &[0.0, 0.0, 1.0, 0.0, 0.0, 0.0]).unwrap_err();
        assert!(
            matches!(&e, Error::ExactNotSolved { status, .. } if status == "PrimalInfeasible"),
            "{e}"
        );
        assert!(e.to_string().contains("not force-closure"), "{e}");
    }

    #[test]
    fn a_frictionless_support_carries_only_along_its_normal() {
        // Resting on a frictionless support at the origin: a load along -z costs
        // |w| / f^U; any tangential load cannot be carried, and the same solver recovers.
        let support = Grasp::from_toml_str(
            "friction_sides = 4\n[[contacts]]\nposition = [0.0, 0.0, 0.0]\n\
             normal = [0.0, 0.0, 1.0]\nfriction = 0.0\nmax_force = 4.0\n",
            "t",
        )
        .unwrap();
        let mut solver = ExactSolver::new(&support).unwrap();
        let s = solver.solve(&[0.0, 0.0, -2.0, 0.0, 0.0, 0.0]).unwrap();
        assert!((s.sigma - 0.5).abs() < 1e-9, "{}", s.sigma);
        let f = s.forces[0];
        assert!(
            (f.local[0] - 2.0).abs() < 1e-9 && f.local[1].abs() < 1e-9,
            "{f:?}"
        );
        let e = solver.solve(&[0.1, 0.0, -2.0, 0.0, 0.0, 0.0]).unwrap_err();
        assert!(
            matches!(&e, Error::ExactNotSolved { status, .. } if status == "PrimalInfeasible"),
            "{e}"
        );
        let s = solver.solve(&[0.0, 0.0, -4.0, 0.0, 0.0, 0.0]).unwrap();
        assert!((s.sigma - 1.0).abs() < 1e-9, "{}", s.sigma);
    }

    #[test]
    fn a_solver_can_move_to_another_thread() {
        fn is_send<T: Send>() {}
        is_send::<ExactSolver>();
    }

    #[test]
    fn zero_and_non_finite_wrenches() {
        let g = Grasp::from_toml_str(TWO, "t").unwrap();
        let mut solver = ExactSolver::new(&g).unwrap();
        assert_eq!(solver.solve(&[0.0; 6]).unwrap().sigma, 0.0);
        assert!(matches!(
            solver.solve(&[f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0]),
            Err(Error::NonFiniteWrench(_))
        ));
    }
}
