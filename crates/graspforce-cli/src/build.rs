//! `graspforce build`: the offline table of a grasp, written to a file.

use crate::Failure;
use crate::offline::BuildArgs;
use graspforce::Grasp;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The grasp file (TOML, or JSON with the same fields).
    grasp: PathBuf,
    /// The table file to write.
    #[arg(long, short, value_name = "TABLE")]
    out: PathBuf,
    #[command(flatten)]
    build: BuildArgs,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    let grasp = Grasp::load(&args.grasp)?;
    let table = args
        .build
        .build(&grasp)
        .map_err(|e| Failure::about(&args.grasp, e))?;
    let bytes = table.to_bytes();
    std::fs::write(&args.out, &bytes).map_err(|e| {
        Failure::Bad(format!(
            "{}: cannot write the table file: {e}",
            args.out.display()
        ))
    })?;
    eprintln!(
        "wrote {}: {} vertices, {} bases, {} bytes; offline phase {:.2} ms",
        args.out.display(),
        table.vertices().len(),
        table.bases().len(),
        bytes.len(),
        table.offline_time().as_secs_f64() * 1e3
    );
    Ok(())
}
