//! Building the offline table from the command line: the memory budget, and a progress
//! bar for builds that take more than a second.

use graspforce::polytope::Progress;
use graspforce::{BuildOptions, ForceTable, Grasp};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::{Duration, Instant};

/// Options of every command that builds a table.
#[derive(clap::Args, Debug, Clone)]
pub struct BuildArgs {
    /// Memory budget of the offline build, e.g. `4G`, `512M` (default 4G): a build
    /// estimated to need more is refused before it starts.
    #[arg(long, value_name = "SIZE", value_parser = parse_size)]
    pub max_memory: Option<usize>,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

impl BuildArgs {
    /// The library's options.
    pub fn options(&self) -> BuildOptions {
        let mut o = BuildOptions::default();
        if let Some(b) = self.max_memory {
            o.max_bytes = b;
        }
        o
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

/// `4G`, `512M`, `64k`, or a number of bytes.
fn parse_size(s: &str) -> Result<usize, String> {
    let t = s.trim();
    let (num, mult) = match t.chars().last() {
        Some('k' | 'K') => (&t[..t.len() - 1], 1usize << 10),
        Some('m' | 'M') => (&t[..t.len() - 1], 1 << 20),
        Some('g' | 'G') => (&t[..t.len() - 1], 1 << 30),
        _ => (t, 1),
    };
    let v: f64 = num
        .parse()
        .map_err(|_| format!("`{s}` is not a size; write e.g. 4G, 512M or 1000000"))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(format!("`{s}` is not a positive size"));
    }
    Ok((v * mult as f64) as usize)
}

#[cfg(test)]
mod tests {
    use super::parse_size;

    #[test]
    fn sizes_parse_with_units() {
        assert_eq!(parse_size("4G"), Ok(4 << 30));
        assert_eq!(parse_size("512m"), Ok(512 << 20));
        assert_eq!(parse_size("1000"), Ok(1000));
        assert!(parse_size("lots").is_err());
        assert!(parse_size("-1G").is_err());
    }
}
