//! EECBS (Li, Ruml and Koenig 2021, "EECBS: A Bounded-Suboptimal Search for Multi-Agent Path
//! Finding", AAAI): bounded-suboptimal CBS in sum-of-costs, for standard and m2u semantics.
//!
//! - Low level: a focal search per agent ([`crate::focal_low_level`]) that returns a path costing
//!   at most w times its lower bound, preferring few conflicts with the other agents' paths (the
//!   conflict-avoidance table, which knows both semantics).
//! - Lower bounds: before each focal search the optimal low level ([`crate::low_level`], without
//!   the conflict-avoidance table) finds the agent's shortest cost under its constraints; the
//!   focal search is given it as its known bound, so it admits paths up to w times the shortest
//!   cost from the start, and the agent's lower bound is that exact shortest cost. (The paper
//!   uses the focal search's f_min, which is at most it: the extra A* is cheap next to the focal
//!   search, raises LB, and makes the MDDs below exact for every path.)
//! - High level: explicit estimation search ([`lists`]) over the constraint tree. A node has the
//!   sum of costs of its paths, cost(N); a lower bound LB(N): the sum of its agents' shortest
//!   costs plus the CG heuristic (Felner et al. 2018, ICAPS: a minimum vertex cover of the
//!   cardinal conflicts' graph), at least its parent's LB (path-max), the heuristic computed when
//!   the node is first selected (re-queued if it raises LB); the number of conflicts d(N); and the
//!   estimate f^(N) = cost(N) + d(N) * c, where c, the cost of resolving one conflict, is learnt
//!   online (Thayer, Dionne and Ruml 2011, "Learning Inadmissible Heuristics During Search",
//!   ICAPS): at every expansion the one-step errors of the best child (cost(child) - cost(N) and
//!   d(child) - (d(N) - 1)) are averaged over the search, and c = mean cost error / (1 - mean
//!   distance error).
//! - Conflicts are split as in CBS ([`crate::conflicts`], with target reasoning), choosing a
//!   cardinal conflict first, then a semi-cardinal one, then the earliest (ICBS, Boyarski et al.
//!   2015, IJCAI), classified with the MDD at the agent's shortest cost under its constraints.
//! - Bypass (Boyarski et al. 2015, as in EECBS): a child that costs no more than its node and has
//!   fewer conflicts gives the node its path instead of being added.
//!
//! Bound: every split is sound (a valid plan of a node's subtree is in one child's subtree), so
//! the least LB over the unexpanded nodes, `LB_min`, is a lower bound on the optimal cost (CG is
//! admissible: each split is a disjunction every valid plan satisfies, so in every plan below the
//! node one agent of each cardinal conflict costs more than its shortest cost); the reported
//! lower bound is the largest `LB_min` seen. Every agent's path costs at most w times its
//! lower bound (the low level's guarantee; bypass only ever lowers a node's cost), so
//! cost(N) <= w * LB(N) for every node. A node is taken from FOCAL or OPEN only when its cost is
//! within w * `LB_min`, and one from CLEANUP has LB(N) = `LB_min`; so the first conflict-free
//! node taken costs at most w times the reported lower bound.

pub mod lists;

use crate::avoidance::AvoidanceTable;
use crate::cbs::CbsConfig;
use crate::conflicts::{Conflict, ConflictFinder};
use crate::constraints::{Constraint, ConstraintTable};
use crate::ct::{self, PathLoc, ROOT};
use crate::focal_low_level::{FocalLowLevel, FocalQuery, FocalSearch};
use crate::graph::Graph;
use crate::heuristics::Heuristics;
use crate::low_level::{LowLevel, Query, Search};
use crate::mdd::{Mdd, MddScratch};
use crate::outcome::{NoPlanReason, SolveOptions, SolveOutcome, SolveStats};
use crate::state_graph::StateGraph;
use crate::vertex_cover::min_vertex_cover;
use lists::{within, EesEntry, EesLists};
use ozomapf_core::{AgentPath, Instance, Plan, Semantics, SolverInfo, VertexId};
use std::rc::Rc;
use std::time::Instant;

pub use lists::Selected;

type Path = Rc<[VertexId]>;

/// The smallest denominator 1 - (mean distance error) of the learnt per-conflict cost: when
/// resolving a conflict does not, on average, remove one, the estimate saturates instead of
/// growing without bound.
const MIN_DISTANCE_DENOMINATOR: f64 = 0.05;

