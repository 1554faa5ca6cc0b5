//! EECBS (bounded-suboptimal, `CbsConfig::suboptimality > 1`) against the brute-force optimum on
//! random small instances, both semantics and w in {1.05, 1.2, 2}: every plan passes the
//! validator, its cost is at most w times the lower bound reported, and that lower bound is at
//! most the optimum. Also: the focal low level's bound against the optimal low level, the time
//! limit, and determinism.

mod common;

use common::{random_instance, Rng};
use ozomapf_core::{validate, Agent, Cell, Grid, Instance, Semantics};
use ozomapf_solve::avoidance::AvoidanceTable;
use ozomapf_solve::brute_force::{optimal_cost, BruteForce};
use ozomapf_solve::constraints::{Constraint, ConstraintTable};
use ozomapf_solve::focal_low_level::{FocalLowLevel, FocalQuery, FocalSearch};
use ozomapf_solve::graph::Graph;
use ozomapf_solve::heuristics::Heuristics;
use ozomapf_solve::low_level::{LowLevel, Query, Search};
use ozomapf_solve::state_graph::StateGraph;
use ozomapf_solve::{solve_with, CbsConfig, NoPlanReason, SolveOptions, SolveOutcome};
use std::time::Duration;

const MAX_STATES: usize = 60_000;
const WEIGHTS: [f64; 3] = [1.05, 1.2, 2.0];

/// Constraint-tree expansions per search in the cross-checks.
const BUDGET: u64 = 400;

fn opts(semantics: Semantics, limit: Duration) -> SolveOptions {
    SolveOptions { semantics, time_limit: Some(limit), seed: 0 }
}

/// Checks a plan from EECBS: valid, stated cost the validator's, named `eecbs`, cost within w of
/// the lower bound. Returns (cost, lower bound).
fn check_bounded(inst: &Instance, semantics: Semantics, w: f64, out: &SolveOutcome) -> (u64, u64) {
    let SolveOutcome::Solved { plan, cost, stats } = out else { panic!("no plan for {inst:?} ({semantics}): {out:?}") };
    let v = validate(inst, plan, semantics).unwrap_or_else(|e| panic!("invalid plan ({semantics}): {e} for {inst:?}"));
    assert!(v.notes.is_empty(), "{:?}", v.notes);
    assert_eq!(v.sum_of_costs, *cost);
    assert_eq!(plan.stated_cost, Some(*cost));
    assert_eq!(plan.stated_makespan, Some(v.makespan));
    assert_eq!(plan.solver.as_ref().map(|s| s.name.as_str()), Some("eecbs"));
    let lb = stats.lower_bound;
    assert!(*cost as f64 <= w * lb as f64, "w={w} {semantics}: cost {cost} > w x lower bound {lb} on {inst:?}");
    (*cost, lb)
}

fn cross_check(semantics: Semantics, seed: u64) {
    let mut rng = Rng::new(seed);
    let (mut solved, mut suboptimal, mut timeouts) = (0, 0, 0);
    while solved < 150 {
        let inst = random_instance(&mut rng, 5);
        let BruteForce::Optimal(opt) = optimal_cost(&inst, semantics, MAX_STATES) else { continue };
        for w in WEIGHTS {
            let config = CbsConfig { suboptimality: w, node_limit: Some(BUDGET), ..CbsConfig::default() };
            let out = solve_with(&inst, &SolveOptions { semantics, time_limit: None, seed: 0 }, &config);
            if let SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound }, stats } = out {
                // A few of these tiny instances (agents circulating on a ring) are hard for CBS:
                // they spend the budget (the same ones on every machine) with a sound bound.
                assert!(lower_bound <= opt, "w={w} {semantics}: lower bound {lower_bound} > optimum {opt}");
                assert_eq!(stats.expanded, BUDGET, "w={w} {semantics}: stopped early on {inst:?}");
                eprintln!("w={w} {semantics}: budget spent on {inst:?}");
                timeouts += 1;
                continue;
            }
            let (cost, lb) = check_bounded(&inst, semantics, w, &out);
            assert!(lb <= opt && opt <= cost, "w={w} {semantics}: lb {lb}, optimum {opt}, cost {cost} on {inst:?}");
            assert!(cost as f64 <= w * opt as f64, "w={w} {semantics}: cost {cost} > w x optimum {opt}");
            suboptimal += (cost > opt) as usize;
        }
        solved += 1;
    }
    eprintln!(
        "{semantics}: {solved} instances x {} weights, {suboptimal} plans above the optimum, {timeouts} time-outs",
        WEIGHTS.len()
    );
    assert!(timeouts * 10 <= solved * WEIGHTS.len(), "{timeouts} time-outs");
}

#[test]
fn eecbs_within_bound_of_brute_force_standard() {
    cross_check(Semantics::Standard, 21);
}

#[test]
fn eecbs_within_bound_of_brute_force_m2u() {
    cross_check(Semantics::M2u, 22);
}

