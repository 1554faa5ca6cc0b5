//! CBS against the brute-force reference on random small instances, per semantics: equal optimal
//! costs, agreement on infeasibility, and every plan valid under the core validator. Searches that
//! may not finish are cut by a node budget (a count of expansions), never by the wall clock: every
//! outcome is the same on any machine, under any load.

mod common;

use common::{check_solved, random_instance, Rng};
use ozomapf_core::Semantics;
use ozomapf_solve::brute_force::{optimal_cost, BruteForce};
use ozomapf_solve::{solve, solve_with, CbsConfig, NoPlanReason, SolveOptions, SolveOutcome};

const INSTANCES: usize = 220;
const MAX_STATES: usize = 60_000;
/// Constraint-tree expansions CBS gets on an instance the brute force proved infeasible.
const INFEASIBLE_BUDGET: u64 = 300;
/// A budget no test instance here needs (they take at most some hundreds of expansions): it
/// turns a search that would not end into a failure instead of a hang.
const SAFETY_BUDGET: u64 = 100_000;
/// Expansions for corridor_reasoning_with_three_agents_is_sound.
const CORRIDOR3_BUDGET: u64 = 1_000;
/// Expansions for heuristics_agree (the instances but one take at most some 1,700).
const HEURISTIC_BUDGET: u64 = 2_000;

fn cross_check(semantics: Semantics, seed: u64) {
    let mut rng = Rng::new(seed);
    let (mut solved, mut infeasible_bfs, mut infeasible_search, mut too_large) = (0, 0, 0, 0);
    let mut decided = 0;
    while decided < INSTANCES {
        let inst = random_instance(&mut rng, 4);
        let bf = optimal_cost(&inst, semantics, MAX_STATES);
        match bf {
            BruteForce::TooLarge => {
                too_large += 1;
                assert!(too_large < 10 * INSTANCES, "too many instances too large for brute force");
                continue;
            }
            BruteForce::Optimal(c) => {
                let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
                let out =
                    solve_with(&inst, &opts, &CbsConfig { node_limit: Some(SAFETY_BUDGET), ..CbsConfig::default() });
                let (cost, _) = check_solved(&inst, semantics, &out);
                assert_eq!(cost, c, "CBS cost {cost} != brute force {c} on {inst:?} under {semantics}");
                solved += 1;
            }
            BruteForce::Infeasible => {
                // Both outcomes are right: CBS proves infeasibility where an agent cannot reach its
                // goal or the tree runs out of branches, but in general its tree is infinite, so it
                // gets a budget of expansions. Which one it is the brute force's verdict decides
                // nothing more: it says no plan exists, and CBS must not find one.
                let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
                let config = CbsConfig { node_limit: Some(INFEASIBLE_BUDGET), ..CbsConfig::default() };
                match solve_with(&inst, &opts, &config) {
                    SolveOutcome::Solved { plan, .. } => {
                        panic!("CBS found {plan:?} for an infeasible instance {inst:?} under {semantics}")
                    }
                    SolveOutcome::NoPlan { reason: NoPlanReason::Infeasible { .. }, .. } => infeasible_bfs += 1,
                    SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { .. }, stats } => {
                        assert_eq!(stats.expanded, INFEASIBLE_BUDGET, "stopped before its budget: {inst:?}");
                        infeasible_search += 1
                    }
                    SolveOutcome::NoPlan { reason: NoPlanReason::MemoryLimit { .. }, .. } => {
                        panic!("a memory stop on a small infeasible instance: {inst:?}")
                    }
                }
            }
        }
        decided += 1;
    }
    eprintln!(
        "{semantics}: {solved} solved, {infeasible_bfs} infeasible (reported as such), {infeasible_search} infeasible \
         (CBS timed out), {too_large} skipped as too large for brute force"
    );
    assert!(solved >= INSTANCES / 2, "too few feasible instances: {solved}");
    assert!(infeasible_bfs + infeasible_search > 0, "no infeasible instance was generated");
}

#[test]
fn cbs_matches_brute_force_standard() {
    cross_check(Semantics::Standard, 1);
}

#[test]
fn cbs_matches_brute_force_m2u() {
    cross_check(Semantics::M2u, 2);
}

