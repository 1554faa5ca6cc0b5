//! A [`Workspace`] compiled into operations with jumps for the [`crate::Interpreter`]: a small
//! stack machine, so the interpreter can stop at any block that takes time and resume there.
//!
//! Which blocks run and how (the names are Blockly's, as public files write them):
//! - top-level stacks that are not procedure definitions run one after the other in document
//!   order (a file normally has one); procedure definitions (`procedures_defnoreturn`,
//!   `procedures_defreturn`) are called by `procedures_callnoreturn` / `procedures_callreturn`
//!   with arguments (`ARG0`..; parameters are restored on return, as locals) and return values
//!   (`RETURN`, `procedures_ifreturn`);
//! - variables (`variables_set`, `variables_get`, `math_change`; an unset variable is 0), arrays
//!   (`arrays_declaration`, `arrays_get_element`, `arrays_set_element`, `arrays_get_size`;
//!   0-based, a read outside the array is an error of the run);
//! - math (`math_number`, `math_arithmetic` ADD/MINUS/MULTIPLY/DIVIDE/POWER, `math_random_int`
//!   from the interpreter's own seeded generator), logic (`logic_boolean`, `logic_compare`,
//!   `logic_operation` short-circuit, `logic_negate`);
//! - loops (`controls_repeat_forever`, `controls_repeat_ext`, `controls_whileUntil`,
//!   `controls_for`, `controls_flow_statements` BREAK/CONTINUE), `controls_if` with else-if and
//!   else, `ozobot_if_else_surface_color`;
//! - delays (`system_delay` in 10 ms, `ozobot_delay_dropdown` seconds + tenths,
//!   `ozobot_delay_dropdown_simple` seconds), line navigation, motion, LEDs, speech, exit;
//! - the start button: `system_simple_wait_for_button_press` is pressed at once (the twin's
//!   operator starts every robot when the show starts), `system_override_button_press` is noted.
//!
//! IR messages, proximity sensors and message events are not modelled: [`compile`] refuses them
//! naming the block, its line and column ([`CompileError`]).

use std::collections::HashMap;

use crate::color::Color;
use crate::model::Direction;
use crate::workspace::{Block, Pos, Workspace};

/// A value of the running program.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Num(f64),
    Bool(bool),
    Color(Color),
}

impl Value {
    /// The value as a number (a colour as its index in [`Color::ALL`], a boolean as 0/1).
    pub fn num(&self) -> f64 {
        match self {
            Value::Num(n) => *n,
            Value::Bool(b) => f64::from(u8::from(*b)),
            Value::Color(c) => Color::ALL.iter().position(|x| x == c).unwrap_or(0) as f64,
        }
    }

    /// The value as a condition (numbers: not 0).
    pub fn truthy(&self) -> bool {
        match self {
            Value::Bool(b) => *b,
            v => v.num() != 0.0,
        }
    }
}

/// A block an operation came from: its type, id and where it starts in the file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BlockRef {
    pub kind: String,
    pub id: Option<String>,
    pub line: u32,
    pub column: u32,
}

