//! An optimal solver for small dense instances (`--solver sat`, and `auto`'s second stage):
//! MDD-SAT (Surynek, Felner, Stern and Boyarski 2016, ECAI), every agent's time-expanded MDD and
//! the conflicts of the semantics as a formula, the sum of costs minimised over the per-agent
//! delay variables, in one of two ways ([`SatConfig::core_guided`]):
//!
//! - core-guided (the default, [`solve_core_guided`]): OLL lower bounding ([`oll`]) over a
//!   formula of a fixed horizon, each unsatisfiable core of the delay assumptions raising the
//!   bound by one, relaxed by a totalizer (rustsat's, through [`glue`]); the horizon grows in
//!   stages and is rebuilt once from the cost of a model that lies beyond it;
//! - bottom-up ([`solve_bottom_up`]): a global cardinality bound on all delays raised one at a
//!   time from the sum of the agents' distances (or from a lower bound proven elsewhere,
//!   [`SatConfig::lower_bound`]) until the formula is satisfiable.
//!
//! Where CBS struggles (nearly every pair of agents conflicts, so its constraint tree explodes),
//! a SAT solver reasons about all agents at once: [`encode`] builds the formula ([`card`] for the
//! counters), [`cnf`] wraps the SAT solver (batsat, a MiniSat in Rust) with the deadline and the
//! memory estimate. Both are optimal for standard and m2u semantics alike.
//!
//! It reports what CBS does: [`SolveOutcome::Solved`] with the plan (solver `sat`), or
//! [`SolveOutcome::NoPlan`] with [`NoPlanReason::Infeasible`] (an agent that cannot reach its
//! goal, or an instance that is not well formed), [`NoPlanReason::TimeLimit`] or
//! [`NoPlanReason::MemoryLimit`] (the formula's estimate, [`cnf::BYTES_PER_LITERAL`], reached the
//! budget) with the bound proven so far. Stats: `expanded` counts the SAT calls (bottom-up: the
//! bounds tried), `generated` the SAT solver's conflicts; the plan's solver stats add `delta`
//! (its cost above the sum of distances), `variables` and `clauses` of the last formula. An
//! instance with no plan although every agent can reach its goal (two agents that must swap in a
//! corridor) raises the bound until the time limit, as CBS searches until it. Deterministic: no
//! randomness, the seed is unused.

pub mod card;
pub mod cnf;
pub mod encode;
pub mod glue;
pub mod oll;

use crate::outcome::{NoPlanReason, SolveOptions, SolveOutcome, SolveStats};
use ozomapf_core::{Instance, VertexId};
use std::time::Instant;

/// Options of the SAT solver.
#[derive(Clone, Debug)]
pub struct SatConfig {
    /// Budget for the formula and the SAT solver's state, MiB (`None`: none).
    pub memory_limit_mib: Option<u64>,
    /// A budget of SAT calls (bottom-up: of bounds, after trying LB, LB + 1, .., LB + n − 1):
    /// the solve stops as at the time limit (the same point on every machine; the tests of
    /// instances with no plan use it). `None` (the default): none.
    pub bound_limit: Option<u32>,
    /// A lower bound on the optimal sum of costs proven elsewhere (CBS's, in `auto`): the bounds
    /// below it are not asked, and the core-guided search sizes its first horizon by it (`None`
    /// or anything below the sum of distances: start there).
    pub lower_bound: Option<u64>,
    /// The cost the core-guided search ([`solve_core_guided`]) sizes its first horizon for: a
    /// valid plan's cost puts every optimal plan in one formula; any other value is sound too
    /// (the horizon then grows). `None`: from the lower bound (`next_stage`).
    pub upper_bound: Option<u64>,
    /// Core-guided lower bounding ([`solve_core_guided`], the default) or the bottom-up search
    /// over a global bound ([`solve_bottom_up`]).
    pub core_guided: bool,
}

impl Default for SatConfig {
    fn default() -> Self {
        SatConfig {
            memory_limit_mib: Some(crate::DEFAULT_MEMORY_LIMIT_MIB),
            bound_limit: None,
            lower_bound: None,
            upper_bound: None,
            core_guided: true,
        }
    }
}

/// An instance checked and measured for the encoding.
struct Setup {
    neighbours: Vec<Vec<VertexId>>,
    starts: Vec<VertexId>,
    goals: Vec<VertexId>,
    from_start: Vec<Vec<u32>>,
    to_goal: Vec<Vec<u32>>,
    sum_of_distances: u64,
}

