//! Plan smoothing after the search: an agent that steps off a vertex and straight back
//! (A -> B -> A) waits at A instead, wherever that creates no conflict. The paths keep their
//! lengths and last arrivals, so every cost (and the makespan) is unchanged; robots are spared
//! two needless moves (and a U-turn each).
//!
//! Only the changed path is checked against the others ([`ConflictFinder::find_for`]): the plan
//! was conflict-free before, so it is after exactly when that path has no conflict.

use crate::conflicts::ConflictFinder;
use ozomapf_core::{Semantics, VertexId};

/// Smooths `paths` (a conflict-free plan under `semantics`, distinct goals) in place,
/// deterministically: agents in order, times ascending, until nothing changes.
pub fn smooth(paths: &mut [Vec<VertexId>], semantics: Semantics, finder: &ConflictFinder) {
    let mut found = Vec::new();
    let mut changed = true;
    while changed {
        changed = false;
        for agent in 0..paths.len() {
            // Not the step before the last arrival: that would change the agent's cost.
            for t in 1..paths[agent].len().saturating_sub(2) {
                let p = &paths[agent];
                let (before, here) = (p[t - 1], p[t]);
                if here == before || p[t + 1] != before {
                    continue;
                }
                paths[agent][t] = before;
                found.clear();
                finder.find_for(paths, agent, semantics, &mut found);
                if found.is_empty() {
                    changed = true;
                } else {
                    paths[agent][t] = here;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_off_and_back_becomes_a_wait_unless_it_conflicts() {
        let finder = ConflictFinder::default();
        // Alone: 0 -> 1 -> 0 -> 1 -> 2 waits at 0 instead; length and last arrival kept.
        let mut alone = vec![vec![0, 1, 0, 1, 2]];
        smooth(&mut alone, Semantics::Standard, &finder);
        assert_eq!(alone, vec![vec![0, 0, 0, 1, 2]]);
        // Another agent is at 0 at t = 1 (standard) or enters it at t = 2 (m2u): waiting at 0
        // would collide, so the first agent waits at 1 instead (its second back-and-forth).
        for (semantics, other) in [(Semantics::Standard, vec![3, 0, 4]), (Semantics::M2u, vec![3, 3, 0, 4])] {
            let mut crossing = vec![vec![0, 1, 0, 1, 2], other.clone()];
            smooth(&mut crossing, semantics, &finder);
            assert_eq!(crossing, vec![vec![0, 1, 1, 1, 2], other], "{semantics}");
        }
        // The step before the last arrival is never changed (it would lower the cost).
        let mut end = vec![vec![5, 0, 1, 0]];
        smooth(&mut end, Semantics::Standard, &finder);
        assert_eq!(end, vec![vec![5, 0, 1, 0]]);
    }
}
