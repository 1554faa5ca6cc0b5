//! The replay of a run: per robot, at a fixed rate (20 Hz by default), its pose, wheel speeds,
//! what its sensors read and what it is doing, for the display page to draw the simulated robots
//! over the show (planned against actual positions). JSON-serialisable.

use serde::Serialize;

/// One robot at one time.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TraceSample {
    pub t_s: f64,
    pub x_mm: f64,
    pub y_mm: f64,
    pub heading_deg: f64,
    pub v_left_mm_s: f64,
    pub v_right_mm_s: f64,
    /// The line sensors, left to right, `1` where one sees a line.
    pub line: String,
    /// The colour under the colour sensor (as classified).
    pub color: &'static str,
    /// What the robot is doing: `follow_line`, `stop_motors`, `move`, `rotate`, `delay`,
    /// `uturn`, `turn`, `not_started`, `idle`, `ended`.
    pub action: &'static str,
    /// The line-following speed the program set.
    pub line_speed_mm_s: f64,
    /// The LEDs' colour (`#rrggbb`) once the program has set them.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub led: Option<String>,
}

/// One robot's replay.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RobotTrace {
    pub name: String,
    pub samples: Vec<TraceSample>,
}

/// The replay of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Trace {
    pub dt_s: f64,
    pub radius_mm: f64,
    pub robots: Vec<RobotTrace>,
}
