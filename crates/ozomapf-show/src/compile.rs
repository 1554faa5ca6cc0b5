//! The show compiler: instance + valid plan + profile -> [`Show`].

use crate::clearance::{self, Mover};
use crate::error::ShowError;
use crate::geometry::{self, AgentGeometry};
use crate::map;
use crate::profile::Profile;
use crate::segment;
use crate::show::*;
use crate::tight_uturns;
use crate::timing;
use crate::unread;
use ozomapf_core::validate::bind_paths;
use ozomapf_core::{validate, Cell, Instance, Plan, Semantics, Violation};

/// Options of [`compile_with`].
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub struct CompileOptions {
    /// Make a show of a plan the validator refuses (if it can be drawn at all), recording the
    /// violation in `conflicts` so the page can mark it.
    pub allow_invalid: bool,
}

/// Compiles the show of a valid plan. The plan is checked with `ozomapf_core::validate` under the
/// semantics it states (standard when it states none); an invalid plan is refused with the
/// violation.
pub fn compile(instance: &Instance, plan: &Plan, profile: &Profile) -> Result<Show, ShowError> {
    compile_with(instance, plan, profile, CompileOptions::default())
}

/// [`compile`] with options.
pub fn compile_with(
    instance: &Instance,
    plan: &Plan,
    profile: &Profile,
    options: CompileOptions,
) -> Result<Show, ShowError> {
    profile.check().map_err(|(key, message)| ShowError::Profile { key, message })?;
    instance.check().map_err(|(_, p)| ShowError::Instance(p.to_string()))?;
    let semantics = plan.semantics.unwrap_or_default();
    let (costs, conflicts) = match validate(instance, plan, semantics) {
        Ok(c) => (Some(c), Vec::new()),
        Err(v) if options.allow_invalid => (None, vec![conflict(instance, &v)]),
        Err(v) => return Err(ShowError::InvalidPlan(v)),
    };
    let paths = bind_paths(instance, plan).map_err(|v| ShowError::Undrawable(v.message))?;

    let tile = profile.display.tile_mm;
    let step = profile.timing.step_s;
    let mut geometries: Vec<AgentGeometry> = Vec::with_capacity(paths.len());
    for (i, cells) in paths.iter().enumerate() {
        let name = &instance.agents[i].name;
        if cells.is_empty() {
            return Err(ShowError::Undrawable(format!("agent '{name}' has an empty path")));
        }
        let g = geometry::build(cells, profile).map_err(|j| {
            ShowError::Undrawable(format!("agent '{name}' jumps from {} to {} at t={}", j.from, j.to, j.step))
        })?;
        geometries.push(g);
    }

    let steps = paths.iter().map(|p| p.len() - 1).max().unwrap_or(0);
    let t_end_s = steps as f64 * step + profile.timing.trail_s;
    let mut agents = Vec::with_capacity(paths.len());
    for (i, (cells, g)) in paths.iter().zip(&geometries).enumerate() {
        let t = timing::agent_timing(cells, g, tile, step);
        let keyframes = segment::keyframes(g, &t, profile);
        let uturns = segment::uturn_codes(g, &keyframes, profile, t_end_s);
        let a = &instance.agents[i];
        agents.push(AgentShow {
            name: a.name.clone(),
            index: i,
            start: cells[0],
            goal: *cells.last().unwrap_or(&a.goal),
            path: g.path.clone(),
            centres: g.centres.clone(),
            s_min_mm: g.s_min_mm,
            s_max_mm: g.s_max_mm,
            keyframes,
            bars: segment::bars(g, profile),
            uturns,
        });
    }

    let movers: Vec<Mover> = agents
        .iter()
        .zip(&paths)
        .zip(&geometries)
        .map(|((a, cells), g)| Mover { name: &a.name, cells, geometry: g, p: &a.keyframes.p })
        .collect();
    let clearance = clearance::check(&movers, profile.robot.radius_mm, tile, step, profile.robot.clearance_dt_s);
    let names: Vec<&str> = agents.iter().map(|a| a.name.as_str()).collect();
    let tight_uturns = tight_uturns::check(&names, &paths, step);
    let unread_stretches = agents
        .iter()
        .flat_map(|a| unread::check(&a.name, &a.bars, a.centres.last().copied().unwrap_or(0.0), tile))
        .collect();

    let (w_mm, h_mm) = (instance.grid.width() as f64 * tile, instance.grid.height() as f64 * tile);
    let start = &profile.start;
    Ok(Show {
        schema: SCHEMA.to_string(),
        ozomapf_version: ozomapf_core::VERSION.to_string(),
        plan: PlanInfo {
            title: instance.title.clone(),
            semantics,
            valid: costs.is_some(),
            sum_of_costs: costs.as_ref().map(|c| c.sum_of_costs),
            makespan: costs.as_ref().map(|c| c.makespan),
            steps,
            digest: digest(instance, &paths, semantics),
        },
        conflicts,
        profile: profile.clone(),
        display: DisplayInfo { width_mm: w_mm, height_mm: h_mm, tile_mm: tile, line_mm: profile.display.line_mm },
        colors: BandColors { head: profile.colors.head, middle: profile.colors.middle, tail: profile.colors.tail },
        timeline: Timeline {
            countdown_start_s: -start.countdown_s,
            flash: start.flash.then(|| Flash { start_s: -start.flash_s, end_s: 0.0, rgb: profile.colors.flash }),
            t_end_s,
            step_s: step,
            trail_s: profile.timing.trail_s,
            countdown: Countdown {
                at: [w_mm / 2.0, h_mm / 2.0],
                size_mm: profile.display.countdown_mm,
                rgb: profile.colors.countdown,
            },
        },
        uturn: UturnStyle {
            radius_mm: profile.uturn.radius_mm,
            period_s: profile.uturn.period_s,
            colors: profile.uturn.colors.clone(),
        },
        map: map::build(instance, &geometries, profile),
        agents,
        clearance,
        tight_uturns,
        unread_stretches,
    })
}

fn conflict(instance: &Instance, v: &Violation) -> Conflict {
    let name = |i: usize| instance.agents.get(i).map_or_else(|| Instance::default_agent_name(i), |a| a.name.clone());
    Conflict {
        kind: v.kind.name().to_string(),
        agents: v.agents.iter().map(|&i| name(i)).collect(),
        time: v.time,
        cells: v.cells.clone(),
        message: v.message.clone(),
    }
}

/// FNV-1a 64 over `semantics`, then per agent `name:x,y;x,y;...` on its own line.
fn digest(instance: &Instance, paths: &[&[Cell]], semantics: Semantics) -> String {
    let mut text = format!("{semantics}\n");
    for (a, cells) in instance.agents.iter().zip(paths) {
        text.push_str(&a.name);
        text.push(':');
        for c in cells.iter() {
            text.push_str(&format!("{},{};", c.x, c.y));
        }
        text.push('\n');
    }
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}
