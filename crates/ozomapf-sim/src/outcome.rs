//! The referee: decides each run's outcome from what can be observed (the robots' poses, their
//! contacts, what lies under their sensors, where each robot's own line is drawn, and what a
//! watcher sees a robot do: it turns round, it drives over a bar without reading it, the speed it
//! sets from the colour it reads), never from the noise that was drawn.
//!
//! - **Success**: when the show has ended and `settle_s` more has passed, every robot's body
//!   centre is within `goal_tolerance_mm` of its goal tile's centre.
//! - Otherwise the robots off their goal have failed. The referee watches every robot all run
//!   long for *episodes*: it faces the wrong way on its own path (heading more than
//!   `wrong_heading_deg` off the path's direction, within `on_path_mm` of the path), or it has
//!   left its path (more than `off_path_mm`) with a line under its sensors, or, after it has
//!   started, it stands still on its line on its segment while the segment's head is more than
//!   `stand_margin_mm` ahead (it does not follow the line under it), for longer than
//!   `incorrect_s`; or no line is under its sensors while its own segment is more than
//!   `lost_margin_mm` away, for longer than `lost_s`; or it is blocked against another robot
//!   for longer than `collision_block_s`. An episode ends when the robot is back to normal (on
//!   its path, facing along it, on a line, near its segment, not standing) for `recover_s`: a
//!   robot that recovers is not a failure, and its episode is forgotten. A failed robot's
//!   failure is its first episode that never ended (else "ended off its goal", at the end), and
//!   the run's failure is the failed robot whose failure began first.
//! - It also keeps per robot the detections that went wrong (a bar driven over unread, a colour
//!   read at a bar that its own line does not show there, a wait on a turn that left it across
//!   its line) and when the robot was back on its segment ([`crate::causes`]). The failure is
//!   put down to its first cause after which the robot was never back on its segment, however
//!   much later (counted from the next correct reading for a detection error, from the end of
//!   a contact for a contact), and classified as the paper does (Table 4):
//!   - **collision**: the robot was blocked against another, or that cause is a contact (a line
//!     lost, a detour or a stand after a bump or a push);
//!   - **incorrect detection**: that cause is a detection error, or, with no such cause, the
//!     robot faces the wrong way on its path (a U-turn code missed or doubled, a wrong
//!     direction taken, a wrong orientation after a wait), left its path on a line, or stands
//!     on its line;
//!   - **lost line**: neither came first.
//!
//! Where a robot is on its own path is tracked continuously (the nearest point of its path near
//! where it was; where the way out and the way back of a U-turn overlap, the one nearer to where
//! the robot should be, half a trail behind the planned position).

use crate::causes::{Cause, CauseLog};
use crate::classify::{classify, is_line};
use crate::collision::{Blocked, ContactSpan};
use crate::drive::Pose;
use crate::sensors::Reading;
use crate::shapes::nearest_s;
use ozomapf_program::Color;
use ozomapf_show::primitive::{normalize_deg, piece_at};
use ozomapf_show::segment::{Band, SegmentEnds};
use ozomapf_show::{Point, Show};
use serde::{Deserialize, Serialize};

/// What a watcher sees of a robot's detections, per robot, at a look: when it last drove over a
/// bar without reading it (its speed does not change there), when a wait on a turn last left it
/// turned across its line (if it has not found its line again since), and the program's last
/// colour reading (when, the colour, whether a line was under the line sensors: a reading at a
/// bar, seen in the speed it drives at after the bar). `-inf`: never.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Marks {
    pub missed_bar_s: f64,
    pub misoriented_s: f64,
    pub read_s: f64,
    pub read: Color,
    pub read_on_line: bool,
}

impl Default for Marks {
    fn default() -> Self {
        Marks::NONE
    }
}

impl Marks {
    /// No detection went wrong, no colour read.
    pub const NONE: Marks = Marks {
        missed_bar_s: f64::NEG_INFINITY,
        misoriented_s: f64::NEG_INFINITY,
        read_s: f64::NEG_INFINITY,
        read: Color::White,
        read_on_line: false,
    };

    /// The marks the firmware keeps.
    pub fn of(fw: &crate::firmware::Firmware) -> Marks {
        Marks {
            missed_bar_s: fw.last_missed_s,
            misoriented_s: fw.last_misoriented_s,
            read_s: fw.last_read_s,
            read: fw.last_read,
            read_on_line: fw.last_read_on_line,
        }
    }
}

/// The referee's thresholds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JudgeParams {
    /// Success: every body centre this close to its goal tile's centre (12 mm).
    pub goal_tolerance_mm: f64,
    /// How long after the show's end the run goes on (2 s).
    pub settle_s: f64,
    /// A pair blocked against each other this long is a collision (1 s).
    pub collision_block_s: f64,
    /// No line under the sensors, the own segment away, this long: lost line (1.5 s).
    pub lost_s: f64,
    /// "Away": farther than this from the visible part of the own path (12 mm).
    pub lost_margin_mm: f64,
    /// Facing wrong, or off the path on a line, this long: incorrect detection (1 s).
    pub incorrect_s: f64,
    /// "Facing wrong": more than this off the path's direction (100 deg) ...
    pub wrong_heading_deg: f64,
    /// ... while within this of the path (10 mm).
    pub on_path_mm: f64,
    /// "Off the path": farther than this from it (12 mm).
    pub off_path_mm: f64,
    /// Standing still on its line with its segment's head this far ahead of its body centre,
    /// for longer than `incorrect_s`: it does not follow its line (20 mm: the line sensors' 8 mm
    /// plus 12 mm).
    pub stand_margin_mm: f64,
    /// How often the referee looks (s).
    pub observe_dt_s: f64,
    /// An episode ends when the robot has been back to normal this long (0.5 s).
    pub recover_s: f64,
    /// A colour read at a bar is right when its line shows it within this of the body centre
    /// along its path (15 mm, the body's radius: the referee does not know exactly where the
    /// colour sensor is), white when its segment ends within this ahead of the centre.
    pub read_window_mm: f64,
}

