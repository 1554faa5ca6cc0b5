//! LaCAM's per-agent distances to the goals, found as they are asked for and stored compactly,
//! so that a swarm's first plan does not wait for (or pay the memory of) full tables.
//!
//! Each agent's distances come from a Reverse Resumable A* (Silver 2005, "Cooperative
//! Pathfinding", AIIDE) backwards from its goal, guided by the Manhattan distance to its start
//! and resumed whenever PIBT, the scatter paths or the refinement ask about a vertex it has not
//! closed yet (the same search as [`crate::heuristics`], which the other solvers use; the answers
//! are the breadth-first distances, the tests check them). What differs is the storage, built for
//! thousands of agents on large maps:
//! - the free vertices are numbered compactly (blocked tiles take no room), tile by tile
//!   (`TILE` x `TILE` tiles), so that the states near one another share a block;
//! - one `u32` per state holds both the search's best distance so far and whether it is closed
//!   (0: not met yet, so a table starts as zeroed memory);
//! - a table holds blocks of `BLOCK` states, allocated when the search first writes into one:
//!   an agent whose search stays in a corridor of the map pays for that corridor only. When all
//!   tables together would be small (`DENSE_BYTES`), every block is allocated at once, in one
//!   zeroed array per agent.
//!
//! [`Dist::bytes`] counts the memory the tables hold, for the solver's memory budget.

use crate::state_graph::StateGraph;
use ozomapf_core::VertexId;
use std::cell::{Cell, RefCell};

/// Tiles of this many vertices a side are numbered together.
const TILE: u32 = 16;
/// States per block of a table (log 2).
const BLOCK_SHIFT: u32 = 8;
/// States per block of a table.
const BLOCK: usize = 1 << BLOCK_SHIFT;
/// Tables are allocated whole from the start while all of them together take at most this.
const DENSE_BYTES: u64 = 64 << 20;
/// An entry's flag: the state is closed and the rest of the entry is its distance.
const CLOSED: u32 = 1 << 31;
/// An entry's flag: the state's distance is known (the rest of the entry), found without the
/// search ([`Dist::next_to`]); the search has not closed it yet.
const EXACT: u32 = 1 << 30;
/// With `EXACT`: the search has put the state into OPEN (at its distance).
const PUSHED: u32 = 1 << 29;
/// The bits of an entry that hold a distance.
const VALUE: u32 = PUSHED - 1;
/// No compact id / no block.
const NONE: u32 = u32::MAX;
/// How far [`Dist::get`] looks among a state's neighbours for a known distance that tells its
/// own before it resumes the search.
const INFER_DEPTH: u32 = 2;

/// The compact numbering of the map's vertices and their neighbours in it.
struct Layout {
    /// Per grid vertex, its compact id (`NONE`: no state there: blocked and no agent's goal).
    compact: Vec<u32>,
    /// Per compact id, the tile's column and row.
    xy: Vec<(u32, u32)>,
    /// Neighbours of compact id `c`: `nbrs[first[c]..first[c + 1]]`, compact ids.
    first: Vec<u32>,
    nbrs: Vec<u32>,
}

impl Layout {
    fn new(graph: &StateGraph, goals: &[VertexId]) -> Layout {
        let n = graph.num_vertices();
        let width = grid_width(graph);
        let height = n.div_ceil(width as usize) as u32;
        let mut live = vec![false; n];
        for (v, l) in live.iter_mut().enumerate() {
            *l = !graph.successors(v as VertexId).is_empty();
        }
        for &g in goals {
            live[g as usize] = true;
        }
        let mut compact = vec![NONE; n];
        let mut xy = Vec::new();
        for ty in (0..height).step_by(TILE as usize) {
            for tx in (0..width).step_by(TILE as usize) {
                for y in ty..(ty + TILE).min(height) {
                    for x in tx..(tx + TILE).min(width) {
                        let v = (y * width + x) as usize;
                        if v < n && live[v] {
                            compact[v] = xy.len() as u32;
                            xy.push((x, y));
                        }
                    }
                }
            }
        }
        let mut first = Vec::with_capacity(xy.len() + 1);
        let mut nbrs = Vec::new();
        first.push(0);
        for &(x, y) in &xy {
            nbrs.extend(graph.successors(y * width + x).iter().map(|&u| compact[u as usize]));
            first.push(nbrs.len() as u32);
        }
        Layout { compact, xy, first, nbrs }
    }

