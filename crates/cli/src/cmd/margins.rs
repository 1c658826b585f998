//! `steerfeel margins`: gain, phase and modulus margins of the EPS loop measured in the closed
//! loop by sine injection at the assist command (`steerfeel_sim::loop_margins`), for each hand
//! condition and speed, on a plant that may differ from the one the controller was calibrated for.

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use serde::Serialize;
use std::path::PathBuf;
use steerfeel_core::{Calibration, Style};
use steerfeel_io::write_atomic;
use steerfeel_sim::compare::Tracker;
use steerfeel_sim::controller::personalized::core_vehicle_parameters;
use steerfeel_sim::controller::{BaselineController, EpsController};
use steerfeel_sim::driver::StyleParams;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::loop_margins::{
    measure_loop_margins, HandCondition, LoopMarginMeasurement, LoopMarginSpec, MIN_GAIN_MARGIN_DB,
    MIN_PHASE_MARGIN_DEG,
};
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::plant_variation::PlantVariation;
use steerfeel_sim::sensors::SensorConfig;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

use crate::args::{load_calibration, StyleArg};

const EXAMPLES: &str =
    "The loop is broken at the assist-torque command: a sine d is added to the controller's
command y, the plant receives u = y + d, and L(jw) = -Y/U is read over whole cycles at 0.3-80 Hz
(8 per octave), with an amplitude of 3x the column's breakaway friction, on center, on a straight
road at a held speed, on the realistic plant and sensors. The wheel is held by nothing (off), a
relaxed or firm arm (the style's arm stiffness), or the steering robot. A `!` marks a margin under
the bar: gain margins (rise and fall) 6 dB, phase margin 45 deg. Method and findings:
docs/loop-margins.md.

Examples:
  steerfeel margins
  steerfeel margins --controller baseline
  steerfeel margins --tracker mpc --hands off,robot --speeds-kph 20,100
  steerfeel margins --plant-variation tire_stiffness=1.2 --json margins.json
  steerfeel vehicle calibration --out cal.toml && steerfeel margins --calibration cal.toml";

/// Arguments of `margins`.
#[derive(Args)]
#[command(after_help = EXAMPLES)]
pub struct MarginsArgs {
    /// EPS controller.
    #[arg(long, value_enum, default_value_t = MarginsControllerArg::Personalized)]
    controller: MarginsControllerArg,
    /// Steering-position tracker of the personalized controller.
    #[arg(long, value_enum, default_value_t = MarginsTrackerArg::Pid)]
    tracker: MarginsTrackerArg,
    /// Feel style of the personalized controller; also the arm stiffness of the human grips.
    #[arg(long, value_enum, default_value_t = StyleArg::Normal)]
    style: StyleArg,
    /// What holds the wheel, comma-separated: off, relaxed, firm, robot.
    #[arg(long, value_delimiter = ',', default_value = "off,relaxed,firm,robot")]
    hands: Vec<HandsArg>,
    /// Held speeds in km/h, comma-separated (0..250).
    #[arg(long, value_delimiter = ',', default_value = "0,20,60,100,140")]
    speeds_kph: Vec<f64>,
    /// The personalized controller's calibration: a complete TOML file (`steerfeel vehicle
    /// calibration` writes one to start from). Default: computed from the vehicle's parameters.
    #[arg(long)]
    calibration: Option<PathBuf>,
    /// Road friction coefficient: 1.0 dry, 0.5 wet, 0.3 snow.
    #[arg(long, default_value_t = 1.0)]
    mu: f64,
    /// Scale plant parameters while the controller keeps its nominal calibration:
    /// KEY=FACTOR[,KEY=FACTOR...] (keys as in `simulate --plant-variation`).
    #[arg(long, value_name = "KEY=FACTOR[,...]")]
    plant_variation: Option<PlantVariation>,
    /// Also write every measurement (frequencies, L(jw), margins) as JSON here.
    #[arg(long)]
    json: Option<PathBuf>,
}

/// The controller measured.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MarginsControllerArg {
    /// The conventional boost-curve controller.
    Baseline,
    /// The personalized steering-feel controller.
    Personalized,
}

/// The personalized controller's tracker.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MarginsTrackerArg {
    /// Speed-scheduled PID.
    Pid,
    /// Linear MPC.
    Mpc,
}

/// A hand condition on the command line.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum HandsArg {
    /// Hands off.
    Off,
    /// A relaxed grip.
    Relaxed,
    /// A firm grip.
    Firm,
    /// The steering robot.
    Robot,
}

impl From<HandsArg> for HandCondition {
    fn from(h: HandsArg) -> Self {
        match h {
            HandsArg::Off => HandCondition::Off,
            HandsArg::Relaxed => HandCondition::Relaxed,
            HandsArg::Firm => HandCondition::Firm,
            HandsArg::Robot => HandCondition::Robot,
        }
    }
}

/// One condition's measurement, as written to JSON.
#[derive(Serialize)]
struct Row {
    hands: &'static str,
    speed_kph: f64,
    meets_bar: bool,
    measurement: LoopMarginMeasurement,
}

#[derive(Serialize)]
struct Report {
    controller: MarginsControllerArg,
    tracker: MarginsTrackerArg,
    style: &'static str,
    mu: f64,
    plant_variation: String,
    min_gain_margin_db: f64,
    min_phase_margin_deg: f64,
    rows: Vec<Row>,
}

