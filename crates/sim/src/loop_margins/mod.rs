//! Stability margins of the EPS loop measured in the closed loop by sine injection (issue 10,
//! items 2 and 5): the loop is broken at the assist-torque command, a sine `d` is added there,
//! and with `y` the controller's command and `u = y + d` what the plant receives, the loop
//! transfer at the sine's frequency is `L(jw) = -Y(jw) / U(jw)` (Fourier coefficients over whole
//! cycles). This is the real loop: the nonlinear controller on the measured, noisy, late sensors,
//! the realistic plant (stick-slip column, tire lag) and whatever holds the wheel
//! ([`HandCondition`]), at a held speed on a straight road. Nothing comes from a model of the
//! controller or of the plant. [`stability_margins`] reads gain, phase and modulus margins off the
//! measured points.
//!
//! The sines are stepped, one frequency at a time, in one continuous run: at each frequency the
//! first cycles (at least `settle_cycles` and `settle_min_s`) are discarded, then
//! `measure_cycles` (and at least `measure_min_s`) are measured, the frequency rounded so that
//! they span a whole number of 1 ms steps. Further runs, each with a fresh controller from the
//! same run-in, add the midpoints where neighbouring points differ too much (a lightly damped mode
//! between them), up to `refinement_passes` times; then up to `crossover_passes` runs bracket
//! each gain and phase crossover tightly, so the margins do not rest on interpolating across a
//! steep part of the response.

mod hands;
mod injected;
mod margins;

pub use hands::{HandCondition, HandHold};
pub use margins::{crossings, stability_margins, Crossing, CrossingKind, StabilityMargins};

use crate::closed_loop::{ClosedLoop, SpeedControl, STEP_S};
use crate::controller::EpsController;
use crate::driver::StyleParams;
use crate::identification::fourier_coefficient;
use crate::plant::{Plant, PlantConfig};
use crate::sensors::{SensorConfig, SensorConfigError, SensorModel};
use injected::{Injected, Segment};
use serde::Serialize;

/// Required gain margin (issue 10, item 5), dB.
pub const MIN_GAIN_MARGIN_DB: f64 = 6.0;
/// Required phase margin (issue 10, item 5), deg.
pub const MIN_PHASE_MARGIN_DEG: f64 = 45.0;

/// Injected amplitude over the column's breakaway friction. The column sticks under a smaller
/// torque (the stick-slip plant), and a stuck column returns nothing: `L = 0`, which says nothing
/// of the loop's stability once it moves. Three times breakaway keeps it sliding through most of
/// each cycle, so the measurement is the loop's describing function in motion.
pub const AMPLITUDE_PER_BREAKAWAY: f64 = 3.0;

/// Frequencies per octave of the standard grid: 9 % apart, so a lightly damped mode (the
/// steering wheel on the torsion bar, hands off, near 9.5 Hz) is not stepped over.
pub const POINTS_PER_OCTAVE: u32 = 8;

/// What to measure.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopMarginSpec {
    /// The plant as it is (with any variation applied); the controller keeps its own calibration.
    pub plant: PlantConfig,
    /// What the ECU measures.
    pub sensors: SensorConfig,
    /// What holds the wheel.
    pub hands: HandCondition,
    /// The human grips' arm stiffness comes from this style's parameters.
    pub hand_style: StyleParams,
    /// Held speed.
    pub speed_mps: f64,
    /// Angle at which the wheel is held, rad.
    pub hold_angle_rad: f64,
    /// Injected frequencies, increasing, Hz (each is rounded to whole steps per measurement).
    pub frequencies_hz: Vec<f64>,
    /// Amplitude of the injected sine at the assist command, Nm.
    pub amplitude_nm: f64,
    /// Run-in before the first sine.
    pub run_in_s: f64,
    /// Cycles discarded at each frequency.
    pub settle_cycles: f64,
    /// Time discarded at each frequency, at least.
    pub settle_min_s: f64,
    /// Cycles measured at each frequency.
    pub measure_cycles: f64,
    /// Time measured at each frequency, at least.
    pub measure_min_s: f64,
    /// Passes that add midpoints where neighbouring points differ too much (0: the grid alone).
    pub refinement_passes: u32,
    /// Passes that add two points close around each crossover whose bracket is wider than
    /// [`CROSSOVER_BRACKET`] (0: none).
    pub crossover_passes: u32,
    /// Seed of the sensor noise.
    pub seed: u64,
}

