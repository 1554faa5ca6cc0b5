//! The surface answers exactly what `ozomapf_show::sample(&show, t)` draws: at random times and
//! points near the agents' paths, the colour and owner of `ShowWorld::drawn_at` are those of the
//! topmost item of the sampled frame covering the point (agents in order, pieces, bars and codes
//! by their `order`), else the map.

mod common;

use common::*;
use ozomapf_core::Semantics;
use ozomapf_show::sample::Piece;
use ozomapf_show::{sample, Show};
use ozomapf_sim::shapes::{in_bar, in_disc, stroke_s};
use ozomapf_sim::{ShowWorld, World};

/// The topmost frame item covering `p`: `(agent, order, rgb)`.
fn from_frame(show: &Show, t_s: f64, p: [f64; 2]) -> Option<(usize, usize, [u8; 3])> {
    let f = sample(show, t_s);
    let half = show.display.line_mm / 2.0;
    let mut best = None;
    for (ai, a) in f.agents.iter().enumerate() {
        let pieces =
            a.pieces.iter().filter(|x: &&Piece| stroke_s(&x.primitive, p, half).is_some()).map(|x| (x.order, x.rgb));
        let bars = a
            .bars
            .iter()
            .filter(|b| in_bar(b.at, b.angle_deg, b.width_mm, b.thickness_mm, p))
            .map(|b| (b.order, b.rgb));
        let codes = a.uturns.iter().filter(|u| in_disc(u.at, u.radius_mm, p)).map(|u| (u.order, u.rgb));
        if let Some((order, rgb)) = pieces.chain(bars).chain(codes).max_by_key(|x| x.0) {
            best = Some((ai, order, rgb));
        }
    }
    best
}

#[test]
fn drawn_at_matches_the_sampled_frame() {
    let mut checked = 0;
    for (name, semantics) in
        [("swap", Semantics::Standard), ("ordering", Semantics::M2u), ("snake", Semantics::Standard)]
    {
        let show = paper_show(name, semantics);
        let world = ShowWorld::new(&show);
        let mut state = world.new_state();
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let t_end = show.timeline.t_end_s;
        for _ in 0..3000 {
            let t = rnd() * t_end;
            let a = &show.agents[(rnd() * show.agents.len() as f64) as usize % show.agents.len()];
            let prim = &a.path[(rnd() * a.path.len() as f64) as usize % a.path.len()];
            let s = prim.s0() + rnd() * (prim.s1() - prim.s0());
            let q = prim.point_at(s);
            let p = [q[0] + (rnd() - 0.5) * 30.0, q[1] + (rnd() - 0.5) * 30.0];
            world.update(t, &mut state);
            let got = world.drawn_at(&state, p);
            match from_frame(&show, t, p) {
                Some((agent, _, rgb)) => {
                    assert_eq!((got.owner, got.rgb), (Some(agent), rgb), "{name} t={t} p={p:?}");
                    checked += 1;
                }
                None => assert_eq!(got.owner, None, "{name} t={t} p={p:?}"),
            }
        }
    }
    assert!(checked > 500, "{checked}");
}

/// The map as drawn, item by item in drawing order (background, fills, borders, walls,
/// perimeter), the last one covering `p` winning; white outside.
fn map_by_hand(show: &Show, p: [f64; 2]) -> [u8; 3] {
    use ozomapf_sim::shapes::{in_rect, on_outline};
    let m = &show.map;
    let mut rgb = [255, 255, 255];
    if in_rect(m.background.rect, p) {
        rgb = m.background.rgb;
    }
    for f in &m.fills {
        if in_rect(f.rect, p) {
            rgb = f.rgb;
        }
    }
    for r in &m.borders.rects {
        if on_outline(*r, m.borders.width_mm, p) {
            rgb = m.borders.rgb;
        }
    }
    for l in &m.walls.lines {
        let prim = ozomapf_show::Primitive::Line { s0_mm: 0.0, s1_mm: 1.0, from: l[0], to: l[1] };
        if stroke_s(&prim, p, m.walls.width_mm / 2.0).is_some() {
            rgb = m.walls.rgb;
        }
    }
    if on_outline(m.perimeter.rect, m.perimeter.width_mm, p) {
        rgb = m.perimeter.rgb;
    }
    rgb
}

#[test]
fn the_map_is_drawn_as_its_items_say() {
    // Before the countdown only the map is drawn: every point of a fine grid over the map and a
    // margin round it (the index drops items that cannot show in a cell; the answers stay).
    let mut kinds = std::collections::BTreeSet::new();
    for name in ["snake", "ordering", "swap"] {
        let show = paper_show(name, Semantics::Standard);
        let world = ShowWorld::new(&show);
        let mut state = world.new_state();
        world.update(show.timeline.countdown_start_s - 1.0, &mut state);
        let (w, h) = (show.display.width_mm, show.display.height_mm);
        let mut y = -3.0;
        while y <= h + 3.0 {
            let mut x = -3.0;
            while x <= w + 3.0 {
                let got = world.drawn_at(&state, [x, y]);
                let want = map_by_hand(&show, [x, y]);
                assert_eq!(got.rgb, want, "{name} at ({x}, {y})");
                kinds.insert(want);
                x += 0.25;
            }
            y += 0.37;
        }
    }
    // Background, border, wall, start and goal tints, outside at least.
    assert!(kinds.len() >= 5, "{kinds:?}");
}
