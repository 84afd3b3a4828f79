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
//! - Every signal that would end the program and can be caught (Ctrl-C's SIGINT, Ctrl-\'s
//!   SIGQUIT, SIGTERM, SIGHUP, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, and SIGXCPU
//!   from `ulimit -t`), while a file is being written, removes its temporary file before
//!   the program ends as the signal would end it ([`Pending`]); nothing is left beside the
//!   target. (SIGKILL cannot be caught: its temporary stays, the target intact.)
//!   A write past the file size limit (`ulimit -f`) fails with a message instead of the
//!   SIGXFSZ that would end the program in the middle ([`file_size_limit_fails_writes`]).
//! - A symbolic link is followed, even to a file that does not exist yet, and stays a
//!   link; a loop of links, a folder that is missing or is a file, a name longer than 255
//!   bytes and a folder that cannot be written are refused before any work
//!   ([`Output::check`]).

use crate::Failure;
use std::io::{self, BufWriter, IsTerminal, Write};
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, Once, PoisonError};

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
    /// A temporary file beside `target`, renamed over it on commit (and removed when
    /// dropped before). `path` is the name the user gave, for messages; `target` is the
    /// file it names, through symbolic links.
    File {
        file: BufWriter<std::fs::File>,
        temp: tempfile::TempPath,
        target: PathBuf,
        path: PathBuf,
        /// Dropped after `temp`, which removes the file first.
        _pending: Pending,
    },
    /// Something that is not a regular file (`/dev/null`, a FIFO, a terminal): written
    /// directly, since renaming over it would replace the device with a file.
    Direct {
        file: BufWriter<std::fs::File>,
        target: PathBuf,
    },
}

impl Output {
    /// `what` (for example "the CSV") written to `path`, or to standard output for `-`.
    ///
    /// A file is created as a temporary file in the target's directory; nothing replaces
    /// `path` until [`Output::commit`]. Dropping an uncommitted output removes the temporary.
    /// The new file keeps the permissions of the file it replaces (a new one gets the usual
    /// ones, 0666 less the umask); a symbolic link stays a link, and the file it points to
    /// is replaced, or made when it does not exist yet.
    pub fn create(path: &Path, what: &'static str) -> Result<Output, Failure> {
        let fail = |e: io::Error| cannot_write(path, what, e);
        let (target, existing) = match plan(path, what)? {
            Plan::Stdout => return Ok(Output::stdout(what)),
            Plan::Direct => {
                let file = std::fs::OpenOptions::new()
                    .write(true)
                    .open(path)
                    .map_err(fail)?;
                return Ok(Output {
                    sink: Sink::Direct {
                        file: BufWriter::with_capacity(1 << 16, file),
                        target: path.to_owned(),
                    },
                    what,
                });
            }
            Plan::File { target, existing } => (target, existing),
        };
        let (tmp, entry) = temporary(&target).map_err(|e| fail(plain(e)))?;
        if let Some(m) = &existing
            && let Err(e) = tmp.as_file().set_permissions(m.permissions())
        {
            // Removed, then off the list.
            drop(tmp);
            drop(entry);
            return Err(fail(e));
        }
        let (file, temp) = tmp.into_parts();
        Ok(Output {
            sink: Sink::File {
                file: BufWriter::with_capacity(1 << 16, file),
                temp,
                target,
                path: path.to_owned(),
                _pending: entry,
            },
            what,
        })
    }

