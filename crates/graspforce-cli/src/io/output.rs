//! A command's output, without losing data ([`Output`]): a file is written to a temporary
//! file beside its target and renamed into place only when it is complete, so a full disk,
//! a failure half-way or Ctrl-C leaves the old file intact and a reader never sees half a
//! file. Something that is not a regular file (`/dev/null`, a FIFO) is written in place;
//! standard output is `-`.

use crate::failure::Failure;
use crate::io::paths::{NAME_MAX, Plan, parent, plan};
use crate::io::signals::{Pending, watch_signals};
use crate::io::write_failure::{cannot_write, plain, stdout_failure};
use std::io::{self, BufWriter, IsTerminal, Write};
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};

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

/// Writes `bytes` to `path` atomically (see [`Output`]).
pub fn write_file(path: &Path, bytes: &[u8], what: &'static str) -> Result<(), Failure> {
    let mut out = Output::create(path, what)?;
    out.write_bytes(bytes)?;
    out.commit()
}

#[cfg(test)]
mod tests {
    use super::*;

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
