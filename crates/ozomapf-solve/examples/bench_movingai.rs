//! Benchmark CBS on MovingAI instances (not run in CI).
//!
//! `cargo run --release -p ozomapf-solve --example bench_movingai -- MAP SCEN K1,K2,.. \
//!  [--time-limit S] [--semantics standard|m2u|both] [--heuristic zero|cg|wdg] [--no-targets] \
//!  [--no-rectangles] [--no-corridors] [--no-pseudo-corridors] [--no-shared-targets] [--suboptimality W] [--repeat N]`
//!
//! One row per instance (the first K agents of the scenario): map, k, semantics, solved,
//! time_s, high-level expanded/generated, low-level expanded, cost, lower bound, the root's lower
//! bound (its f), rectangle, corridor and pseudo-corridor splits. With `--repeat N` each instance is solved N times in this process (for
//! profiling the start-up cost with `perf`): the row is the first, cold, solve (as `ozomapf bench`
//! sees it, in a fresh process) and stderr gets the median of the warm ones. Every plan is
//! checked with the core validator. The MovingAI readers here are minimal on purpose (the
//! formats module of ozomapf-core is the real one).

use ozomapf_core::{validate, Agent, Cell, Grid, Instance, Semantics};
use ozomapf_solve::{solve_with, CbsConfig, Heuristic, SolveOptions, SolveOutcome};

use std::time::Duration;

fn read_map(path: &str) -> Result<Grid, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let mut lines = text.lines();
    let (mut w, mut h) = (0u32, 0u32);
    for line in lines.by_ref() {
        let mut f = line.split_whitespace();
        match (f.next(), f.next()) {
            (Some("height"), Some(v)) => h = v.parse().map_err(|_| format!("{path}: bad height"))?,
            (Some("width"), Some(v)) => w = v.parse().map_err(|_| format!("{path}: bad width"))?,
            (Some("map"), None) => break,
            _ => {}
        }
    }
    let mut grid = Grid::open(w, h);
    for (y, row) in lines.take(h as usize).enumerate() {
        for (x, ch) in row.chars().take(w as usize).enumerate() {
            if !matches!(ch, '.' | 'G' | 'S') {
                grid.set_blocked(Cell::new(x as i32, y as i32), true);
            }
        }
    }
    Ok(grid)
}

fn read_scen(path: &str) -> Result<Vec<(Cell, Cell)>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let mut out = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with("version") && !l.trim().is_empty()) {
        let f: Vec<&str> = line.split('\t').collect();
        if f.len() < 8 {
            return Err(format!("{path}: short line '{line}'"));
        }
        let n = |i: usize| f[i].trim().parse::<i32>().map_err(|_| format!("{path}: bad number in '{line}'"));
        out.push((Cell::new(n(4)?, n(5)?), Cell::new(n(6)?, n(7)?)));
    }
    Ok(out)
}