    /// Refuses early, before any work, an output [`Output::create`] would refuse: a
    /// directory, a loop of symbolic links, a file in a folder that does not exist, that
    /// is a file or that cannot be written (a temporary is made there and removed), a name
    /// longer than [`NAME_MAX`] bytes.
    pub fn check(path: &Path, what: &'static str) -> Result<(), Failure> {
        if let Plan::File { target, .. } = plan(path, what)? {
            // Removed at once, and off the list.
            let probe = temporary(&target).map_err(|e| match e.kind() {
                io::ErrorKind::PermissionDenied => Failure::Bad(format!(
                    "{}: cannot write {what}: the folder {} is not writable for you; choose a \
                     folder you may write",
                    path.display(),
                    parent(&target).display()
                )),
                _ => cannot_write(path, what, plain(e)),
            })?;
            drop(probe);
        }
        Ok(())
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
    #[allow(dead_code, reason = "for solve's rows")]
    pub fn write_str(&mut self, text: &str) -> Result<(), Failure> {
        self.write_bytes(text.as_bytes())
    }

    /// Writes `bytes`.
    pub fn write_bytes(&mut self, bytes: &[u8]) -> Result<(), Failure> {
        let r = match &mut self.sink {
            Sink::Stdout(w) => w.write_all(bytes),
            Sink::File { file, .. } => file.write_all(bytes),
            Sink::Direct { file, .. } => file.write_all(bytes),
        };
        r.map_err(|e| self.failure(e))
    }

    /// Hands buffered bytes to the operating system (per row, for a live stream).
    #[allow(dead_code, reason = "for solve's live stream")]
    pub fn flush(&mut self) -> Result<(), Failure> {
        let r = match &mut self.sink {
            Sink::Stdout(w) => w.flush(),
            Sink::File { file, .. } => file.flush(),
            Sink::Direct { file, .. } => file.flush(),
        };
        r.map_err(|e| self.failure(e))
    }

    /// Finishes the output: flushes standard output, or syncs the temporary file and renames
    /// it over the target.
    pub fn commit(self) -> Result<(), Failure> {
        let what = self.what;
        match self.sink {
            Sink::Stdout(mut w) => w.flush().map_err(|e| stdout_failure(e, what)),
            Sink::File {
                file,
                temp,
                target,
                path,
                _pending: entry,
            } => {
                let fail = |e: io::Error| cannot_write(&path, what, e);
                let synced = (file.into_inner().map_err(|e| e.into_error()))
                    .and_then(|file| file.sync_all());
                let done = match synced {
                    Err(e) => {
                        drop(temp);
                        Err(fail(e))
                    }
                    Ok(()) => {
                        // The rename under the lock of the pending temporaries: a signal now
                        // waits for it (the output is then complete) instead of removing the
                        // temporary under it. A rename that fails removes the temporary.
                        let list = Pending::lock();
                        let renamed = temp.persist(&target);
                        drop(list);
                        renamed.map(drop).map_err(|e| fail(plain(e.error)))
                    }
                };
                // Off the list once the temporary is renamed or removed.
                drop(entry);
                done
            }
            Sink::Direct { mut file, target } => {
                file.flush().map_err(|e| cannot_write(&target, what, e))
            }
        }
    }

    fn failure(&self, e: io::Error) -> Failure {
        match &self.sink {
            Sink::Stdout(_) => stdout_failure(e, self.what),
            Sink::File { path, .. } | Sink::Direct { target: path, .. } => {
                cannot_write(path, self.what, e)
            }
        }
    }
}

/// The longest file name Linux takes, in bytes.
pub const NAME_MAX: usize = 255;

/// A temporary file beside `target`, `.NAME.XXXXXX.tmp`, or `.gf.XXXXXX.tmp` when that
/// would be longer than [`NAME_MAX`], listed as pending until the second part is dropped.
fn temporary(target: &Path) -> io::Result<(tempfile::NamedTempFile, Pending)> {
    let name = target.file_name().unwrap_or_default().to_string_lossy();
    // The dot before the name, the dot after it, six random characters and `.tmp`.
    let prefix = match name.len() + 12 > NAME_MAX {
        true => ".gf.".to_owned(),
        false => format!(".{name}."),
    };
    // Signals watched first, then the temporary made and listed under the lock of the
    // pending temporaries, so that no signal comes between its creation and its entry.
    watch_signals();
    let mut pending = Pending::lock();
    let tmp = tempfile::Builder::new()
        .prefix(&prefix)
        .suffix(".tmp")
        .permissions(std::fs::Permissions::from_mode(0o666))
        .tempfile_in(parent(target))?;
    let entry = Pending::enter(&mut pending, tmp.path());
    Ok((tmp, entry))
}

/// The temporary file of an output not yet committed, listed in [`PENDING`] while this
/// lives, so that a signal that ends the program removes it first.
struct Pending(PathBuf);

/// The temporaries of the outputs not yet committed.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

impl Pending {
    fn lock() -> MutexGuard<'static, Vec<PathBuf>> {
        // A list left by a panic is still a list of paths.
        PENDING.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Lists `temp` (in `list`, [`Pending::lock`]ed).
    fn enter(list: &mut Vec<PathBuf>, temp: &Path) -> Pending {
        list.push(temp.to_owned());
        Pending(temp.to_owned())
    }
}

impl Drop for Pending {
    fn drop(&mut self) {
        let mut list = Pending::lock();
        if let Some(i) = list.iter().position(|p| *p == self.0) {
            list.swap_remove(i);
        }
    }
}

/// The signals whose default action ends the program and that a program can catch: a
/// terminal's (SIGINT, SIGQUIT, SIGHUP), `kill`'s (SIGTERM), a batch scheduler's (SIGUSR1,
/// SIGUSR2, SIGALRM, SIGXCPU from the CPU time limit), timers' (SIGVTALRM, SIGPROF), and
/// SIGXFSZ, which [`file_size_limit_fails_writes`] ignores from the start (a write past the
/// limit then fails instead), so that it is watched only where it could not be ignored.
const ENDING: [i32; 11] = [
    libc::SIGHUP,
    libc::SIGINT,
    libc::SIGQUIT,
    libc::SIGTERM,
    libc::SIGUSR1,
    libc::SIGUSR2,
    libc::SIGALRM,
    libc::SIGVTALRM,
    libc::SIGPROF,
    libc::SIGXCPU,
    libc::SIGXFSZ,
];

/// From the first file output on: a thread that waits for the [`ENDING`] signals, removes
/// the temporaries of the outputs not committed, and ends the program as the signal's
/// default action would (the shell sees it killed by that signal). A signal the program
/// was started with ignored (SIGHUP under `nohup`, SIGINT for a shell script's background
/// job) stays ignored. Where the signals cannot be watched, they keep their action.
fn watch_signals() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let watched: Vec<i32> = ENDING.into_iter().filter(|&s| !ignored(s)).collect();
        if watched.is_empty() {
            return;
        }
        // The thread first: signals caught with no thread to act on them would be ignored.
        let (give, take) = std::sync::mpsc::channel::<signal_hook::iterator::Signals>();
        let watcher = std::thread::Builder::new()
            .name("signals".into())
            .spawn(move || {
                let Ok(mut signals) = take.recv() else {
                    return;
                };
                if let Some(signal) = signals.forever().next() {
                    // The lock is kept to the end: no temporary is made or renamed meanwhile.
                    let list = Pending::lock();
                    for temp in list.iter() {
                        let _ = std::fs::remove_file(temp);
                    }
                    // This ends the program (raising the signal, or abort as a last
                    // resort); the exit after it is not reached.
                    let _ = signal_hook::low_level::emulate_default_handler(signal);
                    std::process::exit(128 + signal);
                }
            });
        if watcher.is_ok()
            && let Ok(signals) = signal_hook::iterator::Signals::new(&watched)
        {
            let _ = give.send(signals);
        }
    });
}

