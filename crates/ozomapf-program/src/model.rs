//! The program model: the OzoBlockly blocks the robot programs of this project need, and nothing
//! more.
//!
//! A [`Program`] is one stack of [`Statement`]s, the blocks the robot runs top to bottom. Each
//! statement is one OzoBlockly statement block (the names are in [`crate::blocks`]); the value
//! blocks (`math_number`, `ozobot_color_type`, `system_get_surface_color`, `logic_compare`, the
//! "is there a way" test) appear only inside statements, as numbers, [`Color`]s and
//! [`Condition`]s. Numbers are `f64` as Blockly's `math_number` is; readers refuse non-finite
//! ones.
//!
//! The model knows no XML: writers for each target (`.ozocode` now, Ozobot Python later) turn it
//! into text, and the [`crate::interpreter`] runs it.

use crate::color::Color;
use crate::workspace::Workspace;

/// A robot program: the blocks of one top-level stack, run top to bottom; or, for a file read
/// from elsewhere that is more than this model (procedures, math, LEDs, ..), the whole
/// [`Workspace`] in `foreign` (then `body` is empty), which the interpreter and the writer use
/// as it is.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Program {
    pub body: Vec<Statement>,
    pub foreign: Option<Box<Workspace>>,
}

impl Program {
    /// A program of these statements.
    pub fn new(body: Vec<Statement>) -> Program {
        Program { body, foreign: None }
    }

    /// A program that is a whole workspace read from a file.
    pub fn from_workspace(ws: Workspace) -> Program {
        Program { body: Vec::new(), foreign: Some(Box::new(ws)) }
    }

    /// Whether this is a whole workspace beyond the statement model (see [`Program::foreign`]).
    pub fn is_foreign(&self) -> bool {
        self.foreign.is_some()
    }

    /// The names of the colour variables the program stores into, in order of first use: the
    /// `<variables>` declarations of an `.ozocode` file.
    pub fn variables(&self) -> Vec<String> {
        let mut names = Vec::new();
        collect_variables(&self.body, &mut names);
        names
    }
}

fn collect_variables(body: &[Statement], names: &mut Vec<String>) {
    let note = |name: &String, names: &mut Vec<String>| {
        if !names.contains(name) {
            names.push(name.clone());
        }
    };
    for statement in body {
        match statement {
            Statement::StoreSurfaceColor { variable } => note(variable, names),
            Statement::RepeatForever { body } | Statement::Repeat { body, .. } => collect_variables(body, names),
            Statement::While { condition, body, .. } => {
                condition_variables(condition, names);
                collect_variables(body, names);
            }
            Statement::If { branches, otherwise } => {
                for branch in branches {
                    condition_variables(&branch.condition, names);
                    collect_variables(&branch.body, names);
                }
                if let Some(otherwise) = otherwise {
                    collect_variables(otherwise, names);
                }
            }
            Statement::IfElseSurfaceColor { then, otherwise, .. } => {
                collect_variables(then, names);
                collect_variables(otherwise, names);
            }
            _ => {}
        }
    }
}

fn condition_variables(condition: &Condition, names: &mut Vec<String>) {
    if let Condition::ColorCompare { source: ColorSource::Variable(name), .. } = condition {
        if !names.contains(name) {
            names.push(name.clone());
        }
    }
}

