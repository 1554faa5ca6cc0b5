//! Whole editor files beyond ozomapf's own statement model, in the encoding public files use
//! (the files here are written for these tests, not copied): several stacks, procedures with
//! arguments and return values, variables, arrays, math, logic, every loop form, all delay
//! forms, line navigation, motion, LEDs, speech, the start button and exit; IR refused by name.

use std::collections::VecDeque;

use ozomapf_program::{
    read_ozocode, read_workspace, write_ozocode, write_workspace, Action, Color, Direction, Event, Interpreter,
    ReadErrorKind, Robot,
};

fn num(n: &str) -> String {
    format!(r#"<block type="math_number"><field name="NUM">{n}</field></block>"#)
}
fn var(name: &str) -> String {
    format!(r#"<block type="variables_get"><field name="VAR" variabletype="">{name}</field></block>"#)
}
fn val(name: &str, block: &str) -> String {
    format!(r#"<value name="{name}">{block}</value>"#)
}
fn set(name: &str, value: &str) -> String {
    format!(r#"<block type="variables_set"><field name="VAR" variabletype="">{name}</field>{}"#, val("VALUE", value))
}
fn change(name: &str, by: &str) -> String {
    format!(r#"<block type="math_change"><field name="VAR">{name}</field>{}"#, val("DELTA", &num(by)))
}
fn cmp(op: &str, a: &str, b: &str) -> String {
    format!(r#"<block type="logic_compare"><field name="OP">{op}</field>{}{}</block>"#, val("A", a), val("B", b))
}
fn arith(op: &str, a: &str, b: &str) -> String {
    format!(r#"<block type="math_arithmetic"><field name="OP">{op}</field>{}{}</block>"#, val("A", a), val("B", b))
}
fn statement(name: &str, chain: &[String]) -> String {
    format!(r#"<statement name="{name}">{}</statement>"#, chain_of(chain))
}
/// Statement blocks given open (without their closing tag), chained by `<next>`.
fn chain_of(blocks: &[String]) -> String {
    let mut out = String::new();
    for (i, b) in blocks.iter().enumerate() {
        if i > 0 {
            out.push_str("<next>");
        }
        out.push_str(b);
    }
    for i in (0..blocks.len()).rev() {
        out.push_str("</block>");
        if i > 0 {
            out.push_str("</next>");
        }
    }
    out
}

/// Procedures, math, logic, loops and delays.
fn program_a() -> String {
    let flow = |f: &str| format!(r#"<block type="controls_flow_statements"><field name="FLOW">{f}</field>"#);
    let if_then = |cond: String, body: String| {
        format!(r#"<block type="controls_if">{}{}"#, val("IF0", &cond), statement("DO0", &[body]))
    };
    let main = vec![
        set(
            "n",
            r#"<block type="procedures_callreturn"><mutation name="double"><arg name="x"></arg></mutation><value name="ARG0"><block type="math_number"><field name="NUM">3</field></block></value></block>"#,
        ),
        set("acc", &num("0")),
        format!(
            r#"<block type="controls_for"><field name="VAR">i</field>{}{}{}{}"#,
            val("FROM", &num("1")),
            val("TO", &var("n")),
            val("BY", &num("1")),
            statement(
                "DO",
                &[
                    if_then(cmp("EQ", &var("i"), &num("2")), flow("CONTINUE")),
                    if_then(cmp("EQ", &var("i"), &num("5")), flow("BREAK")),
                    format!(
                        r#"<block type="variables_set"><field name="VAR">acc</field>{}"#,
                        val("VALUE", &arith("ADD", &var("acc"), &var("i")))
                    ),
                ]
            )
        ),
        format!(
            r#"<block type="controls_repeat_ext">{}{}"#,
            val("TIMES", &num("2")),
            statement("DO", &[format!(r#"<block type="system_delay">{}"#, val("TIME_DELAY", &var("acc")))])
        ),
        format!(
            r#"<block type="controls_whileUntil"><field name="MODE">WHILE</field>{}{}"#,
            val("BOOL", &format!(r#"<block type="logic_negate">{}</block>"#, val("BOOL", &cmp("LT", &var("acc"), &num("3"))))),
            statement(
                "DO",
                &[
                    change("acc", "-3"),
                    format!(r#"<block type="system_rotate">{}{}"#, val("ANGLE_DEG", &var("acc")), val("SPEED_MMPS", &num("10"))),
                ]
            )
        ),
        format!(
            r#"<block type="controls_whileUntil"><field name="MODE">UNTIL</field>{}{}"#,
            val("BOOL", &cmp("EQ", &var("acc"), &num("4"))),
            statement("DO", &[change("acc", "1")])
        ),
        format!(
            r#"<block type="controls_if"><mutation elseif="1" else="1"></mutation>{}{}{}{}{}"#,
            val("IF0", &cmp("EQ", &var("acc"), &num("1"))),
            statement("DO0", &[r#"<block type="ozobot_stopMotors">"#.to_string()]),
            val(
                "IF1",
                &format!(
                    r#"<block type="logic_operation"><field name="OP">AND</field>{}{}</block>"#,
                    val("A", &cmp("EQ", &var("acc"), &num("4"))),
                    val("B", r#"<block type="logic_boolean"><field name="BOOL">TRUE</field></block>"#)
                )
            ),
            statement(
                "DO1",
                &[format!(r#"<block type="system_move">{}{}"#, val("DISTANCE_MM", &var("acc")), val("SPEED_MMPS", &num("20")))]
            ),
            statement("ELSE", &[r#"<block type="ozobot_stopMotors">"#.to_string()]),
        ),
        r#"<block type="procedures_callnoreturn"><mutation name="go"></mutation>"#.to_string(),
        r#"<block type="ozobot_delay_dropdown"><field name="WAIT_TIME">1</field><field name="WAIT_TIME_DECIMAL">5</field>"#
            .to_string(),
        r#"<block type="ozobot_delay_dropdown_simple"><field name="WAIT_TIME">2</field>"#.to_string(),
        r#"<block type="system_exit"><field name="EXIT_MODE">EXIT_POWER_DOWN</field>"#.to_string(),
    ];
    let double = format!(
        r#"<block type="procedures_defreturn" x="300" y="0"><mutation><arg name="x"></arg></mutation><field name="NAME">double</field><comment pinned="false">doubles</comment>{}</block>"#,
        val("RETURN", &arith("MULTIPLY", &var("x"), &num("2")))
    );
    let go = format!(
        r#"<block type="procedures_defnoreturn" x="300" y="200"><field name="NAME">go</field>{}</block>"#,
        statement(
            "STACK",
            &[
                r#"<block type="ozobot_choose_way_at_intersection"><field name="DIRECTION">DIRECTION_LEFT</field>"#
                    .to_string(),
                r#"<block type="ozobot_go_to_next_intersection">"#.to_string(),
            ]
        )
    );
    let main_xml = chain_of(&main);
    format!(r#"<xml xmlns="http://www.w3.org/1999/xhtml">{double}{main_xml}{go}</xml>"#)
}

/// Arrays, random numbers, the button, LEDs, speech, colours and a forever loop.
fn program_b() -> String {
    let body = vec![
        r#"<block type="arrays_declaration"><field name="NAME">a</field><field name="SIZE">3</field>"#.to_string(),
        r#"<block type="system_simple_wait_for_button_press">"#.to_string(),
        format!(
            r#"<block type="arrays_set_element"><field name="NAME">a</field>{}{}"#,
            val("INDEX", &num("0")),
            val(
                "VALUE",
                &format!(r#"<block type="math_random_int">{}{}</block>"#, val("FROM", &num("1")), val("TO", &num("1")))
            )
        ),
        format!(
            r#"<block type="arrays_set_element"><field name="NAME">a</field>{}{}"#,
            val("INDEX", &num("2")),
            val("VALUE", r#"<block type="arrays_get_size"><field name="NAME">a</field></block>"#)
        ),
        r##"<block type="ozobot_LED_colour_picker"><field name="COLOUR">#ff0000</field>"##.to_string(),
        format!(
            r#"<block type="ozobot_evo_say_number">{}"#,
            val(
                "VALUE",
                &format!(
                    r#"<block type="arrays_get_element"><field name="NAME">a</field>{}</block>"#,
                    val("INDEX", &num("2"))
                )
            )
        ),
        set("c", r#"<block type="system_get_surface_color"></block>"#),
        format!(r#"<block type="ozobot_evo_say_colour">{}"#, val("VALUE", &var("c"))),
        format!(
            r#"<block type="controls_repeat_forever">{}"#,
            statement(
                "BRANCH",
                &[
                    format!(r#"<block type="ozobot_move_forward_until_line_found">{}"#, val("SPEED_MMPS", &num("15"))),
                    format!(r#"<block type="system_set_lf_speed">{}"#, val("LF_SPEED_MMPS", &num("30"))),
                    r#"<block type="ozobot_go_to_next_intersection">"#.to_string(),
                ]
            )
        ),
    ];
    format!("\u{feff}<xml>{}</xml>", chain_of(&body))
}

#[derive(Default)]
struct Bot {
    line_under: VecDeque<bool>,
    speeds: Vec<f64>,
    directions: Vec<Direction>,
}

impl Robot for Bot {
    fn surface_color(&mut self) -> Color {
        Color::Red
    }
    fn way_available(&mut self, _: Direction) -> bool {
        true
    }
    fn set_line_follow_speed(&mut self, speed_mm_s: f64) {
        self.speeds.push(speed_mm_s);
    }
    fn choose_direction(&mut self, d: Direction) {
        self.directions.push(d);
    }
    fn line_under(&mut self) -> bool {
        self.line_under.pop_front().unwrap_or(true)
    }
}

fn run(text: &str, bot: &mut Bot, n: usize) -> (Vec<Action>, Vec<Event>, Vec<String>) {
    let program = read_ozocode(text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    assert!(program.is_foreign());
    let mut it = Interpreter::new(&program);
    let (mut actions, mut events, mut blocks) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..n {
        let a = it.step(bot);
        events.extend(it.take_events().into_iter().map(|(_, e)| e));
        blocks.push(it.last_block().map_or(String::new(), |b| b.kind.clone()));
        let end = a.is_final();
        actions.push(a);
        if end {
            break;
        }
    }
    (actions, events, blocks)
}

#[test]
fn procedures_math_logic_loops_and_delays_run_as_blockly_runs_them() {
    let mut bot = Bot::default();
    let (actions, _, blocks) = run(&program_a(), &mut bot, 20);
    // n = double(3) = 6; for i in 1..6 skipping 2, stopping at 5: acc = 1 + 3 + 4 = 8.
    assert_eq!(
        actions,
        vec![
            Action::Delay { t_s: 0.08 },
            Action::Delay { t_s: 0.08 },
            Action::Rotate { angle_deg: 5.0, speed_mm_s: 10.0 },
            Action::Rotate { angle_deg: 2.0, speed_mm_s: 10.0 },
            Action::Move { distance_mm: 4.0, speed_mm_s: 20.0 },
            Action::FollowLineToIntersection,
            Action::Delay { t_s: 1.5 },
            Action::Delay { t_s: 2.0 },
            Action::Exit,
        ]
    );
    assert_eq!(bot.directions, vec![Direction::Left]);
    assert_eq!(blocks[5], "ozobot_go_to_next_intersection");
    assert_eq!(blocks[6], "ozobot_delay_dropdown");
    assert_eq!(blocks[8], "system_exit");
}

#[test]
fn arrays_lights_speech_and_the_button_are_kept_in_the_trace() {
    let mut bot = Bot { line_under: [false, true].into_iter().collect(), ..Bot::default() };
    let (actions, events, blocks) = run(&program_b(), &mut bot, 3);
    assert_eq!(
        events,
        vec![
            Event::ButtonPressed,
            Event::Led { lights: 0b11_1111, rgb: [255, 0, 0] },
            Event::Say("3".into()),
            Event::Say("red".into()),
        ]
    );
    assert_eq!(
        actions,
        vec![
            Action::Move { distance_mm: 2.0, speed_mm_s: 15.0 },
            Action::FollowLineToIntersection,
            Action::FollowLineToIntersection
        ]
    );
    assert_eq!(blocks[0], "ozobot_move_forward_until_line_found");
    assert_eq!(bot.speeds, vec![30.0, 30.0]);
}

#[test]
fn reading_writing_and_reading_again_gives_the_same_program() {
    for text in [program_a(), program_b()] {
        let ws = read_workspace(&text).unwrap();
        let written = write_workspace(&ws);
        assert_eq!(read_workspace(&written), Ok(ws));
        let program = read_ozocode(&text).unwrap();
        assert_eq!(read_ozocode(&write_ozocode(&program)), Ok(program));
    }
}

#[test]
fn ir_blocks_are_refused_by_name_line_and_column() {
    let text = "<xml>\n<block type=\"system_simple_wait_for_message_received\"></block></xml>";
    let e = read_ozocode(text).unwrap_err();
    assert_eq!((e.line, e.column), (2, 1));
    let ReadErrorKind::CannotRun { block_type, message } = e.kind else { panic!("{e}") };
    assert_eq!(block_type, "system_simple_wait_for_message_received");
    assert_eq!(message, "needs IR messages, which the twin does not model");
}
