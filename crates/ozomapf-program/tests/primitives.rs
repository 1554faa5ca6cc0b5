//! Per-robot primitive programs: exported `.ozocode` files are well-formed Blockly XML with the
//! right block types and values; read back through the program model and replayed in the
//! interpreter with a mock robot on a grid, they reproduce the plan's moves in order and its
//! timing (each action `action_s`, all robots in step).

use ozomapf_core::formats::builtin;
use ozomapf_core::rotation::{turn_left, turn_right, validate_rotations, RotAction};
use ozomapf_core::{Cell, Dir, Instance, Plan, Semantics};
use ozomapf_program::ozocode_write::split_delays;
use ozomapf_program::primitives::{program_for, PrimitiveError};
use ozomapf_program::{
    check_ozocode, primitive_programs, read_ozocode, write_ozocode, Action, Color, Direction, Interpreter,
    PrimitiveProfile, Program, Robot, StartSignal,
};
use ozomapf_solve::rotation::{solve_rotations, StartHeadings};
use ozomapf_solve::{SolveOptions, SolveOutcome};
use std::f64::consts::PI;
use std::time::Duration;

/// A robot on a grid of lines: it knows its tile and heading, and how long each action takes
/// at the speeds it is given (line following `tile_mm`, a turn `pi/4 * track` of wheel travel).
struct GridRobot {
    cell: Cell,
    heading: Dir,
    lf_speed_mm_s: f64,
    direction: Direction,
    surface: Color,
}

impl Robot for GridRobot {
    fn surface_color(&mut self) -> Color {
        self.surface
    }
    fn way_available(&mut self, d: Direction) -> bool {
        d == Direction::Forward
    }
    fn set_line_follow_speed(&mut self, speed_mm_s: f64) {
        self.lf_speed_mm_s = speed_mm_s;
    }
    fn choose_direction(&mut self, d: Direction) {
        self.direction = d;
    }
}

/// Replays a program; returns (time, cell, heading) after every action that takes time, and
/// the time the start signal ended.
fn replay(
    program: &ozomapf_program::Program,
    start: (Cell, Dir),
    p: &PrimitiveProfile,
) -> (f64, Vec<(f64, Cell, Dir)>) {
    let mut robot = GridRobot {
        cell: start.0,
        heading: start.1,
        lf_speed_mm_s: 30.0,
        direction: Direction::Forward,
        surface: Color::Red,
    };
    let mut it = Interpreter::new(program);
    let mut t = 0.0;
    let mut poses = Vec::new();
    let rounded = |x: f64| (x * 100.0).round() / 100.0;
    // A wait longer than 1.27 s is several delay blocks: the delays of one action are summed
    // until its padding (or wait, or countdown) is complete.
    let mut countdown = match p.start {
        StartSignal::Countdown { countdown_s } => Some(rounded(countdown_s)),
        _ => None,
    };
    let mut owed: Option<f64> = countdown;
    let mut started_at = if countdown.is_some() { None } else { Some(0.0) };
    loop {
        let action = it.step(&mut robot);
        match action {
            Action::FollowLineToIntersection => {
                assert_eq!(robot.direction, Direction::Forward);
                assert_eq!(robot.lf_speed_mm_s, p.timing.move_speed_mm_s);
                robot.cell = robot.cell.step(robot.heading);
                t += p.tile_mm / robot.lf_speed_mm_s;
                owed = Some(rounded(p.timing.move_wait_s));
            }
            Action::Rotate { angle_deg, speed_mm_s } => {
                assert_eq!(angle_deg.abs(), 90.0);
                robot.heading = if angle_deg > 0.0 { turn_left(robot.heading) } else { turn_right(robot.heading) };
                t += (angle_deg.abs() / 360.0) * PI * p.wheel_track_mm / speed_mm_s;
                owed = Some(rounded(p.timing.rotate_wait_s));
            }
            Action::Delay { t_s } => {
                t += t_s;
                let rest = owed.get_or_insert(rounded(p.timing.wait_s));
                *rest -= t_s;
                if *rest <= 1e-9 {
                    owed = None;
                    if countdown.take().is_some() {
                        started_at = Some(t);
                    } else {
                        poses.push((t, robot.cell, robot.heading));
                    }
                }
            }
            Action::Finished => break,
            other => panic!("unexpected action {other:?}"),
        }
    }
    (started_at.unwrap_or(0.0), poses)
}

