//! One identification run: a straight road at constant speed, the path-following driver with a
//! sum of sines on its intended angle, the baseline EPS, and the loop's describing function.

use super::crossover_fit::{fit_crossover, CrossoverFit, CrossoverFitError};
use super::fourier::fourier_coefficient;
use super::sum_of_sines::SumOfSines;
use crate::closed_loop::{ClosedLoop, STEP_S};
use crate::controller::EpsController;
use crate::driver::{
    ArmModel, Driver, DriverCommand, DriverObservation, PathFollower, PathFollowerConfig,
    StyleParams,
};
use crate::plant::{Plant, PlantConfig};
use crate::runner::driver_context;
use crate::scenario::{Path, PathSegment, SpeedControl};
use crate::sensors::{SensorConfig, SensorModel};
use serde::Serialize;

/// What to identify.
#[derive(Debug, Clone)]
pub struct LoopIdentificationSpec {
    /// Vehicle, EPS and road.
    pub plant: PlantConfig,
    /// What the ECU measures.
    pub sensors: SensorConfig,
    /// The driver's style parameters.
    pub style: StyleParams,
    /// The driver's fixed parameters (arm law, lead equalization, ...).
    pub driver: PathFollowerConfig,
    /// Held speed.
    pub speed_mps: f64,
    /// Forcing added to the intended steering-wheel angle.
    pub forcing: SumOfSines,
    /// Run-in before the measurement (transients die out).
    pub settle_s: f64,
    /// Measurement length in base periods of the forcing.
    pub periods: u32,
    /// Seed of the driver's and the sensors' noise.
    pub seed: u64,
}

impl LoopIdentificationSpec {
    /// The identification used in `docs/driver.md`: nine sines of 0.75 deg each on harmonics
    /// 4-100 of a 40 s period (0.63-15.7 rad/s, spaced about 1.5x; the two above 9.6 rad/s
    /// show the gain margin), 10 s of run-in, four periods measured. The forcing's RMS
    /// (1.6 deg) is twice the largest style's steering remnant (0.8 deg, aggressive), so it
    /// dominates the remnant for every style; the loop's describing function depends on the
    /// amplitude (column stick-slip at small, the arm's grip at large; `docs/driver.md` has a
    /// sweep).
    pub fn standard(plant: PlantConfig, style: StyleParams, arm: ArmModel, speed_mps: f64) -> Self {
        LoopIdentificationSpec {
            plant,
            sensors: SensorConfig::default(),
            style,
            driver: PathFollowerConfig::for_arm(arm),
            speed_mps,
            forcing: SumOfSines::new(
                40.0,
                &[4, 7, 11, 17, 26, 40, 61, 80, 100],
                0.75f64.to_radians(),
            ),
            settle_s: 10.0,
            periods: 4,
            seed: 1,
        }
    }
}

/// The measured loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopIdentification {
    /// Forcing frequencies.
    pub frequencies_radps: Vec<f64>,
    /// `L(jw) = -I / U` at each, as `(re, im)`.
    pub response: Vec<(f64, f64)>,
    /// The crossover-model figures.
    pub fit: CrossoverFit,
    /// `Theta / U` at each frequency, as `(re, im)`: from what enters the driver's
    /// neuromuscular system to the steering-wheel angle (arm, column and EPS; no vehicle).
    pub steering_response: Vec<(f64, f64)>,
    /// Largest lateral offset from the road during the measurement (the run stayed linear).
    pub max_lateral_offset_m: f64,
    /// Largest steering-wheel rate during the measurement (forcing, remnant and the driver's
    /// response together).
    pub max_steering_rate_radps: f64,
}

