//! What caused a robot's failure, causally: the referee keeps, per robot, every detection that
//! went wrong (a bar driven over unread, a colour read at a bar that is not its line's, a wait on
//! a turn that left it across its line) and when the robot was *back on its segment* (its body
//! centre on its segment, between the tail and the head along its path, on its line, facing
//! along it). A cause (such an error, or a contact with another robot) decides a failure that
//! began after it, however much later, as long as the robot was never back on its segment in
//! between, counted from when the cause's effect could end: for a detection error, the next
//! correct reading at a bar (until then the robot drives at a speed that is not its line's, or,
//! turned across its line, has not followed it to a bar); for a contact, its end. A robot that got
//! back has recovered: the cause is spent.

use crate::collision::ContactSpan;
use ozomapf_show::Point;

/// A detection gone wrong, as the referee saw it.
#[derive(Clone, Debug, PartialEq)]
pub struct DetectionError {
    pub t_s: f64,
    pub at: Point,
    /// What went wrong (`drove over a bar without reading it`, ...).
    pub what: String,
    /// From when the robot could be back (`inf` until its speed was set right again).
    pub fixed_s: f64,
}

/// The cause that decides a failure.
#[derive(Clone, Debug, PartialEq)]
pub enum Cause {
    Detection(DetectionError),
    Contact(ContactSpan),
}

impl Cause {
    pub fn t_s(&self) -> f64 {
        match self {
            Cause::Detection(e) => e.t_s,
            Cause::Contact(c) => c.from_s,
        }
    }
}

/// One robot's detection errors and the spans of time it was back on its segment.
#[derive(Clone, Debug, Default)]
pub struct CauseLog {
    errors: Vec<DetectionError>,
    /// `(from_s, to_s)`: looked at and back on its segment at every look in between.
    back: Vec<(f64, f64)>,
    was_back: bool,
}

impl CauseLog {
    /// A detection went wrong at `t_s`; its effect lasts at least until the next correct reading.
    pub fn error(&mut self, t_s: f64, at: Point, what: String) {
        self.errors.push(DetectionError { t_s, at, what, fixed_s: f64::INFINITY });
    }

    /// The robot read its line's colour at a bar at `t_s`: the speed it drives at is right again.
    pub fn correct_reading(&mut self, t_s: f64) {
        for e in self.errors.iter_mut().filter(|e| e.fixed_s == f64::INFINITY) {
            e.fixed_s = t_s;
        }
    }

    /// What the referee saw at `t_s`: whether the robot was back on its segment.
    pub fn look(&mut self, t_s: f64, back: bool) {
        if back {
            match self.back.last_mut() {
                Some(span) if self.was_back => span.1 = t_s,
                _ => self.back.push((t_s, t_s)),
            }
        }
        self.was_back = back;
    }

    /// Whether the robot was back on its segment at some look in `[from_s, to_s)`.
    pub fn back_between(&self, from_s: f64, to_s: f64) -> bool {
        self.back.iter().any(|&(a, b)| b >= from_s && a < to_s)
    }

    /// The first cause still live at `t_s` (when robot `i`'s failure began): the earliest
    /// detection error or contact at or before it after which the robot was never back on its
    /// segment (`slack_s`: a contact that began within one look after `t_s` counts too).
    pub fn first_live(&self, i: usize, t_s: f64, contacts: &[ContactSpan], slack_s: f64) -> Option<Cause> {
        let error = self
            .errors
            .iter()
            .find(|e| e.t_s <= t_s && !self.back_between(e.fixed_s, t_s))
            .map(|e| Cause::Detection(e.clone()));
        let contact = contacts
            .iter()
            .find(|c| c.other(i).is_some() && c.from_s <= t_s + slack_s && !self.back_between(c.to_s, t_s))
            .map(|c| Cause::Contact(*c));
        match (error, contact) {
            (Some(e), Some(c)) => Some(if c.t_s() < e.t_s() { c } else { e }),
            (e, c) => e.or(c),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact(from_s: f64, to_s: f64) -> ContactSpan {
        ContactSpan { a: 0, b: 1, from_s, to_s, at: [0.0, 0.0], blocked: false }
    }

    #[test]
    fn an_error_is_live_until_it_is_set_right_and_the_robot_is_back() {
        let mut log = CauseLog::default();
        for k in 0..10 {
            log.look(k as f64, true);
        }
        log.error(9.5, [1.0, 2.0], "misread".into());
        // Back on its segment at 10 and 11, but the wrong speed was not set right yet.
        log.look(10.0, true);
        log.look(11.0, true);
        assert!(matches!(log.first_live(0, 12.0, &[], 0.0), Some(Cause::Detection(e)) if e.t_s == 9.5));
        log.correct_reading(11.5);
        log.look(12.0, false);
        // Set right at 11.5 but not back since: still live at 12.5.
        assert!(log.first_live(0, 12.5, &[], 0.0).is_some());
        log.look(13.0, true);
        assert_eq!(log.first_live(0, 14.0, &[], 0.0), None);
        // An error after the failure began is no cause of it.
        log.error(20.0, [0.0, 0.0], "late".into());
        assert_eq!(log.first_live(0, 19.0, &[], 0.0), None);
    }

    #[test]
    fn the_earlier_of_a_contact_and_an_error_decides() {
        let mut log = CauseLog::default();
        log.error(5.0, [0.0, 0.0], "missed bar".into());
        let c = contact(6.0, 6.5);
        assert!(matches!(log.first_live(0, 8.0, &[c], 0.0), Some(Cause::Detection(_))));
        let early = contact(4.0, 4.2);
        assert!(matches!(log.first_live(0, 8.0, &[early], 0.0), Some(Cause::Contact(_))));
        // A contact of two other robots is none of its business.
        let others = ContactSpan { a: 2, b: 3, ..early };
        assert!(matches!(log.first_live(0, 8.0, &[others], 0.0), Some(Cause::Detection(_))));
        // Back after the contact ended: the contact is spent, the error is not (never set right).
        log.look(5.0, true);
        assert!(matches!(log.first_live(0, 8.0, &[early], 0.0), Some(Cause::Detection(_))));
    }
}
