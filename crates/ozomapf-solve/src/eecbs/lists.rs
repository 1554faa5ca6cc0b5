//! The three lists of explicit estimation search (Thayer and Ruml 2011, "Bounded Suboptimal
//! Search: A Direct Approach Using Inadmissible Estimates", IJCAI) as EECBS uses them at its high
//! level (Li, Ruml and Koenig 2021, "EECBS: A Bounded-Suboptimal Search for Multi-Agent Path
//! Finding", AAAI, section 4):
//!
//! - CLEANUP: every unexpanded node by its lower bound LB (then creation order); its least LB,
//!   `LB_min`, is a lower bound on the optimal cost.
//! - OPEN: the same nodes by the inadmissible cost estimate f^ (then the number of conflicts,
//!   then creation order).
//! - FOCAL: the nodes of OPEN with f^ <= w * f^_min, by the number of conflicts (then cost, then
//!   creation order).
//!
//! [`EesLists::select`] takes the FOCAL head if its cost is within w * `LB_min`, else the OPEN
//! head if its cost is, else the CLEANUP head (whose LB is `LB_min`). Since f^ is fixed when a
//! node is queued but the least f^ can rise or fall as nodes come and go, FOCAL is brought in line
//! with the bound after every change (only the nodes between the old and the new bound move).

use std::collections::BTreeSet;

/// What the lists know of a node.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct EesEntry {
    pub id: u32,
    /// A lower bound on the cost of every plan in the node's subtree.
    pub lb: u64,
    /// The sum of costs of the node's paths.
    pub cost: u64,
    /// The inadmissible estimate of the cost of the best plan below the node.
    pub fhat: u64,
    /// The number of conflicts between the node's paths.
    pub conflicts: usize,
}

/// Which list a node was selected from.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Selected {
    Focal,
    Open,
    Cleanup,
}

/// CLEANUP, OPEN and FOCAL.
pub struct EesLists {
    w: f64,
    cleanup: BTreeSet<(u64, u32)>,
    open: BTreeSet<(u64, usize, u32)>,
    /// (conflicts, cost, id).
    focal: BTreeSet<(usize, u64, u32)>,
    /// Every queued node's entry, by id (`None`: not queued).
    entries: Vec<Option<EesEntry>>,
    /// FOCAL holds the OPEN nodes with f^ <= `bound`.
    bound: u64,
}

/// The largest integer within `w` of `x` (at least `x`).
#[inline]
pub fn within(x: u64, w: f64) -> u64 {
    ((x as f64 * w).floor() as u64).max(x)
}

impl EesLists {
    /// `w` >= 1: the suboptimality bound.
    pub fn new(w: f64) -> EesLists {
        EesLists {
            w: w.max(1.0),
            cleanup: BTreeSet::new(),
            open: BTreeSet::new(),
            focal: BTreeSet::new(),
            entries: Vec::new(),
            bound: 0,
        }
    }

    pub fn is_empty(&self) -> bool {
        self.cleanup.is_empty()
    }

    /// `LB_min`: the least lower bound of a queued node.
    pub fn lower_bound(&self) -> Option<u64> {
        self.cleanup.first().map(|&(lb, _)| lb)
    }

    /// Queues a node (not queued already).
    pub fn push(&mut self, e: EesEntry) {
        let i = e.id as usize;
        if self.entries.len() <= i {
            self.entries.resize(i + 1, None);
        }
        debug_assert!(self.entries[i].is_none());
        self.entries[i] = Some(e);
        self.cleanup.insert((e.lb, e.id));
        self.open.insert((e.fhat, e.conflicts, e.id));
        if e.fhat <= self.bound {
            self.focal.insert((e.conflicts, e.cost, e.id));
        }
        self.refocus();
    }