/// Why a workspace cannot run in the twin.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("line {line}, column {column}: block `{block_type}`: {message}")]
pub struct CompileError {
    pub block_type: String,
    pub line: u32,
    pub column: u32,
    pub message: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Arith {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Cmp {
    Eq,
    Neq,
    Lt,
    Lte,
    Gt,
    Gte,
}

/// A light or sound the program makes, kept in the run's trace.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// LEDs set: `lights` is a mask (bit 0 the top LED, bits 1-5 the front LEDs F1..F5), colour
    /// 0-255 each (all 0: off).
    Led { lights: u8, rgb: [u8; 3] },
    /// Speech or a sound: what the robot says.
    Say(String),
    /// The start button was pressed (the twin presses it at once).
    ButtonPressed,
}

/// One operation. Jump targets are indices into [`Code::ops`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Op {
    Push(Value),
    Pop,
    Load(usize),
    Store(usize),
    ArrayDeclare {
        array: usize,
        size: usize,
    },
    ArrayGet(usize),
    ArraySet(usize),
    ArrayLen(usize),
    Arith(Arith),
    Compare(Cmp),
    Not,
    RandomInt,
    Jump(usize),
    /// Pops; jumps when false.
    JumpUnless(usize),
    /// Pops; jumps when true.
    JumpIf(usize),
    /// Jumps when the top is false / true, else pops it (short-circuit `and` / `or`).
    JumpUnlessKeep(usize),
    JumpIfKeep(usize),
    Call {
        entry: usize,
        params: Vec<usize>,
    },
    Return,
    ForInit {
        var: usize,
        to: usize,
        step: usize,
    },
    ForTest {
        var: usize,
        to: usize,
        step: usize,
    },
    ForStep {
        var: usize,
        step: usize,
    },
    SurfaceColor,
    LineUnder,
    Way(Direction),
    SetLineFollowSpeed,
    ChooseDirection(Direction),
    FollowLine,
    StopMotors,
    /// Pops speed, distance.
    Move,
    /// Pops speed; a short step straight on (move forward until a line is found).
    MoveStep,
    /// Pops speed, angle.
    Rotate,
    /// Pops a delay and waits it divided by `units_per_s` seconds.
    Delay {
        units_per_s: f64,
    },
    /// Pops tenths then seconds.
    DelaySecondsTenths,
    Exit,
    /// Pops blue, green, red, lights mask.
    Led,
    LedColor {
        lights: u8,
        rgb: [u8; 3],
    },
    /// Pops a value and says it.
    Say,
    SayText(String),
    Event(Event),
    /// End of the main program.
    Finish,
}

/// A compiled workspace.
#[derive(Debug, Clone, PartialEq)]
pub struct Code {
    pub(crate) ops: Vec<Op>,
    /// The block each operation came from (index into `blocks`).
    pub(crate) origin: Vec<usize>,
    pub(crate) blocks: Vec<BlockRef>,
    pub(crate) variables: usize,
    pub(crate) arrays: usize,
}

impl Code {
    /// A program of no operations.
    pub(crate) fn empty() -> Code {
        Code { ops: Vec::new(), origin: Vec::new(), blocks: Vec::new(), variables: 0, arrays: 0 }
    }

    pub(crate) fn block(&self, op: usize) -> Option<&BlockRef> {
        self.origin.get(op).and_then(|b| self.blocks.get(*b))
    }
}

/// The step of `ozobot_move_forward_until_line_found`, in mm: it drives straight on in steps of
/// this length until a line sensor sees a line.
pub const LINE_SEARCH_STEP_MM: f64 = 2.0;

/// Block types the twin knows but does not model, and what they need.
pub const UNMODELLED: [(&str, &str); 9] = [
    ("ozobot_evo_ircomm_start_message", "IR messages"),
    ("ozobot_evo_ircomm_set_message", "IR messages"),
    ("ozobot_evo_ircomm_retrieve_message", "IR messages"),
    ("ozobot_evo_proximity_sensor_id", "proximity sensors"),
    ("ozobot_evo_read_proximity_sensor", "proximity sensors"),
    ("system_check_event_dropdown", "IR message events"),
    ("system_simple_wait_for_message_received", "IR messages"),
    ("ozobot_evo_LED_colour_parametric_full_with_colour", "an LED colour input whose encoding no public file shows"),
    ("ozobot_is_there_way_to_go", "a way test whose encoding no public file shows"),
];

/// Compiles a workspace, or gives every reason it cannot run in the twin.
pub fn compile(ws: &Workspace) -> Result<Code, Vec<CompileError>> {
    let mut c = Compiler::default();
    c.declare(ws);
    for stack in &ws.stacks {
        let Some(first) = stack.blocks.first() else { continue };
        if is_definition(&first.kind) || !is_statement(first) {
            continue;
        }
        c.body(&stack.blocks);
    }
    c.emit(Op::Finish, usize::MAX);
    for stack in &ws.stacks {
        if let Some(def) = stack.blocks.first().filter(|b| is_definition(&b.kind)) {
            let name = def.field("NAME").unwrap_or("").to_string();
            let entry = c.ops.len();
            if let Some(p) = c.procs.get_mut(&name) {
                p.entry = entry;
            }
            let at = c.block_ref(def);
            c.body(def.statement("STACK"));
            if def.kind == "procedures_defreturn" {
                match def.value("RETURN") {
                    Some(v) => c.value(v),
                    None => c.emit(Op::Push(Value::Num(0.0)), at),
                }
            }
            c.emit(Op::Return, at);
        }
    }
    // Patch calls to their procedure's entry.
    for op in c.ops.iter_mut() {
        if let Op::Call { entry, .. } = op {
            let name_index = *entry;
            let name = &c.call_names[name_index];
            *entry = c.procs.get(name).map_or(0, |p| p.entry);
        }
    }
    if c.errors.is_empty() {
        Ok(Code {
            ops: c.ops,
            origin: c.origin,
            blocks: c.blocks,
            variables: c.variables.len(),
            arrays: c.arrays.len(),
        })
    } else {
        Err(c.errors)
    }
}

