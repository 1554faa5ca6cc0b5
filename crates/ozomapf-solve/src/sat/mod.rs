//! An optimal solver for small dense instances: MDD-SAT (Surynek, Felner, Stern and Boyarski
//! 2016, ECAI), the sum of costs bounded by a cardinality constraint, the bound raised one at a
//! time from the sum of the agents' distances (or from a lower bound proven elsewhere,
//! [`SatConfig::lower_bound`]) until the formula is satisfiable (`--solver sat`).
//!
//! Where CBS struggles (nearly every pair of agents conflicts, so its constraint tree explodes),
//! a SAT solver reasons about all agents at once: [`encode`] builds the time-expanded MDDs of the
//! agents and their conflicts as clauses ([`card`] for the counters), [`cnf`] wraps the SAT
//! solver (batsat, a MiniSat in Rust) with the deadline and the memory estimate. The first
//! satisfiable bound LB + Δ is the optimal sum of costs, for standard and m2u semantics alike.
//!
//! It reports what CBS does: [`SolveOutcome::Solved`] with the plan (solver `sat`), or
//! [`SolveOutcome::NoPlan`] with [`NoPlanReason::Infeasible`] (an agent that cannot reach its
//! goal, or an instance that is not well formed), [`NoPlanReason::TimeLimit`] or
//! [`NoPlanReason::MemoryLimit`] (the formula's estimate, [`cnf::BYTES_PER_LITERAL`], reached the
//! budget) with the bound proven so far (every Δ below the current one is unsatisfiable). Stats:
//! `expanded` counts the bounds tried, `generated` the SAT solver's conflicts; the plan's solver
//! stats add `variables` and `clauses` of the last formula. An instance with no plan although
//! every agent can reach its goal (two agents that must swap in a corridor) raises the bound until
//! the time limit, as CBS searches until it. Deterministic: no randomness, the seed is unused.

pub mod card;
pub mod cnf;
pub mod encode;

use crate::outcome::{NoPlanReason, SolveOptions, SolveOutcome, SolveStats};
use ozomapf_core::{Instance, VertexId};
use std::time::Instant;

/// Options of the SAT solver.
#[derive(Clone, Debug)]
pub struct SatConfig {
    /// Budget for the formula and the SAT solver's state, MiB (`None`: none).
    pub memory_limit_mib: Option<u64>,
    /// A budget of bounds: after trying LB, LB + 1, .., LB + n − 1 the solve stops as at the
    /// time limit (the same point on every machine; the tests of instances with no plan use it).
    /// `None` (the default): none.
    pub bound_limit: Option<u32>,
    /// A lower bound on the optimal sum of costs proven elsewhere (CBS's, in `auto`): the bounds
    /// below it are not asked (`None` or anything below the sum of distances: start there).
    pub lower_bound: Option<u64>,
}

impl Default for SatConfig {
    fn default() -> Self {
        SatConfig { memory_limit_mib: Some(crate::DEFAULT_MEMORY_LIMIT_MIB), bound_limit: None, lower_bound: None }
    }
}

