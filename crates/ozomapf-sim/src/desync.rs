//! The hardware desynchronization study of the paper's section 5 in the twin: a rotation-aware
//! plan's per-robot primitive programs run on the printed map ([`crate::printed`]) with the
//! twin's noise; the end of every action is detected from the robot's pose (never from the
//! program's clock) and compared with the reference, every action lasting `action_s`.
//!
//! Observable events, per robot, from its poses: a move ends when the robot has stopped at the
//! next tile centre, a rotation when its heading has settled (the end of a stretch of motion); a
//! run of waits ends when the next motion starts. The reference time of each event: a move or a
//! rotation started as action i ends its motion at `i * action_s + (action_s - its padding
//! wait)`; a run of waits before action j ends at `j * action_s` (from the nominal program
//! start). An action's duration difference is how much the robot's lag behind the reference grew
//! over it (a run of k waits shares its growth equally); their sum over a robot's plan is its
//! lag at its last event. Trailing waits (no event) are not counted. The plan-duration
//! difference of a run is when the last robot's last event happened minus when it should have.
//!
//! [`calibrated`] is the profile the study runs by default: as the paper padded every action to
//! last exactly 1.86 s, it sets the grid pitch so that a move (line following with the wheels'
//! acceleration and braking, then its wait) lasts `action_s`, and the rotation's padding wait so
//! that a rotation does (to the delay block's 10 ms), both measured on a straight strip with the
//! noise off.

use crate::drive::{wrap_rad, Pose};
use crate::noise::NoiseConfig;
use crate::printed::{simulate_printed, PrintStyle, PrintedOptions};
use crate::robot::RobotParams;
use crate::runner::SimOptions;
use ozomapf_core::rotation::RotAction;
use ozomapf_core::{Instance, Plan};
use ozomapf_program::primitives::{primitive_programs, PrimitiveError, PrimitiveProfile, StartSignal};
use serde::Serialize;

/// The three action types of Table 2.
pub const ACTIONS: [&str; 3] = ["move", "rotate", "wait"];

/// One row of the study: an action type's duration differences from the reference, ms.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DesyncRow {
    pub action: String,
    pub count: u64,
    pub mean_ms: f64,
    pub min_ms: f64,
    pub max_ms: f64,
}

/// The result of a study on one instance.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DesyncStudy {
    /// Move, rotate, wait (a type the plan never uses has count 0 and mean 0).
    pub rows: Vec<DesyncRow>,
    /// Per run, the plan-duration difference, ms.
    pub plan_diff_ms: Vec<f64>,
    /// Robot runs whose motions did not match their plan (lost the line, collided): left out.
    pub unmatched: u64,
    /// The profile the programs were built with (pitch, waits).
    pub tile_mm: f64,
    pub move_wait_s: f64,
    pub rotate_wait_s: f64,
    pub action_s: f64,
}

/// The profile with the pitch and rotation wait set so that every action lasts `action_s` on
/// the twin's robot (see the module documentation); countdown start (a printed map shows no
/// flash; a flash start becomes a 0.5 s countdown).
pub fn calibrated(profile: &PrimitiveProfile, robot: &RobotParams) -> PrimitiveProfile {
    let mut p = *profile;
    countdown(&mut p);
    p.wheel_track_mm = robot.track_mm;
    let a = robot.accel_mm_s2.max(1e-6);
    let v = p.timing.move_speed_mm_s;
    // First guess: accelerating to v and braking from it cost v / a in all; then measured on a
    // straight strip (noise off) and corrected twice.
    p.tile_mm = (p.action_s - p.timing.move_wait_s - v / a) * v;
    for _ in 0..2 {
        let (move_s, rot_s) = measure(&p, robot);
        p.tile_mm += (p.action_s - move_s) * v;
        let turn_s = rot_s - p.timing.rotate_wait_s;
        p.timing.rotate_wait_s = (((p.action_s - turn_s) * 100.0).round() / 100.0).max(0.0);
    }
    p
}

