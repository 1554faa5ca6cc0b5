//! Multi-valued decision diagrams (Sharon et al. 2013, "The increasing cost tree search for
//! optimal multi-agent pathfinding", AIJ 195): for one agent, a cost c and its constraints, the
//! states that some path of cost exactly c satisfying the constraints visits at each time.
//!
//! ICBS (Boyarski et al. 2015, "ICBS: Improved Conflict-Based Search Algorithm for Multi-Agent
//! Pathfinding", IJCAI) uses them to classify conflicts: a constraint on an agent raises its cost
//! exactly when every optimal path of the agent is at the constrained vertex (or takes the
//! constrained edge) at that time. Constraints are on vertices while the MDD is over the motion
//! model's states ([`StateGraph`]; with rotations a state is a (vertex, heading)), so the test is
//! on the projection: a level is a *singleton* when all its states stand on one vertex (on the
//! plain grid, when it has width one). This keeps the classification exact with several states
//! per vertex: a vertex constraint at t removes every optimal path exactly when every state of
//! level t stands on the constrained vertex, and an edge constraint when the levels t - 1 and t
//! stand on its two ends. Several start states (free start headings) make level 0 hold all the
//! start states from which the cost is reached.
//!
//! Only what the classification needs is kept once the MDD is built: per level, the one vertex
//! of a singleton level (a few bytes per level, and one allocation per MDD, so that the many
//! MDDs of a large constraint tree are cheap to hold and to free).

use crate::constraints::ConstraintTable;
use crate::state_graph::{StateGraph, StateId};
use ozomapf_core::VertexId;

const NOT_SINGLE: VertexId = VertexId::MAX;

/// An MDD, as much of it as ICBS needs: `single[t]` is the one vertex all states of level t
/// stand on (`NOT_SINGLE`: several). After the last level the agent rests at its goal.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mdd {
    single: Vec<VertexId>,
}

impl Mdd {
    /// Builds the MDD of all paths from one of `starts` to `goal` of cost `cost` (last arrival at
    /// the goal at `cost`) satisfying `constraints`, with `h` the distances to the goal. `cost`
    /// must be the agent's optimal cost under the constraints (so the goal is free after `cost`).
    /// `mark` is scratch space of one entry per state, all `u32::MAX`, left so.
    #[allow(clippy::too_many_arguments)]
    pub fn build(
        graph: &StateGraph,
        starts: &[StateId],
        goal: VertexId,
        h: &[u32],
        constraints: &ConstraintTable,
        cost: u32,
        mark: &mut [u32],
    ) -> Mdd {
        let mut levels: Vec<Vec<StateId>> = Vec::with_capacity(cost as usize + 1);
        let mut first: Vec<StateId> = starts
            .iter()
            .copied()
            .filter(|&s| h[s as usize] <= cost && !constraints.vertex_forbidden(graph.vertex_of(s), 0))
            .collect();
        first.sort_unstable();
        first.dedup();
        levels.push(first);
        // Forward: every state reachable at t from which the goal can still be reached by `cost`.
        for t in 1..=cost {
            let mut next = Vec::new();
            for &a in &levels[t as usize - 1] {
                let u = graph.vertex_of(a);
                let succ = graph.successors(a);
                for k in 0..=succ.len() {
                    let b = if k == succ.len() { a } else { succ[k] };
                    if h[b as usize] == u32::MAX || t + h[b as usize] > cost || mark[b as usize] == t {
                        continue;
                    }
                    if constraints.move_forbidden(u, graph.vertex_of(b), t) {
                        continue;
                    }
                    mark[b as usize] = t;
                    next.push(b);
                }
            }
            for &b in &next {
                mark[b as usize] = u32::MAX;
            }
            next.sort_unstable();
            levels.push(next);
        }
        // Backward: keep only states with a kept successor.
        for t in (0..cost).rev() {
            let (lo, hi) = levels.split_at_mut(t as usize + 1);
            let here = &mut lo[t as usize];
            let next = &hi[0];
            for &b in next {
                mark[b as usize] = t;
            }
            here.retain(|&a| {
                let u = graph.vertex_of(a);
                let succ = graph.successors(a);
                (0..=succ.len()).any(|k| {
                    let b = if k == succ.len() { a } else { succ[k] };
                    mark[b as usize] == t && !constraints.move_forbidden(u, graph.vertex_of(b), t + 1)
                })
            });
            for &b in next {
                mark[b as usize] = u32::MAX;
            }
        }
        debug_assert!(levels[cost as usize].iter().all(|&s| graph.vertex_of(s) == goal));
        let single = levels
            .iter()
            .map(|l| match l.split_first() {
                Some((&s, rest)) if rest.iter().all(|&r| graph.vertex_of(r) == graph.vertex_of(s)) => {
                    graph.vertex_of(s)
                }
                _ => NOT_SINGLE,
            })
            .collect();
        Mdd { single }
    }

    /// The only vertex the agent can be at at time `t` when all states of level t stand on one
    /// vertex (after the last level the agent is at its goal), else `None`.
    #[inline]
    pub fn singleton(&self, t: u32) -> Option<VertexId> {
        let v = self.single[(t as usize).min(self.single.len() - 1)];
        (v != NOT_SINGLE).then_some(v)
    }

    /// An estimate of the heap memory the MDD holds, bytes.
    pub fn heap_bytes(&self) -> u64 {
        4 * self.single.capacity() as u64
    }

    /// Number of levels (cost + 1).
    pub fn len(&self) -> usize {
        self.single.len()
    }

    pub fn is_empty(&self) -> bool {
        self.single.is_empty()
    }
}
