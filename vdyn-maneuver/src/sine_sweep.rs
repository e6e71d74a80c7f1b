//! Continuous sinusoidal steering sweep (a chirp) at constant speed, for the yaw-rate / SWA
//! frequency response.
//!
//! Exponential frequency law `f(t) = f0 k^(τ/T)`, `k = f1/f0`, `τ = t − t_start`, over the sweep
//! duration `T`: the phase is `φ = 2π f0 T (k^(τ/T) − 1) / ln k` (so `φ̇ = 2π f`, `φ̈ = 2π f ln k / T`)
//! and the angle `A e(τ) sin φ` with a smoothstep envelope `e` over the first [`FADE_PERIODS`]
//! periods of `f0` (no jump of the rate at the start). Angle, rate and acceleration are exact.

use serde::Serialize;

use super::profile::smoothstep;
use super::{check_positive, ManeuverError, ManeuverRun};
use crate::metrics::{frequency_response, FrequencyResponse};
use vdyn_formulation::signal::InputSample;

/// The amplitude fades in over this many periods of `f0`.
pub const FADE_PERIODS: f64 = 0.5;
/// Straight running before the sweep, s.
pub const DEFAULT_T_START: f64 = 1.0;
/// Sweep duration of the CLI, s.
pub const DEFAULT_SWEEP_DURATION: f64 = 60.0;
pub const DEFAULT_F0: f64 = 0.1;
pub const DEFAULT_F1: f64 = 4.0;
/// Log-spaced frequencies of the H1 estimate.
pub const FREQUENCY_BINS: usize = 30;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineSweep {
    /// Target speed, m/s.
    pub speed: f64,
    /// Steering-wheel angle amplitude, rad.
    pub amplitude: f64,
    /// Start and end frequencies, Hz.
    pub f0: f64,
    pub f1: f64,
    pub t_start: f64,
    /// Sweep duration `T`, s (the run is `t_start + T`).
    pub sweep_duration: f64,
}

impl SineSweep {
    pub fn new(
        speed: f64,
        amplitude: f64,
        f0: f64,
        f1: f64,
        sweep_duration: f64,
    ) -> Result<SineSweep, ManeuverError> {
        check_positive("speed", speed)?;
        check_positive("amplitude", amplitude)?;
        check_positive("f0", f0)?;
        check_positive("sweep duration", sweep_duration)?;
        if !(f1.is_finite() && f1 > f0) {
            return Err(ManeuverError::Parameter {
                name: "f1",
                value: f1,
                requirement: "must be finite and above f0",
            });
        }
        Ok(SineSweep {
            speed,
            amplitude,
            f0,
            f1,
            t_start: DEFAULT_T_START,
            sweep_duration,
        })
    }

    pub fn duration(&self) -> f64 {
        self.t_start + self.sweep_duration
    }

    /// Instantaneous frequency at `t`, Hz (`f0` before the start).
    pub fn frequency(&self, t: f64) -> f64 {
        let tau = (t - self.t_start).clamp(0.0, self.sweep_duration);
        self.f0 * (self.f1 / self.f0).powf(tau / self.sweep_duration)
    }

    /// Phase `φ` and its first two derivatives.
    pub fn phase(&self, t: f64) -> (f64, f64, f64) {
        let tau = t - self.t_start;
        let ln_k = (self.f1 / self.f0).ln();
        let two_pi = 2.0 * std::f64::consts::PI;
        let f = self.f0 * (ln_k * tau / self.sweep_duration).exp();
        (
            two_pi
                * self.f0
                * self.sweep_duration
                * ((ln_k * tau / self.sweep_duration).exp() - 1.0)
                / ln_k,
            two_pi * f,
            two_pi * f * ln_k / self.sweep_duration,
        )
    }

