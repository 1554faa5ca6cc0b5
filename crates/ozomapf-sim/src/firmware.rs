//! The Evo's firmware as modelled here: what the robot does with its wheels for each action of
//! the program, line following, intersections and line ends, and the U-turn colour code.
//!
//! - **Line following** (`FollowLineToIntersection`): a pure-pursuit controller steers towards
//!   the line's lateral offset seen by the row of line sensors (curvature `2 e / (L^2 + e^2)`, `L`
//!   the row's distance ahead of the centre) at the line-following speed the program set. It
//!   ends at an **intersection**, when both outermost line sensors start to see a line (a bar
//!   across the line, a crossing line, the U-turn code's disc: a line wider than the row), or at
//!   a **line end**, when no line sensor sees a line (at once if there is none when it starts).
//!   Starting on an intersection, it first drives off it. A picked direction other than straight
//!   turns on the spot first (left/right a quarter turn, back a half turn).
//! - **U-turn code**: while the robot stands still, the firmware watches the colour sensor; a
//!   colour cycle of at least two of red, yellow, cyan, green, magenta, changing at least every
//!   `uturn_gap_s`, seen for `uturn_detect_s`, makes it turn 180 degrees on the spot (to the
//!   left), taking over from the program. Then it reads no code until it has driven
//!   `uturn_refractory_mm`. A code it recognised but skipped (noise) leaves no refractory: it is
//!   a showing the robot failed to read, and that same showing is not read again; once the code
//!   has gone from under the colour sensor (a colour that is no code colour, or no change for
//!   `uturn_gap_s`), a code that comes back is a new showing, read afresh.
//! - Every action lasts at least one control period (`dt_s`): at a line end the reflex loop
//!   (stop motors, follow line ends at once) re-polls every two periods.

use crate::noise::NoiseConfig;
use crate::robot::{ProgramIo, RobotParams, SimRobot};
use ozomapf_program::{Action, Color, Direction};
use std::f64::consts::PI;

/// What the robot is doing for its program.
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum Activity {
    /// Ready for the program's next action.
    Idle,
    /// Waiting for the run's start (the start noise).
    NotStarted,
    Follow {
        started: bool,
        leaving: bool,
    },
    Stop,
    Move {
        remaining_mm: f64,
        speed_mm_s: f64,
    },
    Rotate {
        remaining_rad: f64,
        speed_mm_s: f64,
    },
    Delay {
        until_s: f64,
    },
    /// The program has ended (exit, ran out of blocks, or an error).
    Ended,
}

impl Activity {
    /// A short name for traces.
    pub fn name(&self) -> &'static str {
        match self {
            Activity::Idle => "idle",
            Activity::NotStarted => "not_started",
            Activity::Follow { .. } => "follow_line",
            Activity::Stop => "stop_motors",
            Activity::Move { .. } => "move",
            Activity::Rotate { .. } => "rotate",
            Activity::Delay { .. } => "delay",
            Activity::Ended => "ended",
        }
    }
}

/// A turn on the spot the firmware does by itself (U-turn code, picked direction).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Maneuver {
    /// Still to turn, radians, clockwise positive.
    pub remaining_rad: f64,
    pub wheel_mm_s: f64,
    pub uturn: bool,
}

/// The firmware's state.
#[derive(Clone, Debug)]
pub struct Firmware {
    pub line_speed_mm_s: f64,
    pub direction: Direction,
    pub activity: Activity,
    /// Whether the activity completed in this step (the program is asked for the next one in
    /// the next step).
    pub done: bool,
    pub maneuver: Option<Maneuver>,
    prev_wide: bool,
    /// Whether line following has been moving on a line since the last line end.
    moving_on_line: bool,
    // U-turn code detector.
    code_streak_s: f64,
    code_last: Color,
    code_last_change_s: f64,
    code_seen: u8,
    refractory_mm: f64,
    /// A recognised code was skipped and is still under the colour sensor (the same showing):
    /// the colour last seen there and when it last changed.
    skipped_showing: Option<(Color, f64)>,
    /// How many U-turns the firmware has made.
    pub uturns: u32,
    /// Intersections reported to the program, and missed (noise).
    pub intersections: u32,
    pub missed_intersections: u32,
    /// When the firmware last drove over an intersection without reporting it (observable on
    /// the robot: it does not read the colour there; `-inf` if never).
    pub last_missed_s: f64,
    /// How much the line followed lately curves (the pure-pursuit curvature times 26 mm, averaged
    /// over about the last 10 mm driven): a line end reached above one half is a wait on a turn.
    curving: f64,
    /// How long line following has not driven forward, and how far it drove since (see
    /// `standing`).
    standing_s: f64,
    moved_mm: f64,
    /// Waits on a turn that left the robot turned across its line (noise), and when the last one
    /// did (`-inf` if none, or once the robot has followed a line for a tile since: it found its
    /// line again). Observable on the robot: it stands across its line after a wait.
    pub misoriented: u32,
    pub last_misoriented_s: f64,
    followed_since_misoriented_mm: f64,
    /// The colour the program read in this step, if it read one; and its last reading: when,
    /// the colour, and whether a line was under the line sensors then (a reading at a bar; a
    /// watcher sees it in the speed the robot drives at after the bar).
    pub read_now: Option<Color>,
    pub last_read_s: f64,
    pub last_read: Color,
    pub last_read_on_line: bool,
}

