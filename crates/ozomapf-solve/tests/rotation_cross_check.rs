//! Rotation-aware planning (the one CBS over (tile, heading) states) against the independent
//! brute force on random small instances, per semantics and start-heading rule (free, one
//! heading for all, one per agent; each rule checked on many instances): equal optimal costs,
//! agreement on infeasibility, and every plan valid under the heading-aware validator
//! (`validate_rotations`, with the fixed start headings where they are fixed) with the costs it
//! states. Free start headings are also checked against every fixed assignment: the free optimum
//! is the least of theirs.

mod common;

use common::{random_instance, Rng};
use ozomapf_core::rotation::{validate_rotations, validate_rotations_from};
use ozomapf_core::{Dir, Instance, Semantics};
use ozomapf_solve::rotation::brute_force::{optimal_cost, BruteForce};
use ozomapf_solve::rotation::{solve_rotations_with, StartHeadings};
use ozomapf_solve::{CbsConfig, NoPlanReason, SolveOptions, SolveOutcome};
use std::time::Instant;

/// Instances with a plan to compare, per semantics (infeasible ones come on top).
const SOLVED: usize = 220;
/// Of them, at least this many per start-heading rule (free, all, per agent).
const PER_RULE: usize = 50;
const MAX_STATES: usize = 150_000;
/// Constraint-tree expansions per search: searches are cut by count, never by the wall clock, so
/// every outcome is the same on every machine.
const BUDGET: u64 = 5_000;
/// Expansions on an instance the brute force proved infeasible.
const INFEASIBLE_BUDGET: u64 = 300;

/// Rotation-aware CBS with no time limit and a budget of `budget` expansions.
fn solve_budgeted(inst: &Instance, semantics: Semantics, start: &StartHeadings, budget: u64) -> SolveOutcome {
    let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
    solve_rotations_with(inst, &opts, start, &CbsConfig { node_limit: Some(budget), ..CbsConfig::default() })
}

/// A random start-heading rule, and its index (0 free, 1 all, 2 per agent).
fn random_headings(rng: &mut Rng, inst: &Instance) -> (usize, StartHeadings) {
    let rule = rng.range(0, 2) as usize;
    let start = match rule {
        0 => StartHeadings::Free,
        1 => StartHeadings::All(Dir::ALL[rng.range(0, 3) as usize]),
        _ => StartHeadings::PerAgent((0..inst.agents.len()).map(|_| Dir::ALL[rng.range(0, 3) as usize]).collect()),
    };
    (rule, start)
}

fn fixed_starts(start: &StartHeadings, n: usize) -> Option<Vec<Dir>> {
    match start {
        StartHeadings::Free => None,
        StartHeadings::All(d) => Some(vec![*d; n]),
        StartHeadings::PerAgent(v) => Some(v.clone()),
    }
}

fn cross_check(semantics: Semantics, seed: u64) {
    let mut rng = Rng::new(seed);
    let (mut solved, mut infeasible, mut too_large, mut timed_out) = (0, 0, 0, 0);
    let mut bf_s = 0.0;
    let mut per_rule = [0usize; 3];
    while solved < SOLVED || per_rule.iter().any(|&n| n < PER_RULE) {
        let inst = random_instance(&mut rng, 3);
        let (rule, start) = random_headings(&mut rng, &inst);
        let t0 = Instant::now();
        let bf = optimal_cost(&inst, semantics, &start, MAX_STATES);
        bf_s += t0.elapsed().as_secs_f64();
        match bf {
            BruteForce::TooLarge => {
                too_large += 1;
                assert!(too_large < 10 * SOLVED, "too many instances too large for brute force");
                continue;
            }
            BruteForce::Optimal(c) => {
                let (plan, cost) = match solve_budgeted(&inst, semantics, &start, BUDGET) {
                    SolveOutcome::Solved { plan, cost, .. } => (plan, cost),
                    SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound }, stats } => {
                        // Plain CBS is exponential on tight puzzles; its bound must still hold.
                        assert!(lower_bound <= c, "lower bound {lower_bound} above the optimum {c} on {inst:?}");
                        assert_eq!(stats.expanded, BUDGET, "stopped before its budget on {inst:?}");
                        timed_out += 1;
                        continue;
                    }
                    other => panic!("{other:?} for {inst:?} under {semantics} with {start:?}; brute force finds {c}"),
                };
                assert_eq!(cost, c, "CBS cost {cost} != brute force {c} on {inst:?} under {semantics} with {start:?}");
                let costs = validate_rotations(&inst, &plan, semantics)
                    .unwrap_or_else(|v| panic!("invalid plan {plan:?} on {inst:?}: {v}"));
                assert_eq!(costs.sum_of_costs, c);
                assert_eq!(plan.stated_cost, Some(c));
                assert_eq!(plan.stated_makespan, Some(costs.makespan));
                if let Some(s) = fixed_starts(&start, inst.agents.len()) {
                    validate_rotations_from(&inst, &plan, semantics, Some(&s)).unwrap();
                }
                solved += 1;
                per_rule[rule] += 1;
            }
            BruteForce::Infeasible => {
                // Both outcomes are right: CBS proves infeasibility when the tree runs out of
                // branches, else it spends its budget; it must never find a plan.
                match solve_budgeted(&inst, semantics, &start, INFEASIBLE_BUDGET) {
                    SolveOutcome::Solved { plan, .. } => {
                        panic!("CBS found {plan:?} for an infeasible instance {inst:?} under {semantics}")
                    }
                    SolveOutcome::NoPlan {
                        reason:
                            NoPlanReason::Infeasible { .. }
                            | NoPlanReason::TimeLimit { .. }
                            | NoPlanReason::MemoryLimit { .. },
                        ..
                    } => infeasible += 1,
                }
            }
        }
    }
    eprintln!(
        "{semantics}: {solved} solved with the brute-force cost (free / all / per agent: {per_rule:?}), {infeasible} \
         infeasible, {timed_out} feasible but over the budget ({BUDGET} expansions), {too_large} skipped as too large for brute force; brute \
         force took {bf_s:.1} s"
    );
    // CBS is exponential on tight puzzles (a feasible instance of 3 agents in a few tiles may
    // need very many splits); a few of these may spend the budget, each with a sound bound.
    assert!(timed_out <= 3, "{timed_out} feasible instances over the budget");
    assert!(infeasible > 0, "no infeasible instance was generated");
}