impl Default for JudgeParams {
    fn default() -> Self {
        JudgeParams {
            goal_tolerance_mm: 12.0,
            settle_s: 2.0,
            collision_block_s: 1.0,
            lost_s: 1.5,
            lost_margin_mm: 12.0,
            incorrect_s: 1.0,
            wrong_heading_deg: 100.0,
            on_path_mm: 10.0,
            off_path_mm: 12.0,
            stand_margin_mm: 20.0,
            observe_dt_s: 0.02,
            recover_s: 0.5,
            read_window_mm: 15.0,
        }
    }
}

/// A robot that moved less than this since it began to stand stands still (mm).
const STILL_MM: f64 = 2.0;
/// A robot that has come this far from where it was first seen has started (mm).
const STARTED_MM: f64 = 5.0;

/// The failure classes (the paper's Table 4: collision and incorrect detection; and lost line).
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FailureClass {
    Collision,
    IncorrectDetection,
    LostLine,
}

/// How a run ended.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum Outcome {
    Success,
    Failure { class: FailureClass, robot: usize, t_s: f64, x_mm: f64, y_mm: f64, detail: String },
}

impl Outcome {
    pub fn is_success(&self) -> bool {
        matches!(self, Outcome::Success)
    }
    pub fn class(&self) -> Option<FailureClass> {
        match self {
            Outcome::Success => None,
            Outcome::Failure { class, .. } => Some(*class),
        }
    }
}

#[derive(Clone, Debug)]
struct Event {
    class: FailureClass,
    robot: usize,
    t_s: f64,
    at: Point,
    detail: String,
}

#[derive(Copy, Clone, Debug, Default)]
struct Since {
    t_s: f64,
    at: Point,
    on: bool,
}

impl Since {
    /// Keeps the time the condition began; true once it has held for longer than `limit_s`.
    fn hold(&mut self, cond: bool, t_s: f64, at: Point, limit_s: f64) -> bool {
        if !cond {
            self.on = false;
            return false;
        }
        if !self.on {
            *self = Since { t_s, at, on: true };
        }
        t_s - self.t_s > limit_s
    }
}

#[derive(Clone, Debug, Default)]
struct Watch {
    s_mm: f64,
    lost: Since,
    wrong_heading: Since,
    off_path: Since,
    still: Since,
    /// Where it was first seen, and whether it has left there since.
    start: Option<Point>,
    started: bool,
    normal: Since,
    /// The robot's current episode (from which it has not recovered yet).
    open: Option<Event>,
    /// Episodes it recovered from.
    recovered: u32,
    /// From t = 0 on: how far its body centre was ahead of its segment's head, and behind its
    /// tail, at most (along its path, mm; negative: never).
    ahead_mm: f64,
    behind_mm: f64,
    /// Its marks at the last look (a change is a new detection).
    marks: Marks,
    /// Its detection errors and when it was back on its segment.
    causes: CauseLog,
}

/// What the referee saw of one robot (diagnostics; the outcome is decided from the same).
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct RobotWatch {
    /// Episodes the robot recovered from.
    pub recovered: u32,
    /// From t = 0 on: the most its body centre was ahead of its segment's head, and behind its
    /// segment's tail, along its path (mm; negative when it never was).
    pub ahead_mm: f64,
    pub behind_mm: f64,
}

/// The referee of one run over a show.
pub struct Referee<'a> {
    show: &'a Show,
    params: JudgeParams,
    watch: Vec<Watch>,
    /// The colours the robots read on the segment's bands (tail, middle, head).
    bands: [Color; 3],
}

