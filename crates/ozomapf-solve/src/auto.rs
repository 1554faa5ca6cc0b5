//! `--solver auto`, the default: a deterministic rule on the instance picks one of the optimal
//! solvers, CBS or MDD-SAT ([`crate::sat`], core-guided); never a suboptimal one.
//!
//! The rule ([`choose`]): on a map of at most [`SAT_MAX_FREE_TILES`] free tiles with at least
//! [`SAT_MIN_AGENTS`] agents, CBS for at most [`CBS_NODES_SMALL`] constraint-tree expansions
//! (maps of at most [`SMALL_FREE_TILES`] free tiles) or [`CBS_NODES_LARGE`] (larger ones) and, if
//! it has not finished by then, core-guided MDD-SAT for the rest of the time limit, its first
//! horizon sized by the lower bound CBS proved ([`Choice::CbsThenSat`]); CBS alone otherwise, and
//! whenever the options ask for what only CBS does (a makespan objective, K-robustness, a
//! suboptimality bound). Why (measured on the dense family, docs/solvers.md "Small dense maps"):
//! CBS solves most instances in well under a millisecond (a few hundred nodes); where its
//! constraint tree explodes, the core-guided search raises the lower bound by one per core,
//! cores over few agents are cheap, and it solved instances CBS did not within 10 s on maps up to
//! 56 free tiles; on the larger maps CBS still solved some in 10,000s of nodes that SAT did not,
//! hence its larger budget there. Above [`SAT_MAX_FREE_TILES`] the formula (tiles x agents x
//! horizon) is not built at all. The node budgets are counts, not times, so which solver answers
//! is the same on every machine: both are optimal, so the cost does not depend on it, and the
//! seed fixes the plan.

use crate::outcome::{NoPlanReason, SolveOptions, SolveOutcome};
use crate::sat::SatConfig;
use crate::{CbsConfig, Objective};
use ozomapf_core::Instance;
use std::time::Instant;

/// MDD-SAT only on maps with at most this many free tiles (the dense family's largest, 8 x 8).
pub const SAT_MAX_FREE_TILES: usize = 64;
/// Maps of at most this many free tiles give CBS [`CBS_NODES_SMALL`] expansions first.
pub const SMALL_FREE_TILES: usize = 28;
/// MDD-SAT only with at least this many agents (fewer rarely conflict: CBS is as quick).
pub const SAT_MIN_AGENTS: usize = 3;
/// Constraint-tree expansions CBS gets before MDD-SAT takes over, on small maps.
pub const CBS_NODES_SMALL: u64 = 1000;
/// The same on maps of more than [`SMALL_FREE_TILES`] free tiles.
pub const CBS_NODES_LARGE: u64 = 50_000;

/// The solver the rule picks.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Choice {
    /// CBS alone, with the options given.
    Cbs,
    /// CBS for [`CBS_NODES_SMALL`] or [`CBS_NODES_LARGE`] expansions, then MDD-SAT.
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

/// The expansions CBS gets before MDD-SAT on `instance`.
pub fn cbs_nodes(instance: &Instance) -> u64 {
    if instance.grid.num_free() <= SMALL_FREE_TILES {
        CBS_NODES_SMALL
    } else {
        CBS_NODES_LARGE
    }
}

/// Solves as [`choose`] says (CBS with `config`; MDD-SAT with its memory budget and what is left
/// of the time limit). The plan's solver name says which one answered.
pub fn solve(instance: &Instance, opts: &SolveOptions, config: &CbsConfig) -> SolveOutcome {
    solve_with_budget(instance, opts, config, cbs_nodes(instance))
}

/// [`solve`] with CBS's budget before MDD-SAT given (`nodes`; the benchmark's probes of the rule).
pub fn solve_with_budget(instance: &Instance, opts: &SolveOptions, config: &CbsConfig, nodes: u64) -> SolveOutcome {
    match choose(instance, config) {
        Choice::CbsThenSat => {
            let started = Instant::now();
            let first = CbsConfig { node_limit: Some(nodes), ..*config };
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
            let mut out = crate::sat::solve_core_guided(instance, &opts, &sat);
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
