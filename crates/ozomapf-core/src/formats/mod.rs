//! Every file format ozomapf reads and writes. Parsers take the text and the name of its source
//! (a path, used in errors and, for `.ozomap`, for the grid's size) and never panic: bad input
//! is an [`InputError`] naming the source, the line and the problem.
//!
//! Instances: the native TOML format ([`native`]), the prototype's `.ozomap` / boOX `.mpf`
//! ([`ozomap`]), MovingAI `.map` + `.scen` ([`movingai`]), and the built-in instances
//! ([`builtin`](mod@builtin)). Plans: ozomapf's versioned JSON ([`plan_json`], which embeds the instance),
//! `lacam`, `cbsh` and `boox` ([`lacam`], [`cbsh`], [`boox`]), detected from the content
//! ([`detect`]).

pub mod boox;
pub mod builtin;
pub mod cbsh;
pub mod detect;
pub mod lacam;
pub mod movingai;
pub mod native;
pub mod ozomap;
mod paths;
pub mod plan_json;
mod text;

pub use builtin::{builtin, builtin_names};
pub use detect::{detect_instance_format, detect_plan_format};
pub use movingai::write_scen;
pub use plan_json::{instance_from_json, instance_to_json, PLAN_SCHEMA, PLAN_SCHEMA_HEADINGS};

use crate::error::InputError;
use crate::instance::Instance;
use crate::plan::Plan;
use std::path::Path;

/// Instance file formats.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum InstanceFormat {
    /// ozomapf's own TOML (`.toml`).
    Native,
    /// The prototype's `.ozomap` (boOX `.mpf`).
    Ozomap,
    /// MovingAI `.map` (with a `.scen` for the agents).
    MovingAi,
}

/// Plan file formats.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum PlanFormat {
    Json,
    Lacam,
    Cbsh,
    Boox,
}

impl PlanFormat {
    pub const ALL: [PlanFormat; 4] = [PlanFormat::Json, PlanFormat::Lacam, PlanFormat::Cbsh, PlanFormat::Boox];
    pub fn name(self) -> &'static str {
        match self {
            PlanFormat::Json => "json",
            PlanFormat::Lacam => "lacam",
            PlanFormat::Cbsh => "cbsh",
            PlanFormat::Boox => "boox",
        }
    }
    pub fn from_name(s: &str) -> Option<PlanFormat> {
        PlanFormat::ALL.into_iter().find(|f| f.name() == s)
    }
}

impl InstanceFormat {
    pub const ALL: [InstanceFormat; 3] = [InstanceFormat::Native, InstanceFormat::Ozomap, InstanceFormat::MovingAi];
    pub fn name(self) -> &'static str {
        match self {
            InstanceFormat::Native => "native",
            InstanceFormat::Ozomap => "ozomap",
            InstanceFormat::MovingAi => "movingai",
        }
    }
    pub fn from_name(s: &str) -> Option<InstanceFormat> {
        InstanceFormat::ALL.into_iter().find(|f| f.name() == s)
    }
    /// The usual file extension (without the dot): `toml`, `ozomap`, `map`.
    pub fn extension(self) -> &'static str {
        match self {
            InstanceFormat::Native => "toml",
            InstanceFormat::Ozomap => "ozomap",
            InstanceFormat::MovingAi => "map",
        }
    }
    /// The format a file name's extension suggests (`.toml`, `.ozomap`/`.mpf`, `.map`).
    pub fn from_extension(path: &str) -> Option<InstanceFormat> {
        match text::extension(path)?.as_str() {
            "toml" => Some(InstanceFormat::Native),
            "ozomap" | "mpf" => Some(InstanceFormat::Ozomap),
            "map" => Some(InstanceFormat::MovingAi),
            _ => None,
        }
    }
}

/// How to read an instance beyond its own text.
#[derive(Clone, Debug, Default)]
pub struct InstanceOptions {
    /// `--size WxH` for an `.ozomap` whose file name does not carry its size.
    pub size: Option<(u32, u32)>,
    /// A MovingAI scenario: (its text, its source name).
    pub scen: Option<(String, String)>,
    /// How many of the scenario's agents to take (the first K). Default: all.
    pub agents: Option<usize>,
}

/// A plan as read from a file, with the instance it embeds (ozomapf JSON only).
#[derive(Clone, Debug)]
pub struct ReadPlan {
    pub plan: Plan,
    pub format: PlanFormat,
    pub instance: Option<Instance>,
}