fn solved(name: &str, semantics: Semantics) -> (Instance, Plan) {
    let inst = builtin(name).unwrap();
    let opts = SolveOptions { semantics, time_limit: Some(Duration::from_secs(20)), seed: 0 };
    match solve_rotations(&inst, &opts, &StartHeadings::Free) {
        SolveOutcome::Solved { plan, .. } => {
            validate_rotations(&inst, &plan, semantics).unwrap();
            (inst, plan)
        }
        other => panic!("{name}: {other:?}"),
    }
}

/// The (tile, heading) of path k at each step, with the plan's own headings.
fn states(plan: &Plan, k: usize) -> Vec<(Cell, Dir)> {
    let h = &plan.headings.as_ref().unwrap()[k];
    plan.paths[k].cells.iter().copied().zip(h.iter().copied()).collect()
}

#[test]
fn replays_reproduce_the_plans_moves_and_timing() {
    for (name, semantics) in [
        ("ordering", Semantics::M2u),
        ("3x3_2a", Semantics::Standard),
        ("6x3_2a", Semantics::M2u),
        ("5x5_4a_path_cross", Semantics::Standard),
    ] {
        let (inst, plan) = solved(name, semantics);
        for profile in [
            PrimitiveProfile::default().padded().unwrap(),
            PrimitiveProfile { start: StartSignal::Countdown { countdown_s: 3.0 }, ..PrimitiveProfile::default() }
                .padded()
                .unwrap(),
        ] {
            let programs = primitive_programs(&inst, &plan, &profile).unwrap();
            assert_eq!(programs.len(), inst.agents.len());
            for (k, ap) in programs.iter().enumerate() {
                assert_eq!(ap.name, inst.agents[k].name);
                let file = write_ozocode(&ap.program);
                assert_eq!(check_ozocode(&file), Ok(vec![]), "{name}/{}: program check", ap.name);
                let back = read_ozocode(&file).unwrap();
                // The file holds waits longer than 1.27 s as several delay blocks.
                let written = Program::new(split_delays(&ap.program.body));
                assert_eq!(back, written, "{name}/{}: the file does not read back", ap.name);
                let st = states(&plan, k);
                assert_eq!((ap.start, ap.heading), st[0]);
                let (t0, poses) = replay(&back, st[0], &profile);
                assert_eq!(poses.len(), st.len() - 1, "{name}/{}: one timed action per plan step", ap.name);
                for (step, (t, cell, heading)) in poses.iter().enumerate() {
                    assert_eq!((*cell, *heading), st[step + 1], "{name}/{} at step {}", ap.name, step + 1);
                    let planned = t0 + (step + 1) as f64 * profile.action_s;
                    // Padding waits are rounded to 10 ms: at most 5 ms per action.
                    assert!(
                        (t - planned).abs() <= 0.005 * (step + 1) as f64 + 1e-9,
                        "{name}/{} step {}: at {t:.3} s, planned {planned:.3} s",
                        ap.name,
                        step + 1
                    );
                }
                if let StartSignal::Countdown { countdown_s } = profile.start {
                    assert_eq!(t0, countdown_s);
                }
            }
        }
    }
}

