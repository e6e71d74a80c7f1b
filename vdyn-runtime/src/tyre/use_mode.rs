//! MFeval's 3-digit use mode (README "use_mode"): hundreds 1|2 = input limit checks on|off,
//! tens 1|2 = alpha* = alpha, gamma* = gamma (TNO) | alpha* = tan(alpha)·sgn(Vx), gamma* =
//! sin(gamma) (book 4.E3/4.E4), units 1|2 = combined slip without|with turn slip.
//!
//! The ADAMS `USE_MODE` key of a `.tir` file means something else (which forces are computed,
//! transient or not) and is not mapped onto this.

use super::TyreError;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UseMode {
    /// Clip inputs to the file's ranges, clip the curvature factors to <= 1, low-speed model.
    pub limit_checks: bool,
    /// Book definitions alpha* = tan(alpha)·sgn(Vx), gamma* = sin(gamma).
    pub alpha_star: bool,
    /// Turn slip (zeta factors, book §4.3.3).
    pub turn_slip: bool,
}

impl UseMode {
    /// 111: limit checks, TNO alpha*/gamma*, combined slip without turn slip.
    pub const DEFAULT: UseMode = UseMode {
        limit_checks: true,
        alpha_star: false,
        turn_slip: false,
    };

    pub fn from_code(code: i64) -> Result<UseMode, TyreError> {
        let digit = |d: i64| match d {
            1 => Some(false),
            2 => Some(true),
            _ => None,
        };
        if !(100..=999).contains(&code) {
            return Err(TyreError::UseMode(code));
        }
        let (h, t, u) = (code / 100, (code / 10) % 10, code % 10);
        match (digit(h), digit(t), digit(u)) {
            (Some(no_limits), Some(alpha_star), Some(turn_slip)) => Ok(UseMode {
                limit_checks: !no_limits,
                alpha_star,
                turn_slip,
            }),
            _ => Err(TyreError::UseMode(code)),
        }
    }

    pub fn code(&self) -> i64 {
        (if self.limit_checks { 100 } else { 200 })
            + (if self.alpha_star { 20 } else { 10 })
            + (if self.turn_slip { 2 } else { 1 })
    }
}

impl Default for UseMode {
    fn default() -> Self {
        Self::DEFAULT
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_round_trip() {
        for code in [111, 112, 121, 122, 211, 212, 221, 222] {
            assert_eq!(UseMode::from_code(code).unwrap().code(), code);
        }
        for bad in [0, 11, 113, 131, 311, 1111, -111] {
            assert!(UseMode::from_code(bad).is_err(), "{bad}");
        }
        assert!(UseMode::from_code(212).unwrap().turn_slip);
        assert!(!UseMode::from_code(212).unwrap().limit_checks);
    }
}