/// One OzoBlockly statement block.
#[derive(Debug, Clone, PartialEq)]
pub enum Statement {
    /// `controls_repeat_forever`: run the body again and again.
    RepeatForever { body: Vec<Statement> },
    /// `controls_repeat_ext` with a `math_number` count.
    Repeat { times: u32, body: Vec<Statement> },
    /// `controls_whileUntil`: `While` runs the body while the condition holds, `Until` until it
    /// holds; the condition is tested before each pass.
    While { mode: LoopMode, condition: Condition, body: Vec<Statement> },
    /// `controls_if`: the first branch whose condition holds runs (`if`, then `else if`s, with a
    /// `<mutation elseif="N" else="1">`), else `otherwise` when present. At least one branch.
    If { branches: Vec<Branch>, otherwise: Option<Vec<Statement>> },
    /// `ozobot_if_else_surface_color`: `then` when the surface colour is `color`, else
    /// `otherwise`. Field and input names unconfirmed (see [`crate::blocks`]).
    IfElseSurfaceColor { color: Color, then: Vec<Statement>, otherwise: Vec<Statement> },
    /// `system_set_lf_speed` (value `LF_SPEED_MMPS`): the line-following speed in mm/s.
    SetLineFollowSpeed { speed_mm_s: f64 },
    /// `ozobot_go_to_next_intersection`: follow the line to the next intersection or line end.
    FollowLineToIntersection,
    /// `ozobot_choose_way_at_intersection` (field `DIRECTION`): the way to take at the
    /// intersection the robot is on.
    ChooseDirection { direction: Direction },
    /// `ozobot_stopMotors`.
    StopMotors,
    /// `system_move` (values `DISTANCE_MM`, `SPEED_MMPS`): drive straight, off the line.
    Move { distance_mm: f64, speed_mm_s: f64 },
    /// `system_rotate` (values `ANGLE_DEG`, `SPEED_MMPS`): turn on the spot; positive angles turn
    /// left (counter-clockwise), as OzoMorph's `turnLeft` uses 90 and `turnRight` -90.
    Rotate { angle_deg: f64, speed_mm_s: f64 },
    /// `system_delay` (value `TIME_DELAY`): wait, in units of 10 ms (OzoMorph's `wait` procedure
    /// passes `time_100ms * 10`).
    Delay { delay_10ms: f64 },
    /// `variables_set` of a variable to `system_get_surface_color`: read the sensor once
    /// (Algorithm 3, line 2: `color <- get surface color`).
    StoreSurfaceColor { variable: String },
    /// `system_exit` (field `EXIT_MODE`): end the program.
    Exit { mode: ExitMode },
}

/// One `if` / `else if` arm of a [`Statement::If`].
#[derive(Debug, Clone, PartialEq)]
pub struct Branch {
    pub condition: Condition,
    pub body: Vec<Statement>,
}

impl Branch {
    pub fn new(condition: Condition, body: Vec<Statement>) -> Branch {
        Branch { condition, body }
    }
}

/// `controls_whileUntil`'s field `MODE`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LoopMode {
    While,
    Until,
}

/// A boolean test, a value block plugged into `if` and loop blocks.
#[derive(Debug, Clone, PartialEq)]
pub enum Condition {
    /// `logic_compare` (field `OP`: `EQ` / `NEQ`) of a colour source (input `A`) against an
    /// `ozobot_color_type` (input `B`).
    ColorCompare { source: ColorSource, op: CompareOp, color: Color },
    /// The "is there a way" test: whether the intersection the robot is on has a way in this
    /// direction. Block type unconfirmed (see [`crate::blocks::IS_THERE_WAY`]).
    WayAvailable { direction: Direction },
}

/// Where a compared colour comes from.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub enum ColorSource {
    /// `system_get_surface_color`: read the sensor now.
    Sensor,
    /// `variables_get` of a variable set by [`Statement::StoreSurfaceColor`].
    Variable(String),
}

/// `logic_compare`'s field `OP`, the two operators colour tests use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CompareOp {
    Eq,
    Neq,
}

impl CompareOp {
    /// The result of comparing `a` with `b` (an unset variable equals no colour).
    pub fn holds(self, a: Option<Color>, b: Color) -> bool {
        match self {
            CompareOp::Eq => a == Some(b),
            CompareOp::Neq => a != Some(b),
        }
    }
}

/// A way at an intersection: field `DIRECTION` of `ozobot_choose_way_at_intersection`
/// (`DIRECTION_FORWARD|LEFT|RIGHT|BACKWARD`). The firmware's intersection flags are straight,
/// left, right, back.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Direction {
    Forward,
    Left,
    Right,
    Backward,
}

impl Direction {
    pub const ALL: [Direction; 4] = [Direction::Forward, Direction::Left, Direction::Right, Direction::Backward];
}

/// `system_exit`'s field `EXIT_MODE`. Only the value seen in public files is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ExitMode {
    /// `EXIT_POWER_DOWN`: end the program and power the robot down.
    #[default]
    PowerDown,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn variables_are_listed_once_in_order_of_first_use() {
        let program = Program::new(vec![
            Statement::StoreSurfaceColor { variable: "b".into() },
            Statement::RepeatForever {
                body: vec![
                    Statement::StoreSurfaceColor { variable: "a".into() },
                    Statement::StoreSurfaceColor { variable: "b".into() },
                ],
            },
        ]);
        assert_eq!(program.variables(), vec!["b".to_string(), "a".to_string()]);
    }

    #[test]
    fn compare_treats_an_unset_variable_as_no_colour() {
        assert!(!CompareOp::Eq.holds(None, Color::Red));
        assert!(CompareOp::Neq.holds(None, Color::Red));
        assert!(CompareOp::Eq.holds(Some(Color::Red), Color::Red));
        assert!(CompareOp::Neq.holds(Some(Color::Blue), Color::Red));
    }
}
