//! Shared target splits (`CbsConfig::shared_targets`): the child of a target split that keeps the
//! other agent off a finished agent's goal keeps every agent off it, replanning all that pass
//! there later. On random small instances, in both semantics, CBS with it and without it finds
//! the brute-force optimum (or stops at a node budget with a lower bound no higher than it), every
//! plan through the core validator (`check_solved`), and children replanning several agents occur.

mod common;

use common::{check_solved, random_instance, Rng};
use ozomapf_core::Semantics;
use ozomapf_solve::brute_force::{optimal_cost, BruteForce};
use ozomapf_solve::{solve_with, CbsConfig, NoPlanReason, SolveOptions, SolveOutcome};

const MAX_STATES: usize = 60_000;
/// Expansions per search: a few of these crowded instances take CBS (with the splits or without)
/// far longer; they stop here and only their lower bound is checked.
const BUDGET: u64 = 500;

#[test]
fn shared_target_splits_fire_and_stay_optimal() {
    for semantics in Semantics::ALL {
        let mut rng = Rng::new(29);
        let (mut checked, mut solved, mut shared) = (0, 0, 0);
        while checked < 60 {
            let inst = random_instance(&mut rng, 5);
            let BruteForce::Optimal(c) = optimal_cost(&inst, semantics, MAX_STATES) else { continue };
            let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
            let on = CbsConfig { node_limit: Some(BUDGET), ..CbsConfig::default() };
            let off = CbsConfig { shared_targets: false, ..on };
            for config in [on, off] {
                let stats = match solve_with(&inst, &opts, &config) {
                    SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound }, stats } => {
                        assert!(
                            lower_bound <= c,
                            "lower bound {lower_bound} > optimum {c} on {inst:?} under {semantics}"
                        );
                        assert_eq!(stats.expanded, BUDGET, "stopped before its budget on {inst:?}");
                        stats
                    }
                    out => {
                        let (cost, stats) = check_solved(&inst, semantics, &out);
                        assert_eq!(cost, c, "CBS {config:?}: {cost} != brute force {c} on {inst:?} under {semantics}");
                        solved += 1;
                        stats
                    }
                };
                assert!(config.shared_targets || stats.shared_target_children == 0);
                shared += stats.shared_target_children;
            }
            checked += 1;
        }
        eprintln!(
            "{semantics}: {solved} of {} searches solved, {shared} target children replanning several agents",
            2 * checked
        );
        assert!(solved >= 3 * checked / 2, "only {solved} of {} searches solved", 2 * checked);
        assert!(shared > 0, "no target child replanned several agents under {semantics}");
    }
}
