//! The small dense family (`generate::dense`): SAT's plans pass the validator and cost what the
//! brute force finds where it reaches (three agents on the smaller maps) and what CBS finds where
//! it finishes within a node budget, in both semantics; `auto` takes CBS then SAT on them.

use ozomapf_core::{validate, Semantics};
use ozomapf_solve::auto::{choose, Choice};
use ozomapf_solve::brute_force::{optimal_cost, BruteForce};
use ozomapf_solve::generate::dense::dense_instances;
use ozomapf_solve::sat::{solve, SatConfig};
use ozomapf_solve::{CbsConfig, SolveOptions, SolveOutcome};

#[test]
fn the_dense_family_is_solved_optimally_by_sat_against_brute_force_and_cbs() {
    let family = dense_instances(1, 200);
    let (mut solved, mut by_brute_force, mut by_cbs) = (0, 0, 0);
    // A budget of SAT calls keeps the run short (the benchmark solves all of them).
    let sat_config = SatConfig { bound_limit: Some(40), ..SatConfig::default() };
    let cbs_config = CbsConfig { node_limit: Some(300), ..CbsConfig::default() };
    for (n, inst) in family.iter().enumerate().filter(|(n, _)| n % 3 == 0) {
        let semantics = Semantics::ALL[n % 2];
        let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
        let SolveOutcome::Solved { plan, cost, .. } = solve(inst, &opts, &sat_config) else { continue };
        let costs = validate(inst, &plan, semantics).unwrap_or_else(|v| panic!("{} {semantics}: {v}", inst.title));
        assert_eq!(costs.sum_of_costs, cost, "{}", inst.title);
        solved += 1;
        if inst.agents.len() == 3 && inst.grid.num_free() <= 30 {
            match optimal_cost(inst, semantics, 60_000) {
                BruteForce::Optimal(best) => {
                    assert_eq!(cost, best, "{} {semantics}: brute force {best}", inst.title);
                    by_brute_force += 1;
                }
                BruteForce::Infeasible => panic!("{} {semantics}: the brute force finds no plan", inst.title),
                BruteForce::TooLarge => {}
            }
        }
        if let SolveOutcome::Solved { plan, cost: c, .. } = ozomapf_solve::solve_with(inst, &opts, &cbs_config) {
            validate(inst, &plan, semantics).unwrap_or_else(|v| panic!("cbs {} {semantics}: {v}", inst.title));
            assert_eq!(cost, c, "{} {semantics}: cbs {c}, sat {cost}", inst.title);
            by_cbs += 1;
        }
        // Every map of the family has at most 64 free tiles, and 3 or more agents.
        assert_eq!(choose(inst, &CbsConfig::default()), Choice::CbsThenSat, "{}", inst.title);
    }
    eprintln!("{solved} solved, {by_brute_force} against the brute force, {by_cbs} against CBS");
    assert!(solved >= 40 && by_brute_force >= 6 && by_cbs >= 30, "{solved} / {by_brute_force} / {by_cbs}");
}

#[test]
fn auto_picks_cbs_for_large_maps_and_other_objectives() {
    let inst = &dense_instances(1, 1)[0];
    let makespan = CbsConfig { objective: ozomapf_solve::Objective::Makespan, ..CbsConfig::default() };
    assert_eq!(choose(inst, &makespan), Choice::Cbs);
    let robust = CbsConfig { k_robust: 1, ..CbsConfig::default() };
    assert_eq!(choose(inst, &robust), Choice::Cbs);
    let mut large = inst.clone();
    large.grid = ozomapf_core::Grid::open(9, 8);
    assert_eq!(choose(&large, &CbsConfig::default()), Choice::Cbs);
    let opts = SolveOptions::default();
    let SolveOutcome::Solved { plan, .. } = ozomapf_solve::auto::solve(&large, &opts, &CbsConfig::default()) else {
        panic!("open 9x8")
    };
    assert_eq!(plan.solver.expect("info").name, "cbs");
}

#[test]
fn auto_hands_a_stalled_cbs_over_to_the_core_guided_search_and_keeps_the_optimum() {
    // dense-1-040 (6x6, 7 agents, standard): CBS does not finish within its 1,000 nodes, so the
    // core-guided search answers; its cost must equal the bottom-up search's (which shares only
    // the formula: a global bound refuted one at a time instead of cores) and lie at or above the
    // bound CBS proved.
    let inst = dense_instances(1, 41).pop().expect("41 instances");
    assert!(inst.title.starts_with("dense-1-040"), "{}", inst.title);
    let semantics = Semantics::Standard;
    let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
    let first = CbsConfig { node_limit: Some(ozomapf_solve::auto::cbs_nodes(&inst)), ..CbsConfig::default() };
    let SolveOutcome::NoPlan { stats: cbs, .. } = ozomapf_solve::solve_with(&inst, &opts, &first) else {
        panic!("CBS finished within its budget: the hand-over is not exercised")
    };
    let SolveOutcome::Solved { plan, cost, .. } = ozomapf_solve::auto::solve(&inst, &opts, &CbsConfig::default())
    else {
        panic!("auto found no plan")
    };
    assert_eq!(plan.solver.as_ref().expect("info").name, "sat");
    let costs = validate(&inst, &plan, semantics).unwrap_or_else(|v| panic!("auto's plan: {v}"));
    assert_eq!(costs.sum_of_costs, cost);
    assert!(cost >= cbs.lower_bound, "{cost} below CBS's bound {}", cbs.lower_bound);
    let bottom_up = SatConfig { core_guided: false, ..SatConfig::default() };
    let SolveOutcome::Solved { plan, cost: c, .. } = solve(&inst, &opts, &bottom_up) else { panic!("bottom-up") };
    validate(&inst, &plan, semantics).unwrap_or_else(|v| panic!("bottom-up plan: {v}"));
    assert_eq!(cost, c, "auto {cost}, bottom-up {c}");
}
