//! Multi-valued decision diagrams (Sharon et al. 2013, "The increasing cost tree search for
//! optimal multi-agent pathfinding", AIJ 195): for one agent, a cost c and its constraints, the
//! vertices that some path of cost exactly c satisfying the constraints visits at each time.
//!
//! ICBS (Boyarski et al. 2015, "ICBS: Improved Conflict-Based Search Algorithm for Multi-Agent
//! Pathfinding", IJCAI) uses them to classify conflicts: a constraint on an agent raises its cost
//! exactly when every optimal path of the agent is at the constrained vertex (or takes the
//! constrained edge) at that time, i.e. when the MDD has width one there.

use crate::constraints::ConstraintTable;
use crate::graph::Graph;
use ozomapf_core::VertexId;

/// The levels of an MDD: `levels[t]` lists the vertices at time t, sorted. After the last level
/// the agent rests at its goal.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mdd {
    levels: Vec<Vec<VertexId>>,
}

impl Mdd {
    /// Builds the MDD of all paths from `start` to `goal` of cost `cost` (last arrival at the goal
    /// at `cost`) satisfying `constraints`, with `h` the distances to the goal. `cost` must be
    /// the agent's optimal cost under the constraints (so the goal is free after `cost`).
    /// `mark` is scratch space of one entry per vertex, all `u32::MAX`, left so.
    pub fn build(
        graph: &Graph,
        start: VertexId,
        goal: VertexId,
        h: &[u32],
        constraints: &ConstraintTable,
        cost: u32,
        mark: &mut [u32],
    ) -> Mdd {
        let mut levels: Vec<Vec<VertexId>> = Vec::with_capacity(cost as usize + 1);
        levels.push(vec![start]);
        // Forward: every vertex reachable at t from which the goal can still be reached by `cost`.
        for t in 1..=cost {
            let mut next = Vec::new();
            for &u in &levels[t as usize - 1] {
                let nbrs = graph.neighbours(u);
                for k in 0..=nbrs.len() {
                    let v = if k == nbrs.len() { u } else { nbrs[k] };
                    if h[v as usize] == u32::MAX || t + h[v as usize] > cost || mark[v as usize] == t {
                        continue;
                    }
                    if constraints.move_forbidden(u, v, t) {
                        continue;
                    }
                    mark[v as usize] = t;
                    next.push(v);
                }
            }
            for &v in &next {
                mark[v as usize] = u32::MAX;
            }
            next.sort_unstable();
            levels.push(next);
        }
        // Backward: keep only vertices with a kept successor.
        for t in (0..cost).rev() {
            let (lo, hi) = levels.split_at_mut(t as usize + 1);
            let here = &mut lo[t as usize];
            let next = &hi[0];
            for &v in next {
                mark[v as usize] = t;
            }
            here.retain(|&u| {
                let nbrs = graph.neighbours(u);
                (0..=nbrs.len()).any(|k| {
                    let v = if k == nbrs.len() { u } else { nbrs[k] };
                    mark[v as usize] == t && !constraints.move_forbidden(u, v, t + 1)
                })
            });
            for &v in next {
                mark[v as usize] = u32::MAX;
            }
        }
        debug_assert_eq!(levels[cost as usize], vec![goal]);
        Mdd { levels }
    }

    /// The only vertex at time `t` when the MDD has width one there (after the last level the
    /// agent is at its goal), else `None`.
    pub fn singleton(&self, t: u32) -> Option<VertexId> {
        let level = &self.levels[(t as usize).min(self.levels.len() - 1)];
        (level.len() == 1).then(|| level[0])
    }

    /// The vertices of level `t` (`t` at most the MDD's cost), sorted.
    pub fn level(&self, t: u32) -> &[VertexId] {
        &self.levels[t as usize]
    }

    /// True when some path of the MDD is at `v` at time `t` (`t` at most the MDD's cost).
    pub fn contains(&self, t: u32, v: VertexId) -> bool {
        self.levels.get(t as usize).is_some_and(|l| l.binary_search(&v).is_ok())
    }

    /// An estimate of the heap memory the MDD holds, bytes.
    pub fn heap_bytes(&self) -> u64 {
        self.levels.iter().map(|l| 24 + 4 * l.capacity() as u64).sum()
    }

    /// Number of levels (cost + 1).
    pub fn len(&self) -> usize {
        self.levels.len()
    }

    pub fn is_empty(&self) -> bool {
        self.levels.is_empty()
    }
}
