//! `steerfeel vehicle info`: mass, axle distances, understeer gradient, characteristic or critical
//! speed, and stability.

use anyhow::Result;
use clap::{Args, Subcommand};
use serde::Serialize;
use steerfeel_core::SingleTrack;
use steerfeel_sim::vehicle::VehicleParams;

const EXAMPLES: &str = "Examples:
  steerfeel vehicle info
  steerfeel vehicle info --vehicle paper-as-printed --json
  steerfeel vehicle info --vehicle my-car.toml";

/// Vehicle subcommands.
#[derive(Subcommand)]
pub enum VehicleCommand {
    /// Print a vehicle's handling figures.
    #[command(after_help = EXAMPLES)]
    Info(InfoArgs),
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
    }
}

fn info(args: &InfoArgs) -> Result<()> {
    let v = VehicleParams::from_name_or_file(&args.vehicle)?;
    let info = VehicleInfo {
        name: v.name.clone(),
        mass_kg: v.mass_kg,
        cg_to_front_axle_m: v.cg_to_front_axle_m,
        cg_to_rear_axle_m: v.cg_to_rear_axle_m,
        wheelbase_m: v.wheelbase_m(),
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