/// One robot, noise off, on a 4 x 1 strip: forward, forward, left, right, forward. The period
/// of a move (from its motion's start to the next one's: what the program's timeline gives it,
/// braking included) and of a rotation.
fn measure(p: &PrimitiveProfile, robot: &RobotParams) -> (f64, f64) {
    use ozomapf_core::{Agent, Cell, Dir, Grid};
    let instance = Instance {
        title: "strip".into(),
        grid: Grid::open(4, 1),
        agents: vec![Agent { name: "a".into(), start: Cell::new(0, 0), goal: Cell::new(3, 0) }],
    };
    let acts = [RotAction::Forward, RotAction::Forward, RotAction::TurnLeft, RotAction::TurnRight, RotAction::Forward];
    let program = ozomapf_program::primitives::program_for(&acts, p);
    let opts = PrintedOptions {
        sim: SimOptions { robot: robot.clone(), ..SimOptions::default() },
        style: PrintStyle { pitch_mm: p.tile_mm, ..PrintStyle::default() },
        headings: vec![Dir::Right],
        max_s: 30.0,
    };
    let run = simulate_printed(&instance, &[program], &NoiseConfig::off(), &opts);
    let ms = motions(&run.poses[0], p.tile_mm);
    if ms.len() != acts.len() {
        return (p.action_s, p.action_s);
    }
    let period = |i: usize| (ms[i + 1].start_k - ms[i].start_k) as f64 * run.dt_s;
    (period(0), period(2))
}

fn countdown(p: &mut PrimitiveProfile) {
    if let StartSignal::Flash(_) = p.start {
        p.start = StartSignal::Countdown { countdown_s: 0.5 };
    }
}

/// A stretch of motion: first and last step index (poses k..=last+1 differ).
#[derive(Copy, Clone, Debug)]
struct Motion {
    start_k: usize,
    end_k: usize,
    moved_mm: f64,
    turned_rad: f64,
}

fn motions(poses: &[Pose], pitch_mm: f64) -> Vec<Motion> {
    let mut out: Vec<Motion> = Vec::new();
    let mut cur: Option<(usize, usize)> = None;
    let gap = 4;
    for k in 0..poses.len().saturating_sub(1) {
        let (a, b) = (poses[k], poses[k + 1]);
        let moving =
            (b.x_mm - a.x_mm).hypot(b.y_mm - a.y_mm) > 1e-4 || wrap_rad(b.theta_rad - a.theta_rad).abs() > 1e-6;
        if moving {
            cur = match cur {
                Some((s, e)) if k <= e + gap => Some((s, k)),
                Some((s, e)) => {
                    out.push(make(poses, s, e));
                    Some((k, k))
                }
                None => Some((k, k)),
            };
        }
    }
    if let Some((s, e)) = cur {
        out.push(make(poses, s, e));
    }
    // Only motions that are an action: a move covers half a pitch, a rotation 45 degrees.
    out.retain(|m| m.moved_mm > pitch_mm / 2.0 || m.turned_rad.abs() > std::f64::consts::FRAC_PI_4);
    out
}

fn make(poses: &[Pose], s: usize, e: usize) -> Motion {
    let (a, b) = (poses[s], poses[e + 1]);
    Motion {
        start_k: s,
        end_k: e + 1,
        moved_mm: (b.x_mm - a.x_mm).hypot(b.y_mm - a.y_mm),
        // Summed step by step: the pose's heading is wrapped to (-pi, pi].
        turned_rad: (s..=e).map(|k| wrap_rad(poses[k + 1].theta_rad - poses[k].theta_rad)).sum(),
    }
}

/// Per action of one robot: (action index, type index, duration difference s), and the
/// robot's last event (observed, reference; s), or `None` when its motions do not match.
type RobotDiffs = (Vec<(usize, f64)>, Option<(f64, f64)>);

