//! Reads one instance file and prints how long the read took: the resource benchmark of the
//! readers (every reader is linear in its input; issue "solver reach", item 5).
//!
//! ```sh
//! cargo run --release -p ozomapf-core --example read_instance -- FILE [--scen S.scen] [--repeat N]
//! ```
use ozomapf_core::formats::{read_file, read_instance, InstanceOptions};
use std::path::Path;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(path) = args.first() else {
        eprintln!("usage: read_instance FILE [--scen S.scen] [--repeat N]");
        std::process::exit(2);
    };
    let flag = |name: &str| args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).cloned();
    let repeat: usize = flag("--repeat").and_then(|s| s.parse().ok()).unwrap_or(5);
    let mut opts = InstanceOptions::default();
    if let Some(scen) = flag("--scen") {
        let text = read_file(Path::new(&scen)).unwrap_or_else(|e| fail(&e.to_string()));
        opts.scen = Some((text, scen));
    }
    let text = read_file(Path::new(path)).unwrap_or_else(|e| fail(&e.to_string()));
    let mut times_s = Vec::with_capacity(repeat);
    let mut agents = 0;
    for _ in 0..repeat.max(1) {
        let t0 = Instant::now();
        let instance = read_instance(&text, path, None, &opts).unwrap_or_else(|e| fail(&e.to_string()));
        times_s.push(t0.elapsed().as_secs_f64());
        agents = instance.agents.len();
    }
    times_s.sort_by(f64::total_cmp);
    let median_s = times_s[times_s.len() / 2];
    println!("{path}: {} bytes, {agents} agents, read in {median_s:.4} s (median of {})", text.len(), times_s.len());
}

fn fail(message: &str) -> ! {
    eprintln!("{message}");
    std::process::exit(2);
}
