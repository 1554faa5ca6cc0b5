//! Benchmark `--solver lacam` on the MovingAI `*-even-1.scen` scenarios at their full agent
//! count (not run in CI), optionally with lacam3 (Okumura's reference implementation, built
//! outside this repository) beside it in the same run.
//!
//! `cargo run --release -p ozomapf-solve --example bench_lacam -- [--dir DIR] [--time-limit S]
//!  [--semantics standard|m2u] [--seed N] [--lacam3 PATH/TO/main] [--first-only] [MAP_NAME ...]`
//!
//! The column `cpu_s` is the CPU time (user and system, from `/proc/self/stat`; NaN elsewhere
//! than Linux) the solve took, the measure that holds on a loaded machine where wall-clock times
//! (`first_s`) stretch.
//!
//! `--first-only` stops at the first plan (`LacamConfig::anytime` off), so that the process's
//! CPU time (`/usr/bin/time`) measures the way to it on a loaded machine.
//!
//! One row per map: agents, time to the first plan, its sum of costs, the sum of costs at the
//! time limit, the lower bound (sum of distances); with `--lacam3`, lacam3's first-plan time
//! (its `comp_time_initial_solution`) and final sum of costs. Every plan, ours and lacam3's, is
//! checked and costed by the core validator (lacam3's in standard semantics).

use ozomapf_core::formats::{lacam, movingai};
use ozomapf_core::{validate, Instance, Semantics};
use ozomapf_solve::lacam::{solve, LacamConfig};
use ozomapf_solve::{SolveOptions, SolveOutcome};
use std::time::Duration;

const MAPS: [&str; 10] = [
    "empty-8-8",
    "empty-16-16",
    "empty-32-32",
    "random-32-32-10",
    "random-32-32-20",
    "room-32-32-4",
    "maze-32-32-2",
    "den312d",
    "warehouse-10-20-10-2-1",
    "lak303d",
];

fn main() {
    if let Err(e) = run() {
        eprintln!("bench_lacam: {e}");
        std::process::exit(2);
    }
}

fn load(dir: &str, name: &str) -> Result<(Instance, String, String), String> {
    let map_path = format!("{dir}/maps/{name}.map");
    let scen_path = format!("{dir}/scen-even/{name}-even-1.scen");
    let read = |p: &str| std::fs::read_to_string(p).map_err(|e| format!("{p}: {e}"));
    let map = movingai::read_map(&read(&map_path)?, &map_path).map_err(|e| e.to_string())?;
    let inst = movingai::with_scen(map, &read(&scen_path)?, &scen_path, None).map_err(|e| e.to_string())?;
    Ok((inst, map_path, scen_path))
}

