//! One switch for how much of a real car the plant holds: the sensors the ECU reads, the column
//! friction law, the tires' relaxation and the tire-force model. Each of those has its own
//! selection (and its own command-line flag); this is the default they all take, so a run that
//! says nothing gets one consistent plant.
//!
//! `Realistic` is what a real car has and the controller does not know: measured sensors (noise,
//! resolution, bias, bus rate and latency), Karnopp stick-slip in the column, tires that lag over
//! their relaxation length, and load transfer with combined slip. `Ideal` is the plant as it was
//! before them (exact state, smooth friction, instantaneous tires, static loads), kept for
//! debugging and for the analytic checks that need it. Figures: `docs/plant.md`.

use crate::eps::FrictionModel;
use crate::sensors::SensorMode;
use crate::vehicle::{TireForceModel, VehicleParams, PUBLISHED_RELAXATION_LENGTH_M};
use std::fmt;
use std::str::FromStr;

/// How much of a real car the plant holds.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum PlantFidelity {
    /// Measured sensors, stick-slip friction, tire lag, load transfer and combined slip.
    #[default]
    Realistic,
    /// The plant's exact state as the sensors, smooth friction, instantaneous tires, static loads.
    Ideal,
}

/// A fidelity name that is neither `realistic` nor `ideal`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown plant fidelity `{0}`; valid values are: realistic, ideal")]
pub struct UnknownPlantFidelity(pub String);

impl PlantFidelity {
    /// The name used on the command line and in logs.
    pub const fn name(self) -> &'static str {
        match self {
            PlantFidelity::Realistic => "realistic",
            PlantFidelity::Ideal => "ideal",
        }
    }

    /// What the ECU reads.
    pub const fn sensor_mode(self) -> SensorMode {
        match self {
            PlantFidelity::Realistic => SensorMode::Realistic,
            PlantFidelity::Ideal => SensorMode::Ideal,
        }
    }

    /// The column friction law.
    pub const fn friction_model(self) -> FrictionModel {
        match self {
            PlantFidelity::Realistic => FrictionModel::StickSlip,
            PlantFidelity::Ideal => FrictionModel::Smooth,
        }
    }

    /// The tire-force model.
    pub const fn tire_force_model(self) -> TireForceModel {
        match self {
            PlantFidelity::Realistic => TireForceModel::Combined,
            PlantFidelity::Ideal => TireForceModel::Static,
        }
    }

    /// The tires' lateral relaxation length, both axles, of a preset or of a vehicle file that
    /// leaves it out.
    pub const fn relaxation_length_m(self) -> f64 {
        match self {
            PlantFidelity::Realistic => PUBLISHED_RELAXATION_LENGTH_M,
            PlantFidelity::Ideal => 0.0,
        }
    }

    /// `vehicle` with this fidelity's tire-force model and relaxation lengths (a vehicle's own
    /// mass, geometry and stiffnesses are kept).
    pub fn vehicle(self, vehicle: &VehicleParams) -> VehicleParams {
        VehicleParams {
            tire_force_model: self.tire_force_model(),
            front_relaxation_length_m: self.relaxation_length_m(),
            rear_relaxation_length_m: self.relaxation_length_m(),
            ..vehicle.clone()
        }
    }
}

impl fmt::Display for PlantFidelity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PlantFidelity {
    type Err = UnknownPlantFidelity;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "realistic" => Ok(PlantFidelity::Realistic),
            "ideal" => Ok(PlantFidelity::Ideal),
            other => Err(UnknownPlantFidelity(other.to_string())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eps::FrictionParams;
    use crate::sensors::SensorConfig;

    #[test]
    fn every_default_follows_the_one_switch() {
        let f = PlantFidelity::default();
        assert_eq!(SensorMode::default(), f.sensor_mode());
        assert_eq!(
            SensorConfig::default(),
            SensorConfig::for_mode(f.sensor_mode())
        );
        assert_eq!(FrictionParams::default().model, f.friction_model());
        assert_eq!(TireForceModel::default(), f.tire_force_model());
        for v in [
            VehicleParams::paper(),
            VehicleParams::paper_as_printed(),
            VehicleParams::rav4_2017(),
        ] {
            assert_eq!(v.tire_force_model, f.tire_force_model(), "{}", v.name);
            assert_eq!(v.front_relaxation_length_m, f.relaxation_length_m());
            assert_eq!(v.rear_relaxation_length_m, f.relaxation_length_m());
        }
    }

    #[test]
    fn names_round_trip_and_ideal_is_the_old_plant() {
        for f in [PlantFidelity::Realistic, PlantFidelity::Ideal] {
            assert_eq!(f.name().parse::<PlantFidelity>(), Ok(f));
        }
        assert!("exact".parse::<PlantFidelity>().is_err());
        let v = PlantFidelity::Ideal
            .vehicle(&PlantFidelity::Realistic.vehicle(&VehicleParams::paper()));
        assert_eq!(v.front_relaxation_length_m, 0.0);
        assert_eq!(v.tire_force_model, TireForceModel::Static);
        assert_eq!(
            PlantFidelity::Realistic.relaxation_length_m(),
            PUBLISHED_RELAXATION_LENGTH_M
        );
    }
}
