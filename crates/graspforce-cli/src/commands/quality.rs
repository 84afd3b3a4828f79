//! `graspforce quality`: many grasp files scored at once, one row each, on every core.
//!
//! The grasps are evaluated by rayon's workers, each taking the next file in input order;
//! the main thread writes the rows in input order as they complete, so the output streams
//! and at most a few rows wait for a slower one before them. A file that cannot be read,
//! parsed or built gives its row an error, and the run goes on; the exit code then says
//! that some failed.
//!
//! A row is `grasp,force_closure,epsilon,vertices,sigma,error` (the columns of the
//! interface), then `hardest_fx,hardest_fy,hardest_fz,hardest_tx,hardest_ty,hardest_tz`:
//! for a force-closure grasp the external wrench hardest to resist
//! ([`Quality::hardest_external_wrench`](graspforce::Quality::hardest_external_wrench)), of unit length in the norm of epsilon,
//! `sqrt(|f|² + |τ / ρ|²)` with `ρ` the farthest contact's distance from the object
//! origin, so that `epsilon` times it needs `sigma = 1` (eq. 3): the hand wrench that
//! balances it lies on the facet of the wrench hull nearest the origin. For a grasp that is
//! not force-closure they hold an external wrench no admissible contact forces balance (of
//! unit Euclidean length, as `info --json` gives it in `unresisted_wrench`), when the
//! offline phase found one.

use crate::failure::{Failure, phrase};
use crate::flags::whole_number;
use crate::io::load::{load_grasp, not_stdin};
use crate::io::output::Output;
use crate::num::Num;
use crate::offline::BuildArgs;
use crate::words::count;
use graspforce::{BuildOptions, Evaluation, Vec6};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde_json::{Value, json};
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

mod list;

#[derive(clap::Args)]
#[command(
    after_help = "Columns: grasp,force_closure,epsilon,vertices,sigma,error, then \
    hardest_fx,hardest_fy,hardest_fz,hardest_tx,hardest_ty,hardest_tz: the external wrench \
    hardest to resist, of unit length in epsilon's norm sqrt(|f|^2 + |tau/rho|^2) (rho the \
    farthest contact's distance from the object origin), so epsilon times it needs sigma = 1; \
    for a grasp that is not force-closure, an external wrench it cannot resist (unit length), \
    when one was found. JSON lines have the same keys, the six hardest_* as one array \
    `hardest` (null where the CSV is empty)."
)]
pub struct Args {
    /// The grasp files (TOML, or JSON with the same fields).
    #[arg(required_unless_present = "files_from", value_name = "GRASP")]
    grasps: Vec<PathBuf>,
    /// Also the grasp files named in LIST, one path a line, relative to the current folder
    /// (after those given as GRASP), or `-` to read the paths from standard input: more
    /// files than a command line takes.
    #[arg(long, value_name = "LIST")]
    files_from: Option<PathBuf>,
    /// An external wrench `fx,fy,fz,tx,ty,tz` (the units of the grasp files): each row's
    /// `sigma` is the least sigma that balances it.
    #[arg(long, value_name = "FX,FY,FZ,TX,TY,TZ", value_parser = parse_wrench, allow_hyphen_values = true)]
    wrench: Option<Vec6>,
    /// JSON lines (one object per grasp) instead of CSV.
    #[arg(long)]
    json: bool,
    /// Grasps evaluated at once (default: one per core; 1 evaluates them one after another).
    #[arg(long, short, value_name = "N", allow_negative_numbers = true,
          value_parser = |s: &str| whole_number(s, 1, 1024).map(|n| n as u16))]
    jobs: Option<u16>,
    #[command(flatten)]
    build: BuildArgs,
}

/// The CSV header; JSON lines have the same keys, the six `hardest_*` columns as one
/// array `hardest`.
const HEADER: &str = "grasp,force_closure,epsilon,vertices,sigma,error,\
                      hardest_fx,hardest_fy,hardest_fz,hardest_tx,hardest_ty,hardest_tz";

