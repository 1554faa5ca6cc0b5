//! The animated colored segment (section 6.3.1-6.3.2 of the paper): the trail of the planned
//! position over the last `trail_s` of moving time, in three bands by age: the head (newest third,
//! blue: a robot running ahead sits on it and slows down), the middle (black: the robot rides it)
//! and the tail (oldest third, red: a robot lagging behind speeds up). Artificial intersections
//! (bars) fixed to the path make the robot re-read the color; a U-turn color code appears at a
//! reversal.

use crate::geometry::{AgentGeometry, VisitShape};
use crate::primitive::{piece_at, Point, Primitive};
use crate::profile::{Profile, UturnProfile};
use crate::pwl::Keyframes;
use crate::timing::AgentTiming;
use serde::{Deserialize, Serialize};

/// The five ends of an agent's segment as functions of plan time (`[t_s, s_mm]` keyframes),
/// `tail <= black_red <= blue_black <= p <= head` at all times.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SegmentKeyframes {
    pub head: Keyframes,
    pub p: Keyframes,
    pub blue_black: Keyframes,
    pub black_red: Keyframes,
    pub tail: Keyframes,
}

/// The five ends evaluated at one time.
#[derive(Copy, Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SegmentEnds {
    pub tail: f64,
    pub black_red: f64,
    pub blue_black: f64,
    pub p: f64,
    pub head: f64,
}

impl SegmentKeyframes {
    pub fn at(&self, t_s: f64) -> SegmentEnds {
        SegmentEnds {
            tail: self.tail.eval(t_s),
            black_red: self.black_red.eval(t_s),
            blue_black: self.blue_black.eval(t_s),
            p: self.p.eval(t_s),
            head: self.head.eval(t_s),
        }
    }
}

/// The three bands of the segment by age.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Band {
    /// Oldest third, `[tail, black_red)`: red by default.
    Tail,
    /// Middle third, `[black_red, blue_black)`: black.
    Middle,
    /// Newest third and the head extension, `[blue_black, head]`: blue.
    Head,
}

impl Band {
    /// The conventional color name of the band (the paper's colors): red, black, blue.
    pub fn color_name(self) -> &'static str {
        match self {
            Band::Tail => "red",
            Band::Middle => "black",
            Band::Head => "blue",
        }
    }
}

impl Band {
    /// In drawing order (oldest first, so newer pieces lie on top).
    pub const ALL: [Band; 3] = [Band::Tail, Band::Middle, Band::Head];

    /// The arc-length range of the band.
    pub fn range(self, e: &SegmentEnds) -> (f64, f64) {
        match self {
            Band::Tail => (e.tail, e.black_red),
            Band::Middle => (e.black_red, e.blue_black),
            Band::Head => (e.blue_black, e.head),
        }
    }

    /// The band an arc length falls in (`None` outside `[tail, head]`).
    pub fn of(s: f64, e: &SegmentEnds) -> Option<Band> {
        if s < e.tail || s > e.head {
            None
        } else if s < e.black_red {
            Some(Band::Tail)
        } else if s < e.blue_black {
            Some(Band::Middle)
        } else {
            Some(Band::Head)
        }
    }
}

/// An artificial intersection: a bar across the line at a fixed arc length.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Bar {
    pub s_mm: f64,
    /// Centre of the bar.
    pub at: Point,
    /// Direction of the bar's long side (across the line).
    pub angle_deg: f64,
    pub width_mm: f64,
    pub thickness_mm: f64,
}

/// One showing of a U-turn color code at a reversal: the first is shown from when `p` leaves it
/// (after any wait there), the last until the tail passes it; with `uturn.repeat` there are
/// several, one entry each, separated by the profile's gap.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UturnCode {
    pub s_mm: f64,
    pub at: Point,
    pub radius_mm: f64,
    /// The first showing: when `p` leaves the U-turn point (the end of a wait there, else when it
    /// reaches it); a later one: the end of the gap before it.
    pub from_s: f64,
    /// The last showing: when the tail passes it (the end of the run if it never does); an earlier
    /// one: `uturn.repeat_after_s` after its start.
    pub until_s: f64,
}

impl UturnCode {
    pub fn visible(&self, t_s: f64) -> bool {
        self.from_s <= t_s && t_s < self.until_s
    }
}

/// The segment's keyframes for one agent.
pub fn keyframes(geometry: &AgentGeometry, timing: &AgentTiming, profile: &Profile) -> SegmentKeyframes {
    let trail = profile.timing.trail_s;
    let lagged = |a: f64| timing.by_moving.compose(&timing.moving.shift_y(-a));
    SegmentKeyframes {
        head: head_keyframes(geometry, &timing.p, profile.path.stop_lead_mm),
        p: timing.p.clone(),
        blue_black: lagged(trail / 3.0),
        black_red: lagged(2.0 * trail / 3.0),
        tail: lagged(trail),
    }
}

/// The head: `e = stop_lead_mm` ahead of `p`, except that before a sharp point `c` (a U-turn
/// point or a wait corner) it waits at `c` for `p` and then catches up (`2p - c`), so no stub of
/// line shows round a corner before the robot is there.
fn head_keyframes(geometry: &AgentGeometry, p: &Keyframes, e: f64) -> Keyframes {
    if e <= 0.0 {
        return p.clone();
    }
    let mut caps: Vec<f64> = geometry.uturns.iter().chain(&geometry.corners).copied().collect();
    caps.sort_by(f64::total_cmp);
    let s_end = geometry.centres.last().copied().unwrap_or(0.0);
    let h = |s: f64| {
        let mut v = s + e;
        for &c in &caps {
            let f = if (c - e..=c).contains(&s) {
                c
            } else if s > c && s <= c + e {
                2.0 * s - c
            } else {
                s + e
            };
            v = v.min(f);
        }
        v.min(geometry.s_max_mm)
    };
    let mut xs = vec![0.0, s_end];
    for (k, &c) in caps.iter().enumerate() {
        xs.extend([c - e, c, c + e]);
        if let Some(&next) = caps.get(k + 1) {
            xs.push((c + next) / 2.0);
        }
    }
    xs.retain(|s| (0.0..=s_end).contains(s));
    xs.sort_by(f64::total_cmp);
    Keyframes::from_points(xs.into_iter().map(|s| [s, h(s)])).compose(p)
}

