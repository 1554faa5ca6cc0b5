//! ozomapf's own plan format: a versioned JSON document that embeds its instance.
//!
//! ```json
//! {
//!   "schema": "ozomapf.plan/1",
//!   "ozomapf_version": "0.1.0",
//!   "instance": {"title": "snake", "width": 10, "height": 2, "blocked": [], "walls": [[[0,0],[0,1]]],
//!                "agents": [{"name": "a1", "start": [5,0], "goal": [0,1]}]},
//!   "semantics": "m2u",
//!   "objective": "soc",
//!   "cost": 12,
//!   "makespan": 5,
//!   "solver": {"name": "cbs", "version": "0.1.0", "seed": 0, "stats": {"expanded": 10}},
//!   "agents": [{"name": "a1", "path": [[5,0],[4,0]]}]
//! }
//! ```
//!
//! `semantics`, `objective`, `cost`, `makespan` and `solver` are optional. A rotation-aware plan
//! (one with headings, see [`crate::rotation`]) is written as schema `ozomapf.plan/2`, each
//! agent with `"headings": ["right", "up", ...]` beside its path; plans without headings are
//! still written as `ozomapf.plan/1`. Both major versions are read; a document whose `schema`
//! has another major version is refused with a clear error.

use super::text::{check_size, checked, line_of_offset, LineIndex};
use crate::error::InputError;
use crate::grid::{Cell, Dir, Grid};
use crate::instance::{Agent, Instance};
use crate::plan::{AgentPath, Plan, SolverInfo};
use crate::semantics::Semantics;
use serde::{Deserialize, Serialize};

/// The schema this version writes for plans without headings.
pub const PLAN_SCHEMA: &str = "ozomapf.plan/1";
/// The schema this version writes for rotation-aware plans (with headings).
pub const PLAN_SCHEMA_HEADINGS: &str = "ozomapf.plan/2";
const SCHEMA_NAME: &str = "ozomapf.plan/";
/// The major versions read: 1 (no headings) and 2 (optional headings per agent).
const SCHEMA_MAJORS: [u64; 2] = [1, 2];

