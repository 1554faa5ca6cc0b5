//! Ready-made programs: the paper's reflex program, the constant-speed baseline, and the pieces
//! a per-robot primitive program is made of.
//!
//! The reflex program is Algorithms 2 and 3 of the paper (section 6.4), written with the blocks of
//! the model:
//!
//! ```text
//! [while surface colour != flash colour { wait 10 ms }]      start together on the start flash
//! repeat forever {                                            Algorithm 2, line 1
//!     color <- surface colour                                 Algorithm 3, line 2
//!     if color = red { lf speed 37 }                          Algorithm 3, lines 3-10,
//!     else if color = black { lf speed 30 }                   inlined into Algorithm 2,
//!     else if color = blue { lf speed 23 }                    lines 2-3
//!     else { lf speed 21; stop motors }                       lines 6-7: no line colour
//!     pick direction straight                                 Algorithm 2, lines 4-5
//!     follow line to next intersection or line end           Algorithm 2, line 8
//! }
//! ```
//!
//! Every block is one a pinned public file shows (`docs/programs.md`). The paper's "if there is
//! way straight" test has no block any public file shows, so it is rebuilt from confirmed ones:
//! "pick direction straight" is always given (where there is no way straight the firmware's
//! line following ends at once, as at a line end), and "stop motors when there is no line under
//! the robot" is the else-branch of the colour test: off the line the sensor reads the white
//! surface, no colour of the table. A colour the table lacks (a misread) costs one stop, then
//! line following goes on at the "otherwise" speed. The colour is read once into a variable, as
//! Algorithm 3 does.

use crate::color::Color;
use crate::model::{Branch, ColorSource, CompareOp, Condition, Direction, ExitMode, LoopMode, Program, Statement};
use crate::speed_table::SpeedTable;

/// The variable the reflex program reads the line colour into.
pub const COLOR_VARIABLE: &str = "color";

/// How long a wait-for-colour loop waits between two looks, in units of 10 ms (OzoMorph's start
/// loop waits 1 unit).
pub const WAIT_POLL_10MS: f64 = 1.0;

/// The paper's reflex program (Algorithms 2-3) with this speed table; with `wait_for_flash`, it
/// first waits until the surface shows that colour (the screen's start flash, red in OzoMorph),
/// so all robots start together.
pub fn reflex(speeds: &SpeedTable, wait_for_flash: Option<Color>) -> Program {
    let mut loop_body = speed_from_line_color(speeds);
    loop_body.push(Statement::ChooseDirection { direction: Direction::Forward });
    loop_body.push(Statement::FollowLineToIntersection);
    with_start_wait(wait_for_flash, loop_body)
}

/// The baseline the twin compares the reflex program against: the same loop at one fixed
/// line-following speed, whatever the line colour.
pub fn constant_speed(speed_mm_s: f64, wait_for_flash: Option<Color>) -> Program {
    let loop_body = vec![
        Statement::SetLineFollowSpeed { speed_mm_s },
        Statement::ChooseDirection { direction: Direction::Forward },
        Statement::FollowLineToIntersection,
    ];
    with_start_wait(wait_for_flash, loop_body)
}

fn with_start_wait(wait_for_flash: Option<Color>, loop_body: Vec<Statement>) -> Program {
    let mut body = Vec::new();
    if let Some(color) = wait_for_flash {
        body.push(wait_for_surface_color(color));
    }
    body.push(Statement::RepeatForever { body: loop_body });
    Program::new(body)
}

/// Algorithm 3 inlined: read the colour once, then set the speed the table gives it; a colour
/// outside the table (the white surface where there is no line) also stops the motors.
fn speed_from_line_color(speeds: &SpeedTable) -> Vec<Statement> {
    let otherwise = vec![Statement::SetLineFollowSpeed { speed_mm_s: speeds.otherwise_mm_s }];
    if speeds.entries.is_empty() {
        return otherwise;
    }
    let otherwise = vec![Statement::SetLineFollowSpeed { speed_mm_s: speeds.otherwise_mm_s }, Statement::StopMotors];
    let branches = speeds
        .entries
        .iter()
        .map(|&(color, speed_mm_s)| {
            let condition = Condition::ColorCompare {
                source: ColorSource::Variable(COLOR_VARIABLE.into()),
                op: CompareOp::Eq,
                color,
            };
            Branch::new(condition, vec![Statement::SetLineFollowSpeed { speed_mm_s }])
        })
        .collect();
    vec![
        Statement::StoreSurfaceColor { variable: COLOR_VARIABLE.into() },
        Statement::If { branches, otherwise: Some(otherwise) },
    ]
}