/// Whether `signal`'s action is to be ignored (`SIG_IGN`), as the program was started.
fn ignored(signal: i32) -> bool {
    action(signal) == Some(libc::SIG_IGN)
}

/// Called first in `main`: SIGXFSZ, which the file size limit (`ulimit -f`) sends to a
/// write past it and whose default action ends the program in the middle of the write, is
/// ignored (unless it was set to be caught), so that the write fails instead (EFBIG) and
/// the output's error says so and removes its temporary. Every write's result is checked.
pub fn file_size_limit_fails_writes() {
    if action(libc::SIGXFSZ) == Some(libc::SIG_DFL) {
        // SAFETY: signal(2) with SIG_IGN installs no handler; it only sets the
        // disposition of SIGXFSZ, before any other thread exists.
        unsafe { libc::signal(libc::SIGXFSZ, libc::SIG_IGN) };
    }
}

/// The handler of `signal` (`SIG_DFL`, `SIG_IGN` or a function), if it can be read.
fn action(signal: i32) -> Option<libc::sighandler_t> {
    let mut action = std::mem::MaybeUninit::<libc::sigaction>::zeroed();
    // SAFETY: with a null new action, sigaction only writes the current action into
    // `action`, which is valid for writes of a `libc::sigaction`.
    let read = unsafe { libc::sigaction(signal, std::ptr::null(), action.as_mut_ptr()) };
    // SAFETY: a zeroed `libc::sigaction` is initialized (its integers, pointer-sized
    // handler, signal set and optional `sa_restorer`, None, are all valid as zero), and
    // sigaction has filled it on success.
    (read == 0).then(|| unsafe { action.assume_init() }.sa_sigaction)
}

