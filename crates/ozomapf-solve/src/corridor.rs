//! Corridor reasoning (Li, Gange, Harabor, Stuckey, Ma and Koenig 2020, "New Techniques for
//! Pairwise Symmetry Breaking in Multi-Agent Path Finding", ICAPS; also Li, Harabor, Stuckey and
//! Koenig 2021, "Pairwise symmetry reasoning for multi-agent path finding search", AIJ 301).
//!
//! Two agents meeting head-on in a corridor (a chain of vertices of degree two) can only resolve
//! the conflict by one of them waiting for the other to leave it (or going around), which plain
//! CBS discovers by one split per time step. A corridor split forbids, in one child, agent `a1`
//! to be at its exit e2 of the corridor in the time range [0, r1], and in the other agent `a2` to
//! be at its exit e1 (`a1`'s entry) in [0, r2] ([`Constraint::Range`]), with
//!
//!   r1 = min(t1'(e2) - 1, t2(e1) + k),   r2 = min(t2'(e1) - 1, t1(e2) + k),
//!
//! k the corridor's length (steps from e1 to e2), ti(e) the earliest time agent i can be at e
//! under its constraints (a space-time search, [`earliest_arrival`]), and ti'(e) a lower bound on
//! when agent i can reach e without passing through the corridor's inner vertices (BFS distance
//! from its start with them removed; none: infinite).
//!
//! **Soundness** (standard and m2u: it only needs that two agents may neither share a vertex nor
//! swap). Neither agent starts inside the corridor. Suppose a plan has `a1` at e2 at some
//! T1 <= r1 and `a2` at e1 at some T2 <= r2. As T1 < t1'(e2), `a1` cannot have reached e2 by then
//! without crossing the corridor (a visit to the inner vertices that enters and leaves at one end
//! can be replaced by waiting there), so it crosses from e1 (last there at L1) to e2 (first there
//! at F1 <= T1) through the inner vertices, F1 - L1 >= k; likewise `a2` from e2 (at L2) to e1 (at
//! F2 <= T2). Then L1 <= F1 - k <= t2(e1) <= F2 and L2 <= t1(e2) <= F1, so on the common time
//! interval [max(L1, L2), min(F1, F2)] the position of `a1` along the corridor minus that of `a2`
//! goes from <= 0 to >= 0 in steps of at most two: they meet at a vertex or swap along an edge.
//! So every valid plan satisfies one child. Both ranges are checked to forbid the current paths'
//! exits, so the conflict does not recur.
//!
//! (The split is sound for the node's subtree: every plan in it satisfies the node's
//! constraints, so ti(e) bounds its agents' arrivals. ti'(e) is weaker than the paper's, which
//! searches under the constraints too, never unsound.)

use crate::conflicts::{Conflict, ConflictKind};
use crate::constraints::{Constraint, ConstraintTable};
use crate::graph::Graph;
use crate::hashing::FxHashMap;
use crate::mdd::Mdd;
use ozomapf_core::VertexId;
use std::collections::VecDeque;

const INF: u32 = u32::MAX;

/// Distances the corridor splits need, cached for one solve (shared by its sub-searches).
#[derive(Default)]
pub struct CorridorCache {
    /// (from, to, the corridor's least inner vertex or `INF` for the whole graph) -> distance.
    dist: FxHashMap<(VertexId, VertexId, VertexId), u32>,
    /// BFS scratch: per vertex the stamp of the search that reached it, and its distance.
    seen: Vec<u32>,
    d: Vec<u32>,
    stamp: u32,
    queue: VecDeque<VertexId>,
}

/// A corridor around a vertex: its two ends and its inner vertices (degree two, in order from
/// `ends[0]`).
struct Corridor {
    ends: [VertexId; 2],
    inner: Vec<VertexId>,
}

impl Corridor {
    /// The maximal chain of degree-two vertices through `v` (itself of degree two).
    fn around(graph: &Graph, v: VertexId) -> Option<Corridor> {
        let nb = graph.neighbours(v);
        if nb.len() != 2 {
            return None;
        }
        let mut halves = [Vec::new(), Vec::new()];
        let mut ends = [v; 2];
        for side in 0..2 {
            let (mut prev, mut cur) = (v, nb[side]);
            loop {
                if cur == v {
                    return None; // a ring of degree-two vertices
                }
                let n = graph.neighbours(cur);
                if n.len() != 2 {
                    break;
                }
                halves[side].push(cur);
                let next = if n[0] == prev { n[1] } else { n[0] };
                (prev, cur) = (cur, next);
            }
            ends[side] = cur;
        }
        if ends[0] == ends[1] {
            return None;
        }
        let mut inner: Vec<VertexId> = halves[0].iter().rev().copied().collect();
        inner.push(v);
        inner.extend(&halves[1]);
        Some(Corridor { ends, inner })
    }

