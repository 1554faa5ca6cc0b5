//! `--solver lacam`: every plan passes the validator (random small instances in both semantics,
//! the paper's maps, a larger random map), costs no less than the brute-force optimum, says it is
//! not proven optimal, and its cost over time falls; a seed fixes the plan.

mod common;

use common::{random_instance, read_ozomap, Rng};
use ozomapf_core::{validate, Agent, Cell, Grid, Instance, Semantics};
use ozomapf_solve::brute_force::{optimal_cost, BruteForce};
use ozomapf_solve::lacam::{solve, LacamConfig};
use ozomapf_solve::{SolveOptions, SolveOutcome};
use std::time::Duration;

const MAPS: [(&str, &str); 4] = [
    ("10x2_6a_snake", include_str!("data/10x2_6a_snake.ozomap")),
    ("5x5_4a_rotation", include_str!("data/5x5_4a_rotation.ozomap")),
    ("8x3_6a_swap", include_str!("data/8x3_6a_swap.ozomap")),
    ("5x3_3a_ordering", include_str!("data/5x3_3a_ordering.ozomap")),
];

fn quick() -> LacamConfig {
    LacamConfig { rounds_without_limit: 40, ..LacamConfig::default() }
}

/// Checks a LaCAM plan against the validator and what its stats must say; returns its cost.
fn check(inst: &Instance, semantics: Semantics, out: &SolveOutcome) -> u64 {
    let SolveOutcome::Solved { plan, cost, stats } = out else {
        panic!("expected a plan under {semantics} for {inst:?}, got {out:?}");
    };
    let costs =
        validate(inst, plan, semantics).unwrap_or_else(|v| panic!("invalid {semantics} plan: {v} for {inst:?}"));
    assert_eq!(costs.sum_of_costs, *cost);
    assert!(costs.notes.is_empty(), "{:?}", costs.notes);
    assert_eq!(plan.stated_makespan, Some(costs.makespan));
    assert_eq!(plan.semantics, Some(semantics));
    let info = plan.solver.as_ref().expect("solver info");
    assert_eq!(info.name, "lacam");
    let s = &info.stats;
    assert_eq!(s["optimal"], false);
    assert_eq!(s["lower_bound"], stats.lower_bound);
    let sic: u64 = inst
        .agents
        .iter()
        .map(|a| {
            let d = inst.grid.bfs_distances(inst.grid.vertex(a.goal).expect("goal"));
            d[inst.grid.vertex(a.start).expect("start") as usize] as u64
        })
        .sum();
    assert_eq!(stats.lower_bound, sic, "the lower bound is the sum of the agents' distances");
    assert!(sic <= *cost);
    // The cost over time: falling, later and later, ending at the plan's cost.
    let history: Vec<(f64, u64)> = s["cost_over_time"]
        .as_array()
        .expect("cost_over_time")
        .iter()
        .map(|p| (p[0].as_f64().expect("t_s"), p[1].as_u64().expect("cost")))
        .collect();
    assert!(!history.is_empty());
    assert!(history.windows(2).all(|w| w[0].0 <= w[1].0 && w[0].1 > w[1].1), "{history:?}");
    assert_eq!(history.last().expect("a plan").1, *cost);
    assert_eq!(s["first_cost"], history[0].1);
    for (p, a) in plan.paths.iter().zip(&inst.agents) {
        assert_eq!(p.name.as_deref(), Some(a.name.as_str()));
        let n = p.cells.len();
        assert!(n < 2 || p.cells[n - 1] != p.cells[n - 2], "trailing wait not trimmed");
    }
    *cost
}

#[test]
fn random_small_instances_in_both_semantics_are_valid_and_no_better_than_optimal() {
    let mut rng = Rng::new(15);
    let (mut solved, mut unsettled) = (0, 0);
    for case in 0..160 {
        let inst = random_instance(&mut rng, 5);
        let semantics = Semantics::ALL[case % 2];
        let opts = SolveOptions { semantics, time_limit: None, seed: case as u64 };
        // A state budget, not a clock: a case the brute force cannot settle is counted, not run.
        match optimal_cost(&inst, semantics, 30_000) {
            BruteForce::Optimal(best) => {
                let cost = check(&inst, semantics, &solve(&inst, &opts, &quick()));
                assert!(cost >= best, "case {case}: {cost} below the optimum {best}");
                solved += 1;
            }
            BruteForce::Infeasible => {
                let opts = SolveOptions { time_limit: Some(Duration::from_millis(300)), ..opts };
                let out = solve(&inst, &opts, &quick());
                assert!(matches!(out, SolveOutcome::NoPlan { .. }), "case {case}: a plan for an infeasible instance");
            }
            BruteForce::TooLarge => unsettled += 1,
        }
    }
    eprintln!("{solved} solved, {unsettled} beyond the brute force's budget");
    assert!(unsettled <= 20, "{unsettled} of 160 cases beyond the brute force: the test checks too few");
    assert!(solved > 60, "only {solved} instances solved");
}

