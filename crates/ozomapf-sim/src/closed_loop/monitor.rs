//! The execution monitor: from observed poses, how far each robot has come along its path and
//! which tiles it has left; from the action dependency graph ([`Adg`]), how far each robot's
//! segment may run. Its decisions are per-robot holds ([`HoldClock`]): a robot's show time stops
//!
//! - where it would come closer (in plan time, from where the camera sees both) to a robot that
//!   the plan has earlier in a tile it moves into than the plan's gap between them, until that
//!   robot has been seen to leave the tile (its body clear of the tile by `clear_mm`, or within
//!   `arrive_mm` of its planned point in the next tile along its path); it may always come up
//!   to the move's start: a robot follows another at the plan's spacing (less the show profile's
//!   `closed_loop.follow_slack_s`), and no robot is sent into a tile before those it depends on
//!   have left it or keep their distance; where the robot it waits for stands (held, not moving,
//!   or lagging its segment), a cap that would stop this one on a curve is moved off it
//!   (`off_curve`);
//! - while the robot is within `lag_margin_mm` of its segment's tail (it lags and would lose its
//!   line) and moving (it progressed in the last `still_s`), until it is `resume_margin_mm` ahead
//!   of the tail again;
//! - while the robot has not been seen for `stale_s` (the camera lost it), for at most
//!   `unseen_hold_max_s`: a robot the camera cannot find where it stands (never seen at its
//!   start, or a marker it cannot read there) would otherwise never move again; it then runs on
//!   its segment until it is seen, and whoever waits for it still waits to see it leave.
//!
//! A hold at a move's start is never placed where a U-turn code is shown, and is moved back from
//! a curve to the straight before it where that deadlocks nobody ([`hold_times`]).
//! The behind and unseen holds run on (at most `to_straight_s`) to a straight.
//!
//! The robots' program does not change: they follow their (held) segment.

use super::adg::{Adg, Tile};
use super::hold_back::{accept, Candidate};
use super::holds::HoldClock;
use super::pose_source::Observation;
use ozomapf_show::primitive::{normalize_deg, piece_at};
use ozomapf_show::pwl::Keyframes;
use ozomapf_show::show::AgentShow;
use ozomapf_show::Show;
use serde::Serialize;

/// The monitor's settings (docs/closed-loop.md).
#[derive(Clone, Debug, PartialEq)]
pub struct MonitorParams {
    /// The robots' body radius.
    pub radius_mm: f64,
    /// A tile counts as left when the body is this much clear of it.
    pub clear_mm: f64,
    /// A robot this close (along its path) to the next tile's planned point has left its tile.
    pub arrive_mm: f64,
    /// A robot this close to its segment's tail is held for.
    pub lag_margin_mm: f64,
    /// ... until it is this far ahead of the tail.
    pub resume_margin_mm: f64,
    /// A robot not seen for this long is held (and whoever waits for it waits on).
    pub stale_s: f64,
    /// ... for at most this long in a row (then it runs on until it is seen again).
    pub unseen_hold_max_s: f64,
    /// A robot held for lagging or not being seen runs on for at most this long until its head
    /// is on a straight piece.
    pub to_straight_s: f64,
    /// A robot that has not progressed for this long is not held for lagging.
    pub still_s: f64,
}

impl Default for MonitorParams {
    fn default() -> Self {
        MonitorParams {
            radius_mm: 15.0,
            clear_mm: 3.0,
            arrive_mm: 10.0,
            lag_margin_mm: 6.0,
            resume_margin_mm: 12.0,
            stale_s: 0.2,
            unseen_hold_max_s: 2.0,
            to_straight_s: 1.0,
            still_s: 0.6,
        }
    }
}

/// Why a robot's show time stands still (or `Running`).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum HoldReason {
    Running,
    /// Waiting for robot `on` to leave `tile`.
    Dependency {
        on: usize,
        tile: Tile,
    },
    /// Too close to its segment's tail.
    Behind,
    /// Not seen by the camera.
    Unseen,
    /// Its show has ended.
    End,
}

