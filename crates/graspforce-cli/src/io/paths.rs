//! What an output path on the command line names, checked before any work: `-` (standard
//! output), the file a symbolic link leads to (followed, even to a file that does not exist
//! yet, and kept a link), whether two paths are one file, and how the path is written
//! ([`Plan`]). A loop of links, a folder that is missing or is a file, a name longer than
//! [`NAME_MAX`] bytes and a read-only file are refused.

use crate::failure::Failure;
use crate::io::write_failure::cannot_write;
use std::io;
use std::path::{Path, PathBuf};

/// True for the path `-`, which means standard input or standard output.
pub fn is_dash(path: &Path) -> bool {
    path == Path::new("-")
}

/// The longest file name Linux takes, in bytes.
pub const NAME_MAX: usize = 255;

/// How an output path is written.
pub enum Plan {
    Stdout,
    /// Not a regular file: written in place.
    Direct,
    /// A regular file, new or replacing `existing`, through symbolic links.
    File {
        target: PathBuf,
        existing: Option<std::fs::Metadata>,
    },
}

pub fn plan(path: &Path, what: &str) -> Result<Plan, Failure> {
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
pub fn parent(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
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
}
