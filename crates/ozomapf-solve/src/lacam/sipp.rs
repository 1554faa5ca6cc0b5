//! The refinement's single-agent planner in standard semantics: safe interval path planning
//! (SIPP, Phillips and Likhachev 2011) around the other agents' paths ([`Reservations`]). A
//! state is a vertex and one of its free intervals, reached at the earliest time; waiting is
//! implicit inside an interval, so a path that waits for others costs one state, not one per
//! time step as in [`super::st_astar`]. A move from `v` to `u` leaves `v` at the earliest time at
//! which `u` is free on arrival and no agent comes the other way (a swap). The agent must arrive
//! for good: in its goal's last interval, which never ends. Same answers as the space-time A*
//! (earliest arrival within `max_arrival`), fewer expansions.

use super::reservation::{Reservations, NOBODY};
use super::st_astar::Query;
use crate::hashing::FxHashMap;
use ozomapf_core::VertexId;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::time::Instant;

#[derive(Default)]
pub struct Sipp {
    /// (vertex, arrival time, end of its interval, parent index) of every node generated.
    nodes: Vec<(VertexId, u32, u32, u32)>,
    /// (f, nearer the goal first, later time first, node index).
    open: BinaryHeap<(Reverse<u32>, Reverse<u32>, u32, u32)>,
    /// (vertex, interval start) -> earliest arrival found.
    seen: FxHashMap<u64, u32>,
    intervals: Vec<(u32, u32)>,
    pub expanded: u64,
    pub calls: u64,
}

impl Sipp {
    /// A path (vertex at t = 0 ..= arrival) arriving by `q.max_arrival`, or `None`.
    pub fn search(&mut self, q: &Query<'_>, res: &Reservations) -> Option<Vec<VertexId>> {
        self.calls += 1;
        self.nodes.clear();
        self.open.clear();
        self.seen.clear();
        let free_from = res.free_from(q.goal);
        let h0 = q.dist.get(q.agent, q.start);
        if h0 > q.max_arrival || free_from > q.max_arrival || res.at(q.start, 0) != NOBODY {
            return None;
        }
        res.free_intervals(q.start, 0, 0, &mut self.intervals);
        let (_, hi0) = self.intervals[0];
        self.nodes.push((q.start, 0, hi0, u32::MAX));
        self.seen.insert((q.start as u64) << 32, 0);
        self.open.push((Reverse(h0.max(free_from)), Reverse(h0), 0, 0));
        let budget_end = self.expanded + q.max_expansions;
        while let Some((.., id)) = self.open.pop() {
            let (v, t, hi, _) = self.nodes[id as usize];
            if v == q.goal && hi == u32::MAX {
                return Some(self.path(id));
            }
            self.expanded += 1;
            if self.expanded >= budget_end
                || (self.expanded.is_multiple_of(1024) && q.deadline.is_some_and(|d| Instant::now() >= d))
            {
                return None;
            }
            let hv = q.dist.get(q.agent, v);
            for &u in q.graph.successors(v) {
                let h = q.dist.next_to(q.agent, v, hv, u);
                if (t + 1 + h).max(free_from) > q.max_arrival {
                    continue;
                }
                let latest = hi.saturating_add(1).min(q.max_arrival.saturating_sub(h));
                res.free_intervals(u, t + 1, latest, &mut self.intervals);
                for k in 0..self.intervals.len() {
                    let (lo_u, hi_u) = self.intervals[k];
                    // Leave v at `d`, arrive at d + 1 within [lo_u, hi_u] and by `latest`.
                    let mut d = t.max(lo_u.saturating_sub(1));
                    let mut found = None;
                    while d <= hi && d < hi_u && d < latest {
                        let a = res.at(u, d);
                        if a == NOBODY || res.at(v, d + 1) != a {
                            found = Some(d + 1);
                            break;
                        }
                        d += 1;
                    }
                    let Some(arrival) = found else { continue };
                    let f = (arrival + h).max(free_from);
                    if f > q.max_arrival {
                        continue;
                    }
                    let key = (u as u64) << 32 | lo_u as u64;
                    match self.seen.get(&key) {
                        Some(&best) if best <= arrival => continue,
                        _ => {
                            self.seen.insert(key, arrival);
                        }
                    }
                    self.nodes.push((u, arrival, hi_u, id));
                    self.open.push((Reverse(f), Reverse(h), arrival, self.nodes.len() as u32 - 1));
                }
            }
        }
        None
    }