/// A robot's state as the monitor decided it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Hold {
    pub agent: usize,
    /// Its show time now.
    pub show_t_s: f64,
    /// Its show time runs up to this.
    pub cap_s: f64,
    pub held: bool,
    pub reason: HoldReason,
    /// Where the monitor places it along its path.
    pub s_mm: f64,
}

#[derive(Clone, Debug)]
struct Track {
    s_mm: f64,
    seen_s: Option<f64>,
    xy: [f64; 2],
    /// When it was last seen to make progress along its path (`PROGRESS_MM`).
    moved_s: f64,
    progress_mark_mm: f64,
    behind: bool,
    reason: HoldReason,
}

/// The monitor of one run.
pub struct Monitor {
    agents: Vec<AgentShow>,
    tile_mm: f64,
    pub adg: Adg,
    pub params: MonitorParams,
    tracks: Vec<Track>,
    clocks: Vec<HoldClock>,
    /// Per agent and dependency: seen satisfied (latched).
    satisfied: Vec<Vec<bool>>,
    /// Per agent and plan step, the show time a robot waiting to make that move is held at
    /// ([`hold_times`]).
    hold_at: Vec<Vec<f64>>,
    /// The show profile's `closed_loop.follow_slack_s`.
    follow_slack_s: f64,
}

impl Monitor {
    pub fn new(show: &Show, params: MonitorParams) -> Monitor {
        let n = show.agents.len();
        let adg = Adg::of_show(show);
        Monitor {
            hold_at: hold_times(show, &adg),
            follow_slack_s: show.profile.closed_loop.follow_slack_s,
            agents: show.agents.clone(),
            tile_mm: show.display.tile_mm,
            satisfied: adg.deps.iter().map(|d| vec![false; d.len()]).collect(),
            adg,
            params,
            tracks: vec![
                Track {
                    s_mm: 0.0,
                    seen_s: None,
                    xy: [0.0, 0.0],
                    moved_s: 0.0,
                    progress_mark_mm: 0.0,
                    behind: false,
                    reason: HoldReason::Running,
                };
                n
            ],
            clocks: vec![HoldClock::new(show.timeline.t_end_s); n],
        }
    }

    /// Brings agent `i`'s clock to wall time `t_s` and returns its show time.
    pub fn show_time(&mut self, i: usize, t_s: f64) -> f64 {
        if t_s < 0.0 {
            return t_s;
        }
        self.clocks.get_mut(i).map_or(t_s, |c| c.advance(t_s))
    }

    /// Whether every robot's show has reached its end.
    pub fn all_ended(&self) -> bool {
        self.clocks.iter().all(HoldClock::at_end)
    }

    /// Per agent, its time map so far (`[wall_t_s, show_t_s]` keyframes from wall time 0).
    pub fn time_maps(&self) -> Vec<Keyframes> {
        self.clocks.iter().map(HoldClock::map).collect()
    }

