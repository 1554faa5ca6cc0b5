//! The high level of CBS (Sharon et al. 2015, "Conflict-based search for optimal multi-agent
//! pathfinding", Artificial Intelligence 219), optimal in sum-of-costs, with
//! - the conflict prioritisation of ICBS (Boyarski et al. 2015, "ICBS: Improved Conflict-Based
//!   Search Algorithm for Multi-Agent Pathfinding", IJCAI): split first on the earliest cardinal
//!   conflict (both children cost more), else the earliest semi-cardinal one, else the earliest;
//!   and ICBS's bypass: a child as cheap as its parent with fewer conflicts lends the parent its
//!   path instead of splitting;
//! - an admissible high-level heuristic ([`Heuristic`]), evaluated lazily when a node is first
//!   popped (re-queued if its f grows), with path-max from parent to child. The default is CG
//!   (Felner et al. 2018, "Adding Heuristics to Conflict-Based Search for Multi-Agent Path
//!   Finding", ICAPS): the minimum vertex cover of the graph of cardinal conflicts. WDG (Li et
//!   al. 2019, "Improved Heuristics for Multi-Agent Path Finding with Conflict-Based Search",
//!   IJCAI): for every pair of agents in conflict, the extra cost Δ their two-agent sub-problem
//!   (with their current constraints) needs, found by a small CBS (with CG) and cached per pair
//!   of paths; h is the edge-weighted minimum vertex cover of these Δ.
//!
//! Best-first over the constraint tree by (f, number of conflicts, creation order). Every node
//! stores only the constraint it adds and the path it replans (with that path's MDD once built);
//! a node's full set of paths and an agent's constraints are read by walking up to the root.
//! Costs are those of the validator: an agent's cost is the time of its last arrival at its goal
//! (its path length minus one).
//!
//! Optimality: every split is sound (see [`crate::conflicts`]): each valid plan in a node's
//! subtree lies in one child's subtree. The low level returns a shortest path under the
//! constraints, so a node's g is the least cost of any plan satisfying its constraints; h is
//! admissible: in any plan of the node's subtree the cost increases x_i of the agents satisfy
//! x_a + x_b >= Δ_ab for every pair (Δ_ab being the least extra cost for a and b alone under
//! their constraints, or a proven lower bound on it when the sub-search is cut short), so their
//! sum is at least the weighted cover; likewise each cardinal conflict forces one of its agents
//! to a longer path (CG). A child's f is at least its parent's. So the first conflict-free node
//! popped is optimal, and the f of the node popped last is a lower bound on the optimal cost.
//!
//! Motion models: the search runs over the states of a [`StateGraph`] (the plain grid, or
//! (tile, heading) states for rotation-aware planning, [`crate::rotation`]), with constraints,
//! conflicts and the conflict-avoidance table on vertices. Nodes keep each path as its vertices
//! (what conflicts and constraints are about) and, unless the model is the plain grid, as its
//! states. Everything above carries over unchanged: the splits are sound because they are about
//! vertices and times only (a valid plan, whatever its states, obeys one child's constraint);
//! the MDD test of cardinality is exact on the projection of the MDD's states (see
//! [`crate::mdd`]); target reasoning is about the time an agent rests on its goal vertex, which
//! does not depend on its heading (turning on the goal is staying on it); the CG/WDG bounds
//! follow from the low level being optimal over states. Reasoning that needs grid geometry
//! (rectangle reasoning: shortest paths Manhattan-optimal) must check
//! `Shared::states.is_grid()`.

use crate::arrival::AstarScratch;
use crate::avoidance::AvoidanceTable;
use crate::conflicts::{Conflict, ConflictFinder};
use crate::constraints::{Constraint, ConstraintTable};
use crate::corridor::{ArrivalScratch, CorridorCache};
use crate::ct::{self, PathLoc, ROOT};
use crate::graph::Graph;
use crate::hashing::FxHashMap;
use crate::heuristics::Heuristics;
use crate::low_level::{LowLevel, Query, Search};
use crate::mdd::{Mdd, MddScratch};
use crate::open::{Open, OpenEntry};
use crate::outcome::{NoPlanReason, SolveOptions, SolveOutcome, SolveStats};
use crate::state_graph::{StateGraph, StateId};
use crate::vertex_cover::{min_vertex_cover, min_weighted_vertex_cover};
use ozomapf_core::{AgentPath, Instance, Plan, Semantics, SolverInfo, VertexId};
use std::cell::{OnceCell, RefCell};
use std::rc::Rc;
use std::time::Instant;

mod symmetry;

type Path = Rc<[VertexId]>;

/// (start, vertex, the edge removed if any): a key of the pseudo-corridor distances.
type AvoidKey = (VertexId, VertexId, Option<(VertexId, VertexId)>);

/// Search-node budget of one minimum-vertex-cover computation.
const MVC_BUDGET: u64 = 10_000;
/// Constraint-tree nodes one two-agent sub-search of the WDG heuristic may expand.
const PAIR_NODE_LIMIT: u64 = 64;

/// What every (sub-)search of one solve shares: the instance, its graph and heuristics.
struct Shared<'a> {
    instance: &'a Instance,
    semantics: Semantics,
    /// The tile graph (vertices and their neighbours), built when first needed (by corridor
    /// reasoning: most solves never need it).
    graph: OnceCell<Graph>,
    /// The motion model the low level and the MDDs search over.
    states: StateGraph,
    heur: Heuristics,
    starts: Vec<VertexId>,
    /// Per agent, the states it may start in (its start vertex on the plain grid).
    start_states: Vec<Vec<StateId>>,
    goals: Vec<VertexId>,
    deadline: Option<Instant>,
    corridors: RefCell<CorridorCache>,
}

impl Shared<'_> {
    fn graph(&self) -> &Graph {
        self.graph.get_or_init(|| self.states.tile_graph().unwrap_or_else(|| Graph::new(&self.instance.grid)))
    }

    fn timed_out(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }
}

