//! The low level of EECBS (Li, Ruml and Koenig 2021, "EECBS: A Bounded-Suboptimal Search for
//! Multi-Agent Path Finding", AAAI, section 4.1): a focal search (Pearl and Kim 1982, "Studies in
//! semi-admissible heuristics", IEEE TPAMI 4) in space-time for one agent under its constraints.
//!
//! The state space, successors, heuristic and goal test are those of the optimal low level
//! ([`crate::low_level`]): states (vertex, time), `h = max(dist(v, goal), goal_free_from - t)`
//! (consistent), states beyond `cap = max(latest constraint, CAT horizon) + 1` merged, a goal
//! reached by waiting kept apart so that only a fresh last arrival counts.
//!
//! OPEN holds the generated, unexpanded states by f = t + h (in buckets per f: f is an integer
//! and the least f in OPEN, `f_min`, never falls, because every child's f is at least its
//! parent's and the parent's is at least `f_min`). FOCAL holds the open states with
//! f <= w * f_min, and the search expands the one with the fewest conflicts with the other agents'
//! paths (the conflict-avoidance table, counted along the path), then the least f, then the
//! least h, then the oldest. A state reached again with (earlier time, or the same time and fewer
//! conflicts) replaces the old one (re-opening it if it was expanded).
//!
//! Bound: OPEN always holds a state on a shortest path with its shortest time (times are the
//! g-values, fixed per state, and a merged state keeps its earliest time), so `f_min` is a lower
//! bound on the cost of every path satisfying the constraints. When the goal is taken from
//! FOCAL, its cost t = f <= w * f_min: the path costs at most w times the lower bound returned
//! with it, `f_min` at that moment (or the caller's known lower bound, if larger: then FOCAL admits
//! f <= w times that bound from the start).

use crate::avoidance::AvoidanceTable;
use crate::constraints::ConstraintTable;
use crate::graph::Graph;
use crate::heuristics::ToGoal;
use crate::state_graph::StateGraph;
use crate::visited::VisitedMap;
use ozomapf_core::VertexId;
use std::cell::RefCell;
use std::cmp::Ordering;
use std::collections::BinaryHeap;
use std::time::Instant;

/// How often (in expansions) the deadline is checked.
const DEADLINE_CHECK_EVERY: u64 = 256;

/// The result of one focal search.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum FocalSearch {
    /// A path from the start to the goal under the constraints, costing at most w times
    /// `lower_bound`, a lower bound on the cost of every path under the constraints.
    Found { path: Vec<VertexId>, lower_bound: u32 },
    /// No path satisfies the constraints.
    NoPath,
    /// The deadline passed.
    Timeout,
}

/// One agent's focal search problem.
pub struct FocalQuery<'a> {
    pub start: VertexId,
    pub goal: VertexId,
    /// Distances to the goal (from [`crate::heuristics::Heuristics`]) over `states`, the plain
    /// grid's state graph.
    pub h: &'a RefCell<ToGoal>,
    pub states: &'a StateGraph,
    pub constraints: &'a ConstraintTable,
    /// The other agents' paths.
    pub cat: &'a AvoidanceTable,
    /// The suboptimality bound w >= 1.
    pub w: f64,
    /// A lower bound on the agent's cost under the constraints already known (0: none): FOCAL
    /// admits f <= w * max(f_min, known_bound) (EECBS uses f_min alone; a known shortest cost
    /// gives the search its full slack from the start).
    pub known_bound: u32,
    pub deadline: Option<Instant>,
}

#[derive(Copy, Clone, Debug)]
struct Node {
    v: VertexId,
    t: u32,
    f: u32,
    conflicts: u32,
    parent: u32,
    /// At the goal, reached by waiting there (see [`crate::low_level`]).
    held: bool,
    /// In OPEN (generated, not expanded, not replaced).
    open: bool,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq)]
struct FocalItem {
    conflicts: u32,
    f: u32,
    h: u32,
    idx: u32,
}

impl Ord for FocalItem {
    /// Reversed, so that `BinaryHeap` (a max-heap) pops the smallest (conflicts, f, h, idx).
    fn cmp(&self, other: &Self) -> Ordering {
        (other.conflicts, other.f, other.h, other.idx).cmp(&(self.conflicts, self.f, self.h, self.idx))
    }
}
impl PartialOrd for FocalItem {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

const NO_PARENT: u32 = u32::MAX;

/// The largest f within `w` of `f_min` (at least `f_min`).
#[inline]
fn focal_threshold(f_min: u32, w: f64) -> u32 {
    ((f_min as f64 * w).floor() as u32).max(f_min)
}

/// Focal space-time search with buffers reused between searches.
#[derive(Default)]
pub struct FocalLowLevel {
    nodes: Vec<Node>,
    /// OPEN: node indices per f (entries of nodes no longer open are skipped), with the number
    /// of open nodes per f.
    buckets: Vec<Vec<u32>>,
    live: Vec<u32>,
    focal: BinaryHeap<FocalItem>,
    /// See [`crate::low_level`]: state -> best node.
    best: VisitedMap,
    /// Expansions over all searches.
    pub expanded: u64,
    /// Searches run.
    pub calls: u64,
}

impl FocalLowLevel {
    pub fn new() -> FocalLowLevel {
        FocalLowLevel::default()
    }

