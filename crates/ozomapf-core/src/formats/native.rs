//! ozomapf's own instance format: TOML, made to be written and read by people. See
//! `docs/formats.md` for the full description and an example.
//!
//! ```toml
//! title = "snake"
//! # one row per line, top row first: '.' free tile, '@' blocked tile
//! map = """
//! ..........
//! ..........
//! """
//! # walls between neighbouring free tiles, each [[x1, y1], [x2, y2]] (x = column, y = row)
//! walls = [[[0, 0], [0, 1]], [[1, 0], [1, 1]]]
//!
//! [[agents]]
//! name = "a1"
//! start = [5, 0]
//! goal = [0, 1]
//! ```

use super::text::{check_size, checked, file_stem, is_about_start, line_of_offset, LineIndex};
use crate::error::InputError;
use crate::grid::{Cell, Grid};
use crate::instance::{Agent, Instance};
use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct NativeFile {
    #[serde(default)]
    title: Option<String>,
    map: Spanned<String>,
    #[serde(default)]
    walls: Vec<Spanned<[[i64; 2]; 2]>>,
    #[serde(default)]
    agents: Vec<NativeAgent>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct NativeAgent {
    #[serde(default)]
    name: Option<Spanned<String>>,
    start: Spanned<[i64; 2]>,
    goal: Spanned<[i64; 2]>,
}

/// The file lines of the map's rows: the first row's line and whether rows follow line by line
/// (false for a one-line string with `\n` escapes, where every row is on the `map` line).
fn map_rows_origin(text: &str, span: &std::ops::Range<usize>) -> (usize, bool) {
    let raw = text.get(span.clone()).unwrap_or("");
    let line = line_of_offset(text, span.start);
    if !raw.contains('\n') {
        return (line, false);
    }
    let after_quotes = raw.get(3..).unwrap_or("");
    let first_is_newline = (raw.starts_with("\"\"\"") || raw.starts_with("'''"))
        && (after_quotes.starts_with('\n') || after_quotes.starts_with("\r\n"));
    (if first_is_newline { line + 1 } else { line }, true)
}

fn cell(source: &str, line: usize, what: &str, p: [i64; 2]) -> Result<Cell, InputError> {
    match (i32::try_from(p[0]), i32::try_from(p[1])) {
        (Ok(x), Ok(y)) => Ok(Cell::new(x, y)),
        _ => Err(InputError::at(source, line, format!("the {what} [{}, {}] is out of range", p[0], p[1]))),
    }
}

/// Reads a native TOML instance.
pub fn read(text: &str, source: &str) -> Result<Instance, InputError> {
    let file: NativeFile = toml::from_str(text).map_err(|e| {
        let line = e.span().map(|s| line_of_offset(text, s.start));
        InputError::new(source, line, e.message().trim().to_string())
    })?;
    let index = LineIndex::new(text);
    let line_of = |offset: usize| index.line(offset);
    let map_span = file.map.span();
    let (first_line, multiline) = map_rows_origin(text, &map_span);
    let map_line = line_of(map_span.start);
    let row_line = |i: usize| if multiline { first_line + i } else { map_line };

    // Rows: blank lines before the first and after the last row are ignored.
    let all: Vec<&str> = file.map.get_ref().split('\n').map(|r| r.trim_end_matches('\r')).collect();
    let first = all.iter().position(|r| !r.trim().is_empty());
    let last = all.iter().rposition(|r| !r.trim().is_empty());
    let (Some(first), Some(last)) = (first, last) else {
        return Err(InputError::at(source, map_line, "the map has no rows"));
    };
    let mut width: Option<(usize, usize)> = None; // (tiles, row index)
    let mut free = Vec::new();
    for (i, raw) in all.iter().enumerate().take(last + 1).skip(first) {
        let line = row_line(i);
        let indent = raw.len() - raw.trim_start().len();
        let row = raw.trim();
        let mut count = 0;
        for (col, c) in row.chars().enumerate() {
            match c {
                '.' => free.push(true),
                '@' => free.push(false),
                _ => {
                    let column = if multiline { indent + col + 1 } else { col + 1 };
                    return Err(InputError::at(
                        source,
                        line,
                        format!(
                            "unknown map symbol '{}' at column {column} (row {}): use '.' for a free tile, '@' for a blocked one",
                            c.escape_debug(),
                            i - first + 1
                        ),
                    ));
                }
            }
            count += 1;
        }
        match width {
            None => width = Some((count, i)),
            Some((w, _)) if w != count => {
                return Err(InputError::at(
                    source,
                    line,
                    format!("row {} has {count} tiles, the first row has {w}", i - first + 1),
                ))
            }
            Some(_) => {}
        }
    }
    let w = width.map(|w| w.0).unwrap_or(0);
    let h = last + 1 - first;
    check_size(source, Some(map_line), w as u64, h as u64)?;
    let mut grid = Grid::open(w as u32, h as u32);
    for (v, f) in free.iter().enumerate() {
        if !f {
            let c = grid.cell(v as u32);
            grid.set_blocked(c, true);
        }
    }

    for wall in &file.walls {
        let line = line_of(wall.span().start);
        let [a, b] = *wall.get_ref();
        let (a, b) = (cell(source, line, "wall end", a)?, cell(source, line, "wall end", b)?);
        for c in [a, b] {
            if !grid.contains(c) {
                return Err(InputError::at(source, line, format!("the wall {a}-{b} has its end {c} outside the map")));
            }
            if !grid.is_free(c) {
                return Err(InputError::at(
                    source,
                    line,
                    format!("the wall {a}-{b} touches the blocked tile {c}: walls go between free tiles"),
                ));
            }
        }
        if a.manhattan(b) != 1 {
            return Err(InputError::at(source, line, format!("the wall {a}-{b} is not between neighbouring tiles")));
        }
        grid.add_wall(a, b);
    }

    let mut agents = Vec::with_capacity(file.agents.len());
    let mut lines = Vec::with_capacity(file.agents.len());
    for (i, a) in file.agents.iter().enumerate() {
        let (sl, gl) = (line_of(a.start.span().start), line_of(a.goal.span().start));
        let name = match &a.name {
            Some(n) if n.get_ref().trim().is_empty() => {
                return Err(InputError::at(source, line_of(n.span().start), "an agent's name is empty"))
            }
            Some(n) => n.get_ref().clone(),
            None => Instance::default_agent_name(i),
        };
        let start = cell(source, sl, "start", *a.start.get_ref())?;
        let goal = cell(source, gl, "goal", *a.goal.get_ref())?;
        agents.push(Agent { name, start, goal });
        let name_line = a.name.as_ref().map(|n| line_of(n.span().start)).unwrap_or(sl);
        lines.push((sl, gl, name_line));
    }
    let title = file.title.unwrap_or_else(|| file_stem(source).to_string());
    let instance = Instance { title, grid, agents };
    checked(instance, source, |i, problem| {
        let (sl, gl, nl) = lines[i];
        Some(match problem {
            crate::instance::InstanceProblem::DuplicateName { .. } => nl,
            p if is_about_start(p) => sl,
            _ => gl,
        })
    })
}

/// A TOML basic string.
fn quote(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            c if (c as u32) < 0x20 || c == '\u{7f}' => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Writes an instance as native TOML.
pub fn write(instance: &Instance) -> String {
    let grid = &instance.grid;
    let mut out = format!("title = {}\n", quote(&instance.title));
    out.push_str("# one row per line, top row first: '.' free tile, '@' blocked tile\nmap = \"\"\"\n");
    for y in 0..grid.height() as i32 {
        for x in 0..grid.width() as i32 {
            out.push(if grid.is_free(Cell::new(x, y)) { '.' } else { '@' });
        }
        out.push('\n');
    }
    out.push_str("\"\"\"\n");
    let walls = grid.walls();
    if !walls.is_empty() {
        out.push_str(
            "# walls between neighbouring free tiles, each [[x1, y1], [x2, y2]] (x = column, y = row)\nwalls = [\n",
        );
        for (a, b) in walls {
            out.push_str(&format!("  [[{}, {}], [{}, {}]],\n", a.x, a.y, b.x, b.y));
        }
        out.push_str("]\n");
    }
    for a in &instance.agents {
        out.push_str(&format!(
            "\n[[agents]]\nname = {}\nstart = [{}, {}]\ngoal = [{}, {}]\n",
            quote(&a.name),
            a.start.x,
            a.start.y,
            a.goal.x,
            a.goal.y
        ));
    }
    out
}
