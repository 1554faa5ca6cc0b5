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

/// Robots seen on plan, each a little ahead of or behind its planned point along its path (as
/// robots placed by hand stand): the monitor holds nobody for a dependency. A robot seen 0.5 mm past a point
/// where its plan waits once counted as being at the end of that wait, and the robot waiting
/// behind it was held (snake under m2u: robot 4 for 6 s at its start, its run then failed).
#[test]
fn robots_seen_on_plan_a_little_ahead_are_not_held() {
    use ozomapf_show::primitive::piece_at;
    use ozomapf_sim::closed_loop::{HoldReason, Monitor, MonitorParams, Observation};
    for name in ["snake", "rotation", "swap", "ordering"] {
        for semantics in Semantics::ALL {
            let show = common::paper_show(name, semantics);
            let mut monitor = Monitor::new(&show, MonitorParams::default());
            let frames = (show.timeline.t_end_s * 30.0) as usize;
            for f in 0..frames {
                let t_s = f as f64 / 30.0;
                let frame: Vec<Observation> = show
                    .agents
                    .iter()
                    .enumerate()
                    .map(|(i, a)| {
                        let off_mm = if i % 2 == 0 { 0.5 } else { -0.5 };
                        let s = (a.keyframes.p.eval(monitor.show_time(i, t_s)) + off_mm).clamp(a.s_min_mm, a.s_max_mm);
                        let p = piece_at(&a.path, s).expect("on its path");
                        let [x_mm, y_mm] = p.point_at(s);
                        Observation { agent: i, t_s, x_mm, y_mm, heading_deg: p.heading_deg_at(s), visible: true }
                    })
                    .collect();
                for h in monitor.observe(t_s, &frame) {
                    assert!(
                        !(h.held && matches!(h.reason, HoldReason::Dependency { .. })),
                        "{name} {semantics}: at {t_s:.2} s {h:?}"
                    );
                }
            }
        }
    }
}
