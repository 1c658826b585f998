//! `steerfeel simulate`: one scenario, one controller, a CSV time series and a metrics summary.

use anyhow::{bail, Context, Result};
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use steerfeel_core::SingleTrack;
use steerfeel_core::{Calibration, Style};
use steerfeel_demo::run_plots::{write_run_plots, FeelTarget};
use steerfeel_io::write_atomic;
use steerfeel_sim::controller::personalized::core_vehicle_parameters;
use steerfeel_sim::controller::{
    BaselineController, EpsController, NoAssist, PersonalizedController, PersonalizedMpcController,
    RecognizingController,
};
use steerfeel_sim::driver::style_params::StyleParams;
use steerfeel_sim::driver::ArmModel;
use steerfeel_sim::eps::{EpsParams, FrictionModel, FrictionParams};
use steerfeel_sim::fidelity::PlantFidelity;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::plant_variation::PlantVariation;
use steerfeel_sim::runner::{driver_context, run_scenario, RunSpec};
use steerfeel_sim::scenario::brake_in_turn::{
    brake_in_turn, lateral_accel_for_mu_mps2, BRAKE_IN_TURN_DECEL_MPS2, BRAKE_IN_TURN_SPEED_MPS,
};
use steerfeel_sim::scenario::sine_steer::{
    sine_steer, SINE_STEER_AMPLITUDE_RAD, SINE_STEER_FREQUENCY_HZ, SINE_STEER_SPEED_MPS,
};
use steerfeel_sim::scenario::{standard_scenario, ScenarioKind};
use steerfeel_sim::sensors::{SensorConfig, SensorMode};
use steerfeel_sim::trace::{trace_to_csv, CsvColumns};
use steerfeel_sim::vehicle::{RoadSurface, TireForceModel, VehicleParams};

use crate::args::{load_calibration, DriverArmArg, ModeArg, ScenarioArg, SensorsArg, StyleArg};

const EXAMPLES: &str = "Examples:
  steerfeel simulate --scenario dlc --out dlc.csv
  steerfeel simulate --scenario return --friction stick-slip --out ret.csv --metrics ret.json
  steerfeel simulate --scenario on-center --mu 0.5 --out oc.csv --metrics oc.json
  steerfeel simulate --scenario on-center --sensors realistic --log-rate-hz 1000 --out oc.csv
  steerfeel simulate --scenario dlc --plant realistic --out dlc-realistic.csv
  steerfeel simulate --scenario course --driver-style aggressive --seed 7 --out course.csv
  steerfeel simulate --scenario sine-steer --frequency-hz 2 --relaxation-length-m 0.5 --out sine.csv
  steerfeel simulate --scenario brake-in-turn --tire-forces combined --mu 0.3 --out bit.csv --metrics bit.json
  steerfeel simulate --scenario brake-in-turn --tire-forces combined --decel-mps2 6 --out bit.csv
  steerfeel simulate --scenario dlc --controller personalized --style aggressive --out dlc.csv
  steerfeel simulate --scenario dlc --controller none --out unassisted.csv
  steerfeel simulate --scenario dlc --controller none --driver-arm servo --out unassisted-servo.csv
  steerfeel simulate --scenario on-center --controller personalized --tracker mpc --out oc.csv
  steerfeel simulate --scenario on-center --controller personalized --style conservative \\
      --out oc.csv --plot plots
  steerfeel simulate --scenario dlc --controller personalized --plant-variation mass=1.2,tire_stiffness=0.8 \\
      --out heavy.csv";

