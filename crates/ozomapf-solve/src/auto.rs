//! `--solver auto`, the default: a deterministic rule on the instance picks one of the optimal
//! solvers, CBS or MDD-SAT ([`crate::sat`]); never a suboptimal one.
//!
//! The rule ([`choose`]): on a map of at most [`SAT_MAX_FREE_TILES`] free tiles with at least
//! [`SAT_MIN_AGENTS`] agents, CBS for at most [`CBS_NODES_FIRST`] constraint-tree expansions and,
//! if it has not finished by then, MDD-SAT for the rest of the time limit, starting at the lower
//! bound CBS proved (the bounds below it are unsatisfiable) ([`Choice::CbsThenSat`]);
//! CBS alone otherwise, and whenever the options ask for what only CBS does (a makespan
//! objective, K-robustness, a suboptimality bound). Why (measured on the dense family,
//! docs/solvers.md "Small dense maps"): CBS solves most small instances in well under a
//! millisecond (a few hundred nodes); where its constraint tree explodes on maps of up to 28 free
//! tiles, SAT, reasoning about all agents at once, solved every instance CBS solved and more; on
//! larger maps (there with 9 to 20 agents) the formula grows with tiles x agents x horizon and
//! CBS solved instances SAT did not, and none the other way. The node budget is a count, not a time,
//! so which solver answers is the same on every machine: both are optimal, so the cost does not
//! depend on it, and the seed fixes the plan.

use crate::outcome::{NoPlanReason, SolveOptions, SolveOutcome};
use crate::sat::SatConfig;
use crate::{CbsConfig, Objective};
use ozomapf_core::Instance;
use std::time::Instant;

/// MDD-SAT only on maps with at most this many free tiles.
pub const SAT_MAX_FREE_TILES: usize = 28;
/// MDD-SAT only with at least this many agents (fewer rarely conflict: CBS is as quick).
pub const SAT_MIN_AGENTS: usize = 3;
/// Constraint-tree expansions CBS gets before MDD-SAT takes over.
pub const CBS_NODES_FIRST: u64 = 1000;

/// The solver the rule picks.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Choice {
    /// CBS alone, with the options given.
    Cbs,
    /// CBS for [`CBS_NODES_FIRST`] expansions, then MDD-SAT.
    CbsThenSat,
}

/// Whether `config` asks for plain optimal sum-of-costs plans, which both solvers give.
fn plain(config: &CbsConfig) -> bool {
    config.suboptimality == 1.0 && config.objective == Objective::Soc && config.k_robust == 0
}

/// The rule: see the module doc.
pub fn choose(instance: &Instance, config: &CbsConfig) -> Choice {
    let small = instance.grid.num_free() <= SAT_MAX_FREE_TILES;
    if plain(config) && small && instance.agents.len() >= SAT_MIN_AGENTS {
        Choice::CbsThenSat
    } else {
        Choice::Cbs
    }
}

/// Solves as [`choose`] says (CBS with `config`; MDD-SAT with its memory budget and what is left
/// of the time limit). The plan's solver name says which one answered.
pub fn solve(instance: &Instance, opts: &SolveOptions, config: &CbsConfig) -> SolveOutcome {
    match choose(instance, config) {
        Choice::CbsThenSat => {
            let started = Instant::now();
            let first = CbsConfig { node_limit: Some(CBS_NODES_FIRST), ..*config };
            let cbs = crate::solve_with(instance, opts, &first);
            let SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { .. }, stats: cbs_stats } = cbs else {
                return cbs;
            };
            let rest = opts.time_limit.map(|t| t.saturating_sub(started.elapsed()));
            let opts = SolveOptions { time_limit: rest, ..opts.clone() };
            let sat = SatConfig {
                memory_limit_mib: config.memory_limit_mib,
                lower_bound: Some(cbs_stats.lower_bound),
                ..SatConfig::default()
            };
            let mut out = crate::sat::solve(instance, &opts, &sat);
            if let SolveOutcome::NoPlan { reason, stats } = &mut out {
                stats.time_s = started.elapsed().as_secs_f64();
                if let NoPlanReason::TimeLimit { lower_bound } | NoPlanReason::MemoryLimit { lower_bound } = reason {
                    *lower_bound = (*lower_bound).max(cbs_stats.lower_bound);
                    stats.lower_bound = *lower_bound;
                }
            }
            out
        }
        Choice::Cbs => crate::solve_with(instance, opts, config),
    }
}
