//! The display profile: every size (mm), time (s) and color the show compiler uses, with
//! defaults taken from the paper's prototype (Chudý, Popov, Surynek, sections 6.1 and 6.3;
//! `ozobot-facts.md`). Documented for users in `docs/profile.md`; read from TOML in
//! [`crate::profile_toml`].

use serde::{Deserialize, Serialize};

/// A color as `[r, g, b]`.
pub type Rgb = [u8; 3];

/// Sizes of the map and the lines on the display.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DisplayProfile {
    /// Side of one tile (prototype: 52 mm).
    pub tile_mm: f64,
    /// Width of the animated line (prototype and OzoMorph: 5 mm, about the 1/4 inch Ozobot asks).
    pub line_mm: f64,
    /// Width of a wall and of the perimeter (prototype: 2 mm).
    pub wall_mm: f64,
    /// Width of a tile border (prototype: 0.5 mm).
    pub border_mm: f64,
    /// Side of one cell of the checker pattern on a tile that is both a start and a goal.
    pub checker_mm: f64,
    /// Height of the agent name labels.
    pub label_mm: f64,
    /// Height of the countdown digits.
    pub countdown_mm: f64,
}

impl Default for DisplayProfile {
    fn default() -> Self {
        DisplayProfile {
            tile_mm: 52.0,
            line_mm: 5.0,
            wall_mm: 2.0,
            border_mm: 0.5,
            checker_mm: 13.0,
            label_mm: 7.0,
            countdown_mm: 30.0,
        }
    }
}

/// Animation timing (section 6.3: the segment is the trail of the planned position).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TimingProfile {
    /// Time for one plan step, one tile (prototype: 1.62 s, about 32 mm/s with 52 mm tiles).
    pub step_s: f64,
    /// Length of the visible trail, in moving time (prototype: 1.2 s).
    pub trail_s: f64,
}

impl Default for TimingProfile {
    fn default() -> Self {
        TimingProfile { step_s: 1.62, trail_s: 1.2 }
    }
}

/// Every color the show draws. Faint tints and light greys are chosen so the robots never read
/// them as lines (section 6.1: "very low opacity").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ColorProfile {
    /// The newest third of the trail (the robot slows down on it).
    pub head: Rgb,
    /// The middle third (the robot rides it at its normal speed).
    pub middle: Rgb,
    /// The oldest third (the robot speeds up on it).
    pub tail: Rgb,
    pub background: Rgb,
    pub wall: Rgb,
    pub border: Rgb,
    pub blocked: Rgb,
    /// Start tiles (prototype: faint green 235,255,235).
    pub start_tint: Rgb,
    /// Goal tiles (prototype: faint red 255,235,235).
    pub goal_tint: Rgb,
    /// The start flash (OzoMorph: full red).
    pub flash: Rgb,
    pub arrow: Rgb,
    pub label: Rgb,
    pub countdown: Rgb,
}

impl Default for ColorProfile {
    fn default() -> Self {
        ColorProfile {
            head: [0, 0, 255],
            middle: [0, 0, 0],
            tail: [255, 0, 0],
            background: [255, 255, 255],
            wall: [190, 190, 190],
            border: [225, 225, 225],
            blocked: [225, 225, 225],
            start_tint: [235, 255, 235],
            goal_tint: [255, 235, 235],
            flash: [255, 0, 0],
            arrow: [160, 160, 160],
            label: [170, 170, 170],
            countdown: [200, 200, 200],
        }
    }
}

/// Artificial intersections: short bars across the line where the robot's "follow line to next
/// intersection" ends and it re-reads the line color (section 6.3.2).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BarProfile {
    /// Bars per tile, 0 to 3 (prototype: at most 3).
    pub per_tile: u32,
    /// Length of a bar across the line (prototype: 25 mm).
    pub width_mm: f64,
    /// Thickness of a bar along the line.
    pub thickness_mm: f64,
    /// No bar closer than this (arc length) to a sharp corner or a U-turn point.
    pub clear_mm: f64,
}

impl Default for BarProfile {
    fn default() -> Self {
        BarProfile { per_tile: 3, width_mm: 25.0, thickness_mm: 5.0, clear_mm: 15.0 }
    }
}

/// The U-turn color code shown at a reversal (prototype: a 6.5 mm circle cycling red, yellow,
/// cyan, yellow every 42 ms, shown once). With `repeat = n > 0` the code is shown `n` more times:
/// each showing but the last lasts `repeat_after_s`, then the code is hidden for `repeat_gap_s`
/// (a robot that skipped the code still stands on it and reads the next showing afresh; one that
/// turned has driven away), the last lasts until the tail passes (docs/show.md, "U-turn codes").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct UturnProfile {
    pub radius_mm: f64,
    pub period_s: f64,
    pub colors: Vec<Rgb>,
    /// How many times the code is shown again after a gap (0: once, the prototype).
    pub repeat: u32,
    /// How long each showing but the last lasts.
    pub repeat_after_s: f64,
    /// How long the code is hidden between two showings.
    pub repeat_gap_s: f64,
}

