//! What the commands read and write, beyond the library's own readers.
//!
//! From the top of the chain down (each module uses only those after it):
//! - [`source`]: where a wrench stream comes from;
//! - [`load`]: grasp and table files, in the command line's words;
//! - [`output`]: atomic file outputs, renamed into place when complete;
//! - [`stdio`]: printing on standard output, notes on standard error;
//! - [`signals`]: the temporaries of uncommitted outputs, removed on a signal that ends the
//!   program, and the file size limit;
//! - [`paths`]: what an output path names, and which paths are one file;
//! - [`write_failure`]: failed writes in the user's words;
//! - [`patient`]: FIFOs and devices read without waiting for ever, and reads of at most a
//!   size.

pub mod load;
pub mod output;
pub mod paths;
pub mod patient;
pub mod signals;
pub mod source;
pub mod stdio;
pub mod write_failure;