impl<'a> Referee<'a> {
    pub fn new(show: &'a Show, params: JudgeParams) -> Referee<'a> {
        let n = show.agents.len();
        let w = Watch { ahead_mm: f64::NEG_INFINITY, behind_mm: f64::NEG_INFINITY, ..Watch::default() };
        let c = &show.colors;
        let bands = [classify(c.tail), classify(c.middle), classify(c.head)];
        Referee { show, params, watch: vec![w; n], bands }
    }

    /// What the referee saw of robot `i`.
    pub fn robot_watch(&self, i: usize) -> RobotWatch {
        let w = &self.watch[i];
        RobotWatch { recovered: w.recovered, ahead_mm: w.ahead_mm, behind_mm: w.behind_mm }
    }

    pub fn params(&self) -> &JudgeParams {
        &self.params
    }

    /// Looks at robot `i` at `t_s`; `marks`: what its detections show now ([`Marks`]).
    pub fn observe(&mut self, i: usize, t_s: f64, pose: &Pose, reading: &Reading, ends: &SegmentEnds, marks: &Marks) {
        let agent = &self.show.agents[i];
        let p = [pose.x_mm, pose.y_mm];
        let w = &mut self.watch[i];
        let s_ref = (ends.black_red + ends.blue_black) / 2.0;
        // Where it is on its own path: the nearest point near where it was.
        let (lo, hi) = (w.s_mm - 20.0, w.s_mm + 40.0);
        let mut best: Option<(f64, f64, usize)> = None;
        for (k, prim) in agent.path.iter().enumerate() {
            if prim.s1() < lo || prim.s0() > hi {
                continue;
            }
            let (s, d) = nearest_s(prim, p);
            if s < lo || s > hi {
                continue;
            }
            let better = match best {
                None => true,
                Some((bs, bd, _)) => d < bd - 1.0 || (d <= bd + 1.0 && (s - s_ref).abs() < (bs - s_ref).abs()),
            };
            if better {
                best = Some((s, d, k));
            }
        }
        let (s, d_own, k) = best.unwrap_or((w.s_mm, f64::INFINITY, 0));
        w.s_mm = s;
        let path_heading = agent.path.get(k).map_or(0.0, |x| x.heading_deg_at(s));
        let heading_err = normalize_deg(pose.heading_deg() - path_heading).abs();
        let sees_line = reading.any_line() || is_line(reading.color);
        let s_vis = s.clamp(ends.tail, ends.head.max(ends.tail));
        let d_vis = if (s - s_vis).abs() < 1e-9 {
            d_own
        } else {
            piece_at(&agent.path, s_vis).map_or(f64::INFINITY, |x| crate::shapes::dist(x.point_at(s_vis), p))
        };
        let pr = &self.params;
        let lost = w.lost.hold(!sees_line && d_vis > pr.lost_margin_mm, t_s, p, pr.lost_s);
        let wrong =
            w.wrong_heading.hold(d_own < pr.on_path_mm && heading_err > pr.wrong_heading_deg, t_s, p, pr.incorrect_s);
        let off = w.off_path.hold(d_own > pr.off_path_mm && sees_line, t_s, p, pr.incorrect_s);
        // Standing on its line: it began to stand still (within 2 mm) on its path, a line under
        // its line sensors (not only its colour sensor: then it has driven off its line), after it
        // has started (a robot that has not left its start has not started), its body centre on its segment (not behind its tail: a robot that fell behind
        // stands at the end of its line) and the segment's head more than `stand_margin_mm`
        // ahead (a robot waiting at its segment's head stands the line sensors' 8 mm behind it),
        // and has not moved since.
        let start = *w.start.get_or_insert(p);
        w.started |= crate::shapes::dist(start, p) > STARTED_MM;
        let still = if w.still.on {
            crate::shapes::dist(w.still.at, p) < STILL_MM
        } else {
            w.started
                && reading.any_line()
                && d_own < pr.on_path_mm
                && s >= ends.tail
                && ends.head - s > pr.stand_margin_mm
        };
        let stands = w.still.hold(still, t_s, p, pr.incorrect_s);
        if t_s >= 0.0 && d_own < pr.on_path_mm {
            w.ahead_mm = w.ahead_mm.max(s - ends.head);
            w.behind_mm = w.behind_mm.max(ends.tail - s);
        }
        let normal = sees_line
            && d_own < pr.on_path_mm
            && heading_err <= pr.wrong_heading_deg
            && d_vis <= pr.lost_margin_mm
            && !w.lost.on
            && !w.wrong_heading.on
            && !w.off_path.on
            && !w.still.on;
        let at_code = agent.uturns.iter().any(|u| (u.s_mm - s).abs() <= pr.read_window_mm);
        detections(w, marks, p, s, ends, &self.bands, if at_code { None } else { Some(pr.read_window_mm) });
        // Back on its segment: normal, its body centre between the segment's tail and head.
        w.causes.look(t_s, normal && s >= ends.tail && s <= ends.head);
        let recovered = w.normal.hold(normal, t_s, p, pr.recover_s);
        if recovered && w.open.as_ref().is_some_and(|e| e.class != FailureClass::Collision) {
            w.open = None;
            w.recovered += 1;
        }
        if w.open.is_some() {
            return;
        }
        let event = if wrong {
            Some((
                FailureClass::IncorrectDetection,
                w.wrong_heading,
                format!("faces {heading_err:.0} deg off its path"),
            ))
        } else if off {
            let whose = match reading.owner_line.or(reading.owner_color) {
                Some(j) if j != i => format!("robot {j}'s line"),
                Some(_) => "a piece of its own line".to_string(),
                None => "a line".to_string(),
            };
            Some((
                FailureClass::IncorrectDetection,
                w.off_path,
                format!("left its path ({d_own:.0} mm off) onto {whose}"),
            ))
        } else if stands {
            let began = w.still.t_s;
            Some((
                FailureClass::IncorrectDetection,
                w.still,
                format!("stood on its line from {began:.2} s while its segment moved on (it did not follow it)"),
            ))
        } else if lost {
            Some((FailureClass::LostLine, w.lost, format!("no line under its sensors, its segment {d_vis:.0} mm away")))
        } else {
            None
        };
        if let Some((class, since, detail)) = event {
            w.open = Some(Event { class, robot: i, t_s: since.t_s, at: since.at, detail });
        }
    }

    /// Two robots blocked against each other: an episode of each (one that does not end).
    pub fn collision(&mut self, b: &Blocked) {
        for (i, j) in [(b.a, b.b), (b.b, b.a)] {
            let Some(w) = self.watch.get_mut(i) else { continue };
            if w.open.as_ref().is_some_and(|e| e.class == FailureClass::Collision) {
                continue;
            }
            // Blocked: that is what the robot's failure, if any, began with.
            if w.open.as_ref().is_none_or(|e| e.t_s > b.since_s) {
                w.open = Some(Event {
                    class: FailureClass::Collision,
                    robot: i,
                    t_s: b.since_s,
                    at: b.at,
                    detail: format!("blocked against robot {j}"),
                });
            }
        }
    }

    /// The outcome at the end of the run: `contacts` every contact of the run.
    pub fn outcome(&self, poses: &[Pose], readings: &[Reading], t_s: f64, contacts: &[ContactSpan]) -> Outcome {
        let tile = self.show.display.tile_mm;
        let pr = &self.params;
        let mut decided: Option<Event> = None;
        for (i, (a, pose)) in self.show.agents.iter().zip(poses).enumerate() {
            let g = [(a.goal.x as f64 + 0.5) * tile, (a.goal.y as f64 + 0.5) * tile];
            let d = crate::shapes::dist(g, [pose.x_mm, pose.y_mm]);
            if d <= pr.goal_tolerance_mm {
                continue;
            }
            let e = self.failure_of(i, d, pose, readings.get(i), t_s, contacts);
            if decided.as_ref().is_none_or(|x| e.t_s < x.t_s) {
                decided = Some(e);
            }
        }
        match decided {
            None => Outcome::Success,
            Some(e) => Outcome::Failure {
                class: e.class,
                robot: e.robot,
                t_s: e.t_s,
                x_mm: e.at[0],
                y_mm: e.at[1],
                detail: e.detail,
            },
        }
    }

    /// The failure of robot `i`, which ended `d_mm` from its goal: its open episode (or, with
    /// none, its end off its goal), put down to the first cause still live when it began
    /// ([`CauseLog::first_live`]): a contact makes it a collision, a detection error an incorrect
    /// detection; a lost line with neither stays a lost line.
    fn failure_of(
        &self,
        i: usize,
        d_mm: f64,
        pose: &Pose,
        reading: Option<&Reading>,
        t_end_s: f64,
        contacts: &[ContactSpan],
    ) -> Event {
        let ended = format!("ended {d_mm:.0} mm from its goal");
        let w = &self.watch[i];
        if let Some(e) = w.open.as_ref().filter(|e| e.class == FailureClass::Collision) {
            return Event { detail: format!("{}, {ended}", e.detail), ..e.clone() };
        }
        let began_s = w.open.as_ref().map_or(t_end_s, |e| e.t_s);
        let then = w.open.as_ref().map_or_else(String::new, |e| format!(", then {}", e.detail));
        let cause = w.causes.first_live(i, began_s, contacts, self.params.observe_dt_s);
        match cause {
            Some(Cause::Contact(c)) => {
                let j = c.other(i).unwrap_or(i);
                Event {
                    class: FailureClass::Collision,
                    robot: i,
                    t_s: c.from_s,
                    at: c.at,
                    detail: format!("touched robot {j} at {:.2} s{then}; {ended}", c.from_s),
                }
            }
            Some(Cause::Detection(d)) => Event {
                class: FailureClass::IncorrectDetection,
                robot: i,
                t_s: d.t_s,
                at: d.at,
                detail: format!("{} at {:.2} s{then}; {ended}", d.what, d.t_s),
            },
            None => match &w.open {
                Some(e) => Event { detail: format!("{}; {ended}", e.detail), ..e.clone() },
                None => {
                    // No episode and no cause: it stopped short of its goal.
                    let line = reading.is_some_and(|r| r.any_line() || is_line(r.color));
                    Event {
                        class: if line { FailureClass::IncorrectDetection } else { FailureClass::LostLine },
                        robot: i,
                        t_s: t_end_s,
                        at: [pose.x_mm, pose.y_mm],
                        detail: ended,
                    }
                }
            },
        }
    }
}

/// The detections robot's marks show since the last look: a bar driven over unread, a wait on a
/// turn that left it across its line, a colour read at a bar (on a line, from t = 0 on) that is
/// wrong or right for its line ([`reads_right`]) where its body centre is now, `s`; `window_mm`
/// `None` where no reading is judged (on its U-turn code, which shows other colours).
fn detections(
    w: &mut Watch,
    marks: &Marks,
    p: Point,
    s: f64,
    ends: &SegmentEnds,
    bands: &[Color; 3],
    window_mm: Option<f64>,
) {
    let seen = std::mem::replace(&mut w.marks, *marks);
    if marks.missed_bar_s > seen.missed_bar_s {
        w.causes.error(marks.missed_bar_s, p, "drove over a bar without reading it".into());
    }
    if marks.misoriented_s.is_finite() && marks.misoriented_s != seen.misoriented_s {
        w.causes.error(marks.misoriented_s, p, "stood across its line after a wait on a turn".into());
    }
    // Before the show starts (t < 0: the start flash, when every point is red) there is no bar.
    let Some(window_mm) = window_mm else { return };
    if marks.read_s > seen.read_s && marks.read_on_line && marks.read_s >= 0.0 {
        if reads_right(marks.read, s, ends, bands, window_mm) {
            w.causes.correct_reading(marks.read_s);
        } else {
            let own = Band::of(s + window_mm / 2.0, ends).map_or(Color::White, |b| bands[b as usize]);
            let what = format!("read {} at a bar where its line is {}", marks.read.name(), own.name());
            w.causes.error(marks.read_s, p, what);
        }
    }
}

/// Whether `color`, read at a bar by a robot whose body centre is at `s` along its path, is a
/// colour its line shows there: a band's colour somewhere under its body (within `window_mm` of
/// `s`: the referee does not know exactly where the colour sensor is), or white where its
/// segment does not reach on under the front half of its body (where the sensors are).
fn reads_right(color: Color, s: f64, ends: &SegmentEnds, bands: &[Color; 3], window_mm: f64) -> bool {
    if color == Color::White {
        return s < ends.tail || s + window_mm > ends.head;
    }
    Band::ALL.iter().zip(bands).any(|(b, c)| {
        let (a, z) = b.range(ends);
        *c == color && a < z && a <= s + window_mm && z >= s - window_mm
    })
}

#[cfg(test)]
mod tests {
    //! Hand-made runs: two robots driving along two parallel rows, their poses and readings
    //! written by the test, what goes wrong chosen per test.
    use super::*;
    use crate::collision::ContactSpan;
    use ozomapf_core::{Agent, Cell, Grid, Instance, Plan};
    use ozomapf_program::Color;
    use ozomapf_show::{compile, Profile};