/// Reads a text file; the error names the file.
pub fn read_file(path: &Path) -> Result<String, InputError> {
    std::fs::read_to_string(path)
        .map_err(|e| InputError::whole(&path.display().to_string(), format!("cannot read the file: {e}")))
}

/// Reads an instance from its text. `source` is the file path (named in errors; for `.ozomap`
/// its file name gives the grid's size unless `opts.size` does). The format is `format`, else
/// detected ([`detect_instance_format`]). The instance is checked ([`Instance::check`]), except
/// that a MovingAI map read without a scenario has no agents.
pub fn read_instance(
    text: &str,
    source: &str,
    format: Option<InstanceFormat>,
    opts: &InstanceOptions,
) -> Result<Instance, InputError> {
    let format = format.or_else(|| detect_instance_format(text, source)).ok_or_else(|| {
        InputError::whole(
            source,
            "cannot tell the instance format: expected an .ozomap ('V =' first), a MovingAI .map ('type octile' first) or native TOML (with 'map = ...')",
        )
    })?;
    match format {
        InstanceFormat::Native => native::read(text, source),
        InstanceFormat::Ozomap => ozomap::read(text, source, opts.size),
        InstanceFormat::MovingAi => {
            let map = movingai::read_map(text, source)?;
            match &opts.scen {
                Some((scen, scen_source)) => movingai::with_scen(map, scen, scen_source, opts.agents),
                None => Ok(map),
            }
        }
    }
}

/// Loads an instance named by `spec`: a built-in name ([`builtin_names`]; a name without `/`
/// or `.`) or a file path, whose format is detected.
pub fn load_instance(spec: &str, opts: &InstanceOptions) -> Result<Instance, InputError> {
    let plain_name = !spec.contains(['/', '\\', '.']);
    if plain_name {
        if let Some(instance) = builtin(spec) {
            return Ok(instance);
        }
        if !Path::new(spec).exists() {
            return Err(InputError::whole(
                spec,
                format!(
                    "no such file and no built-in instance of that name (built-ins: {})",
                    builtin_names().join(", ")
                ),
            ));
        }
    }
    let text = read_file(Path::new(spec))?;
    read_instance(&text, spec, None, opts)
}

/// Writes an instance. Native: always. Ozomap: vertices and edges, agents numbered from 1 in
/// instance order. MovingAI: the `.map` only (see [`write_scen`]); an instance with walls is an
/// error, as MovingAI cannot express walls.
pub fn write_instance(instance: &Instance, format: InstanceFormat) -> Result<String, InputError> {
    match format {
        InstanceFormat::Native => Ok(native::write(instance)),
        InstanceFormat::Ozomap => ozomap::write(instance),
        InstanceFormat::MovingAi => movingai::write_map(instance),
    }
}

/// Reads a plan; the format is detected from the content ([`detect_plan_format`]). JSON embeds
/// its instance (returned in [`ReadPlan::instance`]); the other formats need `instance` and
/// bind their paths to its agents in order. A plan that can be read but is not valid is not an
/// error here: the validator reports it.
pub fn read_plan(text: &str, source: &str, instance: Option<&Instance>) -> Result<ReadPlan, InputError> {
    let format = detect_plan_format(text).ok_or_else(|| {
        InputError::whole(
            source,
            "cannot tell the plan format: expected ozomapf JSON, lacam 't:(x,y),...', cbsh 'Agent i: (row,col)->...' or boOX 'Fine solution'",
        )
    })?;
    if format == PlanFormat::Json {
        let (plan, embedded) = plan_json::read(text, source)?;
        return Ok(ReadPlan { plan, format, instance: Some(embedded) });
    }
    let Some(instance) = instance else {
        return Err(InputError::whole(
            source,
            format!("a {} plan does not say which instance it is for: give the instance too", format.name()),
        ));
    };
    let plan = match format {
        PlanFormat::Lacam => lacam::read(text, source)?,
        PlanFormat::Cbsh => cbsh::read(text, source, instance)?,
        PlanFormat::Boox => boox::read(text, source, instance)?,
        PlanFormat::Json => unreachable!("handled above"),
    };
    Ok(ReadPlan { plan, format, instance: None })
}

/// Writes a plan in a format, its paths in the instance's agent order.
pub fn write_plan(plan: &Plan, instance: &Instance, format: PlanFormat) -> String {
    match format {
        PlanFormat::Json => plan_json::write(plan, instance),
        PlanFormat::Lacam => lacam::write(plan, instance),
        PlanFormat::Cbsh => cbsh::write(plan, instance),
        PlanFormat::Boox => boox::write(plan, instance),
    }
}