    /// A path for `q` on `graph` within `q.w` of the shortest, with its lower bound.
    pub fn search(&mut self, graph: &Graph, q: &FocalQuery<'_>) -> FocalSearch {
        self.calls += 1;
        self.nodes.clear();
        self.focal.clear();
        let ct = q.constraints;
        let mut h = q.h.borrow_mut();
        let h0 = h.get(q.states, q.start);
        if h0 == u32::MAX || ct.vertex_forbidden(q.start, 0) || ct.goal_blocked() {
            return FocalSearch::NoPath;
        }
        let cap = ct.max_time().max(q.cat.horizon()) + 1;
        let n = graph.num_vertices();
        self.best.clear();
        let key = |v: VertexId, t: u32, held: bool| {
            t.min(cap) as u64 * (n as u64 + 1) + if held { n as u64 } else { v as u64 }
        };
        let goal_free = ct.goal_free_from();

        let f0 = h0.max(goal_free);
        let mut f_min = f0;
        let mut threshold = focal_threshold(f_min.max(q.known_bound), q.w);
        // Buckets f0..=f_max are in use (cleared at the end of the search).
        let mut f_max = f0;
        self.bucket_push(f0, 0);
        self.nodes.push(Node { v: q.start, t: 0, f: f0, conflicts: 0, parent: NO_PARENT, held: false, open: true });
        self.best.insert(key(q.start, 0, false), 0);
        self.focal.push(FocalItem { conflicts: 0, f: f0, h: f0, idx: 0 });
        let mut since_check = 0u64;
        let result = loop {
            // The least f in OPEN; FOCAL takes in the states the higher bound admits.
            while f_min <= f_max && self.live[f_min as usize] == 0 {
                f_min += 1;
            }
            if f_min > f_max {
                break FocalSearch::NoPath;
            }
            let new_threshold = focal_threshold(f_min.max(q.known_bound), q.w);
            if new_threshold > threshold {
                for f in threshold + 1..=new_threshold.min(f_max) {
                    for &idx in &self.buckets[f as usize] {
                        let node = &self.nodes[idx as usize];
                        if node.open {
                            let h = node.f - node.t;
                            self.focal.push(FocalItem { conflicts: node.conflicts, f: node.f, h, idx });
                        }
                    }
                }
                threshold = new_threshold;
            }
            let Some(item) = self.focal.pop() else {
                // Cannot happen: FOCAL holds every open state of f <= threshold, f_min's among them.
                break FocalSearch::NoPath;
            };
            let node = self.nodes[item.idx as usize];
            if !node.open {
                continue; // expanded or replaced since it was queued
            }
            self.nodes[item.idx as usize].open = false;
            self.live[node.f as usize] -= 1;
            if node.v == q.goal && node.t >= goal_free && !node.held {
                let lower_bound = f_min.max(q.known_bound);
                break FocalSearch::Found { path: self.path_to(item.idx), lower_bound };
            }
            self.expanded += 1;
            since_check += 1;
            if since_check >= DEADLINE_CHECK_EVERY {
                since_check = 0;
                if q.deadline.is_some_and(|d| Instant::now() >= d) {
                    break FocalSearch::Timeout;
                }
            }
            let t = node.t + 1;
            let nbrs = graph.neighbours(node.v);
            let into_u = q.cat.arrivals(node.v, t);
            for k in 0..=nbrs.len() {
                let v = if k == nbrs.len() { node.v } else { nbrs[k] };
                let hv = h.get(q.states, v);
                if hv == u32::MAX || ct.move_forbidden(node.v, v, t) {
                    continue;
                }
                let conflicts = node.conflicts + q.cat.step_conflicts_with(into_u, node.v, v, t);
                let held = v == q.goal && node.v == q.goal;
                let k = key(v, t, held);
                let (old, entry) = self.best.entry(k);
                if let Some(oi) = old {
                    let oi = oi as usize;
                    let o = self.nodes[oi];
                    if (o.t, o.conflicts) <= (t, conflicts) {
                        continue;
                    }
                    if o.open {
                        self.nodes[oi].open = false;
                        self.live[o.f as usize] -= 1;
                    }
                }
                let h = hv.max(goal_free.saturating_sub(t));
                let f = t + h;
                let idx = self.nodes.len() as u32;
                self.nodes.push(Node { v, t, f, conflicts, parent: item.idx, held, open: true });
                self.best.set(entry, idx);
                self.bucket_push(f, idx);
                f_max = f_max.max(f);
                if f <= threshold {
                    self.focal.push(FocalItem { conflicts, f, h, idx });
                }
            }
        };
        for f in f0..=f_max {
            self.buckets[f as usize].clear();
            self.live[f as usize] = 0;
        }
        result
    }

    #[inline]
    fn bucket_push(&mut self, f: u32, idx: u32) {
        let f = f as usize;
        if self.buckets.len() <= f {
            self.buckets.resize_with(f + 1, Vec::new);
            self.live.resize(f + 1, 0);
        }
        self.buckets[f].push(idx);
        self.live[f] += 1;
    }

    fn path_to(&self, mut idx: u32) -> Vec<VertexId> {
        let mut path = Vec::with_capacity(self.nodes[idx as usize].t as usize + 1);
        while idx != NO_PARENT {
            let n = self.nodes[idx as usize];
            path.push(n.v);
            idx = n.parent;
        }
        path.reverse();
        path
    }
}