/// Curvature times 26 mm above which a line end is reached on a turn.
const ON_TURN: f64 = 0.5;
/// The distance over which [`Firmware`]'s `curving` averages, mm.
const CURVING_MM: f64 = 10.0;
/// Standing this long (s) in line following is a wait.
const WAIT_S: f64 = 0.3;
/// Driving this far (mm) ends a stand.
const MOVED_MM: f64 = 3.0;
/// Line following after a wrong orientation that counts as having found the line again, mm.
const FOUND_AGAIN_MM: f64 = 52.0;

const CODE_COLORS: [Color; 5] = [Color::Red, Color::Yellow, Color::Cyan, Color::Green, Color::Magenta];

impl Firmware {
    pub fn new(params: &RobotParams) -> Firmware {
        Firmware {
            line_speed_mm_s: params.default_line_speed_mm_s,
            direction: Direction::Forward,
            activity: Activity::NotStarted,
            done: false,
            maneuver: None,
            prev_wide: false,
            moving_on_line: false,
            code_streak_s: 0.0,
            code_last: Color::White,
            code_last_change_s: f64::NEG_INFINITY,
            code_seen: 0,
            refractory_mm: 0.0,
            skipped_showing: None,
            uturns: 0,
            intersections: 0,
            missed_intersections: 0,
            last_missed_s: f64::NEG_INFINITY,
            curving: 0.0,
            standing_s: 0.0,
            moved_mm: 0.0,
            misoriented: 0,
            last_misoriented_s: f64::NEG_INFINITY,
            followed_since_misoriented_mm: 0.0,
            read_now: None,
            last_read_s: f64::NEG_INFINITY,
            last_read: Color::White,
            last_read_on_line: false,
        }
    }

    /// The trace's name of what the robot is doing.
    pub fn doing(&self) -> &'static str {
        match self.maneuver {
            Some(m) if m.uturn => "uturn",
            Some(_) => "turn",
            None => self.activity.name(),
        }
    }
}

/// One control period of a robot at time `t_s`: U-turn code detection, the program's next action
/// when the last one completed, and the wheel commands.
pub fn control(robot: &mut SimRobot, params: &RobotParams, cfg: &NoiseConfig, t_s: f64) {
    let dt = params.dt_s;
    let reading = robot.reading;
    let fw = &mut robot.firmware;
    if fw.activity == Activity::NotStarted {
        if t_s + 1e-12 < robot.start_at_s {
            robot.wheels.stop();
            return;
        }
        fw.activity = Activity::Idle;
    }
    watch_code(robot, params, cfg, t_s);
    if let Some(m) = robot.firmware.maneuver {
        turn_on_spot(robot, params, m);
        return;
    }
    let fw = &mut robot.firmware;
    if fw.done || fw.activity == Activity::Idle {
        fw.done = false;
        let mut io =
            ProgramIo { reading: &reading, firmware: fw, noise: &mut robot.noise, cfg, layout: &params.sensors };
        let action = robot.controller.step(&mut io);
        let fw = &mut robot.firmware;
        if let Some(c) = fw.read_now.take() {
            (fw.last_read_s, fw.last_read, fw.last_read_on_line) = (t_s, c, reading.line_mask != 0);
        }
        fw.activity = match action {
            Action::FollowLineToIntersection => Activity::Follow { started: false, leaving: false },
            Action::StopMotors => Activity::Stop,
            Action::Move { distance_mm, speed_mm_s } => Activity::Move { remaining_mm: distance_mm, speed_mm_s },
            Action::Rotate { angle_deg, speed_mm_s } => {
                Activity::Rotate { remaining_rad: -angle_deg.to_radians(), speed_mm_s }
            }
            Action::Delay { t_s: d } => Activity::Delay { until_s: t_s + d },
            Action::Exit | Action::Finished | Action::Error(_) => Activity::Ended,
        };
    }
    run_activity(robot, params, cfg, t_s, dt);
}

