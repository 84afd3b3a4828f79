//! `graspforce bench GRASP --gap`: what the linearization costs. For each number of cone
//! sides `n`, sigma with inscribed generators (an upper bound on the exact sigma), the exact
//! sigma (circular cones and elliptic limit surfaces, by Clarabel) and sigma with
//! circumscribed generators (a lower bound), over every instant of the wrench stream, with
//! the relative gaps; the bracket `circumscribed <= exact <= inscribed` is checked on every
//! instant, and a violation is an error.

use super::machine::machine;
use super::progress::progress;
use crate::failure::Failure;
use crate::io::stdio::print;
use crate::offline::BuildArgs;
use crate::words::count;
use graspforce::ConeApproximation;
use graspforce::exact::{ExactSolver, LinearizedSolver};
use graspforce::prelude::*;
use graspforce::{BuildOptions, Error, ForceTable, Grasp, Solution, Vec6, Walk};
use serde_json::{Value, json};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// The cone sides of the gap table when `--sides` is not given.
pub const DEFAULT_SIDES: [u16; 6] = [4, 6, 8, 12, 16, 32];

/// Slack of the bracket, relative to the exact sigma: the conic solver's answers are
/// accurate to about 1e-9 of the wrench (its tolerances), the walk's to working precision.
pub const BRACKET_TOLERANCE: f64 = 1e-7;

/// How the linearized sigma of one approximation was computed.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Method {
    /// The exact walk on the table built with these generators; its vertex count and
    /// build time.
    Walk { vertices: usize, build_ms: f64 },
    /// The table would not fit (the memory budget, or more primitive wrenches than the
    /// offline phase takes): an LP on the same generators, by Clarabel.
    Lp,
}

impl Method {
    fn name(self) -> &'static str {
        match self {
            Method::Walk { .. } => "walk",
            Method::Lp => "lp",
        }
    }
}

/// The linearized sigmas of one approximation, per instant.
struct Linearized {
    method: Method,
    sigma: Vec<f64>,
    /// Why the table was not built, when it was not.
    reason: Option<String>,
}

/// One instant where the bracket fails.
struct Violation {
    instant: usize,
    t: f64,
    circumscribed: f64,
    exact: f64,
    inscribed: f64,
}

/// One row of the gap table.
struct Row {
    sides: usize,
    wrenches: usize,
    inscribed: Linearized,
    circumscribed: Linearized,
    violations: Vec<Violation>,
}

/// The median and the largest of some numbers (NaN for none).
fn median_max(v: &[f64]) -> (f64, f64) {
    if v.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    let median = if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    };
    (median, s[n - 1])
}

/// True for the errors that mean "this table is too large to build", after which the LP
/// on the same generators answers instead.
fn too_large(e: &Error) -> bool {
    matches!(
        e,
        Error::OverBudget { .. }
            | Error::PilotOverBudget { .. }
            | Error::BudgetReached { .. }
            | Error::TooManyWrenches { .. }
    )
}

/// sigma of `grasp`'s linearized problem on every instant: the walk on its table, or the LP
/// when the table is too large.
fn linearized(
    grasp: &Grasp,
    wrenches: &[Vec6],
    options: &BuildOptions,
) -> graspforce::Result<Linearized> {
    let start = Instant::now();
    match ForceTable::build_with(grasp, options) {
        Ok(table) => {
            let build_ms = start.elapsed().as_secs_f64() * 1e3;
            let mut solver = Walk::new(&table);
            let mut out = Solution::new(&table);
            let mut sigma = Vec::with_capacity(wrenches.len());
            for w in wrenches {
                solver.solve(w, &mut out)?;
                sigma.push(out.sigma);
            }
            Ok(Linearized {
                method: Method::Walk {
                    vertices: table.vertices().len(),
                    build_ms,
                },
                sigma,
                reason: None,
            })
        }
        Err(e) if too_large(&e) => {
            let mut lp = LinearizedSolver::new(grasp)?;
            let sigma = wrenches
                .iter()
                .map(|w| lp.solve(w).map(|s| s.sigma))
                .collect::<graspforce::Result<Vec<f64>>>()?;
            Ok(Linearized {
                method: Method::Lp,
                sigma,
                reason: Some(e.to_string()),
            })
        }
        Err(e) => Err(e),
    }
}

/// The instants where `circumscribed <= exact <= inscribed` fails by more than
/// [`BRACKET_TOLERANCE`] of the exact sigma.
fn violations(
    times: &[f64],
    exact: &[f64],
    inscribed: &[f64],
    circumscribed: &[f64],
) -> Vec<Violation> {
    (0..exact.len())
        .filter(|&k| {
            let (e, i, c) = (exact[k], inscribed[k], circumscribed[k]);
            let slack = BRACKET_TOLERANCE * e.abs().max(f64::MIN_POSITIVE);
            // Written so that a NaN fails too.
            !(e <= i + slack && c <= e + slack)
        })
        .map(|k| Violation {
            instant: k,
            t: times[k],
            circumscribed: circumscribed[k],
            exact: exact[k],
            inscribed: inscribed[k],
        })
        .collect()
}