/// Arguments of `simulate`.
#[derive(Args)]
#[command(after_help = EXAMPLES)]
pub struct SimulateArgs {
    /// Scenario.
    #[arg(long, value_enum)]
    scenario: ScenarioArg,
    /// Speed in km/h (default: the scenario's own; not allowed on the course).
    #[arg(long)]
    speed_kph: Option<f64>,
    /// Sine steer only: steering frequency in Hz (default 1).
    #[arg(long)]
    frequency_hz: Option<f64>,
    /// Sine steer only: steering-wheel amplitude in degrees (default 10).
    #[arg(long)]
    amplitude_deg: Option<f64>,
    /// Brake-in-turn only: deceleration demand in m/s^2 once the brakes come on (default 4).
    #[arg(long, allow_negative_numbers = true)]
    decel_mps2: Option<f64>,
    /// Road friction coefficient: 1.0 dry, 0.5 wet, 0.3 snow.
    #[arg(long, default_value_t = 1.0)]
    mu: f64,
    /// A vehicle preset (paper, paper-as-printed, rav4-2017) or a TOML file.
    #[arg(long, default_value = "paper")]
    vehicle: String,
    /// Tire relaxation length in m on both axles, overriding the vehicle's (0, its default, is the
    /// instantaneous tire; 0.5 is a typical passenger-car tire).
    #[arg(long, allow_negative_numbers = true)]
    relaxation_length_m: Option<f64>,
    /// Style of the path-following driver (its typical latent parameters).
    #[arg(long, value_enum, default_value_t = StyleArg::Normal)]
    driver_style: StyleArg,
    /// Arm law of the path-following driver: the torque-aware impedance arm, or the earlier
    /// angle servo (to reproduce figures made with it).
    #[arg(long, value_enum, default_value_t = DriverArmArg::from(ArmModel::default()))]
    driver_arm: DriverArmArg,
    /// Seed of the driver's steering noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// EPS controller.
    #[arg(long, value_enum, default_value_t = ControllerArg::Baseline)]
    controller: ControllerArg,
    /// Feel style of the personalized controller (default: the driver's style).
    #[arg(long, value_enum)]
    style: Option<StyleArg>,
    /// Steering-position tracker of the personalized controller.
    #[arg(long, value_enum, default_value_t = TrackerArg::Pid)]
    tracker: TrackerArg,
    /// Time-series output (CSV, `time_s` first).
    #[arg(long)]
    out: PathBuf,
    /// Also write the metrics as JSON here.
    #[arg(long)]
    metrics: Option<PathBuf>,
    /// The personalized controller's calibration: a TOML file with every section and key of
    /// steerfeel-core's `Calibration`, in physical units; an unknown or missing one is refused by
    /// name (`steerfeel vehicle calibration` writes a complete file to start from). Default:
    /// computed from the vehicle's parameters.
    #[arg(long)]
    calibration: Option<PathBuf>,
    /// Scale plant parameters while every controller keeps its nominal calibration (computed from
    /// the unscaled vehicle): KEY=FACTOR[,KEY=FACTOR...], factors finite and > 0. Keys:
    /// tire_stiffness, relaxation_length, column_friction, mass, yaw_inertia, steering_ratio,
    /// sensor_delay.
    #[arg(long, value_name = "KEY=FACTOR[,...]")]
    plant_variation: Option<PlantVariation>,
    /// A trained recognition model (from `steerfeel train`): the online recognizer then picks the
    /// personalized controller's style from the driving, starting from `--style`.
    #[arg(long)]
    recognizer_model: Option<PathBuf>,
    /// Recognizer decision: once (the paper's Flag) or continuous.
    #[arg(long, value_enum, default_value_t = ModeArg::Once)]
    recognizer_mode: ModeArg,
    /// Also write plots (SVG) here: the steering-feel diagram and, for the personalized
    /// controller, intensity tracking against its target.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Logging rate of the CSV in Hz (the loop always runs at 1 kHz).
    #[arg(long, default_value_t = 100.0)]
    log_rate_hz: f64,
    /// What the ECU measures: realistic sensors (noise, resolution, bias, bus rate and latency;
    /// figures in docs/plant.md) or the plant's exact state. The CSV's `ecu_` columns log what
    /// the controller was given.
    /// Default: the plant fidelity's.
    #[arg(long, value_enum)]
    sensors: Option<SensorsArg>,
    /// Column and rack friction law (docs/plant.md). Default: the plant fidelity's.
    #[arg(long, value_enum)]
    friction: Option<FrictionArg>,
    /// Tire-force model, overriding the vehicle's: static loads in pure lateral slip, or load
    /// transfer with combined slip (friction circle; docs/plant.md). Default: the vehicle's
    /// (for a preset, the plant fidelity's).
    #[arg(long, value_enum)]
    tire_forces: Option<TireForcesArg>,
    /// How much of a real car the plant holds, as one switch: realistic (measured sensors,
    /// stick-slip friction, 0.5 m tire relaxation, load transfer and combined slip) or ideal (exact
    /// state, smooth friction, instantaneous tires, static loads). Given, it also sets the
    /// vehicle's relaxation lengths and tire-force model; `--sensors`, `--friction`,
    /// `--relaxation-length-m` and `--tire-forces` override its parts. Default: realistic
    /// (docs/plant.md, "Plant fidelity").
    #[arg(long, value_enum)]
    plant: Option<PlantArg>,
}

