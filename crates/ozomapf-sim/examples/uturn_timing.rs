//! When the robots read their U-turn codes on the paper's seven plans (default display, default
//! noise with the U-turn noise off): the delay from the code's first showing to the start of the
//! turn, and from there until the robot's colour sensor has left the code's disc. What
//! `uturn.repeat_after_s` and `uturn.repeat_gap_s` were chosen from (docs/show.md):
//! `cargo run --release -p ozomapf-sim --example uturn_timing`.

use ozomapf_core::formats::builtin::builtin;
use ozomapf_core::Semantics;
use ozomapf_program::{reflex, Color, SpeedTable};
use ozomapf_show::{compile, Profile};
use ozomapf_sim::{simulate, NoiseConfig, SimOptions};
use ozomapf_solve::{solve, SolveOptions, SolveOutcome};

const RUNS: u64 = 64;
/// The colour sensor's distance ahead of the centre (the twin's default).
const COLOR_FORWARD_MM: f64 = 6.0;

fn quantiles(mut v: Vec<f64>) -> String {
    if v.is_empty() {
        return "none".into();
    }
    v.sort_by(f64::total_cmp);
    let q = |f: f64| v[((v.len() - 1) as f64 * f).round() as usize];
    format!(
        "n {} min {:.2} 10% {:.2} median {:.2} 90% {:.2} max {:.2}",
        v.len(),
        q(0.0),
        q(0.1),
        q(0.5),
        q(0.9),
        q(1.0)
    )
}

fn main() {
    let mut noise = NoiseConfig::default_noise();
    noise.uturn.enabled = false;
    let program = reflex(&SpeedTable::default(), Some(Color::Red));
    let (mut to_turn, mut to_leave, mut to_tail) = (Vec::new(), Vec::new(), Vec::new());
    for name in ["snake", "rotation", "swap", "ordering"] {
        for semantics in Semantics::ALL {
            let instance = builtin(name).expect("map");
            let SolveOutcome::Solved { plan, .. } =
                solve(&instance, &SolveOptions { semantics, time_limit: None, seed: 0 })
            else {
                panic!("no plan")
            };
            let show = compile(&instance, &plan, &Profile::default()).expect("show");
            for run in 0..RUNS {
                let opts =
                    SimOptions { seed: 7, run_index: run, record_trace: true, trace_dt_s: 0.01, ..Default::default() };
                let r = simulate(&show, &program, &noise, &opts);
                let trace = r.trace.expect("trace");
                for (agent, rt) in show.agents.iter().zip(&trace.robots) {
                    for code in &agent.uturns {
                        let Some(i) = rt.samples.iter().position(|s| s.t_s >= code.from_s && s.action == "uturn")
                        else {
                            continue;
                        };
                        let start = &rt.samples[i];
                        to_turn.push(start.t_s - code.from_s);
                        to_tail.push(code.until_s - start.t_s);
                        let off = rt.samples[i..].iter().find(|s| {
                            let h = s.heading_deg.to_radians();
                            let c = [s.x_mm + COLOR_FORWARD_MM * h.cos(), s.y_mm + COLOR_FORWARD_MM * h.sin()];
                            s.action != "uturn" && (c[0] - code.at[0]).hypot(c[1] - code.at[1]) > code.radius_mm
                        });
                        if let Some(s) = off {
                            to_leave.push(s.t_s - start.t_s);
                        }
                    }
                }
            }
        }
    }
    println!("first showing to the turn, s:          {}", quantiles(to_turn));
    println!("turn to the colour sensor off the disc, s: {}", quantiles(to_leave));
    println!("turn to the end of the showing (tail), s:  {}", quantiles(to_tail));
}
