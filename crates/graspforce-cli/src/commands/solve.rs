//! `graspforce solve`: contact forces for every instant of a wrench stream.
//!
//! The stream is read, solved and checked on one thread and formatted and written on
//! another, in blocks of instants handed on in the stream's order (`pipeline`), so memory
//! does not grow with its length, both cores work, and a live stream (`sensor | graspforce
//! solve g.toml --wrenches - | controller`) gets each row as soon as it is solved. An
//! instant that cannot be read or solved is reported on standard error and left out; the
//! others are written, and the command exits with 1 at the end.
//!
//! With `--exact`, each instant is also solved with the exact cones and limit surfaces by
//! the conic reference ([`graspforce::ExactSolver`]): its `sigma_exact` is written beside
//! the linearized sigma, and an instant it cannot solve is reported and left out as any
//! other.

mod pipeline;
mod rows;
mod samples;
mod summary;

use crate::failure::Failure;
use crate::io::load::{load_grasp, load_table};
use crate::io::output::Output;
use crate::io::paths::{distinct, is_dash};
use crate::io::source::WrenchSource;
use crate::io::stdio::note;
use crate::offline::{BuildArgs, refused};
use crate::words::count;
use graspforce::{ExactSolver, MethodKind, WrenchSample};
use pipeline::Place;
use rows::{Columns, certificate_line, finite};
use std::path::{Path, PathBuf};
use std::sync::{Arc, mpsc};
use summary::Stats;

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
    /// Also solve each instant with the exact circular friction cones (and a soft contact's
    /// exact elliptic limit surface) by a conic solver, and write that optimum as the column
    /// `sigma_exact` after `sigma`. With the default inscribed cones sigma is at least
    /// sigma_exact; with `cone_approximation = "circumscribed"` at most. Each instant
    /// costs an interior-point solve (far slower than the walk, and not counted in its
    /// time); an instant it cannot solve is reported and left out.
    #[arg(long)]
    exact: bool,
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
    distinct(&inputs, &outputs)?;
    // A folder that does not exist, or a read-only file, is refused before any work.
    if let Some(p) = &args.out {
        Output::check(p, "the CSV")?;
    }
    if let Some(p) = &args.certificate {
        Output::check(p, "the certificates")?;
    }

    let samples = args.source.open()?;
    let table = match (&args.grasp, &args.table) {
        (_, Some(path)) => load_table(path, args.build.options().max_bytes)?,
        (Some(path), None) => {
            let grasp = load_grasp(path)?;
            args.build
                .build(&grasp)
                .map_err(|e| refused(path, &grasp, e))?
        }
        (None, None) => unreachable!("clap requires a grasp or a table"),
    };
    let mut exact = match args.exact {
        true => {
            let origin = args.table.as_ref().or(args.grasp.as_ref());
            let origin = origin.expect("clap requires a grasp or a table");
            Some(ExactSolver::new(table.grasp()).map_err(|e| Failure::about(origin, e))?)
        }
        false => None,
    };
    // Rows are handed on one by one only when someone may be waiting for each of them: when
    // the input is live (standard input, a pipe, a device: not a regular file), on standard
    // output, a named pipe or a device, and then only when the next row is not already
    // waiting in the input (before a read that may wait). A regular file given with --out is
    // invisible until it is complete; every other output is written in large blocks.
    let live = samples.live();
    let mut csv = Sink::open(csv_path, "the CSV", live)?;
    let mut certificates = Sink::open(args.certificate.as_deref(), "the certificates", live)?;
    let columns = Columns::of(table.grasp(), args.exact);
    let mut line = columns.header();
    line.push('\n');
    csv.write(&line)?;

    // The instants are read, walked and checked on one thread, and summarized, formatted
    // and written on this one (`pipeline`), in the stream's order; every message is written
    // here, in the stream's order too.
    let table = Arc::new(table);
    let place = Place::of(&samples);
    let (blocks, received) = mpsc::sync_channel(pipeline::BLOCKS_IN_FLIGHT);
    let (used, returned) = mpsc::channel();
    let reader = {
        let (table, method) = (Arc::clone(&table), args.method);
        std::thread::spawn(move || {
            pipeline::read_and_solve(samples, table, method, blocks, returned)
        })
    };
    let mut stats = Stats::new(&table, args.exact);
    let mut failed = 0usize;
    let mut stopped = false;
    // The rows of a block, and their certificates.
    let (mut text, mut lines) = (String::new(), String::new());
    for block in received {
        text.clear();
        lines.clear();
        for item in block.items() {
            if let Some((message, ended)) = &item.failed {
                note!("error: {message}");
                match ended {
                    true => stopped = true,
                    false => failed += 1,
                }
                continue;
            }
            let (s, sol) = (&item.sample, &item.sol);
            let checked = (|| -> Result<_, String> {
                let sigma_exact = exact_sigma(exact.as_mut(), s)?;
                finite(sol, sigma_exact)?;
                let measured = item.measured.clone()?;
                let certificate = match certificates.is_some() {
                    true => certificate_line(&table, s, sol)?,
                    false => String::new(),
                };
                Ok((sigma_exact, measured, certificate))
            })();
            let (sigma_exact, measured, certificate) = match checked {
                Ok(c) => c,
                Err(why) => {
                    note!("error: {}: {why}", place.at(item.number, Some(s.t)));
                    failed += 1;
                    continue;
                }
            };
            stats.add(&table, sol, sigma_exact, measured);
            columns.row(&mut text, s.t, sol, sigma_exact);
            lines.push_str(&certificate);
        }
        csv.write(&text)?;
        certificates.write(&lines)?;
        if block.flush {
            csv.flush_live()?;
            certificates.flush_live()?;
        }
        // The reader may have ended; the block is then dropped.
        let _ = used.send(block);
    }
    let tail = match reader.join() {
        Ok(tail) => tail,
        Err(panic) => std::panic::resume_unwind(panic),
    };
    stats.time = tail.time;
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
            tail.origin, tail.line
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

/// `sigma_exact` of one instant, when asked for: the conic reference's optimum.
fn exact_sigma(solver: Option<&mut ExactSolver>, s: &WrenchSample) -> Result<Option<f64>, String> {
    match solver {
        None => Ok(None),
        Some(solver) => match solver.solve(&s.w_ext) {
            Ok(x) => Ok(Some(x.sigma)),
            Err(e) => Err(e.to_string()),
        },
    }
}

/// An output of `solve`, or none.
struct Sink {
    out: Option<Output>,
    /// Rows are handed on as they are solved.
    per_row: bool,
}

impl Sink {
    /// `path`, or nothing; with a `live` input, standard output, a named pipe or a device
    /// gets its rows as they are solved.
    fn open(path: Option<&Path>, what: &'static str, live: bool) -> Result<Sink, Failure> {
        let per_row = live
            && match path {
                Some(p) if is_dash(p) => true,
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
