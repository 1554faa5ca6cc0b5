//! The rotation motion model as a [`StateGraph`]: a state is a (tile, heading), numbered
//! `vertex * 4 + heading index` (the index of the heading in [`Dir::ALL`]: right, down, left,
//! up). From each state of a free tile an agent may turn 90 degrees left or right on the spot,
//! or move one tile forward along its heading where the grid has that edge, keeping its heading;
//! waiting is implicit, as in every [`StateGraph`]. Each action takes one time step. Turns follow
//! [`ozomapf_core::rotation::turn_left`] / `turn_right` (left: right -> up -> left -> down).

use super::StartHeadings;
use crate::state_graph::{StateGraph, StateId};
use ozomapf_core::{Dir, Grid, Instance};

/// log2 of the states per tile.
const SHIFT: u32 = 2;

/// The index of heading `d` in [`Dir::ALL`].
pub const fn heading_index(d: Dir) -> u32 {
    match d {
        Dir::Right => 0,
        Dir::Down => 1,
        Dir::Left => 2,
        Dir::Up => 3,
    }
}

/// The heading of state `s`.
pub fn heading_of(s: StateId) -> Dir {
    Dir::ALL[(s % 4) as usize]
}

/// The state after turning left (counter-clockwise on the map: right -> up) or right.
const fn turned(s: StateId, left: bool) -> StateId {
    let h = s % 4;
    let h2 = if left { (h + 3) % 4 } else { (h + 1) % 4 };
    s - h + h2
}

/// The (tile, heading) state graph of `grid`.
pub fn rotation_states(grid: &Grid) -> StateGraph {
    let n = grid.num_tiles();
    let mut succ: Vec<Vec<StateId>> = Vec::with_capacity(n * 4);
    for v in 0..n as u32 {
        for d in Dir::ALL {
            let s = (v << SHIFT) | heading_index(d);
            let mut out = Vec::with_capacity(3);
            if grid.is_free_vertex(v) {
                if grid.has_edge_dir(v, d) {
                    if let Some(u) = grid.vertex(grid.cell(v).step(d)) {
                        out.push((u << SHIFT) | heading_index(d));
                    }
                }
                out.push(turned(s, true));
                out.push(turned(s, false));
            }
            succ.push(out);
        }
    }
    StateGraph::from_successors(n, grid.width(), SHIFT, succ)
}

/// Per agent of a well-formed `instance`, the states it may start in under `start` (which must
/// fit the instance, [`StartHeadings::check`]).
pub fn start_states(instance: &Instance, start: &StartHeadings) -> Vec<Vec<StateId>> {
    let grid = &instance.grid;
    instance
        .agents
        .iter()
        .enumerate()
        .map(|(i, a)| {
            let v = grid.vertex(a.start).unwrap_or(0);
            start.allowed(i).into_iter().map(|d| (v << SHIFT) | heading_index(d)).collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use ozomapf_core::rotation::{turn_left, turn_right};
    use ozomapf_core::Cell;

    #[test]
    fn turns_match_the_core_convention() {
        for d in Dir::ALL {
            let s = 8 + heading_index(d);
            assert_eq!(heading_of(s), d);
            assert_eq!(heading_of(turned(s, true)), turn_left(d));
            assert_eq!(heading_of(turned(s, false)), turn_right(d));
            assert_eq!(turned(s, true) / 4, 2);
        }
    }

    #[test]
    fn forward_keeps_the_heading_and_follows_edges() {
        let mut grid = Grid::open(3, 1);
        grid.set_blocked(Cell::new(2, 0), true);
        let g = rotation_states(&grid);
        assert!(!g.is_grid());
        assert_eq!(g.num_states(), 12);
        let right = heading_index(Dir::Right);
        // Tile 0 facing right: forward to tile 1 facing right, or turn.
        assert_eq!(g.successors(right), &[4 + right, turned(right, true), turned(right, false)]);
        // Tile 1 facing right: the next tile is blocked, so only the turns.
        assert_eq!(g.successors(4 + right), &[turned(4 + right, true), turned(4 + right, false)]);
        assert!(g.successors(8 + right).is_empty());
        // To tile 0 from tile 1 facing right: turn twice, then forward.
        assert_eq!(g.distances_to(0)[(4 + right) as usize], 3);
        assert_eq!(g.distances_to(0)[(4 + heading_index(Dir::Left)) as usize], 1);
        assert_eq!(g.distances_to(0)[(4 + heading_index(Dir::Up)) as usize], 2);
    }
}
