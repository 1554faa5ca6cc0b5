//! Running the twin: [`simulate`] one run of a show with one program on every robot,
//! [`run_many`] Monte Carlo runs on all cores (results identical at any number of threads).
//!
//! One step (`dt_s`, 5 ms) at time t: the world is brought to t; every robot reads its sensors
//! and its firmware and program decide the wheel commands; the wheels accelerate, the speed
//! noise scales them and the poses are integrated; overlapping bodies are separated; the referee
//! looks every `observe_dt_s`; the trace records every `trace_dt_s`.

use crate::collision::Contacts;
use crate::controller::Controller;
use crate::drive::{integrate, Pose, Wheels};
use crate::firmware::{after_motion, control, Firmware};
use crate::noise::{NoiseConfig, RobotNoise};
use crate::outcome::{JudgeParams, Marks, Outcome, Referee, RobotWatch};
use crate::robot::{RobotParams, SimRobot};
use crate::sensors::{mask_text, Reading};
use crate::surface::{ShowWorld, World};
use crate::trace::{RobotTrace, Trace, TraceSample};
use ozomapf_program::{Color, Interpreter, Program};
use ozomapf_show::{ArenaLayout, Show};
use serde::Serialize;

/// Options of one run.
#[derive(Clone, Debug, PartialEq)]
pub struct SimOptions {
    pub seed: u64,
    pub run_index: u64,
    pub record_trace: bool,
    pub trace_dt_s: f64,
    pub robot: RobotParams,
    pub judge: JudgeParams,
    /// Bodies in contact move at this fraction of their speed.
    pub contact_slow: f64,
    /// When the simulation starts; default: 50 ms before the start flash (or before t = 0 when
    /// the show has no flash), the robots standing on their start tiles with their programs
    /// running.
    pub start_s: Option<f64>,
    /// The arena's screens, when the show spans several (docs/arena.md): the robots see nothing
    /// over the gaps between them.
    pub layout: Option<ArenaLayout>,
}

impl Default for SimOptions {
    fn default() -> Self {
        SimOptions {
            seed: 0,
            run_index: 0,
            record_trace: false,
            trace_dt_s: 0.05,
            robot: RobotParams::default(),
            judge: JudgeParams::default(),
            contact_slow: 0.5,
            start_s: None,
            layout: None,
        }
    }
}

/// Where a robot ended.
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct FinalPose {
    pub x_mm: f64,
    pub y_mm: f64,
    pub heading_deg: f64,
}

/// The result of one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunResult {
    pub seed: u64,
    pub run_index: u64,
    pub outcome: Outcome,
    pub final_poses: Vec<FinalPose>,
    pub trace: Option<Trace>,
    /// Simulated time from the start of the simulation to its end.
    pub sim_time_s: f64,
    /// Per robot: U-turns made, intersections reported and missed by the firmware (for
    /// diagnostics; the outcome never looks at them).
    pub uturns: Vec<u32>,
    pub intersections: Vec<u32>,
    /// Per robot, what the referee saw (episodes recovered from, the most it was ahead of or
    /// behind its segment).
    pub watch: Vec<RobotWatch>,
}

impl RunResult {
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }
}

/// One run of `show` with `program` on every robot.
pub fn simulate(show: &Show, program: &Program, noise: &NoiseConfig, opts: &SimOptions) -> RunResult {
    let world = ShowWorld::new(show).with_gaps(opts.layout.clone());
    let programs: Vec<&Program> = vec![program; show.agents.len()];
    simulate_in(&world, show, &programs, noise, opts)
}

/// One run of `show` where robot i runs `programs[i]` (a program per robot, as the earlier
/// deployment of section 5 loaded).
pub fn simulate_programs(show: &Show, programs: &[Program], noise: &NoiseConfig, opts: &SimOptions) -> RunResult {
    let world = ShowWorld::new(show).with_gaps(opts.layout.clone());
    let programs: Vec<&Program> = programs.iter().collect();
    simulate_in(&world, show, &programs, noise, opts)
}

/// One run on any world (what the sensors read): the robots start on the show's start tiles, and
/// the show's paths and goals are what the referee compares them with. A printed map (static
/// lines, per-robot programs) plugs in here as another [`World`].
pub fn simulate_in<W: World>(
    world: &W,
    show: &Show,
    programs: &[&Program],
    noise: &NoiseConfig,
    opts: &SimOptions,
) -> RunResult {
    let controllers: Vec<Box<dyn Controller>> =
        programs.iter().map(|p| Box::new(Interpreter::new(p)) as Box<dyn Controller>).collect();
    simulate_controlled(world, show, controllers, noise, opts)
}

