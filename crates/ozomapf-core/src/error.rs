//! Errors of input that cannot be read: they name the file, the line where there is one, and
//! the problem. A plan that can be read but is not valid is not an error: see [`crate::validate()`].

use std::fmt;

/// Input that cannot be read or that does not make a well-formed instance or plan.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputError {
    /// The file (or other source name) the input came from.
    pub source: String,
    /// The 1-based line of the problem, where there is one.
    pub line: Option<usize>,
    /// What is wrong, in words for the user.
    pub message: String,
}

impl InputError {
    pub fn new(source: impl Into<String>, line: Option<usize>, message: impl Into<String>) -> Self {
        InputError { source: source.into(), line, message: message.into() }
    }
    pub fn at(source: &str, line: usize, message: impl Into<String>) -> Self {
        InputError::new(source, Some(line), message)
    }
    pub fn whole(source: &str, message: impl Into<String>) -> Self {
        InputError::new(source, None, message)
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}:{}: {}", self.source, l, self.message),
            None => write!(f, "{}: {}", self.source, self.message),
        }
    }
}

impl std::error::Error for InputError {}