fn is_definition(kind: &str) -> bool {
    kind == "procedures_defnoreturn" || kind == "procedures_defreturn"
}

/// Whether a block is a statement (not a value block left loose at top level).
fn is_statement(block: &Block) -> bool {
    !matches!(
        block.kind.as_str(),
        "math_number"
            | "math_arithmetic"
            | "math_random_int"
            | "logic_boolean"
            | "logic_compare"
            | "logic_operation"
            | "logic_negate"
            | "variables_get"
            | "ozobot_color_type"
            | "system_get_surface_color"
            | "arrays_get_element"
            | "arrays_get_size"
            | "procedures_callreturn"
            | "ozobot_evo_led_picker"
    )
}

#[derive(Debug, Clone)]
struct Proc {
    entry: usize,
    params: Vec<String>,
    returns: bool,
}

#[derive(Default)]
struct Loop {
    breaks: Vec<usize>,
    continues: Vec<usize>,
}

#[derive(Default)]
struct Compiler {
    ops: Vec<Op>,
    origin: Vec<usize>,
    blocks: Vec<BlockRef>,
    variables: Vec<String>,
    arrays: Vec<String>,
    procs: HashMap<String, Proc>,
    call_names: Vec<String>,
    loops: Vec<Loop>,
    errors: Vec<CompileError>,
    hidden: usize,
}

impl Compiler {
    fn declare(&mut self, ws: &Workspace) {
        for v in &ws.variables {
            self.var(&v.name);
        }
        for stack in &ws.stacks {
            if let Some(def) = stack.blocks.first().filter(|b| is_definition(&b.kind)) {
                let name = def.field("NAME").unwrap_or("").to_string();
                let params: Vec<String> =
                    def.mutation.as_ref().map(|m| m.args.iter().map(|a| a.name.clone()).collect()).unwrap_or_default();
                for p in &params {
                    self.var(p);
                }
                if self.procs.contains_key(&name) {
                    self.error(def, format!("procedure `{name}` is defined twice"));
                }
                self.procs.insert(name, Proc { entry: 0, params, returns: def.kind == "procedures_defreturn" });
            }
        }
        ws.walk(&mut |b| {
            if b.kind == "arrays_declaration" {
                if let Some(name) = b.field("NAME") {
                    if !self.arrays.iter().any(|a| a == name) {
                        self.arrays.push(name.to_string());
                    }
                }
            }
        });
    }

    fn var(&mut self, name: &str) -> usize {
        if let Some(i) = self.variables.iter().position(|v| v == name) {
            return i;
        }
        self.variables.push(name.to_string());
        self.variables.len() - 1
    }

    /// A variable slot no program name can reach (loop counters, `for` bounds).
    fn hidden_var(&mut self) -> usize {
        self.hidden += 1;
        let name = format!("\u{0}hidden{}", self.hidden);
        self.var(&name)
    }

    fn block_ref(&mut self, b: &Block) -> usize {
        self.blocks.push(BlockRef { kind: b.kind.clone(), id: b.id.0.clone(), line: b.pos.line, column: b.pos.column });
        self.blocks.len() - 1
    }

    fn emit(&mut self, op: Op, at: usize) {
        self.ops.push(op);
        self.origin.push(at);
    }

    fn here(&self) -> usize {
        self.ops.len()
    }