impl LoopMarginSpec {
    /// The standard measurement: 0.3-80 Hz at [`POINTS_PER_OCTAVE`] points per octave; an
    /// amplitude of three times the column's breakaway friction ([`AMPLITUDE_PER_BREAKAWAY`]); 2 s
    /// of run-in; at each frequency 2 cycles (at least 1 s) discarded and 4 cycles (at least 2 s)
    /// measured; up to three refinement passes and two crossover passes; on center; the default
    /// sensors.
    pub fn standard(
        plant: PlantConfig,
        hands: HandCondition,
        hand_style: StyleParams,
        speed_mps: f64,
    ) -> Self {
        let amplitude_nm = AMPLITUDE_PER_BREAKAWAY * plant.eps.friction.breakaway_nm.max(0.1);
        LoopMarginSpec {
            plant,
            sensors: SensorConfig::default(),
            hands,
            hand_style,
            speed_mps,
            hold_angle_rad: 0.0,
            frequencies_hz: log_grid(0.3, 80.0, POINTS_PER_OCTAVE),
            amplitude_nm,
            run_in_s: 2.0,
            settle_cycles: 2.0,
            settle_min_s: 1.0,
            measure_cycles: 4.0,
            measure_min_s: 2.0,
            refinement_passes: 3,
            crossover_passes: 2,
            seed: 1,
        }
    }
}

/// `per_octave` points per octave from `from_hz` up to at most `to_hz`.
pub fn log_grid(from_hz: f64, to_hz: f64, per_octave: u32) -> Vec<f64> {
    let n = ((to_hz / from_hz).log2() * f64::from(per_octave)).floor() as i32;
    (0..=n.max(0))
        .map(|i| from_hz * 2f64.powf(f64::from(i) / f64::from(per_octave)))
        .collect()
}

/// The measured loop.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopMarginMeasurement {
    /// Frequencies measured (after rounding), Hz.
    pub frequencies_hz: Vec<f64>,
    /// `L(jw) = -Y / U` at each, as `(re, im)`.
    pub response: Vec<(f64, f64)>,
    /// Margins read off `response`.
    pub margins: StabilityMargins,
    /// `T / U` at each frequency, as `(re, im)`: from what the plant received to the torsion-bar
    /// torque the controller read. The plant's own response (column, wheel, hands, tires, the
    /// torque sensor and its one-step latency), whatever the controller: a check of the plant.
    pub torsion_bar_response: Vec<(f64, f64)>,
    /// Largest |steering-wheel angle - hold angle| during the run, rad (the run stayed small).
    pub max_angle_deviation_rad: f64,
}

/// Why a measurement could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LoopMarginError {
    /// The sensor configuration is invalid.
    #[error("sensors: {0}")]
    Sensors(#[from] SensorConfigError),
    /// A parameter of the measurement is out of range.
    #[error("{field} must be {requirement}, got {value}")]
    Spec {
        /// Which field.
        field: &'static str,
        /// What it must be.
        requirement: &'static str,
        /// What it was.
        value: f64,
    },
    /// The loop produced a non-finite command (it went unstable or the controller failed).
    #[error("non-finite assist command at {frequency_hz} Hz")]
    NonFinite {
        /// The frequency being measured.
        frequency_hz: f64,
    },
}

fn check(spec: &LoopMarginSpec) -> Result<(), LoopMarginError> {
    let positive = |field, value: f64| {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(LoopMarginError::Spec {
                field,
                requirement: "finite and positive",
                value,
            })
        }
    };
    positive("amplitude_nm", spec.amplitude_nm)?;
    positive("measure_cycles", spec.measure_cycles)?;
    if !(spec.speed_mps.is_finite() && spec.speed_mps >= 0.0) {
        return Err(LoopMarginError::Spec {
            field: "speed_mps",
            requirement: "finite and not negative",
            value: spec.speed_mps,
        });
    }
    let nyquist_hz = 0.5 / STEP_S;
    for &f in &spec.frequencies_hz {
        if !(f.is_finite() && f > 0.0 && f < nyquist_hz) {
            return Err(LoopMarginError::Spec {
                field: "frequencies_hz",
                requirement: "in (0, 500) Hz",
                value: f,
            });
        }
    }
    for (field, v) in [
        ("run_in_s", spec.run_in_s),
        ("settle_cycles", spec.settle_cycles),
        ("settle_min_s", spec.settle_min_s),
        ("measure_min_s", spec.measure_min_s),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(LoopMarginError::Spec {
                field,
                requirement: "finite and not negative",
                value: v,
            });
        }
    }
    Ok(())
}

/// One measured point.
struct Point {
    frequency_hz: f64,
    loop_response: (f64, f64),
    torsion_bar_response: (f64, f64),
}

