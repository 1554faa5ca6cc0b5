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
//!
//! **Target-corridor split** ([`find_target`]; the corridor-target conflicts of Li et al. 2021,
//! AIJ). The corridor's inner vertex g, at distance dz from end z along it, is the goal
//! of agent `m`; the other agent `o` crosses the corridor in its current path, leaving it at the
//! end X. Neither starts inside the corridor. Children: (m's last arrival at g is after L:
//! [`Constraint::FinishAfter`]) and (o not at X in [0, R]: a range constraint), with
//!
//!   L = min over both ends z of max(tm(z) - 1, to(z)) + dz,   R = to'(X) - 1,
//!
//! ti(z) lower bounds on when agent i can first be at z under its constraints and to'(X) the BFS
//! distance from o's start to X with the corridor's inner vertices removed (none: R infinite, and
//! the second child keeps o off X for ever).
//!
//! **Soundness** (both semantics: only vertex sharing and swaps are used). Take a valid plan with
//! m's last arrival at g at a_m <= L (m at g at every time >= a_m) and o at X at some T <= R.
//! As T < to'(X), o crosses the corridor by T (as above): at the other end Y at L_o, on inner
//! vertices during (L_o, F), at X at F <= T. It passes g at some s in (L_o, F), so s < a_m (m is
//! at g from a_m on); let s be its last visit to g before F: o is between g and X during (s, F).
//! Two agents on the corridor's vertices, moving along it, keep their order (meeting needs a
//! shared vertex or a swap). m does not start inside, so it last enters the corridor before a_m
//! at an end Z at some e, and is on inner vertices during (e, a_m]. Suppose Z = Y and e < L_o,
//! or Z = X and e < F. Then from max(e, L_o) on m is on the corridor ahead of o (nearer X: inside
//! while o is at Y, or at X while o is inside), so it stays ahead while both are on it: if
//! a_m < F, m is at g at a_m behind o (o is between g and X): impossible; if a_m >= F, at F - 1
//! o is next to X and m, ahead, at X (or moving from X into o's place): impossible too. So
//! e > L_o >= to(Y) if Z = Y, or e > F >= to(X) if Z = X (e = L_o or e = F shares the end with
//! o), and e >= tm(Z) in both cases: a_m >= e + dZ >= max(tm(Z), to(Z) + 1) + dZ > L, a
//! contradiction. So every valid plan satisfies one
//! child. L >= m's cost and R >= o's current arrival at X are checked, so both children forbid
//! the current paths. (CBSH2-RTC also puts a length constraint "m is at g from L on" in the
//! second child; ozomapf's children carry one constraint each, which loses no plan.)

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

