//! Plant variations: `KEY=FACTOR[,KEY=FACTOR...]` scales parameters of the *plant* only, while every
//! controller keeps its nominal calibration (computed from the unscaled vehicle). This is how a run
//! asks what the controller does on a car that is not the one it was calibrated for: a heavier
//! load, worn tires, a stiffer rack.
//!
//! ```
//! use steerfeel_sim::plant_variation::PlantVariation;
//! let v: PlantVariation = "mass=1.2,tire_stiffness=0.8".parse().unwrap();
//! assert_eq!(v.to_string(), "mass=1.2,tire_stiffness=0.8");
//! assert!("mass=-1".parse::<PlantVariation>().is_err());
//! ```

mod error;
mod key;

pub use error::PlantVariationError;
pub use key::VariationKey;

use crate::plant::PlantConfig;
use crate::sensors::SensorConfig;
use std::fmt;
use std::str::FromStr;

/// The six variations the feel must survive (issue 10, robustness): softer and stiffer tires,
/// more column friction, longer relaxation, more mass, twice the sensor delay. The margins and
/// the feel-robustness tests both run this set.
pub const ROBUSTNESS_SET: [&str; 6] = [
    "tire_stiffness=0.8",
    "tire_stiffness=1.2",
    "column_friction=1.5",
    "relaxation_length=1.5",
    "mass=1.15",
    "sensor_delay=2",
];

/// A list of parameter scalings, applied in order (a key given twice multiplies).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlantVariation {
    factors: Vec<(VariationKey, f64)>,
}

impl PlantVariation {
    /// No variation: the nominal plant.
    pub fn none() -> Self {
        Self::default()
    }

    /// Whether this leaves the plant nominal.
    pub fn is_nominal(&self) -> bool {
        self.factors.is_empty()
    }

    /// The scalings, in the order given.
    pub fn factors(&self) -> &[(VariationKey, f64)] {
        &self.factors
    }

    /// The varied plant: `nominal` with each keyed parameter multiplied by its factor.
    pub fn apply(&self, nominal: &PlantConfig) -> PlantConfig {
        let mut plant = nominal.clone();
        for (key, factor) in &self.factors {
            key.scale(&mut plant, *factor);
        }
        plant
    }

    /// The varied sensors: `nominal` with each keyed sensor parameter multiplied by its factor.
    pub fn apply_to_sensors(&self, nominal: &SensorConfig) -> SensorConfig {
        let mut sensors = *nominal;
        for (key, factor) in &self.factors {
            key.scale_sensors(&mut sensors, *factor);
        }
        sensors
    }
}

impl FromStr for PlantVariation {
    type Err = PlantVariationError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        let mut factors = Vec::new();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let Some((key, value)) = item.split_once('=') else {
                return Err(PlantVariationError::Malformed(item.to_string()));
            };
            let key: VariationKey = key.trim().parse()?;
            let factor: f64 = value
                .trim()
                .parse()
                .map_err(|_| PlantVariationError::BadFactor {
                    key: key.name(),
                    value: value.trim().to_string(),
                })?;
            if !(factor.is_finite() && factor > 0.0) {
                return Err(PlantVariationError::BadFactor {
                    key: key.name(),
                    value: value.trim().to_string(),
                });
            }
            factors.push((key, factor));
        }
        if factors.is_empty() {
            return Err(PlantVariationError::Malformed(text.to_string()));
        }
        Ok(Self { factors })
    }
}

impl fmt::Display for PlantVariation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, (key, factor)) in self.factors.iter().enumerate() {
            if i > 0 {
                f.write_str(",")?;
            }
            write!(f, "{}={factor}", key.name())?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_robustness_set_parses() {
        for v in ROBUSTNESS_SET {
            let p: PlantVariation = v.parse().unwrap();
            assert_eq!(p.to_string(), v);
        }
    }
    use crate::eps::EpsParams;
    use crate::vehicle::{RoadSurface, VehicleParams};

    fn nominal() -> PlantConfig {
        PlantConfig {
            vehicle: VehicleParams {
                front_relaxation_length_m: 0.5,
                rear_relaxation_length_m: 0.5,
                ..VehicleParams::paper()
            },
            eps: EpsParams::default(),
            road: RoadSurface::DRY,
        }
    }

    #[test]
    fn each_key_scales_its_parameters_and_nothing_else() {
        let p = nominal();
        let s = SensorConfig::realistic();
        for key in VariationKey::ALL {
            let v = PlantVariation {
                factors: vec![(key, 1.5)],
            };
            let changed = v.apply(&p) != p || v.apply_to_sensors(&s) != s;
            assert!(changed, "{} changed nothing", key.name());
            // Scaling back restores the plant exactly where the factor is a power of two.
            let back = PlantVariation {
                factors: vec![(key, 2.0), (key, 0.5)],
            }
            .apply(&p);
            assert_eq!(back, p, "{}", key.name());
        }
        let v: PlantVariation = "mass=1.25".parse().unwrap();
        let varied = v.apply(&p);
        assert_eq!(varied.vehicle.mass_kg, 1800.0 * 1.25);
        assert_eq!(
            VehicleParams {
                mass_kg: 1800.0,
                ..varied.vehicle.clone()
            },
            p.vehicle
        );
        let v: PlantVariation = "sensor_delay=2".parse().unwrap();
        assert_eq!(
            v.apply_to_sensors(&s).yaw_rate.latency_ms,
            2 * s.yaw_rate.latency_ms
        );
        assert_eq!(v.apply(&p), p);
        let v: PlantVariation = "tire_stiffness=0.5".parse().unwrap();
        let varied = v.apply(&p).vehicle;
        assert_eq!(varied.front_cornering_stiffness_n_per_rad, 34_000.0);
        assert_eq!(varied.rear_cornering_stiffness_n_per_rad, 32_000.0);
    }

    #[test]
    fn bad_input_is_refused_naming_the_key() {
        let e = "masss=1.1".parse::<PlantVariation>().unwrap_err();
        assert!(
            e.to_string().contains("masss") && e.to_string().contains("mass"),
            "{e}"
        );
        for bad in ["mass=0", "mass=-1", "mass=nan", "mass=inf", "mass=x"] {
            let e = bad.parse::<PlantVariation>().unwrap_err();
            assert!(e.to_string().contains("mass"), "{bad}: {e}");
        }
        assert!("mass".parse::<PlantVariation>().is_err());
        assert!("".parse::<PlantVariation>().is_err());
    }

    #[test]
    fn prints_as_it_parses() {
        let v: PlantVariation = "steering_ratio=1.1, yaw_inertia=0.9".parse().unwrap();
        assert_eq!(v.to_string(), "steering_ratio=1.1,yaw_inertia=0.9");
        assert_eq!(v.to_string().parse::<PlantVariation>().unwrap(), v);
    }
}
