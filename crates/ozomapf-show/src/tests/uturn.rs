//! Reversals: the U-turn point and its color code.

use super::support::*;
use crate::{sample, Profile};

/// Right to (2, 0), then back: the U-turn point is the centre of (2, 0), s = 104 mm, reached at
/// t = 3.24 s; the tail passes it 1.2 s of moving time later, at t = 4.44 s.
const BACK: &[(i32, i32)] = &[(0, 0), (1, 0), (2, 0), (1, 0), (0, 0)];

/// The same with a wait of two steps on (2, 0): `p` reaches the U-turn point at t = 3.24 s and
/// leaves it at t = 6.48 s; the tail passes it 1.2 s of moving time later, at t = 7.68 s.
const WAIT_BACK: &[(i32, i32)] = &[(0, 0), (1, 0), (2, 0), (2, 0), (2, 0), (1, 0), (0, 0)];

#[test]
fn without_a_wait_the_code_is_visible_from_arrival_until_the_tail_passes() {
    let s = show(3, 1, &[BACK]);
    let u = &s.agents[0].uturns;
    assert_eq!(u.len(), 1);
    assert!(close(u[0].s_mm, 104.0));
    assert!(close_pt(u[0].at, [130.0, 26.0]));
    assert!(close(u[0].from_s, 3.24) && close(u[0].until_s, 4.44));
    assert!(sample(&s, 3.2).agents[0].uturns.is_empty());
    assert_eq!(sample(&s, 3.3).agents[0].uturns.len(), 1);
    assert_eq!(sample(&s, 4.4).agents[0].uturns.len(), 1);
    assert!(sample(&s, 4.5).agents[0].uturns.is_empty());
}

#[test]
fn after_a_wait_on_the_uturn_point_the_code_is_visible_from_the_departure() {
    // A robot arriving during the wait must not read the code and turn back early.
    let s = show(3, 1, &[WAIT_BACK]);
    let a = &s.agents[0];
    assert_eq!(a.uturns.len(), 1);
    let u = &a.uturns[0];
    assert!(close(u.s_mm, 104.0));
    assert!(close(a.keyframes.p.eval(3.3), 104.0) && close(a.keyframes.p.eval(6.4), 104.0));
    assert!(close(u.from_s, 6.48) && close(u.until_s, 7.68), "{u:?}");
    for t in [3.2, 3.3, 5.0, 6.4] {
        assert!(sample(&s, t).agents[0].uturns.is_empty(), "t = {t}");
    }
    assert_eq!(sample(&s, 6.5).agents[0].uturns.len(), 1);
    assert_eq!(sample(&s, 7.6).agents[0].uturns.len(), 1);
    assert!(sample(&s, 7.7).agents[0].uturns.is_empty());
}

#[test]
fn code_cycles_red_yellow_cyan_yellow_every_42_ms() {
    let s = show(3, 1, &[BACK]);
    let at = |t: f64| {
        let f = sample(&s, t);
        let u = &f.agents[0].uturns[0];
        (u.color_index, u.rgb, u.radius_mm)
    };
    // floor(3.30 / 0.042) = 78 -> 78 mod 4 = 2: cyan; floor(3.50 / 0.042) = 83 -> 3: yellow.
    assert_eq!(at(3.30), (2, [0, 255, 255], 6.5));
    assert_eq!(at(3.50), (3, [255, 255, 0], 6.5));
    // floor(3.37 / 0.042) = 80 -> 0: red; floor(3.42 / 0.042) = 81 -> 1: yellow.
    assert_eq!(at(3.37).1, [255, 0, 0]);
    assert_eq!(at(3.42).1, [255, 255, 0]);
}

#[test]
fn the_way_back_is_drawn_over_the_way_in() {
    let s = show(3, 1, &[BACK]);
    let f = sample(&s, 3.8);
    let a = &f.agents[0];
    // Turned: heading left, p on the way back.
    assert!(close(a.heading_deg, 180.0));
    assert!(close_pt(a.p, [130.0 - 0.56 * V, 26.0]));
    // The newest (blue) piece lies on the way back and is drawn last, over the older pieces.
    let last = a.pieces.last().unwrap();
    assert_eq!(last.color, "blue");
    assert!(a.pieces.iter().all(|p| p.order <= last.order));
    assert!(last.primitive.s0() >= 104.0);
    // The code is drawn after the pieces and bars.
    assert!(a.uturns[0].order > last.order);
    assert!(a.bars.iter().all(|b| b.order < a.uturns[0].order));
}

