//! Open against closed loop on the paper's 7 plans (not run in CI):
//! `cargo run --release -p ozomapf-sim --example closed_loop`. `RUNS=n` runs per plan (100),
//! `SPEED_X=k` multiplies the speed-noise strengths (bias and jitter sd), `CAMERA=ideal|FILE`,
//! `DETAIL=1` prints every closed-loop failure, `THREADS=n` (0: all cores), `NOISE=off` the twin
//! without noise; `TRACE_RUN=i AGENT=a` prints one closed-loop run's trace of one robot.

use ozomapf_core::formats::builtin::builtin;
use ozomapf_core::{Plan, Semantics};
use ozomapf_program::{reflex, Color, SpeedTable};
use ozomapf_show::{compile, Profile};
use ozomapf_sim::closed_loop::{run_many_closed_loop, CameraModel, ClosedLoopOptions};
use ozomapf_sim::{run_many_with, NoiseConfig, SimOptions};
use ozomapf_solve::{solve, SolveOptions, SolveOutcome};

fn env<T: std::str::FromStr>(key: &str, default: T) -> T {
    std::env::var(key).ok().and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn main() {
    let runs: u64 = env("RUNS", 100);
    let speed_x: f64 = env("SPEED_X", 1.0);
    let threads: usize = env("THREADS", 0);
    let mut noise =
        if std::env::var("NOISE").as_deref() == Ok("off") { NoiseConfig::off() } else { NoiseConfig::default_noise() };
    noise.speed.bias_sd *= speed_x;
    noise.speed.jitter_sd *= speed_x;
    let camera = match std::env::var("CAMERA").as_deref() {
        Ok("ideal") => CameraModel::ideal(),
        Ok(path) => CameraModel::from_toml(&std::fs::read_to_string(path).expect("camera file"), path).expect("camera"),
        Err(_) => CameraModel::default(),
    };
    let cl = ClosedLoopOptions { camera, ..Default::default() };
    let program = reflex(&SpeedTable::default(), Some(Color::Red));
    let opts = SimOptions::default();
    let mut seen = Vec::new();
    let (mut open_ok, mut closed_ok, mut total) = (0, 0, 0);
    println!("{runs} runs per plan, speed noise x{speed_x}; success open / closed loop, closed-loop mean duration");
    let only = std::env::var("ONLY").unwrap_or_default();
    for name in ["snake", "rotation", "swap", "ordering"] {
        if !only.is_empty() && only != name {
            continue;
        }
        for semantics in Semantics::ALL {
            let instance = builtin(name).expect("map");
            let SolveOutcome::Solved { plan, .. } = solve(&instance, &SolveOptions { semantics, ..Default::default() })
            else {
                panic!("no plan")
            };
            if seen.contains(&plan.paths) {
                continue;
            }
            seen.push(plan.paths.clone());
            let plan = Plan { semantics: Some(semantics), ..plan };
            let show = compile(&instance, &plan, &Profile::default()).expect("show");
            if let (Ok(run), Ok(agent)) = (std::env::var("TRACE_RUN"), std::env::var("AGENT")) {
                let (run, agent): (u64, usize) = (run.parse().expect("run"), agent.parse().expect("agent"));
                let o = SimOptions { run_index: run, record_trace: true, ..opts.clone() };
                let r = ozomapf_sim::closed_loop::simulate_closed_loop(&show, &program, &noise, &o, &cl);
                println!("{name}_{semantics} run {run}: {:?}", r.result.outcome);
                let map = &r.time_maps[agent];
                println!("time map {:?}", map.0);
                let a = &show.agents[agent];
                for s in r.result.trace.as_ref().expect("trace").robots[agent].samples.iter().step_by(5) {
                    let tau = ozomapf_sim::closed_loop::holds::apply(map, s.t_s);
                    let e = a.keyframes.at(tau.clamp(0.0, show.timeline.t_end_s));
                    println!(
                        "t {:6.2} tau {:6.2} ({:6.1},{:6.1}) h {:6.1} {:12} {} {:8} tail {:6.1} p {:6.1} head {:6.1}",
                        s.t_s, tau, s.x_mm, s.y_mm, s.heading_deg, s.action, s.line, s.color, e.tail, e.p, e.head
                    );
                }
                continue;
            }
            let open = run_many_with(&show, &program, &noise, &opts, runs, threads);
            let closed = run_many_closed_loop(&show, &program, &noise, &opts, &cl, runs, threads);
            let o = open.iter().filter(|r| r.outcome.is_success()).count();
            let c = closed.iter().filter(|r| r.result.outcome.is_success()).count();
            let dur = closed.iter().map(|r| r.result.sim_time_s).sum::<f64>() / runs as f64;
            println!("{name}_{semantics}: {o} / {c}   ({dur:.1} s, open {:.1} s)", open[0].sim_time_s);
            if std::env::var("DETAIL").is_ok() {
                for r in closed.iter().filter(|r| !r.result.outcome.is_success()) {
                    println!("    run {}: {:?} timed_out={}", r.result.run_index, r.result.outcome, r.timed_out);
                    for h in
                        r.last_holds.iter().filter(|h| h.held && h.reason != ozomapf_sim::closed_loop::HoldReason::End)
                    {
                        println!("      {h:?}");
                    }
                }
            }
            open_ok += o;
            closed_ok += c;
            total += runs as usize;
        }
    }
    println!("all: open {open_ok}/{total}, closed {closed_ok}/{total}");
}