/// Why an identification failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoopIdentificationError {
    /// The sensor configuration is invalid.
    #[error("sensors: {0}")]
    Sensors(#[from] crate::sensors::SensorConfigError),
    /// The road could not be built.
    #[error("path: {0}")]
    Path(#[from] crate::scenario::PathError),
    /// No crossover in the measured band.
    #[error(transparent)]
    Fit(#[from] CrossoverFitError),
}

/// The driver, with what enters its neuromuscular system logged at every step.
struct Logged {
    driver: PathFollower,
    /// Recording starts at this time and stops after `samples` steps.
    from_s: f64,
    samples: usize,
    intended_rad: Vec<f64>,
    entering_rad: Vec<f64>,
    steering_rad: Vec<f64>,
    max_offset_m: f64,
    max_rate_radps: f64,
}

impl Driver for Logged {
    fn step(&mut self, obs: &DriverObservation, dt_s: f64) -> DriverCommand {
        let cmd = self.driver.step(obs, dt_s);
        if obs.time_s >= self.from_s - 0.5 * STEP_S && self.intended_rad.len() < self.samples {
            let t = self.driver.terms();
            self.intended_rad.push(t.intended_angle_rad);
            self.entering_rad
                .push(t.intended_angle_rad + t.noise_rad + t.forcing_rad);
            self.steering_rad.push(obs.steering_wheel_angle_rad);
            self.max_offset_m = self.max_offset_m.max(t.lateral_offset_m.abs());
            self.max_rate_radps = self.max_rate_radps.max(obs.steering_wheel_rate_radps.abs());
        }
        cmd
    }
}

/// Runs `spec` with `controller` and fits the crossover model.
pub fn identify_driver_loop(
    spec: &LoopIdentificationSpec,
    controller: &mut dyn EpsController,
) -> Result<LoopIdentification, LoopIdentificationError> {
    let measure_s = spec.forcing.base_period_s * f64::from(spec.periods);
    let total_s = spec.settle_s + measure_s;
    let length_m = spec.speed_mps * (total_s + 5.0) + 200.0;
    let path = Path::from_segments(0.0, 0.0, 0.0, &[PathSegment::Line { length_m }], 1.0)?;
    let ctx = driver_context(&spec.plant.vehicle);
    let driver = PathFollower::new(path, &ctx, &spec.style, spec.driver, spec.seed)
        .with_intent_forcing(spec.forcing.clone());
    let settle_steps = (spec.settle_s / STEP_S).round() as usize;
    let measure_steps = (measure_s / STEP_S).round() as usize;
    let mut logged = Logged {
        driver,
        from_s: settle_steps as f64 * STEP_S,
        samples: measure_steps,
        intended_rad: Vec::with_capacity(measure_steps),
        entering_rad: Vec::with_capacity(measure_steps),
        steering_rad: Vec::with_capacity(measure_steps),
        max_offset_m: 0.0,
        max_rate_radps: 0.0,
    };
    let sensors = SensorModel::new(spec.sensors, spec.seed)?;
    let plant = Plant::new(spec.plant.clone(), spec.speed_mps, 0.0);
    let speed_control = SpeedControl::Cruise {
        speed_mps: spec.speed_mps,
    };
    {
        let mut lp = ClosedLoop::with_sensors(plant, controller, &mut logged, sensors);
        for _ in 0..settle_steps + measure_steps {
            lp.step(speed_control);
        }
    }
    let frequencies_radps = spec.forcing.frequencies_radps();
    // Y / U at each frequency.
    let ratio = |y: &[f64]| -> Vec<(f64, f64)> {
        frequencies_radps
            .iter()
            .map(|&w| {
                let (yr, yi) = fourier_coefficient(y, STEP_S, w);
                let (ur, ui) = fourier_coefficient(&logged.entering_rad, STEP_S, w);
                let d = ur * ur + ui * ui;
                ((yr * ur + yi * ui) / d, (yi * ur - yr * ui) / d)
            })
            .collect()
    };
    // L = -I / U
    let response: Vec<(f64, f64)> = ratio(&logged.intended_rad)
        .into_iter()
        .map(|(re, im)| (-re, -im))
        .collect();
    let steering_response = ratio(&logged.steering_rad);
    let fit = fit_crossover(&frequencies_radps, &response)?;
    Ok(LoopIdentification {
        frequencies_radps,
        response,
        fit,
        steering_response,
        max_lateral_offset_m: logged.max_offset_m,
        max_steering_rate_radps: logged.max_rate_radps,
    })
}
