//! `--solver sat` (MDD-SAT, core-guided and bottom-up): optimal against the brute force on random
//! small instances in both semantics, equal to CBS on the paper's and the prototype maps, "no plan" with a reason for
//! unreachable goals, instances without a plan, a spent memory budget; every plan through the
//! validator.

mod common;

use common::{random_instance, read_ozomap, Rng};
use ozomapf_core::{validate, Agent, Cell, Grid, Instance, Semantics};
use ozomapf_solve::brute_force::{optimal_cost, BruteForce};
use ozomapf_solve::sat::{solve, solve_core_guided, SatConfig};
use ozomapf_solve::{NoPlanReason, SolveOptions, SolveOutcome};

/// Checks a SAT plan against the validator; returns its cost.
pub fn check(inst: &Instance, semantics: Semantics, out: &SolveOutcome) -> u64 {
    let SolveOutcome::Solved { plan, cost, stats } = out else {
        panic!("expected a plan under {semantics} for {inst:?}, got {out:?}");
    };
    let costs =
        validate(inst, plan, semantics).unwrap_or_else(|v| panic!("invalid {semantics} plan: {v} for {inst:?}"));
    assert_eq!(costs.sum_of_costs, *cost);
    assert!(costs.notes.is_empty(), "{:?}", costs.notes);
    assert_eq!(plan.stated_cost, Some(*cost));
    assert_eq!(plan.stated_makespan, Some(costs.makespan));
    assert_eq!(plan.semantics, Some(semantics));
    let info = plan.solver.as_ref().expect("solver info");
    assert_eq!(info.name, "sat");
    assert_eq!(stats.lower_bound, *cost, "optimal: the bound proven is the cost");
    assert_eq!(info.stats["lower_bound"], *cost);
    for (p, a) in plan.paths.iter().zip(&inst.agents) {
        assert_eq!(p.name.as_deref(), Some(a.name.as_str()));
        let n = p.cells.len();
        assert!(n < 2 || p.cells[n - 1] != p.cells[n - 2], "trailing wait not trimmed");
    }
    *cost
}

fn bounded(n: u32) -> SatConfig {
    SatConfig { bound_limit: Some(n), ..SatConfig::default() }
}

/// The bottom-up search over a global bound (the default is core-guided).
fn bottom_up() -> SatConfig {
    SatConfig { core_guided: false, ..SatConfig::default() }
}

#[test]
fn random_small_instances_match_the_brute_force_in_both_semantics() {
    let mut rng = Rng::new(1515);
    let (mut optimal, mut infeasible) = (0, 0);
    for case in 0..200 {
        let inst = random_instance(&mut rng, 5);
        let semantics = Semantics::ALL[case % 2];
        let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
        match optimal_cost(&inst, semantics, 40_000) {
            BruteForce::Optimal(best) => {
                assert_eq!(check(&inst, semantics, &solve(&inst, &opts, &SatConfig::default())), best, "{inst:?}");
                assert_eq!(check(&inst, semantics, &solve(&inst, &opts, &bottom_up())), best, "{inst:?}");
                optimal += 1;
            }
            BruteForce::Infeasible => {
                // Either an unreachable goal (found at once) or no joint plan: the bound rises.
                for config in [bounded(4), SatConfig { core_guided: false, ..bounded(4) }] {
                    let out = solve(&inst, &opts, &config);
                    assert!(matches!(out, SolveOutcome::NoPlan { .. }), "{semantics} {inst:?}: {out:?}");
                }
                infeasible += 1;
            }
            BruteForce::TooLarge => {}
        }
    }
    assert!(optimal >= 130 && infeasible >= 10, "{optimal} optimal, {infeasible} infeasible");
}

const MAPS: [(&str, &str); 1] = [("8x3_6a_swap", include_str!("data/8x3_6a_swap.ozomap"))];

#[test]
fn every_built_in_map_costs_what_cbs_proves_in_both_semantics() {
    // The paper's and the prototype maps (6x3 with corridors and a tunnel, 4 to 6 robots among
    // them) and the desync maps.
    for name in ozomapf_core::formats::builtin::builtin_names() {
        let inst = ozomapf_core::formats::builtin::builtin(name).expect("built in");
        for semantics in Semantics::ALL {
            let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
            let sat = check(&inst, semantics, &solve(&inst, &opts, &SatConfig::default()));
            let SolveOutcome::Solved { cost, .. } = ozomapf_solve::solve(&inst, &opts) else { panic!("cbs {name}") };
            assert_eq!(sat, cost, "{name} {semantics}");
            assert_eq!(check(&inst, semantics, &solve(&inst, &opts, &bottom_up())), cost, "{name} {semantics}");
        }
    }
}

