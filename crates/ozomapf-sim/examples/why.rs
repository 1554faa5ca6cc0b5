//! Why runs fail: `cargo run --release -p ozomapf-sim --example why -- MAP SEMANTICS SEED [RUN]`
//! on the `paper` preset (`PRESET` to change), the default noise (`NOISE=file.toml` another), the reflex program (`CONSTANT=v` a constant speed); prints every failed run's
//! outcome and, for the robot named, its speed readings (time, colour read, colour under the
//! sensor, how far behind the planned position it was) and its distance behind the planned
//! position every half second.
use ozomapf_core::formats::builtin::builtin;
use ozomapf_core::Semantics;
use ozomapf_program::{reflex, Color, SpeedTable};
use ozomapf_show::{compile, primitive::piece_at, Profile};
use ozomapf_sim::{simulate, NoiseConfig, Outcome, SimOptions};
use ozomapf_solve::{solve, SolveOptions, SolveOutcome};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("rotation", |s| s.as_str());
    let semantics: Semantics = args.get(2).map_or(Semantics::Standard, |s| s.parse().expect("semantics"));
    let seed: u64 = args.get(3).map_or(0, |s| s.parse().expect("seed"));
    let only: Option<u64> = args.get(4).map(|s| s.parse().expect("run"));
    let instance = builtin(name).expect("map");
    let SolveOutcome::Solved { plan, .. } = solve(&instance, &SolveOptions { semantics, ..Default::default() }) else {
        panic!("no plan")
    };
    let preset = std::env::var("PRESET").unwrap_or_else(|_| "paper".into());
    let show = compile(&instance, &plan, &Profile::preset(&preset).expect("preset")).expect("show");
    let flash = show.timeline.flash.as_ref().map(|_| Color::Red);
    let program = match std::env::var("CONSTANT") {
        Ok(v) => ozomapf_program::constant_speed(v.parse().unwrap_or(Profile::default().speed_mm_s()), flash),
        Err(_) => reflex(&SpeedTable::default(), flash),
    };
    let noise = std::env::var("NOISE").map_or_else(
        |_| NoiseConfig::default_noise(),
        |p| NoiseConfig::from_toml(&std::fs::read_to_string(&p).expect("read"), &p).expect("noise"),
    );
    let runs: Vec<u64> = only.map_or_else(|| (0..32).collect(), |r| vec![r]);
    for run in runs {
        let opts = SimOptions { seed, run_index: run, record_trace: true, ..SimOptions::default() };
        let r = simulate(&show, &program, &noise, &opts);
        let Outcome::Failure { class, robot, t_s, detail, .. } = &r.outcome else { continue };
        println!("run {run}: {class:?} robot {robot} at {t_s:.2} s: {detail}");
        let a = &show.agents[*robot];
        let tr = r.trace.as_ref().expect("trace");
        let mut s_prev = 0.0f64;
        let mut speed_prev = -1.0;
        for smp in &tr.robots[*robot].samples {
            let t = smp.t_s;
            let ends = a.keyframes.at(t.max(0.0).min(show.timeline.t_end_s));
            // Nearest path point near where it was.
            let p = [smp.x_mm, smp.y_mm];
            let mut best = (s_prev, f64::INFINITY);
            let mut s = (s_prev - 20.0).max(0.0);
            while s < s_prev + 40.0 {
                if let Some(q) = piece_at(&a.path, s) {
                    let x = q.point_at(s);
                    let d = ((x[0] - p[0]).powi(2) + (x[1] - p[1]).powi(2)).sqrt();
                    if d < best.1 {
                        best = (s, d);
                    }
                }
                s += 0.5;
            }
            s_prev = best.0;
            let lag = ends.p - best.0;
            let band = if best.0 + 6.0 > ends.head {
                "ahead"
            } else if best.0 + 6.0 > ends.blue_black {
                "blue"
            } else if best.0 + 6.0 > ends.black_red {
                "black"
            } else if best.0 + 6.0 > ends.tail {
                "red"
            } else {
                "behind"
            };
            let changed = (smp.line_speed_mm_s - speed_prev).abs() > 1e-9;
            speed_prev = smp.line_speed_mm_s;
            let tick = ((t * 20.0).round() as i64) % 10 == 0;
            if changed || tick || smp.action == "turn" || smp.action == "uturn" {
                println!(
                    "  t {t:6.2} s {:6.1} lag {lag:6.1} off {:4.1} head {:6.1} tail {:6.1} band {band:6} speed {:4.1}{} {} {} {}",
                    best.0, best.1, ends.head - best.0, best.0 - ends.tail, smp.line_speed_mm_s, if changed { "*" } else { " " }, smp.color, smp.line, smp.action
                );
            }
        }
    }
}
