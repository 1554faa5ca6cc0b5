//! The low level of CBS: space-time A* for one agent under its constraints, over the states of
//! the motion model ([`StateGraph`]; on the plain grid a state is a vertex).
//!
//! Nodes are (state, time); every step (a move to a successor state, or a wait) costs 1, so
//! g = t. Constraints and the conflict-avoidance table are on vertices: each step is checked on
//! the vertices of its two states (a step that stays on one vertex, such as a turn on the spot,
//! counts as a wait). The search may start in any of several states at t = 0 (free start
//! headings: each agent starts in whichever gives the cheapest path). The heuristic is
//! `max(dist(s, goal), goal_free_from - t)`: the exact distance from the state to the goal
//! vertex, and the earliest time at which the agent may stop at its goal (one more than the
//! latest vertex constraint on it); both are lower bounds on the remaining cost and their
//! maximum is consistent. The goal test respects constraints on the goal at later times: the
//! agent may stop at its goal at `t` only if no constraint forbids it being there at any time
//! from `t` on, and only on a fresh arrival (not after waiting or turning there): a state at the goal
//! reached from the goal vertex is kept apart (its own key per goal state in the visited table),
//! so that a `FinishAfter` constraint of target reasoning cannot be met by an agent that sat on
//! its goal since before the constrained time.
//!
//! Beyond time `cap = max(latest constraint, CAT horizon) + 1` nothing depends on time any more,
//! so nodes (s, t >= cap) are merged into (s, cap): the search space is finite and a search for
//! an agent that cannot reach its goal under its constraints ends with [`Search::NoPath`].
//!
//! OPEN is ordered by f, then by the number of conflicts with the other agents' paths (the
//! conflict-avoidance table), then by h (preferring deeper nodes), then by creation order.

use crate::avoidance::AvoidanceTable;
use crate::constraints::ConstraintTable;
use crate::heuristics::ToGoal;
use crate::state_graph::{StateGraph, StateId};
use crate::visited::VisitedMap;
use ozomapf_core::VertexId;
use std::cell::RefCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::time::Instant;

/// How often (in expansions) the deadline is checked.
const DEADLINE_CHECK_EVERY: u64 = 256;

/// The result of one low-level search.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Search {
    /// A shortest path of states under the constraints, from a start state (t = 0) to the goal,
    /// ending at the agent's last arrival at the goal vertex.
    Found(Vec<StateId>),
    /// No path satisfies the constraints.
    NoPath,
    /// The deadline passed.
    Timeout,
}

/// One agent's search problem.
pub struct Query<'a> {
    /// The states the agent may start in (one, or several when its start heading is free).
    pub starts: &'a [StateId],
    pub goal: VertexId,
    /// Distances from each state to the goal (from [`crate::heuristics::Heuristics`]).
    pub h: &'a RefCell<ToGoal>,
    pub constraints: &'a ConstraintTable,
    pub cat: Option<&'a AvoidanceTable>,
    pub deadline: Option<Instant>,
}

#[derive(Copy, Clone, Debug)]
struct Node {
    s: StateId,
    t: u32,
    conflicts: u32,
    parent: u32,
    /// At the goal, reached by waiting there: not a fresh arrival, so not a possible last arrival
    /// (a `FinishAfter` constraint needs the last arrival at or after `goal_free_from`).
    held: bool,
}

/// An OPEN entry: (f, conflicts, h, node index) packed into one integer, most significant
/// first, so that ordering entries is one integer comparison.
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
struct OpenItem(u128);

impl OpenItem {
    #[inline]
    fn new(f: u32, conflicts: u32, h: u32, idx: u32) -> OpenItem {
        OpenItem((f as u128) << 96 | (conflicts as u128) << 64 | (h as u128) << 32 | idx as u128)
    }

    #[inline]
    fn idx(self) -> u32 {
        self.0 as u32
    }
}

const NO_PARENT: u32 = u32::MAX;

/// Space-time A* with buffers reused between searches.
#[derive(Default)]
pub struct LowLevel {
    nodes: Vec<Node>,
    /// A min-heap (`Reverse`): the least (f, conflicts, h, index) first.
    open: BinaryHeap<Reverse<OpenItem>>,
    /// min(t, cap) * (num_states + states_per_vertex) + s (or, for a held goal state, num_states +
    /// its index at the goal) -> index of the best node for that state.
    best: VisitedMap,
    /// Expansions over all searches.
    pub expanded: u64,
    /// Searches run.
    pub calls: u64,
}

