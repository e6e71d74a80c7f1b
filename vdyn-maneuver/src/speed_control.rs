//! The speed controller of the constant-speed maneuvers: PI on the total drive torque, split
//! equally over the drive inputs, with a feed-forward of the road load at the start and
//! conditional-integration anti-windup.
//!
//! Gains from the vehicle: `K_p = m R / τ` (N m per m/s), `K_i = K_p / T_i`, with `m` the
//! vehicle mass, `R` the driven wheels' rolling radius, `τ` = [`TIME_CONSTANT`] (the closed
//! loop's time constant with P alone, ignoring tyre slip dynamics) and `T_i` =
//! [`INTEGRAL_TIME`]. For the truck (3267 kg, R ≈ 0.34 m): K_p ≈ 2200 N m/(m/s),
//! K_i ≈ 1100 N m/m. The torque is limited to ±`μ m g R` with μ = [`TORQUE_LIMIT_MU`]; while
//! the limit is active the integral is frozen if the error would push further into it.

/// Closed-loop time constant of the proportional part, s.
pub const TIME_CONSTANT: f64 = 0.5;
/// Integral time, s.
pub const INTEGRAL_TIME: f64 = 2.0;
/// Torque limit as a friction coefficient on the whole weight.
pub const TORQUE_LIMIT_MU: f64 = 1.0;

#[derive(Debug, Clone, PartialEq)]
pub struct SpeedController {
    /// Target speed, m/s.
    pub target: f64,
    pub kp: f64,
    pub ki: f64,
    /// Total torque added to the PI output, N m.
    pub feed_forward: f64,
    /// `|torque| ≤ limit`, N m.
    pub limit: f64,
    integral: f64,
}

impl SpeedController {
    /// Gains for a vehicle of `mass` (kg) on driven wheels of `radius` (m) under `gravity`.
    pub fn new(target: f64, mass: f64, radius: f64, gravity: f64, feed_forward: f64) -> Self {
        let kp = mass * radius / TIME_CONSTANT;
        SpeedController {
            target,
            kp,
            ki: kp / INTEGRAL_TIME,
            feed_forward,
            limit: TORQUE_LIMIT_MU * mass * gravity * radius,
            integral: 0.0,
        }
    }

    /// Total drive torque for the measured forward speed `speed` over the step `dt`.
    pub fn torque(&mut self, speed: f64, dt: f64) -> f64 {
        let error = self.target - speed;
        let unclamped =
            self.feed_forward + self.kp * error + self.ki * (self.integral + error * dt);
        let saturated = unclamped.abs() > self.limit;
        if !saturated || unclamped.signum() != error.signum() {
            self.integral += error * dt;
        }
        let torque = self.feed_forward + self.kp * error + self.ki * self.integral;
        torque.clamp(-self.limit, self.limit)
    }

    pub fn integral(&self) -> f64 {
        self.integral
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point mass `m` driven through a wheel of radius R with a constant resistance reaches
    /// the target and the integral carries the resistance exactly.
    #[test]
    fn holds_speed_of_a_point_mass_against_a_constant_load() {
        let (m, r, load) = (1000.0, 0.3, 400.0);
        let mut c = SpeedController::new(20.0, m, r, 9.81, 0.0);
        let (mut v, dt) = (18.0, 1e-3);
        for _ in 0..60_000 {
            let t = c.torque(v, dt);
            v += dt * (t / r - load) / m;
        }
        assert!((v - 20.0).abs() < 1e-6, "v = {v}");
        assert!((c.ki * c.integral() - load * r).abs() < 1e-3);
    }

    #[test]
    fn anti_windup_freezes_the_integral_at_the_limit() {
        let mut c = SpeedController::new(30.0, 1000.0, 0.3, 9.81, 0.0);
        for _ in 0..10_000 {
            let t = c.torque(0.0, 1e-3);
            assert_eq!(t, c.limit);
        }
        // the P part alone saturates (kp · 30 = 18000 > 2943): nothing was integrated
        assert_eq!(c.integral(), 0.0);
    }
}
