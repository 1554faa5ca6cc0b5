//! The motion model the searches plan over: a directed graph of agent *states*, each standing on
//! one vertex (tile) of the grid. The plain grid has one state per vertex (state = vertex id);
//! rotation-aware planning ([`crate::rotation`]) has one state per (vertex, heading), numbered
//! `vertex * 4 + heading index`. Every action takes one time step; waiting in a state is always
//! possible and is not listed among the successors.
//!
//! CBS (Sharon et al. 2015) only needs the states' successors and the projection of a state to
//! its vertex: constraints, conflicts and the conflict-avoidance table are on vertices, exactly as
//! the validator checks plans, so the low level ([`crate::low_level`]) and the MDDs
//! ([`crate::mdd`]) check every step on the projection of its two states (a step between two
//! states of one vertex, such as a turn on the spot, is a wait for conflicts and constraints), and
//! the heuristics ([`crate::heuristics`]) are exact distances from each state to the goal vertex.
//! Reasoning that relies on the geometry of grid paths (rectangle reasoning, Li et al. 2019,
//! needs shortest paths to be Manhattan-optimal) asks [`StateGraph::is_grid`] first.

use crate::graph::Graph;
use ozomapf_core::{Grid, VertexId};
use std::collections::VecDeque;

/// An agent state: `vertex << shift | index` (see [`StateGraph::vertex_of`]).
pub type StateId = u32;

/// States with successor lists in one array (CSR), and their predecessors for backward searches.
#[derive(Clone, Debug)]
pub struct StateGraph {
    /// Each vertex has `1 << shift` states; state `s` stands on vertex `s >> shift`.
    shift: u32,
    num_vertices: usize,
    /// Vertex `v` is the tile `(v % width, v / width)` (for [`StateGraph::manhattan`]).
    width: u32,
    /// Successors of `s` are `succ[first[s]..first[s + 1]]`.
    first: Vec<u32>,
    succ: Vec<StateId>,
    /// Predecessors, likewise (`None`: the graph is symmetric, predecessors are the successors).
    pred: Option<(Vec<u32>, Vec<StateId>)>,
    plain_grid: bool,
}

fn csr(lists: impl Iterator<Item = Vec<StateId>>) -> (Vec<u32>, Vec<StateId>) {
    let mut first = vec![0];
    let mut flat = Vec::new();
    for l in lists {
        flat.extend(l);
        first.push(flat.len() as u32);
    }
    (first, flat)
}

impl StateGraph {
    /// The plain grid: one state per vertex, the vertex's neighbours as successors (in
    /// [`ozomapf_core::Dir::ALL`] order).
    pub fn grid(grid: &Grid) -> StateGraph {
        let (first, succ) = Graph::new(grid).into_csr();
        StateGraph {
            shift: 0,
            num_vertices: grid.num_tiles(),
            width: grid.width(),
            first,
            succ,
            pred: None,
            plain_grid: true,
        }
    }

    /// A graph of `num_vertices << shift` states with these successor lists (one per state, in
    /// state order), for other motion models on a grid `width` tiles wide: every step must go
    /// to a state of the same vertex or of a grid neighbour (see [`StateGraph::manhattan`]).
    pub fn from_successors(num_vertices: usize, width: u32, shift: u32, successors: Vec<Vec<StateId>>) -> StateGraph {
        let n = num_vertices << shift;
        assert_eq!(successors.len(), n, "one successor list per state");
        let mut preds: Vec<Vec<StateId>> = vec![Vec::new(); n];
        for (s, l) in successors.iter().enumerate() {
            for &t in l {
                preds[t as usize].push(s as StateId);
            }
        }
        let (first, succ) = csr(successors.into_iter());
        let pred = Some(csr(preds.into_iter()));
        StateGraph { shift, num_vertices, width, first, succ, pred, plain_grid: false }
    }

    /// The tile graph, when this is the plain grid (the same adjacency, copied).
    pub fn tile_graph(&self) -> Option<Graph> {
        self.plain_grid.then(|| Graph::from_csr(self.first.clone(), self.succ.clone()))
    }

    /// True for the plain grid (state = vertex, moves to the four neighbours): reasoning that
    /// relies on grid geometry (rectangle reasoning) is sound only then.
    pub fn is_grid(&self) -> bool {
        self.plain_grid
    }

    /// Number of vertices (tiles) the states stand on.
    pub fn num_vertices(&self) -> usize {
        self.num_vertices
    }