fn robot_diffs(actions: &[RotAction], poses: &[Pose], dt: f64, profile: &PrimitiveProfile) -> Option<RobotDiffs> {
    let t = profile.action_s;
    let t0 = match profile.start {
        StartSignal::Countdown { countdown_s } => countdown_s,
        StartSignal::Flash(_) => 0.0,
    };
    let ms = motions(poses, profile.tile_mm);
    let last = actions.iter().rposition(|a| *a != RotAction::Wait);
    let Some(last) = last else { return Some((Vec::new(), None)) };
    let expected = actions.iter().filter(|a| **a != RotAction::Wait).count();
    if ms.len() != expected {
        return None;
    }
    let mut out = Vec::new();
    let mut lag = 0.0;
    let mut mi = 0;
    let mut waits: Vec<usize> = Vec::new();
    let mut last_event = None;
    for (i, a) in actions.iter().enumerate().take(last + 1) {
        if *a == RotAction::Wait {
            waits.push(i);
            continue;
        }
        let m = ms[mi];
        mi += 1;
        let is_move = *a == RotAction::Forward;
        if is_move != (m.moved_mm > profile.tile_mm / 2.0) || m.moved_mm > 1.5 * profile.tile_mm {
            return None;
        }
        if !waits.is_empty() {
            let obs = m.start_k as f64 * dt;
            let reference = t0 + i as f64 * t;
            let grow = (obs - reference) - lag;
            for _ in &waits {
                out.push((2, grow / waits.len() as f64));
            }
            lag = obs - reference;
            waits.clear();
        }
        let pad = if is_move { profile.timing.move_wait_s } else { profile.timing.rotate_wait_s };
        let obs = m.end_k as f64 * dt;
        let reference = t0 + i as f64 * t + (t - pad);
        out.push((if is_move { 0 } else { 1 }, (obs - reference) - lag));
        lag = obs - reference;
        last_event = Some((obs, reference));
    }
    Some((out, last_event))
}