    #[inline]
    fn manhattan(&self, a: u32, b: (u32, u32)) -> u32 {
        let (x, y) = self.xy[a as usize];
        x.abs_diff(b.0) + y.abs_diff(b.1)
    }

    #[inline]
    fn neighbours(&self, c: u32) -> &[u32] {
        &self.nbrs[self.first[c as usize] as usize..self.first[c as usize + 1] as usize]
    }
}

/// The grid's width, from the Manhattan distances of the graph (vertex `v` is tile
/// `(v % width, v / width)`): the first vertex at distance other than `v` from vertex 0.
fn grid_width(graph: &StateGraph) -> u32 {
    let n = graph.num_vertices() as u32;
    (1..n).find(|&v| graph.manhattan(0, v) != v).unwrap_or(n)
}

/// One agent's table and the state of its reverse search.
struct Table {
    /// Per block of compact ids, its offset in `data` (`NONE`: not allocated, all entries 0).
    blocks: Vec<u32>,
    /// Entries: 0 not met; `CLOSED | d` closed at distance d; `EXACT | d` (and `PUSHED` once
    /// in OPEN) known to be at distance d, not closed yet; otherwise the best distance so far
    /// plus one (open).
    data: Vec<u32>,
    /// OPEN as a bucket queue: `open[f % 4]` holds the (compact id, g) of f, taken last in first
    /// out (deeper first on ties). The heuristic is consistent and changes by at most one per
    /// step, so a state found from one of f has f, f + 1 or f + 2, and four buckets hold OPEN.
    open: [Vec<(u32, u32)>; 4],
    f: u32,
    guide: (u32, u32),
    goal: VertexId,
    goal_xy: (u32, u32),
    /// OPEN ran empty: every state not closed cannot reach the goal.
    exhausted: bool,
}

impl Table {
    #[inline]
    fn entry(&self, c: u32) -> u32 {
        let b = self.blocks[(c >> BLOCK_SHIFT) as usize];
        if b == NONE {
            0
        } else {
            self.data[b as usize + (c as usize & (BLOCK - 1))]
        }
    }

    /// Sets an entry, allocating its block; returns the bytes allocated.
    #[inline]
    fn set(&mut self, c: u32, e: u32) -> u64 {
        let slot = &mut self.blocks[(c >> BLOCK_SHIFT) as usize];
        let mut grown = 0;
        if *slot == NONE {
            let before = self.data.capacity();
            *slot = self.data.len() as u32;
            self.data.resize(self.data.len() + BLOCK, 0);
            grown = 4 * (self.data.capacity() - before) as u64;
        }
        self.data[*slot as usize + (c as usize & (BLOCK - 1))] = e;
        grown
    }

    /// Records that state `c` is at distance `d` (not closed: the search goes on as before, and
    /// when it already holds `c` in OPEN at `d` it need not put it there again); returns the
    /// bytes allocated.
    fn mark_exact(&mut self, c: u32, d: u32) -> u64 {
        let e = self.entry(c);
        let pushed = if e != 0 && e - 1 == d { PUSHED } else { 0 };
        self.set(c, EXACT | pushed | d)
    }

    fn open_bytes(&self) -> u64 {
        self.open.iter().map(|o| 8 * o.capacity() as u64).sum()
    }

