//! Reading an OzoBlockly `.ozocode` file (Blockly XML) into a [`Program`].
//!
//! The XML is parsed with `roxmltree` (no DTDs, so no entity expansion). Every block must be one
//! of the [`crate::model`]; any other is refused with its type and the line and column where it
//! starts, and so are unexpected fields and inputs of a known block, disabled blocks and more than
//! one top-level stack. `x`, `y` and `id` attributes are ignored; `<comment>` and `<data>`
//! children are skipped. A value input may hold a `<shadow>` instead of a `<block>` (a `<block>`
//! wins when both are there).
//!
//! Nothing here panics on any input: `<next>` chains are read with a loop, and the nesting of
//! statement and value inputs is capped at [`MAX_NESTING`].

use std::collections::HashMap;
use std::fmt;

use roxmltree::{Document, Node, ParsingOptions};
use thiserror::Error;

use crate::blocks as b;
use crate::color::Color;
use crate::model::{Branch, ColorSource, CompareOp, Condition, ExitMode, LoopMode, Program, Statement};

/// The deepest nesting of statement and value inputs a file may have.
pub const MAX_NESTING: usize = 64;

/// Why a file was refused, and where.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("line {line}, column {column}: {kind}")]
pub struct ReadError {
    /// 1-based line of the element the problem is in (of the XML error for malformed XML).
    pub line: u32,
    /// 1-based column.
    pub column: u32,
    pub kind: ReadErrorKind,
}

/// What is wrong with a file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ReadErrorKind {
    /// Not well-formed XML (the parser's message).
    Xml(String),
    /// The root element is not `<xml>`.
    NotBlockly { root: String },
    /// A block type outside the program model.
    UnknownBlock { block_type: String },
    /// A block of the model where another kind is needed (a number where a condition goes, ..).
    WrongBlock { block_type: String, expected: &'static str },
    /// A `<block>` with no `type`.
    MissingType,
    /// An element where it does not belong.
    UnexpectedElement { element: String, parent: String },
    /// A field or input a block of this type does not have.
    UnexpectedInput { block_type: String, input: String },
    /// The same field or input twice in one block.
    DuplicateInput { block_type: String, input: String },
    /// A field or input the block needs.
    MissingInput { block_type: String, input: String },
    /// A field value the model does not know (a direction, colour, operator, number, ..).
    BadValue { block_type: String, input: String, value: String, expected: &'static str },
    /// A block marked `disabled="true"`.
    Disabled { block_type: String },
    /// More than one top-level block stack.
    MultipleStacks,
    /// Inputs nested deeper than [`MAX_NESTING`].
    TooDeep,
    /// A block the twin cannot run (unknown, or hardware it does not model), or a block whose
    /// contents make no sense (an empty input, an undefined procedure, ..).
    CannotRun { block_type: String, message: String },
}

impl fmt::Display for ReadErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ReadErrorKind::Xml(message) => write!(f, "not well-formed XML: {message}"),
            ReadErrorKind::NotBlockly { root } => {
                write!(f, "root element is <{root}>, not <xml>: not an .ozocode file")
            }
            ReadErrorKind::UnknownBlock { block_type } => {
                write!(f, "block type `{block_type}` is outside the program model")
            }
            ReadErrorKind::WrongBlock { block_type, expected } => {
                write!(f, "block `{block_type}` found where {expected} is needed")
            }
            ReadErrorKind::MissingType => write!(f, "<block> without a type"),
            ReadErrorKind::UnexpectedElement { element, parent } => write!(f, "unexpected <{element}> in <{parent}>"),
            ReadErrorKind::UnexpectedInput { block_type, input } => {
                write!(f, "block `{block_type}` has no field or input `{input}`")
            }
            ReadErrorKind::DuplicateInput { block_type, input } => {
                write!(f, "block `{block_type}` has `{input}` twice")
            }
            ReadErrorKind::MissingInput { block_type, input } => write!(f, "block `{block_type}` lacks `{input}`"),
            ReadErrorKind::BadValue { block_type, input, value, expected } => {
                write!(f, "block `{block_type}`: `{input}` is `{value}`, expected {expected}")
            }
            ReadErrorKind::Disabled { block_type } => write!(f, "block `{block_type}` is disabled"),
            ReadErrorKind::MultipleStacks => write!(f, "more than one top-level block stack"),
            ReadErrorKind::TooDeep => write!(f, "inputs nested deeper than {MAX_NESTING} levels"),
            ReadErrorKind::CannotRun { block_type, message } => write!(f, "block `{block_type}`: {message}"),
        }
    }
}

