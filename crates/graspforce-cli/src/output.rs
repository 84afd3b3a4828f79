//! Where the command's output goes, without losing data.
//!
//! - A file is written to a temporary file beside its target and renamed into place only when
//!   it is complete, so a full disk, a failure half-way or Ctrl-C leaves the old file intact
//!   and a reader never sees half a file.
//! - An output that would replace one of the command's inputs, or another of its outputs, is
//!   refused before anything is read.
//! - Standard output closed by its reader (`graspforce info g.toml --json | head -1`) ends
//!   the program quietly ([`Failure::ReaderGone`]); diagnostics on standard error never fail
//!   the program ([`note!`](crate::note)).
//! - Numbers print in the shortest form that reads back exactly ([`Num`]).

use crate::Failure;
use std::fmt;
use std::io::{self, BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};

/// Writes a diagnostic line to standard error; a closed or full standard error is ignored,
/// never a panic.
#[macro_export]
macro_rules! note {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}

/// True for the path `-`, which means standard input or standard output.
pub fn is_dash(path: &Path) -> bool {
    path == Path::new("-")
}

/// An output: standard output, or a file replaced atomically by [`Output::commit`].
pub struct Output {
    sink: Sink,
    what: &'static str,
}

enum Sink {
    Stdout(BufWriter<io::Stdout>),
    File {
        file: BufWriter<tempfile::NamedTempFile>,
        target: PathBuf,
    },
    /// A device or a named pipe (`/dev/null`, a FIFO read by a controller), written in place:
    /// a file renamed over it would replace the device itself.
    Device {
        file: BufWriter<std::fs::File>,
        target: PathBuf,
    },
}

impl Output {
    /// `what` (for example "the CSV") written to `path`, or to standard output for `-`.
    ///
    /// A file is created as a temporary file in the target's directory; nothing replaces
    /// `path` until [`Output::commit`]. Dropping an uncommitted output removes the temporary.
    pub fn create(path: &Path, what: &'static str) -> Result<Output, Failure> {
        if is_dash(path) {
            return Ok(Output::stdout(what));
        }
        let fail =
            |e: io::Error| Failure::Bad(format!("{}: cannot write {what}: {e}", path.display()));
        if path.is_dir() {
            return Err(fail(io::Error::new(
                io::ErrorKind::IsADirectory,
                "it is a directory; give a file name",
            )));
        }
        if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
            let file = std::fs::OpenOptions::new()
                .write(true)
                .open(path)
                .map_err(fail)?;
            return Ok(Output {
                sink: Sink::Device {
                    file: BufWriter::with_capacity(1 << 16, file),
                    target: path.to_owned(),
                },
                what,
            });
        }
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        // The mode a plain create would give (0666 less the umask), or the replaced file's.
        let mode = std::fs::metadata(path).map_or_else(
            |_| std::os::unix::fs::PermissionsExt::from_mode(0o666),
            |m| m.permissions(),
        );
        let tmp = tempfile::Builder::new()
            .prefix(&format!(".{name}."))
            .suffix(".tmp")
            .permissions(mode)
            .tempfile_in(dir)
            .map_err(fail)?;
        Ok(Output {
            sink: Sink::File {
                file: BufWriter::with_capacity(1 << 16, tmp),
                target: path.to_owned(),
            },
            what,
        })
    }

    /// `what` written to standard output.
    pub fn stdout(what: &'static str) -> Output {
        Output {
            sink: Sink::Stdout(BufWriter::with_capacity(1 << 16, io::stdout())),
            what,
        }
    }

    /// True when this output is standard output and standard output is a terminal.
    pub fn is_terminal(&self) -> bool {
        matches!(self.sink, Sink::Stdout(_)) && io::stdout().is_terminal()
    }

    /// Writes `text`.
    pub fn write_str(&mut self, text: &str) -> Result<(), Failure> {
        let r = match &mut self.sink {
            Sink::Stdout(w) => w.write_all(text.as_bytes()),
            Sink::File { file, .. } => file.write_all(text.as_bytes()),
            Sink::Device { file, .. } => file.write_all(text.as_bytes()),
        };
        r.map_err(|e| self.failure(e))
    }

    /// Hands buffered bytes to the operating system (per row, for a live stream).
    pub fn flush(&mut self) -> Result<(), Failure> {
        let r = match &mut self.sink {
            Sink::Stdout(w) => w.flush(),
            Sink::File { file, .. } => file.flush(),
            Sink::Device { file, .. } => file.flush(),
        };
        r.map_err(|e| self.failure(e))
    }

    /// Finishes the output: flushes standard output, or syncs the temporary file and renames
    /// it over the target.
    pub fn commit(self) -> Result<(), Failure> {
        let what = self.what;
        match self.sink {
            Sink::Stdout(mut w) => w.flush().map_err(|e| stdout_failure(e, what)),
            Sink::File { file, target } => {
                let fail = |e: io::Error| {
                    Failure::Bad(format!("{}: cannot write {what}: {e}", target.display()))
                };
                let tmp = file.into_inner().map_err(|e| fail(e.into_error()))?;
                tmp.as_file().sync_all().map_err(fail)?;
                tmp.persist(&target).map_err(|e| fail(e.error))?;
                Ok(())
            }
            Sink::Device { mut file, target } => file.flush().map_err(|e| {
                Failure::Bad(format!("{}: cannot write {what}: {e}", target.display()))
            }),
        }
    }

    fn failure(&self, e: io::Error) -> Failure {
        match &self.sink {
            Sink::Stdout(_) => stdout_failure(e, self.what),
            Sink::File { target, .. } | Sink::Device { target, .. } => Failure::Bad(format!(
                "{}: cannot write {}: {e}",
                target.display(),
                self.what
            )),
        }
    }
}