/// Every high-level heuristic gives the same optimal costs, each plan valid. One of these tiny
/// instances (agents circulating on a ring under m2u) takes CBS some 16k to 32k expansions with any
/// heuristic; with a budget of HEURISTIC_BUDGET expansions it stops there with a lower bound that
/// must not exceed the brute force's optimum. The outcome is the same on every machine.
#[test]
fn heuristics_agree() {
    use ozomapf_solve::Heuristic;
    let mut rng = Rng::new(5);
    let (mut checked, mut cut) = (0, 0);
    while checked < 60 {
        let inst = random_instance(&mut rng, 3);
        let semantics = Semantics::ALL[checked % 2];
        let BruteForce::Optimal(c) = optimal_cost(&inst, semantics, MAX_STATES) else { continue };
        for heuristic in [Heuristic::Zero, Heuristic::Cg, Heuristic::Wdg] {
            let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
            let config = CbsConfig { heuristic, node_limit: Some(HEURISTIC_BUDGET), ..CbsConfig::default() };
            match solve_with(&inst, &opts, &config) {
                SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound }, stats } => {
                    assert!(lower_bound <= c, "{heuristic:?}: lower bound {lower_bound} > optimum {c}");
                    assert_eq!(stats.expanded, HEURISTIC_BUDGET, "{heuristic:?} stopped early on {inst:?}");
                    cut += 1;
                }
                out => assert_eq!(check_solved(&inst, semantics, &out).0, c, "{heuristic:?} {semantics} {inst:?}"),
            }
        }
        checked += 1;
    }
    // The ring instance, with each of the three heuristics; every other instance solves.
    assert!(cut <= 3, "{cut} searches ran out of their budget");
}

/// Small known cases, by hand.
#[test]
fn brute_force_known_cases() {
    use ozomapf_core::{Agent, Cell, Grid, Instance};
    let agent = |i: usize, s: (i32, i32), g: (i32, i32)| Agent {
        name: Instance::default_agent_name(i),
        start: Cell::new(s.0, s.1),
        goal: Cell::new(g.0, g.1),
    };
    // Two agents swapping in a 3x1 corridor: impossible in both semantics.
    let corridor = Instance {
        title: "corridor".into(),
        grid: Grid::open(3, 1),
        agents: vec![agent(0, (0, 0), (2, 0)), agent(1, (2, 0), (0, 0))],
    };
    for s in Semantics::ALL {
        assert_eq!(optimal_cost(&corridor, s, 10_000), BruteForce::Infeasible);
    }
    // A train of two agents moving right along a 3x1 corridor: standard 2 (both at once),
    // m2u 3 (the front one must go first).
    let train = Instance {
        title: "train".into(),
        grid: Grid::open(3, 1),
        agents: vec![agent(0, (1, 0), (2, 0)), agent(1, (0, 0), (1, 0))],
    };
    assert_eq!(optimal_cost(&train, Semantics::Standard, 10_000), BruteForce::Optimal(2));
    assert_eq!(optimal_cost(&train, Semantics::M2u, 10_000), BruteForce::Optimal(3));
    // A rotation of four agents on a 2x2 grid: standard 4, m2u impossible (no free vertex).
    let rotation = Instance {
        title: "rotation".into(),
        grid: Grid::open(2, 2),
        agents: vec![
            agent(0, (0, 0), (1, 0)),
            agent(1, (1, 0), (1, 1)),
            agent(2, (1, 1), (0, 1)),
            agent(3, (0, 1), (0, 0)),
        ],
    };
    assert_eq!(optimal_cost(&rotation, Semantics::Standard, 100_000), BruteForce::Optimal(4));
    assert_eq!(optimal_cost(&rotation, Semantics::M2u, 100_000), BruteForce::Infeasible);
    assert_eq!(optimal_cost(&rotation, Semantics::Standard, 3), BruteForce::TooLarge);
    for (inst, s, c) in
        [(&train, Semantics::Standard, 2), (&train, Semantics::M2u, 3), (&rotation, Semantics::Standard, 4)]
    {
        let out = solve(inst, &SolveOptions { semantics: s, ..SolveOptions::default() });
        assert_eq!(check_solved(inst, s, &out).0, c);
    }
}

