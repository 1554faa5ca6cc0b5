//! The robot's optical sensors: a row of line sensors across the front and one surface colour
//! sensor. Each sensor reads one point of the surface ([`World::drawn_at`]) and classifies its
//! colour; a line sensor reports a line where the colour is not white.
//!
//! The Evo's real sensor layout is not published (the paper's Figure 3 shows "several line
//! sensors and an optical color sensor" under the front): the defaults below are our
//! assumptions, all configurable.

use crate::classify::{classify, is_line};
use crate::drive::Pose;
use crate::surface::World;
use ozomapf_program::Color;
use serde::{Deserialize, Serialize};

/// The most line sensors a layout may have (their readings fit a bit mask).
pub const MAX_LINE_SENSORS: usize = 16;

/// Where the sensors sit, in the robot's frame (mm ahead of the body centre, mm to its right).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensorLayout {
    /// How far ahead of the body centre the row of line sensors is (default 8 mm).
    pub line_forward_mm: f64,
    /// The line sensors' offsets to the right, left to right (default 7 sensors, -7.2 to 7.2 mm
    /// every 2.4 mm: a 5 mm line covers two or three; a 25 mm bar all of them; the 13 mm U-turn
    /// disc never both outermost ones, so it is no intersection).
    pub line_right_mm: Vec<f64>,
    /// The colour sensor (default 6 mm ahead of the centre, on the axis).
    pub color_forward_mm: f64,
    pub color_right_mm: f64,
}

impl Default for SensorLayout {
    fn default() -> Self {
        SensorLayout {
            line_forward_mm: 8.0,
            line_right_mm: vec![-7.2, -4.8, -2.4, 0.0, 2.4, 4.8, 7.2],
            color_forward_mm: 6.0,
            color_right_mm: 0.0,
        }
    }
}

/// What the sensors read at one time.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Reading {
    /// Bit i set: line sensor i (left to right) sees a line.
    pub line_mask: u16,
    /// The colour under the colour sensor, as classified (before any misread noise).
    pub color: Color,
    /// Whose segment is under the middle line sensor and under the colour sensor, if any.
    pub owner_line: Option<usize>,
    pub owner_color: Option<usize>,
}

impl Reading {
    pub fn any_line(&self) -> bool {
        self.line_mask != 0
    }
}

impl SensorLayout {
    pub fn count(&self) -> usize {
        self.line_right_mm.len().min(MAX_LINE_SENSORS)
    }

    /// Reads every sensor at `pose`.
    pub fn read<W: World>(&self, world: &W, state: &W::State, pose: &Pose) -> Reading {
        let mut mask = 0u16;
        let n = self.count();
        let mid = n / 2;
        let mut owner_line = None;
        let sc = pose.theta_rad.sin_cos();
        for (i, &right) in self.line_right_mm.iter().take(n).enumerate() {
            let d = world.drawn_at(state, pose.to_world_sc(sc, self.line_forward_mm, right));
            if is_line(classify(d.rgb)) {
                mask |= 1 << i;
            }
            if i == mid {
                owner_line = d.owner;
            }
        }
        let d = world.drawn_at(state, pose.to_world_sc(sc, self.color_forward_mm, self.color_right_mm));
        Reading { line_mask: mask, color: classify(d.rgb), owner_line, owner_color: d.owner }
    }

    /// The line's offset to the right of the row's middle, seen by the line sensors: the mean
    /// offset of the sensors that see it (`None` when none does).
    pub fn line_offset_mm(&self, mask: u16) -> Option<f64> {
        let (mut sum, mut k) = (0.0, 0);
        for (i, &right) in self.line_right_mm.iter().take(self.count()).enumerate() {
            if mask & (1 << i) != 0 {
                sum += right;
                k += 1;
            }
        }
        (k > 0).then(|| sum / k as f64)
    }

    /// Both outermost sensors see a line: the line under the row is wider than the row, a bar
    /// or a crossing line (an intersection).
    pub fn is_wide(&self, mask: u16) -> bool {
        let n = self.count();
        n >= 2 && mask & 1 != 0 && mask & (1 << (n - 1)) != 0
    }

    /// The middle sensor (or the middle two) sees a line: there is a way straight on.
    pub fn centre_on(&self, mask: u16) -> bool {
        let n = self.count();
        if n == 0 {
            return false;
        }
        let m = if n % 2 == 1 { 1 << (n / 2) } else { (1 << (n / 2)) | (1 << (n / 2 - 1)) };
        mask & m != 0
    }

    /// The outermost sensor on the left (`left`) or right sees a line.
    pub fn side_on(&self, mask: u16, left: bool) -> bool {
        let n = self.count();
        n > 0 && mask & if left { 1 } else { 1 << (n - 1) } != 0
    }
}

/// The line sensors' readings as text, left to right (`0011100`), for traces.
pub fn mask_text(mask: u16, n: usize) -> String {
    (0..n).map(|i| if mask & (1 << i) != 0 { '1' } else { '0' }).collect()
}
