//! Multi-valued decision diagrams (Sharon et al. 2013, "The increasing cost tree search for
//! optimal multi-agent pathfinding", AIJ 195): for one agent, a cost c and its constraints, the
//! states that some path of cost exactly c satisfying the constraints visits at each time.
//!
//! ICBS (Boyarski et al. 2015, "ICBS: Improved Conflict-Based Search Algorithm for Multi-Agent
//! Pathfinding", IJCAI) uses them to classify conflicts: a constraint on an agent raises its cost
//! exactly when every optimal path of the agent is at the constrained vertex (or takes the
//! constrained edge) at that time. Constraints are on vertices while the MDD is over the motion
//! model's states ([`StateGraph`]; with rotations a state is a (vertex, heading)), so the test is
//! on the projection: a level is a *singleton* when all its states stand on one vertex (on the
//! plain grid, when it has width one). This keeps the classification exact with several states
//! per vertex: a vertex constraint at t removes every optimal path exactly when every state of
//! level t stands on the constrained vertex, and an edge constraint when the levels t - 1 and t
//! stand on its two ends. Several start states (free start headings) make level 0 hold all the
//! start states from which the cost is reached.
//!
//! Only what the classification needs is kept once the MDD is built: per level, the one vertex
//! of a singleton level (a few bytes per level, and one allocation per MDD, so that the many
//! MDDs of a large constraint tree are cheap to hold and to free); and, where the scratch space
//! asks for it ([`MddScratch::keeping_levels`]: rectangle and corridor reasoning look at whole
//! levels), each level's vertices, in two flat arrays. The levels are built in scratch space
//! reused between builds ([`MddScratch`]).

use crate::constraints::{Constraint, ConstraintTable};
use crate::heuristics::ToGoal;
use crate::state_graph::{StateGraph, StateId};
use ozomapf_core::VertexId;

const NOT_SINGLE: VertexId = VertexId::MAX;

/// An MDD, as much of it as ICBS needs: `single[t]` is the one vertex all states of level t
/// stand on (`NOT_SINGLE`: several). After the last level the agent rests at its goal.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mdd {
    single: Vec<VertexId>,
    /// When kept: level t's vertices are `vertices[first[t]..first[t + 1]]`, sorted.
    first: Vec<u32>,
    vertices: Vec<VertexId>,
}

/// Scratch space for [`Mdd::build`], reused between builds so that a build allocates only the
/// MDD it returns.
#[derive(Clone, Debug, Default)]
pub struct MddScratch {
    /// Per state: the level it was last marked at (`u32::MAX`: none); left all `u32::MAX`.
    mark: Vec<u32>,
    /// The levels' states, one level after the other (removed ones set to `DEAD`).
    states: Vec<StateId>,
    /// Level t is `states[first[t]..first[t + 1]]`.
    first: Vec<usize>,
    /// Whether the MDDs built keep their levels' vertices.
    keep_levels: bool,
}

const DEAD: StateId = StateId::MAX;

impl MddScratch {
    /// Scratch space for a graph of `num_states` states.
    pub fn new(num_states: usize) -> MddScratch {
        MddScratch { mark: vec![u32::MAX; num_states], ..MddScratch::default() }
    }

    /// The same, with the MDDs built keeping their levels' vertices ([`Mdd::level`]).
    pub fn keeping_levels(mut self, keep: bool) -> MddScratch {
        self.keep_levels = keep;
        self
    }
}

