//! The exact reference: the force distribution problem with every contact's exact set — the
//! circular friction cone of a point contact, the normal ray of a frictionless one, the
//! elliptic limit surface of a soft one — as a second-order cone program solved by
//! Clarabel.
//!
//! Contact `i` presses with the local force `f_i = [f_in, f_io, f_it]` (paper eq. 1) in its
//! frame `{n_i, o_i, t_i}`, and a soft contact also twists with a torsion `tau_i` about
//! `n_i`. The grasp balances the external wrench when
//! `Σ_i (G_i f_i + [0; tau_i n_i]) = −w_ext` (eq. 4, with the torsion's moment). Each
//! contact's forces lie in its exact set:
//!
//! - a point contact with friction `mu_i > 0`: the circular cone `f_io² + f_it² <= mu_i²
//!   f_in²`, `f_in >= 0` (eq. 2), no torsion;
//! - a frictionless contact (or a point contact with `mu_i = 0`): `f_in >= 0`, no
//!   tangential force, no torsion;
//! - a soft contact: the elliptic limit surface `(f_io² + f_it²)/mu_i² + (tau_i/mu_tau,i)²
//!   <= f_in²` (Howe and Cutkosky), `f_in >= 0`. With `mu_tau,i = 0` it is a point contact;
//!   with `mu_i = 0` it transmits `|tau_i| <= mu_tau,i f_in` and no tangential force.
//!
//! The least `sigma = Σ_i f_in / f_i^U` (eq. 3) under these constraints is `sigma_exact`:
//!
//! ```text
//! minimize    Σ_i f_in / f_i^U                                  (eq. 3)
//! subject to  Σ_i (G_i f_i + [0; tau_i n_i]) = −w_ext            (eq. 4)
//!             ||(f_io, f_it) / mu_i|| <= f_in                    (point, eq. 2: SOC(3))
//!             ||(f_io / mu_i, f_it / mu_i, tau_i / mu_tau,i)|| <= f_in
//!                                                                (soft: SOC(4))
//!             |tau_i / mu_tau,i| <= f_in,  f_io = f_it = 0       (soft, mu_i = 0)
//!             f_in >= 0,  f_io = f_it = tau_i = 0                (frictionless)
//! ```
//!
//! The exact sets are those of the contact models alone: the number of cone sides
//! (`friction_sides`) and the cone approximation of the linearized problem play no part.
//! The linearized problem of the rest of the crate replaces each set by the hull of its
//! generators (the primitive wrenches of [`Grasp::primitive_wrenches`]): inscribed generators lie on the exact set, so that
//! sigma is an upper bound on `sigma_exact`; circumscribed ones surround it, so that sigma
//! is a lower bound. This module is a reference for those bounds, not an online method:
//! each solve runs an interior-point method (tens of iterations, some allocation).
//! [`LinearizedSolver`] solves the linearized problem itself in the same way, an LP on the
//! grasp's primitive wrenches, for grasps whose table would be too large to build.
//!
//! **Scaling.** The solver works on `x_in = f_in / (f_i^U s)`, `y_io = f_io / (mu_i f_i^U
//! s)`, `y_it = f_it / (mu_i f_i^U s)` and `y_iτ = tau_i / (mu_tau,i f_i^U s)`, so that each
//! set is a standard cone (`||(y_io, y_it[, y_iτ])|| <= x_in`), where `s = |D w_ext|` and
//! `D = diag(1/F, 1/F, 1/F, 1/(F L), 1/(F L), 1/(F L))` with `F = max_i f_i^U` and `L =
//! max_i |r_i|`: the equilibrium rows are of order one, the right-hand side `−D w_ext / s`
//! is a unit vector, and the objective `Σ_i x_in = sigma / s`, so the solver's tolerances
//! ([`EXACT_TOLERANCE`] on the gap, [`EXACT_FEASIBILITY`] on the equilibrium and the cones)
//! are relative to the wrench.

use crate::error::{Error, Result};
use crate::grasp::Grasp;
use crate::linalg::Vec6;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus};
use graspforce_core::Error as CoreError;
use graspforce_core::solution::ContactForce;

mod linearized;
mod program;

/// The contact models whose exact sets this module solves with, and the cone
/// approximations whose bounds it brackets (the types of [`crate::Contact::model`] and
/// [`Grasp::cone_approximation`]), named here for callers that set them.
pub use linearized::LinearizedSolver;
use program::Program;

/// The tolerances of the exact reference on the duality gap (absolute and relative), in the
/// scaled units of the module docs: sigma to about 1e-10 of the wrench's scale.
pub const EXACT_TOLERANCE: f64 = 1e-10;

