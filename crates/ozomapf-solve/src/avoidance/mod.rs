//! The conflict-avoidance table (CAT): the other agents' current paths, so that the low level
//! can break ties between equally short paths in favour of the one with fewer conflicts
//! (Sharon et al. 2015, section 4.3; it changes which optimal path is found, never its cost).
//!
//! The table stores the paths' stays per vertex (a stay: an interval of time at a vertex, and
//! where the path came from), sparse or dense as pays (`avoidance/cells.rs`). Every entry can be
//! undone ([`AvoidanceTable::remove_path`]), so CBS keeps one table and swaps in and out only the
//! paths in which consecutive nodes differ.

mod cells;

pub use cells::Arrivals;
use cells::{Cells, Stay, NONE};
use ozomapf_core::{Semantics, VertexId};
use std::rc::Rc;

/// The stays of `path`, one per run of equal consecutive vertices: (vertex, stay).
fn stays_of(path: &[VertexId]) -> impl Iterator<Item = (VertexId, Stay)> + '_ {
    let last = path.len() - 1;
    let mut t = 0;
    std::iter::from_fn(move || {
        if t > last {
            return None;
        }
        let v = path[t];
        let came_from = if t == 0 { NONE } else { path[t - 1] };
        let from_t = t as u32;
        while t < last && path[t + 1] == v {
            t += 1;
        }
        // At v from `from_t` through `t`; the time `last` itself belongs to the rest at the goal.
        let until_t = if t == last { last as u32 } else { t as u32 + 1 };
        t += 1;
        Some((v, Stay { from_t, until_t, came_from }))
    })
}

/// Where the other agents are, per vertex and time.
#[derive(Clone, Debug, Default)]
pub struct AvoidanceTable {
    /// The stays of the paths, per vertex.
    cells: Cells,
    /// v -> the time from which an agent rests at v (its goal) for ever (`NONE`: none; goals are
    /// distinct, so one agent per vertex).
    rest: Vec<u32>,
    /// Paths in the table per length (for the horizon).
    lengths: Vec<u32>,
    /// One more than the last time step at which the table changes.
    horizon: u32,
    semantics: Semantics,
    /// Per agent, the path [`AvoidanceTable::hold`] put in the table for it.
    held: Vec<Option<Rc<[VertexId]>>>,
}

impl AvoidanceTable {
    /// Empties the table, keeping its memory, for a graph of `num_vertices` vertices.
    pub fn reset(&mut self, semantics: Semantics, num_vertices: usize) {
        if self.cells.num_vertices() != num_vertices {
            *self = AvoidanceTable {
                cells: Cells::new(num_vertices),
                rest: vec![NONE; num_vertices],
                ..AvoidanceTable::default()
            };
        }
        self.cells.clear();
        self.rest.iter_mut().for_each(|r| *r = NONE);
        self.lengths.iter_mut().for_each(|c| *c = 0);
        self.horizon = 0;
        self.semantics = semantics;
        self.held.clear();
    }

    /// Makes the table hold agent `agent`'s path `path` (in place of the one it held for it).
    pub fn hold_path(&mut self, agent: usize, path: &Rc<[VertexId]>) {
        if self.held.len() <= agent {
            self.held.resize(agent + 1, None);
        }
        self.release(agent);
        self.add_path(path);
        self.held[agent] = Some(path.clone());
    }

    /// Takes out the path held for `agent`, if any.
    fn release(&mut self, agent: usize) {
        if let Some(old) = self.held[agent].take() {
            self.remove_path(&old);
        }
    }

    /// Makes the table hold `paths[j]` for every agent `j` but `except`, changing only the
    /// paths that differ from those it holds (compared by pointer: paths are shared, never
    /// changed), so that moving between neighbouring constraint-tree nodes costs the paths that
    /// differ, not the whole table.
    pub fn hold(&mut self, paths: &[Rc<[VertexId]>], except: usize) {
        if self.held.len() < paths.len() {
            self.held.resize(paths.len(), None);
        }
        for (j, p) in paths.iter().enumerate() {
            let want = (j != except).then_some(p);
            let same = match (&self.held[j], want) {
                (Some(have), Some(w)) => Rc::ptr_eq(have, w),
                (None, None) => true,
                _ => false,
            };
            if same {
                continue;
            }
            match want {
                Some(w) => self.hold_path(j, w),
                None => self.release(j),
            }
        }
    }

    /// Adds one other agent's path.
    pub fn add_path(&mut self, path: &[VertexId]) {
        self.cells.add(stays_of(path), path.len());
        let last = path.len() - 1;
        let v = path[last] as usize;
        self.rest[v] = self.rest[v].min(last as u32);
        if self.lengths.len() <= last {
            self.lengths.resize(last + 1, 0);
        }
        self.lengths[last] += 1;
        self.horizon = self.horizon.max(last as u32 + 1);
    }

    /// Takes out a path added before (the table is then as if it had never been added).
    pub fn remove_path(&mut self, path: &[VertexId]) {
        self.cells.remove(stays_of(path));
        let last = path.len() - 1;
        self.rest[path[last] as usize] = NONE;
        self.lengths[last] -= 1;
        while self.horizon > 0 && self.lengths[self.horizon as usize - 1] == 0 {
            self.horizon -= 1;
        }
    }

