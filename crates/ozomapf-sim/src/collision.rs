//! Bodies collide: round bodies that overlap are pushed apart along the line of their centres.
//! A robot driving into the other (moving, heading towards it) is the one held back: it takes the
//! whole correction and is slowed in the next step, the other is not pushed; when both drive into
//! each other, or neither does, each takes half. Each pair's contact is timed; a pair in contact while one of the two is held back
//! (it moved less than a quarter of what its wheels drove) for longer than `block_s` in all is a
//! collision (the paper's robots "block each other and cannot continue"; slight bumps, or one
//! robot pushing another that drives on, are not).

use crate::drive::Pose;

/// Contact bookkeeping for all pairs.
#[derive(Clone, Debug)]
pub struct Contacts {
    n: usize,
    /// Per pair `i < j` (flat `i * n + j`): since when the two touch, NaN when they do not.
    since_s: Vec<f64>,
    /// Per pair: how long it has been blocked during the current contact.
    blocked_s: Vec<f64>,
    /// The first contact of the run: `(i, j, t_s, point)`.
    pub first: Option<(usize, usize, f64, [f64; 2])>,
    /// Every contact of the run, in the order they began (for the referee: a failure that
    /// follows a contact is a collision).
    pub log: Vec<ContactSpan>,
    /// Per pair: the index in `log` of its current contact.
    span: Vec<usize>,
}

/// One contact between two bodies, from its first step to its last.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ContactSpan {
    pub a: usize,
    pub b: usize,
    pub from_s: f64,
    pub to_s: f64,
    /// Where it began (the touching point).
    pub at: [f64; 2],
    /// Whether the pair was blocked for longer than the block time during it.
    pub blocked: bool,
}

impl ContactSpan {
    /// Whether robot `i` is one of the pair; the other one then.
    pub fn other(&self, i: usize) -> Option<usize> {
        if self.a == i {
            Some(self.b)
        } else if self.b == i {
            Some(self.a)
        } else {
            None
        }
    }
}

/// A pair that has been in contact too long.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Blocked {
    pub a: usize,
    pub b: usize,
    pub since_s: f64,
    pub at: [f64; 2],
}

impl Contacts {
    pub fn new(n: usize) -> Contacts {
        Contacts {
            n,
            since_s: vec![f64::NAN; n * n],
            blocked_s: vec![0.0; n * n],
            first: None,
            log: Vec::new(),
            span: vec![usize::MAX; n * n],
        }
    }

