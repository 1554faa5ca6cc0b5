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
//! What each block does is [`crate::vm`]'s list. A `system_delay` of 127 units followed by more
//! constant `system_delay`s is one [`Action::Delay`]: the form of one long wait in a file, as
//! numbers stop at 127 ([`crate::ozocode_write::split_delays`]). Lights and speech take no time: they are kept as
//! [`Event`]s ([`Interpreter::take_events`]), each with the block it came from, and
//! [`Interpreter::last_block`] names the block of the last action returned.
//!
//! As on the robot, "follow line to next intersection or line end" (Algorithm 2, line 8) is one
//! action: colour codes and colours are not read while it runs, which is why the paper draws
//! artificial intersections on the path (section 6.3.2).

use thiserror::Error;

use crate::color::Color;
use crate::model::{Direction, Program};
use crate::ozocode_write::MAX_NUMBER;
use crate::vm::{compile, Arith, BlockRef, Cmp, Code, CompileError, Event, Op, Value, LINE_SEARCH_STEP_MM};
use crate::workspace::Workspace;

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
    /// Whether any line sensor sees a line now (`move forward until a line is found`). The
    /// default asks for a way backwards, which any line under the sensors gives.
    fn line_under(&mut self) -> bool {
        self.way_available(Direction::Backward)
    }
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
    /// The program cannot run in the twin (the compile errors, one per line).
    #[error("the program cannot run in the twin: {0}")]
    Compile(String),
    /// A block failed while running (an array read outside the array, calls nested too deep).
    #[error("line {line}, column {column}: block `{block_type}`: {message}")]
    Block { block_type: String, line: u32, column: u32, message: String },
}

/// The deepest nesting of procedure calls.
pub const MAX_CALL_DEPTH: usize = 256;

#[derive(Debug, Clone)]
struct Frame {
    return_to: usize,
    saved: Vec<(usize, Value)>,
}

/// A program being run: where it is, its variables, arrays, calls and value stack.
#[derive(Debug, Clone)]
pub struct Interpreter {
    code: Code,
    pc: usize,
    variables: Vec<Value>,
    arrays: Vec<Vec<Value>>,
    stack: Vec<Value>,
    frames: Vec<Frame>,
    rng: u64,
    events: Vec<(BlockRef, Event)>,
    led_rgb: Option<[u8; 3]>,
    last_block: Option<BlockRef>,
    ended: Option<Action>,
}

/// The most events an interpreter keeps between two [`Interpreter::take_events`]; later ones
/// are dropped (the LED state, [`Interpreter::led_rgb`], is kept up to date regardless).
pub const MAX_KEPT_EVENTS: usize = 4096;

impl Interpreter {
    /// An interpreter at the start of the program: the very blocks its `.ozocode` file holds.
    /// It keeps its own copy of what it runs. A program that cannot run gives
    /// [`InterpreterError::Compile`] at the first step.
    pub fn new(program: &Program) -> Interpreter {
        let ws = match &program.foreign {
            Some(ws) => Ok((**ws).clone()),
            None => crate::workspace_read::read_workspace(&crate::write_ozocode(program)),
        };
        let compiled = match ws {
            Ok(ws) => Interpreter::from_workspace(&ws),
            Err(e) => Err(vec![CompileError {
                block_type: String::new(),
                line: e.line,
                column: e.column,
                message: e.kind.to_string(),
            }]),
        };
        compiled.unwrap_or_else(|errors| {
            let text = errors.iter().map(ToString::to_string).collect::<Vec<_>>().join("; ");
            let mut i = Interpreter::with_code(Code::empty());
            i.ended = Some(Action::Error(InterpreterError::Compile(text)));
            i
        })
    }

    /// An interpreter for a whole workspace, or every reason it cannot run in the twin.
    pub fn from_workspace(ws: &Workspace) -> Result<Interpreter, Vec<CompileError>> {
        compile(ws).map(Interpreter::with_code)
    }

    fn with_code(code: Code) -> Interpreter {
        Interpreter {
            variables: vec![Value::Num(0.0); code.variables],
            arrays: vec![Vec::new(); code.arrays],
            code,
            pc: 0,
            stack: Vec::new(),
            frames: Vec::new(),
            rng: 0x9E37_79B9_7F4A_7C15,
            events: Vec::new(),
            led_rgb: None,
            last_block: None,
            ended: None,
        }
    }