/// The focal low level returns a path within w of its lower bound, the lower bound is at most
/// the shortest path's cost (from the optimal low level), both under the same random
/// constraints, and the path satisfies them.
#[test]
fn focal_low_level_bound_against_optimal() {
    let mut rng = Rng::new(23);
    let grid = Grid::open(7, 6);
    let graph = Graph::new(&grid);
    let states = StateGraph::grid(&grid);
    let n = graph.num_vertices() as u64;
    let (mut focal, mut optimal) = (FocalLowLevel::new(), LowLevel::new());
    let (mut found, mut looser) = (0, 0);
    for case in 0..400 {
        let (start, goal) = (rng.range(0, n - 1) as u32, rng.range(0, n - 1) as u32);
        let heur = Heuristics::new(&states, &[goal], &[start]);
        let mut table = ConstraintTable::new(goal);
        for _ in 0..rng.range(0, 12) {
            let (v, t) = (rng.range(0, n - 1) as u32, rng.range(1, 12) as u32);
            table.add(Constraint::Vertex { v, t });
        }
        if rng.chance(20) {
            table.add(Constraint::FinishAfter { t: rng.range(0, 14) as u32 });
        }
        // Other agents' paths: random walks.
        let semantics = Semantics::ALL[case % 2];
        let mut cat = AvoidanceTable::default();
        cat.reset(semantics, graph.num_vertices());
        for _ in 0..3 {
            let mut v = rng.range(0, n - 1) as u32;
            let mut p = vec![v];
            for _ in 0..rng.range(0, 10) {
                let nb = graph.neighbours(v);
                v = nb[rng.range(0, nb.len() as u64 - 1) as usize];
                p.push(v);
            }
            cat.add_path(&p);
        }
        let w = WEIGHTS[case % 3];
        let starts = [start];
        let oq =
            Query { starts: &starts, goal, h: heur.to_goal(0), constraints: &table, cat: Some(&cat), deadline: None };
        let best = optimal.search(&states, &oq);
        // Half the searches are told the shortest cost (as EECBS does), half find their own bound.
        let known_bound = match &best {
            Search::Found(p) if case % 4 < 2 => p.len() as u32 - 1,
            _ => 0,
        };
        let q = FocalQuery {
            start,
            goal,
            h: heur.to_goal(0),
            states: &states,
            constraints: &table,
            cat: &cat,
            w,
            deadline: None,
            known_bound,
        };
        match (focal.search(&graph, &q), best) {
            (FocalSearch::Found { path, lower_bound }, Search::Found(best)) => {
                let (cost, best_cost) = (path.len() as u32 - 1, best.len() as u32 - 1);
                assert!(known_bound == 0 || lower_bound == best_cost, "told {known_bound}, returned {lower_bound}");
                assert!(
                    lower_bound <= best_cost && best_cost <= cost,
                    "lb {lower_bound}, best {best_cost}, cost {cost}"
                );
                assert!(cost as f64 <= w * lower_bound as f64, "w={w}: cost {cost} > w x lb {lower_bound}");
                assert_eq!((path[0], *path.last().unwrap()), (start, goal));
                for t in 1..path.len() {
                    assert!(path[t] == path[t - 1] || graph.neighbours(path[t - 1]).contains(&path[t]));
                    assert!(!table.move_forbidden(path[t - 1], path[t], t as u32), "constraint broken at {t}");
                }
                assert!(path.len() as u32 > table.goal_free_from() || table.goal_free_from() == 0);
                found += 1;
                looser += (cost > best_cost) as usize;
            }
            (FocalSearch::NoPath, Search::NoPath) => {}
            (a, b) => panic!("focal {a:?} but optimal {b:?}"),
        }
    }
    eprintln!("{found} paths, {looser} longer than the shortest");
    assert!(found >= 300 && looser > 0, "{found} found, {looser} longer");
}

/// Many agents crowded into a small open grid, m2u: EECBS with a tight w cannot finish within
/// the limit; it stops once its own clock passes the limit (how soon after is the machine's; no
/// wall time is asserted) with a lower bound at least the sum of individual costs.
#[test]
fn time_limit_is_respected() {
    let mut rng = Rng::new(24);
    let grid = Grid::open(10, 10);
    let mut cells: Vec<Cell> = (0..100).map(|v| grid.cell(v)).collect();
    rng.shuffle(&mut cells);
    let mut goals = cells.clone();
    rng.shuffle(&mut goals);
    let agents =
        (0..80).map(|i| Agent { name: Instance::default_agent_name(i), start: cells[i], goal: goals[i] }).collect();
    let inst = Instance { title: "crowded".into(), grid, agents };
    let sic = inst.sum_of_individual_costs().expect("reachable");
    let config = CbsConfig { suboptimality: 1.05, ..CbsConfig::default() };
    let out = solve_with(&inst, &opts(Semantics::M2u, Duration::from_millis(300)), &config);
    match out {
        SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound }, stats } => {
            assert!(lower_bound >= sic, "lower bound {lower_bound} < SIC {sic}");
            assert_eq!(stats.lower_bound, lower_bound);
            assert!(stats.time_s >= 0.3, "stopped after {} s", stats.time_s);
        }
        other => panic!("expected a time-limit outcome, got {other:?}"),
    }
}

/// Same instance, same options: the same plan.
#[test]
fn deterministic() {
    let mut rng = Rng::new(25);
    let grid = Grid::open(12, 12);
    let mut cells: Vec<Cell> = (0..144).map(|v| grid.cell(v)).collect();
    rng.shuffle(&mut cells);
    let mut goals = cells.clone();
    rng.shuffle(&mut goals);
    let agents =
        (0..30).map(|i| Agent { name: Instance::default_agent_name(i), start: cells[i], goal: goals[i] }).collect();
    let inst = Instance { title: "thirty".into(), grid, agents };
    for semantics in Semantics::ALL {
        let config = CbsConfig { suboptimality: 1.2, ..CbsConfig::default() };
        let run = || solve_with(&inst, &SolveOptions { semantics, time_limit: None, seed: 0 }, &config);
        let (a, b) = (run(), run());
        check_bounded(&inst, semantics, 1.2, &a);
        let (SolveOutcome::Solved { plan: pa, .. }, SolveOutcome::Solved { plan: pb, .. }) = (a, b) else {
            panic!("not solved")
        };
        assert_eq!(pa.paths, pb.paths, "{semantics}");
    }
}