    fn patch(&mut self, at: usize, target: usize) {
        match &mut self.ops[at] {
            Op::Jump(t) | Op::JumpUnless(t) | Op::JumpIf(t) | Op::JumpUnlessKeep(t) | Op::JumpIfKeep(t) => *t = target,
            _ => unreachable!("only jumps are patched"),
        }
    }

    fn error(&mut self, b: &Block, message: String) {
        let Pos { line, column } = b.pos;
        self.errors.push(CompileError { block_type: b.kind.clone(), line, column, message });
    }

    fn body(&mut self, blocks: &[Block]) {
        for b in blocks {
            self.statement(b);
        }
    }

    /// The value input `name`, or an error and 0 when it is empty.
    fn input(&mut self, b: &Block, name: &str, at: usize) {
        match b.value(name) {
            Some(v) => self.value(v),
            None => {
                self.error(b, format!("value input `{name}` is empty"));
                self.emit(Op::Push(Value::Num(0.0)), at);
            }
        }
    }

    fn number_field(&mut self, b: &Block, name: &str) -> f64 {
        match b.field(name).map(|s| s.trim().parse::<f64>()) {
            Some(Ok(n)) if n.is_finite() => n,
            _ => {
                self.error(b, format!("field `{name}` is not a number"));
                0.0
            }
        }
    }

    fn direction_field(&mut self, b: &Block) -> Direction {
        match b.field("DIRECTION").and_then(crate::blocks::direction_from_value) {
            Some(d) => d,
            None => {
                self.error(b, "field `DIRECTION` is not a direction".into());
                Direction::Forward
            }
        }
    }

    fn array(&mut self, b: &Block) -> usize {
        let name = b.field("NAME").unwrap_or("");
        match self.arrays.iter().position(|a| a == name) {
            Some(i) => i,
            None => {
                self.error(b, format!("array `{name}` is not declared (no `arrays_declaration`)"));
                0
            }
        }
    }

    fn loop_body(&mut self, body: &[Block]) -> Loop {
        self.loops.push(Loop::default());
        self.body(body);
        self.loops.pop().unwrap_or_default()
    }

    fn close_loop(&mut self, l: Loop, continue_to: usize, end: usize) {
        for at in l.breaks {
            self.patch(at, end);
        }
        for at in l.continues {
            self.patch(at, continue_to);
        }
    }

    fn call(&mut self, b: &Block, at: usize, want_value: bool) {
        let name = b.mutation_attr("name").unwrap_or("").to_string();
        let Some(proc) = self.procs.get(&name).cloned() else {
            self.error(b, format!("procedure `{name}` is not defined"));
            if want_value {
                self.emit(Op::Push(Value::Num(0.0)), at);
            }
            return;
        };
        for i in 0..proc.params.len() {
            let arg = format!("ARG{i}");
            match b.value(&arg) {
                Some(v) => self.value(v),
                None => self.emit(Op::Push(Value::Num(0.0)), at),
            }
        }
        let params = proc.params.iter().map(|p| self.var(p)).collect();
        self.call_names.push(name);
        let entry = self.call_names.len() - 1;
        self.emit(Op::Call { entry, params }, at);
        match (proc.returns, want_value) {
            (true, false) => self.emit(Op::Pop, at),
            (false, true) => self.emit(Op::Push(Value::Num(0.0)), at),
            _ => {}
        }
    }