pub fn run(args: &Args) -> Result<(), Failure> {
    for g in &args.grasps {
        not_stdin("GRASP", g, "a grasp")?;
    }
    let mut grasps = args.grasps.clone();
    if let Some(path) = &args.files_from {
        grasps.extend(list::read(path)?);
    }
    let grasps = &grasps;
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(n) = args.jobs {
        pool = pool.num_threads(n as usize);
    }
    let pool = pool
        .build()
        .map_err(|e| Failure::Bad(format!("cannot start the worker threads: {e}")))?;
    // Each build has its budget; the default shares the address space among the workers.
    let options = args.build.options_for(pool.current_num_threads());
    let mut out = Output::stdout("the quality rows");
    let bar = progress(grasps.len(), args.build.quiet);
    // Rows go to standard output between redraws of a bar on the same terminal.
    let shared = out.is_terminal() && !bar.is_hidden();
    if !args.json {
        write(&mut out, &bar, shared, &format!("{HEADER}\n"))?;
    }

    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<(usize, Result<Evaluation, String>)>();
    let work = |tx: mpsc::Sender<(usize, Result<Evaluation, String>)>| {
        pool.scope(|s| {
            for _ in 0..pool.current_num_threads() {
                let tx = tx.clone();
                let (next, stop, options) = (&next, &stop, &options);
                s.spawn(move |_| {
                    // Each worker takes the next file in input order, so rows complete
                    // nearly in order and few wait to be written.
                    while !stop.load(Ordering::Relaxed) {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let Some(path) = grasps.get(i) else {
                            break;
                        };
                        let r = evaluate(path, args.wrench.as_ref(), options);
                        if tx.send((i, r)).is_err() {
                            break;
                        }
                    }
                });
            }
        });
    };

    let mut failed: Vec<usize> = Vec::new();
    let written = std::thread::scope(|scope| {
        scope.spawn(move || work(tx));
        let mut waiting: BTreeMap<usize, Result<Evaluation, String>> = BTreeMap::new();
        let mut due = 0;
        let mut text = String::new();
        let result = (|| {
            loop {
                // Waiting for a row: what is written so far reaches the reader first.
                let got = match rx.try_recv() {
                    Ok(got) => got,
                    Err(_) => {
                        if !text.is_empty() {
                            write(&mut out, &bar, shared, &text)?;
                            text.clear();
                        }
                        out.flush()?;
                        match rx.recv() {
                            Ok(got) => got,
                            Err(_) => break,
                        }
                    }
                };
                waiting.insert(got.0, got.1);
                while let Some(r) = waiting.remove(&due) {
                    if r.is_err() {
                        failed.push(due);
                    }
                    let path = &grasps[due];
                    text.push_str(&if args.json {
                        json_row(path, &r)
                    } else {
                        csv_row(path, &r)
                    });
                    due += 1;
                    bar.inc(1);
                }
                if text.len() >= 1 << 16 {
                    write(&mut out, &bar, shared, &text)?;
                    text.clear();
                }
            }
            write(&mut out, &bar, shared, &text)?;
            out.commit()
        })();
        // A reader that went away, or output that failed: the workers stop early.
        stop.store(true, Ordering::Relaxed);
        result
    });
    bar.finish_and_clear();
    written?;
    match failed.as_slice() {
        [] => Ok(()),
        some => {
            let names: Vec<String> = (some.iter().take(5))
                .map(|&i| grasps[i].display().to_string())
                .collect();
            let more = if some.len() > 5 { ", ..." } else { "" };
            Err(Failure::Bad(format!(
                "{} of {} grasps could not be evaluated ({}{more}); each row says why in its \
                 `error` column",
                some.len(),
                grasps.len(),
                names.join(", ")
            )))
        }
    }
}

/// One grasp file's evaluation, or why there is none, in the command line's words.
fn evaluate(
    path: &Path,
    wrench: Option<&Vec6>,
    options: &BuildOptions,
) -> Result<Evaluation, String> {
    let grasp = load_grasp(path).map_err(|f| match f {
        Failure::Bad(m) | Failure::Usage(m) => one_line(&m),
        Failure::ReaderGone => String::new(),
    })?;
    Evaluation::of(&grasp, wrench, options).map_err(|e| one_line(&phrase(&e)))
}

/// A message on one line, for a row: a parser's picture of the source (`2 | [[contacts]`
/// and the caret under it) left out, the lines around it joined by `: `. `info GRASP`
/// shows the whole message.
fn one_line(message: &str) -> String {
    let picture = |l: &str| {
        let digits = l.trim_start_matches(|c: char| c.is_ascii_digit());
        l.starts_with('|') || (digits.len() < l.len() && digits.trim_start().starts_with('|'))
    };
    let lines: Vec<&str> = (message.lines())
        .map(str::trim)
        .filter(|l| !l.is_empty() && !picture(l))
        .collect();
    lines.join(": ")
}

/// Writes `text`, between redraws of the progress bar when they share a terminal.
fn write(out: &mut Output, bar: &ProgressBar, shared: bool, text: &str) -> Result<(), Failure> {
    if shared {
        bar.suspend(|| out.write_str(text).and_then(|()| out.flush()))
    } else {
        out.write_str(text)
    }
}

