//! Robot programs (`crates/ozomapf-program`, docs/programs.md) and rotation-aware planning
//! (`ozomapf_solve::rotation`, `ozomapf_core::rotation`):
//!
//! - `reflex_program(format, profile_toml, preset, wait_for_flash, wheel_track_mm)`: the paper's
//!   reflex program (Algorithms 2-3) with the display profile's colour-to-speed table, as
//!   `.ozocode` or Ozobot Python;
//! - `primitive_programs(instance, plan, timing_toml, format)`: per robot `(agent name, text)`;
//!   `primitive_placements(...)`: per robot `(agent name, start tile, start heading)`;
//! - `solve_rotations(...)`, `validate_rotations(...)`, `plan_headings(plan)`;
//! - `check_ozocode(text)`: `ozomapf program check` for `.ozocode` files, `(line, column,
//!   message)` per problem;
//! - `interpret_program(ozocode, colors, segments, max_actions)`: the action trace of a program
//!   in the interpreter with a scripted mock robot (the reference the Python stand-in is
//!   compared with).

use crate::errors::{input_error, value_error};
use crate::model::{xy, PyInstance, PyPlan, XY};
use crate::solve::{outcome_to_py, time_limit, PySolveOutcome};
use crate::validate::verdict_to_py;
use ozomapf_core::rotation::{heading_name, parse_heading, validate_rotations_from};
use ozomapf_core::Dir;
use ozomapf_program::primitives::{primitive_programs as make_programs, PrimitiveProfile};
use ozomapf_program::{
    check_ozocode as check_file, read_ozocode, reflex, write_ozocode, write_python_for, Action, Color, Direction,
    Interpreter, Program, PythonOptions, Robot, SpeedTable, DEFAULT_ROBOT_NAME,
};
use ozomapf_show::{Profile, PRESETS};
use ozomapf_solve::rotation::{solve_rotations as solve_rot, StartHeadings};
use ozomapf_solve::SolveOptions;
use pyo3::prelude::*;

fn show_profile(profile_toml: Option<&str>, preset: Option<&str>) -> PyResult<Profile> {
    match (profile_toml, preset) {
        (Some(text), _) => Profile::from_toml(text, "profile").map_err(input_error),
        (None, Some(name)) => Profile::preset(name)
            .ok_or_else(|| value_error(format!("unknown preset '{name}' (presets: {})", PRESETS.join(", ")))),
        (None, None) => Ok(Profile::default()),
    }
}

/// The program as `.ozocode` or as Ozobot Python opening the robot `robot_name` (the writer's
/// default name when `None`).
fn text_of(program: &Program, format: &str, options: &PythonOptions, robot_name: Option<&str>) -> PyResult<String> {
    if robot_name.is_some_and(|n| n.trim().is_empty()) {
        return Err(value_error("a robot name must not be empty".to_string()));
    }
    match format {
        "ozocode" => Ok(write_ozocode(program)),
        "py" | "python" => write_python_for(program, options, robot_name.unwrap_or(DEFAULT_ROBOT_NAME))
            .map_err(|e| value_error(e.to_string())),
        other => Err(value_error(format!("unknown program format '{other}' (expected ozocode or py)"))),
    }
}