/// How an output path is written.
enum Plan {
    Stdout,
    /// Not a regular file: written in place.
    Direct,
    /// A regular file, new or replacing `existing`, through symbolic links.
    File {
        target: PathBuf,
        existing: Option<std::fs::Metadata>,
    },
}

fn plan(path: &Path, what: &str) -> Result<Plan, Failure> {
    if is_dash(path) {
        return Ok(Plan::Stdout);
    }
    let existing = match std::fs::metadata(path) {
        Ok(m) => Some(m),
        Err(e) if e.raw_os_error() == Some(libc::ELOOP) => {
            return Err(Failure::Bad(format!(
                "{}: cannot write {what}: it is a symbolic link that leads back to itself \
                 (a loop of links, or more than 40 in a row); remove it or give another file \
                 name",
                path.display()
            )));
        }
        Err(_) => None,
    };
    match &existing {
        Some(m) if m.is_dir() => {
            return Err(cannot_write(
                path,
                what,
                io::Error::new(
                    io::ErrorKind::IsADirectory,
                    "it is a directory; give a file name",
                ),
            ));
        }
        Some(m) if !m.is_file() => return Ok(Plan::Direct),
        _ if path.file_name().is_none() => {
            return Err(Failure::Usage(format!(
                "`{}` names no file to write {what} to; give a file name",
                path.display()
            )));
        }
        // `x.csv/` names a folder: the rename at the end would fail, after all the work.
        _ if ends_in_slash(path) => {
            return Err(Failure::Usage(format!(
                "`{}` ends in `/`, so it names a folder, not a file to write {what} to; give a \
                 file name",
                path.display()
            )));
        }
        // A read-only file is not replaced behind its owner's back (a shell's `>` would
        // refuse it too); opening it for writing, without truncating, changes nothing.
        Some(_) => {
            let opened = std::fs::OpenOptions::new().write(true).open(path);
            if opened.is_err_and(|e| e.kind() == io::ErrorKind::PermissionDenied) {
                return Err(Failure::Bad(format!(
                    "{}: cannot write {what}: the file is read-only for you; make it writable \
                     (chmod u+w) or give another file name",
                    path.display()
                )));
            }
        }
        None => {}
    }
    // A link to a file that does not exist yet is followed: the file is made where it
    // points, and the link stays.
    let link = match existing {
        Some(_) => None,
        None => link_target(path),
    };
    let target = match (&existing, &link) {
        (Some(_), _) => std::fs::canonicalize(path).unwrap_or_else(|_| path.to_owned()),
        (None, Some(to)) => to.clone(),
        (None, None) => path.to_owned(),
    };
    let refuse = |why: String| {
        let link = match &link {
            Some(to) => format!("it is a symbolic link to {}, and ", to.display()),
            None => String::new(),
        };
        Err(Failure::Bad(format!(
            "{}: cannot write {what}: {link}{why}",
            path.display()
        )))
    };
    if link.is_some() && (ends_in_slash(&target) || target.file_name().is_none()) {
        return refuse(
            "that names a folder, not a file; point it to a file or give another file name".into(),
        );
    }
    let bytes = target.file_name().map_or(0, |n| n.len());
    if bytes > NAME_MAX {
        return refuse(format!(
            "the file name is {bytes} bytes long, more than the {NAME_MAX} a file name may \
             have; give a shorter name"
        ));
    }
    let dir = parent(&target);
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => {}
        Ok(_) => {
            return refuse(format!(
                "{} is a file, not a folder; give a path in a folder",
                dir.display()
            ));
        }
        Err(_) => return refuse(format!("the folder {} does not exist", dir.display())),
    }
    Ok(Plan::File { target, existing })
}

