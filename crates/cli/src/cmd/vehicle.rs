//! `steerfeel vehicle info`: mass, axle distances, yaw inertia, axle cornering stiffnesses, tire
//! relaxation lengths, CG height and track (load transfer), understeer gradient, characteristic or critical speed, and stability. `steerfeel vehicle calibration`: the personalized controller's complete
//! default calibration for a vehicle, as the TOML `simulate --calibration` reads.

use anyhow::Result;
use clap::{Args, Subcommand};
use serde::Serialize;
use std::path::PathBuf;
use steerfeel_core::{Calibration, SingleTrack};
use steerfeel_io::write_atomic;
use steerfeel_sim::controller::personalized::core_vehicle_parameters;
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

const EXAMPLES: &str = "Examples:
  steerfeel vehicle info
  steerfeel vehicle info --vehicle paper-as-printed --json
  steerfeel vehicle info --vehicle my-car.toml";

const CALIBRATION_EXAMPLES: &str = "Examples:
  steerfeel vehicle calibration --out cal.toml
  steerfeel vehicle calibration --vehicle rav4-2017 --out rav4.toml
  steerfeel simulate --scenario dlc --controller personalized --calibration cal.toml --out run.csv";

/// Vehicle subcommands.
#[derive(Subcommand)]
pub enum VehicleCommand {
    /// Print a vehicle's handling figures.
    #[command(after_help = EXAMPLES)]
    Info(InfoArgs),
    /// Write the personalized controller's default calibration for a vehicle (every section and
    /// key, in physical units): the starting point of a calibration file. A calibration file must
    /// be complete; an unknown or missing section or key is refused by name.
    #[command(after_help = CALIBRATION_EXAMPLES)]
    Calibration(CalibrationArgs),
    /// Replay a real car's log through a vehicle: yaw-rate prediction after fitting the sensor
    /// offsets, and the understeer gradient fitted from the log with 95 % intervals.
    #[command(after_help = super::vehicle_check_log::EXAMPLES)]
    CheckLog(super::vehicle_check_log::CheckLogArgs),
}

/// Arguments of `vehicle calibration`.
#[derive(Args)]
pub struct CalibrationArgs {
    /// A preset (paper, paper-as-printed, rav4-2017) or a TOML file.
    #[arg(long, default_value = "paper")]
    vehicle: String,
    /// Write the TOML here instead of printing it.
    #[arg(long)]
    out: Option<PathBuf>,
}

/// Arguments of `vehicle info`.
#[derive(Args)]
pub struct InfoArgs {
    /// A preset (paper, paper-as-printed, rav4-2017) or a TOML file.
    #[arg(long, default_value = "paper")]
    vehicle: String,
    /// Print one JSON object instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct VehicleInfo {
    name: String,
    mass_kg: f64,
    cg_to_front_axle_m: f64,
    cg_to_rear_axle_m: f64,
    wheelbase_m: f64,
    yaw_inertia_kg_m2: f64,
    front_cornering_stiffness_n_per_rad: f64,
    rear_cornering_stiffness_n_per_rad: f64,
    front_relaxation_length_m: f64,
    rear_relaxation_length_m: f64,
    cg_height_m: f64,
    track_width_m: f64,
    tire_force_model: String,
    steering_ratio: f64,
    understeer_gradient_deg_per_g: f64,
    critical_speed_kph: Option<f64>,
    characteristic_speed_kph: Option<f64>,
    stable_at_all_speeds: bool,
}

/// Runs a vehicle subcommand.
pub fn run(cmd: VehicleCommand) -> Result<()> {
    match cmd {
        VehicleCommand::Info(args) => info(&args),
        VehicleCommand::Calibration(args) => calibration(&args),
        VehicleCommand::CheckLog(args) => super::vehicle_check_log::check_log(&args),
    }
}