/// Reads an `.ozocode` file. An `<xml>` without blocks is the empty program.
///
/// A file of one stack of the statement model ([`crate::model`], what ozomapf writes) gives that
/// [`Program`]; any other file the twin can run (procedures, math, LEDs, several stacks, ..) gives
/// a [`Program::from_workspace`]. A file the twin cannot run is refused with the first block
/// that stops it ([`ReadErrorKind::CannotRun`]), by line and column.
pub fn read_ozocode(text: &str) -> Result<Program, ReadError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    match read_statement_model(text) {
        Ok(program) => Ok(program),
        Err(_) => {
            let ws = crate::workspace_read::read_workspace(text)?;
            match crate::vm::compile(&ws) {
                Ok(_) => Ok(Program::from_workspace(ws)),
                Err(errors) => {
                    let first = &errors[0];
                    Err(ReadError {
                        line: first.line,
                        column: first.column,
                        kind: ReadErrorKind::CannotRun {
                            block_type: first.block_type.clone(),
                            message: first.message.clone(),
                        },
                    })
                }
            }
        }
    }
}

/// Reads a file of one stack of the statement model.
fn read_statement_model(text: &str) -> Result<Program, ReadError> {
    let options = ParsingOptions { allow_dtd: false, ..ParsingOptions::default() };
    let doc = Document::parse_with_options(text, options).map_err(|e| {
        let pos = e.pos();
        ReadError { line: pos.row, column: pos.col, kind: ReadErrorKind::Xml(e.to_string()) }
    })?;
    let reader = Reader { doc: &doc, variable_names: variable_names(&doc) };
    reader.program()
}

/// The `<variables>` declarations: id to name.
fn variable_names(doc: &Document) -> HashMap<String, String> {
    let mut names = HashMap::new();
    for variables in elements(doc.root_element()).filter(|n| n.tag_name().name() == "variables") {
        for variable in elements(variables) {
            if let Some(id) = variable.attribute("id") {
                names.insert(id.to_string(), variable.text().unwrap_or("").to_string());
            }
        }
    }
    names
}

fn elements<'a, 'i>(node: Node<'a, 'i>) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children().filter(|n| n.is_element())
}

/// Children a block may have that carry no meaning for the robot.
const IGNORED_CHILDREN: [&str; 2] = ["comment", "data"];

struct Reader<'a, 'i> {
    doc: &'a Document<'i>,
    variable_names: HashMap<String, String>,
}

/// The named parts of one block.
struct Parts<'a, 'i> {
    node: Node<'a, 'i>,
    block_type: String,
    fields: Vec<(String, Node<'a, 'i>)>,
    values: Vec<(String, Node<'a, 'i>)>,
    statements: Vec<(String, Node<'a, 'i>)>,
    mutation: Option<Node<'a, 'i>>,
    next: Option<Node<'a, 'i>>,
}

impl<'a, 'i> Reader<'a, 'i> {
    fn error(&self, node: Node, kind: ReadErrorKind) -> ReadError {
        let pos = self.doc.text_pos_at(node.range().start);
        ReadError { line: pos.row, column: pos.col, kind }
    }

    fn program(&self) -> Result<Program, ReadError> {
        let root = self.doc.root_element();
        let root_name = root.tag_name().name();
        if root_name != "xml" {
            return Err(self.error(root, ReadErrorKind::NotBlockly { root: root_name.to_string() }));
        }
        let mut stack = None;
        for child in elements(root) {
            match child.tag_name().name() {
                "block" => {
                    if stack.is_some() {
                        return Err(self.error(child, ReadErrorKind::MultipleStacks));
                    }
                    stack = Some(child);
                }
                "variables" | "comment" => {}
                other => {
                    return Err(self.unexpected_element(child, other, "xml"));
                }
            }
        }
        match stack {
            None => Ok(Program::default()),
            Some(first) => Ok(Program::new(self.stack(first, 0)?)),
        }
    }

    fn unexpected_element(&self, node: Node, element: &str, parent: &str) -> ReadError {
        self.error(node, ReadErrorKind::UnexpectedElement { element: element.to_string(), parent: parent.to_string() })
    }

