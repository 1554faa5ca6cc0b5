//! Runs one show of a paper map and prints the outcome (a quick look while developing):
//! `cargo run --release -p ozomapf-sim --example run_one -- snake standard [noise.toml|default|off] [seed]`
//! (`RUN=i` the run index, `PRESET=manual` a display preset, `TRACE=file.json` writes the trace, `PLAN=1` prints the plan).

use ozomapf_core::formats::builtin::builtin;
use ozomapf_core::Semantics;
use ozomapf_program::{reflex, Color, SpeedTable};
use ozomapf_show::{compile, Profile};
use ozomapf_sim::{simulate, NoiseConfig, SimOptions};
use ozomapf_solve::{solve, SolveOptions, SolveOutcome};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("snake", |s| s.as_str());
    let semantics: Semantics = args.get(2).map_or(Semantics::Standard, |s| s.parse().expect("semantics"));
    let noise = match args.get(3) {
        Some(p) if p == "default" => NoiseConfig::default_noise(),
        Some(p) if p != "off" => NoiseConfig::from_toml(&std::fs::read_to_string(p).expect("read"), p).expect("noise"),
        _ => NoiseConfig::off(),
    };
    let seed = args.get(4).map_or(0, |s| s.parse().expect("seed"));
    let instance = builtin(name).expect("map");
    let SolveOutcome::Solved { plan, .. } = solve(&instance, &SolveOptions { semantics, ..Default::default() }) else {
        panic!("no plan")
    };
    if std::env::var("PLAN").is_ok() {
        for (i, p) in plan.padded().iter().enumerate() {
            println!("plan {i}: {}", p.iter().map(|c| format!("({},{})", c.x, c.y)).collect::<Vec<_>>().join(" "));
        }
    }
    let profile = std::env::var("PRESET").map_or_else(|_| Profile::default(), |p| Profile::preset(&p).expect("preset"));
    let show = compile(&instance, &plan, &profile).expect("show");
    let program = reflex(&SpeedTable::default(), show.timeline.flash.as_ref().map(|_| Color::Red));
    let run_index = std::env::var("RUN").ok().and_then(|r| r.parse().ok()).unwrap_or(0);
    let opts = SimOptions { seed, run_index, record_trace: std::env::var("TRACE").is_ok(), ..SimOptions::default() };
    let r = simulate(&show, &program, &noise, &opts);
    println!("{} {}: {:?}", name, semantics, r.outcome);
    println!("uturns {:?} intersections {:?} sim {:.2} s", r.uturns, r.intersections, r.sim_time_s);
    for (i, w) in r.watch.iter().enumerate() {
        println!(
            "  robot {i}: ahead of its segment {:.1} mm, behind {:.1} mm, recovered {}",
            w.ahead_mm, w.behind_mm, w.recovered
        );
    }
    for (i, (p, a)) in r.final_poses.iter().zip(&show.agents).enumerate() {
        let t = show.display.tile_mm;
        let g = [(a.goal.x as f64 + 0.5) * t, (a.goal.y as f64 + 0.5) * t];
        println!(
            "  robot {i}: ({:.1}, {:.1}) {:.0} deg, goal ({:.1}, {:.1}) d={:.1}",
            p.x_mm,
            p.y_mm,
            p.heading_deg,
            g[0],
            g[1],
            ((p.x_mm - g[0]).powi(2) + (p.y_mm - g[1]).powi(2)).sqrt()
        );
    }
    if let Some(tr) = &r.trace {
        if let Ok(path) = std::env::var("TRACE") {
            std::fs::write(&path, serde_json::to_string(tr).unwrap()).unwrap();
        }
    }
}