    /// Takes a frame's observations (of any robots) and decides every robot's hold at wall time
    /// `t_s` (when the decision takes effect).
    pub fn observe(&mut self, t_s: f64, frame: &[Observation]) -> Vec<Hold> {
        for i in 0..self.clocks.len() {
            self.clocks[i].advance(t_s.max(0.0));
        }
        let n = self.tracks.len();
        for o in frame.iter().filter(|o| o.visible && o.agent < n) {
            self.locate(o);
        }
        let step_s = self.adg.step_s;
        let mut holds = Vec::with_capacity(self.clocks.len());
        for j in 0..self.clocks.len() {
            let tau = self.clocks[j].show_s();
            let mut gate: Option<(f64, HoldReason)> = None;
            for d in 0..self.adg.deps[j].len() {
                let dep = self.adg.deps[j][d].clone();
                let at_s = dep.step as f64 * step_s;
                if self.satisfied[j][d] || at_s + step_s < tau - 1e-9 {
                    continue;
                }
                if self.has_left(dep.on, dep.tile, dep.leave_step, t_s) {
                    self.satisfied[j][d] = true;
                    continue;
                }
                // Until robot `on` is seen out of the tile, this one keeps the plan's spacing
                // behind it: its progress (in plan time, from where the camera sees both) at
                // most the plan's gap ahead of the other's, and at the least it may come up to
                // the move's (early) hold point.
                let gap_s = (dep.step - dep.leave_step) as f64 * step_s;
                let follow_s = tau + gap_s + self.follow_slack_s + self.progress_s(dep.on) - self.progress_s(j);
                let hold_at = self.hold_at[j].get(dep.step).copied().unwrap_or(at_s);
                let c = hold_at.max(follow_s.min(at_s + step_s));
                let stopped = self.clocks[dep.on].held()
                    || t_s - self.tracks[dep.on].moved_s > LEADER_STILL_S
                    || self.tracks[dep.on].behind;
                let hold_s = if stopped { off_curve(&self.agents[j], tau, c, hold_at, at_s + step_s) } else { c };
                if gate.as_ref().is_none_or(|(g, _)| hold_s < *g) {
                    gate = Some((hold_s, HoldReason::Dependency { on: dep.on, tile: dep.tile }));
                }
            }
            let a = &self.agents[j];
            let tr = &mut self.tracks[j];
            let fresh = tr.seen_s.is_some_and(|s| t_s - s <= self.params.stale_s);
            let unseen_s = t_s - tr.seen_s.unwrap_or(0.0);
            let ahead_of_tail = tr.s_mm - a.keyframes.tail.eval(tau);
            // Holding a robot that does not move (it lost its line) would only stop the others.
            let moving = t_s - tr.moved_s <= self.params.still_s;
            if fresh {
                if !moving {
                    tr.behind = false;
                } else if ahead_of_tail < self.params.lag_margin_mm {
                    tr.behind = true;
                } else if ahead_of_tail > self.params.resume_margin_mm {
                    tr.behind = false;
                }
            }
            let soon = straight_after(a, tau, self.params.to_straight_s);
            let (cap, reason) = if !fresh && unseen_s <= self.params.unseen_hold_max_s {
                (soon, HoldReason::Unseen)
            } else if fresh && tr.behind {
                (soon, HoldReason::Behind)
            } else if let Some((g, r)) = gate.clone() {
                (g, r)
            } else {
                (f64::INFINITY, HoldReason::End)
            };
            self.clocks[j].set_cap(gate.as_ref().map_or(cap, |(g, _)| cap.min(*g)));
            let c = &self.clocks[j];
            let reason = if c.at_end() {
                HoldReason::End
            } else if c.held() || matches!(reason, HoldReason::Unseen | HoldReason::Behind) {
                reason
            } else {
                HoldReason::Running
            };
            tr.reason = reason.clone();
            holds.push(Hold {
                agent: j,
                show_t_s: tau,
                cap_s: cap.min(a.keyframes.p.0.last().map_or(0.0, |k| k[0]).max(tau)),
                held: c.held(),
                reason,
                s_mm: tr.s_mm,
            });
        }
        holds
    }

    /// Where robot `i` was last seen, in plan time: when the plan has its point there. Where the
    /// plan stands still (a wait), or the robot stands within [`PROGRESS_MM`] of such a point,
    /// any time of that stretch fits: the robot's own show time, clamped to it.
    fn progress_s(&self, i: usize) -> f64 {
        let p = &self.agents[i].keyframes.p;
        let s = self.tracks[i].s_mm;
        let end = p.0.last().map_or(0.0, |k| k[0]);
        let lo = p.first_reach(s - PROGRESS_MM).unwrap_or(end);
        let hi = p.departure(s + PROGRESS_MM).or_else(|| p.first_reach(s + PROGRESS_MM)).unwrap_or(end).max(lo);
        let at = p.first_reach(s).unwrap_or(end).clamp(lo, hi);
        let tau = self.clocks[i].show_s();
        if hi - lo > 2.0 * PROGRESS_MM / PLAN_SPEED_MIN_MM_S {
            tau.clamp(lo, hi)
        } else {
            at
        }
    }

