//! `.ozocode` reading and writing: round trips, files as the editor writes them, refusals with
//! the block type and line.

use ozomapf_program::ozocode_read::MAX_NESTING;
use ozomapf_program::ozocode_write::split_delays;
use ozomapf_program::{
    constant_speed, read_ozocode, reflex, write_ozocode, Branch, Color, ColorSource, CompareOp, Condition, Direction,
    LoopMode, PrimitiveTiming, Program, ReadErrorKind, SequenceBuilder, SpeedTable, Statement,
};

fn round_trip(program: &Program) {
    let text = write_ozocode(program);
    let back = read_ozocode(&text).unwrap_or_else(|e| panic!("own output refused: {e}\n{text}"));
    // Waits longer than 1.27 s come back as the several blocks the file holds.
    let written = Program::new(split_delays(&program.body));
    assert_eq!(back, written, "round trip changed the program:\n{text}");
    assert_eq!(write_ozocode(&back), text, "writing is not deterministic");
}

fn kind_of(text: &str) -> ReadErrorKind {
    read_ozocode(text).expect_err("should be refused").kind
}

#[test]
fn the_shipped_programs_round_trip() {
    round_trip(&reflex(&SpeedTable::default(), None));
    round_trip(&reflex(&SpeedTable::default(), Some(Color::Red)));
    round_trip(&reflex(&SpeedTable::new(vec![(Color::Green, 50.5)], 10.0), Some(Color::Cyan)));
    round_trip(&constant_speed(30.0, None));
    round_trip(&constant_speed(30.0, Some(Color::Red)));
    let t = PrimitiveTiming::TABLE_1;
    round_trip(
        &SequenceBuilder::new()
            .wait_for_surface_color(Color::Red)
            .forward_to_next_intersection(&t)
            .turn_left(&t)
            .turn_right(&t)
            .wait(&t)
            .move_straight(-12.5, 20.0)
            .stop_motors()
            .exit()
            .build(),
    );
    round_trip(&Program::default());
}

#[test]
fn the_reflex_file_uses_the_confirmed_blocks() {
    let text = write_ozocode(&reflex(&SpeedTable::default(), Some(Color::Red)));
    assert!(text.starts_with("<xml xmlns=\"http://www.w3.org/1999/xhtml\"><variables><variable type=\"\" id=\"v1\">color</variable></variables>"));
    for needle in [
        "<block type=\"controls_whileUntil\" id=\"b1\" x=\"20\" y=\"20\"><field name=\"MODE\">WHILE</field>",
        "<field name=\"OP\">NEQ</field><value name=\"A\"><block type=\"system_get_surface_color\"",
        "<field name=\"INDEXED_COLOR\">#ff0000</field>",
        "<block type=\"system_delay\"",
        "<value name=\"TIME_DELAY\"><block type=\"math_number\"",
        "<block type=\"controls_repeat_forever\"",
        "<block type=\"variables_set\"",
        "<mutation elseif=\"2\" else=\"1\"></mutation>",
        "<value name=\"LF_SPEED_MMPS\"><block type=\"math_number\"",
        "<field name=\"NUM\">37</field>",
        "<field name=\"DIRECTION\">DIRECTION_FORWARD</field>",
        "<block type=\"ozobot_stopMotors\"",
        "<block type=\"ozobot_go_to_next_intersection\"",
    ] {
        assert!(text.contains(needle), "missing {needle}\n{text}");
    }
}

