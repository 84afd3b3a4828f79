//! `quality --files-from LIST`: the grasp files named in a list, one path a line, for more
//! files than a command line takes (`find grasps -name '*.toml' | graspforce quality
//! --files-from -`).
//!
//! A line is a path exactly as written (spaces kept; a `\r` before its `\n` dropped),
//! relative to the current folder (not the list's), as `tar -T` reads one; blank lines are
//! skipped. A path that names no readable grasp file, `-` included, is an error in its own
//! row, as a missing file on the command line is.

use crate::failure::Failure;
use crate::io::paths::is_dash;
use std::ffi::OsStr;
use std::io::{BufRead, BufReader, Read};
use std::os::unix::ffi::OsStrExt;
use std::path::{Path, PathBuf};

/// The longest line taken: Linux's `PATH_MAX`.
pub const MAX_LINE: usize = 4096;

/// The most lines a list may hold, blank ones included (at most about a gigabyte of
/// paths in memory).
pub const MAX_LINES: u64 = 10_000_000;

/// The paths of `list` (a file, or `-` for standard input), in order.
pub fn read(list: &Path) -> Result<Vec<PathBuf>, Failure> {
    let name = if is_dash(list) {
        "standard input".to_owned()
    } else {
        list.display().to_string()
    };
    let cannot = |e: std::io::Error| {
        Failure::Bad(format!(
            "{name}: cannot read the list of grasp files: {e}; give a file of paths, one a \
             line, or `-` for standard input"
        ))
    };
    let mut reader: Box<dyn BufRead> = if is_dash(list) {
        Box::new(std::io::stdin().lock())
    } else {
        match std::fs::metadata(list) {
            Ok(m) if m.is_dir() => {
                return Err(Failure::Bad(format!(
                    "{name}: is a folder, not a list of grasp files; give a file of paths, \
                     one a line (`find DIR -name '*.toml' | graspforce quality --files-from \
                     -` lists a folder's)"
                )));
            }
            _ => Box::new(BufReader::new(std::fs::File::open(list).map_err(cannot)?)),
        }
    };
    let mut paths = Vec::new();
    let mut line = Vec::new();
    for number in 1u64.. {
        line.clear();
        let limit = MAX_LINE as u64 + 2;
        let got = (&mut reader)
            .take(limit)
            .read_until(b'\n', &mut line)
            .map_err(cannot)?;
        if got == 0 {
            break;
        }
        if line.last() == Some(&b'\n') {
            line.pop();
            if line.last() == Some(&b'\r') {
                line.pop();
            }
        }
        let at = |what: String| Failure::Bad(format!("{name}, line {number}: {what}"));
        if number > MAX_LINES {
            return Err(at(format!(
                "more than {MAX_LINES} lines; split the list and run each part"
            )));
        }
        if line.len() > MAX_LINE {
            return Err(at(format!(
                "longer than {MAX_LINE} bytes, so not a path; give one path a line"
            )));
        }
        if line.is_empty() {
            continue;
        }
        if line.contains(&0) {
            return Err(at(
                "holds a NUL byte, which no path has; give one path a line, separated by \
                 newlines (`find -print`, not `-print0`)"
                    .into(),
            ));
        }
        paths.push(PathBuf::from(OsStr::from_bytes(&line)));
    }
    if paths.is_empty() {
        return Err(Failure::Bad(format!(
            "{name}: names no grasp file; give one path a line"
        )));
    }
    Ok(paths)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn list(text: &[u8]) -> Result<Vec<PathBuf>, String> {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("list.txt");
        std::fs::write(&p, text).unwrap();
        read(&p).map_err(|f| match f {
            Failure::Bad(m) | Failure::Usage(m) => m,
            Failure::ReaderGone => "reader gone".into(),
        })
    }

    #[test]
    fn lines_are_paths_as_written() {
        let got = list(b"a.toml\n\n b c.toml \r\nlast.json").unwrap();
        let want: Vec<PathBuf> = ["a.toml", " b c.toml ", "last.json"]
            .iter()
            .map(PathBuf::from)
            .collect();
        assert_eq!(got, want);
        let odd = list(b"\xff\xfe.toml\n").unwrap();
        assert_eq!(odd[0].as_os_str().as_bytes(), b"\xff\xfe.toml");
    }

    #[test]
    fn bad_lists_say_where_and_what_is_valid() {
        let e = list(b"\n\r\n\n").unwrap_err();
        assert!(
            e.ends_with("list.txt: names no grasp file; give one path a line"),
            "{e}"
        );
        let mut long = b"a.toml\n".to_vec();
        long.extend(std::iter::repeat_n(b'x', MAX_LINE + 1));
        long.extend(b"\nb.toml\n");
        let e = list(&long).unwrap_err();
        assert!(
            e.contains("list.txt, line 2: longer than 4096 bytes"),
            "{e}"
        );
        // The longest line taken, and one ending at the end of the file.
        let mut edge = vec![b'y'; MAX_LINE];
        edge.extend(b"\r\n");
        edge.extend(vec![b'z'; MAX_LINE]);
        assert_eq!(list(&edge).unwrap().len(), 2);
        let e = list(b"a.toml\nb\0.toml\n").unwrap_err();
        assert!(e.contains("line 2: holds a NUL byte"), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let e = match read(dir.path()) {
            Err(Failure::Bad(m)) => m,
            _ => panic!("a folder was taken as a list"),
        };
        assert!(e.contains("is a folder, not a list of grasp files"), "{e}");
        let e = match read(&dir.path().join("none.txt")) {
            Err(Failure::Bad(m)) => m,
            _ => panic!("a missing list was taken"),
        };
        assert!(
            e.contains("none.txt: cannot read the list of grasp files"),
            "{e}"
        );
    }
}
