//! Closed-loop execution (docs/closed-loop.md): `simulate_show_closed_loop(show_json, ...,
//! camera_toml)` -> one closed-loop run's JSON (the RunResult, its `closed_loop` part with each
//! robot's time map, and the trace carrying the time maps), `run_experiment_closed_loop(...)` ->
//! the JSON list of the runs' outcomes, `camera_model(name)` the TOML of `default` or `ideal`, and
//! the class `Monitor(show_json)`, which a live tracker drives: `observe(t_s, observations)` ->
//! the holds (JSON), `show_time(agent, t_s)`, `time_maps()`. No camera TOML: the default error
//! model; `"ideal"`: the true poses.

use crate::errors::{input_error, value_error};
use crate::sim::{noise, program, run_row};
use ozomapf_program::Program;
use ozomapf_show::Show;
use ozomapf_sim::closed_loop::{
    run_many_closed_loop, simulate_closed_loop, CameraModel, ClosedLoopOptions, ClosedLoopRun, Monitor, MonitorParams,
    Observation,
};
use ozomapf_sim::{NoiseConfig, SimOptions};
use pyo3::prelude::*;

fn camera(camera_toml: Option<&str>, source: &str) -> PyResult<CameraModel> {
    match camera_toml {
        None => Ok(CameraModel::default()),
        Some("ideal") => Ok(CameraModel::ideal()),
        Some(text) => CameraModel::from_toml(text, source).map_err(input_error),
    }
}

pub fn run_json(r: &ClosedLoopRun) -> serde_json::Value {
    let mut v = serde_json::to_value(&r.result).unwrap_or_default();
    let maps = serde_json::to_value(&r.time_maps).unwrap_or_default();
    if let Some(trace) = v.get_mut("trace").and_then(|t| t.as_object_mut()) {
        trace.insert("time_maps".into(), maps.clone());
    }
    v["closed_loop"] = serde_json::json!({"time_maps": maps, "held_s": r.held_s, "timed_out": r.timed_out});
    v
}

/// One closed-loop run: the RunResult JSON with `closed_loop: {time_maps, held_s, timed_out}`
/// (and `trace.time_maps` when traced).
#[pyfunction]
#[pyo3(signature = (show_json, program_ozocode = None, noise_toml = None, seed = 0, run_index = 0, record_trace = false, camera_toml = None, camera_source = "camera"))]
#[allow(clippy::too_many_arguments)]
fn simulate_show_closed_loop(
    py: Python<'_>,
    show_json: &str,
    program_ozocode: Option<&str>,
    noise_toml: Option<&str>,
    seed: u64,
    run_index: u64,
    record_trace: bool,
    camera_toml: Option<&str>,
    camera_source: &str,
) -> PyResult<String> {
    let (show, program, noise, cl) = inputs(py, show_json, program_ozocode, noise_toml, camera_toml, camera_source)?;
    let opts = SimOptions { seed, run_index, record_trace, ..SimOptions::default() };
    Ok(py.detach(|| run_json(&simulate_closed_loop(&show, &program, &noise, &opts, &cl)).to_string()))
}

/// The show, robot program, noise and monitor options both closed-loop entry points read.
pub fn inputs(
    py: Python<'_>,
    show_json: &str,
    program_ozocode: Option<&str>,
    noise_toml: Option<&str>,
    camera_toml: Option<&str>,
    camera_source: &str,
) -> PyResult<(Show, Program, NoiseConfig, ClosedLoopOptions)> {
    let show = py.detach(|| Show::from_json(show_json, "show")).map_err(input_error)?;
    let program = program(&show, program_ozocode)?;
    let noise = noise(noise_toml)?;
    let cl = ClosedLoopOptions { camera: camera(camera_toml, camera_source)?, ..Default::default() };
    Ok((show, program, noise, cl))
}

