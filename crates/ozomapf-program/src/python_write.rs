//! Writing a [`Program`] as a Python program for Ozobot's Python runtime: the `ozobot-evo`
//! package (0.3.2) with the line-follower API it builds on (`ozobot-linefollower` 0.3.2).
//!
//! The same model as the `.ozocode` writer, block by block:
//!
//! | block | Python |
//! |---|---|
//! | `system_set_lf_speed` | `await evo.data.line_following_speed.write(v)` |
//! | `ozobot_go_to_next_intersection` | `ways = await evo.follow_line(direction)` |
//! | `ozobot_choose_way_at_intersection` | `direction = Direction.STRAIGHT` (`LEFT`, `RIGHT`, `BACKWARD`) |
//! | "is there a way" | `Direction.STRAIGHT in ways` (the ways of the last intersection) |
//! | surface colour | `(await evo.data.surface_color.read()).value` against `NamedColor.RED`, ... |
//! | `ozobot_stopMotors` | `await evo.set_velocity(0, 0, 0)` |
//! | `system_move` | `await evo.move(distance_mm, speed_mm_s)` |
//! | `system_rotate` | `await evo.rotate(angle_deg, deg_s)`, `deg_s = 360 v / (pi * wheel track)` |
//! | `system_delay` | `await asyncio.sleep(t_s)` |
//! | `system_exit` | `return` |
//!
//! `follow_line` returns the ways of the intersection the robot stopped at; before the first
//! one the robot is taken to stand on a straight line (`ways = Direction.STRAIGHT`). OzoBlockly
//! rotates at a wheel speed in mm/s, the Python API at an angular speed in degrees per second:
//! the writer converts with the wheel track. The Python API names five surface colours (black,
//! red, green, blue, white); a program testing another one cannot be written
//! ([`PythonWriteError`]).
//!
//! The file runs as the Ozobot editor runs Python (its web runtime, Pyodide): the module's own
//! last line, `asyncio.run(main())`, starts it, with no `if __name__ == "__main__":` guard
//! (OzoMorph's Python templates and the package's example start the same way). The editor's
//! runtime opens a robot by the name it has in the editor, `EvoHandle(name=...)` (without a
//! name `ozobot-evo` raises `MissingRobotSelectorError`): the name is the module constant
//! `ROBOT_NAME`, one line of its own ([`robot_name_line`]) so that a file for another robot is
//! this one with that line changed (`ozomapf program reflex --robot-name NAME`).

use crate::color::Color;
use crate::model::{ColorSource, CompareOp, Condition, Direction, LoopMode, Program, Statement};
use std::f64::consts::PI;
use thiserror::Error;

/// What the Python form needs beyond the program.
#[derive(Debug, Clone, PartialEq)]
pub struct PythonOptions {
    /// For converting rotation wheel speeds (mm/s) to the API's degrees per second.
    pub wheel_track_mm: f64,
    /// Lines for the header comment (what the program is, what made it).
    pub comment: Vec<String>,
}

impl Default for PythonOptions {
    fn default() -> PythonOptions {
        PythonOptions { wheel_track_mm: crate::primitives::EVO_WHEEL_TRACK_MM, comment: vec![] }
    }
}

/// Why a program has no Python form.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum PythonWriteError {
    #[error("the Python API has no surface colour '{0}' (it names black, red, green, blue and white)")]
    Color(Color),
}

/// The `NamedColor` member of a colour, where the Python API has one.
pub fn named_color(c: Color) -> Option<&'static str> {
    match c {
        Color::Black => Some("NamedColor.BLACK"),
        Color::Red => Some("NamedColor.RED"),
        Color::Green => Some("NamedColor.GREEN"),
        Color::Blue => Some("NamedColor.BLUE"),
        Color::White => Some("NamedColor.WHITE"),
        Color::Yellow | Color::Magenta | Color::Cyan => None,
    }
}

/// The `Direction` member of a way.
pub fn direction_member(d: Direction) -> &'static str {
    match d {
        Direction::Forward => "Direction.STRAIGHT",
        Direction::Left => "Direction.LEFT",
        Direction::Right => "Direction.RIGHT",
        Direction::Backward => "Direction.BACKWARD",
    }
}

/// The Python name of a program variable: `v_` and the name with every other character than
/// ASCII letters and digits as `_`.
pub fn variable_name(name: &str) -> String {
    let clean: String = name.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    format!("v_{clean}")
}

/// A number as Python reads it back exactly (Rust's shortest round-trip form).
fn num(v: f64) -> String {
    format!("{v}")
}

/// The rotation speed in degrees per second for a wheel speed in mm/s.
pub fn degrees_per_second(speed_mm_s: f64, wheel_track_mm: f64) -> f64 {
    speed_mm_s * 360.0 / (PI * wheel_track_mm)
}

