//! LaCAM* (Okumura 2023, "Improving LaCAM for Scalable Eventually Optimal Multi-Agent
//! Pathfinding"; and "Engineering LaCAM*", AAMAS 2024): a search over configurations (one
//! vertex per agent) whose successors are generated lazily, one at a time, by PIBT under the
//! constraints of a low-level search that enumerates, agent by agent, where each may go. It finds
//! a first plan quickly (depth first), then keeps searching: every configuration met again
//! rewires the configuration graph (a Dijkstra update of the costs through its neighbours), and
//! nodes whose cost plus heuristic is no better than the best plan are dropped, so that the
//! best plan's cost falls towards the optimum of LaCAM's edge cost (agents not resting on their
//! goals) as time goes on.
//!
//! Randomness (seeded) as in lacam3: low-level choices are shuffled, a known configuration
//! sometimes sends the search back to the start, and after a plan is found the search sometimes
//! resumes from a random node of OPEN.

use super::nodes::{NodeId, Store, NO_NODE};
use super::pibt::{Pibt, NONE};
use super::rng::Rng;
use super::Dist;
use ozomapf_core::{Semantics, VertexId};
use std::collections::VecDeque;

/// Probability that a configuration met again sends the search back to the start.
const RESTART_PROB: f64 = 0.001;
/// Probability, once a plan is known, of resuming from a random node of OPEN.
const RANDOM_RESUME_PROB: f64 = 0.01;

/// What one step of the search did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    Searching,
    /// OPEN is empty: no better plan than the best one exists (for LaCAM's edge cost), or no
    /// plan at all when none was found.
    Exhausted,
    /// The node store and the distance tables reached the memory budget.
    Full,
    /// PIBT stopped within a run, at the time limit or the memory budget.
    Stopped,
}

pub struct Search<'a> {
    pub store: Store,
    open: Vec<NodeId>,
    pibt: Pibt<'a>,
    dist: &'a Dist<'a>,
    goals: &'a [VertexId],
    init: NodeId,
    goal: NodeId,
    /// The goal's cost when [`Search::take_improvement`] last reported it.
    reported: u64,
    rng: Rng,
    byte_limit: usize,
    to: Vec<VertexId>,
    /// PIBT runs per successor, the best (edge cost plus heuristic) taken, as lacam3 does.
    samples: usize,
    best_to: Vec<VertexId>,
    pub iterations: u64,
}

