//! The U-turn code shown again after a gap (`uturn.repeat`, docs/show.md): a robot that skipped
//! the code (the `uturn.skip_p` noise) still stands on it and reads the next showing afresh, so
//! it turns late instead of failing; a robot that turned is never turned again by a later
//! showing (its refractory distance, docs/twin.md). On hand-made plans with one U-turn (and a
//! wait after it, or on it), each run's outcome follows from the robot's own U-turn draws.

mod common;

use common::*;
use ozomapf_core::{validate, Agent, Cell, Grid, Instance, Plan, Semantics};
use ozomapf_show::{compile, Profile, Show};
use ozomapf_sim::noise::{Source, UturnNoise};
use ozomapf_sim::rng::Rng;
use ozomapf_sim::{simulate, NoiseConfig, Outcome, SimOptions};

const SEED: u64 = 11;
const RUNS: u64 = 24;
const SKIP_P: f64 = 0.5;

/// Right to (3, 0), with a wait on (2, 0) before it, and back to (1, 0), its goal.
const BACK: &[(i32, i32)] = &[(0, 0), (1, 0), (2, 0), (2, 0), (3, 0), (2, 0), (1, 0)];
/// The same with a wait of two steps after the U-turn.
const WAIT_AFTER: &[(i32, i32)] = &[(0, 0), (1, 0), (2, 0), (2, 0), (3, 0), (2, 0), (2, 0), (2, 0), (1, 0)];
/// Right to (3, 0), a wait of two steps there, and back to (1, 0): the robot reaches the U-turn
/// point during the wait and stands there when the code first shows.
const WAIT_ON: &[(i32, i32)] = &[(0, 0), (1, 0), (2, 0), (3, 0), (3, 0), (3, 0), (2, 0), (1, 0)];
/// The same with a wait of two steps after the U-turn too.
const WAIT_ON_AFTER: &[(i32, i32)] = &[(0, 0), (1, 0), (2, 0), (3, 0), (3, 0), (3, 0), (2, 0), (2, 0), (2, 0), (1, 0)];

/// The default display with the code blinking: shown for 0.25 s, hidden for 0.08 s, up to `repeat`
/// more times until the tail passes (wherever a robot stops on the code, a showing comes within
/// 0.08 s, and after a skip the next within a third of a second).
fn repeating(repeat: u32) -> Profile {
    let mut p = Profile::default();
    p.uturn.repeat = repeat;
    p.uturn.repeat_after_s = 0.25;
    p.uturn.repeat_gap_s = 0.08;
    p
}

/// A one-robot show of `path` on a 4 x 1 map, the plan checked by the validator.
fn one_robot(path: &[(i32, i32)], profile: &Profile) -> Show {
    let cells: Vec<Cell> = path.iter().map(|&(x, y)| Cell::new(x, y)).collect();
    let agent = Agent { name: "a1".into(), start: cells[0], goal: *cells.last().unwrap() };
    let instance = Instance { title: "back".into(), grid: Grid::open(4, 1), agents: vec![agent] };
    let plan = Plan::from_cells(vec![cells]);
    validate(&instance, &plan, Semantics::Standard).expect("a valid plan");
    let show = compile(&instance, &plan, profile).expect("show");
    assert!(show.plan.valid);
    show
}

/// Whether the robot's k-th U-turn draw in run `run` skips the code (the firmware draws one
/// uniform number per code it recognises, from the robot's own U-turn stream).
fn skips(run: u64, k: usize) -> bool {
    let mut rng = Rng::for_stream(SEED, run, 0, Source::Uturn as u64);
    (0..k).for_each(|_| {
        rng.uniform();
    });
    rng.uniform() < SKIP_P
}

fn run(show: &Show, noise: &NoiseConfig, run_index: u64) -> (Outcome, u32) {
    let opts = SimOptions { seed: SEED, run_index, ..Default::default() };
    let r = simulate(show, &reflex_for(show), noise, &opts);
    (r.outcome, r.uturns[0])
}