/// The name of the robot a program opens when none is given: the editor's default name for an
/// Evo is not documented, so this is a placeholder the user renames the robot to (or replaces
/// with `--robot-name`).
pub const DEFAULT_ROBOT_NAME: &str = "Evo";

/// The line that names the robot a program opens (`ROBOT_NAME = "..."`, the name as a Python
/// string literal).
pub fn robot_name_line(name: &str) -> String {
    let mut quoted = String::from("\"");
    for c in name.chars() {
        match c {
            '"' => quoted.push_str("\\\""),
            '\\' => quoted.push_str("\\\\"),
            c if (c as u32) < 0x20 || c == '\u{7f}' => quoted.push_str(&format!("\\x{:02x}", c as u32)),
            c => quoted.push(c),
        }
    }
    quoted.push('"');
    format!("ROBOT_NAME = {quoted}")
}

/// The Python text of a program, opening the robot named [`DEFAULT_ROBOT_NAME`].
pub fn write_python(program: &Program, options: &PythonOptions) -> Result<String, PythonWriteError> {
    write_python_for(program, options, DEFAULT_ROBOT_NAME)
}

/// The Python text of a program that opens the robot `robot_name` (its name in the editor).
pub fn write_python_for(
    program: &Program,
    options: &PythonOptions,
    robot_name: &str,
) -> Result<String, PythonWriteError> {
    let mut w = Writer { out: String::new(), options };
    w.out.push_str("# Generated by ozomapf: an Ozobot Evo program for Ozobot's Python API (ozobot-evo 0.3.2).\n");
    for line in &options.comment {
        w.out.push_str(&format!("# {line}\n"));
    }
    w.out.push_str(
        "import asyncio\n\nfrom ozobot.evo import EvoHandle\nfrom ozobot.linefollower import Direction, NamedColor\n\n",
    );
    w.out.push_str("# The robot this program drives: its name in the Ozobot editor.\n");
    w.out.push_str(&robot_name_line(robot_name));
    w.out.push_str("\n\n\n");
    w.out.push_str("async def run(evo):\n");
    w.line(1, "ways = Direction.STRAIGHT");
    w.line(1, "direction = Direction.STRAIGHT");
    for v in program.variables() {
        w.line(1, &format!("{} = None", variable_name(&v)));
    }
    w.body(&program.body, 1)?;
    w.out.push_str(
        "\n\nasync def main():\n    async with EvoHandle(name=ROBOT_NAME) as evo:\n        await run(evo)\n\n\n",
    );
    w.out.push_str("asyncio.run(main())\n");
    Ok(w.out)
}

struct Writer<'o> {
    out: String,
    options: &'o PythonOptions,
}

