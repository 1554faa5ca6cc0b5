//! The printed map of the earlier deployment (paper section 5): a static grid on paper, black
//! lines through the tile centres along every edge of the graph at the primitive profile's
//! pitch, and per-robot primitive programs ([`ozomapf_program::primitives`]) on it.
//!
//! [`PrintedWorld`] draws, on white paper:
//! - a black line (`line_mm` wide) between the centres of every pair of neighbouring tiles;
//! - at every tile centre a black cross (arms `cross_arm_mm` long, `line_mm` wide), so that a
//!   robot arriving from any side meets a crossing line at the centre (an intersection for the
//!   firmware, also in a corridor, a corner or at a dead end);
//! - start (green) and goal (red) marks, small squares in the tile's corners, off every path the
//!   sensors take (the line sensors stay within about 11 mm of a line or a centre): they never
//!   read as lines.
//!
//! Nothing is animated. [`simulate_printed`] places each robot on its start tile centre facing
//! its start heading and runs its own program. The firmware stops line following when the row of
//! line sensors (`line_forward_mm` ahead of the body centre) meets the crossing line; as the real
//! Evo does at an intersection, the robot then drives on until its centre is over the crossing
//! (`line_forward_mm + line_mm / 2` further, at the line-following speed) before the program's
//! next block runs. Rotations are then on the tile centre, and the next move starts on the line.

use crate::collision::Contacts;
use crate::controller::Controller;
use crate::drive::{integrate, Pose, Wheels};
use crate::firmware::{after_motion, control, Activity, Firmware};
use crate::noise::{NoiseConfig, RobotNoise};
use crate::robot::SimRobot;
use crate::runner::{FinalPose, SimOptions};
use crate::sensors::Reading;
use crate::surface::{Drawn, World};
use ozomapf_core::{Cell, Dir, Instance};
use ozomapf_program::{Color, Interpreter, Program};
use ozomapf_show::segment::SegmentEnds;
use ozomapf_show::{Point, Rgb};

const BLACK: Rgb = [0, 0, 0];
const WHITE: Rgb = [255, 255, 255];
const START_RGB: Rgb = [0, 160, 0];
const GOAL_RGB: Rgb = [220, 0, 0];

/// An axis-aligned rectangle `[x0, y0, x1, y1]` and its colour.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Ink {
    pub rect: [f64; 4],
    pub rgb: Rgb,
}

/// A printed grid: what a grid map printed 1:1 on paper shows.
#[derive(Clone, Debug)]
pub struct PrintedWorld {
    pub pitch_mm: f64,
    pub line_mm: f64,
    pub cols: usize,
    pub rows: usize,
    /// Everything printed, lines first, then the marks.
    pub inks: Vec<Ink>,
    /// Per tile (row-major), the inks that may cover a point in it.
    by_tile: Vec<Vec<u32>>,
}

/// How the map is printed.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct PrintStyle {
    /// Grid pitch (the primitive profile's `tile_mm`).
    pub pitch_mm: f64,
    /// Width of the black lines (5 mm, as the display's lines).
    pub line_mm: f64,
    /// Half length of the cross at every tile centre (10 mm: wider than the line sensors' row).
    pub cross_arm_mm: f64,
    /// Side of the start and goal squares.
    pub mark_mm: f64,
}

impl Default for PrintStyle {
    fn default() -> Self {
        PrintStyle { pitch_mm: 63.35, line_mm: 5.0, cross_arm_mm: 10.0, mark_mm: 8.0 }
    }
}

