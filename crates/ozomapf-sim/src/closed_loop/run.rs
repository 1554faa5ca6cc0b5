//! The twin's closed loop: the simulated camera takes a frame every `1 / frame_rate_hz`, the
//! monitor decides on it `latency_s` later, and every robot's segment is drawn at its own show
//! time (its time map). A closed-loop run ends `settle_s` after every robot's show has reached
//! its end, or at the timeout, `timeout_factor * t_end_s + settle_s` (then the referee judges the
//! robots where they are).

use super::monitor::{Hold, Monitor, MonitorParams};
use super::pose_source::{CameraModel, ModelCamera, Observation, PoseSource};
use crate::controller::Controller;
use crate::drive::Pose;
use crate::noise::NoiseConfig;
use crate::runner::{simulate_hooked, RunHook, RunResult, SimOptions};
use crate::surface::{ShowState, ShowWorld};
use ozomapf_program::{Interpreter, Program};
use ozomapf_show::pwl::Keyframes;
use ozomapf_show::Show;
use serde::Serialize;
use std::collections::VecDeque;

/// How a closed-loop run is set up.
#[derive(Clone, Debug, PartialEq)]
pub struct ClosedLoopOptions {
    pub camera: CameraModel,
    pub monitor: MonitorParams,
    /// The run stops at the latest at `timeout_factor * t_end_s + settle_s`.
    pub timeout_factor: f64,
}

impl Default for ClosedLoopOptions {
    fn default() -> Self {
        ClosedLoopOptions { camera: CameraModel::default(), monitor: MonitorParams::default(), timeout_factor: 3.0 }
    }
}

/// One closed-loop run: the twin's result and each robot's time map.
#[derive(Clone, Debug, Serialize)]
pub struct ClosedLoopRun {
    pub result: RunResult,
    /// Per robot, `[wall_t_s, show_t_s]` keyframes from wall time 0 (the identity before).
    pub time_maps: Vec<Keyframes>,
    /// Per robot, the wall time its show stood still before its end.
    pub held_s: Vec<f64>,
    /// Whether the run stopped at the timeout (some robot's show never ended).
    pub timed_out: bool,
    /// The monitor's last decisions (why a robot whose show did not end was held).
    pub last_holds: Vec<Hold>,
}

struct Loop<'s> {
    monitor: Monitor,
    camera: &'s mut dyn PoseSource,
    pending: VecDeque<(f64, Vec<Observation>)>,
    last_holds: Vec<Hold>,
    next_frame_s: f64,
    ended_at_s: Option<f64>,
    settle_s: f64,
    timeout_factor: f64,
    t_end_s: f64,
}

impl<'a> RunHook<ShowWorld<'a>> for Loop<'_> {
    fn stop_s(&self, _open_loop_stop_s: f64) -> f64 {
        self.timeout_factor.max(1.0) * self.t_end_s + self.settle_s
    }

    fn after_update(&mut self, world: &ShowWorld<'a>, t_s: f64, poses: &[Pose], state: &mut ShowState) {
        if t_s < 0.0 {
            return;
        }
        // Each robot's show time now: what the camera sees drawn, and what the display draws. The
        // monitor's decisions below take effect from the next step on (a time map never goes back).
        let show_t: Vec<f64> = (0..state.ends.len()).map(|i| self.monitor.show_time(i, t_s)).collect();
        if t_s + 1e-9 >= self.next_frame_s {
            let frame = self.camera.frame(t_s, poses, &show_t);
            self.pending.push_back((t_s + self.camera.latency_s(), frame));
            self.next_frame_s += self.camera.frame_dt_s();
        }
        while self.pending.front().is_some_and(|(due, _)| *due <= t_s + 1e-9) {
            if let Some((_, frame)) = self.pending.pop_front() {
                self.last_holds = self.monitor.observe(t_s, &frame);
            }
        }
        for (i, tau) in show_t.into_iter().enumerate() {
            world.set_agent_time(state, i, tau);
        }
        // The U-turn codes keep cycling while a held robot's code is shown after t_end_s.
        let ci = world.show.uturn.color_index(t_s);
        state.uturn_rgb = world.show.uturn.colors.get(ci).copied().unwrap_or([0, 0, 0]);
        if self.ended_at_s.is_none() && self.monitor.all_ended() {
            self.ended_at_s = Some(t_s);
        }
    }

    fn done(&self, t_s: f64) -> bool {
        self.ended_at_s.is_some_and(|e| t_s >= e + self.settle_s)
    }
}

