//! Artificial intersections: positions fixed on the path, on arcs too, never near a sharp corner
//! or a U-turn, at most 3 per tile; the stretches without one.

use super::support::*;
use crate::{sample, Profile};

#[test]
fn bars_sit_at_fixed_tile_positions_on_straight_tiles() {
    let s = show(6, 1, &[&[(0, 0), (1, 0), (2, 0), (3, 0), (4, 0), (5, 0)]]);
    let bars: Vec<f64> = s.agents[0].bars.iter().map(|b| b.s_mm).collect();
    let third = 52.0 / 3.0;
    // Start tile: the lead-in is its first half. Then 3 per tile at 1/6, 1/2, 5/6 of the tile.
    let mut want = vec![-26.0 + third / 2.0, 0.0, third];
    for k in 1..5 {
        let entry = 26.0 + (k - 1) as f64 * 52.0;
        want.extend([entry + third / 2.0, entry + 26.0, entry + 52.0 - third / 2.0]);
    }
    want.extend([26.0 + 4.0 * 52.0 + third / 2.0, 26.0 + 4.0 * 52.0 + 26.0]);
    assert_eq!(bars.len(), want.len());
    for (b, w) in bars.iter().zip(&want) {
        assert!(close(*b, *w), "{b} vs {w}");
    }
    let b = &s.agents[0].bars[3];
    assert!(close_pt(b.at, [26.0 + 26.0 + third / 2.0, 26.0]));
    assert!(close(b.angle_deg, 90.0) && b.width_mm == 25.0 && b.thickness_mm == 5.0);
}

#[test]
fn bars_are_fixed_to_the_path_and_take_the_color_under_them() {
    let s = show(6, 1, &[&[(0, 0), (1, 0), (2, 0), (3, 0), (4, 0), (5, 0)]]);
    // At t = 2.43 the segment covers [39.5, 78]: bars at 52 (red, below black_red = 52.3) and at
    // 69.3 (blue).
    let f = sample(&s, 2.43);
    let visible: Vec<(f64, &str)> = f.agents[0].bars.iter().map(|b| (b.s_mm, b.color)).collect();
    assert_eq!(visible.len(), 2);
    assert!(close(visible[0].0, 52.0) && visible[0].1 == "red");
    assert!(close(visible[1].0, 26.0 + 52.0 - 52.0 / 6.0) && visible[1].1 == "blue");
    // Later, the same bar (same place) has moved into the black and then the red band.
    let f = sample(&s, 2.43 + 0.4);
    let b = f.agents[0].bars.iter().find(|b| close(b.s_mm, 69.0 + 1.0 / 3.0)).unwrap();
    assert_eq!(b.color, "black");
    assert!(close_pt(b.at, [26.0 + 69.0 + 1.0 / 3.0, 26.0]));
}

