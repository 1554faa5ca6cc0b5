//! The solver's options beyond the default (optimal sum of costs): target reasoning on or off,
//! the makespan objective, bounded suboptimality and K-robustness, each checked against the
//! brute-force references and the core validator.

mod common;

use common::{random_instance, Rng};
use ozomapf_core::{validate_with, Instance, Semantics, ValidateOptions};
use ozomapf_solve::brute_force::{optimal_cost, optimal_makespan, BruteForce};
use ozomapf_solve::{solve_with, CbsConfig, Objective, SolveOptions, SolveOutcome};

const MAX_STATES: usize = 60_000;

/// No time limit: a search stops at its node budget (the same point on every machine).
fn opts(semantics: Semantics) -> SolveOptions {
    SolveOptions { semantics, time_limit: None, seed: 0 }
}

/// Constraint-tree expansions per search. A few of these tiny instances are hard for CBS (agents
/// circulating on a ring): a search may spend its budget there (counted, and its lower bound
/// checked), never return a worse plan.
const BUDGET: u64 = 2_000;

/// The default configuration with the node budget.
fn budgeted() -> CbsConfig {
    CbsConfig { node_limit: Some(BUDGET), ..CbsConfig::default() }
}

/// The lower bound of a search that ran into its budget (or its memory limit).
fn timed_out(out: &SolveOutcome) -> Option<u64> {
    match out {
        SolveOutcome::NoPlan { reason: ozomapf_solve::NoPlanReason::TimeLimit { lower_bound }, .. } => {
            Some(*lower_bound)
        }
        _ => None,
    }
}

/// The plan's (sum of costs, makespan) after the validator (with K-robustness `k`) accepts it,
/// and the solver's reported cost and lower bound.
fn checked(inst: &Instance, semantics: Semantics, k: u32, out: &SolveOutcome) -> (u64, u64, u64, u64) {
    let SolveOutcome::Solved { plan, cost, stats } = out else { panic!("no plan for {inst:?} ({semantics}): {out:?}") };
    let v = validate_with(inst, plan, ValidateOptions { semantics, k_robust: k })
        .unwrap_or_else(|e| panic!("invalid plan ({semantics}, k={k}): {e} for {inst:?}"));
    assert!(v.notes.is_empty(), "{:?}", v.notes);
    (v.sum_of_costs, v.makespan, *cost, stats.lower_bound)
}

/// Feasible random instances (both semantics) with their optimal sum of costs per semantics.
fn feasible(seed: u64, n: usize, max_agents: usize) -> Vec<(Instance, [u64; 2])> {
    let mut rng = Rng::new(seed);
    let mut out = Vec::new();
    while out.len() < n {
        let inst = random_instance(&mut rng, max_agents);
        let costs = Semantics::ALL.map(|s| optimal_cost(&inst, s, MAX_STATES));
        if let [BruteForce::Optimal(a), BruteForce::Optimal(b)] = costs {
            out.push((inst, [a, b]));
        }
    }
    out
}

#[test]
fn target_reasoning_off_gives_the_same_costs() {
    for (inst, opt) in feasible(11, 60, 4) {
        for (si, s) in Semantics::ALL.into_iter().enumerate() {
            let config = CbsConfig { targets: false, ..budgeted() };
            let out = solve_with(&inst, &opts(s), &config);
            if let Some(lb) = timed_out(&out) {
                assert!(lb <= opt[si]);
                continue;
            }
            let (soc, _, cost, lb) = checked(&inst, s, 0, &out);
            assert_eq!((soc, cost, lb), (opt[si], opt[si], opt[si]), "{s} {inst:?}");
        }
    }
}

#[test]
fn makespan_is_optimal() {
    let mut rng = Rng::new(12);
    let (mut checked_n, mut timeouts) = (0, 0);
    while checked_n < 80 {
        let inst = random_instance(&mut rng, 4);
        let s = Semantics::ALL[checked_n % 2];
        let BruteForce::Optimal(m) = optimal_makespan(&inst, s, MAX_STATES) else { continue };
        let config = CbsConfig { objective: Objective::Makespan, ..budgeted() };
        let out = solve_with(&inst, &opts(s), &config);
        checked_n += 1;
        if let Some(lb) = timed_out(&out) {
            assert!(lb <= m, "{s}: lower bound {lb} > optimal makespan {m}");
            timeouts += 1;
            continue;
        }
        let (_, makespan, cost, lb) = checked(&inst, s, 0, &out);
        assert_eq!((makespan, cost, lb), (m, m, m), "{s} {inst:?}");
        let SolveOutcome::Solved { plan, .. } = &out else { unreachable!() };
        assert_eq!(plan.objective.as_deref(), Some("makespan"));
    }
    assert!(timeouts * 10 <= 80, "{timeouts} time-outs");
}

