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
//!
//! Memory in proportion to the work: while all agents' tables together would hold at most
//! [`DENSE_CELLS`] entries, each table is two dense arrays over the states (one load per look-up);
//! beyond that (thousands of agents on a large map, where dense tables alone would take gigabytes
//! before the first search step) each table starts as a hash map of the states it has touched and
//! turns dense once it holds a sixteenth of the states. The answers are the same either way.

use crate::hashing::FxHashMap;
use crate::state_graph::{StateGraph, StateId};
use ozomapf_core::VertexId;
use std::cell::RefCell;

/// The most table entries (agents x states) the tables are dense for from the start: 2^26 cells,
/// 512 MiB of two `u32` arrays.
pub const DENSE_CELLS: u64 = 1 << 26;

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
        let dense = goals.len() as u64 * graph.num_states() as u64 <= DENSE_CELLS;
        let to_goal =
            goals.iter().zip(guides).map(|(&g, &s)| RefCell::new(ToGoal::with_store(graph, g, s, dense))).collect();
        Heuristics { to_goal }
    }

    /// The heap memory the tables hold now, bytes (an estimate from their sizes; for the solvers'
    /// memory budget).
    pub fn heap_bytes(&self) -> u64 {
        self.to_goal.iter().map(|t| t.borrow().heap_bytes()).sum()
    }

    /// A search's memory budget check: whether `tree_bytes` and these tables' bytes as last
    /// measured into `measured` (`refresh` measures them again, an O(agents) walk) reach
    /// `limit`; never with no limit.
    pub fn budget_spent(&self, limit: Option<u64>, tree_bytes: u64, measured: &mut u64, refresh: bool) -> bool {
        let Some(limit) = limit else { return false };
        if refresh {
            *measured = self.heap_bytes();
        }
        tree_bytes + *measured >= limit
    }

    /// Agent `agent`'s distances to its goal (borrow it mutably to ask: asking may extend it).
    pub fn to_goal(&self, agent: usize) -> &RefCell<ToGoal> {
        &self.to_goal[agent]
    }
}

/// Per state, the exact distance once closed and the best distance found so far (`u32::MAX`:
/// none yet).
#[derive(Clone, Debug)]
enum Store {
    Dense { dist: Vec<u32>, g: Vec<u32> },
    Sparse(FxHashMap<StateId, (u32, u32)>),
}

impl Store {
    #[inline]
    fn dist(&self, s: StateId) -> u32 {
        match self {
            Store::Dense { dist, .. } => dist[s as usize],
            Store::Sparse(m) => m.get(&s).map_or(u32::MAX, |e| e.0),
        }
    }

    #[inline]
    fn g(&self, s: StateId) -> u32 {
        match self {
            Store::Dense { g, .. } => g[s as usize],
            Store::Sparse(m) => m.get(&s).map_or(u32::MAX, |e| e.1),
        }
    }

    fn set_dist(&mut self, s: StateId, d: u32) {
        match self {
            Store::Dense { dist, .. } => dist[s as usize] = d,
            Store::Sparse(m) => m.entry(s).or_insert((u32::MAX, u32::MAX)).0 = d,
        }
    }

    /// Sets the best distance found so far; a sparse store that has grown past a sixteenth of the
    /// `n` states turns dense.
    fn set_g(&mut self, s: StateId, g_new: u32, n: usize) {
        match self {
            Store::Dense { g, .. } => g[s as usize] = g_new,
            Store::Sparse(m) => {
                m.entry(s).or_insert((u32::MAX, u32::MAX)).1 = g_new;
                if m.len() > n / 16 {
                    let (mut dist, mut g) = (vec![u32::MAX; n], vec![u32::MAX; n]);
                    for (&k, &(d, gk)) in m.iter() {
                        dist[k as usize] = d;
                        g[k as usize] = gk;
                    }
                    *self = Store::Dense { dist, g };
                }
            }
        }
    }

    fn heap_bytes(&self) -> u64 {
        match self {
            Store::Dense { dist, g } => 4 * (dist.capacity() + g.capacity()) as u64,
            // A hash map entry: key, value and a control byte, at a load of up to 7/8.
            Store::Sparse(m) => (m.capacity() as u64) * 13,
        }
    }
}

/// One agent's distances to its goal, found as asked for.
#[derive(Clone, Debug)]
pub struct ToGoal {
    /// Exact distance of every closed state (`u32::MAX`: not closed yet, or unreachable once
    /// `exhausted`), and the best distance found so far (open states).
    store: Store,
    /// The number of states of the graph.
    n: usize,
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
        ToGoal::with_store(graph, goal, guide, true)
    }

    /// A table with dense arrays (`dense`) or a hash map that turns dense as it grows.
    fn with_store(graph: &StateGraph, goal: VertexId, guide: VertexId, dense: bool) -> ToGoal {
        let n = graph.num_states();
        let f = graph.manhattan(goal, guide);
        let store = if dense {
            Store::Dense { dist: vec![u32::MAX; n], g: vec![u32::MAX; n] }
        } else {
            Store::Sparse(FxHashMap::default())
        };
        let mut t = ToGoal {
            store,
            n,
            // Room for a small map's search, so that it does not grow them step by step.
            open: std::array::from_fn(|_| Vec::with_capacity(32)),
            f,
            guide,
            exhausted: false,
        };
        for i in 0..graph.states_per_vertex() {
            let s = graph.state(goal, i);
            t.store.set_g(s, 0, n);
            t.open[f as usize % 4].push((s, 0));
        }
        t
    }

    /// The heap memory this table holds, bytes (an estimate).
    pub fn heap_bytes(&self) -> u64 {
        self.store.heap_bytes() + self.open.iter().map(|o| 8 * o.capacity() as u64).sum::<u64>()
    }

    /// The distance (steps) from state `s` to the goal, `u32::MAX` if it cannot reach it.
    #[inline]
    pub fn get(&mut self, graph: &StateGraph, s: StateId) -> u32 {
        let d = self.store.dist(s);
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
            if self.store.dist(u) != u32::MAX || g > self.store.g(u) {
                continue; // closed before, or a stale entry
            }
            self.store.set_dist(u, g);
            for &p in graph.predecessors(u) {
                if self.store.dist(p) == u32::MAX && g + 1 < self.store.g(p) {
                    self.store.set_g(p, g + 1, self.n);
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
        if let Store::Dense { g, .. } = &mut self.store {
            *g = Vec::new();
        }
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
            // Dense from the start (cases 0 and 1 of every 4), or sparse, turning dense as it grows.
            let mut t = ToGoal::with_store(&graph, goal, guide, case % 4 < 2);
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
