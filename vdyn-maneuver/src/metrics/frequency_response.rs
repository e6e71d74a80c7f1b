//! Frequency response of a steering sweep (ISO 7401 frequency response / sine sweep): the H1
//! estimate `H(f) = S_xy(f) / S_xx(f)` by Welch averaging, its gain, phase, coherence and the
//! −3 dB bandwidth.
//!
//! The record (uniformly sampled) is cut into segments of `segment_duration` overlapping by
//! `overlap` (Hann windows); each segment has its mean removed. The default overlap is 75 %,
//! not the usual 50 %: a sweep is not stationary, and at 75 % the squared Hann windows sum to
//! a constant, which cancels the first-order bias `τ_g d/dt ln Σ w²` of a response delayed by
//! its group delay `τ_g` relative to its input (measured on a 120 s exponential sweep
//! 0.03–6 Hz through a second-order system: 0.9 % gain error at 50 %, 0.14 % at 75 %). The windowed
//! Fourier sums are evaluated directly at the requested frequencies (`bins` log-spaced from
//! `f0` to `f1`), not on an FFT grid, so the Bode plot has exactly the frequencies asked for:
//! `X(f) = Σ_j w_j x_j e^{−i 2π f j Δt}`, `S_xx = Σ_seg |X|²`, `S_yy = Σ_seg |Y|²`,
//! `S_xy = Σ_seg X̄ Y`. Then gain `|H|` (output units per input unit, e.g. (rad/s)/rad = 1/s for
//! yaw rate over steering-wheel angle), phase `arg H` in degrees, unwrapped from `f0` upwards,
//! and coherence `|S_xy|² / (S_xx S_yy)`.
//!
//! **Bandwidth**: the first frequency at which the gain is 3 dB below its value at `f0`, with
//! the gain in dB interpolated linearly in `log f` between the two bins that straddle it;
//! `None` when the gain stays within 3 dB up to `f1`.
//!
//! **Default segments**: `segment_duration = 4 / f0` (four periods of the lowest frequency),
//! at most the record. `f0` must be at least `2 / segment_duration` (two periods per segment),
//! otherwise the Hann main lobe (±2/T) reaches down to 0 Hz and the estimate is meaningless.
//! The sweep should cover `f0..f1` away from the ends of the record, where fewer segments
//! overlap.

use nalgebra::Complex;
use serde::Serialize;

use super::signal::{require_finite, require_positive, require_signal, require_time};
use super::MetricsError;

/// Largest relative deviation of a sampling step from the mean step.
pub const SAMPLING_TOLERANCE: f64 = 0.01;

/// Welch segmentation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WelchOptions {
    /// Segment length, s; `None`: `4 / f0`, at most the record.
    pub segment_duration: Option<f64>,
    /// Overlap of consecutive segments, fraction in `[0, 1)`.
    pub overlap: f64,
}

impl Default for WelchOptions {
    fn default() -> Self {
        WelchOptions {
            segment_duration: None,
            overlap: 0.75,
        }
    }
}

/// An estimated frequency response, one entry per frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyResponse {
    /// Hz, log-spaced from `f0` to `f1`.
    pub frequency: Vec<f64>,
    /// `|H1|`, output units per input unit.
    pub gain: Vec<f64>,
    /// `arg H1`, degrees, unwrapped from `f0` (within ±180° there).
    pub phase_deg: Vec<f64>,
    /// Magnitude-squared coherence, 0..1.
    pub coherence: Vec<f64>,
    /// −3 dB bandwidth, Hz; `None` if the gain stays within 3 dB of its `f0` value.
    pub bandwidth: Option<f64>,
    /// Segment length used, s.
    pub segment_duration: f64,
    /// Number of Welch segments averaged.
    pub segments: usize,
}

/// [`frequency_response_with`] with the default Welch segmentation.
pub fn frequency_response(
    t: &[f64],
    input: &[f64],
    output: &[f64],
    f0: f64,
    f1: f64,
    bins: usize,
) -> Result<FrequencyResponse, MetricsError> {
    frequency_response_with(t, input, output, f0, f1, bins, &WelchOptions::default())
}

