//! Every block, field, value, statement and mutation ozomapf writes is one the repository's
//! table of public encodings has (`data/public-encodings.tsv`, generated from the pinned public
//! files; `data/facts-encodings.tsv` for the few the facts file lists from other public files),
//! and every file ozomapf writes passes `program check`.

use ozomapf_program::encodings::{known, Known};
use ozomapf_program::workspace::Block;
use ozomapf_program::{
    check_ozocode, constant_speed, read_workspace, reflex, write_ozocode, Branch, Color, ColorSource, CompareOp,
    Condition, Direction, ExitMode, LoopMode, Program, SpeedTable, Statement,
};

/// Every encoding of every block of a written file, with where the table knows it from.
fn encodings(program: &Program) -> Vec<(String, Option<Known>)> {
    let ws = read_workspace(&write_ozocode(program)).expect("own file");
    let mut out = Vec::new();
    ws.walk(&mut |b: &Block| {
        let k = b.kind.as_str();
        out.push((k.to_string(), known(k, "block", "", "")));
        for f in &b.fields {
            out.push((format!("{k} field {}={}", f.name, f.value), known(k, "field", &f.name, &f.value)));
        }
        for (n, _) in &b.values {
            out.push((format!("{k} value {n}"), known(k, "value", n, "")));
        }
        for (n, _) in &b.statements {
            out.push((format!("{k} statement {n}"), known(k, "statement", n, "")));
        }
        if let Some(m) = &b.mutation {
            for (n, _) in &m.attrs {
                out.push((format!("{k} mutation {n}"), known(k, "mutation", n, "")));
            }
        }
    });
    out
}

fn all_pinned(program: &Program) {
    for (what, k) in encodings(program) {
        assert_eq!(k, Some(Known::Pinned), "{what} is not in a pinned public file");
    }
}

fn one(statement: Statement) -> Program {
    Program::new(vec![statement])
}

#[test]
fn each_statement_block_ozomapf_writes_is_in_a_pinned_file() {
    let stop = || vec![Statement::StopMotors];
    let red = |op| Condition::ColorCompare { source: ColorSource::Sensor, op, color: Color::Red };
    for program in [
        one(Statement::RepeatForever { body: stop() }),
        one(Statement::Repeat { times: 3, body: stop() }),
        one(Statement::While { mode: LoopMode::While, condition: red(CompareOp::Neq), body: stop() }),
        one(Statement::If {
            branches: vec![Branch::new(red(CompareOp::Eq), stop()), Branch::new(red(CompareOp::Neq), stop())],
            otherwise: Some(stop()),
        }),
        one(Statement::SetLineFollowSpeed { speed_mm_s: 37.0 }),
        one(Statement::FollowLineToIntersection),
        one(Statement::StopMotors),
        one(Statement::Rotate { angle_deg: 90.0, speed_mm_s: 15.0 }),
        one(Statement::Delay { delay_10ms: 127.0 }),
        one(Statement::StoreSurfaceColor { variable: "color".into() }),
        one(Statement::Exit { mode: ExitMode::PowerDown }),
    ] {
        all_pinned(&program);
        assert_eq!(check_ozocode(&write_ozocode(&program)), Ok(vec![]));
    }
    for d in Direction::ALL {
        all_pinned(&one(Statement::ChooseDirection { direction: d }));
    }
}

#[test]
fn blocks_only_the_facts_file_shows_are_marked_so_and_guesses_are_reported() {
    // Other public files show these; no pinned one does.
    let facts_only = |p: &Program| encodings(p).into_iter().filter(|(_, k)| *k == Some(Known::FactsOnly)).count();
    let mv = one(Statement::Move { distance_mm: 50.0, speed_mm_s: 30.0 });
    assert_eq!(facts_only(&mv), 3);
    let surface = one(Statement::IfElseSurfaceColor {
        color: Color::Red,
        then: vec![Statement::StopMotors],
        otherwise: vec![Statement::FollowLineToIntersection],
    });
    assert_eq!(facts_only(&surface), 4);
    assert_eq!(check_ozocode(&write_ozocode(&surface)), Ok(vec![]));
    // ozomapf's old guess at the way test is in no public file: check names it.
    let way = one(Statement::If {
        branches: vec![Branch::new(Condition::WayAvailable { direction: Direction::Left }, vec![])],
        otherwise: None,
    });
    let found = check_ozocode(&write_ozocode(&way)).unwrap();
    assert!(found.iter().any(|f| f.message.contains("`ozobot_is_there_way` is in no public file")), "{found:?}");
    // A colour no public file shows as a colour value.
    let magenta = one(Statement::While {
        mode: LoopMode::While,
        condition: Condition::ColorCompare { source: ColorSource::Sensor, op: CompareOp::Eq, color: Color::Magenta },
        body: vec![],
    });
    assert_eq!(check_ozocode(&write_ozocode(&magenta)).unwrap().len(), 1);
}

#[test]
fn the_reflex_and_baseline_files_pass_check_and_use_pinned_encodings_but_two_colour_values() {
    for flash in [None, Some(Color::Red)] {
        for program in [
            reflex(&SpeedTable::default(), flash),
            reflex(&SpeedTable::new(vec![(Color::Red, 40.0)], 20.0), flash),
            reflex(&SpeedTable::new(vec![], 25.0), flash),
            constant_speed(30.0, flash),
        ] {
            let text = write_ozocode(&program);
            assert_eq!(check_ozocode(&text), Ok(vec![]), "{text}");
            for (what, k) in encodings(&program) {
                match k {
                    Some(Known::Pinned) => {}
                    Some(Known::FactsOnly) => assert!(
                        what == "ozobot_color_type field INDEXED_COLOR=#000000"
                            || what == "ozobot_color_type field INDEXED_COLOR=#0000ff",
                        "{what}"
                    ),
                    None => panic!("{what} is in no public file"),
                }
            }
        }
    }
}

#[test]
fn long_delays_become_blocks_within_the_editors_range() {
    let text = write_ozocode(&one(Statement::Delay { delay_10ms: 300.0 }));
    assert_eq!(text.matches("type=\"system_delay\"").count(), 3);
    assert_eq!(check_ozocode(&text), Ok(vec![]));
    let forever = write_ozocode(&one(Statement::RepeatForever { body: vec![Statement::StopMotors] }));
    assert!(forever.contains("<statement name=\"BRANCH\">") && !forever.contains("name=\"DO\""), "{forever}");
}
