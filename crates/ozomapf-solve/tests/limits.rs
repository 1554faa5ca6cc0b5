//! The time limit and the node budget stop the search with a sound lower bound; solving is
//! deterministic. No test here measures the wall clock itself: the time limit is checked on the
//! solver's own clock (its `time_s`), the budget by its count of expansions.

mod common;

use common::{check_solved, random_instance, read_ozomap, Rng};
use ozomapf_core::{Agent, Cell, Grid, Instance, Semantics};
use ozomapf_solve::brute_force::{optimal_cost, BruteForce};
use ozomapf_solve::{solve, solve_with, CbsConfig, NoPlanReason, SolveOptions, SolveOutcome, SolveStats};
use std::time::Duration;

/// Many agents in a crowded open grid: far beyond what CBS proves within 0.2 s or 200 expansions.
fn hard_instance() -> Instance {
    let mut rng = Rng::new(7);
    let grid = Grid::open(8, 8);
    let mut cells: Vec<Cell> = (0..64).map(|v| grid.cell(v)).collect();
    rng.shuffle(&mut cells);
    let mut goals = cells.clone();
    rng.shuffle(&mut goals);
    let agents =
        (0..40).map(|i| Agent { name: Instance::default_agent_name(i), start: cells[i], goal: goals[i] }).collect();
    Instance { title: "crowded".into(), grid, agents }
}

#[test]
fn time_limit_is_respected_with_a_sound_lower_bound() {
    let inst = hard_instance();
    let sic = inst.sum_of_individual_costs().expect("reachable");
    for semantics in Semantics::ALL {
        let opts = SolveOptions { semantics, time_limit: Some(Duration::from_millis(200)), seed: 0 };
        let stats = stopped(&solve(&inst, &opts), sic);
        // The search ran until its clock passed the limit (how long after depends on the machine).
        assert!(stats.time_s >= 0.2, "{semantics}: stopped after {} s", stats.time_s);
        eprintln!("{semantics}: lower bound {} (SIC {sic}), {} HL nodes expanded", stats.lower_bound, stats.expanded);
    }
}

/// The statistics of a search stopped by its limit, with a lower bound at least `sic`.
fn stopped(out: &SolveOutcome, sic: u64) -> SolveStats {
    match out {
        SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound }, stats } => {
            assert!(*lower_bound >= sic, "lower bound {lower_bound} < SIC {sic}");
            assert_eq!(stats.lower_bound, *lower_bound);
            assert!(stats.low_level_calls >= 1);
            stats.clone()
        }
        other => panic!("expected a search stopped by its limit, got {other:?}"),
    }
}

/// The node budget stops the search after exactly that many expansions, on any machine, with the
/// same statistics every time, in every semantics, optimal or bounded-suboptimal (EECBS).
#[test]
fn node_budget_stops_after_exactly_that_many_expansions() {
    let inst = hard_instance();
    let sic = inst.sum_of_individual_costs().expect("reachable");
    for semantics in Semantics::ALL {
        for suboptimality in [1.0, 1.05] {
            let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
            let config = CbsConfig { node_limit: Some(40), suboptimality, ..CbsConfig::default() };
            let a = stopped(&solve_with(&inst, &opts, &config), sic);
            let b = stopped(&solve_with(&inst, &opts, &config), sic);
            assert_eq!(a.expanded, 40, "{semantics} w={suboptimality}");
            assert_eq!(
                (a.generated, a.low_level_expanded, a.lower_bound),
                (b.generated, b.low_level_expanded, b.lower_bound)
            );
        }
    }
}

