//! Building the offline table from the command line: the memory budget, a progress bar
//! for builds that take more than a second, and what a refusal says about the contacts.

use crate::Failure;
use graspforce::polytope::Progress;
use graspforce::prelude::*;
use graspforce::{BuildOptions, Contact, Error, ForceTable, Grasp};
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

/// Reads the grasp file `path`, in the command line's words: `-` is refused (a grasp is
/// read from a file), and a table file written by `graspforce build` is named as one.
///
/// A FIFO or a device is read without waiting for ever ([`crate::input`]): a FIFO that
/// nothing writes to is an error after [`crate::input::PATIENCE`].
pub fn load_grasp(path: &Path) -> Result<Grasp, Failure> {
    not_stdin("GRASP", path, "a grasp")?;
    let loaded = match crate::input::patient(path) {
        Ok(None) => Grasp::load(path),
        Ok(Some(reader)) => grasp_from(path, reader),
        Err(source) => Err(cannot_read_grasp(path, source)),
    };
    loaded.map_err(|e| match e {
        Error::Parse { .. } if is_table_file(path) => Failure::Bad(format!(
            "{}: this is a table file written by `graspforce build`, not a grasp file; \
             `graspforce solve --table {}` reads it, every other command reads the grasp \
             file it was built from",
            path.display(),
            path.display()
        )),
        e => Failure::from(e),
    })
}

/// The grasp in the FIFO or device `path`, read from `reader` as [`Grasp::load`] reads a
/// file: at most [`MAX_GRASP_BYTES`](graspforce::MAX_GRASP_BYTES), UTF-8, JSON when
/// the name ends in `.json`, TOML otherwise.
fn grasp_from(path: &Path, reader: crate::input::Patient) -> graspforce::Result<Grasp> {
    let limit = graspforce::MAX_GRASP_BYTES;
    let origin = path.display().to_string();
    let bytes =
        crate::input::read_at_most(reader, limit).map_err(|e| cannot_read_grasp(path, e))?;
    if bytes.len() as u64 > limit {
        return Err(Error::InputTooLarge {
            origin,
            what: "grasp file",
            limit,
        });
    }
    let text = String::from_utf8(bytes).map_err(|e| Error::Parse {
        origin: origin.clone(),
        message: format!(
            "not a text file: invalid UTF-8 at byte {}; a grasp file is TOML or JSON text",
            e.utf8_error().valid_up_to()
        ),
    })?;
    let is_json = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("json"));
    match is_json {
        true => Grasp::from_json_str(&text, &origin),
        false => Grasp::from_toml_str(&text, &origin),
    }
}

fn cannot_read_grasp(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.to_owned(),
        action: "cannot read the grasp file",
        source,
    }
}

/// Reads the table file `path` (`solve --table`) within the memory budget `max_bytes`; a
/// FIFO or a device as [`load_grasp`] reads one, without waiting for ever, and no further
/// than its header declares.
pub fn load_table(path: &Path, max_bytes: usize) -> Result<ForceTable, Failure> {
    not_stdin("--table", path, "a table")?;
    let io = |source| Error::Io {
        path: path.to_owned(),
        action: "cannot read the table file",
        source,
    };
    let mut reader = match crate::input::patient(path) {
        Ok(None) => return Ok(ForceTable::load(path, max_bytes)?),
        Ok(Some(reader)) => reader,
        Err(e) => return Err(io(e).into()),
    };
    let origin = path.display().to_string();
    // The header: the magic, the format version, the payload's length and its CRC.
    const HEADER: u64 = 8 + 4 + 8 + 4;
    let mut bytes = crate::input::read_at_most(&mut reader, HEADER - 1).map_err(io)?;
    if bytes.len() as u64 == HEADER && bytes[..8] == graspforce::table_file::MAGIC {
        let declared = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
        let total = declared.saturating_add(HEADER);
        if total > max_bytes as u64 {
            return Err(Error::TableTooLarge {
                origin,
                bytes: total,
                budget: max_bytes,
            }
            .into());
        }
        // One byte past what is declared tells a padded file.
        let rest = crate::input::read_at_most(reader, declared).map_err(io)?;
        bytes.extend_from_slice(&rest);
    }
    Ok(ForceTable::from_bytes(&bytes, &origin).map_err(graspforce::Error::from)?)
}

