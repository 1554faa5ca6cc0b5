//! The surface answers exactly what `ozomapf_show::sample(&show, t)` draws: at random times and
//! points near the agents' paths, the colour and owner of `ShowWorld::drawn_at` are those of the
//! topmost item of the sampled frame covering the point (agents in order, pieces, bars and codes
//! by their `order`), else the map.
//!
//! Which shapes cover the point is decided here on its own, not with the shape tests
//! `ShowWorld::drawn_at` uses (ozomapf_sim::shapes): strokes of lines and bars as convex
//! polygons (their four corners, a point inside when it is on the inner side of every edge),
//! arcs as annular sectors by half-planes (no angles), discs by squared distance.

mod common;

use common::*;
use ozomapf_core::Semantics;
use ozomapf_show::sample::Piece;
use ozomapf_show::{sample, Primitive, Show};
use ozomapf_sim::{ShowWorld, World};

type P = [f64; 2];

fn cross(o: P, a: P, b: P) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Inside (or on) the convex polygon `corners`, given in order (either way round).
fn in_convex(corners: &[P], p: P) -> bool {
    let n = corners.len();
    let sides: Vec<f64> = (0..n).map(|i| cross(corners[i], corners[(i + 1) % n], p)).collect();
    sides.iter().all(|&s| s >= 0.0) || sides.iter().all(|&s| s <= 0.0)
}

/// The rectangle centred on `c`, `half_len` along the unit vector `u`, `half_across` across it.
fn rect(c: P, u: P, half_len: f64, half_across: f64) -> [P; 4] {
    let n = [-u[1], u[0]];
    let at = |a: f64, b: f64| [c[0] + a * u[0] + b * n[0], c[1] + a * u[1] + b * n[1]];
    [at(-half_len, -half_across), at(half_len, -half_across), at(half_len, half_across), at(-half_len, half_across)]
}

/// Inside the stroke (width 2 `half`, butt caps) of a line or an arc.
fn in_stroke(prim: &Primitive, p: P, half: f64) -> bool {
    match *prim {
        Primitive::Line { from, to, .. } => {
            let len = ((to[0] - from[0]).powi(2) + (to[1] - from[1]).powi(2)).sqrt();
            if len == 0.0 {
                return false;
            }
            let u = [(to[0] - from[0]) / len, (to[1] - from[1]) / len];
            let mid = [(from[0] + to[0]) / 2.0, (from[1] + to[1]) / 2.0];
            in_convex(&rect(mid, u, len / 2.0, half), p)
        }
        Primitive::Arc { center, radius_mm, start_deg, sweep_deg, .. } => {
            let v = [p[0] - center[0], p[1] - center[1]];
            let r2 = v[0] * v[0] + v[1] * v[1];
            let (inner, outer) = ((radius_mm - half).max(0.0), radius_mm + half);
            if sweep_deg == 0.0 || r2 == 0.0 || r2 < inner * inner || r2 > outer * outer {
                return false;
            }
            // The sector from the start direction over the sweep (positive: increasing angle,
            // clockwise on the y-down screen), by the sides of the two bounding rays.
            let dir = |deg: f64| [deg.to_radians().cos(), deg.to_radians().sin()];
            let (a, b) = if sweep_deg > 0.0 {
                (dir(start_deg), dir(start_deg + sweep_deg))
            } else {
                (dir(start_deg + sweep_deg), dir(start_deg))
            };
            let o = [0.0, 0.0];
            let after_a = cross(o, a, v) >= 0.0;
            let before_b = cross(o, v, b) >= 0.0;
            if sweep_deg.abs() <= 180.0 {
                after_a && before_b
            } else {
                after_a || before_b
            }
        }
    }
}

/// Inside a `width x thickness` bar centred on `at`, its long side along `angle_deg`.
fn in_bar(at: P, angle_deg: f64, width: f64, thickness: f64, p: P) -> bool {
    let u = [angle_deg.to_radians().cos(), angle_deg.to_radians().sin()];
    in_convex(&rect(at, u, width / 2.0, thickness / 2.0), p)
}

fn in_disc(at: P, radius: f64, p: P) -> bool {
    (p[0] - at[0]).powi(2) + (p[1] - at[1]).powi(2) <= radius * radius
}

/// The topmost frame item covering `p`: `(agent, order, rgb)`.
fn from_frame(show: &Show, t_s: f64, p: [f64; 2]) -> Option<(usize, usize, [u8; 3])> {
    let f = sample(show, t_s);
    let half = show.display.line_mm / 2.0;
    let mut best = None;
    for (ai, a) in f.agents.iter().enumerate() {
        let pieces = a.pieces.iter().filter(|x: &&Piece| in_stroke(&x.primitive, p, half)).map(|x| (x.order, x.rgb));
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
    // The rectangle [x, y, w, h] as a polygon; its outline stroked `width` wide as the polygon
    // grown by half the width less the one shrunk by it.
    let corners = |r: [f64; 4]| [[r[0], r[1]], [r[0] + r[2], r[1]], [r[0] + r[2], r[1] + r[3]], [r[0], r[1] + r[3]]];
    let in_rect = |r: [f64; 4], p: P| in_convex(&corners(r), p);
    let on_outline = |r: [f64; 4], width: f64, p: P| {
        let h = width / 2.0;
        let inner = [r[0] + h, r[1] + h, r[2] - width, r[3] - width];
        in_rect([r[0] - h, r[1] - h, r[2] + width, r[3] + width], p)
            && !(inner[2] > 0.0 && inner[3] > 0.0 && in_rect(inner, p))
    };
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
        if in_stroke(&prim, p, m.walls.width_mm / 2.0) {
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
