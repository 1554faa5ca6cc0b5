//! With all noise off, every paper map solved in both semantics succeeds, and the outcome really
//! depends on the program and on the display (a swapped colour table, a show without bars).

mod common;

use common::*;
use ozomapf_core::Semantics;
use ozomapf_program::{reflex, Color, SpeedTable};
use ozomapf_show::Profile;
use ozomapf_sim::{run_many, simulate, NoiseConfig, Outcome, SimOptions};

#[test]
fn every_paper_map_succeeds_without_noise_in_both_semantics() {
    let program = reflex_program();
    for name in PAPER_MAPS {
        for semantics in Semantics::ALL {
            let show = paper_show(name, semantics);
            let r = simulate(&show, &program, &NoiseConfig::off(), &SimOptions::default());
            assert_eq!(r.outcome, Outcome::Success, "{name} {semantics}");
            assert!(r.sim_time_s > show.timeline.t_end_s, "{name} {semantics}");
            if has_uturn(&show) {
                assert!(r.uturns.iter().sum::<u32>() > 0, "{name} {semantics}: the U-turn codes were executed");
            }
        }
    }
}

/// The paper's own plans (boOX's, which differ from ours on swap and ordering) on the `paper`
/// preset: with noise off every one succeeds, and they are other plans than ours where the README
/// of paper-plans says so.
#[test]
fn the_papers_own_plans_succeed_without_noise_on_the_paper_preset() {
    let profile = Profile::preset("paper").expect("the paper preset");
    let mut differ = Vec::new();
    for name in PAPER_MAPS {
        for semantics in Semantics::ALL {
            let (instance, plan) = paper_own_plan(name, semantics);
            // Compared without the waits at the goal that pad a plan to its makespan.
            let (mut theirs, mut ours) = (plan.clone(), solve_plan(&instance, semantics));
            theirs.trim();
            ours.trim();
            if theirs.paths.iter().map(|a| &a.cells).ne(ours.paths.iter().map(|a| &a.cells)) {
                differ.push(format!("{name} {semantics}"));
            }
            let show = ozomapf_show::compile(&instance, &plan, &profile).expect("show");
            let program = reflex_for(&show);
            let r = simulate(&show, &program, &NoiseConfig::off(), &SimOptions::default());
            assert_eq!(r.outcome, Outcome::Success, "{name} {semantics}");
        }
    }
    assert_eq!(differ, ["swap standard", "swap m2u", "ordering standard", "ordering m2u"]);
}

#[test]
fn a_wait_on_the_uturn_tile_succeeds_with_the_show_as_drawn() {
    // On ordering (m2u) robot a3 waits four steps on its U-turn tile and reaches the point during
    // the wait. The show displays the code only once the planned position leaves the point, so
    // the robot turns when the plan does, not early back into the tile its neighbours pass.
    let show = paper_show("ordering", Semantics::M2u);
    let a3 = show.agents.iter().find(|a| a.name == "a3").expect("agent a3");
    let u = a3.uturns.first().expect("a3 turns back");
    let p = &a3.keyframes.p;
    let reach = p.first_reach(u.s_mm).unwrap();
    assert!(u.from_s > reach + 1.0, "a wait on the U-turn point: reached {reach}, code from {}", u.from_s);
    let r = simulate(&show, &reflex_program(), &NoiseConfig::off(), &SimOptions::default());
    assert_eq!(r.outcome, Outcome::Success);
}

#[test]
fn a_swapped_colour_table_fails() {
    // Red and blue speeds exchanged: a robot lagging behind slows down, one ahead speeds up.
    let swapped = SpeedTable::new(vec![(Color::Red, 23.0), (Color::Black, 30.0), (Color::Blue, 37.0)], 21.0);
    let program = reflex(&swapped, Some(Color::Red));
    // (On snake and rotation the line end still stops a robot riding the head, so those succeed.)
    for name in ["swap", "ordering"] {
        for semantics in Semantics::ALL {
            let show = paper_show(name, semantics);
            let r = simulate(&show, &program, &NoiseConfig::off(), &SimOptions::default());
            assert!(!r.outcome.is_success(), "{name} {semantics}: {:?}", r.outcome);
        }
    }
}