/// Which admissible high-level heuristic CBS uses. All give optimal plans; they differ in speed.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Heuristic {
    /// h = 0: plain (I)CBS.
    Zero,
    /// CG (Felner et al. 2018): minimum vertex cover of the cardinal-conflict graph. The default:
    /// cheap, and as strong as WDG on the paper's maps.
    #[default]
    Cg,
    /// WDG (Li et al. 2019): weighted minimum vertex cover of pairwise extra costs, each from a
    /// two-agent sub-search of at most 64 nodes. Fewer nodes, but each costs much more; on tiny
    /// crowded maps the sub-searches dominate.
    Wdg,
}

/// Tuning of the CBS search beyond [`SolveOptions`]. `CbsConfig::default()` is the solver's
/// default: CG and target reasoning.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct CbsConfig {
    pub heuristic: Heuristic,
    /// Target reasoning (see [`crate::conflicts`]): sound in both semantics.
    pub targets: bool,
    /// Rectangle reasoning (see [`crate::rectangle`]): sound in both semantics.
    pub rectangles: bool,
    /// Corridor reasoning (see [`crate::corridor`]): sound in both semantics.
    pub corridors: bool,
    /// Pseudo-corridor reasoning (see [`crate::pseudo_corridor`]; only with `corridors`): sound
    /// in both semantics.
    pub pseudo_corridors: bool,
    /// With target reasoning: the child of a target split that keeps the other agent off the
    /// finished agent's goal keeps every agent off it (replanning all that pass there later), as
    /// CBSH2-RTC's length constraint does. Sound in both semantics.
    pub shared_targets: bool,
    /// The suboptimality bound w >= 1: 1 is optimal CBS; above, the high level is a focal search
    /// (`open.rs`; for the sum of costs EECBS, [`crate::eecbs`]) and the plan costs at most w
    /// times the lower bound it reports.
    pub suboptimality: f64,
    /// What is minimised: the sum of costs or the makespan.
    pub objective: Objective,
    /// K-robustness (Atzmon et al. 2018): no two agents at one vertex within K time steps of each
    /// other (0: the semantics' conflicts only). See [`crate::conflicts::ConflictKind::Delay`].
    pub k_robust: u32,
    /// A budget for the solver's memory (the constraint tree's nodes, paths, conflict lists and
    /// MDDs, and the per-agent distance tables, as estimated from their sizes), MiB; when it is
    /// spent the search stops with [`crate::NoPlanReason::MemoryLimit`] and the lower bound
    /// proven. `None`: no budget. The default, 1400 MiB of estimate, kept every benchmark process
    /// under 1.8 GB of peak RSS.
    pub memory_limit_mib: Option<u64>,
    /// A budget of constraint-tree node expansions: once that many are expanded, the search stops
    /// as at the time limit (a [`crate::NoPlanReason::TimeLimit`] with the lower bound proven).
    /// Unlike the wall clock it stops at the same point on every machine and under any load, which
    /// is what the tests of an unfinished search use. `None` (the default): no budget.
    pub node_limit: Option<u64>,
}

/// The default memory budget of the searches, MiB ([`CbsConfig::memory_limit_mib`]).
pub const DEFAULT_MEMORY_LIMIT_MIB: u64 = 1400;

/// The objective CBS minimises.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Objective {
    /// Sum of the agents' costs (each the time of its last arrival at its goal).
    #[default]
    Soc,
    /// The largest cost. A node's value is the largest of its paths' costs, each a shortest path
    /// under the node's constraints, so it is a lower bound on the makespan of every plan in the
    /// node's subtree and never falls from parent to child: best-first on it is optimal. The CG
    /// and WDG heuristics bound the sum of costs, not the makespan: with this objective h = 0.
    Makespan,
}

impl Objective {
    pub fn name(self) -> &'static str {
        match self {
            Objective::Soc => "soc",
            Objective::Makespan => "makespan",
        }
    }

    /// The objective's value of a set of paths.
    fn of<P: AsRef<[VertexId]>>(self, paths: &[P]) -> u64 {
        let costs = paths.iter().map(|p| p.as_ref().len() as u64 - 1);
        match self {
            Objective::Soc => costs.sum(),
            Objective::Makespan => costs.max().unwrap_or(0),
        }
    }
}

impl Default for CbsConfig {
    fn default() -> Self {
        CbsConfig {
            heuristic: Heuristic::default(),
            targets: true,
            rectangles: true,
            corridors: true,
            pseudo_corridors: true,
            shared_targets: true,
            suboptimality: 1.0,
            objective: Objective::Soc,
            k_robust: 0,
            memory_limit_mib: Some(DEFAULT_MEMORY_LIMIT_MIB),
            node_limit: None,
        }
    }
}

/// A path a node plans for one agent, with its MDD once built.
struct Replanned {
    agent: usize,
    /// The vertices of the path.
    path: Path,
    /// Its states, unless the motion model is the plain grid (where they are the vertices).
    states: Option<Path>,
    mdd: Option<Rc<Mdd>>,
}

/// A constraint-tree node.
struct CtNode {
    parent: u32,
    /// The constraint this node adds (none at the root), on a local agent index.
    constraint: Option<(usize, Constraint)>,
    /// The paths this node replans (all of them at the root).
    paths: Vec<Replanned>,
    /// Sum of costs of the node's paths.
    g: u64,
    /// The heuristic, once computed.
    h: Option<u64>,
    /// The conflicts between the node's paths, earliest first.
    conflicts: Vec<Conflict>,
}

ct::tree_node!(CtNode);

/// How much a conflict's split raises the children's costs (Boyarski et al. 2015).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Cardinality {
    /// Both children cost more.
    Cardinal,
    /// One child costs more.
    SemiCardinal,
    NonCardinal,
}

impl Cardinality {
    /// Higher is split on first.
    fn rank(self) -> u8 {
        match self {
            Cardinality::Cardinal => 2,
            Cardinality::SemiCardinal => 1,
            Cardinality::NonCardinal => 0,
        }
    }
}

