//! The plant parameters a variation can scale, and what each scales.

use super::error::PlantVariationError;
use crate::plant::PlantConfig;
use crate::sensors::SensorConfig;
use std::str::FromStr;

/// A plant parameter (or group) that a variation scales.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VariationKey {
    /// Both axles' cornering stiffness.
    TireStiffness,
    /// The column and rack friction (sliding and breakaway levels alike).
    ColumnFriction,
    /// Vehicle mass (the yaw inertia is a key of its own).
    Mass,
    /// Yaw moment of inertia.
    YawInertia,
    /// Overall steering ratio.
    SteeringRatio,
    /// Both axles' tire relaxation length (nothing changes while it is 0, instantaneous tires).
    RelaxationLength,
    /// The chassis signals' bus latency (rounded to whole milliseconds; nothing changes with ideal
    /// sensors).
    SensorDelay,
}

impl VariationKey {
    /// Every key, in the order `--help` lists them.
    pub const ALL: [VariationKey; 7] = [
        VariationKey::TireStiffness,
        VariationKey::RelaxationLength,
        VariationKey::ColumnFriction,
        VariationKey::Mass,
        VariationKey::YawInertia,
        VariationKey::SteeringRatio,
        VariationKey::SensorDelay,
    ];

    /// The key as written on the command line.
    pub const fn name(self) -> &'static str {
        match self {
            VariationKey::TireStiffness => "tire_stiffness",
            VariationKey::ColumnFriction => "column_friction",
            VariationKey::Mass => "mass",
            VariationKey::YawInertia => "yaw_inertia",
            VariationKey::SteeringRatio => "steering_ratio",
            VariationKey::RelaxationLength => "relaxation_length",
            VariationKey::SensorDelay => "sensor_delay",
        }
    }

    /// Multiplies this key's parameters of `plant` by `factor`.
    pub(super) fn scale(self, plant: &mut PlantConfig, factor: f64) {
        let v = &mut plant.vehicle;
        match self {
            VariationKey::TireStiffness => {
                v.front_cornering_stiffness_n_per_rad *= factor;
                v.rear_cornering_stiffness_n_per_rad *= factor;
            }
            VariationKey::ColumnFriction => {
                plant.eps.friction.coulomb_nm *= factor;
                plant.eps.friction.breakaway_nm *= factor;
            }
            VariationKey::Mass => v.mass_kg *= factor,
            VariationKey::YawInertia => v.yaw_inertia_kg_m2 *= factor,
            VariationKey::SteeringRatio => v.steering_ratio *= factor,
            VariationKey::RelaxationLength => {
                v.front_relaxation_length_m *= factor;
                v.rear_relaxation_length_m *= factor;
            }
            VariationKey::SensorDelay => {}
        }
    }

    /// Multiplies this key's sensor parameters of `sensors` by `factor`.
    pub(super) fn scale_sensors(self, sensors: &mut SensorConfig, factor: f64) {
        if self == VariationKey::SensorDelay {
            for signal in [
                &mut sensors.speed,
                &mut sensors.yaw_rate,
                &mut sensors.lateral_accel,
            ] {
                // Whole milliseconds: the bus model runs on the 1 ms step.
                signal.latency_ms = (f64::from(signal.latency_ms) * factor).round() as u32;
            }
        }
    }
}

impl FromStr for VariationKey {
    type Err = PlantVariationError;

    fn from_str(text: &str) -> Result<Self, Self::Err> {
        VariationKey::ALL
            .into_iter()
            .find(|k| k.name() == text)
            .ok_or_else(|| PlantVariationError::UnknownKey {
                key: text.to_string(),
                known: VariationKey::ALL.map(VariationKey::name).join(", "),
            })
    }
}