    fn two_rows() -> Show {
        let agents =
            (0..2).map(|i| Agent { name: format!("a{i}"), start: Cell::new(0, i), goal: Cell::new(5, i) }).collect();
        let instance = Instance { title: "rows".into(), grid: Grid::open(6, 2), agents };
        let plan = Plan::from_cells((0..2).map(|i| (0..6).map(|x| Cell::new(x, i)).collect()).collect());
        compile(&instance, &plan, &Profile::default()).expect("show")
    }

    const ON_LINE: Reading = Reading { line_mask: 0b0011100, color: Color::Black, owner_line: None, owner_color: None };
    const NO_LINE: Reading = Reading { line_mask: 0, color: Color::White, owner_line: None, owner_color: None };

    /// Where a robot riding its segment 8 mm behind the planned position is at `t_s`.
    fn riding(show: &Show, i: usize, t_s: f64) -> Pose {
        lagging(show, i, t_s, 8.0)
    }

    /// Where a robot riding its segment `lag_mm` behind the planned position is at `t_s`.
    fn lagging(show: &Show, i: usize, t_s: f64, lag_mm: f64) -> Pose {
        let a = &show.agents[i];
        let s = (a.keyframes.p.eval(t_s) - lag_mm).max(0.0);
        let prim = piece_at(&a.path, s).expect("piece");
        let q = prim.point_at(s);
        Pose { x_mm: q[0], y_mm: q[1], theta_rad: prim.heading_deg_at(s).to_radians() }
    }

