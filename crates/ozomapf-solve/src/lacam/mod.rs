//! LaCAM*, an anytime solver for large swarms (Okumura 2023, "LaCAM: Search-Based Algorithm for
//! Quick Multi-Agent Pathfinding", AAAI; "Improving LaCAM for Scalable Eventually Optimal
//! Multi-Agent Pathfinding", IJCAI; "Engineering LaCAM*", AAMAS 2024), for standard and
//! move-to-unoccupied semantics.
//!
//! The solve runs in two phases, both until the time limit:
//! 1. [`search`]: LaCAM*'s search over configurations with [`pibt`] (swap-aware in standard
//!    semantics) as configuration generator, depth first, until the first plan. When the node
//!    store ([`nodes`]) reaches its memory budget before that, the search starts afresh with the
//!    next seed (so memory stays bounded; LaCAM finds most plans in its first descent).
//!    Then, when they fit, [`scatter`] paths and a second LaCAM search whose PIBT follows them
//!    (five PIBT runs per successor, the best kept), to its first plan.
//! 2. Anytime improvement: LaCAM* keeps searching (each plan it finds that costs less is taken),
//!    taking turns with [`refine`], an adaptive large neighbourhood search over the plan's paths
//!    ([`sipp`] or [`st_astar`] around a [`reservation`] table), in the manner of lacam3's
//!    refiners; the refined plan is entered into LaCAM*'s configuration graph now and then.
//!
//! The plan returned is the best found, never claimed optimal: its solver stats say
//! `optimal: false`, the lower bound (the sum of the agents' distances), the time and cost of the
//! first plan and the cost over time (`cost_over_time`: `[t_s, sum_of_costs]` pairs, the cost
//! falling). [`m2u`] says how move-to-unoccupied changes PIBT. Deterministic: the same seed gives
//! the same sequence of plans (the time limit only decides where it stops; without one, the
//! improvement runs a fixed number of rounds).

pub mod dist;
pub mod m2u;
pub mod nodes;
pub mod pibt;
pub mod refine;
pub mod reservation;
pub mod rng;
pub mod scatter;
pub mod search;
pub mod sipp;
pub mod st_astar;

pub use dist::Dist;

use crate::outcome::{NoPlanReason, SolveOptions, SolveOutcome, SolveStats};
use crate::state_graph::StateGraph;
use ozomapf_core::{Instance, VertexId};
use search::{Search, Step};
use std::time::Instant;

/// Options of the LaCAM solver.
#[derive(Clone, Debug)]
pub struct LacamConfig {
    /// Budget for the node store, MiB (`None`: none).
    pub memory_limit_mib: Option<u64>,
    /// Swap-aware PIBT (standard semantics).
    pub swap: bool,
    /// Improve the first plan (LaCAM* and the refinement); off: return the first plan.
    pub anytime: bool,
    /// Without a time limit: improvement rounds after the first plan.
    pub rounds_without_limit: u64,
    /// Guide PIBT by scatter paths ([`scatter`]), with at most this many A* expansions for
    /// them (0: no scatter).
    pub scatter_expansions: u64,
    /// PIBT runs per successor in the scatter-guided search, the best taken (lacam3 takes ten,
    /// in threads).
    pub guided_samples: usize,
}

impl Default for LacamConfig {
    fn default() -> Self {
        LacamConfig {
            memory_limit_mib: Some(crate::DEFAULT_MEMORY_LIMIT_MIB),
            swap: true,
            anytime: true,
            rounds_without_limit: 2000,
            scatter_expansions: 2_000_000,
            guided_samples: 5,
        }
    }
}

/// Refinement rounds between two entries of its best plan into LaCAM*'s configuration graph.
const ROUNDS_PER_INSERT: u64 = 32;

/// Scatter paths only when the map's vertices times the time steps of a path stay below this
/// (their collision table is that large).
const MAX_SCATTER_CELLS: u64 = 1 << 23;

/// Without a time limit: fresh starts at the memory budget before the search gives up.
const MAX_RESTARTS_WITHOUT_LIMIT: u64 = 16;

/// LaCAM* iterations between two refinement rounds, times the number of agents (an iteration
/// costs about as much as the agents; the refinement gains more per unit of time on large
/// instances).
const SEARCH_WORK_PER_ROUND: usize = 2000;

/// The best plan so far and how its cost fell.
struct Best {
    paths: Vec<Vec<VertexId>>,
    cost: u64,
    history: Vec<(f64, u64)>,
}

impl Best {
    fn offer(&mut self, paths: Vec<Vec<VertexId>>, cost: u64, t_s: f64) -> bool {
        if cost >= self.cost {
            return false;
        }
        self.paths = paths;
        self.cost = cost;
        self.history.push((t_s, cost));
        true
    }
}