fn calibration(args: &CalibrationArgs) -> Result<()> {
    let plant = PlantConfig {
        vehicle: VehicleParams::from_name_or_file(&args.vehicle)?,
        eps: EpsParams::default(),
        road: RoadSurface::DRY,
    };
    let cal = Calibration::for_vehicle(&core_vehicle_parameters(&plant));
    if let Err(e) = cal.validate() {
        anyhow::bail!(
            "vehicle `{}` has no valid default calibration: {e}",
            plant.vehicle.name
        );
    }
    let text = format!(
        "# steerfeel-core calibration, the default for vehicle `{}`.\n{}",
        plant.vehicle.name,
        toml::to_string(&cal)?
    );
    match &args.out {
        Some(path) => write_atomic(path, text.as_bytes())?,
        None => print!("{text}"),
    }
    Ok(())
}

fn info(args: &InfoArgs) -> Result<()> {
    let v = VehicleParams::from_name_or_file(&args.vehicle)?;
    let info = VehicleInfo {
        name: v.name.clone(),
        mass_kg: v.mass_kg,
        cg_to_front_axle_m: v.cg_to_front_axle_m,
        cg_to_rear_axle_m: v.cg_to_rear_axle_m,
        wheelbase_m: v.wheelbase_m(),
        yaw_inertia_kg_m2: v.yaw_inertia_kg_m2,
        front_cornering_stiffness_n_per_rad: v.front_cornering_stiffness_n_per_rad,
        rear_cornering_stiffness_n_per_rad: v.rear_cornering_stiffness_n_per_rad,
        front_relaxation_length_m: v.front_relaxation_length_m,
        rear_relaxation_length_m: v.rear_relaxation_length_m,
        cg_height_m: v.cg_height_m,
        track_width_m: v.track_width_m,
        tire_force_model: v.tire_force_model.name().to_string(),
        steering_ratio: v.steering_ratio,
        understeer_gradient_deg_per_g: v.understeer_gradient_deg_per_g(),
        critical_speed_kph: v.critical_speed_mps().map(|s| s * 3.6),
        characteristic_speed_kph: v.characteristic_speed_mps().map(|s| s * 3.6),
        stable_at_all_speeds: v.critical_speed_mps().is_none(),
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&info)?);
        return Ok(());
    }
    println!("vehicle                 {}", info.name);
    println!("mass                    {:.0} kg", info.mass_kg);
    println!(
        "CG to front / rear axle {:.3} m / {:.3} m (wheelbase {:.3} m)",
        info.cg_to_front_axle_m, info.cg_to_rear_axle_m, info.wheelbase_m
    );
    println!(
        "yaw inertia             {:.1} kg m^2",
        info.yaw_inertia_kg_m2
    );
    println!(
        "cornering stiffness     {:.0} / {:.0} N/rad front / rear axle",
        info.front_cornering_stiffness_n_per_rad, info.rear_cornering_stiffness_n_per_rad
    );
    println!(
        "relaxation length       {:.2} m / {:.2} m front / rear",
        info.front_relaxation_length_m, info.rear_relaxation_length_m
    );
    println!(
        "CG height, track        {:.2} m, {:.2} m (tire forces: {})",
        info.cg_height_m, info.track_width_m, info.tire_force_model
    );
    println!("steering ratio          {:.2}", info.steering_ratio);
    println!(
        "understeer gradient     {:+.2} deg/g ({})",
        info.understeer_gradient_deg_per_g,
        if info.understeer_gradient_deg_per_g >= 0.0 {
            "understeering"
        } else {
            "oversteering"
        }
    );
    match (info.characteristic_speed_kph, info.critical_speed_kph) {
        (Some(c), _) => println!("characteristic speed    {c:.1} km/h"),
        (_, Some(c)) => println!("critical speed          {c:.1} km/h"),
        _ => println!("neutral steer"),
    }
    if let Some(c) = info.critical_speed_kph {
        println!("stability               UNSTABLE above {c:.1} km/h");
    } else {
        println!("stability               stable at all speeds");
    }
    Ok(())
}
