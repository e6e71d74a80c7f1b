//! Checks and elementary operations on sampled signals shared by the metrics: validation with
//! named errors, linear interpolation, level crossings, window means and straight-line fits.

use super::MetricsError;

/// `x` has at least `min` samples, all finite.
pub(crate) fn require_finite(
    signal: &'static str,
    x: &[f64],
    min: usize,
) -> Result<(), MetricsError> {
    if x.len() < min {
        return Err(MetricsError::TooShort {
            signal,
            len: x.len(),
            min,
        });
    }
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(MetricsError::NonFinite {
            signal,
            index,
            value: x[index],
        }),
        None => Ok(()),
    }
}

/// A time axis: at least `min` finite samples, strictly increasing.
pub(crate) fn require_time(
    signal: &'static str,
    t: &[f64],
    min: usize,
) -> Result<(), MetricsError> {
    require_finite(signal, t, min)?;
    match t.windows(2).position(|w| w[1] <= w[0]) {
        Some(k) => Err(MetricsError::NotIncreasing {
            signal,
            index: k + 1,
            value: t[k + 1],
            previous: t[k],
        }),
        None => Ok(()),
    }
}

/// A signal sampled on the time axis `reference` of `len` samples: same length, finite.
pub(crate) fn require_signal(
    signal: &'static str,
    x: &[f64],
    reference: &'static str,
    len: usize,
) -> Result<(), MetricsError> {
    if x.len() != len {
        return Err(MetricsError::LengthMismatch {
            signal,
            len: x.len(),
            reference,
            expected: len,
        });
    }
    require_finite(signal, x, 0)
}

/// A finite, strictly positive scalar parameter.
pub(crate) fn require_positive(parameter: &'static str, value: f64) -> Result<(), MetricsError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(MetricsError::InvalidParameter {
            parameter,
            value,
            requirement: "must be finite and positive",
        })
    }
}

/// Linear interpolation of `(t, x)` at `tq`, `t` increasing; `tq` outside `[t₀, t_end]`
/// takes the end value (callers only ask inside the span).
pub(crate) fn interpolate(t: &[f64], x: &[f64], tq: f64) -> f64 {
    let n = t.len();
    if tq <= t[0] {
        return x[0];
    }
    if tq >= t[n - 1] {
        return x[n - 1];
    }
    // First index with t[k] > tq; 1 ≤ k ≤ n - 1 here.
    let k = t.partition_point(|&tk| tk <= tq);
    let s = (tq - t[k - 1]) / (t[k] - t[k - 1]);
    x[k - 1] + s * (x[k] - x[k - 1])
}

/// The first time at or after sample `from` at which `x` reaches `level` from below, linearly
/// interpolated between the two samples that straddle it; `t[from]` when `x[from] ≥ level`.
pub(crate) fn first_rise_through(t: &[f64], x: &[f64], level: f64, from: usize) -> Option<f64> {
    if from >= x.len() {
        return None;
    }
    if x[from] >= level {
        return Some(t[from]);
    }
    (from + 1..x.len()).find(|&k| x[k] >= level).map(|k| {
        let s = (level - x[k - 1]) / (x[k] - x[k - 1]);
        t[k - 1] + s * (t[k] - t[k - 1])
    })
}

/// Mean of `x[range]`.
pub(crate) fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

/// Least-squares straight line `y = intercept + slope x`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct LineFit {
    pub intercept: f64,
    pub slope: f64,
    /// Root mean square of the residuals, units of `y`.
    pub rms_residual: f64,
}

/// Fits `y = a + b x` to the pairs `(x[k], y[k])` for `k` in `indices`; `None` when fewer than
/// two distinct `x`. Centred sums keep the normal equations well conditioned.
pub(crate) fn fit_line(x: &[f64], y: &[f64], indices: &[usize]) -> Option<LineFit> {
    if indices.len() < 2 {
        return None;
    }
    let n = indices.len() as f64;
    let x_mean = indices.iter().map(|&k| x[k]).sum::<f64>() / n;
    let y_mean = indices.iter().map(|&k| y[k]).sum::<f64>() / n;
    let (mut sxx, mut sxy) = (0.0, 0.0);
    for &k in indices {
        let dx = x[k] - x_mean;
        sxx += dx * dx;
        sxy += dx * (y[k] - y_mean);
    }
    let x_scale = indices.iter().map(|&k| x[k].abs()).fold(0.0, f64::max);
    if sxx <= (1e-12 * x_scale).powi(2) * n {
        return None;
    }
    let slope = sxy / sxx;
    let intercept = y_mean - slope * x_mean;
    let sum_sq = indices
        .iter()
        .map(|&k| (y[k] - intercept - slope * x[k]).powi(2))
        .sum::<f64>();
    Some(LineFit {
        intercept,
        slope,
        rms_residual: (sum_sq / n).sqrt(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_is_exact_on_a_line_and_clamps_at_the_ends() {
        let t = [0.0, 0.5, 1.5, 3.0];
        let x: Vec<f64> = t.iter().map(|t| 2.0 * t - 1.0).collect();
        for tq in [0.0, 0.2, 0.5, 1.0, 2.9, 3.0] {
            assert!((interpolate(&t, &x, tq) - (2.0 * tq - 1.0)).abs() < 1e-15);
        }
        assert_eq!(interpolate(&t, &x, -1.0), -1.0);
        assert_eq!(interpolate(&t, &x, 4.0), 5.0);
    }

    #[test]
    fn rise_crossing_is_interpolated() {
        let t = [0.0, 1.0, 2.0, 3.0];
        let x = [0.0, 0.2, 0.6, 1.0];
        assert_eq!(first_rise_through(&t, &x, 0.5, 0), Some(1.75));
        assert_eq!(first_rise_through(&t, &x, 1.1, 0), None);
        assert_eq!(first_rise_through(&t, &x, 0.1, 2), Some(2.0));
    }

    #[test]
    fn line_fit_recovers_slope_and_rejects_a_single_abscissa() {
        let x = [1.0, 2.0, 3.0, 4.0];
        let y = [3.5, 5.0, 6.5, 8.0];
        let fit = fit_line(&x, &y, &[0, 1, 2, 3]).expect("fit");
        assert!((fit.slope - 1.5).abs() < 1e-15 && (fit.intercept - 2.0).abs() < 1e-14);
        assert!(fit.rms_residual < 1e-15);
        assert!(fit_line(&[2.0, 2.0], &[1.0, 3.0], &[0, 1]).is_none());
    }

    #[test]
    fn validation_names_the_fault() {
        assert_eq!(
            require_time("t", &[0.0, 1.0, 1.0], 2),
            Err(MetricsError::NotIncreasing {
                signal: "t",
                index: 2,
                value: 1.0,
                previous: 1.0
            })
        );
        assert!(matches!(
            require_finite("x", &[0.0, f64::NAN], 1),
            Err(MetricsError::NonFinite { index: 1, .. })
        ));
        assert!(matches!(
            require_signal("x", &[0.0], "t", 2),
            Err(MetricsError::LengthMismatch {
                len: 1,
                expected: 2,
                ..
            })
        ));
        assert!(require_positive("m", -1.0).is_err() && require_positive("m", f64::NAN).is_err());
    }
}
