//! Writing a [`Program`] as an OzoBlockly `.ozocode` file (Blockly XML).
//!
//! The output is what the Ozobot Blockly editor loads: `<xml xmlns="http://www.w3.org/1999/xhtml">`,
//! the `<variables>` the program uses, then one top-level `<block>` stack chained through
//! `<next>`. Block ids are `b1`, `b2`, .. in document order and variable ids `v1`, `v2`, .., so
//! the same program always gives the same bytes. The whole file is one line, as the editor's own
//! export is: long `<next>` chains nest deeply, and indentation would grow with them.
//!
//! Statement sequences are written with a loop, not recursion, so a primitive program of
//! thousands of blocks is fine; only the nesting of loops and ifs recurses.

use crate::blocks as b;
use crate::color::Color;
use crate::model::{ColorSource, CompareOp, Condition, LoopMode, Program, Statement};

/// The `.ozocode` text of a program.
///
/// An [`Statement::If`] with no branch has no Blockly form (every `controls_if` has `IF0`); it is
/// written as a `controls_if` without inputs, which [`crate::read_ozocode`] refuses.
///
/// A delay longer than [`MAX_NUMBER`] units (1.27 s) is written as several `system_delay`
/// blocks of at most 127 units each, as public files build long waits: the editor limits the
/// numbers typed into it to -128..127. A [`Program::foreign`] workspace is written as it is.
pub fn write_ozocode(program: &Program) -> String {
    if let Some(ws) = &program.foreign {
        return crate::workspace_write::write_workspace(ws);
    }
    let program = Program::new(split_delays(&program.body));
    let program = &program;
    let variables = program.variables();
    let mut w = Writer { out: String::new(), next_block_id: 1, variables: &variables };
    w.out.push_str("<xml xmlns=\"");
    w.out.push_str(b::XML_NAMESPACE);
    w.out.push_str("\">");
    if !variables.is_empty() {
        w.out.push_str("<variables>");
        for (index, name) in variables.iter().enumerate() {
            w.out.push_str(&format!("<variable type=\"\" id=\"v{}\">", index + 1));
            w.out.push_str(&escape(name));
            w.out.push_str("</variable>");
        }
        w.out.push_str("</variables>");
    }
    w.stack(&program.body, true);
    w.out.push_str("</xml>\n");
    w.out
}

struct Writer<'v> {
    out: String,
    next_block_id: u32,
    variables: &'v [String],
}

