//! Shared by the tests: the paper's maps solved and compiled, and the programs.
#![allow(dead_code)]

use ozomapf_core::formats::builtin::{builtin, paper_plan};
use ozomapf_core::{validate, Instance, Plan, Semantics};
use ozomapf_program::{constant_speed, reflex, Color, Program, SpeedTable};
use ozomapf_show::{compile, Profile, Show};
use ozomapf_solve::{solve, SolveOptions, SolveOutcome};

pub const PAPER_MAPS: [&str; 4] = ["snake", "rotation", "swap", "ordering"];

/// The solver's plan for `instance` (no time limit: the paper's maps solve in well under a
/// second), after the validator accepted it with the cost the solver states.
pub fn solve_plan(instance: &Instance, semantics: Semantics) -> Plan {
    let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
    let SolveOutcome::Solved { plan, cost, .. } = solve(instance, &opts) else {
        panic!("no plan for {}", instance.title)
    };
    let v = validate(instance, &plan, semantics).unwrap_or_else(|e| panic!("{} {semantics}: {e}", instance.title));
    assert_eq!(v.sum_of_costs, cost, "{} {semantics}", instance.title);
    plan
}

pub fn solve_show(instance: &Instance, semantics: Semantics, profile: &Profile) -> Show {
    compile(instance, &solve_plan(instance, semantics), profile).expect("show")
}

pub fn paper_show(name: &str, semantics: Semantics) -> Show {
    paper_show_with(name, semantics, &Profile::default())
}

pub fn paper_show_with(name: &str, semantics: Semantics, profile: &Profile) -> Show {
    let instance = builtin(name).expect("builtin map");
    solve_show(&instance, semantics, profile)
}

/// The paper's own plan of a paper map (`builtin::paper_plan`), accepted by the validator.
pub fn paper_own_plan(name: &str, semantics: Semantics) -> (Instance, Plan) {
    let instance = builtin(name).expect("builtin map");
    let plan = paper_plan(name, semantics).expect("a paper plan");
    validate(&instance, &plan, semantics).unwrap_or_else(|e| panic!("{name} {semantics}: {e}"));
    (instance, plan)
}

/// The shipped reflex program (waits for the red start flash).
pub fn reflex_program() -> Program {
    reflex(&SpeedTable::default(), Some(Color::Red))
}

/// The reflex program a show's start asks for: waiting for the red flash when the show has one,
/// starting at once (on a key press, as on the `paper` and `manual` presets) when it has none.
pub fn reflex_for(show: &Show) -> Program {
    reflex(&SpeedTable::default(), show.timeline.flash.as_ref().map(|_| Color::Red))
}

/// The constant-speed baseline at the animation speed of the default profile.
pub fn constant_program() -> Program {
    constant_speed(Profile::default().speed_mm_s(), Some(Color::Red))
}

/// Whether a show has a U-turn code.
pub fn has_uturn(show: &Show) -> bool {
    show.agents.iter().any(|a| !a.uturns.is_empty())
}