fn run_activity(robot: &mut SimRobot, params: &RobotParams, cfg: &NoiseConfig, t_s: f64, dt: f64) {
    let reading = robot.reading;
    let layout = &params.sensors;
    let track = params.track_mm;
    let a = params.accel_mm_s2;
    let fw = &mut robot.firmware;
    match fw.activity {
        Activity::Idle | Activity::NotStarted | Activity::Ended => robot.wheels.stop(),
        Activity::Stop => {
            robot.wheels.stop();
            fw.done = true;
        }
        Activity::Delay { until_s } => {
            robot.wheels.stop();
            if t_s + dt >= until_s - 1e-9 {
                fw.done = true;
            }
        }
        Activity::Move { remaining_mm, speed_mm_s } => {
            let v = speed_mm_s.abs().min((2.0 * a * remaining_mm.abs()).sqrt());
            robot.wheels.command(v * remaining_mm.signum(), 0.0, track);
            if remaining_mm.abs() < 0.05 {
                robot.wheels.stop();
                fw.done = true;
            }
        }
        Activity::Rotate { remaining_rad, speed_mm_s } => {
            let arc = remaining_rad.abs() * track / 2.0;
            let w = speed_mm_s.abs().min((2.0 * a * arc).sqrt());
            robot.wheels.command(0.0, remaining_rad.signum() * w / (track / 2.0), track);
            if remaining_rad.abs() < 1e-3 {
                robot.wheels.stop();
                fw.done = true;
            }
        }
        Activity::Follow { started, .. } => {
            let mask = reading.line_mask;
            if !started {
                // Leave the intersection in the picked direction.
                let dir = std::mem::replace(&mut fw.direction, Direction::Forward);
                let wide = layout.is_wide(mask);
                let turn = match dir {
                    Direction::Forward => 0.0,
                    Direction::Left => -PI / 2.0,
                    Direction::Right => PI / 2.0,
                    Direction::Backward => PI,
                };
                fw.activity = Activity::Follow { started: true, leaving: wide };
                fw.prev_wide = wide;
                if turn != 0.0 && mask != 0 {
                    fw.maneuver =
                        Some(Maneuver { remaining_rad: turn, wheel_mm_s: params.turn_wheel_mm_s, uturn: false });
                    return;
                }
            }
            if mask == 0 {
                // Line end (or no line to follow at all).
                fw.moving_on_line = false;
                robot.wheels.stop();
                fw.done = true;
                standing(robot, params, cfg, t_s, dt);
                return;
            }
            let wide = layout.is_wide(mask);
            let Activity::Follow { leaving, .. } = fw.activity else { return };
            let mut still_leaving = leaving;
            if leaving {
                if !wide {
                    still_leaving = false;
                }
            } else if wide && !fw.prev_wide {
                if cfg.intersection.enabled && robot.noise.intersection_rng.chance(cfg.intersection.miss_p) {
                    fw.missed_intersections += 1;
                    fw.last_missed_s = t_s;
                    still_leaving = true;
                } else {
                    fw.intersections += 1;
                    fw.prev_wide = wide;
                    robot.wheels.stop();
                    fw.done = true;
                    return;
                }
            }
            fw.prev_wide = wide;
            fw.activity = Activity::Follow { started: true, leaving: still_leaving };
            let e = layout.line_offset_mm(mask).unwrap_or(0.0);
            let mut v = fw.line_speed_mm_s.max(0.0);
            if mask.count_ones() < 2 && !fw.moving_on_line {
                // A stub narrower than a line (a line just appearing under one sensor): wait
                // until it shows which way it goes.
                robot.wheels.stop();
                standing(robot, params, cfg, t_s, dt);
                return;
            }
            fw.moving_on_line = true;
            if e.abs() >= params.pivot_offset_mm {
                // The line lies off to one side (a sharp corner, or the end of a line on an arc,
                // where the robot stands when its segment stops there): turn on the spot towards it.
                if standing(robot, params, cfg, t_s, dt) {
                    return;
                }
                let w = v.max(params.turn_wheel_mm_s);
                robot.wheels.command(0.0, e.signum() * w / (track / 2.0), track);
                return;
            }
            let l = layout.line_forward_mm.max(1.0);
            let kappa = 2.0 * e / (l * l + e * e);
            // Slower as the line drifts towards the side (from 2/3 of the pivot offset on).
            let knee = params.pivot_offset_mm * 2.0 / 3.0;
            v *= 1.0 - ((e.abs() - knee) / (params.pivot_offset_mm - knee)).clamp(0.0, 1.0);
            fw.moved_mm += v * dt;
            if fw.moved_mm > MOVED_MM {
                fw.standing_s = 0.0;
                fw.moved_mm = 0.0;
            }
            let bend = (kappa.abs() * 26.0).min(1.0);
            let w = (v * params.dt_s / CURVING_MM).min(1.0);
            fw.curving += w * (bend - fw.curving);
            if cfg.curve.enabled {
                v *= 1.0 - cfg.curve.slowdown * bend;
            }
            robot.wheels.command(v, v * kappa, track);
        }
    }
}

