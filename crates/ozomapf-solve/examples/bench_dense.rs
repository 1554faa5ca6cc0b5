//! Benchmark of the small dense family (issue 15, not run in CI): every instance in both
//! semantics through `--solver sat` (MDD-SAT) and CBS alone, one after the other in one process,
//! each with the same time limit; every plan checked and costed by the core validator, and where
//! both solve, their costs compared (both are optimal, so they must be equal).
//!
//! `cargo run --release -p ozomapf-solve --example bench_dense -- [--count 200] [--seed 1]
//!  [--time-limit 10] [--solvers sat,sat-bottom-up,cbs,auto] [--rows]` (`auto:N`: `auto` with CBS's
//!  budget before SAT set to N nodes)
//!
//! Prints a summary per solver and semantics (solved, median and largest time of the solved, and
//! the median over all instances with an unsolved one counted at the limit) and, with `--rows`,
//! one line per instance (title, free tiles, agents, semantics, time and cost per solver, or
//! `>=B` with the lower bound B proven when unsolved).
//! `ONLY=TEXT[,TEXT..]` keeps the instances whose title contains one of the TEXTs, `SEMANTICS=standard|m2u` one semantics.

use ozomapf_core::{validate, Instance, Semantics};
use ozomapf_solve::generate::dense::dense_instances;
use ozomapf_solve::sat::SatConfig;
use ozomapf_solve::{SolveOptions, SolveOutcome};
use std::time::{Duration, Instant};

fn main() {
    if let Err(e) = run() {
        eprintln!("bench_dense: {e}");
        std::process::exit(2);
    }
}

/// (seconds, validated cost or None when the solver gave no plan by the limit, the lower bound
/// proven).
type Run = (f64, Option<u64>, u64);

fn run_one(solver: &str, inst: &Instance, semantics: Semantics, limit: Duration) -> Result<Run, String> {
    let opts = SolveOptions { semantics, time_limit: Some(limit), seed: 0 };
    let started = Instant::now();
    let out = match solver {
        "sat" => ozomapf_solve::sat::solve(inst, &opts, &SatConfig::default()),
        "sat-bottom-up" => {
            ozomapf_solve::sat::solve(inst, &opts, &SatConfig { core_guided: false, ..SatConfig::default() })
        }
        "cbs" => ozomapf_solve::solve(inst, &opts),
        "auto" => ozomapf_solve::auto::solve(inst, &opts, &ozomapf_solve::CbsConfig::default()),
        other => match other.strip_prefix("auto:").and_then(|n| n.parse().ok()) {
            Some(nodes) => {
                ozomapf_solve::auto::solve_with_budget(inst, &opts, &ozomapf_solve::CbsConfig::default(), nodes)
            }
            None => {
                return Err(format!("unknown solver '{other}' (expected sat, sat-bottom-up, cbs, auto or auto:NODES)"))
            }
        },
    };
    let t = started.elapsed().as_secs_f64();
    match out {
        SolveOutcome::Solved { plan, cost, .. } => {
            let costs = validate(inst, &plan, semantics)
                .map_err(|v| format!("{solver} plan of {} ({semantics}) invalid: {v}", inst.title))?;
            if costs.sum_of_costs != cost {
                return Err(format!("{solver} on {}: stated {cost}, validator {}", inst.title, costs.sum_of_costs));
            }
            Ok((t, Some(cost), cost))
        }
        SolveOutcome::NoPlan { stats, .. } => Ok((t, None, stats.lower_bound)),
    }
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

fn run() -> Result<(), String> {
    let (mut count, mut seed, mut limit_s, mut rows) = (200u64, 1u64, 10.0f64, false);
    let mut solvers = vec!["sat".to_string(), "cbs".to_string()];
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = || args.next().ok_or_else(|| format!("{a} needs a value"));
        match a.as_str() {
            "--count" => count = value()?.parse().map_err(|_| "--count needs a number")?,
            "--seed" => seed = value()?.parse().map_err(|_| "--seed needs a number")?,
            "--time-limit" => limit_s = value()?.parse().map_err(|_| "--time-limit needs seconds")?,
            "--solvers" => solvers = value()?.split(',').map(str::to_string).collect(),
            "--rows" => rows = true,
            other => return Err(format!("unknown argument '{other}'")),
        }
    }
    let limit = Duration::from_secs_f64(limit_s);
    let mut family = dense_instances(seed, count);
    if let Ok(only) = std::env::var("ONLY") {
        let wanted: Vec<&str> = only.split(',').collect();
        family.retain(|i| wanted.iter().any(|w| i.title.contains(w)));
    }
    let only_semantics = std::env::var("SEMANTICS").ok();
    for semantics in Semantics::ALL {
        if only_semantics.as_ref().is_some_and(|s| *s != semantics.to_string()) {
            continue;
        }
        let mut times: Vec<Vec<f64>> = vec![Vec::new(); solvers.len()];
        let mut all: Vec<Vec<f64>> = vec![Vec::new(); solvers.len()];
        let mut mismatches = 0;
        for inst in &family {
            let mut line =
                format!("{:28} {:>4} {:>3} {:8}", inst.title, inst.grid.num_free(), inst.agents.len(), semantics);
            let mut costs = Vec::new();
            for (s, solver) in solvers.iter().enumerate() {
                let (t, cost, bound) = run_one(solver, inst, semantics, limit)?;
                if let Some(c) = cost {
                    times[s].push(t);
                    costs.push(c);
                }
                all[s].push(if cost.is_some() { t } else { limit_s });
                let c = cost.map_or(format!(">={bound}"), |c| c.to_string());
                line += &format!(" {solver} {t:8.4} {c:>5}");
            }
            if costs.windows(2).any(|w| w[0] != w[1]) {
                mismatches += 1;
                line += " COST MISMATCH";
            }
            if rows {
                println!("{line}");
            }
        }
        for (s, solver) in solvers.iter().enumerate() {
            let solved = times[s].len();
            let largest = times[s].iter().copied().fold(0.0, f64::max);
            println!(
                "| {semantics} | {solver} | {solved} / {} | {:.4} | {largest:.3} | {:.4} |",
                family.len(),
                median(&mut times[s]),
                median(&mut all[s]),
            );
        }
        if mismatches > 0 {
            return Err(format!("{mismatches} instances with different optimal costs ({semantics})"));
        }
    }
    Ok(())
}