/// The paper's reflex program with the profile's speed table (red, black, blue, other), as
/// `.ozocode` (`format="ozocode"`) or Ozobot Python (`format="py"`). With `wait_for_flash` it
/// first waits until the surface turns red (the display's start flash). The Python form opens
/// the robot `robot_name` (default: the writer's `Evo`).
#[pyfunction]
#[pyo3(signature = (
    format = "ozocode", profile_toml = None, preset = None, wait_for_flash = false, wheel_track_mm = 23.0,
    robot_name = None
))]
fn reflex_program(
    format: &str,
    profile_toml: Option<&str>,
    preset: Option<&str>,
    wait_for_flash: bool,
    wheel_track_mm: f64,
    robot_name: Option<&str>,
) -> PyResult<String> {
    let p = show_profile(profile_toml, preset)?;
    let r = &p.robot;
    let speeds = SpeedTable::new(
        vec![(Color::Red, r.speed_red_mm_s), (Color::Black, r.speed_black_mm_s), (Color::Blue, r.speed_blue_mm_s)],
        r.speed_other_mm_s,
    );
    let program = reflex(&speeds, wait_for_flash.then_some(Color::Red));
    let options = PythonOptions {
        wheel_track_mm,
        comment: vec![
            format!("The paper's reflex program (Algorithms 2-3), display profile '{}'.", p.name),
            format!(
                "Speeds: red {} mm/s, black {} mm/s, blue {} mm/s, other {} mm/s{}.",
                r.speed_red_mm_s,
                r.speed_black_mm_s,
                r.speed_blue_mm_s,
                r.speed_other_mm_s,
                if wait_for_flash { "; starts on the red flash" } else { "" }
            ),
        ],
    };
    text_of(&program, format, &options, robot_name)
}

fn timing(timing_toml: Option<&str>) -> PyResult<PrimitiveProfile> {
    match timing_toml {
        Some(t) => PrimitiveProfile::from_toml(t).map_err(|e| value_error(e.to_string())),
        None => Ok(PrimitiveProfile::default()),
    }
}

/// Per robot, `(agent name, program text)` of its primitive program (docs/programs.md), in
/// instance order; the Python form opens the robot named after its agent. `timing_toml`: the
/// timing profile (default Table 1). A plan that is not a rotation plan raises `ValueError`
/// naming the agent and step.
#[pyfunction]
#[pyo3(signature = (instance, plan, timing_toml = None, format = "ozocode"))]
fn primitive_programs(
    instance: &PyInstance,
    plan: &PyPlan,
    timing_toml: Option<&str>,
    format: &str,
) -> PyResult<Vec<(String, String)>> {
    let profile = timing(timing_toml)?;
    let programs = make_programs(&instance.inner, &plan.inner, &profile).map_err(|e| value_error(e.to_string()))?;
    let options = PythonOptions { wheel_track_mm: profile.wheel_track_mm, comment: vec![] };
    programs
        .into_iter()
        .map(|ap| {
            let mut o = options.clone();
            o.comment = vec![format!(
                "Primitive program of agent '{}': start at {} facing {}.",
                ap.name,
                ap.start,
                heading_name(ap.heading)
            )];
            let text = text_of(&ap.program, format, &o, Some(&ap.name))?;
            Ok((ap.name, text))
        })
        .collect()
}

/// Per robot, `(agent name, start tile, start heading)`: where to place it for its primitive
/// program.
#[pyfunction]
#[pyo3(signature = (instance, plan, timing_toml = None))]
fn primitive_placements(
    instance: &PyInstance,
    plan: &PyPlan,
    timing_toml: Option<&str>,
) -> PyResult<Vec<(String, XY, String)>> {
    let profile = timing(timing_toml)?;
    let programs = make_programs(&instance.inner, &plan.inner, &profile).map_err(|e| value_error(e.to_string()))?;
    Ok(programs.into_iter().map(|ap| (ap.name, xy(ap.start), heading_name(ap.heading).to_string())).collect())
}

/// `None`/`"free"`: the solver picks; one heading for all; or a comma-separated list per agent.
fn start_headings(spec: Option<&str>) -> PyResult<StartHeadings> {
    let Some(spec) = spec.map(str::trim).filter(|s| !s.is_empty() && !s.eq_ignore_ascii_case("free")) else {
        return Ok(StartHeadings::Free);
    };
    let parsed: Vec<Dir> = spec
        .split(',')
        .map(|w| {
            parse_heading(w).ok_or_else(|| {
                value_error(format!("unknown heading '{}' (expected right, down, left, up or X_PLUS, ...)", w.trim()))
            })
        })
        .collect::<PyResult<_>>()?;
    Ok(if parsed.len() == 1 { StartHeadings::All(parsed[0]) } else { StartHeadings::PerAgent(parsed) })
}