#[test]
fn an_unreachable_goal_is_infeasible_with_the_agent_named() {
    let mut grid = Grid::open(3, 1);
    grid.set_blocked(Cell::new(1, 0), true);
    let agents = vec![Agent { name: "a".into(), start: Cell::new(0, 0), goal: Cell::new(2, 0) }];
    let inst = Instance { title: "cut".into(), grid, agents };
    let out = solve(&inst, &SolveOptions::default(), &SatConfig::default());
    let SolveOutcome::NoPlan { reason: NoPlanReason::Infeasible { agent: 0, message }, .. } = out else {
        panic!("{out:?}")
    };
    assert!(message.contains("'a'"), "{message}");
}

#[test]
fn a_swap_in_a_corridor_stops_at_the_bound_budget_with_its_bound() {
    let grid = Grid::open(3, 1);
    let agents = vec![
        Agent { name: "a".into(), start: Cell::new(0, 0), goal: Cell::new(2, 0) },
        Agent { name: "b".into(), start: Cell::new(2, 0), goal: Cell::new(0, 0) },
    ];
    let inst = Instance { title: "swap".into(), grid, agents };
    for semantics in Semantics::ALL {
        let opts = SolveOptions { semantics, ..SolveOptions::default() };
        let out = solve(&inst, &opts, &SatConfig { core_guided: false, ..bounded(5) });
        let SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound }, stats } = out else {
            panic!("{out:?}")
        };
        // not an optimum: the sum of distances (4) plus the five bounds refuted
        assert_eq!(lower_bound, 4 + 5, "every bound below LB + 5 refuted");
        assert_eq!(stats.expanded, 5);
    }
}

#[test]
fn a_spent_memory_budget_is_reported_as_the_memory_limit() {
    let text = MAPS[0].1;
    let inst = read_ozomap("8x3_6a_swap", text);
    let config = SatConfig { memory_limit_mib: Some(0), ..bottom_up() };
    let out = solve(&inst, &SolveOptions::default(), &config);
    assert!(matches!(out, SolveOutcome::NoPlan { reason: NoPlanReason::MemoryLimit { .. }, .. }), "{out:?}");
}

#[test]
fn a_lower_bound_proven_elsewhere_starts_the_bounds_there_and_keeps_the_optimum() {
    // As `auto` does: CBS for a few nodes, its lower bound handed to SAT; and the two extremes,
    // the optimum itself (the first bound asked is satisfiable) and a bound below the sum of
    // distances (as without one).
    let mut rng = Rng::new(1516);
    let (mut checked, mut raised) = (0, 0);
    for case in 0..80 {
        let inst = random_instance(&mut rng, 5);
        let semantics = Semantics::ALL[case % 2];
        let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
        let BruteForce::Optimal(best) = optimal_cost(&inst, semantics, 40_000) else { continue };
        let with = |lower_bound| SatConfig { lower_bound: Some(lower_bound), ..bottom_up() };
        let at_optimum = solve(&inst, &opts, &with(best));
        assert_eq!(check(&inst, semantics, &at_optimum), best, "{semantics} {inst:?}");
        let SolveOutcome::Solved { stats, .. } = &at_optimum else { unreachable!("checked") };
        assert_eq!(stats.expanded, 1, "one bound asked: {semantics} {inst:?}");
        assert_eq!(check(&inst, semantics, &solve(&inst, &opts, &with(0))), best, "{semantics} {inst:?}");
        let cbs_bound = cbs_bound_after_3_nodes(&inst, &opts);
        assert!(cbs_bound <= best, "CBS's bound {cbs_bound} above the optimum {best}");
        let sum_of_distances = optimal_sum_of_distances(&inst);
        raised += usize::from(cbs_bound > sum_of_distances);
        assert_eq!(check(&inst, semantics, &solve(&inst, &opts, &with(cbs_bound))), best, "{semantics} {inst:?}");
        checked += 1;
    }
    eprintln!("{checked} checked, {raised} raised");
    assert!(checked >= 45 && raised >= 5, "{checked} checked, {raised} with CBS's bound above the distances");
}

