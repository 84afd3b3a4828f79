//! The linearized problem without a table: the LP of eq. 7–8 on a grasp's primitive
//! wrenches, solved by Clarabel's interior-point method. It answers what the walk on the
//! grasp's table answers, for grasps whose table would be too large to build (a soft
//! contact with many sides has hundreds of generators).

use super::{ExactSolution, finite, row_scale, scaled_wrench, settings, solve_scaled, zero_answer};
use crate::error::{Error, Result};
use crate::grasp::{Grasp, PrimitiveWrenches};
use crate::linalg::Vec6;
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSolver, SupportedConeT};
use graspforce_core::Error as CoreError;
use graspforce_core::solution::ContactForce;

/// The LP `minimize Σ_k λ_k subject to Σ_k λ_k w_k = −w_ext, λ >= 0` (eq. 7–8) on the
/// primitive wrenches `w_k` of a grasp (eq. 9, with a soft contact's torsion), set up once
/// and re-solved per wrench. Each generator has `f_n = f^U` (so `Σ λ_k` is sigma, eq. 3);
/// the variables are `λ_k / s` and the equilibrium rows are scaled by `D`, as in the module
/// docs of [`crate::exact`]. The generators, and so the answer, follow the grasp's cone
/// sides and cone approximation: an inscribed grasp gives an upper bound on
/// `sigma_exact`, a circumscribed one a lower bound.
pub struct LinearizedSolver {
    grasp: Grasp,
    wrenches: PrimitiveWrenches,
    row_scale: Vec6,
    solver: DefaultSolver<f64>,
    b: Vec<f64>,
}

impl std::fmt::Debug for LinearizedSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LinearizedSolver")
            .field("contacts", &self.grasp.len())
            .field("wrenches", &self.wrenches.len())
            .finish_non_exhaustive()
    }
}

impl LinearizedSolver {
    /// Sets up the LP of a grasp's primitive wrenches: the six equilibrium rows (zero
    /// cone), then `λ >= 0` (nonnegative cone).
    pub fn new(grasp: &Grasp) -> Result<LinearizedSolver> {
        let row_scale = row_scale(grasp);
        let wrenches = grasp.primitive_wrenches();
        let k = wrenches.len();
        let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
        for (j, w) in wrenches.wrench.iter().enumerate() {
            for r in 0..6 {
                let v = row_scale[r] * w[r];
                if v != 0.0 {
                    rows.push(r);
                    cols.push(j);
                    vals.push(v);
                }
            }
            rows.push(6 + j);
            cols.push(j);
            vals.push(-1.0);
        }
        let a = CscMatrix::new_from_triplets(6 + k, k, rows, cols, vals);
        let p = CscMatrix::zeros((k, k));
        let q = vec![1.0; k];
        let cones = [
            SupportedConeT::ZeroConeT(6),
            SupportedConeT::NonnegativeConeT(k),
        ];
        let mut b = vec![0.0; 6 + k];
        b[2] = 1.0;
        let solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings()).map_err(|e| {
            CoreError::Solver {
                method: "linearized",
                message: format!("cannot set up the linear program: {e}"),
            }
        })?;
        Ok(LinearizedSolver {
            grasp: grasp.clone(),
            wrenches,
            row_scale,
            solver,
            b,
        })
    }

    /// The grasp this solver was set up for.
    pub fn grasp(&self) -> &Grasp {
        &self.grasp
    }

    /// sigma of the linearized problem and its forces, `f_i = Σ_k λ_k s_k` and `tau_i =
    /// Σ_k λ_k tau_k` over contact `i`'s generators, for the external wrench `w_ext`.
    ///
    /// Errors: [`CoreError::NonFiniteWrench`] for a NaN or infinite component;
    /// [`CoreError::Solver`] when the interior-point method ends in any status but `Solved`
    /// (`PrimalInfeasible` when the grasp's generators cannot balance the wrench);
    /// [`CoreError::ResultNotFinite`] when the answer overflows `f64`.
    pub fn solve(&mut self, w_ext: &Vec6) -> Result<ExactSolution> {
        if w_ext.iter().any(|x| !x.is_finite()) {
            return Err(CoreError::NonFiniteWrench(*w_ext).into());
        }
        let m = self.grasp.len();
        let Some((unit, scale)) = scaled_wrench(&self.row_scale, w_ext) else {
            return Ok(zero_answer(m));
        };
        let sol = solve_scaled(&mut self.solver, &mut self.b, &unit, w_ext, "linearized").map_err(
            |e| match e {
                Error::ExactNotSolved {
                    status,
                    iterations,
                    w_ext,
                } => Error::Core(CoreError::Solver {
                    method: "linearized",
                    message: format!(
                        "the interior-point method stopped with status {status} after \
                         {iterations} iterations for the external wrench {w_ext:?}{}",
                        if status.contains("PrimalInfeasible") {
                            ": no combination of the grasp's generators balances it (not \
                             force-closure for this wrench)"
                        } else {
                            ""
                        }
                    ),
                }),
                e => e,
            },
        )?;
        let pw = &self.wrenches;
        let mut forces = vec![ContactForce::default(); m];
        let mut sigma = 0.0;
        for (i, f) in forces.iter_mut().enumerate() {
            let c = &self.grasp.contacts()[i];
            for k in pw.of_contact(i) {
                // Round-off may leave a coefficient just below zero.
                let l = scale * sol.x[k].max(0.0);
                for a in 0..3 {
                    f.local[a] += l * pw.local[k][a];
                }
                f.torsion += l * pw.torsion[k];
            }
            f.object = c.to_object(&f.local);
            sigma += f.local[0] / c.max_force();
        }
        let answer = ExactSolution {
            sigma,
            forces,
            status: sol.status.to_string(),
            iterations: sol.iterations,
        };
        finite(answer, w_ext, "linearized")
    }
}
