//! The simulated Ozobot Evo: its parameters ([`RobotParams`]) and its state (pose, wheels,
//! firmware, controller), and the bridge through which its program reads the sensors
//! ([`ProgramIo`], the interpreter's [`Robot`]).

use crate::controller::Controller;
use crate::drive::Wheels;
use crate::firmware::Firmware;
use crate::noise::{ColorNoise, NoiseConfig, RobotNoise};
use crate::rng::Rng;
use crate::sensors::{Reading, SensorLayout};
use ozomapf_program::{Color, Direction, Robot};
use serde::{Deserialize, Serialize};

/// The robot's body, drive, sensors and firmware constants. Defaults: the Evo's wheel track
/// (23 mm, Ozobot's `ozobot-evo` library), a 15 mm body radius (OzoMorph), our assumptions for
/// the rest (docs/twin.md).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RobotParams {
    pub radius_mm: f64,
    pub track_mm: f64,
    pub sensors: SensorLayout,
    /// Simulation and control time step (5 ms).
    pub dt_s: f64,
    /// Wheel acceleration limit (1000 mm/s^2: 30 mm/s is reached in 30 ms).
    pub accel_mm_s2: f64,
    /// Software speed limit (300 mm/s, `ozobot-evo`).
    pub max_speed_mm_s: f64,
    /// Line-following speed before the program sets one (the Evo's default, 30 mm/s).
    pub default_line_speed_mm_s: f64,
    /// The U-turn code is recognised when the colour sensor has seen its colour cycle (at least
    /// two of red, yellow, cyan, green, magenta, changing at least every `uturn_gap_s`) for
    /// `uturn_detect_s` while the robot stands still.
    pub uturn_detect_s: f64,
    pub uturn_gap_s: f64,
    /// Wheel speed of the U-turn on the spot (150 mm/s: a half turn in 0.25 s).
    pub uturn_wheel_mm_s: f64,
    /// After a U-turn no code is read until the robot has driven this far (a skipped code sets
    /// none: the robot reads the next showing, docs/twin.md).
    pub uturn_refractory_mm: f64,
    /// Wheel speed of the quarter and half turns when the program picks left, right or back at
    /// an intersection.
    pub turn_wheel_mm_s: f64,
    /// Line following turns on the spot when the line's offset under the row is at least this
    /// (a sharp corner); below it, the forward speed falls in proportion to the offset.
    pub pivot_offset_mm: f64,
}

impl Default for RobotParams {
    fn default() -> Self {
        RobotParams {
            radius_mm: 15.0,
            track_mm: 23.0,
            sensors: SensorLayout::default(),
            dt_s: 0.005,
            accel_mm_s2: 1000.0,
            max_speed_mm_s: 300.0,
            default_line_speed_mm_s: 30.0,
            uturn_detect_s: 0.05,
            uturn_gap_s: 0.1,
            uturn_wheel_mm_s: 150.0,
            uturn_refractory_mm: 15.0,
            turn_wheel_mm_s: 30.0,
            pivot_offset_mm: 3.0,
        }
    }
}

/// One simulated robot.
pub struct SimRobot<'c> {
    pub wheels: Wheels,
    pub firmware: Firmware,
    /// What decides its actions: the interpreter of its program, or another [`Controller`].
    pub controller: Box<dyn Controller + 'c>,
    pub noise: RobotNoise,
    /// The program starts at this time (the run's start plus the start noise).
    pub start_at_s: f64,
    /// The last sensor reading.
    pub reading: Reading,
    /// Touching another robot in the last step (it slows down).
    pub in_contact: bool,
}

/// What the program sees of the robot while the interpreter runs its instant blocks.
pub struct ProgramIo<'a> {
    pub reading: &'a Reading,
    pub firmware: &'a mut Firmware,
    pub noise: &'a mut RobotNoise,
    pub cfg: &'a NoiseConfig,
    pub layout: &'a SensorLayout,
}

/// The colour the program reads when the sensor sees `seen`: with the colour noise on, one of
/// the seven other colours (uniformly) with probability `misread_p`, drawn from `rng`.
pub(crate) fn read_color(seen: Color, rng: &mut Rng, noise: &ColorNoise) -> Color {
    if noise.enabled && rng.chance(noise.misread_p) {
        let own = Color::ALL.iter().position(|x| *x == seen).unwrap_or(0);
        let k = rng.below(Color::ALL.len() - 1);
        return Color::ALL[if k >= own { k + 1 } else { k }];
    }
    seen
}

/// Whether the line sensors' `mask` shows a way in `direction`.
pub(crate) fn way_in(layout: &SensorLayout, mask: u16, direction: Direction) -> bool {
    match direction {
        Direction::Forward => layout.centre_on(mask),
        Direction::Left => layout.side_on(mask, true),
        Direction::Right => layout.side_on(mask, false),
        Direction::Backward => mask != 0,
    }
}

impl Robot for ProgramIo<'_> {
    fn surface_color(&mut self) -> Color {
        let read = read_color(self.reading.color, &mut self.noise.color_rng, &self.cfg.color);
        self.firmware.read_now = Some(read);
        read
    }

    fn way_available(&mut self, direction: Direction) -> bool {
        way_in(self.layout, self.reading.line_mask, direction)
    }

    fn set_line_follow_speed(&mut self, speed_mm_s: f64) {
        self.firmware.line_speed_mm_s = speed_mm_s;
    }

    fn choose_direction(&mut self, direction: Direction) {
        self.firmware.direction = direction;
    }
}
