//! Move-to-unoccupied in LaCAM (Definition 1 of Chudý, Popov and Surynek): an agent may enter
//! only a vertex that no agent occupies in the current configuration and that no other agent
//! enters. So no agent can push another out of its way within one step, and PIBT's priority
//! inheritance becomes a request: an agent whose preferred vertex is occupied by an undecided
//! agent asks that agent to vacate it (the occupant moves this step, to a vertex that is free now,
//! if it has one), and waits; an agent can always wait, nobody can enter its vertex. LaCAM's
//! high-level search enumerates the other successors, so completeness is kept (every
//! configuration reachable in one m2u step is reachable through its constraints).
//!
//! The same rule holds in the refinement ([`crate::lacam::refine`]): a step into `u` at `t + 1`
//! needs `u` empty at `t` and `t + 1`, and no agent may enter the vertex an agent leaves.

use super::pibt::{Pibt, NONE};
use ozomapf_core::VertexId;

/// Places agent `i` (undecided) in `to`: the best vertex it may enter, or its own. `asked`: it was
/// asked to vacate its vertex, so it prefers any move to waiting. True when it moved.
pub fn place(p: &mut Pibt<'_>, i: u32, asked: bool, from: &[VertexId], to: &mut [VertexId]) -> bool {
    let v = from[i as usize];
    p.asked[i as usize] = true;
    let mut cands = [0; 5];
    let k = p.candidates(i, v, &mut cands);
    for &u in &cands[..k] {
        if u == v {
            if asked {
                continue; // any move first
            }
            break;
        }
        if p.occ_next[u as usize] != NONE {
            continue;
        }
        let j = p.occ_now[u as usize];
        if j == NONE {
            p.occ_next[u as usize] = i;
            to[i as usize] = u;
            return true;
        }
        if !asked && to[j as usize] == NONE && !p.asked[j as usize] && place(p, j, true, from, to) {
            break; // the occupant of the preferred vertex vacates it; wait for it
        }
    }
    p.occ_next[v as usize] = i;
    to[i as usize] = v;
    false
}