fn controller(
    args: &MarginsArgs,
    calibration: &Calibration,
    nominal: &PlantConfig,
    style: Style,
) -> Result<Box<dyn EpsController>> {
    let tracker = match args.tracker {
        MarginsTrackerArg::Pid => Tracker::Pid,
        MarginsTrackerArg::Mpc => Tracker::Mpc,
    };
    Ok(match args.controller {
        MarginsControllerArg::Baseline => Box::new(BaselineController::default()),
        MarginsControllerArg::Personalized => tracker
            .controller_with(calibration, nominal, style)
            .context("personalized controller")?,
    })
}

fn cell(value: Option<f64>, at_hz: Option<f64>, bar: f64, unit: &str) -> String {
    match (value, at_hz) {
        (Some(v), Some(f)) => format!(
            "{v:6.1} {unit} @ {f:5.1} Hz{}",
            if v < bar { " !" } else { "  " }
        ),
        _ => format!("{:>20}", "none  "),
    }
}

/// Runs `margins`.
pub fn run(args: &MarginsArgs) -> Result<()> {
    if !(args.mu.is_finite() && args.mu > 0.0 && args.mu <= 1.5) {
        bail!("--mu must be in (0, 1.5], got {}", args.mu);
    }
    for &v in &args.speeds_kph {
        if !(v.is_finite() && (0.0..=250.0).contains(&v)) {
            bail!("--speeds-kph: each speed must be in 0..250, got {v}");
        }
    }
    if args.hands.is_empty() || args.speeds_kph.is_empty() {
        bail!("--hands and --speeds-kph need at least one value each");
    }
    let style: Style = args.style.into();
    let nominal = PlantConfig {
        vehicle: VehicleParams::paper(),
        eps: EpsParams::default(),
        road: RoadSurface { mu: args.mu },
    };
    if args.calibration.is_some() && args.controller != MarginsControllerArg::Personalized {
        bail!("--calibration applies to --controller personalized only");
    }
    let calibration = match &args.calibration {
        Some(path) => load_calibration(path)?,
        None => Calibration::for_vehicle(&core_vehicle_parameters(&nominal)),
    };
    let variation = args.plant_variation.clone().unwrap_or_default();
    let plant = variation.apply(&nominal);
    let sensors = variation.apply_to_sensors(&SensorConfig::default());
    if !variation.is_nominal() {
        eprintln!("plant variation: {variation} (the controller keeps the nominal calibration)");
    }
    let total = args.hands.len() * args.speeds_kph.len();
    let mut rows = Vec::with_capacity(total);
    println!(
        "{:8} {:>6}  {:>20}  {:>20}  {:>21}  {:>16}",
        "hands", "km/h", "gain margin", "lower gain margin", "phase margin", "modulus margin"
    );
    for &hands in &args.hands {
        for &kph in &args.speeds_kph {
            let hands: HandCondition = hands.into();
            let mut spec = LoopMarginSpec::standard(
                plant.clone(),
                hands,
                StyleParams::typical(style),
                kph / 3.6,
            );
            spec.sensors = sensors;
            // Checked once here, so the factory below cannot fail.
            controller(args, &calibration, &nominal, style)?;
            let mut make =
                || controller(args, &calibration, &nominal, style).expect("checked above");
            let m = measure_loop_margins(&spec, &mut make)
                .with_context(|| format!("hands {}, {kph} km/h", hands.name()))?;
            let g = &m.margins;
            println!(
                "{:8} {:>6.0}  {}  {}  {}  {:>8.2} @ {:5.1} Hz",
                hands.name(),
                kph,
                cell(
                    g.gain_margin_db,
                    g.phase_crossover_hz,
                    MIN_GAIN_MARGIN_DB,
                    "dB"
                ),
                cell(
                    g.lower_gain_margin_db,
                    g.lower_phase_crossover_hz,
                    MIN_GAIN_MARGIN_DB,
                    "dB"
                ),
                cell(
                    g.phase_margin_deg,
                    g.gain_crossover_hz,
                    MIN_PHASE_MARGIN_DEG,
                    "deg"
                ),
                g.modulus_margin,
                g.modulus_margin_hz,
            );
            rows.push(Row {
                hands: hands.name(),
                speed_kph: kph,
                meets_bar: g.meets(MIN_GAIN_MARGIN_DB, MIN_PHASE_MARGIN_DEG),
                measurement: m,
            });
        }
    }
    let met = rows.iter().filter(|r| r.meets_bar).count();
    println!(
        "{met} of {total} conditions meet gain margins >= {MIN_GAIN_MARGIN_DB} dB and phase margin >= {MIN_PHASE_MARGIN_DEG} deg"
    );
    if let Some(path) = &args.json {
        let report = Report {
            controller: args.controller,
            tracker: args.tracker,
            style: style.name(),
            mu: args.mu,
            plant_variation: variation.to_string(),
            min_gain_margin_db: MIN_GAIN_MARGIN_DB,
            min_phase_margin_deg: MIN_PHASE_MARGIN_DEG,
            rows,
        };
        let text = serde_json::to_string_pretty(&report)?;
        write_atomic(path, text.as_bytes())
            .with_context(|| format!("writing {}", path.display()))?;
    }
    Ok(())
}
