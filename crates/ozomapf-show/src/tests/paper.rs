//! The paper's maps with their optimal plans (`data/paper-plans/`, made by ozomapf-solve) under
//! both semantics: every show compiles, ends with every robot at its goal, and the clearance check
//! finds no robots touching with the prototype's 52 mm tiles and 15 mm bodies.

use crate::{compile, sample, Profile};
use ozomapf_core::formats::{builtin, lacam};
use ozomapf_core::{validate, Semantics};

const PLANS: &[(&str, Semantics, &str)] = &[
    ("snake", Semantics::Standard, include_str!("../../data/paper-plans/snake_standard.txt")),
    ("snake", Semantics::M2u, include_str!("../../data/paper-plans/snake_m2u.txt")),
    ("rotation", Semantics::Standard, include_str!("../../data/paper-plans/rotation_standard.txt")),
    ("rotation", Semantics::M2u, include_str!("../../data/paper-plans/rotation_m2u.txt")),
    ("swap", Semantics::Standard, include_str!("../../data/paper-plans/swap_standard.txt")),
    ("swap", Semantics::M2u, include_str!("../../data/paper-plans/swap_m2u.txt")),
    ("ordering", Semantics::Standard, include_str!("../../data/paper-plans/ordering_standard.txt")),
    ("ordering", Semantics::M2u, include_str!("../../data/paper-plans/ordering_m2u.txt")),
];

#[test]
fn paper_maps_compile_without_clearance_warnings() {
    for &(name, semantics, text) in PLANS {
        let instance = builtin(name).unwrap();
        let mut plan = lacam::read(text, name).unwrap();
        plan.semantics = Some(semantics);
        assert!(validate(&instance, &plan, semantics).is_ok(), "{name} {semantics}");
        let show = compile(&instance, &plan, &Profile::default()).unwrap();
        assert_eq!(show.plan.semantics, semantics);
        assert!(show.clearance.is_empty(), "{name} {semantics}: {:?}", show.clearance);
        assert!(show.tight_uturns.is_empty(), "{name} {semantics}: {:?}", show.tight_uturns);
        let end = sample(&show, show.timeline.t_end_s);
        for (a, f) in show.agents.iter().zip(&end.agents) {
            let g = crate::geometry::centre(a.goal, 52.0);
            assert!((f.p[0] - g[0]).abs() < 1e-6 && (f.p[1] - g[1]).abs() < 1e-6, "{name} {}", a.name);
        }
    }
}

#[test]
fn paper_maps_are_clear_down_to_the_closest_approach() {
    // The closest approach of two planned positions on these plans is 34.6 mm (swap, standard):
    // bodies of 17 mm radius are clear, bodies of 17.5 mm touch there.
    let mut profile = Profile::default();
    profile.robot.radius_mm = 17.0;
    let swap = PLANS[4];
    let instance = builtin(swap.0).unwrap();
    let plan = lacam::read(swap.2, "swap").unwrap();
    assert!(compile(&instance, &plan, &profile).unwrap().clearance.is_empty());
    profile.robot.radius_mm = 17.5;
    let show = compile(&instance, &plan, &profile).unwrap();
    assert!(!show.clearance.is_empty());
    assert!(show.clearance.iter().all(|w| w.min_distance_mm > 34.0 && w.min_distance_mm < 35.0));
}
