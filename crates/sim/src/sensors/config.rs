//! The sensor figures: one section per sensor, the realistic defaults with their sources. The
//! model runs at the loop's fixed 1 kHz, so bus periods and delays are whole milliseconds.
//! Where each figure comes from: `docs/plant.md#sensors-sensors`.

use crate::sensors::error::SensorConfigError;
use crate::sensors::mode::SensorMode;

/// The torsion-bar torque sensor, read by the ECU every millisecond.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TorqueSensorConfig {
    /// Resolution (LSB).
    pub resolution_nm: f64,
    /// White noise per 1 kHz sample, RMS.
    pub noise_rms_nm: f64,
}

/// The steering-wheel angle sensor and the rate it reports, read every millisecond.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngleSensorConfig {
    /// Angle resolution (LSB).
    pub angle_resolution_rad: f64,
    /// Rate resolution (LSB).
    pub rate_resolution_radps: f64,
    /// Resolution of the column angle from the assist motor's position sensor, referred to the
    /// steering wheel (motor angle step over the gear ratio), rad.
    pub column_angle_resolution_rad: f64,
}

/// One chassis signal on the vehicle bus: measured (bias, noise, quantization) once per bus
/// period, delivered after the transport delay and held until the next frame arrives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChassisSignalConfig {
    /// Resolution (LSB), in the signal's SI unit.
    pub resolution: f64,
    /// White noise per bus frame, RMS, in the signal's SI unit.
    pub noise_rms: f64,
    /// Constant offset added to the truth, in the signal's SI unit.
    pub bias: f64,
    /// Time between frames.
    pub bus_period_ms: u32,
    /// From measuring a frame to the ECU having it.
    pub latency_ms: u32,
}

/// Everything that defines the sensors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensorConfig {
    /// Realistic or ideal; in `Ideal` the other fields are not used.
    pub mode: SensorMode,
    /// Torsion-bar torque.
    pub torque: TorqueSensorConfig,
    /// Steering-wheel angle and rate.
    pub angle: AngleSensorConfig,
    /// Vehicle speed, m/s.
    pub speed: ChassisSignalConfig,
    /// Yaw rate, rad/s.
    pub yaw_rate: ChassisSignalConfig,
    /// Lateral acceleration, m/s^2.
    pub lateral_accel: ChassisSignalConfig,
}

/// The chassis bus period of the realistic model: 50 Hz, the slow end of the 50-100 Hz at which
/// the RAV4's chassis frames arrive.
pub const CHASSIS_BUS_PERIOD_MS: u32 = 20;
/// The chassis signals' transport delay: a few ms of CAN gateway and frame latency (a typical
/// figure, not measured).
pub const CHASSIS_LATENCY_MS: u32 = 5;

impl SensorConfig {
    /// The realistic sensors, figures from the RAV4 log where it tells them and typical
    /// datasheet-class figures where it does not (`docs/plant.md#sensors-sensors`).
    pub fn realistic() -> SensorConfig {
        SensorConfig {
            mode: SensorMode::Realistic,
            torque: TorqueSensorConfig {
                resolution_nm: 0.01,
                noise_rms_nm: 0.02,
            },
            angle: AngleSensorConfig {
                // Both measured on the RAV4 log (the steps of its angle and rate columns).
                angle_resolution_rad: 0.1_f64.to_radians(),
                rate_resolution_radps: 1.0_f64.to_radians(),
                // A 12-bit resolver-to-digital converter (4 096 counts per electrical revolution,
                // as the AD2S1210 in its 12-bit mode) on a 3-pole-pair assist motor, through the
                // 18:1 worm gear: 2 pi / (4096 x 3 x 18) = 2.8e-5 rad (typical figures, assumed).
                column_angle_resolution_rad: 2.0 * core::f64::consts::PI / (4096.0 * 3.0 * 18.0),
            },
            speed: ChassisSignalConfig {
                resolution: 0.01 / 3.6,
                noise_rms: 0.0,
                bias: 0.0,
                bus_period_ms: CHASSIS_BUS_PERIOD_MS,
                latency_ms: CHASSIS_LATENCY_MS,
            },
            yaw_rate: ChassisSignalConfig {
                // Measured on the RAV4 log; its high-passed residual is no larger than the
                // quantization alone, so no further noise.
                resolution: 0.244_f64.to_radians(),
                noise_rms: 0.0,
                bias: 0.1_f64.to_radians(),
                bus_period_ms: CHASSIS_BUS_PERIOD_MS,
                latency_ms: CHASSIS_LATENCY_MS,
            },
            lateral_accel: ChassisSignalConfig {
                resolution: 0.01,
                // Measured on the RAV4 log: 0.128 m/s^2 per 50 Hz sample.
                noise_rms: 0.13,
                bias: 0.05,
                bus_period_ms: CHASSIS_BUS_PERIOD_MS,
                latency_ms: CHASSIS_LATENCY_MS,
            },
        }
    }