/// Per-agent paths of a sequence of configurations, each trimmed after its last arrival.
fn paths_of(configs: &[Vec<VertexId>]) -> Vec<Vec<VertexId>> {
    let n = configs[0].len();
    (0..n)
        .map(|i| {
            let mut p: Vec<VertexId> = configs.iter().map(|c| c[i]).collect();
            while p.len() > 1 && p[p.len() - 1] == p[p.len() - 2] {
                p.pop();
            }
            p
        })
        .collect()
}

fn soc(paths: &[Vec<VertexId>]) -> u64 {
    paths.iter().map(|p| p.len() as u64 - 1).sum()
}

/// Solves `instance` with LaCAM* under `opts.semantics`: the best plan found by the time limit
/// ([`SolveOutcome::Solved`], not proven optimal), [`NoPlanReason::TimeLimit`] when none was
/// found by then, [`NoPlanReason::Infeasible`] when an agent cannot reach its goal or the search
/// ran out of configurations without a plan (LaCAM is complete: then there is none). A search
/// that keeps filling its memory budget (`config.memory_limit_mib`) before a plan starts afresh
/// until the time limit; without one it gives up after `MAX_RESTARTS_WITHOUT_LIMIT` starts
/// ([`NoPlanReason::MemoryLimit`]).
pub fn solve(instance: &Instance, opts: &SolveOptions, config: &LacamConfig) -> SolveOutcome {
    let started = Instant::now();
    let deadline = opts.time_limit.map(|d| started + d);
    let expired = || deadline.is_some_and(|d| Instant::now() >= d);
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
    let graph = StateGraph::grid(grid);
    let dist = Dist::new(&graph, &goals, &starts);
    let byte_limit = config.memory_limit_mib.map_or(usize::MAX, |m| (m as usize) << 20);
    // The tables' share of the budget: past it a fresh start (which keeps them) cannot help.
    let table_limit = byte_limit as u64 / 2;
    for (i, &s) in starts.iter().enumerate() {
        if i % 64 == 63 {
            // The sum so far is a lower bound too.
            let lower_bound = stats.lower_bound;
            if dist.bytes() >= table_limit {
                return finish(stats, NoPlanReason::MemoryLimit { lower_bound });
            }
            if expired() {
                return finish(stats, NoPlanReason::TimeLimit { lower_bound });
            }
        }
        let d = dist.get(i, s);
        if d == u32::MAX {
            let a = &instance.agents[i];
            let message = format!("agent '{}' cannot reach its goal {} from its start {}", a.name, a.goal, a.start);
            return finish(stats, NoPlanReason::Infeasible { agent: i, message });
        }
        stats.lower_bound += d as u64;
    }
    let semantics = opts.semantics;
    macro_rules! new_search {
        ($seed:expr, $advice:expr, $samples:expr) => {{
            let seed: u64 = $seed;
            let pibt = pibt::Pibt::new(&graph, &dist, &goals, semantics, config.swap, seed, $advice)
                .with_limits(deadline, table_limit);
            Search::new(pibt, &starts, &goals, seed, byte_limit, $samples)
        }};
    }
    let mut restarts = 0u64;
    // Stopped because every start filled the memory budget (no time limit to wait for).
    let mut memory_full = false;
    let mut search = new_search!(opts.seed, None, 1);
    let mut iterations = 0u64;
    let mut generated = 0u64;
    let mut best = Best { paths: Vec::new(), cost: u64::MAX, history: Vec::new() };
    // Phase 1: the first plan.
    let mut searching = true;
    // A step costs about as much as the agents: check the clock every step for a swarm.
    let steps_per_check = (4096 / starts.len()).clamp(1, 64) as u64;
    loop {
        if search.iterations % steps_per_check == 0 && expired() {
            break;
        }
        match search.step() {
            Step::Searching => {}
            Step::Stopped => {
                memory_full = dist.bytes() >= table_limit;
                break;
            }
            Step::Full if dist.bytes() >= table_limit => {
                memory_full = true;
                break;
            }
            Step::Exhausted => {
                stats.expanded = iterations + search.iterations;
                let message = format!("no plan exists under {semantics} semantics: LaCAM explored every configuration");
                return finish(stats, NoPlanReason::Infeasible { agent: 0, message });
            }
            Step::Full if deadline.is_none() && restarts >= MAX_RESTARTS_WITHOUT_LIMIT => {
                memory_full = true;
                break;
            }
            Step::Full => {
                iterations += search.iterations;
                generated += search.store.len() as u64;
                restarts += 1;
                search = new_search!(opts.seed.wrapping_add(restarts), None, 1);
                continue;
            }
        }
        if let Some(configs) = search.take_improvement() {
            let paths = paths_of(&configs);
            let cost = soc(&paths);
            best.offer(paths, cost, started.elapsed().as_secs_f64());
            break;
        }
    }
    if best.history.is_empty() {
        stats.expanded = iterations + search.iterations;
        stats.generated = generated + search.store.len() as u64;
        let lower_bound = stats.lower_bound;
        let reason = if memory_full {
            NoPlanReason::MemoryLimit { lower_bound }
        } else {
            NoPlanReason::TimeLimit { lower_bound }
        };
        return finish(stats, reason);
    }
    let first = best.history[0];
    let first_iterations = iterations + search.iterations;
    // Phase 1b: a second first plan with PIBT guided by scatter paths, when they fit.
    let scatter_started = Instant::now();
    let cells = graph.num_vertices() as u64 * scatter::horizon(&dist, &starts) as u64;
    let scatter = (config.anytime && config.scatter_expansions > 0 && cells <= MAX_SCATTER_CELLS).then(|| {
        let remaining = deadline.map(|d| d.saturating_duration_since(Instant::now()));
        let until = remaining.map(|r| Instant::now() + r / 2);
        scatter::Scatter::new(&graph, &dist, &starts, &goals, opts.seed, config.scatter_expansions, until)
    });
    let scatter_s = scatter_started.elapsed().as_secs_f64();
    if let Some(advice) = &scatter {
        // Its plan only: LaCAM* goes on in the first search (on small instances it finds the
        // better plans there; on large ones the refinement does).
        let mut guided = new_search!(opts.seed, Some(advice), config.guided_samples);
        loop {
            if guided.iterations % steps_per_check == 0 && expired() {
                break;
            }
            if guided.step() != Step::Searching {
                break;
            }
            if let Some(configs) = guided.take_improvement() {
                let paths = paths_of(&configs);
                let cost = soc(&paths);
                best.offer(paths, cost, started.elapsed().as_secs_f64());
                break;
            }
        }
        iterations += guided.iterations;
        generated += guided.store.len() as u64;
    }
    // Phase 2: improve.
    let mut refiner = refine::Refiner::new(&graph, &dist, semantics, best.paths.clone(), opts.seed);
    let mut rounds = 0u64;
    // The refinement improved the best plan since it was last entered into the search.
    let mut unshared = false;
    let mut stop = "time_limit";
    if config.anytime {
        loop {
            if deadline.is_none() && rounds >= config.rounds_without_limit {
                stop = "rounds";
                break;
            }
            if expired() {
                break;
            }
            if dist.bytes() >= byte_limit as u64 {
                stop = "memory_limit";
                break;
            }
            if searching {
                for _ in 0..(SEARCH_WORK_PER_ROUND / starts.len()).max(1) {
                    match search.step() {
                        Step::Searching => {}
                        Step::Exhausted | Step::Full | Step::Stopped => {
                            searching = false;
                            break;
                        }
                    }
                }
                if let Some(configs) = search.take_improvement() {
                    let paths = paths_of(&configs);
                    let cost = soc(&paths);
                    if best.offer(paths, cost, started.elapsed().as_secs_f64()) {
                        refiner =
                            refine::Refiner::new(&graph, &dist, semantics, best.paths.clone(), opts.seed + rounds);
                    }
                }
            }
            rounds += 1;
            if refiner.round(deadline) && refiner.total() < best.cost {
                best.offer(refiner.paths.clone(), refiner.total(), started.elapsed().as_secs_f64());
                unshared = true;
            }
            if unshared && searching && rounds.is_multiple_of(ROUNDS_PER_INSERT) {
                search.insert_plan(&best.paths);
                unshared = false;
            }
        }
    } else {
        stop = "first_plan";
    }
    stats.expanded = iterations + search.iterations;
    stats.generated = generated + search.store.len() as u64;
    (stats.low_level_expanded, stats.low_level_calls) = refiner.low_level();
    stats.time_s = started.elapsed().as_secs_f64();
    let mut json = crate::cbs::search_stats_json(&stats);
    json.insert("optimal".into(), false.into());
    json.insert("first_plan_s".into(), first.0.into());
    json.insert("first_cost".into(), first.1.into());
    json.insert("cost_over_time".into(), best.history.iter().map(|&(t, c)| serde_json::json!([t, c])).collect());
    json.insert("refine_rounds".into(), refiner.rounds.into());
    json.insert("refine_accepted".into(), refiner.accepted.into());
    json.insert("first_plan_iterations".into(), first_iterations.into());
    json.insert("restarts".into(), restarts.into());
    json.insert("scatter_s".into(), scatter_s.into());
    json.insert("distance_expansions".into(), dist.expansions().into());
    json.insert("distance_bytes".into(), dist.bytes().into());
    if let Some(s) = &scatter {
        json.insert("scatter_collisions".into(), s.collisions.into());
        json.insert("scatter_sweeps".into(), s.sweeps.into());
        json.insert("scatter_expansions".into(), s.expansions.into());
    }
    json.insert("stopped_by".into(), stop.into());
    // The plan as CBS writes one (named after the agents, trailing goal waits trimmed, stated
    // cost and makespan, solver info), with LaCAM's stats.
    let config = crate::CbsConfig::default();
    let info = crate::cbs::PlanInfo { semantics, config: &config, solver: "lacam", seed: opts.seed, stats: json };
    let plan = crate::cbs::make_plan(instance, &best.paths, |v| v, None, info);
    SolveOutcome::Solved { plan, cost: best.cost, stats }
}
