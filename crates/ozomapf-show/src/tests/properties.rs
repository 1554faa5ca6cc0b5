//! Properties over random paths and profiles: compiling and sampling never panic, and the
//! definitions hold at every time.

use super::support::*;
use crate::geometry::VisitShape;
use crate::{compile, compile_with, sample, CompileOptions, Profile, Show, WaitTurn};
use ozomapf_core::{Cell, Dir, Plan};
use proptest::prelude::*;

/// A random walk on a 5 x 5 grid: each step a direction (0-3) or a wait (4+).
fn walk(start: (i32, i32), moves: &[u8]) -> Vec<Cell> {
    let mut c = Cell::new(start.0, start.1);
    let mut out = vec![c];
    for &m in moves {
        if let Some(&d) = Dir::ALL.get(m as usize) {
            let n = c.step(d);
            if (0..5).contains(&n.x) && (0..5).contains(&n.y) {
                c = n;
            }
        }
        out.push(c);
    }
    out
}

fn profile(stop_lead_mm: f64, corner: bool, per_tile: u32, trail_s: f64) -> Profile {
    let mut p = Profile::default();
    p.path.stop_lead_mm = stop_lead_mm;
    p.path.wait_turn = if corner { WaitTurn::Corner } else { WaitTurn::Arc };
    p.bars.per_tile = per_tile;
    p.timing.trail_s = trail_s;
    p
}

fn check_invariants(show: &Show, paths: &[Vec<Cell>], profile: &Profile) {
    for k in -40..=(show.timeline.t_end_s / 0.05) as i64 + 10 {
        let f = sample(show, k as f64 * 0.05);
        for (a, fa) in show.agents.iter().zip(&f.agents) {
            let Some(e) = fa.ends else { continue };
            assert!(e.tail <= e.black_red + 1e-9 && e.black_red <= e.blue_black + 1e-9);
            assert!(e.blue_black <= e.p + 1e-9 && e.p <= e.head + 1e-9);
            assert!(e.tail >= a.s_min_mm - 1e-9 && e.head <= a.s_max_mm + 1e-9);
            assert!(fa.pieces.windows(2).all(|w| w[0].order < w[1].order));
        }
    }
    for (a, cells) in show.agents.iter().zip(paths) {
        // At step k the planned position is on the centre of the plan's tile: the tile centre, or on
        // a tile drawn as an arc the arc's midpoint, 26 * (sqrt 2 - 1) mm from it.
        let g = crate::geometry::build(cells, profile).unwrap();
        let on_arc = |c: Cell| g.visits.iter().zip(&g.shapes).any(|(v, s)| v.cell == c && *s == VisitShape::Arc);
        for (k, c) in cells.iter().enumerate() {
            let f = sample(show, k as f64 * 1.62);
            let fa = f.agents.iter().find(|x| x.name == a.name).unwrap();
            let m = crate::geometry::centre(*c, 52.0);
            let d = (fa.p[0] - m[0]).hypot(fa.p[1] - m[1]);
            let want = if on_arc(*c) && d > 1e-6 { 26.0 * (2f64.sqrt() - 1.0) } else { 0.0 };
            assert!(close(d, want), "{} at step {k}: {:?}", a.name, fa.p);
        }
        for b in &a.bars {
            // On the path, across it.
            let piece = a.path.iter().find(|p| p.s0() <= b.s_mm && b.s_mm <= p.s1()).unwrap();
            assert!(close_pt(piece.point_at(b.s_mm), b.at));
            let turn = match *piece {
                crate::Primitive::Arc { radius_mm, sweep_deg, .. } => {
                    -(crate::segment::ARC_BAR_ROW_MM / radius_mm).to_degrees() * sweep_deg.signum()
                }
                _ => 0.0,
            };
            let want = crate::primitive::normalize_deg(piece.heading_deg_at(b.s_mm) + 90.0 + turn);
            assert!(close(crate::primitive::normalize_deg(want - b.angle_deg), 0.0), "{want} vs {}", b.angle_deg);
        }
        // With three bars a tile no stretch goes unread (the U-turn tight cases aside, which
        // random walks may have: a stretch across two U-turns).
        let bars = &profile.bars;
        if show.tight_uturns.is_empty() && bars.per_tile == 3 && bars.clear_mm <= 15.0 {
            assert!(show.unread_stretches.is_empty(), "{:?}", show.unread_stretches);
        }
        for w in a.path.windows(2) {
            assert!(close(w[0].s1(), w[1].s0()));
            assert!(close_pt(w[0].point_at(w[0].s1()), w[1].point_at(w[1].s0())));
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn one_agent_random_walks(
        start in (0i32..5, 0i32..5),
        moves in proptest::collection::vec(0u8..7, 0..24),
        stop_lead in 0.0f64..26.0,
        corner: bool,
        per_tile in 0u32..4,
        trail in 0.2f64..4.0,
    ) {
        let path = walk(start, &moves);
        let inst = instance(5, 5, std::slice::from_ref(&path));
        let profile = profile(stop_lead, corner, per_tile, trail);
        let show = compile(&inst, &Plan::from_cells(vec![path.clone()]), &profile).unwrap();
        check_invariants(&show, &[path], &profile);
        prop_assert_eq!(Show::from_json(&show.to_json(), "s").unwrap(), show);
    }

    #[test]
    fn invalid_pairs_compile_with_allow_invalid(
        a in proptest::collection::vec(0u8..6, 0..16),
        b in proptest::collection::vec(0u8..6, 0..16),
    ) {
        let paths = vec![walk((0, 0), &a), walk((4, 4), &b)];
        let mut inst = instance(5, 5, &paths);
        if inst.agents[0].goal == inst.agents[1].goal {
            inst.agents[1].goal = Cell::new(if inst.agents[0].goal.x == 0 { 1 } else { 0 }, 0);
        }
        let opts = CompileOptions { allow_invalid: true };
        let show = compile_with(&inst, &Plan::from_cells(paths.clone()), &Profile::default(), opts).unwrap();
        check_invariants(&show, &paths, &Profile::default());
    }
}