/// Search-node budget of one minimum-vertex-cover computation.
const MVC_BUDGET: u64 = 10_000;

/// A path a node plans for one agent, with its lower bound and its MDD once built.
struct Replanned {
    agent: usize,
    path: Path,
    /// A lower bound on the agent's cost under the constraints of the node holding this path.
    lb: u32,
    mdd: Option<Rc<Mdd>>,
}

/// A constraint-tree node.
struct CtNode {
    parent: u32,
    /// The constraint this node adds (none at the root).
    constraint: Option<(usize, Constraint)>,
    /// The paths this node replans (all of them at the root).
    paths: Vec<Replanned>,
    cost: u64,
    /// The sum of the agents' lower bounds.
    sum_lb: u64,
    /// The node's lower bound: `sum_lb` plus the CG heuristic once computed, at least its
    /// parent's.
    lb: u64,
    /// True once the CG heuristic has been computed.
    h_done: bool,
    /// The conflicts between the node's paths, earliest first (emptied on expansion).
    conflicts: Vec<Conflict>,
}

ct::tree_node!(CtNode);

/// How much a conflict's split is known to raise the children's costs (Boyarski et al. 2015).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
enum Cardinality {
    /// Both children's agents get a higher shortest cost.
    Cardinal,
    /// One of them does.
    SemiCardinal,
    /// Neither does.
    NonCardinal,
}

/// CG (Felner et al. 2018, "Adding Heuristics to Conflict-Based Search for Multi-Agent Path
/// Finding", ICAPS) over the lower bounds: in every plan below the node, one agent of each
/// cardinal conflict costs more than its shortest cost under the node's constraints (its lower
/// bound), so the plan's cost is at least the sum of the lower bounds plus the size of a minimum vertex
/// cover of the cardinal conflicts' graph (computed over the agents in it; a lower bound on it
/// when the search budget runs out).
fn cg(conflicts: &[Conflict], classes: &[Cardinality]) -> u64 {
    let mut edges: Vec<(usize, usize)> = conflicts
        .iter()
        .zip(classes)
        .filter(|(_, k)| **k == Cardinality::Cardinal)
        .map(|(c, _)| (c.a.min(c.b), c.a.max(c.b)))
        .collect();
    if edges.is_empty() {
        return 0;
    }
    let mut agents: Vec<usize> = edges.iter().flat_map(|&(a, b)| [a, b]).collect();
    agents.sort_unstable();
    agents.dedup();
    let index = |a: usize| agents.binary_search(&a).unwrap_or(0);
    for e in &mut edges {
        *e = (index(e.0), index(e.1));
    }
    min_vertex_cover(agents.len(), &edges, MVC_BUDGET)
}

enum Ended {
    Solved { paths: Vec<Path> },
    Exhausted { agent: usize },
    TimeLimit,
    MemoryLimit,
}

/// A child of an expansion, before it is added.
struct Child {
    agent: usize,
    constraint: Constraint,
    path: Path,
    lb: u32,
    cost: u64,
    conflicts: Vec<Conflict>,
}

struct Eecbs<'a> {
    instance: &'a Instance,
    semantics: Semantics,
    /// The tile graph (the focal low level searches it).
    graph: Graph,
    /// The same as a state graph (the optimal low level, the heuristics and the MDDs).
    states: StateGraph,
    heur: Heuristics,
    starts: Vec<VertexId>,
    goals: Vec<VertexId>,
    deadline: Option<Instant>,
    w: f64,
    targets: bool,
    low: FocalLowLevel,
    /// The optimal low level, for each replanned agent's exact shortest cost (its lower bound).
    optimal: LowLevel,
    finder: ConflictFinder,
    table: ConstraintTable,
    cat: AvoidanceTable,
    mark: MddScratch,
    tree: Vec<CtNode>,
    lists: EesLists,
    /// Online learning: sums of the one-step cost and distance errors, and their number.
    cost_error: f64,
    distance_error: f64,
    errors: u64,
    /// Estimated bytes held by the tree, those of the distance tables (as last measured:
    /// [`Eecbs::over_budget`]), and the budget for both.
    bytes: u64,
    heur_bytes: u64,
    byte_limit: Option<u64>,
    /// [`CbsConfig::node_limit`].
    node_limit: Option<u64>,
    stats: SolveStats,
}

