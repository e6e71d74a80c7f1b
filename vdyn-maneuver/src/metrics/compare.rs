//! Simulated against measured signals: RMSE and NRMSE over their common time span (seed
//! §IV-D, Tables 2–7).
//!
//! The simulation is linearly interpolated onto the measurement samples that lie inside both
//! records' spans; `RMSE = √(mean (sim − meas)²)` over those samples and
//! `NRMSE = RMSE / (max − min)` of the measurement over the same samples. The seed does not
//! define its NRMSE; its one quoted value, 2.04 km/h RMSE = 0.0235 NRMSE for the neutral-gear
//! coast-down (Table 2), implies a normaliser of 86.8 km/h, the speed range of a coast-down
//! from about 90 km/h, consistent with this range normalisation (a mean-speed normaliser
//! would be about half).

use serde::Serialize;

use super::signal::{interpolate, require_signal, require_time};
use super::MetricsError;

/// RMSE and NRMSE of one signal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Comparison {
    /// Root mean square error, signal units.
    pub rmse: f64,
    /// RMSE over the measurement's range (max − min); `None` for a constant measurement.
    pub nrmse: Option<f64>,
    /// Measurement samples compared.
    pub samples: usize,
    /// The common time span `[start, end]`, s.
    pub span: [f64; 2],
}

/// Compares `sim_signal` sampled at `t_sim` with `meas_signal` sampled at `t_meas` (both time
/// axes strictly increasing, s).
pub fn compare(
    t_sim: &[f64],
    sim_signal: &[f64],
    t_meas: &[f64],
    meas_signal: &[f64],
) -> Result<Comparison, MetricsError> {
    require_time("t_sim", t_sim, 2)?;
    require_signal("sim_signal", sim_signal, "t_sim", t_sim.len())?;
    require_time("t_meas", t_meas, 1)?;
    require_signal("meas_signal", meas_signal, "t_meas", t_meas.len())?;
    let start = t_sim[0].max(t_meas[0]);
    let end = t_sim[t_sim.len() - 1].min(t_meas[t_meas.len() - 1]);
    let common: Vec<usize> = (0..t_meas.len())
        .filter(|&k| t_meas[k] >= start && t_meas[k] <= end)
        .collect();
    if common.is_empty() {
        return Err(MetricsError::NotMeasurable {
            metric: "comparison",
            reason: format!(
                "no measurement sample inside the common span: simulation {}..{} s, \
                 measurement {}..{} s",
                t_sim[0],
                t_sim[t_sim.len() - 1],
                t_meas[0],
                t_meas[t_meas.len() - 1]
            ),
        });
    }
    let mut sum_sq = 0.0;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &k in &common {
        let error = interpolate(t_sim, sim_signal, t_meas[k]) - meas_signal[k];
        sum_sq += error * error;
        lo = lo.min(meas_signal[k]);
        hi = hi.max(meas_signal[k]);
    }
    let rmse = (sum_sq / common.len() as f64).sqrt();
    let range = hi - lo;
    Ok(Comparison {
        rmse,
        nrmse: (range > 0.0).then(|| rmse / range),
        samples: common.len(),
        span: [t_meas[common[0]], t_meas[common[common.len() - 1]]],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rmse_and_nrmse_of_a_known_error_over_the_common_span() {
        // A simulation linear in time (interpolation is exact) and a measurement that differs
        // by ±0.3 alternately, sampled on another grid that starts earlier and ends later.
        let t_sim: Vec<f64> = (0..=100).map(|k| 0.1 * k as f64).collect();
        let sim: Vec<f64> = t_sim.iter().map(|t| 2.0 * t + 1.0).collect();
        let t_meas: Vec<f64> = (0..=160).map(|k| -2.0 + 0.08 * k as f64).collect();
        let meas: Vec<f64> = t_meas
            .iter()
            .enumerate()
            .map(|(k, t)| 2.0 * t + 1.0 + if k % 2 == 0 { 0.3 } else { -0.3 })
            .collect();
        let c = compare(&t_sim, &sim, &t_meas, &meas).expect("compare");
        // Samples -2 + 0.08 k in [0, 10]: k = 25 ..= 150.
        assert_eq!(c.samples, 126);
        assert!((c.span[0] - 0.0).abs() < 1e-12 && (c.span[1] - 10.0).abs() < 1e-12);
        assert!((c.rmse - 0.3).abs() < 1e-12);
        // Measured range: from 2·0 + 1 − 0.3 (k = 25 is odd) to 2·10 + 1 + 0.3 (k = 150 even).
        let range = (21.0 + 0.3) - (1.0 - 0.3);
        assert!((c.nrmse.expect("range") - 0.3 / range).abs() < 1e-12);
    }

    #[test]
    fn identical_signals_and_a_constant_measurement() {
        let t: Vec<f64> = (0..50).map(|k| 0.02 * k as f64).collect();
        let x: Vec<f64> = t.iter().map(|t| (3.0 * t).sin()).collect();
        let c = compare(&t, &x, &t, &x).expect("compare");
        assert_eq!(c.rmse, 0.0);
        let flat = vec![1.0; t.len()];
        let c = compare(&t, &x, &t, &flat).expect("compare");
        assert_eq!(c.nrmse, None);
        assert!(c.rmse > 0.0);
    }

    #[test]
    fn disjoint_or_bad_records_are_errors() {
        let t: Vec<f64> = (0..10).map(|k| k as f64).collect();
        let later: Vec<f64> = t.iter().map(|t| t + 20.0).collect();
        let x = vec![0.0; 10];
        assert!(matches!(
            compare(&t, &x, &later, &x),
            Err(MetricsError::NotMeasurable { .. })
        ));
        assert!(matches!(
            compare(&t, &x[..9], &t, &x),
            Err(MetricsError::LengthMismatch { .. })
        ));
        assert!(matches!(
            compare(&[], &[], &t, &x),
            Err(MetricsError::TooShort { .. })
        ));
        let mut backwards = t.clone();
        backwards.swap(3, 4);
        assert!(matches!(
            compare(&t, &x, &backwards, &x),
            Err(MetricsError::NotIncreasing {
                signal: "t_meas",
                ..
            })
        ));
    }
}
