//! Pseudo-corridor reasoning (head-on meetings outside corridors, `pseudo_corridor.rs`): it fires
//! (the statistics count its splits) and CBS with it finds the brute-force optimum, in both
//! semantics, on open grids where agents cross each other head-on; every plan through the core
//! validator (`check_solved`). Searches are cut by a node budget, never by the wall clock.

mod common;

use common::{check_solved, Rng};
use ozomapf_core::{Agent, Cell, Grid, Instance, Semantics};
use ozomapf_solve::brute_force::{optimal_cost, BruteForce};
use ozomapf_solve::{solve_with, CbsConfig, SolveOptions};

const MAX_STATES: usize = 60_000;
/// A budget no instance here needs: a search that would not end fails instead of hanging.
const SAFETY_BUDGET: u64 = 100_000;

/// An open `w x h` grid (maybe a blocked tile) with `k` agents, each starting on the left or right
/// edge and going to the opposite edge of a row near its own: pairs of agents meet head-on.
fn head_on_instance(rng: &mut Rng, w: u32, h: u32, k: usize) -> Instance {
    let mut grid = Grid::open(w, h);
    if rng.chance(50) {
        grid.set_blocked(Cell::new(rng.range(1, w as u64 - 2) as i32, rng.range(0, h as u64 - 1) as i32), true);
    }
    let mut rows: Vec<i32> = (0..h as i32).collect();
    rng.shuffle(&mut rows);
    let right = w as i32 - 1;
    let mut agents = Vec::new();
    let (mut used_starts, mut used_goals) = (Vec::new(), Vec::new());
    for i in 0..k {
        let y = rows[i % rows.len()];
        let dy = rng.range(0, 1) as i32;
        let y2 = (y + dy).min(h as i32 - 1);
        let (start, goal) =
            if i % 2 == 0 { (Cell::new(0, y), Cell::new(right, y2)) } else { (Cell::new(right, y), Cell::new(0, y2)) };
        if used_starts.contains(&start) || used_goals.contains(&goal) || !grid.is_free(start) || !grid.is_free(goal) {
            continue;
        }
        used_starts.push(start);
        used_goals.push(goal);
        agents.push(Agent { name: Instance::default_agent_name(agents.len()), start, goal });
    }
    Instance { title: "head-on".into(), grid, agents }
}

/// Random head-on instances: with pseudo-corridors and without, the brute-force optimum; the
/// reasoning fires in both semantics and never without its switch.
#[test]
fn pseudo_corridor_reasoning_fires_and_stays_optimal() {
    for semantics in Semantics::ALL {
        let mut rng = Rng::new(23);
        let (mut checked, mut splits) = (0, 0);
        while checked < 40 {
            let (w, h) = (rng.range(4, 7) as u32, rng.range(2, 4) as u32);
            let k = rng.range(2, 3) as usize;
            let inst = head_on_instance(&mut rng, w, h, k);
            if inst.agents.len() < 2 {
                continue;
            }
            let BruteForce::Optimal(c) = optimal_cost(&inst, semantics, MAX_STATES) else { continue };
            let opts = SolveOptions { semantics, time_limit: None, seed: 0 };
            let full = CbsConfig { node_limit: Some(SAFETY_BUDGET), ..CbsConfig::default() };
            let off = CbsConfig { pseudo_corridors: false, ..full };
            for config in [full, off] {
                let (cost, stats) = check_solved(&inst, semantics, &solve_with(&inst, &opts, &config));
                assert_eq!(cost, c, "CBS {config:?}: {cost} != brute force {c} on {inst:?} under {semantics}");
                assert!(config.pseudo_corridors || stats.pseudo_corridor_splits == 0);
                splits += stats.pseudo_corridor_splits;
            }
            checked += 1;
        }
        eprintln!("{semantics}: {splits} pseudo-corridor splits over {checked} instances");
        assert!(splits > 0, "pseudo-corridor reasoning never fired under {semantics}");
    }
}

/// Two agents swapping ends of one row of an open 7 x 3 grid (their only shortest paths are the
/// row, so they meet head-on at its middle): a pseudo-corridor split, no more expansions than
/// without it, the brute-force optimum in both semantics.
#[test]
fn pseudo_corridor_known_case() {
    let agent = |i: usize, s: (i32, i32), g: (i32, i32)| Agent {
        name: Instance::default_agent_name(i),
        start: Cell::new(s.0, s.1),
        goal: Cell::new(g.0, g.1),
    };
    let inst = Instance {
        title: "swap a row".into(),
        grid: Grid::open(7, 3),
        agents: vec![agent(0, (0, 1), (6, 1)), agent(1, (6, 1), (0, 1))],
    };
    for semantics in Semantics::ALL {
        let BruteForce::Optimal(c) = optimal_cost(&inst, semantics, 100_000) else { panic!("feasible") };
        let opts = SolveOptions { semantics, ..SolveOptions::default() };
        let (cost, stats) = check_solved(&inst, semantics, &solve_with(&inst, &opts, &CbsConfig::default()));
        assert_eq!(cost, c);
        let off = CbsConfig { pseudo_corridors: false, ..CbsConfig::default() };
        let (off_cost, off_stats) = check_solved(&inst, semantics, &solve_with(&inst, &opts, &off));
        assert_eq!(off_cost, c);
        eprintln!("{semantics}: cost {c}, {stats:?} / without pseudo-corridors {off_stats:?}");
        assert!(stats.pseudo_corridor_splits > 0, "no pseudo-corridor split under {semantics}");
        assert!(stats.expanded <= off_stats.expanded, "more expansions with the reasoning under {semantics}");
    }
}