impl<'a> Search<'a> {
    pub fn new(
        pibt: Pibt<'a>,
        starts: &[VertexId],
        goals: &'a [VertexId],
        seed: u64,
        byte_limit: usize,
        samples: usize,
    ) -> Search<'a> {
        let dist = pibt.dist;
        let mut store = Store::new(starts.len());
        let priorities: Box<[f32]> =
            starts.iter().enumerate().map(|(i, &v)| dist.get(i, v) as f32 / 10_000.0).collect();
        let h = h_of(dist, starts);
        let init = store.add(starts, NO_NODE, 0, h, priorities);
        Search {
            store,
            open: vec![init],
            pibt,
            dist,
            goals,
            init,
            goal: NO_NODE,
            reported: u64::MAX,
            rng: Rng::new(seed.wrapping_mul(31).wrapping_add(17)),
            byte_limit,
            to: vec![NONE; starts.len()],
            samples: samples.max(1),
            best_to: vec![NONE; starts.len()],
            iterations: 0,
        }
    }

    /// The bytes the node store and the distance tables hold.
    pub fn bytes(&self) -> usize {
        self.store.bytes().saturating_add(self.dist.bytes() as usize)
    }

    /// The best goal node's cost (LaCAM's edge cost), if a plan was found.
    pub fn goal_cost(&self) -> Option<u64> {
        (self.goal != NO_NODE).then(|| self.store.node(self.goal).g)
    }

    /// The configurations of the best plan, start to goal, when it improved since last asked.
    pub fn take_improvement(&mut self) -> Option<Vec<Vec<VertexId>>> {
        let g = self.goal_cost()?;
        if g >= self.reported {
            return None;
        }
        self.reported = g;
        let mut configs = Vec::new();
        let mut id = self.goal;
        while id != NO_NODE {
            configs.push(self.store.config(id).to_vec());
            id = self.store.node(id).parent;
        }
        configs.reverse();
        Some(configs)
    }

    /// One iteration: take a node, generate one successor configuration, file it.
    pub fn step(&mut self) -> Step {
        let Some(&top) = self.open.last() else {
            return Step::Exhausted;
        };
        self.iterations += 1;
        let mut at = self.open.len() - 1;
        if self.goal != NO_NODE && self.rng.unit() < RANDOM_RESUME_PROB {
            at = self.rng.below(self.open.len());
        }
        let h_id = if at == self.open.len() - 1 { top } else { self.open[at] };
        if self.goal != NO_NODE && self.store.node(h_id).f() >= self.store.node(self.goal).f() {
            self.open.remove(at);
            return Step::Searching;
        }
        if self.goal == NO_NODE && self.store.config(h_id) == self.goals {
            self.goal = h_id;
            return Step::Searching;
        }
        let semantics = self.pibt.semantics;
        let graph = self.pibt.graph;
        let config = self.store.config(h_id).to_vec();
        let rng = &mut self.rng;
        let occupied = |u: VertexId| config.contains(&u);
        let low = self.store.next_low(h_id, |i| {
            let v = config[i as usize];
            let mut c: Vec<VertexId> = graph.successors(v).to_vec();
            if semantics == Semantics::M2u {
                c.retain(|&u| !occupied(u));
            }
            c.push(v);
            rng.shuffle(&mut c);
            c
        });
        let Some(low) = low else {
            self.open.remove(at);
            return Step::Searching;
        };
        let order = self.store.node(h_id).order.clone();
        let mut best_f = u64::MAX;
        for _ in 0..self.samples {
            self.to.fill(NONE);
            for (&i, &u) in low.who.iter().zip(&low.at) {
                self.to[i as usize] = u;
            }
            if !self.pibt.next_config(&config, &mut self.to, &order) {
                if self.pibt.stopped {
                    return Step::Stopped;
                }
                continue;
            }
            if self.samples == 1 {
                best_f = 0;
                break;
            }
            let f = self.edge_cost(&config, &self.to) + h_of(self.dist, &self.to);
            if f < best_f {
                best_f = f;
                std::mem::swap(&mut self.best_to, &mut self.to);
            }
        }
        if best_f == u64::MAX {
            return Step::Searching;
        }
        if self.samples > 1 {
            std::mem::swap(&mut self.best_to, &mut self.to);
        }
        if let Some(known) = self.store.find(&self.to) {
            self.rewire(h_id, known);
            let next = if self.rng.unit() >= RESTART_PROB { known } else { self.init };
            self.open.push(next);
            return Step::Searching;
        }
        if self.bytes() >= self.byte_limit {
            return Step::Full;
        }
        let to = std::mem::take(&mut self.to);
        let id = self.add_child(h_id, &config, &to);
        self.to = to;
        self.open.push(id);
        Step::Searching
    }

    /// Files configuration `to`, new, as a successor of node `parent` (configuration `from`).
    fn add_child(&mut self, parent: NodeId, from: &[VertexId], to: &[VertexId]) -> NodeId {
        let g = self.store.node(parent).g + self.edge_cost(from, to);
        let p = &self.store.node(parent).priorities;
        let priorities: Box<[f32]> = to
            .iter()
            .enumerate()
            .map(|(i, &v)| if v != self.goals[i] { p[i] + 1.0 } else { p[i] - p[i].floor() })
            .collect();
        let h = h_of(self.dist, to);
        self.store.add(to, parent, g, h, priorities)
    }

    /// Enters a plan found elsewhere (the refinement's; `paths` from the search's start to its
    /// goal) into the configuration graph, as lacam3 does with its refiners' plans: its
    /// configurations join the search, known ones rewired, so that LaCAM* can combine parts of
    /// it with its own. Stops when the node store is at its budget.
    pub fn insert_plan(&mut self, paths: &[Vec<VertexId>]) {
        let makespan = paths.iter().map(Vec::len).max().unwrap_or(1);
        let mut from = self.init;
        let mut config: Vec<VertexId> = paths.iter().map(|p| p[0]).collect();
        for t in 1..makespan {
            let prev = std::mem::replace(&mut config, paths.iter().map(|p| p[t.min(p.len() - 1)]).collect());
            let next = match self.store.find(&config) {
                Some(known) => {
                    self.rewire(from, known);
                    known
                }
                None => {
                    if self.bytes() >= self.byte_limit {
                        return;
                    }
                    let id = self.add_child(from, &prev, &config);
                    self.open.push(id);
                    id
                }
            };
            from = next;
        }
    }

    /// LaCAM's edge cost: the agents not resting on their goal in both configurations.
    fn edge_cost(&self, a: &[VertexId], b: &[VertexId]) -> u64 {
        a.iter().zip(b).zip(self.goals).filter(|((&x, &y), &g)| x != g || y != g).count() as u64
    }

    /// Records `from -> to` in the configuration graph and lowers costs through it (a
    /// breadth-first Dijkstra update; edge costs are small integers and updates rare).
    fn rewire(&mut self, from: NodeId, to: NodeId) {
        self.store.link(from, to);
        let mut queue = VecDeque::from([from]);
        while let Some(a) = queue.pop_front() {
            let ga = self.store.node(a).g;
            for k in 0..self.store.node(a).neighbours.len() {
                let b = self.store.node(a).neighbours[k];
                let g = ga + self.edge_cost(self.store.config(a), self.store.config(b));
                if g < self.store.node(b).g {
                    let nb = self.store.node_mut(b);
                    nb.g = g;
                    nb.parent = a;
                    queue.push_back(b);
                    if self.goal != NO_NODE && self.store.node(b).f() < self.store.node(self.goal).f() {
                        self.open.push(b);
                    }
                }
            }
        }
    }
}

/// The sum of the agents' distances to their goals.
fn h_of(dist: &Dist<'_>, c: &[VertexId]) -> u64 {
    c.iter().enumerate().map(|(i, &v)| dist.get(i, v) as u64).sum()
}
