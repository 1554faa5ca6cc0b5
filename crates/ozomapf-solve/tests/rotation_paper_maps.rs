//! Rotation-aware planning on the paper's experiment maps and the other built-in prototype maps,
//! both semantics, free start headings and the fixed default heading
//! (`rotation::DEFAULT_HEADING`): every plan found is valid under `validate_rotations_from` with
//! the cost it states, and in an optimized build (`cargo test --release`) every map is solved
//! within the time limit (10 s, or `OZOMAPF_ROT_LIMIT_S`); a debug build must solve the smaller
//! ones listed in `MUST_SOLVE_DEBUG`.

use ozomapf_core::formats::{builtin, builtin_names};
use ozomapf_core::rotation::{validate_rotations_from, DEFAULT_HEADING};
use ozomapf_core::Semantics;
use ozomapf_solve::rotation::{solve_rotations, StartHeadings};
use ozomapf_solve::{NoPlanReason, SolveOptions, SolveOutcome};
use std::time::Duration;

/// Solved within the limit on the test machine (2 cores) in a debug build.
const MUST_SOLVE_DEBUG: [&str; 9] = [
    "2x2_1a",
    "3x3_2a",
    "6x3_2a",
    "ordering",
    "6x3_3a_corridor",
    "5x2_2a_corridor_swap",
    "6x4_3a",
    "5x5_4a_path_cross",
    "rotation",
];

#[test]
fn builtin_instances_with_rotations() {
    let limit =
        Duration::from_secs(std::env::var("OZOMAPF_ROT_LIMIT_S").ok().and_then(|s| s.parse().ok()).unwrap_or(10));
    let must_solve = |name: &str| !cfg!(debug_assertions) || MUST_SOLVE_DEBUG.contains(&name);
    // The prototype's maps; the desync study's maps are solved by its own (release-build) tests.
    let names: Vec<&str> = builtin_names().into_iter().filter(|n| !n.starts_with("desync-")).collect();
    assert_eq!(names.len(), 12, "the twelve prototype maps");
    for name in names {
        let inst = builtin(name).unwrap();
        for semantics in Semantics::ALL {
            for start in [StartHeadings::Free, StartHeadings::All(DEFAULT_HEADING)] {
                let fixed = match start {
                    StartHeadings::All(d) => Some(vec![d; inst.agents.len()]),
                    _ => None,
                };
                let opts = SolveOptions { semantics, time_limit: Some(limit), seed: 0 };
                match solve_rotations(&inst, &opts, &start) {
                    SolveOutcome::Solved { plan, cost, stats } => {
                        let costs = validate_rotations_from(&inst, &plan, semantics, fixed.as_deref())
                            .unwrap_or_else(|v| panic!("{name} {semantics} {start:?}: {v}"));
                        assert_eq!(costs.sum_of_costs, cost);
                        assert_eq!(plan.stated_cost, Some(cost));
                        eprintln!(
                            "{name} {semantics} {start:?}: cost {cost}, {} nodes, {:.3} s",
                            stats.expanded, stats.time_s
                        );
                    }
                    SolveOutcome::NoPlan { reason: NoPlanReason::TimeLimit { lower_bound }, .. } => {
                        assert!(!must_solve(name), "{name} {semantics} {start:?}: not solved in {limit:?}");
                        eprintln!("{name} {semantics} {start:?}: time limit, lower bound {lower_bound}");
                    }
                    other => panic!("{name} {semantics} {start:?}: {other:?}"),
                }
            }
        }
    }
}