    /// One more than the last time step at which the table changes: from then on it is static.
    pub fn horizon(&self) -> u32 {
        self.horizon
    }

    /// Number of other agents at `v` at times `t - 1` and `t` (`t >= 1`).
    #[inline]
    fn counts_at(&self, v: VertexId, t: u32) -> (u32, u32) {
        let rest = self.rest[v as usize];
        let (before, now) = if t <= self.horizon { self.cells.counts_at(v, t) } else { (0, 0) };
        (before + (t > rest) as u32, now + (t >= rest) as u32)
    }

    /// Who moved into `u` at `t`: for [`AvoidanceTable::step_conflicts_with`], which needs it for
    /// every step out of `u` at `t` (so a search expanding `u` looks it up once).
    #[inline]
    pub fn arrivals(&self, u: VertexId, t: u32) -> Arrivals {
        self.cells.arrivals(u, t)
    }

    /// Number of conflicts the step from `u` (at `t - 1`) to `v` (at `t`) has with the table.
    #[inline]
    pub fn step_conflicts(&self, u: VertexId, v: VertexId, t: u32) -> u32 {
        self.step_conflicts_with(self.arrivals(u, t), u, v, t)
    }

    /// [`AvoidanceTable::step_conflicts`], given `arrivals(u, t)`.
    #[inline]
    pub fn step_conflicts_with(&self, into_u: Arrivals, u: VertexId, v: VertexId, t: u32) -> u32 {
        if self.horizon == 0 {
            return 0;
        }
        let (before, now) = self.counts_at(v, t);
        if u == v {
            return now;
        }
        match self.semantics {
            Semantics::Standard => now + (into_u.from == v) as u32,
            Semantics::M2u => now + before + into_u.any as u32,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::Rng;
    use proptest::test_runner::{RngAlgorithm, TestRng};

    /// The table's answer from its definition: each other path `q` (extended by waiting at its
    /// end) is at `q(t)`; the step `u -> v` at `t` counts the agents at `v` at `t`, plus (standard)
    /// a swap when exactly one agent moved into `u` at `t` and it came from `v`, or (m2u) the
    /// agents at `v` at `t - 1` and whether any agent moved into `u` at `t`.
    fn reference(paths: &[Vec<VertexId>], semantics: Semantics, u: VertexId, v: VertexId, t: u32) -> u32 {
        let at = |q: &Vec<VertexId>, t: u32| q[(t as usize).min(q.len() - 1)];
        let count_at = |v: VertexId, t: u32| paths.iter().filter(|q| at(q, t) == v).count() as u32;
        let into_u: Vec<VertexId> =
            paths.iter().filter(|q| t >= 1 && at(q, t) == u && at(q, t - 1) != u).map(|q| at(q, t - 1)).collect();
        let mut c = count_at(v, t);
        if u != v {
            match semantics {
                Semantics::Standard => c += (into_u.len() == 1 && into_u[0] == v) as u32,
                Semantics::M2u => c += count_at(v, t - 1) + !into_u.is_empty() as u32,
            }
        }
        c
    }

    #[test]
    fn agrees_with_its_definition_through_adds_and_removes() {
        let mut source = TestRng::deterministic_rng(RngAlgorithm::ChaCha);
        let mut rng = |n: u64| source.next_u64() % n;
        const N: usize = 6;
        let mut densified = 0;
        for case in 0..600 {
            let semantics = Semantics::ALL[case % 2];
            // Sparse throughout, dense from the first path, or turning dense on the way.
            let dense_after = [u32::MAX, 1, 1 + (case as u32 / 3) % 6][case % 3];
            let mut table = AvoidanceTable::default();
            table.reset(semantics, N);
            table.cells.set_dense_after(dense_after);
            let mut paths: Vec<Vec<VertexId>> = Vec::new();
            for _ in 0..10 {
                if !paths.is_empty() && rng(3) == 0 {
                    let p = paths.swap_remove(rng(paths.len() as u64) as usize);
                    table.remove_path(&p);
                } else {
                    // Goals distinct, as the table assumes of the agents it holds.
                    let goal = rng(N as u64) as VertexId;
                    if paths.iter().any(|q| q[q.len() - 1] == goal) {
                        continue;
                    }
                    let mut p: Vec<VertexId> = (0..rng(6)).map(|_| rng(N as u64) as VertexId).collect();
                    p.push(goal);
                    table.add_path(&p);
                    paths.push(p);
                }
                let horizon = paths.iter().map(|q| q.len() as u32).max().unwrap_or(0);
                assert_eq!(table.horizon(), horizon);
                for t in 1..horizon + 2 {
                    for u in 0..N as VertexId {
                        for v in 0..N as VertexId {
                            let want = if horizon == 0 { 0 } else { reference(&paths, semantics, u, v, t) };
                            let got = table.step_conflicts(u, v, t);
                            assert_eq!(got, want, "case {case}: {u} -> {v} at {t}, {paths:?}");
                        }
                    }
                }
            }
            densified += table.cells.is_dense() as u32;
        }
        assert!(densified > 300, "both forms are tested: {densified} of 600 tables dense");
    }
}
