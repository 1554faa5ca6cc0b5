//! Per-robot primitive programs: the earlier deployment of the paper's section 5 (Barták et al.
//! 2018). Each robot gets its own program that plays its rotation-aware plan step by step with
//! timed primitives on a printed grid: follow the line to the next intersection, rotate 90
//! degrees left or right, wait. Every action is padded to last the same time (Table 1: 1.86 s),
//! and all robots start together on a start signal.
//!
//! The timing is a [`PrimitiveProfile`] (TOML: [`PrimitiveProfile::from_toml`]). Its defaults
//! are Table 1 and the geometry it implies:
//!
//! - move: 35 mm/s, then 0.05 s: 1.81 s of line following cover 63.35 mm, so the default grid
//!   pitch `tile_mm` is 63.35 mm (a move lasts `tile_mm / move_speed + move_wait` = 1.86 s);
//! - rotate: 15 mm/s, then 0.85 s. A 90-degree turn on the spot moves each wheel a quarter of a
//!   circle of the wheel track's diameter: `pi / 4 * 23 mm` = 18.06 mm, 1.20 s at 15 mm/s, so the
//!   rotate action lasts 2.05 s, 0.19 s more than Table 1 says. Table 1 fits a turn of 1.01 s
//!   (15.2 mm of wheel travel at 15 mm/s). The defaults keep Table 1's numbers;
//!   [`PrimitiveProfile::durations`] reports each action's nominal length, and
//!   [`PrimitiveProfile::padded`] recomputes the waits so that every action lasts `action_s`
//!   under this geometry (rotate wait 0.66 s);
//! - wait: 1.86 s.
//!
//! Start signal ([`StartSignal`]): wait until the surface turns red (the screen's start flash,
//! as OzoMorph starts its robots), or a countdown: the program waits `countdown_s` after it is
//! started (by hand, all robots at once).

use crate::builders::{delay_s, wait_for_surface_color, PrimitiveTiming, SequenceBuilder};
use crate::color::Color;
use crate::model::Program;
use ozomapf_core::rotation::{actions, headings_or_derived, RotAction};
use ozomapf_core::{Cell, Dir, Instance, Plan};
use std::f64::consts::PI;
use thiserror::Error;

/// Ozobot Evo's wheel track (Ozobot's `ozobot-evo` 0.3.2, `driver/shared.py`).
pub const EVO_WHEEL_TRACK_MM: f64 = 23.0;

/// How all robots start together.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StartSignal {
    /// Wait until the surface shows this colour (the screen's full red flash).
    Flash(Color),
    /// Wait this long after the program starts.
    Countdown { countdown_s: f64 },
}

/// The timing of a primitive program and the printed grid it runs on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PrimitiveProfile {
    /// Pitch of the printed grid: the distance between two neighbouring intersections.
    pub tile_mm: f64,
    /// The robot's wheel track (for how far the wheels travel in a turn).
    pub wheel_track_mm: f64,
    /// Speeds and padding waits (Table 1).
    pub timing: PrimitiveTiming,
    /// The time every action is meant to last (Table 1: 1.86 s).
    pub action_s: f64,
    pub start: StartSignal,
}

impl Default for PrimitiveProfile {
    fn default() -> PrimitiveProfile {
        PrimitiveProfile {
            tile_mm: 63.35,
            wheel_track_mm: EVO_WHEEL_TRACK_MM,
            timing: PrimitiveTiming::TABLE_1,
            action_s: 1.86,
            start: StartSignal::Flash(Color::Red),
        }
    }
}

/// The nominal lengths of the three actions under a profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActionDurations {
    pub move_s: f64,
    pub rotate_s: f64,
    pub wait_s: f64,
}

/// A problem with a timing profile or a plan.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PrimitiveError {
    #[error("bad timing profile: {0}")]
    Profile(String),
    #[error("agent '{agent}': {message}")]
    Plan { agent: String, message: String },
    #[error("the plan has {plan} paths, the instance {instance} agents")]
    AgentCount { plan: usize, instance: usize },
}

impl PrimitiveProfile {
    /// How far each wheel travels in a 90-degree turn on the spot: `pi / 4 * wheel_track_mm`.
    pub fn quarter_turn_mm(&self) -> f64 {
        PI / 4.0 * self.wheel_track_mm
    }

    /// The nominal length of each action: line following `tile_mm` at the move speed, turning
    /// [`Self::quarter_turn_mm`] at the rotate speed, each plus its wait; the wait action.
    pub fn durations(&self) -> ActionDurations {
        let t = &self.timing;
        ActionDurations {
            move_s: self.tile_mm / t.move_speed_mm_s + t.move_wait_s,
            rotate_s: self.quarter_turn_mm() / t.rotate_speed_mm_s + t.rotate_wait_s,
            wait_s: t.wait_s,
        }
    }

