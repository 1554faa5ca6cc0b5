//! The twin's closed loop (docs/closed-loop.md) on the paper's four maps under both semantics with
//! the noise off, with the ideal camera and with the default error model: every run succeeds,
//! every robot's show reaches its end (no deadlock, no timeout), and the time maps only run or
//! hold. The one known exception is swap under m2u, where a hold with its head on a curve leaves
//! a robot at its line end on the arc turned so that it does not follow its segment when it moves
//! on (docs/closed-loop.md, "The monitor"; the paper's wrong orientation after a wait, which the
//! referee sees as a robot standing on its line: an incorrect detection): asserted as that
//! failure, so that this test tells when it is fixed.

mod common;

use ozomapf_core::Semantics;
use ozomapf_sim::closed_loop::{simulate_closed_loop, CameraModel, ClosedLoopOptions};
use ozomapf_sim::{FailureClass, NoiseConfig, SimOptions};

#[test]
fn the_paper_maps_succeed_in_closed_loop_without_noise() {
    let program = common::reflex_program();
    for name in ["snake", "rotation", "swap", "ordering"] {
        for semantics in Semantics::ALL {
            let show = common::paper_show(name, semantics);
            for camera in [CameraModel::ideal(), CameraModel::default()] {
                let cl = ClosedLoopOptions { camera, ..Default::default() };
                let r = simulate_closed_loop(&show, &program, &NoiseConfig::off(), &SimOptions::default(), &cl);
                if name == "swap" && semantics == Semantics::M2u {
                    assert_eq!(
                        r.result.outcome.class(),
                        Some(FailureClass::IncorrectDetection),
                        "{:?}",
                        r.result.outcome
                    );
                    assert!(r.timed_out);
                    continue;
                }
                assert!(r.result.outcome.is_success(), "{name} {semantics}: {:?}", r.result.outcome);
                assert!(!r.timed_out, "{name} {semantics}");
                for map in &r.time_maps {
                    let last = map.0.last().map_or(0.0, |k| k[1]);
                    assert!((last - show.timeline.t_end_s).abs() < 1e-6, "{name}: ends at {last}");
                    for w in map.0.windows(2) {
                        let slope = (w[1][1] - w[0][1]) / (w[1][0] - w[0][0]);
                        assert!(slope.abs() < 1e-6 || (slope - 1.0).abs() < 1e-6, "{name}: slope {slope}");
                    }
                }
            }
        }
    }
}
