//! Space utilisation optimisation (Han and Yu 2022, "Optimizing Space Utilization for More
//! Effective Multi-Robot Path Planning", ICRA), as lacam3 uses it to guide PIBT: before the
//! search, every agent gets a path to its goal at most `MARGIN` steps longer than its distance
//! that meets the other agents' paths as rarely as possible (a spatial A* ordered by the
//! collisions met first, then by length), planned agent after agent in a random order, sweep
//! after sweep while the collisions fall. PIBT then prefers, among an agent's next vertices, the
//! one its scatter path takes from where it stands ([`Scatter::next`]): agents spread over the
//! map's parallel corridors instead of all taking the same shortest way.
//!
//! The paths are only advice (they may collide); the work is bounded by an expansion budget, not
//! by time, so a seed gives the same advice on every machine.

use super::rng::Rng;
use super::Dist;
use crate::hashing::FxHashMap;
use crate::state_graph::StateGraph;
use ozomapf_core::VertexId;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::time::Instant;

/// How much longer than its distance an agent's scatter path may be.
const MARGIN: u32 = 10;
/// At most this many sweeps over the agents.
const MAX_SWEEPS: usize = 6;

/// Per time and vertex, how many paths are there and the last agent entered (to spot swaps;
/// advice needs no more); per vertex, the arrival times of the paths that end there (the agent
/// stays on its goal from then on).
struct Collisions {
    nv: usize,
    horizon: usize,
    count_at: Vec<u16>,
    who: Vec<u32>,
    last: Vec<Vec<u32>>,
    count: i64,
}

impl Collisions {
    fn new(num_vertices: usize, horizon: usize) -> Collisions {
        let cells = num_vertices * horizon;
        Collisions {
            nv: num_vertices,
            horizon,
            count_at: vec![0; cells],
            who: vec![u32::MAX; cells],
            last: vec![Vec::new(); num_vertices],
            count: 0,
        }
    }

    #[inline]
    fn cell(&self, v: VertexId, t: usize) -> usize {
        t * self.nv + v as usize
    }

    /// Collisions of a step from `v` at `t` to `u` at `t + 1` with the paths entered.
    #[inline]
    fn cost(&self, v: VertexId, u: VertexId, t: usize) -> i64 {
        if t + 1 >= self.horizon {
            return 0;
        }
        let (here, back, there) = (self.cell(u, t + 1), self.cell(v, t + 1), self.cell(u, t));
        let mut c = self.count_at[here] as i64;
        if u != v && self.count_at[back] > 0 && self.count_at[there] > 0 && self.who[back] == self.who[there] {
            c += 1;
        }
        let l = &self.last[u as usize];
        if !l.is_empty() {
            c += l.iter().filter(|&&a| (t + 1) as u32 > a).count() as i64;
        }
        c
    }

    /// How many paths are on `v` after `arrival`.
    fn after(&self, v: VertexId, arrival: usize) -> i64 {
        (arrival + 1..self.horizon).map(|t| self.count_at[self.cell(v, t)] as i64).sum()
    }

    fn enter(&mut self, i: u32, path: &[VertexId]) {
        for (t, &v) in path.iter().enumerate() {
            if t > 0 {
                self.count += self.cost(path[t - 1], v, t - 1);
            }
            let c = self.cell(v, t);
            self.count_at[c] = self.count_at[c].saturating_add(1);
            self.who[c] = i;
        }
        let end = *path.last().expect("paths are not empty");
        let arrival = path.len() - 1;
        self.last[end as usize].push(arrival as u32);
        self.count += self.after(end, arrival);
    }

    fn clear(&mut self, i: u32, path: &[VertexId]) {
        for (t, &v) in path.iter().enumerate() {
            let c = self.cell(v, t);
            self.count_at[c] = self.count_at[c].saturating_sub(1);
            if self.who[c] == i {
                self.who[c] = u32::MAX;
            }
            if t > 0 {
                self.count -= self.cost(path[t - 1], v, t - 1);
            }
        }
        let end = *path.last().expect("paths are not empty");
        let arrival = path.len() - 1;
        let l = &mut self.last[end as usize];
        if let Some(k) = l.iter().position(|&a| a == arrival as u32) {
            l.swap_remove(k);
        }
        self.count -= self.after(end, arrival);
    }
}

/// An A* entry: (collisions, f, h, vertex, parent).
type Entry = (i64, u32, u32, VertexId, VertexId);

/// The advice: per agent, the next vertex of its scatter path from each vertex of it.
pub struct Scatter {
    next: FxHashMap<u64, VertexId>,
    /// Collisions left among the scatter paths.
    pub collisions: i64,
    pub sweeps: usize,
    pub expansions: u64,
}

