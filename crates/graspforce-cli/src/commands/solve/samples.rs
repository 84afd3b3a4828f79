//! The instants of a wrench stream (a named trajectory, a CSV file or standard input),
//! one at a time.

use crate::failure::Failure;
use crate::io::paths::is_dash;
use crate::io::source::WrenchSource;
use graspforce::WrenchSample;
use graspforce::trajectory::{self, Reader};
use std::fs::File;
use std::io::{BufReader, Stdin};

/// The instants of a wrench stream, one at a time.
pub enum Samples {
    Named {
        name: String,
        samples: std::vec::IntoIter<WrenchSample>,
        index: usize,
    },
    File(Reader<BufReader<File>>, bool),
    Stdin(Reader<BufReader<Stdin>>, bool),
}

/// `$body` with `$r` bound to the CSV reader of a stream, or `$named` for a named one.
macro_rules! csv {
    ($self:expr, $r:ident => $body:expr, $named:expr) => {
        match $self {
            Samples::File($r, _) => $body,
            Samples::Stdin($r, _) => $body,
            Samples::Named { .. } => $named,
        }
    };
}

impl WrenchSource {
    /// The stream, its header read and checked; nothing else is read yet.
    pub fn open(&self) -> Result<Samples, Failure> {
        Ok(match (&self.trajectory, &self.wrenches) {
            (Some(name), _) => Samples::Named {
                name: name.clone(),
                samples: trajectory::named(name)?.into_iter(),
                index: 0,
            },
            (None, Some(path)) if is_dash(path) => {
                use std::os::fd::AsFd;
                let stdin = std::io::stdin();
                let live = !is_a_file(stdin.as_fd());
                let input = BufReader::with_capacity(1 << 16, stdin);
                Samples::Stdin(Reader::new(input, "standard input")?, live)
            }
            (None, Some(path)) => {
                let live = std::fs::metadata(path).is_ok_and(|m| !m.is_file());
                Samples::File(trajectory::open(path)?, live)
            }
            (None, None) => unreachable!("clap requires one source"),
        })
    }
}

impl Samples {
    pub fn next(&mut self) -> Option<graspforce::Result<WrenchSample>> {
        match self {
            Samples::Named { samples, index, .. } => {
                *index += 1;
                samples.next().map(Ok)
            }
            Samples::File(r, _) => r.next(),
            Samples::Stdin(r, _) => r.next(),
        }
    }

    /// True when the next row is read and waiting: reading it does not wait for the input.
    pub fn row_waiting(&self) -> bool {
        match self {
            Samples::Named { .. } => true,
            Samples::File(r, _) => r.row_waiting(),
            Samples::Stdin(r, _) => r.row_waiting(),
        }
    }

    /// True when someone may be waiting for each answer: the input is not a regular file.
    pub fn live(&self) -> bool {
        match self {
            Samples::Named { .. } => false,
            Samples::File(_, live) | Samples::Stdin(_, live) => *live,
        }
    }

    pub fn ended(&self) -> bool {
        csv!(self, r => r.ended(), false)
    }

    pub fn time(&self) -> Option<f64> {
        csv!(self, r => r.time(), None)
    }

    pub fn line(&self) -> usize {
        csv!(self, r => r.line(), 0)
    }

    pub fn origin(&self) -> String {
        match self {
            Samples::Named { name, .. } => format!("trajectory {name}"),
            _ => csv!(self, r => r.origin().to_owned(), String::new()),
        }
    }

    /// The line last read (the instant, for a named trajectory), as messages name it.
    pub fn number(&self) -> usize {
        match self {
            Samples::Named { index, .. } => *index,
            _ => self.line(),
        }
    }
}

fn is_a_file(fd: std::os::fd::BorrowedFd<'_>) -> bool {
    fd.try_clone_to_owned()
        .map(File::from)
        .and_then(|f| f.metadata())
        .is_ok_and(|m| m.is_file())
}