/// A budget that suffices changes nothing; one expansion less stops the search. The plan's node
/// is taken from the open list after the expansions that made it: a search that finds its plan
/// after E expansions needs a budget of E + 1.
#[test]
fn node_budget_just_enough_or_one_short() {
    let inst = read_ozomap("5x3_3a_ordering", include_str!("data/5x3_3a_ordering.ozomap"));
    for semantics in Semantics::ALL {
        let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
        let free = solve(&inst, &opts);
        let (cost, stats) = check_solved(&inst, semantics, &free);
        let BruteForce::Optimal(best) = optimal_cost(&inst, semantics, 400_000) else { panic!("brute force") };
        assert_eq!(cost, best);
        let e = stats.expanded;
        assert!(e >= 2, "{semantics}: {e} expansions: nothing to cut");
        let enough = solve_with(&inst, &opts, &CbsConfig { node_limit: Some(e + 1), ..CbsConfig::default() });
        let (SolveOutcome::Solved { plan: a, .. }, SolveOutcome::Solved { plan: b, .. }) = (&free, &enough) else {
            panic!("{semantics}: a budget of {} did not solve: {enough:?}", e + 1)
        };
        assert_eq!(a.paths, b.paths);
        let short = solve_with(&inst, &opts, &CbsConfig { node_limit: Some(e), ..CbsConfig::default() });
        let cut = stopped(&short, inst.sum_of_individual_costs().expect("reachable"));
        assert_eq!(cut.expanded, e);
        assert!(cut.lower_bound <= best);
    }
}

#[test]
fn zero_time_limit_gives_up_at_once() {
    let inst = hard_instance();
    let opts = SolveOptions { time_limit: Some(Duration::ZERO), ..SolveOptions::default() };
    let out = solve(&inst, &opts);
    assert!(matches!(out, SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { .. }, .. }), "{out:?}");
}

#[test]
fn unreachable_goal_is_reported_by_name() {
    let mut grid = Grid::open(3, 1);
    grid.add_wall(Cell::new(1, 0), Cell::new(2, 0));
    let agents = vec![
        Agent { name: "robot-a".into(), start: Cell::new(1, 0), goal: Cell::new(0, 0) },
        Agent { name: "robot-b".into(), start: Cell::new(0, 0), goal: Cell::new(2, 0) },
    ];
    let inst = Instance { title: "walled".into(), grid, agents };
    match solve(&inst, &SolveOptions::default()) {
        SolveOutcome::NoPlan { reason: NoPlanReason::Infeasible { agent, message }, .. } => {
            assert_eq!(agent, 1);
            assert!(message.contains("robot-b"), "{message}");
        }
        other => panic!("expected infeasible, got {other:?}"),
    }
}

#[test]
fn solving_is_deterministic() {
    let mut rng = Rng::new(99);
    // Feasible random instances (an infeasible one would only run into the time limit).
    let mut instances: Vec<Instance> = (0..40)
        .map(|_| random_instance(&mut rng, 4))
        .filter(|i| Semantics::ALL.iter().all(|&s| matches!(optimal_cost(i, s, 60_000), BruteForce::Optimal(_))))
        .collect();
    assert!(instances.len() >= 15);
    instances.push(read_ozomap("5x3_3a_ordering", include_str!("data/5x3_3a_ordering.ozomap")));
    instances.push(read_ozomap("8x3_6a_swap", include_str!("data/8x3_6a_swap.ozomap")));
    for inst in &instances {
        for semantics in Semantics::ALL {
            // The m2u swap map is slow in a debug build; the standard one is enough here.
            if inst.title == "8x3_6a_swap" && semantics == Semantics::M2u {
                continue;
            }
            let opts = SolveOptions { semantics, time_limit: None, seed: 3 };
            let (a, b) = (solve(inst, &opts), solve(inst, &opts));
            match (&a, &b) {
                (SolveOutcome::Solved { plan: pa, .. }, SolveOutcome::Solved { plan: pb, .. }) => {
                    check_solved(inst, semantics, &a);
                    assert_eq!(pa.paths, pb.paths, "{semantics}: two solves differ on {inst:?}");
                    assert_eq!(pa.solver.as_ref().map(|s| s.seed), Some(3));
                    let (sa, sb) = (&pa.solver.as_ref().unwrap().stats, &pb.solver.as_ref().unwrap().stats);
                    assert_eq!(sa["expanded"], sb["expanded"]);
                    assert_eq!(sa["low_level_expanded"], sb["low_level_expanded"]);
                }
                _ => panic!("{semantics}: outcomes differ: {a:?} vs {b:?}"),
            }
        }
    }
}