/// At most this many showings again (`uturn.repeat`).
pub const MAX_UTURN_REPEAT: u32 = 8;

impl Default for UturnProfile {
    fn default() -> Self {
        UturnProfile {
            radius_mm: 6.5,
            period_s: 0.042,
            colors: vec![[255, 0, 0], [255, 255, 0], [0, 255, 255], [255, 255, 0]],
            repeat: 0,
            repeat_after_s: 0.3,
            repeat_gap_s: 0.1,
        }
    }
}

/// How a turn tile where the agent waits is drawn.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WaitTurn {
    /// A sharp corner through the tile centre: the robot stops on a straight piece.
    #[default]
    Corner,
    /// The quarter arc, as on any turn tile (the `paper` preset's; the prototype itself drew a chord
    /// here, docs/twin.md, "The paper's own plans").
    Arc,
}

/// Choices about the path geometry (docs/show.md, "Where the line ends; waits").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PathProfile {
    /// Length of the lead-in behind the start centre (at most half a tile).
    pub lead_in_mm: f64,
    /// How far the head runs ahead of the planned position (the robot's line-sensor offset, so
    /// that a robot stopping at the line end has its body centre on the tile centre). 0 = the
    /// prototype. At most half a tile.
    pub stop_lead_mm: f64,
    pub wait_turn: WaitTurn,
}

impl Default for PathProfile {
    fn default() -> Self {
        PathProfile { lead_in_mm: 26.0, stop_lead_mm: 0.0, wait_turn: WaitTurn::Corner }
    }
}

/// The robot: its body for the clearance check and its fixed program's color-to-speed table
/// (Algorithm 3), which the digital twin runs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotProfile {
    /// Body radius (OzoMorph plans the Evo with 15 mm).
    pub radius_mm: f64,
    pub speed_red_mm_s: f64,
    pub speed_black_mm_s: f64,
    pub speed_blue_mm_s: f64,
    pub speed_other_mm_s: f64,
    /// Time step of the sampled clearance check.
    pub clearance_dt_s: f64,
}

impl Default for RobotProfile {
    fn default() -> Self {
        RobotProfile {
            radius_mm: 15.0,
            speed_red_mm_s: 37.0,
            speed_black_mm_s: 30.0,
            speed_blue_mm_s: 23.0,
            speed_other_mm_s: 21.0,
            clearance_dt_s: 0.01,
        }
    }
}

/// What comes before t = 0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StartProfile {
    /// Countdown before the start (the page shows 3, 2, 1).
    pub countdown_s: f64,
    /// Whether to flash the whole screen before t = 0, for programs that wait until the surface
    /// turns red (as OzoMorph starts its robots).
    pub flash: bool,
    /// Length of the flash, the last part of the countdown (OzoMorph: 300 ms).
    pub flash_s: f64,
    /// Whether to show, before the countdown, an arrow on each start tile along the first move
    /// (the prototype does, so the robots are placed facing the right way).
    pub arrows: bool,
}

impl Default for StartProfile {
    fn default() -> Self {
        StartProfile { countdown_s: 3.0, flash: true, flash_s: 0.3, arrows: true }
    }
}

/// The closed loop's choices that depend on the display (docs/closed-loop.md, "The execution
/// monitor").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ClosedLoopProfile {
    /// How much closer (plan time) than the plan's spacing a robot waiting for another to leave a
    /// tile may come to it, measured between where the camera sees the two (0.2 s: about 6 mm at
    /// the prototype's speed; the plan keeps a tile between them).
    pub follow_slack_s: f64,
}

impl Default for ClosedLoopProfile {
    fn default() -> Self {
        ClosedLoopProfile { follow_slack_s: 0.2 }
    }
}

/// A display profile. `Profile::default()` is the `prototype` preset.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Profile {
    /// The profile's name (a preset's name unless the file gives another).
    pub name: String,
    /// The preset a TOML profile starts from; its own keys override the preset's.
    pub preset: String,
    pub display: DisplayProfile,
    pub timing: TimingProfile,
    pub colors: ColorProfile,
    pub bars: BarProfile,
    pub uturn: UturnProfile,
    pub path: PathProfile,
    pub robot: RobotProfile,
    pub start: StartProfile,
    pub closed_loop: ClosedLoopProfile,
}