/// One closed-loop run of `show` with `program` on every robot, the camera's error model
/// (`cl.camera`) its pose source.
pub fn simulate_closed_loop(
    show: &Show,
    program: &Program,
    noise: &NoiseConfig,
    opts: &SimOptions,
    cl: &ClosedLoopOptions,
) -> ClosedLoopRun {
    let mut camera = ModelCamera::new(cl.camera.clone(), show.agents.len(), opts.seed, opts.run_index);
    simulate_closed_loop_with(show, program, noise, opts, cl, &mut camera)
}

/// One closed-loop run with observations from `source` (`cl.camera` unused).
pub fn simulate_closed_loop_with(
    show: &Show,
    program: &Program,
    noise: &NoiseConfig,
    opts: &SimOptions,
    cl: &ClosedLoopOptions,
    source: &mut dyn PoseSource,
) -> ClosedLoopRun {
    let world = ShowWorld::new(show);
    let controllers: Vec<Box<dyn Controller>> =
        show.agents.iter().map(|_| Box::new(Interpreter::new(program)) as Box<dyn Controller>).collect();
    let monitor = Monitor::new(show, MonitorParams { radius_mm: opts.robot.radius_mm, ..cl.monitor.clone() });
    let mut hook = Loop {
        monitor,
        camera: source,
        pending: VecDeque::new(),
        last_holds: Vec::new(),
        next_frame_s: 0.0,
        ended_at_s: None,
        settle_s: opts.judge.settle_s,
        timeout_factor: cl.timeout_factor,
        t_end_s: show.timeline.t_end_s,
    };
    let result = simulate_hooked(&world, show, controllers, noise, opts, &mut hook);
    let t_last = result.sim_time_s + opts.start_s.unwrap_or(0.0).min(0.0);
    for i in 0..show.agents.len() {
        hook.monitor.show_time(i, t_last.max(0.0));
    }
    let time_maps = hook.monitor.time_maps();
    let held_s = time_maps.iter().map(held_before_end).collect();
    ClosedLoopRun { result, time_maps, held_s, timed_out: hook.ended_at_s.is_none(), last_holds: hook.last_holds }
}

/// The wall time a map stands still before it reaches its last value.
fn held_before_end(map: &Keyframes) -> f64 {
    let k = &map.0;
    let end = k.last().map_or(0.0, |p| p[1]);
    k.windows(2).filter(|w| w[1][1] - w[0][1] < 1e-9 && w[0][1] < end - 1e-9).map(|w| w[1][0] - w[0][0]).sum()
}

/// `runs` closed-loop runs (run indices `0..runs`) on `threads` threads (0: all cores), in run
/// order and the same at any number of threads.
pub fn run_many_closed_loop(
    show: &Show,
    program: &Program,
    noise: &NoiseConfig,
    opts: &SimOptions,
    cl: &ClosedLoopOptions,
    runs: u64,
    threads: usize,
) -> Vec<ClosedLoopRun> {
    let threads = if threads == 0 { std::thread::available_parallelism().map_or(1, |n| n.get()) } else { threads };
    let threads = threads.clamp(1, runs.max(1) as usize);
    let next = std::sync::atomic::AtomicU64::new(0);
    let mut out: Vec<(u64, ClosedLoopRun)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        if i >= runs {
                            break;
                        }
                        let o = SimOptions { run_index: i, ..opts.clone() };
                        mine.push((i, simulate_closed_loop(show, program, noise, &o, cl)));
                    }
                    mine
                })
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().unwrap_or_default()).collect()
    });
    out.sort_by_key(|(i, _)| *i);
    out.into_iter().map(|(_, r)| r).collect()
}
