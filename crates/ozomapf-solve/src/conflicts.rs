//! Conflicts between the agents' paths, per semantics, and how CBS splits on them.
//!
//! A path ends at its agent's goal and the agent stays there for ever after, so a finished agent
//! still conflicts. Every split below is *sound for optimality*: each valid plan satisfies the
//! constraints of at least one child, so the optimal plan survives in some subtree (the argument
//! of Sharon et al. 2015, Theorem 1), and each child's constraint is violated by the current path
//! of its agent, so the same conflict cannot recur in that child.
//!
//! - **Vertex conflict** (`a`, `b`, v, t): both at v at t. Children: (a not at v at t),
//!   (b not at v at t). A valid plan never has both agents at v at t, so it satisfies one.
//! - **Swap conflict** (standard semantics; `a` moves u -> v and `b` moves v -> u, arriving at t).
//!   Children: (a not u -> v at t), (b not v -> u at t). A valid plan has no swap, so at least
//!   one of the two moves is absent from it.
//! - **Enter-occupied conflict** (m2u; `a` enters v at t while `b` was at v at t - 1).
//!   Children: (a not at v at t), (b not at v at t - 1) -- two vertex constraints. Sound: in a
//!   valid m2u plan where b is at v at t - 1, a is not at v at t: it would either have been at v
//!   at t - 1 already (sharing v with b) or have entered a vertex occupied at t - 1. So every
//!   valid plan satisfies one of the children. (A's constraint is stronger than "a does not
//!   *enter* v at t", which is what keeps it a plain vertex constraint; it loses no valid plan.)
//!   This conflict also covers following, swaps and rotations, which m2u forbids. CBS splits
//!   it more strongly, both agents off v for [t - 1, t] ([`crate::m2u_split`], with its own
//!   soundness argument); this split is the one [`Conflict::split`] gives.
//! - **Delay conflict** (K-robust CBS, Atzmon, Stern, Felner, Wagner, Barták and Zhou 2018,
//!   "Robust Multi-Agent Path Finding", SoCS; the validator's `k_robust` check): `a` at v at
//!   t0 and `b` at v at t with t - K <= t0 <= t. Children: (a not at v at any time in
//!   [t - K, t + K], a range constraint), (b not at v at t). Sound: in a valid K-robust plan
//!   either b is not at v at t, or it is and then no other agent is at v within K steps of t.
//!   With K >= 1 these conflicts include every vertex, swap and m2u enter-occupied conflict (a
//!   swap or an entry into a just-vacated vertex puts two agents at one vertex one step apart),
//!   so they are the only ones CBS looks for.
//! - **Target conflict** (target reasoning, Li, Gange, Harabor, Stuckey, Ma and Koenig 2020,
//!   "New Techniques for Pairwise Symmetry Breaking in Multi-Agent Path Finding", ICAPS): one of
//!   the conflicts above where one agent `a` is already resting at its goal g for ever (its path
//!   has ended at g by the conflict's time s; s = t for a vertex conflict, s = t - 1 when `a` is
//!   the occupant of an m2u enter-occupied conflict). Children: (a's last arrival at g is after
//!   s: [`Constraint::FinishAfter`]), (the other agent is never at g at any time >= s:
//!   [`Constraint::VertexFrom`]). Sound in both semantics: in a valid plan either a's last
//!   arrival is after s, or a is at g at every time >= s and then no other agent may be at g at
//!   any such time (a vertex conflict in both semantics). Both constraints are violated by the
//!   current paths, so the conflict does not recur. One split replaces the up to (cost of the
//!   other agent) splits plain CBS needs to push the goal past all of the other's visits.

use crate::constraints::Constraint;
use ozomapf_core::{Semantics, VertexId};

/// What two agents do wrong, at time `t` (an arrival time for moves).
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ConflictKind {
    /// Both agents at `v` at `t`.
    Vertex { v: VertexId },
    /// `a` moves `u -> v` while `b` moves `v -> u`, arriving at `t` (standard).
    Swap { u: VertexId, v: VertexId },
    /// `a` enters `v` at `t`, which `b` occupied at `t - 1` (m2u).
    EnterOccupied { v: VertexId },
    /// K-robustness: `a` is at `v` at `t0` and `b` at `v` at `t`, `t - k <= t0 <= t`.
    Delay { v: VertexId, t0: u32, k: u32 },
}