    /// Whether robot `i` has been seen out of `tile` after its visit that ends at plan step
    /// `leave_step`: past that visit along its path, and its body `clear_mm` clear of the tile.
    fn has_left(&self, i: usize, tile: Tile, leave_step: usize, t_s: f64) -> bool {
        let tr = &self.tracks[i];
        if !tr.seen_s.is_some_and(|s| t_s - s <= self.params.stale_s) {
            return false;
        }
        let p = &self.agents[i].keyframes.p;
        let visit_s = p.eval(leave_step as f64 * self.adg.step_s);
        // Near the next tile's planned point (where the plan has it in the next tile): out of
        // this one, even on an arc that hugs the corner next to it.
        if tr.s_mm >= p.eval((leave_step + 1) as f64 * self.adg.step_s) - self.params.arrive_mm {
            return true;
        }
        let t = self.tile_mm;
        let (x0, y0) = (tile[0] as f64 * t, tile[1] as f64 * t);
        let dx = (x0 - tr.xy[0]).max(tr.xy[0] - (x0 + t)).max(0.0);
        let dy = (y0 - tr.xy[1]).max(tr.xy[1] - (y0 + t)).max(0.0);
        tr.s_mm >= visit_s - 1.0 && dx.hypot(dy) >= self.params.radius_mm + self.params.clear_mm
    }

    /// Places a seen robot along its path: the nearest point, facing the way the robot faces,
    /// within what it can have driven since it was last placed and not beyond its segment's head.
    fn locate(&mut self, o: &Observation) {
        let i = o.agent;
        let a = &self.agents[i];
        let tau = self.clocks[i].show_s();
        let tr = &self.tracks[i];
        let since = tr.seen_s.map_or(1.0, |s| (o.t_s - s).max(0.0));
        let lo = (tr.s_mm - 4.0).max(a.s_min_mm);
        let hi = (tr.s_mm + 8.0 + 60.0 * since).min(a.keyframes.head.eval(tau) + 20.0).min(a.s_max_mm).max(lo);
        let mut best = (f64::INFINITY, tr.s_mm);
        let n = ((hi - lo) / 0.5).ceil() as usize;
        for k in 0..=n {
            let s = (lo + k as f64 * 0.5).min(hi);
            let Some(p) = piece_at(&a.path, s) else { break };
            let q = p.point_at(s);
            let turn = normalize_deg(o.heading_deg - p.heading_deg_at(s)).abs();
            let cost = (q[0] - o.x_mm).powi(2) + (q[1] - o.y_mm).powi(2) + if turn > 90.0 { 400.0 } else { 0.0 };
            if cost < best.0 {
                best = (cost, s);
            }
        }
        let tr = &mut self.tracks[i];
        tr.s_mm = best.1;
        if tr.s_mm - tr.progress_mark_mm >= PROGRESS_MM || tr.s_mm < tr.progress_mark_mm - PROGRESS_MM {
            tr.progress_mark_mm = tr.s_mm;
            tr.moved_s = o.t_s;
        }
        tr.seen_s = Some(o.t_s);
        tr.xy = [o.x_mm, o.y_mm];
    }
}

/// A robot waited for that has not progressed for this long, or whose show time is held, is taken
/// to stand: a follower's cap is then moved off a curve ([`off_curve`]).
const LEADER_STILL_S: f64 = 0.3;

/// Below this speed along the path the plan counts as standing (a wait), for [`Monitor::progress_s`].
const PLAN_SPEED_MIN_MM_S: f64 = 5.0;

/// Progress along the path that counts as moving (above the camera's noise).
const PROGRESS_MM: f64 = 3.0;

/// Where a held segment's head may stand: on a line piece, this far past its start, so that the
/// robot, stopping at the line end, stands straight and no longer counts as waiting on a turn
/// (the firmware's memory of a curve fades over 10 mm of straight line and is below its
/// threshold after 7 mm: docs/twin.md, the wait-on-turn noise).
pub const STRAIGHT_MM: f64 = 12.0;

/// Whether the head at `s` stands on piece `i` of the path, a straight one, at least
/// [`STRAIGHT_MM`] past the start of the run of straight pieces it belongs to (or on a run that
/// starts the path).
fn straight_piece(a: &AgentShow, i: usize, s: f64) -> bool {
    if a.path.get(i).is_none_or(|p| i > 0 && p.is_arc()) {
        return false;
    }
    let mut first = i;
    while first > 0 && !a.path[first - 1].is_arc() {
        first -= 1;
    }
    first == 0 || s - a.path[first].s0() >= STRAIGHT_MM
}