    /// Separates overlapping bodies, marks who is in contact, and returns a pair in contact for
    /// longer than `block_s`, if any (the lowest pair first).
    #[allow(clippy::too_many_arguments)]
    pub fn resolve(
        &mut self,
        poses: &mut [Pose],
        radius_mm: f64,
        in_contact: &mut [bool],
        moving: &[bool],
        impeded: &[bool],
        t_s: f64,
        dt_s: f64,
        block_s: f64,
    ) -> Option<Blocked> {
        let n = self.n.min(poses.len());
        in_contact.iter_mut().for_each(|c| *c = false);
        let reach = 2.0 * radius_mm;
        let mut blocked = None;
        for i in 0..n {
            for j in i + 1..n {
                let (dx, dy) = (poses[j].x_mm - poses[i].x_mm, poses[j].y_mm - poses[i].y_mm);
                if dx.abs() >= reach || dy.abs() >= reach {
                    self.since_s[i * n + j] = f64::NAN;
                    self.blocked_s[i * n + j] = 0.0;
                    continue;
                }
                let d = (dx * dx + dy * dy).sqrt();
                if d >= reach {
                    self.since_s[i * n + j] = f64::NAN;
                    self.blocked_s[i * n + j] = 0.0;
                    continue;
                }
                let (ux, uy) = if d > 1e-9 { (dx / d, dy / d) } else { (1.0, 0.0) };
                let towards = |k: usize, sign: f64| {
                    let (s, c) = poses[k].theta_rad.sin_cos();
                    moving.get(k).copied().unwrap_or(false) && sign * (c * ux + s * uy) > 0.2
                };
                let (into_i, into_j) = (towards(i, 1.0), towards(j, -1.0));
                let share_i = match (into_i, into_j) {
                    (true, false) => 1.0,
                    (false, true) => 0.0,
                    _ => 0.5,
                };
                let overlap = reach - d;
                poses[i].x_mm -= ux * overlap * share_i;
                poses[i].y_mm -= uy * overlap * share_i;
                poses[j].x_mm += ux * overlap * (1.0 - share_i);
                poses[j].y_mm += uy * overlap * (1.0 - share_i);
                in_contact[i] |= share_i > 0.0;
                in_contact[j] |= share_i < 1.0;
                let at = [poses[i].x_mm + ux * radius_mm, poses[i].y_mm + uy * radius_mm];
                let since = &mut self.since_s[i * n + j];
                if since.is_nan() {
                    *since = t_s;
                    if self.first.is_none() {
                        self.first = Some((i, j, t_s, at));
                    }
                    self.span[i * n + j] = self.log.len();
                    self.log.push(ContactSpan { a: i, b: j, from_s: t_s, to_s: t_s, at, blocked: false });
                }
                let since = *since;
                let span = self.span[i * n + j];
                if let Some(c) = self.log.get_mut(span) {
                    c.to_s = t_s;
                }
                let held = &mut self.blocked_s[i * n + j];
                if impeded.get(i).copied().unwrap_or(false) || impeded.get(j).copied().unwrap_or(false) {
                    *held += dt_s;
                }
                if *held > block_s {
                    if let Some(c) = self.log.get_mut(span) {
                        c.blocked = true;
                    }
                    if blocked.is_none() {
                        blocked = Some(Blocked { a: i, b: j, since_s: since, at });
                    }
                }
            }
        }
        blocked
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_robot_driving_into_another_is_held_back() {
        // Robot 0 drives right into robot 1, which faces away and stands.
        let mut poses =
            vec![Pose { x_mm: 0.0, y_mm: 0.0, theta_rad: 0.0 }, Pose { x_mm: 20.0, y_mm: 0.0, theta_rad: 0.0 }];
        let mut c = Contacts::new(2);
        let mut touch = vec![false; 2];
        c.resolve(&mut poses, 15.0, &mut touch, &[true, false], &[false, false], 0.0, 0.005, 1.0);
        assert_eq!((poses[0].x_mm, poses[1].x_mm), (-10.0, 20.0));
        assert_eq!(touch, vec![true, false]);
    }

    #[test]
    fn overlapping_bodies_are_separated_and_timed() {
        let mut poses =
            vec![Pose { x_mm: 0.0, y_mm: 0.0, theta_rad: 0.0 }, Pose { x_mm: 20.0, y_mm: 0.0, theta_rad: 0.0 }];
        let mut c = Contacts::new(2);
        let mut touch = vec![false; 2];
        assert_eq!(c.resolve(&mut poses, 15.0, &mut touch, &[false, false], &[false, false], 0.0, 0.5, 1.0), None);
        assert!((poses[1].x_mm - poses[0].x_mm - 30.0).abs() < 1e-9);
        assert_eq!(touch, vec![true, true]);
        poses[1].x_mm -= 1.0;
        assert!(c.resolve(&mut poses, 15.0, &mut touch, &[false, false], &[false, false], 0.5, 0.5, 1.0).is_none());
        poses[1].x_mm -= 1.0;
        assert!(c.resolve(&mut poses, 15.0, &mut touch, &[false, false], &[true, false], 1.0, 0.5, 1.0).is_none());
        poses[1].x_mm -= 1.0;
        assert!(c.resolve(&mut poses, 15.0, &mut touch, &[false, false], &[true, false], 1.5, 0.5, 1.0).is_none());
        poses[1].x_mm -= 1.0;
        assert!(c.resolve(&mut poses, 15.0, &mut touch, &[false, false], &[false, true], 2.0, 0.5, 1.0).is_some());
        assert_eq!(c.first.map(|f| (f.0, f.1)), Some((0, 1)));
        assert_eq!(c.log.len(), 1);
        assert_eq!((c.log[0].from_s, c.log[0].to_s, c.log[0].blocked), (0.0, 2.0, true));
        assert_eq!((c.log[0].other(1), c.log[0].other(0), c.log[0].other(2)), (Some(0), Some(1), None));
        // Apart, then touching again: a second contact.
        poses[1].x_mm += 20.0;
        c.resolve(&mut poses, 15.0, &mut touch, &[false, false], &[false, false], 2.5, 0.5, 1.0);
        poses[1].x_mm -= 21.0;
        c.resolve(&mut poses, 15.0, &mut touch, &[false, false], &[false, false], 3.0, 0.5, 1.0);
        assert_eq!(c.log.len(), 2);
        assert_eq!((c.log[1].from_s, c.log[1].blocked), (3.0, false));
    }
}
