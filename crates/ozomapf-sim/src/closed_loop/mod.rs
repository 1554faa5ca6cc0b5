//! Closed-loop execution (docs/closed-loop.md): a camera sees the robots and an execution monitor
//! holds each robot's segment by the plan's action dependency graph, so that a late robot is
//! waited for instead of run into. Files: [`adg`] (the graph), [`holds`] (a robot's time map),
//! [`pose_source`] (observations and the camera's error model), [`monitor`] (the decisions),
//! [`run`] (the twin's closed loop).

pub mod adg;
pub mod hold_back;
pub mod holds;
pub mod monitor;
pub mod pose_source;
pub mod run;

pub use adg::Adg;
pub use holds::HoldClock;
pub use monitor::{Hold, HoldReason, Monitor, MonitorParams};
pub use pose_source::{CameraModel, ModelCamera, Observation, PoseSource};
pub use run::{
    run_many_closed_loop, simulate_closed_loop, simulate_closed_loop_with, ClosedLoopOptions, ClosedLoopRun,
};