#[test]
fn a_show_without_bars_fails() {
    // No artificial intersections: the robot never re-reads the colour and keeps its first speed.
    let mut profile = Profile::default();
    profile.bars.per_tile = 0;
    for name in ["rotation", "ordering"] {
        let show = paper_show_with(name, Semantics::Standard, &profile);
        assert!(show.agents.iter().all(|a| a.bars.is_empty()));
        let r = simulate(&show, &reflex_program(), &NoiseConfig::off(), &SimOptions::default());
        assert!(!r.outcome.is_success(), "{name}: {:?}", r.outcome);
    }
}

#[test]
fn same_seed_same_results_at_one_and_two_threads() {
    let show = paper_show("ordering", Semantics::M2u);
    let noise = NoiseConfig::default_noise();
    let a = run_many(&show, &reflex_program(), &noise, 42, 4, 1);
    let b = run_many(&show, &reflex_program(), &noise, 42, 4, 2);
    assert_eq!(a, b);
    let c = run_many(&show, &reflex_program(), &noise, 43, 4, 2);
    assert_ne!(
        a.iter().map(|r| r.final_poses.clone()).collect::<Vec<_>>(),
        c.iter().map(|r| r.final_poses.clone()).collect::<Vec<_>>()
    );
}

#[test]
fn a_trace_records_every_robot_at_20_hz_and_serialises() {
    let show = paper_show("ordering", Semantics::Standard);
    let opts = SimOptions { record_trace: true, ..SimOptions::default() };
    let r = simulate(&show, &reflex_program(), &NoiseConfig::off(), &opts);
    let trace = r.trace.as_ref().expect("trace");
    assert_eq!(trace.robots.len(), show.agents.len());
    assert!((trace.dt_s - 0.05).abs() < 1e-9);
    let n = trace.robots[0].samples.len();
    assert!((n as f64 - r.sim_time_s / 0.05).abs() <= 2.0, "{n}");
    assert!(trace.robots[0].samples.iter().any(|s| s.action == "follow_line"));
    let json = r.to_json();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(v["outcome"]["status"], "success");
    assert!(v["trace"]["robots"][0]["samples"][10]["line"].as_str().unwrap().len() == 7);
}

#[test]
fn the_robot_that_decided_a_run_is_named_not_one_that_recovered() {
    // ordering m2u, seed 2, run 16 (issue 12): a2 loses its line for a moment after the start
    // and recovers; a3's U-turn code is not executed, it ends 51 mm from its goal facing the
    // wrong way: an incorrect detection of a3 (robot 2), not "a2 lost line at 0.01 s". The noise
    // is the default of then (session 6), pinned here: the case is this run, not the default's.
    let show = paper_show("ordering", Semantics::M2u);
    let opts = SimOptions { seed: 2, run_index: 16, ..SimOptions::default() };
    let mut noise = NoiseConfig::default_noise();
    noise.color.misread_p = 0.002;
    noise.uturn.skip_p = 0.03;
    noise.uturn.twice_p = 0.02;
    noise.wait_turn.wrong_p = 0.15;
    let r = simulate(&show, &reflex_program(), &noise, &opts);
    let Outcome::Failure { class, robot, detail, .. } = &r.outcome else { panic!("{:?}", r.outcome) };
    assert_eq!((*class, *robot), (ozomapf_sim::FailureClass::IncorrectDetection, 2), "{detail}");
    assert!(detail.contains("faces") && detail.contains("from its goal"), "{detail}");
    assert!(r.watch[1].recovered >= 1, "{:?}", r.watch);
    assert_eq!(r.uturns[2], 0);
}