impl Writer<'_> {
    /// A chain of statement blocks linked by `<next>`.
    fn stack(&mut self, body: &[Statement], top_level: bool) {
        for (index, statement) in body.iter().enumerate() {
            if index > 0 {
                self.out.push_str("<next>");
            }
            self.open_block(statement_type(statement), top_level && index == 0);
            self.statement_contents(statement);
        }
        for index in (0..body.len()).rev() {
            self.out.push_str("</block>");
            if index > 0 {
                self.out.push_str("</next>");
            }
        }
    }

    fn open_block(&mut self, block_type: &str, placed: bool) {
        let id = self.next_block_id;
        self.next_block_id += 1;
        self.out.push_str(&format!("<block type=\"{block_type}\" id=\"b{id}\""));
        if placed {
            self.out.push_str(" x=\"20\" y=\"20\"");
        }
        self.out.push('>');
    }

    fn statement_contents(&mut self, statement: &Statement) {
        match statement {
            Statement::RepeatForever { body } => self.statement_input(b::BRANCH, body),
            Statement::Repeat { times, body } => {
                self.number_input(b::TIMES, f64::from(*times));
                self.statement_input(b::DO, body);
            }
            Statement::While { mode, condition, body } => {
                let mode = match mode {
                    LoopMode::While => b::MODE_WHILE,
                    LoopMode::Until => b::MODE_UNTIL,
                };
                self.field(b::MODE, mode);
                self.condition_input(b::BOOL, condition);
                self.statement_input(b::DO, body);
            }
            Statement::If { branches, otherwise } => {
                let else_ifs = branches.len().saturating_sub(1);
                if else_ifs > 0 || otherwise.is_some() {
                    self.out.push_str("<mutation");
                    if else_ifs > 0 {
                        self.out.push_str(&format!(" {}=\"{else_ifs}\"", b::MUTATION_ELSEIF));
                    }
                    if otherwise.is_some() {
                        self.out.push_str(&format!(" {}=\"1\"", b::MUTATION_ELSE));
                    }
                    self.out.push_str("></mutation>");
                }
                for (index, branch) in branches.iter().enumerate() {
                    self.condition_input(&format!("{}{index}", b::IF_PREFIX), &branch.condition);
                    self.statement_input(&format!("{}{index}", b::DO_PREFIX), &branch.body);
                }
                if let Some(otherwise) = otherwise {
                    self.statement_input(b::ELSE, otherwise);
                }
            }
            Statement::IfElseSurfaceColor { color, then, otherwise } => {
                self.field(b::SURFACE_COLOR, color.indexed_color());
                self.statement_input(b::BRANCH, then);
                self.statement_input(b::ELSE_BRANCH, otherwise);
            }
            Statement::SetLineFollowSpeed { speed_mm_s } => self.number_input(b::LF_SPEED_MMPS, *speed_mm_s),
            Statement::FollowLineToIntersection | Statement::StopMotors => {}
            Statement::ChooseDirection { direction } => self.field(b::DIRECTION, b::direction_value(*direction)),
            Statement::Move { distance_mm, speed_mm_s } => {
                self.number_input(b::DISTANCE_MM, *distance_mm);
                self.number_input(b::SPEED_MMPS, *speed_mm_s);
            }
            Statement::Rotate { angle_deg, speed_mm_s } => {
                self.number_input(b::ANGLE_DEG, *angle_deg);
                self.number_input(b::SPEED_MMPS, *speed_mm_s);
            }
            Statement::Delay { delay_10ms } => self.number_input(b::TIME_DELAY, *delay_10ms),
            Statement::StoreSurfaceColor { variable } => {
                self.variable_field(variable);
                self.out.push_str(&format!("<value name=\"{}\">", b::VALUE));
                self.open_block(b::GET_SURFACE_COLOR, false);
                self.out.push_str("</block></value>");
            }
            Statement::Exit { mode } => {
                let mode = match mode {
                    crate::model::ExitMode::PowerDown => b::EXIT_POWER_DOWN,
                };
                self.field(b::EXIT_MODE, mode);
            }
        }
    }

    /// A `<statement>` input; Blockly leaves an empty one out.
    fn statement_input(&mut self, name: &str, body: &[Statement]) {
        if body.is_empty() {
            return;
        }
        self.out.push_str(&format!("<statement name=\"{name}\">"));
        self.stack(body, false);
        self.out.push_str("</statement>");
    }

    fn field(&mut self, name: &str, value: &str) {
        self.out.push_str(&format!("<field name=\"{name}\">{}</field>", escape(value)));
    }

    fn variable_field(&mut self, name: &str) {
        let id = self.variables.iter().position(|v| v == name).map_or(0, |i| i + 1);
        self.out.push_str(&format!(
            "<field name=\"{}\" id=\"v{id}\" variabletype=\"\">{}</field>",
            b::VAR,
            escape(name)
        ));
    }

    fn number_input(&mut self, name: &str, value: f64) {
        self.out.push_str(&format!("<value name=\"{name}\">"));
        self.open_block(b::MATH_NUMBER, false);
        self.field(b::NUM, &format_number(value));
        self.out.push_str("</block></value>");
    }

    fn color_block(&mut self, color: Color) {
        self.open_block(b::COLOR_TYPE, false);
        self.field(b::INDEXED_COLOR, color.indexed_color());
        self.out.push_str("</block>");
    }

    fn condition_input(&mut self, name: &str, condition: &Condition) {
        self.out.push_str(&format!("<value name=\"{name}\">"));
        match condition {
            Condition::ColorCompare { source, op, color } => {
                self.open_block(b::LOGIC_COMPARE, false);
                let op = match op {
                    CompareOp::Eq => b::OP_EQ,
                    CompareOp::Neq => b::OP_NEQ,
                };
                self.field(b::OP, op);
                self.out.push_str(&format!("<value name=\"{}\">", b::A));
                match source {
                    ColorSource::Sensor => self.open_block(b::GET_SURFACE_COLOR, false),
                    ColorSource::Variable(variable) => {
                        self.open_block(b::VARIABLES_GET, false);
                        self.variable_field(variable);
                    }
                }
                self.out.push_str(&format!("</block></value><value name=\"{}\">", b::B));
                self.color_block(*color);
                self.out.push_str("</value></block>");
            }
            Condition::WayAvailable { direction } => {
                self.open_block(b::IS_THERE_WAY, false);
                self.field(b::DIRECTION, b::direction_value(*direction));
                self.out.push_str("</block>");
            }
        }
        self.out.push_str("</value>");
    }
}