    /// Runs the reverse search on until it closes `target`; returns its distance (`u32::MAX`
    /// when it cannot reach the goal), the bytes the table grew by and the states it closed.
    #[cold]
    fn resume(&mut self, layout: &Layout, target: u32) -> (u32, i64, u64) {
        let open_before = self.open_bytes() as i64;
        let mut grown = 0u64;
        let mut answer = u32::MAX;
        let mut closed = 0u64;
        loop {
            let Some((u, g)) = self.open[self.f as usize % 4].pop() else {
                if self.open.iter().all(Vec::is_empty) {
                    self.exhausted = true;
                    self.open = Default::default();
                    break;
                }
                self.f += 1;
                continue;
            };
            let e = self.entry(u);
            let stale = if e & EXACT != 0 { g != e & VALUE } else { g + 1 > e };
            if e & CLOSED != 0 || stale {
                continue; // closed before, or a stale entry (found before at a longer distance)
            }
            grown += self.set(u, CLOSED | g);
            closed += 1;
            for &p in layout.neighbours(u) {
                let ep = self.entry(p);
                let push = if ep & EXACT != 0 {
                    // Known: into OPEN once, at its distance (A* pops no state at a longer one).
                    ep & PUSHED == 0 && ep & VALUE == g + 1
                } else {
                    ep & CLOSED == 0 && (ep == 0 || g + 2 < ep)
                };
                if push {
                    grown += self.set(p, if ep & EXACT != 0 { ep | PUSHED } else { g + 2 });
                    let f = g + 1 + layout.manhattan(p, self.guide);
                    debug_assert!((self.f..=self.f + 2).contains(&f), "f {f} from {}", self.f);
                    self.open[f as usize % 4].push((p, g + 1));
                }
            }
            if u == target {
                answer = g;
                break;
            }
        }
        (answer, grown as i64 + self.open_bytes() as i64 - open_before, closed)
    }
}

/// Exact distances to each agent's goal, found as asked for.
pub struct Dist<'a> {
    graph: &'a StateGraph,
    layout: Layout,
    tables: Vec<RefCell<Table>>,
    bytes: Cell<u64>,
    expansions: Cell<u64>,
}

impl<'a> Dist<'a> {
    /// The tables of agents with these goals, each search guided towards `guides[i]` (any
    /// vertex is correct; the agent's start is fastest). `graph` is the plain grid.
    pub fn new(graph: &'a StateGraph, goals: &[VertexId], guides: &[VertexId]) -> Dist<'a> {
        assert_eq!(goals.len(), guides.len(), "one guide per goal");
        let layout = Layout::new(graph, goals);
        let nc = layout.xy.len();
        let num_blocks = nc.div_ceil(BLOCK);
        let dense = (goals.len() * num_blocks * BLOCK * 4) as u64 <= DENSE_BYTES;
        let mut bytes = 0u64;
        let tables = goals
            .iter()
            .zip(guides)
            .map(|(&goal, &guide)| {
                let (blocks, data) = if dense {
                    ((0..num_blocks as u32).map(|b| b << BLOCK_SHIFT).collect(), vec![0u32; num_blocks * BLOCK])
                } else {
                    (vec![NONE; num_blocks], Vec::new())
                };
                let gc = layout.compact[goal as usize];
                let gd = layout.compact[guide as usize];
                let guide_xy = if gd == NONE { layout.xy[gc as usize] } else { layout.xy[gd as usize] };
                let f = layout.manhattan(gc, guide_xy);
                let mut t = Table {
                    blocks,
                    data,
                    open: std::array::from_fn(|_| Vec::new()),
                    f,
                    guide: guide_xy,
                    goal,
                    goal_xy: layout.xy[gc as usize],
                    exhausted: false,
                };
                t.set(gc, 1);
                t.open[f as usize % 4].push((gc, 0));
                bytes += 4 * (t.blocks.capacity() + t.data.capacity()) as u64 + t.open_bytes() + 160;
                RefCell::new(t)
            })
            .collect();
        let bytes = Cell::new(bytes + 12 * nc as u64 + 4 * graph.num_vertices() as u64);
        Dist { graph, layout, tables, bytes, expansions: Cell::new(0) }
    }

    /// The plain grid the distances are on.
    pub fn graph(&self) -> &'a StateGraph {
        self.graph
    }

    /// The distance (steps) from vertex `v` to agent `agent`'s goal, `u32::MAX` if it cannot
    /// reach it.
    #[inline]
    pub fn get(&self, agent: usize, v: VertexId) -> u32 {
        let c = self.layout.compact[v as usize];
        let mut t = self.tables[agent].borrow_mut();
        if c == NONE {
            return if v == t.goal { 0 } else { u32::MAX };
        }
        let e = t.entry(c);
        if e & (CLOSED | EXACT) != 0 {
            return e & VALUE;
        }
        if t.exhausted {
            return u32::MAX;
        }
        let mut grown = 0;
        let inferred = self.infer(&mut t, c, INFER_DEPTH, &mut grown);
        self.bytes.set(self.bytes.get() + grown);
        if let Some(d) = inferred {
            return d;
        }
        let (d, grown, closed) = t.resume(&self.layout, c);
        self.bytes.set(self.bytes.get().saturating_add_signed(grown));
        self.expansions.set(self.expansions.get() + closed);
        d
    }