impl Scatter {
    /// Scatter paths for agents from `starts` to `goals`, at most `max_expansions` A* expansions
    /// in all.
    pub fn new(
        graph: &StateGraph,
        dist: &Dist<'_>,
        starts: &[VertexId],
        goals: &[VertexId],
        seed: u64,
        max_expansions: u64,
        deadline: Option<Instant>,
    ) -> Scatter {
        let n = starts.len();
        let nv = graph.num_vertices();
        let horizon = horizon(dist, starts);
        let mut ct = Collisions::new(nv, horizon);
        let mut paths: Vec<Vec<VertexId>> = vec![Vec::new(); n];
        let mut rng = Rng::new(seed ^ 0x5ca7_7e12);
        let mut parent = vec![u32::MAX; nv];
        let mut closed = vec![false; nv];
        let mut used: Vec<VertexId> = Vec::new();
        let mut open: BinaryHeap<Reverse<Entry>> = BinaryHeap::new();
        let mut order: Vec<usize> = (0..n).collect();
        let mut expansions = 0u64;
        let mut sweeps = 0;
        let mut last_count = i64::MAX;
        'sweeps: while sweeps < MAX_SWEEPS && (sweeps < 2 || ct.count < last_count) {
            sweeps += 1;
            last_count = ct.count;
            rng.shuffle(&mut order);
            for &i in &order {
                if expansions >= max_expansions || deadline.is_some_and(|d| Instant::now() >= d) {
                    break 'sweeps;
                }
                let (s, g) = (starts[i], goals[i]);
                let bound = dist.get(i, s) + MARGIN;
                if !paths[i].is_empty() {
                    ct.clear(i as u32, &paths[i]);
                }
                open.clear();
                open.push(Reverse((0, dist.get(i, s), dist.get(i, s), s, u32::MAX)));
                let mut solved = false;
                while let Some(Reverse((c, f, h, v, p))) = open.pop() {
                    if closed[v as usize] {
                        continue;
                    }
                    closed[v as usize] = true;
                    parent[v as usize] = p;
                    used.push(v);
                    expansions += 1;
                    if v == g {
                        solved = true;
                        break;
                    }
                    let gv = f - h;
                    for &u in graph.successors(v) {
                        let hu = dist.get(i, u);
                        if u == s || closed[u as usize] || gv + 1 + hu > bound {
                            continue;
                        }
                        let cu = c + ct.cost(v, u, gv as usize);
                        open.push(Reverse((cu, gv + 1 + hu, hu, u, v)));
                    }
                }
                if solved {
                    let mut p = vec![g];
                    while let Some(&v) = p.last() {
                        let q = parent[v as usize];
                        if q == u32::MAX {
                            break;
                        }
                        p.push(q);
                    }
                    p.reverse();
                    paths[i] = p;
                }
                for &v in &used {
                    closed[v as usize] = false;
                }
                used.clear();
                if !paths[i].is_empty() {
                    ct.enter(i as u32, &paths[i]);
                }
            }
            if ct.count == 0 {
                break;
            }
        }
        let mut next = FxHashMap::default();
        for (i, p) in paths.iter().enumerate() {
            for w in p.windows(2) {
                next.insert(key(i, w[0]), w[1]);
            }
        }
        Scatter { next, collisions: ct.count, sweeps, expansions }
    }

    /// The vertex agent `i`'s scatter path takes from `v`, if it passes `v`.
    #[inline]
    pub fn next(&self, i: usize, v: VertexId) -> Option<VertexId> {
        self.next.get(&key(i, v)).copied()
    }
}

/// The time steps of the collision table: the longest scatter path's, and one after.
pub fn horizon(dist: &Dist<'_>, starts: &[VertexId]) -> usize {
    starts.iter().enumerate().map(|(i, &s)| dist.get(i, s) as usize).max().unwrap_or(0) + MARGIN as usize + 2
}

fn key(i: usize, v: VertexId) -> u64 {
    (i as u64) << 32 | v as u64
}

#[cfg(test)]
mod tests {
    use super::*;
    use ozomapf_core::{Cell, Grid};

    /// Following an agent's advice from its start leads to its goal within the margin, and two
    /// agents that would meet head-on in a corridor-free room are advised apart (no collisions
    /// left among the scatter paths of a sparse crowd).
    #[test]
    fn advice_leads_each_agent_to_its_goal_within_the_margin() {
        let mut grid = Grid::open(8, 8);
        for y in 2..6 {
            grid.set_blocked(Cell::new(3, y), true);
        }
        let graph = StateGraph::grid(&grid);
        let v = |x, y| grid.vertex(Cell::new(x, y)).expect("free");
        let starts = [v(0, 0), v(7, 7), v(0, 7), v(7, 0), v(1, 3)];
        let goals = [v(7, 7), v(0, 0), v(7, 0), v(0, 7), v(6, 4)];
        let dist = Dist::new(&graph, &goals, &starts);
        let s = Scatter::new(&graph, &dist, &starts, &goals, 3, 1_000_000, None);
        assert!(s.sweeps >= 1 && s.expansions > 0);
        assert_eq!(s.collisions, 0);
        for i in 0..starts.len() {
            let (mut at, mut steps) = (starts[i], 0);
            while at != goals[i] {
                let next = s.next(i, at).expect("advice along the whole path");
                assert!(graph.successors(at).contains(&next));
                at = next;
                steps += 1;
            }
            assert!(steps <= dist.get(i, starts[i]) + MARGIN, "agent {i}: {steps} steps");
        }
    }
}