impl PrintedWorld {
    /// The printed grid of `instance` in `style`.
    pub fn new(instance: &Instance, style: &PrintStyle) -> PrintedWorld {
        let grid = &instance.grid;
        let (cols, rows) = (grid.width().max(1) as usize, grid.height().max(1) as usize);
        let p = style.pitch_mm;
        let h = style.line_mm / 2.0;
        let mut inks = Vec::new();
        for (a, b) in grid.edges() {
            let (ca, cb) = (centre_mm(a, p), centre_mm(b, p));
            let rect = [ca[0].min(cb[0]) - h, ca[1].min(cb[1]) - h, ca[0].max(cb[0]) + h, ca[1].max(cb[1]) + h];
            inks.push(Ink { rect, rgb: BLACK });
        }
        let arm = style.cross_arm_mm;
        for y in 0..rows as i32 {
            for x in 0..cols as i32 {
                let c = Cell::new(x, y);
                if !grid.is_free(c) {
                    continue;
                }
                let m = centre_mm(c, p);
                inks.push(Ink { rect: [m[0] - arm, m[1] - h, m[0] + arm, m[1] + h], rgb: BLACK });
                inks.push(Ink { rect: [m[0] - h, m[1] - arm, m[0] + h, m[1] + arm], rgb: BLACK });
            }
        }
        let off = 0.32 * p;
        let s = style.mark_mm / 2.0;
        for a in &instance.agents {
            for (cell, sign, rgb) in [(a.start, 1.0, START_RGB), (a.goal, -1.0, GOAL_RGB)] {
                let m = centre_mm(cell, p);
                let q = [m[0] + sign * off, m[1] + sign * off];
                inks.push(Ink { rect: [q[0] - s, q[1] - s, q[0] + s, q[1] + s], rgb });
            }
        }
        let mut w = PrintedWorld { pitch_mm: p, line_mm: style.line_mm, cols, rows, inks, by_tile: Vec::new() };
        w.by_tile = vec![Vec::new(); cols * rows];
        for (i, ink) in w.inks.iter().enumerate() {
            let (c0, c1) = (w.col(ink.rect[0]), w.col(ink.rect[2]));
            let (r0, r1) = (w.row(ink.rect[1]), w.row(ink.rect[3]));
            for r in r0..=r1 {
                for c in c0..=c1 {
                    w.by_tile[r * cols + c].push(i as u32);
                }
            }
        }
        w
    }

    fn col(&self, x: f64) -> usize {
        ((x / self.pitch_mm).floor().max(0.0) as usize).min(self.cols - 1)
    }

    fn row(&self, y: f64) -> usize {
        ((y / self.pitch_mm).floor().max(0.0) as usize).min(self.rows - 1)
    }
}

/// The centre of a tile on the printed map, mm.
pub fn centre_mm(c: Cell, pitch_mm: f64) -> Point {
    [(c.x as f64 + 0.5) * pitch_mm, (c.y as f64 + 0.5) * pitch_mm]
}

/// The heading of a grid direction in the drive's convention (radians, clockwise from +x).
pub fn heading_rad(d: Dir) -> f64 {
    match d {
        Dir::Right => 0.0,
        Dir::Down => std::f64::consts::FRAC_PI_2,
        Dir::Left => std::f64::consts::PI,
        Dir::Up => -std::f64::consts::FRAC_PI_2,
    }
}

impl World for PrintedWorld {
    type State = ();

    fn new_state(&self) {}

    fn update(&self, _t_s: f64, _state: &mut ()) {}

    fn drawn_at(&self, _state: &(), p: Point) -> Drawn {
        let outside = p[0] < 0.0
            || p[1] < 0.0
            || p[0] > self.cols as f64 * self.pitch_mm
            || p[1] > self.rows as f64 * self.pitch_mm;
        let mut rgb = WHITE;
        if !outside {
            for &i in &self.by_tile[self.row(p[1]) * self.cols + self.col(p[0])] {
                let r = self.inks[i as usize].rect;
                if p[0] >= r[0] && p[0] <= r[2] && p[1] >= r[1] && p[1] <= r[3] {
                    rgb = self.inks[i as usize].rgb;
                }
            }
        }
        Drawn { rgb, owner: None }
    }

    fn segment_ends(&self, _state: &(), _agent: usize) -> SegmentEnds {
        SegmentEnds { tail: 0.0, black_red: 0.0, blue_black: 0.0, p: 0.0, head: 0.0 }
    }
}

/// Options of a run on the printed map.
#[derive(Clone, Debug, PartialEq)]
pub struct PrintedOptions {
    /// Seed, run index, robot parameters, contact slow-down (the referee's settings are unused).
    pub sim: SimOptions,
    pub style: PrintStyle,
    /// Each robot's start heading (instance order; missing ones face right).
    pub headings: Vec<Dir>,
    /// The run stops when every program has ended and every robot stands still, or at this
    /// time.
    pub max_s: f64,
}

