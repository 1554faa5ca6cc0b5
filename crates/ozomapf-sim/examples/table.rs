//! Table 4 on the twin, as `ozomapf experiment --preset paper --runs 32 --seed S` runs it, pooled
//! over seeds: `cargo run --release -p ozomapf-sim --example table -- 0 1 2` (`PRESET` another
//! display preset, `RUNS` the runs per seed, `DETAIL=1` every failure, `PLANS=paper` the paper's own
//! plans, crates/ozomapf-core/data/paper-plans/, instead of ozomapf's, `NOISE=file.toml` another noise).
use ozomapf_core::formats::builtin::builtin;
use ozomapf_core::{Plan, Semantics};
use ozomapf_program::{reflex, Color, SpeedTable};
use ozomapf_show::{compile, Profile};
use ozomapf_sim::{run_many, FailureClass, NoiseConfig};
use ozomapf_solve::{solve, SolveOptions, SolveOutcome};

fn main() {
    let seeds: Vec<u64> = std::env::args().skip(1).map(|s| s.parse().expect("seed")).collect();
    let runs: u64 = std::env::var("RUNS").ok().and_then(|r| r.parse().ok()).unwrap_or(32);
    let preset = std::env::var("PRESET").unwrap_or_else(|_| "paper".into());
    let profile = Profile::preset(&preset).expect("preset");
    let noise = std::env::var("NOISE").map_or_else(
        |_| NoiseConfig::default_noise(),
        |p| NoiseConfig::from_toml(&std::fs::read_to_string(&p).expect("read"), &p).expect("noise"),
    );
    let mut seen: Vec<Vec<ozomapf_core::AgentPath>> = Vec::new();
    for name in ["snake", "rotation", "swap", "ordering"] {
        for semantics in Semantics::ALL {
            let instance = builtin(name).expect("map");
            let plan = if std::env::var("PLANS").is_ok_and(|p| p == "paper") {
                ozomapf_core::formats::builtin::paper_plan(name, semantics).expect("a paper plan")
            } else {
                let SolveOutcome::Solved { plan, .. } =
                    solve(&instance, &SolveOptions { semantics, ..Default::default() })
                else {
                    panic!("no plan")
                };
                plan
            };
            if seen.contains(&plan.paths) {
                continue;
            }
            seen.push(plan.paths.clone());
            let plan = Plan { semantics: Some(semantics), ..plan };
            let show = compile(&instance, &plan, &profile).expect("show");
            let program = reflex(&SpeedTable::default(), show.timeline.flash.as_ref().map(|_| Color::Red));
            let mut counts = [0usize; 4];
            for &seed in &seeds {
                for r in run_many(&show, &program, &noise, seed, runs, 0) {
                    let k = match r.outcome.class() {
                        None => 0,
                        Some(FailureClass::Collision) => 1,
                        Some(FailureClass::IncorrectDetection) => 2,
                        Some(FailureClass::LostLine) => 3,
                    };
                    counts[k] += 1;
                    if k > 0 && std::env::var("DETAIL").is_ok() {
                        println!("    {name}_{semantics} seed {seed} run {}: {:?}", r.run_index, r.outcome);
                    }
                }
            }
            let n = runs as usize * seeds.len();
            println!(
                "{name}_{semantics:<8} success {:>3}/{n}  collision {:>2}  ID {:>2}  lost line {:>2}",
                counts[0], counts[1], counts[2], counts[3]
            );
        }
    }
}
