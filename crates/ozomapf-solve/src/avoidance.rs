//! The conflict-avoidance table (CAT): the other agents' current paths, so that the low level
//! can break ties between equally short paths in favour of the one with fewer conflicts
//! (Sharon et al. 2015, section 4.3; it changes which optimal path is found, never its cost).
//!
//! Dense arrays indexed by `t * num_vertices + v` for the times the paths span, so look-ups are
//! O(1) without hashing. Every entry can be undone ([`AvoidanceTable::remove_path`]), so CBS keeps
//! one table and swaps in and out only the paths in which consecutive nodes differ.

use ozomapf_core::{Semantics, VertexId};
use std::rc::Rc;

const NONE: u32 = u32::MAX;

/// Where the other agents are, per vertex and time.
#[derive(Clone, Debug, Default)]
pub struct AvoidanceTable {
    n: usize,
    /// t * n + v -> number of agents at v at t, for t before each path's last step.
    at: Vec<u16>,
    /// t * n + v -> number of agents that moved into v at t, and the XOR of 1 + the vertices they
    /// came from (exact when one did), so that a path can be taken out again.
    entered: Vec<u16>,
    from_xor: Vec<u32>,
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
        if self.n != num_vertices {
            *self = AvoidanceTable { n: num_vertices, rest: vec![NONE; num_vertices], ..AvoidanceTable::default() };
        }
        self.at.iter_mut().for_each(|c| *c = 0);
        self.entered.iter_mut().for_each(|c| *c = 0);
        self.from_xor.iter_mut().for_each(|c| *c = 0);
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
        if let Some(old) = self.held[agent].take() {
            self.remove_path(&old);
        }
        self.add_path(path);
        self.held[agent] = Some(path.clone());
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
                None => {
                    if let Some(old) = self.held[j].take() {
                        self.remove_path(&old);
                    }
                }
            }
        }
    }

    /// Adds one other agent's path.
    pub fn add_path(&mut self, path: &[VertexId]) {
        let last = path.len() - 1;
        let need = path.len() * self.n;
        if self.at.len() < need {
            self.at.resize(need, 0);
            self.entered.resize(need, 0);
            self.from_xor.resize(need, 0);
        }
        for (t, &v) in path[..last].iter().enumerate() {
            let i = t * self.n + v as usize;
            self.at[i] += 1;
        }
        for t in 1..path.len() {
            let (u, v) = (path[t - 1], path[t]);
            if u != v {
                let i = t * self.n + v as usize;
                self.entered[i] += 1;
                self.from_xor[i] ^= u + 1;
            }
        }
        let v = path[last];
        self.rest[v as usize] = self.rest[v as usize].min(last as u32);
        if self.lengths.len() <= last {
            self.lengths.resize(last + 1, 0);
        }
        self.lengths[last] += 1;
        self.horizon = self.horizon.max(last as u32 + 1);
    }

    /// Takes out a path added before (the table is then as if it had never been added).
    pub fn remove_path(&mut self, path: &[VertexId]) {
        let last = path.len() - 1;
        for (t, &v) in path[..last].iter().enumerate() {
            self.at[t * self.n + v as usize] -= 1;
        }
        for t in 1..path.len() {
            let (u, v) = (path[t - 1], path[t]);
            if u != v {
                let i = t * self.n + v as usize;
                self.entered[i] -= 1;
                self.from_xor[i] ^= u + 1;
            }
        }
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

    /// Number of other agents at `v` at time `t`.
    #[inline]
    fn count_at(&self, v: VertexId, t: u32) -> u32 {
        let moving = if t < self.horizon { self.at[t as usize * self.n + v as usize] as u32 } else { 0 };
        moving + (t >= self.rest[v as usize]) as u32
    }

    /// Whether some other agent moved into `v` at `t`, and if exactly one did, where from.
    #[inline]
    fn came_from(&self, v: VertexId, t: u32) -> (bool, u32) {
        if t < self.horizon {
            let i = t as usize * self.n + v as usize;
            match self.entered[i] {
                0 => (false, NONE),
                1 => (true, self.from_xor[i] - 1),
                _ => (true, NONE),
            }
        } else {
            (false, NONE)
        }
    }

    /// Number of conflicts the step from `u` (at `t - 1`) to `v` (at `t`) has with the table.
    #[inline]
    pub fn step_conflicts(&self, u: VertexId, v: VertexId, t: u32) -> u32 {
        if self.horizon == 0 {
            return 0;
        }
        let mut c = self.count_at(v, t);
        if u != v {
            match self.semantics {
                Semantics::Standard => c += (self.came_from(u, t).1 == v) as u32,
                Semantics::M2u => {
                    c += self.count_at(v, t - 1);
                    c += self.came_from(u, t).0 as u32;
                }
            }
        }
        c
    }
}