/// Solves `instance` within `config.suboptimality` of the optimal sum of costs with EECBS (see
/// the module doc); the plan's stats carry the lower bound it is within w of.
pub fn solve(instance: &Instance, opts: &SolveOptions, config: &CbsConfig) -> SolveOutcome {
    let started = Instant::now();
    let deadline = opts.time_limit.and_then(|d| started.checked_add(d));
    let mut stats = SolveStats::default();
    if let Err((agent, problem)) = instance.check() {
        return SolveOutcome::NoPlan {
            reason: NoPlanReason::Infeasible { agent, message: problem.to_string() },
            stats,
        };
    }
    let grid = &instance.grid;
    let vertex = |c| grid.vertex(c).unwrap_or(0); // check() put every start and goal on the grid
    let starts: Vec<VertexId> = instance.agents.iter().map(|a| vertex(a.start)).collect();
    let goals: Vec<VertexId> = instance.agents.iter().map(|a| vertex(a.goal)).collect();
    let states = StateGraph::grid(grid);
    let graph = states.tile_graph().expect("the plain grid is its own tile graph");
    let heur = Heuristics::new(&states, &goals, &starts);
    let mut sic = 0u64;
    for (i, a) in instance.agents.iter().enumerate() {
        // Thousands of agents on a large map: the distances alone may outlast the limit.
        if i % 64 == 63 && deadline.is_some_and(|d| Instant::now() >= d) {
            stats.time_s = started.elapsed().as_secs_f64();
            stats.lower_bound = sic;
            return SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound: sic }, stats };
        }
        let d = heur.to_goal(i).borrow_mut().get(&states, starts[i]);
        if d == u32::MAX {
            let message = format!("agent '{}' cannot reach its goal {} from its start {}", a.name, a.goal, a.start);
            stats.time_s = started.elapsed().as_secs_f64();
            return SolveOutcome::NoPlan { reason: NoPlanReason::Infeasible { agent: i, message }, stats };
        }
        sic += d as u64;
    }
    let n = graph.num_vertices();
    let mut ee = Eecbs {
        instance,
        semantics: opts.semantics,
        graph,
        states,
        heur,
        starts,
        goals,
        deadline,
        w: config.suboptimality.max(1.0),
        targets: config.targets,
        low: FocalLowLevel::new(),
        optimal: LowLevel::new(),
        finder: ConflictFinder::new(n),
        table: ConstraintTable::default(),
        cat: AvoidanceTable::default(),
        mark: MddScratch::new(n),
        tree: Vec::new(),
        lists: EesLists::new(config.suboptimality),
        cost_error: 0.0,
        distance_error: 0.0,
        errors: 0,
        bytes: 0,
        heur_bytes: 0,
        byte_limit: config.memory_limit_mib.map(|m| m << 20),
        node_limit: config.node_limit,
        stats: SolveStats { lower_bound: sic, ..SolveStats::default() },
    };
    let ended = ee.run();
    let mut stats = ee.stats.clone();
    stats.low_level_expanded = ee.low.expanded + ee.optimal.expanded;
    stats.low_level_calls = ee.low.calls;
    stats.time_s = started.elapsed().as_secs_f64();
    match ended {
        Ended::Solved { paths } => {
            let cost: u64 = paths.iter().map(|p| cost_of(p)).sum();
            let plan = ee.make_plan(&paths, opts.seed, &stats);
            SolveOutcome::Solved { plan, cost, stats }
        }
        Ended::Exhausted { agent } => {
            let message = format!(
                "no plan exists under {} semantics: every branch of the conflict-based search ended without a path",
                ee.semantics
            );
            SolveOutcome::NoPlan { reason: NoPlanReason::Infeasible { agent, message }, stats }
        }
        Ended::TimeLimit => {
            SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound: stats.lower_bound }, stats }
        }
        Ended::MemoryLimit => {
            SolveOutcome::NoPlan { reason: NoPlanReason::MemoryLimit { lower_bound: stats.lower_bound }, stats }
        }
    }
}

fn cost_of(path: &[VertexId]) -> u64 {
    path.len() as u64 - 1
}

/// The heap memory of a conflict list, bytes.
fn conflict_bytes(c: &Vec<Conflict>) -> u64 {
    (std::mem::size_of::<Conflict>() * c.capacity()) as u64
}

