//! Smooth corners for the steering programs: the cubic smoothstep `s(u) = 3u² − 2u³` and its
//! integral, so a rate profile built from it has a continuous rate and a finite (piecewise
//! continuous) acceleration, and the rheonomic `δ̈` of the steered knuckles stays finite.

/// `s(u) = 3u² − 2u³` on `[0, 1]`, clamped outside: value, first and second derivative in `u`.
pub fn smoothstep(u: f64) -> (f64, f64, f64) {
    if u <= 0.0 {
        (0.0, 0.0, 0.0)
    } else if u >= 1.0 {
        (1.0, 0.0, 0.0)
    } else {
        (u * u * (3.0 - 2.0 * u), 6.0 * u * (1.0 - u), 6.0 - 12.0 * u)
    }
}

/// `S(u) = ∫₀ᵘ s = u³ − u⁴/2` on `[0, 1]` (`S(1) = 1/2`); for `u > 1`, `1/2 + (u − 1)`.
pub fn smoothstep_integral(u: f64) -> f64 {
    if u <= 0.0 {
        0.0
    } else if u >= 1.0 {
        0.5 + (u - 1.0)
    } else {
        u * u * u * (1.0 - 0.5 * u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smoothstep_derivatives_and_integral_match_finite_differences() {
        let h = 1e-6;
        for k in 1..100 {
            let u = k as f64 / 100.0;
            let (s, ds, dds) = smoothstep(u);
            let fd1 = (smoothstep(u + h).0 - smoothstep(u - h).0) / (2.0 * h);
            let fd2 = (smoothstep(u + h).1 - smoothstep(u - h).1) / (2.0 * h);
            let fdi = (smoothstep_integral(u + h) - smoothstep_integral(u - h)) / (2.0 * h);
            assert!((ds - fd1).abs() < 1e-8, "u = {u}");
            assert!((dds - fd2).abs() < 1e-7, "u = {u}");
            assert!((s - fdi).abs() < 1e-8, "u = {u}");
        }
        assert_eq!(smoothstep_integral(1.0), 0.5);
        assert_eq!(smoothstep(1.0), (1.0, 0.0, 0.0));
    }
}
