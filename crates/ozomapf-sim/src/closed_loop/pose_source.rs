//! Where the monitor's poses come from: a camera above the display, seen through its error model
//! (what the twin uses in bulk instead of rendering frames; the camera helper's tracker measures
//! the real one), or the twin's true poses (`ideal`). An observation is
//! `{agent, t_s, x_mm, y_mm, heading_deg, visible}` in display mm (docs/show.md's coordinates),
//! `t_s` the time the frame was taken; the monitor receives it `latency_s` later.

use crate::drive::Pose;
use crate::rng::Rng;
use ozomapf_core::InputError;
use serde::{Deserialize, Serialize};

/// One robot seen in one frame.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Observation {
    pub agent: usize,
    pub t_s: f64,
    pub x_mm: f64,
    pub y_mm: f64,
    pub heading_deg: f64,
    pub visible: bool,
}

/// The camera's error model (TOML, docs/closed-loop.md).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CameraModel {
    /// Sd of the position error on each axis.
    pub pos_sigma_mm: f64,
    /// Sd of the heading error.
    pub heading_sigma_deg: f64,
    /// Probability that a robot is not found in a frame.
    pub dropout_rate: f64,
    /// From taking a frame to the monitor's decision on it.
    pub latency_s: f64,
    pub frame_rate_hz: f64,
    /// Times a robot is hidden (a hand over it): `[[agent, from_s, until_s], ...]`.
    pub blackouts: Vec<[f64; 3]>,
}

/// The default is the tracker's error model measured on the simulated camera,
/// `python/ozomapf/closed_loop/error_model.toml` (`ozomapf camera measure`; a test checks that
/// the two agree).
impl Default for CameraModel {
    fn default() -> Self {
        CameraModel {
            pos_sigma_mm: 0.127043,
            heading_sigma_deg: 0.586673,
            dropout_rate: 0.002034,
            latency_s: 0.07575,
            frame_rate_hz: 30.0,
            blackouts: Vec::new(),
        }
    }
}

/// Each key, its range and what it means (checked on reading).
const RANGES: [(&str, f64, f64); 5] = [
    ("pos_sigma_mm", 0.0, 50.0),
    ("heading_sigma_deg", 0.0, 90.0),
    ("dropout_rate", 0.0, 1.0),
    ("latency_s", 0.0, 5.0),
    ("frame_rate_hz", 0.5, 1000.0),
];

impl CameraModel {
    /// The true poses, every frame, at once.
    pub fn ideal() -> CameraModel {
        CameraModel {
            pos_sigma_mm: 0.0,
            heading_sigma_deg: 0.0,
            dropout_rate: 0.0,
            latency_s: 0.0,
            frame_rate_hz: 200.0,
            blackouts: Vec::new(),
        }
    }

    /// Reads the model from TOML (missing keys: the defaults); `source` names it in errors, which
    /// give the line of the key.
    pub fn from_toml(text: &str, source: &str) -> Result<CameraModel, InputError> {
        let m: CameraModel = toml::from_str(text).map_err(|e| {
            let line = e
                .span()
                .map(|r| text.as_bytes()[..r.start.min(text.len())].iter().filter(|b| **b == b'\n').count() + 1);
            InputError::new(source, line, e.message().trim().to_string())
        })?;
        for (key, lo, hi) in RANGES {
            let v = m.value(key);
            if !(v.is_finite() && v >= lo && v <= hi) {
                let line = text.lines().position(|l| l.trim_start().starts_with(key)).map(|i| i + 1);
                return Err(InputError::new(source, line, format!("{key} must be from {lo} to {hi}, not {v}")));
            }
        }
        Ok(m)
    }

    fn value(&self, key: &str) -> f64 {
        match key {
            "pos_sigma_mm" => self.pos_sigma_mm,
            "heading_sigma_deg" => self.heading_sigma_deg,
            "dropout_rate" => self.dropout_rate,
            "latency_s" => self.latency_s,
            _ => self.frame_rate_hz,
        }
    }

    pub fn to_toml(&self) -> String {
        toml::to_string(self).unwrap_or_default()
    }

    pub fn frame_dt_s(&self) -> f64 {
        1.0 / self.frame_rate_hz.max(1e-3)
    }
}

