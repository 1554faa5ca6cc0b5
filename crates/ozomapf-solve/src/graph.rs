//! The solvers' compact view of a [`Grid`]: adjacency lists in one array (CSR), so that the
//! inner loops of the searches do not decode direction bits.

use ozomapf_core::{Grid, VertexId};

/// A graph over the grid's vertex ids (`y * width + x`); blocked tiles have no neighbours.
#[derive(Clone, Debug)]
pub struct Graph {
    /// Neighbours of `v` are `nbrs[first[v]..first[v + 1]]`, in [`ozomapf_core::Dir::ALL`] order.
    first: Vec<u32>,
    nbrs: Vec<VertexId>,
}

impl Graph {
    pub fn new(grid: &Grid) -> Graph {
        let n = grid.num_tiles();
        let mut first = Vec::with_capacity(n + 1);
        let mut nbrs = Vec::with_capacity(4 * n);
        first.push(0);
        for v in 0..n as VertexId {
            nbrs.extend(grid.neighbours(v));
            first.push(nbrs.len() as u32);
        }
        Graph { first, nbrs }
    }

    /// The graph with these adjacency arrays (as [`Graph::into_csr`] gives them).
    pub(crate) fn from_csr(first: Vec<u32>, nbrs: Vec<VertexId>) -> Graph {
        Graph { first, nbrs }
    }

    /// The adjacency arrays: the neighbours of `v` are `nbrs[first[v]..first[v + 1]]`.
    pub fn into_csr(self) -> (Vec<u32>, Vec<VertexId>) {
        (self.first, self.nbrs)
    }

    /// Number of vertices (free or blocked tiles).
    pub fn num_vertices(&self) -> usize {
        self.first.len() - 1
    }

    /// The neighbours of `v` joined to it by an edge.
    #[inline]
    pub fn neighbours(&self, v: VertexId) -> &[VertexId] {
        &self.nbrs[self.first[v as usize] as usize..self.first[v as usize + 1] as usize]
    }

    /// Breadth-first distances (steps) from `source` to every vertex, `u32::MAX` where
    /// unreachable. The graph is undirected, so this is also the distance *to* `source`.
    pub fn distances_from(&self, source: VertexId) -> Vec<u32> {
        let mut dist = vec![u32::MAX; self.num_vertices()];
        let mut queue = std::collections::VecDeque::new();
        dist[source as usize] = 0;
        queue.push_back(source);
        while let Some(v) = queue.pop_front() {
            let dv = dist[v as usize];
            for &u in self.neighbours(v) {
                if dist[u as usize] == u32::MAX {
                    dist[u as usize] = dv + 1;
                    queue.push_back(u);
                }
            }
        }
        dist
    }
}
