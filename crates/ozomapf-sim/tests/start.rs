//! The start puts every robot on its segment: with the noise off, on the paper's maps in both
//! semantics, no robot's body centre is ever (from t = 0 on, along its path) ahead of its
//! segment's head or behind its tail by more than the documented tolerance (docs/twin.md,
//! "The start"): 5 mm when the robots start on a key press, as in the paper's prototype (the
//! `manual` preset: no flash, the programs running before the segments appear); with the start
//! flash (the default) a robot drives during the 300 ms flash and stands up to 12 mm ahead of
//! its head at t = 0, until its segment reaches it.

mod common;

use common::*;
use ozomapf_core::Semantics;
use ozomapf_program::{reflex, Color, SpeedTable};
use ozomapf_show::Profile;
use ozomapf_sim::{simulate, NoiseConfig, Outcome, SimOptions};

/// The most any robot is ahead of its head and behind its tail over the paper's 8 plans.
fn worst(profile: &Profile) -> (f64, f64) {
    let (mut ahead, mut behind) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
    for name in PAPER_MAPS {
        for semantics in Semantics::ALL {
            let show = paper_show_with(name, semantics, profile);
            let program = reflex(&SpeedTable::default(), show.timeline.flash.as_ref().map(|_| Color::Red));
            let r = simulate(&show, &program, &NoiseConfig::off(), &SimOptions::default());
            assert_eq!(r.outcome, Outcome::Success, "{name} {semantics}");
            for w in &r.watch {
                ahead = ahead.max(w.ahead_mm);
                behind = behind.max(w.behind_mm);
            }
        }
    }
    (ahead, behind)
}

#[test]
fn on_a_key_press_every_robot_starts_on_its_segment() {
    let (ahead, behind) = worst(&Profile::preset("manual").expect("preset"));
    assert!(ahead <= 5.0 && behind <= 5.0, "ahead {ahead:.1} mm, behind {behind:.1} mm");
}

#[test]
fn with_the_flash_a_robot_is_at_most_the_flash_drive_ahead() {
    let (ahead, behind) = worst(&Profile::default());
    // 37 mm/s (the red flash's speed) for 0.3 s, less the acceleration: about 10.5 mm.
    assert!(ahead > 5.0 && ahead <= 12.0, "ahead {ahead:.1} mm");
    assert!(behind <= 5.0, "behind {behind:.1} mm");
}