    /// Whether the program has ended (see [`Action::is_final`]).
    pub fn has_ended(&self) -> bool {
        self.ended.is_some()
    }

    /// The block the last action returned by [`Interpreter::step`] came from.
    pub fn last_block(&self) -> Option<&BlockRef> {
        self.last_block.as_ref()
    }

    /// The lights and sounds since the last call, in order, each with its block.
    pub fn take_events(&mut self) -> Vec<(BlockRef, Event)> {
        std::mem::take(&mut self.events)
    }

    fn pop(&mut self) -> Value {
        self.stack.pop().unwrap_or(Value::Num(0.0))
    }

    fn pop_num(&mut self) -> f64 {
        self.pop().num()
    }

    fn block_error(&self, op: usize, message: String) -> Action {
        let b = self.code.block(op).cloned().unwrap_or(BlockRef { kind: String::new(), id: None, line: 0, column: 0 });
        Action::Error(InterpreterError::Block { block_type: b.kind, line: b.line, column: b.column, message })
    }

    fn random_int(&mut self, from: f64, to: f64) -> f64 {
        // xorshift64*: deterministic, so runs repeat exactly.
        self.rng ^= self.rng >> 12;
        self.rng ^= self.rng << 25;
        self.rng ^= self.rng >> 27;
        let r = self.rng.wrapping_mul(0x2545_F491_4F6C_DD1D);
        let (lo, hi) = if from <= to { (from.round(), to.round()) } else { (to.round(), from.round()) };
        let span = (hi - lo + 1.0).max(1.0);
        lo + ((r >> 11) as f64 / (1u64 << 53) as f64 * span).floor().min(span - 1.0)
    }

    /// The colour the program last set the LEDs to (`None` before any LED block; `[0, 0, 0]`:
    /// off).
    pub fn led_rgb(&self) -> Option<[u8; 3]> {
        self.led_rgb
    }

    fn event(&mut self, op: usize, event: Event) {
        if let Event::Led { rgb, .. } = &event {
            self.led_rgb = Some(*rgb);
        }
        if self.events.len() >= MAX_KEPT_EVENTS {
            return;
        }
        if let Some(b) = self.code.block(op).cloned() {
            self.events.push((b, event));
        }
    }