/// Which reasoning a split comes from. Among conflicts of one cardinality, CBSH2-RTC splits first
/// on target, then corridor, then rectangle, then plain conflicts (Li et al. 2021, AIJ).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum SplitKind {
    Plain,
    Rectangle,
    Corridor,
    /// A corridor split of a head-on meeting outside corridors ([`crate::pseudo_corridor`]):
    /// ranked as a corridor split, as CBSH2-RTC does.
    PseudoCorridor,
    Target,
}

impl SplitKind {
    /// Higher is split on first (among conflicts of one cardinality).
    fn rank(self) -> u8 {
        match self {
            SplitKind::Plain => 0,
            SplitKind::Rectangle => 1,
            SplitKind::Corridor | SplitKind::PseudoCorridor => 2,
            SplitKind::Target => 3,
        }
    }
}

/// A conflict's best split with its cardinality.
#[derive(Copy, Clone, Debug)]
struct Classified {
    class: Cardinality,
    kind: SplitKind,
    split: [(usize, Constraint); 2],
}

/// How a (sub-)search ended.
enum Ended {
    Solved {
        /// The paths as states (their vertices on the plain grid).
        paths: Vec<Path>,
        cost: u64,
    },
    /// Every branch died: no plan exists.
    Exhausted {
        agent: usize,
    },
    TimeLimit,
    NodeLimit,
    MemoryLimit,
}

/// One CBS search over some of the instance's agents (all of them, or a pair for WDG).
struct Cbs<'s, 'a> {
    sh: &'s Shared<'a>,
    /// Local agent index -> instance agent index.
    agents: Vec<usize>,
    /// Constraints every node starts from, per local agent.
    base: Vec<Vec<Constraint>>,
    heuristic: Heuristic,
    targets: bool,
    rectangles: bool,
    corridors: bool,
    objective: Objective,
    k_robust: u32,
    node_limit: Option<u64>,
    /// Estimated bytes held by the tree, those of the distance tables (refreshed now and then:
    /// [`Cbs::over_budget`]), and the budget for both.
    bytes: u64,
    heur_bytes: u64,
    byte_limit: Option<u64>,
    low: LowLevel,
    arrival: ArrivalScratch,
    /// Pseudo-corridor reasoning: the distance searches' scratch.
    astar: AstarScratch,
    /// Corridor reasoning: earliest arrivals per (path, vertex).
    arrival_cache: FxHashMap<(PathLoc, VertexId), u32>,
    /// Pseudo-corridor reasoning: distances to a vertex avoiding an edge, per (start, vertex,
    /// edge), with the limit they were searched to.
    avoid_cache: FxHashMap<AvoidKey, (u32, u32)>,
    /// Pseudo-corridor reasoning (see [`crate::pseudo_corridor`]), with corridor reasoning.
    pseudo_corridors: bool,
    /// Target splits keep every other agent off the goal ([`Cbs::target_owner`]).
    shared_targets: bool,
    finder: ConflictFinder,
    table: ConstraintTable,
    cat: AvoidanceTable,
    mark: MddScratch,
    tree: Vec<CtNode>,
    open: Open,
    /// WDG: Δ per pair of paths (their locations determine the agents' constraints).
    pair_cache: FxHashMap<(PathLoc, PathLoc), Option<u64>>,
    stats: SolveStats,
}

/// Solves `instance` optimally (sum-of-costs) with CBS. See [`crate::solve`].
pub fn solve(instance: &Instance, opts: &SolveOptions, config: &CbsConfig) -> SolveOutcome {
    let started = Instant::now();
    if let Err((agent, problem)) = instance.check() {
        return SolveOutcome::NoPlan {
            reason: NoPlanReason::Infeasible { agent, message: problem.to_string() },
            stats: SolveStats::default(),
        };
    }
    let grid = &instance.grid;
    let starts = instance.agents.iter().map(|a| vec![grid.vertex(a.start).unwrap_or(0)]).collect();
    let motion = Motion { states: StateGraph::grid(grid), starts };
    match search_motion(instance, opts, config, started, motion) {
        Searched::Solved { states, cost, stats } => {
            // Smoothing checks the semantics' conflicts only: not for K-robust plans.
            let states = if config.k_robust == 0 { smoothed(states, opts.semantics) } else { states };
            let info = PlanInfo {
                semantics: opts.semantics,
                config,
                solver: if config.suboptimality > 1.0 { "focal-cbs" } else { "cbs" },
                seed: opts.seed,
                stats: stats_json(&stats),
            };
            let plan = make_plan(instance, &states, |v| v, None, info);
            SolveOutcome::Solved { plan, cost, stats }
        }
        Searched::NoPlan(outcome) => outcome,
    }
}

/// A motion model for [`search_motion`]: the state graph and each agent's start states.
pub(crate) struct Motion {
    pub states: StateGraph,
    pub starts: Vec<Vec<StateId>>,
}

/// How [`search_motion`] ends: the optimal paths as states (written into a plan by the caller),
/// or the outcome without a plan.
pub(crate) enum Searched {
    Solved { states: Vec<Path>, cost: u64, stats: SolveStats },
    NoPlan(SolveOutcome),
}