/// A random instance on an open `w x h` grid (maybe one blocked tile, no walls) with `k` agents
/// that start in the top-left half and end in the bottom-right half (mirrored at random): agents
/// crossing diagonally form rectangle conflicts.
fn open_instance(rng: &mut Rng, w: u32, h: u32, k: usize) -> ozomapf_core::Instance {
    use ozomapf_core::{Agent, Cell, Grid, Instance};
    let mut grid = Grid::open(w, h);
    if rng.chance(50) {
        grid.set_blocked(Cell::new(rng.range(0, w as u64 - 1) as i32, rng.range(0, h as u64 - 1) as i32), true);
    }
    let (flip_x, flip_y) = (rng.chance(50), rng.chance(50));
    let cell = |x: i32, y: i32| {
        Cell::new(if flip_x { w as i32 - 1 - x } else { x }, if flip_y { h as i32 - 1 - y } else { y })
    };
    let diagonal = (w + h) as i32 / 2 - 1;
    let mut starts = Vec::new();
    let mut goals = Vec::new();
    for y in 0..h as i32 {
        for x in 0..w as i32 {
            let c = cell(x, y);
            if !grid.is_free(c) {
                continue;
            }
            if x + y < diagonal {
                starts.push(c);
            } else if x + y > diagonal {
                goals.push(c);
            }
        }
    }
    rng.shuffle(&mut starts);
    rng.shuffle(&mut goals);
    let agents =
        (0..k).map(|i| Agent { name: Instance::default_agent_name(i), start: starts[i], goal: goals[i] }).collect();
    Instance { title: "open".into(), grid, agents }
}

/// Rectangle reasoning on open grids: it fires (the statistics count its splits), and CBS with
/// it finds the brute-force optimum, in both semantics.
#[test]
fn rectangle_reasoning_fires_and_stays_optimal() {
    for semantics in Semantics::ALL {
        let mut rng = Rng::new(11);
        let (mut checked, mut splits) = (0, 0);
        while checked < 40 {
            let (w, h) = (rng.range(4, 6) as u32, rng.range(4, 5) as u32);
            let k = rng.range(2, 4) as usize;
            let inst = open_instance(&mut rng, w, h, k);
            let BruteForce::Optimal(c) = optimal_cost(&inst, semantics, MAX_STATES) else { continue };
            let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
            let out = solve_with(&inst, &opts, &CbsConfig::default());
            let (cost, stats) = check_solved(&inst, semantics, &out);
            assert_eq!(cost, c, "CBS with rectangles: {cost} != brute force {c} on {inst:?} under {semantics}");
            splits += stats.rectangle_splits;
            let plain = solve_with(&inst, &opts, &CbsConfig { rectangles: false, ..CbsConfig::default() });
            let (plain_cost, plain_stats) = check_solved(&inst, semantics, &plain);
            assert_eq!(plain_cost, c);
            assert_eq!(plain_stats.rectangle_splits, 0);
            checked += 1;
        }
        eprintln!("{semantics}: {splits} rectangle splits over {checked} instances");
        assert!(splits > 0, "rectangle reasoning never fired under {semantics}");
    }
}

/// The textbook rectangle (Li et al. 2019, Figure 1): two agents crossing a 4 x 4 grid on the
/// same diagonals; one rectangle split resolves what takes plain CBS several.
#[test]
fn rectangle_known_case() {
    use ozomapf_core::{Agent, Cell, Grid, Instance};
    let agent = |i: usize, s: (i32, i32), g: (i32, i32)| Agent {
        name: Instance::default_agent_name(i),
        start: Cell::new(s.0, s.1),
        goal: Cell::new(g.0, g.1),
    };
    let inst = Instance {
        title: "rectangle".into(),
        grid: Grid::open(4, 4),
        agents: vec![agent(0, (0, 1), (3, 2)), agent(1, (1, 0), (2, 3))],
    };
    for semantics in Semantics::ALL {
        let BruteForce::Optimal(c) = optimal_cost(&inst, semantics, 100_000) else { panic!("feasible") };
        let opts = SolveOptions { semantics, ..SolveOptions::default() };
        let (cost, stats) = check_solved(&inst, semantics, &solve_with(&inst, &opts, &CbsConfig::default()));
        assert_eq!(cost, c);
        let plain = solve_with(&inst, &opts, &CbsConfig { rectangles: false, ..CbsConfig::default() });
        let (plain_cost, plain_stats) = check_solved(&inst, semantics, &plain);
        assert_eq!(plain_cost, c);
        eprintln!("{semantics}: cost {c}, {stats:?} / without rectangles {plain_stats:?}");
        assert!(stats.rectangle_splits > 0, "no rectangle split under {semantics}");
    }
}