    fn statement(&mut self, b: &Block) {
        let at = self.block_ref(b);
        match b.kind.as_str() {
            "controls_repeat_forever" => {
                let start = self.here();
                let l = self.loop_body(b.statement("BRANCH"));
                if !b.statement("DO").is_empty() {
                    self.error(b, "statement `DO`: this block's statement is `BRANCH`".into());
                }
                self.emit(Op::Jump(start), at);
                let end = self.here();
                self.close_loop(l, start, end);
            }
            "controls_repeat_ext" | "controls_repeat" => {
                let counter = self.hidden_var();
                if b.kind == "controls_repeat" {
                    let n = self.number_field(b, "TIMES");
                    self.emit(Op::Push(Value::Num(n)), at);
                } else {
                    self.input(b, "TIMES", at);
                }
                self.emit(Op::Store(counter), at);
                let test = self.here();
                self.emit(Op::Load(counter), at);
                self.emit(Op::Push(Value::Num(0.0)), at);
                self.emit(Op::Compare(Cmp::Gt), at);
                let exit = self.here();
                self.emit(Op::JumpUnless(0), at);
                let l = self.loop_body(b.statement("DO"));
                let step = self.here();
                self.emit(Op::Load(counter), at);
                self.emit(Op::Push(Value::Num(1.0)), at);
                self.emit(Op::Arith(Arith::Sub), at);
                self.emit(Op::Store(counter), at);
                self.emit(Op::Jump(test), at);
                let end = self.here();
                self.patch(exit, end);
                self.close_loop(l, step, end);
            }
            "controls_whileUntil" => {
                let test = self.here();
                self.input(b, "BOOL", at);
                let exit = self.here();
                match b.field("MODE") {
                    Some("UNTIL") => self.emit(Op::JumpIf(0), at),
                    Some("WHILE") | None => self.emit(Op::JumpUnless(0), at),
                    Some(other) => {
                        self.error(b, format!("field `MODE` is `{other}`, expected WHILE or UNTIL"));
                        self.emit(Op::JumpUnless(0), at);
                    }
                }
                let l = self.loop_body(b.statement("DO"));
                self.emit(Op::Jump(test), at);
                let end = self.here();
                self.patch(exit, end);
                self.close_loop(l, test, end);
            }
            "controls_for" => {
                let var = self.var(b.field("VAR").unwrap_or(""));
                let (to, step) = (self.hidden_var(), self.hidden_var());
                self.input(b, "FROM", at);
                self.input(b, "TO", at);
                match b.value("BY") {
                    Some(v) => self.value(v),
                    None => self.emit(Op::Push(Value::Num(1.0)), at),
                }
                self.emit(Op::ForInit { var, to, step }, at);
                let test = self.here();
                self.emit(Op::ForTest { var, to, step }, at);
                let exit = self.here();
                self.emit(Op::JumpUnless(0), at);
                let l = self.loop_body(b.statement("DO"));
                let next = self.here();
                self.emit(Op::ForStep { var, step }, at);
                self.emit(Op::Jump(test), at);
                let end = self.here();
                self.patch(exit, end);
                self.close_loop(l, next, end);
            }
            "controls_flow_statements" => {
                let flow = b.field("FLOW").unwrap_or("").to_string();
                let here = self.here();
                match (self.loops.last_mut(), flow.as_str()) {
                    (Some(l), "BREAK") => l.breaks.push(here),
                    (Some(l), "CONTINUE") => l.continues.push(here),
                    (None, _) => {
                        self.error(b, "break/continue outside a loop".into());
                        return;
                    }
                    (Some(_), _) => {
                        self.error(b, format!("field `FLOW` is `{flow}`, expected BREAK or CONTINUE"));
                        return;
                    }
                }
                self.emit(Op::Jump(0), at);
            }
            "controls_if" => {
                let elseifs: usize = b.mutation_attr("elseif").and_then(|v| v.parse().ok()).unwrap_or(0);
                if elseifs > b.values.len() {
                    self.error(
                        b,
                        format!("mutation `elseif` = {elseifs}, but the block has {} conditions", b.values.len()),
                    );
                    return;
                }
                let mut to_end = Vec::new();
                for i in 0..=elseifs {
                    self.input(b, &format!("IF{i}"), at);
                    let skip = self.here();
                    self.emit(Op::JumpUnless(0), at);
                    self.body(b.statement(&format!("DO{i}")));
                    to_end.push(self.here());
                    self.emit(Op::Jump(0), at);
                    let next = self.here();
                    self.patch(skip, next);
                }
                self.body(b.statement("ELSE"));
                let end = self.here();
                for j in to_end {
                    self.patch(j, end);
                }
            }
            "ozobot_if_else_surface_color" => {
                let color = self.color_field(b, "SURFACE_COLOR");
                self.emit(Op::SurfaceColor, at);
                self.emit(Op::Push(Value::Color(color)), at);
                self.emit(Op::Compare(Cmp::Eq), at);
                let skip = self.here();
                self.emit(Op::JumpUnless(0), at);
                self.body(b.statement("BRANCH"));
                let to_end = self.here();
                self.emit(Op::Jump(0), at);
                let other = self.here();
                self.patch(skip, other);
                self.body(b.statement("ELSE_BRANCH"));
                let end = self.here();
                self.patch(to_end, end);
            }
            "procedures_callnoreturn" | "procedures_callreturn" => self.call(b, at, false),
            "procedures_ifreturn" => {
                self.input(b, "CONDITION", at);
                let skip = self.here();
                self.emit(Op::JumpUnless(0), at);
                if b.mutation_attr("value") == Some("1") {
                    self.input(b, "VALUE", at);
                }
                self.emit(Op::Return, at);
                let end = self.here();
                self.patch(skip, end);
            }
            "variables_set" => {
                let var = self.var(b.field("VAR").unwrap_or(""));
                self.input(b, "VALUE", at);
                self.emit(Op::Store(var), at);
            }
            "math_change" => {
                let var = self.var(b.field("VAR").unwrap_or(""));
                self.emit(Op::Load(var), at);
                self.input(b, "DELTA", at);
                self.emit(Op::Arith(Arith::Add), at);
                self.emit(Op::Store(var), at);
            }
            "arrays_declaration" => {
                let array = self.array(b);
                let size = self.number_field(b, "SIZE").max(0.0) as usize;
                self.emit(Op::ArrayDeclare { array, size }, at);
            }
            "arrays_set_element" => {
                let array = self.array(b);
                self.input(b, "INDEX", at);
                self.input(b, "VALUE", at);
                self.emit(Op::ArraySet(array), at);
            }
            "system_set_lf_speed" => {
                self.input(b, "LF_SPEED_MMPS", at);
                self.emit(Op::SetLineFollowSpeed, at);
            }
            "ozobot_go_to_next_intersection" => self.emit(Op::FollowLine, at),
            "ozobot_choose_way_at_intersection" => {
                let d = self.direction_field(b);
                self.emit(Op::ChooseDirection(d), at);
            }
            "ozobot_move_forward_until_line_found" => {
                let speed = self.hidden_var();
                self.input(b, "SPEED_MMPS", at);
                self.emit(Op::Store(speed), at);
                let test = self.here();
                self.emit(Op::LineUnder, at);
                let exit = self.here();
                self.emit(Op::JumpIf(0), at);
                self.emit(Op::Load(speed), at);
                self.emit(Op::MoveStep, at);
                self.emit(Op::Jump(test), at);
                let end = self.here();
                self.patch(exit, end);
            }
            "ozobot_stopMotors" => self.emit(Op::StopMotors, at),
            "system_move" => {
                self.input(b, "DISTANCE_MM", at);
                self.input(b, "SPEED_MMPS", at);
                self.emit(Op::Move, at);
            }
            "system_rotate" => {
                self.input(b, "ANGLE_DEG", at);
                self.input(b, "SPEED_MMPS", at);
                self.emit(Op::Rotate, at);
            }
            "system_delay" => {
                self.input(b, "TIME_DELAY", at);
                self.emit(Op::Delay { units_per_s: 100.0 }, at);
            }
            "ozobot_delay_dropdown" => {
                let s = self.number_field(b, "WAIT_TIME");
                let tenths = self.number_field(b, "WAIT_TIME_DECIMAL");
                self.emit(Op::Push(Value::Num(s)), at);
                self.emit(Op::Push(Value::Num(tenths)), at);
                self.emit(Op::DelaySecondsTenths, at);
            }
            "ozobot_delay_dropdown_simple" => {
                let s = self.number_field(b, "WAIT_TIME");
                self.emit(Op::Push(Value::Num(s)), at);
                self.emit(Op::Delay { units_per_s: 1.0 }, at);
            }
            "system_exit" => self.emit(Op::Exit, at),
            "ozobot_LED_colour_picker" => {
                let rgb = self.rgb_field(b, "COLOUR");
                self.emit(Op::LedColor { lights: 0b11_1111, rgb }, at);
            }
            "system_setledcolor_rgb" => {
                self.emit(Op::Push(Value::Num(1.0)), at);
                self.input(b, "RED", at);
                self.input(b, "GREEN", at);
                self.input(b, "BLUE", at);
                self.emit(Op::Led, at);
            }
            "ozobot_evo_LED_colour_parametric_full" => {
                self.input(b, "LIGHTS", at);
                self.input(b, "RED", at);
                self.input(b, "GREEN", at);
                self.input(b, "BLUE", at);
                self.emit(Op::Led, at);
            }
            "system_turn_off_leds" => self.emit(Op::LedColor { lights: 0b11_1111, rgb: [0, 0, 0] }, at),
            "ozobot_evo_say_colour" | "ozobot_evo_say_number" => {
                self.input(b, "VALUE", at);
                self.emit(Op::Say, at);
            }
            "ozobot_evo_say_direction_with_dropdown" => {
                let text = match b.field("VALUE") {
                    Some("1") => "left",
                    Some("2") => "right",
                    Some("4") => "straight",
                    Some("8") => "back",
                    _ => "direction",
                };
                self.emit(Op::SayText(format!("direction {text}")), at);
            }
            "system_simple_wait_for_button_press" => self.emit(Op::Event(Event::ButtonPressed), at),
            "system_override_button_press" => {
                self.input(b, "BUTTON_OVERRIDDEN", at);
                self.emit(Op::Pop, at);
            }
            kind if is_definition(kind) => self.error(b, "a procedure definition inside another block".into()),
            kind if !is_statement(b) => {
                self.error(b, format!("value block `{kind}` where a statement block is needed"));
            }
            kind => self.unknown(b, kind),
        }
    }

