//! The closed loop with its observations from Python: `simulate_show_closed_loop_source(show_json,
//! frame_fn, frame_rate_hz, latency_s, program_ozocode, noise_toml, seed, run_index,
//! record_trace)` runs the twin's closed loop (crates/ozomapf-sim, `closed_loop::run`) where each
//! frame comes from `frame_fn(t_s, poses, show_t_s)`: the robots' true poses `[(x_mm, y_mm,
//! heading_deg), ...]` and each robot's show time, answered with the frame's observations
//! `[(agent, t_s, x_mm, y_mm, heading_deg, visible), ...]`. This is the full pipeline of
//! docs/closed-loop.md: the simulated camera renders the frame, the tracker reads it
//! (`python/ozomapf/closed_loop/pipeline.py`). The GIL is held throughout; the first exception
//! `frame_fn` raises ends the run's observations (every robot unseen) and is raised from the call.

use crate::closed_loop::{inputs, observations_of, run_json, ObservationRow};
use crate::errors::value_error;
use ozomapf_sim::closed_loop::{simulate_closed_loop_with, Observation, PoseSource};
use ozomapf_sim::drive::Pose;
use ozomapf_sim::SimOptions;
use pyo3::prelude::*;

/// A Python function as the pose source; its first error is kept for the caller.
struct PySource<'py> {
    frame_fn: Bound<'py, PyAny>,
    frame_dt_s: f64,
    latency_s: f64,
    error: Option<PyErr>,
}

impl PySource<'_> {
    fn call(&self, t_s: f64, poses: &[Pose], show_t_s: &[f64]) -> PyResult<Vec<Observation>> {
        let poses: Vec<(f64, f64, f64)> = poses.iter().map(|p| (p.x_mm, p.y_mm, p.heading_deg())).collect();
        let rows: Vec<ObservationRow> = self.frame_fn.call1((t_s, poses, show_t_s.to_vec()))?.extract()?;
        Ok(observations_of(rows))
    }
}

impl PoseSource for PySource<'_> {
    fn frame(&mut self, t_s: f64, poses: &[Pose], show_t_s: &[f64]) -> Vec<Observation> {
        if self.error.is_none() {
            match self.call(t_s, poses, show_t_s) {
                Ok(frame) => return frame,
                Err(e) => self.error = Some(e),
            }
        }
        Vec::new()
    }

    fn latency_s(&self) -> f64 {
        self.latency_s
    }

    fn frame_dt_s(&self) -> f64 {
        self.frame_dt_s
    }
}

/// One closed-loop run with its frames from `frame_fn`: the RunResult JSON as
/// `simulate_show_closed_loop` gives it.
#[pyfunction]
#[pyo3(signature = (show_json, frame_fn, frame_rate_hz = 30.0, latency_s = 0.0, program_ozocode = None, noise_toml = None, seed = 0, run_index = 0, record_trace = false))]
#[allow(clippy::too_many_arguments)]
fn simulate_show_closed_loop_source(
    py: Python<'_>,
    show_json: &str,
    frame_fn: Bound<'_, PyAny>,
    frame_rate_hz: f64,
    latency_s: f64,
    program_ozocode: Option<&str>,
    noise_toml: Option<&str>,
    seed: u64,
    run_index: u64,
    record_trace: bool,
) -> PyResult<String> {
    if !(frame_rate_hz.is_finite() && frame_rate_hz >= 0.5 && latency_s.is_finite() && latency_s >= 0.0) {
        return Err(value_error(format!(
            "frame_rate_hz must be at least 0.5 and latency_s at least 0 (got {frame_rate_hz}, {latency_s})"
        )));
    }
    let (show, program, noise, cl) = inputs(py, show_json, program_ozocode, noise_toml, None, "camera")?;
    let opts = SimOptions { seed, run_index, record_trace, ..SimOptions::default() };
    let mut source = PySource { frame_fn, frame_dt_s: 1.0 / frame_rate_hz, latency_s, error: None };
    let run = simulate_closed_loop_with(&show, &program, &noise, &opts, &cl, &mut source);
    match source.error {
        Some(e) => Err(e),
        None => Ok(run_json(&run).to_string()),
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate_show_closed_loop_source, m)?)?;
    Ok(())
}
