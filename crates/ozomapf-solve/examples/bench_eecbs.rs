//! EECBS beside the old high-level-only focal CBS on a MovingAI ladder, in one run (not in CI).
//!
//! `cargo run --release -p ozomapf-solve --example bench_eecbs -- MAP SCEN K1,K2,.. \
//!  [--suboptimality W] [--time-limit S] [--semantics standard|m2u|both] [--solvers focal-cbs,eecbs]`
//!
//! One row per instance, semantics and solver (`eecbs`: [`ozomapf_solve::eecbs::solve`];
//! `focal-cbs`: [`ozomapf_solve::cbs::solve`] with the same w): solved, time, high-level
//! expansions, cost, lower bound and cost / lower bound. Every plan is checked with the core
//! validator, and its cost against w times the lower bound it reports.

use ozomapf_core::formats::movingai;
use ozomapf_core::{validate, Semantics};
use ozomapf_solve::{cbs, eecbs, CbsConfig, SolveOptions, SolveOutcome};
use std::time::Duration;

fn main() {
    if let Err(e) = run() {
        eprintln!("bench_eecbs: {e}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: bench_eecbs MAP SCEN K1,K2,.. [--suboptimality W] [--time-limit S] \
                 [--semantics standard|m2u|both] [--solvers focal-cbs,eecbs]";
    let mut positional = Vec::new();
    let mut time_limit = 30.0f64;
    let mut w = 1.2f64;
    let mut semantics = Semantics::ALL.to_vec();
    let mut solvers = vec!["focal-cbs".to_string(), "eecbs".to_string()];
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--time-limit" => {
                time_limit = it.next().and_then(|s| s.parse().ok()).ok_or("--time-limit needs seconds")?;
            }
            "--suboptimality" => {
                w = it.next().and_then(|s| s.parse().ok()).filter(|w| *w > 1.0).ok_or("--suboptimality needs W > 1")?;
            }
            "--semantics" => match it.next().map(String::as_str) {
                Some("both") => semantics = Semantics::ALL.to_vec(),
                Some(s) => semantics = vec![s.parse()?],
                None => return Err("--semantics needs a value".into()),
            },
            "--solvers" => {
                solvers = it.next().ok_or("--solvers needs a list")?.split(',').map(str::to_string).collect();
            }
            _ => positional.push(a.clone()),
        }
    }
    let [map, scen, ks] = positional.as_slice() else { return Err(usage.into()) };
    let map_text = std::fs::read_to_string(map).map_err(|e| format!("{map}: {e}"))?;
    let scen_text = std::fs::read_to_string(scen).map_err(|e| format!("{scen}: {e}"))?;
    let base = movingai::read_map(&map_text, map).map_err(|e| e.to_string())?;
    let ks: Vec<usize> =
        ks.split(',').map(|k| k.trim().parse().map_err(|_| format!("bad K '{k}'"))).collect::<Result<_, _>>()?;
    let map_name = std::path::Path::new(map).file_stem().and_then(|s| s.to_str()).unwrap_or(map);
    let config = CbsConfig { suboptimality: w, ..CbsConfig::default() };
    println!("map\tk\tsemantics\tsolver\tsolved\ttime_s\texpanded\tcost\tlower_bound\tcost/lb");
    for &k in &ks {
        let inst = movingai::with_scen(base.clone(), &scen_text, scen, Some(k)).map_err(|e| e.to_string())?;
        for &sem in &semantics {
            let opts = SolveOptions { semantics: sem, time_limit: Some(Duration::from_secs_f64(time_limit)), seed: 0 };
            for name in &solvers {
                let out = match name.as_str() {
                    "focal-cbs" => cbs::solve(&inst, &opts, &config),
                    "eecbs" => eecbs::solve(&inst, &opts, &config),
                    other => return Err(format!("unknown solver '{other}'")),
                };
                let (solved, cost, stats) = match &out {
                    SolveOutcome::Solved { plan, cost, stats } => {
                        let v = validate(&inst, plan, sem).map_err(|v| format!("{name}: invalid plan: {v}"))?;
                        if v.sum_of_costs != *cost {
                            return Err(format!("{name}: validator cost {} != {}", v.sum_of_costs, cost));
                        }
                        if *cost as f64 > w * stats.lower_bound as f64 {
                            return Err(format!("{name}: cost {cost} > {w} x lower bound {}", stats.lower_bound));
                        }
                        ("yes", Some(*cost), stats)
                    }
                    SolveOutcome::NoPlan { stats, .. } => ("no", None, stats),
                };
                let ratio = cost.map_or("-".to_string(), |c| format!("{:.3}", c as f64 / stats.lower_bound as f64));
                let cost = cost.map_or("-".to_string(), |c| c.to_string());
                println!(
                    "{map_name}\t{k}\t{sem}\t{name}\t{solved}\t{:.3}\t{}\t{cost}\t{}\t{ratio}",
                    stats.time_s, stats.expanded, stats.lower_bound
                );
            }
        }
    }
    Ok(())
}
