//! Properties: model -> XML -> model is the identity; no input makes the reader or the
//! interpreter panic.

use proptest::prelude::*;

use ozomapf_program::ozocode_write::split_delays;
use ozomapf_program::{
    read_ozocode, reflex, write_ozocode, Action, Branch, Color, ColorSource, CompareOp, Condition, Direction, ExitMode,
    Interpreter, LoopMode, Program, Robot, SpeedTable, Statement,
};

fn number() -> impl Strategy<Value = f64> {
    prop_oneof![(-400i32..400).prop_map(f64::from), any::<f64>().prop_filter("finite", |v| v.is_finite()),]
}

fn color() -> impl Strategy<Value = Color> {
    proptest::sample::select(Color::ALL.to_vec())
}

fn direction() -> impl Strategy<Value = Direction> {
    proptest::sample::select(Direction::ALL.to_vec())
}

fn variable() -> impl Strategy<Value = String> {
    "[a-z][a-z0-9_ &<>\"']{0,6}"
}

fn condition() -> impl Strategy<Value = Condition> {
    let source = prop_oneof![Just(ColorSource::Sensor), variable().prop_map(ColorSource::Variable)];
    let op = prop_oneof![Just(CompareOp::Eq), Just(CompareOp::Neq)];
    prop_oneof![
        (source, op, color()).prop_map(|(source, op, color)| Condition::ColorCompare { source, op, color }),
        direction().prop_map(|direction| Condition::WayAvailable { direction }),
    ]
}

fn leaf() -> impl Strategy<Value = Statement> {
    prop_oneof![
        number().prop_map(|speed_mm_s| Statement::SetLineFollowSpeed { speed_mm_s }),
        Just(Statement::FollowLineToIntersection),
        direction().prop_map(|direction| Statement::ChooseDirection { direction }),
        Just(Statement::StopMotors),
        (number(), number()).prop_map(|(distance_mm, speed_mm_s)| Statement::Move { distance_mm, speed_mm_s }),
        (number(), number()).prop_map(|(angle_deg, speed_mm_s)| Statement::Rotate { angle_deg, speed_mm_s }),
        number().prop_map(|delay_10ms| Statement::Delay { delay_10ms }),
        variable().prop_map(|variable| Statement::StoreSurfaceColor { variable }),
        Just(Statement::Exit { mode: ExitMode::PowerDown }),
    ]
}

fn statement() -> impl Strategy<Value = Statement> {
    leaf().prop_recursive(4, 48, 6, |inner| {
        let body = || prop::collection::vec(inner.clone(), 0..4);
        prop_oneof![
            body().prop_map(|body| Statement::RepeatForever { body }),
            (any::<u32>(), body()).prop_map(|(times, body)| Statement::Repeat { times, body }),
            (prop_oneof![Just(LoopMode::While), Just(LoopMode::Until)], condition(), body())
                .prop_map(|(mode, condition, body)| Statement::While { mode, condition, body }),
            (
                prop::collection::vec((condition(), body()).prop_map(|(c, b)| Branch::new(c, b)), 1..4),
                prop::option::of(body())
            )
                .prop_map(|(branches, otherwise)| Statement::If { branches, otherwise }),
            (color(), body(), body()).prop_map(|(color, then, otherwise)| Statement::IfElseSurfaceColor {
                color,
                then,
                otherwise
            }),
        ]
    })
}

fn program() -> impl Strategy<Value = Program> {
    prop::collection::vec(statement(), 0..6).prop_map(Program::new)
}

/// A robot whose answers come from a seed.
struct SeededRobot {
    state: u64,
}

impl SeededRobot {
    fn next(&mut self) -> u64 {
        self.state = self.state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        self.state >> 33
    }
}

impl Robot for SeededRobot {
    fn surface_color(&mut self) -> Color {
        Color::ALL[(self.next() % 8) as usize]
    }
    fn way_available(&mut self, _direction: Direction) -> bool {
        self.next() & 1 == 0
    }
    fn set_line_follow_speed(&mut self, _speed_mm_s: f64) {}
    fn choose_direction(&mut self, _direction: Direction) {}
}

