//! PIBT, Priority Inheritance with Backtracking (Okumura et al. 2022), as LaCAM's configuration
//! generator: from configuration `from` and a partial next configuration `to` (the agents LaCAM's
//! low-level search has fixed), every other agent picks its next vertex, in priority order, the
//! nearest to its goal first; an agent that wants a vertex another, undecided, agent stands on
//! makes that one move first (priority inheritance), and one that finds no vertex makes its
//! pusher try its next choice (backtracking).
//!
//! Standard semantics: no two agents in one vertex, no two agents swapping along an edge;
//! following and rotations are fine. With `swap` on, the swap-aware PIBT of LaCAM2/3 (Okumura
//! 2023): when two agents face each other in a corridor where one must get past the other, the
//! pusher reverses its preferences and pulls the other along until there is room to pass.
//!
//! Move-to-unoccupied ([`crate::lacam::m2u`]): an agent may enter only a vertex that no agent
//! occupies now; pushing is replaced by asking the occupant to vacate (it moves this step, the
//! asker the next).

use super::m2u;
use super::rng::Rng;
use super::scatter::Scatter;
use super::Dist;
use crate::state_graph::StateGraph;
use ozomapf_core::{Semantics, VertexId};
use std::time::Instant;

/// Agents placed between two checks of the time limit and the memory budget within one PIBT run
/// (a run over thousands of agents on a large map may first have to find their distances).
const AGENTS_PER_CHECK: usize = 256;

/// "No agent" / "not decided".
pub const NONE: u32 = u32::MAX;

pub struct Pibt<'a> {
    pub(super) graph: &'a StateGraph,
    pub(super) dist: &'a Dist<'a>,
    pub(super) goals: &'a [VertexId],
    pub(super) semantics: Semantics,
    swap: bool,
    /// Per vertex: the agent on it in `from` / reserved for it in `to` (`NONE`).
    pub(super) occ_now: Vec<u32>,
    pub(super) occ_next: Vec<u32>,
    /// m2u: agents asked to vacate this step (see [`m2u`]).
    pub(super) asked: Vec<bool>,
    pub(super) rng: Rng,
    /// Advice on where each agent goes next ([`Scatter`]), preferred over the nearest vertex.
    scatter: Option<&'a Scatter>,
    /// A run stops (fails, with `stopped` set) at this time or when the distance tables hold
    /// this many bytes.
    deadline: Option<Instant>,
    byte_limit: u64,
    /// The last run stopped at the time limit or the memory budget.
    pub(super) stopped: bool,
}