/// A bar over the grasps evaluated, on standard error when it is a terminal.
fn progress(len: usize, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let style = ProgressStyle::with_template(
        "{spinner} quality {wide_bar} {pos}/{len} grasps [{elapsed} < {eta}]",
    )
    .expect("a valid template");
    ProgressBar::with_draw_target(Some(len as u64), ProgressDrawTarget::stderr()).with_style(style)
}

/// A CSV row ([`HEADER`]), empty where there is nothing to say.
fn csv_row(path: &Path, r: &Result<Evaluation, String>) -> String {
    let grasp = csv_field(&path.display().to_string());
    match r {
        Ok(e) => {
            let opt = |x: Option<f64>| x.map(|x| Num(x).to_string()).unwrap_or_default();
            let hardest = match e.weakest_wrench() {
                Some(w) => w.map(|x| Num(x).to_string()).join(","),
                None => ",,,,,".to_owned(),
            };
            format!(
                "{grasp},{},{},{},{},,{hardest}\n",
                e.force_closure,
                Num(e.epsilon()),
                e.vertices.map(|v| v.to_string()).unwrap_or_default(),
                opt(e.sigma)
            )
        }
        Err(m) => format!("{grasp},,,,,{},,,,,,\n", csv_field(m)),
    }
}

/// A JSON line with the CSV's keys in the CSV's order, the six `hardest_*` as one array
/// `hardest`, `null` where the CSV is empty.
fn json_row(path: &Path, r: &Result<Evaluation, String>) -> String {
    let grasp = json!(path.display().to_string());
    let (force_closure, epsilon, vertices, sigma, error, hardest) = match r {
        Ok(e) => (
            json!(e.force_closure),
            json!(e.epsilon()),
            json!(e.vertices),
            json!(e.sigma),
            Value::Null,
            json!(e.weakest_wrench()),
        ),
        Err(m) => (
            Value::Null,
            Value::Null,
            Value::Null,
            Value::Null,
            json!(m),
            Value::Null,
        ),
    };
    format!(
        "{{\"grasp\":{grasp},\"force_closure\":{force_closure},\"epsilon\":{epsilon},\
         \"vertices\":{vertices},\"sigma\":{sigma},\"error\":{error},\"hardest\":{hardest}}}\n"
    )
}

/// A CSV field, quoted when it holds a comma, a quote or a line break (RFC 4180).
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

/// `fx,fy,fz,tx,ty,tz`: six finite numbers.
fn parse_wrench(s: &str) -> Result<Vec6, String> {
    let valid = "write six finite numbers fx,fy,fz,tx,ty,tz, e.g. 0,0,-2.94,0,0,0";
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if s.trim().is_empty() {
        return Err(format!("the wrench is empty; {valid}"));
    }
    if parts.len() != 6 {
        let n = count(parts.len(), "component", "components");
        return Err(format!("`{s}` has {n}; {valid}"));
    }
    let mut w = [0.0; 6];
    for (k, (x, p)) in w.iter_mut().zip(&parts).enumerate() {
        let name = ["fx", "fy", "fz", "tx", "ty", "tz"][k];
        *x = p
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("{name} `{p}` is not a finite number; {valid}"))?;
    }
    Ok(w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrenches_parse_and_bad_ones_say_why() {
        assert_eq!(
            parse_wrench("0, 0, -2.94, 1e-3, 0, 5"),
            Ok([0.0, 0.0, -2.94, 1e-3, 0.0, 5.0])
        );
        let e = parse_wrench("1,2,3").unwrap_err();
        assert!(e.contains("3 components") && e.contains("six"), "{e}");
        let e = parse_wrench("1,2,3,4,nan,6").unwrap_err();
        assert!(e.contains("ty `nan`"), "{e}");
        let e = parse_wrench("1,2,3,4,5,x").unwrap_err();
        assert!(e.contains("tz `x`"), "{e}");
    }

    #[test]
    fn messages_fit_on_one_line() {
        let toml = "g.toml: TOML parse error at line 2, column 12\n  |\n2 | [[contacts]\n  |    \
                    ^\nunclosed array table, expected `]`\n";
        assert_eq!(
            one_line(toml),
            "g.toml: TOML parse error at line 2, column 12: unclosed array table, expected `]`"
        );
        assert_eq!(one_line("plain"), "plain");
    }

    #[test]
    fn csv_fields_with_commas_or_quotes_are_quoted() {
        assert_eq!(csv_field("a.toml"), "a.toml");
        assert_eq!(csv_field("contacts 1, 2"), "\"contacts 1, 2\"");
        assert_eq!(csv_field("say \"x\""), "\"say \"\"x\"\"\"");
    }
}