fn piece_index(a: &AgentShow, s: f64) -> usize {
    a.path.partition_point(|p| p.s1() <= s).min(a.path.len().saturating_sub(1))
}

/// The latest time not after `g` at which agent `a`'s head stands on a straight piece (while the
/// head stands still there, the latest time it does: holding there loses no time).
pub fn straight_before(a: &AgentShow, g: f64) -> f64 {
    let head = &a.keyframes.head;
    let mut s = head.eval(g);
    let mut i = piece_index(a, s);
    if straight_piece(a, i, s) {
        return g;
    }
    while i > 0 && !straight_piece(a, i, s) {
        i -= 1;
        s = s.min(a.path[i].s1());
    }
    head.departure(s).or_else(|| head.first_reach(s)).map_or(g, |t| t.min(g))
}

/// The first time from `tau` on, up to `within_s` later, at which agent `a`'s head stands on a
/// straight piece (`tau` when there is none that soon).
pub fn straight_after(a: &AgentShow, tau: f64, within_s: f64) -> f64 {
    let head = &a.keyframes.head;
    let s = head.eval(tau);
    let i = piece_index(a, s);
    if straight_piece(a, i, s) {
        return tau;
    }
    let long_straight = |p: &&ozomapf_show::primitive::Primitive| !p.is_arc() && p.s1() - p.s0() >= STRAIGHT_MM;
    let next = a.path.iter().skip(i + 1).find(long_straight).and_then(|p| head.first_reach(p.s0() + STRAIGHT_MM));
    next.filter(|t| *t >= tau && *t <= tau + within_s).unwrap_or(tau)
}

/// A follow cap `c` (at least the move's hold point `hold_s`, at most its end `end_s`) moved off a
/// curve: back to the straight before it where the robot has not passed that yet (never before the
/// hold point), else on to the next straight within the move; `c` where neither is possible.
fn off_curve(a: &AgentShow, tau: f64, c: f64, hold_s: f64, end_s: f64) -> f64 {
    let b = straight_before(a, c);
    if b >= c - 1e-9 {
        return c;
    }
    if b >= hold_s - 1e-9 && b >= tau - 1e-9 {
        return b;
    }
    straight_after(a, c, (end_s - c).max(0.0))
}

/// Per agent and plan step, the show time at which a robot waiting for a dependency of that move
/// is held ([`Monitor`]): the move's start, but
///
/// - never with a U-turn code shown (the robot would turn and drive back along its trail into
///   the tile behind): just before the code appears;
/// - nor with the head on a curve (a robot waiting at a line end on an arc is waiting on a turn
///   and may turn across its line: the twin's wait-on-turn noise; the show's own waits on turn
///   tiles are sharp corners for this): on the straight before the curve, as far back as that
///   deadlocks nobody ([`accept`]: the moves the hold keeps this robot from finishing are not
///   needed by the robots it waits for).
pub fn hold_times(show: &Show, adg: &Adg) -> Vec<Vec<f64>> {
    let step_s = adg.step_s;
    let mut at: Vec<Vec<f64>> = adg.tiles.iter().map(|t| (0..t.len()).map(|k| k as f64 * step_s).collect()).collect();
    let mut candidates = Vec::new();
    let mut earlier = Vec::new();
    for (j, a) in show.agents.iter().enumerate() {
        let mut steps: Vec<usize> = adg.deps[j].iter().map(|d| d.step).collect();
        steps.dedup();
        for k in steps {
            let g = k as f64 * step_s;
            let before_code = a.uturns.iter().filter(|u| u.from_s <= g && u.until_s > g).map(|u| u.from_s - 1e-3);
            let g = before_code.fold(g, f64::min);
            if let Some(h) = at[j].get_mut(k) {
                *h = g;
            }
            let g2 = straight_before(a, g);
            if g2 < g - 1e-9 {
                let first_blocked = ((g2 / step_s) + 1e-6).floor().max(0.0) as usize;
                candidates.push(Candidate { agent: j, step: k, first_blocked });
                earlier.push(g2);
            }
        }
    }
    for ((c, ok), g2) in candidates.iter().zip(accept(adg, &candidates)).zip(earlier) {
        if ok {
            at[c.agent][c.step] = g2;
        }
    }
    at
}