impl Default for PrintedOptions {
    fn default() -> Self {
        PrintedOptions { sim: SimOptions::default(), style: PrintStyle::default(), headings: Vec::new(), max_s: 600.0 }
    }
}

/// A run on the printed map: every robot's pose at every simulation step (`t = k * dt_s`, from
/// `t = 0`, the moment the programs are started), and when each program started (the start
/// noise).
#[derive(Clone, Debug, PartialEq)]
pub struct PrintedRun {
    pub dt_s: f64,
    pub poses: Vec<Vec<Pose>>,
    pub program_start_s: Vec<f64>,
    pub final_poses: Vec<FinalPose>,
    /// Robot pairs that touched (count of steps in contact, summed over robots).
    pub contact_steps: u64,
}

/// Runs robot i's `programs[i]` on the printed map of `instance`, each robot on its start tile
/// facing `opts.headings[i]`, with the twin's `noise`.
pub fn simulate_printed(
    instance: &Instance,
    programs: &[Program],
    noise: &NoiseConfig,
    opts: &PrintedOptions,
) -> PrintedRun {
    let controllers: Vec<Box<dyn Controller>> =
        programs.iter().map(|p| Box::new(Interpreter::new(p)) as Box<dyn Controller>).collect();
    simulate_printed_controlled(instance, controllers, noise, opts)
}

