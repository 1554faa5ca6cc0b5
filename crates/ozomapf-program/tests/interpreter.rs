//! The interpreter against a scripted mock robot: the reflex program's speeds and directions,
//! the constant-speed baseline, the start-flash wait, loops, ends and the instant-loop guard.

use std::collections::VecDeque;

use ozomapf_program::{
    constant_speed, read_ozocode, reflex, write_ozocode, Action, Color, Direction, Interpreter, InterpreterError,
    LoopMode, Program, Robot, SpeedTable, Statement, MAX_INSTANT_BLOCKS_PER_STEP,
};

/// A robot whose sensor readings come from a script; it records what it was told.
#[derive(Default)]
struct MockRobot {
    /// Surface colours, one per reading; the last one repeats.
    colors: VecDeque<Color>,
    /// Whether there is a way straight, one per test; the last one repeats (default: yes).
    straight: VecDeque<bool>,
    color_reads: usize,
    speeds: Vec<f64>,
    directions: Vec<Direction>,
}

impl MockRobot {
    fn with_colors(colors: &[Color]) -> MockRobot {
        MockRobot { colors: colors.iter().copied().collect(), ..MockRobot::default() }
    }
}

fn next_of<T: Copy>(script: &mut VecDeque<T>, default: T) -> T {
    if script.len() > 1 {
        script.pop_front().unwrap_or(default)
    } else {
        script.front().copied().unwrap_or(default)
    }
}

impl Robot for MockRobot {
    fn surface_color(&mut self) -> Color {
        self.color_reads += 1;
        next_of(&mut self.colors, Color::White)
    }

    fn way_available(&mut self, direction: Direction) -> bool {
        direction == Direction::Forward && next_of(&mut self.straight, true)
    }

    fn set_line_follow_speed(&mut self, speed_mm_s: f64) {
        self.speeds.push(speed_mm_s);
    }

    fn choose_direction(&mut self, direction: Direction) {
        self.directions.push(direction);
    }
}

fn steps(interpreter: &mut Interpreter, robot: &mut MockRobot, n: usize) -> Vec<Action> {
    (0..n).map(|_| interpreter.step(robot)).collect()
}

#[test]
fn reflex_sets_the_speed_of_each_line_colour_and_goes_straight() {
    let program = reflex(&SpeedTable::default(), None);
    let mut robot = MockRobot::with_colors(&[Color::Red, Color::Black, Color::Blue, Color::Green, Color::Red]);
    let mut interpreter = Interpreter::new(&program);
    let actions = steps(&mut interpreter, &mut robot, 6);
    let follow = Action::FollowLineToIntersection;
    // Green is no colour of the table: the else-branch sets 21 mm/s and stops once.
    assert_eq!(
        actions,
        vec![follow.clone(), follow.clone(), follow.clone(), Action::StopMotors, follow.clone(), follow]
    );
    assert_eq!(robot.speeds, vec![37.0, 30.0, 23.0, 21.0, 37.0]);
    assert_eq!(robot.directions, vec![Direction::Forward; 5], "pick direction straight at every intersection");
    assert_eq!(robot.color_reads, 5, "Algorithm 3 reads the colour once per intersection");
}

#[test]
fn reflex_stops_where_there_is_no_line_and_goes_on_when_it_comes_back() {
    let program = reflex(&SpeedTable::default(), None);
    // Off the line the colour sensor sees the white surface.
    let mut robot = MockRobot::with_colors(&[Color::Black, Color::White, Color::Black]);
    let mut interpreter = Interpreter::new(&program);
    let actions = steps(&mut interpreter, &mut robot, 4);
    assert_eq!(
        actions,
        vec![
            Action::FollowLineToIntersection,
            Action::StopMotors,
            Action::FollowLineToIntersection,
            Action::FollowLineToIntersection,
        ]
    );
    assert_eq!(robot.directions, vec![Direction::Forward; 3]);
    assert_eq!(robot.speeds, vec![30.0, 21.0, 30.0]);
}

#[test]
fn the_reflex_program_asks_for_no_way_test() {
    struct NoWays;
    impl Robot for NoWays {
        fn surface_color(&mut self) -> Color {
            Color::Red
        }
        fn way_available(&mut self, _: Direction) -> bool {
            panic!("the reflex program uses no way test (no public file shows its block)")
        }
        fn set_line_follow_speed(&mut self, _: f64) {}
        fn choose_direction(&mut self, _: Direction) {}
    }
    let mut interpreter = Interpreter::new(&reflex(&SpeedTable::default(), Some(Color::Red)));
    for _ in 0..5 {
        assert_eq!(interpreter.step(&mut NoWays), Action::FollowLineToIntersection);
    }
    let block = interpreter.last_block().expect("the action's block");
    assert_eq!(block.kind, "ozobot_go_to_next_intersection");
}