/// CBS over the states of `motion` for a well-formed `instance` (`Instance::check` passed), the
/// clock running since `started`.
pub(crate) fn search_motion(
    instance: &Instance,
    opts: &SolveOptions,
    config: &CbsConfig,
    started: Instant,
    motion: Motion,
) -> Searched {
    let deadline = opts.time_limit.and_then(|d| started.checked_add(d));
    let mut stats = SolveStats::default();
    let grid = &instance.grid;
    let vertex = |c| grid.vertex(c).unwrap_or(0); // check() put every start and goal on the grid
    let starts: Vec<VertexId> = instance.agents.iter().map(|a| vertex(a.start)).collect();
    let goals: Vec<VertexId> = instance.agents.iter().map(|a| vertex(a.goal)).collect();
    let Motion { states, starts: start_states } = motion;
    let heur = Heuristics::new(&states, &goals, &starts);
    let mut sic = 0u64;
    for (i, a) in instance.agents.iter().enumerate() {
        // Thousands of agents on a large map: the distances alone may outlast the limit.
        if i % 64 == 63 && deadline.is_some_and(|d| Instant::now() >= d) {
            stats.time_s = started.elapsed().as_secs_f64();
            stats.lower_bound = sic;
            let reason = NoPlanReason::TimeLimit { lower_bound: sic };
            return Searched::NoPlan(SolveOutcome::NoPlan { reason, stats });
        }
        let mut table = heur.to_goal(i).borrow_mut();
        let d = start_states[i].iter().map(|&s| table.get(&states, s)).min().unwrap_or(u32::MAX);
        if d == u32::MAX {
            let message = format!("agent '{}' cannot reach its goal {} from its start {}", a.name, a.goal, a.start);
            stats.time_s = started.elapsed().as_secs_f64();
            let reason = NoPlanReason::Infeasible { agent: i, message };
            return Searched::NoPlan(SolveOutcome::NoPlan { reason, stats });
        }
        sic += d as u64;
    }
    let corridors = RefCell::new(CorridorCache::default());
    let sh = Shared {
        instance,
        semantics: opts.semantics,
        graph: OnceCell::new(),
        states,
        heur,
        starts,
        start_states,
        goals,
        deadline,
        corridors,
    };
    debug_assert!(
        sh.instance.agents.len() == sh.starts.len()
            && sh.start_states.iter().zip(&sh.starts).all(|(s, &v)| s.iter().all(|&s| sh.states.vertex_of(s) == v)),
        "every start state stands on its agent's start vertex"
    );
    let k = instance.agents.len();
    let mut cbs = Cbs::new(&sh, (0..k).collect(), vec![Vec::new(); k], config, config.node_limit);
    cbs.stats.lower_bound = sic;
    let ended = cbs.run();
    let mut stats = cbs.stats();
    stats.time_s = started.elapsed().as_secs_f64();
    let outcome = match ended {
        Ended::Solved { paths: states, cost } => {
            if config.suboptimality <= 1.0 {
                stats.lower_bound = cost;
            }
            return Searched::Solved { states, cost, stats };
        }
        Ended::Exhausted { agent } => {
            let message = format!(
                "no plan exists under {} semantics: every branch of the conflict-based search ended without a path",
                sh.semantics
            );
            SolveOutcome::NoPlan { reason: NoPlanReason::Infeasible { agent, message }, stats }
        }
        Ended::TimeLimit | Ended::NodeLimit => {
            SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound: stats.lower_bound }, stats }
        }
        Ended::MemoryLimit => {
            SolveOutcome::NoPlan { reason: NoPlanReason::MemoryLimit { lower_bound: stats.lower_bound }, stats }
        }
    };
    Searched::NoPlan(outcome)
}

/// The statistics every search reports in a plan's solver info: nodes, low-level work, time and
/// the lower bound.
pub(crate) fn search_stats_json(s: &SolveStats) -> serde_json::Map<String, serde_json::Value> {
    let mut m = serde_json::Map::new();
    m.insert("expanded".into(), s.expanded.into());
    m.insert("generated".into(), s.generated.into());
    m.insert("low_level_expanded".into(), s.low_level_expanded.into());
    m.insert("low_level_calls".into(), s.low_level_calls.into());
    m.insert("time_s".into(), s.time_s.into());
    m.insert("lower_bound".into(), s.lower_bound.into());
    m
}

/// [`search_stats_json`] with CBS's symmetry-reasoning splits.
pub(crate) fn stats_json(s: &SolveStats) -> serde_json::Map<String, serde_json::Value> {
    let mut m = search_stats_json(s);
    m.insert("rectangle_splits".into(), s.rectangle_splits.into());
    m.insert("corridor_splits".into(), s.corridor_splits.into());
    m.insert("pseudo_corridor_splits".into(), s.pseudo_corridor_splits.into());
    m
}

/// `paths` (plain-grid paths of a conflict-free plan) after plan smoothing
/// ([`crate::smoothing`]: a step off and straight back becomes a wait where that is conflict-free;
/// every cost stays the same).
fn smoothed(paths: Vec<Path>, semantics: Semantics) -> Vec<Path> {
    let mut owned: Vec<Vec<VertexId>> = paths.iter().map(|p| p.to_vec()).collect();
    crate::smoothing::smooth(&mut owned, semantics, &ConflictFinder::default());
    owned.into_iter().map(Path::from).collect()
}

/// What [`make_plan`] writes into a plan besides its paths.
pub(crate) struct PlanInfo<'c> {
    pub semantics: Semantics,
    pub config: &'c CbsConfig,
    pub solver: &'static str,
    pub seed: u64,
    pub stats: serde_json::Map<String, serde_json::Value>,
}

/// The plan of `paths` (states of a motion model; `vertex_of` projects a state onto its tile),
/// with `headings` where the model has them: named after the agents, trailing goal waits trimmed,
/// stated cost and makespan and solver info set.
pub(crate) fn make_plan<P: AsRef<[StateId]>>(
    instance: &Instance,
    paths: &[P],
    vertex_of: impl Fn(StateId) -> VertexId,
    headings: Option<Vec<Vec<ozomapf_core::Dir>>>,
    info: PlanInfo<'_>,
) -> Plan {
    let grid = &instance.grid;
    let mut plan = Plan {
        paths: instance
            .agents
            .iter()
            .zip(paths)
            .map(|(a, p)| AgentPath {
                name: Some(a.name.clone()),
                cells: p.as_ref().iter().map(|&s| grid.cell(vertex_of(s))).collect(),
            })
            .collect(),
        headings,
        semantics: Some(info.semantics),
        objective: Some(info.config.objective.name().to_string()),
        ..Plan::default()
    };
    plan.trim();
    plan.stated_cost = Some(Objective::Soc.of(paths));
    plan.stated_makespan = Some(paths.iter().map(|p| cost_of(p.as_ref())).max().unwrap_or(0));
    plan.solver = Some(SolverInfo {
        name: info.solver.to_string(),
        version: ozomapf_core::VERSION.to_string(),
        seed: info.seed,
        stats: info.stats,
    });
    plan
}

