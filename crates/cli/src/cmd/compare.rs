//! `steerfeel compare`: the personalized controller with PID and with MPC position tracking, per
//! style, on double lane change, on-center and static steering; tracking, feel and the compute
//! cost of each step, measured inside the runs.

use anyhow::{bail, Result};
use clap::Args;
use std::path::PathBuf;
use steerfeel_core::Style;
use steerfeel_demo::run_pool::compare_rows;
use steerfeel_io::write_atomic;
use steerfeel_sim::compare::{ratios, CompareRow};
use steerfeel_sim::eps::EpsParams;
use steerfeel_sim::plant::PlantConfig;
use steerfeel_sim::vehicle::{RoadSurface, VehicleParams};

use crate::bars::Bars;

const EXAMPLES: &str = "Examples:
  steerfeel compare
  steerfeel compare --out compare.json --ratios ratios.json
  steerfeel compare --mu 0.5 --vehicle rav4-2017";

/// Arguments of `compare`.
///
/// Runs are sequential on one thread so the measured step times are not disturbed by one another.
#[derive(Args)]
#[command(after_help = EXAMPLES)]
pub struct CompareArgs {
    /// Write the rows as a JSON array here.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write the MPC/PID ratios as a JSON array here.
    #[arg(long)]
    ratios: Option<PathBuf>,
    /// Road friction coefficient.
    #[arg(long, default_value_t = 1.0)]
    mu: f64,
    /// A vehicle preset or TOML file.
    #[arg(long, default_value = "paper")]
    vehicle: String,
}

/// Runs `compare`.
pub fn run(args: &CompareArgs) -> Result<()> {
    if !(args.mu.is_finite() && args.mu > 0.0 && args.mu <= 1.5) {
        bail!("--mu must be in (0, 1.5], got {}", args.mu);
    }
    let plant = PlantConfig {
        vehicle: VehicleParams::from_name_or_file(&args.vehicle)?,
        eps: EpsParams::default(),
        road: RoadSurface { mu: args.mu },
    };
    let rows = compare_rows(&plant, &Style::ALL, &Bars::default())?;
    let ratio_rows = ratios(&rows);
    if let Some(path) = &args.out {
        let json = serde_json::to_string_pretty(&rows)?;
        write_atomic(path, json.as_bytes())?;
    }
    if let Some(path) = &args.ratios {
        let json = serde_json::to_string_pretty(&ratio_rows)?;
        write_atomic(path, json.as_bytes())?;
    }
    print_table(&rows);
    println!();
    println!(
        "{:<13} {:<10} {:>11} {:>14} {:>13} {:>10}",
        "style", "scenario", "d_nrmse", "gradient_ratio", "median_ratio", "p99_ratio"
    );
    for r in &ratio_rows {
        println!(
            "{:<13} {:<10} {:>11} {:>14} {:>13.1} {:>10.1}",
            r.style,
            r.scenario,
            opt(r.nrmse_difference, 4),
            opt(r.gradient_ratio, 3),
            r.step_time_ratio_median,
            r.step_time_ratio_p99
        );
    }
    Ok(())
}

fn opt(v: Option<f64>, decimals: usize) -> String {
    v.map_or("-".to_string(), |x| format!("{x:.decimals$}"))
}

fn print_table(rows: &[CompareRow]) {
    println!(
        "{:<13} {:<10} {:<4} {:>7} {:>12} {:>6} {:>9} {:>9} {:>9} {:>9} {:>9} {:>7}",
        "style",
        "scenario",
        "trk",
        "nrmse",
        "grad_nm_g",
        "cones",
        "Tmax_nm",
        "med_us",
        "p99_us",
        "max_us",
        "fallback",
        "faults"
    );
    for r in rows {
        println!(
            "{:<13} {:<10} {:<4} {:>7} {:>12} {:>6} {:>9.2} {:>9.2} {:>9.2} {:>9.1} {:>9} {:>7}",
            r.style,
            r.scenario,
            r.tracker.name(),
            opt(r.ay_tracking_nrmse, 4),
            opt(r.torque_gradient_0g_nm_per_g, 2),
            r.cones_hit.map_or("-".to_string(), |c| c.to_string()),
            r.max_torque_nm,
            r.step_us_median,
            r.step_us_p99,
            r.step_us_max,
            r.mpc_fallback_steps,
            r.core_fault_steps
        );
    }
}