/// The relative gaps `inscribed / exact − 1` and `1 − circumscribed / exact` of the
/// instants with a positive exact sigma.
fn gaps(exact: &[f64], linearized: &[f64], inscribed: bool) -> Vec<f64> {
    exact
        .iter()
        .zip(linearized)
        .filter(|(e, _)| **e > 0.0)
        .map(|(e, l)| if inscribed { l / e - 1.0 } else { 1.0 - l / e })
        .collect()
}

/// Runs the gap table for `grasp` (read from `path`) on `wrenches` (times `times`) with the
/// cone sides `sides` and the budget and progress bar of `build`, and prints it (JSON with
/// `json`).
pub fn run(
    path: &Path,
    json: bool,
    build: &BuildArgs,
    grasp: &Grasp,
    times: &[f64],
    wrenches: &[Vec6],
    sides: &[u16],
) -> Result<(), Failure> {
    let quiet = build.quiet;
    let options = build.options();
    let about = |e: Error| Failure::about(path, e);
    let bar = progress(sides.len() + 1, quiet);
    bar.set_message("exact sigma (Clarabel)".to_owned());
    let mut exact_solver = ExactSolver::new(grasp).map_err(about)?;
    let exact = wrenches
        .iter()
        .map(|w| exact_solver.solve(w).map(|s| s.sigma))
        .collect::<graspforce::Result<Vec<f64>>>()
        .map_err(about)?;
    bar.inc(1);
    let mut rows = Vec::with_capacity(sides.len());
    for &n in sides {
        let g = grasp.with_sides(n.into());
        bar.set_message(format!("{n} cone sides"));
        let inscribed = linearized(
            &g.with_approximation(ConeApproximation::Inscribed),
            wrenches,
            &options,
        )
        .map_err(about)?;
        let circumscribed = linearized(
            &g.with_approximation(ConeApproximation::Circumscribed),
            wrenches,
            &options,
        )
        .map_err(about)?;
        let violations = violations(times, &exact, &inscribed.sigma, &circumscribed.sigma);
        rows.push(Row {
            sides: n.into(),
            wrenches: g.wrench_count(),
            inscribed,
            circumscribed,
            violations,
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    let machine = machine();
    let text = if json {
        let mut t =
            serde_json::to_string_pretty(&gap_json(path, wrenches.len(), &machine, &exact, &rows))
                .expect("JSON of plain values");
        t.push('\n');
        t
    } else {
        gap_text(path, wrenches.len(), &machine, &exact, &rows)
    };
    print(&text)?;
    let bad: usize = rows.iter().map(|r| r.violations.len()).sum();
    if bad == 0 {
        return Ok(());
    }
    let mut message = format!(
        "{}: the bracket sigma_circumscribed <= sigma_exact <= sigma_inscribed fails (by more \
         than {BRACKET_TOLERANCE:e} of sigma_exact) on {bad} instant(s):",
        path.display()
    );
    for r in &rows {
        for v in r.violations.iter().take(5) {
            let _ = write!(
                message,
                "\n  {} sides, instant {} (t = {}): circumscribed {}, exact {}, inscribed {}",
                r.sides, v.instant, v.t, v.circumscribed, v.exact, v.inscribed
            );
        }
    }
    message.push_str(
        "\n  one of the linearizations or the exact reference is wrong for this grasp; please \
         report it with the grasp file",
    );
    Err(Failure::Bad(message))
}

fn stats_json(v: &[f64]) -> Value {
    let (median, max) = median_max(v);
    json!({ "median": finite_or_null(median), "max": finite_or_null(max) })
}

fn finite_or_null(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

fn side_json(l: &Linearized, exact: &[f64], inscribed: bool) -> Value {
    let (vertices, build_ms) = match l.method {
        Method::Walk { vertices, build_ms } => (json!(vertices), json!(build_ms)),
        Method::Lp => (Value::Null, Value::Null),
    };
    json!({
        "method": l.method.name(),
        "vertices": vertices,
        "build_ms": build_ms,
        "table_not_built": l.reason,
        "sigma": stats_json(&l.sigma),
        "gap": stats_json(&gaps(exact, &l.sigma, inscribed)),
    })
}

fn gap_json(path: &Path, instants: usize, machine: &Value, exact: &[f64], rows: &[Row]) -> Value {
    let sizes: Vec<Value> = rows
        .iter()
        .map(|r| {
            json!({
                "friction_sides": r.sides,
                "primitive_wrenches": r.wrenches,
                "inscribed": side_json(&r.inscribed, exact, true),
                "circumscribed": side_json(&r.circumscribed, exact, false),
                "violations": r.violations.iter().map(|v| json!({
                    "instant": v.instant,
                    "t": v.t,
                    "sigma_circumscribed": v.circumscribed,
                    "sigma_exact": v.exact,
                    "sigma_inscribed": v.inscribed,
                })).collect::<Vec<_>>(),
                "bracket_holds": r.violations.is_empty(),
            })
        })
        .collect();
    json!({
        "grasp": path.display().to_string(),
        "instants": instants,
        "machine": machine,
        "tolerance": BRACKET_TOLERANCE,
        "sigma_exact": stats_json(exact),
        "sizes": sizes,
        "bracket_holds": rows.iter().all(|r| r.violations.is_empty()),
    })
}

/// `1.234e-3`, or `-` for no number.
fn sci(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.3e}")
    } else {
        "-".to_owned()
    }
}

/// `0.8123`, `1.553e99` or `5.000e-11` (four decimals would hide a sigma outside 0.001 to
/// 100000, or spell it with hundreds of digits), or `-` for no number.
fn fixed(x: f64) -> String {
    match x.abs() {
        a if !a.is_finite() => "-".to_owned(),
        a if a == 0.0 || (1e-3..1e5).contains(&a) => format!("{x:.4}"),
        _ => format!("{x:.3e}"),
    }
}

fn gap_text(path: &Path, instants: usize, machine: &Value, exact: &[f64], rows: &[Row]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "graspforce bench --gap: {}, {}",
        path.display(),
        count(instants, "instant", "instants")
    );
    let _ = writeln!(
        out,
        "machine: {}",
        machine["description"].as_str().unwrap_or("unknown")
    );
    let (em, ex) = median_max(exact);
    let _ = writeln!(
        out,
        "sigma exact: circular cones, normal rays and elliptic limit surfaces (Clarabel); \
         sigma inscribed and circumscribed: generators on or around them\n"
    );
    let _ = writeln!(
        out,
        "{:>11}   {:^22}   {:^17}   {:^22}   {:^21}   {:^21}",
        "",
        "sigma inscribed",
        "sigma exact",
        "sigma circumscribed",
        "gap inscribed",
        "gap circumscribed"
    );
    let _ = writeln!(
        out,
        "{:>5} {:>5}   {:>4} {:>8} {:>8}   {:>8} {:>8}   {:>4} {:>8} {:>8}   {:>10} {:>10}   \
         {:>10} {:>10}   bracket",
        "sides",
        "K",
        "by",
        "median",
        "max",
        "median",
        "max",
        "by",
        "median",
        "max",
        "median",
        "max",
        "median",
        "max"
    );
    for r in rows {
        let (im, ix) = median_max(&r.inscribed.sigma);
        let (cm, cx) = median_max(&r.circumscribed.sigma);
        let (gim, gix) = median_max(&gaps(exact, &r.inscribed.sigma, true));
        let (gcm, gcx) = median_max(&gaps(exact, &r.circumscribed.sigma, false));
        let bracket = if r.violations.is_empty() {
            "holds".to_owned()
        } else {
            format!("fails on {}", r.violations.len())
        };
        let _ = writeln!(
            out,
            "{:>5} {:>5}   {:>4} {:>8} {:>8}   {:>8} {:>8}   {:>4} {:>8} {:>8}   {:>10} {:>10}   \
             {:>10} {:>10}   {bracket}",
            r.sides,
            r.wrenches,
            r.inscribed.method.name(),
            fixed(im),
            fixed(ix),
            fixed(em),
            fixed(ex),
            r.circumscribed.method.name(),
            fixed(cm),
            fixed(cx),
            sci(gim),
            sci(gix),
            sci(gcm),
            sci(gcx),
        );
    }
    let _ = writeln!(
        out,
        "\nby: walk = the exact walk on the table built with these generators; lp = the table \
         would not fit, an LP (Clarabel) on the same generators"
    );
    let _ = writeln!(
        out,
        "gap inscribed = sigma_inscribed / sigma_exact - 1, gap circumscribed = 1 - \
         sigma_circumscribed / sigma_exact (median and max over the instants); bracket: \
         circumscribed <= exact <= inscribed on every instant, to {BRACKET_TOLERANCE:e} of \
         sigma_exact"
    );
    for r in rows {
        for (what, l) in [
            ("inscribed", &r.inscribed),
            ("circumscribed", &r.circumscribed),
        ] {
            if let Some(reason) = &l.reason {
                let _ = writeln!(out, "{} sides, {what}: no table: {reason}", r.sides);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_of_odd_and_even_counts() {
        assert_eq!(median_max(&[3.0, 1.0, 2.0]), (2.0, 3.0));
        assert_eq!(median_max(&[4.0, 1.0, 2.0, 3.0]), (2.5, 4.0));
        assert!(median_max(&[]).0.is_nan());
    }

    #[test]
    fn a_bracket_out_of_order_is_a_violation() {
        let t = [0.0, 0.005, 0.01];
        let exact = [1.0, 2.0, 3.0];
        let insc = [1.1, 2.0 * (1.0 + 1e-9), 2.9];
        let circ = [0.9, 2.0, f64::NAN];
        let v = violations(&t, &exact, &insc, &circ);
        assert_eq!(v.iter().map(|v| v.instant).collect::<Vec<_>>(), [2]);
        let v = violations(&t, &exact, &[1.0, 2.0, 3.0], &[1.0 + 1e-6, 2.0, 3.0]);
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].instant, 0);
    }
}