    /// A chain of statement blocks linked by `<next>`, read with a loop.
    fn stack(&self, first: Node<'a, 'i>, depth: usize) -> Result<Vec<Statement>, ReadError> {
        if depth > MAX_NESTING {
            return Err(self.error(first, ReadErrorKind::TooDeep));
        }
        let mut body = Vec::new();
        let mut current = Some(first);
        while let Some(node) = current {
            let name = node.tag_name().name();
            if name != "block" {
                return Err(self.unexpected_element(node, name, "a statement position"));
            }
            let parts = self.parts(node)?;
            current = match parts.next {
                Some(next) => self.single_child(next, "next")?,
                None => None,
            };
            body.push(self.statement(&parts, depth)?);
        }
        Ok(body)
    }

    /// The one element inside `<next>`, `<statement>` or `<value>` (`None` when empty). In a
    /// value input a `<block>` takes precedence over a `<shadow>`.
    fn single_child(&self, node: Node<'a, 'i>, what: &str) -> Result<Option<Node<'a, 'i>>, ReadError> {
        let mut block = None;
        let mut shadow = None;
        for child in elements(node) {
            let name = child.tag_name().name();
            let slot = match name {
                "block" => &mut block,
                "shadow" if what == "value" => &mut shadow,
                _ => return Err(self.unexpected_element(child, name, what)),
            };
            if slot.is_some() {
                return Err(self.unexpected_element(child, name, what));
            }
            *slot = Some(child);
        }
        Ok(block.or(shadow))
    }

    fn parts(&self, node: Node<'a, 'i>) -> Result<Parts<'a, 'i>, ReadError> {
        let Some(block_type) = node.attribute("type") else {
            return Err(self.error(node, ReadErrorKind::MissingType));
        };
        let block_type = block_type.to_string();
        if !is_model_block(&block_type) {
            return Err(self.error(node, ReadErrorKind::UnknownBlock { block_type }));
        }
        if node.attribute("disabled").is_some_and(|d| d.eq_ignore_ascii_case("true")) {
            return Err(self.error(node, ReadErrorKind::Disabled { block_type }));
        }
        let mut parts = Parts {
            node,
            block_type,
            fields: Vec::new(),
            values: Vec::new(),
            statements: Vec::new(),
            mutation: None,
            next: None,
        };
        for child in elements(node) {
            let element = child.tag_name().name();
            let list = match element {
                "field" => &mut parts.fields,
                "value" => &mut parts.values,
                "statement" => &mut parts.statements,
                "mutation" | "next" => {
                    let slot = if element == "mutation" { &mut parts.mutation } else { &mut parts.next };
                    if slot.is_some() {
                        let kind = ReadErrorKind::DuplicateInput {
                            block_type: parts.block_type.clone(),
                            input: format!("<{element}>"),
                        };
                        return Err(self.error(child, kind));
                    }
                    *slot = Some(child);
                    continue;
                }
                e if IGNORED_CHILDREN.contains(&e) => continue,
                e => return Err(self.unexpected_element(child, e, "block")),
            };
            let Some(name) = child.attribute("name") else {
                let kind = ReadErrorKind::MissingInput {
                    block_type: parts.block_type.clone(),
                    input: format!("name of <{element}>"),
                };
                return Err(self.error(child, kind));
            };
            if list.iter().any(|(n, _)| n == name) {
                let kind =
                    ReadErrorKind::DuplicateInput { block_type: parts.block_type.clone(), input: name.to_string() };
                return Err(self.error(child, kind));
            }
            list.push((name.to_string(), child));
        }
        Ok(parts)
    }

    /// Refuses any field, value or statement input not named here.
    fn expect_only(
        &self,
        parts: &Parts,
        fields: &[&str],
        values: &[&str],
        statements: &[&str],
    ) -> Result<(), ReadError> {
        let check = |list: &[(String, Node)], allowed: &[&str]| -> Result<(), ReadError> {
            match list.iter().find(|(name, _)| !allowed.contains(&name.as_str())) {
                None => Ok(()),
                Some((name, node)) => Err(self.error(
                    *node,
                    ReadErrorKind::UnexpectedInput { block_type: parts.block_type.clone(), input: name.clone() },
                )),
            }
        };
        check(&parts.fields, fields)?;
        check(&parts.values, values)?;
        check(&parts.statements, statements)
    }

