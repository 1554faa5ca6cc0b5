//! Point-in-shape tests for what the display draws: stroked lines and arcs with butt caps (with
//! the arc length of the point's projection), rotated rectangles (bars), discs (U-turn codes),
//! axis-aligned rectangles (fills) and rectangle outlines (borders, perimeter). Millimetres,
//! display coordinates (x right, y down).

use ozomapf_show::{Point, Primitive};

/// Axis-aligned bounding box `[x0, y0, x1, y1]`.
pub type Bbox = [f64; 4];

/// Where a point falls across a stroked primitive of width `2 * half_mm` (butt caps): the arc
/// length of its projection when the point is inside the stroke of the whole primitive.
pub fn stroke_s(prim: &Primitive, p: Point, half_mm: f64) -> Option<f64> {
    match *prim {
        Primitive::Line { s0_mm, s1_mm, from, to } => {
            let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
            let len2 = dx * dx + dy * dy;
            if len2 <= 0.0 {
                return None;
            }
            let len = len2.sqrt();
            let (px, py) = (p[0] - from[0], p[1] - from[1]);
            let u = (px * dx + py * dy) / len;
            let across = (px * dy - py * dx) / len;
            if across.abs() > half_mm || u < 0.0 || u > len {
                return None;
            }
            Some(s0_mm + (s1_mm - s0_mm) * u / len)
        }
        Primitive::Arc { s0_mm, s1_mm, center, radius_mm, start_deg, sweep_deg } => {
            let (vx, vy) = (p[0] - center[0], p[1] - center[1]);
            let r = (vx * vx + vy * vy).sqrt();
            if (r - radius_mm).abs() > half_mm || r == 0.0 || sweep_deg == 0.0 {
                return None;
            }
            let a = vy.atan2(vx).to_degrees();
            let d = if sweep_deg > 0.0 { (a - start_deg).rem_euclid(360.0) } else { (start_deg - a).rem_euclid(360.0) };
            let f = d / sweep_deg.abs();
            if f > 1.0 {
                return None;
            }
            Some(s0_mm + (s1_mm - s0_mm) * f)
        }
    }
}