/// A bar on an arc is turned to lie square to a row of line sensors this far ahead of a robot
/// on the arc (the twin's assumed sensor offset, docs/twin.md).
pub const ARC_BAR_ROW_MM: f64 = 8.0;

/// The bars of one agent: in every tile visit at the tile-local distances
/// `(2i + 1) / (2n) * tile_mm` from the entry edge (`n = bars.per_tile`), where that point is on a
/// straight piece, and on a turn tile's quarter arc in a run of two or more turns at `(2i + 1) /
/// (2n)` of its length (so that a robot re-reads its speed on runs of turns too; a single turn
/// between straight tiles has none, its neighbours' bars are near enough); never closer than `bars.clear_mm` to a sharp
/// corner or a U-turn point. A bar lies across the path where it sits (on an arc, along the
/// radius).
pub fn bars(geometry: &AgentGeometry, profile: &Profile) -> Vec<Bar> {
    let n = profile.bars.per_tile;
    let tile = profile.display.tile_mm;
    let sharp: Vec<f64> = geometry.uturns.iter().chain(&geometry.corners).copied().collect();
    // (arc length, how far the bar is turned from across the path)
    let mut at_s: Vec<(f64, f64)> = Vec::new();
    for (k, lines) in geometry.tile_lines.iter().enumerate() {
        let is_arc = |k: Option<usize>| k.and_then(|k| geometry.shapes.get(k)) == Some(&VisitShape::Arc);
        if is_arc(Some(k)) {
            if !is_arc(k.checked_sub(1)) && !is_arc(Some(k + 1)) {
                // A turn between two straight tiles: the bars before and after it suffice.
                continue;
            }
            let Some(arc) = geometry.centres.get(k).and_then(|&c| piece_at(&geometry.path, c)) else { continue };
            let (s0, len) = (arc.s0(), arc.s1() - arc.s0());
            let Primitive::Arc { radius_mm, sweep_deg, .. } = *arc else { continue };
            // Turned back by the angle the robot turns over the last ARC_BAR_ROW_MM, so that its
            // row of line sensors meets the bar square.
            let back_deg = -(ARC_BAR_ROW_MM / radius_mm).to_degrees() * sweep_deg.signum();
            at_s.extend((0..n).map(|i| (s0 + (2 * i + 1) as f64 / (2 * n) as f64 * len, back_deg)));
            continue;
        }
        for i in 0..n {
            let u = (2 * i + 1) as f64 / (2 * n) as f64 * tile;
            let Some(l) = lines.iter().find(|l| l.u1_mm > l.u0_mm && l.u0_mm <= u && u <= l.u1_mm) else {
                continue;
            };
            at_s.push((l.s0_mm + (u - l.u0_mm), 0.0));
        }
    }
    let mut out = Vec::new();
    for (s, turn_deg) in at_s {
        if sharp.iter().any(|c| (s - c).abs() < profile.bars.clear_mm) {
            continue;
        }
        let Some(piece) = piece_at(&geometry.path, s) else { continue };
        out.push(Bar {
            s_mm: s,
            at: piece.point_at(s),
            angle_deg: crate::primitive::normalize_deg(piece.heading_deg_at(s) + 90.0 + turn_deg),
            width_mm: profile.bars.width_mm,
            thickness_mm: profile.bars.thickness_mm,
        });
    }
    out.sort_by(|a, b| a.s_mm.total_cmp(&b.s_mm));
    out
}

/// The U-turn codes of one agent: the showings of each U-turn point, in order.
pub fn uturn_codes(
    geometry: &AgentGeometry,
    seg: &SegmentKeyframes,
    profile: &Profile,
    t_end_s: f64,
) -> Vec<UturnCode> {
    let mut out = Vec::new();
    for &s in &geometry.uturns {
        let Some(piece) = piece_at(&geometry.path, s) else { continue };
        let Some(departure) = seg.p.departure(s) else { continue };
        let until_s = seg.tail.first_reach(s).unwrap_or(t_end_s);
        for (from_s, to_s) in showings(departure.min(until_s), until_s, &profile.uturn) {
            out.push(UturnCode {
                s_mm: s,
                at: piece.point_at(s),
                radius_mm: profile.uturn.radius_mm,
                from_s,
                until_s: to_s,
            });
        }
    }
    out
}

/// The showings of a code that may be shown from `from_s` until `until_s`: `[from, from + after)`,
/// a gap, the next, ..., the last until `until_s`, dropping any that would start at or after
/// `until_s` (one showing `[from_s, until_s)` without `repeat`).
fn showings(from_s: f64, until_s: f64, u: &UturnProfile) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = from_s;
    for k in 0..=u.repeat {
        if k > 0 && start >= until_s {
            break;
        }
        let end = if k == u.repeat { until_s } else { (start + u.repeat_after_s).min(until_s) };
        out.push((start, end));
        start = end + u.repeat_gap_s;
    }
    out
}