/// Refuses `-` for an input that is read from a file (only `--wrenches` reads standard
/// input): it would otherwise be a file named `-` that does not exist.
pub fn not_stdin(name: &str, path: &Path, what: &str) -> Result<(), Failure> {
    match crate::output::is_dash(path) {
        false => Ok(()),
        true => Err(Failure::Usage(format!(
            "{name} is `-`, but {what} is read from a file, not from standard input; give its \
             path (`./-` for a file named `-`, /dev/stdin to read standard input)"
        ))),
    }
}

/// True when `path` is a regular file that starts as a table file does.
fn is_table_file(path: &Path) -> bool {
    use std::io::Read;
    let mut magic = [0u8; 8];
    std::fs::metadata(path).is_ok_and(|m| m.is_file())
        && std::fs::File::open(path).is_ok_and(|mut f| {
            f.read_exact(&mut magic).is_ok() && magic == graspforce::table_file::MAGIC
        })
}

/// True for a soft contact (`model = "soft"`), whose force carries a torsion about its
/// normal (0 when its `torsional_friction` is).
pub fn is_soft(c: &Contact) -> bool {
    c.model.name() == "soft"
}

/// Contacts by their 1-based numbers, as a person reads them: `contact 3`, `contacts 1, 2
/// and 4`.
pub fn contact_list(numbers: &[usize]) -> String {
    let numbers: Vec<String> = numbers.iter().map(|i| i.to_string()).collect();
    match numbers.as_slice() {
        [] => "no contacts".to_owned(),
        [one] => format!("contact {one}"),
        [rest @ .., last] => format!("contacts {} and {last}", rest.join(", ")),
    }
}

/// A failed build of the grasp in `path`, in the command line's words; a grasp that is not
/// force-closure and has frictionless contacts is told which of them push along their
/// normals only.
pub fn refused(path: &std::path::Path, grasp: &Grasp, e: Error) -> Failure {
    let hint = match (&e, grasp.frictionless_hint()) {
        (Error::NotForceClosure { .. }, Some(h)) => format!("; {h}"),
        _ => String::new(),
    };
    match Failure::about(path, e) {
        Failure::Bad(m) => Failure::Bad(m + &hint),
        other => other,
    }
}

/// `4G`, `512M`, `64k` (powers of 1024; `4GB`, `4GiB` too), or a number of bytes; at
/// least 1000 bytes.
pub fn parse_size(s: &str) -> Result<usize, String> {
    let valid = "write e.g. 4G, 512M, 64k or 1000000 (bytes), at least 1000 bytes";
    let t = s.trim();
    let t = t
        .strip_suffix("iB")
        .or_else(|| t.strip_suffix('B'))
        .or_else(|| t.strip_suffix('b'))
        .unwrap_or(t);
    let (num, mult) = match t.chars().last() {
        Some('k' | 'K') => (&t[..t.len() - 1], 1u64 << 10),
        Some('m' | 'M') => (&t[..t.len() - 1], 1 << 20),
        Some('g' | 'G') => (&t[..t.len() - 1], 1 << 30),
        Some('t' | 'T') => (&t[..t.len() - 1], 1 << 40),
        _ => (t, 1),
    };
    let v: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("`{s}` is not a size; {valid}"))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(format!("`{s}` is not a positive size; {valid}"));
    }
    let bytes = v * mult as f64;
    if bytes < 1000.0 {
        return Err(format!(
            "`{s}` is less than 1000 bytes, too little for any table; {valid}"
        ));
    }
    // Sizes beyond the address space mean "no limit".
    Ok(if bytes >= usize::MAX as f64 {
        usize::MAX
    } else {
        bytes as usize
    })
}

#[cfg(test)]
mod tests {
    use super::parse_size;

    #[test]
    fn sizes_parse_with_units() {
        assert_eq!(parse_size("4G"), Ok(4 << 30));
        assert_eq!(parse_size("512m"), Ok(512 << 20));
        assert_eq!(parse_size("1000"), Ok(1000));
        assert_eq!(parse_size("4GB"), Ok(4 << 30));
        assert_eq!(parse_size("1.5KiB"), Ok(1536));
        assert_eq!(parse_size("1e30G"), Ok(usize::MAX));
        for bad in ["lots", "-1G", "0", "0.5", "100", "nan", "inf", "G", ""] {
            let e = parse_size(bad).unwrap_err();
            assert!(e.contains("at least 1000 bytes"), "{bad}: {e}");
        }
    }
}
