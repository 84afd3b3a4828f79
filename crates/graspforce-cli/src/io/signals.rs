//! Every signal that would end the program and can be caught (Ctrl-C's SIGINT, Ctrl-\'s
//! SIGQUIT, SIGTERM, SIGHUP, SIGUSR1, SIGUSR2, SIGALRM, SIGVTALRM, SIGPROF, and SIGXCPU
//! from `ulimit -t`), while a file is being written, removes its temporary file before
//! the program ends as the signal would end it ([`Pending`]); nothing is left beside the
//! target. (SIGKILL cannot be caught: its temporary stays, the target intact.)
//! A write past the file size limit (`ulimit -f`) fails with a message instead of the
//! SIGXFSZ that would end the program in the middle ([`file_size_limit_fails_writes`]).

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, Once, PoisonError};

/// The temporary file of an output not yet committed, listed in [`PENDING`] while this
/// lives, so that a signal that ends the program removes it first.
pub struct Pending(PathBuf);

/// The temporaries of the outputs not yet committed.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

impl Pending {
    pub fn lock() -> MutexGuard<'static, Vec<PathBuf>> {
        // A list left by a panic is still a list of paths.
        PENDING.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Lists `temp` (in `list`, [`Pending::lock`]ed).
    pub fn enter(list: &mut Vec<PathBuf>, temp: &Path) -> Pending {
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
pub fn watch_signals() {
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