/// lacam3's (first-plan ms, validated sum of costs) on the instance.
fn run_lacam3(bin: &str, inst: &Instance, map: &str, scen: &str, limit_s: f64) -> Result<(f64, u64), String> {
    let out = std::env::temp_dir().join(format!("bench_lacam3_{}.txt", std::process::id()));
    let status = std::process::Command::new(bin)
        .args(["-m", map, "-i", scen, "-N", &inst.agents.len().to_string(), "-t", &format!("{limit_s}")])
        .args(["-v", "0", "-o"])
        .arg(&out)
        .stdout(std::process::Stdio::null())
        .status()
        .map_err(|e| format!("{bin}: {e}"))?;
    if !status.success() {
        return Err(format!("{bin} failed: {status}"));
    }
    let text = std::fs::read_to_string(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let _ = std::fs::remove_file(&out);
    let first_ms = text
        .lines()
        .find_map(|l| l.strip_prefix("comp_time_initial_solution="))
        .and_then(|v| v.trim().parse::<f64>().ok())
        .unwrap_or(f64::NAN);
    let plan = lacam::read(&text, "lacam3 output").map_err(|e| e.to_string())?;
    let costs = validate(inst, &plan, Semantics::Standard).map_err(|v| format!("lacam3's plan: {v}"))?;
    Ok((first_ms / 1000.0, costs.sum_of_costs))
}

/// The process's CPU time so far (user + system), seconds; NaN when `/proc/self/stat` cannot
/// be read.
fn cpu_s() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else { return f64::NAN };
    // Fields after the command name (which is in parentheses): utime and stime are the 12th
    // and 13th, in clock ticks (100 a second on Linux).
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<f64> = rest.split_whitespace().skip(11).take(2).filter_map(|x| x.parse().ok()).collect();
    if f.len() == 2 {
        (f[0] + f[1]) / 100.0
    } else {
        f64::NAN
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut dir = "/work/shared/benchmarks/movingai".to_string();
    let mut limit_s = 10.0f64;
    let mut semantics = Semantics::Standard;
    let mut seed = 0u64;
    let mut lacam3: Option<String> = None;
    let mut names: Vec<String> = Vec::new();
    let mut config = LacamConfig::default();
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        let mut val = |what: &str| it.next().ok_or(format!("{a} needs {what}"));
        match a.as_str() {
            "--dir" => dir = val("a directory")?,
            "--time-limit" => limit_s = val("seconds")?.parse().map_err(|_| "bad --time-limit")?,
            "--semantics" => semantics = val("standard or m2u")?.parse()?,
            "--seed" => seed = val("a number")?.parse().map_err(|_| "bad --seed")?,
            "--lacam3" => lacam3 = Some(val("a path")?),
            "--first-only" => config.anytime = false,
            s if s.starts_with("--") => return Err(format!("unknown option {s}")),
            _ => names.push(a),
        }
    }
    if names.is_empty() {
        names = MAPS.iter().map(|s| s.to_string()).collect();
    }
    println!(
        "{:24} {:>6} {:>9} {:>9} {:>9} {:>9} {:>7} {:>9} {:>9}",
        "map", "agents", "first_s", "first_soc", "soc", "lb", "cpu_s", "l3_first", "l3_soc"
    );
    for name in &names {
        let (inst, map, scen) = load(&dir, name)?;
        let opts = SolveOptions { semantics, time_limit: Some(Duration::from_secs_f64(limit_s)), seed };
        let cpu_before = cpu_s();
        let outcome = solve(&inst, &opts, &config);
        let cpu = cpu_s() - cpu_before;
        let (first_s, first_soc, soc, lb) = match outcome {
            SolveOutcome::Solved { plan, stats, .. } => {
                let costs = validate(&inst, &plan, semantics).map_err(|v| format!("{name}: invalid plan: {v}"))?;
                let s = &plan.solver.as_ref().expect("solver info").stats;
                let num = |k: &str| s.get(k).and_then(|v| v.as_f64()).unwrap_or(f64::NAN);
                if std::env::var_os("BENCH_LACAM_STATS").is_some() {
                    eprintln!("{name}: {}", serde_json::Value::Object(s.clone()));
                }
                (num("first_plan_s"), num("first_cost"), costs.sum_of_costs as f64, stats.lower_bound)
            }
            SolveOutcome::NoPlan { stats, .. } => (f64::NAN, f64::NAN, f64::NAN, stats.lower_bound),
        };
        let (l3_first, l3_soc) = match &lacam3 {
            Some(bin) if semantics == Semantics::Standard => match run_lacam3(bin, &inst, &map, &scen, limit_s) {
                Ok((f, s)) => (format!("{f:.3}"), s.to_string()),
                Err(e) => {
                    eprintln!("{name}: {e}");
                    ("-".into(), "-".into())
                }
            },
            _ => ("-".into(), "-".into()),
        };
        println!(
            "{:24} {:>6} {:>9.3} {:>9} {:>9} {:>9} {:>7.2} {:>9} {:>9}",
            name,
            inst.agents.len(),
            first_s,
            first_soc,
            soc,
            lb,
            cpu,
            l3_first,
            l3_soc
        );
    }
    Ok(())
}