    /// The plant's exact state, every millisecond.
    pub fn ideal() -> SensorConfig {
        SensorConfig {
            mode: SensorMode::Ideal,
            ..SensorConfig::realistic()
        }
    }

    /// The configuration for a mode: [`SensorConfig::realistic`] or [`SensorConfig::ideal`].
    pub fn for_mode(mode: SensorMode) -> SensorConfig {
        match mode {
            SensorMode::Realistic => SensorConfig::realistic(),
            SensorMode::Ideal => SensorConfig::ideal(),
        }
    }

    /// Every resolution, noise and delay finite and `>= 0`, every bias finite, every bus period
    /// at least 1 ms.
    pub fn validate(&self) -> Result<(), SensorConfigError> {
        let non_negative = [
            ("torque.resolution_nm", self.torque.resolution_nm),
            ("torque.noise_rms_nm", self.torque.noise_rms_nm),
            (
                "angle.angle_resolution_rad",
                self.angle.angle_resolution_rad,
            ),
            (
                "angle.rate_resolution_radps",
                self.angle.rate_resolution_radps,
            ),
            (
                "angle.column_angle_resolution_rad",
                self.angle.column_angle_resolution_rad,
            ),
            ("speed.resolution", self.speed.resolution),
            ("speed.noise_rms", self.speed.noise_rms),
            ("yaw_rate.resolution", self.yaw_rate.resolution),
            ("yaw_rate.noise_rms", self.yaw_rate.noise_rms),
            ("lateral_accel.resolution", self.lateral_accel.resolution),
            ("lateral_accel.noise_rms", self.lateral_accel.noise_rms),
        ];
        for (field, value) in non_negative {
            if !(value.is_finite() && value >= 0.0) {
                return Err(SensorConfigError::Negative { field, value });
            }
        }
        let biases = [
            ("speed.bias", self.speed.bias),
            ("yaw_rate.bias", self.yaw_rate.bias),
            ("lateral_accel.bias", self.lateral_accel.bias),
        ];
        for (field, value) in biases {
            if !value.is_finite() {
                return Err(SensorConfigError::NotFinite { field, value });
            }
        }
        let periods = [
            ("speed.bus_period_ms", self.speed.bus_period_ms),
            ("yaw_rate.bus_period_ms", self.yaw_rate.bus_period_ms),
            (
                "lateral_accel.bus_period_ms",
                self.lateral_accel.bus_period_ms,
            ),
        ];
        for (field, period) in periods {
            if period == 0 {
                return Err(SensorConfigError::ZeroPeriod { field });
            }
        }
        Ok(())
    }
}

impl Default for SensorConfig {
    /// The default mode's configuration ([`SensorMode::default`]).
    fn default() -> SensorConfig {
        SensorConfig::for_mode(SensorMode::default())
    }
}

#[cfg(test)]
mod tests {
    use super::SensorConfig;
    use crate::sensors::error::SensorConfigError;

    #[test]
    fn the_presets_are_valid_and_bad_fields_are_named() {
        assert_eq!(SensorConfig::realistic().validate(), Ok(()));
        assert_eq!(SensorConfig::ideal().validate(), Ok(()));
        let mut c = SensorConfig::realistic();
        c.lateral_accel.noise_rms = -0.1;
        assert_eq!(
            c.validate(),
            Err(SensorConfigError::Negative {
                field: "lateral_accel.noise_rms",
                value: -0.1
            })
        );
        let mut c = SensorConfig::realistic();
        c.speed.bus_period_ms = 0;
        assert_eq!(
            c.validate(),
            Err(SensorConfigError::ZeroPeriod {
                field: "speed.bus_period_ms"
            })
        );
        let mut c = SensorConfig::realistic();
        c.yaw_rate.bias = f64::NAN;
        assert!(matches!(
            c.validate(),
            Err(SensorConfigError::NotFinite { .. })
        ));
    }
}