#[test]
fn rotation_cbs_matches_brute_force_standard() {
    cross_check(Semantics::Standard, 11);
}

#[test]
fn rotation_cbs_matches_brute_force_m2u() {
    cross_check(Semantics::M2u, 12);
}

/// The cost of `inst` under `start`, `None` when it has no plan.
fn solved_cost(inst: &Instance, semantics: Semantics, start: &StartHeadings) -> Option<u64> {
    match solve_budgeted(inst, semantics, start, BUDGET) {
        SolveOutcome::Solved { plan, cost, .. } => {
            let fixed = fixed_starts(start, inst.agents.len());
            let costs = validate_rotations_from(inst, &plan, semantics, fixed.as_deref())
                .unwrap_or_else(|v| panic!("invalid plan {plan:?} on {inst:?} with {start:?}: {v}"));
            assert_eq!(costs.sum_of_costs, cost);
            Some(cost)
        }
        SolveOutcome::NoPlan { reason: NoPlanReason::Infeasible { .. }, .. } => None,
        other => panic!("{other:?} on {inst:?} with {start:?}"),
    }
}

/// With free start headings the solver picks each agent's best one: the free optimum is the
/// least optimum over all 4^k fixed per-agent assignments (k <= 2 agents).
fn free_is_best_fixed(semantics: Semantics, seed: u64) {
    let mut rng = Rng::new(seed);
    let mut compared = 0;
    let mut free_beats_default = 0;
    while compared < 60 {
        let inst = random_instance(&mut rng, 2);
        let k = inst.agents.len();
        let bf = optimal_cost(&inst, semantics, &StartHeadings::Free, MAX_STATES);
        if !matches!(bf, BruteForce::Optimal(_)) {
            continue;
        }
        let free = solved_cost(&inst, semantics, &StartHeadings::Free);
        let mut best: Option<u64> = None;
        for code in 0..4usize.pow(k as u32) {
            let dirs: Vec<Dir> = (0..k).map(|i| Dir::ALL[(code >> (2 * i)) & 3]).collect();
            if let Some(c) = solved_cost(&inst, semantics, &StartHeadings::PerAgent(dirs)) {
                best = Some(best.map_or(c, |b| b.min(c)));
            }
        }
        assert_eq!(free, best, "free start headings vs the best fixed ones on {inst:?} under {semantics}");
        let default = solved_cost(&inst, semantics, &StartHeadings::All(Dir::Right));
        free_beats_default += usize::from(default.is_none_or(|d| Some(d) > free));
        compared += 1;
    }
    assert!(free_beats_default > 0, "no instance where a free start heading is cheaper than facing right");
}

#[test]
fn free_start_headings_are_the_best_fixed_ones_standard() {
    free_is_best_fixed(Semantics::Standard, 21);
}

#[test]
fn free_start_headings_are_the_best_fixed_ones_m2u() {
    free_is_best_fixed(Semantics::M2u, 22);
}
