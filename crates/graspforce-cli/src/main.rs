//! `graspforce`: inspect a grasp, solve wrench streams, compare methods.
//!
//! A thin layer over the library: it parses arguments, calls the library and prints.
//! Exit codes: 0 success, 1 bad input or an infeasible request, 2 bad usage.
//!
//! Nothing prints with `println!` or `eprintln!`, which panic when a stream is closed or
//! full: standard output goes through [`io::stdio::print`] or [`io::output::Output`] (a
//! reader that went away ends the program quietly), standard error through [`note!`].
#![deny(clippy::print_stdout, clippy::print_stderr)]

// From the top of the chain down, each using only those after it: commands,
// offline, io; then contact, failure, flags, num and words, which use no other module
// (tests/layout.rs holds the chain).
mod commands;
mod contact;
mod failure;
mod flags;
mod io;
mod num;
mod offline;
mod words;

use clap::{Parser, Subcommand};
use commands::{bench, build, info, plot, quality, solve};
use failure::Failure;
use io::stdio::note;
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

fn main() -> ExitCode {
    io::signals::file_size_limit_fails_writes();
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