fn stdout_failure(e: io::Error, what: &str) -> Failure {
    if e.kind() == io::ErrorKind::BrokenPipe {
        Failure::ReaderGone
    } else {
        Failure::Bad(format!("cannot write {what} to standard output: {e}"))
    }
}

/// Writes `bytes` to `path` atomically (see [`Output`]).
pub fn write_file(path: &Path, bytes: &[u8], what: &'static str) -> Result<(), Failure> {
    let mut out = Output::create(path, what)?;
    let r = match &mut out.sink {
        Sink::Stdout(w) => w.write_all(bytes),
        Sink::File { file, .. } => file.write_all(bytes),
        Sink::Device { file, .. } => file.write_all(bytes),
    };
    r.map_err(|e| out.failure(e))?;
    out.commit()
}

/// Prints `text` on standard output; a reader that went away gives [`Failure::ReaderGone`].
pub fn print(text: &str) -> Result<(), Failure> {
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| stdout_failure(e, "the output"))
}

/// Refuses an output that is one of the inputs or another output (`-` is never compared).
///
/// `inputs` and `outputs` pair a flag or argument name with its path. Two paths are the same
/// file when they resolve to the same directory entry, through symlinks, `..` and hard links.
pub fn distinct(inputs: &[(&str, &Path)], outputs: &[(&str, &Path)]) -> Result<(), Failure> {
    for (i, (out_name, out)) in outputs.iter().enumerate() {
        if is_dash(out) {
            continue;
        }
        let earlier = outputs[..i].iter();
        for (in_name, input) in inputs.iter().chain(earlier) {
            if !is_dash(input) && same_file(input, out) {
                return Err(Failure::Usage(format!(
                    "{out_name} {} is the same file as {in_name}; writing it would destroy \
                     it; give another file name",
                    out.display()
                )));
            }
        }
    }
    Ok(())
}

fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        // One of them does not exist yet: the same name in the same directory is the same file.
        _ => resolved(a).is_some() && resolved(a) == resolved(b),
    }
}

fn resolved(p: &Path) -> Option<PathBuf> {
    let dir = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    Some(std::fs::canonicalize(dir).ok()?.join(p.file_name()?))
}

/// An `f64` printed in the shortest form that reads back to the same number: plain
/// (`0.005`, `-20`) between 1e-4 and 1e16, with an exponent (`1.0622117761303837e-33`,
/// `1e308`) outside.
#[derive(Clone, Copy)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let a = self.0.abs();
        if self.0 == 0.0 || !a.is_finite() || (1e-4..1e16).contains(&a) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_exactly_in_short_form() {
        for x in [
            0.0,
            -0.0,
            0.005,
            -20.0,
            1.0622117761303837e-33,
            1e308,
            -1e-300,
            f64::MIN_POSITIVE,
            5e-324,
            123456789.123,
            1e16,
            9.999999999999998e15,
            1e-4,
            9.9e-5,
        ] {
            let s = Num(x).to_string();
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
            assert!(s.len() <= 24, "{s}");
        }
        assert_eq!(
            Num(1.0622117761303837e-33).to_string(),
            "1.0622117761303837e-33"
        );
        assert_eq!(Num(1e308).to_string(), "1e308");
        assert_eq!(Num(0.005).to_string(), "0.005");
        assert_eq!(Num(-20.0).to_string(), "-20");
    }

    #[test]
    fn an_output_is_not_an_input() {
        let dir = tempfile::tempdir().unwrap();
        let g = dir.path().join("g.toml");
        std::fs::write(&g, "x").unwrap();
        let same = dir.path().join("sub/../g.toml");
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        let e = distinct(&[("GRASP", &g)], &[("--out", &same)]);
        assert!(matches!(e, Err(Failure::Usage(m)) if m.contains("same file as GRASP")));
        let new = dir.path().join("new.csv");
        let e = distinct(&[], &[("--out", &new), ("--certificate", &new)]);
        assert!(
            matches!(e, Err(Failure::Usage(m)) if m.contains("--certificate")
            && m.contains("same file as --out"))
        );
        assert!(distinct(&[("GRASP", &g)], &[("--out", &new), ("x", Path::new("-"))]).is_ok());
    }

    #[test]
    fn a_named_pipe_is_written_in_place_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("fifo");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if !made.is_ok_and(|s| s.success()) {
            return; // no mkfifo here: nothing to test
        }
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
        };
        let mut out = Output::create(&fifo, "the CSV").unwrap();
        out.write_str("row\n").unwrap();
        out.commit().unwrap();
        assert_eq!(reader.join().unwrap(), "row\n");
        let kind = std::fs::metadata(&fifo).unwrap().file_type();
        assert!(kind.is_fifo(), "the named pipe was replaced");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn a_file_appears_only_when_committed() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.csv");
        std::fs::write(&p, "old").unwrap();
        let mut out = Output::create(&p, "the CSV").unwrap();
        out.write_str("new").unwrap();
        out.flush().unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
        drop(out);
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "temporary left behind"
        );
        let mut out = Output::create(&p, "the CSV").unwrap();
        out.write_str("new").unwrap();
        out.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
        // The replaced file keeps its mode, and a new one gets what a plain create gives.
        use std::os::unix::fs::PermissionsExt;
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o640)).unwrap();
        Output::create(&p, "the CSV").unwrap().commit().unwrap();
        assert_eq!(mode(&p), 0o640);
        let plain = dir.path().join("plain");
        std::fs::write(&plain, "").unwrap();
        let new = dir.path().join("new.csv");
        Output::create(&new, "the CSV").unwrap().commit().unwrap();
        assert_eq!(mode(&new), mode(&plain));
    }
}
