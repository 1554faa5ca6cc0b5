//! What decides a robot's actions. The twin's robots run their programs through the
//! interpreter of the very `.ozocode` files users load ([`Interpreter`] is a [`Controller`]);
//! a program that lives outside Rust (the Python form of a program run through Ozobot's
//! `ozobot-evo`, `python/ozomapf/twin/evo_library.py`, or its stand-in) plugs in as another
//! controller.
//!
//! A controller is asked for the robot's next action whenever the previous one has completed
//! (as [`Interpreter::step`] is), and reads the sensors and sets the firmware's line-following
//! speed and picked direction through the [`Robot`] it is handed. A controller that cannot hold
//! a borrow across a call (one in another language) takes a [`DetachedIo`]: an owned copy of
//! what the program may see at that moment, whose changes are put back with
//! [`DetachedIo::attach`]. Reading through either gives the same answers and draws the same
//! colour noise, so a program behaves the same run through either.

use crate::noise::ColorNoise;
use crate::rng::Rng;
use crate::robot::{read_color, way_in, ProgramIo};
use crate::sensors::Reading;
use ozomapf_program::{Action, Color, Direction, Interpreter, Robot};

/// Decides a robot's next action when the previous one has completed.
pub trait Controller {
    /// The next action; `io` is the program's view of the robot now.
    fn step(&mut self, io: &mut ProgramIo<'_>) -> Action;
    /// The program block the current action came from, as `type@line:column`, if known.
    fn block(&self) -> Option<String> {
        None
    }
    /// The colour the program last set the LEDs to, if it set them.
    fn led_rgb(&self) -> Option<[u8; 3]> {
        None
    }
}

impl Controller for Interpreter {
    fn step(&mut self, io: &mut ProgramIo<'_>) -> Action {
        Interpreter::step(self, io)
    }

    fn block(&self) -> Option<String> {
        self.last_block().map(|b| format!("{}@{}:{}", b.kind, b.line, b.column))
    }

    fn led_rgb(&self) -> Option<[u8; 3]> {
        Interpreter::led_rgb(self)
    }
}

/// An owned copy of a [`ProgramIo`] for one decision.
#[derive(Clone, Debug)]
pub struct DetachedIo {
    reading: Reading,
    ways: [bool; 4],
    color_rng: Rng,
    color_noise: ColorNoise,
    line_speed_mm_s: f64,
    direction: Direction,
    read: Option<Color>,
}

impl DetachedIo {
    /// A copy of what `io` shows now.
    pub fn detach(io: &ProgramIo<'_>) -> DetachedIo {
        DetachedIo {
            reading: *io.reading,
            ways: Direction::ALL.map(|d| way_in(io.layout, io.reading.line_mask, d)),
            color_rng: io.noise.color_rng.clone(),
            color_noise: io.cfg.color.clone(),
            line_speed_mm_s: io.firmware.line_speed_mm_s,
            direction: io.firmware.direction,
            read: None,
        }
    }

    /// Puts what the program changed (the colour noise drawn, the colour it read, the
    /// line-following speed and the picked direction) back into `io`.
    pub fn attach(self, io: &mut ProgramIo<'_>) {
        io.noise.color_rng = self.color_rng;
        if self.read.is_some() {
            io.firmware.read_now = self.read;
        }
        io.firmware.line_speed_mm_s = self.line_speed_mm_s;
        io.firmware.direction = self.direction;
    }
}

impl Robot for DetachedIo {
    fn surface_color(&mut self) -> Color {
        let read = read_color(self.reading.color, &mut self.color_rng, &self.color_noise);
        self.read = Some(read);
        read
    }

    fn way_available(&mut self, direction: Direction) -> bool {
        let i = Direction::ALL.iter().position(|d| *d == direction).unwrap_or(0);
        self.ways[i]
    }

    fn set_line_follow_speed(&mut self, speed_mm_s: f64) {
        self.line_speed_mm_s = speed_mm_s;
    }

    fn choose_direction(&mut self, direction: Direction) {
        self.direction = direction;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::firmware::Firmware;
    use crate::noise::{NoiseConfig, RobotNoise};
    use crate::robot::RobotParams;
    use crate::sensors::SensorLayout;

    /// Reads colours and ways through a `ProgramIo` and through a detached copy of an identical
    /// one: the answers, the noise drawn and the settings put back are the same.
    #[test]
    fn a_detached_view_answers_like_the_live_one() {
        let params = RobotParams::default();
        let layout = SensorLayout::default();
        let mut cfg = NoiseConfig::default_noise();
        cfg.color.misread_p = 0.4; // misreads happen in a few reads
        for mask in [0u16, 0b0001000, 0b1111111, 0b0000111, 0b1110000] {
            let reading = Reading { line_mask: mask, color: Color::Blue, owner_line: None, owner_color: None };
            let (mut fw_a, mut fw_b) = (Firmware::new(&params), Firmware::new(&params));
            let (mut n_a, mut n_b) = (RobotNoise::new(&cfg, 7, 0, 1), RobotNoise::new(&cfg, 7, 0, 1));
            let mut live =
                ProgramIo { reading: &reading, firmware: &mut fw_a, noise: &mut n_a, cfg: &cfg, layout: &layout };
            let live_answers: Vec<Color> = (0..20).map(|_| live.surface_color()).collect();
            let live_ways: Vec<bool> = Direction::ALL.iter().map(|d| live.way_available(*d)).collect();
            live.set_line_follow_speed(37.0);
            live.choose_direction(Direction::Left);
            let after_live = live.noise.color_rng.clone().next_u64();

            let mut other =
                ProgramIo { reading: &reading, firmware: &mut fw_b, noise: &mut n_b, cfg: &cfg, layout: &layout };
            let mut d = DetachedIo::detach(&other);
            let answers: Vec<Color> = (0..20).map(|_| d.surface_color()).collect();
            let ways: Vec<bool> = Direction::ALL.iter().map(|x| d.way_available(*x)).collect();
            d.set_line_follow_speed(37.0);
            d.choose_direction(Direction::Left);
            d.attach(&mut other);
            assert_eq!(answers, live_answers);
            assert!(answers.iter().any(|c| *c != Color::Blue), "the noise must show in 20 reads");
            assert_eq!(ways, live_ways);
            assert_eq!(other.noise.color_rng.clone().next_u64(), after_live);
            assert_eq!(fw_b.line_speed_mm_s, 37.0);
            assert_eq!(fw_b.direction, Direction::Left);
        }
    }
}