    /// Steering-wheel angle, rate and acceleration at `t` (0 outside the sweep).
    pub fn steering(&self, t: f64) -> InputSample {
        let tau = t - self.t_start;
        if tau <= 0.0 || tau >= self.sweep_duration {
            // After the end the wheel is held where the sweep left it only if that is 0;
            // the run ends at the end of the sweep, so this branch is the straight run-in.
            return InputSample::default();
        }
        let fade = FADE_PERIODS / self.f0;
        let (e, de, dde) = smoothstep(tau / fade);
        let (de, dde) = (de / fade, dde / (fade * fade));
        let (phi, dphi, ddphi) = self.phase(t);
        let (s, c) = phi.sin_cos();
        let a = self.amplitude;
        InputSample {
            value: a * e * s,
            rate: a * (de * s + e * c * dphi),
            accel: a * (dde * s + 2.0 * de * c * dphi + e * (c * ddphi - s * dphi * dphi)),
        }
    }
}

/// Yaw-rate / SWA frequency response of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SineSweepReport {
    pub speed: f64,
    pub amplitude: f64,
    /// Yaw-rate gain ((rad/s)/rad), phase (deg), coherence, −3 dB bandwidth (Hz).
    pub yaw_rate: FrequencyResponse,
}

pub fn metrics(run: &ManeuverRun, sweep: &SineSweep) -> Result<SineSweepReport, ManeuverError> {
    let t = run.column("t")?;
    let first = t.partition_point(|&x| x < sweep.t_start);
    let yaw_rate = frequency_response(
        &t[first..],
        &run.column("steering_wheel_angle")?[first..],
        &run.column("yaw_rate")?[first..],
        sweep.f0,
        sweep.f1,
        FREQUENCY_BINS,
    )?;
    Ok(SineSweepReport {
        speed: sweep.speed,
        amplitude: sweep.amplitude,
        yaw_rate,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chirp_frequency_law_and_derivatives_are_exact() {
        let s = SineSweep::new(80.0 / 3.6, 20f64.to_radians(), 0.1, 4.0, 60.0).unwrap();
        assert!((s.frequency(s.t_start) - 0.1).abs() < 1e-15);
        assert!((s.frequency(s.duration()) - 4.0).abs() < 1e-13);
        // geometric midpoint at half the sweep
        assert!((s.frequency(s.t_start + 30.0) - (0.4f64).sqrt()).abs() < 1e-14);
        let h = 1e-6;
        // (off the fade's end at τ = 5 s, where the envelope's second derivative jumps)
        for k in 0..600 {
            let t = s.t_start + 0.1 * k as f64 + 0.05;
            let (p, dp, ddp) = s.phase(t);
            assert!((dp - 2.0 * std::f64::consts::PI * s.frequency(t)).abs() < 1e-12 * dp);
            let fd = (s.phase(t + h).0 - s.phase(t - h).0) / (2.0 * h);
            assert!(
                (dp - fd).abs() < 1e-6 * dp,
                "t = {t}: {dp} vs {fd} (φ = {p})"
            );
            let fd2 = (s.phase(t + h).1 - s.phase(t - h).1) / (2.0 * h);
            assert!((ddp - fd2).abs() < 1e-6 * ddp);
            let (a, b, c) = (s.steering(t - h), s.steering(t), s.steering(t + h));
            let scale = s.amplitude * dp * dp;
            assert!(
                (b.rate - (c.value - a.value) / (2.0 * h)).abs() < 1e-6 * scale,
                "t = {t}"
            );
            assert!(
                (b.accel - (c.rate - a.rate) / (2.0 * h)).abs() < 1e-6 * scale,
                "t = {t}"
            );
        }
        assert_eq!(s.steering(0.5), InputSample::default());
        // full amplitude after the fade
        let peak = (0..20000)
            .map(|k| s.steering(s.t_start + 10.0 + k as f64 * 1e-3).value.abs())
            .fold(0.0, f64::max);
        assert!((peak - s.amplitude).abs() < 1e-4 * s.amplitude);
    }
}