    /// Runs the referee over a whole run: `robot(i, t)` gives each robot's pose and reading;
    /// `marks[i]` robot i's detections, each seen from its time on (a mark in the future is
    /// not seen yet).
    fn judge(
        show: &Show,
        contacts: &[ContactSpan],
        marks: &[Vec<Marks>],
        blocked: Option<Blocked>,
        robot: impl Fn(usize, f64) -> (Pose, Reading),
    ) -> Outcome {
        let mut r = Referee::new(show, JudgeParams::default());
        let dt = r.params().observe_dt_s;
        let t_stop = show.timeline.t_end_s + r.params().settle_s;
        let steps = (t_stop / dt).ceil() as usize;
        let mut last = vec![(riding(show, 0, 0.0), ON_LINE); show.agents.len()];
        for k in 0..=steps {
            let t = k as f64 * dt;
            for (i, l) in last.iter_mut().enumerate() {
                *l = robot(i, t);
                let m = marks.get(i).map_or(Marks::NONE, |m| seen_at(m, t));
                r.observe(i, t, &l.0, &l.1, &show.agents[i].keyframes.at(t.min(show.timeline.t_end_s)), &m);
            }
            if let Some(b) = blocked.filter(|b| (t - b.since_s - 1.1).abs() < dt / 2.0) {
                r.collision(&b);
            }
        }
        let poses: Vec<Pose> = last.iter().map(|l| l.0).collect();
        let readings: Vec<Reading> = last.iter().map(|l| l.1).collect();
        r.outcome(&poses, &readings, t_stop, contacts)
    }

    /// What a robot's detections show at `t_s`: each kind's latest mark that is not in the future.
    fn seen_at(marks: &[Marks], t_s: f64) -> Marks {
        let mut m = Marks::NONE;
        for x in marks {
            if x.missed_bar_s <= t_s {
                m.missed_bar_s = m.missed_bar_s.max(x.missed_bar_s);
            }
            if x.misoriented_s <= t_s {
                m.misoriented_s = m.misoriented_s.max(x.misoriented_s);
            }
            if x.read_s <= t_s && x.read_s > m.read_s {
                (m.read_s, m.read, m.read_on_line) = (x.read_s, x.read, x.read_on_line);
            }
        }
        m
    }