impl Setup {
    /// The instance's graph and distances, or why it has no plan.
    fn new(instance: &Instance) -> Result<Setup, NoPlanReason> {
        if let Err((agent, problem)) = instance.check() {
            return Err(NoPlanReason::Infeasible { agent, message: problem.to_string() });
        }
        let grid = &instance.grid;
        let vertex = |c| grid.vertex(c).expect("checked: on the map");
        let starts: Vec<VertexId> = instance.agents.iter().map(|a| vertex(a.start)).collect();
        let goals: Vec<VertexId> = instance.agents.iter().map(|a| vertex(a.goal)).collect();
        let neighbours: Vec<Vec<VertexId>> =
            (0..grid.num_tiles() as VertexId).map(|v| grid.neighbours(v).collect()).collect();
        let from_start: Vec<Vec<u32>> = starts.iter().map(|&s| grid.bfs_distances(s)).collect();
        let to_goal: Vec<Vec<u32>> = goals.iter().map(|&g| grid.bfs_distances(g)).collect();
        let mut sum_of_distances = 0;
        for (i, a) in instance.agents.iter().enumerate() {
            let d = from_start[i][goals[i] as usize];
            if d == u32::MAX {
                let message = format!("agent '{}' cannot reach its goal {} from its start {}", a.name, a.goal, a.start);
                return Err(NoPlanReason::Infeasible { agent: i, message });
            }
            sum_of_distances += d as u64;
        }
        Ok(Setup { neighbours, starts, goals, from_start, to_goal, sum_of_distances })
    }

    fn problem(&self, semantics: ozomapf_core::Semantics) -> encode::Problem<'_> {
        encode::Problem {
            neighbours: &self.neighbours,
            starts: &self.starts,
            goals: &self.goals,
            from_start: &self.from_start,
            to_goal: &self.to_goal,
            semantics,
        }
    }
}

/// What both searches start from: the clock, the deadline and the formula's memory budget.
/// [`Run::start`] also checks the instance.
struct Run {
    started: Instant,
    deadline: Option<Instant>,
    byte_limit: u64,
}

impl Run {
    /// Starts the clock and checks and measures the instance ([`Setup`]); no plan if it has none.
    fn start(instance: &Instance, opts: &SolveOptions, config: &SatConfig) -> Result<(Run, Setup), Box<SolveOutcome>> {
        let started = Instant::now();
        let run = Run {
            started,
            deadline: opts.time_limit.map(|d| started + d),
            byte_limit: config.memory_limit_mib.map_or(u64::MAX, |m| m << 20),
        };
        match Setup::new(instance) {
            Ok(setup) => Ok((run, setup)),
            Err(reason) => Err(Box::new(run.no_plan(SolveStats::default(), reason))),
        }
    }

    /// No plan, for `reason`, with the time spent.
    fn no_plan(&self, mut stats: SolveStats, reason: NoPlanReason) -> SolveOutcome {
        stats.time_s = self.started.elapsed().as_secs_f64();
        SolveOutcome::NoPlan { reason, stats }
    }
}

/// The outcome of a model of `enc`: its plan, validated by construction (solver `sat`).
fn solved(
    instance: &Instance,
    opts: &SolveOptions,
    enc: &encode::Encoding,
    mut stats: SolveStats,
    started: Instant,
    extra: &[(&str, u64)],
) -> SolveOutcome {
    let paths = enc.paths();
    let cost: u64 = paths.iter().map(|p| p.len() as u64 - 1).sum();
    debug_assert_eq!(cost, stats.lower_bound, "the optimum meets the lower bound exactly");
    stats.lower_bound = cost;
    stats.time_s = started.elapsed().as_secs_f64();
    let mut json = crate::cbs::search_stats_json(&stats);
    for (k, v) in extra {
        json.insert((*k).into(), (*v).into());
    }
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
    SolveOutcome::Solved { plan, cost, stats }
}

/// Solves `instance` optimally in sum of costs under `opts.semantics` by MDD-SAT, core-guided
/// or bottom-up as `config.core_guided` says.
pub fn solve(instance: &Instance, opts: &SolveOptions, config: &SatConfig) -> SolveOutcome {
    if config.core_guided {
        solve_core_guided(instance, opts, config)
    } else {
        solve_bottom_up(instance, opts, config)
    }
}