impl Default for Profile {
    fn default() -> Self {
        Profile {
            name: "prototype".into(),
            preset: "prototype".into(),
            display: DisplayProfile::default(),
            timing: TimingProfile::default(),
            colors: ColorProfile::default(),
            bars: BarProfile::default(),
            uturn: UturnProfile::default(),
            path: PathProfile::default(),
            robot: RobotProfile::default(),
            start: StartProfile::default(),
            closed_loop: ClosedLoopProfile::default(),
        }
    }
}

/// The names of the presets, in the order `docs/profile.md` lists them.
pub const PRESETS: [&str; 5] = ["prototype", "large", "xlarge", "manual", "paper"];

impl Profile {
    /// A named preset: `prototype` (the paper's prototype, the default), `large` (tiles 1.5x,
    /// 78 mm, for big screens), `xlarge` (tiles 2x, 104 mm), `manual` (the prototype without the
    /// start flash, for robots started by hand), `paper` (the display and program of the paper's
    /// experiments where today's defaults differ: robots started by hand with no start flash, so
    /// the programs do not wait for one, and a wait on a turn tile drawn on the quarter arc, where
    /// the paper's robots sometimes left in the wrong orientation). `None` for an unknown name.
    pub fn preset(name: &str) -> Option<Profile> {
        let base = Profile::default();
        let mut p = match name {
            "prototype" => base,
            "large" => base.scale(1.5),
            "xlarge" => base.scale(2.0),
            "manual" => {
                let mut p = base;
                p.start.flash = false;
                p
            }
            "paper" => {
                let mut p = base;
                p.start.flash = false;
                p.path.wait_turn = WaitTurn::Arc;
                p
            }
            _ => return None,
        };
        p.name = name.to_string();
        p.preset = name.to_string();
        Some(p)
    }

    /// Scales the tile by `factor` and the step time with it, so that the animation speed
    /// `tile_mm / step_s` (and so the robot program's speed table) stays valid. The decorations
    /// drawn in proportion to a tile (checker cells, labels, the lead-in) scale too; what the
    /// robot itself meets (line and bar sizes, the U-turn code, the trail time, the sensor offset,
    /// the body radius) does not, because the robot does not change.
    pub fn scale(&self, factor: f64) -> Profile {
        let mut p = self.clone();
        p.display.tile_mm *= factor;
        p.timing.step_s *= factor;
        p.display.checker_mm *= factor;
        p.display.label_mm *= factor;
        p.path.lead_in_mm *= factor;
        p
    }

    /// The speed of the animation along a straight line (one tile per step).
    pub fn speed_mm_s(&self) -> f64 {
        self.display.tile_mm / self.timing.step_s
    }

