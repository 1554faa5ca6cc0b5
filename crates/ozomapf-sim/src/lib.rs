//! ozomapf-sim: the digital twin. Ozobot Evo robots, each a differential drive with a round
//! body, a row of line sensors and a colour sensor, run their program (the very `.ozocode`
//! programs users load, through `ozomapf_program::Interpreter`) on the firmware's line
//! following, on a surface that shows exactly what the display draws (`ozomapf_show`'s show).
//! Noise sources are seeded and switched one by one; bodies collide; the outcome of a run is
//! decided from what can be observed. The model, its assumptions and defaults are in
//! docs/twin.md.
//!
//! Files, one concept each: [`rng`] (seeded streams), [`classify`] (RGB to the eight colours),
//! [`shapes`] (point-in-shape geometry), [`surface`] ("what is drawn at p at t": [`World`],
//! [`ShowWorld`]), [`drive`] (differential drive), [`sensors`], [`robot`] (parameters, state,
//! the program's view), [`controller`] (what decides a robot's actions), [`firmware`] (line following, intersections, U-turn code), [`noise`],
//! [`collision`], [`causes`] (what caused a failure), [`outcome`] (the referee), [`trace`] (replay), [`runner`] ([`simulate`],
//! [`run_many`]), [`closed_loop`] (the execution monitor and its holds, docs/closed-loop.md).

pub mod causes;
pub mod classify;
pub mod closed_loop;
pub mod collision;
pub mod controller;
pub mod desync;
pub mod drive;
pub mod firmware;
pub mod noise;
pub mod outcome;
pub mod printed;
pub mod rng;
pub mod robot;
pub mod runner;
pub mod sensors;
pub mod shapes;
pub mod surface;
pub mod trace;

pub use controller::{Controller, DetachedIo};
pub use noise::NoiseConfig;
pub use outcome::{FailureClass, JudgeParams, Outcome, RobotWatch};
pub use robot::RobotParams;
pub use runner::{
    run_many, run_many_with, simulate, simulate_controlled, simulate_in, simulate_programs, FinalPose, RunResult,
    SimOptions,
};
pub use sensors::SensorLayout;
pub use surface::{Drawn, ShowState, ShowWorld, World};
pub use trace::Trace;