#[test]
fn the_speed_table_is_a_parameter() {
    let table = SpeedTable::new(vec![(Color::Green, 50.0)], 10.0);
    let mut robot = MockRobot::with_colors(&[Color::Green, Color::Red]);
    let mut interpreter = Interpreter::new(&reflex(&table, None));
    steps(&mut interpreter, &mut robot, 2);
    assert_eq!(robot.speeds, vec![50.0, 10.0]);
}

#[test]
fn constant_speed_ignores_the_colours() {
    let mut robot = MockRobot::with_colors(&[Color::Red, Color::Blue, Color::Black]);
    let mut interpreter = Interpreter::new(&constant_speed(32.0, None));
    let actions = steps(&mut interpreter, &mut robot, 3);
    assert_eq!(actions, vec![Action::FollowLineToIntersection; 3]);
    assert_eq!(robot.speeds, vec![32.0; 3]);
    assert_eq!(robot.color_reads, 0);
}

#[test]
fn the_flash_wait_polls_until_the_surface_turns_red() {
    let program = reflex(&SpeedTable::default(), Some(Color::Red));
    let mut robot = MockRobot::with_colors(&[Color::White, Color::Black, Color::Blue, Color::Red, Color::Red]);
    let mut interpreter = Interpreter::new(&program);
    let actions = steps(&mut interpreter, &mut robot, 4);
    assert_eq!(
        actions,
        vec![
            Action::Delay { t_s: 0.01 },
            Action::Delay { t_s: 0.01 },
            Action::Delay { t_s: 0.01 },
            Action::FollowLineToIntersection,
        ]
    );
    assert_eq!(robot.speeds, vec![37.0], "the first intersection is read on the red flash");
}

#[test]
fn the_constant_speed_baseline_can_wait_for_the_flash_too() {
    let mut robot = MockRobot::with_colors(&[Color::White, Color::Red]);
    let mut interpreter = Interpreter::new(&constant_speed(30.0, Some(Color::Red)));
    let actions = steps(&mut interpreter, &mut robot, 2);
    assert_eq!(actions, vec![Action::Delay { t_s: 0.01 }, Action::FollowLineToIntersection]);
}

#[test]
fn a_program_read_back_from_its_file_runs_the_same() {
    let program = reflex(&SpeedTable::default(), Some(Color::Red));
    let reread = read_ozocode(&write_ozocode(&program)).expect("own file");
    let colors = [Color::White, Color::Red, Color::Blue, Color::Black, Color::Cyan, Color::Red];
    let run = |p: &Program| {
        let mut robot = MockRobot::with_colors(&colors);
        robot.straight = [true, true, false, true].into_iter().collect();
        let mut interpreter = Interpreter::new(p);
        let actions = steps(&mut interpreter, &mut robot, 8);
        (actions, robot.speeds, robot.directions)
    };
    assert_eq!(run(&program), run(&reread));
}

#[test]
fn motion_blocks_become_actions_with_their_parameters() {
    let program = Program::new(vec![
        Statement::Move { distance_mm: 50.0, speed_mm_s: 127.0 },
        Statement::Rotate { angle_deg: -90.0, speed_mm_s: 15.0 },
        Statement::Delay { delay_10ms: 186.0 },
        Statement::StopMotors,
    ]);
    let mut robot = MockRobot::default();
    let mut interpreter = Interpreter::new(&program);
    let actions = steps(&mut interpreter, &mut robot, 6);
    assert_eq!(
        actions,
        vec![
            Action::Move { distance_mm: 50.0, speed_mm_s: 127.0 },
            Action::Rotate { angle_deg: -90.0, speed_mm_s: 15.0 },
            // 186 units are written as two blocks within the editor's range, 127 + 59: one wait.
            Action::Delay { t_s: 1.86 },
            Action::StopMotors,
            Action::Finished,
            Action::Finished,
        ]
    );
    assert!(interpreter.has_ended());
}

#[test]
fn exit_ends_the_program_for_good() {
    let program = Program::new(vec![Statement::Exit { mode: Default::default() }, Statement::FollowLineToIntersection]);
    let mut robot = MockRobot::default();
    let mut interpreter = Interpreter::new(&program);
    assert_eq!(steps(&mut interpreter, &mut robot, 3), vec![Action::Exit; 3]);
    assert!(Action::Exit.is_final() && !Action::StopMotors.is_final());
}