/// "Loop until the surface colour is `color`": `while surface colour != color { wait 10 ms }`, the
/// form of OzoMorph's start loop.
pub fn wait_for_surface_color(color: Color) -> Statement {
    Statement::While {
        mode: LoopMode::While,
        condition: Condition::ColorCompare { source: ColorSource::Sensor, op: CompareOp::Neq, color },
        body: vec![Statement::Delay { delay_10ms: WAIT_POLL_10MS }],
    }
}

/// A delay of `t_s` seconds, rounded to the block's 10 ms unit. One statement, whatever its
/// length: the `.ozocode` writer splits delays longer than 1.27 s into several blocks within the
/// editor's number range ([`crate::ozocode_write::split_delays`]).
pub fn delay_s(t_s: f64) -> Statement {
    Statement::Delay { delay_10ms: (t_s * 100.0).round() }
}

/// The speeds and padding waits that make every primitive action last the same time: the
/// earlier deployment of section 5 (Barták et al. 2018), the paper's Table 1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrimitiveTiming {
    /// Line-following speed of a move to the next intersection.
    pub move_speed_mm_s: f64,
    /// Wait after a move.
    pub move_wait_s: f64,
    /// Speed of a 90-degree rotation.
    pub rotate_speed_mm_s: f64,
    /// Wait after a rotation.
    pub rotate_wait_s: f64,
    /// Length of a wait action.
    pub wait_s: f64,
}

impl PrimitiveTiming {
    /// Table 1: move 35 mm/s + 0.05 s, rotate 15 mm/s + 0.85 s, wait 1.86 s (each action lasts
    /// 1.86 s on the paper's 52 mm tiles).
    pub const TABLE_1: PrimitiveTiming = PrimitiveTiming {
        move_speed_mm_s: 35.0,
        move_wait_s: 0.05,
        rotate_speed_mm_s: 15.0,
        rotate_wait_s: 0.85,
        wait_s: 1.86,
    };
}

impl Default for PrimitiveTiming {
    fn default() -> PrimitiveTiming {
        PrimitiveTiming::TABLE_1
    }
}

/// Builds a straight-line program of primitive actions, for per-robot programs that replay one
/// robot's plan (section 5): follow the line to the next intersection, rotate, wait.
#[derive(Debug, Clone, Default)]
pub struct SequenceBuilder {
    body: Vec<Statement>,
}

impl SequenceBuilder {
    pub fn new() -> SequenceBuilder {
        SequenceBuilder::default()
    }

    /// Any statement.
    pub fn push(mut self, statement: Statement) -> SequenceBuilder {
        self.body.push(statement);
        self
    }

    /// Wait until the surface shows `color` (a start flash).
    pub fn wait_for_surface_color(self, color: Color) -> SequenceBuilder {
        self.push(wait_for_surface_color(color))
    }

    pub fn set_line_follow_speed(self, speed_mm_s: f64) -> SequenceBuilder {
        self.push(Statement::SetLineFollowSpeed { speed_mm_s })
    }

    /// A move to the next intersection at the timing's speed, then its padding wait.
    pub fn forward_to_next_intersection(self, timing: &PrimitiveTiming) -> SequenceBuilder {
        self.set_line_follow_speed(timing.move_speed_mm_s)
            .push(Statement::ChooseDirection { direction: Direction::Forward })
            .push(Statement::FollowLineToIntersection)
            .delay_s(timing.move_wait_s)
    }

    /// A 90-degree turn to the left on the spot, then its padding wait.
    pub fn turn_left(self, timing: &PrimitiveTiming) -> SequenceBuilder {
        self.rotate(90.0, timing.rotate_speed_mm_s).delay_s(timing.rotate_wait_s)
    }

    /// A 90-degree turn to the right on the spot, then its padding wait.
    pub fn turn_right(self, timing: &PrimitiveTiming) -> SequenceBuilder {
        self.rotate(-90.0, timing.rotate_speed_mm_s).delay_s(timing.rotate_wait_s)
    }

