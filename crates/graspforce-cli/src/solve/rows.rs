//! What `solve` writes for one instant: the CSV header and rows, and the certificate's JSON
//! line.

use crate::output::Num;
use graspforce::{Certificate, ForceTable, Solution, WrenchSample};
use serde_json::json;
use std::fmt::Write as _;

/// A row is written only when every number of it is finite.
pub(super) fn finite(sol: &Solution) -> Result<(), String> {
    let forces = sol
        .forces
        .iter()
        .flat_map(|f| f.local.iter().chain(&f.object));
    if sol.sigma.is_finite() && forces.clone().all(|x| x.is_finite()) {
        return Ok(());
    }
    let worst = forces.fold(0.0f64, |m, x| if x.is_finite() { m } else { *x });
    Err(format!(
        "the answer is not finite (sigma = {}, a force component {}): the wrench is too large \
         for double precision; give it in larger units",
        Num(sol.sigma),
        Num(worst)
    ))
}

pub(super) fn header(m: usize) -> String {
    let mut h = String::from("t,sigma,vertex");
    for i in 1..=m {
        for c in ["n", "o", "t", "x", "y", "z"] {
            let _ = write!(h, ",f{i}_{c}");
        }
    }
    h
}

/// One CSV row, with its line end, every number in its shortest exact form.
pub(super) fn csv_row(r: &mut String, t: f64, sol: &Solution) {
    let _ = write!(r, "{},{},{}", Num(t), Num(sol.sigma), sol.vertex);
    for f in &sol.forces {
        for &x in f.local.iter().chain(&f.object) {
            let _ = write!(r, ",{}", Num(x));
        }
    }
    r.push('\n');
}

/// One JSON line: the instant, its answer, and the evidence that it is optimal.
pub(super) fn certificate_line(
    table: &ForceTable,
    s: &WrenchSample,
    sol: &Solution,
) -> Result<String, String> {
    let c = Certificate::of(table, &s.w_ext, sol).ok_or_else(|| {
        format!(
            "the walk's answer has no basis to certify (status {:?})",
            sol.status
        )
    })?;
    let n = table.grasp().friction_sides;
    let support: Vec<_> = c
        .support
        .iter()
        .zip(&c.lambda)
        .map(|(&k, &l)| {
            json!({
                "wrench": k,
                "contact": k as usize / n + 1,
                "edge": k as usize % n + 1,
                "lambda": l,
            })
        })
        .collect();
    let mut line = json!({
        "t": s.t,
        "sigma": sol.sigma,
        "vertex": sol.vertex,
        "basis": sol.basis,
        "steps": sol.steps,
        "support": support,
        "dual": c.dual,
        "primal_residual": c.primal_residual,
        "dual_residual": c.dual_residual,
        "duality_gap": c.duality_gap,
        "over_bound": sol.sigma > 1.0,
    })
    .to_string();
    line.push('\n');
    Ok(line)
}