/// One control period in which line following does not drive forward (a line end, a stub waited
/// on, a pivot towards a line off to one side). A robot that has stood so for [`WAIT_S`] since it
/// last drove [`MOVED_MM`], after following a curve (its `curving` above [`ON_TURN`]: its
/// segment's head stopped on an arc, a wait on a turn tile), is waiting on a turn: the
/// wait-on-turn noise may turn it across its line (`wait_turn.wrong_p`, by `wait_turn.angle_deg`
/// to a random side), drawn once per such wait. Returns whether it turned it.
fn standing(robot: &mut SimRobot, params: &RobotParams, cfg: &NoiseConfig, t_s: f64, dt: f64) -> bool {
    let fw = &mut robot.firmware;
    fw.standing_s += dt;
    if fw.curving <= ON_TURN || fw.standing_s + 1e-9 < WAIT_S {
        return false;
    }
    fw.curving = 0.0;
    if !(cfg.wait_turn.enabled && robot.noise.wait_turn_rng.chance(cfg.wait_turn.wrong_p)) {
        return false;
    }
    let side = if robot.noise.wait_turn_rng.chance(0.5) { 1.0 } else { -1.0 };
    fw.misoriented += 1;
    fw.last_misoriented_s = t_s;
    fw.followed_since_misoriented_mm = 0.0;
    robot.wheels.stop();
    fw.maneuver = Some(Maneuver {
        remaining_rad: side * cfg.wait_turn.angle_deg.to_radians(),
        wheel_mm_s: params.turn_wheel_mm_s,
        uturn: false,
    });
    true
}

/// Turns on the spot for a firmware maneuver; the program waits.
fn turn_on_spot(robot: &mut SimRobot, params: &RobotParams, m: Maneuver) {
    let track = params.track_mm;
    let arc = m.remaining_rad.abs() * track / 2.0;
    let w = m.wheel_mm_s.min((2.0 * params.accel_mm_s2 * arc).sqrt());
    robot.wheels.command(0.0, m.remaining_rad.signum() * w / (track / 2.0), track);
    if m.remaining_rad.abs() < 1e-3 {
        robot.wheels.stop();
        robot.firmware.maneuver = None;
        // The program's follow-line, if it was running, starts again from here.
        if let Activity::Follow { .. } = robot.firmware.activity {
            robot.firmware.activity =
                Activity::Follow { started: true, leaving: params.sensors.is_wide(robot.reading.line_mask) };
        }
    }
}