fn stats_json(s: &SolveStats) -> serde_json::Map<String, serde_json::Value> {
    let mut m = serde_json::Map::new();
    m.insert("expanded".into(), s.expanded.into());
    m.insert("generated".into(), s.generated.into());
    m.insert("low_level_expanded".into(), s.low_level_expanded.into());
    m.insert("low_level_calls".into(), s.low_level_calls.into());
    m.insert("time_s".into(), s.time_s.into());
    m.insert("lower_bound".into(), s.lower_bound.into());
    m
}

impl Eecbs<'_> {
    fn timed_out(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Whether the estimated memory (the tree's, and the distance tables' as last measured;
    /// `refresh` measures them again, an O(agents) walk) has reached the budget.
    fn over_budget(&mut self, refresh: bool) -> bool {
        self.heur.budget_spent(self.byte_limit, self.bytes, &mut self.heur_bytes, refresh)
    }

    fn make_plan(&self, paths: &[Path], seed: u64, stats: &SolveStats) -> Plan {
        let grid = &self.instance.grid;
        let mut plan = Plan {
            paths: self
                .instance
                .agents
                .iter()
                .zip(paths)
                .map(|(a, p)| AgentPath {
                    name: Some(a.name.clone()),
                    cells: p.iter().map(|&v| grid.cell(v)).collect(),
                })
                .collect(),
            semantics: Some(self.semantics),
            objective: Some("soc".to_string()),
            ..Plan::default()
        };
        plan.trim();
        plan.stated_cost = Some(paths.iter().map(|p| cost_of(p)).sum());
        plan.stated_makespan = Some(paths.iter().map(|p| cost_of(p)).max().unwrap_or(0));
        plan.solver = Some(SolverInfo {
            name: "eecbs".to_string(),
            version: ozomapf_core::VERSION.to_string(),
            seed,
            stats: stats_json(stats),
        });
        plan
    }

    /// A path for agent `i` under `self.table` within w of its shortest, avoiding `self.cat`.
    fn plan_agent(&mut self, i: usize) -> FocalSearch {
        let q = Query {
            starts: std::slice::from_ref(&self.starts[i]),
            goal: self.goals[i],
            h: self.heur.to_goal(i),
            constraints: &self.table,
            cat: None,
            deadline: self.deadline,
        };
        let known_bound = match self.optimal.search(&self.states, &q) {
            Search::Found(p) => p.len() as u32 - 1,
            Search::NoPath => return FocalSearch::NoPath,
            Search::Timeout => return FocalSearch::Timeout,
        };
        let q = FocalQuery {
            known_bound,
            start: self.starts[i],
            goal: self.goals[i],
            h: self.heur.to_goal(i),
            states: &self.states,
            constraints: &self.table,
            cat: &self.cat,
            w: self.w,
            deadline: self.deadline,
        };
        self.low.search(&self.graph, &q)
    }

    /// The estimate f^ of a node of cost `cost` with `d` conflicts.
    fn fhat(&self, cost: u64, d: usize) -> u64 {
        if self.errors == 0 {
            return cost;
        }
        let n = self.errors as f64;
        let per_conflict =
            (self.cost_error / n).max(0.0) / (1.0 - self.distance_error / n).max(MIN_DISTANCE_DENOMINATOR);
        cost + (d as f64 * per_conflict).round() as u64
    }

    fn queue(&mut self, id: u32) {
        let node = &self.tree[id as usize];
        let fhat = self.fhat(node.cost, node.conflicts.len());
        let node = &self.tree[id as usize];
        self.lists.push(EesEntry { id, lb: node.lb, cost: node.cost, fhat, conflicts: node.conflicts.len() });
    }

    fn run(&mut self) -> Ended {
        let k = self.instance.agents.len();
        self.cat.reset(self.semantics, self.graph.num_vertices());
        let mut root = Vec::with_capacity(k);
        for i in 0..k {
            self.load_constraints(ROOT, i);
            match self.plan_agent(i) {
                FocalSearch::Found { path, lower_bound } => {
                    let path = Path::from(path);
                    self.cat.hold_path(i, &path);
                    root.push(Replanned { agent: i, path, lb: lower_bound, mdd: None });
                }
                FocalSearch::Timeout => return Ended::TimeLimit,
                FocalSearch::NoPath => return Ended::Exhausted { agent: i },
            }
            if self.timed_out() {
                return Ended::TimeLimit;
            }
            if i % 256 == 255 && self.over_budget(true) {
                return Ended::MemoryLimit;
            }
        }
        let paths: Vec<&[VertexId]> = root.iter().map(|r| &r.path[..]).collect();
        let cost = paths.iter().map(|p| cost_of(p)).sum();
        let conflicts = self.finder.find(&paths, self.semantics, usize::MAX);
        let lb = root.iter().map(|r| r.lb as u64).sum::<u64>();
        self.bytes += conflict_bytes(&conflicts) + root.iter().map(|r| 4 * r.path.len() as u64 + 48).sum::<u64>();
        self.tree.push(CtNode {
            parent: ROOT,
            constraint: None,
            paths: root,
            cost,
            sum_lb: lb,
            lb,
            h_done: false,
            conflicts,
        });
        self.stats.lower_bound = self.stats.lower_bound.max(lb);
        self.stats.generated = 1;
        self.queue(0);

        let mut last_agent = 0;
        while let Some((entry, _, lb_min)) = self.lists.select() {
            self.stats.lower_bound = self.stats.lower_bound.max(lb_min);
            if self.timed_out() || self.node_limit.is_some_and(|l| self.stats.expanded >= l) {
                return Ended::TimeLimit;
            }
            if self.over_budget(self.stats.expanded.is_multiple_of(256)) {
                return Ended::MemoryLimit;
            }
            let id = entry.id;
            let locs = ct::path_locs(&self.tree, id, self.instance.agents.len());
            let paths: Vec<Path> = locs.iter().map(|&(n, s)| self.tree[n as usize].paths[s].path.clone()).collect();
            if self.tree[id as usize].conflicts.is_empty() {
                debug_assert!(entry.cost <= within(self.stats.lower_bound, self.w));
                return Ended::Solved { paths };
            }
            let conflicts = std::mem::take(&mut self.tree[id as usize].conflicts);
            self.bytes = self.bytes.saturating_sub(conflict_bytes(&conflicts));
            let classes: Vec<Cardinality> = conflicts.iter().map(|c| self.cardinality(&locs, &paths, c)).collect();
            if !self.tree[id as usize].h_done {
                self.tree[id as usize].h_done = true;
                let node = &self.tree[id as usize];
                let lb = node.lb.max(node.sum_lb + cg(&conflicts, &classes));
                if lb > node.lb {
                    // Re-queue with the better bound (the heuristic is evaluated lazily).
                    self.tree[id as usize].lb = lb;
                    self.bytes += conflict_bytes(&conflicts);
                    self.tree[id as usize].conflicts = conflicts;
                    self.queue(id);
                    continue;
                }
            }
            let pick = classes
                .iter()
                .position(|k| *k == Cardinality::Cardinal)
                .or_else(|| classes.iter().position(|k| *k == Cardinality::SemiCardinal))
                .unwrap_or(0);
            let conflict = conflicts[pick];
            self.stats.expanded += 1;
            let node_cost = self.tree[id as usize].cost;
            let mut children: Vec<Child> = Vec::with_capacity(2);
            for (agent, constraint) in self.split_of(&paths, &conflict) {
                last_agent = agent;
                self.load_constraints(id, agent);
                self.table.add(constraint);
                self.cat.hold(&paths, agent);
                let (path, low_lb) = match self.plan_agent(agent) {
                    FocalSearch::Found { path, lower_bound } => (Path::from(path), lower_bound),
                    FocalSearch::NoPath => continue,
                    FocalSearch::Timeout => return Ended::TimeLimit,
                };
                let (n, s) = locs[agent];
                let lb = low_lb.max(self.tree[n as usize].paths[s].lb);
                let cost = node_cost - cost_of(&paths[agent]) + cost_of(&path);
                let mut child_paths = paths.clone();
                child_paths[agent] = path.clone();
                let conflicts = self.finder.find(&child_paths, self.semantics, usize::MAX);
                children.push(Child { agent, constraint, path, lb, cost, conflicts });
            }
            // Bypass: the path satisfies the node's constraints (and one more), costs no more
            // than the agent's current one, and the node keeps the agent's lower bound.
            if let Some(pos) = children.iter().position(|c| c.cost <= node_cost && c.conflicts.len() < conflicts.len())
            {
                let child = children.swap_remove(pos);
                self.bytes += conflict_bytes(&child.conflicts) + 4 * child.path.len() as u64 + 48;
                let (n, s) = locs[child.agent];
                let lb = self.tree[n as usize].paths[s].lb;
                let node = &mut self.tree[id as usize];
                match node.paths.iter_mut().find(|r| r.agent == child.agent) {
                    Some(r) => {
                        r.path = child.path;
                        r.mdd = None;
                    }
                    None => node.paths.push(Replanned { agent: child.agent, path: child.path, lb, mdd: None }),
                }
                node.cost = child.cost;
                node.conflicts = child.conflicts;
                self.queue(id);
                continue;
            }
            // Online learning from the best child (least cost, then fewest conflicts).
            if let Some(best) = children.iter().min_by_key(|c| (c.cost, c.conflicts.len())) {
                self.cost_error += best.cost as f64 - node_cost as f64;
                self.distance_error += best.conflicts.len() as f64 - (conflicts.len() as f64 - 1.0);
                self.errors += 1;
            }
            let (node_lb, node_sum_lb) = (self.tree[id as usize].lb, self.tree[id as usize].sum_lb);
            for c in children {
                let (n, s) = locs[c.agent];
                let old_lb = self.tree[n as usize].paths[s].lb;
                let sum_lb = node_sum_lb - old_lb as u64 + c.lb as u64;
                let child = self.tree.len() as u32;
                self.bytes += (std::mem::size_of::<CtNode>() + std::mem::size_of::<Replanned>() + 4 * c.path.len() + 40)
                    as u64
                    + conflict_bytes(&c.conflicts);
                self.tree.push(CtNode {
                    parent: id,
                    constraint: Some((c.agent, c.constraint)),
                    paths: vec![Replanned { agent: c.agent, path: c.path, lb: c.lb, mdd: None }],
                    cost: c.cost,
                    sum_lb,
                    // Path-max: the child's subtree lies inside the node's.
                    lb: sum_lb.max(node_lb),
                    h_done: false,
                    conflicts: c.conflicts,
                });
                self.queue(child);
                self.stats.generated += 1;
            }
        }
        Ended::Exhausted { agent: last_agent }
    }

    fn cardinality(&mut self, locs: &[PathLoc], paths: &[Path], c: &Conflict) -> Cardinality {
        let [(a, ca), (b, cb)] = self.split_of(paths, c);
        match (self.raises_cost(locs[a], ca), self.raises_cost(locs[b], cb)) {
            (true, true) => Cardinality::Cardinal,
            (false, false) => Cardinality::NonCardinal,
            _ => Cardinality::SemiCardinal,
        }
    }

    /// True when adding `c` to the agent's constraints raises its shortest cost: when the MDD at
    /// its shortest cost (the lower bound of the path at `loc`) has width one at the constrained
    /// vertex (or edge).
    fn raises_cost(&mut self, loc: PathLoc, c: Constraint) -> bool {
        self.mdd(loc).raised_by(&c)
    }

    /// The MDD at the shortest cost of the agent of the path at `loc`, built on first use under
    /// the constraints of the node holding it (a constraint on an agent always comes with a new
    /// path, so these are the agent's constraints wherever the path is used).
    fn mdd(&mut self, loc: PathLoc) -> Rc<Mdd> {
        let (node, slot) = loc;
        if let Some(m) = &self.tree[node as usize].paths[slot].mdd {
            return m.clone();
        }
        let agent = self.tree[node as usize].paths[slot].agent;
        let cost = self.tree[node as usize].paths[slot].lb;
        self.load_constraints(node, agent);
        let mdd = Rc::new(Mdd::build(
            &self.states,
            std::slice::from_ref(&self.starts[agent]),
            self.goals[agent],
            &mut self.heur.to_goal(agent).borrow_mut(),
            &self.table,
            cost,
            &mut self.mark,
        ));
        self.bytes += mdd.heap_bytes() + 48;
        self.tree[node as usize].paths[slot].mdd = Some(mdd.clone());
        mdd
    }

    fn split_of(&self, paths: &[Path], c: &Conflict) -> [(usize, Constraint); 2] {
        if self.targets {
            c.split_target(|i| paths[i].len(), |i| self.goals[i])
        } else {
            c.split()
        }
    }

    /// Loads agent `agent`'s constraints at node `id` (none at `ROOT`) into `self.table`.
    fn load_constraints(&mut self, id: u32, agent: usize) {
        self.table.reset(self.goals[agent]);
        for c in ct::constraints_on(&self.tree, id, agent) {
            self.table.add(c);
        }
    }
}