/// An instance as JSON.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct InstanceJson {
    title: String,
    width: u32,
    height: u32,
    #[serde(default)]
    blocked: Vec<Cell>,
    #[serde(default)]
    walls: Vec<[Cell; 2]>,
    agents: Vec<AgentJson>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct AgentJson {
    name: String,
    start: Cell,
    goal: Cell,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PathJson {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    path: Vec<Cell>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    headings: Option<Vec<Dir>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanDoc {
    #[allow(dead_code)]
    schema: String,
    #[serde(default)]
    #[allow(dead_code)]
    ozomapf_version: Option<String>,
    instance: InstanceJson,
    #[serde(default)]
    semantics: Option<Semantics>,
    #[serde(default)]
    objective: Option<String>,
    #[serde(default)]
    cost: Option<u64>,
    #[serde(default)]
    makespan: Option<u64>,
    #[serde(default)]
    solver: Option<SolverInfo>,
    agents: Vec<PathJson>,
}

#[derive(Deserialize)]
struct SchemaOnly {
    #[serde(default)]
    schema: Option<serde_json::Value>,
}

fn json_error(source: &str, e: serde_json::Error) -> InputError {
    let line = (e.line() > 0).then_some(e.line());
    let mut message = e.to_string();
    // serde_json appends " at line L column C"; the line is in the error already.
    if let Some(i) = message.rfind(" at line ") {
        message.truncate(i);
    }
    InputError::new(source, line, message)
}

fn to_instance(
    ij: InstanceJson,
    source: &str,
    agent_line: impl Fn(usize) -> Option<usize>,
) -> Result<Instance, InputError> {
    check_size(source, None, ij.width as u64, ij.height as u64)?;
    let mut grid = Grid::open(ij.width, ij.height);
    for c in &ij.blocked {
        if !grid.contains(*c) {
            return Err(InputError::whole(
                source,
                format!("the blocked tile {c} is outside the {}x{} map", ij.width, ij.height),
            ));
        }
        grid.set_blocked(*c, true);
    }
    for [a, b] in &ij.walls {
        for c in [a, b] {
            if !grid.is_free(*c) {
                return Err(InputError::whole(
                    source,
                    format!("the wall {a}-{b} has its end {c} outside the map or on a blocked tile"),
                ));
            }
        }
        if !grid.add_wall(*a, *b) {
            return Err(InputError::whole(source, format!("the wall {a}-{b} is not between neighbouring tiles")));
        }
    }
    let agents = ij.agents.into_iter().map(|a| Agent { name: a.name, start: a.start, goal: a.goal }).collect();
    checked(Instance { title: ij.title, grid, agents }, source, |i, _| agent_line(i))
}

fn from_instance(instance: &Instance) -> InstanceJson {
    let g = &instance.grid;
    InstanceJson {
        title: instance.title.clone(),
        width: g.width(),
        height: g.height(),
        blocked: g.blocked_cells(),
        walls: g.walls().into_iter().map(|(a, b)| [a, b]).collect(),
        agents: instance
            .agents
            .iter()
            .map(|a| AgentJson { name: a.name.clone(), start: a.start, goal: a.goal })
            .collect(),
    }
}

/// An instance as a JSON value (`title`, `width`, `height`, `blocked`, `walls`, `agents`), as
/// embedded in plan documents.
pub fn instance_to_json(instance: &Instance) -> serde_json::Value {
    serde_json::to_value(from_instance(instance)).unwrap_or(serde_json::Value::Null)
}

/// An instance from a JSON value written by [`instance_to_json`]; checked.
pub fn instance_from_json(value: &serde_json::Value, source: &str) -> Result<Instance, InputError> {
    let ij = InstanceJson::deserialize(value).map_err(|e| InputError::whole(source, format!("bad instance: {e}")))?;
    to_instance(ij, source, |_| None)
}

/// Checks the `schema` field: `ozomapf.plan/1` or `/2` (or `1.x`, `2.x`); returns the major.
fn check_schema(text: &str, source: &str) -> Result<u64, InputError> {
    let head: SchemaOnly = serde_json::from_str(text).map_err(|e| json_error(source, e))?;
    let line = text.find("\"schema\"").map(|o| line_of_offset(text, o));
    let schema = match head.schema {
        None => {
            return Err(InputError::whole(
                source,
                format!("not an ozomapf plan: there is no \"schema\" (expected \"{PLAN_SCHEMA}\")"),
            ))
        }
        Some(serde_json::Value::String(s)) => s,
        Some(other) => return Err(InputError::new(source, line, format!("the schema {other} is not a string"))),
    };
    let Some(version) = schema.strip_prefix(SCHEMA_NAME) else {
        return Err(InputError::new(
            source,
            line,
            format!("not an ozomapf plan: the schema is \"{schema}\", expected \"{PLAN_SCHEMA}\""),
        ));
    };
    let major = version.split('.').next().and_then(|m| m.parse::<u64>().ok());
    match major {
        Some(m) if SCHEMA_MAJORS.contains(&m) => Ok(m),
        Some(m) => Err(InputError::new(
            source,
            line,
            format!(
                "the plan has schema version {m} (\"{schema}\"); this ozomapf {} reads versions 1 and 2",
                crate::VERSION
            ),
        )),
        None => Err(InputError::new(source, line, format!("the schema \"{schema}\" has no version number"))),
    }
}

/// Reads an ozomapf plan document: the plan and the instance it embeds.
pub fn read(text: &str, source: &str) -> Result<(Plan, Instance), InputError> {
    let major = check_schema(text, source)?;
    let doc: PlanDoc = serde_json::from_str(text).map_err(|e| json_error(source, e))?;
    let with_headings = doc.agents.iter().filter(|p| p.headings.is_some()).count();
    if with_headings > 0 && major < 2 {
        return Err(InputError::whole(
            source,
            format!("agents have \"headings\", which schema version 1 does not have: use \"{PLAN_SCHEMA_HEADINGS}\""),
        ));
    }
    if with_headings > 0 && with_headings < doc.agents.len() {
        return Err(InputError::whole(
            source,
            format!("{with_headings} of {} agents have \"headings\": either all or none", doc.agents.len()),
        ));
    }
    let headings =
        (with_headings > 0).then(|| doc.agents.iter().map(|p| p.headings.clone().unwrap_or_default()).collect());
    // The line of instance agent i: the i-th "start" key after "instance".
    let inst_at = text.find("\"instance\"").unwrap_or(0);
    let index = LineIndex::new(text);
    let starts: Vec<usize> = text[inst_at..].match_indices("\"start\"").map(|(o, _)| index.line(inst_at + o)).collect();
    let instance = to_instance(doc.instance, source, |i| starts.get(i).copied())?;
    let plan = Plan {
        paths: doc.agents.into_iter().map(|p| AgentPath { name: p.name, cells: p.path }).collect(),
        headings,
        semantics: doc.semantics,
        stated_cost: doc.cost,
        stated_makespan: doc.makespan,
        objective: doc.objective,
        solver: doc.solver,
    };
    Ok((plan, instance))
}

fn compact<T: Serialize>(v: &T) -> String {
    serde_json::to_string(v).unwrap_or_else(|_| "null".to_string())
}

/// A JSON array with one element per line.
fn array_lines(items: &[String], indent: &str) -> String {
    if items.is_empty() {
        return "[]".to_string();
    }
    let inner = format!("{indent}  ");
    format!("[\n{inner}{}\n{indent}]", items.join(&format!(",\n{inner}")))
}

/// The instance as a readable JSON object (keys in a fixed order, one agent a line), indented
/// by `indent`.
pub fn instance_json_text(instance: &Instance, indent: &str) -> String {
    let ij = from_instance(instance);
    let i2 = format!("{indent}  ");
    let agents: Vec<String> = ij.agents.iter().map(compact).collect();
    format!(
        "{{\n{i2}\"title\": {},\n{i2}\"width\": {},\n{i2}\"height\": {},\n{i2}\"blocked\": {},\n{i2}\"walls\": {},\n{i2}\"agents\": {}\n{indent}}}",
        compact(&ij.title),
        ij.width,
        ij.height,
        compact(&ij.blocked),
        compact(&ij.walls),
        array_lines(&agents, &i2)
    )
}

/// Writes a plan document. Paths are bound to the instance's agents (by name where the plan
/// names them, else by position) and named after them. Cost and makespan are the plan's stated
/// ones, else the validator's where the plan is valid (under its semantics, default standard).
/// A plan with headings is written as schema 2 with them.
pub fn write(plan: &Plan, instance: &Instance) -> String {
    let costs = crate::validate::validate(instance, plan, plan.semantics.unwrap_or_default()).ok();
    let schema = if plan.headings.is_some() { PLAN_SCHEMA_HEADINGS } else { PLAN_SCHEMA };
    let cost = plan.stated_cost.or(costs.as_ref().map(|c| c.sum_of_costs));
    let makespan = plan.stated_makespan.or(costs.as_ref().map(|c| c.makespan));
    let mut fields: Vec<(&str, String)> = vec![
        ("schema", compact(&schema)),
        ("ozomapf_version", compact(&crate::VERSION)),
        ("instance", instance_json_text(instance, "  ")),
    ];
    if let Some(s) = plan.semantics {
        fields.push(("semantics", compact(&s)));
    }
    if let Some(o) = &plan.objective {
        fields.push(("objective", compact(o)));
    }
    if let Some(c) = cost {
        fields.push(("cost", c.to_string()));
    }
    if let Some(m) = makespan {
        fields.push(("makespan", m.to_string()));
    }
    if let Some(s) = &plan.solver {
        fields.push(("solver", compact(s)));
    }
    let paths: Vec<String> = plan
        .paths
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let name = p.name.clone().or_else(|| instance.agents.get(k).map(|a| a.name.clone()));
            let headings = plan.headings.as_ref().map(|h| h.get(k).cloned().unwrap_or_default());
            compact(&PathJson { name, path: p.cells.clone(), headings })
        })
        .collect();
    fields.push(("agents", array_lines(&paths, "  ")));
    let body: Vec<String> = fields.into_iter().map(|(k, v)| format!("  \"{k}\": {v}")).collect();
    format!("{{\n{}\n}}\n", body.join(",\n"))
}