impl LowLevel {
    pub fn new() -> LowLevel {
        LowLevel::default()
    }

    /// Finds a shortest path for `q` on `graph`.
    pub fn search(&mut self, graph: &StateGraph, q: &Query<'_>) -> Search {
        self.calls += 1;
        self.nodes.clear();
        self.open.clear();
        let ct = q.constraints;
        if ct.goal_blocked() {
            return Search::NoPath;
        }
        let cap = ct.max_time().max(q.cat.map_or(0, |c| c.horizon())) + 1;
        let n = graph.num_states();
        // Extra slots per time step: the goal's states reached from the goal (`Node::held`).
        let width = n + graph.states_per_vertex() as usize;
        self.best.clear();
        let key = |s: StateId, t: u32, held: bool| {
            t.min(cap) as u64 * width as u64 + if held { (n + graph.index_of(s) as usize) as u64 } else { s as u64 }
        };
        let goal_free = ct.goal_free_from();
        let mut h = q.h.borrow_mut();

        for &s in q.starts {
            let hs = h.get(graph, s);
            if hs == u32::MAX || ct.vertex_forbidden(graph.vertex_of(s), 0) {
                continue;
            }
            let k = key(s, 0, false);
            if self.best.get(k).is_some() {
                continue; // listed twice
            }
            let idx = self.nodes.len() as u32;
            self.nodes.push(Node { s, t: 0, conflicts: 0, parent: NO_PARENT, held: false });
            self.best.insert(k, idx);
            let f = hs.max(goal_free);
            self.open.push(Reverse(OpenItem::new(f, 0, f, idx)));
        }
        let mut since_check = 0u64;
        while let Some(Reverse(item)) = self.open.pop() {
            let item_idx = item.idx();
            let node = self.nodes[item_idx as usize];
            let k = key(node.s, node.t, node.held);
            if self.best.get(k) != Some(item_idx) {
                continue; // superseded by a better node for the same state
            }
            let u = graph.vertex_of(node.s);
            if u == q.goal && node.t >= goal_free && !node.held {
                return Search::Found(self.path_to(item_idx));
            }
            self.expanded += 1;
            since_check += 1;
            if since_check >= DEADLINE_CHECK_EVERY {
                since_check = 0;
                if q.deadline.is_some_and(|d| Instant::now() >= d) {
                    return Search::Timeout;
                }
            }
            let t = node.t + 1;
            let succ = graph.successors(node.s);
            let into_u = q.cat.map(|c| c.arrivals(u, t));
            for k in 0..=succ.len() {
                let s = if k == succ.len() { node.s } else { succ[k] };
                let v = graph.vertex_of(s);
                let hs = h.get(graph, s);
                if hs == u32::MAX || ct.move_forbidden(u, v, t) {
                    continue;
                }
                let conflicts =
                    node.conflicts + q.cat.zip(into_u).map_or(0, |(c, a)| c.step_conflicts_with(a, u, v, t));
                let held = v == q.goal && u == q.goal;
                let k = key(s, t, held);
                let (old, entry) = self.best.entry(k);
                if let Some(o) = old {
                    let o = self.nodes[o as usize];
                    if (o.t, o.conflicts) <= (t, conflicts) {
                        continue;
                    }
                }
                let idx = self.nodes.len() as u32;
                self.nodes.push(Node { s, t, conflicts, parent: item_idx, held });
                self.best.set(entry, idx);
                let h = hs.max(goal_free.saturating_sub(t));
                self.open.push(Reverse(OpenItem::new(t + h, conflicts, h, idx)));
            }
        }
        Search::NoPath
    }

    fn path_to(&self, mut idx: u32) -> Vec<StateId> {
        let mut path = Vec::with_capacity(self.nodes[idx as usize].t as usize + 1);
        while idx != NO_PARENT {
            let n = self.nodes[idx as usize];
            path.push(n.s);
            idx = n.parent;
        }
        path.reverse();
        path
    }
}
