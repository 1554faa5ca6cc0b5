//! Rotation-aware planning on the paper's experiment maps and the other built-in prototype maps,
//! both semantics, free start headings and the fixed default heading
//! (`rotation::DEFAULT_HEADING`): every plan found is valid under `validate_rotations_from` with
//! the cost it states. Each search gets a budget of expansions instead of a time limit, so which
//! searches finish is the same in a debug and a release build, on any machine: all but the ones
//! listed in `OVER_BUDGET`, which stop after exactly the budget with a lower bound.

use ozomapf_core::formats::{builtin, builtin_names};
use ozomapf_core::rotation::{validate_rotations_from, DEFAULT_HEADING};
use ozomapf_core::Semantics;
use ozomapf_solve::rotation::{solve_rotations_with, StartHeadings};
use ozomapf_solve::{CbsConfig, NoPlanReason, SolveOptions, SolveOutcome};

/// Constraint-tree expansions per search (the largest finished search takes some 4,300).
const BUDGET: u64 = 5_000;

/// The searches that spend the budget, with either start rule (they need far more expansions;
/// the release-build program tests in tests/test_rotations_cli.py solve them with a time limit).
const OVER_BUDGET: [(&str, Semantics); 3] =
    [("swap", Semantics::Standard), ("swap", Semantics::M2u), ("6x3_4a_tunel", Semantics::M2u)];

#[test]
fn builtin_instances_with_rotations() {
    // The prototype's maps; the desync study's maps are solved by its own (release-build) tests.
    let names: Vec<&str> = builtin_names().into_iter().filter(|n| !n.starts_with("desync-")).collect();
    assert_eq!(names.len(), 12, "the twelve prototype maps");
    let config = CbsConfig { node_limit: Some(BUDGET), ..CbsConfig::default() };
    for name in names {
        let inst = builtin(name).unwrap();
        let sic = inst.sum_of_individual_costs().expect("reachable");
        for semantics in Semantics::ALL {
            let over = OVER_BUDGET.contains(&(name, semantics));
            for start in [StartHeadings::Free, StartHeadings::All(DEFAULT_HEADING)] {
                let fixed = match start {
                    StartHeadings::All(d) => Some(vec![d; inst.agents.len()]),
                    _ => None,
                };
                let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
                match solve_rotations_with(&inst, &opts, &start, &config) {
                    SolveOutcome::Solved { plan, cost, stats } => {
                        assert!(
                            !over,
                            "{name} {semantics} {start:?}: solved within the budget ({} nodes)",
                            stats.expanded
                        );
                        let costs = validate_rotations_from(&inst, &plan, semantics, fixed.as_deref())
                            .unwrap_or_else(|v| panic!("{name} {semantics} {start:?}: {v}"));
                        assert_eq!(costs.sum_of_costs, cost);
                        assert_eq!(plan.stated_cost, Some(cost));
                        eprintln!("{name} {semantics} {start:?}: cost {cost}, {} nodes", stats.expanded);
                    }
                    SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound }, stats } => {
                        assert!(over, "{name} {semantics} {start:?}: not solved in {BUDGET} expansions");
                        assert_eq!(stats.expanded, BUDGET, "{name} {semantics} {start:?}");
                        // Turning takes time too: the bound is at least the plain distances.
                        assert!(lower_bound >= sic, "{name} {semantics} {start:?}: bound {lower_bound} < {sic}");
                        eprintln!("{name} {semantics} {start:?}: budget spent, lower bound {lower_bound}");
                    }
                    other => panic!("{name} {semantics} {start:?}: {other:?}"),
                }
            }
        }
    }
}