/// A conflict between agents `a` and `b` at time `t`.
#[derive(Copy, Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Conflict {
    pub t: u32,
    pub a: usize,
    pub b: usize,
    pub kind: ConflictKind,
}

impl Conflict {
    /// The split of target reasoning when the conflict is a target conflict (see the module
    /// doc): `path_len(i)` is the number of steps of agent i's path (its cost + 1) and `goal(i)`
    /// its goal. Else [`Conflict::split`].
    pub fn split_target(
        &self,
        path_len: impl Fn(usize) -> usize,
        goal: impl Fn(usize) -> VertexId,
    ) -> [(usize, Constraint); 2] {
        let finished = |i: usize, v: VertexId, s: u32| goal(i) == v && path_len(i) <= s as usize + 1;
        match self.kind {
            ConflictKind::Vertex { v } => {
                let t = self.t;
                if finished(self.a, v, t) {
                    return [(self.a, Constraint::FinishAfter { t }), (self.b, Constraint::VertexFrom { v, t })];
                }
                if finished(self.b, v, t) {
                    return [(self.a, Constraint::VertexFrom { v, t }), (self.b, Constraint::FinishAfter { t })];
                }
            }
            ConflictKind::EnterOccupied { v } => {
                let s = self.t - 1;
                if finished(self.b, v, s) {
                    return [(self.a, Constraint::VertexFrom { v, t: s }), (self.b, Constraint::FinishAfter { t: s })];
                }
            }
            ConflictKind::Swap { .. } | ConflictKind::Delay { .. } => {}
        }
        self.split()
    }

    /// The two children of a split: (agent, constraint) for each, `a`'s first.
    pub fn split(&self) -> [(usize, Constraint); 2] {
        let t = self.t;
        match self.kind {
            ConflictKind::Vertex { v } => {
                [(self.a, Constraint::Vertex { v, t }), (self.b, Constraint::Vertex { v, t })]
            }
            ConflictKind::Swap { u, v } => {
                [(self.a, Constraint::Edge { from: u, to: v, t }), (self.b, Constraint::Edge { from: v, to: u, t })]
            }
            ConflictKind::EnterOccupied { v } => {
                [(self.a, Constraint::Vertex { v, t }), (self.b, Constraint::Vertex { v, t: t - 1 })]
            }
            ConflictKind::Delay { v, k, .. } => [
                (self.a, Constraint::Range { v, t0: t.saturating_sub(k), t1: t + k }),
                (self.b, Constraint::Vertex { v, t }),
            ],
        }
    }
}

#[inline]
fn at(path: &[VertexId], t: usize) -> VertexId {
    path[t.min(path.len() - 1)]
}

/// Finds conflicts between paths, reusing its buffers.
#[derive(Default)]
pub struct ConflictFinder {
    /// Per vertex, 1 + the last agent placed at it now (0: none).
    now: Vec<u32>,
    /// Per vertex, 1 + the last agent at it at the previous step.
    prev: Vec<u32>,
    /// Per agent, 1 + the agent placed before it at the same vertex now / at the previous step.
    link_now: Vec<u32>,
    link_prev: Vec<u32>,
}

impl ConflictFinder {
    pub fn new(num_vertices: usize) -> ConflictFinder {
        ConflictFinder { now: vec![0; num_vertices], prev: vec![0; num_vertices], ..ConflictFinder::default() }
    }

