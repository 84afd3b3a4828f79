//! The first half of `solve`'s two-stage pipeline: one thread reads the wrench stream,
//! parses it, walks to each instant's answer and checks it, and hands the instants on, in order, in
//! blocks through a bounded channel; the other (the caller) checks, summarizes, formats and
//! writes them. Memory stays bounded (a few blocks are in flight, and used blocks come back
//! to be filled again), the order of rows and of error messages is that of the stream, and
//! a live stream's block is handed on as soon as no further row is waiting, so that each
//! row is written as soon as it is solved.

use super::samples::Samples;
use super::summary::measure;
use crate::num::Num;
use graspforce::prelude::*;
use graspforce::{Error, ForceTable, MethodKind, Solution, WrenchSample};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, SyncSender};
use std::time::{Duration, Instant};

/// The most instants in one block.
pub(super) const BLOCK_ROWS: usize = 256;

/// The most blocks waiting in the channel: enough (some 8,000 rows, a few MB) that a thread
/// put aside by the scheduler of a busy machine does not soon stop the other.
pub(super) const BLOCKS_IN_FLIGHT: usize = 32;

/// One instant of the stream, as the reading thread leaves it.
pub(super) struct Item {
    /// The line of the stream (or the instant of a named trajectory) it was read from.
    pub(super) number: usize,
    pub(super) sample: WrenchSample,
    /// The method's answer, when [`Item::failed`] is `None`.
    pub(super) sol: Solution,
    /// The library's check of the answer ([`measure`]), made on this thread: the other
    /// formats the rows, which costs about as much as parsing, walking and checking them.
    pub(super) measured: Result<(f64, f64), String>,
    /// What went wrong reading or solving the instant: its message (where, then what), and
    /// whether the stream ended there.
    pub(super) failed: Option<(String, bool)>,
}

/// Instants in stream order.
pub(super) struct Block {
    /// The first `len` are this block's; the rest are kept for reuse.
    pub(super) items: Vec<Item>,
    pub(super) len: usize,
    /// Hand the rows on at once after writing them: the next row is not yet in.
    pub(super) flush: bool,
}

impl Block {
    pub(super) fn items(&self) -> &[Item] {
        &self.items[..self.len]
    }
}

/// What the reading thread tells when the stream is done.
pub(super) struct Tail {
    /// The time spent in the method's solve, over every instant.
    pub(super) time: Duration,
    /// The stream's name, as messages give it.
    pub(super) origin: String,
    /// The last line read.
    pub(super) line: usize,
}

/// Where an instant is, as messages give it, from its [`Item::number`].
pub(super) enum Place {
    Named(String),
    Csv(String),
}

impl Place {
    pub(super) fn of(samples: &Samples) -> Place {
        match samples {
            Samples::Named { name, .. } => Place::Named(name.clone()),
            _ => Place::Csv(samples.origin()),
        }
    }

    /// `w.csv, line 7 (t = 0.03)`, or `trajectory teapot, instant 7 (t = 0.03)`.
    pub(super) fn at(&self, number: usize, t: Option<f64>) -> String {
        let place = match self {
            Place::Named(name) => format!("trajectory {name}, instant {number}"),
            Place::Csv(origin) => format!("{origin}, line {number}"),
        };
        match t {
            Some(t) => format!("{place} (t = {})", Num(t)),
            None => place,
        }
    }
}

/// Reads and solves every instant of `samples` by `method`, handing them on in blocks
/// through `blocks`, and taking used blocks back from `used`. Ends at the end of the stream,
/// or as soon as the other side stops listening.
pub(super) fn read_and_solve(
    mut samples: Samples,
    table: Arc<ForceTable>,
    method: MethodKind,
    blocks: SyncSender<Block>,
    used: Receiver<Block>,
) -> Tail {
    let mut solver = method.solver(&table);
    let place = Place::of(&samples);
    let live = samples.live();
    let mut time = Duration::ZERO;
    let next_block = || match used.try_recv() {
        Ok(mut block) => {
            block.len = 0;
            block
        }
        Err(_) => Block {
            items: Vec::with_capacity(BLOCK_ROWS),
            len: 0,
            flush: false,
        },
    };
    let mut block = next_block();
    // Rows (or the header) handed on since the last flush.
    let mut unflushed = true;
    let tail = |samples: &Samples, time| Tail {
        time,
        origin: samples.origin(),
        line: samples.line(),
    };
    loop {
        if live && !samples.row_waiting() && (unflushed || block.len > 0) {
            block.flush = true;
            if blocks.send(block).is_err() {
                return tail(&samples, time);
            }
            block = next_block();
            unflushed = false;
        }
        let Some(next) = samples.next() else { break };
        if block.len == block.items.len() {
            block.items.push(Item {
                number: 0,
                sample: WrenchSample {
                    t: 0.0,
                    w_ext: [0.0; 6],
                },
                sol: Solution::new(&table),
                measured: Ok((0.0, 0.0)),
                failed: None,
            });
        }
        let item = &mut block.items[block.len];
        block.len += 1;
        item.number = samples.number();
        match next {
            Ok(s) => {
                item.sample = s;
                let start = Instant::now();
                let solved = solver.solve(&s.w_ext, &mut item.sol);
                time += start.elapsed();
                item.failed = solved
                    .err()
                    .map(|e| (format!("{}: {e}", place.at(item.number, Some(s.t))), false));
                if item.failed.is_none() {
                    item.measured = measure(&table, &s, &item.sol);
                }
            }
            Err(e) => {
                let message = format!("{}: {}", place.at(item.number, samples.time()), problem(&e));
                item.failed = Some((message, samples.ended()));
            }
        }
        if block.len == BLOCK_ROWS {
            block.flush = false;
            if blocks.send(block).is_err() {
                return tail(&samples, time);
            }
            block = next_block();
            unflushed = live;
        }
    }
    if block.len > 0 {
        block.flush = live;
        let _ = blocks.send(block);
    }
    tail(&samples, time)
}

/// What an error says, without the file and line (the caller names them).
fn problem(e: &Error) -> String {
    match e {
        Error::Wrenches { problem, .. } => problem.clone(),
        e => e.to_string(),
    }
}
