//! The noise sources of a run, each with its own switch and strengths, read from TOML
//! (`NoiseConfig::from_toml`, documented in docs/twin.md). Unknown keys and wrong types are errors
//! naming the source and the line.
//!
//! ```toml
//! [speed]                 # per-robot speed bias and jitter
//! enabled = true
//! bias_sd = 0.01          # sd of the robot's speed factor (1 %), drawn once per run
//! jitter_sd = 0.03        # sd of a piecewise-constant extra factor
//! jitter_period_s = 0.25  # how long each jitter value holds
//! ```

use crate::rng::Rng;
use ozomapf_core::InputError;
use serde::{Deserialize, Serialize};

/// Per-robot speed bias and jitter: the wheel speeds are multiplied by
/// `(1 + bias) * (1 + jitter(t))`, `bias ~ N(0, bias_sd)` once per run, `jitter ~ N(0,
/// jitter_sd)` redrawn every `jitter_period_s`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SpeedNoise {
    pub enabled: bool,
    pub bias_sd: f64,
    pub jitter_sd: f64,
    pub jitter_period_s: f64,
}

/// Slowing on curves: the forward speed is multiplied by `1 - slowdown * min(1, |curvature| *
/// 26 mm)` (a quarter arc of a 52 mm tile, radius 26 mm, slows by `slowdown`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CurveNoise {
    pub enabled: bool,
    pub slowdown: f64,
}

/// Colour misreads: each reading of the surface colour by the program is, with probability
/// `misread_p`, one of the seven other colours at random.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ColorNoise {
    pub enabled: bool,
    pub misread_p: f64,
}

/// Missed intersections: the firmware fails to report an intersection it drives over with
/// probability `miss_p` (it follows on without stopping, so the program reads no colour there).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IntersectionNoise {
    pub enabled: bool,
    pub miss_p: f64,
}

/// U-turn codes: a detected code is not executed with probability `skip_p`, or executed twice
/// (two half turns, so the robot faces the way it came) with probability `twice_p`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct UturnNoise {
    pub enabled: bool,
    pub skip_p: f64,
    pub twice_p: f64,
}

/// A wait on a turn (the paper, section 7.2: "when the robot was required to perform a wait
/// action on a turn, sometimes it oriented itself incorrectly" and "could not follow the path
/// segment that reappeared underneath it"): when the firmware stops at a line end while it was
/// following a curve (the segment's head stopped on an arc), with probability `wrong_p` it turns
/// on the spot by `angle_deg`, left or right at random, and stands across its line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WaitTurnNoise {
    pub enabled: bool,
    pub wrong_p: f64,
    pub angle_deg: f64,
}

/// A start that is not quite together: each robot starts its program after a delay uniform in
/// `[0, spread_s]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct StartNoise {
    pub enabled: bool,
    pub spread_s: f64,
}

/// Placement error: the robot is put down `N(0, position_sd_mm)` off its start centre on each
/// axis and `N(0, heading_sd_deg)` off its heading.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlacementNoise {
    pub enabled: bool,
    pub position_sd_mm: f64,
    pub heading_sd_deg: f64,
}

/// All noise sources of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NoiseConfig {
    pub speed: SpeedNoise,
    pub curve: CurveNoise,
    pub color: ColorNoise,
    pub intersection: IntersectionNoise,
    pub uturn: UturnNoise,
    pub wait_turn: WaitTurnNoise,
    pub start: StartNoise,
    pub placement: PlacementNoise,
}