    /// Conflicts in the paths, sorted (earliest time first). With `limit`, stops after that many.
    /// Empty exactly when the paths form a valid plan under `semantics` (given distinct starts).
    /// Every pair of agents in conflict at a time has its conflicts there reported (so that
    /// [`ConflictFinder::find_for`] can update the list when one path changes).
    pub fn find<P: AsRef<[VertexId]>>(&mut self, paths: &[P], semantics: Semantics, limit: usize) -> Vec<Conflict> {
        let mut out = Vec::new();
        let k = paths.len();
        self.link_now.clear();
        self.link_now.resize(k, 0);
        self.link_prev.clear();
        self.link_prev.resize(k, 0);
        let horizon = paths.iter().map(|p| p.as_ref().len()).max().unwrap_or(1) - 1;
        for (i, p) in paths.iter().enumerate() {
            let v = p.as_ref()[0] as usize;
            self.link_prev[i] = self.prev[v];
            self.prev[v] = i as u32 + 1;
        }
        'time: for t in 1..=horizon {
            for (i, p) in paths.iter().enumerate() {
                let v = at(p.as_ref(), t) as usize;
                let mut other = self.now[v];
                while other != 0 {
                    let j = other as usize - 1;
                    out.push(Conflict { t: t as u32, a: j, b: i, kind: ConflictKind::Vertex { v: v as VertexId } });
                    other = self.link_now[j];
                }
                self.link_now[i] = self.now[v];
                self.now[v] = i as u32 + 1;
            }
            for (i, p) in paths.iter().enumerate() {
                let (u, v) = (at(p.as_ref(), t - 1), at(p.as_ref(), t));
                if u == v {
                    continue;
                }
                match semantics {
                    Semantics::Standard => {
                        let mut other = self.now[u as usize];
                        while other != 0 {
                            let j = other as usize - 1;
                            if j > i && at(paths[j].as_ref(), t - 1) == v {
                                out.push(Conflict { t: t as u32, a: i, b: j, kind: ConflictKind::Swap { u, v } });
                            }
                            other = self.link_now[j];
                        }
                    }
                    Semantics::M2u => {
                        let mut other = self.prev[v as usize];
                        while other != 0 {
                            let j = other as usize - 1;
                            out.push(Conflict { t: t as u32, a: i, b: j, kind: ConflictKind::EnterOccupied { v } });
                            other = self.link_prev[j];
                        }
                    }
                }
            }
            if out.len() >= limit {
                break 'time;
            }
            for p in paths {
                self.prev[at(p.as_ref(), t - 1) as usize] = 0;
            }
            std::mem::swap(&mut self.now, &mut self.prev);
            std::mem::swap(&mut self.link_now, &mut self.link_prev);
        }
        self.clear(paths);
        out.sort_unstable();
        out.truncate(limit);
        out
    }

    /// Appends to `out` the conflicts between path `agent` and every other path, as
    /// [`ConflictFinder::find`] reports them: with the conflicts of the other pairs, the
    /// conflicts of the paths after `agent`'s path changed (given distinct goals, so that two
    /// paths that have both ended do not conflict any more). O(k * makespan), no allocation.
    pub fn find_for<P: AsRef<[VertexId]>>(
        &self,
        paths: &[P],
        agent: usize,
        semantics: Semantics,
        out: &mut Vec<Conflict>,
    ) {
        let pa = paths[agent].as_ref();
        for (j, pj) in paths.iter().enumerate() {
            if j == agent {
                continue;
            }
            let pj = pj.as_ref();
            let horizon = pa.len().max(pj.len()) - 1;
            let (lo, hi) = (agent.min(j), agent.max(j));
            for t in 1..=horizon {
                let (a0, a1, b0, b1) = (at(pa, t - 1), at(pa, t), at(pj, t - 1), at(pj, t));
                if a1 == b1 {
                    out.push(Conflict { t: t as u32, a: lo, b: hi, kind: ConflictKind::Vertex { v: a1 } });
                }
                match semantics {
                    Semantics::Standard => {
                        if a0 != a1 && a0 == b1 && a1 == b0 {
                            let (u, v) = if lo == agent { (a0, a1) } else { (b0, b1) };
                            out.push(Conflict { t: t as u32, a: lo, b: hi, kind: ConflictKind::Swap { u, v } });
                        }
                    }
                    Semantics::M2u => {
                        if a0 != a1 && a1 == b0 {
                            out.push(Conflict {
                                t: t as u32,
                                a: agent,
                                b: j,
                                kind: ConflictKind::EnterOccupied { v: a1 },
                            });
                        }
                        if b0 != b1 && b1 == a0 {
                            out.push(Conflict {
                                t: t as u32,
                                a: j,
                                b: agent,
                                kind: ConflictKind::EnterOccupied { v: b1 },
                            });
                        }
                    }
                }
            }
        }
    }

    /// K-robust conflicts (`k >= 1`): pairs of agents at one vertex within `k` steps of each
    /// other, earliest (by the later time) first. Empty exactly when the paths are a valid
    /// K-robust plan (given distinct starts), in either semantics.
    pub fn find_k_robust<P: AsRef<[VertexId]>>(&mut self, paths: &[P], k: u32) -> Vec<Conflict> {
        let mut out = Vec::new();
        let horizon = paths.iter().map(|p| p.as_ref().len()).max().unwrap_or(1) - 1;
        // Per vertex: `now` = 1 + the latest agent there, `prev` = its time; `second`: the latest
        // other agent there and its time (as long as one is recorded for the vertex).
        let mut second: crate::hashing::FxHashMap<VertexId, (usize, u32)> = Default::default();
        for t in 0..=horizon {
            for (i, p) in paths.iter().enumerate() {
                let v = at(p.as_ref(), t);
                let top = self.now[v as usize];
                let other = match top {
                    0 => None,
                    j if j as usize - 1 != i => Some((j as usize - 1, self.prev[v as usize])),
                    _ => second.get(&v).copied(),
                };
                if let Some((j, tj)) = other {
                    if t as u32 - tj <= k {
                        let kind = ConflictKind::Delay { v, t0: tj, k };
                        out.push(Conflict { t: t as u32, a: j, b: i, kind });
                    }
                }
                if top != 0 && top as usize - 1 != i {
                    second.insert(v, (top as usize - 1, self.prev[v as usize]));
                }
                self.now[v as usize] = i as u32 + 1;
                self.prev[v as usize] = t as u32;
            }
        }
        self.clear(paths);
        out
    }

    /// Leaves both buffers all-zero for the next call.
    fn clear<P: AsRef<[VertexId]>>(&mut self, paths: &[P]) {
        for p in paths {
            for &v in p.as_ref() {
                self.now[v as usize] = 0;
                self.prev[v as usize] = 0;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The incremental update (the other pairs' conflicts plus [`ConflictFinder::find_for`])
    /// gives exactly the conflicts found anew, in both semantics, on random paths (not moves
    /// along a graph: the finder does not care) with distinct starts and distinct goals.
    #[test]
    fn find_for_agrees_with_find() {
        let mut state = 7u64;
        let mut next = |m: u64| {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 33) % m
        };
        let mut finder = ConflictFinder::new(6);
        let mut seen = 0;
        for _ in 0..2000 {
            let k = 2 + next(4) as usize;
            let mut starts: Vec<VertexId> = (0..6).collect();
            for i in (1..6).rev() {
                starts.swap(i, next(i as u64 + 1) as usize);
            }
            let mut goals: Vec<VertexId> = (0..6).collect();
            for i in (1..6).rev() {
                goals.swap(i, next(i as u64 + 1) as usize);
            }
            // Distinct starts and distinct goals, as in every instance.
            let paths: Vec<Vec<VertexId>> = (0..k)
                .map(|i| {
                    let len = next(6) as usize;
                    let middle = (0..len).map(|_| next(6) as VertexId);
                    std::iter::once(starts[i]).chain(middle).chain(std::iter::once(goals[i])).collect()
                })
                .collect();
            for semantics in [Semantics::Standard, Semantics::M2u] {
                let all = finder.find(&paths, semantics, usize::MAX);
                seen += all.len();
                for agent in 0..k {
                    let mut inc: Vec<Conflict> = all.iter().filter(|c| c.a != agent && c.b != agent).copied().collect();
                    finder.find_for(&paths, agent, semantics, &mut inc);
                    inc.sort_unstable();
                    assert_eq!(inc, all, "{paths:?} {semantics} agent {agent}");
                }
            }
        }
        assert!(seen > 1000);
    }
}
