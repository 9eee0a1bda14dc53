//! The one error type of the command line: a single line of text, printed as
//! `error: {text}`. File problems read `FILE:LINE: what is wrong`; geometry problems carry
//! the core's own message plus where the named items came from in the file.

use std::fmt;

/// A failure, already worded for the user (one line, no trailing newline).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CliError(String);

impl CliError {
    /// A message with no location.
    pub fn new(msg: impl fmt::Display) -> Self {
        CliError(one_line(&msg.to_string()))
    }

    /// A problem in `file` as a whole.
    pub fn file(file: &str, msg: impl fmt::Display) -> Self {
        CliError::new(format!("{file}: {msg}"))
    }

    /// A problem at `line` (1-based) of `file`.
    pub fn at(file: &str, line: usize, msg: impl fmt::Display) -> Self {
        CliError::new(format!("{file}:{line}: {msg}"))
    }

    /// An I/O failure on `path`.
    pub fn io(path: &str, err: &std::io::Error) -> Self {
        CliError::file(path, err)
    }

    /// The message, without the `error: ` prefix.
    pub fn message(&self) -> &str {
        &self.0
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CliError {}

/// Folds a message onto one line, so that the `error:` line is the only one.
fn one_line(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for (i, part) in s
        .lines()
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .enumerate()
    {
        if i > 0 {
            out.push_str("; ");
        }
        out.push_str(part);
    }
    out
}

/// Shorthand for results of this crate.
pub type Result<T> = std::result::Result<T, CliError>;