/// CBS's lower bound after 3 constraint-tree nodes (its cost if it solves within them), as
/// `auto` hands one to SAT.
fn cbs_bound_after_3_nodes(inst: &Instance, opts: &SolveOptions) -> u64 {
    let cbs = ozomapf_solve::CbsConfig { node_limit: Some(3), ..ozomapf_solve::CbsConfig::default() };
    match ozomapf_solve::solve_with(inst, opts, &cbs) {
        SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound }, .. } => lower_bound,
        SolveOutcome::Solved { cost, .. } => cost,
        other => panic!("{} {inst:?}: {other:?}", opts.semantics),
    }
}

/// The sum of the agents' distances (the bound SAT starts at without one given).
fn optimal_sum_of_distances(inst: &Instance) -> u64 {
    let out = solve(inst, &SolveOptions::default(), &SatConfig { bound_limit: Some(0), ..bottom_up() });
    let SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound }, .. } = out else { panic!("{out:?}") };
    lower_bound
}

#[test]
fn the_core_guided_search_matches_the_brute_force_whatever_its_first_horizon() {
    // Core-guided (OLL) lower bounding over MDD-SAT formulas without a global bound: optimal on
    // random small instances in both semantics, from the stages (no upper bound), from a horizon
    // of no delay at all (an "upper bound" of the sum of distances: the horizon must grow or be
    // rebuilt from the cost of the first model) and from CBS's lower bound after a few nodes.
    let mut rng = Rng::new(1517);
    let (mut checked, mut above_distances) = (0, 0);
    for case in 0..100 {
        let inst = random_instance(&mut rng, 5);
        let semantics = Semantics::ALL[case % 2];
        let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
        let BruteForce::Optimal(best) = optimal_cost(&inst, semantics, 40_000) else { continue };
        let sum_of_distances = optimal_sum_of_distances(&inst);
        above_distances += usize::from(best > sum_of_distances);
        let core = |config: SatConfig| check(&inst, semantics, &solve_core_guided(&inst, &opts, &config));
        assert_eq!(core(SatConfig::default()), best, "{semantics} {inst:?}");
        let tight = SatConfig { upper_bound: Some(sum_of_distances), ..SatConfig::default() };
        assert_eq!(core(tight), best, "{semantics} {inst:?}");
        let cbs_bound = cbs_bound_after_3_nodes(&inst, &opts);
        assert_eq!(core(SatConfig { lower_bound: Some(cbs_bound), ..SatConfig::default() }), best);
        checked += 1;
    }
    eprintln!("{checked} checked, {above_distances} above the distances");
    assert!(checked >= 50 && above_distances >= 15, "{checked} checked, {above_distances} above the distances");
}

#[test]
fn the_core_guided_search_reports_its_bound_at_the_call_budget() {
    // Two agents swapping in a corridor have no plan: the cores raise the bound until the budget
    // of SAT calls; the bound stays sound (no plan has a cost below it: there is none).
    let grid = Grid::open(3, 1);
    let agents = vec![
        Agent { name: "a".into(), start: Cell::new(0, 0), goal: Cell::new(2, 0) },
        Agent { name: "b".into(), start: Cell::new(2, 0), goal: Cell::new(0, 0) },
    ];
    let inst = Instance { title: "swap".into(), grid, agents };
    let sum_of_distances = optimal_sum_of_distances(&inst);
    for semantics in Semantics::ALL {
        let opts = SolveOptions { semantics, ..SolveOptions::default() };
        let out = solve_core_guided(&inst, &opts, &bounded(12));
        let SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound }, stats } = out else {
            panic!("{out:?}")
        };
        assert!(lower_bound > sum_of_distances, "no bound above the distances ({sum_of_distances}) proven");
        assert!(stats.expanded >= 12, "{}", stats.expanded);
    }
    let config = SatConfig { memory_limit_mib: Some(0), ..SatConfig::default() };
    let out = solve_core_guided(&read_ozomap("8x3_6a_swap", MAPS[0].1), &SolveOptions::default(), &config);
    assert!(matches!(out, SolveOutcome::NoPlan { reason: NoPlanReason::MemoryLimit { .. }, .. }), "{out:?}");
}