/// Where the closed loop's observations come from: a frame every `frame_dt_s`, decided on
/// `latency_s` after it was taken. The twin's bulk runs use the error model ([`ModelCamera`]);
/// the full pipeline (a camera's rendered frames through the tracker) is a source too (the
/// binding's, docs/closed-loop.md).
pub trait PoseSource {
    /// The frame taken at `t_s` of the robots at `poses`, each robot's segment drawn at
    /// `show_t_s[i]` (its show time).
    fn frame(&mut self, t_s: f64, poses: &[Pose], show_t_s: &[f64]) -> Vec<Observation>;
    fn latency_s(&self) -> f64;
    fn frame_dt_s(&self) -> f64;
}

impl PoseSource for ModelCamera {
    fn frame(&mut self, t_s: f64, poses: &[Pose], _show_t_s: &[f64]) -> Vec<Observation> {
        ModelCamera::frame(self, t_s, poses)
    }

    fn latency_s(&self) -> f64 {
        self.model.latency_s
    }

    fn frame_dt_s(&self) -> f64 {
        self.model.frame_dt_s()
    }
}

/// The simulated camera: the true poses through the error model, one seeded stream per robot.
pub struct ModelCamera {
    pub model: CameraModel,
    rngs: Vec<Rng>,
}

/// The random stream's source number (beside the noise sources' 0..).
const CAMERA_STREAM: u64 = 0xCA3E;

impl ModelCamera {
    pub fn new(model: CameraModel, robots: usize, seed: u64, run_index: u64) -> ModelCamera {
        let rngs = (0..robots).map(|i| Rng::for_stream(seed, run_index, i as u64, CAMERA_STREAM)).collect();
        ModelCamera { model, rngs }
    }

    /// The frame taken at `t_s` of the robots at `poses`.
    pub fn frame(&mut self, t_s: f64, poses: &[Pose]) -> Vec<Observation> {
        let m = &self.model;
        poses
            .iter()
            .zip(self.rngs.iter_mut())
            .enumerate()
            .map(|(agent, (p, rng))| {
                let (ex, ey, eh) = (rng.normal(), rng.normal(), rng.normal());
                let dropped = m.dropout_rate > 0.0 && rng.chance(m.dropout_rate);
                let hidden = m.blackouts.iter().any(|b| b[0] as usize == agent && t_s >= b[1] && t_s < b[2]);
                Observation {
                    agent,
                    t_s,
                    x_mm: p.x_mm + m.pos_sigma_mm * ex,
                    y_mm: p.y_mm + m.pos_sigma_mm * ey,
                    heading_deg: p.heading_deg() + m.heading_sigma_deg * eh,
                    visible: !(dropped || hidden),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_round_trip_and_errors() {
        let m = CameraModel::default();
        assert_eq!(CameraModel::from_toml(&m.to_toml(), "c").unwrap(), m);
        assert_eq!(CameraModel::from_toml("", "c").unwrap(), m);
        let e = CameraModel::from_toml("pos_sigma_mm = 1.0\nlatency_s = -1\n", "cam.toml").unwrap_err();
        assert_eq!(e.to_string(), "cam.toml:2: latency_s must be from 0 to 5, not -1");
        let e = CameraModel::from_toml("\nfps = 3\n", "cam.toml").unwrap_err();
        assert_eq!(e.line, Some(2));
    }

    #[test]
    fn the_default_is_the_measured_error_model() {
        let file = include_str!("../../../../python/ozomapf/closed_loop/error_model.toml");
        assert_eq!(CameraModel::from_toml(file, "error_model.toml").unwrap(), CameraModel::default());
    }

    #[test]
    fn a_blackout_hides_only_its_robot_and_time() {
        let model = CameraModel { blackouts: vec![[1.0, 2.0, 3.0]], ..CameraModel::ideal() };
        let mut cam = ModelCamera::new(model, 2, 0, 0);
        let poses = [Pose { x_mm: 1.0, y_mm: 2.0, theta_rad: 0.0 }; 2];
        let seen = |f: Vec<Observation>| f.iter().map(|o| o.visible).collect::<Vec<_>>();
        assert_eq!(seen(cam.frame(1.9, &poses)), [true, true]);
        assert_eq!(seen(cam.frame(2.5, &poses)), [true, false]);
        assert_eq!(seen(cam.frame(3.0, &poses)), [true, true]);
        assert_eq!(cam.frame(2.5, &poses)[0].x_mm, 1.0);
    }
}