fn repeating(repeat: u32, after_s: f64, gap_s: f64) -> Profile {
    let mut p = Profile::default();
    p.uturn.repeat = repeat;
    p.uturn.repeat_after_s = after_s;
    p.uturn.repeat_gap_s = gap_s;
    p
}

#[test]
fn a_repeated_code_is_shown_again_after_each_gap_until_the_tail_passes() {
    // BACK: the code may be shown from 3.24 s until 4.44 s. Two showings again, 0.3 s each with
    // 0.1 s gaps: [3.24, 3.54), [3.64, 3.94), [4.04, 4.44).
    let s = show_with(3, 1, &[BACK], &repeating(2, 0.3, 0.1));
    let u = &s.agents[0].uturns;
    let spans: Vec<(f64, f64)> = u.iter().map(|c| (c.from_s, c.until_s)).collect();
    assert_eq!(u.len(), 3, "{spans:?}");
    for (got, want) in spans.iter().zip([(3.24, 3.54), (3.64, 3.94), (4.04, 4.44)]) {
        assert!(close(got.0, want.0) && close(got.1, want.1), "{spans:?}");
    }
    assert!(u.iter().all(|c| close(c.s_mm, 104.0) && close_pt(c.at, [130.0, 26.0])));
    let visible = |t: f64| sample(&s, t).agents[0].uturns.len();
    for (t, n) in [(3.2, 0), (3.3, 1), (3.58, 0), (3.7, 1), (4.0, 0), (4.1, 1), (4.43, 1), (4.5, 0)] {
        assert_eq!(visible(t), n, "t = {t}");
    }
}

#[test]
fn showings_that_would_start_after_the_tail_has_passed_are_dropped() {
    // 0.5 s showings, 0.2 s gaps: [3.24, 3.74), [3.94, 4.44); a third would start at 4.64.
    let s = show_with(3, 1, &[BACK], &repeating(5, 0.5, 0.2));
    let spans: Vec<(f64, f64)> = s.agents[0].uturns.iter().map(|c| (c.from_s, c.until_s)).collect();
    assert_eq!(spans.len(), 2, "{spans:?}");
    assert!(close(spans[1].0, 3.94) && close(spans[1].1, 4.44), "{spans:?}");
    // After a wait on the U-turn point the first showing still starts at the departure.
    let w = show_with(3, 1, &[WAIT_BACK], &repeating(1, 0.5, 0.2));
    let spans: Vec<(f64, f64)> = w.agents[0].uturns.iter().map(|c| (c.from_s, c.until_s)).collect();
    assert!(close(spans[0].0, 6.48) && close(spans[0].1, 6.98) && close(spans[1].0, 7.18), "{spans:?}");
    assert!(close(spans[1].1, 7.68), "{spans:?}");
}

#[test]
fn no_repeat_is_one_showing_as_before() {
    let plain = show(3, 1, &[BACK]);
    let zero = show_with(3, 1, &[BACK], &repeating(0, 0.2, 0.1));
    assert_eq!(plain.agents[0].uturns, zero.agents[0].uturns);
}

#[test]
fn a_repeat_out_of_range_or_a_gap_of_zero_is_refused_naming_the_key() {
    let key = |p: Profile| p.check().map_err(|(k, _)| k);
    assert_eq!(key(repeating(crate::profile::MAX_UTURN_REPEAT, 0.3, 0.1)), Ok(()));
    assert_eq!(key(repeating(crate::profile::MAX_UTURN_REPEAT + 1, 0.3, 0.1)), Err("uturn.repeat".to_string()));
    assert_eq!(key(repeating(1, 0.3, 0.0)), Err("uturn.repeat_gap_s".to_string()));
    assert_eq!(key(repeating(1, f64::NAN, 0.1)), Err("uturn.repeat_after_s".to_string()));
}