#[test]
fn bounded_suboptimal_stays_within_its_bound() {
    let mut timeouts = 0;
    for w in [1.2, 2.0] {
        for (inst, opt) in feasible(13, 25, 4) {
            for (si, s) in Semantics::ALL.into_iter().enumerate() {
                let config = CbsConfig { suboptimality: w, ..budgeted() };
                let out = solve_with(&inst, &opts(s), &config);
                if let Some(lb) = timed_out(&out) {
                    assert!(lb <= opt[si]);
                    timeouts += 1;
                    continue;
                }
                let (soc, _, cost, lb) = checked(&inst, s, 0, &out);
                assert_eq!(soc, cost);
                assert!(lb <= opt[si] && opt[si] <= cost, "w={w} {s}: lb {lb}, opt {}, cost {cost}", opt[si]);
                assert!(cost as f64 <= w * lb as f64, "w={w} {s}: cost {cost} > {w} x lb {lb} on {inst:?}");
            }
        }
    }
    assert!(timeouts * 10 <= 100, "{timeouts} time-outs");
}

/// K-robust plans pass the validator's K-robustness check, K = 0 is the plain optimum, and the
/// optimal cost never falls as K grows (every K+1-robust plan is K-robust).
#[test]
fn k_robust_plans_are_valid_and_monotone() {
    let mut rng = Rng::new(14);
    let (mut checked_n, mut harder) = (0, 0);
    while checked_n < 60 {
        let inst = random_instance(&mut rng, 3);
        let s = Semantics::ALL[checked_n % 2];
        let BruteForce::Optimal(opt) = optimal_cost(&inst, s, MAX_STATES) else { continue };
        let mut last = 0;
        for k in 0..=2 {
            let config = CbsConfig { k_robust: k, ..budgeted() };
            let out = solve_with(&inst, &opts(s), &config);
            if let SolveOutcome::NoPlan { .. } = out {
                assert!(k > 0, "k=0 must solve a feasible instance");
                break; // may be infeasible for this K (CBS then spends its budget)
            }
            let (soc, _, cost, lb) = checked(&inst, s, k, &out);
            assert_eq!((soc, lb), (cost, cost));
            if k == 0 {
                assert_eq!(cost, opt, "{s} {inst:?}");
            }
            assert!(cost >= last, "k={k} {s}: {cost} < {last} on {inst:?}");
            harder += (cost > last && k > 0) as usize;
            last = cost;
        }
        checked_n += 1;
    }
    assert!(harder > 0, "no instance where K-robustness costs more");
}

/// The tree's memory budget stops a search as the time limit does, with a sound lower bound.
#[test]
fn memory_budget_stops_the_search() {
    use ozomapf_core::{Agent, Grid};
    let mut rng = Rng::new(7);
    let grid = Grid::open(8, 8);
    let mut cells: Vec<_> = (0..64).map(|v| grid.cell(v)).collect();
    rng.shuffle(&mut cells);
    let mut goals = cells.clone();
    rng.shuffle(&mut goals);
    let agents =
        (0..40).map(|i| Agent { name: Instance::default_agent_name(i), start: cells[i], goal: goals[i] }).collect();
    let inst = Instance { title: "crowded".into(), grid, agents };
    let sic = inst.sum_of_individual_costs().expect("reachable");
    let config = CbsConfig { memory_limit_mib: Some(1), ..budgeted() };
    let out = solve_with(&inst, &opts(Semantics::Standard), &config);
    // The memory budget, not the node budget, stopped it, and says so.
    let SolveOutcome::NoPlan { reason: ozomapf_solve::NoPlanReason::MemoryLimit { lower_bound: lb }, stats } = &out
    else {
        panic!("a 1 MiB budget must stop the search as a memory limit: {out:?}")
    };
    assert!(*lb >= sic && stats.expanded < BUDGET, "{lb} {stats:?}");
}