/// Runs the study: `runs` runs (run indices `0..runs`, seed `seed`) of the plan's primitive
/// programs (built with `profile` as given; see [`calibrated`]) on the printed map.
pub fn desync_study(
    instance: &Instance,
    plan: &Plan,
    profile: &PrimitiveProfile,
    noise: &NoiseConfig,
    seed: u64,
    runs: u64,
) -> Result<DesyncStudy, PrimitiveError> {
    let mut profile = *profile;
    countdown(&mut profile);
    let agents = primitive_programs(instance, plan, &profile)?;
    let programs: Vec<_> = agents.iter().map(|a| a.program.clone()).collect();
    let length = agents.iter().map(|a| a.actions.len()).max().unwrap_or(0) as f64;
    let t0 = match profile.start {
        StartSignal::Countdown { countdown_s } => countdown_s,
        StartSignal::Flash(_) => 0.0,
    };
    let mut per_type: [Vec<f64>; 3] = [Vec::new(), Vec::new(), Vec::new()];
    let mut plan_diff_ms = Vec::new();
    let mut unmatched = 0;
    for run in 0..runs {
        let opts = PrintedOptions {
            sim: SimOptions { seed, run_index: run, ..SimOptions::default() },
            style: PrintStyle { pitch_mm: profile.tile_mm, ..PrintStyle::default() },
            headings: agents.iter().map(|a| a.heading).collect(),
            max_s: t0 + 2.0 + (length + 4.0) * profile.action_s * 1.5,
        };
        let r = simulate_printed(instance, &programs, noise, &opts);
        let mut last_obs = f64::NEG_INFINITY;
        let mut last_ref = f64::NEG_INFINITY;
        for (a, poses) in agents.iter().zip(&r.poses) {
            match robot_diffs(&a.actions, poses, r.dt_s, &profile) {
                Some((diffs, last)) => {
                    for (k, d) in diffs {
                        per_type[k].push(d * 1000.0);
                    }
                    if let Some((o, rf)) = last {
                        last_obs = last_obs.max(o);
                        last_ref = last_ref.max(rf);
                    }
                }
                None => unmatched += 1,
            }
        }
        if last_obs.is_finite() {
            plan_diff_ms.push((last_obs - last_ref) * 1000.0);
        }
    }
    let rows = ACTIONS
        .iter()
        .zip(&per_type)
        .map(|(name, v)| {
            let count = v.len() as u64;
            let (mean, min, max) = if v.is_empty() {
                (0.0, 0.0, 0.0)
            } else {
                (
                    v.iter().sum::<f64>() / v.len() as f64,
                    v.iter().copied().fold(f64::INFINITY, f64::min),
                    v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                )
            };
            DesyncRow { action: name.to_string(), count, mean_ms: mean, min_ms: min, max_ms: max }
        })
        .collect();
    Ok(DesyncStudy {
        rows,
        plan_diff_ms,
        unmatched,
        tile_mm: profile.tile_mm,
        move_wait_s: profile.timing.move_wait_s,
        rotate_wait_s: profile.timing.rotate_wait_s,
        action_s: profile.action_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::printed::{centre_mm, heading_rad, simulate_printed};
    use ozomapf_core::formats::builtin::builtin;
    use ozomapf_solve::rotation::{solve_rotations, StartHeadings};
    use ozomapf_solve::{SolveOptions, SolveOutcome};

    /// The rotation-aware solver's plan (no time limit: these maps take milliseconds), after the
    /// heading-aware validator accepted it with the cost the solver states.
    fn rotation_plan(name: &str) -> (Instance, Plan) {
        let instance = builtin(name).expect("builtin");
        let opts = SolveOptions { time_limit: None, ..SolveOptions::default() };
        let SolveOutcome::Solved { plan, cost, .. } = solve_rotations(&instance, &opts, &StartHeadings::Free) else {
            panic!("no plan for {name}")
        };
        let costs = ozomapf_core::rotation::validate_rotations(&instance, &plan, opts.semantics)
            .unwrap_or_else(|v| panic!("{name}: {v}"));
        assert_eq!(costs.sum_of_costs, cost, "{name}");
        (instance, plan)
    }

    #[test]
    fn noise_off_every_robot_reaches_its_goal_on_time() {
        for name in ["ordering", "2x2_1a"] {
            let (instance, plan) = rotation_plan(name);
            let profile = calibrated(&PrimitiveProfile::default(), &RobotParams::default());
            let agents = primitive_programs(&instance, &plan, &profile).unwrap();
            let programs: Vec<_> = agents.iter().map(|a| a.program.clone()).collect();
            let opts = PrintedOptions {
                style: PrintStyle { pitch_mm: profile.tile_mm, ..PrintStyle::default() },
                headings: agents.iter().map(|a| a.heading).collect(),
                max_s: 120.0,
                ..PrintedOptions::default()
            };
            let run = simulate_printed(&instance, &programs, &NoiseConfig::off(), &opts);
            let headings = ozomapf_core::rotation::headings_or_derived(&plan);
            for (i, a) in instance.agents.iter().enumerate() {
                let f = run.final_poses[i];
                let g = centre_mm(a.goal, profile.tile_mm);
                assert!((f.x_mm - g[0]).hypot(f.y_mm - g[1]) < 2.0, "{name} {}: {f:?} vs {g:?}", a.name);
                let want = heading_rad(*headings[i].last().unwrap()).to_degrees();
                let d = (f.heading_deg - want).rem_euclid(360.0);
                assert!(d.min(360.0 - d) < 2.0, "{name} {}: heading {} vs {want}", a.name, f.heading_deg);
            }
            // Every observed event within a few ms of its reference (k * action time): the 5 ms step,
            // the 10 ms delay block and the braking make up to 15 ms per action, 25 ms over a plan.
            for (a, poses) in agents.iter().zip(&run.poses) {
                let (diffs, _) = robot_diffs(&a.actions, poses, run.dt_s, &profile).expect("motions match");
                let mut lag = 0.0;
                for (_, d) in diffs {
                    lag += d;
                    assert!(d.abs() < 0.016, "{name} {}: an action off by {d} s", a.name);
                }
                assert!(lag.abs() < 0.025, "{name} {}: lag {lag} s", a.name);
            }
        }
    }

    #[test]
    fn study_seeded_and_noise_moves_it() {
        let (instance, plan) = rotation_plan("ordering");
        let profile = calibrated(&PrimitiveProfile::default(), &RobotParams::default());
        let off = desync_study(&instance, &plan, &profile, &NoiseConfig::off(), 1, 1).unwrap();
        for r in &off.rows {
            assert!(r.mean_ms.abs() < 10.0 && r.max_ms.abs() < 20.0 && r.min_ms.abs() < 20.0, "{r:?}");
        }
        let noise = NoiseConfig::default_noise();
        let a = desync_study(&instance, &plan, &profile, &noise, 7, 3).unwrap();
        let b = desync_study(&instance, &plan, &profile, &noise, 7, 3).unwrap();
        let c = desync_study(&instance, &plan, &profile, &noise, 8, 3).unwrap();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert_eq!(a.unmatched, 0);
        assert!(a.rows[0].count > 0 && a.rows.iter().all(|r| r.mean_ms.is_finite()));
    }
}
