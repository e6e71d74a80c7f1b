//! Procedural road profiles across the whole road width (functions of x, plus an optional
//! lateral sine), on a level base at `height0`. Lengths in metres along +x from `x0`.
//!
//! * ramp: `z = height0 + height·clamp((x − x0)/length, 0, 1)`; at the two kinks the
//!   gradient is the one of the piece to the right (x0 → ramp slope, x0 + length → 0);
//! * bump: `z = height0 + height/2·(1 − cos(2π(x − x0)/length))` on `[x0, x0 + length]`;
//! * cleat: a plateau of `height` over `[x0, x0 + length]` whose two flanks are half-cosine
//!   steps of horizontal width `edge` inside the footprint, so the profile is C¹ and its
//!   normal is defined everywhere (steepest flank slope `π·height/(2·edge)`);
//! * sine: `z = height0 + amplitude·sin(2π(x − x0)/wavelength)
//!   + amplitude_y·sin(2π y/wavelength_y)` (the lateral term only when `wavelength_y > 0`).

use std::f64::consts::PI;

use super::analytic::HeightField;
use super::RoadError;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampSurface {
    pub height0: f64,
    pub x0: f64,
    pub length: f64,
    pub height: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BumpSurface {
    pub height0: f64,
    pub x0: f64,
    pub length: f64,
    pub height: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CleatSurface {
    pub height0: f64,
    pub x0: f64,
    pub length: f64,
    pub height: f64,
    pub edge: f64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineSurface {
    pub height0: f64,
    pub x0: f64,
    pub amplitude: f64,
    pub wavelength: f64,
    pub amplitude_y: f64,
    pub wavelength_y: f64,
}

fn positive(value: f64, what: &str) -> Result<(), RoadError> {
    if !(value.is_finite() && value > 0.0) {
        return Err(RoadError::Config(format!(
            "{what} must be finite and > 0, got {value}"
        )));
    }
    Ok(())
}

fn finite(value: f64, what: &str) -> Result<(), RoadError> {
    if !value.is_finite() {
        return Err(RoadError::Config(format!(
            "{what} must be finite, got {value}"
        )));
    }
    Ok(())
}

impl RampSurface {
    pub fn new(height0: f64, x0: f64, length: f64, height: f64) -> Result<Self, RoadError> {
        finite(height0, "ramp height0")?;
        finite(x0, "ramp x0")?;
        positive(length, "ramp length")?;
        finite(height, "ramp height")?;
        Ok(RampSurface {
            height0,
            x0,
            length,
            height,
        })
    }
}

impl HeightField for RampSurface {
    fn evaluate(&self, x: f64, _y: f64) -> Option<(f64, [f64; 2])> {
        let s = (x - self.x0) / self.length;
        if s < 0.0 {
            Some((self.height0, [0.0, 0.0]))
        } else if s < 1.0 {
            Some((
                self.height0 + self.height * s,
                [self.height / self.length, 0.0],
            ))
        } else {
            Some((self.height0 + self.height, [0.0, 0.0]))
        }
    }
}

impl BumpSurface {
    pub fn new(height0: f64, x0: f64, length: f64, height: f64) -> Result<Self, RoadError> {
        finite(height0, "bump height0")?;
        finite(x0, "bump x0")?;
        positive(length, "bump length")?;
        finite(height, "bump height")?;
        Ok(BumpSurface {
            height0,
            x0,
            length,
            height,
        })
    }
}

impl HeightField for BumpSurface {
    fn evaluate(&self, x: f64, _y: f64) -> Option<(f64, [f64; 2])> {
        let s = x - self.x0;
        if !(0.0..=self.length).contains(&s) {
            return Some((self.height0, [0.0, 0.0]));
        }
        let w = 2.0 * PI / self.length;
        let z = self.height0 + 0.5 * self.height * (1.0 - (w * s).cos());
        Some((z, [0.5 * self.height * w * (w * s).sin(), 0.0]))
    }
}

impl CleatSurface {
    pub fn new(
        height0: f64,
        x0: f64,
        length: f64,
        height: f64,
        edge: f64,
    ) -> Result<Self, RoadError> {
        finite(height0, "cleat height0")?;
        finite(x0, "cleat x0")?;
        positive(length, "cleat length")?;
        finite(height, "cleat height")?;
        positive(edge, "cleat edge")?;
        if edge > 0.5 * length {
            return Err(RoadError::Config(format!(
                "cleat edge {edge} m is more than half the cleat length {length} m"
            )));
        }
        Ok(CleatSurface {
            height0,
            x0,
            length,
            height,
            edge,
        })
    }
}

impl HeightField for CleatSurface {
    fn evaluate(&self, x: f64, _y: f64) -> Option<(f64, [f64; 2])> {
        let s = x - self.x0;
        let (h, e, l) = (self.height, self.edge, self.length);
        let w = PI / e;
        let (dz, g) = if !(0.0..=l).contains(&s) {
            (0.0, 0.0)
        } else if s < e {
            (0.5 * h * (1.0 - (w * s).cos()), 0.5 * h * w * (w * s).sin())
        } else if s <= l - e {
            (h, 0.0)
        } else {
            let r = l - s;
            (
                0.5 * h * (1.0 - (w * r).cos()),
                -0.5 * h * w * (w * r).sin(),
            )
        };
        Some((self.height0 + dz, [g, 0.0]))
    }
}

impl SineSurface {
    pub fn new(
        height0: f64,
        x0: f64,
        amplitude: f64,
        wavelength: f64,
        amplitude_y: f64,
        wavelength_y: f64,
    ) -> Result<Self, RoadError> {
        finite(height0, "sine height0")?;
        finite(x0, "sine x0")?;
        finite(amplitude, "sine amplitude")?;
        positive(wavelength, "sine wavelength")?;
        finite(amplitude_y, "sine amplitude_y")?;
        if !(wavelength_y.is_finite() && wavelength_y >= 0.0) {
            return Err(RoadError::Config(format!(
                "sine wavelength_y must be finite and ≥ 0 (0: no lateral wave), got {wavelength_y}"
            )));
        }
        Ok(SineSurface {
            height0,
            x0,
            amplitude,
            wavelength,
            amplitude_y,
            wavelength_y,
        })
    }
}

impl HeightField for SineSurface {
    fn evaluate(&self, x: f64, y: f64) -> Option<(f64, [f64; 2])> {
        let kx = 2.0 * PI / self.wavelength;
        let phase = kx * (x - self.x0);
        let mut z = self.height0 + self.amplitude * phase.sin();
        let gx = self.amplitude * kx * phase.cos();
        let mut gy = 0.0;
        if self.wavelength_y > 0.0 {
            let ky = 2.0 * PI / self.wavelength_y;
            z += self.amplitude_y * (ky * y).sin();
            gy = self.amplitude_y * ky * (ky * y).cos();
        }
        Some((z, [gx, gy]))
    }
}