impl Writer<'_> {
    fn line(&mut self, depth: usize, text: &str) {
        for _ in 0..depth {
            self.out.push_str("    ");
        }
        self.out.push_str(text);
        self.out.push('\n');
    }

    fn body(&mut self, body: &[Statement], depth: usize) -> Result<(), PythonWriteError> {
        if body.is_empty() {
            self.line(depth, "pass");
        }
        for s in body {
            self.statement(s, depth)?;
        }
        Ok(())
    }

    fn color(c: Color) -> Result<&'static str, PythonWriteError> {
        named_color(c).ok_or(PythonWriteError::Color(c))
    }

    fn condition(&self, c: &Condition) -> Result<String, PythonWriteError> {
        Ok(match c {
            Condition::ColorCompare { source, op, color } => {
                let a = match source {
                    ColorSource::Sensor => "(await evo.data.surface_color.read()).value".to_string(),
                    ColorSource::Variable(name) => variable_name(name),
                };
                let op = match op {
                    CompareOp::Eq => "==",
                    CompareOp::Neq => "!=",
                };
                format!("{a} {op} {}", Self::color(*color)?)
            }
            Condition::WayAvailable { direction } => format!("{} in ways", direction_member(*direction)),
        })
    }

    fn statement(&mut self, s: &Statement, depth: usize) -> Result<(), PythonWriteError> {
        match s {
            Statement::RepeatForever { body } => {
                self.line(depth, "while True:");
                self.body(body, depth + 1)?;
            }
            Statement::Repeat { times, body } => {
                self.line(depth, &format!("for _ in range({times}):"));
                self.body(body, depth + 1)?;
            }
            Statement::While { mode, condition, body } => {
                let c = self.condition(condition)?;
                match mode {
                    LoopMode::While => self.line(depth, &format!("while {c}:")),
                    LoopMode::Until => self.line(depth, &format!("while not ({c}):")),
                }
                self.body(body, depth + 1)?;
            }
            Statement::If { branches, otherwise } => {
                for (k, branch) in branches.iter().enumerate() {
                    let c = self.condition(&branch.condition)?;
                    self.line(depth, &format!("{} {c}:", if k == 0 { "if" } else { "elif" }));
                    self.body(&branch.body, depth + 1)?;
                }
                if let Some(otherwise) = otherwise {
                    if branches.is_empty() {
                        self.line(depth, "if True:");
                    } else {
                        self.line(depth, "else:");
                    }
                    self.body(otherwise, depth + 1)?;
                }
            }
            Statement::IfElseSurfaceColor { color, then, otherwise } => {
                let c = Self::color(*color)?;
                self.line(depth, &format!("if (await evo.data.surface_color.read()).value == {c}:"));
                self.body(then, depth + 1)?;
                self.line(depth, "else:");
                self.body(otherwise, depth + 1)?;
            }
            Statement::SetLineFollowSpeed { speed_mm_s } => {
                self.line(depth, &format!("await evo.data.line_following_speed.write({})", num(*speed_mm_s)))
            }
            Statement::FollowLineToIntersection => self.line(depth, "ways = await evo.follow_line(direction)"),
            Statement::ChooseDirection { direction } => {
                self.line(depth, &format!("direction = {}", direction_member(*direction)))
            }
            Statement::StopMotors => self.line(depth, "await evo.set_velocity(0, 0, 0)"),
            Statement::Move { distance_mm, speed_mm_s } => {
                self.line(depth, &format!("await evo.move({}, {})", num(*distance_mm), num(*speed_mm_s)))
            }
            Statement::Rotate { angle_deg, speed_mm_s } => {
                let deg_s = degrees_per_second(*speed_mm_s, self.options.wheel_track_mm);
                self.line(
                    depth,
                    &format!(
                        "await evo.rotate({}, {})  # {} mm/s wheel speed",
                        num(*angle_deg),
                        num(deg_s),
                        num(*speed_mm_s)
                    ),
                )
            }
            Statement::Delay { delay_10ms } => {
                self.line(depth, &format!("await asyncio.sleep({})", num(delay_10ms.max(0.0) / 100.0)))
            }
            Statement::StoreSurfaceColor { variable } => {
                self.line(depth, &format!("{} = (await evo.data.surface_color.read()).value", variable_name(variable)))
            }
            Statement::Exit { .. } => self.line(depth, "return"),
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builders::reflex;
    use crate::speed_table::SpeedTable;

    #[test]
    fn the_reflex_program_in_python() {
        let text = write_python(&reflex(&SpeedTable::default(), Some(Color::Red)), &PythonOptions::default()).unwrap();
        for needle in [
            "    while (await evo.data.surface_color.read()).value != NamedColor.RED:\n        await asyncio.sleep(0.01)\n",
            "        v_color = (await evo.data.surface_color.read()).value\n",
            "        if v_color == NamedColor.RED:\n            await evo.data.line_following_speed.write(37)\n",
            "        elif v_color == NamedColor.BLUE:\n",
            // Algorithm 2 from confirmed blocks: a color off the table (white: no line) also stops.
            "        else:\n            await evo.data.line_following_speed.write(21)\n            await evo.set_velocity(0, 0, 0)\n",
            "        direction = Direction.STRAIGHT\n        ways = await evo.follow_line(direction)\n",
        ] {
            assert!(text.contains(needle), "{needle} not in\n{text}");
        }
    }

    #[test]
    fn the_program_names_its_robot_and_starts_without_a_main_guard() {
        let p = reflex(&SpeedTable::default(), None);
        let text = write_python_for(&p, &PythonOptions::default(), "Evo 2").unwrap();
        assert!(text.contains("\nROBOT_NAME = \"Evo 2\"\n"), "{text}");
        assert!(text.contains("    async with EvoHandle(name=ROBOT_NAME) as evo:\n"), "{text}");
        assert!(text.ends_with("\n\n\nasyncio.run(main())\n"), "{text}");
        assert!(!text.contains("__main__"), "{text}");
        assert_eq!(text.matches("ROBOT_NAME = ").count(), 1);
        let default = write_python(&p, &PythonOptions::default()).unwrap();
        assert_eq!(default.replace("\"Evo\"", "\"Evo 2\""), text);
        assert_eq!(robot_name_line("a\"b\\c\nd"), r#"ROBOT_NAME = "a\"b\\c\x0ad""#);
    }

    #[test]
    fn rotation_speed_is_converted_and_unknown_colours_refused() {
        assert!((degrees_per_second(15.0, 23.0) - 74.73).abs() < 0.01);
        let p = Program::new(vec![Statement::Rotate { angle_deg: -90.0, speed_mm_s: 15.0 }]);
        let text = write_python(&p, &PythonOptions::default()).unwrap();
        assert!(text.contains("await evo.rotate(-90, 74.7"), "{text}");
        let p = Program::new(vec![crate::builders::wait_for_surface_color(Color::Yellow)]);
        assert_eq!(write_python(&p, &PythonOptions::default()), Err(PythonWriteError::Color(Color::Yellow)));
        assert_eq!(variable_name("my color"), "v_my_color");
    }
}