/// The plant fidelity on the command line.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum PlantArg {
    /// Measured sensors, stick-slip friction, tire lag, load transfer and combined slip.
    Realistic,
    /// The plant's exact state, smooth friction, instantaneous tires, static loads.
    Ideal,
}

impl From<PlantArg> for PlantFidelity {
    fn from(p: PlantArg) -> PlantFidelity {
        match p {
            PlantArg::Realistic => PlantFidelity::Realistic,
            PlantArg::Ideal => PlantFidelity::Ideal,
        }
    }
}

/// The tire-force model on the command line.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum TireForcesArg {
    /// Static axle loads, pure lateral slip, braking around the tires (the model before).
    Static,
    /// Load transfer, load-sensitive tires, peak and sliding friction, friction circle.
    Combined,
}

impl From<TireForcesArg> for TireForceModel {
    fn from(t: TireForcesArg) -> TireForceModel {
        match t {
            TireForcesArg::Static => TireForceModel::Static,
            TireForcesArg::Combined => TireForceModel::Combined,
        }
    }
}

/// The column friction law on the command line.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum FrictionArg {
    /// Smoothed Coulomb: never sticks.
    Smooth,
    /// Karnopp stick-slip: the wheel stops where breakaway holds it.
    StickSlip,
}

impl From<FrictionArg> for FrictionModel {
    fn from(f: FrictionArg) -> FrictionModel {
        match f {
            FrictionArg::Smooth => FrictionModel::Smooth,
            FrictionArg::StickSlip => FrictionModel::StickSlip,
        }
    }
}

/// An EPS controller on the command line.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum ControllerArg {
    /// The conventional boost-curve controller.
    Baseline,
    /// The personalized steering-feel controller (steerfeel-core).
    Personalized,
    /// No assist: the motor is off, as in an EPS failure; the driver steers the bare rack.
    None,
}

/// The personalized controller's steering-position tracker.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
pub enum TrackerArg {
    /// Speed-scheduled PID (Table 2).
    Pid,
    /// Linear MPC (clarabel QP), PID as the fallback.
    Mpc,
}