/// [`simulate_printed`] with robot i's actions from `controllers[i]` (see [`crate::controller`]).
pub fn simulate_printed_controlled<'c>(
    instance: &Instance,
    controllers: Vec<Box<dyn Controller + 'c>>,
    noise: &NoiseConfig,
    opts: &PrintedOptions,
) -> PrintedRun {
    let world = PrintedWorld::new(instance, &opts.style);
    let params = &opts.sim.robot;
    let dt = params.dt_s.max(1e-4);
    let n = instance.agents.len().min(controllers.len());
    let carry_mm = params.sensors.line_forward_mm + opts.style.line_mm / 2.0;
    let mut poses = Vec::with_capacity(n);
    let mut robots = Vec::with_capacity(n);
    for ((i, a), controller) in instance.agents.iter().take(n).enumerate().zip(controllers) {
        let rn = RobotNoise::new(noise, opts.sim.seed, opts.sim.run_index, i as u64);
        let at = centre_mm(a.start, opts.style.pitch_mm);
        let heading = heading_rad(opts.headings.get(i).copied().unwrap_or(Dir::Right));
        poses.push(Pose {
            x_mm: at[0] + rn.placement_mm[0],
            y_mm: at[1] + rn.placement_mm[1],
            theta_rad: heading + rn.placement_rad,
        });
        robots.push(SimRobot {
            wheels: Wheels::default(),
            firmware: Firmware::new(params),
            controller,
            start_at_s: rn.start_delay_s,
            noise: rn,
            reading: Reading { line_mask: 0, color: Color::White, owner_line: None, owner_color: None },
            in_contact: false,
        });
    }
    let program_start_s = robots.iter().map(|r| r.start_at_s).collect();
    let mut history: Vec<Vec<Pose>> = poses.iter().map(|p| vec![*p]).collect();
    let mut contacts = Contacts::new(n);
    let mut in_contact = vec![false; n];
    let mut moving = vec![false; n];
    let impeded = vec![false; n];
    let mut contact_steps = 0u64;
    let steps = (opts.max_s / dt).ceil() as u64;
    for k in 0..steps {
        let t = k as f64 * dt;
        for (robot, pose) in robots.iter_mut().zip(&poses) {
            robot.reading = params.sensors.read(&world, &(), pose);
        }
        let done = robots.iter().all(|r| r.firmware.activity == Activity::Ended && r.wheels.stopped());
        if done && k > 0 {
            break;
        }
        for robot in robots.iter_mut() {
            let seen = robot.firmware.intersections;
            control(robot, params, noise, t);
            if robot.firmware.intersections != seen {
                // At the crossing: drive on until the body centre is over it.
                let v = robot.firmware.line_speed_mm_s;
                robot.firmware.activity = Activity::Move { remaining_mm: carry_mm, speed_mm_s: v };
                robot.firmware.done = false;
                robot.wheels.command(v, 0.0, params.track_mm);
            }
        }
        for ((robot, pose), m) in robots.iter_mut().zip(poses.iter_mut()).zip(moving.iter_mut()) {
            let (l, r) = robot.wheels.advance(dt, params.accel_mm_s2, params.max_speed_mm_s);
            let mut f = robot.noise.speed_factor(noise, t);
            *m = ((l + r) / 2.0 * f).abs() > 1e-6;
            if robot.in_contact {
                f *= opts.sim.contact_slow;
            }
            let (l, r) = (l * f, r * f);
            integrate(pose, l, r, params.track_mm, dt);
            after_motion(robot, (l + r) / 2.0 * dt, (l - r) / params.track_mm * dt);
        }
        contacts.resolve(&mut poses, params.radius_mm, &mut in_contact, &moving, &impeded, t + dt, dt, f64::INFINITY);
        for (robot, c) in robots.iter_mut().zip(&in_contact) {
            robot.in_contact = *c;
            contact_steps += *c as u64;
        }
        for (h, p) in history.iter_mut().zip(&poses) {
            h.push(*p);
        }
    }
    PrintedRun {
        dt_s: dt,
        poses: history,
        program_start_s,
        final_poses: poses
            .iter()
            .map(|p| FinalPose { x_mm: p.x_mm, y_mm: p.y_mm, heading_deg: p.heading_deg() })
            .collect(),
        contact_steps,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::classify::{classify, is_line};
    use ozomapf_core::formats::builtin::builtin;

    #[test]
    fn lines_crosses_and_marks_off_the_sensor_paths() {
        let instance = builtin("ordering").expect("builtin");
        let style = PrintStyle::default();
        let w = PrintedWorld::new(&instance, &style);
        let p = style.pitch_mm;
        let black = |q: Point| is_line(classify(w.drawn_at(&(), q).rgb));
        for (a, b) in instance.grid.edges() {
            let (ca, cb) = (centre_mm(a, p), centre_mm(b, p));
            let mid = [(ca[0] + cb[0]) / 2.0, (ca[1] + cb[1]) / 2.0];
            assert!(black(mid), "edge {a}-{b}");
        }
        for y in 0..instance.grid.height() as i32 {
            for x in 0..instance.grid.width() as i32 {
                let c = Cell::new(x, y);
                let m = centre_mm(c, p);
                // A cross at every free tile centre, wider than the sensor row (+-7.2 mm).
                for d in [[8.0, 0.0], [-8.0, 0.0], [0.0, 8.0], [0.0, -8.0]] {
                    assert_eq!(black([m[0] + d[0], m[1] + d[1]]), instance.grid.is_free(c), "{c}");
                }
                // Nothing but white 12 mm or more beside a tile's centre lines within the
                // sensors' reach (the marks sit further out).
                for q in [[12.0, 12.0], [-12.0, 12.0], [12.0, -12.0], [-12.0, -12.0], [12.0, 20.0], [20.0, -12.0]] {
                    assert!(!black([m[0] + q[0], m[1] + q[1]]), "{c} {q:?}");
                }
            }
        }
        let marks: Vec<&Ink> = w.inks.iter().filter(|i| i.rgb != BLACK).collect();
        assert_eq!(marks.len(), 2 * instance.agents.len());
        for ink in marks {
            let r = ink.rect;
            let tile = [(r[0] / p).floor(), (r[1] / p).floor()];
            let m = [(tile[0] + 0.5) * p, (tile[1] + 0.5) * p];
            let gap_x = (r[0] - m[0]).abs().min((r[2] - m[0]).abs());
            let gap_y = (r[1] - m[1]).abs().min((r[3] - m[1]).abs());
            assert!(gap_x > 12.0 && gap_y > 12.0, "{ink:?}");
        }
    }
}