/// A child of a split before it enters the tree: the constraint (on `key`, an agent or
/// [`ct::all_but`] one) and the paths it replans.
struct Child {
    key: usize,
    constraint: Constraint,
    planned: Vec<Replanned>,
    g: u64,
    conflicts: Vec<Conflict>,
    /// One path replanned, at its old cost (a bypass candidate).
    same_cost: bool,
}

/// True when `path` is at `v` at some time >= `t` (resting at its end after it).
fn visits_from(path: &[VertexId], v: VertexId, t: u32) -> bool {
    path.last() == Some(&v) || path.iter().skip(t as usize).any(|&u| u == v)
}

/// The heap memory of a conflict list, bytes.
fn conflict_bytes(c: &Vec<Conflict>) -> u64 {
    (std::mem::size_of::<Conflict>() * c.capacity()) as u64
}

pub(crate) fn cost_of(path: &[VertexId]) -> u64 {
    path.len() as u64 - 1
}

impl<'s, 'a> Cbs<'s, 'a> {
    fn new(
        sh: &'s Shared<'a>,
        agents: Vec<usize>,
        base: Vec<Vec<Constraint>>,
        config: &CbsConfig,
        node_limit: Option<u64>,
    ) -> Self {
        let n = sh.states.num_vertices();
        Cbs {
            sh,
            agents,
            base,
            // CG and WDG bound the sum of costs only; with K-robustness their cardinal conflicts
            // would be the wrong ones (the delay conflicts are not classified).
            heuristic: if config.objective == Objective::Soc && config.k_robust == 0 {
                config.heuristic
            } else {
                Heuristic::Zero
            },
            targets: config.targets && config.k_robust == 0,
            // Both reason with tile distances (Manhattan-optimal paths, earliest arrivals on the
            // tile graph): sound on the plain grid only, not over (tile, heading) states.
            rectangles: config.rectangles && config.k_robust == 0 && sh.states.is_grid(),
            corridors: config.corridors && config.k_robust == 0 && sh.states.is_grid(),
            objective: config.objective,
            k_robust: config.k_robust,
            bytes: 0,
            heur_bytes: 0,
            byte_limit: config.memory_limit_mib.map(|m| m << 20),
            node_limit,
            low: LowLevel::new(),
            arrival: ArrivalScratch::default(),
            astar: AstarScratch::default(),
            arrival_cache: FxHashMap::default(),
            avoid_cache: FxHashMap::default(),
            shared_targets: config.shared_targets,
            pseudo_corridors: config.corridors
                && config.pseudo_corridors
                && config.k_robust == 0
                && sh.states.is_grid(),
            finder: ConflictFinder::new(n),
            table: ConstraintTable::default(),
            cat: AvoidanceTable::default(),
            mark: MddScratch::new(sh.states.num_states())
                .keeping_levels(sh.states.is_grid() && config.k_robust == 0 && (config.rectangles || config.corridors)),
            tree: Vec::new(),
            open: Open::new(config.suboptimality),
            pair_cache: FxHashMap::default(),
            stats: SolveStats::default(),
        }
    }

    fn stats(&self) -> SolveStats {
        let mut s = self.stats.clone();
        s.low_level_expanded += self.low.expanded;
        s.low_level_calls += self.low.calls;
        s
    }

    /// The smallest f in OPEN (the best lower bound), at least the one already proven.
    fn open_bound(&self) -> u64 {
        self.open.lower_bound().map_or(self.stats.lower_bound, |f| f.max(self.stats.lower_bound))
    }

    /// A shortest path for local agent `i` under `self.table`, avoiding the paths in `self.cat`.
    fn plan_agent(&mut self, i: usize) -> Search {
        let global = self.agents[i];
        let q = Query {
            starts: &self.sh.start_states[global],
            goal: self.sh.goals[global],
            h: self.sh.heur.to_goal(global),
            constraints: &self.table,
            cat: Some(&self.cat),
            deadline: self.sh.deadline,
        };
        self.low.search(&self.sh.states, &q)
    }

    /// A found path of states as (its vertices, its states unless the model is the plain grid).
    fn project(&self, states: Vec<StateId>) -> (Path, Option<Path>) {
        if self.sh.states.is_grid() {
            (Path::from(states), None)
        } else {
            (Path::from(self.sh.states.project(&states)), Some(Path::from(states)))
        }
    }

