//! How a command ends when it does not succeed ([`Failure`]), and a library error in the
//! command line's words ([`phrase`]).

/// How a command ends when it does not succeed.
#[derive(Debug)]
pub enum Failure {
    /// Bad input or an infeasible request: the message, printed after `error: `; exit 1.
    Bad(String),
    /// Arguments that do not fit together: the message; exit 2, as clap's own usage errors.
    Usage(String),
    /// Standard output was closed by its reader (`| head`): nothing to say; exit 0.
    ReaderGone,
}

impl From<graspforce::Error> for Failure {
    fn from(e: graspforce::Error) -> Self {
        Failure::Bad(phrase(&e))
    }
}

impl From<graspforce::trajectory::UnknownTrajectory> for Failure {
    /// A trajectory name is an argument's word: a usage error.
    fn from(e: graspforce::trajectory::UnknownTrajectory) -> Self {
        Failure::Usage(e.to_string())
    }
}

impl Failure {
    /// A library error about one file.
    pub fn about(path: &std::path::Path, e: graspforce::Error) -> Failure {
        Failure::Bad(format!("{}: {}", path.display(), phrase(&e)))
    }
}

/// A library error in the command line's words: its message, then the flag or command
/// that makes its [`remedy`](graspforce::Error::remedy) (the memory budget, a rebuilt table).
pub fn phrase(e: &graspforce::Error) -> String {
    use graspforce::Remedy;
    match e.remedy() {
        Some(Remedy::RaiseMemoryBudget | Remedy::LowerMemoryBudget) => {
            format!("{e} (--max-memory)")
        }
        Some(Remedy::RebuildTable) => format!("{e}; `graspforce build GRASP -o TABLE` writes one"),
        _ => e.to_string(),
    }
}
