//! Each noise source alone, strong enough to make its effect certain over a few seeds, produces
//! its failure class; and under speed noise the reflex program beats a constant speed.

mod common;

use common::*;
use ozomapf_core::Semantics;
use ozomapf_sim::noise::*;
use ozomapf_sim::{run_many, FailureClass, NoiseConfig, Outcome};

const RUNS: u64 = 4;

fn classes(
    name: &str,
    semantics: Semantics,
    program: &ozomapf_program::Program,
    noise: &NoiseConfig,
) -> Vec<Option<FailureClass>> {
    let show = paper_show(name, semantics);
    run_many(&show, program, noise, 1, RUNS, 2).iter().map(|r| r.outcome.class()).collect()
}

fn assert_all(got: Vec<Option<FailureClass>>, want: FailureClass) {
    assert!(got.iter().all(|c| *c == Some(want)), "{got:?}, want {want:?}");
}

#[test]
fn speed_bias_with_a_constant_speed_program_loses_the_line() {
    let noise = NoiseConfig::only(|n| {
        n.speed = SpeedNoise { enabled: true, bias_sd: 0.3, jitter_sd: 0.0, jitter_period_s: 0.25 }
    });
    // Slow robots fall behind and lose their line; a fast one runs up to its segment's head, waits
    // there on one of rotation's turns and does not follow the segment that reappears beside its
    // sensors: standing on its line (the paper's robot after a wait on a turn), an incorrect
    // detection.
    let show = paper_show("rotation", Semantics::Standard);
    for r in run_many(&show, &constant_program(), &noise, 1, RUNS, 2) {
        match &r.outcome {
            Outcome::Failure { class: FailureClass::LostLine, .. } => {}
            Outcome::Failure { class: FailureClass::IncorrectDetection, detail, .. }
                if detail.starts_with("stood on its line") => {}
            o => panic!("run {}: {o:?}", r.run_index),
        }
    }
}

#[test]
fn strong_slowing_on_curves_loses_the_line() {
    let noise = NoiseConfig::only(|n| n.curve = CurveNoise { enabled: true, slowdown: 0.9 });
    assert_all(classes("rotation", Semantics::Standard, &reflex_program(), &noise), FailureClass::LostLine);
}

#[test]
fn colour_misreads_are_incorrect_detections() {
    // A robot that reads a colour at a bar that its line does not show sets a wrong speed: the
    // line it loses afterwards (never set right and back on its segment in between) is an
    // incorrect detection, as the paper counts a speed not updated.
    let noise = NoiseConfig::only(|n| n.color = ColorNoise { enabled: true, misread_p: 0.9 });
    assert_all(classes("rotation", Semantics::Standard, &reflex_program(), &noise), FailureClass::IncorrectDetection);
}

#[test]
fn missed_intersections_are_incorrect_detections() {
    // A robot that never reads a bar keeps its first speed (the paper: "failed to detect an
    // intersection and update its speed"); the referee sees it drive over the bars without
    // reading them, and the line it loses is put down to the first of them, however much later.
    let noise = NoiseConfig::only(|n| n.intersection = IntersectionNoise { enabled: true, miss_p: 1.0 });
    for name in ["rotation", "ordering"] {
        assert_all(classes(name, Semantics::Standard, &reflex_program(), &noise), FailureClass::IncorrectDetection);
    }
}

#[test]
fn uturn_codes_not_executed_are_incorrect_detections() {
    let noise = NoiseConfig::only(|n| n.uturn = UturnNoise { enabled: true, skip_p: 1.0, twice_p: 0.0 });
    assert_all(classes("ordering", Semantics::Standard, &reflex_program(), &noise), FailureClass::IncorrectDetection);
}

#[test]
fn uturn_codes_executed_twice_are_incorrect_detections() {
    let noise = NoiseConfig::only(|n| n.uturn = UturnNoise { enabled: true, skip_p: 0.0, twice_p: 1.0 });
    assert_all(classes("ordering", Semantics::Standard, &reflex_program(), &noise), FailureClass::IncorrectDetection);
}

#[test]
fn a_start_that_is_not_together_loses_the_line() {
    let noise = NoiseConfig::only(|n| n.start = StartNoise { enabled: true, spread_s: 3.0 });
    assert_all(classes("swap", Semantics::M2u, &reflex_program(), &noise), FailureClass::LostLine);
}

#[test]
fn placement_heading_error_loses_the_line() {
    let noise = NoiseConfig::only(|n| {
        n.placement = PlacementNoise { enabled: true, position_sd_mm: 0.0, heading_sd_deg: 60.0 }
    });
    assert_all(classes("ordering", Semantics::Standard, &reflex_program(), &noise), FailureClass::LostLine);
}

#[test]
fn under_speed_noise_the_reflex_program_beats_a_constant_speed() {
    let noise = NoiseConfig::only(|n| {
        n.speed = SpeedNoise { enabled: true, bias_sd: 0.06, jitter_sd: 0.05, jitter_period_s: 0.25 }
    });
    let show = paper_show("snake", Semantics::Standard);
    let runs = 32;
    let ok = |p| run_many(&show, p, &noise, 11, runs, 2).iter().filter(|r| r.outcome.is_success()).count();
    let (reflex, constant) = (ok(&reflex_program()), ok(&constant_program()));
    eprintln!("under speed noise: reflex {reflex}/{runs}, constant {constant}/{runs} successes");
    assert!(reflex > constant, "reflex {reflex}/{runs}, constant {constant}/{runs}");
}

#[test]
fn the_documented_noise_toml_is_the_default() {
    let doc = include_str!("../../../docs/twin.md");
    let start = doc.find("```toml\n[speed]").expect("the noise TOML in docs/twin.md") + "```toml\n".len();
    let end = start + doc[start..].find("```").expect("end of the block");
    let parsed = NoiseConfig::from_toml(&doc[start..end], "docs/twin.md").expect("parses");
    assert_eq!(parsed, NoiseConfig::default_noise());
    assert_ne!(parsed, NoiseConfig::off());
}
