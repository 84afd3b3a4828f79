//! `graspforce solve`: contact forces for every instant of a wrench stream.
//!
//! The stream is read, solved and written one instant at a time, so memory does not grow
//! with its length, and a live stream (`sensor | graspforce solve g.toml --wrenches - |
//! controller`) gets each row as soon as it is solved. An instant that cannot be read or
//! solved is reported on standard error and left out; the others are written, and the
//! command exits with 1 at the end.

use crate::offline::BuildArgs;
use crate::output::{self, Num, Output, is_dash};
use crate::{Failure, WrenchSource, note};
use graspforce::trajectory::{self, Reader};
use graspforce::{
    Certificate, Error, ForceTable, Grasp, MethodKind, Solution, Status, Vec6, WrenchSample,
};
use serde_json::json;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufReader, Stdin};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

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
    /// Write the CSV here instead of standard output (replaced when the run is done).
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
        return Err(Failure::Usage(format!(
            "--certificate needs --method walk: the {} method gives no basis to certify",
            args.method
        )));
    }
    let certificate_on_stdout = args.certificate.as_deref().is_some_and(is_dash);
    let csv_path: Option<&Path> = match &args.out {
        Some(path) => Some(path),
        None if certificate_on_stdout => None,
        None => Some(Path::new("-")),
    };
    if certificate_on_stdout && csv_path.is_some_and(is_dash) {
        return Err(Failure::Usage(
            "--out - and --certificate both write to standard output; give one of them a file"
                .to_owned(),
        ));
    }
    let mut inputs: Vec<(&str, &Path)> = Vec::new();
    if let Some(p) = &args.grasp {
        inputs.push(("GRASP", p));
    }
    if let Some(p) = &args.table {
        inputs.push(("--table", p));
    }
    if let Some(p) = &args.source.wrenches {
        inputs.push(("--wrenches", p));
    }
    let mut outputs: Vec<(&str, &Path)> = Vec::new();
    if let Some(p) = &args.out {
        outputs.push(("--out", p));
    }
    if let Some(p) = &args.certificate {
        outputs.push(("--certificate", p));
    }
    output::distinct(&inputs, &outputs)?;

    let mut samples = args.source.open()?;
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
    // Rows are flushed one by one when someone may be waiting for them: on standard output
    // when the input is live (standard input, a pipe, a device) or standard output is a pipe
    // or a terminal; always on a named pipe or a device given with --out. A regular file
    // given with --out is invisible until it is complete, so it is not.
    let per_row = samples.live() || !stdout_is_a_file();
    let mut csv = Sink::open(csv_path, "the CSV", per_row)?;
    let mut certificates = Sink::open(args.certificate.as_deref(), "the certificates", per_row)?;
    let mut line = header(table.contacts());
    line.push('\n');
    csv.write(&line)?;
    csv.flush_live()?;

    let mut solver = args.method.solver(&table);
    let mut sol = Solution::new(&table);
    let mut stats = Stats::new(&table);
    let mut failed = 0usize;
    let mut stopped = false;
    while let Some(item) = samples.next() {
        let s = match item {
            Ok(s) => s,
            Err(e) => {
                note!("error: {}: {}", samples.at(samples.time()), problem(&e));
                if samples.ended() {
                    stopped = true;
                } else {
                    failed += 1;
                }
                continue;
            }
        };
        let start = Instant::now();
        let solved = solver.solve(&s.w_ext, &mut sol);
        stats.time += start.elapsed();
        let checked = solved
            .map_err(|e| e.to_string())
            .and_then(|()| finite(&sol))
            .and_then(|()| stats.measure(&table, &s, &sol))
            .and_then(|m| match certificates.is_some() {
                true => Ok((m, certificate_line(&table, &s, &sol)?)),
                false => Ok((m, String::new())),
            });
        let ((residual, violation), certificate) = match checked {
            Ok(c) => c,
            Err(why) => {
                note!("error: {}: {why}", samples.at(Some(s.t)));
                failed += 1;
                continue;
            }
        };
        stats.add(&table, &sol, residual, violation);
        line.clear();
        csv_row(&mut line, s.t, &sol);
        csv.write(&line)?;
        csv.flush_live()?;
        certificates.write(&certificate)?;
        certificates.flush_live()?;
    }
    stats.report(args.method);

    let mut summary = Vec::new();
    if failed > 0 {
        summary.push(match failed {
            1 => "1 instant was not solved".to_owned(),
            n => format!("{} not solved", count(n, "instant was", "instants were")),
        });
    }
    if stopped {
        summary.push(format!(
            "{} could not be read past line {}",
            samples.origin(),
            samples.line()
        ));
    }
    if stats.count > 0 || summary.is_empty() {
        csv.commit()?;
        certificates.commit()?;
    } else {
        // Nothing was solved: an existing output file is left as it was.
        for path in [&args.out, &args.certificate].into_iter().flatten() {
            if !is_dash(path) {
                summary.push(format!("{} was not written", path.display()));
            }
        }
    }
    match summary.is_empty() {
        true => Ok(()),
        false => Err(Failure::Bad(summary.join("; "))),
    }
}

