//! `graspforce`: inspect a grasp, solve wrench streams, compare methods.
//!
//! A thin layer over the library: it parses arguments, calls the library and prints.
//! Exit codes: 0 success, 1 bad input or an infeasible request, 2 bad usage.
//!
//! Nothing prints with `println!` or `eprintln!`, which panic when a stream is closed or
//! full: standard output goes through [`output::print`] or [`output::Output`] (a reader
//! that went away ends the program quietly), standard error through [`note!`].
#![deny(clippy::print_stdout, clippy::print_stderr)]

mod bench;
mod build;
mod figure;
mod info;
mod input;
mod num;
mod offline;
mod output;
mod plot;
mod quality;
mod solve;
mod timing;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "graspforce",
    version,
    about = "Optimal contact forces for multifingered grasps (two-phase polar-polytope method)",
    long_about = None
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build the offline table of a grasp and summarize it.
    Info(info::Args),
    /// Solve a wrench stream: sigma, solution vertex and contact forces per instant (CSV:
    /// `t,sigma,vertex`, then `fi_n,fi_o,fi_t,fi_x,fi_y,fi_z` per contact i, and `fi_tau`, the
    /// torsion about the normal, after those of a soft contact).
    Solve(solve::Args),
    /// Build the offline table of a grasp and write it to a file for `solve --table`.
    Build(build::Args),
    /// Plot contact forces over time, or the grasp in three views (SVG or PNG).
    Plot(plot::Args),
    /// Time every online method per instant (the paper's Table I), the cold start and the
    /// offline phase.
    Bench(bench::Args),
    /// Score many grasps: force closure, the Ferrari-Canny epsilon, the vertex count, the
    /// wrench hardest to resist and, with `--wrench`, sigma for that load; one row per grasp
    /// file in input order (CSV: `grasp,force_closure,epsilon,vertices,sigma,error`, then
    /// `hardest_fx..hardest_tz`), on every core.
    Quality(quality::Args),
}

/// Where a wrench stream comes from.
#[derive(clap::Args, Debug, Clone)]
#[group(required = true, multiple = false)]
pub struct WrenchSource {
    /// A built-in trajectory: `teapot` (the paper's Section V, 1000 instants of 5 ms).
    #[arg(long, value_name = "NAME", value_parser = ["teapot"])]
    pub trajectory: Option<String>,
    /// A CSV file with header `t,fx,fy,fz,tx,ty,tz` (the external wrench), or `-` for
    /// standard input.
    #[arg(long, value_name = "CSV")]
    pub wrenches: Option<PathBuf>,
}

impl WrenchSource {
    /// The samples, all in memory (`solve` reads them one at a time instead).
    pub fn load(&self) -> graspforce::Result<Vec<graspforce::WrenchSample>> {
        match (&self.trajectory, &self.wrenches) {
            (Some(name), _) => graspforce::trajectory::named(name),
            (None, Some(path)) if output::is_dash(path) => {
                graspforce::trajectory::parse_csv(std::io::stdin().lock(), "standard input")
            }
            (None, Some(path)) => graspforce::trajectory::read_csv(path),
            (None, None) => unreachable!("clap requires one source"),
        }
    }
}

/// How a command ends when it does not succeed.
#[derive(Debug)]
pub enum Failure {
    /// Bad input or an infeasible request: the message, printed after `error: `; exit 1.
    Bad(String),
    /// Arguments that do not fit together: the message; exit 2, as clap's own usage errors.
    Usage(String),
    /// Standard output was closed by its reader (`| head`): nothing to say; exit 0.
    ReaderGone,
}

impl From<graspforce::Error> for Failure {
    fn from(e: graspforce::Error) -> Self {
        Failure::Bad(phrase(&e))
    }
}

impl Failure {
    /// A library error about one file.
    pub fn about(path: &std::path::Path, e: graspforce::Error) -> Failure {
        Failure::Bad(format!("{}: {}", path.display(), phrase(&e)))
    }
}

/// A numeric flag's value: a whole number from `lo` to `hi`, or a message that says what
/// would be valid (clap's own says only `invalid digit found in string`).
pub fn whole_number(s: &str, lo: u64, hi: u64) -> Result<u64, String> {
    let valid = format!("give a whole number from {lo} to {hi}");
    match s.trim().parse::<u64>() {
        Ok(n) if (lo..=hi).contains(&n) => Ok(n),
        Ok(n) => Err(format!("{n} is out of range; {valid}")),
        Err(e) if *e.kind() == std::num::IntErrorKind::PosOverflow => {
            Err(format!("{} is out of range; {valid}", s.trim()))
        }
        Err(_) => Err(format!("`{s}` is not a whole number; {valid}")),
    }
}

/// What a wrench stream is, for titles and messages: `trajectory NAME`, `standard input`
/// for `--wrenches -`, the file, or nothing when neither is given.
pub fn stream_name(trajectory: Option<&String>, wrenches: Option<&PathBuf>) -> String {
    match (trajectory, wrenches) {
        (Some(t), _) => format!("trajectory {t}"),
        (None, Some(w)) if output::is_dash(w) => "standard input".to_owned(),
        (None, Some(w)) => w.display().to_string(),
        (None, None) => String::new(),
    }
}

/// `n` with the singular or the plural words after it: "1 instant", "3 instants".
pub fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// A library error in the command line's words: the flag or command that changes it.
fn phrase(e: &graspforce::Error) -> String {
    use graspforce::Error;
    match e {
        Error::OverBudget { .. }
        | Error::BudgetReached { .. }
        | Error::PilotOverBudget { .. }
        | Error::OutOfMemory { .. }
        | Error::TableTooLarge { .. }
        | Error::InputTooLarge {
            what: "table file", ..
        } => {
            format!("{e} (--max-memory)")
        }
        Error::TableFile { .. } => format!("{e}; `graspforce build GRASP -o TABLE` writes one"),
        _ => e.to_string(),
    }
}

fn main() -> ExitCode {
    output::file_size_limit_fails_writes();
    let cli = Cli::parse();
    let result = match &cli.command {
        Command::Info(args) => info::run(args),
        Command::Solve(args) => solve::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Build(args) => build::run(args),
        Command::Plot(args) => plot::run(args),
        Command::Quality(args) => quality::run(args),
    };
    match result {
        Ok(()) | Err(Failure::ReaderGone) => ExitCode::SUCCESS,
        Err(Failure::Bad(message)) => {
            note!("error: {message}");
            ExitCode::from(1)
        }
        Err(Failure::Usage(message)) => {
            note!("error: {message}\n\nFor more information, try '--help'.");
            ExitCode::from(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::whole_number;

    #[test]
    fn whole_numbers_in_range_parse_and_others_say_what_is_valid() {
        assert_eq!(whole_number(" 7 ", 3, 1000), Ok(7));
        assert_eq!(whole_number("1000", 3, 1000), Ok(1000));
        for (bad, why) in [
            ("2", "2 is out of range"),
            ("1001", "1001 is out of range"),
            (
                "99999999999999999999",
                "99999999999999999999 is out of range",
            ),
            ("-3", "`-3` is not a whole number"),
            ("3.5", "`3.5` is not a whole number"),
            ("", "`` is not a whole number"),
        ] {
            let e = whole_number(bad, 3, 1000).unwrap_err();
            assert!(e.starts_with(why), "{bad}: {e}");
            assert!(
                e.ends_with("give a whole number from 3 to 1000"),
                "{bad}: {e}"
            );
        }
    }
}
