//! Which dependency holds may be moved back (earlier in plan time) without a deadlock.
//!
//! A robot `j` whose move at step `k` waits for robot `i` to leave a tile is held at the start of
//! that move (`k * step_s`). Where its segment's head then lies on a curve, the monitor holds it
//! earlier, on the straight before (the robots lose their line when they wait on a turn). Held
//! there, `j` cannot finish its moves `m .. k - 1` (`m` the first whose end, `(m + 1) * step_s`,
//! lies after the earlier hold): whoever waits for those now waits for `i` too. That is a deadlock
//! exactly when `i`'s leaving itself (transitively) needs one of those moves of `j`.
//!
//! The events are `start(a, k)` and `done(a, k)` (robot `a` has begun / finished its move at step
//! `k`, i.e. left its tile at `k`). `start(a, k)` needs `done(a, k - 1)` and, for each dependency
//! of that move, `done(on, leave_step)`; `done(a, k)` needs `start(a, k)`. A hold moved back adds
//! `done(j, m)` needs `done(on, leave_step)` for the dependencies of `j`'s move at `k`. The
//! candidates are taken in order of plan step and each is accepted when it closes no cycle with
//! those accepted before it, so the accepted ones together close none.

use super::adg::Adg;
use std::collections::HashMap;

/// A hold that would like to move back: agent `agent`'s hold before its move at `step` would
/// keep it from finishing its moves from `first_blocked` on.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct Candidate {
    pub agent: usize,
    pub step: usize,
    pub first_blocked: usize,
}

#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
enum Ev {
    Start(usize, usize),
    Done(usize, usize),
}

/// The graph of events with the accepted extra edges.
struct Needs<'a> {
    adg: &'a Adg,
    extra: HashMap<Ev, Vec<Ev>>,
}

impl Needs<'_> {
    fn of(&self, e: Ev) -> Vec<Ev> {
        let mut out = Vec::new();
        match e {
            Ev::Start(a, k) => {
                if k > 0 {
                    out.push(Ev::Done(a, k - 1));
                }
                out.extend(self.adg.deps[a].iter().filter(|d| d.step == k).map(|d| Ev::Done(d.on, d.leave_step)));
            }
            Ev::Done(a, k) => out.push(Ev::Start(a, k)),
        }
        out.extend(self.extra.get(&e).into_iter().flatten().copied());
        out
    }

    /// Whether `from` (transitively) needs `target`.
    fn reaches(&self, from: Ev, target: Ev) -> bool {
        let mut seen = std::collections::HashSet::new();
        let mut stack = vec![from];
        while let Some(e) = stack.pop() {
            if e == target {
                return true;
            }
            if seen.insert(e) {
                stack.extend(self.of(e));
            }
        }
        false
    }
}

/// Per candidate (in the given order), whether it may move back.
pub fn accept(adg: &Adg, candidates: &[Candidate]) -> Vec<bool> {
    let mut order: Vec<usize> = (0..candidates.len()).collect();
    order.sort_by_key(|&c| (candidates[c].step, candidates[c].agent));
    let mut needs = Needs { adg, extra: HashMap::new() };
    let mut ok = vec![false; candidates.len()];
    for c in order {
        let Candidate { agent: j, step: k, first_blocked: m } = candidates[c];
        if m >= k {
            ok[c] = true;
            continue;
        }
        let waited: Vec<Ev> =
            adg.deps[j].iter().filter(|d| d.step == k).map(|d| Ev::Done(d.on, d.leave_step)).collect();
        if waited.iter().all(|&w| !needs.reaches(w, Ev::Done(j, m))) {
            needs.extra.entry(Ev::Done(j, m)).or_default().extend(waited);
            ok[c] = true;
        }
    }
    ok
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_leader_that_waits_for_a_third_may_hold_back() {
        // a0 waits at (2,0) for a2 to leave (3,0); a1 follows a0 one step behind.
        let a0 = vec![[0, 0], [1, 0], [2, 0], [3, 0], [4, 0]];
        let a1 = vec![[0, 1], [0, 0], [1, 0], [2, 0], [3, 0]];
        let a2 = vec![[3, 0], [3, 1], [3, 2], [3, 2], [3, 2]];
        let g = Adg::of_tiles(1.0, vec![a0, a1, a2]);
        assert!(g.deps[0].iter().any(|d| d.step == 2 && d.on == 2));
        assert_eq!(accept(&g, &[Candidate { agent: 0, step: 2, first_blocked: 0 }]), [true]);
    }

    #[test]
    fn no_hold_back_where_the_waited_for_robot_needs_the_held_one() {
        // A 2 x 2 block: a0 moves (0,0) -> (1,0) -> (1,1); at step 0, a1 follows it into (0,0)
        // from (0,1) and a2 follows a1 into (0,1) from (1,1); a0's move at step 1 into (1,1)
        // waits for a2 to leave it. Holding a0 back before it has left (0,0) would keep a1, and
        // so a2, from moving: a deadlock.
        let a0 = vec![[0, 0], [1, 0], [1, 1], [1, 1]];
        let a1 = vec![[0, 1], [0, 0], [0, 0], [0, 0]];
        let a2 = vec![[1, 1], [0, 1], [0, 1], [0, 1]];
        let g = Adg::of_tiles(1.0, vec![a0.clone(), a1, a2]);
        assert!(g.deps[0].iter().any(|d| d.step == 1 && d.on == 2 && d.leave_step == 0));
        assert_eq!(accept(&g, &[Candidate { agent: 0, step: 1, first_blocked: 0 }]), [false]);
        // Not blocking the move a1 waits for (held after leaving (0,0)): allowed.
        assert_eq!(accept(&g, &[Candidate { agent: 0, step: 1, first_blocked: 1 }]), [true]);
        // Without a1 in the block (a2 goes elsewhere), the same hold may move back.
        let a2 = vec![[1, 1], [2, 1], [2, 1], [2, 1]];
        let g = Adg::of_tiles(1.0, vec![a0, a2]);
        assert_eq!(accept(&g, &[Candidate { agent: 0, step: 1, first_blocked: 0 }]), [true]);
    }

    #[test]
    fn two_holds_back_that_together_deadlock_are_not_both_accepted() {
        // A 2 x 2 block: a0 goes (0,0) -> (0,1) -> (1,1), a1 goes (1,1) -> (1,0) -> (0,0); each
        // moves at step 1 into the tile the other left at step 0. Either hold moved back before
        // its robot left its start tile is safe alone; both together: each waits for the other.
        let a0 = vec![[0, 0], [0, 1], [1, 1]];
        let a1 = vec![[1, 1], [1, 0], [0, 0]];
        let g = Adg::of_tiles(1.0, vec![a0, a1]);
        let c0 = Candidate { agent: 0, step: 1, first_blocked: 0 };
        let c1 = Candidate { agent: 1, step: 1, first_blocked: 0 };
        assert_eq!(accept(&g, &[c0]), [true]);
        assert_eq!(accept(&g, &[c1]), [true]);
        assert_eq!(accept(&g, &[c1, c0]), [false, true]);
    }
}