/// One continuous run over `frequencies_hz` (in the order given) with a fresh `controller`.
/// Returns the points and the largest angle deviation.
fn run_pass(
    spec: &LoopMarginSpec,
    frequencies_hz: &[f64],
    controller: &mut dyn EpsController,
) -> Result<(Vec<Point>, f64), LoopMarginError> {
    let steps = |s: f64| (s / STEP_S).round() as u64;
    // The schedule: run-in, then each frequency's settling and measured cycles.
    let mut segments = Vec::with_capacity(frequencies_hz.len());
    let mut at = steps(spec.run_in_s);
    for &f_nominal in frequencies_hz {
        let cycles = spec
            .measure_cycles
            .max((spec.measure_min_s * f_nominal).ceil());
        let measure_steps = steps(cycles / f_nominal).max(1);
        // Whole cycles over whole steps.
        let f = cycles / (measure_steps as f64 * STEP_S);
        let settle_steps = steps((spec.settle_cycles / f).max(spec.settle_min_s));
        segments.push(Segment {
            frequency_hz: f,
            start_step: at,
            record_from_step: at + settle_steps,
            record_steps: measure_steps as usize,
        });
        at += settle_steps + measure_steps;
    }
    let total_steps = at;
    let sensors = SensorModel::new(spec.sensors, spec.seed)?;
    let plant = Plant::new(spec.plant.clone(), spec.speed_mps, spec.hold_angle_rad);
    let mut driver = spec.hands.driver(spec.hold_angle_rad, &spec.hand_style);
    let mut injected = Injected::new(controller, spec.amplitude_nm, segments.clone());
    let speed = SpeedControl::Cruise {
        speed_mps: spec.speed_mps,
    };
    let mut max_dev = 0.0f64;
    {
        let mut lp = ClosedLoop::with_sensors(plant, &mut injected, driver.as_mut(), sensors);
        for _ in 0..total_steps {
            let row = lp.step(speed);
            max_dev = max_dev.max((row.steering_wheel_angle_rad - spec.hold_angle_rad).abs());
        }
    }
    let mut points = Vec::with_capacity(segments.len());
    for (s, r) in segments.iter().zip(&injected.records) {
        if r.command_nm
            .iter()
            .chain(&r.applied_nm)
            .chain(&r.torsion_bar_nm)
            .any(|v| !v.is_finite())
        {
            return Err(LoopMarginError::NonFinite {
                frequency_hz: s.frequency_hz,
            });
        }
        let w = std::f64::consts::TAU * s.frequency_hz;
        let (yr, yi) = fourier_coefficient(&r.command_nm, STEP_S, w);
        let (ur, ui) = fourier_coefficient(&r.applied_nm, STEP_S, w);
        let (tr, ti) = fourier_coefficient(&r.torsion_bar_nm, STEP_S, w);
        let d = ur * ur + ui * ui;
        points.push(Point {
            frequency_hz: s.frequency_hz,
            // L = -Y / U
            loop_response: (-(yr * ur + yi * ui) / d, -(yi * ur - yr * ui) / d),
            torsion_bar_response: ((tr * ur + ti * ui) / d, (ti * ur - tr * ui) / d),
        });
    }
    Ok((points, max_dev))
}

/// Geometric midpoints of the neighbouring points between which `L` turns by more than
/// [`REFINE_PHASE_DEG`] or changes by more than [`REFINE_MAGNITUDE_DB`]: where a lightly damped
/// mode sits, the grid is too coarse for the margins to be read off it.
fn refinements(points: &[Point]) -> Vec<f64> {
    let wrap = |a: f64| (a + 180.0).rem_euclid(360.0) - 180.0;
    points
        .windows(2)
        .filter(|p| {
            let (a, b) = (p[0].loop_response, p[1].loop_response);
            let turn = wrap(b.1.atan2(b.0).to_degrees() - a.1.atan2(a.0).to_degrees()).abs();
            let change = 20.0 * (b.0.hypot(b.1) / a.0.hypot(a.1)).log10();
            turn > REFINE_PHASE_DEG || change.is_nan() || change.abs() > REFINE_MAGNITUDE_DB
        })
        .map(|p| (p[0].frequency_hz * p[1].frequency_hz).sqrt())
        .collect()
}

/// Largest phase turn between neighbouring points before a midpoint is added, deg.
pub const REFINE_PHASE_DEG: f64 = 20.0;
/// Largest magnitude change between neighbouring points before a midpoint is added, dB.
pub const REFINE_MAGNITUDE_DB: f64 = 3.0;

/// Widest bracket (ratio of its two frequencies) a crossover may sit in before it is measured
/// more closely: 0.5 %, against the grid's 9 %.
pub const CROSSOVER_BRACKET: f64 = 1.005;
/// The two points added around an interpolated crossover at `f` are `f / CROSSOVER_OFFSET` and
/// `f * CROSSOVER_OFFSET` (where they fall inside the bracket).
pub const CROSSOVER_OFFSET: f64 = 1.002;