/// The tolerance of the exact reference on primal and dual feasibility (the equilibrium
/// and the cones), in the scaled units of the module docs. Looser than
/// [`EXACT_TOLERANCE`]: on programs whose cones are all tight at the optimum (a soft pinch),
/// the interior-point method's regularization leaves the equilibrium residual at a few
/// times 1e-10, and a tolerance of 1e-10 would refuse those answers.
pub const EXACT_FEASIBILITY: f64 = 1e-9;

/// The answer of a reference solver for one external wrench.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactSolution {
    /// `sigma = Σ_i f_in / f_i^U` (eq. 3) of the forces below: for [`ExactSolver`] the
    /// optimum with the exact cones and limit surfaces (`sigma_exact`), for
    /// [`LinearizedSolver`] the optimum with the grasp's generators.
    pub sigma: f64,
    /// The contact forces, one per contact, in the local frame `(n, o, t)` (eq. 1) and in
    /// the object frame, with the torsion about the normal (0 but for soft contacts).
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
    program: Program,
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
        tol_feas: EXACT_FEASIBILITY,
        max_iter: 400,
        presolve_enable: false,
        ..DefaultSettings::default()
    }
}

/// `D` of the module docs: forces divided by the largest force bound `F`, moments by `F`
/// and the largest contact distance `L` (1 when every contact is at the origin).
fn row_scale(grasp: &Grasp) -> Vec6 {
    let force = grasp
        .contacts()
        .iter()
        .map(|c| c.max_force())
        .fold(0.0, f64::max);
    let length = grasp
        .contacts()
        .iter()
        .map(|c| crate::linalg::norm3(&c.position()))
        .fold(0.0, f64::max);
    let length = if length > 0.0 { length } else { 1.0 };
    std::array::from_fn(|r| {
        if r < 3 {
            1.0 / force
        } else {
            1.0 / (force * length)
        }
    })
}

/// `D w_ext` divided by its norm `s`, and `s` (computed without overflow: scaled by its
/// largest entry first); `None` for a wrench that `D` makes zero.
fn scaled_wrench(row_scale: &Vec6, w_ext: &Vec6) -> Option<(Vec6, f64)> {
    let dw: Vec6 = std::array::from_fn(|r| row_scale[r] * w_ext[r]);
    let big = crate::scale::largest(&dw);
    if big == 0.0 {
        return None;
    }
    let scale = big * dw.iter().map(|x| (x / big).powi(2)).sum::<f64>().sqrt();
    Some((dw.map(|d| d / scale), scale))
}

/// Sets the equilibrium rows of `b` to `−D w_ext / s` and solves; the solver's answer when
/// it reached `Solved`.
fn solve_scaled<'s>(
    solver: &'s mut DefaultSolver<f64>,
    b: &mut Vec<f64>,
    unit: &Vec6,
    w_ext: &Vec6,
    method: &'static str,
) -> Result<&'s clarabel::solver::DefaultSolution<f64>> {
    for (b, d) in b.iter_mut().zip(unit) {
        *b = -d;
    }
    solver.update_b(b).map_err(|e| CoreError::Solver {
        method,
        message: format!("cannot update the cone program: {e}"),
    })?;
    solver.solve();
    let sol = &solver.solution;
    if sol.status != SolverStatus::Solved {
        return Err(Error::ExactNotSolved {
            status: sol.status.to_string(),
            iterations: sol.iterations,
            w_ext: *w_ext,
        });
    }
    Ok(sol)
}

/// An answer with every number finite, or [`CoreError::ResultNotFinite`].
fn finite(solution: ExactSolution, w_ext: &Vec6, method: &'static str) -> Result<ExactSolution> {
    let ok = solution.sigma.is_finite()
        && solution
            .forces
            .iter()
            .all(|f| f.numbers().all(|x| x.is_finite()));
    if ok {
        Ok(solution)
    } else {
        Err(CoreError::ResultNotFinite {
            method,
            w_ext: *w_ext,
        }
        .into())
    }
}

/// The answer to the zero wrench: no force, sigma 0.
fn zero_answer(m: usize) -> ExactSolution {
    ExactSolution {
        sigma: 0.0,
        forces: vec![ContactForce::default(); m],
        status: SolverStatus::Solved.to_string(),
        iterations: 0,
    }
}