    fn unknown(&mut self, b: &Block, kind: &str) {
        match UNMODELLED.iter().find(|(k, _)| *k == kind) {
            Some((_, what)) => self.error(b, format!("needs {what}, which the twin does not model")),
            None => self.error(b, "unknown block: the twin cannot run it".into()),
        }
    }

    fn color_field(&mut self, b: &Block, name: &str) -> Color {
        match b.field(name).and_then(Color::from_indexed_color) {
            Some(c) => c,
            None => {
                self.error(b, format!("field `{name}` is not one of the colour sensor's eight colours"));
                Color::Black
            }
        }
    }

    fn rgb_field(&mut self, b: &Block, name: &str) -> [u8; 3] {
        let text = b.field(name).unwrap_or("").trim().trim_start_matches('#');
        let parse = |i: usize| text.get(i..i + 2).and_then(|h| u8::from_str_radix(h, 16).ok());
        match (text.len(), parse(0), parse(2), parse(4)) {
            (6, Some(r), Some(g), Some(b2)) => [r, g, b2],
            _ => {
                self.error(b, format!("field `{name}` is not a #rrggbb colour"));
                [0, 0, 0]
            }
        }
    }

    fn value(&mut self, b: &Block) {
        let at = self.block_ref(b);
        match b.kind.as_str() {
            "math_number" => {
                let n = self.number_field(b, "NUM");
                self.emit(Op::Push(Value::Num(n)), at);
            }
            "logic_boolean" => {
                let v = match b.field("BOOL") {
                    Some("TRUE") => true,
                    Some("FALSE") => false,
                    _ => {
                        self.error(b, "field `BOOL` is not TRUE or FALSE".into());
                        false
                    }
                };
                self.emit(Op::Push(Value::Bool(v)), at);
            }
            "ozobot_color_type" => {
                let c = self.color_field(b, "INDEXED_COLOR");
                self.emit(Op::Push(Value::Color(c)), at);
            }
            "system_get_surface_color" => self.emit(Op::SurfaceColor, at),
            "variables_get" => {
                let var = self.var(b.field("VAR").unwrap_or(""));
                self.emit(Op::Load(var), at);
            }
            "math_arithmetic" => {
                let op = match b.field("OP") {
                    Some("ADD") => Arith::Add,
                    Some("MINUS") => Arith::Sub,
                    Some("MULTIPLY") => Arith::Mul,
                    Some("DIVIDE") => Arith::Div,
                    Some("POWER") => Arith::Pow,
                    other => {
                        self.error(b, format!("field `OP` is `{}`, not an arithmetic operator", other.unwrap_or("")));
                        Arith::Add
                    }
                };
                self.input(b, "A", at);
                self.input(b, "B", at);
                self.emit(Op::Arith(op), at);
            }
            "math_random_int" => {
                self.input(b, "FROM", at);
                self.input(b, "TO", at);
                self.emit(Op::RandomInt, at);
            }
            "logic_compare" => {
                let op = match b.field("OP") {
                    Some("EQ") => Cmp::Eq,
                    Some("NEQ") => Cmp::Neq,
                    Some("LT") => Cmp::Lt,
                    Some("LTE") => Cmp::Lte,
                    Some("GT") => Cmp::Gt,
                    Some("GTE") => Cmp::Gte,
                    other => {
                        self.error(b, format!("field `OP` is `{}`, not a comparison", other.unwrap_or("")));
                        Cmp::Eq
                    }
                };
                self.input(b, "A", at);
                self.input(b, "B", at);
                self.emit(Op::Compare(op), at);
            }
            "logic_operation" => {
                let and = match b.field("OP") {
                    Some("AND") => true,
                    Some("OR") => false,
                    other => {
                        self.error(b, format!("field `OP` is `{}`, expected AND or OR", other.unwrap_or("")));
                        true
                    }
                };
                self.input(b, "A", at);
                let jump = self.here();
                self.emit(if and { Op::JumpUnlessKeep(0) } else { Op::JumpIfKeep(0) }, at);
                self.input(b, "B", at);
                let end = self.here();
                self.patch(jump, end);
            }
            "logic_negate" => {
                self.input(b, "BOOL", at);
                self.emit(Op::Not, at);
            }
            "arrays_get_element" => {
                let array = self.array(b);
                self.input(b, "INDEX", at);
                self.emit(Op::ArrayGet(array), at);
            }
            "arrays_get_size" => {
                let array = self.array(b);
                self.emit(Op::ArrayLen(array), at);
            }
            "procedures_callreturn" => self.call(b, at, true),
            "ozobot_evo_led_picker" => {
                let mut mask = 0u8;
                for (bit, name) in ["TOP", "F1", "F2", "F3", "F4", "F5"].into_iter().enumerate() {
                    if b.field(name) == Some("TRUE") {
                        mask |= 1 << bit;
                    }
                }
                self.emit(Op::Push(Value::Num(f64::from(mask))), at);
            }
            crate::blocks::IS_THERE_WAY => {
                let d = self.direction_field(b);
                self.emit(Op::Way(d), at);
            }
            kind => {
                if is_statement(b) && !UNMODELLED.iter().any(|(k, _)| *k == kind) && known_statement(kind) {
                    self.error(b, format!("statement block `{kind}` where a value is needed"));
                } else {
                    self.unknown(b, kind);
                }
                self.emit(Op::Push(Value::Num(0.0)), at);
            }
        }
    }
}