/// MDD-SAT bottom-up: the global bound on the sum of costs raised by one from the lower bound
/// until the formula is satisfiable (`expanded` counts the bounds asked, `bound_limit` bounds
/// them).
pub fn solve_bottom_up(instance: &Instance, opts: &SolveOptions, config: &SatConfig) -> SolveOutcome {
    let (run, setup) = match Run::start(instance, opts, config) {
        Ok(started) => started,
        Err(no_plan) => return *no_plan,
    };
    let (started, deadline, byte_limit) = (run.started, run.deadline, run.byte_limit);
    let finish = |stats: SolveStats, reason: NoPlanReason| run.no_plan(stats, reason);
    let mut stats = SolveStats::default();
    let problem = setup.problem(opts.semantics);
    let sum_of_distances = setup.sum_of_distances;
    // Every bound below a proven lower bound is unsatisfiable: start at it.
    let mut delta = config.lower_bound.map_or(0, |lb| lb.saturating_sub(sum_of_distances)) as u32;
    stats.lower_bound = sum_of_distances + delta as u64;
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
            match problem.encode(delta_max, cnf::Cnf::new(deadline), byte_limit, true) {
                Ok(e) => enc = Some(e),
                Err(stop) => return finish(stats.clone(), stop.reason(stats.lower_bound)),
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
            Some(true) => return solved(instance, opts, enc, stats, started, &[("delta", delta as u64)]),
        }
    }
}

/// Solves `instance` optimally in sum of costs by core-guided MaxSAT ([`oll`]) over MDD-SAT
/// formulas without a global bound. The horizon: every agent's delay at most Δ, Δ from
/// `config.upper_bound` (its excess over the sum of distances) or else from the stages
/// (`next_stage`: 8, 24, 56, ..) above twice the lower bound's excess. Sound: a plan outside the
/// horizon has a delay above Δ, so min(oll's bound, Δ + 1) bounds every plan, and a stage stops
/// once its bound passes Δ (the next stage is larger). Within Δ the search's first model is
/// optimal; if its delays sum to D ≤ Δ, every optimal plan has every delay at most D, so all of
/// them lie within the horizon and the model is optimal overall; if D > Δ, the model is a valid
/// plan and the formula is built once more with Δ = D, which then holds every optimal plan (its
/// delays capped by the known cost: hardening). A horizon with no plan at all grows to its next
/// stage.
pub fn solve_core_guided(instance: &Instance, opts: &SolveOptions, config: &SatConfig) -> SolveOutcome {
    let (run, setup) = match Run::start(instance, opts, config) {
        Ok(started) => started,
        Err(no_plan) => return *no_plan,
    };
    let (started, deadline, byte_limit) = (run.started, run.deadline, run.byte_limit);
    let finish = |stats: SolveStats, reason: NoPlanReason| run.no_plan(stats, reason);
    let mut stats = SolveStats::default();
    let problem = setup.problem(opts.semantics);
    let sum_of_distances = setup.sum_of_distances;
    let proven = config.lower_bound.unwrap_or(0).max(sum_of_distances);
    stats.lower_bound = proven;
    // The cost of a plan found (a model beyond its horizon): the next horizon holds every plan
    // up to it, so the search keeps only those (hardening).
    let mut known: Option<u64> = None;
    let mut delta_max = match config.upper_bound {
        Some(ub) if ub >= sum_of_distances => (ub - sum_of_distances) as u32,
        _ => next_stage(2 * (proven - sum_of_distances) as u32),
    };
    loop {
        let mut enc = match problem.encode(delta_max, cnf::Cnf::new(deadline), byte_limit, false) {
            Ok(e) => e,
            Err(stop) => return finish(stats.clone(), stop.reason(stats.lower_bound)),
        };
        let mut oll = oll::Oll::new(&enc);
        oll.upper_bound = known.map(|c| c - sum_of_distances);
        let budget = config.bound_limit.map(|n| (n as u64).saturating_sub(stats.expanded));
        let before = enc.cnf.conflicts();
        let answer = oll.run(&mut enc.cnf, budget, delta_max as u64);
        stats.generated += enc.cnf.conflicts() - before;
        stats.expanded += oll.calls;
        // Within the horizon the delays sum to at least oll's bound; beyond it, more than Δ.
        let within = sum_of_distances + oll.lower_bound.min(delta_max as u64 + 1);
        stats.lower_bound = stats.lower_bound.max(within);
        match answer {
            oll::Answer::Stopped => {
                let lower_bound = stats.lower_bound;
                return finish(stats, NoPlanReason::TimeLimit { lower_bound });
            }
            oll::Answer::Unsat | oll::Answer::Capped => delta_max = next_stage(delta_max + 1),
            oll::Answer::Optimal => {
                let cost: u64 = enc.paths().iter().map(|p| p.len() as u64 - 1).sum();
                if cost <= sum_of_distances + delta_max as u64 {
                    stats.lower_bound = cost;
                    let extra = [("delta", cost - sum_of_distances), ("horizon_delta", delta_max as u64)];
                    return solved(instance, opts, &enc, stats, started, &extra);
                }
                delta_max = (cost - sum_of_distances) as u32;
                known = Some(cost);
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
