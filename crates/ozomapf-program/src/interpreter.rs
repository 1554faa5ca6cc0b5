//! Runs a [`Program`] block by block against an abstract [`Robot`]: the digital twin's robots run
//! the very program files users load into their Evos.
//!
//! The [`Interpreter`] is a resumable state machine. [`Interpreter::step`] runs blocks until one
//! needs time in the world, and returns that [`Action`]; the simulator carries it out and calls
//! `step` again once it has completed. Blocks that take no time are done inside `step`: tests
//! read the robot's sensors ([`Robot::surface_color`], [`Robot::way_available`]), and
//! `set line-following speed` and `pick direction` are handed to the robot at once
//! ([`Robot::set_line_follow_speed`], [`Robot::choose_direction`]). A program that runs more
//! than [`MAX_INSTANT_BLOCKS_PER_STEP`] such blocks without any action (a loop that never
//! moves or waits) gets [`Action::Error`].
//!
//! As on the robot, "follow line to next intersection or line end" (Algorithm 2, line 8) is one
//! action: colour codes and colours are not read while it runs, which is why the paper draws
//! artificial intersections on the path (section 6.3.2).

use thiserror::Error;

use crate::bytecode::{compile, Code, Op, Source, Test};
use crate::color::Color;
use crate::model::{Direction, Program};

/// The most blocks one [`Interpreter::step`] runs without returning an action.
pub const MAX_INSTANT_BLOCKS_PER_STEP: usize = 10_000;

/// What the interpreter needs from a robot, real or simulated.
pub trait Robot {
    /// The surface colour under the colour sensor now.
    fn surface_color(&mut self) -> Color;
    /// Whether the intersection (or line end) the robot is at has a way in this direction.
    fn way_available(&mut self, direction: Direction) -> bool;
    /// `set line-following speed`: the speed of later line following, in mm/s.
    fn set_line_follow_speed(&mut self, speed_mm_s: f64);
    /// `pick direction`: the way to take when line following next leaves an intersection.
    fn choose_direction(&mut self, direction: Direction);
}

/// What the robot must do next. The simulator calls [`Interpreter::step`] again when it is done.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Follow the line until the robot reaches an intersection or the end of the line (at once
    /// if there is no line in the picked direction).
    FollowLineToIntersection,
    /// Stop the wheels.
    StopMotors,
    /// Drive straight `distance_mm` (negative: backwards) at `speed_mm_s`.
    Move { distance_mm: f64, speed_mm_s: f64 },
    /// Turn on the spot by `angle_deg` (positive: left) at `speed_mm_s` wheel speed.
    Rotate { angle_deg: f64, speed_mm_s: f64 },
    /// Wait `t_s` seconds (a negative delay block waits 0 s).
    Delay { t_s: f64 },
    /// `system_exit` ran: the program ended and the robot powers down.
    Exit,
    /// The program ran past its last block.
    Finished,
    /// The program cannot go on.
    Error(InterpreterError),
}

impl Action {
    /// Whether the program has ended: every later `step` returns the same action.
    pub fn is_final(&self) -> bool {
        matches!(self, Action::Exit | Action::Finished | Action::Error(_))
    }
}

/// Why a program cannot go on.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum InterpreterError {
    #[error("{blocks} blocks ran without the robot moving or waiting: a loop that takes no time")]
    InstantLoop { blocks: usize },
}

/// A program being run: where it is, and its variables and loop counters.
#[derive(Debug, Clone)]
pub struct Interpreter {
    code: Code,
    pc: usize,
    variables: Vec<Option<Color>>,
    counters: Vec<u32>,
    ended: Option<Action>,
}

impl Interpreter {
    /// An interpreter at the start of the program. It keeps its own copy of what it runs.
    pub fn new(program: &Program) -> Interpreter {
        let code = compile(program);
        Interpreter {
            variables: vec![None; code.variables],
            counters: vec![0; code.counters],
            code,
            pc: 0,
            ended: None,
        }
    }

    /// Whether the program has ended (see [`Action::is_final`]).
    pub fn has_ended(&self) -> bool {
        self.ended.is_some()
    }

    /// Runs blocks until one needs time, and returns it.
    pub fn step<R: Robot + ?Sized>(&mut self, robot: &mut R) -> Action {
        if let Some(action) = &self.ended {
            return action.clone();
        }
        let mut instant = 0;
        loop {
            let Some(op) = self.code.ops.get(self.pc) else {
                return self.end(Action::Finished);
            };
            if instant >= MAX_INSTANT_BLOCKS_PER_STEP {
                return self.end(Action::Error(InterpreterError::InstantLoop { blocks: instant }));
            }
            self.pc += 1;
            let action = match op {
                Op::SetLineFollowSpeed(speed_mm_s) => {
                    robot.set_line_follow_speed(*speed_mm_s);
                    None
                }
                Op::ChooseDirection(direction) => {
                    robot.choose_direction(*direction);
                    None
                }
                Op::StoreSurfaceColor(slot) => {
                    let color = robot.surface_color();
                    if let Some(v) = self.variables.get_mut(*slot) {
                        *v = Some(color);
                    }
                    None
                }
                Op::FollowLineToIntersection => Some(Action::FollowLineToIntersection),
                Op::StopMotors => Some(Action::StopMotors),
                Op::Move { distance_mm, speed_mm_s } => {
                    Some(Action::Move { distance_mm: *distance_mm, speed_mm_s: *speed_mm_s })
                }
                Op::Rotate { angle_deg, speed_mm_s } => {
                    Some(Action::Rotate { angle_deg: *angle_deg, speed_mm_s: *speed_mm_s })
                }
                Op::Delay { t_s } => Some(Action::Delay { t_s: t_s.max(0.0) }),
                Op::Exit => return self.end(Action::Exit),
                Op::Jump(target) => {
                    self.pc = *target;
                    None
                }
                Op::JumpUnless(test, target) => {
                    let target = *target;
                    if !holds(test, &self.variables, robot) {
                        self.pc = target;
                    }
                    None
                }
                Op::JumpIf(test, target) => {
                    let target = *target;
                    if holds(test, &self.variables, robot) {
                        self.pc = target;
                    }
                    None
                }
                Op::CounterSet { slot, times } => {
                    if let Some(c) = self.counters.get_mut(*slot) {
                        *c = *times;
                    }
                    None
                }
                Op::CounterNext { slot, exit } => {
                    match self.counters.get_mut(*slot) {
                        Some(c) if *c > 0 => *c -= 1,
                        _ => self.pc = *exit,
                    }
                    None
                }
            };
            match action {
                Some(action) => return action,
                None => instant += 1,
            }
        }
    }

    fn end(&mut self, action: Action) -> Action {
        self.ended = Some(action.clone());
        action
    }
}

fn holds(test: &Test, variables: &[Option<Color>], robot: &mut (impl Robot + ?Sized)) -> bool {
    match test {
        Test::Color { source, op, color } => {
            let value = match source {
                Source::Sensor => Some(robot.surface_color()),
                Source::Variable(slot) => variables.get(*slot).copied().flatten(),
            };
            op.holds(value, *color)
        }
        Test::Way(direction) => robot.way_available(*direction),
    }
}
