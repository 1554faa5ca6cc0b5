//! Rotation-aware planning with the one CBS of [`crate::cbs`] (ICBS with MDD cardinal conflicts,
//! bypass, the CG heuristic and target reasoning) over the (tile, heading) states of
//! [`super::states`]. Constraints and conflicts are on tiles as the validator checks them; the
//! low level and the MDDs search over states, starting from each agent's allowed start headings.

use super::states::{heading_of, rotation_states, start_states};
use super::StartHeadings;
use crate::cbs::{make_plan, search_motion, stats_json, Motion, PlanInfo, Searched};
use crate::outcome::{NoPlanReason, SolveOptions, SolveOutcome, SolveStats};
use crate::CbsConfig;
use ozomapf_core::Instance;
use std::time::Instant;

/// Solves `instance` with rotations, optimal in sum-of-costs under `opts.semantics`.
///
/// Returns a plan in instance order, agents named, with `headings` (one per position),
/// semantics, objective `soc`, stated cost and makespan, solver `cbs-rotations`; trailing waits
/// at the goal are trimmed. [`NoPlanReason::Infeasible`] when an agent cannot reach its goal,
/// the instance is not well formed or the start headings do not fit; [`NoPlanReason::TimeLimit`]
/// when `opts.time_limit` runs out (an instance with no plan although each agent can reach its
/// goal alone makes the search run until then).
pub fn solve_rotations(instance: &Instance, opts: &SolveOptions, start: &StartHeadings) -> SolveOutcome {
    solve_rotations_with(instance, opts, start, &CbsConfig::default())
}

/// [`solve_rotations`] with a choice of CBS tuning (for benchmarks and experiments). The plan's
/// objective is `config.objective`; K-robustness is not supported with rotations (the
/// heading-aware validator does not check it) and a `k_robust` above 0 is ignored.
pub fn solve_rotations_with(
    instance: &Instance,
    opts: &SolveOptions,
    start: &StartHeadings,
    config: &CbsConfig,
) -> SolveOutcome {
    let config = CbsConfig { k_robust: 0, ..*config };
    let started = Instant::now();
    let infeasible = |agent: usize, message: String| {
        let stats = SolveStats { time_s: started.elapsed().as_secs_f64(), ..SolveStats::default() };
        SolveOutcome::NoPlan { reason: NoPlanReason::Infeasible { agent, message }, stats }
    };
    if let Err((i, problem)) = instance.check() {
        return infeasible(i, format!("the instance is not well formed: {problem}"));
    }
    if let Err(message) = start.check(instance) {
        return infeasible(0, message);
    }
    let motion = Motion { states: rotation_states(&instance.grid), starts: start_states(instance, start) };
    match search_motion(instance, opts, &config, started, motion) {
        Searched::Solved { states, cost, stats } => {
            let mut m = stats_json(&stats);
            m.insert("rotations".into(), true.into());
            let info = PlanInfo {
                semantics: opts.semantics,
                config: &config,
                solver: "cbs-rotations",
                seed: opts.seed,
                stats: m,
            };
            let headings = states.iter().map(|p| p.iter().map(|&s| heading_of(s)).collect()).collect();
            let plan = make_plan(instance, &states, |s| s / 4, Some(headings), info);
            SolveOutcome::Solved { plan, cost, stats }
        }
        Searched::NoPlan(outcome) => outcome,
    }
}