/// A file laid out as an editor or a pretty-printer writes it: ids, positions, shadows,
/// whitespace, a comment, an unused variable declaration, the colour on the left of the compare.
const EDITOR_FILE: &str = r##"<xml xmlns="http://www.w3.org/1999/xhtml">
  <variables>
    <variable type="" id="k:9">unused</variable>
  </variables>
  <block type="system_set_lf_speed" id="a(1" x="-604" y="-155">
    <value name="LF_SPEED_MMPS">
      <shadow type="math_number" id="s1"><field name="NUM">10</field></shadow>
      <block type="math_number" id="q2"><field name="NUM">50</field></block>
    </value>
    <next>
      <block type="controls_whileUntil" id="w#3">
        <comment pinned="false" h="80" w="160">wait for the start flash</comment>
        <field name="MODE">UNTIL</field>
        <value name="BOOL">
          <block type="logic_compare" id="c4">
            <field name="OP">EQ</field>
            <value name="A"><block type="ozobot_color_type" id="c5"><field name="INDEXED_COLOR">#FF0000</field></block></value>
            <value name="B"><block type="system_get_surface_color" id="c6"></block></value>
          </block>
        </value>
        <statement name="DO">
          <block type="system_delay" id="d7">
            <value name="TIME_DELAY"><shadow type="math_number" id="d8"><field name="NUM">1</field></shadow></value>
          </block>
        </statement>
        <next>
          <block type="controls_repeat_ext" id="r9">
            <value name="TIMES"><block type="math_number" id="n"><field name="NUM">3</field></block></value>
            <statement name="DO">
              <block type="system_rotate" id="t">
                <value name="ANGLE_DEG"><block type="math_number" id="u"><field name="NUM">-90</field></block></value>
                <value name="SPEED_MMPS"><block type="math_number" id="v"><field name="NUM">15</field></block></value>
              </block>
            </statement>
            <next>
              <block type="system_exit" id="x"><field name="EXIT_MODE">EXIT_POWER_DOWN</field></block>
            </next>
          </block>
        </next>
      </block>
    </next>
  </block>
</xml>
"##;

#[test]
fn a_file_as_the_editor_writes_it_is_read() {
    let program = read_ozocode(EDITOR_FILE).expect("editor file");
    assert_eq!(
        program.body,
        vec![
            Statement::SetLineFollowSpeed { speed_mm_s: 50.0 },
            Statement::While {
                mode: LoopMode::Until,
                condition: Condition::ColorCompare {
                    source: ColorSource::Sensor,
                    op: CompareOp::Eq,
                    color: Color::Red
                },
                body: vec![Statement::Delay { delay_10ms: 1.0 }],
            },
            Statement::Repeat { times: 3, body: vec![Statement::Rotate { angle_deg: -90.0, speed_mm_s: 15.0 }] },
            Statement::Exit { mode: Default::default() },
        ]
    );
}

#[test]
fn if_chains_read_with_and_without_else() {
    let way = |d| Condition::WayAvailable { direction: d };
    let program = Program::new(vec![
        Statement::If {
            branches: vec![
                Branch::new(way(Direction::Left), vec![Statement::ChooseDirection { direction: Direction::Left }]),
                Branch::new(way(Direction::Right), vec![]),
            ],
            otherwise: Some(vec![]),
        },
        Statement::If {
            branches: vec![Branch::new(way(Direction::Backward), vec![Statement::StopMotors])],
            otherwise: None,
        },
        Statement::IfElseSurfaceColor {
            color: Color::Blue,
            then: vec![Statement::SetLineFollowSpeed { speed_mm_s: 23.0 }],
            otherwise: vec![],
        },
    ]);
    round_trip(&program);
}

#[test]
fn a_variable_named_only_by_its_id_takes_the_declared_name() {
    let text = r#"<xml><variables><variable id="v9">c</variable></variables>
<block type="variables_set"><field name="VAR" id="v9"></field><value name="VALUE"><block type="system_get_surface_color"/></value></block></xml>"#;
    assert_eq!(read_ozocode(text).unwrap().body, vec![Statement::StoreSurfaceColor { variable: "c".into() }]);
}

fn cannot_run(text: &str) -> (String, String) {
    match kind_of(text) {
        ReadErrorKind::CannotRun { block_type, message } => (block_type, message),
        other => panic!("refused for another reason: {other}"),
    }
}