    fn missing(&self, parts: &Parts, input: &str) -> ReadError {
        self.error(
            parts.node,
            ReadErrorKind::MissingInput { block_type: parts.block_type.clone(), input: input.to_string() },
        )
    }

    fn field_text(&self, parts: &Parts<'a, 'i>, name: &str) -> Result<(Node<'a, 'i>, String), ReadError> {
        match parts.fields.iter().find(|(n, _)| n == name) {
            Some((_, node)) => Ok((*node, node.text().unwrap_or("").to_string())),
            None => Err(self.missing(parts, name)),
        }
    }

    fn bad_value(&self, parts: &Parts, node: Node, input: &str, value: &str, expected: &'static str) -> ReadError {
        let kind = ReadErrorKind::BadValue {
            block_type: parts.block_type.clone(),
            input: input.to_string(),
            value: value.to_string(),
            expected,
        };
        self.error(node, kind)
    }

    /// The body of a statement input; a missing input is an empty body, as Blockly writes it.
    fn body(&self, parts: &Parts<'a, 'i>, name: &str, depth: usize) -> Result<Vec<Statement>, ReadError> {
        match parts.statements.iter().find(|(n, _)| n == name) {
            None => Ok(Vec::new()),
            Some((_, node)) => match self.single_child(*node, "statement")? {
                None => Ok(Vec::new()),
                Some(first) => self.stack(first, depth + 1),
            },
        }
    }

    /// The block plugged into a value input.
    fn value_block(&self, parts: &Parts<'a, 'i>, name: &str, depth: usize) -> Result<Parts<'a, 'i>, ReadError> {
        if depth > MAX_NESTING {
            return Err(self.error(parts.node, ReadErrorKind::TooDeep));
        }
        let Some((_, node)) = parts.values.iter().find(|(n, _)| n == name) else {
            return Err(self.missing(parts, name));
        };
        match self.single_child(*node, "value")? {
            None => Err(self.missing(parts, name)),
            Some(block) => {
                let inner = self.parts(block)?;
                if let Some(next) = inner.next {
                    return Err(self.unexpected_element(next, "next", "a value block"));
                }
                if let Some(mutation) = inner.mutation.filter(|_| is_model_block(&inner.block_type)) {
                    return Err(self.unexpected_element(mutation, "mutation", "a value block"));
                }
                Ok(inner)
            }
        }
    }

