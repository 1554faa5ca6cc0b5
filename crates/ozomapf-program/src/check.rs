//! `ozomapf program check FILE.ozocode`: everything in a file that would not load into the
//! editor as written, or that the twin cannot run, each with its line and column.
//!
//! Reported: blocks the twin does not know or does not model (IR, proximity sensors; with the
//! reason), numbers outside the editor's range -128..127 (the editor adjusts them), and
//! encodings (block type, field and dropdown value, value and statement input, mutation) the
//! table in [`crate::encodings`] lacks. A file that is not XML or not Blockly XML is unreadable:
//! [`check_ozocode`] gives the [`ReadError`].

use crate::encodings::unknown_parts;
use crate::ozocode_read::ReadError;
use crate::ozocode_write::{MAX_NUMBER, MIN_NUMBER};
use crate::vm::compile;
use crate::workspace_read::read_workspace;

/// One problem in a file.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord)]
pub struct Finding {
    pub line: u32,
    pub column: u32,
    pub message: String,
}

/// Every problem in an `.ozocode` file, in file order, or why it cannot be read at all.
pub fn check_ozocode(text: &str) -> Result<Vec<Finding>, ReadError> {
    let ws = read_workspace(text)?;
    let mut out = Vec::new();
    ws.walk(&mut |b| {
        let at = |message: String| Finding { line: b.pos.line, column: b.pos.column, message };
        for message in unknown_parts(b) {
            out.push(at(message));
        }
        if b.kind == "math_number" {
            if let Some(n) = b.field("NUM").and_then(|t| t.trim().parse::<f64>().ok()) {
                if !(MIN_NUMBER..=MAX_NUMBER).contains(&n) {
                    out.push(at(format!(
                        "number {} is outside the editor's range {MIN_NUMBER}..{MAX_NUMBER} (the editor adjusts it)",
                        b.field("NUM").unwrap_or("").trim()
                    )));
                }
            }
        }
    });
    if let Err(errors) = compile(&ws) {
        for e in errors {
            out.push(Finding {
                line: e.line,
                column: e.column,
                message: format!("the twin cannot run block `{}`: {}", e.block_type, e.message),
            });
        }
    }
    out.sort();
    out.dedup();
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_forever_loop_with_do_is_reported_twice_over() {
        let text = "<xml>\n<block type=\"controls_repeat_forever\"><statement name=\"DO\">\
                    <block type=\"ozobot_stopMotors\"/></statement></block></xml>";
        let found = check_ozocode(text).unwrap();
        let messages: Vec<_> = found.iter().map(|f| (f.line, f.column, f.message.as_str())).collect();
        assert!(messages.contains(&(
            2,
            1,
            "statement input `DO` of `controls_repeat_forever` is in no public file of the table"
        )));
        assert!(messages.iter().any(|(l, _, m)| *l == 2 && m.contains("this block's statement is `BRANCH`")));
    }

    #[test]
    fn numbers_beyond_the_editors_range_are_reported() {
        let text = "<xml><block type=\"system_delay\"><value name=\"TIME_DELAY\"><block type=\"math_number\">\
                    <field name=\"NUM\">186</field></block></value></block></xml>";
        let found = check_ozocode(text).unwrap();
        assert_eq!(found.len(), 1);
        assert!(found[0].message.starts_with("number 186 is outside"));
    }

    #[test]
    fn malformed_files_are_unreadable() {
        assert!(check_ozocode("<xml><block").is_err());
        assert!(check_ozocode("<html/>").is_err());
    }
}
