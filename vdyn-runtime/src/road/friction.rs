//! Friction per region: axis-aligned rectangles in x-y with their own μ over a default μ.
//! Regions are painted in order: where several overlap, the last one listed wins.

use super::config::FrictionRegion;
use super::RoadError;

#[derive(Debug, Clone, PartialEq)]
pub struct FrictionMap {
    default_mu: f64,
    regions: Vec<FrictionRegion>,
}

impl FrictionMap {
    pub fn new(default_mu: f64, regions: &[FrictionRegion]) -> Result<FrictionMap, RoadError> {
        check_mu(default_mu, "default mu")?;
        for (k, r) in regions.iter().enumerate() {
            check_mu(r.mu, &format!("friction region {k}"))?;
            if r.x_min.is_nan() || r.x_max.is_nan() || r.y_min.is_nan() || r.y_max.is_nan() {
                return Err(RoadError::Config(format!(
                    "friction region {k}: bound is NaN"
                )));
            }
            if r.x_min > r.x_max || r.y_min > r.y_max {
                return Err(RoadError::Config(format!(
                    "friction region {k}: empty rectangle x [{}, {}], y [{}, {}]",
                    r.x_min, r.x_max, r.y_min, r.y_max
                )));
            }
        }
        Ok(FrictionMap {
            default_mu,
            regions: regions.to_vec(),
        })
    }

    pub fn default_mu(&self) -> f64 {
        self.default_mu
    }

    /// The regions, in painting order (the last containing a point wins).
    pub fn regions(&self) -> &[FrictionRegion] {
        &self.regions
    }

    /// μ at (x, y): the last region containing the point (edges included), else `base`
    /// (the default μ, or a mesh material's μ).
    #[inline]
    pub fn mu_over(&self, base: f64, x: f64, y: f64) -> f64 {
        for r in self.regions.iter().rev() {
            if x >= r.x_min && x <= r.x_max && y >= r.y_min && y <= r.y_max {
                return r.mu;
            }
        }
        base
    }

    /// μ at (x, y) over the default μ.
    #[inline]
    pub fn mu(&self, x: f64, y: f64) -> f64 {
        self.mu_over(self.default_mu, x, y)
    }
}

pub(crate) fn check_mu(mu: f64, what: &str) -> Result<(), RoadError> {
    if !(mu.is_finite() && mu >= 0.0) {
        return Err(RoadError::Config(format!(
            "{what}: μ must be finite and ≥ 0, got {mu}"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn last_region_wins_and_default_elsewhere() {
        let regions = [
            FrictionRegion::rectangle(0.0, 10.0, -2.0, 2.0, 0.3),
            FrictionRegion::x_interval(5.0, 6.0, 0.1),
        ];
        let map = FrictionMap::new(1.0, &regions).unwrap();
        assert_eq!(map.mu(-1.0, 0.0), 1.0);
        assert_eq!(map.mu(1.0, 0.0), 0.3);
        assert_eq!(map.mu(5.5, 0.0), 0.1);
        assert_eq!(map.mu(5.5, 100.0), 0.1);
        assert_eq!(map.mu(1.0, 2.5), 1.0);
        assert_eq!(map.mu(10.0, 2.0), 0.3); // edges belong to the region
        assert!(FrictionMap::new(-0.1, &[]).is_err());
        assert!(
            FrictionMap::new(1.0, &[FrictionRegion::rectangle(1.0, 0.0, 0.0, 1.0, 0.5)]).is_err()
        );
    }
}
