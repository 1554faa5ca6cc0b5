//! A stronger split for the enter-occupied conflict of move-to-unoccupied (m2u) semantics: both
//! agents are kept off the vertex for the two time steps of the conflict.
//!
//! The conflict: agent `a` enters `v` at `t` while agent `b` was at `v` at `t - 1`. The plain
//! split (see [`crate::conflicts`]) is (a not at v at t) | (b not at v at t - 1). This one is
//! (a not at v at any time in [t - 1, t]) | (b not at v at any time in [t - 1, t]), two range
//! constraints (the constraint of K-robust CBS, Atzmon et al. 2018, "Robust Multi-Agent Path
//! Finding", SoCS: for two distinct agents on one vertex m2u forbids exactly what 1-robustness
//! forbids, times at most one step apart). Sound: take a valid m2u plan that violates both
//! children, so `a` is at `v` at some time in {t - 1, t} and so is `b`. If at the same time, it
//! is a vertex conflict. Else one is there at t - 1 only and the other at t only, so the other
//! enters `v` at `t` while it was occupied at `t - 1`: an m2u conflict. So every valid plan
//! obeys one child, and the current paths violate both (a is at v at t, b at t - 1), so the
//! conflict cannot recur. Each child also rules out the vertex conflict one step off that the
//! plain split would meet next, so fewer nodes are needed. It does not depend on the motion
//! model (only vertices and times), so it serves rotation-aware planning unchanged.

use crate::conflicts::{Conflict, ConflictKind};
use crate::constraints::Constraint;

/// The range split of an m2u enter-occupied conflict, `None` for other conflicts.
pub fn range_split(c: &Conflict) -> Option<[(usize, Constraint); 2]> {
    match c.kind {
        ConflictKind::EnterOccupied { v } => {
            let range = Constraint::Range { v, t0: c.t - 1, t1: c.t };
            Some([(c.a, range), (c.b, range)])
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every two-agent step over three vertices that m2u allows (no shared vertex before or after,
    /// nobody entering a vertex occupied before the step) obeys one child of the split, and the
    /// split's children are the two agents' ranges over the conflict's two time steps.
    #[test]
    fn every_valid_m2u_step_obeys_one_child() {
        let c = Conflict { t: 5, a: 0, b: 1, kind: ConflictKind::EnterOccupied { v: 2 } };
        let [(a, ca), (b, cb)] = range_split(&c).unwrap();
        assert_eq!((a, b), (0, 1));
        assert_eq!(ca, Constraint::Range { v: 2, t0: 4, t1: 5 });
        assert_eq!(cb, ca);
        let off = |p0: u32, p1: u32| p0 != 2 && p1 != 2;
        let mut valid = 0;
        for code in 0..81u32 {
            let (a0, a1, b0, b1) = (code % 3, code / 3 % 3, code / 9 % 3, code / 27);
            let enters_occupied = (a1 != a0 && a1 == b0) || (b1 != b0 && b1 == a0);
            if a0 == b0 || a1 == b1 || enters_occupied {
                continue;
            }
            valid += 1;
            assert!(off(a0, a1) || off(b0, b1), "a {a0}->{a1}, b {b0}->{b1} obeys neither child");
        }
        assert!(valid > 0);
        let vertex = Conflict { t: 5, a: 0, b: 1, kind: ConflictKind::Vertex { v: 2 } };
        assert_eq!(range_split(&vertex), None);
    }
}