/// Frequencies close around each crossover of `points` whose bracket is wider than
/// [`CROSSOVER_BRACKET`]. Across a steep stretch (a mode near the crossover) the linear
/// interpolation between two grid points can be off by a dB or more; measured within 0.2 % of
/// the crossover, the response there is read, not interpolated.
fn crossover_refinements(points: &[Point]) -> Vec<f64> {
    let f: Vec<f64> = points.iter().map(|p| p.frequency_hz).collect();
    let l: Vec<(f64, f64)> = points.iter().map(|p| p.loop_response).collect();
    let mut extra = Vec::new();
    for c in crossings(&f, &l) {
        let (lo, hi) = (f[c.index], f[c.index + 1]);
        if hi / lo <= CROSSOVER_BRACKET {
            continue;
        }
        for x in [c.hz / CROSSOVER_OFFSET, c.hz * CROSSOVER_OFFSET] {
            if x > lo * 1.0005 && x < hi / 1.0005 {
                extra.push(x);
            }
        }
    }
    extra.sort_by(f64::total_cmp);
    extra.dedup_by(|a, b| *a / *b < 1.0005);
    extra
}

/// Measures the loop with a fresh controller from `make_controller` for each pass and reads the
/// margins. The first pass covers `spec.frequencies_hz`; each of up to `spec.refinement_passes`
/// further passes measures the midpoints where neighbouring points differ too much
/// ([`REFINE_PHASE_DEG`], [`REFINE_MAGNITUDE_DB`]), and each of up to `spec.crossover_passes`
/// the points close around the crossovers ([`CROSSOVER_BRACKET`]), from the same run-in (the
/// same deterministic operating point).
pub fn measure_loop_margins(
    spec: &LoopMarginSpec,
    make_controller: &mut dyn FnMut() -> Box<dyn EpsController>,
) -> Result<LoopMarginMeasurement, LoopMarginError> {
    check(spec)?;
    let (mut points, mut max_dev) =
        run_pass(spec, &spec.frequencies_hz, make_controller().as_mut())?;
    for pass in 0..spec.refinement_passes + spec.crossover_passes {
        let extra = if pass < spec.refinement_passes {
            refinements(&points)
        } else {
            crossover_refinements(&points)
        };
        if extra.is_empty() {
            continue;
        }
        let (more, dev) = run_pass(spec, &extra, make_controller().as_mut())?;
        max_dev = max_dev.max(dev);
        points.extend(more);
        points.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    }
    let frequencies_hz: Vec<f64> = points.iter().map(|p| p.frequency_hz).collect();
    let response: Vec<(f64, f64)> = points.iter().map(|p| p.loop_response).collect();
    let torsion_bar_response: Vec<(f64, f64)> =
        points.iter().map(|p| p.torsion_bar_response).collect();
    let margins = stability_margins(&frequencies_hz, &response);
    Ok(LoopMarginMeasurement {
        frequencies_hz,
        response,
        margins,
        torsion_bar_response,
        max_angle_deviation_rad: max_dev,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// `L(jw) = K / (jw (jw + 1) (jw + 2))` on the grid, as measured points.
    fn third_order_points(k: f64, frequencies_hz: &[f64]) -> Vec<Point> {
        frequencies_hz
            .iter()
            .map(|&f| {
                let w = TAU * f;
                let (re, im) = (-3.0 * w * w, 2.0 * w - w * w * w);
                let d = re * re + im * im;
                Point {
                    frequency_hz: f,
                    loop_response: (k * re / d, -k * im / d),
                    torsion_bar_response: (0.0, 0.0),
                }
            })
            .collect()
    }

    #[test]
    fn each_crossover_gets_two_points_close_around_it_once() {
        // K = 1.5: gain crossover near 0.1 Hz, phase crossover at sqrt(2) rad/s (0.225 Hz).
        let grid = log_grid(0.02, 2.0, POINTS_PER_OCTAVE);
        let points = third_order_points(1.5, &grid);
        let extra = crossover_refinements(&points);
        assert_eq!(extra.len(), 4, "{extra:?}");
        let phase_crossover_hz = 2f64.sqrt() / TAU;
        assert!(
            extra
                .iter()
                .any(|f| (f / phase_crossover_hz - 1.0).abs() < 0.01),
            "{extra:?}"
        );
        // Measured there, the brackets are narrow enough: nothing more to add.
        let mut all: Vec<f64> = grid.iter().chain(&extra).copied().collect();
        all.sort_by(f64::total_cmp);
        let refined = third_order_points(1.5, &all);
        assert!(crossover_refinements(&refined).is_empty());
        // And the margins read off the refined points are the exact ones.
        let f: Vec<f64> = refined.iter().map(|p| p.frequency_hz).collect();
        let l: Vec<(f64, f64)> = refined.iter().map(|p| p.loop_response).collect();
        let m = stability_margins(&f, &l);
        assert!((m.gain_margin_db.unwrap() - 20.0 * (6.0 / 1.5f64).log10()).abs() < 0.01);
    }
}