/// A `w x 3` grid whose middle row is a corridor of width one between two open end columns,
/// with (at random) a longer bypass along the bottom row, walled off from the corridor; `k`
/// agents start at one end and go to the other (both directions).
fn corridor_instance(rng: &mut Rng, w: u32, k: usize) -> ozomapf_core::Instance {
    use ozomapf_core::{Agent, Cell, Grid, Instance};
    let mut grid = Grid::open(w, 3);
    let bypass = rng.chance(50);
    for x in 1..w as i32 - 1 {
        grid.set_blocked(Cell::new(x, 0), true);
        if bypass {
            grid.add_wall(Cell::new(x, 1), Cell::new(x, 2));
        } else {
            grid.set_blocked(Cell::new(x, 2), true);
        }
    }
    let mut left: Vec<Cell> = (0..3).map(|y| Cell::new(0, y)).collect();
    let mut right: Vec<Cell> = (0..3).map(|y| Cell::new(w as i32 - 1, y)).collect();
    rng.shuffle(&mut left);
    rng.shuffle(&mut right);
    let agents = (0..k)
        .map(|i| {
            let (start, goal) = if i % 2 == 0 { (left[i / 2], right[i / 2]) } else { (right[i / 2], left[i / 2]) };
            Agent { name: Instance::default_agent_name(i), start, goal }
        })
        .collect();
    Instance { title: "corridor".into(), grid, agents }
}

/// Corridor reasoning on corridors of width one: it fires (the statistics count its splits),
/// and CBS with it finds the brute-force optimum (or, like the brute force, no plan), in both
/// semantics.
#[test]
fn corridor_reasoning_fires_and_stays_optimal() {
    for semantics in Semantics::ALL {
        let mut rng = Rng::new(13);
        let (mut checked, mut splits) = (0, 0);
        while checked < 30 {
            // Two agents: with a third one in the tiny end rooms, some instances take CBS (with
            // corridor reasoning or without) longer than this test should.
            let w = rng.range(4, 8) as u32;
            let inst = corridor_instance(&mut rng, w, 2);
            let BruteForce::Optimal(c) = optimal_cost(&inst, semantics, MAX_STATES) else { continue };
            let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
            let full = CbsConfig { node_limit: Some(SAFETY_BUDGET), ..CbsConfig::default() };
            let plain = CbsConfig { corridors: false, rectangles: false, ..full };
            for config in [full, plain] {
                let out = solve_with(&inst, &opts, &config);
                let (cost, stats) = check_solved(&inst, semantics, &out);
                assert_eq!(cost, c, "CBS {config:?}: {cost} != brute force {c} on {inst:?} under {semantics}");
                splits += stats.corridor_splits;
                assert!(config.corridors || stats.corridor_splits == 0);
            }
            checked += 1;
        }
        eprintln!("{semantics}: {splits} corridor splits over {checked} instances");
        assert!(splits > 0, "corridor reasoning never fired under {semantics}");
    }
}

/// Corridor reasoning with a third agent in the end rooms (where CBS may need long): whatever it
/// finds is optimal and its lower bound never exceeds the optimum.
#[test]
fn corridor_reasoning_with_three_agents_is_sound() {
    for semantics in Semantics::ALL {
        let mut rng = Rng::new(17);
        let (mut checked, mut solved, mut splits) = (0, 0, 0);
        while checked < 16 {
            let w = rng.range(4, 7) as u32;
            let inst = corridor_instance(&mut rng, w, 3);
            let BruteForce::Optimal(c) = optimal_cost(&inst, semantics, MAX_STATES) else { continue };
            let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
            let config = CbsConfig { node_limit: Some(CORRIDOR3_BUDGET), ..CbsConfig::default() };
            match solve_with(&inst, &opts, &config) {
                SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound }, stats } => {
                    assert!(lower_bound <= c, "lower bound {lower_bound} > optimum {c} on {inst:?} under {semantics}");
                    assert_eq!(stats.expanded, CORRIDOR3_BUDGET, "stopped before its budget on {inst:?}");
                    splits += stats.corridor_splits;
                }
                out => {
                    let (cost, stats) = check_solved(&inst, semantics, &out);
                    assert_eq!(cost, c, "{cost} != brute force {c} on {inst:?} under {semantics}");
                    splits += stats.corridor_splits;
                    solved += 1;
                }
            }
            checked += 1;
        }
        eprintln!("{semantics}: {solved} of {checked} solved, {splits} corridor splits");
        // The easy instances take at most a dozen expansions, the hard ones thousands (some more than
        // 20k): with the budget, 9 of 16 solve in each semantics, on every machine.
        assert!(solved >= 8 && splits > 0, "{solved} solved, {splits} corridor splits");
    }
}