    /// A wait action of the timing's length.
    pub fn wait(self, timing: &PrimitiveTiming) -> SequenceBuilder {
        self.delay_s(timing.wait_s)
    }

    /// Rotate on the spot; positive angles turn left.
    pub fn rotate(self, angle_deg: f64, speed_mm_s: f64) -> SequenceBuilder {
        self.push(Statement::Rotate { angle_deg, speed_mm_s })
    }

    /// Drive straight, off the line.
    pub fn move_straight(self, distance_mm: f64, speed_mm_s: f64) -> SequenceBuilder {
        self.push(Statement::Move { distance_mm, speed_mm_s })
    }

    /// Wait `t_s` seconds (rounded to 10 ms).
    pub fn delay_s(self, t_s: f64) -> SequenceBuilder {
        self.push(delay_s(t_s))
    }

    pub fn stop_motors(self) -> SequenceBuilder {
        self.push(Statement::StopMotors)
    }

    /// End the program (`system_exit`, powering down).
    pub fn exit(self) -> SequenceBuilder {
        self.push(Statement::Exit { mode: ExitMode::PowerDown })
    }

    pub fn build(self) -> Program {
        Program::new(self.body)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflex_without_flash_is_one_forever_loop_of_the_algorithm_2_lines() {
        let program = reflex(&SpeedTable::default(), None);
        assert_eq!(program.body.len(), 1);
        let Statement::RepeatForever { body } = &program.body[0] else { panic!("not a forever loop") };
        assert_eq!(body.len(), 4);
        assert_eq!(body[0], Statement::StoreSurfaceColor { variable: COLOR_VARIABLE.into() });
        let Statement::If { branches, otherwise } = &body[1] else { panic!("no speed choice") };
        assert_eq!(branches.len(), 3);
        assert_eq!(
            otherwise.as_deref(),
            Some(&[Statement::SetLineFollowSpeed { speed_mm_s: 21.0 }, Statement::StopMotors][..])
        );
        assert_eq!(body[2], Statement::ChooseDirection { direction: Direction::Forward });
        assert_eq!(body[3], Statement::FollowLineToIntersection);
    }

    #[test]
    fn the_flash_wait_comes_first() {
        let program = reflex(&SpeedTable::default(), Some(Color::Red));
        assert_eq!(program.body[0], wait_for_surface_color(Color::Red));
        assert!(matches!(program.body[1], Statement::RepeatForever { .. }));
    }

    #[test]
    fn an_empty_table_sets_one_speed_without_reading_the_colour() {
        let program = reflex(&SpeedTable::new(vec![], 25.0), None);
        let Statement::RepeatForever { body } = &program.body[0] else { panic!("not a forever loop") };
        assert_eq!(body[0], Statement::SetLineFollowSpeed { speed_mm_s: 25.0 });
        assert!(program.variables().is_empty());
    }

    #[test]
    fn delays_round_to_the_10_ms_unit() {
        let d = |delay_10ms| Statement::Delay { delay_10ms };
        assert_eq!(delay_s(0.85), d(85.0));
        assert_eq!(delay_s(1.86), d(186.0));
        assert_eq!(delay_s(0.004), d(0.0));
        // The writer splits what the editor's number range cannot hold.
        use crate::ozocode_write::split_delays;
        assert_eq!(split_delays(&[d(186.0)]), vec![d(127.0), d(59.0)]);
        assert_eq!(split_delays(&[d(300.0)]), vec![d(127.0), d(127.0), d(46.0)]);
    }

    #[test]
    fn table_1_primitives() {
        let t = PrimitiveTiming::TABLE_1;
        let program = SequenceBuilder::new().forward_to_next_intersection(&t).turn_left(&t).wait(&t).build();
        assert_eq!(
            program.body,
            vec![
                Statement::SetLineFollowSpeed { speed_mm_s: 35.0 },
                Statement::ChooseDirection { direction: Direction::Forward },
                Statement::FollowLineToIntersection,
                Statement::Delay { delay_10ms: 5.0 },
                Statement::Rotate { angle_deg: 90.0, speed_mm_s: 15.0 },
                Statement::Delay { delay_10ms: 85.0 },
                Statement::Delay { delay_10ms: 186.0 },
            ]
        );
    }
}
