//! What a solver is asked and what it answers.

use ozomapf_core::{Plan, Semantics};
use std::time::Duration;

/// The options every solver takes. Deterministic: the same instance and options give the same
/// plan (the seed only breaks ties where a solver randomises).
#[derive(Clone, Debug, Default)]
pub struct SolveOptions {
    pub semantics: Semantics,
    /// Wall-clock limit; `None` for none.
    pub time_limit: Option<Duration>,
    pub seed: u64,
}

/// Search statistics.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SolveStats {
    /// High-level (constraint tree) nodes expanded and generated.
    pub expanded: u64,
    pub generated: u64,
    /// Low-level search nodes expanded, over all low-level calls.
    pub low_level_expanded: u64,
    pub low_level_calls: u64,
    /// Wall-clock time spent, seconds.
    pub time_s: f64,
    /// The best proven lower bound on the optimal cost.
    pub lower_bound: u64,
    /// High-level splits on rectangle conflicts (see [`crate::rectangle`]).
    pub rectangle_splits: u64,
    /// High-level splits on corridor conflicts (see [`crate::corridor`]).
    pub corridor_splits: u64,
    /// High-level splits on head-on meetings outside corridors (see [`crate::pseudo_corridor`]).
    pub pseudo_corridor_splits: u64,
    /// Children of target splits that replanned more than one agent (every agent passing the
    /// finished agent's goal later, [`crate::CbsConfig::shared_targets`]).
    pub shared_target_children: u64,
    /// CBS: the root node's f (its cost plus the heuristic), the search's first lower bound.
    pub root_lower_bound: u64,
}

/// Why no plan was found.
#[derive(Clone, Debug, PartialEq)]
pub enum NoPlanReason {
    /// The instance has no solution; found before any search (an agent cannot reach its goal).
    Infeasible { agent: usize, message: String },
    /// The time limit ran out; the best lower bound proven by then.
    TimeLimit { lower_bound: u64 },
    /// The memory budget was spent (the solver's estimate of what it holds: the constraint tree,
    /// the per-agent distance tables); the best lower bound proven by then.
    MemoryLimit { lower_bound: u64 },
}

/// A solver's answer.
#[derive(Clone, Debug)]
pub enum SolveOutcome {
    /// A plan with its sum-of-costs (as the solver computed it; the validator has the last word).
    Solved {
        plan: Plan,
        cost: u64,
        stats: SolveStats,
    },
    NoPlan {
        reason: NoPlanReason,
        stats: SolveStats,
    },
}