fn statement_type(statement: &Statement) -> &'static str {
    match statement {
        Statement::RepeatForever { .. } => b::REPEAT_FOREVER,
        Statement::Repeat { .. } => b::REPEAT_EXT,
        Statement::While { .. } => b::WHILE_UNTIL,
        Statement::If { .. } => b::IF,
        Statement::IfElseSurfaceColor { .. } => b::IF_ELSE_SURFACE_COLOR,
        Statement::SetLineFollowSpeed { .. } => b::SET_LF_SPEED,
        Statement::FollowLineToIntersection => b::GO_TO_NEXT_INTERSECTION,
        Statement::ChooseDirection { .. } => b::CHOOSE_WAY,
        Statement::StopMotors => b::STOP_MOTORS,
        Statement::Move { .. } => b::MOVE,
        Statement::Rotate { .. } => b::ROTATE,
        Statement::Delay { .. } => b::DELAY,
        Statement::StoreSurfaceColor { .. } => b::VARIABLES_SET,
        Statement::Exit { .. } => b::EXIT,
    }
}

/// The largest number the editor accepts in a number block (it adjusts larger ones); the smallest
/// is [`MIN_NUMBER`].
pub const MAX_NUMBER: f64 = 127.0;
/// The smallest number the editor accepts in a number block.
pub const MIN_NUMBER: f64 = -128.0;

/// The most `system_delay` blocks one long delay becomes (81 s). A longer delay stays one block,
/// out of the editor's range (`ozomapf program check` reports it).
pub const MAX_DELAY_BLOCKS: usize = 64;

/// The statements with every delay longer than [`MAX_NUMBER`] units split into several.
pub fn split_delays(body: &[Statement]) -> Vec<Statement> {
    let mut out = Vec::with_capacity(body.len());
    for s in body {
        match s {
            Statement::Delay { delay_10ms }
                if *delay_10ms > MAX_NUMBER && *delay_10ms <= MAX_NUMBER * MAX_DELAY_BLOCKS as f64 =>
            {
                let mut left = *delay_10ms;
                while left > MAX_NUMBER {
                    out.push(Statement::Delay { delay_10ms: MAX_NUMBER });
                    left -= MAX_NUMBER;
                }
                out.push(Statement::Delay { delay_10ms: left });
            }
            Statement::RepeatForever { body } => out.push(Statement::RepeatForever { body: split_delays(body) }),
            Statement::Repeat { times, body } => {
                out.push(Statement::Repeat { times: *times, body: split_delays(body) })
            }
            Statement::While { mode, condition, body } => {
                out.push(Statement::While { mode: *mode, condition: condition.clone(), body: split_delays(body) })
            }
            Statement::If { branches, otherwise } => out.push(Statement::If {
                branches: branches
                    .iter()
                    .map(|br| crate::model::Branch::new(br.condition.clone(), split_delays(&br.body)))
                    .collect(),
                otherwise: otherwise.as_deref().map(split_delays),
            }),
            Statement::IfElseSurfaceColor { color, then, otherwise } => out.push(Statement::IfElseSurfaceColor {
                color: *color,
                then: split_delays(then),
                otherwise: split_delays(otherwise),
            }),
            other => out.push(other.clone()),
        }
    }
    out
}

/// A `math_number` value as Blockly writes it: `37`, `-90`, `0.5` (Rust's shortest form that
/// reads back to the same `f64`).
pub fn format_number(value: f64) -> String {
    format!("{value}")
}

/// XML text and attribute escaping; carriage returns and tabs as character references so that
/// XML's line-end normalisation does not change a variable name.
pub(crate) fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\r' => out.push_str("&#xD;"),
            '\t' => out.push_str("&#x9;"),
            '\n' => out.push_str("&#xA;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_written_without_a_needless_fraction() {
        assert_eq!(format_number(37.0), "37");
        assert_eq!(format_number(-90.0), "-90");
        assert_eq!(format_number(0.5), "0.5");
    }

    #[test]
    fn escaping_covers_markup_characters() {
        assert_eq!(escape("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&apos;");
    }

    #[test]
    fn ids_are_deterministic_and_sequential() {
        let program = Program::new(vec![Statement::StopMotors, Statement::SetLineFollowSpeed { speed_mm_s: 30.0 }]);
        let text = write_ozocode(&program);
        assert_eq!(text, write_ozocode(&program));
        assert!(text.contains("id=\"b1\" x=\"20\" y=\"20\""));
        assert!(text.contains("<block type=\"system_set_lf_speed\" id=\"b2\">"));
        assert!(text.contains("<block type=\"math_number\" id=\"b3\"><field name=\"NUM\">30</field>"));
    }
}
