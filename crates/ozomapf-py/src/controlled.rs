//! Robots driven by Python: `simulate_show_controlled(show_json, controllers, noise_toml, seed,
//! run_index, record_trace)` runs the twin (crates/ozomapf-sim) where robot i's actions come
//! from the Python object `controllers[i]` instead of an `.ozocode` interpreter. Each time the
//! robot's previous action has completed the twin calls `controllers[i].step(view)` with a
//! [`ProgramView`] (what the program sees: the surface colour, with the colour noise; the ways
//! at an intersection; the line-following speed and picked direction it may set), and the
//! controller returns the next action as a tuple: `("follow_line",)`, `("stop",)`,
//! `("move", distance_mm, speed_mm_s)`, `("rotate", angle_deg, wheel_speed_mm_s)` (positive:
//! left), `("delay", t_s)`, `("exit",)` or `("finished",)`. The first exception a controller
//! raises (or a malformed action) ends that robot's program and is raised from the call once
//! the run is over. The GIL is held throughout (the controllers are Python).
//!
//! This is what `python/ozomapf/twin/evo_library.py` uses to run the Python form of a program
//! (`ozomapf program reflex -o reflex.py`) in the twin through Ozobot's own `ozobot-evo` (each
//! controller relays to a Python 3.13 child running the program under the real library), and
//! `python/ozomapf/twin/evo_standin.py`, the stand-in for that library used without Python 3.13.

use crate::errors::{input_error, value_error};
use ozomapf_program::{Action, Direction, Robot};
use ozomapf_show::Show;
use ozomapf_sim::robot::ProgramIo;
use ozomapf_sim::{simulate_controlled, Controller, DetachedIo, NoiseConfig, ShowWorld, SimOptions};
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use std::cell::RefCell;
use std::rc::Rc;

/// What a program sees of its robot at one decision (valid during that `step` call only).
#[pyclass(module = "ozomapf._core", unsendable)]
pub struct ProgramView {
    io: Option<DetachedIo>,
}

fn direction_of(name: &str) -> PyResult<Direction> {
    match name {
        "forward" | "straight" => Ok(Direction::Forward),
        "left" => Ok(Direction::Left),
        "right" => Ok(Direction::Right),
        "backward" | "back" => Ok(Direction::Backward),
        _ => Err(value_error(format!("unknown direction '{name}' (forward, left, right, backward)"))),
    }
}

impl ProgramView {
    fn io(&mut self) -> PyResult<&mut DetachedIo> {
        self.io.as_mut().ok_or_else(|| PyRuntimeError::new_err("this view of the robot is from an earlier step"))
    }
}

#[pymethods]
impl ProgramView {
    /// The colour the colour sensor reads now (lower-case name, e.g. "red").
    fn surface_color(&mut self) -> PyResult<&'static str> {
        Ok(self.io()?.surface_color().name())
    }

    /// Whether the intersection (or line end) the robot is at has a way in `direction`
    /// ("forward", "left", "right", "backward").
    fn way_available(&mut self, direction: &str) -> PyResult<bool> {
        let d = direction_of(direction)?;
        Ok(self.io()?.way_available(d))
    }

    /// The speed of later line following, mm/s.
    fn set_line_follow_speed(&mut self, speed_mm_s: f64) -> PyResult<()> {
        self.io()?.set_line_follow_speed(speed_mm_s);
        Ok(())
    }

    /// The way to take when line following next leaves an intersection.
    fn choose_direction(&mut self, direction: &str) -> PyResult<()> {
        let d = direction_of(direction)?;
        self.io()?.choose_direction(d);
        Ok(())
    }
}

fn action_of(value: &Bound<'_, PyAny>) -> PyResult<Action> {
    let tuple = value
        .cast::<PyTuple>()
        .map_err(|_| value_error(format!("a controller's step must return a tuple, not {value}")))?;
    let kind: String = tuple.get_item(0)?.extract()?;
    let num = |i: usize| -> PyResult<f64> { tuple.get_item(i)?.extract() };
    Ok(match kind.as_str() {
        "follow_line" => Action::FollowLineToIntersection,
        "stop" => Action::StopMotors,
        "move" => Action::Move { distance_mm: num(1)?, speed_mm_s: num(2)? },
        "rotate" => Action::Rotate { angle_deg: num(1)?, speed_mm_s: num(2)? },
        "delay" => Action::Delay { t_s: num(1)? },
        "exit" => Action::Exit,
        "finished" => Action::Finished,
        _ => return Err(value_error(format!("unknown action '{kind}' from a controller"))),
    })
}

/// A Python object as a robot's controller; its first error is kept for the caller.
struct PyController<'py> {
    obj: Bound<'py, PyAny>,
    error: Rc<RefCell<Option<PyErr>>>,
}

impl PyController<'_> {
    fn try_step(&mut self, io: &mut ProgramIo<'_>) -> PyResult<Action> {
        let py = self.obj.py();
        let view = Bound::new(py, ProgramView { io: Some(DetachedIo::detach(io)) })?;
        let result = self.obj.call_method1("step", (view.clone(),));
        if let Some(d) = view.borrow_mut().io.take() {
            d.attach(io);
        }
        action_of(&result?)
    }
}

impl Controller for PyController<'_> {
    fn step(&mut self, io: &mut ProgramIo<'_>) -> Action {
        if self.error.borrow().is_some() {
            return Action::Exit;
        }
        match self.try_step(io) {
            Ok(a) => a,
            Err(e) => {
                self.error.borrow_mut().get_or_insert(e);
                Action::Exit
            }
        }
    }
}

/// One run of the twin on a show (its JSON) with robot i driven by `controllers[i]`: the
/// RunResult as JSON, as `simulate_show` gives it. No noise TOML: all noise off.
#[pyfunction]
#[pyo3(signature = (show_json, controllers, noise_toml = None, seed = 0, run_index = 0, record_trace = false))]
fn simulate_show_controlled(
    show_json: &str,
    controllers: Vec<Bound<'_, PyAny>>,
    noise_toml: Option<&str>,
    seed: u64,
    run_index: u64,
    record_trace: bool,
) -> PyResult<String> {
    let show = Show::from_json(show_json, "show").map_err(input_error)?;
    if controllers.len() != show.agents.len() {
        return Err(value_error(format!(
            "{} controllers for a show of {} robots",
            controllers.len(),
            show.agents.len()
        )));
    }
    let noise = match noise_toml {
        Some(text) => NoiseConfig::from_toml(text, "noise").map_err(input_error)?,
        None => NoiseConfig::off(),
    };
    let error = Rc::new(RefCell::new(None));
    let boxed: Vec<Box<dyn Controller + '_>> = controllers
        .into_iter()
        .map(|obj| Box::new(PyController { obj, error: error.clone() }) as Box<dyn Controller>)
        .collect();
    let opts = SimOptions { seed, run_index, record_trace, ..SimOptions::default() };
    let world = ShowWorld::new(&show);
    let result = simulate_controlled(&world, &show, boxed, &noise, &opts);
    if let Some(e) = error.borrow_mut().take() {
        return Err(e);
    }
    Ok(result.to_json())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<ProgramView>()?;
    m.add_function(wrap_pyfunction!(simulate_show_controlled, m)?)?;
    Ok(())
}
