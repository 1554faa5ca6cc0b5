//! The refinement's reservation table: where the other agents are at every time step. Per
//! vertex, the (time, agent) pairs of the paths that pass through it, sorted by time, and the
//! agent that ends its path on it (it stays there from then on).

use ozomapf_core::VertexId;

pub const NOBODY: u32 = u32::MAX;

#[derive(Clone, Debug)]
pub struct Reservations {
    visits: Vec<Vec<(u32, u32)>>,
    /// Per vertex: the agent that ends its path there, and from when.
    parked: Vec<(u32, u32)>,
}

impl Reservations {
    pub fn new(num_vertices: usize) -> Reservations {
        Reservations { visits: vec![Vec::new(); num_vertices], parked: vec![(NOBODY, 0); num_vertices] }
    }

    /// Enters agent `a`'s path (its vertex at t = 0, 1, ...; it stays on the last one).
    pub fn add(&mut self, a: u32, path: &[VertexId]) {
        let last = path.len() - 1;
        for (t, &v) in path[..last].iter().enumerate() {
            let l = &mut self.visits[v as usize];
            let at = l.partition_point(|&(s, _)| s < t as u32);
            l.insert(at, (t as u32, a));
        }
        self.parked[path[last] as usize] = (a, last as u32);
    }

    /// Removes agent `a`'s path, as entered.
    pub fn remove(&mut self, a: u32, path: &[VertexId]) {
        let last = path.len() - 1;
        for &v in &path[..last] {
            self.visits[v as usize].retain(|&(_, b)| b != a);
        }
        self.parked[path[last] as usize] = (NOBODY, 0);
    }

    /// The agent on `v` at time `t`, or [`NOBODY`].
    #[inline]
    pub fn at(&self, v: VertexId, t: u32) -> u32 {
        let (p, from) = self.parked[v as usize];
        if p != NOBODY && t >= from {
            return p;
        }
        let l = &self.visits[v as usize];
        let i = l.partition_point(|&(s, _)| s < t);
        match l.get(i) {
            Some(&(s, a)) if s == t => a,
            _ => NOBODY,
        }
    }

    /// The first time from which nobody is ever on `v` again (`u32::MAX` if somebody stays).
    pub fn free_from(&self, v: VertexId) -> u32 {
        if self.parked[v as usize].0 != NOBODY {
            return u32::MAX;
        }
        self.visits[v as usize].last().map_or(0, |&(t, _)| t + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_are_found_at_their_times_and_removed_again() {
        let mut r = Reservations::new(6);
        r.add(0, &[0, 1, 1, 2]);
        r.add(1, &[3, 3, 4]);
        assert_eq!((r.at(0, 0), r.at(1, 1), r.at(1, 2), r.at(1, 3)), (0, 0, 0, NOBODY));
        assert_eq!((r.at(2, 2), r.at(2, 3), r.at(2, 99)), (NOBODY, 0, 0));
        assert_eq!((r.at(3, 0), r.at(3, 1), r.at(3, 2), r.at(4, 2)), (1, 1, NOBODY, 1));
        assert_eq!((r.free_from(1), r.free_from(2), r.free_from(5)), (3, u32::MAX, 0));
        r.remove(0, &[0, 1, 1, 2]);
        assert_eq!((r.at(0, 0), r.at(1, 2), r.at(2, 9), r.free_from(1)), (NOBODY, NOBODY, NOBODY, 0));
        assert_eq!(r.at(3, 1), 1);
    }
}