    fn number(&self, parts: &Parts<'a, 'i>, name: &str, depth: usize) -> Result<f64, ReadError> {
        let inner = self.value_block(parts, name, depth)?;
        if inner.block_type != b::MATH_NUMBER {
            return Err(self.wrong_or_unknown(&inner, "a number (math_number)"));
        }
        self.expect_only(&inner, &[b::NUM], &[], &[])?;
        let (node, text) = self.field_text(&inner, b::NUM)?;
        match text.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.bad_value(&inner, node, b::NUM, &text, "a finite number")),
        }
    }

    /// `WrongBlock` for a block of the model in the wrong place, `UnknownBlock` otherwise.
    fn wrong_or_unknown(&self, parts: &Parts, expected: &'static str) -> ReadError {
        let kind = if is_model_block(&parts.block_type) {
            ReadErrorKind::WrongBlock { block_type: parts.block_type.clone(), expected }
        } else {
            ReadErrorKind::UnknownBlock { block_type: parts.block_type.clone() }
        };
        self.error(parts.node, kind)
    }

    fn direction_field(&self, parts: &Parts<'a, 'i>) -> Result<crate::model::Direction, ReadError> {
        let (node, text) = self.field_text(parts, b::DIRECTION)?;
        b::direction_from_value(&text)
            .ok_or_else(|| self.bad_value(parts, node, b::DIRECTION, &text, "DIRECTION_FORWARD|LEFT|RIGHT|BACKWARD"))
    }

    fn color_field(&self, parts: &Parts<'a, 'i>) -> Result<Color, ReadError> {
        self.color_field_named(parts, b::INDEXED_COLOR)
    }

    fn color_field_named(&self, parts: &Parts<'a, 'i>, name: &'static str) -> Result<Color, ReadError> {
        let (node, text) = self.field_text(parts, name)?;
        Color::from_indexed_color(&text)
            .ok_or_else(|| self.bad_value(parts, node, name, &text, "one of the eight surface colours"))
    }

    /// The variable named by a `VAR` field: its text, or the declared name of its `id`.
    fn variable_field(&self, parts: &Parts<'a, 'i>) -> Result<String, ReadError> {
        let (node, text) = self.field_text(parts, b::VAR)?;
        if text.is_empty() {
            if let Some(name) = node.attribute("id").and_then(|id| self.variable_names.get(id)) {
                return Ok(name.clone());
            }
        }
        Ok(text)
    }

    /// One statement block. Blocks with statement inputs and the others are read by separate
    /// functions so that the frames on the recursion path stay small.
    fn statement(&self, parts: &Parts<'a, 'i>, depth: usize) -> Result<Statement, ReadError> {
        let t = parts.block_type.as_str();
        if let Some(mutation) = parts.mutation.filter(|_| t != b::IF && is_model_block(t)) {
            return Err(self.unexpected_element(mutation, "mutation", t));
        }
        match t {
            b::REPEAT_FOREVER | b::REPEAT_EXT | b::WHILE_UNTIL | b::IF | b::IF_ELSE_SURFACE_COLOR => {
                self.nesting_statement(parts, depth)
            }
            _ => self.leaf_statement(parts, depth),
        }
    }

    /// The blocks with statement inputs, one function each: in debug builds a function's frame
    /// holds every arm's temporaries, and these frames are on the recursion path.
    fn nesting_statement(&self, parts: &Parts<'a, 'i>, depth: usize) -> Result<Statement, ReadError> {
        match parts.block_type.as_str() {
            b::REPEAT_FOREVER => self.repeat_forever(parts, depth),
            b::REPEAT_EXT => self.repeat(parts, depth),
            b::WHILE_UNTIL => self.while_until(parts, depth),
            b::IF => self.if_block(parts, depth),
            _ => self.if_else_surface_color(parts, depth),
        }
    }

    fn repeat_forever(&self, parts: &Parts<'a, 'i>, depth: usize) -> Result<Statement, ReadError> {
        self.expect_only(parts, &[], &[], &[b::BRANCH])?;
        Ok(Statement::RepeatForever { body: self.body(parts, b::BRANCH, depth)? })
    }

    fn repeat(&self, parts: &Parts<'a, 'i>, depth: usize) -> Result<Statement, ReadError> {
        self.expect_only(parts, &[], &[b::TIMES], &[b::DO])?;
        let times = self.number(parts, b::TIMES, depth + 1)?;
        if times < 0.0 || times.fract() != 0.0 || times > f64::from(u32::MAX) {
            let node = parts.values.iter().find(|(n, _)| n == b::TIMES).map_or(parts.node, |(_, n)| *n);
            return Err(self.bad_value(parts, node, b::TIMES, &times.to_string(), "a whole count"));
        }
        Ok(Statement::Repeat { times: times as u32, body: self.body(parts, b::DO, depth)? })
    }

    fn while_until(&self, parts: &Parts<'a, 'i>, depth: usize) -> Result<Statement, ReadError> {
        self.expect_only(parts, &[b::MODE], &[b::BOOL], &[b::DO])?;
        let (node, text) = self.field_text(parts, b::MODE)?;
        let mode = match text.trim() {
            b::MODE_WHILE => LoopMode::While,
            b::MODE_UNTIL => LoopMode::Until,
            _ => return Err(self.bad_value(parts, node, b::MODE, &text, "WHILE or UNTIL")),
        };
        let condition = self.condition(parts, b::BOOL, depth + 1)?;
        Ok(Statement::While { mode, condition, body: self.body(parts, b::DO, depth)? })
    }

    fn if_else_surface_color(&self, parts: &Parts<'a, 'i>, depth: usize) -> Result<Statement, ReadError> {
        self.expect_only(parts, &[b::SURFACE_COLOR], &[], &[b::BRANCH, b::ELSE_BRANCH])?;
        let color = self.color_field_named(parts, b::SURFACE_COLOR)?;
        let then = self.body(parts, b::BRANCH, depth)?;
        let otherwise = self.body(parts, b::ELSE_BRANCH, depth)?;
        Ok(Statement::IfElseSurfaceColor { color, then, otherwise })
    }

    /// The blocks without statement inputs.
    fn leaf_statement(&self, parts: &Parts<'a, 'i>, depth: usize) -> Result<Statement, ReadError> {
        let statement = match parts.block_type.as_str() {
            b::SET_LF_SPEED => {
                self.expect_only(parts, &[], &[b::LF_SPEED_MMPS], &[])?;
                Statement::SetLineFollowSpeed { speed_mm_s: self.number(parts, b::LF_SPEED_MMPS, depth + 1)? }
            }
            b::GO_TO_NEXT_INTERSECTION => {
                self.expect_only(parts, &[], &[], &[])?;
                Statement::FollowLineToIntersection
            }
            b::CHOOSE_WAY => {
                self.expect_only(parts, &[b::DIRECTION], &[], &[])?;
                Statement::ChooseDirection { direction: self.direction_field(parts)? }
            }
            b::STOP_MOTORS => {
                self.expect_only(parts, &[], &[], &[])?;
                Statement::StopMotors
            }
            b::MOVE => {
                self.expect_only(parts, &[], &[b::DISTANCE_MM, b::SPEED_MMPS], &[])?;
                Statement::Move {
                    distance_mm: self.number(parts, b::DISTANCE_MM, depth + 1)?,
                    speed_mm_s: self.number(parts, b::SPEED_MMPS, depth + 1)?,
                }
            }
            b::ROTATE => {
                self.expect_only(parts, &[], &[b::ANGLE_DEG, b::SPEED_MMPS], &[])?;
                Statement::Rotate {
                    angle_deg: self.number(parts, b::ANGLE_DEG, depth + 1)?,
                    speed_mm_s: self.number(parts, b::SPEED_MMPS, depth + 1)?,
                }
            }
            b::DELAY => {
                self.expect_only(parts, &[], &[b::TIME_DELAY], &[])?;
                Statement::Delay { delay_10ms: self.number(parts, b::TIME_DELAY, depth + 1)? }
            }
            b::VARIABLES_SET => {
                self.expect_only(parts, &[b::VAR], &[b::VALUE], &[])?;
                let variable = self.variable_field(parts)?;
                let inner = self.value_block(parts, b::VALUE, depth + 1)?;
                if inner.block_type != b::GET_SURFACE_COLOR {
                    return Err(self.wrong_or_unknown(&inner, "the surface colour (system_get_surface_color)"));
                }
                self.expect_only(&inner, &[], &[], &[])?;
                Statement::StoreSurfaceColor { variable }
            }
            b::EXIT => {
                self.expect_only(parts, &[b::EXIT_MODE], &[], &[])?;
                let mode = match parts.fields.iter().find(|(n, _)| n == b::EXIT_MODE) {
                    None => ExitMode::PowerDown,
                    Some((_, node)) => {
                        let text = node.text().unwrap_or("");
                        match text.trim() {
                            b::EXIT_POWER_DOWN => ExitMode::PowerDown,
                            _ => return Err(self.bad_value(parts, *node, b::EXIT_MODE, text, b::EXIT_POWER_DOWN)),
                        }
                    }
                };
                Statement::Exit { mode }
            }
            _ => return Err(self.wrong_or_unknown(parts, "a statement block")),
        };
        Ok(statement)
    }

    /// `controls_if` with its `<mutation elseif="N" else="1">`.
    fn if_block(&self, parts: &Parts<'a, 'i>, depth: usize) -> Result<Statement, ReadError> {
        let mut else_ifs: usize = 0;
        let mut has_else = false;
        if let Some(mutation) = parts.mutation {
            if let Some(text) = mutation.attribute(b::MUTATION_ELSEIF) {
                else_ifs = text
                    .trim()
                    .parse::<usize>()
                    .map_err(|_| self.bad_value(parts, mutation, b::MUTATION_ELSEIF, text, "a whole count"))?;
            }
            if let Some(text) = mutation.attribute(b::MUTATION_ELSE) {
                has_else = match text.trim() {
                    "1" | "true" => true,
                    "0" | "false" => false,
                    _ => return Err(self.bad_value(parts, mutation, b::MUTATION_ELSE, text, "0 or 1")),
                };
            }
        }
        // Every input must belong to a branch the mutation declares.
        let branch_index = |name: &str, prefix: &str| -> Option<usize> {
            name.strip_prefix(prefix).filter(|k| k.bytes().all(|c| c.is_ascii_digit())).and_then(|k| k.parse().ok())
        };
        let in_range = |k: Option<usize>| k.is_some_and(|k| k <= else_ifs);
        if let Some((name, node)) = parts.fields.first() {
            let kind = ReadErrorKind::UnexpectedInput { block_type: parts.block_type.clone(), input: name.clone() };
            return Err(self.error(*node, kind));
        }
        for (name, node) in &parts.values {
            if !in_range(branch_index(name, b::IF_PREFIX)) {
                let kind = ReadErrorKind::UnexpectedInput { block_type: parts.block_type.clone(), input: name.clone() };
                return Err(self.error(*node, kind));
            }
        }
        for (name, node) in &parts.statements {
            if name == b::ELSE {
                has_else = true;
            } else if !in_range(branch_index(name, b::DO_PREFIX)) {
                let kind = ReadErrorKind::UnexpectedInput { block_type: parts.block_type.clone(), input: name.clone() };
                return Err(self.error(*node, kind));
            }
        }
        let mut branches = Vec::new();
        for index in 0..=else_ifs {
            let condition = self.condition(parts, &format!("{}{index}", b::IF_PREFIX), depth + 1)?;
            let body = self.body(parts, &format!("{}{index}", b::DO_PREFIX), depth)?;
            branches.push(Branch::new(condition, body));
        }
        let otherwise = if has_else { Some(self.body(parts, b::ELSE, depth)?) } else { None };
        Ok(Statement::If { branches, otherwise })
    }

    fn condition(&self, parts: &Parts<'a, 'i>, name: &str, depth: usize) -> Result<Condition, ReadError> {
        let inner = self.value_block(parts, name, depth)?;
        match inner.block_type.as_str() {
            b::LOGIC_COMPARE => {
                self.expect_only(&inner, &[b::OP], &[b::A, b::B], &[])?;
                let (node, text) = self.field_text(&inner, b::OP)?;
                let op = match text.trim() {
                    b::OP_EQ => CompareOp::Eq,
                    b::OP_NEQ => CompareOp::Neq,
                    _ => return Err(self.bad_value(&inner, node, b::OP, &text, "EQ or NEQ")),
                };
                let a = self.value_block(&inner, b::A, depth + 1)?;
                let b_side = self.value_block(&inner, b::B, depth + 1)?;
                // Either side may hold the colour constant; equality is symmetric.
                let (source, color) = if a.block_type == b::COLOR_TYPE { (b_side, a) } else { (a, b_side) };
                if color.block_type != b::COLOR_TYPE {
                    return Err(self.wrong_or_unknown(&color, "a colour (ozobot_color_type)"));
                }
                self.expect_only(&color, &[b::INDEXED_COLOR], &[], &[])?;
                let color = self.color_field(&color)?;
                let source = match source.block_type.as_str() {
                    b::GET_SURFACE_COLOR => {
                        self.expect_only(&source, &[], &[], &[])?;
                        ColorSource::Sensor
                    }
                    b::VARIABLES_GET => {
                        self.expect_only(&source, &[b::VAR], &[], &[])?;
                        ColorSource::Variable(self.variable_field(&source)?)
                    }
                    _ => {
                        return Err(self.wrong_or_unknown(
                            &source,
                            "the surface colour (system_get_surface_color or a colour variable)",
                        ))
                    }
                };
                Ok(Condition::ColorCompare { source, op, color })
            }
            b::IS_THERE_WAY => {
                self.expect_only(&inner, &[b::DIRECTION], &[], &[])?;
                Ok(Condition::WayAvailable { direction: self.direction_field(&inner)? })
            }
            _ => Err(self.wrong_or_unknown(&inner, "a condition (logic_compare or a way test)")),
        }
    }
}

/// Whether a block type belongs to the model (statement or value block).
fn is_model_block(block_type: &str) -> bool {
    [
        b::REPEAT_FOREVER,
        b::REPEAT_EXT,
        b::WHILE_UNTIL,
        b::IF,
        b::IF_ELSE_SURFACE_COLOR,
        b::SET_LF_SPEED,
        b::GO_TO_NEXT_INTERSECTION,
        b::CHOOSE_WAY,
        b::STOP_MOTORS,
        b::MOVE,
        b::ROTATE,
        b::DELAY,
        b::EXIT,
        b::VARIABLES_SET,
        b::MATH_NUMBER,
        b::COLOR_TYPE,
        b::GET_SURFACE_COLOR,
        b::LOGIC_COMPARE,
        b::VARIABLES_GET,
        b::IS_THERE_WAY,
    ]
    .contains(&block_type)
}
