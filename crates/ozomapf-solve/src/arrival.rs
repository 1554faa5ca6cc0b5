//! The earliest time an agent can be at a vertex under constraints, by a space-time A* guided by
//! the Manhattan distance (a consistent lower bound on grid graphs: walls and blocked tiles only
//! remove edges), optionally with one edge removed. Pseudo-corridor reasoning
//! (`pseudo_corridor.rs`) asks it for distances on the graph without an edge (no constraints:
//! then it is a spatial A*, each vertex taken once); a breadth-first search over space-time
//! ([`crate::corridor::earliest_arrival`], what corridor reasoning uses) gives the same times but
//! visits every state reachable by then, far more on large open maps. (Under many constraints
//! the A* costs more than that search: on lak303d, 30 agents, the pseudo-corridor bounds under
//! the constraints took 9 s of a 10 s solve.)
//!
//! States are (vertex, time). Waiting is expanded only while some constraint is still ahead
//! (time below the constraint table's largest time): after it the constraints are the same at
//! every time, so waiting never makes an arrival earlier, and a vertex is taken once. The target
//! is returned when first generated: every state taken before has f at most that time, and a
//! neighbour of the target has Manhattan distance one, so no earlier arrival remains.

use crate::constraints::ConstraintTable;
use crate::graph::Graph;
use crate::hashing::FxHashMap;
use ozomapf_core::VertexId;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Scratch space for [`earliest_arrival`], reused between searches.
#[derive(Default)]
pub struct AstarScratch {
    open: BinaryHeap<Reverse<(u32, u32, VertexId)>>,
    /// (vertex, time clamped past the last constraint) -> taken from `open`.
    seen: FxHashMap<(VertexId, u32), ()>,
}

/// The earliest time at most `limit` at which an agent starting at `start` can be at `target`
/// under `constraints`, never using the edge `avoid` (either way) when given, on a grid graph of
/// `width` columns (vertex ids are `y * width + x`); `limit` when it cannot be there by `limit`
/// (then the true time is later, or never).
#[allow(clippy::too_many_arguments)]
pub fn earliest_arrival(
    graph: &Graph,
    width: u32,
    constraints: &ConstraintTable,
    start: VertexId,
    target: VertexId,
    avoid: Option<(VertexId, VertexId)>,
    limit: u32,
    s: &mut AstarScratch,
) -> u32 {
    if start == target {
        return 0;
    }
    let (tx, ty) = ((target % width) as i64, (target / width) as i64);
    let h =
        |v: VertexId| ((v % width) as i64 - tx).unsigned_abs() as u32 + ((v / width) as i64 - ty).unsigned_abs() as u32;
    let removed = |u: VertexId, w: VertexId| avoid.is_some_and(|(x, y)| (u, w) == (x, y) || (u, w) == (y, x));
    let last = constraints.max_time();
    let key = |v: VertexId, t: u32| (v, t.min(last + 1));
    s.open.clear();
    s.seen.clear();
    s.open.push(Reverse((h(start), 0, start)));
    while let Some(Reverse((f, t, u))) = s.open.pop() {
        if f > limit {
            break;
        }
        // Closed when taken (a clamped state may first be pushed at a later time).
        if s.seen.insert(key(u, t), ()).is_some() {
            continue;
        }
        let next = t + 1;
        let waits = t < last;
        let nb = graph.neighbours(u);
        for k in 0..=nb.len() {
            let w = if k == nb.len() {
                if !waits {
                    continue;
                }
                u
            } else {
                nb[k]
            };
            if removed(u, w) || constraints.move_forbidden(u, w, next) {
                continue;
            }
            if w == target {
                return next.min(limit);
            }
            let fw = next + h(w);
            if fw > limit || s.seen.contains_key(&key(w, next)) {
                continue;
            }
            s.open.push(Reverse((fw, next, w)));
        }
    }
    limit
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::constraints::Constraint;
    use ozomapf_core::{Cell, Grid};

    /// The same times as the space-time breadth-first search of `corridor.rs`, on a grid with
    /// walls, blocked tiles and constraints, for every target, with and without a removed edge
    /// (compared with the BFS on the grid without that edge, a wall).
    #[test]
    fn agrees_with_the_breadth_first_search() {
        let mut grid = Grid::open(6, 5);
        for &(x, y) in &[(2, 1), (2, 2), (2, 3), (4, 0)] {
            grid.set_blocked(Cell::new(x, y), true);
        }
        grid.add_wall(Cell::new(3, 3), Cell::new(3, 4));
        let v = |x: i32, y: i32| grid.vertex(Cell::new(x, y)).expect("free");
        let mut table = ConstraintTable::new(v(5, 4));
        table.add(Constraint::Vertex { v: v(1, 2), t: 2 });
        table.add(Constraint::Range { v: v(3, 0), t0: 0, t1: 6 });
        table.add(Constraint::Edge { from: v(0, 2), to: v(0, 3), t: 3 });
        let (cut_a, cut_b) = (Cell::new(1, 3), Cell::new(1, 4));
        let mut walled = grid.clone();
        walled.add_wall(cut_a, cut_b);
        let (graph, walled_graph) = (Graph::new(&grid), Graph::new(&walled));
        let (mut a, mut b) = (AstarScratch::default(), crate::corridor::ArrivalScratch::default());
        let start = v(0, 0);
        let mut checked = 0;
        for target in 0..grid.num_tiles() as u32 {
            if !grid.is_free(grid.cell(target)) || target == start {
                continue;
            }
            for limit in [3, 8, 40] {
                let bfs = crate::corridor::earliest_arrival(&graph, &table, start, target, limit, &mut b);
                assert_eq!(earliest_arrival(&graph, 6, &table, start, target, None, limit, &mut a), bfs, "{target}");
                let cut = Some((v(1, 3), v(1, 4)));
                let bfs = crate::corridor::earliest_arrival(&walled_graph, &table, start, target, limit, &mut b);
                assert_eq!(earliest_arrival(&graph, 6, &table, start, target, cut, limit, &mut a), bfs, "{target}");
                checked += 1;
            }
        }
        assert!(checked > 60);
    }
}