/// One run where robot i's actions come from `controllers[i]` (see [`crate::controller`]): the
/// interpreter of a program, or a program outside Rust. [`simulate_in`] is this with an
/// interpreter per robot.
pub fn simulate_controlled<'c, W: World>(
    world: &W,
    show: &Show,
    controllers: Vec<Box<dyn Controller + 'c>>,
    noise: &NoiseConfig,
    opts: &SimOptions,
) -> RunResult {
    simulate_hooked(world, show, controllers, noise, opts, &mut NoHook)
}

/// What a run lets an outside loop do at every step (the closed-loop monitor,
/// `crate::closed_loop`): change the world's state after it is brought to t, and end the run.
pub trait RunHook<W: World> {
    /// The latest time the run may last to, given the open loop's (`t_end_s + settle_s`).
    fn stop_s(&self, open_loop_stop_s: f64) -> f64 {
        open_loop_stop_s
    }
    /// Called every step after the world is brought to `t_s`, before the robots read it.
    fn after_update(&mut self, _world: &W, _t_s: f64, _poses: &[Pose], _state: &mut W::State) {}
    /// Whether the run ends at `t_s` (before `stop_s`).
    fn done(&self, _t_s: f64) -> bool {
        false
    }
}

/// The open loop: no hook.
pub struct NoHook;

impl<W: World> RunHook<W> for NoHook {}

/// [`simulate_controlled`] with a [`RunHook`].
pub fn simulate_hooked<'c, W: World, H: RunHook<W>>(
    world: &W,
    show: &Show,
    controllers: Vec<Box<dyn Controller + 'c>>,
    noise: &NoiseConfig,
    opts: &SimOptions,
    hook: &mut H,
) -> RunResult {
    let params = &opts.robot;
    let dt = params.dt_s.max(1e-4);
    let n = show.agents.len().min(controllers.len());
    let flash_start = show.timeline.flash.as_ref().map_or(0.0, |f| f.start_s.min(0.0));
    let t0 = opts.start_s.unwrap_or(flash_start - 0.05);
    let t_stop = hook.stop_s(show.timeline.t_end_s + opts.judge.settle_s);
    let steps = ((t_stop - t0) / dt).ceil().max(0.0) as u64;

    let mut poses = Vec::with_capacity(n);
    let mut robots = Vec::with_capacity(n);
    for ((i, a), controller) in show.agents.iter().take(n).enumerate().zip(controllers) {
        let rn = RobotNoise::new(noise, opts.seed, opts.run_index, i as u64);
        let first = a.path.iter().find(|p| p.s0() <= 0.0 && p.s1() >= 0.0).or(a.path.first());
        let (at, heading) = first.map_or(([0.0, 0.0], 0.0), |p| (p.point_at(0.0), p.heading_deg_at(0.0)));
        poses.push(Pose {
            x_mm: at[0] + rn.placement_mm[0],
            y_mm: at[1] + rn.placement_mm[1],
            theta_rad: heading.to_radians() + rn.placement_rad,
        });
        robots.push(SimRobot {
            wheels: Wheels::default(),
            firmware: Firmware::new(params),
            controller,
            start_at_s: t0 + rn.start_delay_s,
            noise: rn,
            reading: Reading { line_mask: 0, color: Color::White, owner_line: None, owner_color: None },
            in_contact: false,
        });
    }

    let mut state = world.new_state();
    let mut referee = Referee::new(show, opts.judge.clone());
    let mut contacts = Contacts::new(n);
    let mut in_contact = vec![false; n];
    let mut intended = vec![0.0; n];
    let mut impeded = vec![false; n];
    let mut moving = vec![false; n];
    let mut before: Vec<Pose> = Vec::with_capacity(n);
    let observe_every = ((opts.judge.observe_dt_s / dt).round() as u64).max(1);
    let trace_every = ((opts.trace_dt_s / dt).round() as u64).max(1);
    let mut trace = opts.record_trace.then(|| Trace {
        dt_s: trace_every as f64 * dt,
        radius_mm: params.radius_mm,
        robots: show.agents.iter().take(n).map(|a| RobotTrace { name: a.name.clone(), samples: Vec::new() }).collect(),
    });

    let mut t = t0;
    for k in 0..=steps {
        t = t0 + k as f64 * dt;
        world.update(t, &mut state);
        hook.after_update(world, t, &poses, &mut state);
        for (robot, pose) in robots.iter_mut().zip(&poses) {
            robot.reading = params.sensors.read(world, &state, pose);
        }
        if k % observe_every == 0 {
            for (i, (robot, pose)) in robots.iter().zip(&poses).enumerate() {
                let marks = Marks::of(&robot.firmware);
                referee.observe(i, t, pose, &robot.reading, &world.segment_ends(&state, i), &marks);
            }
        }
        if let Some(tr) = trace.as_mut().filter(|_| k % trace_every == 0) {
            for ((robot, pose), rt) in robots.iter().zip(&poses).zip(tr.robots.iter_mut()) {
                rt.samples.push(TraceSample {
                    t_s: t,
                    x_mm: pose.x_mm,
                    y_mm: pose.y_mm,
                    heading_deg: pose.heading_deg(),
                    v_left_mm_s: robot.wheels.left_mm_s,
                    v_right_mm_s: robot.wheels.right_mm_s,
                    line: mask_text(robot.reading.line_mask, params.sensors.count()),
                    color: robot.reading.color.name(),
                    action: robot.firmware.doing(),
                    line_speed_mm_s: robot.firmware.line_speed_mm_s,
                    led: robot.controller.led_rgb().map(|[r, g, b]| format!("#{r:02x}{g:02x}{b:02x}")),
                });
            }
        }
        if k == steps || hook.done(t) {
            break;
        }
        for robot in robots.iter_mut() {
            control(robot, params, noise, t);
        }
        for ((robot, pose), want) in robots.iter_mut().zip(poses.iter_mut()).zip(intended.iter_mut()) {
            let (l, r) = robot.wheels.advance(dt, params.accel_mm_s2, params.max_speed_mm_s);
            let mut f = robot.noise.speed_factor(noise, t);
            *want = ((l + r) / 2.0 * f * dt).abs();
            before.push(*pose);
            if robot.in_contact {
                f *= opts.contact_slow;
            }
            let (l, r) = (l * f, r * f);
            integrate(pose, l, r, params.track_mm, dt);
            after_motion(robot, (l + r) / 2.0 * dt, (l - r) / params.track_mm * dt);
        }
        for (m, want) in moving.iter_mut().zip(&intended) {
            *m = *want > 1e-6;
        }
        if let Some(b) = contacts.resolve(
            &mut poses,
            params.radius_mm,
            &mut in_contact,
            &moving,
            &impeded,
            t + dt,
            dt,
            opts.judge.collision_block_s,
        ) {
            referee.collision(&b);
        }
        // Who was held back this step (moved less than a quarter of what its wheels drove).
        for ((imp, (p, b)), want) in impeded.iter_mut().zip(poses.iter().zip(&before)).zip(&intended) {
            let moved = ((p.x_mm - b.x_mm).powi(2) + (p.y_mm - b.y_mm).powi(2)).sqrt();
            *imp = *want > 1e-6 && moved < 0.25 * *want;
        }
        before.clear();
        for (robot, c) in robots.iter_mut().zip(&in_contact) {
            robot.in_contact = *c;
        }
    }

    let readings: Vec<Reading> = robots.iter().map(|r| r.reading).collect();
    RunResult {
        seed: opts.seed,
        run_index: opts.run_index,
        outcome: referee.outcome(&poses, &readings, t, &contacts.log),
        watch: (0..n).map(|i| referee.robot_watch(i)).collect(),
        final_poses: poses
            .iter()
            .map(|p| FinalPose { x_mm: p.x_mm, y_mm: p.y_mm, heading_deg: p.heading_deg() })
            .collect(),
        trace,
        sim_time_s: t - t0,
        uturns: robots.iter().map(|r| r.firmware.uturns).collect(),
        intersections: robots.iter().map(|r| r.firmware.intersections).collect(),
    }
}

