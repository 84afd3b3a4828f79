//! Reading an input file that is not a regular file (a FIFO, `<(cat g.toml)`, a device)
//! without waiting for ever: it is opened without blocking, and each read waits at most
//! [`PATIENCE`] for something to be written, so a FIFO that nobody writes to is an error
//! after a few seconds instead of a hang. Regular files are read as they always are.
//!
//! A wrench stream (`--wrenches FIFO`, `--wrenches -`) is not read through this: it is
//! live, and waits for its writer and each of its rows as long as they take.

use std::io::{self, Read};
use std::os::fd::AsRawFd;
use std::os::unix::fs::OpenOptionsExt;
use std::path::Path;
use std::time::{Duration, Instant};

/// How long a read of a FIFO or a device waits for bytes: for its first byte, and again
/// for each further piece after one has arrived.
pub const PATIENCE: Duration = Duration::from_secs(5);

/// A FIFO or a device opened without blocking; each read waits at most [`PATIENCE`].
pub struct Patient {
    file: std::fs::File,
    /// Bytes read so far, for the message of a stalled writer.
    read: u64,
}

/// `path` opened to be read patiently when it is not a regular file (nor a folder), or
/// `None` for a regular file, a folder, or a path that does not exist (read as before,
/// whose errors say so).
pub fn patient(path: &Path) -> io::Result<Option<Patient>> {
    match std::fs::metadata(path) {
        Ok(m) if !m.is_file() && !m.is_dir() => {}
        _ => return Ok(None),
    }
    // O_NONBLOCK: opening a FIFO for reading does not wait for a writer.
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)?;
    Ok(Some(Patient { file, read: 0 }))
}

impl Read for Patient {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let deadline = Instant::now() + PATIENCE;
        loop {
            // Polled first: with no writer yet, a read would give 0, which means the end.
            let left = deadline.saturating_duration_since(Instant::now());
            if !ready(&self.file, left)? {
                let seconds = PATIENCE.as_secs();
                return Err(io::Error::new(
                    io::ErrorKind::TimedOut,
                    match self.read {
                        0 => format!(
                            "nothing wrote to it within {seconds} seconds (a FIFO needs a \
                             writer); give a regular file or start its writer first"
                        ),
                        n => format!(
                            "nothing more was written to it within {seconds} seconds after \
                             {n} bytes; give a regular file or a writer that finishes"
                        ),
                    },
                ));
            }
            match self.file.read(buf) {
                Ok(n) => {
                    self.read += n as u64;
                    return Ok(n);
                }
                Err(e)
                    if e.kind() == io::ErrorKind::WouldBlock
                        || e.kind() == io::ErrorKind::Interrupted =>
                {
                    continue;
                }
                Err(e) => return Err(e),
            }
        }
    }
}

/// Waits at most `limit` until `file` can be read (bytes, or its writer gone): false when
/// the time ran out.
fn ready(file: &std::fs::File, limit: Duration) -> io::Result<bool> {
    let deadline = Instant::now() + limit;
    loop {
        let left = deadline.saturating_duration_since(Instant::now());
        let mut fds = libc::pollfd {
            fd: file.as_raw_fd(),
            events: libc::POLLIN,
            revents: 0,
        };
        let ms = left.as_millis().min(i32::MAX as u128) as i32;
        // SAFETY: `fds` is one valid pollfd for the length 1 given, and `file` keeps its
        // descriptor open for the call.
        let n = unsafe { libc::poll(&mut fds, 1, ms) };
        match n {
            0 => return Ok(false),
            n if n > 0 => return Ok(true),
            _ => {
                let e = io::Error::last_os_error();
                if e.kind() != io::ErrorKind::Interrupted {
                    return Err(e);
                }
            }
        }
    }
}

/// Reads all of `reader`, at most `limit` bytes and one more (so that a larger input can be
/// told from one of exactly `limit`).
pub fn read_at_most(reader: impl Read, limit: u64) -> io::Result<Vec<u8>> {
    let mut bytes = Vec::new();
    reader
        .take(limit.saturating_add(1))
        .read_to_end(&mut bytes)?;
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fifo(dir: &Path) -> std::path::PathBuf {
        let p = dir.join("f");
        let made = std::process::Command::new("mkfifo")
            .arg(&p)
            .status()
            .unwrap();
        assert!(made.success());
        p
    }

    #[test]
    fn a_fifo_without_a_writer_times_out_and_one_with_a_writer_is_read() {
        let dir = tempfile::tempdir().unwrap();
        let f = fifo(dir.path());
        let start = Instant::now();
        let e = read_at_most(patient(&f).unwrap().unwrap(), 100).unwrap_err();
        assert!(start.elapsed() >= PATIENCE);
        assert!(start.elapsed() < PATIENCE * 3);
        assert_eq!(e.kind(), io::ErrorKind::TimedOut);
        assert!(
            e.to_string()
                .contains("nothing wrote to it within 5 seconds")
        );

        let reader = patient(&f).unwrap().unwrap();
        let writer = {
            let f = f.clone();
            std::thread::spawn(move || std::fs::write(f, b"friction_sides = 4\n").unwrap())
        };
        assert_eq!(read_at_most(reader, 100).unwrap(), b"friction_sides = 4\n");
        writer.join().unwrap();
        // Past the limit: one byte more than it, never the rest.
        assert_eq!(
            read_at_most(patient(Path::new("/dev/zero")).unwrap().unwrap(), 7)
                .unwrap()
                .len(),
            8
        );
        // A writer that stalls after a few bytes, its end held open.
        let reader = patient(&f).unwrap().unwrap();
        let mut held = std::fs::OpenOptions::new().write(true).open(&f).unwrap();
        std::io::Write::write_all(&mut held, b"friction").unwrap();
        let e = read_at_most(reader, 100).unwrap_err();
        assert!(
            e.to_string()
                .contains("nothing more was written to it within 5 seconds after 8 bytes"),
            "{e}"
        );
        drop(held);
        assert!(patient(dir.path()).unwrap().is_none());
        assert!(patient(&dir.path().join("none")).unwrap().is_none());
    }
}