/// Solves with rotations (forward, turn left, turn right, wait), optimal in sum-of-costs.
/// `start_heading`: `None`/`"free"`, one heading, or one per agent (`"right,up,..."`).
#[pyfunction]
#[pyo3(signature = (instance, semantics = "standard", start_heading = None, time_limit_s = None, seed = 0))]
fn solve_rotations(
    py: Python<'_>,
    instance: &PyInstance,
    semantics: &str,
    start_heading: Option<&str>,
    time_limit_s: Option<f64>,
    seed: u64,
) -> PyResult<PySolveOutcome> {
    let time_limit = time_limit(time_limit_s)?;
    let start = start_headings(start_heading)?;
    start.check(&instance.inner).map_err(value_error)?;
    let opts = SolveOptions { semantics: crate::model::semantics(semantics)?, time_limit, seed };
    let outcome = py.detach(|| solve_rot(&instance.inner, &opts, &start));
    outcome_to_py(py, outcome)
}

/// Validates a rotation-aware plan (headings one per position, each step one action, plus
/// everything `validate` checks): `PlanCosts` or the first `Violation`. A `start_heading` (one,
/// or one per agent) is required of the plan's first headings.
#[pyfunction]
#[pyo3(signature = (instance, plan, semantics = "standard", start_heading = None))]
fn validate_rotations(
    py: Python<'_>,
    instance: &PyInstance,
    plan: &PyPlan,
    semantics: &str,
    start_heading: Option<&str>,
) -> PyResult<Py<PyAny>> {
    let sem = crate::model::semantics(semantics)?;
    let n = instance.inner.agents.len();
    let starts: Option<Vec<Dir>> = match start_headings(start_heading)? {
        StartHeadings::Free => None,
        StartHeadings::All(d) => Some(vec![d; n]),
        StartHeadings::PerAgent(v) => Some(v),
    };
    let verdict = validate_rotations_from(&instance.inner, &plan.inner, sem, starts.as_deref());
    verdict_to_py(py, verdict)
}

/// The plan's headings (`right`, `down`, `left`, `up`) per path and time step, or `None`.
#[pyfunction]
fn plan_headings(plan: &PyPlan) -> Option<Vec<Vec<String>>> {
    plan.inner
        .headings
        .as_ref()
        .map(|h| h.iter().map(|p| p.iter().map(|d| heading_name(*d).to_string()).collect()).collect())
}

/// The scripted robot both the interpreter and the Python stand-in run against: after `k` timed
/// actions the surface shows `colors[k % len]`; after `j` line followings there is a way
/// straight while `j < segments`.
struct Scripted {
    colors: Vec<Color>,
    actions: usize,
    follows: usize,
    segments: usize,
}

impl Robot for Scripted {
    fn surface_color(&mut self) -> Color {
        self.colors[self.actions % self.colors.len()]
    }
    fn way_available(&mut self, d: Direction) -> bool {
        d == Direction::Forward && self.follows < self.segments
    }
    fn set_line_follow_speed(&mut self, _speed_mm_s: f64) {}
    fn choose_direction(&mut self, _d: Direction) {}
}

/// Speed and direction as the robot last got them, recorded with each action.
struct Recording {
    inner: Scripted,
    speed_mm_s: f64,
    direction: Direction,
}

impl Robot for Recording {
    fn surface_color(&mut self) -> Color {
        self.inner.surface_color()
    }
    fn way_available(&mut self, d: Direction) -> bool {
        self.inner.way_available(d)
    }
    fn set_line_follow_speed(&mut self, speed_mm_s: f64) {
        self.speed_mm_s = speed_mm_s;
    }
    fn choose_direction(&mut self, d: Direction) {
        self.direction = d;
    }
}

