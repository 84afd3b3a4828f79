//! `graspforce solve`: contact forces for every instant of a wrench stream.

use crate::offline::BuildArgs;
use crate::{Failure, WrenchSource};
use graspforce::{Certificate, ForceTable, Grasp, MethodKind, Solution, Status, WrenchSample};
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// The grasp file (TOML, or JSON with the same fields).
    #[arg(required_unless_present = "table", conflicts_with = "table")]
    grasp: Option<PathBuf>,
    /// A table file written by `graspforce build`, instead of a grasp file.
    #[arg(long, value_name = "TABLE")]
    table: Option<PathBuf>,
    #[command(flatten)]
    source: WrenchSource,
    /// The online method: walk (exact, the default), paper (Section IV as published),
    /// all-vertices (eq. 17), simplex (an LP per instant).
    #[arg(long, default_value = "walk")]
    method: MethodKind,
    /// Write the CSV here instead of standard output.
    #[arg(long, short, value_name = "CSV")]
    out: Option<PathBuf>,
    /// Write a certificate of optimality per instant as JSON lines (walk only), to FILE or,
    /// without one, to standard output (the CSV then needs --out).
    #[arg(long, value_name = "FILE", num_args = 0..=1, default_missing_value = "-")]
    certificate: Option<PathBuf>,
    #[command(flatten)]
    build: BuildArgs,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    if args.certificate.is_some() && args.method != MethodKind::Walk {
        return Err(Failure::Bad(format!(
            "--certificate needs --method walk: the {} method gives no basis to certify",
            args.method
        )));
    }
    let samples = args.source.load()?;
    let table = match (&args.grasp, &args.table) {
        (_, Some(path)) => ForceTable::load(path, args.build.options().max_bytes)?,
        (Some(path), None) => {
            let grasp = Grasp::load(path)?;
            args.build
                .build(&grasp)
                .map_err(|e| Failure::about(path, e))?
        }
        (None, None) => unreachable!("clap requires a grasp or a table"),
    };
    let mut solver = args.method.solver(&table);
    let mut sol = Solution::new(&table);
    let mut rows = Vec::with_capacity(samples.len());
    let mut certificates = String::new();
    let mut stats = Stats::default();
    let start = Instant::now();
    for s in &samples {
        solver
            .solve(&s.w_ext, &mut sol)
            .map_err(|e| Failure::Bad(format!("at t = {}: {e}", s.t)))?;
        stats.add(&table, s, &sol);
        rows.push(csv_row(s.t, &sol));
        if args.certificate.is_some() {
            certificates.push_str(&certificate_line(&table, s, &sol));
            certificates.push('\n');
        }
    }
    let elapsed = start.elapsed();
    let certificate_on_stdout = args.certificate.as_deref() == Some(std::path::Path::new("-"));
    if args.out.is_some() || !certificate_on_stdout {
        write_csv(args, &table, &rows)?;
    }
    if let Some(path) = &args.certificate {
        write_out(path, &certificates, "the certificates")?;
    }
    stats.report(args.method, samples.len(), elapsed);
    Ok(())
}

fn header(m: usize) -> String {
    let mut h = String::from("t,sigma,vertex");
    for i in 1..=m {
        for c in ["n", "o", "t", "x", "y", "z"] {
            h.push_str(&format!(",f{i}_{c}"));
        }
    }
    h
}

fn csv_row(t: f64, sol: &Solution) -> String {
    let mut r = format!("{t},{},{}", sol.sigma, sol.vertex);
    for f in &sol.forces {
        for x in f.local.iter().chain(&f.object) {
            r.push(',');
            r.push_str(&x.to_string());
        }
    }
    r
}

/// One JSON line: the instant, its answer, and the evidence that it is optimal.
fn certificate_line(table: &ForceTable, s: &WrenchSample, sol: &Solution) -> String {
    let c = Certificate::of(table, &s.w_ext, sol).expect("the walk always has a basis");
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
    json!({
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
    })
    .to_string()
}

fn write_csv(args: &Args, table: &ForceTable, rows: &[String]) -> Result<(), Failure> {
    let mut text = header(table.contacts());
    text.push('\n');
    for r in rows {
        text.push_str(r);
        text.push('\n');
    }
    match &args.out {
        Some(path) => write_out(path, &text, "the CSV"),
        None => write_out(std::path::Path::new("-"), &text, "the CSV"),
    }
}

/// Writes `text` to a file, or to standard output for `-`.
fn write_out(path: &std::path::Path, text: &str, what: &str) -> Result<(), Failure> {
    if path == std::path::Path::new("-") {
        return match std::io::stdout().write_all(text.as_bytes()) {
            // A reader that stops early (`| head`) is not an error.
            Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(Failure::Bad(format!(
                "cannot write {what} to standard output: {e}"
            ))),
            _ => Ok(()),
        };
    }
    std::fs::write(path, text)
        .map_err(|e| Failure::Bad(format!("{}: cannot write {what}: {e}", path.display())))
}

/// What `solve` reports on standard error when it is done.
#[derive(Default)]
struct Stats {
    sigma_min: Option<f64>,
    sigma_max: f64,
    changes: usize,
    last_vertex: Option<u32>,
    residual: f64,
    violation: f64,
    outside: usize,
    fallbacks: usize,
}

impl Stats {
    fn add(&mut self, table: &ForceTable, s: &WrenchSample, sol: &Solution) {
        self.sigma_min = Some(self.sigma_min.map_or(sol.sigma, |m| m.min(sol.sigma)));
        self.sigma_max = self.sigma_max.max(sol.sigma);
        if self.last_vertex.is_some_and(|v| v != sol.vertex) {
            self.changes += 1;
        }
        self.last_vertex = Some(sol.vertex);
        let r = sol.resultant(table);
        let scale = s
            .w_ext
            .iter()
            .map(|x| x * x)
            .sum::<f64>()
            .sqrt()
            .max(1e-300);
        let res = r
            .iter()
            .zip(&s.w_ext)
            .map(|(a, b)| (a + b) * (a + b))
            .sum::<f64>()
            .sqrt()
            / scale;
        self.residual = self.residual.max(res);
        let (v, _) = sol.cone_violation(table);
        self.violation = self.violation.max(v);
        if v > 1e-9 {
            self.outside += 1;
        }
        if sol.status == Status::Fallback {
            self.fallbacks += 1;
        }
    }

    fn report(&self, method: MethodKind, n: usize, elapsed: std::time::Duration) {
        eprintln!(
            "{n} instants by {method} in {:.3} ms: sigma {:.6} to {:.6}, {} vertex changes",
            elapsed.as_secs_f64() * 1e3,
            self.sigma_min.unwrap_or(0.0),
            self.sigma_max,
            self.changes,
        );
        eprintln!(
            "equilibrium residual at most {:.1e} (relative); {} instants put a force outside its \
             linearized friction cone (worst {:.1e} of f_max)",
            self.residual, self.outside, self.violation
        );
        if self.fallbacks > 0 {
            eprintln!(
                "{} instants hit the walk's step bound and were answered by the exact fallback",
                self.fallbacks
            );
        }
    }
}
