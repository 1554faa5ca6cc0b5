//! An independent reference for rotation-aware planning, for tests: Dijkstra over joint states.
//!
//! It shares no code with the CBS: a state is, per agent, its tile and heading plus a
//! "finished" flag. An agent on its goal tile may declare itself finished at zero cost, after
//! which it never acts again (it still occupies its goal). Each joint time step costs the number
//! of unfinished agents; in one step every unfinished agent waits, turns 90 degrees left or
//! right, or moves one tile along its heading. The distance to the all-finished state is the
//! optimal sum-of-costs. Joint steps are checked here, per semantics: no two agents on one tile
//! afterwards; standard: no swap along an edge; m2u: a moving agent's target tile was free of
//! every agent before the step.

use super::StartHeadings;
use ozomapf_core::rotation::{turn_left, turn_right};
use ozomapf_core::{Cell, Dir, Instance, Semantics};
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

/// The brute-force verdict.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum BruteForce {
    /// The optimal sum-of-costs.
    Optimal(u64),
    /// No plan exists (every reachable joint state was explored).
    Infeasible,
    /// More than `max_states` joint states would have to be stored.
    TooLarge,
}

/// One agent's part of a joint state.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
struct Pose {
    cell: Cell,
    heading: Dir,
}

/// Optimal sum-of-costs of `instance` with rotations under `semantics` and these start
/// headings, storing at most `max_states` joint states. A malformed instance or start-heading
/// list is `Infeasible`.
pub fn optimal_cost(instance: &Instance, semantics: Semantics, start: &StartHeadings, max_states: usize) -> BruteForce {
    if instance.check().is_err() {
        return BruteForce::Infeasible;
    }
    let k = instance.agents.len();
    if k > 16 {
        return BruteForce::TooLarge;
    }
    let grid = &instance.grid;
    let per_agent: Vec<Vec<Dir>> = match start {
        StartHeadings::Free => vec![Dir::ALL.to_vec(); k],
        StartHeadings::All(d) => vec![vec![*d]; k],
        StartHeadings::PerAgent(v) if v.len() == k => v.iter().map(|d| vec![*d]).collect(),
        StartHeadings::PerAgent(_) => return BruteForce::Infeasible,
    };
    let all_done: u32 = (1u32 << k) - 1;
    let mut index: HashMap<(Vec<Pose>, u32), usize> = HashMap::new();
    let mut states: Vec<(Vec<Pose>, u32)> = Vec::new();
    let mut dist: Vec<u64> = Vec::new();
    let mut heap = BinaryHeap::new();
    // Every combination of allowed start headings, at distance 0.
    let mut combo = vec![0usize; k];
    loop {
        let poses: Vec<Pose> =
            (0..k).map(|i| Pose { cell: instance.agents[i].start, heading: per_agent[i][combo[i]] }).collect();
        index.insert((poses.clone(), 0), states.len());
        heap.push(Reverse((0u64, states.len())));
        states.push((poses, 0));
        dist.push(0);
        let mut i = 0;
        while i < k {
            combo[i] += 1;
            if combo[i] < per_agent[i].len() {
                break;
            }
            combo[i] = 0;
            i += 1;
        }
        if i == k {
            break;
        }
    }
    let options = |p: Pose| -> Vec<Pose> {
        let mut v = vec![
            p,
            Pose { cell: p.cell, heading: turn_left(p.heading) },
            Pose { cell: p.cell, heading: turn_right(p.heading) },
        ];
        let ahead = p.cell.step(p.heading);
        if grid.has_edge(p.cell, ahead) {
            v.push(Pose { cell: ahead, heading: p.heading });
        }
        v
    };
    while let Some(Reverse((d, s))) = heap.pop() {
        if d > dist[s] {
            continue;
        }
        let (poses, done) = states[s].clone();
        if done == all_done {
            return BruteForce::Optimal(d);
        }
        let mut successors: Vec<((Vec<Pose>, u32), u64)> = Vec::new();
        for i in 0..k {
            if done & (1 << i) == 0 && poses[i].cell == instance.agents[i].goal {
                successors.push(((poses.clone(), done | (1 << i)), 0));
            }
        }
        let unfinished = (0..k).filter(|i| done & (1 << i) == 0).count() as u64;
        let choices: Vec<Vec<Pose>> =
            (0..k).map(|i| if done & (1 << i) != 0 { vec![poses[i]] } else { options(poses[i]) }).collect();
        let mut pick = vec![0usize; k];
        loop {
            let next: Vec<Pose> = (0..k).map(|i| choices[i][pick[i]]).collect();
            if next != poses && legal(&poses, &next, semantics) {
                successors.push(((next, done), unfinished));
            }
            let mut i = 0;
            while i < k {
                pick[i] += 1;
                if pick[i] < choices[i].len() {
                    break;
                }
                pick[i] = 0;
                i += 1;
            }
            if i == k {
                break;
            }
        }
        for (state, c) in successors {
            let nd = d + c;
            match index.get(&state) {
                Some(&j) => {
                    if nd < dist[j] {
                        dist[j] = nd;
                        heap.push(Reverse((nd, j)));
                    }
                }
                None => {
                    if states.len() >= max_states {
                        return BruteForce::TooLarge;
                    }
                    index.insert(state.clone(), states.len());
                    heap.push(Reverse((nd, states.len())));
                    states.push(state);
                    dist.push(nd);
                }
            }
        }
    }
    BruteForce::Infeasible
}

fn legal(before: &[Pose], after: &[Pose], semantics: Semantics) -> bool {
    let k = before.len();
    for i in 0..k {
        for j in i + 1..k {
            if after[i].cell == after[j].cell {
                return false;
            }
        }
    }
    for i in 0..k {
        if before[i].cell == after[i].cell {
            continue;
        }
        for j in 0..k {
            if j == i {
                continue;
            }
            let blocked = match semantics {
                Semantics::Standard => before[j].cell == after[i].cell && after[j].cell == before[i].cell,
                Semantics::M2u => before[j].cell == after[i].cell,
            };
            if blocked {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use ozomapf_core::Grid;

    #[test]
    fn one_agent_turns_then_moves() {
        let grid = Grid::open(2, 2);
        let a = ozomapf_core::Agent { name: "a1".into(), start: Cell::new(0, 0), goal: Cell::new(1, 1) };
        let inst = Instance { title: "t".into(), grid, agents: vec![a] };
        // Facing right: forward, turn right, forward = 3. Facing left: two turns first.
        assert_eq!(
            optimal_cost(&inst, Semantics::Standard, &StartHeadings::All(Dir::Right), 1000),
            BruteForce::Optimal(3)
        );
        assert_eq!(
            optimal_cost(&inst, Semantics::Standard, &StartHeadings::All(Dir::Left), 1000),
            BruteForce::Optimal(4)
        );
        assert_eq!(optimal_cost(&inst, Semantics::Standard, &StartHeadings::Free, 1000), BruteForce::Optimal(3));
    }
}
