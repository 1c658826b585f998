//! Which tire-force model the body uses: static loads with pure lateral slip (the model before
//! load transfer), or load transfer with combined slip (`docs/plant.md`).

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// The tire-force model of a vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TireForceModel {
    /// Static axle loads, one Fiala tire per axle in pure lateral slip, and the longitudinal
    /// acceleration a lagged command clamped at 0.9 mu g that bypasses the tires: the model
    /// before load transfer, every figure before it exactly.
    Static,
    /// Longitudinal and lateral load transfer, two load-sensitive brush tires per axle with peak
    /// and sliding friction, the brake and drive forces through the tires and a friction circle
    /// per wheel.
    Combined,
}

impl Default for TireForceModel {
    /// The default plant fidelity's ([`crate::fidelity::PlantFidelity`]).
    fn default() -> Self {
        crate::fidelity::PlantFidelity::default().tire_force_model()
    }
}

/// A tire-force model name that is neither `static` nor `combined`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown tire-force model `{0}`; valid models are: static, combined")]
pub struct UnknownTireForceModel(pub String);

impl TireForceModel {
    /// The name used on the command line and in vehicle files.
    pub const fn name(self) -> &'static str {
        match self {
            TireForceModel::Static => "static",
            TireForceModel::Combined => "combined",
        }
    }
}

impl fmt::Display for TireForceModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for TireForceModel {
    type Err = UnknownTireForceModel;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "static" => Ok(TireForceModel::Static),
            "combined" => Ok(TireForceModel::Combined),
            _ => Err(UnknownTireForceModel(s.to_string())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_an_unknown_one_is_named() {
        for m in [TireForceModel::Static, TireForceModel::Combined] {
            assert_eq!(m.name().parse::<TireForceModel>(), Ok(m));
        }
        let e = "magic".parse::<TireForceModel>().unwrap_err().to_string();
        assert!(e.contains("magic") && e.contains("combined"), "{e}");
        // The default plant is the realistic one.
        assert_eq!(TireForceModel::default(), TireForceModel::Combined);
    }
}
