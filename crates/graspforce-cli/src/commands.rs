//! One module per command, each with its `Args` (clap) and its `run`. (`solve` is the
//! crate's `solve` module for now.)

pub mod bench;
pub mod build;
pub mod info;
pub mod plot;
pub mod quality;
