//! How a command ends, the same for every command of the CLI: its result on stdout, a refusal
//! or a failure on stderr as `strato COMMAND: message`, and one exit status (README.md, the
//! "Exit status" line; `strato --help`):
//!
//! - 0: done;
//! - 1: [`Failure::Failed`]: the input was accepted but running or writing failed (an output
//!   file, a campaign case runner, the FMUs);
//! - 2: [`Failure::Refused`]: the input was refused (a file, a flag, a value, a scenario core will
//!   not run to the end) and nothing was written but what the message says. clap's own usage
//!   errors exit 2 as well.
use std::process::ExitCode;

/// Why a command did not end with status 0.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// The input was refused (status 2).
    Refused(String),
    /// Running or writing failed (status 1).
    Failed(String),
}

impl Failure {
    /// The exit status of this failure.
    pub fn status(&self) -> u8 {
        match self {
            Failure::Failed(_) => 1,
            Failure::Refused(_) => 2,
        }
    }

    /// The message.
    pub fn message(&self) -> &str {
        match self {
            Failure::Failed(m) | Failure::Refused(m) => m,
        }
    }
}

/// `Err(e)` as a refusal (input errors: files, flags, values).
pub fn refused<T>(r: Result<T, impl std::fmt::Display>) -> Result<T, Failure> {
    r.map_err(|e| Failure::Refused(e.to_string()))
}

/// `Err(e)` as a failure (running or writing).
pub fn failed<T>(r: Result<T, impl std::fmt::Display>) -> Result<T, Failure> {
    r.map_err(|e| Failure::Failed(e.to_string()))
}

/// Prints to stdout; a closed pipe (`| head`) is not an error.
pub fn emit(text: &str) {
    use std::io::Write;
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
}

/// The exit status of a command's result, its message printed as `strato COMMAND: message`.
pub fn finish(command: &str, r: Result<(), Failure>) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("strato {command}: {}", f.message());
            ExitCode::from(f.status())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The one mapping every command's result goes through: a refusal is 2, a failure 1 (the
    /// statuses scripts and the Dask client test).
    #[test]
    fn refusals_exit_2_and_failures_1() {
        assert_eq!(refused::<()>(Err("bad")).unwrap_err(), Failure::Refused("bad".into()));
        assert_eq!(Failure::Refused("x".into()).status(), 2);
        assert_eq!(failed::<()>(Err("io")).unwrap_err().status(), 1);
        assert_eq!(refused(Ok::<u8, String>(3)), Ok(3));
    }
}