#[test]
fn a_block_the_twin_does_not_model_is_named_with_its_line() {
    let text = "<xml xmlns=\"http://www.w3.org/1999/xhtml\">\n<block type=\"ozobot_go_to_next_intersection\">\n<next>\n  <block type=\"ozobot_evo_ircomm_start_message\"></block>\n</next>\n</block>\n</xml>";
    let error = read_ozocode(text).unwrap_err();
    assert_eq!((error.line, error.column), (4, 3));
    let message = error.to_string();
    assert!(
        message.starts_with("line 4, column 3: block `ozobot_evo_ircomm_start_message`: needs IR messages"),
        "{message}"
    );
}

#[test]
fn an_unmodelled_value_block_is_named_too() {
    let text = r#"<xml><block type="system_delay"><value name="TIME_DELAY"><block type="ozobot_evo_read_proximity_sensor"><field name="REGISTER">LF</field></block></value></block></xml>"#;
    let (block, message) = cannot_run(text);
    assert_eq!(block, "ozobot_evo_read_proximity_sensor");
    assert!(message.contains("proximity sensors"), "{message}");
}

#[test]
fn a_file_beyond_the_statement_model_is_read_whole() {
    let text = r#"<xml><block type="procedures_defnoreturn" x="0" y="0"><field name="NAME">go</field><statement name="STACK"><block type="ozobot_go_to_next_intersection"/></statement></block><block type="procedures_callnoreturn"><mutation name="go"></mutation></block></xml>"#;
    let program = read_ozocode(text).unwrap();
    assert!(program.is_foreign() && program.body.is_empty());
    let ws = program.foreign.as_deref().unwrap();
    assert_eq!(ws.stacks.len(), 2);
    // Reading what is written gives the same program.
    assert_eq!(read_ozocode(&write_ozocode(&program)), Ok(program.clone()));
}

#[test]
fn malformed_and_foreign_files_are_refused() {
    assert!(matches!(kind_of(""), ReadErrorKind::Xml(_)));
    assert!(matches!(kind_of("<xml><block type=\"ozobot_stopMotors\"></xml>"), ReadErrorKind::Xml(_)));
    assert_eq!(kind_of("<html/>"), ReadErrorKind::NotBlockly { root: "html".into() });
    let laughs = r#"<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;&lol;">]><xml>&lol2;</xml>"#;
    assert!(matches!(kind_of(laughs), ReadErrorKind::Xml(_)));
    assert_eq!(
        kind_of("<xml><foo/></xml>"),
        ReadErrorKind::UnexpectedElement { element: "foo".into(), parent: "xml".into() }
    );
}

#[test]
fn structural_problems_are_refused() {
    assert_eq!(kind_of("<xml><block/></xml>"), ReadErrorKind::MissingType);
    assert_eq!(
        kind_of("<xml><block type=\"ozobot_stopMotors\" disabled=\"true\"/></xml>"),
        ReadErrorKind::Disabled { block_type: "ozobot_stopMotors".into() }
    );
    assert_eq!(
        cannot_run("<xml><block type=\"system_set_lf_speed\"></block></xml>"),
        ("system_set_lf_speed".into(), "value input `LF_SPEED_MMPS` is empty".into())
    );
    let twice = "<xml><block type=\"ozobot_choose_way_at_intersection\"><field name=\"DIRECTION\">DIRECTION_LEFT</field><field name=\"DIRECTION\">DIRECTION_LEFT</field></block></xml>";
    assert_eq!(
        kind_of(twice),
        ReadErrorKind::DuplicateInput {
            block_type: "ozobot_choose_way_at_intersection".into(),
            input: "DIRECTION".into()
        }
    );
    let unknown = "<xml>\n<block type=\"ozobot_fly\"><icons/></block></xml>";
    let error = read_ozocode(unknown).unwrap_err();
    assert_eq!(error.line, 2);
    assert_eq!(
        error.kind,
        ReadErrorKind::CannotRun {
            block_type: "ozobot_fly".into(),
            message: "unknown block: the twin cannot run it".into()
        }
    );
}