/// The U-turn code detector (runs while the robot stands still).
fn watch_code(robot: &mut SimRobot, params: &RobotParams, cfg: &NoiseConfig, t_s: f64) {
    let dt = params.dt_s;
    let fw = &mut robot.firmware;
    let still = robot.wheels.stopped() && robot.wheels.target_left_mm_s == 0.0 && robot.wheels.target_right_mm_s == 0.0;
    let c = robot.reading.color;
    let code = CODE_COLORS.iter().position(|x| *x == c);
    if let Some((last, changed_s)) = fw.skipped_showing {
        // The skipped showing lasts while a code colour under the sensor keeps changing.
        fw.skipped_showing = match code {
            None => None,
            Some(_) if c != last => Some((c, t_s)),
            Some(_) if t_s - changed_s > params.uturn_gap_s => None,
            Some(_) => Some((last, changed_s)),
        };
    }
    let skipped = fw.skipped_showing.is_some();
    if fw.maneuver.is_some() || !still || code.is_none() || fw.refractory_mm > 0.0 || skipped {
        fw.code_streak_s = 0.0;
        fw.code_seen = 0;
        fw.code_last = c;
        return;
    }
    if c != fw.code_last {
        fw.code_last_change_s = t_s;
        fw.code_last = c;
    }
    if t_s - fw.code_last_change_s > params.uturn_gap_s {
        fw.code_streak_s = 0.0;
        fw.code_seen = 0;
        return;
    }
    fw.code_seen |= 1 << code.unwrap_or(0);
    fw.code_streak_s += dt;
    if fw.code_streak_s + 1e-9 >= params.uturn_detect_s && fw.code_seen.count_ones() >= 2 {
        fw.code_streak_s = 0.0;
        fw.code_seen = 0;
        let (skip, twice) = if cfg.uturn.enabled {
            let r = robot.noise.uturn_rng.uniform();
            (r < cfg.uturn.skip_p, r >= cfg.uturn.skip_p && r < cfg.uturn.skip_p + cfg.uturn.twice_p)
        } else {
            (false, false)
        };
        if skip {
            fw.skipped_showing = Some((c, t_s));
        } else {
            fw.refractory_mm = params.uturn_refractory_mm;
            fw.uturns += 1 + twice as u32;
            let turns = if twice { 2.0 } else { 1.0 };
            fw.maneuver =
                Some(Maneuver { remaining_rad: -PI * turns, wheel_mm_s: params.uturn_wheel_mm_s, uturn: true });
        }
    }
}

/// After the step's motion: progress of the activity and the maneuver, and the distance driven
/// since the last code.
pub fn after_motion(robot: &mut SimRobot, forward_mm: f64, turn_rad: f64) {
    let fw = &mut robot.firmware;
    fw.refractory_mm = (fw.refractory_mm - forward_mm.abs()).max(0.0);
    if fw.last_misoriented_s.is_finite() && fw.moving_on_line {
        fw.followed_since_misoriented_mm += forward_mm.abs();
        if fw.followed_since_misoriented_mm > FOUND_AGAIN_MM {
            fw.last_misoriented_s = f64::NEG_INFINITY;
        }
    }
    if let Some(m) = fw.maneuver.as_mut() {
        m.remaining_rad = shrink(m.remaining_rad, turn_rad);
        return;
    }
    match &mut fw.activity {
        Activity::Move { remaining_mm, .. } => *remaining_mm = shrink(*remaining_mm, forward_mm),
        Activity::Rotate { remaining_rad, .. } => *remaining_rad = shrink(*remaining_rad, turn_rad),
        _ => {}
    }
}