    fn run(&mut self) -> Ended {
        let k = self.agents.len();
        // Root: shortest paths, each avoiding conflicts with the ones already planned.
        self.cat.reset(self.sh.semantics, self.sh.states.num_vertices());
        let mut root_paths = Vec::with_capacity(k);
        for i in 0..k {
            if self.sh.timed_out() {
                return Ended::TimeLimit;
            }
            if i % 256 == 255 && self.over_budget(true) {
                return Ended::MemoryLimit;
            }
            self.load_constraints(ROOT, i);
            match self.plan_agent(i) {
                Search::Found(p) => {
                    let (path, states) = self.project(p);
                    self.cat.hold_path(i, &path);
                    root_paths.push(Replanned { agent: i, path, states, mdd: None });
                }
                Search::Timeout => return Ended::TimeLimit,
                Search::NoPath => return Ended::Exhausted { agent: self.agents[i] },
            }
        }
        let (g, conflicts) = {
            let paths: Vec<&[VertexId]> = root_paths.iter().map(|r| &r.path[..]).collect();
            (self.objective.of(&paths), self.find_conflicts(&paths))
        };
        let n_conflicts = conflicts.len();
        self.bytes += conflict_bytes(&conflicts);
        self.tree.push(CtNode { parent: ROOT, constraint: None, paths: root_paths, g, h: None, conflicts });
        self.open.push(OpenEntry { f: g, conflicts: n_conflicts, id: 0 });
        self.stats.generated = 1;

        let mut last_agent = 0;
        while let Some((entry, lb)) = self.open.pop() {
            self.stats.lower_bound = self.stats.lower_bound.max(lb);
            if self.sh.timed_out() {
                return Ended::TimeLimit;
            }
            if self.node_limit.is_some_and(|l| self.stats.expanded >= l) {
                self.open.push(entry);
                return Ended::NodeLimit;
            }
            if self.over_budget(self.node_limit.is_none() && self.stats.expanded.is_multiple_of(256)) {
                return Ended::MemoryLimit;
            }
            let id = entry.id;
            let locs = ct::path_locs(&self.tree, id, self.agents.len());
            let paths: Vec<Path> = locs.iter().map(|&(n, s)| self.tree[n as usize].paths[s].path.clone()).collect();
            let g = self.tree[id as usize].g;
            if self.tree[id as usize].conflicts.is_empty() {
                let states = locs
                    .iter()
                    .zip(&paths)
                    .map(|(&(n, s), p)| self.tree[n as usize].paths[s].states.clone().unwrap_or_else(|| p.clone()))
                    .collect();
                return Ended::Solved { paths: states, cost: g };
            }
            // Classify the conflicts (ICBS) and evaluate the heuristic, once per node.
            let conflicts = std::mem::take(&mut self.tree[id as usize].conflicts);
            // The list is freed with this node's expansion (or counted again if it is stored back).
            self.bytes = self.bytes.saturating_sub(conflict_bytes(&conflicts));
            let classified: Vec<Classified> = conflicts.iter().map(|c| self.classify(&locs, &paths, c)).collect();
            let classes: Vec<Cardinality> = classified.iter().map(|c| c.class).collect();
            if self.tree[id as usize].h.is_none() {
                let h = match self.heuristic {
                    Heuristic::Cg => self.cg(&conflicts, &classes),
                    Heuristic::Wdg => self.wdg(&locs, &paths, &conflicts, &classes),
                    Heuristic::Zero => Some(0),
                };
                let Some(h) = h else {
                    // A pair of agents has no plan under its constraints: prune the node.
                    continue;
                };
                self.tree[id as usize].h = Some(h);
                if id == 0 {
                    self.stats.root_lower_bound = g + h;
                }
                if g + h > entry.f {
                    // Re-queue with the better bound (lazy heuristic evaluation).
                    self.bytes += conflict_bytes(&conflicts);
                    self.tree[id as usize].conflicts = conflicts;
                    self.open.push(OpenEntry { f: g + h, ..entry });
                    continue;
                }
            }
            // The earliest of the conflicts of the highest (cardinality, kind).
            let pick = (0..classified.len())
                .max_by_key(|&i| (classified[i].class.rank(), classified[i].kind.rank(), std::cmp::Reverse(i)))
                .unwrap_or(0);
            let chosen = classified[pick];
            match chosen.kind {
                SplitKind::Rectangle => self.stats.rectangle_splits += 1,
                SplitKind::Corridor => self.stats.corridor_splits += 1,
                SplitKind::PseudoCorridor => self.stats.pseudo_corridor_splits += 1,
                SplitKind::Plain | SplitKind::Target => {}
            }
            self.stats.expanded += 1;
            let mut children: Vec<Child> = Vec::with_capacity(2);
            'children: for (agent, constraint) in chosen.split {
                last_agent = self.agents[agent];
                // Target split: the child keeping `agent` off the other's goal from t on keeps
                // every agent but the other off it (see [`Cbs::target_owner`]).
                let owner = self.target_owner(&chosen, agent);
                let key = owner.map_or(agent, ct::all_but);
                let replan: Vec<usize> = match (owner, constraint) {
                    (Some(m), Constraint::VertexFrom { v, t }) => {
                        (0..paths.len()).filter(|&i| i != m && (i == agent || visits_from(&paths[i], v, t))).collect()
                    }
                    _ => vec![agent],
                };
                let mut child_paths = paths.clone();
                let mut child_conflicts: Option<Vec<Conflict>> = None;
                let mut planned = Vec::with_capacity(replan.len());
                for &r in &replan {
                    self.load_constraints(id, r);
                    self.table.add(constraint);
                    self.cat.hold(&child_paths, r);
                    let (path, states) = match self.plan_agent(r) {
                        Search::Found(p) => self.project(p),
                        Search::NoPath => continue 'children,
                        Search::Timeout => return Ended::TimeLimit,
                    };
                    child_paths[r] = path.clone();
                    let before = child_conflicts.take();
                    child_conflicts =
                        Some(self.child_conflicts(before.as_deref().unwrap_or(&conflicts), &child_paths, r));
                    planned.push(Replanned { agent: r, path, states, mdd: None });
                }
                if planned.len() > 1 {
                    self.stats.shared_target_children += 1;
                }
                let same_cost = planned.len() == 1 && planned[0].path.len() == paths[planned[0].agent].len();
                let child_g = self.objective.of(&child_paths);
                let conflicts_of_child = child_conflicts.unwrap_or_else(|| conflicts.clone());
                children.push(Child { key, constraint, planned, g: child_g, conflicts: conflicts_of_child, same_cost });
            }
            // Bypass (Boyarski et al. 2015): a child as cheap as the node with fewer conflicts
            // gives the node its path instead of splitting. The path satisfies the node's
            // constraints (and one more), so the node's g, h and MDDs stay valid.
            // (The replanned agent's own cost must be unchanged, not only the objective: a node's
            // paths are each a shortest one under its constraints.)
            if let Some(pos) = children.iter().position(|c| c.same_cost && c.conflicts.len() < conflicts.len()) {
                let Child { mut planned, conflicts: child_conflicts, .. } = children.swap_remove(pos);
                let Replanned { agent, path, states, .. } = planned.swap_remove(0);
                let (n, slot) = locs[agent];
                let mdd = self.tree[n as usize].paths[slot].mdd.clone();
                let node = &mut self.tree[id as usize];
                match node.paths.iter_mut().find(|r| r.agent == agent) {
                    Some(r) => {
                        r.path = path;
                        r.states = states;
                    }
                    None => node.paths.push(Replanned { agent, path, states, mdd }),
                }
                let n_conflicts = child_conflicts.len();
                self.bytes += conflict_bytes(&child_conflicts);
                node.conflicts = child_conflicts;
                self.open.push(OpenEntry { f: entry.f, conflicts: n_conflicts, id });
                continue;
            }
            for Child { key, constraint, planned, g: child_g, conflicts: child_conflicts, .. } in children {
                let n_conflicts = child_conflicts.len();
                let child = self.tree.len() as u32;
                let path_bytes: usize = planned
                    .iter()
                    .map(|r| {
                        std::mem::size_of::<Replanned>()
                            + 4 * r.path.len()
                            + 40
                            + r.states.as_ref().map_or(0, |s| 4 * s.len() + 16)
                    })
                    .sum();
                self.bytes += (std::mem::size_of::<CtNode>() + path_bytes) as u64 + conflict_bytes(&child_conflicts);
                self.tree.push(CtNode {
                    parent: id,
                    constraint: Some((key, constraint)),
                    paths: planned,
                    g: child_g,
                    h: None,
                    conflicts: child_conflicts,
                });
                // Path-max: the child's subtree lies inside the parent's.
                let f = child_g.max(entry.f);
                self.open.push(OpenEntry { f, conflicts: n_conflicts, id: child });
                self.stats.generated += 1;
            }
        }
        Ended::Exhausted { agent: last_agent }
    }

    /// For the child (`agent`, its constraint) of a target split, with shared targets: the agent
    /// that finished at the goal (the other child's `FinishAfter`). That child's constraint
    /// (*not at the goal from t on*) then holds for every agent but it: in a valid plan where it
    /// rests at its goal from t on, nobody else is there from t on (a vertex conflict in both
    /// semantics), so the split stays sound (CBSH2-RTC's length constraint does the same).
    fn target_owner(&self, chosen: &Classified, agent: usize) -> Option<usize> {
        if !self.shared_targets || chosen.kind != SplitKind::Target {
            return None;
        }
        let [(a, ca), (b, cb)] = chosen.split;
        match (ca, cb) {
            (Constraint::FinishAfter { .. }, Constraint::VertexFrom { .. }) if agent == b => Some(a),
            (Constraint::VertexFrom { .. }, Constraint::FinishAfter { .. }) if agent == a => Some(b),
            _ => None,
        }
    }

    /// CG: minimum vertex cover of the cardinal-conflict graph.
    fn cg(&self, conflicts: &[Conflict], classes: &[Cardinality]) -> Option<u64> {
        let edges: Vec<(usize, usize)> = conflicts
            .iter()
            .zip(classes)
            .filter(|(_, k)| **k == Cardinality::Cardinal)
            .map(|(c, _)| (c.a.min(c.b), c.a.max(c.b)))
            .collect();
        Some(min_vertex_cover(self.agents.len(), &edges, MVC_BUDGET))
    }

    /// WDG: weighted minimum vertex cover of the pairwise extra costs. `None` when some pair
    /// has no plan at all under its constraints.
    fn wdg(
        &mut self,
        locs: &[PathLoc],
        paths: &[Path],
        conflicts: &[Conflict],
        classes: &[Cardinality],
    ) -> Option<u64> {
        let mut pairs: Vec<(usize, usize, bool)> = conflicts
            .iter()
            .zip(classes)
            .map(|(c, k)| (c.a.min(c.b), c.a.max(c.b), *k == Cardinality::Cardinal))
            .collect();
        pairs.sort_unstable();
        let mut edges: Vec<(usize, usize, u64)> = Vec::new();
        for (i, &(a, b, cardinal)) in pairs.iter().enumerate() {
            if i > 0 && (pairs[i - 1].0, pairs[i - 1].1) == (a, b) {
                // Sorted: a cardinal entry of this pair, if any, comes last and wins.
                if cardinal {
                    if let Some(e) = edges.last_mut() {
                        e.2 = e.2.max(1);
                    }
                }
                continue;
            }
            let delta = self.pair_delta(locs[a], locs[b], a, b, paths)?;
            edges.push((a, b, delta.max(cardinal as u64)));
        }
        Some(min_weighted_vertex_cover(self.agents.len(), &edges, MVC_BUDGET))
    }

    /// Δ of agents `a` and `b` (local indices) with the paths at `la`, `lb`: the least extra
    /// cost of a plan for the two alone under their constraints (a lower bound on it when the
    /// sub-search is cut short); `None` when the pair has no plan.
    fn pair_delta(&mut self, la: PathLoc, lb: PathLoc, a: usize, b: usize, paths: &[Path]) -> Option<u64> {
        if let Some(d) = self.pair_cache.get(&(la, lb)) {
            return *d;
        }
        let mut base = Vec::with_capacity(2);
        for (agent, loc) in [(a, la), (b, lb)] {
            let mut cs = self.base[agent].clone();
            cs.extend(ct::constraints_on(&self.tree, loc.0, agent));
            base.push(cs);
        }
        let sum = cost_of(&paths[a]) + cost_of(&paths[b]);
        let config = CbsConfig {
            heuristic: Heuristic::Cg,
            targets: self.targets,
            rectangles: self.rectangles,
            corridors: self.corridors,
            pseudo_corridors: self.pseudo_corridors,
            shared_targets: self.shared_targets,
            ..CbsConfig::default()
        };
        let mut sub = Cbs::new(self.sh, vec![self.agents[a], self.agents[b]], base, &config, Some(PAIR_NODE_LIMIT));
        let ended = sub.run();
        let sub_stats = sub.stats();
        self.stats.low_level_expanded += sub_stats.low_level_expanded;
        self.stats.low_level_calls += sub_stats.low_level_calls;
        let delta = match ended {
            Ended::Solved { cost, .. } => Some(cost.saturating_sub(sum)),
            Ended::Exhausted { .. } => None,
            // Cut short: the sub-search's best lower bound.
            Ended::TimeLimit | Ended::NodeLimit | Ended::MemoryLimit => Some(sub.open_bound().saturating_sub(sum)),
        };
        // A time- or memory-limited answer is not cached (it would be weaker than a full one).
        if !matches!(ended, Ended::TimeLimit | Ended::MemoryLimit) {
            self.pair_cache.insert((la, lb), delta);
        }
        delta
    }

    /// Whether the estimated memory (the tree's, and the distance tables' as last measured;
    /// `refresh` measures them again, an O(agents) walk) has reached the budget.
    fn over_budget(&mut self, refresh: bool) -> bool {
        self.sh.heur.budget_spent(self.byte_limit, self.bytes, &mut self.heur_bytes, refresh)
    }

    /// Loads local agent `agent`'s constraints at node `id` (its base ones at `ROOT`) into
    /// `self.table`.
    fn load_constraints(&mut self, id: u32, agent: usize) {
        self.table.reset(self.sh.goals[self.agents[agent]]);
        for &c in &self.base[agent] {
            self.table.add(c);
        }
        for c in ct::constraints_on(&self.tree, id, agent) {
            self.table.add(c);
        }
    }

    /// The MDD of the path at `loc`, built on first use (its agent's constraints are those of
    /// the node that planned it: a constraint on an agent always comes with a new path).
    fn mdd(&mut self, loc: PathLoc) -> Rc<Mdd> {
        let (node, slot) = loc;
        if let Some(m) = &self.tree[node as usize].paths[slot].mdd {
            return m.clone();
        }
        let agent = self.tree[node as usize].paths[slot].agent;
        let cost = cost_of(&self.tree[node as usize].paths[slot].path) as u32;
        self.load_constraints(node, agent);
        let global = self.agents[agent];
        let mdd = Rc::new(Mdd::build(
            &self.sh.states,
            &self.sh.start_states[global],
            self.sh.goals[global],
            &mut self.sh.heur.to_goal(global).borrow_mut(),
            &self.table,
            cost,
            &mut self.mark,
        ));
        self.bytes += mdd.heap_bytes() + 48;
        self.tree[node as usize].paths[slot].mdd = Some(mdd.clone());
        mdd
    }

    /// True when adding `c` to the agent's constraints raises its cost (see
    /// [`Mdd::raised_by`]; the MDD is that of its path at `loc`).
    fn raises_cost(&mut self, loc: PathLoc, c: Constraint) -> bool {
        self.mdd(loc).raised_by(&c)
    }

    /// The conflicts between `paths`, earliest first: the semantics' ones, or with K-robustness the
    /// delay conflicts (which include them all).
    fn find_conflicts<P: AsRef<[VertexId]>>(&mut self, paths: &[P]) -> Vec<Conflict> {
        if self.k_robust > 0 {
            self.finder.find_k_robust(paths, self.k_robust)
        } else {
            self.finder.find(paths, self.sh.semantics, usize::MAX)
        }
    }

    /// The conflicts of a child that replans `agent`'s path, from its parent's: the parent's
    /// conflicts between the other agents and those of the new path (or, with K-robustness, all
    /// found anew).
    fn child_conflicts(&mut self, parent: &[Conflict], paths: &[Path], agent: usize) -> Vec<Conflict> {
        if self.k_robust > 0 {
            return self.find_conflicts(paths);
        }
        let mut out: Vec<Conflict> = parent.iter().filter(|c| c.a != agent && c.b != agent).copied().collect();
        self.finder.find_for(paths, agent, self.sh.semantics, &mut out);
        out.sort_unstable();
        out
    }

    /// How CBS splits on `c` in this search (with target reasoning when enabled).
    fn split_of(&self, paths: &[Path], c: &Conflict) -> [(usize, Constraint); 2] {
        let split = if self.targets {
            c.split_target(|i| paths[i].len(), |i| self.sh.goals[self.agents[i]])
        } else {
            c.split()
        };
        // An m2u enter-occupied conflict that is not a target conflict: the range split.
        if let Some(range) = crate::m2u_split::range_split(c) {
            if split == c.split() {
                return range;
            }
        }
        split
    }

    /// The split CBS uses for `c` and its cardinality: the plain (or target) split, or a corridor
    /// or rectangle split when one applies and is at least as cardinal (see [`symmetry`]).
    fn classify(&mut self, locs: &[PathLoc], paths: &[Path], c: &Conflict) -> Classified {
        let split = self.split_of(paths, c);
        let class = self.cardinality(locs, split);
        // Plain: the conflict's own split, or (m2u, one agent entering where the other was) its
        // range split; anything else is a target split.
        let plain = split == c.split() || crate::m2u_split::range_split(c) == Some(split);
        let kind = if plain { SplitKind::Plain } else { SplitKind::Target };
        // A corridor holding one agent's goal: tried first, as in CBSH2-RTC, even for a target
        // conflict (its second child also keeps the other agent out of the whole corridor).
        if self.corridors {
            if let Some(better) = self.target_corridor_split(locs, paths, c, class) {
                return better;
            }
        }
        if kind == SplitKind::Plain {
            if let Some(better) = self.symmetry_split(locs, paths, c, class) {
                return better;
            }
        }
        Classified { class, kind, split }
    }

    fn cardinality(&mut self, locs: &[PathLoc], split: [(usize, Constraint); 2]) -> Cardinality {
        let [(a, ca), (b, cb)] = split;
        match (self.raises_cost(locs[a], ca), self.raises_cost(locs[b], cb)) {
            (true, true) => Cardinality::Cardinal,
            (false, false) => Cardinality::NonCardinal,
            _ => Cardinality::SemiCardinal,
        }
    }
}