#[test]
fn bad_field_values_are_refused() {
    let number = |n: &str| {
        format!("<xml><block type=\"system_delay\"><value name=\"TIME_DELAY\"><block type=\"math_number\"><field name=\"NUM\">{n}</field></block></value></block></xml>")
    };
    for bad in ["NaN", "inf", "-infinity", "", "1e999", "ten"] {
        assert_eq!(cannot_run(&number(bad)).0, "math_number", "{bad} accepted");
    }
    assert!(read_ozocode(&number(" 2.5 ")).is_ok());
    let direction = "<xml><block type=\"ozobot_choose_way_at_intersection\"><field name=\"DIRECTION\">DIRECTION_UP</field></block></xml>";
    assert_eq!(cannot_run(direction).1, "field `DIRECTION` is not a direction");
    let op = "<xml><block type=\"controls_whileUntil\"><field name=\"MODE\">WHILE</field><value name=\"BOOL\"><block type=\"logic_compare\"><field name=\"OP\">LIKE</field><value name=\"A\"><block type=\"system_get_surface_color\"/></value><value name=\"B\"><block type=\"ozobot_color_type\"><field name=\"INDEXED_COLOR\">#ff0000</field></block></value></block></value></block></xml>";
    assert_eq!(cannot_run(op).0, "logic_compare");
    let color = op.replace("LIKE", "EQ").replace("#ff0000", "#123456");
    assert_eq!(cannot_run(&color).0, "ozobot_color_type");
}

#[test]
fn an_if_mutation_must_match_its_inputs() {
    let way = "<block type=\"logic_boolean\"><field name=\"BOOL\">TRUE</field></block>";
    let missing_branch = format!(
        "<xml><block type=\"controls_if\"><mutation elseif=\"1\"/><value name=\"IF0\">{way}</value></block></xml>"
    );
    assert_eq!(cannot_run(&missing_branch).0, "controls_if");
    let huge = format!("<xml><block type=\"controls_if\"><mutation elseif=\"99999999999\"/><value name=\"IF0\">{way}</value></block></xml>");
    assert!(cannot_run(&huge).1.contains("mutation `elseif`"));
    let no_condition = "<xml><block type=\"controls_if\"></block></xml>";
    assert_eq!(cannot_run(no_condition), ("controls_if".into(), "value input `IF0` is empty".into()));
}

#[test]
fn long_stacks_are_read_and_written_without_recursion() {
    let body: Vec<Statement> = (0..50_000).map(|i| Statement::Delay { delay_10ms: f64::from(i % 7) }).collect();
    round_trip(&Program::new(body));
}

#[test]
fn nesting_deeper_than_the_limit_is_refused() {
    let mut program = Statement::StopMotors;
    for _ in 0..MAX_NESTING + 5 {
        program = Statement::RepeatForever { body: vec![program] };
    }
    let text = write_ozocode(&Program::new(vec![program]));
    assert_eq!(kind_of(&text), ReadErrorKind::TooDeep);

    let mut shallow = Statement::StopMotors;
    for _ in 0..MAX_NESTING / 2 {
        shallow = Statement::RepeatForever { body: vec![shallow] };
    }
    round_trip(&Program::new(vec![shallow]));
}

#[test]
fn reading_at_the_nesting_limit_fits_a_one_mib_thread_stack_even_unoptimised() {
    let mut nested = Statement::StopMotors;
    for _ in 0..MAX_NESTING {
        nested = Statement::While {
            mode: LoopMode::While,
            condition: Condition::WayAvailable { direction: Direction::Forward },
            body: vec![nested],
        };
    }
    let text = write_ozocode(&Program::new(vec![nested]));
    let handle = std::thread::Builder::new()
        .stack_size(1024 * 1024)
        .spawn(move || read_ozocode(&text).map(|p| p.body.len()))
        .expect("thread");
    assert_eq!(handle.join().expect("no stack overflow"), Ok(1));
}
