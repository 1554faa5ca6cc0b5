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

/// The closest approach of a2 and a3 on the swap plan (standard), derived from the geometry and
/// timing rules of docs/show.md, not from the compiler. Between steps 3 and 4 (52 mm tiles) a2
/// goes straight along row 1 from the centre of (3,1), (182, 78), to that of (4,1); a3 leaves
/// its turn tile (3,2) (entered from the left, left upwards) from the midpoint of the tile's
/// quarter arc (centre the tile's top-left corner (156, 104), radius 26 mm, at 45 degrees),
/// follows the arc to 0 degrees (26 pi / 4 mm) and goes straight up 26 mm to the centre of (3,1),
/// where it turns back. Each moves at constant speed over the step: at the fraction f of the step
/// a2 has gone 52 f mm, a3 (26 pi / 4 + 26) f mm. The distance has one minimum in f, found by
/// ternary search. (a5 and a4 mirror them, a1 and a3 stay farther apart.)
fn swap_closest_approach_mm() -> (f64, f64) {
    let arc = 26.0 * std::f64::consts::PI / 4.0;
    let d = |f: f64| {
        let a2 = [182.0 + 52.0 * f, 78.0];
        let s = (arc + 26.0) * f;
        let a3 = if s < arc {
            let angle = std::f64::consts::FRAC_PI_4 - s / 26.0;
            [156.0 + 26.0 * angle.cos(), 104.0 + 26.0 * angle.sin()]
        } else {
            [182.0, 104.0 - (s - arc)]
        };
        (a2[0] - a3[0]).hypot(a2[1] - a3[1])
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..200 {
        let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
        if d(m1) < d(m2) {
            hi = m2;
        } else {
            lo = m1;
        }
    }
    (d(lo), lo)
}

#[test]
fn paper_maps_are_clear_down_to_the_closest_approach() {
    let (closest_mm, f) = swap_closest_approach_mm();
    // 34.63 mm, 44 % into the step: bodies of radius just below half of it are clear, bodies
    // just above it touch, there and then.
    assert!((34.0..35.0).contains(&closest_mm) && (0.4..0.5).contains(&f), "{closest_mm} at {f}");
    let mut profile = Profile::default();
    profile.robot.radius_mm = closest_mm / 2.0 - 0.01;
    let swap = PLANS[4];
    let instance = builtin(swap.0).unwrap();
    let plan = lacam::read(swap.2, "swap").unwrap();
    assert!(compile(&instance, &plan, &profile).unwrap().clearance.is_empty());
    profile.robot.radius_mm = closest_mm / 2.0 + 0.01;
    let show = compile(&instance, &plan, &profile).unwrap();
    let pairs: Vec<(&str, &str)> = show.clearance.iter().map(|w| (w.a.as_str(), w.b.as_str())).collect();
    assert_eq!(pairs, [("a2", "a3"), ("a4", "a5")], "{:?}", show.clearance);
    let step_s = show.timeline.step_s;
    for w in &show.clearance {
        // Sampled every robot.clearance_dt_s: at or a little above the true minimum.
        assert!(w.min_distance_mm >= closest_mm - 1e-9 && w.min_distance_mm < closest_mm + 0.01, "{w:?}");
        assert!((w.t_s - (3.0 + f) * step_s).abs() <= profile.robot.clearance_dt_s, "{w:?}");
    }
}