impl Default for SpeedNoise {
    fn default() -> Self {
        SpeedNoise { enabled: true, bias_sd: 0.01, jitter_sd: 0.03, jitter_period_s: 0.25 }
    }
}
impl Default for CurveNoise {
    fn default() -> Self {
        CurveNoise { enabled: true, slowdown: 0.0 }
    }
}
impl Default for ColorNoise {
    fn default() -> Self {
        ColorNoise { enabled: true, misread_p: 0.005 }
    }
}
impl Default for IntersectionNoise {
    fn default() -> Self {
        IntersectionNoise { enabled: true, miss_p: 0.002 }
    }
}
impl Default for UturnNoise {
    fn default() -> Self {
        UturnNoise { enabled: true, skip_p: 0.005, twice_p: 0.0 }
    }
}
impl Default for WaitTurnNoise {
    fn default() -> Self {
        WaitTurnNoise { enabled: true, wrong_p: 0.25, angle_deg: 135.0 }
    }
}
impl Default for StartNoise {
    fn default() -> Self {
        StartNoise { enabled: true, spread_s: 0.1 }
    }
}
impl Default for PlacementNoise {
    fn default() -> Self {
        PlacementNoise { enabled: true, position_sd_mm: 1.0, heading_sd_deg: 2.0 }
    }
}

impl Default for NoiseConfig {
    /// [`NoiseConfig::default_noise`].
    fn default() -> Self {
        NoiseConfig {
            speed: SpeedNoise::default(),
            curve: CurveNoise::default(),
            color: ColorNoise::default(),
            intersection: IntersectionNoise::default(),
            uturn: UturnNoise::default(),
            wait_turn: WaitTurnNoise::default(),
            start: StartNoise::default(),
            placement: PlacementNoise::default(),
        }
    }
}

/// Which stream of random numbers a noise source draws from (see [`crate::rng`]).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Source {
    Speed = 1,
    Color = 2,
    Intersection = 3,
    Uturn = 4,
    Start = 5,
    Placement = 6,
    WaitTurn = 7,
}

impl NoiseConfig {
    /// Every source switched off: a deterministic, noise-free twin.
    pub fn off() -> NoiseConfig {
        let mut n = NoiseConfig::default();
        n.speed.enabled = false;
        n.curve.enabled = false;
        n.color.enabled = false;
        n.intersection.enabled = false;
        n.uturn.enabled = false;
        n.wait_turn.enabled = false;
        n.start.enabled = false;
        n.placement.enabled = false;
        n
    }

    /// Every source on at the strengths calibrated to the paper's Table 4 and Table 2
    /// (docs/twin.md, "Calibration"; `data/default-noise.toml`): speed bias 1 % and jitter 3 %
    /// (0.25 s), no slowing on arcs, colour misreads 0.5 %, missed intersections 0.2 %, U-turn
    /// codes skipped 0.5 % and never doubled, a wait on a turn leaving the robot turned 135
    /// degrees 25 %, start spread 0.1 s, placement 1 mm and 2 deg.
    pub fn default_noise() -> NoiseConfig {
        NoiseConfig::default()
    }

    /// Only the sources this closure leaves on, starting from all off: `NoiseConfig::only(|n|
    /// n.color = ColorNoise { enabled: true, misread_p: 0.5 })`.
    pub fn only(f: impl FnOnce(&mut NoiseConfig)) -> NoiseConfig {
        let mut n = NoiseConfig::off();
        f(&mut n);
        n
    }

    /// Reads a noise configuration from TOML; `source` names it in errors. Missing sections and
    /// keys take the defaults of [`NoiseConfig::default_noise`]. A strength outside its range
    /// ([`RANGES`]) is an error naming the source, the line of the key and the key.
    pub fn from_toml(text: &str, source: &str) -> Result<NoiseConfig, InputError> {
        let n: NoiseConfig = toml::from_str(text).map_err(|e| {
            let line = e.span().map(|r| line_of(text, r.start));
            InputError::new(source, line, e.message().trim().to_string())
        })?;
        n.check_each().map_err(|(key, m)| InputError::new(source, find_key_line(text, key), m))?;
        Ok(n)
    }

