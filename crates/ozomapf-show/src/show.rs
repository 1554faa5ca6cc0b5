//! The show: the timed geometry of one run, as the page draws it and the digital twin reads it
//! (schema `ozomapf.show/1`, documented in `docs/show.md`).

use crate::clearance::ClearanceWarning;
use crate::map::MapGeometry;
use crate::primitive::{Point, Primitive};
use crate::profile::{Profile, Rgb};
use crate::segment::{Bar, SegmentKeyframes, UturnCode};
use crate::tight_uturns::TightUturnWarning;
use crate::unread::UnreadStretch;
use ozomapf_core::{Cell, Semantics};
use serde::{Deserialize, Serialize};

/// The schema name written into every show.
pub const SCHEMA: &str = "ozomapf.show/1";

/// What plan the show was made from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanInfo {
    pub title: String,
    pub semantics: Semantics,
    /// False only for a show made with `allow_invalid` from a plan the validator refused.
    pub valid: bool,
    pub sum_of_costs: Option<u64>,
    pub makespan: Option<u64>,
    /// Time steps of the longest path (the plan's horizon).
    pub steps: usize,
    /// `fnv1a64:<16 hex digits>` over a canonical text of the plan.
    pub digest: String,
}

/// A violation the validator found, kept so the page can mark it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Conflict {
    pub kind: String,
    /// Agent names.
    pub agents: Vec<String>,
    pub time: Option<usize>,
    pub cells: Vec<Cell>,
    pub message: String,
}

/// Size of the map on the display.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DisplayInfo {
    pub width_mm: f64,
    pub height_mm: f64,
    pub tile_mm: f64,
    pub line_mm: f64,
}

/// The segment colors by band.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BandColors {
    pub head: Rgb,
    pub middle: Rgb,
    pub tail: Rgb,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Flash {
    pub start_s: f64,
    pub end_s: f64,
    pub rgb: Rgb,
}

/// Where and how the countdown number is drawn (centred on `at`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Countdown {
    pub at: Point,
    pub size_mm: f64,
    pub rgb: Rgb,
}

/// The phases of the run (docs/show.md, "Time line").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Timeline {
    /// Start of the countdown (`-countdown_s`); before it is the placement phase.
    pub countdown_start_s: f64,
    pub flash: Option<Flash>,
    /// The end of the run: the longest path's steps times `step_s`, plus `trail_s`.
    pub t_end_s: f64,
    pub step_s: f64,
    pub trail_s: f64,
    pub countdown: Countdown,
}

/// The U-turn code's look.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UturnStyle {
    pub radius_mm: f64,
    pub period_s: f64,
    pub colors: Vec<Rgb>,
}

impl UturnStyle {
    /// The index of the code's color at `t_s` (the cycle counted from t = 0).
    pub fn color_index(&self, t_s: f64) -> usize {
        if self.colors.is_empty() || self.period_s.is_nan() || self.period_s <= 0.0 || !t_s.is_finite() {
            return 0;
        }
        ((t_s / self.period_s).floor() as i64).rem_euclid(self.colors.len() as i64) as usize
    }
}

/// One agent's part of the show.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AgentShow {
    pub name: String,
    pub index: usize,
    pub start: Cell,
    pub goal: Cell,
    /// The continuous path, primitives in arc-length order.
    pub path: Vec<Primitive>,
    /// Arc length of each distinct tile's centre, in visiting order.
    pub centres: Vec<f64>,
    pub s_min_mm: f64,
    pub s_max_mm: f64,
    pub keyframes: SegmentKeyframes,
    pub bars: Vec<Bar>,
    pub uturns: Vec<UturnCode>,
}

/// The show.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Show {
    pub schema: String,
    pub ozomapf_version: String,
    pub plan: PlanInfo,
    pub conflicts: Vec<Conflict>,
    pub profile: Profile,
    pub display: DisplayInfo,
    pub colors: BandColors,
    pub timeline: Timeline,
    pub uturn: UturnStyle,
    pub map: MapGeometry,
    pub agents: Vec<AgentShow>,
    pub clearance: Vec<ClearanceWarning>,
    /// Agents that turn back twice in a row (absent in shows written before it: none).
    #[serde(default)]
    pub tight_uturns: Vec<TightUturnWarning>,
    /// Stretches of a path longer than a tile without a bar, where the robot reads no speed
    /// (absent in shows written before it: none).
    #[serde(default)]
    pub unread_stretches: Vec<UnreadStretch>,
}