/// The statement blocks [`compile`] runs.
pub const STATEMENT_BLOCKS: [&str; 39] = [
    "controls_repeat_forever",
    "controls_repeat_ext",
    "controls_repeat",
    "controls_whileUntil",
    "controls_for",
    "controls_flow_statements",
    "controls_if",
    "ozobot_if_else_surface_color",
    "procedures_defnoreturn",
    "procedures_defreturn",
    "procedures_callnoreturn",
    "procedures_ifreturn",
    "variables_set",
    "math_change",
    "arrays_declaration",
    "arrays_set_element",
    "system_set_lf_speed",
    "ozobot_go_to_next_intersection",
    "ozobot_choose_way_at_intersection",
    "ozobot_move_forward_until_line_found",
    "ozobot_stopMotors",
    "system_move",
    "system_rotate",
    "system_delay",
    "ozobot_delay_dropdown",
    "ozobot_delay_dropdown_simple",
    "system_exit",
    "ozobot_LED_colour_picker",
    "system_setledcolor_rgb",
    "ozobot_evo_LED_colour_parametric_full",
    "system_turn_off_leds",
    "ozobot_evo_say_colour",
    "ozobot_evo_say_number",
    "ozobot_evo_say_direction_with_dropdown",
    "system_simple_wait_for_button_press",
    "system_override_button_press",
    "procedures_callreturn",
    "arrays_get_element",
    "arrays_get_size",
];

fn known_statement(kind: &str) -> bool {
    STATEMENT_BLOCKS.contains(&kind)
}