impl Mdd {
    /// Builds the MDD of all paths from one of `starts` to `goal` of cost `cost` (last arrival at
    /// the goal at `cost`) satisfying `constraints`, with `h` the distances to the goal. `cost`
    /// must be the agent's optimal cost under the constraints (so the goal is free after `cost`).
    pub fn build(
        graph: &StateGraph,
        starts: &[StateId],
        goal: VertexId,
        h: &mut ToGoal,
        constraints: &ConstraintTable,
        cost: u32,
        scratch: &mut MddScratch,
    ) -> Mdd {
        let MddScratch { mark, states, first, keep_levels } = scratch;
        states.clear();
        first.clear();
        first.push(0);
        states.extend(
            starts
                .iter()
                .copied()
                .filter(|&s| h.get(graph, s) <= cost && !constraints.vertex_forbidden(graph.vertex_of(s), 0)),
        );
        states.sort_unstable();
        states.dedup();
        first.push(states.len());
        // Forward: every state reachable at t from which the goal can still be reached by `cost`.
        for t in 1..=cost {
            let (lo, hi) = (first[t as usize - 1], first[t as usize]);
            for i in lo..hi {
                let a = states[i];
                let u = graph.vertex_of(a);
                let succ = graph.successors(a);
                for k in 0..=succ.len() {
                    let b = if k == succ.len() { a } else { succ[k] };
                    let hb = h.get(graph, b);
                    if hb == u32::MAX || t + hb > cost || mark[b as usize] == t {
                        continue;
                    }
                    if constraints.move_forbidden(u, graph.vertex_of(b), t) {
                        continue;
                    }
                    mark[b as usize] = t;
                    states.push(b);
                }
            }
            for &b in &states[hi..] {
                mark[b as usize] = u32::MAX;
            }
            states[hi..].sort_unstable();
            first.push(states.len());
        }
        // Backward: keep only states with a kept successor.
        for t in (0..cost).rev() {
            let (lo, mid, hi) = (first[t as usize], first[t as usize + 1], first[t as usize + 2]);
            for &b in &states[mid..hi] {
                if b != DEAD {
                    mark[b as usize] = t;
                }
            }
            for a in &mut states[lo..mid] {
                let u = graph.vertex_of(*a);
                let succ = graph.successors(*a);
                let kept = (0..=succ.len()).any(|k| {
                    let b = if k == succ.len() { *a } else { succ[k] };
                    mark[b as usize] == t && !constraints.move_forbidden(u, graph.vertex_of(b), t + 1)
                });
                if !kept {
                    *a = DEAD;
                }
            }
            for &b in &states[mid..hi] {
                if b != DEAD {
                    mark[b as usize] = u32::MAX;
                }
            }
        }
        let single = first
            .windows(2)
            .map(|w| {
                let mut level = states[w[0]..w[1]].iter().filter(|&&s| s != DEAD).map(|&s| graph.vertex_of(s));
                match level.next() {
                    Some(v) if level.all(|u| u == v) => v,
                    _ => NOT_SINGLE,
                }
            })
            .collect::<Vec<VertexId>>();
        debug_assert_eq!(single[cost as usize], goal);
        let (mut level_first, mut vertices) = (Vec::new(), Vec::new());
        if *keep_levels {
            level_first.reserve(first.len());
            level_first.push(0);
            for w in first.windows(2) {
                let at = vertices.len();
                vertices.extend(states[w[0]..w[1]].iter().filter(|&&s| s != DEAD).map(|&s| graph.vertex_of(s)));
                vertices[at..].sort_unstable();
                let mut n = at;
                for i in at..vertices.len() {
                    if i == at || vertices[i] != vertices[n - 1] {
                        vertices[n] = vertices[i];
                        n += 1;
                    }
                }
                vertices.truncate(n);
                level_first.push(vertices.len() as u32);
            }
            vertices.shrink_to_fit();
        }
        Mdd { single, first: level_first, vertices }
    }

    /// The only vertex the agent can be at at time `t` when all states of level t stand on one
    /// vertex (after the last level the agent is at its goal), else `None`.
    #[inline]
    pub fn singleton(&self, t: u32) -> Option<VertexId> {
        let v = self.single[(t as usize).min(self.single.len() - 1)];
        (v != NOT_SINGLE).then_some(v)
    }

    /// The vertices of level `t` (`t` at most the MDD's cost), sorted; built with
    /// [`MddScratch::keeping_levels`] (else empty).
    pub fn level(&self, t: u32) -> &[VertexId] {
        debug_assert!(!self.first.is_empty(), "an MDD built without its levels");
        match (self.first.get(t as usize), self.first.get(t as usize + 1)) {
            (Some(&a), Some(&b)) => &self.vertices[a as usize..b as usize],
            _ => &[],
        }
    }

    /// True when some path of the MDD is at `v` at time `t` (`t` at most the MDD's cost; built
    /// with [`MddScratch::keeping_levels`]).
    pub fn contains(&self, t: u32, v: VertexId) -> bool {
        self.level(t).binary_search(&v).is_ok()
    }

    /// True when adding `c` to the agent's constraints raises its cost (this MDD being that of
    /// its optimal cost under its constraints): when every optimal path violates `c`, i.e. the
    /// MDD is a singleton at the constrained vertex (or the two ends of the constrained edge) at
    /// the constrained time, or at one of the constrained (vertex, time) pairs.
    pub fn raised_by(&self, c: &Constraint) -> bool {
        match *c {
            Constraint::Vertex { v, t } => self.singleton(t) == Some(v),
            Constraint::Edge { from, to, t } => self.singleton(t - 1) == Some(from) && self.singleton(t) == Some(to),
            // The MDD's cost is the agent's optimal cost: it must rise when it is at most t.
            Constraint::FinishAfter { t } => (self.len() as u32) <= t + 1,
            // Every optimal path visits v at some time >= t (the MDD rests at the agent's goal
            // after its last level, so the levels up to the last one are enough).
            Constraint::VertexFrom { v, t } => (t as usize..self.len()).any(|s| self.singleton(s as u32) == Some(v)),
            Constraint::Range { v, t0, t1 } => (t0..=t1).any(|s| self.singleton(s) == Some(v)),
            Constraint::Barrier { .. } => c.barrier_cells().any(|(v, t)| self.singleton(t) == Some(v)),
        }
    }

    /// An estimate of the heap memory the MDD holds, bytes.
    pub fn heap_bytes(&self) -> u64 {
        4 * (self.single.capacity() + self.first.capacity() + self.vertices.capacity()) as u64
    }

    /// Number of levels (cost + 1).
    pub fn len(&self) -> usize {
        self.single.len()
    }

    pub fn is_empty(&self) -> bool {
        self.single.is_empty()
    }
}