#[test]
fn repeat_runs_its_body_the_given_number_of_times_each_time_it_is_entered() {
    let inner = Statement::Repeat { times: 2, body: vec![Statement::Delay { delay_10ms: 1.0 }] };
    let program = Program::new(vec![
        Statement::Repeat { times: 3, body: vec![inner, Statement::StopMotors] },
        Statement::Repeat { times: 0, body: vec![Statement::FollowLineToIntersection] },
    ]);
    let mut robot = MockRobot::default();
    let mut interpreter = Interpreter::new(&program);
    let mut actions = Vec::new();
    loop {
        let action = interpreter.step(&mut robot);
        if action.is_final() {
            assert_eq!(action, Action::Finished);
            break;
        }
        actions.push(action);
    }
    let round = [Action::Delay { t_s: 0.01 }, Action::Delay { t_s: 0.01 }, Action::StopMotors];
    assert_eq!(actions, round.iter().cycle().take(9).cloned().collect::<Vec<_>>());
}

#[test]
fn until_loops_stop_when_the_condition_holds() {
    let program = Program::new(vec![Statement::While {
        mode: LoopMode::Until,
        condition: ozomapf_program::Condition::ColorCompare {
            source: ozomapf_program::ColorSource::Sensor,
            op: ozomapf_program::CompareOp::Eq,
            color: Color::Green,
        },
        body: vec![Statement::Delay { delay_10ms: 10.0 }],
    }]);
    let mut robot = MockRobot::with_colors(&[Color::Red, Color::Green]);
    let mut interpreter = Interpreter::new(&program);
    assert_eq!(steps(&mut interpreter, &mut robot, 2), vec![Action::Delay { t_s: 0.1 }, Action::Finished]);
}

#[test]
fn if_else_surface_color_branches_on_the_sensor() {
    let program = Program::new(vec![Statement::RepeatForever {
        body: vec![Statement::IfElseSurfaceColor {
            color: Color::Blue,
            then: vec![Statement::StopMotors],
            otherwise: vec![Statement::FollowLineToIntersection],
        }],
    }]);
    let mut robot = MockRobot::with_colors(&[Color::Blue, Color::Red, Color::Blue]);
    let mut interpreter = Interpreter::new(&program);
    assert_eq!(
        steps(&mut interpreter, &mut robot, 3),
        vec![Action::StopMotors, Action::FollowLineToIntersection, Action::StopMotors]
    );
}

#[test]
fn a_loop_that_takes_no_time_is_an_error_not_a_hang() {
    let program =
        Program::new(vec![Statement::RepeatForever { body: vec![Statement::SetLineFollowSpeed { speed_mm_s: 30.0 }] }]);
    let mut robot = MockRobot::default();
    let mut interpreter = Interpreter::new(&program);
    let action = interpreter.step(&mut robot);
    let Action::Error(InterpreterError::InstantLoop { blocks }) = action else {
        panic!("expected an instant-loop error, got {action:?}");
    };
    assert_eq!(blocks, MAX_INSTANT_BLOCKS_PER_STEP);
    assert!(robot.speeds.len() <= MAX_INSTANT_BLOCKS_PER_STEP);
    assert!(interpreter.has_ended());
    assert!(matches!(interpreter.step(&mut robot), Action::Error(_)));

    let empty_wait = Program::new(vec![Statement::While {
        mode: LoopMode::While,
        condition: ozomapf_program::Condition::WayAvailable { direction: Direction::Left },
        body: vec![],
    }]);
    // The mock never has a way left: the loop ends at once.
    assert_eq!(Interpreter::new(&empty_wait).step(&mut MockRobot::default()), Action::Finished);
}

#[test]
fn an_empty_program_is_finished_at_once() {
    let mut interpreter = Interpreter::new(&Program::default());
    assert_eq!(interpreter.step(&mut MockRobot::default()), Action::Finished);
}

#[test]
fn a_negative_delay_waits_no_time() {
    let program = Program::new(vec![Statement::Delay { delay_10ms: -50.0 }]);
    let mut interpreter = Interpreter::new(&program);
    assert_eq!(interpreter.step(&mut MockRobot::default()), Action::Delay { t_s: 0.0 });
}

#[test]
fn a_long_wait_written_as_several_blocks_is_one_delay_but_separate_waits_stay_apart() {
    let d = |delay_10ms| Statement::Delay { delay_10ms };
    let mut robot = MockRobot::default();
    let mut long = Interpreter::new(&Program::new(vec![d(300.0), d(50.0)]));
    // 300 units are written as 127 + 127 + 46; the next block does not follow a full one.
    assert_eq!(
        steps(&mut long, &mut robot, 3),
        vec![Action::Delay { t_s: 3.0 }, Action::Delay { t_s: 0.5 }, Action::Finished]
    );
    let mut apart = Interpreter::new(&Program::new(vec![d(100.0), d(50.0)]));
    assert_eq!(steps(&mut apart, &mut robot, 2), vec![Action::Delay { t_s: 1.0 }, Action::Delay { t_s: 0.5 }]);
}