/// `remaining - progress`, never past zero.
fn shrink(remaining: f64, progress: f64) -> f64 {
    let r = remaining - progress;
    if r * remaining <= 0.0 {
        0.0
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::Controller;
    use crate::drive::Wheels;
    use crate::noise::UturnNoise;
    use crate::robot::ProgramIo;
    use crate::sensors::Reading;

    struct Stand;
    impl Controller for Stand {
        fn step(&mut self, _io: &mut ProgramIo<'_>) -> Action {
            Action::StopMotors
        }
    }

    fn standing_robot<'c>(cfg: &NoiseConfig, params: &RobotParams) -> SimRobot<'c> {
        let reading = Reading { line_mask: 0, color: Color::White, owner_line: None, owner_color: None };
        SimRobot {
            wheels: Wheels::default(),
            firmware: Firmware::new(params),
            controller: Box::new(Stand),
            noise: crate::noise::RobotNoise::new(cfg, 1, 0, 0),
            start_at_s: 0.0,
            reading,
            in_contact: false,
        }
    }

    fn noise(skip_p: f64, twice_p: f64) -> NoiseConfig {
        NoiseConfig::only(|n| n.uturn = UturnNoise { enabled: true, skip_p, twice_p })
    }

    /// Shows the prototype's code (red, yellow, cyan, yellow every 42 ms) under the standing
    /// robot from `t0_s` for `for_s` (or white with `code` false); returns the time after and
    /// whether a U-turn started.
    fn show(robot: &mut SimRobot, cfg: &NoiseConfig, t0_s: f64, for_s: f64, code: bool) -> (f64, bool) {
        let params = RobotParams::default();
        let cycle = [Color::Red, Color::Yellow, Color::Cyan, Color::Yellow];
        let steps = (for_s / params.dt_s).round() as usize;
        let mut turned = false;
        for k in 0..steps {
            let t = t0_s + k as f64 * params.dt_s;
            robot.reading.color = if code { cycle[(t / 0.042).floor() as usize % 4] } else { Color::White };
            watch_code(robot, &params, cfg, t);
            if robot.firmware.maneuver.take().is_some() {
                turned = true;
            }
        }
        (t0_s + steps as f64 * params.dt_s, turned)
    }

    #[test]
    fn a_skipped_code_is_not_read_again_until_it_goes_and_comes_back() {
        let params = RobotParams::default();
        let (skip, read) = (noise(1.0, 0.0), noise(0.0, 0.0));
        let mut r = standing_robot(&skip, &params);
        let (t, turned) = show(&mut r, &skip, 0.0, 0.2, true);
        assert!(!turned && r.firmware.skipped_showing.is_some(), "skipped: {:?}", r.firmware.skipped_showing);
        assert_eq!(r.firmware.refractory_mm, 0.0, "a skipped code leaves no refractory");
        // The same showing goes on: not read again, though a read would now be executed.
        let (t, turned) = show(&mut r, &read, t, 1.0, true);
        assert!(!turned, "the same showing was read twice");
        // The code goes (white under the sensor for one step) and comes back: a new read.
        let (t, _) = show(&mut r, &read, t, 0.005, false);
        assert!(r.firmware.skipped_showing.is_none());
        let (_, turned) = show(&mut r, &read, t, 0.2, true);
        assert!(turned && r.firmware.uturns == 1, "the new showing was not read");
    }

    #[test]
    fn a_skipped_showing_also_ends_when_its_colours_stop_changing() {
        let params = RobotParams::default();
        let (skip, read) = (noise(1.0, 0.0), noise(0.0, 0.0));
        let mut r = standing_robot(&skip, &params);
        let (t, _) = show(&mut r, &skip, 0.0, 0.2, true);
        r.reading.color = Color::Red; // a code colour standing still: no code any more
        for k in 0..=(params.uturn_gap_s / params.dt_s) as usize + 1 {
            watch_code(&mut r, &params, &read, t + k as f64 * params.dt_s);
        }
        assert!(r.firmware.skipped_showing.is_none());
    }

    #[test]
    fn an_executed_uturn_reads_no_code_until_the_robot_drove_its_refractory_distance() {
        let params = RobotParams::default();
        let read = noise(0.0, 0.0);
        let mut r = standing_robot(&read, &params);
        let (t, turned) = show(&mut r, &read, 0.0, 0.2, true);
        assert!(turned && r.firmware.refractory_mm == params.uturn_refractory_mm);
        // A new showing under the robot that has not driven: not read.
        let (t, _) = show(&mut r, &read, t, 0.05, false);
        let (t, turned) = show(&mut r, &read, t, 0.5, true);
        assert!(!turned, "read a code within the refractory distance");
        after_motion(&mut r, params.uturn_refractory_mm - 1.0, 0.0);
        let (t, turned) = show(&mut r, &read, t, 0.5, true);
        assert!(!turned, "read a code within the refractory distance");
        after_motion(&mut r, 1.5, 0.0);
        let (_, turned) = show(&mut r, &read, t, 0.2, true);
        assert!(turned && r.firmware.uturns == 2, "no read after the refractory distance");
    }

    #[test]
    fn a_doubled_uturn_turns_a_full_circle() {
        let params = RobotParams::default();
        let twice = noise(0.0, 1.0);
        let mut r = standing_robot(&twice, &params);
        let cycle = [Color::Red, Color::Yellow];
        let mut t: f64 = 0.0;
        while r.firmware.maneuver.is_none() && t < 0.5 {
            r.reading.color = cycle[(t / 0.042).floor() as usize % 2];
            watch_code(&mut r, &params, &twice, t);
            t += params.dt_s;
        }
        let m = r.firmware.maneuver.expect("a U-turn");
        assert!((m.remaining_rad + 2.0 * PI).abs() < 1e-9 && r.firmware.uturns == 2, "{m:?}");
    }
}