    /// Number of states.
    pub fn num_states(&self) -> usize {
        self.first.len() - 1
    }

    /// States per vertex (1 on the plain grid).
    pub fn states_per_vertex(&self) -> u32 {
        1 << self.shift
    }

    /// The vertex state `s` stands on.
    #[inline]
    pub fn vertex_of(&self, s: StateId) -> VertexId {
        s >> self.shift
    }

    /// The index of state `s` among its vertex's states (0 on the plain grid).
    #[inline]
    pub fn index_of(&self, s: StateId) -> u32 {
        s & ((1 << self.shift) - 1)
    }

    /// The state of vertex `v` with index `index`.
    #[inline]
    pub fn state(&self, v: VertexId, index: u32) -> StateId {
        (v << self.shift) | index
    }

    /// The states reachable from `s` in one step, besides `s` itself (waiting).
    #[inline]
    pub fn successors(&self, s: StateId) -> &[StateId] {
        &self.succ[self.first[s as usize] as usize..self.first[s as usize + 1] as usize]
    }

    /// The states from which `s` is reachable in one step, besides `s` itself.
    #[inline]
    pub fn predecessors(&self, s: StateId) -> &[StateId] {
        match &self.pred {
            Some((first, pred)) => &pred[first[s as usize] as usize..first[s as usize + 1] as usize],
            None => self.successors(s),
        }
    }

    /// The Manhattan distance between the tiles of vertices `a` and `b`: a lower bound on the
    /// steps between any of their states, one that changes by at most one per step (each step
    /// stays on a tile or moves to a grid neighbour), so a consistent A* heuristic.
    #[inline]
    pub fn manhattan(&self, a: VertexId, b: VertexId) -> u32 {
        let (ax, ay) = (a % self.width, a / self.width);
        let (bx, by) = (b % self.width, b / self.width);
        ax.abs_diff(bx) + ay.abs_diff(by)
    }

    /// The vertices of a state path.
    pub fn project(&self, states: &[StateId]) -> Vec<VertexId> {
        states.iter().map(|&s| self.vertex_of(s)).collect()
    }

    /// Exact distances (steps) from every state to vertex `goal` (in any of its states),
    /// `u32::MAX` where it cannot be reached: a backward breadth-first search from the goal's
    /// states (the reference the solvers' lazily found distances, [`crate::heuristics`], are
    /// tested against).
    pub fn distances_to(&self, goal: VertexId) -> Vec<u32> {
        let mut dist = vec![u32::MAX; self.num_states()];
        let mut queue = VecDeque::new();
        for i in 0..self.states_per_vertex() {
            let s = self.state(goal, i);
            dist[s as usize] = 0;
            queue.push_back(s);
        }
        while let Some(s) = queue.pop_front() {
            let d = dist[s as usize];
            for &p in self.predecessors(s) {
                if dist[p as usize] == u32::MAX {
                    dist[p as usize] = d + 1;
                    queue.push_back(p);
                }
            }
        }
        dist
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::Graph;
    use ozomapf_core::Cell;

    #[test]
    fn the_plain_grid_is_the_tile_graph() {
        let mut grid = Grid::open(4, 3);
        grid.set_blocked(Cell::new(1, 1), true);
        let (states, tiles) = (StateGraph::grid(&grid), Graph::new(&grid));
        assert!(states.is_grid());
        assert_eq!(states.num_states(), tiles.num_vertices());
        for v in 0..12 {
            assert_eq!(states.vertex_of(v), v);
            assert_eq!(states.successors(v), tiles.neighbours(v));
            assert_eq!(states.distances_to(v), tiles.distances_from(v));
            assert_eq!(states.tile_graph().expect("plain grid").neighbours(v), tiles.neighbours(v));
        }
    }

    #[test]
    fn backward_distances_follow_directed_successors() {
        // Two vertices, two states each: 0 -> 1 -> 2 -> 3 (a one-way chain), nothing back.
        let g = StateGraph::from_successors(2, 2, 1, vec![vec![1], vec![2], vec![3], vec![]]);
        assert!(!g.is_grid() && g.tile_graph().is_none());
        assert_eq!(g.vertex_of(3), 1);
        assert_eq!(g.distances_to(1), vec![2, 1, 0, 0]);
        assert_eq!(g.distances_to(0), vec![0, 0, u32::MAX, u32::MAX]);
    }
}