    /// The configuration as TOML, which [`NoiseConfig::from_toml`] reads back.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    /// Every strength by its key (`section.name`), in the order of [`RANGES`].
    fn strengths(&self) -> [(&'static str, f64); 14] {
        [
            ("speed.bias_sd", self.speed.bias_sd),
            ("speed.jitter_sd", self.speed.jitter_sd),
            ("speed.jitter_period_s", self.speed.jitter_period_s),
            ("curve.slowdown", self.curve.slowdown),
            ("color.misread_p", self.color.misread_p),
            ("intersection.miss_p", self.intersection.miss_p),
            ("uturn.skip_p", self.uturn.skip_p),
            ("uturn.twice_p", self.uturn.twice_p),
            ("start.spread_s", self.start.spread_s),
            ("placement.position_sd_mm", self.placement.position_sd_mm),
            ("placement.heading_sd_deg", self.placement.heading_sd_deg),
            ("wait_turn.wrong_p", self.wait_turn.wrong_p),
            ("wait_turn.angle_deg", self.wait_turn.angle_deg),
            ("uturn.skip_p + uturn.twice_p", self.uturn.skip_p + self.uturn.twice_p),
        ]
    }

    /// Checks the strengths against their physical ranges ([`RANGES`], docs/twin.md): every one
    /// finite and within its range (a switched-off source too, so a file means what it says).
    pub fn check(&self) -> Result<(), String> {
        self.check_each().map_err(|(_, m)| m)
    }

    /// [`NoiseConfig::check`], with the key of the first strength out of range.
    fn check_each(&self) -> Result<(), (&'static str, String)> {
        for ((key, v), (rkey, lo, hi, meaning)) in self.strengths().into_iter().zip(RANGES) {
            debug_assert_eq!(key, rkey);
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err((key, format!("{key} must be from {lo} to {hi} ({meaning}), not {}", shown(v))));
            }
        }
        Ok(())
    }
}

/// The range of every noise strength: key, least, most, and what the value means. The bounds are
/// physical: beyond them the twin would not model an Ozobot Evo on a display but something else
/// (a robot whose speed is off by more than half, a start spread longer than a plan step, ...).
pub const RANGES: [(&str, f64, f64, &str); 14] = [
    ("speed.bias_sd", 0.0, 0.5, "sd of a robot's speed factor per run, 0.5 = 50 %"),
    ("speed.jitter_sd", 0.0, 0.5, "sd of the extra speed factor, 0.5 = 50 %"),
    ("speed.jitter_period_s", 0.01, 60.0, "seconds each jitter value holds"),
    ("curve.slowdown", 0.0, 0.9, "fraction of the speed lost on a 26 mm arc"),
    ("color.misread_p", 0.0, 1.0, "probability per colour reading"),
    ("intersection.miss_p", 0.0, 1.0, "probability per intersection"),
    ("uturn.skip_p", 0.0, 1.0, "probability per U-turn code"),
    ("uturn.twice_p", 0.0, 1.0, "probability per U-turn code"),
    ("start.spread_s", 0.0, 10.0, "seconds of start delay at most"),
    ("placement.position_sd_mm", 0.0, 20.0, "sd of the start position per axis in mm"),
    ("placement.heading_sd_deg", 0.0, 90.0, "sd of the start heading in degrees"),
    ("wait_turn.wrong_p", 0.0, 1.0, "probability per wait at a line end on a curve"),
    ("wait_turn.angle_deg", 0.0, 180.0, "degrees the robot turns when it orients itself wrongly"),
    ("uturn.skip_p + uturn.twice_p", 0.0, 1.0, "a code is skipped, doubled or executed once"),
];

/// A value as a reader writes it: `1e308`, not 309 digits.
fn shown(v: f64) -> String {
    if v.is_finite() && v != 0.0 && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// The 1-based line of byte `at` of `text`.
fn line_of(text: &str, at: usize) -> usize {
    text.as_bytes()[..at.min(text.len())].iter().filter(|b| **b == b'\n').count() + 1
}

/// The line that sets `key` (`section.name`; for a sum, its first key) in `text`: the first
/// `name = ...` line after the `[section]` header, or `None` where the key is not written (a
/// default) or the file is laid out in a way this simple scan does not follow.
fn find_key_line(text: &str, key: &str) -> Option<usize> {
    let first = key.split(' ').next().unwrap_or(key);
    let (section, name) = first.split_once('.')?;
    let mut in_section = false;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if let Some(header) = line.strip_prefix('[') {
            in_section = header.trim_end_matches(']').trim() == section;
            continue;
        }
        let dotted = line.strip_prefix(section).and_then(|r| r.strip_prefix('.'));
        let own = if in_section { Some(line) } else { None };
        for candidate in [own, dotted].into_iter().flatten() {
            if let Some(rest) = candidate.strip_prefix(name) {
                if rest.trim_start().starts_with('=') {
                    return Some(i + 1);
                }
            }
        }
    }
    None
}