impl ExactSolver {
    /// Sets up the cone program of a grasp (module docs): per contact, its variables in the
    /// order `x_n, y_o, y_t, y_tau` (those its exact set has); in Clarabel's form `A x + s =
    /// b`, `s` in the cone, the six equilibrium rows (zero cone), the linear rows of
    /// frictionless contacts and of soft contacts without friction (nonnegative cone), and
    /// one second-order cone per point contact with friction (`SOC(3)`) and per soft
    /// contact with friction and torsion (`SOC(4)`).
    pub fn new(grasp: &Grasp) -> Result<ExactSolver> {
        let row_scale = row_scale(grasp);
        let program = Program::new(grasp, &row_scale);
        let p = clarabel::algebra::CscMatrix::zeros((program.q.len(), program.q.len()));
        // Set up with a unit wrench along fz; every solve overwrites it.
        let mut b = vec![0.0; program.rows];
        b[2] = 1.0;
        let solver = DefaultSolver::new(&p, &program.q, &program.a, &b, &program.cones, settings())
            .map_err(|e| CoreError::Solver {
                method: "exact",
                message: format!("cannot set up the cone program: {e}"),
            })?;
        Ok(ExactSolver {
            grasp: grasp.clone(),
            program,
            row_scale,
            solver,
            b,
        })
    }

    /// The grasp this solver was set up for.
    pub fn grasp(&self) -> &Grasp {
        &self.grasp
    }