/// Runs `simulate`.
pub fn run(args: &SimulateArgs) -> Result<()> {
    let kind: ScenarioKind = args.scenario.into();
    if !(args.mu.is_finite() && args.mu > 0.0 && args.mu <= 1.5) {
        bail!("--mu must be in (0, 1.5], got {}", args.mu);
    }
    if let Some(v) = args.speed_kph {
        if !(v.is_finite() && (0.0..=250.0).contains(&v)) {
            bail!("--speed-kph must be in 0..250, got {v}");
        }
    }
    let fidelity: PlantFidelity = args.plant.map(Into::into).unwrap_or_default();
    let mut vehicle = VehicleParams::from_name_or_file(&args.vehicle)?;
    if args.plant.is_some() {
        vehicle = fidelity.vehicle(&vehicle);
    }
    let sensor_mode: SensorMode = args
        .sensors
        .map(Into::into)
        .unwrap_or(fidelity.sensor_mode());
    if let Some(sigma) = args.relaxation_length_m {
        vehicle.front_relaxation_length_m = sigma;
        vehicle.rear_relaxation_length_m = sigma;
        vehicle
            .validate()
            .context("--relaxation-length-m (0 to 2 m)")?;
    }
    if let Some(model) = args.tire_forces {
        vehicle.tire_force_model = model.into();
    }
    if let Some(d) = args.decel_mps2 {
        if kind != ScenarioKind::BrakeInTurn {
            bail!("--decel-mps2 applies to --scenario brake-in-turn only");
        }
        if !(d.is_finite() && d > 0.0 && d <= 15.0) {
            bail!("--decel-mps2 must be in (0, 15] m/s^2, got {d}");
        }
    }
    let style = StyleParams::typical(args.driver_style.into());
    let ctx = driver_context(&vehicle);
    let speed_mps = args.speed_kph.map(|v| v / 3.6);
    let scenario = if kind == ScenarioKind::BrakeInTurn {
        if args.frequency_hz.is_some() || args.amplitude_deg.is_some() {
            bail!("--frequency-hz and --amplitude-deg apply to --scenario sine-steer only");
        }
        brake_in_turn(
            &ctx,
            speed_mps.unwrap_or(BRAKE_IN_TURN_SPEED_MPS),
            lateral_accel_for_mu_mps2(args.mu),
            args.decel_mps2.unwrap_or(BRAKE_IN_TURN_DECEL_MPS2),
        )
    } else if kind == ScenarioKind::SineSteer {
        sine_steer(
            speed_mps.unwrap_or(SINE_STEER_SPEED_MPS),
            args.frequency_hz.unwrap_or(SINE_STEER_FREQUENCY_HZ),
            args.amplitude_deg
                .map_or(SINE_STEER_AMPLITUDE_RAD, f64::to_radians),
        )
    } else if args.frequency_hz.is_some() || args.amplitude_deg.is_some() {
        bail!("--frequency-hz and --amplitude-deg apply to --scenario sine-steer only");
    } else {
        standard_scenario(kind, &ctx, &style, speed_mps)
    }
    .with_context(|| format!("scenario `{}`", kind.name()))?;
    let mut scenario = scenario;
    scenario.set_driver_arm(args.driver_arm.into());
    if let Some(v_crit) = vehicle.critical_speed_mps() {
        if scenario.nominal_speed_mps() > v_crit || kind == ScenarioKind::Course {
            eprintln!(
                "warning: vehicle `{}` oversteers and is unstable above its critical speed {:.1} km/h; this run {}",
                vehicle.name,
                v_crit * 3.6,
                if kind == ScenarioKind::Course { "may exceed it" } else { "exceeds it" }
            );
        }
    }
    // The controllers are calibrated for the nominal plant; the run drives the varied one.
    let nominal_plant = PlantConfig {
        vehicle,
        eps: EpsParams {
            friction: FrictionParams {
                model: args
                    .friction
                    .map(Into::into)
                    .unwrap_or(fidelity.friction_model()),
                ..FrictionParams::default()
            },
            ..EpsParams::default()
        },
        road: RoadSurface { mu: args.mu },
    };
    let plant = match &args.plant_variation {
        Some(variation) => {
            eprintln!("plant variation: {variation} (controllers keep the nominal calibration)");
            variation.apply(&nominal_plant)
        }
        None => nominal_plant.clone(),
    };
    let spec = RunSpec {
        scenario,
        plant,
        style,
        seed: args.seed,
        log_rate_hz: args.log_rate_hz,
        sensors: match &args.plant_variation {
            Some(variation) => variation.apply_to_sensors(&SensorConfig::for_mode(sensor_mode)),
            None => SensorConfig::for_mode(sensor_mode),
        },
    };
    if args.controller != ControllerArg::Personalized
        && (args.style.is_some() || args.tracker != TrackerArg::Pid)
    {
        bail!("--style and --tracker apply to --controller personalized only");
    }
    let feel_style: Style = args.style.unwrap_or(args.driver_style).into();
    if args.calibration.is_some() && args.controller != ControllerArg::Personalized {
        bail!("--calibration applies to --controller personalized only");
    }
    let calibration = match &args.calibration {
        Some(path) => load_calibration(path)?,
        None => Calibration::for_vehicle(&core_vehicle_parameters(&nominal_plant)),
    };
    if args.controller == ControllerArg::Personalized {
        match &args.calibration {
            Some(path) => eprintln!("calibration: {}", path.display()),
            None => eprintln!(
                "calibration: default for vehicle `{}`",
                nominal_plant.vehicle.name
            ),
        }
    }
    if args.recognizer_model.is_some()
        && (args.controller != ControllerArg::Personalized || args.tracker != TrackerArg::Pid)
    {
        bail!("--recognizer-model applies to --controller personalized --tracker pid only");
    }
    if let Some(path) = &args.recognizer_model {
        let model = steerfeel_style::model::Model::load(path)?;
        let mode = args.recognizer_mode.into();
        let inner = PersonalizedController::new(&calibration, feel_style)?;
        let mut c = RecognizingController::new(inner, model.recognizer_config(mode))
            .map_err(|e| anyhow::anyhow!("{}: recognizer: {e}", path.display()))?;
        let result = run_scenario(&spec, &mut c)?;
        for s in c.switches() {
            eprintln!(
                "recognizer: switched to {} at {:.2} s",
                s.style.name(),
                s.time_s
            );
        }
        let target = FeelTarget {
            calibration: &calibration,
            style: feel_style,
        };
        return finish(
            args,
            &spec,
            result,
            CsvColumns::WithFeelSignals,
            c.name(),
            Some(target),
        );
    }
    let (mut controller, columns): (Box<dyn EpsController>, CsvColumns) =
        match (args.controller, args.tracker) {
            (ControllerArg::Baseline, _) => {
                (Box::new(BaselineController::default()), CsvColumns::Plant)
            }
            (ControllerArg::None, _) => (Box::new(NoAssist), CsvColumns::Plant),
            (ControllerArg::Personalized, TrackerArg::Pid) => (
                Box::new(PersonalizedController::new(&calibration, feel_style)?),
                CsvColumns::WithFeelSignals,
            ),
            (ControllerArg::Personalized, TrackerArg::Mpc) => (
                Box::new(PersonalizedMpcController::with_calibration(
                    &calibration,
                    &nominal_plant,
                    feel_style,
                )?),
                CsvColumns::WithFeelSignals,
            ),
        };
    let result = run_scenario(&spec, controller.as_mut())?;
    let target = (args.controller == ControllerArg::Personalized).then_some(FeelTarget {
        calibration: &calibration,
        style: feel_style,
    });
    finish(args, &spec, result, columns, controller.name(), target)
}

/// Writes the CSV, metrics and plots of a finished run and prints the summary.
fn finish(
    args: &SimulateArgs,
    spec: &RunSpec,
    result: steerfeel_sim::runner::RunResult,
    columns: CsvColumns,
    controller_name: &str,
    target: Option<FeelTarget<'_>>,
) -> Result<()> {
    let csv = trace_to_csv(&result.trace, columns);
    let json = result.metrics.to_json_pretty();
    write_atomic(&args.out, csv.as_bytes())?;
    if let Some(dir) = &args.plot {
        write_run_plots(dir, spec, &result.trace, target)?;
    }
    if let Some(path) = &args.metrics {
        write_atomic(path, json.as_bytes())?;
    }
    println!(
        "{} with {} on mu {}: {} rows -> {}",
        spec.scenario.name,
        controller_name,
        args.mu,
        result.trace.len(),
        args.out.display()
    );
    println!("{json}");
    Ok(())
}
