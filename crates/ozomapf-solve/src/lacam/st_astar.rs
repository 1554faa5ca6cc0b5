//! The refinement's single-agent planner: space-time A* from the agent's start to its goal
//! around the other agents' paths ([`Reservations`]), under either semantics, with the exact
//! distance to the goal as heuristic and an upper bound on the arrival time. The agent must
//! arrive for good: it may end at its goal only from a time when nobody else is on it again.

use super::reservation::{Reservations, NOBODY};
use super::Dist;
use crate::hashing::FxHashSet;
use crate::state_graph::StateGraph;
use ozomapf_core::{Semantics, VertexId};
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::time::Instant;

#[derive(Default)]
pub struct SpaceTimeAstar {
    /// (vertex, time, parent index) of every node generated.
    nodes: Vec<(VertexId, u32, u32)>,
    /// (f, nearer the goal first, later time first, node index).
    open: BinaryHeap<(Reverse<u32>, Reverse<u32>, u32, u32)>,
    seen: FxHashSet<u64>,
    pub expanded: u64,
    pub calls: u64,
}

/// What to plan.
pub struct Query<'q> {
    pub agent: usize,
    pub start: VertexId,
    pub goal: VertexId,
    /// The latest arrival accepted.
    pub max_arrival: u32,
    /// Give up after this many expansions (a path boxed in by others' waits is not worth it).
    pub max_expansions: u64,
    pub semantics: Semantics,
    pub deadline: Option<Instant>,
    pub graph: &'q StateGraph,
    pub dist: &'q Dist<'q>,
}

/// May an agent step from `v` at `t` to `u` at `t + 1` (`u == v`: wait) among `res`?
#[inline]
pub fn may_step(res: &Reservations, semantics: Semantics, v: VertexId, u: VertexId, t: u32) -> bool {
    if res.at(u, t + 1) != NOBODY {
        return false;
    }
    match semantics {
        Semantics::Standard => {
            let a = res.at(u, t);
            u == v || a == NOBODY || res.at(v, t + 1) != a
        }
        Semantics::M2u => res.at(v, t + 1) == NOBODY && (u == v || res.at(u, t) == NOBODY),
    }
}

impl SpaceTimeAstar {
    /// A path (vertex at t = 0 ..= arrival) arriving by `q.max_arrival`, or `None`.
    pub fn search(&mut self, q: &Query<'_>, res: &Reservations) -> Option<Vec<VertexId>> {
        self.calls += 1;
        self.nodes.clear();
        self.open.clear();
        self.seen.clear();
        let free_from = res.free_from(q.goal);
        let h0 = q.dist.get(q.agent, q.start);
        if h0 > q.max_arrival || free_from > q.max_arrival {
            return None;
        }
        self.nodes.push((q.start, 0, u32::MAX));
        self.seen.insert((q.start as u64) << 32);
        self.open.push((Reverse(h0.max(free_from)), Reverse(h0), 0, 0));
        let budget_end = self.expanded + q.max_expansions;
        while let Some((.., id)) = self.open.pop() {
            let (v, t, _) = self.nodes[id as usize];
            if v == q.goal && t >= free_from {
                return Some(self.path(id));
            }
            self.expanded += 1;
            if self.expanded >= budget_end
                || (self.expanded.is_multiple_of(1024) && q.deadline.is_some_and(|d| Instant::now() >= d))
            {
                return None;
            }
            let succ = q.graph.successors(v);
            let hv = q.dist.get(q.agent, v);
            for u in succ.iter().copied().chain(std::iter::once(v)) {
                let t1 = t + 1;
                let h = q.dist.next_to(q.agent, v, hv, u);
                // No arrival before the goal is free for good: with this bound, states
                // nearer the goal are tried first instead of every state of lower t + h.
                let f = (t1 + h).max(free_from);
                if f > q.max_arrival || !may_step(res, q.semantics, v, u, t) {
                    continue;
                }
                if !self.seen.insert((u as u64) << 32 | t1 as u64) {
                    continue;
                }
                self.nodes.push((u, t1, id));
                self.open.push((Reverse(f), Reverse(h), t1, self.nodes.len() as u32 - 1));
            }
        }
        None
    }

    fn path(&self, mut id: u32) -> Vec<VertexId> {
        let mut p = Vec::new();
        while id != u32::MAX {
            let (v, _, parent) = self.nodes[id as usize];
            p.push(v);
            id = parent;
        }
        p.reverse();
        p
    }
}