    /// A colour read at a bar at `t_s`.
    fn read(t_s: f64, color: Color) -> Marks {
        Marks { read_s: t_s, read: color, read_on_line: true, ..Marks::NONE }
    }

    /// A robot that drove over a bar unread at `t_s`.
    fn bar(t_s: f64) -> Vec<Marks> {
        vec![Marks { missed_bar_s: t_s, ..Marks::NONE }]
    }

    /// No marks.
    fn none() -> Vec<Marks> {
        Vec::new()
    }

    fn failure(o: &Outcome) -> (FailureClass, usize, f64) {
        match o {
            Outcome::Failure { class, robot, t_s, .. } => (*class, *robot, *t_s),
            Outcome::Success => panic!("a success"),
        }
    }

    /// Stands still from `t0_s` on, where it was then, reading `reading`.
    fn stuck(show: &Show, i: usize, t_s: f64, t0_s: f64, reading: Reading) -> (Pose, Reading) {
        if t_s < t0_s {
            (riding(show, i, t_s), ON_LINE)
        } else {
            (riding(show, i, t0_s), reading)
        }
    }

    #[test]
    fn robots_riding_their_segments_succeed() {
        let show = two_rows();
        let o = judge(&show, &[], &[none(), none()], None, |i, t| (riding(&show, i, t), ON_LINE));
        // At the end the robots stand 8 mm short of the goal centre, within the tolerance.
        assert_eq!(o, Outcome::Success);
    }

    #[test]
    fn a_robot_that_stops_loses_its_line() {
        let show = two_rows();
        let o = judge(&show, &[], &[none(), none()], None, |i, t| {
            if i == 1 {
                stuck(&show, i, t, 3.0, NO_LINE)
            } else {
                (riding(&show, i, t), ON_LINE)
            }
        });
        let (class, robot, t) = failure(&o);
        assert_eq!((class, robot), (FailureClass::LostLine, 1));
        // It began when the tail of its segment (the trail of the last 1.2 s) had passed it by
        // 12 mm: it stopped 8 mm behind the planned position at 3 s, so 1.2 s + 4 mm later.
        assert!((t - 4.32).abs() < 0.05, "{t}");
    }

    #[test]
    fn a_recovered_robot_is_no_failure_and_the_failed_one_is_named() {
        let show = two_rows();
        // Robot 0 loses its line from 1 to 3.5 s (an episode: longer than lost_s), then rides
        // on to its goal; robot 1 turns round at 6 s (a doubled U-turn, say) and stays.
        let o = judge(&show, &[], &[none(), none()], None, |i, t| {
            if i == 0 {
                let mut p = riding(&show, 0, t);
                if (1.0..3.5).contains(&t) {
                    p.y_mm += 20.0;
                    return (p, NO_LINE);
                }
                (p, ON_LINE)
            } else {
                let (mut p, r) = stuck(&show, 1, t, 6.0, ON_LINE);
                if t >= 6.0 {
                    p.theta_rad += std::f64::consts::PI;
                }
                (p, r)
            }
        });
        let (class, robot, t) = failure(&o);
        assert_eq!((class, robot), (FailureClass::IncorrectDetection, 1));
        assert!((t - 6.0).abs() < 0.05, "{t}");
        let Outcome::Failure { detail, .. } = o else { unreachable!() };
        assert!(detail.contains("faces 180 deg off its path"), "{detail}");
    }

    #[test]
    fn a_bumped_robot_that_loses_its_line_is_a_collision() {
        let show = two_rows();
        // Robot 1 touches robot 0 at 4 s for 0.2 s; robot 0 is pushed off and loses the line.
        let bump = ContactSpan { a: 0, b: 1, from_s: 4.0, to_s: 4.2, at: [150.0, 52.0], blocked: false };
        let push = |i: usize, t: f64| {
            if i == 0 && t >= 4.1 {
                let mut p = riding(&show, 0, 4.1);
                p.y_mm -= 18.0;
                (p, NO_LINE)
            } else {
                (riding(&show, i, t), ON_LINE)
            }
        };
        let o = judge(&show, &[bump], &[none(), none()], None, push);
        let (class, robot, t) = failure(&o);
        assert_eq!((class, robot, t), (FailureClass::Collision, 0, 4.0));
        // The same failure without the contact is a lost line.
        let o = judge(&show, &[], &[none(), none()], None, push);
        assert_eq!(failure(&o).0, FailureClass::LostLine);
        // A contact long before it is not its cause.
        let early = ContactSpan { from_s: 0.5, to_s: 0.6, ..bump };
        let o = judge(&show, &[early], &[none(), none()], None, push);
        assert_eq!(failure(&o).0, FailureClass::LostLine);
    }

