//! The sensor model running beside the plant: one reading per 1 ms step.

use crate::controller::EcuSensors;
use crate::sensors::bus_signal::BusSignal;
use crate::sensors::config::SensorConfig;
use crate::sensors::error::SensorConfigError;
use crate::sensors::mode::SensorMode;
use crate::sensors::quantize::quantize;
use rand_chacha::ChaCha8Rng;
use rand_core::SeedableRng;

/// Mixed into a run's seed so the sensor noise is a stream of its own, not the driver's.
const SEED_SALT: u64 = 0x5e75_0a5e_75e0_0001;

/// Sensor configuration plus the running state (noise stream, bus frames in flight).
#[derive(Debug, Clone)]
pub struct SensorModel {
    config: SensorConfig,
    rng: ChaCha8Rng,
    step: u64,
    speed: BusSignal,
    yaw_rate: BusSignal,
    lateral_accel: BusSignal,
}

impl SensorModel {
    /// A validated model whose noise is seeded from `seed` (deterministic runs).
    pub fn new(config: SensorConfig, seed: u64) -> Result<SensorModel, SensorConfigError> {
        config.validate()?;
        Ok(SensorModel {
            config,
            rng: ChaCha8Rng::seed_from_u64(seed ^ SEED_SALT),
            step: 0,
            speed: BusSignal::new(config.speed),
            yaw_rate: BusSignal::new(config.yaw_rate),
            lateral_accel: BusSignal::new(config.lateral_accel),
        })
    }

    /// The ideal sensors: the plant's state passed through.
    pub fn ideal() -> SensorModel {
        // The ideal configuration is valid by construction.
        SensorModel::new(SensorConfig::ideal(), 0).unwrap_or_else(|_| unreachable!())
    }

    /// The configuration.
    pub fn config(&self) -> &SensorConfig {
        &self.config
    }

    /// What the ECU reads this millisecond when the plant's state is `truth`; call once per step.
    pub fn read(&mut self, truth: &EcuSensors) -> EcuSensors {
        if self.config.mode == SensorMode::Ideal {
            return *truth;
        }
        let step = self.step;
        self.step += 1;
        let c = &self.config;
        let torque_noise = if c.torque.noise_rms_nm > 0.0 {
            c.torque.noise_rms_nm * crate::driver::noise::standard_normal(&mut self.rng)
        } else {
            0.0
        };
        EcuSensors {
            torsion_bar_torque_nm: quantize(
                truth.torsion_bar_torque_nm + torque_noise,
                c.torque.resolution_nm,
            ),
            steering_wheel_angle_rad: quantize(
                truth.steering_wheel_angle_rad,
                c.angle.angle_resolution_rad,
            ),
            steering_wheel_rate_radps: quantize(
                truth.steering_wheel_rate_radps,
                c.angle.rate_resolution_radps,
            ),
            column_angle_rad: quantize(truth.column_angle_rad, c.angle.column_angle_resolution_rad),
            speed_mps: self.speed.read(step, truth.speed_mps, &mut self.rng),
            lateral_accel_mps2: self.lateral_accel.read(
                step,
                truth.lateral_accel_mps2,
                &mut self.rng,
            ),
            yaw_rate_radps: self
                .yaw_rate
                .read(step, truth.yaw_rate_radps, &mut self.rng),
        }
    }
}