/// One robot's draws for a run: the random streams of each source, and what is drawn once.
#[derive(Clone, Debug)]
pub struct RobotNoise {
    pub speed_rng: Rng,
    pub color_rng: Rng,
    pub intersection_rng: Rng,
    pub uturn_rng: Rng,
    pub wait_turn_rng: Rng,
    /// `1 + bias`.
    pub speed_bias: f64,
    /// `1 + jitter` now, and when it is redrawn.
    pub jitter: f64,
    pub next_jitter_s: f64,
    pub start_delay_s: f64,
    pub placement_mm: [f64; 2],
    pub placement_rad: f64,
}

impl RobotNoise {
    pub fn new(cfg: &NoiseConfig, seed: u64, run_index: u64, robot: u64) -> RobotNoise {
        let rng = |s: Source| Rng::for_stream(seed, run_index, robot, s as u64);
        let mut speed_rng = rng(Source::Speed);
        let speed_bias = if cfg.speed.enabled { (1.0 + cfg.speed.bias_sd * speed_rng.normal()).max(0.0) } else { 1.0 };
        let mut start = rng(Source::Start);
        let start_delay_s = if cfg.start.enabled { cfg.start.spread_s * start.uniform() } else { 0.0 };
        let mut place = rng(Source::Placement);
        let (placement_mm, placement_rad) = if cfg.placement.enabled {
            let sd = cfg.placement.position_sd_mm;
            ([sd * place.normal(), sd * place.normal()], cfg.placement.heading_sd_deg.to_radians() * place.normal())
        } else {
            ([0.0, 0.0], 0.0)
        };
        RobotNoise {
            speed_rng,
            color_rng: rng(Source::Color),
            intersection_rng: rng(Source::Intersection),
            uturn_rng: rng(Source::Uturn),
            wait_turn_rng: rng(Source::WaitTurn),
            speed_bias,
            jitter: 1.0,
            next_jitter_s: f64::NEG_INFINITY,
            start_delay_s,
            placement_mm,
            placement_rad,
        }
    }