    #[test]
    fn a_wedged_robot_is_a_collision() {
        let show = two_rows();
        // Robot 1 is held from 5 s on against robot 0, on its line, never reaching its goal.
        let b = Blocked { a: 0, b: 1, since_s: 5.0, at: [200.0, 52.0] };
        let wedge = ContactSpan { a: 0, b: 1, from_s: 5.0, to_s: 20.0, at: b.at, blocked: true };
        let hold =
            |i: usize, t: f64| if i == 1 { stuck(&show, 1, t, 5.0, ON_LINE) } else { (riding(&show, i, t), ON_LINE) };
        let o = judge(&show, &[wedge], &[none(), none()], Some(b), hold);
        assert_eq!(failure(&o), (FailureClass::Collision, 1, 5.0));
        // Without the block event, the contact alone decides it.
        let o = judge(&show, &[wedge], &[none(), none()], None, hold);
        assert_eq!(failure(&o).0, FailureClass::Collision);
    }

    /// Robot 1 stops at 3 s where it is and loses its line; robot 0 rides on.
    fn robot_1_stops(show: &Show) -> impl Fn(usize, f64) -> (Pose, Reading) + '_ {
        |i, t| if i == 1 { stuck(show, 1, t, 3.0, NO_LINE) } else { (riding(show, i, t), ON_LINE) }
    }

    #[test]
    fn a_bar_driven_over_unread_then_a_lost_line_is_an_incorrect_detection() {
        let show = two_rows();
        let stop = robot_1_stops(&show);
        let o = judge(&show, &[], &[none(), bar(2.5)], None, &stop);
        let (class, robot, t) = failure(&o);
        assert_eq!((class, robot), (FailureClass::IncorrectDetection, 1));
        // The failure began with the bar, where the robot was then.
        assert!((t - 2.5).abs() < 1e-9, "{t}");
        let Outcome::Failure { detail, .. } = o else { unreachable!() };
        assert!(detail.contains("without reading it at 2.50 s, then no line"), "{detail}");
        // However much later (the line is lost at 4.3 s), as long as no correct reading came in
        // between; a bar missed by the other robot, which rides on, is not the cause.
        let o = judge(&show, &[], &[none(), bar(0.2)], None, &stop);
        assert_eq!(failure(&o).0, FailureClass::IncorrectDetection);
        let o = judge(&show, &[], &[bar(2.5), none()], None, &stop);
        assert_eq!(failure(&o).0, FailureClass::LostLine);
        // Recovered: a correct reading at the next bar (its line is blue at its front, riding
        // 8 mm behind the planned position) while back on its segment: then it is a lost line.
        let fixed = vec![Marks { missed_bar_s: 1.0, ..Marks::NONE }, read(1.5, Color::Blue)];
        let o = judge(&show, &[], &[none(), fixed], None, &stop);
        assert_eq!(failure(&o).0, FailureClass::LostLine);
    }

    #[test]
    fn a_wrong_colour_read_at_a_bar_then_a_lost_line_is_an_incorrect_detection() {
        let show = two_rows();
        let stop = robot_1_stops(&show);
        // Green is no colour of its line: a misread (or the colour sensor off its line).
        let o = judge(&show, &[], &[none(), vec![read(2.0, Color::Green)]], None, &stop);
        let Outcome::Failure { class, robot, detail, .. } = o else { panic!("a success") };
        assert_eq!((class, robot), (FailureClass::IncorrectDetection, 1));
        assert!(detail.contains("read green at a bar where its line is blue at 2.00 s"), "{detail}");
        // Its line's own colour is a correct reading; a colour read at a line end (no line under
        // the line sensors) is none at a bar.
        let o = judge(&show, &[], &[none(), vec![read(2.0, Color::Blue)]], None, &stop);
        assert_eq!(failure(&o).0, FailureClass::LostLine);
        let end = Marks { read_on_line: false, ..read(2.0, Color::Green) };
        let o = judge(&show, &[], &[none(), vec![end]], None, &stop);
        assert_eq!(failure(&o).0, FailureClass::LostLine);
        // Set right at the next bar while on its segment: recovered, a lost line.
        let fixed = vec![read(1.0, Color::Green), read(1.5, Color::Blue)];
        let o = judge(&show, &[], &[none(), fixed], None, &stop);
        assert_eq!(failure(&o).0, FailureClass::LostLine);
        // Set right, but behind its segment then and never back on it: still the misread's.
        let behind = |i: usize, t: f64| {
            if i == 0 {
                return (riding(&show, 0, t), ON_LINE);
            }
            // From 1 s on it falls back 20 mm/s (slower after the misread), reading a line until
            // 4 s (its segment's tail passes it at about 2.5 s), then none.
            let lag = 8.0 + 20.0 * (t - 1.0).max(0.0);
            (lagging(&show, 1, t, lag), if t < 4.0 { ON_LINE } else { NO_LINE })
        };
        let late = vec![read(1.0, Color::Green), read(3.0, Color::Red)];
        let o = judge(&show, &[], &[none(), late], None, behind);
        assert_eq!(failure(&o), (FailureClass::IncorrectDetection, 1, 1.0));
    }