    /// The path to node `id`, waits written out.
    fn path(&self, mut id: u32) -> Vec<VertexId> {
        let mut rev = Vec::new();
        loop {
            let (v, t, _, parent) = self.nodes[id as usize];
            if parent == u32::MAX {
                rev.push(v);
                break;
            }
            let (pv, pt, ..) = self.nodes[parent as usize];
            rev.push(v);
            for _ in pt + 1..t {
                rev.push(pv);
            }
            id = parent;
        }
        rev.reverse();
        rev
    }
}

#[cfg(test)]
mod tests {
    use super::super::rng::Rng;
    use super::super::st_astar::{may_step, SpaceTimeAstar};
    use super::super::Dist;
    use super::*;
    use crate::state_graph::StateGraph;
    use ozomapf_core::{Cell, Grid, Semantics};

    /// On random maps among random paths of others, SIPP arrives exactly when the space-time A*
    /// does (or neither finds a way), and its path is a legal standard-semantics walk.
    #[test]
    fn sipp_arrives_when_the_space_time_astar_does() {
        let mut rng = Rng::new(7);
        let mut found = 0;
        for _ in 0..300 {
            let mut grid = Grid::open(6, 5);
            for _ in 0..5 {
                grid.set_blocked(Cell::new(rng.below(6) as i32, rng.below(5) as i32), true);
            }
            let free: Vec<VertexId> = (0..30).filter(|&v| grid.is_free_vertex(v)).collect();
            let graph = StateGraph::grid(&grid);
            let mut res = Reservations::new(graph.num_vertices());
            let start = free[rng.below(free.len())];
            let goal = free[rng.below(free.len())];
            for a in 1..=(1 + rng.below(5)) {
                let mut v = free[rng.below(free.len())];
                let mut p = vec![v];
                for _ in 0..rng.below(12) {
                    let s = graph.successors(v);
                    if !s.is_empty() && rng.below(3) > 0 {
                        v = s[rng.below(s.len())];
                    }
                    p.push(v);
                }
                if p[0] != start && *p.last().unwrap() != goal {
                    res.add(a as u32, &p);
                }
            }
            if res.at(start, 0) != NOBODY {
                continue;
            }
            let dist = Dist::new(&graph, &[goal], &[start]);
            if dist.get(0, start) == u32::MAX {
                continue;
            }
            let q = Query {
                agent: 0,
                start,
                goal,
                max_arrival: 40,
                max_expansions: 1_000_000,
                semantics: Semantics::Standard,
                deadline: None,
                graph: &graph,
                dist: &dist,
            };
            let a = SpaceTimeAstar::default().search(&q, &res);
            let s = Sipp::default().search(&q, &res);
            assert_eq!(a.as_ref().map(Vec::len), s.as_ref().map(Vec::len), "{a:?} {s:?}");
            if let Some(p) = s {
                found += 1;
                assert_eq!((p[0], *p.last().unwrap()), (start, goal));
                for (t, w) in p.windows(2).enumerate() {
                    assert!(w[0] == w[1] || graph.successors(w[0]).contains(&w[1]));
                    assert!(may_step(&res, Semantics::Standard, w[0], w[1], t as u32), "{p:?} at {t}");
                }
                assert!(p.len() as u32 > res.free_from(goal));
            }
        }
        assert!(found > 100, "{found}");
    }
}
