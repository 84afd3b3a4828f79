//! Where a wrench stream comes from ([`WrenchSource`]): a built-in trajectory, a CSV file,
//! or standard input; and its name in titles and messages.

use crate::failure::Failure;
use crate::io::paths::is_dash;
use std::path::PathBuf;

/// Where a wrench stream comes from.
#[derive(clap::Args, Debug, Clone)]
#[group(required = true, multiple = false)]
pub struct WrenchSource {
    /// A built-in trajectory: `teapot` (the paper's Section V, 1000 instants of 5 ms).
    #[arg(long, value_name = "NAME", value_parser = ["teapot"])]
    pub trajectory: Option<String>,
    /// A CSV file with header `t,fx,fy,fz,tx,ty,tz` (the external wrench), or `-` for
    /// standard input.
    #[arg(long, value_name = "CSV")]
    pub wrenches: Option<PathBuf>,
}

impl WrenchSource {
    /// The samples, all in memory (`solve` reads them one at a time instead).
    pub fn load(&self) -> Result<Vec<graspforce::WrenchSample>, Failure> {
        Ok(match (&self.trajectory, &self.wrenches) {
            (Some(name), _) => graspforce::trajectory::named(name)?,
            (None, Some(path)) if is_dash(path) => {
                graspforce::trajectory::parse_csv(std::io::stdin().lock(), "standard input")?
            }
            (None, Some(path)) => graspforce::trajectory::read_csv(path)?,
            (None, None) => unreachable!("clap requires one source"),
        })
    }
}

/// What a wrench stream is, for titles and messages: `trajectory NAME`, `standard input`
/// for `--wrenches -`, the file, or nothing when neither is given.
pub fn stream_name(trajectory: Option<&String>, wrenches: Option<&PathBuf>) -> String {
    match (trajectory, wrenches) {
        (Some(t), _) => format!("trajectory {t}"),
        (None, Some(w)) if is_dash(w) => "standard input".to_owned(),
        (None, Some(w)) => w.display().to_string(),
        (None, None) => String::new(),
    }
}