    #[test]
    fn a_robot_pushed_behind_its_segment_is_a_collision_however_much_later() {
        let show = two_rows();
        // Robot 1 bumps robot 0 from 2 to 2.2 s and pushes it 52 mm back, behind its segment's
        // tail; robot 0 crawls on some line there until 6 s (4 s after the contact), then none.
        let bump = ContactSpan { a: 0, b: 1, from_s: 2.0, to_s: 2.2, at: [100.0, 52.0], blocked: false };
        let show = &show;
        let pushed = |catch_up: bool| {
            move |i: usize, t: f64| {
                if i == 1 {
                    return (riding(show, 1, t), ON_LINE);
                }
                let mut lag = 8.0 + 260.0 * (t - 2.0).clamp(0.0, 0.2);
                if catch_up {
                    // It catches up from 3 to 4 s, rides on its segment, and falls back again
                    // from 5 s.
                    lag -= 52.0 * (t - 3.0).clamp(0.0, 1.0) - 104.0 * (t - 5.0).clamp(0.0, 0.5);
                }
                (lagging(show, 0, t, lag), if t < 6.0 { ON_LINE } else { NO_LINE })
            }
        };
        let o = judge(show, &[bump], &[none(), none()], None, pushed(false));
        assert_eq!(failure(&o), (FailureClass::Collision, 0, 2.0));
        let o = judge(show, &[], &[none(), none()], None, pushed(false));
        assert_eq!(failure(&o).0, FailureClass::LostLine);
        // Back on its segment in between: the contact is not the cause.
        let o = judge(show, &[bump], &[none(), none()], None, pushed(true));
        assert_eq!(failure(&o).0, FailureClass::LostLine);
    }

    #[test]
    fn the_first_of_a_detection_error_and_a_contact_decides() {
        let show = two_rows();
        let stop = robot_1_stops(&show);
        let bump = ContactSpan { a: 0, b: 1, from_s: 2.5, to_s: 3.5, at: [150.0, 52.0], blocked: false };
        let o = judge(&show, &[bump], &[none(), vec![read(2.0, Color::Green)]], None, &stop);
        assert_eq!(failure(&o), (FailureClass::IncorrectDetection, 1, 2.0));
        let o = judge(&show, &[bump], &[none(), vec![read(2.8, Color::Green)]], None, &stop);
        assert_eq!(failure(&o), (FailureClass::Collision, 1, 2.5));
    }

    #[test]
    fn a_robot_that_stands_on_its_line_while_its_segment_moves_on_is_an_incorrect_detection() {
        let show = two_rows();
        // Robot 1 stops at 3 s with its line under its sensors (it does not see which way its
        // line goes, say): the paper's robot that "could not follow the path segment that
        // reappeared underneath it".
        let o = judge(&show, &[], &[none(), none()], None, |i, t| {
            if i == 1 {
                stuck(&show, 1, t, 3.0, ON_LINE)
            } else {
                (riding(&show, i, t), ON_LINE)
            }
        });
        let Outcome::Failure { class, robot, t_s, detail, .. } = o else { panic!("a success") };
        assert_eq!((class, robot), (FailureClass::IncorrectDetection, 1), "{detail}");
        assert!(detail.contains("stood on its line from"), "{detail}");
        // It began when its segment's head was 20 mm ahead of it: it stopped 8 mm behind it.
        assert!(t_s > 3.0 && t_s < 4.0, "{t_s}");
        // Standing at the end of its line after falling behind its segment is a lost line: from
        // 1 s on it falls back 20 mm/s, and stops at 4 s, 20 mm behind its tail, on the last of
        // its line.
        let o = judge(&show, &[], &[none(), none()], None, |i, t| {
            if i == 0 {
                return (riding(&show, 0, t), ON_LINE);
            }
            let lag = 8.0 + 20.0 * (t.min(4.0) - 1.0).max(0.0);
            (lagging(&show, 1, t.min(4.0), lag), if t < 4.5 { ON_LINE } else { NO_LINE })
        });
        assert_eq!(failure(&o).0, FailureClass::LostLine);
    }

    #[test]
    fn a_robot_that_leaves_its_path_on_a_line_is_an_incorrect_detection() {
        let show = two_rows();
        // From 2 s robot 0 rides 25 mm beside its path on some line (another robot's, say).
        let o = judge(&show, &[], &[none(), none()], None, |i, t| {
            let mut p = riding(&show, i, t);
            if i == 0 && t >= 2.0 {
                p.y_mm += 25.0;
            }
            (p, ON_LINE)
        });
        let (class, robot, t) = failure(&o);
        assert_eq!((class, robot), (FailureClass::IncorrectDetection, 0));
        assert!((t - 2.0).abs() < 0.05, "{t}");
    }

    #[test]
    fn a_robot_left_across_its_line_by_a_wait_on_a_turn_is_an_incorrect_detection() {
        let show = two_rows();
        // Robot 1 stops at 3 s (a wait), is turned across its line at 3.2 s and never finds it.
        let stop = robot_1_stops(&show);
        let across = vec![Marks { misoriented_s: 3.2, ..Marks::NONE }];
        let o = judge(&show, &[], &[none(), across.clone()], None, &stop);
        let (class, robot, _) = failure(&o);
        assert_eq!((class, robot), (FailureClass::IncorrectDetection, 1));
        let Outcome::Failure { detail, .. } = o else { unreachable!() };
        assert!(detail.contains("across its line after a wait on a turn at 3.20 s"), "{detail}");
        // The same stop without the wrong orientation is a lost line, and so is a wrong
        // orientation of the other robot.
        let o = judge(&show, &[], &[none(), none()], None, &stop);
        assert_eq!(failure(&o).0, FailureClass::LostLine);
        let o = judge(&show, &[], &[across, none()], None, &stop);
        assert_eq!(failure(&o).0, FailureClass::LostLine);
    }
}