    /// This profile with the waits recomputed so that every action lasts `action_s` nominally
    /// (rounded to the delay block's 10 ms). Fails where a motion alone takes longer.
    pub fn padded(&self) -> Result<PrimitiveProfile, PrimitiveError> {
        let mut p = *self;
        let round = |s: f64| (s * 100.0).round() / 100.0;
        p.timing.move_wait_s = round(self.action_s - self.tile_mm / self.timing.move_speed_mm_s);
        p.timing.rotate_wait_s = round(self.action_s - self.quarter_turn_mm() / self.timing.rotate_speed_mm_s);
        p.timing.wait_s = round(self.action_s);
        if p.timing.move_wait_s < 0.0 || p.timing.rotate_wait_s < 0.0 {
            return Err(PrimitiveError::Profile(format!(
                "a move ({:.2} s) or a turn ({:.2} s) alone takes longer than action_s = {} s",
                self.tile_mm / self.timing.move_speed_mm_s,
                self.quarter_turn_mm() / self.timing.rotate_speed_mm_s,
                self.action_s
            )));
        }
        Ok(p)
    }

    /// Every number positive and finite (waits may be 0).
    pub fn check(&self) -> Result<(), PrimitiveError> {
        let t = &self.timing;
        let positive = [
            ("tile_mm", self.tile_mm),
            ("wheel_track_mm", self.wheel_track_mm),
            ("move_speed_mm_s", t.move_speed_mm_s),
            ("rotate_speed_mm_s", t.rotate_speed_mm_s),
            ("action_s", self.action_s),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(PrimitiveError::Profile(format!("{name} = {v} must be a positive number")));
            }
        }
        let mut waits = vec![("move_wait_s", t.move_wait_s), ("rotate_wait_s", t.rotate_wait_s), ("wait_s", t.wait_s)];
        if let StartSignal::Countdown { countdown_s } = self.start {
            waits.push(("countdown_s", countdown_s));
        }
        for (name, v) in waits {
            if !(v.is_finite() && v >= 0.0) {
                return Err(PrimitiveError::Profile(format!("{name} = {v} must be a number >= 0")));
            }
        }
        Ok(())
    }

    /// Reads a profile from TOML; every key is optional and defaults to Table 1:
    ///
    /// ```toml
    /// tile_mm = 63.35
    /// wheel_track_mm = 23.0
    /// move_speed_mm_s = 35.0
    /// move_wait_s = 0.05
    /// rotate_speed_mm_s = 15.0
    /// rotate_wait_s = 0.85
    /// wait_s = 1.86
    /// action_s = 1.86
    /// pad_to_action = false   # true: recompute the waits so every action lasts action_s
    /// start = "flash"         # or "countdown"
    /// flash_color = "red"
    /// countdown_s = 3.0
    /// ```
    pub fn from_toml(text: &str) -> Result<PrimitiveProfile, PrimitiveError> {
        let bad = |m: String| PrimitiveError::Profile(m);
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| bad(e.message().to_string()))?;
        let mut p = PrimitiveProfile::default();
        let (mut start, mut color, mut countdown_s, mut pad) = ("flash".to_string(), Color::Red, 3.0, false);
        for (key, value) in &table {
            let num = || -> Result<f64, PrimitiveError> {
                value
                    .as_float()
                    .or_else(|| value.as_integer().map(|i| i as f64))
                    .ok_or_else(|| bad(format!("{key} must be a number")))
            };
            match key.as_str() {
                "tile_mm" => p.tile_mm = num()?,
                "wheel_track_mm" => p.wheel_track_mm = num()?,
                "move_speed_mm_s" => p.timing.move_speed_mm_s = num()?,
                "move_wait_s" => p.timing.move_wait_s = num()?,
                "rotate_speed_mm_s" => p.timing.rotate_speed_mm_s = num()?,
                "rotate_wait_s" => p.timing.rotate_wait_s = num()?,
                "wait_s" => p.timing.wait_s = num()?,
                "action_s" => p.action_s = num()?,
                "countdown_s" => countdown_s = num()?,
                "pad_to_action" => {
                    pad = value.as_bool().ok_or_else(|| bad("pad_to_action must be true or false".into()))?
                }
                "start" => start = value.as_str().ok_or_else(|| bad("start must be a string".into()))?.to_string(),
                "flash_color" => {
                    let s = value.as_str().ok_or_else(|| bad("flash_color must be a string".into()))?;
                    color = Color::ALL
                        .into_iter()
                        .find(|c| c.name() == s.to_ascii_lowercase())
                        .ok_or_else(|| bad(format!("unknown flash_color '{s}'")))?;
                }
                other => return Err(bad(format!("unknown key '{other}'"))),
            }
        }
        p.start = match start.as_str() {
            "flash" => StartSignal::Flash(color),
            "countdown" => StartSignal::Countdown { countdown_s },
            other => return Err(bad(format!("start = '{other}': expected \"flash\" or \"countdown\""))),
        };
        p.check()?;
        if pad {
            p = p.padded()?;
        }
        Ok(p)
    }
}