fn direction_word(d: Direction) -> &'static str {
    match d {
        Direction::Forward => "straight",
        Direction::Left => "left",
        Direction::Right => "right",
        Direction::Backward => "backward",
    }
}

/// The first `max_actions` actions of an `.ozocode` program in the interpreter against the
/// scripted robot: `("follow_line", speed, direction)`, `("rotate", angle_deg, speed_mm_s)`,
/// `("move", mm, speed)`, `("delay", t_s, "")`, `("stop", 0, "")`, `("exit"|"finished", 0, "")`.
#[pyfunction]
#[pyo3(signature = (ozocode, colors, segments, max_actions = 100))]
fn interpret_program(
    ozocode: &str,
    colors: Vec<String>,
    segments: usize,
    max_actions: usize,
) -> PyResult<Vec<(String, f64, String)>> {
    let program = read_ozocode(ozocode).map_err(|e| value_error(e.to_string()))?;
    let colors: Vec<Color> = colors
        .iter()
        .map(|c| {
            Color::ALL
                .into_iter()
                .find(|k| k.name() == c.to_ascii_lowercase())
                .ok_or_else(|| value_error(format!("unknown colour '{c}'")))
        })
        .collect::<PyResult<_>>()?;
    if colors.is_empty() {
        return Err(value_error("colors must not be empty"));
    }
    let mut robot = Recording {
        inner: Scripted { colors, actions: 0, follows: 0, segments },
        speed_mm_s: 0.0,
        direction: Direction::Forward,
    };
    let mut it = Interpreter::new(&program);
    let mut out = Vec::new();
    while out.len() < max_actions {
        let action = it.step(&mut robot);
        let entry = match &action {
            Action::FollowLineToIntersection => {
                robot.inner.follows += 1;
                ("follow_line".to_string(), robot.speed_mm_s, direction_word(robot.direction).to_string())
            }
            Action::Rotate { angle_deg, speed_mm_s } => ("rotate".into(), *angle_deg, format!("{speed_mm_s}")),
            Action::Move { distance_mm, speed_mm_s } => ("move".into(), *distance_mm, format!("{speed_mm_s}")),
            Action::Delay { t_s } => ("delay".into(), *t_s, String::new()),
            Action::StopMotors => ("stop".into(), 0.0, String::new()),
            Action::Exit => ("exit".into(), 0.0, String::new()),
            Action::Finished => ("finished".into(), 0.0, String::new()),
            Action::Error(e) => return Err(value_error(e.to_string())),
        };
        robot.inner.actions += 1;
        out.push(entry);
        if action.is_final() {
            break;
        }
    }
    Ok(out)
}

/// Every problem in an `.ozocode` file, in file order, as `(line, column, message)`: blocks the
/// twin does not know or cannot run, numbers outside the editor's range -128..127, encodings the
/// repository's table of public files lacks. `ValueError` ("line L, column C: ...") if the text
/// is not Blockly XML.
#[pyfunction]
fn check_ozocode(text: &str) -> PyResult<Vec<(u32, u32, String)>> {
    let found = check_file(text).map_err(|e| value_error(e.to_string()))?;
    Ok(found.into_iter().map(|f| (f.line, f.column, f.message)).collect())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(check_ozocode, m)?)?;
    m.add_function(wrap_pyfunction!(reflex_program, m)?)?;
    m.add_function(wrap_pyfunction!(primitive_programs, m)?)?;
    m.add_function(wrap_pyfunction!(primitive_placements, m)?)?;
    m.add_function(wrap_pyfunction!(solve_rotations, m)?)?;
    m.add_function(wrap_pyfunction!(validate_rotations, m)?)?;
    m.add_function(wrap_pyfunction!(plan_headings, m)?)?;
    m.add_function(wrap_pyfunction!(interpret_program, m)?)?;
    Ok(())
}