/// `runs` runs (run indices `0..runs`) of one show and program with the same seed, on `threads`
/// threads (0: all cores). The results are in run order and the same at any number of threads.
pub fn run_many(
    show: &Show,
    program: &Program,
    noise: &NoiseConfig,
    seed: u64,
    runs: u64,
    threads: usize,
) -> Vec<RunResult> {
    let opts = SimOptions { seed, ..SimOptions::default() };
    run_many_with(show, program, noise, &opts, runs, threads)
}

/// [`run_many`] with options (`seed` from `opts`, `run_index` set per run).
pub fn run_many_with(
    show: &Show,
    program: &Program,
    noise: &NoiseConfig,
    opts: &SimOptions,
    runs: u64,
    threads: usize,
) -> Vec<RunResult> {
    let threads = if threads == 0 { std::thread::available_parallelism().map_or(1, |n| n.get()) } else { threads };
    let threads = threads.clamp(1, runs.max(1) as usize);
    let next = std::sync::atomic::AtomicU64::new(0);
    let mut results: Vec<(u64, RunResult)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut out = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        if i >= runs {
                            break;
                        }
                        let o = SimOptions { run_index: i, ..opts.clone() };
                        out.push((i, simulate(show, program, noise, &o)));
                    }
                    out
                })
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap_or_default()).collect()
    });
    results.sort_by_key(|(i, _)| *i);
    results.into_iter().map(|(_, r)| r).collect()
}