/// The nearest point of a primitive to `p` over its whole arc-length range: `(s, distance)`.
pub fn nearest_s(prim: &Primitive, p: Point) -> (f64, f64) {
    let s = match *prim {
        Primitive::Line { s0_mm, s1_mm, from, to } => {
            let (dx, dy) = (to[0] - from[0], to[1] - from[1]);
            let len2 = dx * dx + dy * dy;
            let u =
                if len2 > 0.0 { (((p[0] - from[0]) * dx + (p[1] - from[1]) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
            s0_mm + (s1_mm - s0_mm) * u
        }
        Primitive::Arc { s0_mm, s1_mm, center, start_deg, sweep_deg, .. } => {
            let a = (p[1] - center[1]).atan2(p[0] - center[0]).to_degrees();
            let d =
                if sweep_deg >= 0.0 { (a - start_deg).rem_euclid(360.0) } else { (start_deg - a).rem_euclid(360.0) };
            let span = sweep_deg.abs().max(1e-12);
            let f = if d <= span {
                d / span
            } else if d - span < 360.0 - d {
                1.0
            } else {
                0.0
            };
            s0_mm + (s1_mm - s0_mm) * f
        }
    };
    let q = prim.point_at(s);
    (s, dist(p, q))
}

pub fn dist(a: Point, b: Point) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// Inside a `width_mm x thickness_mm` rectangle centred on `at`, its long side along `angle_deg`.
pub fn in_bar(at: Point, angle_deg: f64, width_mm: f64, thickness_mm: f64, p: Point) -> bool {
    in_bar_sc(at, angle_deg.to_radians().sin_cos(), width_mm, thickness_mm, p)
}

/// [`in_bar`] with the angle's `(sin, cos)` given.
pub fn in_bar_sc(at: Point, (s, c): (f64, f64), width_mm: f64, thickness_mm: f64, p: Point) -> bool {
    let (x, y) = (p[0] - at[0], p[1] - at[1]);
    let u = x * c + y * s;
    let v = -x * s + y * c;
    u.abs() <= width_mm / 2.0 && v.abs() <= thickness_mm / 2.0
}

pub fn in_disc(at: Point, radius_mm: f64, p: Point) -> bool {
    dist(at, p) <= radius_mm
}

/// Inside the rectangle `[x, y, w, h]`.
pub fn in_rect(r: [f64; 4], p: Point) -> bool {
    p[0] >= r[0] && p[0] <= r[0] + r[2] && p[1] >= r[1] && p[1] <= r[1] + r[3]
}

/// On the outline of the rectangle `[x, y, w, h]` stroked `width_mm` wide (centred on its edges).
pub fn on_outline(r: [f64; 4], width_mm: f64, p: Point) -> bool {
    let h = width_mm / 2.0;
    let outer = [r[0] - h, r[1] - h, r[2] + width_mm, r[3] + width_mm];
    let inner = [r[0] + h, r[1] + h, r[2] - width_mm, r[3] - width_mm];
    in_rect(outer, p) && !(inner[2] > 0.0 && inner[3] > 0.0 && in_rect(inner, p))
}

/// The bounding box of a primitive's stroke (an arc's: its end points and the extreme points of
/// its circle within its sweep, grown by the half width).
pub fn prim_bbox(prim: &Primitive, half_mm: f64) -> Bbox {
    match *prim {
        Primitive::Line { from, to, .. } => [
            from[0].min(to[0]) - half_mm,
            from[1].min(to[1]) - half_mm,
            from[0].max(to[0]) + half_mm,
            from[1].max(to[1]) + half_mm,
        ],
        Primitive::Arc { center, radius_mm, start_deg, sweep_deg, .. } => {
            let at = |deg: f64| {
                let (s, c) = deg.to_radians().sin_cos();
                [center[0] + radius_mm * c, center[1] + radius_mm * s]
            };
            let (a, b) = (at(start_deg), at(start_deg + sweep_deg));
            let mut bb = [a[0].min(b[0]), a[1].min(b[1]), a[0].max(b[0]), a[1].max(b[1])];
            // The circle's extreme points (0, 90, 180, 270 degrees) the sweep passes.
            for k in 0..4 {
                let q = 90.0 * k as f64;
                let d = if sweep_deg >= 0.0 {
                    (q - start_deg).rem_euclid(360.0)
                } else {
                    (start_deg - q).rem_euclid(360.0)
                };
                if d <= sweep_deg.abs() + 1e-9 || sweep_deg.abs() >= 360.0 {
                    let e = at(q);
                    bb = [bb[0].min(e[0]), bb[1].min(e[1]), bb[2].max(e[0]), bb[3].max(e[1])];
                }
            }
            // A margin for rounding at the ends of the sweep.
            let g = half_mm + 1e-6 * radius_mm.max(1.0);
            [bb[0] - g, bb[1] - g, bb[2] + g, bb[3] + g]
        }
    }
}

/// The bounding box of a bar ([`in_bar_sc`]'s rectangle), a hair larger for rounding.
pub fn bar_bbox(at: Point, (s, c): (f64, f64), width_mm: f64, thickness_mm: f64) -> Bbox {
    let hx = c.abs() * width_mm / 2.0 + s.abs() * thickness_mm / 2.0 + 1e-6;
    let hy = s.abs() * width_mm / 2.0 + c.abs() * thickness_mm / 2.0 + 1e-6;
    [at[0] - hx, at[1] - hy, at[0] + hx, at[1] + hy]
}

/// The bounding box of a disc.
pub fn disc_bbox(at: Point, radius_mm: f64) -> Bbox {
    [at[0] - radius_mm, at[1] - radius_mm, at[0] + radius_mm, at[1] + radius_mm]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_have_butt_caps() {
        let l = Primitive::Line { s0_mm: 10.0, s1_mm: 20.0, from: [0.0, 0.0], to: [10.0, 0.0] };
        assert_eq!(stroke_s(&l, [5.0, 2.0], 2.5), Some(15.0));
        assert_eq!(stroke_s(&l, [5.0, 3.0], 2.5), None);
        assert_eq!(stroke_s(&l, [-0.5, 0.0], 2.5), None);
        assert_eq!(stroke_s(&l, [10.5, 0.0], 2.5), None);
        let (s, d) = nearest_s(&l, [12.0, 1.0]);
        assert_eq!(s, 20.0);
        assert!((d - 5f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn arcs_both_ways() {
        // Quarter circle round (52, 52) from angle 180 (point (26, 52)) clockwise to 270 ((52, 26)).
        let q = 26.0 * std::f64::consts::FRAC_PI_2;
        let a = Primitive::Arc {
            s0_mm: 0.0,
            s1_mm: q,
            center: [52.0, 52.0],
            radius_mm: 26.0,
            start_deg: 180.0,
            sweep_deg: 90.0,
        };
        let mid = a.point_at(q / 2.0);
        assert!((stroke_s(&a, mid, 2.5).unwrap() - q / 2.0).abs() < 1e-9);
        assert_eq!(stroke_s(&a, [52.0 + 26.0, 52.0], 2.5), None);
        let b = Primitive::Arc {
            s0_mm: 0.0,
            s1_mm: q,
            center: [52.0, 52.0],
            radius_mm: 26.0,
            start_deg: 270.0,
            sweep_deg: -90.0,
        };
        assert!((stroke_s(&b, mid, 2.5).unwrap() - q / 2.0).abs() < 1e-9);
        assert!(nearest_s(&b, [52.0, 0.0]).0.abs() < 1e-9);
    }

    #[test]
    fn bars_discs_and_outlines() {
        assert!(in_bar([0.0, 0.0], 90.0, 25.0, 5.0, [0.0, 12.0]));
        assert!(!in_bar([0.0, 0.0], 90.0, 25.0, 5.0, [3.0, 0.0]));
        assert!(in_disc([1.0, 1.0], 6.5, [1.0, 7.0]));
        assert!(on_outline([0.0, 0.0, 52.0, 52.0], 0.5, [0.2, 26.0]));
        assert!(!on_outline([0.0, 0.0, 52.0, 52.0], 0.5, [1.0, 26.0]));
    }

    #[test]
    fn every_point_of_an_arcs_stroke_lies_in_its_box() {
        // Quarter and half arcs in both directions from every start angle in 15 degree steps.
        for start in (0..24).map(|k| -180.0 + 15.0 * k as f64) {
            for sweep in [90.0, -90.0, 180.0, -180.0, 30.0] {
                let a = Primitive::Arc {
                    s0_mm: 0.0,
                    s1_mm: 1.0,
                    center: [10.0, -5.0],
                    radius_mm: 26.0,
                    start_deg: start,
                    sweep_deg: sweep,
                };
                let b = prim_bbox(&a, 2.5);
                let (mut inside, mut outside) = (0, 0);
                for i in 0..80 {
                    for j in 0..80 {
                        let p = [10.0 - 40.0 + i as f64, -5.0 - 40.0 + j as f64];
                        let in_box = p[0] >= b[0] && p[1] >= b[1] && p[0] <= b[2] && p[1] <= b[3];
                        if stroke_s(&a, p, 2.5).is_some() {
                            assert!(in_box, "{p:?} of start {start} sweep {sweep} outside {b:?}");
                            inside += 1;
                        } else if !in_box {
                            outside += 1;
                        }
                    }
                }
                assert!(inside > 0 && outside > 0);
            }
        }
        // The box of a quarter arc is a quarter of the circle's (grown by the half width).
        let q = Primitive::Arc {
            s0_mm: 0.0,
            s1_mm: 1.0,
            center: [0.0, 0.0],
            radius_mm: 26.0,
            start_deg: 0.0,
            sweep_deg: 90.0,
        };
        let b = prim_bbox(&q, 2.5);
        assert!(
            (b[0] + 2.5).abs() < 1e-3
                && (b[1] + 2.5).abs() < 1e-3
                && (b[2] - 28.5).abs() < 1e-3
                && (b[3] - 28.5).abs() < 1e-3,
            "{b:?}"
        );
    }

    #[test]
    fn every_point_of_a_bar_lies_in_its_box() {
        for k in 0..36 {
            let angle: f64 = -180.0 + 10.0 * k as f64 + 3.0;
            let sc = angle.to_radians().sin_cos();
            let b = bar_bbox([5.0, -3.0], sc, 25.0, 5.0);
            let mut inside = 0;
            for i in 0..120 {
                for j in 0..120 {
                    let p = [5.0 - 15.0 + i as f64 * 0.25, -3.0 - 15.0 + j as f64 * 0.25];
                    if in_bar_sc([5.0, -3.0], sc, 25.0, 5.0, p) {
                        assert!(p[0] >= b[0] && p[1] >= b[1] && p[0] <= b[2] && p[1] <= b[3], "{angle}: {p:?} {b:?}");
                        inside += 1;
                    }
                }
            }
            assert!(inside > 1000);
        }
        // Across a horizontal line (angle 90): 5 wide, 25 high.
        let b = bar_bbox([0.0, 0.0], 90f64.to_radians().sin_cos(), 25.0, 5.0);
        assert!((b[2] - b[0] - 5.0).abs() < 1e-3 && (b[3] - b[1] - 25.0).abs() < 1e-3, "{b:?}");
    }
}