/// `runs` closed-loop runs: a JSON list of `{"run_index", "seed", "outcome", "sim_time_s",
/// "final_poses", "held_s", "timed_out"}`, the same at any number of threads.
#[pyfunction]
#[pyo3(signature = (show_json, program_ozocode = None, noise_toml = None, seed = 0, runs = 32, threads = 0, camera_toml = None, camera_source = "camera"))]
#[allow(clippy::too_many_arguments)]
fn run_experiment_closed_loop(
    py: Python<'_>,
    show_json: &str,
    program_ozocode: Option<&str>,
    noise_toml: Option<&str>,
    seed: u64,
    runs: u64,
    threads: usize,
    camera_toml: Option<&str>,
    camera_source: &str,
) -> PyResult<String> {
    let (show, program, noise, cl) = inputs(py, show_json, program_ozocode, noise_toml, camera_toml, camera_source)?;
    let json = py.detach(|| {
        let opts = SimOptions { seed, ..SimOptions::default() };
        let list: Vec<serde_json::Value> = run_many_closed_loop(&show, &program, &noise, &opts, &cl, runs, threads)
            .iter()
            .map(|r| {
                let mut row = run_row(&r.result);
                row["held_s"] = serde_json::json!(r.held_s);
                row["timed_out"] = serde_json::json!(r.timed_out);
                row
            })
            .collect();
        serde_json::to_string(&list)
    });
    json.map_err(|e| value_error(e.to_string()))
}

/// The camera model TOML of `default` (the error model's defaults) or `ideal`.
#[pyfunction]
fn camera_model(name: &str) -> PyResult<String> {
    match name {
        "default" => Ok(CameraModel::default().to_toml()),
        "ideal" => Ok(CameraModel::ideal().to_toml()),
        _ => Err(value_error(format!("unknown camera model '{name}' (models: default, ideal)"))),
    }
}

/// The execution monitor of one show, driven from outside (a live tracker).
#[pyclass(name = "Monitor", module = "ozomapf._core")]
pub struct PyMonitor {
    inner: Monitor,
}

#[pymethods]
impl PyMonitor {
    #[new]
    fn new(show_json: &str) -> PyResult<PyMonitor> {
        let show = Show::from_json(show_json, "show").map_err(input_error)?;
        Ok(PyMonitor { inner: Monitor::new(&show, MonitorParams::default()) })
    }

    /// Takes one frame's observations `[(agent, t_s, x_mm, y_mm, heading_deg, visible), ...]`
    /// (a pose of `None`: not seen) and decides at wall time `t_s`: the holds as a JSON list.
    fn observe(&mut self, t_s: f64, observations: Vec<ObservationRow>) -> PyResult<String> {
        let frame = observations_of(observations);
        serde_json::to_string(&self.inner.observe(t_s, &frame)).map_err(|e| value_error(e.to_string()))
    }

    /// Agent `agent`'s show time at wall time `t_s` (its clock brought there).
    fn show_time(&mut self, agent: usize, t_s: f64) -> f64 {
        self.inner.show_time(agent, t_s)
    }

    /// Every robot's time map so far: JSON list of `[[wall_t_s, show_t_s], ...]`.
    fn time_maps(&self) -> PyResult<String> {
        serde_json::to_string(&self.inner.time_maps()).map_err(|e| value_error(e.to_string()))
    }

    /// Whether every robot's show has ended.
    fn all_ended(&self) -> bool {
        self.inner.all_ended()
    }
}

/// One frame's observations as Python gives them: `(agent, t_s, x_mm, y_mm, heading_deg,
/// visible)`, a pose of `None` (or not finite) for a robot not seen.
pub type ObservationRow = (usize, f64, Option<f64>, Option<f64>, Option<f64>, bool);

pub fn observations_of(rows: Vec<ObservationRow>) -> Vec<Observation> {
    rows.into_iter()
        .map(|(agent, t, x, y, h, visible)| Observation {
            agent,
            t_s: t,
            x_mm: x.unwrap_or(f64::NAN),
            y_mm: y.unwrap_or(f64::NAN),
            heading_deg: h.unwrap_or(0.0),
            visible: visible && x.is_some_and(f64::is_finite) && y.is_some_and(f64::is_finite),
        })
        .collect()
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate_show_closed_loop, m)?)?;
    m.add_function(wrap_pyfunction!(run_experiment_closed_loop, m)?)?;
    m.add_function(wrap_pyfunction!(camera_model, m)?)?;
    m.add_class::<PyMonitor>()?;
    Ok(())
}
