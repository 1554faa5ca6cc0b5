//! The paper's four experiment maps solve optimally in both semantics; the plans pass the
//! validator, and their costs are the optima that independent oracles prove in
//! tests/optimal_costs.py (the brute force, pymapf's CBS, a SAT encoding; tests/test_oracles.py
//! checks each there). Where the joint state space is small enough the brute force agrees here too.

mod common;

use common::{check_solved, read_ozomap};
use ozomapf_core::Semantics;
use ozomapf_solve::brute_force::{optimal_cost, BruteForce};
use ozomapf_solve::{solve, SolveOptions};

/// tests/optimal_costs.py, the one table of proven optima.
const OPTIMA: &str = include_str!("../../../tests/optimal_costs.py");

/// The proven optimum of `name` (an .ozomap's stem) under `semantics`, from its table line
/// `Optimum("NAME.ozomap", "SEMANTICS", COST, (ORACLES...)),`.
fn proven_optimum(name: &str, semantics: Semantics) -> u64 {
    let key = format!("Optimum(\"{name}.ozomap\", \"{semantics}\", ");
    let line =
        OPTIMA.lines().find_map(|l| l.trim().strip_prefix(&key)).unwrap_or_else(|| panic!("no {key} in the table"));
    line.split(',').next().and_then(|c| c.trim().parse().ok()).unwrap_or_else(|| panic!("unreadable: {line}"))
}

const MAPS: [(&str, &str); 4] = [
    ("10x2_6a_snake", include_str!("data/10x2_6a_snake.ozomap")),
    ("5x5_4a_rotation", include_str!("data/5x5_4a_rotation.ozomap")),
    ("8x3_6a_swap", include_str!("data/8x3_6a_swap.ozomap")),
    ("5x3_3a_ordering", include_str!("data/5x3_3a_ordering.ozomap")),
];

fn solve_map(name: &str, semantics: Semantics) -> u64 {
    let text = MAPS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t).expect("map");
    let inst = read_ozomap(name, text);
    // No time limit: how long a solve takes is the benchmarks' business, not this test's.
    let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
    let out = solve(&inst, &opts);
    let (cost, stats) = check_solved(&inst, semantics, &out);
    eprintln!("{name} {semantics}: cost {cost}, {} HL nodes expanded", stats.expanded);
    assert_eq!(cost, proven_optimum(name, semantics), "{name} {semantics}");
    if inst.agents.len() > 4 {
        return cost; // six agents: too many joint states for the brute force
    }
    match optimal_cost(&inst, semantics, 400_000) {
        BruteForce::Optimal(c) => assert_eq!(c, cost, "{name} {semantics}: brute force {c}, CBS {cost}"),
        BruteForce::TooLarge => eprintln!("{name} {semantics}: too large for brute force"),
        BruteForce::Infeasible => panic!("{name} {semantics}: brute force says infeasible"),
    }
    cost
}

#[test]
fn snake() {
    for s in Semantics::ALL {
        solve_map("10x2_6a_snake", s);
    }
}

#[test]
fn rotation() {
    for s in Semantics::ALL {
        solve_map("5x5_4a_rotation", s);
    }
}

#[test]
fn swap() {
    for s in Semantics::ALL {
        solve_map("8x3_6a_swap", s);
    }
}

#[test]
fn ordering() {
    for s in Semantics::ALL {
        solve_map("5x3_3a_ordering", s);
    }
}
