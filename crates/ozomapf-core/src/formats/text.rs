//! Small helpers shared by the text readers: line numbers, numbers, grid-size limits and the
//! check that turns an [`InstanceProblem`] into an [`InputError`] naming the offending line.

use crate::error::InputError;
use crate::instance::{Instance, InstanceProblem};
use std::str::FromStr;

/// The largest grid any reader accepts (tiles), so that a corrupt size cannot exhaust memory.
pub(crate) const MAX_TILES: u64 = 1 << 24;

/// The lines of a text with their 1-based numbers (a trailing `\r` is dropped by `str::lines`).
pub(crate) fn numbered_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines().enumerate().map(|(i, l)| (i + 1, l))
}

/// The 1-based line of a byte offset (one scan of the text; for many offsets into one text use
/// [`LineIndex`]).
pub(crate) fn line_of_offset(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end].iter().filter(|b| **b == b'\n').count() + 1
}

/// The line starts of one text, so that the line of each of many byte offsets is a binary search
/// (a reader that names the line of every agent stays linear in its input).
pub(crate) struct LineIndex {
    /// Byte offsets of the newlines, ascending.
    newlines: Vec<usize>,
}

impl LineIndex {
    pub(crate) fn new(text: &str) -> Self {
        LineIndex { newlines: text.bytes().enumerate().filter(|(_, b)| *b == b'\n').map(|(i, _)| i).collect() }
    }

    /// The 1-based line of a byte offset: one more than the newlines before it.
    pub(crate) fn line(&self, offset: usize) -> usize {
        self.newlines.partition_point(|&n| n < offset) + 1
    }
}

/// Parses a number, trimming spaces around it.
pub(crate) fn parse_num<T: FromStr>(s: &str) -> Option<T> {
    s.trim().parse().ok()
}

/// The last path component of a source name (`maps/x.map` -> `x.map`).
pub(crate) fn file_name(source: &str) -> &str {
    source.rsplit(['/', '\\']).next().unwrap_or(source)
}

/// The file name without its extension (`maps/x.map` -> `x`).
pub(crate) fn file_stem(source: &str) -> &str {
    let name = file_name(source);
    match name.rfind('.') {
        Some(i) if i > 0 => &name[..i],
        _ => name,
    }
}

/// The extension of the source's file name, lower case, without the dot.
pub(crate) fn extension(source: &str) -> Option<String> {
    let name = file_name(source);
    name.rfind('.').filter(|i| *i > 0).map(|i| name[i + 1..].to_ascii_lowercase())
}

/// Checks that a W x H grid is not empty and not larger than [`MAX_TILES`].
pub(crate) fn check_size(source: &str, line: Option<usize>, width: u64, height: u64) -> Result<(), InputError> {
    if width == 0 || height == 0 {
        return Err(InputError::new(
            source,
            line,
            format!("the grid is {width}x{height}: it must have at least one tile"),
        ));
    }
    if width.saturating_mul(height) > MAX_TILES || width > i32::MAX as u64 || height > i32::MAX as u64 {
        return Err(InputError::new(
            source,
            line,
            format!("the grid is {width}x{height}, larger than the {MAX_TILES} tiles ozomapf accepts"),
        ));
    }
    Ok(())
}

/// Runs [`Instance::check`] and turns a problem into an [`InputError`]; `line_of` tells the line
/// that defines agent `i` where the format has one.
pub(crate) fn checked(
    instance: Instance,
    source: &str,
    line_of: impl Fn(usize, &InstanceProblem) -> Option<usize>,
) -> Result<Instance, InputError> {
    match instance.check() {
        Ok(()) => Ok(instance),
        Err((i, problem)) => {
            let line = if problem == InstanceProblem::NoAgents { None } else { line_of(i, &problem) };
            Err(InputError::new(source, line, problem.to_string()))
        }
    }
}

/// Whether a problem concerns the agent's start (else its goal, or the agent as a whole).
pub(crate) fn is_about_start(problem: &InstanceProblem) -> bool {
    match problem {
        InstanceProblem::OutsideMap { what, .. } | InstanceProblem::OnBlocked { what, .. } => *what == "start",
        InstanceProblem::SharedStart { .. } | InstanceProblem::DuplicateName { .. } => true,
        InstanceProblem::SharedGoal { .. } | InstanceProblem::NoAgents => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_lines() {
        assert_eq!(file_name("maps/x.map"), "x.map");
        assert_eq!(file_stem("a/b/10x2_6a_snake.ozomap"), "10x2_6a_snake");
        assert_eq!(file_stem(".hidden"), ".hidden");
        assert_eq!(extension("x.MAP").as_deref(), Some("map"));
        assert_eq!(line_of_offset("a\nb\nc", 2), 2);
        assert_eq!(line_of_offset("a\nb\nc", 99), 3);
        for text in ["", "a", "a\nb\nc", "\n\nx\n", "ab\n\ncd\ne\n"] {
            let index = LineIndex::new(text);
            for offset in 0..=text.len() + 2 {
                assert_eq!(index.line(offset), line_of_offset(text, offset), "{text:?} at {offset}");
            }
        }
        assert!(check_size("s", None, 0, 3).is_err());
        assert!(check_size("s", None, 1 << 13, 1 << 13).is_err());
        assert!(check_size("s", None, 10, 2).is_ok());
    }
}