    /// The distance of compact state `c` from what is known of its neighbours (within `depth`
    /// steps), without the search: a neighbour at distance `dn` puts `c` at `dn + 1` when `c`'s
    /// Manhattan distance to the goal is at least `dn` (see [`Dist::next_to`]). Records what it
    /// finds as known.
    fn infer(&self, t: &mut Table, c: u32, depth: u32, grown: &mut u64) -> Option<u32> {
        let mc = self.layout.manhattan(c, t.goal_xy);
        let nbrs = self.layout.neighbours(c);
        let mut found = nbrs.iter().find_map(|&n| {
            let e = t.entry(n);
            (e & (CLOSED | EXACT) != 0 && mc >= e & VALUE).then_some(e & VALUE)
        });
        if found.is_none() && depth > 1 {
            found = nbrs.iter().find_map(|&n| {
                let dn = self.infer(t, n, depth - 1, grown)?;
                (mc >= dn).then_some(dn)
            });
        }
        let dn = found?;
        *grown += t.mark_exact(c, dn + 1);
        Some(dn + 1)
    }

    /// The distance from `c`, a neighbour of vertex `v` (or `v` itself), to agent `agent`'s
    /// goal, where `dv` is `v`'s. Without a search when the Manhattan distance tells: on the
    /// grid (a bipartite graph, unit steps) a neighbour's distance is `dv - 1` or `dv + 1`, and
    /// a neighbour whose Manhattan distance to the goal is at least `dv` is not nearer, so it is
    /// at `dv + 1`. PIBT asks about every neighbour of every agent at every step; on open
    /// ground this spares the search the states off the agents' shortest paths.
    #[inline]
    pub fn next_to(&self, agent: usize, v: VertexId, dv: u32, c: VertexId) -> u32 {
        if c == v {
            return dv;
        }
        let cc = self.layout.compact[c as usize];
        if cc == NONE || dv >= VALUE {
            return self.get(agent, c);
        }
        let mut t = self.tables[agent].borrow_mut();
        let e = t.entry(cc);
        if e & (CLOSED | EXACT) != 0 {
            return e & VALUE;
        }
        if self.layout.manhattan(cc, t.goal_xy) >= dv {
            let grown = t.mark_exact(cc, dv + 1);
            self.bytes.set(self.bytes.get() + grown);
            return dv + 1;
        }
        drop(t);
        self.get(agent, c)
    }

    /// The heap memory the tables hold, bytes.
    pub fn bytes(&self) -> u64 {
        self.bytes.get()
    }

