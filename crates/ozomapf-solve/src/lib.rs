//! ozomapf-solve: MAPF solvers over the [`ozomapf_core`] model.
//!
//! - [`solve`]: Conflict-Based Search (Sharon et al. 2015) with ICBS conflict prioritisation
//!   (Boyarski et al. 2015), optimal in sum-of-costs, for standard and move-to-unoccupied (m2u)
//!   semantics, with costs and conflicts exactly as [`ozomapf_core::validate()`] defines them.
//! - [`eecbs::solve`]: EECBS (Li, Ruml and Koenig 2021), bounded-suboptimal, for
//!   `CbsConfig::suboptimality > 1`, with a focal-search low level ([`focal_low_level`]).
//! - [`lacam::solve`]: LaCAM* (Okumura 2023) with a swap-aware PIBT and a large-neighbourhood
//!   refinement, anytime, for large swarms (`--solver lacam`; its plans are not proven optimal).
//! - [`sat::solve`]: MDD-SAT (Surynek et al. 2016), optimal in sum of costs, for small dense
//!   instances where CBS's constraint tree explodes (`--solver sat`).
//! - [`auto::solve`]: `--solver auto`, the default of the command line: a deterministic rule on
//!   the instance picks CBS or MDD-SAT (both optimal).
//! - [`brute_force::optimal_cost`]: an independent Dijkstra over joint states, for tests.
//!
//! "No plan found" is a [`SolveOutcome::NoPlan`] with a reason, never a panic or an error.
//! Results are deterministic: the same instance and options give the same plan.
//!
//! Files, one concept each: [`constraints`] (constraints and the per-agent table),
//! [`conflicts`] (detection and sound splits), [`m2u_split`] (the range split of m2u's
//! enter-occupied conflict), [`rectangle`] and [`corridor`] (symmetry reasoning), [`state_graph`]
//! (the motion model: plain grid or (tile, heading) states), [`low_level`] (space-time A* over
//! states), `visited.rs` (its table of visited nodes), [`heuristics`] (exact distances, found as
//! asked for), [`avoidance`] (conflict-avoidance table), `ct.rs` (constraint-tree walks), [`mdd`]
//! (MDDs for ICBS), [`vertex_cover`] (CG/WDG covers), [`smoothing`] (plan smoothing), [`cbs`]
//! (the high level, one for every motion model), [`eecbs`] and [`focal_low_level`] (the
//! bounded-suboptimal solver), [`rotation`] (rotation-aware planning with the CBS),
//! [`brute_force`] (the reference).

pub mod arrival;
pub mod auto;
pub mod avoidance;
pub mod brute_force;
pub mod cbs;
pub mod conflicts;
pub mod constraints;
pub mod corridor;
mod ct;
pub mod eecbs;
pub mod focal_low_level;
pub mod generate;
pub mod graph;
mod hashing;
pub mod heuristics;
pub mod lacam;
pub mod low_level;
pub mod m2u_split;
pub mod mdd;
mod open;
pub mod outcome;
pub mod pseudo_corridor;
pub mod rectangle;
pub mod rotation;
pub mod sat;
pub mod smoothing;
pub mod state_graph;
pub mod vertex_cover;
mod visited;

pub use cbs::{CbsConfig, Heuristic, Objective, DEFAULT_MEMORY_LIMIT_MIB};
pub use outcome::{NoPlanReason, SolveOptions, SolveOutcome, SolveStats};

use ozomapf_core::Instance;

/// Solves `instance` optimally in sum-of-costs under `opts.semantics` with CBS.
///
/// Returns [`SolveOutcome::Solved`] with a plan whose paths are in instance order, named after
/// the agents, trailing goal waits trimmed, with semantics, objective `soc`, stated cost and
/// makespan and solver info (`cbs`, statistics) set; or [`SolveOutcome::NoPlan`]:
/// [`NoPlanReason::Infeasible`] when an agent cannot reach its goal at all (found by a search before
/// any search; also for an instance that is not well formed, or in the rare case that the
/// constraint tree is exhausted), [`NoPlanReason::TimeLimit`] with the best lower bound when
/// `opts.time_limit` runs out. An instance that has no plan although every agent can reach its
/// goal alone (two agents that must swap in a corridor) makes CBS search until the time limit.
pub fn solve(instance: &Instance, opts: &SolveOptions) -> SolveOutcome {
    cbs::solve(instance, opts, &CbsConfig::default())
}

/// [`solve`] with a choice of high-level heuristic (for benchmarks and experiments). With
/// `config.suboptimality > 1` (sum of costs, no K-robustness) the bounded-suboptimal
/// [`eecbs::solve`] runs; [`cbs::solve`] is the focal CBS for the other objectives.
pub fn solve_with(instance: &Instance, opts: &SolveOptions, config: &CbsConfig) -> SolveOutcome {
    if config.suboptimality > 1.0 && config.objective == Objective::Soc && config.k_robust == 0 {
        return eecbs::solve(instance, opts, config);
    }
    cbs::solve(instance, opts, config)
}
