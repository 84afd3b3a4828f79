//! Building the offline table from the command line: the memory budget, a progress bar
//! for builds that take more than a second, and what a refusal says about the contacts.

use crate::failure::Failure;
use crate::flags::parse_size;
use graspforce::polytope::Progress;
use graspforce::prelude::*;
use graspforce::{BuildOptions, Error, ForceTable, Grasp};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::Path;
use std::time::{Duration, Instant};

/// Options of every command that builds a table.
#[derive(clap::Args, Debug, Clone)]
pub struct BuildArgs {
    /// Memory budget of each offline build, e.g. `4G`, `512M`, `64k` (at least 1000 bytes):
    /// a build estimated to need more is refused before it starts. Default 4G, or less
    /// under an address-space limit (`ulimit -v`): half of what is left, shared among the
    /// builds that run at once.
    #[arg(long, value_name = "SIZE", value_parser = parse_size)]
    pub max_memory: Option<usize>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

impl BuildArgs {
    /// The library's options, for one build at a time.
    pub fn options(&self) -> BuildOptions {
        self.options_for(1)
    }

    /// The library's options for `jobs` builds that run at once: `--max-memory` for each,
    /// or the default budget for that many ([`graspforce::budget::default_max_bytes`]).
    pub fn options_for(&self, jobs: usize) -> BuildOptions {
        BuildOptions {
            max_bytes: (self.max_memory)
                .unwrap_or_else(|| graspforce::budget::default_max_bytes(jobs)),
            ..BuildOptions::default()
        }
    }

    /// Builds the table of `grasp`, with a progress bar on standard
    /// error when the build outlasts a second and standard error is a terminal.
    pub fn build(&self, grasp: &Grasp) -> graspforce::Result<ForceTable> {
        let options = self.options();
        let start = Instant::now();
        let show = !self.quiet && std::io::stderr().is_terminal();
        let mut bar: Option<ProgressBar> = None;
        let mut progress = |p: Progress| {
            if !show || start.elapsed() < Duration::from_secs(1) {
                return;
            }
            let b = bar.get_or_insert_with(|| {
                let style = ProgressStyle::with_template(
                    "{spinner} offline phase, {elapsed}: {pos} vertices wrapped of {len} found so \
                     far",
                )
                .expect("a valid template");
                ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr())
                    .with_style(style)
                    .with_elapsed(start.elapsed())
            });
            b.set_length(p.found as u64);
            b.set_position(p.processed as u64);
        };
        let table = ForceTable::build_with_progress(grasp, &options, &mut progress);
        if let Some(b) = bar {
            b.finish_and_clear();
        }
        table
    }
}

/// A failed build of the grasp in `path`, in the command line's words; a grasp that is not
/// force-closure and has frictionless contacts is told which of them push along their
/// normals only.
pub fn refused(path: &Path, grasp: &Grasp, e: Error) -> Failure {
    let hint = match (&e, grasp.frictionless_hint()) {
        (Error::NotForceClosure { .. }, Some(h)) => format!("; {h}"),
        _ => String::new(),
    };
    match Failure::about(path, e) {
        Failure::Bad(m) => Failure::Bad(m + &hint),
        other => other,
    }
}

// The paths solve's files import these from (`crate::offline::…`).