    /// Checks that the values make a drawable show. Errs with the key (`section.key`) and the
    /// problem.
    pub fn check(&self) -> Result<(), (String, String)> {
        let d = &self.display;
        let half = d.tile_mm / 2.0;
        let positive = [
            ("display.tile_mm", d.tile_mm),
            ("display.line_mm", d.line_mm),
            ("display.checker_mm", d.checker_mm),
            ("timing.step_s", self.timing.step_s),
            ("timing.trail_s", self.timing.trail_s),
            ("bars.width_mm", self.bars.width_mm),
            ("bars.thickness_mm", self.bars.thickness_mm),
            ("uturn.period_s", self.uturn.period_s),
            ("uturn.repeat_after_s", self.uturn.repeat_after_s),
            ("uturn.repeat_gap_s", self.uturn.repeat_gap_s),
            ("robot.radius_mm", self.robot.radius_mm),
            ("robot.clearance_dt_s", self.robot.clearance_dt_s),
        ];
        for (key, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err((key.into(), format!("must be a number greater than 0, not {v}")));
            }
        }
        let non_negative = [
            ("display.wall_mm", d.wall_mm),
            ("display.border_mm", d.border_mm),
            ("display.label_mm", d.label_mm),
            ("display.countdown_mm", d.countdown_mm),
            ("bars.clear_mm", self.bars.clear_mm),
            ("uturn.radius_mm", self.uturn.radius_mm),
            ("path.lead_in_mm", self.path.lead_in_mm),
            ("path.stop_lead_mm", self.path.stop_lead_mm),
            ("robot.speed_red_mm_s", self.robot.speed_red_mm_s),
            ("robot.speed_black_mm_s", self.robot.speed_black_mm_s),
            ("robot.speed_blue_mm_s", self.robot.speed_blue_mm_s),
            ("robot.speed_other_mm_s", self.robot.speed_other_mm_s),
            ("start.countdown_s", self.start.countdown_s),
            ("start.flash_s", self.start.flash_s),
            ("closed_loop.follow_slack_s", self.closed_loop.follow_slack_s),
        ];
        for (key, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err((key.into(), format!("must be a number of at least 0, not {v}")));
            }
        }
        if d.line_mm >= d.tile_mm {
            return Err(("display.line_mm".into(), "must be narrower than a tile".into()));
        }
        if self.path.lead_in_mm > half {
            return Err(("path.lead_in_mm".into(), format!("must be at most half a tile ({half} mm)")));
        }
        if self.path.stop_lead_mm > half {
            return Err(("path.stop_lead_mm".into(), format!("must be at most half a tile ({half} mm)")));
        }
        if d.checker_mm < d.tile_mm / 16.0 {
            return Err((
                "display.checker_mm".into(),
                format!("must be at least 1/16 of a tile ({} mm)", d.tile_mm / 16.0),
            ));
        }
        if self.robot.clearance_dt_s < 0.001 {
            return Err(("robot.clearance_dt_s".into(), "must be at least 0.001 s".into()));
        }
        if self.bars.per_tile > 3 {
            return Err(("bars.per_tile".into(), format!("must be 0 to 3, not {}", self.bars.per_tile)));
        }
        if self.bars.width_mm > d.tile_mm {
            return Err(("bars.width_mm".into(), "must be at most a tile".into()));
        }
        if self.uturn.colors.is_empty() {
            return Err(("uturn.colors".into(), "must list at least one color".into()));
        }
        if self.uturn.repeat > MAX_UTURN_REPEAT {
            return Err(("uturn.repeat".into(), format!("must be 0 to {MAX_UTURN_REPEAT}, not {}", self.uturn.repeat)));
        }
        if self.start.flash && self.start.flash_s > self.start.countdown_s {
            return Err((
                "start.flash_s".into(),
                "must be at most start.countdown_s (the flash ends the countdown)".into(),
            ));
        }
        let (slow, fast) = (self.robot.speed_blue_mm_s, self.robot.speed_red_mm_s);
        let v = self.speed_mm_s();
        if !(slow < v && v < fast) {
            return Err((
                "timing.step_s".into(),
                format!(
                    "the animation speed tile_mm / step_s = {v:.2} mm/s must lie between the blue ({slow}) and \
                     red ({fast}) robot speeds, or the robots cannot keep up; scale tile and step together"
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_the_prototype_and_is_valid() {
        let p = Profile::default();
        assert_eq!(p, Profile::preset("prototype").unwrap());
        assert_eq!(p.display.tile_mm, 52.0);
        assert_eq!(p.timing.step_s, 1.62);
        assert!(p.check().is_ok());
        for name in PRESETS {
            assert!(Profile::preset(name).unwrap().check().is_ok(), "{name}");
        }
        assert!(Profile::preset("nope").is_none());
    }

    #[test]
    fn the_paper_preset_differs_from_the_default_only_in_the_papers_choices() {
        let paper = Profile::preset("paper").unwrap();
        assert!(!paper.start.flash);
        assert_eq!(paper.path.wait_turn, WaitTurn::Arc);
        let mut back = paper.clone();
        back.start.flash = true;
        back.path.wait_turn = WaitTurn::Corner;
        back.name = "prototype".into();
        back.preset = "prototype".into();
        assert_eq!(back, Profile::default());
    }

    #[test]
    fn scaling_keeps_the_animation_speed() {
        let p = Profile::default();
        let l = Profile::preset("large").unwrap();
        assert!((l.display.tile_mm - 78.0).abs() < 1e-9);
        assert!((l.timing.step_s - 2.43).abs() < 1e-9);
        assert!((l.speed_mm_s() - p.speed_mm_s()).abs() < 1e-9);
        assert_eq!(l.display.line_mm, p.display.line_mm);
        assert_eq!(l.robot, p.robot);
    }

    #[test]
    fn check_names_the_key() {
        let mut p = Profile::default();
        p.bars.per_tile = 4;
        assert_eq!(p.check().unwrap_err().0, "bars.per_tile");
        let mut p = Profile::default();
        p.display.tile_mm = 100.0;
        assert_eq!(p.check().unwrap_err().0, "timing.step_s");
        let mut p = Profile::default();
        p.timing.trail_s = f64::NAN;
        assert_eq!(p.check().unwrap_err().0, "timing.trail_s");
        let mut p = Profile::default();
        p.display.checker_mm = 1.0;
        assert_eq!(p.check().unwrap_err().0, "display.checker_mm");
        let mut p = Profile::default();
        p.closed_loop.follow_slack_s = -0.1;
        assert_eq!(p.check().unwrap_err().0, "closed_loop.follow_slack_s");
        let mut p = Profile::default();
        p.robot.clearance_dt_s = 1e-9;
        assert_eq!(p.check().unwrap_err().0, "robot.clearance_dt_s");
    }
}
