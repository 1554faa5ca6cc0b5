//! Low-level heuristics: per agent, the true shortest distance from a state of the motion model
//! ([`StateGraph`]) to its goal vertex in any of the goal's states, ignoring other agents (a
//! perfect single-agent heuristic, reused by every low-level search and MDD construction of the
//! agent). On the plain grid a state is a vertex and this is the grid distance; with rotations
//! it counts the turns too.
//!
//! The distances are found as they are asked for, by a Reverse Resumable A* (Silver 2005,
//! "Cooperative Pathfinding", AIIDE): an A* backwards from the goal towards the agent's start,
//! guided by the Manhattan distance to the start, and resumed whenever a state it has not closed
//! yet is asked for. The Manhattan distance is a consistent heuristic for the reverse search
//! (each step moves to a grid neighbour or stays on a tile), so every state it closes has its
//! exact distance, whatever order the questions come in. A search asks mostly about states near
//! the agent's shortest paths, so a solve with a few agents on a large map closes a small part of
//! it, where a breadth-first search per agent would sweep the whole map (most of the solve time
//! of easy instances; the answers are the same, the tests check them against breadth-first
//! search).

use crate::state_graph::{StateGraph, StateId};
use ozomapf_core::VertexId;
use std::cell::RefCell;

/// Per-agent distance-to-goal tables.
#[derive(Clone, Debug)]
pub struct Heuristics {
    to_goal: Vec<RefCell<ToGoal>>,
}

impl Heuristics {
    /// The tables of agents with these goals, each search guided towards the agent's start
    /// vertex (`guides[i]`; any vertex is correct, the start is fastest).
    pub fn new(graph: &StateGraph, goals: &[VertexId], guides: &[VertexId]) -> Heuristics {
        assert_eq!(goals.len(), guides.len(), "one guide per goal");
        let to_goal = goals.iter().zip(guides).map(|(&g, &s)| RefCell::new(ToGoal::new(graph, g, s))).collect();
        Heuristics { to_goal }
    }

    /// Agent `agent`'s distances to its goal (borrow it mutably to ask: asking may extend it).
    pub fn to_goal(&self, agent: usize) -> &RefCell<ToGoal> {
        &self.to_goal[agent]
    }
}

/// One agent's distances to its goal, found as asked for.
#[derive(Clone, Debug)]
pub struct ToGoal {
    /// Exact distance of every closed state (`u32::MAX`: not closed yet, or unreachable once
    /// `exhausted`).
    dist: Vec<u32>,
    /// Best distance found so far (open states).
    g: Vec<u32>,
    /// OPEN of the reverse search as a bucket queue: `open[f % 4]` holds the (state, g) of f,
    /// taken last in first out (deeper first on ties). f is the least f in OPEN: the heuristic
    /// is consistent and changes by at most one per unit step, so a state found from one of f
    /// has f, f + 1 or f + 2, and four buckets in a ring hold all of OPEN.
    open: [Vec<(StateId, u32)>; 4],
    f: u32,
    guide: VertexId,
    /// OPEN ran empty: every state not closed cannot reach the goal.
    exhausted: bool,
}

impl ToGoal {
    pub fn new(graph: &StateGraph, goal: VertexId, guide: VertexId) -> ToGoal {
        let n = graph.num_states();
        let f = graph.manhattan(goal, guide);
        let mut t = ToGoal {
            dist: vec![u32::MAX; n],
            g: vec![u32::MAX; n],
            // Room for a small map's search, so that it does not grow them step by step.
            open: std::array::from_fn(|_| Vec::with_capacity(32)),
            f,
            guide,
            exhausted: false,
        };
        for i in 0..graph.states_per_vertex() {
            let s = graph.state(goal, i);
            t.g[s as usize] = 0;
            t.open[f as usize % 4].push((s, 0));
        }
        t
    }

    /// The distance (steps) from state `s` to the goal, `u32::MAX` if it cannot reach it.
    #[inline]
    pub fn get(&mut self, graph: &StateGraph, s: StateId) -> u32 {
        let d = self.dist[s as usize];
        if d != u32::MAX || self.exhausted {
            return d;
        }
        self.resume(graph, s)
    }

    /// Runs the reverse search on until it closes `s` (or runs out).
    #[cold]
    fn resume(&mut self, graph: &StateGraph, s: StateId) -> u32 {
        loop {
            let Some((u, g)) = self.open[self.f as usize % 4].pop() else {
                if self.open.iter().all(Vec::is_empty) {
                    break;
                }
                self.f += 1;
                continue;
            };
            if self.dist[u as usize] != u32::MAX || g > self.g[u as usize] {
                continue; // closed before, or a stale entry
            }
            self.dist[u as usize] = g;
            for &p in graph.predecessors(u) {
                if self.dist[p as usize] == u32::MAX && g + 1 < self.g[p as usize] {
                    self.g[p as usize] = g + 1;
                    let f = g + 1 + graph.manhattan(graph.vertex_of(p), self.guide);
                    debug_assert!((self.f..=self.f + 2).contains(&f), "f {f} from {}", self.f);
                    self.open[f as usize % 4].push((p, g + 1));
                }
            }
            if u == s {
                return g;
            }
        }
        self.exhausted = true;
        self.open = Default::default();
        self.g = Vec::new();
        u32::MAX
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::states::rotation_states;
    use ozomapf_core::{Cell, Grid};
    use proptest::prelude::Rng;
    use proptest::test_runner::{RngAlgorithm, TestRng};

    /// Whatever the guide and the order of the questions, the answers are the breadth-first
    /// distances (on the plain grid and on the rotation states, with walls and blocked tiles).
    #[test]
    fn answers_are_the_breadth_first_distances_in_any_order() {
        let mut source = TestRng::deterministic_rng(RngAlgorithm::ChaCha);
        let mut rng = |n: u64| source.next_u64() % n;
        for case in 0..60 {
            let (w, h) = (1 + rng(9) as u32, 1 + rng(7) as u32);
            let mut grid = Grid::open(w, h);
            for _ in 0..rng((w * h) as u64 / 3 + 1) {
                grid.set_blocked(Cell::new(rng(w as u64) as i32, rng(h as u64) as i32), true);
            }
            for _ in 0..rng(4) {
                let a = Cell::new(rng(w as u64) as i32, rng(h as u64) as i32);
                grid.add_wall(a, Cell::new(a.x + 1, a.y));
            }
            let graph = if case % 2 == 0 { StateGraph::grid(&grid) } else { rotation_states(&grid) };
            let n = grid.num_tiles() as u64;
            let (goal, guide) = (rng(n) as VertexId, rng(n) as VertexId);
            let want = graph.distances_to(goal);
            let mut t = ToGoal::new(&graph, goal, guide);
            let mut order: Vec<StateId> = (0..graph.num_states() as StateId).collect();
            for i in (1..order.len()).rev() {
                order.swap(i, rng(i as u64 + 1) as usize);
            }
            for &s in &order {
                assert_eq!(t.get(&graph, s), want[s as usize], "case {case}: state {s}, goal {goal}, guide {guide}");
            }
        }
    }
}