    /// The speed factor at `t_s` (bias and jitter), redrawing the jitter when its time is up.
    pub fn speed_factor(&mut self, cfg: &NoiseConfig, t_s: f64) -> f64 {
        if !cfg.speed.enabled {
            return 1.0;
        }
        if t_s >= self.next_jitter_s {
            self.jitter = (1.0 + cfg.speed.jitter_sd * self.speed_rng.normal()).max(0.0);
            self.next_jitter_s =
                if self.next_jitter_s.is_finite() { self.next_jitter_s } else { t_s } + cfg.speed.jitter_period_s;
        }
        self.speed_bias * self.jitter
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_round_trip_and_errors_name_the_line() {
        let n = NoiseConfig::default_noise();
        assert_eq!(NoiseConfig::from_toml(&n.to_toml(), "x").unwrap(), n);
        let text = "[speed]\nenabled = true\n\n[color]\nmisread = 0.1\n";
        let e = NoiseConfig::from_toml(text, "noise.toml").unwrap_err();
        assert_eq!(e.line, Some(5), "{e}");
        assert!(e.message.contains("misread"), "{e}");
        let e = NoiseConfig::from_toml("[uturn]\nskip_p = 2.0\n", "n").unwrap_err();
        assert!(e.message.contains("uturn.skip_p"), "{e}");
        assert_eq!(e.line, Some(2), "{e}");
        let partial = NoiseConfig::from_toml("[color]\nenabled = false\n", "n").unwrap();
        assert!(!partial.color.enabled && partial.speed.enabled);
        assert_eq!(NoiseConfig::from_toml("", "n").unwrap(), NoiseConfig::default_noise());
    }

    #[test]
    fn the_defaults_are_the_calibrated_file() {
        let file = include_str!("../data/default-noise.toml");
        assert_eq!(NoiseConfig::from_toml(file, "data/default-noise.toml").unwrap(), NoiseConfig::default_noise());
    }

    #[test]
    fn strengths_out_of_their_physical_range_are_refused_with_line_and_key() {
        // The values that once overflowed (1e308 gave every run a success, 1e305 every run a
        // failure) and every other way out of range.
        for (text, key, line) in [
            ("[speed]\nbias_sd = 1e308\n", "speed.bias_sd", 2),
            ("[speed]\nenabled = false\n\nbias_sd = 1e305\n", "speed.bias_sd", 4),
            ("[speed]\njitter_sd = -0.1\n", "speed.jitter_sd", 2),
            ("[speed]\njitter_period_s = 0\n", "speed.jitter_period_s", 2),
            ("[speed]\njitter_period_s = inf\n", "speed.jitter_period_s", 2),
            ("[curve]\nslowdown = 1.0\n", "curve.slowdown", 2),
            ("[color]\nmisread_p = nan\n", "color.misread_p", 2),
            ("[intersection]\nmiss_p = 1.5\n", "intersection.miss_p", 2),
            ("[start]\nspread_s = 1e9\n", "start.spread_s", 2),
            ("[placement]\nposition_sd_mm = 100\n", "placement.position_sd_mm", 2),
            ("placement.heading_sd_deg = 120\n", "placement.heading_sd_deg", 1),
            ("[wait_turn]\nwrong_p = 1.5\n", "wait_turn.wrong_p", 2),
            ("[wait_turn]\nangle_deg = 200\n", "wait_turn.angle_deg", 2),
            ("[uturn]\nskip_p = 0.6\ntwice_p = 0.6\n", "uturn.skip_p + uturn.twice_p", 2),
        ] {
            let e = NoiseConfig::from_toml(text, "my-noise.toml").unwrap_err();
            assert_eq!(e.source, "my-noise.toml");
            assert!(e.message.starts_with(&format!("{key} must be from ")), "{text}: {e}");
            assert_eq!(e.line, Some(line), "{text}: {e}");
        }
        let e = NoiseConfig::from_toml("[speed]\nbias_sd = 1e308\n", "n").unwrap_err();
        assert!(e.message.ends_with("not 1e308"), "{e}");
        let e = NoiseConfig::from_toml("[curve]\nslowdown = -0.5\n", "n").unwrap_err();
        assert!(e.message.ends_with("not -0.5"), "{e}");
    }

    #[test]
    fn the_edges_of_every_range_are_accepted() {
        let mut lo = NoiseConfig::default_noise();
        let mut hi = NoiseConfig::default_noise();
        for n in [&mut lo, &mut hi] {
            n.uturn.skip_p = 0.5;
            n.uturn.twice_p = 0.5;
        }
        let set = |n: &mut NoiseConfig, at: fn(&(&str, f64, f64, &str)) -> f64| {
            let v: Vec<f64> = RANGES.iter().map(at).collect();
            n.speed.bias_sd = v[0];
            n.speed.jitter_sd = v[1];
            n.speed.jitter_period_s = v[2];
            n.curve.slowdown = v[3];
            n.color.misread_p = v[4];
            n.intersection.miss_p = v[5];
            n.start.spread_s = v[8];
            n.placement.position_sd_mm = v[9];
            n.placement.heading_sd_deg = v[10];
            n.wait_turn.wrong_p = v[11];
            n.wait_turn.angle_deg = v[12];
        };
        set(&mut lo, |r| r.1);
        set(&mut hi, |r| r.2);
        assert_eq!(lo.check(), Ok(()));
        assert_eq!(hi.check(), Ok(()));
        assert_eq!(NoiseConfig::from_toml(&hi.to_toml(), "x").unwrap(), hi);
        assert_eq!(NoiseConfig::default_noise().check(), Ok(()));
    }
}