#[test]
fn on_arcs_too_never_near_corners_or_uturns_and_at_most_three_per_tile() {
    let path: &[(i32, i32)] =
        &[(0, 0), (1, 0), (1, 1), (2, 1), (2, 1), (2, 2), (3, 2), (4, 2), (3, 2), (3, 1), (3, 0), (4, 0)];
    let s = show(5, 3, &[path]);
    let a = &s.agents[0];
    // The turn tiles (1, 0), (1, 1), (2, 2), (3, 2) on the way back, (3, 0) are quarter arcs.
    // The run of two turns (1, 0), (1, 1) has 3 bars on each arc at 1/6, 1/2 and 5/6 of its
    // length, turned back by the angle a robot turns over 8 mm (its row of line sensors meets
    // them square); the single turns between straight tiles have none.
    let arcs: Vec<_> = a.path.iter().filter(|p| p.is_arc()).collect();
    assert_eq!(arcs.len(), 5);
    for (k, arc) in arcs.iter().enumerate() {
        let on: Vec<&crate::segment::Bar> =
            a.bars.iter().filter(|b| arc.s0() <= b.s_mm && b.s_mm <= arc.s1()).collect();
        if k >= 2 {
            assert!(on.is_empty(), "arc {k}: {:?}", on);
            continue;
        }
        let len = arc.s1() - arc.s0();
        let want: Vec<f64> = [1.0, 3.0, 5.0].iter().map(|k| arc.s0() + k / 6.0 * len).collect();
        assert_eq!(on.len(), 3);
        let crate::Primitive::Arc { radius_mm, sweep_deg, .. } = **arc else { unreachable!() };
        let back = (8.0 / radius_mm).to_degrees() * sweep_deg.signum();
        for (b, w) in on.iter().zip(&want) {
            assert!(close(b.s_mm, *w), "{} vs {w}", b.s_mm);
            assert!(close_pt(arc.point_at(b.s_mm), b.at));
            let across = crate::primitive::normalize_deg(arc.heading_deg_at(b.s_mm) + 90.0 - back);
            assert!(close(crate::primitive::normalize_deg(across - b.angle_deg), 0.0), "{across} vs {}", b.angle_deg);
        }
    }
    // No stretch longer than a tile without a bar.
    assert!(s.unread_stretches.is_empty(), "{:?}", s.unread_stretches);
    for b in &a.bars {
        for &c in a.uturns.iter().map(|u| &u.s_mm) {
            assert!((b.s_mm - c).abs() >= 15.0);
        }
    }
    // The wait corner at (2, 1) and the U-turn at (4, 2) keep their bars clear.
    let g = crate::geometry::build(&cells(path), &Profile::default()).unwrap();
    assert_eq!(g.corners.len(), 1);
    assert_eq!(g.uturns.len(), 1);
    for b in &a.bars {
        assert!(g.corners.iter().chain(&g.uturns).all(|c| (b.s_mm - c).abs() >= 15.0));
    }
    // Per tile visit at most 3: the bars in path order, grouped into runs on one tile.
    let tile_of = |p: [f64; 2]| ((p[0] / 52.0).floor() as i32, (p[1] / 52.0).floor() as i32);
    let mut runs: Vec<((i32, i32), usize)> = Vec::new();
    for b in &a.bars {
        match runs.last_mut() {
            Some((t, n)) if *t == tile_of(b.at) => *n += 1,
            _ => runs.push((tile_of(b.at), 1)),
        }
    }
    assert!(runs.iter().all(|(_, n)| *n <= 3), "{runs:?}");
    assert!(runs.iter().any(|(_, n)| *n == 3));
}

#[test]
fn stretches_without_a_bar_are_warned_of() {
    let path: &[&[(i32, i32)]] = &[&[(0, 0), (1, 0), (1, 1), (2, 1), (2, 0), (3, 0)]];
    let mut profile = Profile::default();
    profile.bars.per_tile = 0;
    let s = show_with(4, 2, path, &profile);
    // No bar at all: the whole way from the start centre to the goal centre.
    assert_eq!(s.unread_stretches.len(), 1);
    let w = &s.unread_stretches[0];
    let goal = *s.agents[0].centres.last().unwrap();
    assert!(close(w.from_s_mm, 0.0) && close(w.to_s_mm, goal) && close(w.length_mm, goal));
    assert!(w.message.contains("agent 'a1'") && w.message.contains("without a bar"), "{}", w.message);
    // The JSON carries them; a show written before them still reads (none).
    let mut v: serde_json::Value = serde_json::from_str(&s.to_json()).unwrap();
    assert_eq!(v["unread_stretches"][0]["agent"], "a1");
    v.as_object_mut().unwrap().remove("unread_stretches");
    let old = crate::Show::from_json(&v.to_string(), "old.json").unwrap();
    assert!(old.unread_stretches.is_empty());
    // One bar a tile: on this run of four turns none is longer than 1.25 tiles; nor with three.
    profile.bars.per_tile = 1;
    assert!(show_with(4, 2, path, &profile).unread_stretches.is_empty());
    assert!(show(4, 2, path).unread_stretches.is_empty());
    // Without the bars on the arcs (the run of turns drawn bare) it would be: the stretch from the
    // last bar before the turns to the first after them is longer.
    let s = show(4, 2, path);
    let first_arc = s.agents[0].path.iter().find(|p| p.is_arc()).unwrap().s0();
    let bare: Vec<_> = s.agents[0].bars.iter().filter(|b| b.s_mm < first_arc).cloned().collect();
    assert!(!crate::unread::check("a1", &bare, *s.agents[0].centres.last().unwrap(), 52.0).is_empty());
}

#[test]
fn per_tile_is_a_profile_choice() {
    let mut profile = Profile::default();
    profile.bars.per_tile = 1;
    let s = show_with(3, 1, &[&[(0, 0), (1, 0), (2, 0)]], &profile);
    let bars: Vec<f64> = s.agents[0].bars.iter().map(|b| b.s_mm).collect();
    assert_eq!(bars, vec![0.0, 52.0, 104.0]);
    profile.bars.per_tile = 0;
    assert!(show_with(3, 1, &[&[(0, 0), (1, 0), (2, 0)]], &profile).agents[0].bars.is_empty());
}