/// The vertex of conflict `c` a corridor is looked for around (the degree-two one of a swap).
fn conflict_vertex(graph: &Graph, c: &Conflict) -> Option<VertexId> {
    match c.kind {
        ConflictKind::Vertex { v } | ConflictKind::EnterOccupied { v } => Some(v),
        ConflictKind::Swap { u, v } => Some(if graph.neighbours(v).len() == 2 { v } else { u }),
        ConflictKind::Delay { .. } => None,
    }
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
    let corridor = Corridor::around(graph, conflict_vertex(graph, c)?)?;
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

/// The target-corridor split of conflict `c` (see the module doc), if the corridor around it
/// holds the goal of one agent `m` and the other, `o`, crosses the corridor: children
/// (m, [`Constraint::FinishAfter`] { L }) and (o, [`Constraint::Range`] on its exit end X over
/// [0, R], or [`Constraint::VertexFrom`] X from 0 when R is infinite: no bypass). `paths` and
/// `goals` are those of `c.a` and `c.b`; `earliest` as for [`find`].
pub fn find_target(
    graph: &Graph,
    cache: &mut CorridorCache,
    c: &Conflict,
    paths: [&[VertexId]; 2],
    goals: [VertexId; 2],
    mut earliest: impl FnMut(usize, VertexId, u32) -> u32,
) -> Option<[(usize, Constraint); 2]> {
    let corridor = Corridor::around(graph, conflict_vertex(graph, c)?)?;
    if corridor.inner.contains(&paths[0][0]) || corridor.inner.contains(&paths[1][0]) {
        return None;
    }
    let t = c.t as usize;
    let ends = corridor.ends;
    let k = corridor.len();
    let agents = [c.a, c.b];
    for m in 0..2 {
        let o = 1 - m;
        // The goal's distance from ends[0] along the corridor (it is an inner vertex).
        let Some(j) = corridor.inner.iter().position(|&u| u == goals[m]) else { continue };
        let to_goal = [j as u32 + 1, k - (j as u32 + 1)];
        let (pm, po) = (paths[m], paths[o]);
        // o's current path crosses the corridor around t: from the end it last visited before t
        // to the other one, at which it is first at fx >= t.
        let Some(entry) = (0..t).rev().map(|s| at(po, s)).find(|u| ends.contains(u)) else { continue };
        let Some((x, fx)) = (t..po.len()).find(|&s| ends.contains(&po[s])).map(|s| (po[s], s as u32)) else {
            continue;
        };
        if entry == x {
            continue;
        }
        let bypass = cache.distance(graph, po[0], x, Some(&corridor));
        // R = bypass - 1 must forbid the current exit; a bypass as short as the corridor gives a
        // range that never raises the cost (a plain or target split does as well).
        if fx >= bypass || bypass <= cache.distance(graph, po[0], x, None) {
            continue;
        }
        // A lower bound on agent i's first arrival at z: the space-time search up to its current
        // path's first visit, or (cheaper, no search) the plain distance when the path never
        // gets there.
        let mut arrival = |i: usize, p: &[VertexId], z: VertexId| match p.iter().position(|&u| u == z) {
            Some(s) => earliest(i, z, s as u32),
            None => cache.distance(graph, p[0], z, None),
        };
        let mut l = INF;
        for (side, &z) in ends.iter().enumerate() {
            let tm = arrival(m, pm, z);
            let to = arrival(o, po, z);
            l = l.min(tm.saturating_sub(1).max(to).saturating_add(to_goal[side]));
        }
        // FinishAfter { L } must forbid m's current path (which rests at its goal from its cost).
        if l < pm.len() as u32 - 1 {
            continue;
        }
        // No bypass at all: R is infinite, o is never at X.
        let keep_out = if bypass == INF {
            Constraint::VertexFrom { v: x, t: 0 }
        } else {
            Constraint::Range { v: x, t0: 0, t1: bypass - 1 }
        };
        return Some([(agents[m], Constraint::FinishAfter { t: l }), (agents[o], keep_out)]);
    }
    None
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

#[cfg(test)]
mod tests {
    use super::*;
    use ozomapf_core::{Cell, Grid};

    /// A 7x3 grid whose middle row is a corridor from (0, 1) to (6, 1) (top and bottom rows
    /// blocked between the end columns), its vertex ids and its graph.
    fn corridor_grid(bypass: bool) -> (Grid, Graph) {
        let mut grid = Grid::open(7, 3);
        for x in 1..6 {
            grid.set_blocked(Cell::new(x, 0), true);
            if bypass {
                grid.add_wall(Cell::new(x, 1), Cell::new(x, 2));
            } else {
                grid.set_blocked(Cell::new(x, 2), true);
            }
        }
        let graph = Graph::new(&grid);
        (grid, graph)
    }

    fn path(grid: &Grid, cells: &[(i32, i32)]) -> Vec<VertexId> {
        cells.iter().map(|&(x, y)| grid.vertex(Cell::new(x, y)).expect("free")).collect()
    }

    /// Agent 0 rests at its goal (3, 1) inside the corridor from t = 4; agent 1 crosses it to
    /// (6, 2) and meets it there at t = 5. The split: agent 0 finishes after L, agent 1 is kept
    /// off the far end (6, 1); L and R as the module doc gives them with exact arrival times.
    #[test]
    fn target_corridor_split_on_a_goal_inside_a_corridor() {
        for bypass in [false, true] {
            let (grid, graph) = corridor_grid(bypass);
            let m = path(&grid, &[(0, 0), (0, 1), (1, 1), (2, 1), (3, 1)]);
            let o = path(&grid, &[(0, 2), (0, 2), (0, 1), (1, 1), (2, 1), (3, 1), (4, 1), (5, 1), (6, 1), (6, 2)]);
            let g = grid.vertex(Cell::new(3, 1)).unwrap();
            let c = Conflict { t: 5, a: 0, b: 1, kind: ConflictKind::Vertex { v: g } };
            let mut cache = CorridorCache::default();
            let mut scratch = ArrivalScratch::default();
            let free = ConstraintTable::new(0);
            let starts = [m[0], o[0]];
            let earliest =
                |i: usize, e: VertexId, limit: u32| earliest_arrival(&graph, &free, starts[i], e, limit, &mut scratch);
            let split = find_target(&graph, &mut cache, &c, [&m, &o], [g, o[o.len() - 1]], earliest);
            let exit = grid.vertex(Cell::new(6, 1)).unwrap();
            // Ends (0, 1): tm 1, to 1, 3 steps to g; (6, 1): tm 7, to 7, 3 steps: L = min(4, 10).
            // No bypass: R infinite. With the bypass (along the bottom row, 7 steps to (6, 1), as
            // many as through the corridor) no split: R = 6 would not forbid o's exit at 8.
            let keep_out = Constraint::VertexFrom { v: exit, t: 0 };
            let expected = (!bypass).then_some([(0, Constraint::FinishAfter { t: 4 }), (1, keep_out)]);
            assert_eq!(split, expected, "bypass {bypass}");
        }
    }

    /// No split when the goal is not inside the corridor or the other agent does not cross it.
    #[test]
    fn no_target_corridor_split_without_a_goal_inside_or_a_crossing() {
        let (grid, graph) = corridor_grid(false);
        let m = path(&grid, &[(0, 0), (0, 1), (1, 1), (2, 1), (3, 1)]);
        // The other agent turns back inside the corridor.
        let o = path(&grid, &[(0, 2), (0, 2), (0, 1), (1, 1), (2, 1), (3, 1), (2, 1), (1, 1), (0, 1), (0, 0)]);
        let g = grid.vertex(Cell::new(3, 1)).unwrap();
        let c = Conflict { t: 5, a: 0, b: 1, kind: ConflictKind::Vertex { v: g } };
        let free = ConstraintTable::new(0);
        let mut scratch = ArrivalScratch::default();
        let starts = [m[0], o[0]];
        let mut earliest =
            |i: usize, e: VertexId, limit: u32| earliest_arrival(&graph, &free, starts[i], e, limit, &mut scratch);
        let mut cache = CorridorCache::default();
        assert_eq!(find_target(&graph, &mut cache, &c, [&m, &o], [g, o[o.len() - 1]], &mut earliest), None);
        // Crossing, but neither goal inside the corridor.
        let o2 = path(&grid, &[(0, 2), (0, 2), (0, 1), (1, 1), (2, 1), (3, 1), (4, 1), (5, 1), (6, 1), (6, 2)]);
        let not_inside = grid.vertex(Cell::new(0, 0)).unwrap();
        let goals = [not_inside, o2[o2.len() - 1]];
        assert_eq!(find_target(&graph, &mut cache, &c, [&m, &o2], goals, &mut earliest), None);
    }
}