/// What an error says, without the file and line (the caller names them).
fn problem(e: &Error) -> String {
    match e {
        Error::Wrenches { problem, .. } => problem.clone(),
        e => e.to_string(),
    }
}

/// A row is written only when every number of it is finite.
fn finite(sol: &Solution) -> Result<(), String> {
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

/// True when standard output is a regular file (`> out.csv`), not a pipe or a terminal.
fn stdout_is_a_file() -> bool {
    use std::os::fd::AsFd;
    is_a_file(std::io::stdout().as_fd())
}

fn is_a_file(fd: std::os::fd::BorrowedFd<'_>) -> bool {
    fd.try_clone_to_owned()
        .map(File::from)
        .and_then(|f| f.metadata())
        .is_ok_and(|m| m.is_file())
}

/// An output of `solve`, or none.
struct Sink {
    out: Option<Output>,
    /// Flush after every row.
    per_row: bool,
}

impl Sink {
    /// `path`, or nothing; `stdout_per_row` says whether standard output is flushed per row.
    fn open(
        path: Option<&Path>,
        what: &'static str,
        stdout_per_row: bool,
    ) -> Result<Sink, Failure> {
        let per_row = match path {
            Some(p) if is_dash(p) => stdout_per_row,
            Some(p) => std::fs::metadata(p).is_ok_and(|m| !m.is_file()),
            None => false,
        };
        Ok(Sink {
            out: path.map(|p| Output::create(p, what)).transpose()?,
            per_row,
        })
    }

    fn is_some(&self) -> bool {
        self.out.is_some()
    }

    fn write(&mut self, text: &str) -> Result<(), Failure> {
        match &mut self.out {
            Some(out) => out.write_str(text),
            None => Ok(()),
        }
    }

    fn flush_live(&mut self) -> Result<(), Failure> {
        match &mut self.out {
            Some(out) if self.per_row => out.flush(),
            _ => Ok(()),
        }
    }

    fn commit(self) -> Result<(), Failure> {
        self.out.map_or(Ok(()), Output::commit)
    }
}

/// The instants of a wrench stream, one at a time.
pub enum Samples {
    Named {
        name: String,
        samples: std::vec::IntoIter<WrenchSample>,
        index: usize,
    },
    File(Reader<BufReader<File>>, bool),
    Stdin(Reader<BufReader<Stdin>>, bool),
}

/// `$body` with `$r` bound to the CSV reader of a stream, or `$named` for a named one.
macro_rules! csv {
    ($self:expr, $r:ident => $body:expr, $named:expr) => {
        match $self {
            Samples::File($r, _) => $body,
            Samples::Stdin($r, _) => $body,
            Samples::Named { .. } => $named,
        }
    };
}

impl WrenchSource {
    /// The stream, its header read and checked; nothing else is read yet.
    pub fn open(&self) -> Result<Samples, Failure> {
        Ok(match (&self.trajectory, &self.wrenches) {
            (Some(name), _) => Samples::Named {
                name: name.clone(),
                samples: trajectory::named(name)?.into_iter(),
                index: 0,
            },
            (None, Some(path)) if is_dash(path) => {
                use std::os::fd::AsFd;
                let stdin = std::io::stdin();
                let live = !is_a_file(stdin.as_fd());
                let input = BufReader::with_capacity(1 << 16, stdin);
                Samples::Stdin(Reader::new(input, "standard input")?, live)
            }
            (None, Some(path)) => {
                let live = std::fs::metadata(path).is_ok_and(|m| !m.is_file());
                Samples::File(trajectory::open(path)?, live)
            }
            (None, None) => unreachable!("clap requires one source"),
        })
    }
}

impl Samples {
    fn next(&mut self) -> Option<graspforce::Result<WrenchSample>> {
        match self {
            Samples::Named { samples, index, .. } => {
                *index += 1;
                samples.next().map(Ok)
            }
            Samples::File(r, _) => r.next(),
            Samples::Stdin(r, _) => r.next(),
        }
    }

    /// True when someone may be waiting for each answer: the input is not a regular file.
    fn live(&self) -> bool {
        match self {
            Samples::Named { .. } => false,
            Samples::File(_, live) | Samples::Stdin(_, live) => *live,
        }
    }

    fn ended(&self) -> bool {
        csv!(self, r => r.ended(), false)
    }

    fn time(&self) -> Option<f64> {
        csv!(self, r => r.time(), None)
    }

    fn line(&self) -> usize {
        csv!(self, r => r.line(), 0)
    }

    fn origin(&self) -> String {
        match self {
            Samples::Named { name, .. } => format!("trajectory {name}"),
            _ => csv!(self, r => r.origin().to_owned(), String::new()),
        }
    }

    /// Where the instant last read is: `w.csv, line 7 (t = 0.03)`.
    fn at(&self, t: Option<f64>) -> String {
        let place = match self {
            Samples::Named { name, index, .. } => format!("trajectory {name}, instant {index}"),
            _ => format!("{}, line {}", self.origin(), self.line()),
        };
        match t {
            Some(t) => format!("{place} (t = {})", Num(t)),
            None => place,
        }
    }
}

fn header(m: usize) -> String {
    let mut h = String::from("t,sigma,vertex");
    for i in 1..=m {
        for c in ["n", "o", "t", "x", "y", "z"] {
            let _ = write!(h, ",f{i}_{c}");
        }
    }
    h
}

/// One CSV row, with its line end, every number in its shortest exact form.
fn csv_row(r: &mut String, t: f64, sol: &Solution) {
    let _ = write!(r, "{},{},{}", Num(t), Num(sol.sigma), sol.vertex);
    for f in &sol.forces {
        for &x in f.local.iter().chain(&f.object) {
            let _ = write!(r, ",{}", Num(x));
        }
    }
    r.push('\n');
}

/// One JSON line: the instant, its answer, and the evidence that it is optimal.
fn certificate_line(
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

/// The Euclidean norm, without overflow for components near the largest `f64`; NaN when a
/// component is.
fn norm(v: &[f64]) -> f64 {
    if v.iter().any(|x| x.is_nan()) {
        return f64::NAN;
    }
    let m = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    m * v.iter().map(|x| (x / m) * (x / m)).sum::<f64>().sqrt()
}

/// A number for a person: six decimals (`0.150000`), or six significant digits with an
/// exponent when that would hide it (`1.399441e307`).
struct Short(f64);

impl std::fmt::Display for Short {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.0.abs() {
            a if a == 0.0 || (1e-3..1e9).contains(&a) => write!(f, "{:.6}", self.0),
            _ => write!(f, "{:.6e}", self.0),
        }
    }
}

/// A force counts as outside its linearized cone when it is farther out than this, relative
/// to the larger of its contact's `max_force` and its own magnitude (round-off grows with
/// both).
const CONE_TOLERANCE: f64 = 1e-9;

/// What `solve` reports on standard error when it is done. Fixed size: it does not grow
/// with the stream.
struct Stats {
    count: usize,
    time: Duration,
    sigma_min: f64,
    sigma_max: f64,
    changes: usize,
    last_vertex: Option<u32>,
    residual: f64,
    violation: f64,
    outside: usize,
    over_bound: usize,
    over_max_force: usize,
    fallbacks: usize,
    /// Answers with a status that is not an optimum: by status name.
    unusual: BTreeMap<String, usize>,
    /// One contact's force at a time, to measure each contact's cone violation.
    scratch: Solution,
}

impl Stats {
    fn new(table: &ForceTable) -> Stats {
        Stats {
            count: 0,
            time: Duration::ZERO,
            sigma_min: f64::INFINITY,
            sigma_max: f64::NEG_INFINITY,
            changes: 0,
            last_vertex: None,
            residual: 0.0,
            violation: 0.0,
            outside: 0,
            over_bound: 0,
            over_max_force: 0,
            fallbacks: 0,
            unusual: BTreeMap::new(),
            scratch: Solution::new(table),
        }
    }

    /// The equilibrium residual of an answer, relative to the wrench, and its worst cone
    /// violation, relative to the larger of `max_force` and the force; an error when they
    /// cannot be computed in double precision (torques of huge forces overflow), as then
    /// nothing shows the answer is right.
    fn measure(
        &mut self,
        table: &ForceTable,
        s: &WrenchSample,
        sol: &Solution,
    ) -> Result<(f64, f64), String> {
        // Both measures are relative, so an answer too large for the torques of its forces
        // is measured scaled down by a power of two (exact), as the methods solve it.
        let big = s
            .w_ext
            .iter()
            .chain(sol.forces.iter().flat_map(|f| f.object.iter()))
            .fold(0.0f64, |m, x| m.max(x.abs()));
        if big > 1e150 && big.is_finite() {
            let c = 2f64.powi(100 - big.log2().ceil() as i32);
            let mut scaled = sol.clone();
            for f in &mut scaled.forces {
                f.local = f.local.map(|x| x * c);
                f.object = f.object.map(|x| x * c);
            }
            let sample = WrenchSample {
                t: s.t,
                w_ext: s.w_ext.map(|x| x * c),
            };
            return self.measure_exact(table, &sample, &scaled, sol.sigma);
        }
        self.measure_exact(table, s, sol, sol.sigma)
    }

    fn measure_exact(
        &mut self,
        table: &ForceTable,
        s: &WrenchSample,
        sol: &Solution,
        sigma: f64,
    ) -> Result<(f64, f64), String> {
        let r = sol.resultant(table);
        let sum: Vec6 = std::array::from_fn(|a| r[a] + s.w_ext[a]);
        let residual = norm(&sum) / norm(&s.w_ext).max(1e-300);

        let contacts = &table.grasp().contacts;
        let relative = |v_of_max: f64, i: usize, f: &[f64; 3]| {
            let fmax = contacts[i].max_force;
            v_of_max * fmax / fmax.max(norm(f))
        };
        // The violation relative to f_max bounds the relative one from above: only when it
        // is over the tolerance need each contact be measured alone.
        let (v, i) = sol.cone_violation(table);
        let mut worst = relative(v, i, &sol.forces[i].local);
        if v.is_nan() || v > CONE_TOLERANCE {
            for j in 0..sol.forces.len() {
                self.scratch.forces.fill(Default::default());
                self.scratch.forces[j] = sol.forces[j];
                let (vj, _) = self.scratch.cone_violation(table);
                let rj = relative(vj, j, &sol.forces[j].local);
                worst = if worst.is_nan() || rj.is_nan() {
                    f64::NAN
                } else {
                    worst.max(rj)
                };
            }
        }
        if residual.is_finite() && worst.is_finite() {
            Ok((residual, worst))
        } else {
            Err(format!(
                "the answer (sigma = {}) cannot be checked in double precision: the torques of \
                 its forces overflow; give the wrench in larger units",
                Num(sigma)
            ))
        }
    }

    fn add(&mut self, table: &ForceTable, sol: &Solution, residual: f64, violation: f64) {
        self.count += 1;
        self.sigma_min = self.sigma_min.min(sol.sigma);
        self.sigma_max = self.sigma_max.max(sol.sigma);
        if self.last_vertex.is_some_and(|v| v != sol.vertex) {
            self.changes += 1;
        }
        self.last_vertex = Some(sol.vertex);
        self.residual = self.residual.max(residual);
        self.violation = self.violation.max(violation);
        if violation > CONE_TOLERANCE {
            self.outside += 1;
        }
        let contacts = &table.grasp().contacts;
        if sol.sigma > 1.0 {
            self.over_bound += 1;
            if sol
                .forces
                .iter()
                .zip(contacts)
                .any(|(f, c)| f.local[0] > c.max_force)
            {
                self.over_max_force += 1;
            }
        }
        match sol.status {
            Status::Optimal | Status::ForceMap | Status::LinearProgram => {}
            Status::Fallback => self.fallbacks += 1,
            #[allow(unreachable_patterns)]
            other => *self.unusual.entry(format!("{other:?}")).or_default() += 1,
        }
    }

    fn report(&self, method: MethodKind) {
        if self.count == 0 {
            note!("0 instants solved by {method}");
            return;
        }
        note!(
            "{} by {method} in {:.3} ms: sigma {} to {}, {} vertex changes",
            count(self.count, "instant", "instants"),
            self.time.as_secs_f64() * 1e3,
            Short(self.sigma_min),
            Short(self.sigma_max),
            self.changes,
        );
        note!(
            "equilibrium residual at most {:.1e} (relative); {} a force outside its \
             linearized friction cone (worst {:.1e} of the larger of max_force and the force)",
            self.residual,
            count(self.outside, "instant puts", "instants put"),
            self.violation
        );
        if self.over_bound > 0 {
            note!(
                "{} sigma > 1, more force than the bounds allow (the sum of \
                 f_n / max_force over the contacts is above 1); at {} of them a normal force \
                 exceeds its contact's max_force",
                count(self.over_bound, "instant needs", "instants need"),
                self.over_max_force
            );
        }
        if self.fallbacks > 0 {
            note!(
                "{} the walk's step bound and answered by the exact fallback",
                count(self.fallbacks, "instant hit", "instants hit")
            );
        }
        for (status, n) in &self.unusual {
            note!(
                "{} with status {status}: not a certified optimum",
                count(*n, "instant was answered", "instants were answered")
            );
        }
    }
}

/// `n` with the singular or the plural words after it: "1 instant", "3 instants".
fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}
