//! Standard output and standard error for what is not a file output: [`print`] a text,
//! [`note!`](crate::io::stdio::note) a diagnostic line. Neither panics on a closed or full
//! stream: standard output closed by its reader (`graspforce info g.toml --json | head -1`)
//! ends the program quietly ([`Failure::ReaderGone`]); diagnostics never fail the program.

use crate::failure::Failure;
use crate::io::write_failure::stdout_failure;
use std::io::{self, Write};

/// Writes a diagnostic line to standard error; a closed or full standard error is ignored,
/// never a panic.
macro_rules! note {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($arg)*);
    }};
}
pub(crate) use note;

/// Prints `text` on standard output; a reader that went away gives [`Failure::ReaderGone`].
pub fn print(text: &str) -> Result<(), Failure> {
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| stdout_failure(e, "the output"))
}