    /// Takes the next node to expand (see the module doc), with `LB_min` before it was taken.
    pub fn select(&mut self) -> Option<(EesEntry, Selected, u64)> {
        let lb = self.lower_bound()?;
        let limit = within(lb, self.w);
        let pick = |id: u32| -> EesEntry { self.entries[id as usize].expect("queued") };
        let (id, from) = match self.focal.first() {
            Some(&(_, cost, id)) if cost <= limit => (id, Selected::Focal),
            _ => match self.open.first() {
                Some(&(_, _, id)) if pick(id).cost <= limit => (id, Selected::Open),
                _ => (self.cleanup.first().map(|&(_, id)| id)?, Selected::Cleanup),
            },
        };
        let e = pick(id);
        self.remove(e);
        Some((e, from, lb))
    }

    fn remove(&mut self, e: EesEntry) {
        self.entries[e.id as usize] = None;
        self.cleanup.remove(&(e.lb, e.id));
        self.open.remove(&(e.fhat, e.conflicts, e.id));
        self.focal.remove(&(e.conflicts, e.cost, e.id));
        self.refocus();
    }

    /// Moves nodes into or out of FOCAL after the least f^ changed.
    fn refocus(&mut self) {
        let Some(&(fmin, _, _)) = self.open.first() else {
            self.focal.clear();
            self.bound = 0;
            return;
        };
        let bound = within(fmin, self.w);
        if bound > self.bound {
            for &(_, _, id) in self.open.range((self.bound + 1, 0, 0)..=(bound, usize::MAX, u32::MAX)) {
                let e = self.entries[id as usize].expect("queued");
                self.focal.insert((e.conflicts, e.cost, e.id));
            }
        } else if bound < self.bound {
            for &(_, _, id) in self.open.range((bound + 1, 0, 0)..=(self.bound, usize::MAX, u32::MAX)) {
                let e = self.entries[id as usize].expect("queued");
                self.focal.remove(&(e.conflicts, e.cost, e.id));
            }
        }
        self.bound = bound;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entry(id: u32, lb: u64, cost: u64, fhat: u64, conflicts: usize) -> EesEntry {
        EesEntry { id, lb, cost, fhat, conflicts }
    }

    #[test]
    fn focal_then_open_then_cleanup() {
        let mut l = EesLists::new(1.5);
        l.push(entry(0, 10, 16, 16, 0));
        l.push(entry(1, 10, 15, 15, 4));
        l.push(entry(2, 12, 14, 30, 0)); // f^ 30 > 1.5 * 15: not in FOCAL yet
                                         // LB_min 10, limit 15: the FOCAL head (node 0) costs 16, the OPEN head (node 1) 15.
        let (e, from, lb) = l.select().unwrap();
        assert_eq!((e.id, from, lb), (1, Selected::Open, 10));
        // Node 0 heads FOCAL and OPEN at cost 16 > 15: the CLEANUP head (node 0) is taken.
        let (e, from, lb) = l.select().unwrap();
        assert_eq!((e.id, from, lb), (0, Selected::Cleanup, 10));
        // LB_min 12, limit 18: node 2 in FOCAL now.
        let (e, from, lb) = l.select().unwrap();
        assert_eq!((e.id, from, lb), (2, Selected::Focal, 12));
        assert!(l.select().is_none());
    }

    #[test]
    fn focal_shrinks_when_the_least_estimate_falls() {
        let mut l = EesLists::new(1.2);
        l.push(entry(0, 100, 110, 110, 9));
        l.push(entry(1, 100, 119, 130, 1)); // in FOCAL while f^_min is 110 (bound 132)
        l.push(entry(2, 100, 100, 100, 5)); // bound falls to 120: node 1 leaves FOCAL
        let (e, from, _) = l.select().unwrap();
        assert_eq!((e.id, from), (2, Selected::Focal));
        // f^_min back to 110: node 1 in FOCAL again, fewest conflicts, cost 119 <= 120.
        let (e, from, _) = l.select().unwrap();
        assert_eq!((e.id, from), (1, Selected::Focal));
    }
}
