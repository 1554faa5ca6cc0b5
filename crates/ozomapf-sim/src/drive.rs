//! The differential drive: the pose changes only by integrating the two wheel speeds over a fixed
//! time step (exact circular-arc integration), and each wheel follows its commanded speed within
//! an acceleration limit.
//!
//! Conventions: display millimetres, x right, y down; the heading `theta_rad` is measured from +x
//! towards +y, so a growing heading turns clockwise on the screen (to the robot's right). The
//! robot's right-hand side is the direction `(-sin, cos)`.

use serde::Serialize;

/// Where a robot is: body centre and heading.
#[derive(Copy, Clone, Debug, PartialEq, Serialize)]
pub struct Pose {
    pub x_mm: f64,
    pub y_mm: f64,
    /// Heading, radians, clockwise on the screen from +x.
    pub theta_rad: f64,
}

impl Pose {
    /// A point given in the robot's frame (`forward_mm` ahead, `right_mm` to its right).
    pub fn to_world(&self, forward_mm: f64, right_mm: f64) -> [f64; 2] {
        self.to_world_sc(self.theta_rad.sin_cos(), forward_mm, right_mm)
    }

    /// [`Pose::to_world`] with the heading's `(sin, cos)` given (computed once for many points).
    pub fn to_world_sc(&self, (s, c): (f64, f64), forward_mm: f64, right_mm: f64) -> [f64; 2] {
        [self.x_mm + forward_mm * c - right_mm * s, self.y_mm + forward_mm * s + right_mm * c]
    }

    pub fn heading_deg(&self) -> f64 {
        ozomapf_show::primitive::normalize_deg(self.theta_rad.to_degrees())
    }
}

/// The two wheels: actual and commanded speeds (mm/s of the wheel's rim on the ground).
#[derive(Copy, Clone, Debug, Default, PartialEq)]
pub struct Wheels {
    pub left_mm_s: f64,
    pub right_mm_s: f64,
    pub target_left_mm_s: f64,
    pub target_right_mm_s: f64,
}

impl Wheels {
    /// Commands a forward speed and a turn rate (rad/s, clockwise positive) on a track `track_mm`.
    pub fn command(&mut self, v_mm_s: f64, omega_rad_s: f64, track_mm: f64) {
        self.target_left_mm_s = v_mm_s + omega_rad_s * track_mm / 2.0;
        self.target_right_mm_s = v_mm_s - omega_rad_s * track_mm / 2.0;
    }

    pub fn stop(&mut self) {
        self.target_left_mm_s = 0.0;
        self.target_right_mm_s = 0.0;
    }

    /// Moves the actual speeds towards the targets by at most `accel_mm_s2 * dt_s`, then scales
    /// them by `factor` (the speed noise of this step) and returns the speeds to integrate.
    pub fn advance(&mut self, dt_s: f64, accel_mm_s2: f64, max_mm_s: f64) -> (f64, f64) {
        let dv = accel_mm_s2 * dt_s;
        let towards = |v: f64, target: f64| (v + (target - v).clamp(-dv, dv)).clamp(-max_mm_s, max_mm_s);
        self.left_mm_s = towards(self.left_mm_s, self.target_left_mm_s);
        self.right_mm_s = towards(self.right_mm_s, self.target_right_mm_s);
        (self.left_mm_s, self.right_mm_s)
    }

    /// Whether the wheels stand still.
    pub fn stopped(&self) -> bool {
        self.left_mm_s.abs() < 1e-6 && self.right_mm_s.abs() < 1e-6
    }
}

/// Integrates the pose over `dt_s` with constant wheel speeds (exact: a circular arc).
pub fn integrate(pose: &mut Pose, left_mm_s: f64, right_mm_s: f64, track_mm: f64, dt_s: f64) {
    let v = (left_mm_s + right_mm_s) / 2.0;
    let omega = (left_mm_s - right_mm_s) / track_mm;
    let th = pose.theta_rad;
    if omega.abs() < 1e-9 {
        pose.x_mm += v * th.cos() * dt_s;
        pose.y_mm += v * th.sin() * dt_s;
    } else {
        let th1 = th + omega * dt_s;
        pose.x_mm += v / omega * (th1.sin() - th.sin());
        pose.y_mm -= v / omega * (th1.cos() - th.cos());
        pose.theta_rad = th1;
    }
    pose.theta_rad = wrap_rad(pose.theta_rad);
}

/// An angle brought into (-pi, pi].
pub fn wrap_rad(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let r = a.rem_euclid(t);
    if r > std::f64::consts::PI {
        r - t
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_and_in_place() {
        let mut p = Pose { x_mm: 0.0, y_mm: 0.0, theta_rad: 0.0 };
        for _ in 0..200 {
            integrate(&mut p, 30.0, 30.0, 23.0, 0.005);
        }
        assert!((p.x_mm - 30.0).abs() < 1e-9 && p.y_mm.abs() < 1e-9);
        // Left wheel forward, right back: turns clockwise (to the right) on the spot.
        let mut q = Pose { x_mm: 0.0, y_mm: 0.0, theta_rad: 0.0 };
        let quarter_s = std::f64::consts::FRAC_PI_2 * 11.5 / 20.0;
        integrate(&mut q, 20.0, -20.0, 23.0, quarter_s);
        assert!((q.theta_rad - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
        assert!(q.x_mm.abs() < 1e-9 && q.y_mm.abs() < 1e-9);
        // A right turn along an arc ends below-right (y down).
        let mut r = Pose { x_mm: 0.0, y_mm: 0.0, theta_rad: 0.0 };
        integrate(&mut r, 40.0, 20.0, 23.0, 0.5);
        assert!(r.x_mm > 0.0 && r.y_mm > 0.0 && r.theta_rad > 0.0);
        let w = r.to_world(10.0, 0.0);
        assert!(w[1] > r.y_mm);
    }

    #[test]
    fn wheels_accelerate_within_the_limit() {
        let mut w = Wheels::default();
        w.command(30.0, 0.0, 23.0);
        let (l, r) = w.advance(0.005, 1000.0, 300.0);
        assert!((l - 5.0).abs() < 1e-9 && (r - 5.0).abs() < 1e-9);
        for _ in 0..10 {
            w.advance(0.005, 1000.0, 300.0);
        }
        assert_eq!(w.left_mm_s, 30.0);
    }
}
