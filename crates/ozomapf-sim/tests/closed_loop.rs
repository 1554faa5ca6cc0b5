//! The twin's closed loop (docs/closed-loop.md) on the paper's four maps under both semantics with
//! the noise off, with the ideal camera and with the default error model: every run succeeds,
//! every robot's show reaches its end (no deadlock, no timeout), and the time maps only run or
//! hold. And with every wait on a turn turning the robot across its line (the wait-on-turn noise
//! at probability 1): every hold stops a segment where a robot can stand (a straight piece), so
//! the runs still succeed (swap under m2u lost its line here before holds moved off curves; swap
//! under standard semantics keeps one hold on a curve, asserted below).

mod common;

use ozomapf_core::Semantics;
use ozomapf_sim::closed_loop::{simulate_closed_loop, CameraModel, ClosedLoopOptions};
use ozomapf_sim::noise::WaitTurnNoise;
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

#[test]
fn holds_stop_where_a_robot_can_stand() {
    let program = common::reflex_program();
    let noise = NoiseConfig::only(|n| n.wait_turn = WaitTurnNoise { enabled: true, wrong_p: 1.0, angle_deg: 135.0 });
    for name in ["snake", "rotation", "swap", "ordering"] {
        for semantics in Semantics::ALL {
            let show = common::paper_show(name, semantics);
            let cl = ClosedLoopOptions { camera: CameraModel::default(), ..Default::default() };
            let r = simulate_closed_loop(&show, &program, &noise, &SimOptions::default(), &cl);
            if name == "swap" && semantics == Semantics::Standard {
                // Robot 0 waits for robot 3 on an S-bend where holding it on the straight before
                // would deadlock (robot 3 needs robot 0's move there): the one hold left on a
                // curve, and the wait on a turn turns it. Asserted, so that this test tells when
                // it is fixed.
                assert_eq!(r.result.outcome.class(), Some(FailureClass::IncorrectDetection), "{:?}", r.result.outcome);
                continue;
            }
            assert!(r.result.outcome.is_success(), "{name} {semantics}: {:?}", r.result.outcome);
            assert!(!r.timed_out, "{name} {semantics}");
            assert!(r.held_s.iter().sum::<f64>() > 0.0, "{name} {semantics}: no hold");
        }
    }
}