    /// The states the reverse searches have closed so far, all agents together.
    pub fn expansions(&self) -> u64 {
        self.expansions.get()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ozomapf_core::{Cell, Grid};
    use proptest::prelude::Rng;
    use proptest::test_runner::{RngAlgorithm, TestRng};

    /// Whatever the guide and the order of the questions, the answers are the breadth-first
    /// distances, on maps with blocked tiles and walls, with tables allocated whole or block by
    /// block.
    #[test]
    fn answers_are_the_breadth_first_distances_in_any_order() {
        let mut source = TestRng::deterministic_rng(RngAlgorithm::ChaCha);
        let mut rng = |n: u64| source.next_u64() % n;
        for case in 0..80 {
            let (w, h) = (1 + rng(40) as u32, 1 + rng(30) as u32);
            let mut grid = Grid::open(w, h);
            for _ in 0..rng((w * h) as u64 / 3 + 1) {
                grid.set_blocked(Cell::new(rng(w as u64) as i32, rng(h as u64) as i32), true);
            }
            for _ in 0..rng(6) {
                let a = Cell::new(rng(w as u64) as i32, rng(h as u64) as i32);
                grid.add_wall(a, Cell::new(a.x + 1, a.y));
            }
            let graph = StateGraph::grid(&grid);
            let n = grid.num_tiles() as u64;
            let agents = 1 + rng(4) as usize;
            let goals: Vec<VertexId> = (0..agents).map(|_| rng(n) as VertexId).collect();
            let guides: Vec<VertexId> = (0..agents).map(|_| rng(n) as VertexId).collect();
            let dist = Dist::new(&graph, &goals, &guides);
            if case % 2 == 1 {
                // Block by block, as for a swarm on a large map.
                let nb = dist.layout.xy.len().div_ceil(BLOCK);
                for t in &dist.tables {
                    let mut t = t.borrow_mut();
                    let goal_entry =
                        (dist.layout.compact[t.goal as usize], t.entry(dist.layout.compact[t.goal as usize]));
                    t.blocks = vec![NONE; nb];
                    t.data = Vec::new();
                    t.set(goal_entry.0, goal_entry.1);
                }
            }
            let want: Vec<Vec<u32>> = goals.iter().map(|&g| graph.distances_to(g)).collect();
            let mut order: Vec<(usize, VertexId)> =
                (0..agents).flat_map(|a| (0..n as VertexId).map(move |v| (a, v))).collect();
            for i in (1..order.len()).rev() {
                order.swap(i, rng(i as u64 + 1) as usize);
            }
            if case % 4 >= 2 {
                // First walks as PIBT asks: the neighbours through the Manhattan shortcut (their
                // distances then known before the search meets them), a step to a random one.
                for &(a, start) in order.iter().take(8) {
                    let mut v = start;
                    for _ in 0..2 * (w + h) {
                        let d = dist.get(a, v);
                        assert_eq!(d, want[a][v as usize], "case {case}: walk at {v}");
                        let nbrs = graph.successors(v);
                        if d == u32::MAX || nbrs.is_empty() {
                            break;
                        }
                        for &u in nbrs {
                            assert_eq!(dist.next_to(a, v, d, u), want[a][u as usize], "case {case}: {u} next to {v}");
                        }
                        v = nbrs[rng(nbrs.len() as u64) as usize];
                    }
                }
            }
            for &(a, v) in &order {
                assert_eq!(dist.get(a, v), want[a][v as usize], "case {case}: agent {a}, vertex {v}, {w}x{h}");
            }
        }
    }

    /// On a map too large for whole tables, a table takes blocks as its search goes: a question
    /// next to the goal takes a few, one across the map many more, and the bytes say so.
    #[test]
    fn tables_of_a_swarm_grow_block_by_block() {
        let grid = Grid::open(256, 256);
        let graph = StateGraph::grid(&grid);
        let agents = 1 + (DENSE_BYTES / (256 * 256 * 4)) as usize;
        let goals = vec![0; agents];
        let dist = Dist::new(&graph, &goals, &goals);
        let start = dist.bytes();
        assert!(start < 8 * 1024 * agents as u64, "{start} bytes before any question");
        assert_eq!(dist.get(0, 1), 1);
        let near = dist.bytes();
        assert!(near - start < 8 * 1024, "{} bytes for a neighbour", near - start);
        assert_eq!(dist.get(0, 255 * 256 + 255), 510);
        assert!(dist.bytes() - near > 16 * 1024, "{} bytes across the map", dist.bytes() - near);
        assert!(dist.expansions() >= 510);
    }

    /// The compact numbering leaves blocked tiles out and keeps a tile's vertices together.
    #[test]
    fn blocked_tiles_take_no_room() {
        let mut grid = Grid::open(40, 3);
        for x in 0..40 {
            grid.set_blocked(Cell::new(x, 1), true);
        }
        let graph = StateGraph::grid(&grid);
        let layout = Layout::new(&graph, &[0]);
        assert_eq!(layout.xy.len(), 80);
        // The first tile (16 x 16) holds columns 0..16 of rows 0 and 2.
        assert_eq!(layout.xy[..3], [(0, 0), (1, 0), (2, 0)]);
        assert_eq!(layout.xy[16], (0, 2));
        assert_eq!(layout.compact[40], NONE);
    }
}
