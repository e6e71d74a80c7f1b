//! The `[UNITS]` section: factors that take a property-file value to SI. Every parameter of
//! known dimension ([`Dimension`]) is multiplied by its factor when the file is read; the Magic
//! Formula coefficients themselves (P*, Q*, R*, S*, scaling factors) are dimensionless by
//! definition (TNO: slips in radians, loads normalised by FNOMIN, lengths by R0) and are not
//! converted.

/// Physical dimension of a parameter, as a product of the base units of `[UNITS]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    None,
    Length,
    Force,
    Angle,
    Mass,
    Time,
    Pressure,
    /// 1/time (Hz)
    Frequency,
    /// length/time
    Speed,
    /// length/time²
    Acceleration,
    /// force/length
    Stiffness,
    /// force·time/length
    Damping,
    /// force·length/angle
    AngularStiffness,
    /// mass·length²
    Inertia,
}

/// A unit name `UnitSystem::set` does not know.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownUnitName(pub String);

/// Factors to SI of the base units of one file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitSystem {
    pub length: f64,
    pub force: f64,
    pub angle: f64,
    pub mass: f64,
    pub time: f64,
    /// `None`: derived as force/length².
    pub pressure: Option<f64>,
}

impl Default for UnitSystem {
    fn default() -> Self {
        UnitSystem {
            length: 1.0,
            force: 1.0,
            angle: 1.0,
            mass: 1.0,
            time: 1.0,
            pressure: None,
        }
    }
}

impl UnitSystem {
    /// Set the base unit `key` (LENGTH, FORCE, ANGLE, MASS, TIME, PRESSURE) from its name.
    /// `Ok(false)`: not a unit key. `Err`: unit name not known.
    pub fn set(&mut self, key: &str, unit: &str) -> Result<bool, UnknownUnitName> {
        let u = unit.trim().to_ascii_lowercase().replace([' ', '-'], "_");
        let factor = match key {
            "LENGTH" => length_factor(&u),
            "FORCE" => force_factor(&u),
            "ANGLE" => angle_factor(&u),
            "MASS" => mass_factor(&u),
            "TIME" => time_factor(&u),
            "PRESSURE" => pressure_factor(&u),
            _ => return Ok(false),
        }
        .ok_or_else(|| UnknownUnitName(unit.to_string()))?;
        match key {
            "LENGTH" => self.length = factor,
            "FORCE" => self.force = factor,
            "ANGLE" => self.angle = factor,
            "MASS" => self.mass = factor,
            "TIME" => self.time = factor,
            _ => self.pressure = Some(factor),
        }
        Ok(true)
    }

    /// Factor taking a value of dimension `d` in this unit system to SI.
    pub fn factor(&self, d: Dimension) -> f64 {
        match d {
            Dimension::None => 1.0,
            Dimension::Length => self.length,
            Dimension::Force => self.force,
            Dimension::Angle => self.angle,
            Dimension::Mass => self.mass,
            Dimension::Time => self.time,
            Dimension::Pressure => self
                .pressure
                .unwrap_or(self.force / (self.length * self.length)),
            Dimension::Frequency => 1.0 / self.time,
            Dimension::Speed => self.length / self.time,
            Dimension::Acceleration => self.length / (self.time * self.time),
            Dimension::Stiffness => self.force / self.length,
            Dimension::Damping => self.force * self.time / self.length,
            Dimension::AngularStiffness => self.force * self.length / self.angle,
            Dimension::Inertia => self.mass * self.length * self.length,
        }
    }
}

fn length_factor(u: &str) -> Option<f64> {
    Some(match u {
        "meter" | "meters" | "metre" | "metres" | "m" => 1.0,
        "millimeter" | "millimeters" | "millimetre" | "millimetres" | "mm" => 1e-3,
        "centimeter" | "centimeters" | "centimetre" | "centimetres" | "cm" => 1e-2,
        "kilometer" | "kilometers" | "kilometre" | "kilometres" | "km" => 1e3,
        "inch" | "inches" | "in" => 0.0254,
        "foot" | "feet" | "ft" => 0.3048,
        "mile" | "miles" => 1609.344,
        _ => return None,
    })
}

fn force_factor(u: &str) -> Option<f64> {
    Some(match u {
        "newton" | "newtons" | "n" => 1.0,
        "kilonewton" | "kilonewtons" | "kn" | "kilo_newton" => 1e3,
        "meganewton" | "mn" => 1e6,
        "millinewton" => 1e-3,
        "dyne" | "dynes" => 1e-5,
        "pound_force" | "pounds_force" | "lbf" | "pound" | "pounds" => 4.448_221_615_260_5,
        "kilogram_force" | "kgf" | "kilopond" | "kp" => 9.806_65,
        "ounce_force" | "ozf" => 0.278_013_850_953_781_2,
        _ => return None,
    })
}

fn angle_factor(u: &str) -> Option<f64> {
    Some(match u {
        "radian" | "radians" | "rad" => 1.0,
        "degree" | "degrees" | "deg" => std::f64::consts::PI / 180.0,
        _ => return None,
    })
}

fn mass_factor(u: &str) -> Option<f64> {
    Some(match u {
        "kg" | "kilogram" | "kilograms" => 1.0,
        "gram" | "grams" | "g" => 1e-3,
        "tonne" | "tonnes" | "megagram" | "t" => 1e3,
        "pound_mass" | "pounds_mass" | "lbm" | "lb" => 0.453_592_37,
        "slug" | "slugs" => 14.593_902_937_206_364,
        "kpound_mass" => 453.592_37,
        _ => return None,
    })
}

fn time_factor(u: &str) -> Option<f64> {
    Some(match u {
        "second" | "seconds" | "sec" | "s" => 1.0,
        "millisecond" | "milliseconds" | "ms" => 1e-3,
        "minute" | "minutes" | "min" => 60.0,
        "hour" | "hours" | "h" => 3600.0,
        _ => return None,
    })
}

fn pressure_factor(u: &str) -> Option<f64> {
    Some(match u {
        "pascal" | "pascals" | "pa" => 1.0,
        "kilopascal" | "kpa" => 1e3,
        "megapascal" | "mpa" => 1e6,
        "bar" => 1e5,
        "millibar" | "mbar" => 1e2,
        "psi" => 6_894.757_293_168_361,
        "atm" | "atmosphere" => 101_325.0,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derived_factors() {
        let mut u = UnitSystem::default();
        assert_eq!(u.set("LENGTH", "'mm'".trim_matches('\'')), Ok(true));
        assert_eq!(u.set("FORCE", "kN"), Ok(true));
        assert_eq!(u.set("ANGLE", "degree"), Ok(true));
        assert_eq!(u.set("FILE_TYPE", "x"), Ok(false));
        assert_eq!(
            u.set("LENGTH", "furlong"),
            Err(UnknownUnitName("furlong".into()))
        );
        assert!((u.factor(Dimension::Stiffness) - 1e6).abs() < 1e-6);
        assert!((u.factor(Dimension::Pressure) - 1e9).abs() < 1e-3);
        assert!((u.factor(Dimension::Angle) - 0.017_453_292_519_943_295).abs() < 1e-18);
        u.set("PRESSURE", "bar").unwrap();
        assert_eq!(u.factor(Dimension::Pressure), 1e5);
        assert!(
            (u.factor(Dimension::AngularStiffness) - 1e3 * 1e-3 * 180.0 / std::f64::consts::PI)
                .abs()
                < 1e-9
        );
    }
}