    /// Runs blocks until one needs time, and returns it.
    pub fn step<R: Robot + ?Sized>(&mut self, robot: &mut R) -> Action {
        if let Some(action) = &self.ended {
            return action.clone();
        }
        let mut instant = 0;
        loop {
            let at = self.pc;
            let Some(op) = self.code.ops.get(at).cloned() else {
                return self.end(Action::Finished);
            };
            if instant >= MAX_INSTANT_BLOCKS_PER_STEP {
                return self.end(Action::Error(InterpreterError::InstantLoop { blocks: instant }));
            }
            self.pc += 1;
            instant += 1;
            let action = match op {
                Op::Push(v) => {
                    self.stack.push(v);
                    None
                }
                Op::Pop => {
                    self.pop();
                    None
                }
                Op::Load(slot) => {
                    let v = self.variables.get(slot).cloned().unwrap_or(Value::Num(0.0));
                    self.stack.push(v);
                    None
                }
                Op::Store(slot) => {
                    let v = self.pop();
                    if let Some(x) = self.variables.get_mut(slot) {
                        *x = v;
                    }
                    None
                }
                Op::ArrayDeclare { array, size } => {
                    if let Some(a) = self.arrays.get_mut(array) {
                        *a = vec![Value::Num(0.0); size];
                    }
                    None
                }
                Op::ArrayGet(array) => {
                    let index = self.pop_num();
                    match self.arrays.get(array).and_then(|a| element(a, index)) {
                        Some(v) => self.stack.push(v.clone()),
                        None => return self.end_error(at, format!("array index {index} is outside the array")),
                    }
                    None
                }
                Op::ArraySet(array) => {
                    let value = self.pop();
                    let index = self.pop_num();
                    let len = self.arrays.get(array).map_or(0, Vec::len);
                    match self.arrays.get_mut(array) {
                        Some(a) if index >= 0.0 && index.fract() == 0.0 && (index as usize) < len => {
                            a[index as usize] = value
                        }
                        _ => return self.end_error(at, format!("array index {index} is outside the array")),
                    }
                    None
                }
                Op::ArrayLen(array) => {
                    let n = self.arrays.get(array).map_or(0, Vec::len);
                    self.stack.push(Value::Num(n as f64));
                    None
                }
                Op::Arith(op) => {
                    let b = self.pop_num();
                    let a = self.pop_num();
                    let r = match op {
                        Arith::Add => a + b,
                        Arith::Sub => a - b,
                        Arith::Mul => a * b,
                        Arith::Div if b == 0.0 => 0.0,
                        Arith::Div => a / b,
                        Arith::Pow => a.powf(b),
                    };
                    self.stack.push(Value::Num(if r.is_finite() { r } else { 0.0 }));
                    None
                }
                Op::Compare(op) => {
                    let b = self.pop();
                    let a = self.pop();
                    self.stack.push(Value::Bool(compare(op, &a, &b)));
                    None
                }
                Op::Not => {
                    let v = self.pop().truthy();
                    self.stack.push(Value::Bool(!v));
                    None
                }
                Op::RandomInt => {
                    let to = self.pop_num();
                    let from = self.pop_num();
                    let r = self.random_int(from, to);
                    self.stack.push(Value::Num(r));
                    None
                }
                Op::Jump(t) => {
                    self.pc = t;
                    None
                }
                Op::JumpUnless(t) => {
                    if !self.pop().truthy() {
                        self.pc = t;
                    }
                    None
                }
                Op::JumpIf(t) => {
                    if self.pop().truthy() {
                        self.pc = t;
                    }
                    None
                }
                Op::JumpUnlessKeep(t) | Op::JumpIfKeep(t) => {
                    let top = self.stack.last().is_some_and(Value::truthy);
                    let jump_on = matches!(op, Op::JumpIfKeep(_));
                    if top == jump_on {
                        self.pc = t;
                    } else {
                        self.pop();
                    }
                    None
                }
                Op::Call { entry, params } => {
                    if self.frames.len() >= MAX_CALL_DEPTH {
                        return self.end_error(at, format!("procedure calls nested deeper than {MAX_CALL_DEPTH}"));
                    }
                    let mut args: Vec<Value> = (0..params.len()).map(|_| self.pop()).collect();
                    args.reverse();
                    let mut saved = Vec::with_capacity(params.len());
                    for (slot, value) in params.iter().zip(args) {
                        if let Some(x) = self.variables.get_mut(*slot) {
                            saved.push((*slot, std::mem::replace(x, value)));
                        }
                    }
                    self.frames.push(Frame { return_to: self.pc, saved });
                    self.pc = entry;
                    None
                }
                Op::Return => {
                    let Some(frame) = self.frames.pop() else {
                        return self.end(Action::Finished);
                    };
                    for (slot, value) in frame.saved {
                        self.variables[slot] = value;
                    }
                    self.pc = frame.return_to;
                    None
                }
                Op::ForInit { var, to, step } => {
                    let by = self.pop_num().abs();
                    let limit = self.pop_num();
                    let from = self.pop_num();
                    self.variables[var] = Value::Num(from);
                    self.variables[to] = Value::Num(limit);
                    self.variables[step] = Value::Num(if from <= limit { by } else { -by });
                    None
                }
                Op::ForTest { var, to, step } => {
                    let (v, limit) = (self.variables[var].num(), self.variables[to].num());
                    let up = self.variables[step].num() >= 0.0;
                    self.stack.push(Value::Bool(if up { v <= limit } else { v >= limit }));
                    None
                }
                Op::ForStep { var, step } => {
                    let v = self.variables[var].num() + self.variables[step].num();
                    self.variables[var] = Value::Num(v);
                    None
                }
                Op::SurfaceColor => {
                    let c = robot.surface_color();
                    self.stack.push(Value::Color(c));
                    None
                }
                Op::LineUnder => {
                    let on = robot.line_under();
                    self.stack.push(Value::Bool(on));
                    None
                }
                Op::Way(d) => {
                    let w = robot.way_available(d);
                    self.stack.push(Value::Bool(w));
                    None
                }
                Op::SetLineFollowSpeed => {
                    let s = self.pop_num();
                    robot.set_line_follow_speed(s);
                    None
                }
                Op::ChooseDirection(d) => {
                    robot.choose_direction(d);
                    None
                }
                Op::FollowLine => Some(Action::FollowLineToIntersection),
                Op::StopMotors => Some(Action::StopMotors),
                Op::Move => {
                    let speed_mm_s = self.pop_num();
                    let distance_mm = self.pop_num();
                    Some(Action::Move { distance_mm, speed_mm_s })
                }
                Op::MoveStep => {
                    let speed_mm_s = self.pop_num();
                    Some(Action::Move { distance_mm: LINE_SEARCH_STEP_MM, speed_mm_s })
                }
                Op::Rotate => {
                    let speed_mm_s = self.pop_num();
                    let angle_deg = self.pop_num();
                    Some(Action::Rotate { angle_deg, speed_mm_s })
                }
                Op::Delay { units_per_s } => {
                    let mut last = self.pop_num();
                    let mut units = last.max(0.0);
                    // A full block of 127 units followed by another constant `system_delay` is
                    // one long wait written as several blocks (numbers stop at 127): one action.
                    while let (Some(Op::Push(Value::Num(n))), Some(Op::Delay { units_per_s: next })) =
                        (self.code.ops.get(self.pc), self.code.ops.get(self.pc + 1))
                    {
                        if *next != units_per_s || units_per_s != 100.0 || last != MAX_NUMBER {
                            break;
                        }
                        last = *n;
                        units += n.max(0.0);
                        self.pc += 2;
                    }
                    Some(Action::Delay { t_s: units / units_per_s })
                }
                Op::DelaySecondsTenths => {
                    let tenths = self.pop_num();
                    let s = self.pop_num();
                    Some(Action::Delay { t_s: (s + tenths / 10.0).max(0.0) })
                }
                Op::Exit => {
                    self.last_block = self.code.block(at).cloned();
                    return self.end(Action::Exit);
                }
                Op::Led => {
                    let blue = channel(self.pop_num());
                    let green = channel(self.pop_num());
                    let red = channel(self.pop_num());
                    let lights = self.pop_num().clamp(0.0, 63.0) as u8;
                    self.event(at, Event::Led { lights, rgb: [red, green, blue] });
                    None
                }
                Op::LedColor { lights, rgb } => {
                    self.event(at, Event::Led { lights, rgb });
                    None
                }
                Op::Say => {
                    let text = match self.pop() {
                        Value::Color(c) => c.name().to_string(),
                        Value::Bool(b) => b.to_string(),
                        Value::Num(n) => crate::ozocode_write::format_number(n),
                    };
                    self.event(at, Event::Say(text));
                    None
                }
                Op::SayText(text) => {
                    self.event(at, Event::Say(text));
                    None
                }
                Op::Event(e) => {
                    self.event(at, e);
                    None
                }
                Op::Finish => return self.end(Action::Finished),
            };
            if let Some(action) = action {
                self.last_block = self.code.block(at).cloned();
                return action;
            }
        }
    }

    fn end(&mut self, action: Action) -> Action {
        self.ended = Some(action.clone());
        action
    }

    fn end_error(&mut self, op: usize, message: String) -> Action {
        let e = self.block_error(op, message);
        self.end(e)
    }
}

fn element(a: &[Value], index: f64) -> Option<&Value> {
    if index >= 0.0 && index.fract() == 0.0 {
        a.get(index as usize)
    } else {
        None
    }
}

fn channel(v: f64) -> u8 {
    v.round().clamp(0.0, 255.0) as u8
}

fn compare(op: Cmp, a: &Value, b: &Value) -> bool {
    let equal = match (a, b) {
        (Value::Color(x), Value::Color(y)) => x == y,
        (Value::Bool(x), Value::Bool(y)) => x == y,
        // A colour equals no number (an unset variable is no colour).
        (Value::Color(_), _) | (_, Value::Color(_)) => false,
        _ => a.num() == b.num(),
    };
    match op {
        Cmp::Eq => equal,
        Cmp::Neq => !equal,
        Cmp::Lt => a.num() < b.num(),
        Cmp::Lte => a.num() <= b.num(),
        Cmp::Gt => a.num() > b.num(),
        Cmp::Gte => a.num() >= b.num(),
    }
}