#[test]
fn table_1_programs_have_the_papers_blocks_and_values() {
    let (inst, plan) = solved("ordering", Semantics::M2u);
    let programs = primitive_programs(&inst, &plan, &PrimitiveProfile::default()).unwrap();
    for ap in &programs {
        let file = write_ozocode(&ap.program);
        let doc = roxmltree::Document::parse(&file).expect("well-formed XML");
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "xml");
        assert_eq!(root.tag_name().namespace(), Some("http://www.w3.org/1999/xhtml"));
        // The top-level chain of statement blocks, in order.
        let mut chain = Vec::new();
        let mut block = root.children().find(|n| n.has_tag_name("block"));
        while let Some(b) = block {
            chain.push(b);
            block = b
                .children()
                .find(|n| n.has_tag_name("next"))
                .and_then(|n| n.children().find(|c| c.has_tag_name("block")));
        }
        let types: Vec<&str> = chain.iter().map(|b| b.attribute("type").unwrap()).collect();
        assert_eq!(types[0], "controls_whileUntil", "{}: the start flash wait comes first", ap.name);
        let number = |b: &roxmltree::Node, input: &str| -> f64 {
            let v = b.children().find(|n| n.has_tag_name("value") && n.attribute("name") == Some(input)).unwrap();
            let num = v.descendants().find(|n| n.has_tag_name("field") && n.attribute("name") == Some("NUM")).unwrap();
            num.text().unwrap().parse().unwrap()
        };
        let mut i = 1;
        for a in &ap.actions {
            match a {
                RotAction::Forward => {
                    assert_eq!(
                        &types[i..i + 4],
                        [
                            "system_set_lf_speed",
                            "ozobot_choose_way_at_intersection",
                            "ozobot_go_to_next_intersection",
                            "system_delay"
                        ]
                    );
                    assert_eq!(number(&chain[i], "LF_SPEED_MMPS"), 35.0);
                    assert_eq!(number(&chain[i + 3], "TIME_DELAY"), 5.0);
                    i += 4;
                }
                RotAction::TurnLeft | RotAction::TurnRight => {
                    assert_eq!(&types[i..i + 2], ["system_rotate", "system_delay"]);
                    let angle = if *a == RotAction::TurnLeft { 90.0 } else { -90.0 };
                    assert_eq!(number(&chain[i], "ANGLE_DEG"), angle);
                    assert_eq!(number(&chain[i], "SPEED_MMPS"), 15.0);
                    assert_eq!(number(&chain[i + 1], "TIME_DELAY"), 85.0);
                    i += 2;
                }
                RotAction::Wait => {
                    // 1.86 s as two blocks within the editor's range.
                    assert_eq!(&types[i..i + 2], ["system_delay", "system_delay"]);
                    assert_eq!(number(&chain[i], "TIME_DELAY"), 127.0);
                    assert_eq!(number(&chain[i + 1], "TIME_DELAY"), 59.0);
                    i += 2;
                }
            }
        }
        assert_eq!(i, types.len());
    }
}

#[test]
fn a_plan_without_rotations_is_refused_with_the_step_named() {
    let inst = builtin("3x3_2a").unwrap();
    let opts = SolveOptions { semantics: Semantics::Standard, ..SolveOptions::default() };
    let SolveOutcome::Solved { plan, .. } = ozomapf_solve::solve(&inst, &opts) else { panic!("no plan") };
    let corner = plan.paths.iter().any(|p| {
        let d: Vec<_> = p.cells.windows(2).filter_map(|w| w[0].dir_to(w[1])).collect();
        d.windows(2).any(|w| w[0] != w[1])
    });
    match primitive_programs(&inst, &plan, &PrimitiveProfile::default()) {
        Err(PrimitiveError::Plan { message, .. }) => {
            assert!(corner);
            assert!(message.contains("solve --rotations"), "{message}");
        }
        Ok(programs) => {
            assert!(!corner, "a plan turning corners without turn steps was accepted");
            assert_eq!(programs.len(), inst.agents.len());
        }
        Err(e) => panic!("{e}"),
    }
    let waits = program_for(&[RotAction::Wait, RotAction::Wait], &PrimitiveProfile::default());
    assert_eq!(waits.body.len(), 3);
}

#[test]
fn primitive_files_for_the_papers_maps_pass_check() {
    // The paper's maps that the rotation solver plans within its time limit in a debug build.
    for name in ["snake", "rotation", "ordering"] {
        let (inst, plan) = solved(name, Semantics::M2u);
        for profile in [
            PrimitiveProfile::default(),
            PrimitiveProfile { start: StartSignal::Countdown { countdown_s: 3.0 }, ..PrimitiveProfile::default() },
        ] {
            for ap in primitive_programs(&inst, &plan, &profile).unwrap() {
                let file = write_ozocode(&ap.program);
                assert_eq!(check_ozocode(&file), Ok(vec![]), "{name}/{}", ap.name);
            }
        }
    }
}
