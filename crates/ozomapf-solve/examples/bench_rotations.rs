//! Benchmark rotation-aware planning (not run in CI).
//!
//! `cargo run --release -p ozomapf-solve --example bench_rotations -- [DIR|FILE.ozomap ...] [--time-limit S] \
//!  [--heuristic zero|cg|wdg] [--no-targets]`
//!
//! Every `.ozomap` file given (or in the directories given; by default every built-in instance:
//! the prototype maps and the desynchronization study's maps), both semantics, free start
//! headings and the fixed default heading ([`ozomapf_core::rotation::DEFAULT_HEADING`]): one row
//! per run with map, semantics, start headings, solved, time_s (and the solver's own time when
//! not solved), high-level expanded nodes and cost. Every plan is checked with
//! [`ozomapf_core::rotation::validate_rotations_from`].

use ozomapf_core::formats::{builtin, builtin_names, ozomap};
use ozomapf_core::rotation::{validate_rotations_from, DEFAULT_HEADING};
use ozomapf_core::{Instance, Semantics};
use ozomapf_solve::rotation::{solve_rotations_with, StartHeadings};
use ozomapf_solve::{CbsConfig, Heuristic, SolveOptions, SolveOutcome};
use std::time::Duration;

fn main() {
    let mut limit_s = 10.0;
    let mut config = CbsConfig::default();
    let mut inputs: Vec<String> = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--time-limit" {
            limit_s = args.next().and_then(|s| s.parse().ok()).expect("--time-limit S");
        } else if a == "--heuristic" {
            config.heuristic = match args.next().as_deref() {
                Some("zero") => Heuristic::Zero,
                Some("cg") => Heuristic::Cg,
                Some("wdg") => Heuristic::Wdg,
                other => panic!("--heuristic zero|cg|wdg, not {other:?}"),
            };
        } else if a == "--no-targets" {
            config.targets = false;
        } else {
            inputs.push(a);
        }
    }
    let mut instances: Vec<(String, Instance)> = Vec::new();
    for input in &inputs {
        let path = std::path::Path::new(input);
        let mut files: Vec<std::path::PathBuf> = if path.is_dir() {
            std::fs::read_dir(path).expect("readable directory").filter_map(|e| e.ok().map(|e| e.path())).collect()
        } else {
            vec![path.to_path_buf()]
        };
        files.retain(|f| f.extension().is_some_and(|e| e == "ozomap"));
        files.sort();
        for f in files {
            let text = std::fs::read_to_string(&f).expect("readable file");
            let name = f.file_name().unwrap().to_string_lossy().to_string();
            let inst = ozomap::read(&text, &name, None).unwrap_or_else(|e| panic!("{name}: {e}"));
            instances.push((name, inst));
        }
    }
    if inputs.is_empty() {
        for name in builtin_names() {
            instances.push((name.to_string(), builtin(name).unwrap()));
        }
    }
    println!("map\tsemantics\tstart\tsolved\ttime_s\texpanded\tcost");
    for (name, inst) in &instances {
        for semantics in Semantics::ALL {
            for (label, start) in [("free", StartHeadings::Free), ("default", StartHeadings::All(DEFAULT_HEADING))] {
                let opts = SolveOptions { semantics, time_limit: Some(Duration::from_secs_f64(limit_s)), seed: 0 };
                let t0 = std::time::Instant::now();
                let out = solve_rotations_with(inst, &opts, &start, &config);
                let dt = t0.elapsed().as_secs_f64();
                match out {
                    SolveOutcome::Solved { plan, cost, stats } => {
                        let fixed = match &start {
                            StartHeadings::All(d) => Some(vec![*d; inst.agents.len()]),
                            _ => None,
                        };
                        let costs = validate_rotations_from(inst, &plan, semantics, fixed.as_deref())
                            .unwrap_or_else(|v| panic!("{name} {semantics} {label}: invalid plan: {v}"));
                        assert_eq!(costs.sum_of_costs, cost, "{name}: stated cost");
                        println!("{name}\t{semantics}\t{label}\tyes\t{dt:.3}\t{}\t{cost}", stats.expanded);
                    }
                    SolveOutcome::NoPlan { reason, stats } => {
                        println!(
                            "{name}\t{semantics}\t{label}\tno ({reason:?})\t{dt:.3} (solver {:.3})\t{}\t-",
                            stats.time_s, stats.expanded
                        );
                    }
                }
            }
        }
    }
}
