//! The twin's benchmark (not run in CI):
//! `cargo run --release -p ozomapf-sim --example bench`.
//!
//! 1. Simulated seconds per wall second on one core, for 1 to 100 robots on parallel straight
//!    lines of an empty grid (synthetic), with the heap allocations per simulation step (a
//!    counting allocator: the inner loop should allocate nothing).
//! 2. Simulated robot-seconds per CPU-second on the paper's plans (the 7 plans of
//!    `ozomapf experiment`, 32 runs each, seed 0, default noise, one thread; target: at least
//!    5,000), with a fingerprint of the results. `PAPER_ONLY=1` runs only this part, `RUNS=n`
//!    changes the runs per plan, `DETAIL=1` prints every failure.

use ozomapf_core::formats::builtin::builtin;
use ozomapf_core::{Agent, Cell, Grid, Instance, Plan, Semantics};
use ozomapf_program::{reflex, Color, SpeedTable};
use ozomapf_show::{compile, Profile};
use ozomapf_sim::{run_many, simulate, NoiseConfig, SimOptions};
use ozomapf_solve::{solve, SolveOptions, SolveOutcome};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

struct Counting;
static ALLOCS: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// `n` agents, each on its own row, driving 9 tiles to the right.
fn parallel_lines(n: usize) -> (Instance, Plan) {
    let w = 10;
    let agents = (0..n)
        .map(|i| Agent { name: format!("a{}", i + 1), start: Cell::new(0, i as i32), goal: Cell::new(w - 1, i as i32) })
        .collect();
    let instance = Instance { title: format!("lines{n}"), grid: Grid::open(w as u32, n as u32), agents };
    let plan = Plan::from_cells((0..n).map(|i| (0..w).map(|x| Cell::new(x, i as i32)).collect()).collect());
    (instance, plan)
}

fn main() {
    let program = reflex(&SpeedTable::default(), Some(Color::Red));
    let noise = NoiseConfig::default_noise();
    if std::env::var("PAPER_ONLY").is_ok() {
        paper_plans(&program, &noise);
        return;
    }
    println!("1. one core, synthetic parallel lines (default noise)");
    println!(
        "{:>7} {:>9} {:>10} {:>12} {:>16} {:>14}",
        "robots", "sim_s", "wall_s", "sim_s/wall_s", "robot_s/wall_s", "allocs/step"
    );
    for n in [1, 5, 10, 25, 50, 100] {
        let (instance, plan) = parallel_lines(n);
        let show = compile(&instance, &plan, &Profile::default()).expect("show");
        let opts = SimOptions::default();
        let t = Instant::now();
        let r = simulate(&show, &program, &noise, &opts);
        let wall = t.elapsed().as_secs_f64();
        // Allocations per step: two runs that differ only in length (10 s more of settling).
        let mut longer = opts.clone();
        longer.judge.settle_s += 10.0;
        let a0 = ALLOCS.load(Ordering::Relaxed);
        simulate(&show, &program, &noise, &opts);
        let a1 = ALLOCS.load(Ordering::Relaxed);
        simulate(&show, &program, &noise, &longer);
        let a2 = ALLOCS.load(Ordering::Relaxed);
        let allocs = (a2 - a1) as f64 - (a1 - a0) as f64;
        let steps = 10.0 / opts.robot.dt_s;
        println!(
            "{n:>7} {:>9.2} {wall:>10.3} {:>12.1} {:>16.1} {:>14.3}  {:?}",
            r.sim_time_s,
            r.sim_time_s / wall,
            r.sim_time_s * n as f64 / wall,
            allocs / steps,
            r.outcome.class()
        );
    }

    paper_plans(&program, &noise);
}

/// The CPU time this process has used (user + system, from /proc/self/stat; 0 elsewhere).
fn cpu_s() -> f64 {
    let Ok(stat) = std::fs::read_to_string("/proc/self/stat") else { return 0.0 };
    // Fields after the command name (in parentheses), from the state on: utime and stime are
    // the 12th and 13th, in clock ticks (100 per second on Linux).
    let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|x| x.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

/// Part 2: the paper's plans as `ozomapf experiment` runs them (its four maps solved under both
/// semantics, a plan identical under both run once: 7 plans), 32 runs each with seed 0 and the
/// default noise, on one thread: simulated robot-seconds per CPU-second, and a fingerprint of
/// every outcome and final pose (the same fingerprint = the same results).
fn paper_plans(program: &ozomapf_program::Program, noise: &NoiseConfig) {
    let runs: u64 = std::env::var("RUNS").ok().and_then(|r| r.parse().ok()).unwrap_or(32);
    println!("\n2. the paper's plans, {runs} runs each, seed 0, default noise, one thread");
    let mut shows: Vec<(String, ozomapf_show::Show)> = Vec::new();
    let mut seen: Vec<Vec<ozomapf_core::AgentPath>> = Vec::new();
    for name in ["snake", "rotation", "swap", "ordering"] {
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
            shows.push((format!("{name}_{semantics}"), compile(&instance, &plan, &Profile::default()).expect("show")));
        }
    }
    let (cpu0, wall0) = (cpu_s(), Instant::now());
    let mut robot_s = 0.0;
    let mut fingerprint: u64 = 0xcbf2_9ce4_8422_2325;
    for (name, show) in &shows {
        let rs = run_many(show, program, noise, 0, runs, 1);
        robot_s += rs.iter().map(|r| r.sim_time_s * show.agents.len() as f64).sum::<f64>();
        for r in &rs {
            let text = format!("{:?}{:?}", r.outcome, r.final_poses);
            for b in text.bytes() {
                fingerprint = (fingerprint ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
            }
        }
        if std::env::var("DETAIL").is_ok() {
            for r in rs.iter().filter(|r| !r.outcome.is_success()) {
                println!("    run {}: {:?}", r.run_index, r.outcome);
            }
        }
        let ok = rs.iter().filter(|r| r.outcome.is_success()).count();
        let count = |c| rs.iter().filter(|r| r.outcome.class() == Some(c)).count();
        println!(
            "  {name:>18}: success {ok:>2}/{runs}, collision {}, incorrect detection {}, lost line {}",
            count(ozomapf_sim::FailureClass::Collision),
            count(ozomapf_sim::FailureClass::IncorrectDetection),
            count(ozomapf_sim::FailureClass::LostLine)
        );
    }
    let (cpu, wall) = (cpu_s() - cpu0, wall0.elapsed().as_secs_f64());
    let cpu = if cpu > 0.0 { cpu } else { wall };
    println!("  {robot_s:.0} simulated robot-seconds in {cpu:.2} CPU-s ({wall:.2} s wall)");
    println!("  {:.0} robot-seconds per CPU-second", robot_s / cpu);
    println!("  results fingerprint {fingerprint:016x}");
}
