//! `graspforce build`: the offline table of a grasp, written to a file.

use crate::failure::Failure;
use crate::io::load::load_grasp;
use crate::io::output::{Output, write_file};
use crate::io::paths::{distinct, is_dash};
use crate::io::stdio::note;
use crate::offline::BuildArgs;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// The grasp file (TOML, or JSON with the same fields).
    grasp: PathBuf,
    /// The table file to write (`-`: standard output, when it is not a terminal). It is
    /// written beside its target and renamed into place when complete, so a failure
    /// leaves an older table intact.
    #[arg(long, short, value_name = "TABLE")]
    out: PathBuf,
    #[command(flatten)]
    build: BuildArgs,
}

pub fn run(args: &Args) -> Result<(), Failure> {
    distinct(&[("GRASP", &args.grasp)], &[("--out", &args.out)])?;
    if is_dash(&args.out) && Output::stdout("the table").is_terminal() {
        return Err(Failure::Usage(
            "--out - would write a binary table to the terminal; give a file name or \
             redirect standard output"
                .to_owned(),
        ));
    }
    Output::check(&args.out, "the table file")?;
    let grasp = load_grasp(&args.grasp)?;
    let table = args
        .build
        .build(&grasp)
        .map_err(|e| Failure::about(&args.grasp, e))?;
    let bytes = table.to_bytes();
    write_file(&args.out, &bytes, "the table file")?;
    let place = match is_dash(&args.out) {
        true => "the table to standard output".to_owned(),
        false => args.out.display().to_string(),
    };
    note!(
        "wrote {place}: {} vertices, {} bases, {} bytes; offline phase {:.2} ms",
        table.vertices().len(),
        table.bases().len(),
        bytes.len(),
        table.offline_time().as_secs_f64() * 1e3
    );
    Ok(())
}