impl<'a> Pibt<'a> {
    pub fn new(
        graph: &'a StateGraph,
        dist: &'a Dist<'a>,
        goals: &'a [VertexId],
        semantics: Semantics,
        swap: bool,
        seed: u64,
        scatter: Option<&'a Scatter>,
    ) -> Pibt<'a> {
        let n = graph.num_vertices();
        Pibt {
            graph,
            dist,
            goals,
            semantics,
            swap: swap && semantics == Semantics::Standard,
            occ_now: vec![NONE; n],
            occ_next: vec![NONE; n],
            asked: vec![false; goals.len()],
            rng: Rng::new(seed),
            scatter,
            deadline: None,
            byte_limit: u64::MAX,
            stopped: false,
        }
    }

    /// Makes runs stop at `deadline` or when the distance tables reach `byte_limit` bytes.
    pub fn with_limits(mut self, deadline: Option<Instant>, byte_limit: u64) -> Pibt<'a> {
        self.deadline = deadline;
        self.byte_limit = byte_limit;
        self
    }

    fn out_of_budget(&self) -> bool {
        self.dist.bytes() >= self.byte_limit || self.deadline.is_some_and(|d| Instant::now() >= d)
    }

    /// Completes `to` (entries `NONE` are free, the others fixed) from `from`, agents taking
    /// turns in `order`. False when the fixed entries already conflict or an agent finds no
    /// vertex; `to` is then garbage.
    pub fn next_config(&mut self, from: &[VertexId], to: &mut [VertexId], order: &[u32]) -> bool {
        let mut ok = true;
        for (i, &v) in from.iter().enumerate() {
            self.occ_now[v as usize] = i as u32;
        }
        for i in 0..from.len() {
            let u = to[i];
            if u == NONE {
                continue;
            }
            let j = self.occ_now[u as usize];
            let bad = self.occ_next[u as usize] != NONE
                || match self.semantics {
                    Semantics::Standard => j != NONE && j != i as u32 && to[j as usize] == from[i],
                    Semantics::M2u => j != NONE && j != i as u32,
                };
            if bad {
                ok = false;
                break;
            }
            self.occ_next[u as usize] = i as u32;
        }
        self.stopped = false;
        if ok {
            for (k, &i) in order.iter().enumerate() {
                if to[i as usize] != NONE {
                    continue;
                }
                if k % AGENTS_PER_CHECK == AGENTS_PER_CHECK - 1 && self.out_of_budget() {
                    self.stopped = true;
                    ok = false;
                    break;
                }
                let placed = match self.semantics {
                    Semantics::Standard => self.push(i, from, to),
                    Semantics::M2u => m2u::place(self, i, false, from, to),
                };
                if !placed && self.semantics == Semantics::Standard {
                    ok = false;
                    break;
                }
            }
        }
        for (i, &v) in from.iter().enumerate() {
            self.occ_now[v as usize] = NONE;
            if to[i] != NONE {
                self.occ_next[to[i] as usize] = NONE;
            }
            self.asked[i] = false;
        }
        ok
    }

    /// Agent `i`'s candidate next vertices (its neighbours and its own), best first: nearest to
    /// its goal, random among equals; the scatter path's next vertex, if any, before all.
    pub(super) fn candidates(&mut self, i: u32, v: VertexId, out: &mut [VertexId; 5]) -> usize {
        let advice = self.scatter.and_then(|s| s.next(i as usize, v));
        let nbrs = self.graph.successors(v);
        let k = nbrs.len();
        out[..k].copy_from_slice(nbrs);
        out[k] = v;
        let mut keys = [0u64; 5];
        let dv = self.dist.get(i as usize, v);
        for (c, key) in out[..=k].iter().zip(keys.iter_mut()) {
            let d = (self.dist.next_to(i as usize, v, dv, *c) as u64).min(u32::MAX as u64 - 1);
            *key = (d + 1) << 32 | (self.rng.next_u64() >> 32);
            if advice == Some(*c) {
                *key = 0;
            }
        }
        // Insertion sort of at most five.
        for a in 1..=k {
            let mut b = a;
            while b > 0 && keys[b - 1] > keys[b] {
                keys.swap(b - 1, b);
                out.swap(b - 1, b);
                b -= 1;
            }
        }
        k + 1
    }

    /// Standard PIBT for agent `i`: true when it got a vertex other agents need not leave.
    fn push(&mut self, i: u32, from: &[VertexId], to: &mut [VertexId]) -> bool {
        let v = from[i as usize];
        let mut cands = [0; 5];
        let k = self.candidates(i, v, &mut cands);
        let swapper = if self.swap { self.swap_partner(i, cands[0], from, to) } else { NONE };
        if swapper != NONE {
            cands[..k].reverse();
        }
        for (c, &u) in cands[..k].iter().enumerate() {
            if self.occ_next[u as usize] != NONE {
                continue;
            }
            let j = self.occ_now[u as usize];
            if j != NONE && to[j as usize] == v {
                continue; // a swap with an agent already decided
            }
            self.occ_next[u as usize] = i;
            to[i as usize] = u;
            if j != NONE && u != v && to[j as usize] == NONE && !self.push(j, from, to) {
                continue;
            }
            if swapper != NONE && c == 0 && to[swapper as usize] == NONE && self.occ_next[v as usize] == NONE {
                // Pull the partner into the vertex `i` leaves.
                self.occ_next[v as usize] = swapper;
                to[swapper as usize] = v;
            }
            return true;
        }
        self.occ_next[v as usize] = i;
        to[i as usize] = v;
        false
    }

    /// The agent `i` should swap places with (pull through a corridor), if one must and can:
    /// the agent on `i`'s preferred vertex `best`, or one behind `i` that `i` blocks.
    fn swap_partner(&self, i: u32, best: VertexId, from: &[VertexId], to: &[VertexId]) -> u32 {
        let v = from[i as usize];
        let j = self.occ_now[best as usize];
        if j != NONE
            && j != i
            && to[j as usize] == NONE
            && self.must_swap(i, j, v, from[j as usize])
            && self.can_swap(from[j as usize], v)
        {
            return j;
        }
        if best != v {
            for &u in self.graph.successors(v) {
                let k = self.occ_now[u as usize];
                if k != NONE && from[k as usize] != best && self.must_swap(k, i, v, best) && self.can_swap(best, v) {
                    return k;
                }
            }
        }
        NONE
    }

    /// The neighbours of `at` through which an agent coming from `came` could step aside: all but
    /// `came` and dead ends where an agent sits on its goal. Returns how many there are and one.
    fn exits(&self, at: VertexId, came: VertexId) -> (usize, VertexId) {
        let mut n = 0;
        let mut one = NONE;
        for &u in self.graph.successors(at) {
            let a = self.occ_now[u as usize];
            let parked = self.graph.successors(u).len() == 1 && a != NONE && self.goals[a as usize] == u;
            if u != came && !parked {
                n += 1;
                one = u;
            }
        }
        (n, one)
    }

    /// Whether `pusher` (at `at_pusher`, heading towards `at_puller` where `puller` stands) is in a
    /// corridor with `puller` where neither can step aside before the pusher's way is clear, and
    /// the puller wants to go the pusher's way.
    fn must_swap(&self, pusher: u32, puller: u32, at_pusher: VertexId, at_puller: VertexId) -> bool {
        let (pusher_u, puller_u) = (pusher as usize, puller as usize);
        let (mut a, mut b) = (at_pusher, at_puller);
        while self.dist.get(pusher_u, b) < self.dist.get(pusher_u, a) {
            let (n, next) = self.exits(b, a);
            if n >= 2 {
                return false; // room to pass at b
            }
            if n == 0 {
                break;
            }
            a = b;
            b = next;
        }
        self.dist.get(puller_u, a) < self.dist.get(puller_u, b)
            && (self.dist.get(pusher_u, a) == 0 || self.dist.get(pusher_u, b) < self.dist.get(pusher_u, a))
    }

    /// Whether pulling from `at_pusher` back through `at_puller` reaches a vertex with room to
    /// pass before it comes round to where it started.
    fn can_swap(&self, at_pusher: VertexId, at_puller: VertexId) -> bool {
        let (mut a, mut b) = (at_pusher, at_puller);
        while b != at_pusher {
            let (n, next) = self.exits(b, a);
            if n >= 2 {
                return true;
            }
            if n == 0 {
                return false;
            }
            a = b;
            b = next;
        }
        false
    }
}
