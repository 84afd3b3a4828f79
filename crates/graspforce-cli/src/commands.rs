//! One module per command, each with its `Args` (clap) and its `run`.

pub mod bench;
pub mod build;
pub mod info;
pub mod plot;
pub mod quality;
pub mod solve;