#[test]
fn the_first_plan_alone_is_valid_too() {
    let mut rng = Rng::new(16);
    let config = LacamConfig { anytime: false, ..LacamConfig::default() };
    for case in 0..60 {
        let inst = random_instance(&mut rng, 5);
        let semantics = Semantics::ALL[case % 2];
        if matches!(optimal_cost(&inst, semantics, 30_000), BruteForce::Optimal(_)) {
            let opts = SolveOptions { semantics, time_limit: None, seed: case as u64 };
            check(&inst, semantics, &solve(&inst, &opts, &config));
        }
    }
}

#[test]
fn the_papers_maps_in_both_semantics() {
    for (name, text) in MAPS {
        let inst = read_ozomap(name, text);
        for semantics in Semantics::ALL {
            let opts = SolveOptions { semantics, time_limit: Some(Duration::from_secs(1)), seed: 0 };
            let cost = check(&inst, semantics, &solve(&inst, &opts, &LacamConfig::default()));
            eprintln!("{name} {semantics}: {cost}");
        }
    }
}

/// A `w x h` grid with about `blocked_percent` % of its tiles blocked and `k` agents on random
/// free tiles, all reachable from each other (the largest component).
fn random_map(rng: &mut Rng, w: u32, h: u32, blocked_percent: u64, k: usize) -> Instance {
    let mut grid = Grid::open(w, h);
    for v in 0..grid.num_tiles() as u32 {
        if rng.chance(blocked_percent) {
            grid.set_blocked(grid.cell(v), true);
        }
    }
    let free: Vec<u32> = (0..grid.num_tiles() as u32).filter(|&v| grid.is_free_vertex(v)).collect();
    let big = free
        .iter()
        .map(|&v| (grid.bfs_distances(v).iter().filter(|&&d| d != u32::MAX).count(), v))
        .max()
        .expect("a free tile")
        .1;
    let d = grid.bfs_distances(big);
    let mut reach: Vec<Cell> = free.iter().filter(|&&v| d[v as usize] != u32::MAX).map(|&v| grid.cell(v)).collect();
    let mut goals = reach.clone();
    rng.shuffle(&mut reach);
    rng.shuffle(&mut goals);
    let agents =
        (0..k).map(|i| Agent { name: Instance::default_agent_name(i), start: reach[i], goal: goals[i] }).collect();
    Instance { title: "random map".into(), grid, agents }
}

#[test]
fn a_crowded_random_map_in_both_semantics() {
    let mut rng = Rng::new(17);
    for (semantics, k) in [(Semantics::Standard, 150), (Semantics::M2u, 60)] {
        let inst = random_map(&mut rng, 24, 24, 15, k);
        let opts = SolveOptions { semantics, time_limit: Some(Duration::from_secs(3)), seed: 1 };
        let cost = check(&inst, semantics, &solve(&inst, &opts, &LacamConfig::default()));
        eprintln!("24x24 {semantics} {k} agents: {cost}");
    }
}

/// The scatter-guided search runs when asked (its stats say so) and not when switched off, and
/// either way every plan is valid, in both semantics.
#[test]
fn scatter_guidance_on_and_off_gives_valid_plans() {
    let mut rng = Rng::new(21);
    for (semantics, k) in [(Semantics::Standard, 120), (Semantics::M2u, 50)] {
        let inst = random_map(&mut rng, 20, 20, 15, k);
        let opts = SolveOptions { semantics, time_limit: None, seed: 2 };
        for expansions in [0, 1_000_000] {
            let config = LacamConfig { scatter_expansions: expansions, ..quick() };
            let out = solve(&inst, &opts, &config);
            check(&inst, semantics, &out);
            let SolveOutcome::Solved { plan, .. } = &out else { unreachable!() };
            let stats = &plan.solver.as_ref().expect("solver info").stats;
            let sweeps = stats.get("scatter_sweeps").and_then(|v| v.as_u64());
            if expansions == 0 {
                assert_eq!(sweeps, None, "{stats:?}");
            } else {
                assert!(sweeps.is_some_and(|n| n >= 1), "{stats:?}");
                assert!(stats["scatter_expansions"].as_u64().is_some_and(|n| n > 0 && n <= expansions + 1000));
            }
        }
    }
}