/// One robot's primitive program, with where and how to place the robot.
#[derive(Debug, Clone, PartialEq)]
pub struct AgentProgram {
    /// The instance agent's name (the file is named after it).
    pub name: String,
    pub start: Cell,
    /// The heading to place the robot in.
    pub heading: Dir,
    /// The plan's actions, one per time step.
    pub actions: Vec<RotAction>,
    pub program: Program,
}

/// The program that plays these actions: the start signal, then one primitive per action.
pub fn program_for(actions: &[RotAction], profile: &PrimitiveProfile) -> Program {
    let t = &profile.timing;
    let mut b = SequenceBuilder::new();
    b = match profile.start {
        StartSignal::Flash(color) => b.push(wait_for_surface_color(color)),
        StartSignal::Countdown { countdown_s } => b.push(delay_s(countdown_s)),
    };
    for a in actions {
        b = match a {
            RotAction::Forward => b.forward_to_next_intersection(t),
            RotAction::TurnLeft => b.turn_left(t),
            RotAction::TurnRight => b.turn_right(t),
            RotAction::Wait => b.wait(t),
        };
    }
    b.build()
}

/// One primitive program per instance agent, in instance order, from a rotation-aware plan.
/// A plan without headings gets them from its moves
/// ([`ozomapf_core::rotation::derive_headings`]); a step that is not one action (a move around
/// a corner without turning first) is an error naming the agent and the time. The plan should
/// be valid ([`ozomapf_core::rotation::validate_rotations`]); only the per-agent actions are
/// checked here.
pub fn primitive_programs(
    instance: &Instance,
    plan: &Plan,
    profile: &PrimitiveProfile,
) -> Result<Vec<AgentProgram>, PrimitiveError> {
    profile.check()?;
    let n = instance.agents.len();
    if plan.paths.len() != n {
        return Err(PrimitiveError::AgentCount { plan: plan.paths.len(), instance: n });
    }
    let headings = headings_or_derived(plan);
    let named = plan.paths.iter().any(|p| p.name.is_some());
    let mut out = Vec::with_capacity(n);
    for (i, agent) in instance.agents.iter().enumerate() {
        let k = if named {
            plan.paths.iter().position(|p| p.name.as_deref() == Some(agent.name.as_str())).ok_or_else(|| {
                PrimitiveError::Plan { agent: agent.name.clone(), message: "the plan has no path for it".into() }
            })?
        } else {
            i
        };
        let cells = &plan.paths[k].cells;
        let h = headings.get(k).filter(|h| h.len() == cells.len() && !h.is_empty()).ok_or_else(|| {
            PrimitiveError::Plan { agent: agent.name.clone(), message: "its headings are not one per position".into() }
        })?;
        let mut acts = Vec::with_capacity(cells.len());
        for (s, a) in actions(cells, h).into_iter().enumerate() {
            acts.push(a.ok_or_else(|| PrimitiveError::Plan {
                agent: agent.name.clone(),
                message: format!(
                    "the step to t={} ({} facing {:?} -> {} facing {:?}) is not one primitive; plan with rotations (ozomapf solve --rotations)",
                    s + 1,
                    cells[s],
                    h[s],
                    cells[s + 1],
                    h[s + 1]
                ),
            })?);
        }
        let program = program_for(&acts, profile);
        out.push(AgentProgram { name: agent.name.clone(), start: cells[0], heading: h[0], actions: acts, program });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_1_defaults_and_how_they_fit() {
        let p = PrimitiveProfile::default();
        let d = p.durations();
        assert!((d.move_s - 1.86).abs() < 1e-9, "{d:?}");
        assert!((p.quarter_turn_mm() - 18.06).abs() < 0.01);
        assert!((d.rotate_s - 2.054).abs() < 0.001, "{d:?}");
        assert_eq!(d.wait_s, 1.86);
        let q = p.padded().unwrap();
        assert_eq!(q.timing.move_wait_s, 0.05);
        assert_eq!(q.timing.rotate_wait_s, 0.66);
        assert!((q.durations().rotate_s - 1.86).abs() < 0.006);
    }

    #[test]
    fn toml_profiles() {
        assert_eq!(PrimitiveProfile::from_toml("").unwrap(), PrimitiveProfile::default());
        let p = PrimitiveProfile::from_toml("tile_mm = 52\nstart = \"countdown\"\ncountdown_s = 5\n").unwrap();
        assert_eq!(p.tile_mm, 52.0);
        assert_eq!(p.start, StartSignal::Countdown { countdown_s: 5.0 });
        let p = PrimitiveProfile::from_toml("pad_to_action = true").unwrap();
        assert_eq!(p.timing.rotate_wait_s, 0.66);
        for bad in ["tile_mm = -1", "speed = 3", "start = \"later\"", "move_wait_s = \"x\"", "flash_color = \"pink\""] {
            assert!(PrimitiveProfile::from_toml(bad).is_err(), "{bad}");
        }
        let slow = PrimitiveProfile { action_s: 1.0, ..PrimitiveProfile::default() };
        assert!(slow.padded().is_err());
    }
}