/// Solves `instance` optimally in sum of costs under `opts.semantics` by MDD-SAT.
pub fn solve(instance: &Instance, opts: &SolveOptions, config: &SatConfig) -> SolveOutcome {
    let started = Instant::now();
    let deadline = opts.time_limit.map(|d| started + d);
    let mut stats = SolveStats::default();
    let finish = |mut stats: SolveStats, reason: NoPlanReason| {
        stats.time_s = started.elapsed().as_secs_f64();
        SolveOutcome::NoPlan { reason, stats }
    };
    if let Err((agent, problem)) = instance.check() {
        return finish(stats, NoPlanReason::Infeasible { agent, message: problem.to_string() });
    }
    let grid = &instance.grid;
    let vertex = |c| grid.vertex(c).expect("checked: on the map");
    let starts: Vec<VertexId> = instance.agents.iter().map(|a| vertex(a.start)).collect();
    let goals: Vec<VertexId> = instance.agents.iter().map(|a| vertex(a.goal)).collect();
    let neighbours: Vec<Vec<VertexId>> =
        (0..grid.num_tiles() as VertexId).map(|v| grid.neighbours(v).collect()).collect();
    let from_start: Vec<Vec<u32>> = starts.iter().map(|&s| grid.bfs_distances(s)).collect();
    let to_goal: Vec<Vec<u32>> = goals.iter().map(|&g| grid.bfs_distances(g)).collect();
    for (i, a) in instance.agents.iter().enumerate() {
        let d = from_start[i][goals[i] as usize];
        if d == u32::MAX {
            let message = format!("agent '{}' cannot reach its goal {} from its start {}", a.name, a.goal, a.start);
            return finish(stats, NoPlanReason::Infeasible { agent: i, message });
        }
        stats.lower_bound += d as u64;
    }
    let problem = encode::Problem {
        neighbours: &neighbours,
        starts: &starts,
        goals: &goals,
        from_start: &from_start,
        to_goal: &to_goal,
        semantics: opts.semantics,
    };
    let byte_limit = config.memory_limit_mib.map_or(u64::MAX, |m| m << 20);
    let sum_of_distances = stats.lower_bound;
    // Every bound below a proven lower bound is unsatisfiable: start at it.
    let mut delta = config.lower_bound.map_or(0, |lb| lb.saturating_sub(sum_of_distances)) as u32;
    stats.lower_bound += delta as u64;
    let mut enc: Option<encode::Encoding> = None;
    loop {
        if deadline.is_some_and(|d| Instant::now() >= d)
            || config.bound_limit.is_some_and(|n| stats.expanded >= n as u64)
        {
            let lower_bound = stats.lower_bound;
            return finish(stats, NoPlanReason::TimeLimit { lower_bound });
        }
        if enc.as_ref().is_none_or(|e| e.delta_max < delta) {
            let delta_max = next_stage(delta);
            match problem.encode(delta_max, cnf::Cnf::new(deadline), byte_limit) {
                Ok(e) => enc = Some(e),
                Err(encode::OverBudget) => {
                    let lower_bound = stats.lower_bound;
                    return finish(stats, NoPlanReason::MemoryLimit { lower_bound });
                }
            }
        }
        let enc = enc.as_mut().expect("built above");
        stats.expanded += 1;
        let before = enc.cnf.conflicts();
        let answer = enc.solve(delta);
        stats.generated += enc.cnf.conflicts() - before;
        match answer {
            None => {
                let lower_bound = stats.lower_bound;
                return finish(stats, NoPlanReason::TimeLimit { lower_bound });
            }
            Some(false) => {
                delta += 1;
                stats.lower_bound = sum_of_distances + delta as u64;
            }
            Some(true) => {
                let paths = enc.paths();
                let cost: u64 = paths.iter().map(|p| p.len() as u64 - 1).sum();
                debug_assert_eq!(cost, stats.lower_bound, "the first satisfiable bound is met exactly");
                stats.time_s = started.elapsed().as_secs_f64();
                let mut json = crate::cbs::search_stats_json(&stats);
                json.insert("delta".into(), delta.into());
                json.insert("variables".into(), enc.variables().into());
                json.insert("clauses".into(), enc.cnf.clauses.into());
                let config = crate::CbsConfig::default();
                let info = crate::cbs::PlanInfo {
                    semantics: opts.semantics,
                    config: &config,
                    solver: "sat",
                    seed: opts.seed,
                    stats: json,
                };
                let plan = crate::cbs::make_plan(instance, &paths, |v| v, None, info);
                return SolveOutcome::Solved { plan, cost, stats };
            }
        }
    }
}

/// The Δ a formula is built for when bound `delta` is asked first: Δ = 0 alone (most instances
/// are solved at the sum of distances), then stages of growing width (8, 24, 56, ..), each
/// answering its bounds incrementally. Measured on the dense family (README): ...
fn next_stage(delta: u32) -> u32 {
    let mut top = 0;
    while top < delta {
        top = 2 * top + 8;
    }
    top
}