/// Where the symbolic link `path` leads when it leads nowhere yet: the path its chain of
/// links ends at (relative ones taken from the folder of the link that holds them), or
/// `None` when `path` is no link or the chain is longer than the kernel follows.
fn link_target(path: &Path) -> Option<PathBuf> {
    let mut at = path.to_owned();
    for hops in 0..=40 {
        let is_link = std::fs::symlink_metadata(&at).is_ok_and(|m| m.file_type().is_symlink());
        if !is_link {
            return (hops > 0).then_some(at);
        }
        let to = std::fs::read_link(&at).ok()?;
        at = match at.parent() {
            Some(d) if !to.is_absolute() && !d.as_os_str().is_empty() => d.join(to),
            _ => to,
        };
    }
    None
}

/// True when `path` as written ends in `/` (`out/`, `t.table/`).
fn ends_in_slash(path: &Path) -> bool {
    use std::os::unix::ffi::OsStrExt;
    path.as_os_str().as_bytes().ends_with(b"/")
}

/// The folder of `path` (`.` for a bare name).
fn parent(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// An error of the tempfile crate without the temporary's name, which means nothing to
/// the user.
fn plain(e: io::Error) -> io::Error {
    if e.get_ref().is_some() {
        io::Error::from(e.kind())
    } else {
        e
    }
}

fn cannot_write(path: &Path, what: &str, e: io::Error) -> Failure {
    let hint = match e.kind() {
        io::ErrorKind::StorageFull => "; free some space or write elsewhere",
        io::ErrorKind::PermissionDenied => "; choose a file and folder you may write",
        io::ErrorKind::FileTooLarge => "; it is over the file size limit (ulimit -f)",
        _ => "",
    };
    Failure::Bad(format!(
        "{}: cannot write {what}: {e}{hint}",
        path.display()
    ))
}

fn stdout_failure(e: io::Error, what: &str) -> Failure {
    if e.kind() == io::ErrorKind::BrokenPipe {
        Failure::ReaderGone
    } else {
        let hint = match e.kind() {
            io::ErrorKind::StorageFull => "; free some space or write elsewhere",
            io::ErrorKind::FileTooLarge => "; it is over the file size limit (ulimit -f)",
            _ => "",
        };
        Failure::Bad(format!("cannot write {what} to standard output: {e}{hint}"))
    }
}

/// Writes `bytes` to `path` atomically (see [`Output`]).
pub fn write_file(path: &Path, bytes: &[u8], what: &'static str) -> Result<(), Failure> {
    let mut out = Output::create(path, what)?;
    out.write_bytes(bytes)?;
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

/// Where `p` is, or will be written: through a symbolic link that leads to no file yet.
fn resolved(p: &Path) -> Option<PathBuf> {
    let p = link_target(p).unwrap_or_else(|| p.to_owned());
    Some(std::fs::canonicalize(parent(&p)).ok()?.join(p.file_name()?))
}

pub use crate::num::Num;

#[cfg(test)]
mod tests {
    use super::*;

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
    }

    #[test]
    fn a_replaced_file_keeps_its_permissions_and_its_symbolic_link() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.table");
        let link = dir.path().join("link.table");
        std::fs::write(&real, "old").unwrap();
        std::fs::set_permissions(&real, std::fs::Permissions::from_mode(0o640)).unwrap();
        std::os::unix::fs::symlink("real.table", &link).unwrap();
        write_file(&link, b"new", "the table").unwrap();
        assert!(link.symlink_metadata().unwrap().file_type().is_symlink());
        assert_eq!(std::fs::read_to_string(&real).unwrap(), "new");
        let mode = std::fs::metadata(&real).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o640);
    }

    #[test]
    fn a_new_file_gets_the_usual_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let umask = std::fs::read_to_string("/proc/self/status")
            .ok()
            .and_then(|s| {
                let l = s.lines().find(|l| l.starts_with("Umask:"))?.to_owned();
                u32::from_str_radix(l.split_whitespace().nth(1)?, 8).ok()
            })
            .unwrap_or(0o022);
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("new.csv");
        write_file(&p, b"x", "the CSV").unwrap();
        let mode = std::fs::metadata(&p).unwrap().permissions().mode();
        assert_eq!(
            mode & 0o777,
            0o666 & !umask,
            "not the 0600 of a temporary file"
        );
    }

    #[test]
    fn a_fifo_is_written_in_place_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(&fifo).unwrap())
        };
        write_file(&fifo, b"through the pipe", "the CSV").unwrap();
        assert_eq!(reader.join().unwrap(), b"through the pipe");
        let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
        assert!(kind.is_fifo(), "the FIFO was replaced by a file");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn directories_and_missing_folders_are_refused_before_any_work() {
        let dir = tempfile::tempdir().unwrap();
        let e = Output::check(dir.path(), "the table");
        assert!(matches!(e, Err(Failure::Bad(m)) if m.contains("it is a directory")));
        let e = Output::check(&dir.path().join("no/such/t.table"), "the table");
        assert!(
            matches!(e, Err(Failure::Bad(m)) if m.contains("the folder") && m.contains("does not exist"))
        );
        assert!(Output::check(&dir.path().join("t.table"), "the table").is_ok());
        assert!(Output::check(Path::new("-"), "the table").is_ok());
        for nothing in ["", "no/such/.."] {
            let e = Output::check(Path::new(nothing), "the table");
            assert!(matches!(e, Err(Failure::Usage(m)) if m.contains("give a file name")));
        }
        for folder in ["..", "/"] {
            let e = Output::check(Path::new(folder), "the table");
            assert!(matches!(e, Err(Failure::Bad(m)) if m.contains("it is a directory")));
        }
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn write_errors_name_the_users_path_not_the_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("t.table");
        let mut out = Output::create(&p, "the table").unwrap();
        let e = out.failure(io::Error::from(io::ErrorKind::StorageFull));
        let Failure::Bad(m) = e else {
            panic!("not Bad")
        };
        assert!(
            m.starts_with(&format!("{}: cannot write the table", p.display())),
            "{m}"
        );
        assert!(
            m.contains("free some space") && !m.contains(".t.table."),
            "{m}"
        );
        out.write_str("x").unwrap();
        drop(out);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
        assert!(matches!(
            plain(io::Error::other("at path /x/.t.table.abc.tmp")).kind(),
            io::ErrorKind::Other
        ));
        assert_eq!(plain(io::Error::other("x")).to_string(), "other error");
    }
}