/// Frequency response from `input` to `output`, both sampled uniformly at `t` (s), at `bins`
/// log-spaced frequencies from `f0` to `f1` (Hz).
pub fn frequency_response_with(
    t: &[f64],
    input: &[f64],
    output: &[f64],
    f0: f64,
    f1: f64,
    bins: usize,
    options: &WelchOptions,
) -> Result<FrequencyResponse, MetricsError> {
    require_time("t", t, 16)?;
    require_signal("input", input, "t", t.len())?;
    require_signal("output", output, "t", t.len())?;
    let n = t.len();
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    if let Some(index) = t
        .windows(2)
        .position(|w| ((w[1] - w[0]) - dt).abs() > SAMPLING_TOLERANCE * dt)
    {
        return Err(MetricsError::NonUniformSampling {
            signal: "t",
            index: index + 1,
            step: t[index + 1] - t[index],
            mean_step: dt,
        });
    }
    if bins < 2 {
        return Err(MetricsError::InvalidParameter {
            parameter: "bins",
            value: bins as f64,
            requirement: "at least 2 frequencies",
        });
    }
    require_positive("f0", f0)?;
    if !(f1 > f0 && f1 < 0.5 / dt) {
        return Err(MetricsError::InvalidParameter {
            parameter: "f1",
            value: f1,
            requirement: "must lie between f0 and the Nyquist frequency 1/(2 dt)",
        });
    }
    require_finite("overlap", &[options.overlap], 1)?;
    if !(0.0..1.0).contains(&options.overlap) {
        return Err(MetricsError::InvalidParameter {
            parameter: "overlap",
            value: options.overlap,
            requirement: "must lie in [0, 1)",
        });
    }
    let record = n as f64 * dt;
    let duration = match options.segment_duration {
        Some(d) => {
            require_positive("segment_duration", d)?;
            d
        }
        None => (4.0 / f0).min(record),
    };
    let length = (duration / dt).round() as usize;
    if length < 8 || length > n {
        return Err(MetricsError::InvalidParameter {
            parameter: "segment_duration",
            value: duration,
            requirement: "must span at least 8 samples and at most the record",
        });
    }
    let segment_duration = length as f64 * dt;
    if f0 < 2.0 / segment_duration {
        return Err(MetricsError::InvalidParameter {
            parameter: "f0",
            value: f0,
            requirement: "must be at least 2 / segment duration (two periods per segment)",
        });
    }
    let hop = ((length as f64 * (1.0 - options.overlap)).round() as usize).max(1);
    let starts: Vec<usize> = (0..)
        .map(|k| k * hop)
        .take_while(|s| s + length <= n)
        .collect();

    let frequency: Vec<f64> = (0..bins)
        .map(|k| f0 * (f1 / f0).powf(k as f64 / (bins - 1) as f64))
        .collect();
    let window: Vec<f64> = (0..length)
        .map(|j| {
            let phase = 2.0 * std::f64::consts::PI * j as f64 / (length - 1) as f64;
            0.5 * (1.0 - phase.cos())
        })
        .collect();
    let mut s_xx = vec![0.0; bins];
    let mut s_yy = vec![0.0; bins];
    let mut s_xy = vec![Complex::new(0.0, 0.0); bins];
    let mut xw = vec![0.0; length];
    let mut yw = vec![0.0; length];
    for &start in &starts {
        let x = &input[start..start + length];
        let y = &output[start..start + length];
        let (x_mean, y_mean) = (mean(x), mean(y));
        for j in 0..length {
            xw[j] = window[j] * (x[j] - x_mean);
            yw[j] = window[j] * (y[j] - y_mean);
        }
        for (k, &f) in frequency.iter().enumerate() {
            let (xf, yf) = fourier_sums(&xw, &yw, 2.0 * std::f64::consts::PI * f * dt);
            s_xx[k] += xf.norm_sqr();
            s_yy[k] += yf.norm_sqr();
            s_xy[k] += xf.conj() * yf;
        }
    }

    let mut gain = Vec::with_capacity(bins);
    let mut phase_deg: Vec<f64> = Vec::with_capacity(bins);
    let mut coherence = Vec::with_capacity(bins);
    for k in 0..bins {
        if s_xx[k] <= 0.0 {
            return Err(MetricsError::NotMeasurable {
                metric: "frequency response",
                reason: format!("the input has no energy at {} Hz", frequency[k]),
            });
        }
        let h = s_xy[k] / s_xx[k];
        gain.push(h.norm());
        let wrapped = h.arg().to_degrees();
        phase_deg.push(match phase_deg.last() {
            Some(&previous) => previous + wrap_degrees(wrapped - previous),
            None => wrapped,
        });
        coherence.push(if s_yy[k] > 0.0 {
            s_xy[k].norm_sqr() / (s_xx[k] * s_yy[k])
        } else {
            0.0
        });
    }
    let bandwidth = minus_3db_bandwidth(&frequency, &gain);
    Ok(FrequencyResponse {
        frequency,
        gain,
        phase_deg,
        coherence,
        bandwidth,
        segment_duration,
        segments: starts.len(),
    })
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// `Σ_j x_j e^{−i ω j}` and the same for `y`, with the phasor advanced by one complex
/// multiplication per sample (round-off grows like `j ε`, 1e-11 for 10⁵ samples).
fn fourier_sums(x: &[f64], y: &[f64], omega_dt: f64) -> (Complex<f64>, Complex<f64>) {
    let step = Complex::new(omega_dt.cos(), -omega_dt.sin());
    let mut phasor = Complex::new(1.0, 0.0);
    let (mut xf, mut yf) = (Complex::new(0.0, 0.0), Complex::new(0.0, 0.0));
    for (xj, yj) in x.iter().zip(y) {
        xf += phasor * *xj;
        yf += phasor * *yj;
        phasor *= step;
    }
    (xf, yf)
}

/// An angle difference brought into (−180°, 180°].
fn wrap_degrees(d: f64) -> f64 {
    let w = d - 360.0 * (d / 360.0).round();
    if w <= -180.0 {
        w + 360.0
    } else {
        w
    }
}

/// First frequency where the gain is 3 dB below `gain[0]`, interpolated linearly in log f.
fn minus_3db_bandwidth(frequency: &[f64], gain: &[f64]) -> Option<f64> {
    if gain[0] <= 0.0 {
        return None;
    }
    let db: Vec<f64> = gain.iter().map(|g| 20.0 * (g / gain[0]).log10()).collect();
    let k = db.iter().position(|&d| d <= -3.0)?;
    let s = (-3.0 - db[k - 1]) / (db[k] - db[k - 1]);
    let (l0, l1) = (frequency[k - 1].ln(), frequency[k].ln());
    Some((l0 + s * (l1 - l0)).exp())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};
    use std::f64::consts::PI;

    const DT: f64 = 0.01;
    const DURATION: f64 = 180.0;
    const F_START: f64 = 0.02;
    const F_END: f64 = 10.0;

    /// Substeps of the simulation per output sample: the first-order hold between substeps
    /// attenuates the input by sinc²(f Δt / SUBSTEPS), 1.3e-5 at 4 Hz.
    const SUBSTEPS: usize = 20;

    /// Exponential chirp of unit amplitude sweeping `F_START` → `F_END` over the record:
    /// equal time per octave, matching the log-spaced bins.
    fn chirp_at(t: f64) -> f64 {
        let octaves = (F_END / F_START).ln();
        let cycles = F_START * DURATION / octaves * ((octaves * t / DURATION).exp() - 1.0);
        (2.0 * PI * cycles).sin()
    }

    /// The chirp sampled at `DT` and the response of `ẋ = A x + B u`, `y = C x` to it.
    /// The system is integrated exactly for an input linear between substeps (first-order
    /// hold: the exponential of the augmented matrix `[[A, B, 0], [0, 0, 1], [0, 0, 0]] h` of
    /// state, input and input rate).
    fn chirp_response(a: DMatrix<f64>, b: &[f64], c: &[f64]) -> [Vec<f64>; 3] {
        let n = a.nrows();
        let h = DT / SUBSTEPS as f64;
        let mut augmented = DMatrix::<f64>::zeros(n + 2, n + 2);
        augmented.view_mut((0, 0), (n, n)).copy_from(&a);
        augmented
            .view_mut((0, n), (n, 1))
            .copy_from(&DVector::from_column_slice(b));
        augmented[(n, n + 1)] = 1.0;
        let transition = (augmented * h).exp();
        let phi = transition.view((0, 0), (n, n)).into_owned();
        let gamma_u = transition.view((0, n), (n, 1)).into_owned();
        let gamma_rate = transition.view((0, n + 1), (n, 1)).into_owned();
        let c = DVector::from_column_slice(c);
        let samples = (DURATION / DT).round() as usize;
        let mut x = DVector::<f64>::zeros(n);
        let (mut t, mut u, mut y) = (vec![], vec![], vec![]);
        for k in 0..samples {
            let tk = k as f64 * DT;
            t.push(tk);
            u.push(chirp_at(tk));
            y.push(c.dot(&x));
            for j in 0..SUBSTEPS {
                let (u0, u1) = (
                    chirp_at(tk + j as f64 * h),
                    chirp_at(tk + (j + 1) as f64 * h),
                );
                x = &phi * &x + &gamma_u * u0 + &gamma_rate * ((u1 - u0) / h);
            }
        }
        [t, u, y]
    }

    fn check(
        name: &str,
        response: &FrequencyResponse,
        exact: impl Fn(f64) -> Complex<f64>,
        gain_tolerance: f64,
        phase_tolerance: f64,
    ) -> (f64, f64) {
        let (mut worst_gain, mut worst_phase) = (0.0_f64, 0.0_f64);
        for (k, &f) in response.frequency.iter().enumerate() {
            let h = exact(f);
            let gain_error = response.gain[k] / h.norm() - 1.0;
            let phase_error = response.phase_deg[k] - h.arg().to_degrees();
            worst_gain = worst_gain.max(gain_error.abs());
            worst_phase = worst_phase.max(phase_error.abs());
            assert!(response.coherence[k] > 0.999, "{name} {f} Hz");
        }
        println!(
            "{name}: worst gain error {worst_gain:.2e}, worst phase error {worst_phase:.2e} deg"
        );
        assert!(
            worst_gain < gain_tolerance,
            "{name}: gain error {worst_gain}"
        );
        assert!(
            worst_phase < phase_tolerance,
            "{name}: phase error {worst_phase}"
        );
        (worst_gain, worst_phase)
    }

    #[test]
    fn first_order_lag_gain_phase_and_bandwidth() {
        let (gain, tau) = (0.3, 0.08);
        let [t, u, y] = chirp_response(
            DMatrix::from_element(1, 1, -1.0 / tau),
            &[1.0 / tau],
            &[gain],
        );
        let r = frequency_response(&t, &u, &y, 0.1, 4.0, 60).expect("response");
        assert_eq!(r.segments, 15);
        let exact = |f: f64| Complex::new(gain, 0.0) / Complex::new(1.0, 2.0 * PI * f * tau);
        // Tolerances: gain 1.5e-3 relative, phase 0.2° (measured 3.9e-4, 0.067°).
        check("first order", &r, exact, 1.5e-3, 0.2);
        // The exact −3 dB point relative to |H(f0)|: |H(f)|² = |H(f0)|² 10^(−0.3).
        let ratio = 10f64.powf(-0.3);
        let w0 = 2.0 * PI * 0.1 * tau;
        let w3 = (((1.0 + w0 * w0) / ratio) - 1.0).sqrt();
        let f3 = w3 / (2.0 * PI * tau);
        let bandwidth = r.bandwidth.expect("bandwidth");
        println!("first order bandwidth {bandwidth} Hz, exact {f3} Hz");
        assert!((bandwidth / f3 - 1.0).abs() < 1e-3); // measured 2.2e-4
    }

    #[test]
    fn second_order_with_zero() {
        // A yaw-rate-like response K ωn² (1 + s Tz) / (s² + 2ζ ωn s + ωn²).
        let (gain, zeta, omega_n, t_z) = (0.35, 0.6, 2.0 * PI * 1.2, 0.05);
        let a =
            DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -omega_n * omega_n, -2.0 * zeta * omega_n]);
        let k = gain * omega_n * omega_n;
        let [t, u, y] = chirp_response(a, &[0.0, 1.0], &[k, k * t_z]);
        let r = frequency_response(&t, &u, &y, 0.1, 4.0, 60).expect("response");
        let exact = |f: f64| {
            let s = Complex::new(0.0, 2.0 * PI * f);
            gain * omega_n * omega_n * (1.0 + s * t_z)
                / (s * s + 2.0 * zeta * omega_n * s + omega_n * omega_n)
        };
        // Measured 7.0e-4 and 0.091°.
        check("second order", &r, exact, 1.5e-3, 0.2);
        // Bandwidth against the exact gain curve's −3 dB point (bisection on |H|).
        let target = exact(0.1).norm() * 10f64.powf(-3.0 / 20.0);
        let (mut lo, mut hi) = (1.0, 4.0);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if exact(mid).norm() > target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let bandwidth = r.bandwidth.expect("bandwidth");
        println!("second order bandwidth {bandwidth} Hz, exact {lo} Hz");
        assert!((bandwidth / lo - 1.0).abs() < 1e-3); // measured 1.7e-4
    }

    #[test]
    fn output_noise_lowers_the_coherence_not_the_gain() {
        // H1 is unbiased by noise on the output: uniform noise of ±0.1 (the response amplitude
        // is 0.3 at low frequency, 0.14 at 4 Hz) lowers the coherence γ², and the gain moves by
        // a random error of the size the coherence predicts, √((1 − γ²) / (2 γ² n_d)) (Bendat &
        // Piersol, Random Data: normalised random error of a gain estimate); a sweep passes
        // each frequency in about one segment, n_d ≈ 1.
        // Checked: within 3 of those standard errors at every bin.
        let (gain, tau) = (0.3, 0.08);
        let [t, u, y] = chirp_response(
            DMatrix::from_element(1, 1, -1.0 / tau),
            &[1.0 / tau],
            &[gain],
        );
        let mut state: u64 = 7;
        let noisy: Vec<f64> = y
            .iter()
            .map(|v| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                v + 0.2 * ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5)
            })
            .collect();
        let clean = frequency_response(&t, &u, &y, 0.1, 4.0, 20).expect("clean");
        let r = frequency_response(&t, &u, &noisy, 0.1, 4.0, 20).expect("noisy");
        let mut worst: f64 = 0.0;
        for k in 0..20 {
            let change = (r.gain[k] / clean.gain[k] - 1.0).abs();
            let gamma2 = r.coherence[k];
            let random_error = ((1.0 - gamma2) / (2.0 * gamma2)).sqrt();
            worst = worst.max(change / random_error);
            assert!(
                change < 3.0 * random_error,
                "{} Hz: {change} vs {random_error}",
                r.frequency[k]
            );
        }
        let lowest = r.coherence.iter().copied().fold(1.0, f64::min);
        println!(
            "noise: worst gain change {worst:.2} standard errors, lowest coherence {lowest:.3}"
        );
        assert!(lowest < 0.95 && r.coherence[0] > lowest);
    }

    #[test]
    fn phase_is_unwrapped_through_minus_180() {
        // Three first-order lags in series: the phase passes −180° near 2.2 Hz.
        let tau = 0.125;
        let p = 1.0 / tau;
        #[rustfmt::skip]
        let a = DMatrix::from_row_slice(3, 3, &[
            -p, 0.0, 0.0,
            p, -p, 0.0,
            0.0, p, -p,
        ]);
        let [t, u, y] = chirp_response(a, &[p, 0.0, 0.0], &[0.0, 0.0, 1.0]);
        let r = frequency_response(&t, &u, &y, 0.1, 4.0, 60).expect("response");
        let last = *r.phase_deg.last().expect("bins");
        let exact = -3.0 * (2.0 * PI * 4.0 * tau).atan().to_degrees();
        assert!(exact < -180.0);
        assert!((last - exact).abs() < 1.0, "{last} vs {exact}");
    }

    #[test]
    fn bad_inputs_are_errors() {
        let t: Vec<f64> = (0..12000).map(|k| k as f64 * DT).collect();
        let u: Vec<f64> = t.iter().map(|&t| chirp_at(t)).collect();
        let y = u.clone();
        assert!(matches!(
            frequency_response(&t, &u, &y[1..], 0.1, 4.0, 10),
            Err(MetricsError::LengthMismatch { .. })
        ));
        assert!(matches!(
            frequency_response(&t, &u, &y, 0.1, 60.0, 10),
            Err(MetricsError::InvalidParameter {
                parameter: "f1",
                ..
            })
        ));
        assert!(matches!(
            frequency_response(&t, &u, &y, 0.01, 4.0, 10),
            Err(MetricsError::InvalidParameter {
                parameter: "f0",
                ..
            })
        ));
        assert!(matches!(
            frequency_response(&t, &u, &y, 0.1, 4.0, 1),
            Err(MetricsError::InvalidParameter {
                parameter: "bins",
                ..
            })
        ));
        let mut jittered = t.clone();
        jittered[100] += 0.3 * DT;
        assert!(matches!(
            frequency_response(&jittered, &u, &y, 0.1, 4.0, 10),
            Err(MetricsError::NonUniformSampling { index: 100, .. })
        ));
        let zeros = vec![0.0; t.len()];
        assert!(matches!(
            frequency_response(&t, &zeros, &y, 0.1, 4.0, 10),
            Err(MetricsError::NotMeasurable { .. })
        ));
        // Identity: gain 1, phase 0, no bandwidth.
        let r = frequency_response(&t, &u, &y, 0.1, 4.0, 10).expect("identity");
        assert!(r.gain.iter().all(|g| (g - 1.0).abs() < 1e-12));
        assert!(r.phase_deg.iter().all(|p| p.abs() < 1e-9));
        assert_eq!(r.bandwidth, None);
    }
}