    /// Steps from one end to the other through the corridor.
    fn len(&self) -> u32 {
        self.inner.len() as u32 + 1
    }

    fn key(&self) -> VertexId {
        self.inner.iter().copied().min().unwrap_or(INF)
    }
}

impl CorridorCache {
    /// BFS distance from `from` to `to`, avoiding `corridor`'s inner vertices when given.
    fn distance(&mut self, graph: &Graph, from: VertexId, to: VertexId, corridor: Option<&Corridor>) -> u32 {
        let key = (from, to, corridor.map_or(INF, Corridor::key));
        if let Some(&d) = self.dist.get(&key) {
            return d;
        }
        let n = graph.num_vertices();
        if self.seen.len() != n {
            self.seen = vec![0; n];
            self.d = vec![0; n];
            self.stamp = 0;
        }
        self.stamp = self.stamp.wrapping_add(1);
        if self.stamp == 0 {
            self.seen.iter_mut().for_each(|s| *s = 0);
            self.stamp = 1;
        }
        let stamp = self.stamp;
        if let Some(c) = corridor {
            for &u in &c.inner {
                self.seen[u as usize] = stamp; // removed
                self.d[u as usize] = INF;
            }
        }
        let mut found = INF;
        if self.seen[from as usize] != stamp {
            self.queue.clear();
            self.seen[from as usize] = stamp;
            self.d[from as usize] = 0;
            self.queue.push_back(from);
            while let Some(u) = self.queue.pop_front() {
                let du = self.d[u as usize];
                if u == to {
                    found = du;
                    break;
                }
                for &w in graph.neighbours(u) {
                    if self.seen[w as usize] != stamp {
                        self.seen[w as usize] = stamp;
                        self.d[w as usize] = du + 1;
                        self.queue.push_back(w);
                    }
                }
            }
        }
        self.dist.insert(key, found);
        found
    }
}

#[inline]
fn at(path: &[VertexId], t: usize) -> VertexId {
    path[t.min(path.len() - 1)]
}

/// The corridor split of conflict `c` between the paths `pa` (of `c.a`) and `pb` (of `c.b`), if
/// the conflict is a head-on one inside a corridor. `earliest(i, e, limit)` is a lower bound on
/// when agent `c.a` (i = 0) or `c.b` (i = 1) can first be at `e` under its constraints, given
/// that its current path is there at `limit` (see [`earliest_arrival`]).
pub fn find(
    graph: &Graph,
    cache: &mut CorridorCache,
    c: &Conflict,
    pa: &[VertexId],
    pb: &[VertexId],
    mut earliest: impl FnMut(usize, VertexId, u32) -> u32,
) -> Option<[(usize, Constraint); 2]> {
    let v = match c.kind {
        ConflictKind::Vertex { v } | ConflictKind::EnterOccupied { v } => v,
        ConflictKind::Swap { u, v } => {
            if graph.neighbours(v).len() == 2 {
                v
            } else {
                u
            }
        }
        ConflictKind::Delay { .. } => return None,
    };
    let corridor = Corridor::around(graph, v)?;
    let (sa, sb) = (pa[0], pb[0]);
    if corridor.inner.contains(&sa) || corridor.inner.contains(&sb) {
        return None;
    }
    let t = c.t as usize;
    // The end an agent last visited before t, and the one it next visits from t on, with the
    // time of that visit.
    let ends = corridor.ends;
    let entry = |p: &[VertexId]| (0..t).rev().map(|s| at(p, s)).find(|u| ends.contains(u));
    let exit = |p: &[VertexId]| (t..p.len()).find(|&s| ends.contains(&p[s])).map(|s| (p[s], s as u32));
    let (ina, (outa, fa)) = (entry(pa)?, exit(pa)?);
    let (inb, (outb, fb)) = (entry(pb)?, exit(pb)?);
    if ina == outa || inb == outb || ina != outb {
        return None; // not crossing, or in the same direction
    }
    let (e1, e2) = (ina, outa);
    let k = corridor.len();
    let bypass_a = cache.distance(graph, sa, e2, Some(&corridor));
    let bypass_b = cache.distance(graph, sb, e1, Some(&corridor));
    // Cheap rejections first: r1 < bypass_a, and the earliest arrivals are at least the
    // distances.
    if fa >= bypass_a
        || fb >= bypass_b
        || bypass_a <= cache.distance(graph, sa, e2, None)
        || bypass_b <= cache.distance(graph, sb, e1, None)
    {
        return None;
    }
    // The agents' current paths first reach the exits at fa and fb (after t); they may have
    // been there before.
    let first = |p: &[VertexId], e: VertexId| p.iter().position(|&u| u == e).map_or(INF, |s| s as u32);
    let lb_a = earliest(0, e2, first(pa, e2));
    let lb_b = earliest(1, e1, first(pb, e1));
    // As CBSH2-RTC: only a true head-on meeting (neither agent can be through before the other
    // enters) with no bypass as short.
    if lb_a.abs_diff(lb_b) > k || bypass_a <= lb_a || bypass_b <= lb_b {
        return None;
    }
    let r1 = bypass_a.saturating_sub(1).min(lb_b.saturating_add(k));
    let r2 = bypass_b.saturating_sub(1).min(lb_a.saturating_add(k));
    if fa > r1 || fb > r2 {
        return None; // a range would not forbid the current path's exit
    }
    Some([(c.a, Constraint::Range { v: e2, t0: 0, t1: r1 }), (c.b, Constraint::Range { v: e1, t0: 0, t1: r2 })])
}