#[test]
fn a_skipped_code_shown_again_is_read_at_the_next_showing() {
    // The robots stand on the U-turn point when the code first shows. (One that reaches it late,
    // riding most of a trail behind its planned position, reads the code shortly before the tail
    // passes: after a skip, the next showing comes too late for it; `examples/uturn_timing.rs`
    // measures when the robots of the paper's plans read their codes.)
    let noise = NoiseConfig::only(|n| n.uturn = UturnNoise { enabled: true, skip_p: SKIP_P, twice_p: 0.0 });
    for (name, path) in [("wait on", WAIT_ON), ("wait on and after", WAIT_ON_AFTER)] {
        let once = one_robot(path, &Profile::default());
        let again = one_robot(path, &repeating(8));
        assert_eq!(once.agents[0].uturns.len(), 1, "{name}");
        assert!(again.agents[0].uturns.len() >= 3, "{name}: {:?}", again.agents[0].uturns);
        let mut recovered = 0;
        for r in 0..RUNS {
            let (first, second) = (skips(r, 0), skips(r, 1));
            let (out_once, turns_once) = run(&once, &noise, r);
            assert_eq!(out_once.is_success(), !first, "{name}, run {r}, shown once: {out_once:?}");
            assert_eq!(turns_once, u32::from(!first), "{name}, run {r}, shown once");
            let (out_again, turns_again) = run(&again, &noise, r);
            assert!(turns_again <= 1, "{name}, run {r}: turned {turns_again} times");
            if !first || !second {
                // Read at the first showing, or skipped it and read the next: turned once, in time.
                assert_eq!((out_again.is_success(), turns_again), (true, 1), "{name}, run {r}: {out_again:?}");
            }
            recovered += usize::from(first && !second);
        }
        assert!(recovered > 0, "{name}: no run skipped the first showing only");
    }
}

#[test]
fn a_robot_that_turned_is_not_turned_again_by_a_later_showing() {
    // Noise off: every robot turns at its first showing; the later ones must leave it alone.
    for (name, path) in [("back", BACK), ("wait after", WAIT_AFTER), ("wait on", WAIT_ON), ("both", WAIT_ON_AFTER)] {
        let show = one_robot(path, &repeating(8));
        assert!(show.agents[0].uturns.len() >= 2, "{name}: {:?}", show.agents[0].uturns);
        let (outcome, turns) = run(&show, &NoiseConfig::off(), 0);
        assert_eq!((outcome, turns), (Outcome::Success, 1), "{name}");
    }
    for name in PAPER_MAPS {
        for semantics in Semantics::ALL {
            let show = paper_show_with(name, semantics, &repeating(8));
            let r = simulate(&show, &reflex_for(&show), &NoiseConfig::off(), &SimOptions::default());
            assert_eq!(r.outcome, Outcome::Success, "{name} {semantics}");
            for (a, turns) in show.agents.iter().zip(&r.uturns) {
                let mut points: Vec<f64> = a.uturns.iter().map(|u| u.s_mm).collect();
                points.dedup();
                assert_eq!(*turns as usize, points.len(), "{name} {semantics} {}: one turn per U-turn point", a.name);
            }
        }
    }
}

#[test]
fn a_doubled_uturn_is_not_undone_by_a_later_showing() {
    // Turned twice, the robot stands on the code facing on; it reads no code until it has driven
    // its refractory distance, so the later showings do not turn it back (docs/twin.md).
    let noise = NoiseConfig::only(|n| n.uturn = UturnNoise { enabled: true, skip_p: 0.0, twice_p: 1.0 });
    let show = one_robot(BACK, &repeating(8));
    let (outcome, turns) = run(&show, &noise, 0);
    assert!(!outcome.is_success() && turns == 2, "{outcome:?}, {turns} turns");
}