    /// `sigma_exact` and the optimal forces (with each soft contact's torsion) for the
    /// external wrench `w_ext` `[fx, fy, fz, tx, ty, tz]` (module docs).
    ///
    /// Errors: [`CoreError::NonFiniteWrench`] for a NaN or infinite component;
    /// [`Error::ExactNotSolved`] when the conic solver ends in any status but `Solved`
    /// (`PrimalInfeasible` when no forces in the exact sets balance the wrench);
    /// [`CoreError::ResultNotFinite`] when the answer overflows `f64`.
    pub fn solve(&mut self, w_ext: &Vec6) -> Result<ExactSolution> {
        if w_ext.iter().any(|x| !x.is_finite()) {
            return Err(CoreError::NonFiniteWrench(*w_ext).into());
        }
        let Some((unit, scale)) = scaled_wrench(&self.row_scale, w_ext) else {
            return Ok(zero_answer(self.grasp.len()));
        };
        let sol = solve_scaled(&mut self.solver, &mut self.b, &unit, w_ext, "exact")?;
        let (sets, first) = (&self.program.sets, &self.program.first);
        let mut sigma = 0.0;
        let forces: Vec<ContactForce> = self
            .grasp
            .contacts()
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let x = &sol.x[first[i]..first[i + 1]];
                let (local, torsion) = sets[i].force(x, scale * c.max_force());
                sigma += local[0] / c.max_force();
                ContactForce {
                    local,
                    object: c.to_object(&local),
                    torsion,
                }
            })
            .collect();
        let answer = ExactSolution {
            sigma,
            forces,
            status: sol.status.to_string(),
            iterations: sol.iterations,
        };
        finite(answer, w_ext, "exact")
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
    use crate::prelude::*;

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

    /// The two-finger soft pinch of the examples: fingertips at x = ±20 pressing along ∓x,
    /// mu = 0.8, mu_tau = 2, f^U = 15.
    fn pinch(mu_tau: f64) -> Grasp {
        let finger = |x: f64| {
            format!(
                "[[contacts]]\nmodel = \"soft\"\nposition = [{x}, 0.0, 0.0]\n\
                 normal = [{}, 0.0, 0.0]\nfriction = 0.8\ntorsional_friction = {mu_tau:?}\n\
                 max_force = 15.0\n",
                -x.signum()
            )
        };
        let text = format!("friction_sides = 8\n{}{}", finger(20.0), finger(-20.0));
        Grasp::from_toml_str(&text, "pinch").unwrap()
    }

    #[test]
    fn a_pinch_resists_a_twist_about_its_axis_by_torsion_alone() {
        // A torque T about the line through both fingertips: only the torsions act on it,
        // tau_1 (-x) + tau_2 (+x) = T with |tau_i| <= mu_tau f_n,i, and the normal forces
        // must cancel, so f_n = T / (2 mu_tau) at each and sigma = T / (mu_tau f^U).
        let mut solver = ExactSolver::new(&pinch(2.0)).unwrap();
        let s = solver.solve(&[0.0, 0.0, 0.0, -3.0, 0.0, 0.0]).unwrap();
        assert!((s.sigma - 0.1).abs() < 1e-9, "{}", s.sigma);
        for f in &s.forces {
            assert!((f.local[0] - 0.75).abs() < 1e-8, "{f:?}");
            assert!(f.local[1].abs() < 1e-8 && f.local[2].abs() < 1e-8, "{f:?}");
            assert!((f.torsion.abs() - 1.5).abs() < 1e-8, "{f:?}");
        }
        // Twice the torsional friction, half the cost.
        let s = ExactSolver::new(&pinch(4.0))
            .unwrap()
            .solve(&[0.0, 0.0, 0.0, -3.0, 0.0, 0.0])
            .unwrap();
        assert!((s.sigma - 0.05).abs() < 1e-9, "{}", s.sigma);
        // Without torsional friction they are point contacts, which cannot.
        let e = solve(&pinch(0.0), &[0.0, 0.0, 0.0, -3.0, 0.0, 0.0]).unwrap_err();
        assert!(
            matches!(&e, Error::ExactNotSolved { status, .. } if status.contains("Infeasible")),
            "{e}"
        );
    }

    /// One soft contact at the origin pressing along z: mu = 0.5, mu_tau = 0.1, f^U = 1.
    fn soft_pad(mu: f64) -> Grasp {
        Grasp::from_toml_str(
            &format!(
                "friction_sides = 4\n[[contacts]]\nmodel = \"soft\"\n\
                 position = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nfriction = {mu:?}\n\
                 torsional_friction = 0.1\nmax_force = 1.0\n"
            ),
            "pad",
        )
        .unwrap()
    }

    #[test]
    fn a_soft_contact_carries_what_its_limit_surface_holds() {
        // One contact: the equilibrium fixes its force and torsion, f = (0.3, 0, f_n) and
        // tau = 0.08, on the limit surface (0.3/0.5)² + (0.08/0.1)² = 1 when f_n = 1.
        let mut solver = ExactSolver::new(&soft_pad(0.5)).unwrap();
        let w = |f_n: f64| [-0.3, 0.0, -f_n, 0.0, 0.0, -0.08];
        let s = solver.solve(&w(1.01)).unwrap();
        assert!((s.sigma - 1.01).abs() < 1e-9, "{}", s.sigma);
        let f = s.forces[0];
        assert!((f.torsion - 0.08).abs() < 1e-9, "{f:?}");
        assert!(
            (f.local[1] - 0.3).abs() < 1e-9 && f.local[2].abs() < 1e-9,
            "{f:?}"
        );
        assert!((f.object[0] - 0.3).abs() < 1e-9, "{f:?}");
        assert!(solver.solve(&w(0.99)).is_err());
        // Without friction: torsion up to mu_tau f_n, and no tangential force at all.
        let mut solver = ExactSolver::new(&soft_pad(0.0)).unwrap();
        let s = solver.solve(&[0.0, 0.0, -1.0, 0.0, 0.0, 0.099]).unwrap();
        assert!(
            (s.forces[0].torsion + 0.099).abs() < 1e-9,
            "{:?}",
            s.forces[0]
        );
        assert!(solver.solve(&[0.0, 0.0, -1.0, 0.0, 0.0, 0.101]).is_err());
        assert!(solver.solve(&[0.01, 0.0, -1.0, 0.0, 0.0, 0.0]).is_err());
    }

    #[test]
    fn the_linearized_lp_pays_for_the_pyramid() {
        // The 4-sided pyramid of TWO has its edges along o and t: a diagonal load d (x + y)
        // needs |f_o| + |f_t| = d <= mu f_n at each finger, sigma = 2 (2 d) / 10, more than
        // the circular cone's 0.2; along x both cost 0.2.
        let g = Grasp::from_toml_str(TWO, "t").unwrap();
        let mut lp = LinearizedSolver::new(&g).unwrap();
        let s = lp.solve(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
        assert!((s.sigma - 0.2).abs() < 1e-9, "{}", s.sigma);
        let d = std::f64::consts::FRAC_1_SQRT_2;
        let s = lp.solve(&[d, d, 0.0, 0.0, 0.0, 0.0]).unwrap();
        assert!((s.sigma - 0.4 * d).abs() < 1e-9, "{}", s.sigma);
        let total: f64 = s.forces.iter().map(|f| f.object[0] + f.object[1]).sum();
        assert!((total + 2.0 * d).abs() < 1e-9, "{:?}", s.forces);
        // A wrench no generator set can make is an error that says so.
        let one = Grasp::from_toml_str(
            "friction_sides = 4\n[[contacts]]\nposition = [0.0, 0.0, 0.0]\n\
             normal = [0.0, 0.0, 1.0]\nfriction = 0.5\nmax_force = 1.0\n",
            "t",
        )
        .unwrap();
        let e = LinearizedSolver::new(&one)
            .unwrap()
            .solve(&[0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
            .unwrap_err();
        assert!(e.to_string().contains("not force-closure"), "{e}");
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
            Err(Error::Core(CoreError::NonFiniteWrench(_)))
        ));
    }
}