/// Scratch space for [`earliest_arrival`].
#[derive(Default)]
pub struct ArrivalScratch {
    mark: Vec<u32>,
    stamp: u32,
    now: Vec<VertexId>,
    next: Vec<VertexId>,
}

/// The earliest time at most `limit` at which an agent starting at `start` can be at `target`
/// under `constraints` (a space-time breadth-first search; `limit` when it is not found by then,
/// which the caller guarantees does not happen before: its current path is there at `limit`).
pub fn earliest_arrival(
    graph: &Graph,
    constraints: &ConstraintTable,
    start: VertexId,
    target: VertexId,
    limit: u32,
    s: &mut ArrivalScratch,
) -> u32 {
    if start == target {
        return 0;
    }
    let n = graph.num_vertices();
    if s.mark.len() != n {
        s.mark = vec![0; n];
        s.stamp = 0;
    }
    s.now.clear();
    s.now.push(start);
    for t in 1..=limit {
        s.stamp = s.stamp.wrapping_add(1);
        if s.stamp == 0 {
            s.mark.iter_mut().for_each(|m| *m = 0);
            s.stamp = 1;
        }
        s.next.clear();
        for &u in &s.now {
            let nb = graph.neighbours(u);
            for k in 0..=nb.len() {
                let w = if k == nb.len() { u } else { nb[k] };
                if s.mark[w as usize] == s.stamp || constraints.move_forbidden(u, w, t) {
                    continue;
                }
                if w == target {
                    return t;
                }
                s.mark[w as usize] = s.stamp;
                s.next.push(w);
            }
        }
        std::mem::swap(&mut s.now, &mut s.next);
    }
    limit
}

/// True when every path of `mdd` (an agent's shortest paths, resting at its goal after the last
/// level) is at `v` at some time in `0..=t1`: then the range constraint raises the agent's cost.
/// (Edge constraints are not consulted, so a `false` may be wrong, never a `true`.)
pub fn range_raises(graph: &Graph, mdd: &Mdd, v: VertexId, t1: u32) -> bool {
    let last = mdd.len() as u32 - 1;
    let goal = mdd.level(last)[0];
    if goal == v && t1 > last {
        return true;
    }
    let mut reach: Vec<VertexId> = mdd.level(0).iter().copied().filter(|&u| u != v).collect();
    for s in 1..=last {
        let forbidden = |u: VertexId| u == v && s <= t1;
        reach = mdd
            .level(s)
            .iter()
            .copied()
            .filter(|&w| !forbidden(w) && reach.iter().any(|&u| u == w || graph.neighbours(w).contains(&u)))
            .collect();
        if reach.is_empty() {
            return true;
        }
    }
    reach.is_empty()
}
