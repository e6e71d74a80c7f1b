//! The flat road: a plane through (0, 0, height0) with grade `slope` along x and cross slope
//! `bank` along y, both angles in radians:
//!
//! `z = height0 + x·tan(slope) + y·tan(bank)`.
//!
//! `slope > 0` climbs in +x (uphill when driving forward); `bank > 0` is a positive rotation
//! about +x (ISO 8855), which lifts the left (+y) side.

use super::analytic::HeightField;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlatSurface {
    pub height0: f64,
    /// tan(slope) = ∂z/∂x.
    pub grade_x: f64,
    /// tan(bank) = ∂z/∂y.
    pub grade_y: f64,
}

impl FlatSurface {
    pub fn new(height0: f64, slope: f64, bank: f64) -> FlatSurface {
        FlatSurface {
            height0,
            grade_x: slope.tan(),
            grade_y: bank.tan(),
        }
    }
}

impl HeightField for FlatSurface {
    #[inline]
    fn evaluate(&self, x: f64, y: f64) -> Option<(f64, [f64; 2])> {
        Some((
            self.height0 + x * self.grade_x + y * self.grade_y,
            [self.grade_x, self.grade_y],
        ))
    }
}