fn main() {
    if let Err(e) = run() {
        eprintln!("bench_movingai: {e}");
        std::process::exit(2);
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: bench_movingai MAP SCEN K1,K2,.. [--time-limit S] [--semantics standard|m2u|both] \
                 [--heuristic zero|cg|wdg] [--no-targets] [--no-rectangles] [--no-corridors] [--no-pseudo-corridors] \
                 [--no-shared-targets] [--suboptimality W] [--repeat N]";
    let mut positional = Vec::new();
    let mut time_limit = 60.0f64;
    let mut semantics = vec![Semantics::Standard];
    let mut config = CbsConfig::default();
    let mut repeat = 1usize;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--time-limit" => {
                time_limit = it.next().and_then(|s| s.parse().ok()).ok_or("--time-limit needs seconds")?;
            }
            "--semantics" => match it.next().map(String::as_str) {
                Some("both") => semantics = Semantics::ALL.to_vec(),
                Some(s) => semantics = vec![s.parse()?],
                None => return Err("--semantics needs a value".into()),
            },
            "--repeat" => {
                repeat = it.next().and_then(|s| s.parse().ok()).filter(|&n| n >= 1).ok_or("--repeat needs N >= 1")?;
            }
            "--no-targets" => config.targets = false,
            "--no-rectangles" => config.rectangles = false,
            "--no-corridors" => config.corridors = false,
            "--no-pseudo-corridors" => config.pseudo_corridors = false,
            "--no-shared-targets" => config.shared_targets = false,
            "--suboptimality" => {
                config.suboptimality =
                    it.next().and_then(|s| s.parse().ok()).ok_or("--suboptimality needs a number >= 1")?;
            }
            "--heuristic" => {
                config.heuristic = match it.next().map(String::as_str) {
                    Some("zero") => Heuristic::Zero,
                    Some("cg") => Heuristic::Cg,
                    Some("wdg") => Heuristic::Wdg,
                    _ => return Err("--heuristic needs zero, cg or wdg".into()),
                }
            }
            _ => positional.push(a.clone()),
        }
    }
    let [map, scen, ks] = positional.as_slice() else { return Err(usage.into()) };
    let grid = read_map(map)?;
    let pairs = read_scen(scen)?;
    let ks: Vec<usize> =
        ks.split(',').map(|k| k.trim().parse().map_err(|_| format!("bad K '{k}'"))).collect::<Result<_, _>>()?;
    let map_name = std::path::Path::new(map).file_stem().and_then(|s| s.to_str()).unwrap_or(map);
    println!(
        "map\tk\tsemantics\tsolved\ttime_s\texpanded\tgenerated\tll_expanded\tcost\tlower_bound\troot_lb\trectangles\tcorridors\tpseudo_corridors"
    );
    for &k in &ks {
        if k > pairs.len() {
            return Err(format!("the scenario has only {} agents", pairs.len()));
        }
        let agents = pairs[..k]
            .iter()
            .enumerate()
            .map(|(i, &(start, goal))| Agent { name: Instance::default_agent_name(i), start, goal })
            .collect();
        let inst = Instance { title: format!("{map_name} k={k}"), grid: grid.clone(), agents };
        for &sem in &semantics {
            let opts = SolveOptions { semantics: sem, time_limit: Some(Duration::from_secs_f64(time_limit)), seed: 0 };
            let out = solve_with(&inst, &opts, &config);
            if repeat > 1 {
                let mut warm: Vec<f64> = (1..repeat)
                    .map(|_| {
                        let t = std::time::Instant::now();
                        solve_with(&inst, &opts, &config);
                        t.elapsed().as_secs_f64()
                    })
                    .collect();
                warm.sort_by(f64::total_cmp);
                eprintln!(
                    "{map_name} k={k} {sem}: warm median {:.6} s over {} solves",
                    warm[warm.len() / 2],
                    repeat - 1
                );
            }
            let (solved, cost, stats) = match &out {
                SolveOutcome::Solved { plan, cost, stats } => {
                    let v = validate(&inst, plan, sem).map_err(|v| format!("invalid plan: {v}"))?;
                    if v.sum_of_costs != *cost {
                        return Err(format!("validator cost {} != {}", v.sum_of_costs, cost));
                    }
                    ("yes", cost.to_string(), stats)
                }
                SolveOutcome::NoPlan { stats, .. } => ("no", "-".to_string(), stats),
            };
            println!(
                "{map_name}\t{k}\t{sem}\t{solved}\t{:.6}\t{}\t{}\t{}\t{cost}\t{}\t{}\t{}\t{}\t{}",
                stats.time_s,
                stats.expanded,
                stats.generated,
                stats.low_level_expanded,
                stats.lower_bound,
                stats.root_lower_bound,
                stats.rectangle_splits,
                stats.corridor_splits,
                stats.pseudo_corridor_splits
            );
        }
    }
    Ok(())
}