#[test]
fn a_seed_fixes_the_plan() {
    let mut rng = Rng::new(18);
    let inst = random_map(&mut rng, 12, 12, 20, 30);
    for semantics in Semantics::ALL {
        let opts = SolveOptions { semantics, time_limit: None, seed: 5 };
        let plans: Vec<_> = (0..2)
            .map(|_| match solve(&inst, &opts, &quick()) {
                SolveOutcome::Solved { plan, .. } => plan.paths,
                other => panic!("no plan: {other:?}"),
            })
            .collect();
        assert_eq!(plans[0], plans[1]);
    }
}

#[test]
fn refinement_lowers_the_cost() {
    let mut rng = Rng::new(19);
    let inst = random_map(&mut rng, 16, 16, 10, 60);
    let opts = SolveOptions { semantics: Semantics::Standard, time_limit: None, seed: 0 };
    let first = check(&inst, Semantics::Standard, &solve(&inst, &opts, &LacamConfig { anytime: false, ..quick() }));
    let refined =
        check(&inst, Semantics::Standard, &solve(&inst, &opts, &LacamConfig { rounds_without_limit: 400, ..quick() }));
    assert!(refined < first, "refined {refined}, first {first}");
}

#[test]
fn unreachable_goals_and_a_memory_budget_too_small_give_no_plan() {
    let mut grid = Grid::open(3, 1);
    grid.set_blocked(Cell::new(1, 0), true);
    let a = |i, s, g| Agent { name: Instance::default_agent_name(i), start: s, goal: g };
    let inst = Instance { title: "cut".into(), grid, agents: vec![a(0, Cell::new(0, 0), Cell::new(2, 0))] };
    let opts = SolveOptions::default();
    assert!(matches!(
        solve(&inst, &opts, &quick()),
        SolveOutcome::NoPlan { reason: ozomapf_solve::NoPlanReason::Infeasible { agent: 0, .. }, .. }
    ));
    let mut rng = Rng::new(20);
    let inst = random_map(&mut rng, 10, 10, 0, 20);
    let tiny = LacamConfig { memory_limit_mib: Some(0), ..quick() };
    // No time limit: after its restarts it says the memory budget stopped it.
    assert!(matches!(
        solve(&inst, &opts, &tiny),
        SolveOutcome::NoPlan { reason: ozomapf_solve::NoPlanReason::MemoryLimit { .. }, .. }
    ));
}

/// A swarm whose distance tables alone fill the memory budget stops with the memory limit as
/// its reason, even with time left (a fresh start keeps the tables, so it would not help), and
/// the lower bound it reports is sound: no more than the agents' distances (Manhattan, on an
/// open map), of the agents it got to.
#[test]
fn a_swarm_whose_distance_tables_fill_the_budget_stops_at_the_memory_limit() {
    let mut rng = Rng::new(21);
    let grid = Grid::open(128, 128);
    let mut starts: Vec<Cell> = (0..grid.num_tiles() as u32).map(|v| grid.cell(v)).collect();
    let mut goals = starts.clone();
    rng.shuffle(&mut starts);
    rng.shuffle(&mut goals);
    let agents: Vec<Agent> =
        (0..2000).map(|i| Agent { name: Instance::default_agent_name(i), start: starts[i], goal: goals[i] }).collect();
    let manhattan: u64 = agents.iter().map(|a| a.start.manhattan(a.goal) as u64).sum();
    let inst = Instance { title: "swarm".into(), grid, agents };
    let opts = SolveOptions { semantics: Semantics::Standard, time_limit: Some(Duration::from_secs(600)), seed: 0 };
    let small = LacamConfig { memory_limit_mib: Some(1), ..quick() };
    match solve(&inst, &opts, &small) {
        SolveOutcome::NoPlan { reason: ozomapf_solve::NoPlanReason::MemoryLimit { lower_bound }, .. } => {
            assert!(lower_bound > 0 && lower_bound < manhattan, "lower bound {lower_bound} of {manhattan}");
        }
        other => panic!("expected the memory limit, got {other:?}"),
    }
}