/// Pieces of Blockly XML to splice into a valid file.
const SNIPPETS: &[&str] = &[
    "<",
    ">",
    "</block>",
    "<block type=\"math_number\">",
    "<next>",
    "</next>",
    "<statement name=\"DO\">",
    "<value name=\"IF1\">",
    "<mutation elseif=\"7\"/>",
    "<field name=\"NUM\">x</field>",
    "&amp;",
    "&bogus;",
    "\"",
    "<![CDATA[",
    "<!DOCTYPE x>",
    "\u{0}",
    "é",
];

#[derive(Debug, Clone)]
enum Edit {
    Delete { at: usize, len: usize },
    Insert { at: usize, snippet: usize },
    Duplicate { at: usize, len: usize },
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 1usize..40).prop_map(|(at, len)| Edit::Delete { at, len }),
        (any::<usize>(), 0..SNIPPETS.len()).prop_map(|(at, snippet)| Edit::Insert { at, snippet }),
        (any::<usize>(), 1usize..80).prop_map(|(at, len)| Edit::Duplicate { at, len }),
    ]
}

/// Applies an edit at a character boundary.
fn apply(text: &str, edit: &Edit) -> String {
    let chars: Vec<char> = text.chars().collect();
    let n = chars.len().max(1);
    let mut out: Vec<char> = chars.clone();
    match *edit {
        Edit::Delete { at, len } => {
            let at = at % n;
            let end = (at + len).min(chars.len());
            out.drain(at.min(chars.len())..end);
        }
        Edit::Insert { at, snippet } => {
            let at = (at % n).min(chars.len());
            for (k, c) in SNIPPETS[snippet].chars().enumerate() {
                out.insert(at + k, c);
            }
        }
        Edit::Duplicate { at, len } => {
            let at = (at % n).min(chars.len());
            let end = (at + len).min(chars.len());
            let piece: Vec<char> = chars[at..end].to_vec();
            for (k, c) in piece.into_iter().enumerate() {
                out.insert(end + k, c);
            }
        }
    }
    out.into_iter().collect()
}

proptest! {
    #[test]
    fn model_to_xml_to_model_is_the_identity(program in program()) {
        // Long delays are written as several blocks of at most 127 units.
        let text = write_ozocode(&program);
        let back = read_ozocode(&text);
        let expected = Program::new(split_delays(&program.body));
        prop_assert_eq!(back.as_ref(), Ok(&expected), "{}", text);
    }

    #[test]
    fn any_text_is_read_or_refused_without_panicking(text in "\\PC{0,200}") {
        let _ = read_ozocode(&text);
        let _ = read_ozocode(&format!("<xml>{text}</xml>"));
    }

    #[test]
    fn mutated_files_are_read_or_refused_and_what_is_read_is_stable(
        program in program(),
        edits in prop::collection::vec(edit(), 1..4),
    ) {
        let mut texts = vec![write_ozocode(&reflex(&SpeedTable::default(), Some(Color::Red))), write_ozocode(&program)];
        for text in &mut texts {
            for e in &edits {
                *text = apply(text, e);
            }
            if let Ok(read) = read_ozocode(text) {
                let again = read_ozocode(&write_ozocode(&read));
                prop_assert_eq!(again.as_ref(), Ok(&read));
            }
        }
    }

    #[test]
    fn the_interpreter_never_panics_and_each_step_returns(program in program(), seed in any::<u64>()) {
        let mut robot = SeededRobot { state: seed };
        let mut interpreter = Interpreter::new(&program);
        for _ in 0..60 {
            let action = interpreter.step(&mut robot);
            if action.is_final() {
                prop_assert_eq!(interpreter.step(&mut robot), action);
                break;
            }
            let timed = matches!(
                action,
                Action::FollowLineToIntersection | Action::StopMotors | Action::Move { .. }
                    | Action::Rotate { .. } | Action::Delay { .. }
            );
            prop_assert!(timed);
        }
    }
}
